//! CPU reference of the GLSL curve library: one module per include under `glsl/curves/`, with
//! the same function names and the same operation order, so that on a driver that evaluates
//! `mix` as `x * (1 - a) + y * a` without fusing (lavapipe does) the GPU result is bit-identical.
//!
//! Every curve function is generic over [`Vector`], so the same code runs in `f32` (the mirror
//! of the shader) and in `f64` (the accurate value that error bounds are measured against).
//!
//! The stage code has mirrors too: [`schedule`] (`glsl/schedule.glsl`, which sample each
//! `eval.comp` invocation evaluates) and [`stroke`] (`glsl/stroke.glsl`'s capsule expansion,
//! the quad corners of `stroke.vert`) and [`curvature`] (`glsl/curvature.glsl`, `eval.comp`'s
//! curvature output), in `f32` only.

pub mod arclength;
pub mod bezier;
pub mod bspline;
pub mod catmull_rom;
pub mod curvature;
pub mod curve;
pub mod fill;
pub mod hermite;
pub(crate) mod kind;

pub use kind::CurveInputs;
pub mod line;
pub mod path;
pub mod schedule;
pub mod spline;
pub mod stroke;
pub mod taper;

use glam::{DVec4, Vec4};
use std::ops::{Add, Mul, Sub};

/// Scalar of a [`Vector`]: `f32` or `f64`.
pub trait Scalar:
    Copy + PartialOrd + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self>
{
    /// `v as Self`, as GLSL `float(v)`.
    fn from_u32(v: u32) -> Self;
    /// `floor` then conversion to an index, like GLSL `int(floor(x))` for x >= 0.
    fn floor_index(self) -> u32;
    /// Clamped to [0, 1], as GLSL `clamp(x, 0.0, 1.0)`.
    fn clamp01(self) -> Self;
}

impl Scalar for f32 {
    fn from_u32(v: u32) -> Self {
        v as f32
    }
    fn floor_index(self) -> u32 {
        self.floor() as u32
    }
    fn clamp01(self) -> Self {
        self.clamp(0.0, 1.0)
    }
}

impl Scalar for f64 {
    fn from_u32(v: u32) -> Self {
        v as f64
    }
    fn floor_index(self) -> u32 {
        self.floor() as u32
    }
    fn clamp01(self) -> Self {
        self.clamp(0.0, 1.0)
    }
}

/// A point or vector of the curve library: GLSL `vec4`, here `Vec4` or `DVec4`.
pub trait Vector:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Self::S, Output = Self>
{
    /// The component type.
    type S: Scalar;
    /// GLSL `mix(self, other, t) = self * (1 - t) + other * t`.
    fn mix(self, other: Self, t: Self::S) -> Self;
    /// Component-wise division by a scalar, GLSL `v / s`.
    fn div(self, s: Self::S) -> Self;
    /// The zero vector, GLSL `vec4(0.0)`.
    fn zero() -> Self;
    /// The first three components (Catmull-Rom knot intervals travel as a vec4).
    fn xyz(self) -> [Self::S; 3];
}

impl Vector for Vec4 {
    type S = f32;
    fn mix(self, other: Self, t: f32) -> Self {
        self.lerp(other, t)
    }
    fn div(self, s: f32) -> Self {
        self / s
    }
    fn zero() -> Self {
        Vec4::ZERO
    }
    fn xyz(self) -> [f32; 3] {
        [self.x, self.y, self.z]
    }
}

impl Vector for DVec4 {
    type S = f64;
    fn mix(self, other: Self, t: f64) -> Self {
        self.lerp(other, t)
    }
    fn div(self, s: f64) -> Self {
        self / s
    }
    fn zero() -> Self {
        DVec4::ZERO
    }
    fn xyz(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
}

/// `n * v` for a small integer factor, written as in the GLSL (`3.0 * v`).
pub(crate) fn int_times<V: Vector>(n: u32, v: V) -> V {
    v * V::S::from_u32(n)
}

/// Helpers for seeded property tests (here and in `tests/`; feature `testing`).
#[cfg(any(test, feature = "testing"))]
pub mod testing {
    use glam::DVec4;

    /// Small deterministic generator (xorshift64*) for seeded property tests.
    pub struct Rng(u64);

    impl Rng {
        /// A generator whose sequence depends only on `seed`.
        pub fn new(seed: u64) -> Self {
            Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
        }
        /// The next 64 random bits.
        pub fn next_u64(&mut self) -> u64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
        }
        /// Uniform in [lo, hi).
        pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
        }
        /// A point with x, y, z uniform in [-10, 10) and w = 1.
        pub fn point(&mut self) -> DVec4 {
            DVec4::new(
                self.range(-10.0, 10.0),
                self.range(-10.0, 10.0),
                self.range(-10.0, 10.0),
                1.0,
            )
        }
        /// `n` points as [`Rng::point`] makes them.
        pub fn points(&mut self, n: usize) -> Vec<DVec4> {
            (0..n).map(|_| self.point()).collect()
        }
    }

    /// A random curve of `kind` with `segments` segments (splines) and coordinates in
    /// [-10, 10]; hermite velocities have w = 0.
    pub fn random_curve(rng: &mut Rng, kind: crate::CurveKind, segments: usize) -> crate::Curve {
        let n = kind.point_count(segments);
        let mut points: Vec<glam::Vec4> = rng.points(n).iter().map(|p| p.as_vec4()).collect();
        if kind == crate::CurveKind::Path {
            // One subpath: each segment starts where the previous one ends.
            for i in (4..n).step_by(4) {
                points[i] = points[i - 1];
            }
        }
        let velocities = if kind == crate::CurveKind::Hermite {
            (0..n)
                .map(|_| rng.point().as_vec4() * glam::Vec4::new(1.0, 1.0, 1.0, 0.0))
                .collect()
        } else {
            vec![]
        };
        crate::Curve::new(kind, points, velocities).expect("counts fit the kind")
    }

    /// Panics naming `what` unless every component of `a` and `b` is within `tol`.
    pub fn assert_close(a: DVec4, b: DVec4, tol: f64, what: &str) {
        let err = (a - b).abs().max_element();
        assert!(err <= tol, "{what}: {a} vs {b} (error {err:e} > {tol:e})");
    }
}
