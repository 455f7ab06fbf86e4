//! Writing evaluation results as CSV or as a NumPy `.npy` structured array.
//!
//! CSV numbers are in the shortest form that reads back as the same f32, exactly as Rust's
//! `{}` prints them (plain decimal, never an exponent): [`write_f32`] produces those bytes from
//! `ryu`'s shortest digits, several times faster than `fmt`.

use crate::gpu::eval::{EvalOutput, Samples};
use std::io::{self, Write};

/// Column names, shared by CSV and NPY.
const POSITION_COLUMNS: [&str; 7] = ["curve", "sample", "t", "x", "y", "z", "w"];
const DERIVATIVE_COLUMNS: [&str; 8] = ["dx", "dy", "dz", "dw", "ddx", "ddy", "ddz", "ddw"];

fn columns(output: EvalOutput) -> Vec<&'static str> {
    let mut c = POSITION_COLUMNS.to_vec();
    if output != EvalOutput::Positions {
        c.extend(DERIVATIVE_COLUMNS);
    }
    if output == EvalOutput::Curvature {
        c.push("kappa");
    }
    c
}

/// The f32 values each sample takes in `Samples::values`, and how many of them are columns
/// (curvature's vec4 holds kappa and three unused zeros).
fn floats(output: EvalOutput) -> (usize, usize) {
    let stride = output.stride() * 4;
    let used = match output {
        EvalOutput::Curvature => 13,
        _ => stride,
    };
    (stride, used)
}

/// Where [`write_f32`] appends: a vector, or `Row`, a fixed buffer whose length stays in
/// a register while a row is formatted (appending through a `&mut Vec` reloads and stores its
/// length for every byte, which cost more than the digits).
pub trait Text {
    /// Appends a byte.
    fn push(&mut self, b: u8);
    /// Appends bytes.
    fn extend_from_slice(&mut self, s: &[u8]);
}

impl Text for Vec<u8> {
    fn push(&mut self, b: u8) {
        Vec::push(self, b);
    }
    fn extend_from_slice(&mut self, s: &[u8]) {
        Vec::extend_from_slice(self, s);
    }
}

/// One CSV row: 15 columns of at most 48 bytes each fit.
struct Row {
    buf: [u8; 1024],
    len: usize,
}

impl Text for Row {
    fn push(&mut self, b: u8) {
        self.buf[self.len] = b;
        self.len += 1;
    }
    fn extend_from_slice(&mut self, s: &[u8]) {
        self.buf[self.len..self.len + s.len()].copy_from_slice(s);
        self.len += s.len();
    }
}

/// Appends `v` as Rust's `Display` for f32 would: shortest round-trip digits, plain decimal.
pub fn write_f32(out: &mut impl Text, v: f32) {
    if !v.is_finite() {
        out.extend_from_slice(if v.is_nan() {
            b"NaN"
        } else if v > 0.0 {
            b"inf"
        } else {
            b"-inf"
        });
        return;
    }
    // Whole numbers below 2^24 (w = 1, z = 0 and their derivatives, in most scenes) print
    // as integers; every such f32 is exact and Rust shows it without a point.
    if v.abs() < 16_777_216.0 && (v as i32) as f32 == v {
        if v.is_sign_negative() {
            out.push(b'-');
        }
        out.extend_from_slice(itoa::Buffer::new().format(v.abs() as u32).as_bytes());
        return;
    }
    let mut buf = ryu::Buffer::new();
    let s = buf.format_finite(v).as_bytes();
    // Fast path, most values: ryu wrote plain decimal ("12.5", "0.003", "120.0"). That is
    // Rust's form too, less the ".0" of integers, unless v is a tie (see below), which needs
    // the exponent of the last digit to equal v's lowest power of two plus one.
    if !s.contains(&b'e') {
        let text = s.strip_suffix(b".0").unwrap_or(s);
        let q = match text.iter().position(|&c| c == b'.') {
            Some(dot) => -((text.len() - dot - 1) as i32),
            None => text.iter().rev().take_while(|&&c| c == b'0').count() as i32,
        };
        if lowest_power_of_two(v) != Some(q - 1) {
            out.extend_from_slice(text);
            return;
        }
    }
    let (neg, s) = match s.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, s),
    };
    // ryu writes "d.ddd", "0.000ddd" or "d.ddde±x": collect the significant digits and the
    // position of the decimal point relative to them.
    let (mantissa, exp) = match s.iter().position(|&c| c == b'e') {
        Some(e) => (
            &s[..e],
            std::str::from_utf8(&s[e + 1..])
                .unwrap()
                .parse::<i32>()
                .unwrap(),
        ),
        None => (s, 0),
    };
    let mut digits = [0u8; 24];
    let mut n = 0;
    let mut point = mantissa.len() as i32;
    for (i, &c) in mantissa.iter().enumerate() {
        if c == b'.' {
            point = i as i32;
        } else {
            digits[n] = c;
            n += 1;
        }
    }
    // Strip leading zeros (moving the point) and trailing zeros.
    let mut start = 0;
    while start < n && digits[start] == b'0' {
        start += 1;
        point -= 1;
    }
    let mut end = n;
    while end > start && digits[end - 1] == b'0' {
        end -= 1;
    }
    if start == end {
        out.extend_from_slice(if neg { b"-0" } else { b"0" });
        return;
    }
    // Where two shortest forms are equally close (v is exactly halfway), ryu rounds the last
    // digit to even and Rust's `Display` rounds it up: follow Rust.
    if is_tie(v, &digits[start..end], point + exp) {
        let mut i = end;
        loop {
            if i == start {
                // 9.99 -> 10.0: a new leading digit.
                digits.copy_within(start..end, start + 1);
                digits[start] = b'1';
                end += 1;
                point += 1;
                break;
            }
            i -= 1;
            if digits[i] == b'9' {
                digits[i] = b'0';
            } else {
                digits[i] += 1;
                break;
            }
        }
        while end > start && digits[end - 1] == b'0' {
            end -= 1;
        }
    }
    let d = &digits[start..end];
    let point = point + exp;
    // Assembled on the stack and appended once: per-byte pushes cost more than the digits.
    // The longest form is 1e-45: "-0." and 44 zeros and one digit.
    let mut text = [b'0'; 64];
    let mut len = usize::from(neg);
    if neg {
        text[0] = b'-';
    }
    if point <= 0 {
        text[len + 1] = b'.';
        len += 2 + (-point) as usize;
        text[len..len + d.len()].copy_from_slice(d);
        len += d.len();
    } else if point as usize >= d.len() {
        text[len..len + d.len()].copy_from_slice(d);
        len += point as usize;
    } else {
        let p = point as usize;
        text[len..len + p].copy_from_slice(&d[..p]);
        text[len + p] = b'.';
        text[len + p + 1..len + d.len() + 1].copy_from_slice(&d[p..]);
        len += d.len() + 1;
    }
    out.extend_from_slice(&text[..len]);
}

/// e with |v| = m 2^e, m odd; None for zero.
fn lowest_power_of_two(v: f32) -> Option<i32> {
    let bits = v.abs().to_bits();
    let (m, e) = match bits >> 23 {
        0 => (bits & 0x7f_ffff, -149i32),
        x => (bits & 0x7f_ffff | 0x80_0000, x as i32 - 150),
    };
    (m != 0).then(|| e + m.trailing_zeros() as i32)
}

/// Whether |v| lies exactly halfway between the decimal `0.digits * 10^point` and the next one
/// up in the last digit, by exact integer arithmetic (D: the digits as an integer, q: the
/// exponent of the last digit).
fn is_tie(v: f32, digits: &[u8], point: i32) -> bool {
    let bits = v.abs().to_bits();
    let (m, e) = match bits >> 23 {
        0 => (u64::from(bits & 0x7f_ffff), -149i32),
        x => (u64::from(bits & 0x7f_ffff | 0x80_0000), x as i32 - 150),
    };
    if m == 0 {
        return false;
    }
    // v = m 2^e with m odd.
    let (m, e) = (m >> m.trailing_zeros(), e + m.trailing_zeros() as i32);
    let q = point - digits.len() as i32;
    // The midpoint is odd 10^q / 2 = odd 5^q 2^(q-1) (odd = 2D + 1): for q >= 0 it equals
    // m 2^e only if e = q - 1 and m = odd 5^q; for q < 0, odd / (2^(1-q) 5^(-q)), only if
    // e = q - 1 and m 5^(-q) = odd. Either way the exponents of 2 must match first, which
    // rules out almost every value without further arithmetic.
    if e != q - 1 {
        return false;
    }
    let d = digits
        .iter()
        .fold(0u64, |acc, &c| acc * 10 + u64::from(c - b'0'));
    let odd = 2 * d + 1;
    let pow5 = |n: i32| 5u64.checked_pow(n.unsigned_abs());
    if q >= 0 {
        pow5(q).and_then(|p| p.checked_mul(odd)) == Some(m)
    } else {
        pow5(q).and_then(|p| p.checked_mul(m)) == Some(odd)
    }
}

/// Writes `header`, then one row per sample through `row(buf, curve, sample, t, values)`
/// (`values`: x y z w, then the derivatives if evaluated), in 1 MiB writes.
fn write_rows(
    out: &mut impl Write,
    samples: &Samples<'_>,
    header: &[u8],
    mut row: impl FnMut(&mut Vec<u8>, u32, u32, f32, &[f32]),
) -> io::Result<()> {
    const CHUNK: usize = 1 << 20;
    let mut buf = Vec::with_capacity(CHUNK + 1024);
    buf.extend_from_slice(header);
    let (stride, used) = floats(samples.output());
    for c in 0..samples.curve_count() {
        let n = samples.sample_count(c);
        let values: &[f32] = bytemuck::cast_slice(samples.curve(c));
        for (i, v) in (0..n).zip(values.chunks_exact(stride)) {
            row(&mut buf, c as u32, i, samples.param(c, i), &v[..used]);
            if buf.len() >= CHUNK {
                out.write_all(&buf)?;
                buf.clear();
            }
        }
    }
    out.write_all(&buf)
}

/// Appends the CSV rows of samples `rows` of `curve`.
fn csv_rows(buf: &mut Vec<u8>, samples: &Samples<'_>, curve: usize, rows: std::ops::Range<u32>) {
    let (stride, used) = floats(samples.output());
    let values: &[f32] = bytemuck::cast_slice(samples.curve(curve));
    let mut int = itoa::Buffer::new();
    let c = int.format(curve).as_bytes().to_vec();
    let mut row = Row {
        buf: [0; 1024],
        len: 0,
    };
    for i in rows {
        row.len = 0;
        row.extend_from_slice(&c);
        row.push(b',');
        row.extend_from_slice(int.format(i).as_bytes());
        row.push(b',');
        write_f32(&mut row, samples.param(curve, i));
        let at = i as usize * stride;
        for &x in &values[at..at + used] {
            row.push(b',');
            write_f32(&mut row, x);
        }
        row.push(b'\n');
        buf.extend_from_slice(&row.buf[..row.len]);
    }
}

/// Writes `curve,sample,t,x,y,z,w[,dx..ddw[,kappa]]` with one row per sample (an undefined
/// curvature is written `NaN`). Rows are formatted in
/// blocks on every core and written in order.
pub fn write_csv(out: &mut impl Write, samples: &Samples<'_>) -> io::Result<()> {
    const BLOCK: u32 = 1 << 16;
    let header = columns(samples.output()).join(",") + "\n";
    out.write_all(header.as_bytes())?;
    // Blocks of about BLOCK rows: pieces of big curves, or runs of small ones.
    let mut blocks: Vec<Vec<(usize, std::ops::Range<u32>)>> = vec![Vec::new()];
    let mut rows_in_block = 0;
    for c in 0..samples.curve_count() {
        let n = samples.sample_count(c);
        let mut start = 0;
        while start < n {
            let take = (BLOCK - rows_in_block).min(n - start);
            blocks.last_mut().unwrap().push((c, start..start + take));
            start += take;
            rows_in_block += take;
            if rows_in_block == BLOCK {
                blocks.push(Vec::new());
                rows_in_block = 0;
            }
        }
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(8));
    let mut bufs = vec![Vec::new(); threads];
    for round in blocks.chunks(threads) {
        std::thread::scope(|scope| {
            for (buf, block) in bufs.iter_mut().zip(round) {
                scope.spawn(move || {
                    // A local vector: the threads' Vec headers share a cache line in `bufs`,
                    // and updating their lengths there made the threads slower than one.
                    let mut local = std::mem::take(buf);
                    local.clear();
                    for (c, rows) in block {
                        csv_rows(&mut local, samples, *c, rows.clone());
                    }
                    *buf = local;
                });
            }
        });
        for buf in &bufs[..round.len()] {
            out.write_all(buf)?;
        }
    }
    Ok(())
}

/// The `.npy` (format 1.0) header of a 1-D structured array of `rows` records with the
/// CSV's columns: `curve` and `sample` as `<u4`, the rest `<f4`.
fn npy_header(rows: u64, output: EvalOutput) -> Vec<u8> {
    let fields: Vec<String> = columns(output)
        .iter()
        .map(|&c| {
            let ty = if c == "curve" || c == "sample" {
                "<u4"
            } else {
                "<f4"
            };
            format!("('{c}', '{ty}')")
        })
        .collect();
    let mut dict = format!(
        "{{'descr': [{}], 'fortran_order': False, 'shape': ({rows},), }}",
        fields.join(", ")
    );
    // Magic (6) + version (2) + length (2) + dict + '\n' is padded to a multiple of 64.
    let unpadded = 10 + dict.len() + 1;
    dict.extend(std::iter::repeat(' ').take(unpadded.next_multiple_of(64) - unpadded));
    dict.push('\n');
    let mut h = b"\x93NUMPY\x01\x00".to_vec();
    h.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    h.extend_from_slice(dict.as_bytes());
    h
}

/// Writes a NumPy structured array (`numpy.load` reads it; `pandas.DataFrame(array)` makes
/// a table with the CSV's columns).
pub fn write_npy(out: &mut impl Write, samples: &Samples<'_>) -> io::Result<()> {
    let rows: u64 = (0..samples.curve_count())
        .map(|c| u64::from(samples.sample_count(c)))
        .sum();
    let header = npy_header(rows, samples.output());
    write_rows(out, samples, &header, |buf, c, i, t, values| {
        buf.extend_from_slice(&c.to_le_bytes());
        buf.extend_from_slice(&i.to_le_bytes());
        buf.extend_from_slice(&t.to_le_bytes());
        for &x in values {
            buf.extend_from_slice(&x.to_le_bytes());
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shown(v: f32) -> String {
        let mut b = Vec::new();
        write_f32(&mut b, v);
        String::from_utf8(b).unwrap()
    }

    /// Byte-identical to `format!("{v}")`: edge cases and a spread of random bit patterns.
    #[test]
    fn f32_matches_display() {
        let mut cases = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.5,
            100.0,
            1e7,
            1.5e-7,
            1e-45,
            f32::MIN_POSITIVE,
            f32::MAX,
            f32::MIN,
            f32::EPSILON,
            123456.79,
            f32::from_bits(0xca00_d289), // -2110626.25, a tie: round-half-even says .2, Rust .3
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
        ];
        // Values in everyday ranges, where the fast path runs, and eighths (ties are common).
        let mut rng = crate::geometry::cpu::testing::Rng::new(5);
        for _ in 0..200_000 {
            cases.push(rng.range(-2000.0, 2000.0) as f32);
            cases.push((rng.range(-1e6, 1e6) as f32).round() / 8.0);
        }
        // xorshift: 400,000 bit patterns over every exponent.
        let mut x = 0x9E37_79B9u32;
        for _ in 0..400_000 {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            cases.push(f32::from_bits(x));
        }
        for v in cases {
            assert_eq!(shown(v), format!("{v}"), "bits {:#010x}", v.to_bits());
        }
    }

    /// Rows come out in order and complete across the parallel blocks: many small curves,
    /// then one spanning several blocks, against a plain `fmt` writer.
    #[test]
    fn csv_rows_in_order_across_blocks() {
        use crate::geometry::cpu::testing::{random_curve, Rng};
        use std::fmt::Write as _;
        let mut rng = Rng::new(1);
        let curves: Vec<_> = (0..300)
            .map(|i| random_curve(&mut rng, crate::CurveKind::ALL[i % 6], 2))
            .collect();
        let mut batch: Vec<_> = curves.iter().map(|c| (c, 7)).collect();
        batch.push((&curves[0], 150_000));
        for d in [
            EvalOutput::Positions,
            EvalOutput::Derivatives,
            EvalOutput::Curvature,
        ] {
            let s = crate::gpu::eval::evaluate_cpu(&batch, d).unwrap();
            let mut want = columns(d).join(",") + "\n";
            for c in 0..s.curve_count() {
                let n = s.sample_count(c);
                for i in 0..n {
                    let e = s.get(c, i);
                    write!(
                        want,
                        "{c},{i},{}",
                        crate::geometry::cpu::curve::sample_param(i, n)
                    )
                    .unwrap();
                    let vs = match d {
                        EvalOutput::Positions => vec![e.p],
                        _ => vec![e.p, e.d1, e.d2],
                    };
                    for v in vs {
                        for x in v.to_array() {
                            write!(want, ",{x}").unwrap();
                        }
                    }
                    if let Some(k) = s.curvature(c, i) {
                        write!(want, ",{k}").unwrap();
                    }
                    want.push('\n');
                }
            }
            let mut got = Vec::new();
            write_csv(&mut got, &s).unwrap();
            assert!(got == want.as_bytes(), "{d:?}: CSV differs");
        }
    }

    #[test]
    fn npy_header_is_aligned_and_names_columns() {
        for d in [
            EvalOutput::Positions,
            EvalOutput::Derivatives,
            EvalOutput::Curvature,
        ] {
            let h = npy_header(12345, d);
            assert_eq!(h.len() % 64, 0);
            assert_eq!(&h[..8], b"\x93NUMPY\x01\x00");
            let text = std::str::from_utf8(&h[10..]).unwrap();
            assert!(text.ends_with('\n'));
            assert!(text.contains("('curve', '<u4'), ('sample', '<u4'), ('t', '<f4')"));
            assert!(text.contains("'shape': (12345,)"));
            assert_eq!(text.contains("('ddw', '<f4')"), d != EvalOutput::Positions);
            assert_eq!(
                text.contains("('kappa', '<f4')"),
                d == EvalOutput::Curvature
            );
        }
    }
}
