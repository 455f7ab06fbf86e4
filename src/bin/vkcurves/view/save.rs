//! Ctrl+S: the moved points written back into the scene file with `toml_edit`, so comments,
//! key order and every other number stay as the user wrote them.

use anyhow::{anyhow, bail, Context as _, Result};
use std::io::Write as _;
use std::path::Path;
use toml_edit::{DocumentMut, Value};
use vkcurves::Scene;

/// The shortest decimal within a sixteenth of a pixel of `v` (so within 1/8 px of the next
/// candidate), `world_per_px` world units to a pixel: e.g. 2.0000001 is written 2.
pub(crate) fn short_number(v: f64, world_per_px: f64) -> Value {
    let tolerance = (world_per_px / 16.0).abs();
    for digits in 0..=9 {
        let scale = 10f64.powi(digits);
        let r = (v * scale).round() / scale;
        if (r - v).abs() <= tolerance {
            if digits == 0 && r.abs() < 1e15 {
                return Value::from(r as i64);
            }
            // f64's Display is the shortest string that reads back as `r`.
            return Value::from(r);
        }
    }
    Value::from(v)
}

/// Writes the points of `scene` that differ from `base` (the file as last loaded) into the
/// file at `path`, atomically. Returns how many points were written.
pub(crate) fn save(path: &Path, base: &Scene, scene: &Scene, world_per_px: f64) -> Result<usize> {
    let text = std::fs::read_to_string(path).with_context(|| path.display().to_string())?;
    let edited =
        edit(&text, base, scene, world_per_px).with_context(|| path.display().to_string())?;
    let Some((edited, n)) = edited else {
        return Ok(0);
    };
    let mut out = vkcurves::io::OutputFile::create(path)?;
    out.file().write_all(edited.as_bytes())?;
    out.commit()?;
    Ok(n)
}

/// The edited text and the number of points changed (None: nothing moved).
pub(crate) fn edit(
    text: &str,
    base: &Scene,
    scene: &Scene,
    world_per_px: f64,
) -> Result<Option<(String, usize)>> {
    let mut doc: DocumentMut = text.parse().context("the file no longer parses as TOML")?;
    if base.curves.len() != scene.curves.len() {
        bail!("the curves changed since the file was loaded");
    }
    // The numbers go into the tables by position: the text on disk must still be the scene
    // the drag started from, or a moved point would land in another curve (an edit above it,
    // or one that does not load, since the viewer then keeps the last scene that did).
    match Scene::parse(text, "the file") {
        Ok(now) if now.curves == base.curves => {}
        Ok(_) => bail!(
            "the file changed on disk since it was loaded: not saved, so that no number goes \
             into another curve (save again once the viewer has reloaded it)"
        ),
        Err(e) => bail!(
            "the file on disk no longer loads ({e}): not saved, so that no number goes into \
             another curve (fix the file, then save again)"
        ),
    }
    let mut changed = 0;
    // A velocity is 3 (H - P): a pixel's move of its handle H is three pixels' worth.
    let lists = [("points", "point", 1.0), ("velocities", "velocity", 3.0)];
    for (c, (before, after)) in base.curves.iter().zip(&scene.curves).enumerate() {
        for (key, what, per_px) in lists {
            let (was, now) = match key {
                "points" => (before.curve.points(), after.curve.points()),
                _ => (before.curve.velocities(), after.curve.velocities()),
            };
            if was == now {
                continue;
            }
            changed += edit_list(&mut doc, c, key, what, was, now, world_per_px * per_px)?;
        }
    }
    Ok((changed > 0).then(|| (doc.to_string(), changed)))
}

/// Writes the entries of `now` that differ from `was` into curve `c`'s array `key`.
fn edit_list(
    doc: &mut DocumentMut,
    c: usize,
    key: &str,
    what: &str,
    was: &[glam::Vec4],
    now: &[glam::Vec4],
    world_per_px: f64,
) -> Result<usize> {
    let mut changed = 0;
    let tables = doc
        .get_mut("curve")
        .and_then(|i| i.as_array_of_tables_mut())
        .ok_or_else(|| anyhow!("no [[curve]] tables"))?;
    let table = tables
        .get_mut(c)
        .ok_or_else(|| anyhow!("curve {c} is not in the file"))?;
    let points = table
        .get_mut(key)
        .and_then(|i| i.as_array_mut())
        .ok_or_else(|| anyhow!("curve {c}: no {key} array to write"))?;
    for (j, (a, b)) in was.iter().zip(now).enumerate() {
        if a == b {
            continue;
        }
        let point = points
            .get_mut(j)
            .and_then(|v| v.as_array_mut())
            .ok_or_else(|| anyhow!("curve {c}: {what} {j} is not an array"))?;
        for (k, (old, new)) in [(a.x, b.x), (a.y, b.y), (a.z, b.z), (a.w, b.w)]
            .into_iter()
            .enumerate()
        {
            if old == new {
                continue;
            }
            if k >= point.len() {
                bail!("curve {c}: {what} {j} has no component {k} to write");
            }
            point.replace(k, short_number(f64::from(new), world_per_px));
        }
        changed += 1;
    }
    Ok(changed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(short_number(2.000_000_1, 0.01).to_string(), "2");
        assert_eq!(short_number(2.4375, 0.1).to_string(), "2.44");
        assert_eq!(short_number(-0.5, 0.01).to_string(), "-0.5");
    }

    #[test]
    fn only_the_moved_number_changes() {
        let text = "# a comment\n[canvas]\nwidth = 800\nheight = 600\n\
view = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }\n\n\
[[curve]]\nkind = \"cubic\"   # the book's\npoints = [[1, 1], [2.0, 5], [6, 5], [7, 1]]\n";
        let base = Scene::parse(text, "t.toml").unwrap();
        let mut scene = base.clone();
        let hit = super::super::input::Hit::point(0, 1);
        scene.curves[0].curve =
            super::super::input::moved_curve(&base, hit, 2.5000001, 4.25).unwrap();
        let (out, n) = edit(text, &base, &scene, 0.01).unwrap().unwrap();
        assert_eq!(n, 1);
        assert_eq!(
            out,
            text.replace("[2.0, 5]", "[2.5, 4.25]"),
            "only that point's numbers"
        );
    }

    #[test]
    fn a_moved_handle_writes_its_velocity() {
        let text = "[canvas]\nwidth = 640\nheight = 360\n\
view = { left = 0.0, right = 16.0, bottom = 0.0, top = 9.0 }\n\
[[curve]]\nkind = \"hermite\"\npoints = [[1, 2], [5, 7], [10, 3]]\n\
velocities = [[6, 9], [9.0, 0], [6, -3]]  # dP/ds\n";
        let base = Scene::parse(text, "t.toml").unwrap();
        let mut scene = base.clone();
        let hit = super::super::input::Hit {
            curve: 0,
            point: 1,
            part: super::super::input::Part::Out,
        };
        scene.curves[0].curve =
            super::super::input::moved_curve(&base, hit, 9.0000001, 6.5).unwrap();
        let (out, n) = edit(text, &base, &scene, 0.025).unwrap().unwrap();
        assert_eq!(n, 1);
        assert_eq!(out, text.replace("[9.0, 0]", "[12, -1.5]"));
    }

    /// Save refuses when the text on disk is no longer the loaded scene (issue 32 item 3): a
    /// curve inserted above the dragged one, broken or not, would have taken its numbers.
    #[test]
    fn a_changed_file_is_not_saved_into() {
        let text = "[canvas]\nwidth = 800\nheight = 600\n\
                    [[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\n\
                    [[curve]]\nkind = \"line\"\npoints = [[2, 2], [3, 3]]\n";
        let base = Scene::parse(text, "t.toml").unwrap();
        let mut scene = base.clone();
        let mut pts = scene.curves[1].curve.points().to_vec();
        pts[1].x = 4.0;
        scene.curves[1].curve =
            vkcurves::Curve::new(vkcurves::CurveKind::Line, pts, vec![]).unwrap();
        // Unchanged on disk: the second curve's number moves.
        let (out, n) = edit(text, &base, &scene, 0.01).unwrap().unwrap();
        assert_eq!((n, out.contains("[4, 3]")), (1, true), "{out}");
        let above =
            |curve: &str| text.replacen("[[curve]]", &format!("[[curve]]\n{curve}\n[[curve]]"), 1);
        for changed in [
            above("kind = \"cubic\"\npoints = [[0, 0]]"),
            above("kind = \"line\"\npoints = [[5, 5], [6, 6]]"),
        ] {
            let e = edit(&changed, &base, &scene, 0.01).unwrap_err().to_string();
            assert!(e.contains("not saved"), "{e}");
        }
    }
}
