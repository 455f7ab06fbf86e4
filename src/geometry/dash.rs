//! Dash layout along arc length (beyond the book), with SVG's `stroke-dasharray` and
//! `stroke-dashoffset` semantics (SVG 1.1, 11.4): the pattern alternates on and off lengths
//! (an odd-length list is repeated, [`crate::scene`] does that), starting `offset` into the
//! pattern; a zero-length dash is still drawn (a dot, with round caps).

/// The on intervals `[s0, s1]` of `pattern` laid along a curve of length `length`, starting
/// `offset` into the pattern (negative offsets count back from its end), at most `max`
/// of them (a caller refuses more).
pub fn dash_intervals(length: f64, pattern: &[f32], offset: f32, max: usize) -> Vec<[f64; 2]> {
    let p: Vec<f64> = pattern.iter().map(|&v| f64::from(v)).collect();
    let period: f64 = p.iter().sum();
    if p.is_empty() || period.is_nan() || period <= 0.0 || !length.is_finite() {
        return vec![[0.0, length]];
    }
    // Where in the pattern the curve starts.
    let mut phase = f64::from(offset).rem_euclid(period);
    let mut j = 0;
    while phase >= p[j] && phase > 0.0 {
        phase -= p[j];
        j = (j + 1) % p.len();
    }
    let mut out = Vec::new();
    let mut s = 0.0;
    let mut left = p[j] - phase;
    loop {
        let end = (s + left).min(length);
        if j % 2 == 0 {
            if out.len() >= max {
                break;
            }
            out.push([s, end]);
        }
        if s + left >= length {
            break;
        }
        s += left;
        j = (j + 1) % p.len();
        left = p[j];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_semantics() {
        assert_eq!(
            dash_intervals(10.0, &[3.0, 2.0], 0.0, 100),
            vec![[0.0, 3.0], [5.0, 8.0]]
        );
        // Offset 4: starts 1 into the off part.
        assert_eq!(
            dash_intervals(10.0, &[3.0, 2.0], 4.0, 100),
            vec![[1.0, 4.0], [6.0, 9.0]]
        );
        // Negative offsets count back: -1 is 4 of a period of 5.
        assert_eq!(
            dash_intervals(10.0, &[3.0, 2.0], -1.0, 100),
            dash_intervals(10.0, &[3.0, 2.0], 4.0, 100)
        );
        // Zero-length dashes are dots; the last dash is cut at the end.
        assert_eq!(
            dash_intervals(5.0, &[0.0, 2.0], 0.0, 100),
            vec![[0.0, 0.0], [2.0, 2.0], [4.0, 4.0]]
        );
        assert_eq!(
            dash_intervals(4.0, &[3.0, 0.5], 0.0, 100),
            vec![[0.0, 3.0], [3.5, 4.0]]
        );
        // Bounded.
        assert_eq!(dash_intervals(1e9, &[1.0, 1.0], 0.0, 7).len(), 7);
    }
}
