//! The layer rule (ARCHITECTURE.md, "Layers"), enforced: every file under `src/` imports
//! only from its own layer and the layers below it, and no files import each other in a
//! circle. Read from the source text: every `crate::`, `super::` and `self::` path outside
//! comments and test code, resolved to the file that defines it.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The layers, bottom to top: a path prefix under `src/` and the layer's name. A file
/// belongs to the first entry its path starts with. `src/testing/` (test support, feature
/// `testing`) may import anything and nothing in the library imports it outside tests.
const LAYERS: &[(&str, &str)] = &[
    ("limits.rs", "base"),
    ("shader_types.rs", "base"),
    ("geometry/", "geometry"),
    ("scene/", "scene"),
    ("draw/", "draw"),
    ("gpu/", "gpu"),
    ("io/", "io"),
    // The umbrella error wraps the typed errors of every layer up to io (and io's
    // `Renderer::render_png` returns it), so it ranks with io.
    ("error.rs", "io"),
    ("suite/", "suite"),
    ("lib.rs", "root"),
];

const ORDER: &[&str] = &[
    "base", "geometry", "scene", "draw", "gpu", "io", "suite", "root",
];

fn layer_of(file: &str) -> Option<&'static str> {
    LAYERS
        .iter()
        .find(|(prefix, _)| file.starts_with(prefix))
        .map(|&(_, name)| name)
}

fn rank(layer: &str) -> usize {
    ORDER
        .iter()
        .position(|l| *l == layer)
        .expect("a listed layer")
}

/// A file's module path (`gpu/render/quads.rs` -> `gpu::render::quads`, `draw/mod.rs` ->
/// `draw`, `lib.rs` -> ``).
fn module_of(file: &str) -> String {
    let f = file.trim_end_matches(".rs");
    let f = f.strip_suffix("/mod").unwrap_or(f);
    if f == "lib" || f == "main" {
        String::new()
    } else {
        f.replace('/', "::")
    }
}

/// The code of a file without comments, string literals' contents and test code (anything
/// from the first inline `#[cfg(test)] mod NAME {` on: test modules sit at the end of their
/// files).
fn code(text: &str) -> String {
    let text = test_module_start(text).map_or(text, |i| &text[..i]);
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    let (mut in_str, mut block) = (false, 0usize);
    while let Some(c) = chars.next() {
        if block > 0 {
            if c == '*' && chars.peek() == Some(&'/') {
                chars.next();
                block -= 1;
            } else if c == '/' && chars.peek() == Some(&'*') {
                chars.next();
                block += 1;
            }
            continue;
        }
        if in_str {
            if c == '\\' {
                chars.next();
            } else if c == '"' {
                in_str = false;
                out.push('"');
            }
            continue;
        }
        match c {
            '/' if chars.peek() == Some(&'/') => {
                for c in chars.by_ref() {
                    if c == '\n' {
                        out.push('\n');
                        break;
                    }
                }
            }
            '/' if chars.peek() == Some(&'*') => {
                chars.next();
                block = 1;
            }
            '"' => {
                in_str = true;
                out.push('"');
            }
            // A char literal like '"' must not open a string.
            '\'' => {
                let rest: String = chars.clone().take(3).collect();
                if rest.starts_with("\"'") || rest.starts_with("\\\"'") {
                    for _ in 0..rest.find('\'').unwrap_or(0) + 1 {
                        chars.next();
                    }
                }
                out.push(c);
            }
            _ => out.push(c),
        }
    }
    out
}

/// Where a file's first inline test module starts.
fn test_module_start(text: &str) -> Option<usize> {
    let mut from = 0;
    while let Some(i) = text[from..].find("#[cfg(test)]") {
        let at = from + i;
        let rest = text[at + "#[cfg(test)]".len()..].trim_start();
        let rest = rest.strip_prefix("pub(crate) ").unwrap_or(rest);
        if let Some(decl) = rest.strip_prefix("mod ") {
            let head: String = decl.chars().take_while(|&c| c != ';' && c != '{').collect();
            if decl[head.len()..].starts_with('{') {
                return Some(at);
            }
        }
        from = at + 1;
    }
    None
}

/// Every path a file's code names from its crate: `crate::a::b`, `super::c`, and the items
/// of `use crate::{a::{b, c}, d}` groups, as absolute module paths (`a::b`), unresolved.
fn paths(file: &str, code: &str) -> Vec<String> {
    let module = module_of(file);
    let is_mod_root = file.ends_with("mod.rs") || file == "lib.rs" || file == "main.rs";
    let mut parent: Vec<&str> = module.split("::").filter(|s| !s.is_empty()).collect();
    if !is_mod_root {
        parent.pop();
    }
    let here: Vec<&str> = module.split("::").filter(|s| !s.is_empty()).collect();
    let mut out = Vec::new();
    let bytes = code.as_bytes();
    for (start, base) in [
        ("crate::", Vec::new()),
        ("super::", parent.clone()),
        ("self::", here.clone()),
    ] {
        let mut at = 0;
        while let Some(i) = code[at..].find(start) {
            let i = at + i;
            at = i + start.len();
            // Part of a longer identifier (`my_crate::`) or of a path (`x::super::`)?
            if i > 0
                && (bytes[i - 1].is_ascii_alphanumeric()
                    || bytes[i - 1] == b'_'
                    || bytes[i - 1] == b':')
            {
                continue;
            }
            let prefix: Vec<String> = base.iter().map(|s| s.to_string()).collect();
            expand(&code[at..], prefix, &mut out);
        }
    }
    out
}

/// Expands the path text after `crate::` (a path, or a `{...}` group) into full paths.
fn expand(rest: &str, prefix: Vec<String>, out: &mut Vec<String>) {
    let mut segs = prefix;
    let mut s = rest;
    loop {
        if let Some(group) = s.strip_prefix('{') {
            let mut depth = 1;
            let mut end = 0;
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            end = k;
                            break;
                        }
                    }
                    _ => {}
                }
            }
            let inner = &group[..end];
            let mut depth = 0;
            let mut item_start = 0;
            for (k, c) in inner
                .char_indices()
                .chain(std::iter::once((inner.len(), ',')))
            {
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        let item = inner[item_start..k].trim();
                        if !item.is_empty() && item != "self" {
                            expand(item, segs.clone(), out);
                        } else if item == "self" {
                            out.push(segs.join("::"));
                        }
                        item_start = k + 1;
                    }
                    _ => {}
                }
            }
            return;
        }
        let ident: String = s
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if ident.is_empty() {
            break;
        }
        s = &s[ident.len()..];
        if ident == "super" {
            segs.pop();
        } else {
            segs.push(ident);
        }
        match s.strip_prefix("::") {
            Some(next) => s = next,
            None => break,
        }
    }
    out.push(segs.join("::"));
}

/// The sources under `src`: `(path under it, text)`, without `bin/` (the command line, a
/// crate of its own that sees only the library's public API) and the test-only files
/// (`tests.rs`, `layers.rs`).
fn sources(src: &Path) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("read src/") {
            let path = entry.expect("read src/").path();
            let rel = path
                .strip_prefix(src)
                .expect("under src/")
                .to_string_lossy()
                .replace('\\', "/");
            if path.is_dir() {
                if rel != "bin" {
                    stack.push(path);
                }
            } else if rel.ends_with(".rs") && !rel.ends_with("tests.rs") && rel != "layers.rs" {
                out.push((rel, std::fs::read_to_string(&path).expect("read a source")));
            }
        }
    }
    out.sort();
    out
}

/// What the crate root re-exports (`pub use a::b::{C, D}` in lib.rs): name -> module path.
fn root_exports(lib: &str) -> BTreeMap<String, String> {
    let mut map = BTreeMap::new();
    for p in paths("lib.rs", &code(lib).replace("pub use ", "pub use crate::")) {
        if let Some((module, name)) = p.rsplit_once("::") {
            map.insert(name.to_string(), module.to_string());
        }
    }
    map
}

/// The layer rule's violations and the import circles among the library's `files`, as
/// messages.
fn violations(files: &[(String, String)]) -> Vec<String> {
    check(files, true)
}

/// The import circles among a crate's files (and with `layered`, the layer rule's
/// violations).
fn check(files: &[(String, String)], layered: bool) -> Vec<String> {
    let modules: BTreeMap<String, &str> = files
        .iter()
        .map(|(f, _)| (module_of(f), f.as_str()))
        .collect();
    let exports = files
        .iter()
        .find(|(f, _)| f == "lib.rs")
        .map_or_else(BTreeMap::new, |(_, t)| root_exports(t));
    // The file a path lands in: its longest prefix that is a module (a root re-export
    // resolved to its home first).
    let resolve = |p: &str| -> Option<&str> {
        let mut p = p.to_string();
        if !p.contains("::") {
            if let Some(home) = exports.get(&p) {
                p = home.clone();
            }
        }
        let mut segs: Vec<&str> = p.split("::").collect();
        while !segs.is_empty() {
            if let Some(f) = modules.get(&segs.join("::")) {
                return Some(f);
            }
            segs.pop();
        }
        None
    };
    let mut problems = Vec::new();
    let mut edges: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
    for (file, text) in files {
        let layer = if layered { layer_of(file) } else { Some("") };
        let Some(layer) = layer.or(file.starts_with("testing/").then_some("")) else {
            problems.push(format!(
                "{file}: in no layer (add it to LAYERS in src/layers.rs)"
            ));
            continue;
        };
        for p in paths(file, &code(text)) {
            let Some(target) = resolve(&p) else { continue };
            if target == file {
                continue;
            }
            let own = module_of(file);
            // A child using its parent module's items is Rust's structure, not a circle.
            let target_module = module_of(target);
            let is_parent =
                own.starts_with(&format!("{target_module}::")) && target.ends_with("mod.rs");
            if is_parent {
                continue;
            }
            edges.entry(file.as_str()).or_default().insert(target);
            if layer.is_empty() {
                continue;
            }
            if target.starts_with("testing/") {
                problems.push(format!(
                    "{file}: imports test support {p} outside test code"
                ));
                continue;
            }
            let Some(theirs) = layer_of(target) else {
                continue;
            };
            if rank(theirs) > rank(layer) {
                problems.push(format!(
                    "{file} ({layer}) imports {p} from {target} ({theirs}), a layer above"
                ));
            }
        }
    }
    // Circles: strongly connected components of more than one file (Tarjan).
    for scc in components(&edges) {
        if scc.len() > 1 {
            problems.push(format!("import circle: {}", scc.join(" -> ")));
        }
    }
    problems
}

fn components<'a>(edges: &BTreeMap<&'a str, BTreeSet<&'a str>>) -> Vec<Vec<&'a str>> {
    struct State<'a> {
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on: BTreeSet<&'a str>,
        out: Vec<Vec<&'a str>>,
    }
    fn visit<'a>(v: &'a str, e: &BTreeMap<&'a str, BTreeSet<&'a str>>, s: &mut State<'a>) {
        let i = s.index.len();
        s.index.insert(v, i);
        s.low.insert(v, i);
        s.stack.push(v);
        s.on.insert(v);
        for &w in e.get(v).into_iter().flatten() {
            if !s.index.contains_key(w) {
                visit(w, e, s);
                let lw = s.low[w];
                let lv = s.low.get_mut(v).expect("visited");
                *lv = (*lv).min(lw);
            } else if s.on.contains(w) {
                let iw = s.index[w];
                let lv = s.low.get_mut(v).expect("visited");
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut scc = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on.remove(w);
                scc.push(w);
                if w == v {
                    break;
                }
            }
            scc.sort();
            s.out.push(scc);
        }
    }
    let mut s = State {
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        out: Vec::new(),
    };
    for &v in edges.keys() {
        if !s.index.contains_key(v) {
            visit(v, edges, &mut s);
        }
    }
    s.out
}

#[test]
fn every_import_runs_down_and_none_in_a_circle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = sources(&src);
    assert!(files.len() > 50, "found {} sources", files.len());
    let problems = violations(&files);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // The command line: no circles either.
    let bin = sources(&src.join("bin/vkcurves"));
    assert!(
        bin.iter().any(|(f, _)| f == "view/mod.rs"),
        "the viewer is read"
    );
    let problems = check(&bin, false);
    assert!(
        problems.is_empty(),
        "src/bin/vkcurves/: {}",
        problems.join("\n")
    );
}

/// Negative controls: a planted upward import, a circle, and a file in no layer fail.
#[test]
fn planted_violations_are_found() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = sources(&src);
    let plant = |file: &str, line: &str| {
        let mut f = files.clone();
        let entry = f
            .iter_mut()
            .find(|(n, _)| n == file)
            .expect("the file exists");
        entry.1 = format!("{line}\n{}", entry.1);
        violations(&f)
    };
    let up = plant("geometry/analysis.rs", "use crate::gpu::render::Renderer;");
    assert!(
        up.iter()
            .any(|p| p.contains("geometry/analysis.rs (geometry) imports gpu::render::Renderer")),
        "{up:?}"
    );
    // Through a root re-export too.
    let up = plant("scene/mod.rs", "use crate::{Renderer, Curve};");
    assert!(
        up.iter()
            .any(|p| p.contains("scene/mod.rs (scene) imports Renderer")),
        "{up:?}"
    );
    let mut f = files.clone();
    for (name, line) in [
        ("geometry/sampling.rs", "use crate::geometry::dash::X;"),
        ("geometry/dash.rs", "use super::sampling::Y;"),
    ] {
        let e = f.iter_mut().find(|(n, _)| n == name).expect("exists");
        e.1 = format!("{line}\n{}", e.1);
    }
    let circle = violations(&f);
    assert!(
        circle.iter().any(|p| p.starts_with("import circle:")
            && p.contains("geometry/dash.rs")
            && p.contains("geometry/sampling.rs")),
        "{circle:?}"
    );
    let mut f = files.clone();
    f.push(("loose.rs".into(), String::new()));
    assert!(violations(&f)
        .iter()
        .any(|p| p.starts_with("loose.rs: in no layer")));
    // Comments and test code do not count.
    let quiet = plant(
        "geometry/analysis.rs",
        "// use crate::gpu::render::Renderer;",
    );
    assert!(quiet.is_empty(), "{quiet:?}");
}
