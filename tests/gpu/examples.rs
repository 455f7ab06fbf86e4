//! The Rust examples under `examples/` (built by `cargo test`), each run as a user would,
//! with validation on: they check their own results and exit non-zero on any mismatch or
//! validation message.

use std::path::PathBuf;
use std::process::Command;

/// `target/<profile>/examples/NAME`, beside this test binary's `deps/` directory.
fn example(name: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe
        .parent()
        .and_then(|d| d.parent())
        .unwrap()
        .join("examples");
    let path = dir.join(name);
    assert!(
        path.exists(),
        "{} is missing: cargo test builds the examples",
        path.display()
    );
    path
}

fn run(name: &str, args: &[&str]) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let out = Command::new(example(name))
        .args(args)
        .current_dir(tmp.path())
        .env("VKCURVES_VALIDATION", "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "example {name} failed ({}):\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

#[test]
fn eval_example_matches_the_cpu_reference() {
    let out = run("eval", &[]);
    assert!(out.contains("cubic:") && out.contains("hermite:"), "{out}");
    assert!(!out.contains("differs"), "{out}");
}

#[test]
fn render_example_writes_the_scene() {
    let tmp = tempfile::tempdir().unwrap();
    let png = tmp.path().join("spline.png");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/fig-4-16-spline.toml");
    let out = run("render", &[scene, png.to_str().unwrap()]);
    assert!(out.contains("640x360"), "{out}");
    // The same pixels as the golden reference of that scene.
    let (got, _) = vkcurves::io::read_png(&png).unwrap();
    let golden = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/golden/fig-4-16-spline.png"
    );
    let (want, _) = vkcurves::io::read_png(std::path::Path::new(golden)).unwrap();
    assert!(
        got == want,
        "render example differs from tests/golden/fig-4-16-spline.png"
    );
}

/// An ash program with its own instance, device, queue and image records vkcurves'
/// evaluation and drawing into its command buffer; the example checks the samples against
/// the CPU reference and the image against `Renderer::render`.
#[test]
fn embed_example_records_into_its_own_command_buffer() {
    let out = run("embed", &[]);
    assert!(out.trim_end().ends_with("ok"), "{out}");
    assert!(out.contains("equal the CPU reference"), "{out}");
}
