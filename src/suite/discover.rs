//! Finding the cases of a suite and reading their `[test]` tables.

use super::*;

/// One case: `NAME.toml`, the scene it draws, and `NAME.png`.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The path relative to the suite directory, without `.toml`, `/`-separated.
    pub name: String,
    /// The case file, `NAME.toml`.
    pub case_file: PathBuf,
    /// The case file itself, or the file its `scene` key names.
    pub scene_file: PathBuf,
    /// The reference image, `NAME.png`.
    pub reference: PathBuf,
    /// Its settings.
    pub settings: Settings,
    /// Why it cannot be checked, found while reading it: its `[test]` table is not TOML
    /// (`file:line:col: ...`). The case is that ERROR, never judged by the defaults instead.
    pub error: Option<String>,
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
/// and hidden entries not followed) and reads their settings.
pub fn discover(dir: &Path, filter: Option<&str>) -> Result<Suite, SuiteError> {
    if !dir.is_dir() {
        return Err(setup(dir, "not a directory (give the suite's directory)"));
    }
    let defaults_path = dir.join(DEFAULTS_FILE);
    let defaults = match std::fs::symlink_metadata(&defaults_path) {
        Ok(m) if !m.is_file() => {
            return Err(setup(&defaults_path, "not a regular file"));
        }
        Ok(_) => {
            let text = scene::read_text(&defaults_path)?;
            let file = defaults_path.display().to_string();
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
            raw.apply(&Settings::default(), &at)?
        }
        Err(_) => Settings::default(),
    };
    let mut files = Vec::new();
    collect(dir, dir, &mut files)?;
    files.sort();
    let mut cases = Vec::new();
    for (name, path) in files {
        if filter.is_some_and(|f| !filter_matches(f, &name)) {
            continue;
        }
        match read_case(name.clone(), path.clone(), &defaults) {
            Ok(case) => cases.push(case),
            // A case that is not TOML at all is that case's error: its scene's error if the
            // scene cannot load, else this one (a TOML error inside the [test] table, which
            // the table-by-table scene parser skips); a bad [test] value in valid TOML stays
            // a setup error.
            Err(e) if !scene::read_text(&path).is_ok_and(|t| t.parse::<toml::Table>().is_ok()) => {
                cases.push(Case {
                    name,
                    reference: path.with_extension("png"),
                    scene_file: path.clone(),
                    case_file: path,
                    settings: defaults.clone(),
                    error: Some(e.to_string()),
                })
            }
            Err(e) => return Err(e),
        }
    }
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

pub(super) fn read_case(
    name: String,
    case_file: PathBuf,
    defaults: &Settings,
) -> Result<Case, SuiteError> {
    let text = scene::read_text(&case_file)?;
    let file = case_file.display().to_string();
    let found = scene::test_table::<RawSettings>(&text, &file)?;
    let (settings, scene_file) = match &found {
        None => (defaults.clone(), case_file.clone()),
        Some((raw, at)) => {
            let settings = raw.apply(defaults, at)?;
            let scene_file = match &raw.scene {
                None => case_file.clone(),
                Some(s) => {
                    let here = case_file.parent().unwrap_or(Path::new("."));
                    let target = here.join(s.get_ref());
                    let place = |m: String| at.error(Some(s.span()), m);
                    if scene::table_headers(&text)
                        .iter()
                        .any(|h| h == "[canvas]" || h == "[[curve]]")
                    {
                        return Err(place(
                            "scene names another file, so this file's [canvas] and [[curve]] \
                             tables would be ignored: keep one or the other"
                                .into(),
                        )
                        .into());
                    }
                    if !target.is_file() {
                        let why = if target.exists() {
                            "is not a regular file"
                        } else {
                            "no such file"
                        };
                        return Err(place(format!("scene {}: {why}", target.display())).into());
                    }
                    target
                }
            };
            (settings, scene_file)
        }
    };
    Ok(Case {
        name,
        reference: case_file.with_extension("png"),
        case_file,
        scene_file,
        settings,
        error: None,
    })
}
