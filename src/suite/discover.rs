//! Finding the cases of a suite and reading their `[test]` tables.

use super::*;

/// One case: `NAME.toml`, the scene it draws, and `NAME.png`.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The path relative to the suite directory, without `.toml`, `/`-separated.
    pub name: String,
    /// The case file, `NAME.toml`.
    pub case_file: PathBuf,
    /// The case file itself, or the file its `scene` key names (its `..` resolved where
    /// that names the same file: [`tidy_path`]).
    pub scene_file: PathBuf,
    /// The default reference image, `NAME.png` ([`Case::driver_reference`] is the
    /// per-driver one).
    pub reference: PathBuf,
    /// Its settings.
    pub settings: Settings,
    /// Why it cannot be checked, found while reading it: its `[test]` table is not TOML or
    /// has a bad value, its scene pointer leads nowhere (`file:line:col: ...`). The case is
    /// that ERROR, never judged by the defaults instead.
    pub error: Option<String>,
}

impl Case {
    /// The reference made for one driver, `NAME@TAG.png` beside `NAME.png` (`tag` from
    /// [`driver_tag`]): used instead of `NAME.png` where it exists.
    pub fn driver_reference(&self, tag: &str) -> PathBuf {
        let mut name = self.case_file.with_extension("").into_os_string();
        name.push(format!("@{tag}.png"));
        PathBuf::from(name)
    }
}

/// A deterministic part of a suite: `--shard I/N` runs the cases whose name hashes to I.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which part, 1..=count.
    pub index: u32,
    /// How many parts.
    pub count: u32,
}

impl Shard {
    /// Parses `I/N` (1 <= I <= N).
    pub fn parse(s: &str) -> Result<Shard, String> {
        let bad = || format!("a shard is I/N with 1 <= I <= N (as 2/4), got {s:?}");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<u32>().map_err(|_| bad())?,
            n.trim().parse::<u32>().map_err(|_| bad())?,
        );
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether the case named `name` is in this shard: FNV-1a (64-bit) of the name's bytes
    /// modulo the count, so a case stays in its shard however many cases are added or
    /// removed elsewhere in the suite, and every case is in exactly one shard.
    pub fn contains(&self, name: &str) -> bool {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in name.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        h % u64::from(self.count) == u64::from(self.index - 1)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Suite {
    /// Keeps the cases of `shard` only.
    pub fn shard(mut self, shard: Shard) -> Suite {
        self.cases.retain(|c| shard.contains(&c.name));
        self
    }
}

/// `path` with `.` and `x/..` removed, as long as no `x` so removed is a symlink (whose `..`
/// is its target's parent): `tests/golden/../../scenes/x.toml` is shown as `scenes/x.toml`,
/// also when it does not exist; a path with a `..` after a symlink is returned as written.
pub fn tidy_path(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.components().next_back() {
                Some(Component::Normal(_)) => {
                    let link = std::fs::symlink_metadata(&out).is_ok_and(|m| m.is_symlink());
                    if link {
                        return path.to_path_buf();
                    }
                    out.pop();
                }
                // `/..` is `/`.
                Some(Component::RootDir | Component::Prefix(_)) => {}
                _ => out.push(".."),
            },
            other => out.push(other),
        }
    }
    if out.as_os_str().is_empty() {
        out.push(".");
    }
    out
}

/// The cases of one directory tree, in name order.
#[derive(Clone, Debug)]
pub struct Suite {
    /// As given (messages quote it in commands).
    pub dir: PathBuf,
    /// The cases found.
    pub cases: Vec<Case>,
}

/// Whether `name` is selected by `pattern`: `=NAME` is that case alone, a pattern with `*` or
/// `?` a glob on the whole name, anything else a substring.
pub fn filter_matches(pattern: &str, name: &str) -> bool {
    if let Some(exact) = pattern.strip_prefix('=') {
        return name == exact;
    }
    if !pattern.contains(['*', '?']) {
        return name.contains(pattern);
    }
    pub(super) fn glob(p: &[char], n: &[char]) -> bool {
        match p.split_first() {
            None => n.is_empty(),
            Some(('*', rest)) => (0..=n.len()).any(|i| glob(rest, &n[i..])),
            Some(('?', rest)) => !n.is_empty() && glob(rest, &n[1..]),
            Some((c, rest)) => n.first() == Some(c) && glob(rest, &n[1..]),
        }
    }
    let p: Vec<char> = pattern.chars().collect();
    let n: Vec<char> = name.chars().collect();
    glob(&p, &n)
}

/// Finds the cases under `dir` (sorted by name; regular files only, symlinked directories
/// and hidden entries not followed) and reads their settings. A case that cannot be read is
/// a case with its [`Case::error`]; only the directory, the defaults file and a filter that
/// selects nothing fail the whole suite.
pub fn discover(dir: &Path, filter: Option<&str>) -> Result<Suite, SuiteError> {
    if !dir.is_dir() {
        return Err(setup(dir, "not a directory (give the suite's directory)"));
    }
    let defaults = read_defaults(&dir.join(DEFAULTS_FILE))?;
    let mut files = Vec::new();
    collect(dir, dir, &mut files)?;
    files.sort();
    let clashes = reference_clashes(&files);
    let cases: Vec<Case> = files
        .into_iter()
        .filter(|(name, _)| !filter.is_some_and(|f| !filter_matches(f, name)))
        .map(|(name, path)| {
            let clash = clashes.get(&name).cloned();
            let mut case = read_case(name, path, &defaults);
            if let Some(m) = clash {
                case.error = Some(m);
            }
            case
        })
        .collect();
    if cases.is_empty() {
        return Err(setup(
            dir,
            match filter {
                Some(f) => format!("no case matches the filter {f:?}"),
                None => "no cases (NAME.toml scenes with NAME.png beside them)".into(),
            },
        ));
    }
    Ok(Suite {
        dir: dir.to_path_buf(),
        cases,
    })
}

/// Cases whose names collide with per-driver reference names, and why (issue 32 item 2).
/// `@` marks a per-driver reference (`NAME@DRIVER.png`), so a case whose file name has one
/// is refused: `x@llvmpipe.toml`'s reference `x@llvmpipe.png` is also case `x`'s reference on
/// llvmpipe, which `x` would silently use and whose bless would overwrite the other case's
/// image. Such a case `x` is refused too, while the other case is there. Found over every
/// case, before `--filter`, so a filter does not hide a collision.
fn reference_clashes(files: &[(String, PathBuf)]) -> std::collections::HashMap<String, String> {
    use std::collections::HashMap;
    let paths: HashMap<&str, &Path> = files
        .iter()
        .map(|(n, p)| (n.as_str(), p.as_path()))
        .collect();
    let mut clashes = HashMap::new();
    for (name, path) in files {
        let file = name.rsplit('/').next().unwrap_or(name);
        if !file.contains('@') {
            continue;
        }
        let dir_len = name.len() - file.len();
        let reference = path.with_extension("png");
        // The cases this one's name is a per-driver reference name of: `x` for `x@tag`.
        let shadowed: Vec<(&str, &Path)> = file
            .match_indices('@')
            .filter(|&(i, _)| i > 0)
            .filter_map(|(i, _)| paths.get_key_value(&name[..dir_len + i]))
            .map(|(n, p)| (*n, *p))
            .collect();
        let mut message = format!(
            "{}: a case name cannot have an '@', which marks per-driver references \
             (NAME@DRIVER.png): its reference {} ",
            path.display(),
            reference.display()
        );
        match shadowed.first() {
            Some((other, _)) => {
                message += &format!(
                    "is also case {other}'s reference for the driver {}",
                    &name[other.len() + 1..]
                )
            }
            None => message += "would be read as a per-driver reference",
        }
        message += "; rename the case and its PNG without '@'";
        clashes.insert(name.clone(), message);
        for (other, other_path) in shadowed {
            clashes.entry(other.to_string()).or_insert_with(|| {
                format!(
                    "{}: the case {name} is this case's name and an '@', so its reference {} \
                     would be taken for this case's per-driver one (and blessing this case \
                     would overwrite it): rename that case and its PNG without '@'",
                    other_path.display(),
                    reference.display()
                )
            });
        }
    }
    clashes
}

/// The suite's defaults from `path` (none there: the built-in ones).
fn read_defaults(path: &Path) -> Result<Settings, SuiteError> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if !m.is_file() => Err(setup(path, "not a regular file")),
        Ok(_) => {
            let text = scene::read_text(path)?;
            let file = path.display().to_string();
            let at = Locator::new(&file, &text, 0);
            let raw: RawSettings =
                toml::from_str(&text).map_err(|e| at.error(e.span(), e.message().to_string()))?;
            if let Some(s) = &raw.scene {
                return Err(at
                    .error(
                        Some(s.span()),
                        "scene belongs in a case's [test] table".into(),
                    )
                    .into());
            }
            Ok(raw.apply(&Settings::default(), &at)?)
        }
        Err(_) => Ok(Settings::default()),
    }
}

pub(super) fn collect(
    root: &Path,
    dir: &Path,
    out: &mut Vec<(String, PathBuf)>,
) -> Result<(), SuiteError> {
    let entries = std::fs::read_dir(dir).map_err(|e| setup(dir, e.to_string()))?;
    for entry in entries {
        let entry = entry.map_err(|e| setup(dir, e.to_string()))?;
        let path = entry.path();
        let file_name = entry.file_name();
        if file_name.to_string_lossy().starts_with('.') {
            continue;
        }
        // DirEntry's type does not follow symlinks: a symlinked directory is not entered
        // (it could loop or leave the suite), and only regular files are cases.
        let kind = entry.file_type().map_err(|e| setup(&path, e.to_string()))?;
        if kind.is_dir() {
            collect(root, &path, out)?;
        } else if kind.is_file()
            && path.extension().is_some_and(|e| e == "toml")
            && !(dir == root && file_name == DEFAULTS_FILE)
        {
            let rel = path.strip_prefix(root).unwrap_or(&path).with_extension("");
            let name = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy())
                .collect::<Vec<_>>()
                .join("/");
            out.push((name, path));
        }
    }
    Ok(())
}

/// The case in `case_file`; what cannot be read becomes its [`Case::error`].
pub(super) fn read_case(name: String, case_file: PathBuf, defaults: &Settings) -> Case {
    let mut case = Case {
        name,
        reference: case_file.with_extension("png"),
        scene_file: case_file.clone(),
        case_file,
        settings: defaults.clone(),
        error: None,
    };
    if let Err(e) = read_settings(&mut case, defaults) {
        case.error = Some(e.to_string());
    }
    case
}

/// Reads `case`'s `[test]` table over `defaults` into its settings and scene file.
fn read_settings(case: &mut Case, defaults: &Settings) -> Result<(), SceneError> {
    let text = scene::read_text(&case.case_file)?;
    let file = case.case_file.display().to_string();
    let Some((raw, at)) = scene::test_table::<RawSettings>(&text, &file)? else {
        return Ok(());
    };
    case.settings = raw.apply(defaults, &at)?;
    let Some(s) = &raw.scene else {
        return Ok(());
    };
    let here = case.case_file.parent().unwrap_or(Path::new("."));
    let target = tidy_path(&here.join(s.get_ref()));
    let place = |m: String| at.error(Some(s.span()), m);
    if scene::table_headers(&text)
        .iter()
        .any(|h| h == "[canvas]" || h == "[[curve]]")
    {
        return Err(place(
            "scene names another file, so this file's [canvas] and [[curve]] tables would be \
             ignored: keep one or the other"
                .into(),
        ));
    }
    case.scene_file = target.clone();
    match std::fs::metadata(&target) {
        Ok(m) if m.is_file() => Ok(()),
        Ok(_) => Err(place(format!(
            "scene {}: is not a regular file",
            target.display()
        ))),
        Err(_) => {
            let why = match std::fs::read_link(&target) {
                Ok(to) => format!("a symlink to {}, which does not exist", to.display()),
                Err(_) => "no such file".into(),
            };
            Err(place(format!("scene {}: {why}", target.display())))
        }
    }
}

/// What `vkcurves render` makes of a case file that holds only a `[test]` table naming a
/// scene: that scene and the case's own settings (over the built-in defaults, not a suite's:
/// a file alone does not say which suite it is in). `None` for any other file, which renders
/// as a scene. [`DEFAULTS_FILE`] is refused: it is a suite's defaults, not a scene.
pub fn case_scene(path: &Path) -> Result<Option<(PathBuf, Settings)>, SceneError> {
    if path.file_name().is_some_and(|n| n == DEFAULTS_FILE) {
        return Err(SceneError {
            file: path.display().to_string(),
            line: None,
            column: None,
            curve: None,
            message: format!(
                "this is a suite's defaults file ({DEFAULTS_FILE}: the [test] settings of every \
                 case in its directory), not a scene; run `vkcurves test DIR` on the suite"
            ),
        });
    }
    let text = scene::read_text(path)?;
    let headers = scene::table_headers(&text);
    if !headers.iter().any(|h| h == "[test]")
        || headers.iter().any(|h| h == "[canvas]" || h == "[[curve]]")
    {
        return Ok(None);
    }
    let mut case = Case {
        name: String::new(),
        case_file: path.to_path_buf(),
        scene_file: path.to_path_buf(),
        reference: path.with_extension("png"),
        settings: Settings::default(),
        error: None,
    };
    read_settings(&mut case, &Settings::default())?;
    if case.scene_file == case.case_file {
        // A [test] table without `scene`: an ordinary (maybe broken) scene.
        return Ok(None);
    }
    Ok(Some((case.scene_file, case.settings)))
}
