//! Brute-force geometry for the tests of `offset`, `fit` and the SVG export: curves sampled
//! densely, and distances between point sets through a grid, independent of the code under
//! test.

use glam::DVec2;
use std::collections::HashMap;

/// `f` on `[a, b]` sampled until consecutive points are at most `spacing` apart: 1024
/// uniform steps (so a loop whose ends meet is not skipped), each bisected as needed (at
/// most 2^22 points).
pub fn dense(f: &dyn Fn(f64) -> DVec2, [a, b]: [f64; 2], spacing: f64) -> Vec<DVec2> {
    let mut out = vec![f(a)];
    for i in 1..=1024 {
        let t1 = a + (b - a) * f64::from(i) / 1024.0;
        let mut stack = vec![(t1, f(t1))];
        let mut at = (
            a + (b - a) * f64::from(i - 1) / 1024.0,
            *out.last().unwrap(),
        );
        while let Some(&(t, p)) = stack.last() {
            if p.distance(at.1) <= spacing || t - at.0 < 1e-15 || out.len() > 1 << 22 {
                out.push(p);
                at = (t, p);
                stack.pop();
            } else {
                let m = 0.5 * (at.0 + t);
                stack.push((m, f(m)));
            }
        }
    }
    out
}

/// Points in square cells of side `cell`, for nearest-point queries within a cell.
pub struct Grid {
    cell: f64,
    cells: HashMap<(i64, i64), Vec<DVec2>>,
}

impl Grid {
    /// The grid of `points`.
    pub fn new(points: &[DVec2], cell: f64) -> Grid {
        let mut cells: HashMap<(i64, i64), Vec<DVec2>> = HashMap::new();
        for &p in points {
            cells.entry(Self::key(p, cell)).or_default().push(p);
        }
        Grid { cell, cells }
    }

    fn key(p: DVec2, cell: f64) -> (i64, i64) {
        ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64)
    }

    /// The distance from `q` to the nearest point, exact when below the cell size; `cell`
    /// when none is that near.
    pub fn nearest(&self, q: DVec2) -> f64 {
        let (x, y) = Self::key(q, self.cell);
        let mut best = self.cell;
        for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(ps) = self.cells.get(&(x + dx, y + dy)) {
                    for p in ps {
                        best = best.min(p.distance(q));
                    }
                }
            }
        }
        best
    }
}

/// The largest distance from a point of `a` to the nearest point of `b` (capped at `cap`).
pub fn directed(a: &[DVec2], b: &[DVec2], cap: f64) -> f64 {
    let grid = Grid::new(b, cap);
    a.iter().map(|&p| grid.nearest(p)).fold(0.0, f64::max)
}

/// The Hausdorff distance between the point sets `a` and `b` (capped at `cap`).
pub fn hausdorff(a: &[DVec2], b: &[DVec2], cap: f64) -> f64 {
    directed(a, b, cap).max(directed(b, a, cap))
}
