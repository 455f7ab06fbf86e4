//! Bodies of the fuzz targets in `fuzz/` (`scripts/fuzz.sh`), kept in the library so the unit
//! tests that mutate inputs run the very same properties on every `cargo test`.
//!
//! Each function panics only when a property fails, which is what a fuzzer reports.

use crate::geometry::cpu::curve::evaluate_samples;
use crate::io::png::decode_png;
use crate::scene::Scene;
use crate::suite::compare::{compare, Threshold};
use std::path::Path;

/// Longest one-line error the scene parser may give (its cap plus the file name and place).
const MAX_ERROR_CHARS: usize = 320;

/// Scene text: it parses, or fails with one bounded line naming the file. A parsed scene's
/// curves resolve a sample count within the limits, evaluate on the CPU, and go through
/// `check` and the dash layout without panicking or running without end.
pub fn scene(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Scene::parse(text, "fuzz.toml") {
        Ok(scene) => {
            for c in &scene.curves {
                let n = c.sample_count(&scene.canvas, 1.0);
                assert!((1..=crate::limits::MAX_SAMPLES).contains(&n), "{n} samples");
                // A few samples are enough to reach every segment's code path.
                for (t, e) in evaluate_samples(&c.curve, n.min(17)) {
                    assert!((0.0..=1.0).contains(&t));
                    let _ = e;
                }
                // `check` and the dash layout terminate on whatever the parser accepts.
                let report = crate::geometry::check::check(0, &c.curve);
                assert_eq!(report.welds.len() + 1, c.curve.segments() as usize);
                if !c.dash.is_empty() {
                    let arc = crate::geometry::cpu::arclength::ArcLength::new(&c.curve);
                    let dashes = crate::geometry::dash::dash_intervals(
                        arc.total(),
                        &c.dash,
                        c.dash_offset,
                        1000,
                    );
                    assert!(dashes.len() <= 1000);
                    for [a, b] in dashes {
                        assert!(a <= b, "dash [{a}, {b}]");
                        let _ = arc.param_at(a);
                    }
                }
            }
        }
        Err(e) => {
            let e = e.to_string();
            assert!(!e.contains('\n'), "error spans lines: {e:?}");
            assert!(
                e.starts_with("fuzz.toml"),
                "error does not name the file: {e:?}"
            );
            assert!(e.chars().count() < MAX_ERROR_CHARS, "error too long: {e}");
        }
    }
}

/// PNG bytes, decoded as `vkcurves compare` does: an image or an error, never a panic; a
/// decoded image matches itself (this property only guards the comparison against panics on
/// odd sizes).
pub fn png(data: &[u8]) {
    if let Ok((image, _)) = decode_png(data, Path::new("fuzz.png")) {
        let c = compare(&image, &image, Threshold::default()).expect("same size");
        assert!(c.matches());
    }
}

/// The `test_and_path` target: the first byte picks `[test]` tables (even) or SVG path data
/// (odd) for the rest.
pub fn test_and_path(data: &[u8]) {
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    if pick % 2 == 0 {
        test_table(text);
    } else {
        path_data(text);
    }
}

/// A case file (its `[test]` table), read as `vkcurves test` reads it, from a suite of that
/// one case in a temporary directory: one case, whose settings lie within their ranges or
/// which carries its error; or a setup error. Every message is one line naming the case.
pub fn test_table(text: &str) {
    thread_local! {
        static DIR: tempfile::TempDir = tempfile::tempdir().expect("a temporary directory");
    }
    DIR.with(|dir| {
        let case = dir.path().join("case.toml");
        std::fs::write(&case, text).expect("write the case file");
        let file = case.display().to_string();
        let one_line = |e: &str| {
            assert!(!e.contains('\n'), "error spans lines: {e:?}");
            assert!(e.contains(&file), "error does not name the case: {e:?}");
            assert!(
                e.chars().count() < MAX_ERROR_CHARS + file.len(),
                "error too long: {e}"
            );
        };
        match crate::suite::discover(dir.path(), None) {
            Ok(suite) => {
                assert_eq!(suite.cases.len(), 1);
                let c = &suite.cases[0];
                match &c.error {
                    Some(e) => one_line(e),
                    None => {
                        let s = &c.settings;
                        assert!(matches!(s.msaa, 1 | 2 | 4 | 8), "msaa {}", s.msaa);
                        assert!(s.scale > 0.0 && s.scale <= crate::limits::MAX_SCALE);
                        assert!(s.at.map_or(true, |t| (0.0..=1.0).contains(&t)));
                        assert!(s.flip_threshold.is_finite() && s.flip_threshold >= 0.0);
                        if let crate::suite::compare::Budget::Percent(p) = s.threshold.budget {
                            assert!((0.0..=100.0).contains(&p), "budget {p}%");
                        }
                    }
                }
            }
            Err(e) => one_line(&e.to_string()),
        }
    });
}

/// SVG path data: segments within the limit given, each point finite and within f32, the
/// subpaths ascending from 0 and inside the segments (none without segments), a curve made
/// of them; or an error at a character of the data, one line.
pub fn path_data(d: &str) {
    const MAX: usize = 1000;
    match crate::geometry::svg_path::parse(d, MAX) {
        Ok(p) => {
            assert!(p.segments.len() <= MAX);
            for q in p.segments.iter().flatten().chain([&p.first_move]) {
                // (Relative commands may add up past f32; the curve then refuses them.)
                assert!(q.is_finite(), "{q}");
            }
            if p.segments.is_empty() {
                assert!(p.subpaths.is_empty());
                return;
            }
            assert_eq!(p.subpaths[0], 0);
            assert!(
                p.subpaths.windows(2).all(|w| w[0] < w[1]),
                "{:?}",
                p.subpaths
            );
            assert!((*p.subpaths.last().unwrap() as usize) < p.segments.len());
            let points = p
                .segments
                .iter()
                .flatten()
                .map(|q| glam::Vec4::new(q.x as f32, q.y as f32, 0.0, 1.0))
                .collect();
            // It may be refused (a point beyond f32 after elevation), but never panics.
            if let Ok(c) = crate::Curve::path(points, p.subpaths) {
                assert_eq!(c.segments() as usize, p.segments.len());
            }
        }
        Err(e) => {
            assert!(
                e.at <= d.chars().count(),
                "error at {} of {}",
                e.at,
                d.len()
            );
            assert!(!e.message.contains('\n'), "{:?}", e.message);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::geometry::cpu::testing::Rng;

    /// Random edits of `seeds`: replaced, removed and inserted bytes from `alphabet`, cuts.
    fn mutations(seeds: &[&str], alphabet: &[u8], rounds: usize, seed: u64) -> Vec<String> {
        let mut rng = Rng::new(seed);
        (0..rounds)
            .map(|round| {
                let mut bytes = seeds[round % seeds.len()].as_bytes().to_vec();
                for _ in 0..1 + rng.next_u64() % 4 {
                    let at = (rng.next_u64() as usize) % bytes.len().max(1);
                    let b = alphabet[(rng.next_u64() as usize) % alphabet.len()];
                    match rng.next_u64() % 4 {
                        0 if !bytes.is_empty() => bytes[at] = b,
                        1 if !bytes.is_empty() => {
                            bytes.remove(at);
                        }
                        3 => bytes.truncate(at),
                        _ => bytes.insert(at.min(bytes.len()), b),
                    }
                }
                String::from_utf8_lossy(&bytes).into_owned()
            })
            .collect()
    }

    /// The `test_and_path` target's properties on mutated `[test]` tables (every case of
    /// tests/golden) and path data (every example's `d`): both kinds of outcome occur.
    #[test]
    fn mutated_test_tables_and_paths_keep_the_properties() {
        let golden = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden");
        let mut cases: Vec<String> = std::fs::read_dir(golden)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .map(|p| std::fs::read_to_string(p).unwrap())
            .filter(|t| t.contains("[test]"))
            .collect();
        cases.sort();
        let seeds: Vec<&str> = cases.iter().map(String::as_str).collect();
        let (mut ok, mut errors) = (0, 0);
        for text in mutations(&seeds, b"[]{}=,.\"'#-+0123456789eE%_atsx \n", 600, 11) {
            super::test_table(&text);
            let dir = tempfile::tempdir().unwrap();
            std::fs::write(dir.path().join("case.toml"), &text).unwrap();
            match crate::suite::discover(dir.path(), None) {
                Ok(s) if s.cases[0].error.is_none() => ok += 1,
                _ => errors += 1,
            }
        }
        assert!(ok > 30 && errors > 100, "{ok} read, {errors} errors");
        let paths = [
            "M 10 10 C 20 20, 40 20, 50 10 S 80 0, 90 10 Q 95 20, 100 10 L 110 10 Z",
            "M 82 48 L 20 48 C 21 30, 34 20, 50 20 S 74 26, 80 34 L 86 28 Q 74 12, 50 12 T 12 50 z",
            "m 1 1 h 2 v 3 l -1 -1 z m 5 5 t 1 1 t 2 0",
            "M-65.4,9z",
        ];
        let (mut ok, mut errors) = (0, 0);
        for d in mutations(&paths, b"MmLlHhVvCcSsQqTtZzA0123456789.,-+eE \n", 4000, 12) {
            super::path_data(&d);
            match crate::geometry::svg_path::parse(&d, 1000) {
                Ok(_) => ok += 1,
                Err(_) => errors += 1,
            }
        }
        assert!(ok > 500 && errors > 500, "{ok} parsed, {errors} errors");
        // The target's dispatch reaches both.
        super::test_and_path(b"\x00[test]\nmsaa = 4\n");
        super::test_and_path(b"\x01M 0 0 L 1 1");
    }
}
