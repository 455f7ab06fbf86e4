//! Issue 32 item 1: on a full disk every output kind fails with the write's error and a
//! non-zero exit, leaves the file it would replace as it was and leaves no temporary file.
//!
//! The disk is a real small filesystem: a 256 KiB tmpfs mounted for the test (this needs
//! root or CAP_SYS_ADMIN), filled to leave half of what each output needs, so the write
//! fails in the middle of the file. Where mounting is not permitted the test says so on
//! stderr and runs each command under a file size limit instead (RLIMIT_FSIZE, a failing
//! writer of the kernel's), which still fails every write past half the output's size.

use crate::cli::{stderr, stdout};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Where outputs go: a mounted tmpfs, or (not permitted) a plain directory whose commands
/// run under a file size limit.
struct Disk {
    dir: tempfile::TempDir,
    mounted: bool,
}

const TMPFS_BYTES: u64 = 256 * 1024;
const PAGE: u64 = 4096;

impl Disk {
    fn new() -> Disk {
        let dir = tempfile::tempdir().unwrap();
        let mounted = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={TMPFS_BYTES}")])
            .arg("tmpfs")
            .arg(dir.path())
            .stderr(std::process::Stdio::piped())
            .output();
        let mounted = match mounted {
            Ok(o) if o.status.success() => true,
            Ok(o) => {
                eprintln!(
                    "full_disk: mounting a tmpfs is not permitted here ({}): testing under a \
                     file size limit (RLIMIT_FSIZE) instead of a full filesystem",
                    String::from_utf8_lossy(&o.stderr).trim()
                );
                false
            }
            Err(e) => {
                eprintln!(
                    "full_disk: no mount command ({e}): testing under a file size limit \
                     (RLIMIT_FSIZE) instead of a full filesystem"
                );
                false
            }
        };
        Disk { dir, mounted }
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    /// Empties the disk.
    fn clear(&self) {
        for e in std::fs::read_dir(self.path()).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                std::fs::remove_dir_all(p).unwrap();
            } else {
                std::fs::remove_file(p).unwrap();
            }
        }
    }

    /// Fills the tmpfs (a file `filler`) until `free` bytes are left (whole pages).
    fn leave_free(&self, free: u64) {
        let filler = self.path().join("filler");
        let mut f = std::fs::File::create(&filler).unwrap();
        let page = vec![0u8; PAGE as usize];
        loop {
            match f.write(&page) {
                Ok(0) => break,
                Ok(_) => {}
                Err(e) if e.raw_os_error() == Some(28) => break, // ENOSPC
                Err(e) => panic!("filling the tmpfs: {e}"),
            }
        }
        let len = f.metadata().unwrap().len();
        f.set_len(len.saturating_sub(free)).unwrap();
    }

    /// Runs vkcurves with `free` bytes left for its outputs.
    fn run(&self, args: &[String], free: u64) -> Output {
        let mut command = if self.mounted {
            self.leave_free(free);
            Command::new(env!("CARGO_BIN_EXE_vkcurves"))
        } else {
            // POSIX ulimit -f counts 512-byte blocks; an ignored SIGXFSZ makes a write past
            // it fail with EFBIG instead of killing the process.
            let mut c = Command::new("sh");
            c.arg("-c")
                .arg(format!(
                    "trap '' XFSZ; ulimit -f {}; exec \"$0\" \"$@\"",
                    free / 512
                ))
                .arg(env!("CARGO_BIN_EXE_vkcurves"));
            c
        };
        command
            .args(args)
            .env("VKCURVES_VALIDATION", "1")
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("run vkcurves")
    }

    /// What the failed write says.
    fn full_message(&self) -> &'static str {
        if self.mounted {
            "No space left on device"
        } else {
            "File too large"
        }
    }
}

impl Drop for Disk {
    fn drop(&mut self) {
        if self.mounted {
            let _ = Command::new("umount").arg(self.dir.path()).status();
        }
    }
}

/// Every file under `dir` (relative names) and its bytes.
fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_path_buf();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out.remove(Path::new("filler"));
    out
}

/// Whether `bytes` of `name` are a whole output: the roomy run's bytes, or for reports (which
/// hold paths and times) a document that parses to its end.
fn whole(name: &Path, bytes: &[u8], roomy: Option<&Vec<u8>>) -> bool {
    let text = || std::str::from_utf8(bytes).unwrap_or("");
    roomy.is_some_and(|r| r == bytes)
        || match name.extension().and_then(|e| e.to_str()) {
            Some("json") => serde_json::from_slice::<serde_json::Value>(bytes).is_ok(),
            Some("xml") => roxmltree::Document::parse(text()).is_ok(),
            _ => false,
        }
}

/// One output kind: the command (`{D}` is the output directory, `{I}` the inputs'), the
/// files that are there before it runs (the old outputs) and the exit code of the roomy run.
struct Kind {
    name: &'static str,
    args: &'static str,
    old: &'static [&'static str],
    ok_code: i32,
}

const KINDS: &[Kind] = &[
    Kind {
        name: "render PNG",
        args: "render scenes/all-kinds.toml -o {D}/keep.png",
        old: &["keep.png"],
        ok_code: 0,
    },
    Kind {
        name: "render --msaa 4",
        args: "render scenes/all-kinds.toml --msaa 4 -o {D}/keep.png",
        old: &["keep.png"],
        ok_code: 0,
    },
    Kind {
        name: "render --eval-stage vertex",
        args: "render scenes/all-kinds.toml --eval-stage vertex -o {D}/keep.png",
        old: &["keep.png"],
        ok_code: 0,
    },
    Kind {
        name: "render --at",
        args: "render scenes/fig-4-15-cubic.toml --at 0.5 --construction -o {D}/keep.png",
        old: &["keep.png"],
        ok_code: 0,
    },
    Kind {
        name: "render --out-dir",
        args: "render scenes/all-kinds.toml --out-dir {D}",
        old: &["all-kinds.png"],
        ok_code: 0,
    },
    Kind {
        name: "render --out-dir, two scenes",
        args: "render scenes/all-kinds.toml scenes/dashes.toml --out-dir {D}",
        old: &["all-kinds.png", "dashes.png"],
        ok_code: 0,
    },
    Kind {
        name: "render a case file",
        args: "render tests/golden/kind-line.toml -o {D}/keep.png",
        old: &["keep.png"],
        ok_code: 0,
    },
    Kind {
        name: "render SVG",
        args: "render scenes/all-kinds.toml -o {D}/keep.svg",
        old: &["keep.svg"],
        ok_code: 0,
    },
    Kind {
        name: "animate APNG",
        args: "animate scenes/fig-4-15-cubic.toml --frames 4 --scale 0.5 -o {D}/keep.png",
        old: &["keep.png"],
        ok_code: 0,
    },
    Kind {
        name: "animate GIF",
        args: "animate scenes/fig-4-15-cubic.toml --frames 4 --scale 0.5 -o {D}/keep.gif",
        old: &["keep.gif"],
        ok_code: 0,
    },
    Kind {
        name: "eval CSV",
        args: "eval scenes/all-kinds.toml -o {D}/keep.csv",
        old: &["keep.csv"],
        ok_code: 0,
    },
    Kind {
        name: "eval NPY",
        args: "eval scenes/all-kinds.toml -o {D}/keep.npy",
        old: &["keep.npy"],
        ok_code: 0,
    },
    Kind {
        name: "split TOML",
        args: "split scenes/fig-4-16-spline.toml --at 0.25,0.5 -o {D}/keep.toml",
        old: &["keep.toml"],
        ok_code: 0,
    },
    Kind {
        name: "offset TOML",
        args: "offset scenes/fig-4-15-cubic.toml --distance 0.5 -o {D}/keep.toml",
        old: &["keep.toml"],
        ok_code: 0,
    },
    Kind {
        name: "fit TOML",
        args: "fit {I}/points.csv -o {D}/keep.toml",
        old: &["keep.toml"],
        ok_code: 0,
    },
    Kind {
        name: "compare --diff",
        args: "compare {I}/suite/c.png {I}/other.png --diff {D}/keep.png",
        old: &["keep.png"],
        ok_code: 1,
    },
    Kind {
        name: "test failure images",
        args: "test {I}/suite --out {D}",
        old: &[],
        ok_code: 1,
    },
    Kind {
        name: "test --junit --json --html",
        args: "test {I}/suite --out {I}/failures --junit {D}/keep.xml --json {D}/keep.json \
               --html {D}/keep.html",
        old: &["keep.xml", "keep.json", "keep.html"],
        ok_code: 1,
    },
];

/// The inputs: points to fit, and a suite of one case whose reference differs from its
/// render (a failing run writes failure images).
fn inputs(dir: &Path) {
    let points: String = (0..200)
        .map(|i| {
            let t = f64::from(i) / 199.0;
            format!("{},{}\n", 10.0 * t, (6.0 * t).sin())
        })
        .collect();
    std::fs::write(dir.join("points.csv"), points).unwrap();
    let suite = dir.join("suite");
    std::fs::create_dir(&suite).unwrap();
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/all-kinds.toml"),
        suite.join("c.toml"),
    )
    .unwrap();
    let scene = vkcurves::Scene::load(&suite.join("c.toml")).unwrap();
    let (w, h) = (scene.canvas.width, scene.canvas.height);
    let blank = image::RgbaImage::from_pixel(w, h, image::Rgba([255, 255, 255, 255]));
    vkcurves::io::write_png_atomic(&suite.join("c.png"), &blank, &[], Default::default()).unwrap();
    let grey = image::RgbaImage::from_pixel(w, h, image::Rgba([90, 90, 90, 255]));
    vkcurves::io::write_png_atomic(&dir.join("other.png"), &grey, &[], Default::default()).unwrap();
}

/// Every output kind, with half its bytes free: a non-zero exit that names the full disk,
/// the old files as they were, no temporary file; any file a multi-file command did write is
/// whole (equal to the roomy run's). With room for it, each kind writes (the control).
#[test]
fn a_full_disk_fails_every_output_and_keeps_the_old_files() {
    let disk = Disk::new();
    let input = tempfile::tempdir().unwrap();
    inputs(input.path());
    let roomy = tempfile::tempdir().unwrap();
    let mut wrong = Vec::new();
    for kind in KINDS {
        let args = |d: &Path| -> Vec<String> {
            kind.args
                .replace("{D}", d.to_str().unwrap())
                .replace("{I}", input.path().to_str().unwrap())
                .split_whitespace()
                .map(String::from)
                .collect()
        };
        let old = |d: &Path| {
            for name in kind.old {
                std::fs::write(d.join(name), format!("the old {name}")).unwrap();
            }
        };
        // The control: with room, the command writes its outputs; their size sets the free
        // space below.
        for e in std::fs::read_dir(roomy.path()).unwrap() {
            std::fs::remove_file(e.unwrap().path()).unwrap();
        }
        old(roomy.path());
        let o = crate::cli::vkcurves(
            &args(roomy.path())
                .iter()
                .map(|s| s.as_str())
                .collect::<Vec<_>>(),
        );
        assert_eq!(
            o.status.code(),
            Some(kind.ok_code),
            "{}: {}",
            kind.name,
            stderr(&o)
        );
        let written = files(roomy.path());
        let bytes: u64 = written.values().map(|b| b.len() as u64).sum();
        assert!(
            kind.old
                .iter()
                .all(|n| !written[Path::new(n)].starts_with(b"the old")),
            "{}: the control did not replace the old files",
            kind.name
        );
        // Half of that free, in whole pages (less than a page: none).
        let free = (bytes / 2).min(TMPFS_BYTES - 16 * PAGE) / PAGE * PAGE;
        disk.clear();
        old(disk.path());
        let before = files(disk.path());
        let o = disk.run(&args(disk.path()), free);
        let said = format!("{}{}", stdout(&o), stderr(&o));
        let after = files(disk.path());
        let mut bad = Vec::new();
        if o.status.success() {
            bad.push("exit 0".to_string());
        }
        if !said.contains(disk.full_message()) {
            bad.push(format!("no {:?} in the output", disk.full_message()));
        }
        for (name, bytes) in &after {
            if before.get(name) != Some(bytes) && !whole(name, bytes, written.get(name)) {
                bad.push(format!(
                    "{} is neither the old file nor whole ({} bytes)",
                    name.display(),
                    bytes.len()
                ));
            }
        }
        for name in before.keys() {
            if !after.contains_key(name) {
                bad.push(format!("{} was removed", name.display()));
            }
        }
        if !bad.is_empty() {
            wrong.push(format!(
                "{} ({bytes} bytes, {free} free): {}; it said: {}",
                kind.name,
                bad.join(", "),
                said.trim()
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
