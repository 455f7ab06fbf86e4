//! What a run found: each case's outcome, measures and images, the summary, and the
//! command that blesses a case.

use super::*;

/// What the metric measured.
#[derive(Clone, Debug, PartialEq)]
pub enum Measure {
    /// What [`crate::compare`] found.
    Tolerance(Comparison),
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
            Measure::Tolerance(c) => c.matches(),
            Measure::Flip { mean, threshold } => mean <= threshold,
        }
    }
}

impl fmt::Display for Measure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Measure::Tolerance(c) => {
                let total = u64::from(c.width) * u64::from(c.height);
                write!(
                    f,
                    "{} of {total} px differ by more than {} (allowed {}), max channel difference {}",
                    c.differing, c.threshold.tolerance, c.allowed, c.max_channel_diff
                )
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
        /// What the reference was before: "was missing", "was unreadable" or "was failing".
        was: String,
    },
}

/// A PNG written for a failure: where, and its bytes (for the HTML page).
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    /// Where it was written.
    pub path: PathBuf,
    /// Its bytes.
    pub png: Vec<u8>,
}

/// The pictures written for a failing case.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Pictures {
    /// The reference as decoded.
    pub expected: Option<Picture>,
    /// The render.
    pub actual: Option<Picture>,
    /// Where the two differ.
    pub diff: Option<Picture>,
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
    /// Failure pictures (none for a pass).
    pub pictures: Pictures,
    /// Seconds taken to render and check it.
    pub seconds: f64,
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

    /// One line: verdict, name, what the metric says (or why it could not).
    pub fn line(&self) -> String {
        let measure = self.measure.as_ref().map(|m| m.to_string());
        let detail = match &self.outcome {
            Outcome::Pass => measure.unwrap_or_default(),
            Outcome::Fail(m) | Outcome::Error(m) => m.clone(),
            Outcome::Blessed { bytes, was } => {
                format!(
                    "{was}: wrote {} ({bytes} bytes)",
                    self.case.reference.display()
                )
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
