//! What a run found: each case's outcome, measures and images, the summary, and the
//! command that blesses a case.

use super::*;

/// What the metric measured.
#[derive(Clone, Debug, PartialEq)]
pub enum Measure {
    /// What [`compare`](crate::suite::compare::compare) found, over the pixels outside the case's ignore regions:
    /// `allowed` is the budget of the pixels counted.
    Tolerance {
        /// The comparison (ignored pixels made equal, so never differing).
        comparison: Comparison,
        /// Pixels inside ignore regions, left out.
        ignored: u64,
    },
    /// The mean FLIP error and the threshold it was held to.
    Flip {
        /// Mean FLIP error over the image.
        mean: f32,
        /// The largest allowed.
        threshold: f32,
    },
}

impl Measure {
    /// Within the metric's threshold.
    pub fn matches(&self) -> bool {
        match self {
            Measure::Tolerance { comparison, .. } => comparison.matches(),
            Measure::Flip { mean, threshold } => mean <= threshold,
        }
    }
}

impl fmt::Display for Measure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Measure::Tolerance {
                comparison: c,
                ignored,
            } => {
                let total = u64::from(c.width) * u64::from(c.height) - ignored;
                write!(
                    f,
                    "{} of {total} px differ by more than {} (allowed {}), max channel difference {}",
                    c.differing, c.threshold.tolerance, c.allowed, c.max_channel_diff
                )?;
                if *ignored > 0 {
                    write!(f, "; {ignored} px ignored")?;
                }
                Ok(())
            }
            Measure::Flip { mean, threshold } => {
                write!(f, "FLIP mean error {mean:.5} (allowed {threshold})")
            }
        }
    }
}

/// What became of one case.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The render matches the reference.
    Pass,
    /// A mismatch, a size change or a missing reference.
    Fail(String),
    /// The case could not be checked: its scene, its render or its reference is unreadable.
    Error(String),
    /// `--bless` wrote the reference (of this many bytes).
    Blessed {
        /// Size of the reference written.
        bytes: u64,
        /// What the reference was before: "was missing", "was unreadable", "was failing" or
        /// "was passing" (`--bless all`).
        was: String,
        /// The file written: `NAME.png` or `NAME@DRIVER.png`.
        path: PathBuf,
    },
}

/// A PNG of a case: where it is, its size, and its bytes (for the HTML page; empty when the
/// run was not asked to keep them, [`RunOptions::keep_images`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    /// Where it was written (a failure image) or read (a passing case's reference).
    pub path: PathBuf,
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// Its bytes.
    pub png: Vec<u8>,
}

/// The pictures of a case.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Pictures {
    /// The reference as decoded (a failure image).
    pub expected: Option<Picture>,
    /// The render (a failure image: also for a case whose reference is unreadable).
    pub actual: Option<Picture>,
    /// Where the two differ, ignore regions hatched.
    pub diff: Option<Picture>,
    /// A passing case's reference file as read, for the page's thumbnail (kept only with
    /// [`RunOptions::keep_images`]; never written).
    pub reference: Option<Picture>,
}

impl Pictures {
    /// The failure images written, as (kind, picture): expected, actual, diff.
    pub fn written(&self) -> impl Iterator<Item = (&'static str, &Picture)> {
        [
            ("expected", &self.expected),
            ("actual", &self.actual),
            ("diff", &self.diff),
        ]
        .into_iter()
        .filter_map(|(w, pic)| pic.as_ref().map(|pic| (w, pic)))
    }
}

/// The reference a case was judged against.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceUsed {
    /// `NAME@DRIVER.png` where it exists for this run's driver, else `NAME.png` (which may be
    /// missing).
    pub path: PathBuf,
    /// Whether it is the per-driver one.
    pub per_driver: bool,
    /// Its [`DRIVER_KEY`] chunk, where it has one.
    pub made_with: Option<String>,
}

/// One case's result.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// What became of it.
    pub outcome: Outcome,
    /// What the metric measured, where it ran.
    pub measure: Option<Measure>,
    /// Failure pictures (and a passing case's thumbnail).
    pub pictures: Pictures,
    /// The reference it was judged against (`None` where it never got that far: a case or
    /// scene that cannot be read, a failed render).
    pub reference: Option<ReferenceUsed>,
    /// Seconds taken to load and render its scene.
    pub render_seconds: f64,
    /// Seconds taken to read its reference, compare, and write images (on a worker).
    pub check_seconds: f64,
}

impl CaseResult {
    /// The verdict word of the per-case line.
    pub fn verdict(&self) -> &'static str {
        match self.outcome {
            Outcome::Pass => "PASS",
            Outcome::Fail(_) => "FAIL",
            Outcome::Error(_) => "ERROR",
            Outcome::Blessed { .. } => "BLESSED",
        }
    }

    /// Seconds taken to render and check it.
    pub fn seconds(&self) -> f64 {
        self.render_seconds + self.check_seconds
    }

    /// The message of a failure or error.
    pub fn message(&self) -> Option<&str> {
        match &self.outcome {
            Outcome::Fail(m) | Outcome::Error(m) => Some(m),
            _ => None,
        }
    }

    /// One line: verdict, name, what the metric says (or why it could not), and the
    /// reference used.
    pub fn line(&self) -> String {
        let detail = match &self.outcome {
            Outcome::Pass => {
                let mut d = self
                    .measure
                    .as_ref()
                    .map(|m| m.to_string())
                    .unwrap_or_default();
                if let Some(r) = &self.reference {
                    d += &format!("; reference {}", r.path.display());
                }
                d
            }
            Outcome::Fail(m) | Outcome::Error(m) => m.clone(),
            Outcome::Blessed { bytes, was, path } => {
                format!("{was}: wrote {} ({bytes} bytes)", path.display())
            }
        };
        // Control characters (in a case's name, its paths) would forge or split lines.
        format!("{:<7} {}: {detail}", self.verdict(), self.case.name)
            .chars()
            .map(|c| {
                if c.is_control() {
                    c.escape_default().to_string()
                } else {
                    c.to_string()
                }
            })
            .collect()
    }
}

/// Counts of a finished run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    /// Cases that passed.
    pub passed: usize,
    /// Cases that failed.
    pub failed: usize,
    /// Cases that could not be checked.
    pub errors: usize,
    /// Cases whose references were written.
    pub blessed: usize,
}

impl Summary {
    /// Counts `results`' outcomes.
    pub fn of(results: &[CaseResult]) -> Summary {
        let mut s = Summary::default();
        for r in results {
            match r.outcome {
                Outcome::Pass => s.passed += 1,
                Outcome::Fail(_) => s.failed += 1,
                Outcome::Error(_) => s.errors += 1,
                Outcome::Blessed { .. } => s.blessed += 1,
            }
        }
        s
    }

    /// No failures and no errors (blessed cases count as done).
    pub fn success(&self) -> bool {
        self.failed == 0 && self.errors == 0
    }
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} passed, {} failed, {} error{}",
            self.passed,
            self.failed,
            self.errors,
            if self.errors == 1 { "" } else { "s" }
        )?;
        if self.blessed > 0 {
            write!(f, ", {} blessed", self.blessed)?;
        }
        Ok(())
    }
}

/// Quotes `s` for a POSIX shell when it needs it.
pub(super) fn shell_word(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-./,:=+@%".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// The command that blesses the cases `filter` selects (all without one) of the suite in
/// `dir`, quoted for a POSIX shell: a `dir` that starts with `-` gets `./`, the filter the
/// `--filter=` form. `None` when no pasteable command exists: `dir` is not UTF-8, or it or the
/// filter has control characters.
pub fn bless_command(dir: &Path, filter: Option<&str>) -> Option<String> {
    let pasteable = |s: &str| !s.chars().any(char::is_control);
    let dir = dir.to_str().filter(|d| pasteable(d))?;
    let dir = if dir.starts_with('-') {
        format!("./{dir}")
    } else {
        dir.to_string()
    };
    let mut command = format!("vkcurves test {} --bless", shell_word(&dir));
    if let Some(f) = filter {
        if !pasteable(f) {
            return None;
        }
        command += &format!(" --filter={}", shell_word(f));
    }
    Some(command)
}

impl Case {
    /// The command that blesses this case alone (`--filter==NAME`) in the suite in `dir`; `None`
    /// where [`bless_command`] has none or the case's path is not UTF-8 (its name is then
    /// lossy, and a filter of it could select another case).
    pub fn bless_command(&self, dir: &Path) -> Option<String> {
        self.case_file.to_str()?;
        bless_command(dir, Some(&format!("={}", self.name)))
    }
}
