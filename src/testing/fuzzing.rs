//! Bodies of the fuzz targets in `fuzz/` (`scripts/fuzz.sh`), kept in the library so the unit
//! tests that mutate inputs run the very same properties on every `cargo test`.
//!
//! Each function panics only when a property fails, which is what a fuzzer reports.

use crate::compare::{compare, Threshold};
use crate::cpu::curve::evaluate_samples;
use crate::png_io::decode_png;
use crate::scene::Scene;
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
                let report = crate::check::check(0, &c.curve);
                assert_eq!(report.welds.len() + 1, c.curve.segments() as usize);
                if !c.dash.is_empty() {
                    let arc = crate::cpu::arclength::ArcLength::new(&c.curve);
                    let dashes =
                        crate::dash::dash_intervals(arc.total(), &c.dash, c.dash_offset, 1000);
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
