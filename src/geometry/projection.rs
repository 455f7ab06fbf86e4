//! The book's `ortho(left, right, bottom, top, near, far)` and its Vulkan form.
//!
//! OpenGL clip space has y up and depth -1..1; Vulkan's has y down and depth 0..1
//! (erratum 9). [`ortho_vk`] is the one place where the renderer converts: it maps the view's
//! top edge to the top row of the image, so world +y is up in every PNG.

use glam::{Mat4, Vec4};

/// The book's `ortho(left, right, bottom, top, near, far)` view volume, world +y up.
///
/// ```
/// # let scene = vkcurves::Scene::parse("[canvas]\nview = { left = -1.0, right = 1.0, bottom = -1.0, top = 1.0 }\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\n", "s.toml")?;
/// let v: vkcurves::View = scene.canvas.view;
/// assert_eq!((v.left, v.right), (-1.0, 1.0));
/// # Ok::<(), vkcurves::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// World x at the image's left edge.
    pub left: f32,
    /// World x at the right edge.
    pub right: f32,
    /// World y at the bottom edge.
    pub bottom: f32,
    /// World y at the top edge.
    pub top: f32,
    /// Distance to the near plane: eye z = -near maps to the nearest depth (as `glOrtho`).
    pub near: f32,
    /// Distance to the far plane: eye z = -far maps to the farthest depth.
    pub far: f32,
}

/// OpenGL's `glOrtho`, as the SuperBible's vmath `ortho` intends it: x and y to -1..1, eye
/// z = -near to -1 and z = -far to +1. The depth translation is `-(f + n) / (f - n)`; the
/// published vmath has `+(f + n) / (f - n)` (erratum 8), which only works when `n = -f`.
#[cfg(any(test, feature = "testing"))]
pub fn ortho_gl(v: &View) -> Mat4 {
    let (l, r, b, t, n, f) = (v.left, v.right, v.bottom, v.top, v.near, v.far);
    Mat4::from_cols(
        Vec4::new(2.0 / (r - l), 0.0, 0.0, 0.0),
        Vec4::new(0.0, 2.0 / (t - b), 0.0, 0.0),
        Vec4::new(0.0, 0.0, -2.0 / (f - n), 0.0),
        Vec4::new(
            -(r + l) / (r - l),
            -(t + b) / (t - b),
            -(f + n) / (f - n),
            1.0,
        ),
    )
}

/// Vulkan clip space from the same view volume: x left..right to -1..1, y top..bottom to
/// -1..1 (Vulkan's y points down the image), eye z = -near to depth 0 and -far to 1.
pub fn ortho_vk(v: &View) -> Mat4 {
    let (l, r, b, t, n, f) = (v.left, v.right, v.bottom, v.top, v.near, v.far);
    Mat4::from_cols(
        Vec4::new(2.0 / (r - l), 0.0, 0.0, 0.0),
        Vec4::new(0.0, -2.0 / (t - b), 0.0, 0.0),
        Vec4::new(0.0, 0.0, -1.0 / (f - n), 0.0),
        Vec4::new(-(r + l) / (r - l), (t + b) / (t - b), -n / (f - n), 1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    const VIEW: View = View {
        left: 1.0,
        right: 9.0,
        bottom: -2.0,
        top: 4.0,
        near: 0.5,
        far: 10.0,
    };

    fn apply(m: Mat4, x: f32, y: f32, z: f32) -> Vec3 {
        let c = m * Vec4::new(x, y, z, 1.0);
        c.truncate() / c.w
    }

    #[test]
    fn vulkan_corners_and_depth() {
        let m = ortho_vk(&VIEW);
        // Left/top lands on the image's top-left corner (NDC -1, -1 in Vulkan).
        assert!(apply(m, 1.0, 4.0, -0.5).abs_diff_eq(Vec3::new(-1.0, -1.0, 0.0), 1e-6));
        assert!(apply(m, 9.0, -2.0, -10.0).abs_diff_eq(Vec3::new(1.0, 1.0, 1.0), 1e-6));
        assert!(apply(m, 5.0, 1.0, -5.25).abs_diff_eq(Vec3::new(0.0, 0.0, 0.5), 1e-6));
    }

    #[test]
    fn opengl_ortho_has_the_fixed_depth_term() {
        let m = ortho_gl(&VIEW);
        assert!(apply(m, 1.0, -2.0, -0.5).abs_diff_eq(Vec3::new(-1.0, -1.0, -1.0), 1e-6));
        assert!(apply(m, 9.0, 4.0, -10.0).abs_diff_eq(Vec3::new(1.0, 1.0, 1.0), 1e-6));
        // The published vmath (erratum 8) misses: near does not map to -1 when n != -f.
        let book = crate::testing::book::vmath_ortho(&VIEW);
        assert!((apply(book, 1.0, -2.0, -0.5).z + 1.0).abs() > 0.5);
    }

    /// Vulkan's matrix is OpenGL's followed by the usual clip-space correction
    /// (flip y, depth z' = (z + 1) / 2).
    #[test]
    fn vulkan_is_corrected_opengl() {
        let correction = Mat4::from_cols(
            Vec4::new(1.0, 0.0, 0.0, 0.0),
            Vec4::new(0.0, -1.0, 0.0, 0.0),
            Vec4::new(0.0, 0.0, 0.5, 0.0),
            Vec4::new(0.0, 0.0, 0.5, 1.0),
        );
        assert!((correction * ortho_gl(&VIEW)).abs_diff_eq(ortho_vk(&VIEW), 1e-6));
    }
}
