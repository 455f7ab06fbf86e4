//! Scene curves made from a scene curve: cut into pieces (`vkcurves split`) and offset
//! (`vkcurves offset`). The geometry is [`Curve::split_at`](crate::geometry::split) and
//! [`offset`](crate::geometry::offset); here each new curve keeps what the scene says of the
//! original: a piece its stretch of a width profile and the dash pattern where the original
//! has it there (its `dash_offset` advanced by the length before it); an offset the pattern
//! and the profile along its own length.

use super::{Canvas, SceneCurve};
use crate::geometry::cpu::arclength::ArcLength;
use crate::geometry::offset::OffsetError;
use crate::geometry::split::SplitError;

impl Canvas {
    /// Output pixels per world unit along x, y (z: none) at `scale`: the metric dashes are
    /// measured in.
    pub fn pixel_metric(&self, scale: f32) -> glam::DVec3 {
        let v = &self.view;
        let px = self.viewport(scale);
        glam::DVec3::new(
            f64::from(px.x) / (f64::from(v.right) - f64::from(v.left)),
            f64::from(px.y) / (f64::from(v.top) - f64::from(v.bottom)),
            0.0,
        )
        .abs()
    }
}

impl SceneCurve {
    /// The curve cut at the global parameters `cuts` (see
    /// [`Curve::split_at`](crate::Curve::split_at)), each piece a scene curve of its own
    /// with the original's colour, samples and pattern, and:
    ///
    /// * a width profile's stretch as stops along the piece
    ///   ([`WidthProfile::restricted`](crate::geometry::width::WidthProfile::restricted));
    /// * a dash pattern continued where the original has it: each piece's `dash_offset` is
    ///   the original's plus the arc length (output pixels at scale 1, as dashes measure it)
    ///   from the start of the subpath its start lies in, reduced modulo the period. So the
    ///   pieces draw the original's dashes. A dash pattern restarts at every subpath of a
    ///   path, and a piece has one offset: where a piece starts inside a subpath and holds
    ///   later subpaths too, those start at the piece's offset, not the original's
    ///   ([`SceneCurve::split_restarts_dashes`] says whether that happens).
    pub fn split_at(&self, canvas: &Canvas, cuts: &[f64]) -> Result<Vec<SceneCurve>, SplitError> {
        let pieces = self.curve.split_at(cuts)?;
        let measured = self.profile.as_ref().map(|_| self.measure(canvas, 1.0));
        Ok(pieces
            .into_iter()
            .map(|p| {
                let ends = [p.knots[0], *p.knots.last().expect("two knots at least")];
                let profile = self
                    .profile
                    .as_ref()
                    .zip(measured.as_ref())
                    .map(|(w, (arc, weld_s))| w.restricted(arc, weld_s, ends));
                SceneCurve {
                    curve: p.curve,
                    width: profile.as_ref().map_or(self.width, |w| w.max_width()),
                    profile,
                    dash_offset: self.dash_offset_at(canvas, ends[0]),
                    // A piece filled on its own would close a region of its own: strokes only.
                    fill: None,
                    stroked: true,
                    ..self.clone()
                }
            })
            .collect())
    }

    /// The offset of the curve at `distance` world units within `tolerance` world units
    /// ([`offset`](crate::geometry::offset::offset)), as a scene curve: the original's colour,
    /// dash pattern and offset (laid along the offset curve's own length, as SVG dashes a
    /// path), and its width profile as stops along the offset's own length (a per-weld list
    /// becomes stops at the welds' shares of the original's length: the offset's cubics are
    /// not the original's segments). Its samples are the canvas default.
    pub fn offset(
        &self,
        canvas: &Canvas,
        distance: f64,
        tolerance: f64,
    ) -> Result<SceneCurve, OffsetError> {
        let curve = crate::geometry::offset::offset(&self.curve, distance, tolerance)?;
        let profile = self.profile.as_ref().map(|w| {
            let (arc, weld_s) = self.measure(canvas, 1.0);
            w.restricted(&arc, &weld_s, [0.0, 1.0])
        });
        Ok(SceneCurve {
            curve,
            color: self.color,
            width: self.width,
            profile,
            samples: canvas.samples,
            show_control: false,
            param: Default::default(),
            dash: self.dash.clone(),
            dash_offset: self.dash_offset,
            stroked: true,
            fill: None,
        })
    }

    /// Whether cutting at `cuts` leaves a piece that starts inside a subpath and holds later
    /// subpaths as well, whose dashes then start at that piece's offset ([`SceneCurve::split_at`]).
    pub fn split_restarts_dashes(&self, cuts: &[f64]) -> bool {
        if self.dash.is_empty() {
            return false;
        }
        let k = f64::from(self.curve.segments());
        let starts: Vec<f64> = self
            .curve
            .subpaths()
            .iter()
            .map(|&a| f64::from(a))
            .collect();
        let ends = cuts.iter().copied().chain(std::iter::once(1.0));
        std::iter::once(0.0)
            .chain(cuts.iter().copied())
            .zip(ends)
            .any(|(t0, t1)| {
                let (f0, f1) = (t0 * k, t1 * k);
                !starts.contains(&f0) && starts.iter().any(|&a| a > f0 && a < f1)
            })
    }

    /// The dash offset of a piece starting at the original's global `t`: the original's
    /// plus the length, in output pixels at scale 1, from the start of the subpath `t` lies
    /// in, modulo the period.
    fn dash_offset_at(&self, canvas: &Canvas, t: f64) -> f32 {
        let period: f64 = self.dash.iter().map(|&d| f64::from(d)).sum();
        if self.dash.is_empty() || !(period > 0.0 && period.is_finite()) || t <= 0.0 {
            return self.dash_offset;
        }
        let k = f64::from(self.curve.segments());
        let starts = self.curve.subpaths();
        let f = t * k;
        let j = starts.partition_point(|&a| f64::from(a) <= f).max(1) - 1;
        let a = f64::from(starts[j]);
        let b = starts.get(j + 1).map_or(k, |&b| f64::from(b));
        let part = &self.curve.subpath_curves()[j];
        let within = ((f - a) / (b - a)).clamp(0.0, 1.0);
        let before = ArcLength::in_space(part.as_ref(), canvas.pixel_metric(1.0)).length_at(within);
        ((f64::from(self.dash_offset) + before).rem_euclid(period)) as f32
    }
}

#[cfg(test)]
mod tests {
    use crate::geometry::cpu::arclength::ArcLength;
    use crate::geometry::dash::dash_intervals;
    use crate::Scene;

    /// The on intervals (output pixels from the curve's start, scale 1) a dashed `curve` of
    /// `scene` draws along its one subpath, clipped to `[from, to]`, slivers under 1e-3 px
    /// left out (where a cut falls next to a dash's end).
    fn intervals(scene: &Scene, c: &crate::SceneCurve, offset: f32, shift: f64) -> Vec<[f64; 2]> {
        let len = ArcLength::in_space(&c.curve, scene.canvas.pixel_metric(1.0)).total();
        dash_intervals(len, &c.dash, offset, 100_000)
            .into_iter()
            .map(|[a, b]| [a + shift, b + shift])
            .filter(|[a, b]| b - a > 1e-3)
            .collect()
    }

    /// Issue 32 item 8: each piece of a split dashed curve continues the original's pattern:
    /// its dashes, placed from its own `dash_offset` along its own length, are the original's
    /// dashes over its stretch (within 1e-3 px). A cubic, a spline and a path cut inside its
    /// second subpath; the negative control (the original offset on every piece, as before)
    /// moves the dashes after each cut.
    #[test]
    fn split_pieces_continue_the_dashes() {
        let head = "[canvas]\nwidth = 400\nheight = 300\nview = { left = 0.0, right = 4.0, bottom = 0.0, top = 3.0 }\n[[curve]]\n";
        let cases = [
            ("kind = \"cubic\"\npoints = [[0,0],[1,3],[3,3],[4,0]]\ndash = [60, 5]\ndash_offset = 7\n", vec![0.3, 0.55]),
            ("kind = \"bezier-spline\"\npoints = [[0,0],[1,2],[2,2],[2.5,1],[3,0],[4,1],[3.5,2.5]]\ndash = [13, 4, 2, 4]\n", vec![0.2, 0.5, 0.9]),
            ("kind = \"path\"\nd = \"M 0.2 0.2 L 1 1 M 1 0.5 C 2 3 3 0 3.8 2.8\"\ndash = [21, 9]\ndash_offset = -3\n", vec![0.75]),
        ];
        for (body, cuts) in cases {
            let scene = Scene::parse(&format!("{head}{body}"), "s.toml").unwrap();
            let c = &scene.curves[0];
            let pieces = c.split_at(&scene.canvas, &cuts).unwrap();
            assert!(!c.split_restarts_dashes(&cuts));
            let parts = c.curve.subpath_curves();
            let last = parts.last().unwrap();
            // Along the subpath the cuts are in (the last), from its start.
            let k = f64::from(c.curve.segments());
            let a = f64::from(*c.curve.subpaths().last().unwrap());
            let local = |t: f64| (t * k - a) / (k - a);
            let arc = ArcLength::in_space(last.as_ref(), scene.canvas.pixel_metric(1.0));
            let whole = {
                let sc = crate::SceneCurve {
                    curve: last.clone().into_owned(),
                    ..c.clone()
                };
                intervals(&scene, &sc, c.dash_offset, 0.0)
            };
            let bounds: Vec<f64> = std::iter::once(a / k)
                .chain(cuts.iter().copied())
                .chain([1.0])
                .collect();
            let mut moved = 0;
            for (i, p) in pieces.iter().enumerate() {
                let (t0, t1) = (bounds[i], bounds[i + 1]);
                if t0 < a / k {
                    continue; // a whole earlier subpath (the path's first)
                }
                let (l0, l1) = (arc.length_at(local(t0)), arc.length_at(local(t1)));
                let piece_part = p
                    .curve
                    .subpath_curves()
                    .last()
                    .unwrap()
                    .clone()
                    .into_owned();
                let piece = crate::SceneCurve {
                    curve: piece_part,
                    ..p.clone()
                };
                let got = intervals(&scene, &piece, p.dash_offset, l0);
                let want: Vec<[f64; 2]> = whole
                    .iter()
                    .map(|&[x, y]| [x.max(l0), y.min(l1)])
                    .filter(|[x, y]| y - x > 1e-3)
                    .collect();
                assert_eq!(
                    got.len(),
                    want.len(),
                    "{body} piece {i}: {got:?} vs {want:?}"
                );
                for (g, w) in got.iter().zip(&want) {
                    assert!(
                        (g[0] - w[0]).abs() < 1e-3 && (g[1] - w[1]).abs() < 1e-3,
                        "{body} piece {i}: {g:?} vs {w:?}"
                    );
                }
                // The negative control: the original offset on this piece.
                let old = intervals(&scene, &piece, c.dash_offset, l0);
                let same = old.len() == want.len()
                    && old
                        .iter()
                        .zip(&want)
                        .all(|(g, w)| (g[0] - w[0]).abs() < 1e-3 && (g[1] - w[1]).abs() < 1e-3);
                moved += usize::from(!same);
            }
            assert!(moved >= cuts.len(), "{body}: {moved}");
        }
        // A path piece that starts inside a subpath and holds the next: said.
        let scene = Scene::parse(
            &format!("{head}kind = \"path\"\nd = \"M 0 0 L 1 1 M 1 0 L 2 2\"\ndash = [5, 5]\n"),
            "s.toml",
        )
        .unwrap();
        assert!(scene.curves[0].split_restarts_dashes(&[0.25]));
        assert!(!scene.curves[0].split_restarts_dashes(&[0.5]));
    }

    /// Issue 32 item 8: `offset` carries the dash pattern and the width profile (it dropped
    /// the dash and wrote the profile's widest as a constant width): per-weld widths become
    /// stops at the welds' shares of the length, with the same widths.
    #[test]
    fn offsets_carry_dashes_and_profiles() {
        let scene = Scene::parse(
            "[canvas]\nwidth = 400\nheight = 300\nview = { left = 0.0, right = 4.0, bottom = 0.0, top = 3.0 }\n\
             [[curve]]\nkind = \"bezier-spline\"\npoints = [[0,0],[1,2],[2,2],[2.5,1],[3,0],[4,1],[3.5,2.5]]\n\
             width = [2, 9, 4]\nwidth_interp = \"smooth\"\ndash = [13, 4]\ndash_offset = 3\n",
            "s.toml",
        )
        .unwrap();
        let c = &scene.curves[0];
        let o = c.offset(&scene.canvas, 0.1, 1e-3).unwrap();
        assert_eq!((o.dash.as_slice(), o.dash_offset), (&[13.0, 4.0][..], 3.0));
        let p = o.profile.as_ref().expect("a profile");
        assert_eq!(p.interp, crate::geometry::width::WidthInterp::Smooth);
        let crate::geometry::width::WidthStops::Stops(st) = &p.stops else {
            panic!("{p:?}")
        };
        let widths: Vec<f32> = st.iter().map(|s| s[1]).collect();
        assert_eq!(widths, vec![2.0, 9.0, 4.0]);
        let (_, weld_s) = c.measure(&scene.canvas, 1.0);
        for (s, w) in st.iter().zip(&weld_s) {
            assert!((f64::from(s[0]) - w).abs() < 1e-6, "{st:?} vs {weld_s:?}");
        }
        assert_eq!(o.width, c.width);
    }
}
