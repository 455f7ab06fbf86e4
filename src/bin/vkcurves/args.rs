//! The command line's arguments (clap): commands, flags and their parsers.

use crate::flags::{FrameFlags, ShowFlags};
use anyhow::Result;
use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use vkcurves::compare::{Budget, Threshold};
use vkcurves::limits::DEFAULT_MAX_SAMPLES;
use vkcurves::suite;
use vkcurves::ContextOptions;

#[derive(Parser)]
#[command(
    name = "vkcurves",
    version,
    about = "The OpenGL SuperBible's curves (ch. 4) evaluated and drawn on Vulkan",
    long_about = "vkcurves runs the curve functions of the OpenGL SuperBible, chapter 4 \
(linear interpolation with mix, quadratic, cubic and \"quintic\" Bezier curves, the ten-point \
cubic Bezier spline and the cubic Hermite spline), and beyond it Catmull-Rom splines, uniform \
cubic B-splines and SVG path data, as GLSL on Vulkan: in a compute shader \
(`eval`, and `render` by default, whose strokes a compute tile rasterizer draws) or in the \
vertex shader of the stroke renderer (`render --eval-stage vertex`).\n\n\
Scenes are TOML files (scenes/*.toml; README):\n\n  \
[canvas]\n  width = 800\n  height = 600\n  background = \"#ffffff\"\n  \
view = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }   # the book's ortho(); +y up\n  \
#   (or \"auto\", the default: the curves' tight box with a margin)\n  \
samples = \"auto\"        # or a count; auto keeps the polyline within tolerance\n  tolerance = 0.1       # output pixels\n\n  [[curve]]\n  \
kind = \"cubic\"     # line | quadratic | cubic | quintic (quartic) | bezier-spline | hermite\n  \
#                  | catmull-rom | bspline | path\n  \
points = [[1, 1], [2, 5], [6, 5], [7, 1]]   # 2, 3, 4, 5, 3k+1, k+1 welds, or k+3 (bspline)\n  \
velocities = []    # hermite: one dP/ds per weld\n  \
alpha = 0.5        # catmull-rom: 0 uniform, 0.5 centripetal, 1 chordal\n  \
d = \"M 1 1 C 2 5, 6 5, 7 1\"   # path (instead of points): SVG path data, no arcs\n  \
color = \"#1f77b4\"\n  width = 4.0        # pixels\n  show_control = true\n  \
dash = [12, 6]     # on, off, ... output pixels along the arc length; dash_offset = 0\n  \
param = \"uniform\"  # or \"arclength\": where `eval` places samples\n\n  \
[animation]        # optional: animate's defaults (frames, fps, construction, ghost, constant_speed)\n\n\
Environment:\n  VKCURVES_DEVICE      device index or name part (as `vkcurves info` lists)\n  \
VKCURVES_VALIDATION  1/true/yes/on = enable the Khronos validation layer, report its \
messages (objects left at exit too) and fail on any\n  \
VK_DRIVER_FILES      pick a Vulkan driver, e.g. /usr/share/vulkan/icd.d/lvp_icd.x86_64.json",
    after_help = "Examples:\n  vkcurves render scenes/all-kinds.toml -o all-kinds.png\n  \
vkcurves render scenes/fig-4-16-spline.toml -o spline.png --control-polygon --scale 2\n  \
vkcurves animate scenes/fig-4-15-cubic.toml -o cubic.png --construction\n  \
vkcurves eval scenes/fig-4-15-cubic.toml --samples 5\n  \
vkcurves eval scenes/all-kinds.toml --backend cpu --derivatives\n  \
vkcurves eval scenes/dashes.toml --param arclength --samples 9\n  \
vkcurves check scenes/fig-4-16-spline.toml\n  \
vkcurves compare tests/golden/fig-4-15-cubic.png out.png --diff diff.png\n  \
vkcurves test tests/golden --html report.html\n  vkcurves info\n\n\
Exit codes: 0 success; 1 error (or any of several scenes failed); compare and test: \
0 match, 1 mismatch, 2 error; 2 for usage errors. A closed stdout pipe ends quietly."
)]
pub(crate) struct Cli {
    /// Vulkan device: index or part of its name (overrides VKCURVES_DEVICE).
    #[arg(long, global = true)]
    pub(crate) device: Option<String>,
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Backend {
    /// Vulkan compute shader (glsl/eval.comp)
    Gpu,
    /// CPU reference (src/cpu), f32, same operations as the shader
    Cpu,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Format {
    /// curve,sample,t,x,y,z,w[,dx..ddw], numbers in the shortest form that reads back as
    /// the same f32
    Csv,
    /// NumPy structured array with the CSV's columns (curve, sample: <u4; the rest <f4):
    /// numpy.load(FILE), pandas.DataFrame(numpy.load(FILE))
    Npy,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ParamArg {
    /// t_i = i / (n - 1)
    Uniform,
    /// Sample i at i / (n - 1) of the curve's arc length (measured on x/w, y/w, z/w)
    Arclength,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Stage {
    /// A compute pass evaluates every sample on all cores; at --msaa 1 a compute tile
    /// rasterizer strokes them, at --msaa 4 the vertex shader expands quads
    Compute,
    /// The vertex shader evaluates the curve itself, as in the book (slower on lavapipe)
    Vertex,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Compression {
    /// Fast to write (tens of ms for 2048x2048), files somewhat larger
    Fast,
    /// zlib's default level
    Balanced,
    /// Smallest files; seconds for large images
    High,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Evaluate every curve of a scene: one row per sample (CSV on stdout, or -o FILE).
    ///
    /// Columns: curve,sample,t,x,y,z,w (plus dx..dw,ddx..ddw with --derivatives, and kappa
    /// after them with --curvature); `curve` is the curve's index in file order,
    /// t_i = i/(n-1).
    Eval {
        /// Scene file (TOML)
        scene: PathBuf,
        /// Sample count for every curve (overrides the file's samples)
        #[arg(long)]
        samples: Option<u32>,
        /// Where to evaluate
        #[arg(long, value_enum, default_value = "gpu")]
        backend: Backend,
        /// Also write first and second derivatives with respect to t
        #[arg(long)]
        derivatives: bool,
        /// Also write `kappa`, the signed curvature (x'y'' - y'x'')/|q'|^3 of the projected
        /// curve q = (x/w, y/w): positive where it turns counter-clockwise (y up), 1/radius
        /// of the osculating circle in world units, NaN where q' = 0 (a cusp). Implies
        /// --derivatives; computed on the chosen --backend from the derivatives in f32
        #[arg(long)]
        curvature: bool,
        /// Write to FILE (atomically) instead of stdout (`-` is stdout); checked before any
        /// work
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
        /// Output format [default: FILE's extension, .csv or .npy; else csv]. A FILE
        /// ending in the other one is an error
        #[arg(long, value_enum)]
        format: Option<Format>,
        /// Where samples lie along each curve: uniform in t (t_i = i/(n-1)), or at equal
        /// steps of arc length (the t column then gives the parameter found there). Default:
        /// each curve's `param` (uniform unless the scene says "arclength")
        #[arg(long, value_enum)]
        param: Option<ParamArg>,
        /// Most samples in all curves together, checked before anything is allocated
        /// (2^26 by default: 1 GiB of positions, 3 GiB with derivatives, 4 GiB with
        /// curvature)
        #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_SAMPLES)]
        max_samples: u64,
        /// Print where the time went on stderr: one line per stage (parse, sampling,
        /// pipelines, upload, eval, binning, raster, readback, encode, write, ...) with its
        /// wall time, and its GPU time from timestamp queries where the device has them
        #[arg(long)]
        timings: bool,
    },
    /// Draw scenes to PNGs (or one to -o OUT.svg): curves are evaluated on the GPU and stroked as capsules.
    ///
    /// Each curve gets `samples` samples, by default "auto": the fewest for which the
    /// polyline stays within `tolerance` (0.1) output pixels of the curve at this --scale.
    ///
    /// Strokes are `width` pixels wide with round caps and joins, anti-aliased. Each PNG is
    /// written atomically: on any failure its path is left as it was. With several scenes
    /// (one process, one Vulkan context), each goes to --out-dir/NAME.png; a failing scene
    /// reports its error, the others still render, and the exit code is 1.
    Render {
        /// Scene files (TOML)
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
        /// Output PNG (one scene), or OUT.svg: the scene as SVG 1.1 path data (exact
        /// Bezier segments, quintics and rational curves as cubics within 0.01 px; colors,
        /// widths, round caps and joins, dashes, --control-polygon; --scale applies), written
        /// on the CPU without a GPU; `-` writes the PNG to stdout
        #[arg(short, long, conflicts_with = "out_dir")]
        output: Option<PathBuf>,
        /// Output directory: each scene becomes DIR/NAME.png
        #[arg(long, value_name = "DIR")]
        out_dir: Option<PathBuf>,
        /// Samples per pixel: 1 = analytic coverage (fast, smooth); 4 = MSAA with exact
        /// coverage per sample (lavapipe offers 1 and 4)
        #[arg(long, default_value_t = 1)]
        msaa: u32,
        /// Where curve samples are evaluated
        #[arg(long, value_enum, default_value = "compute")]
        eval_stage: Stage,
        /// PNG compression
        #[arg(long, value_enum, default_value = "fast")]
        png_compression: Compression,
        /// Multiply the canvas size and stroke widths by K (e.g. 2 for a high-DPI image)
        #[arg(long, default_value_t = 1.0, value_name = "K", value_parser = parse_scale)]
        scale: f32,
        /// Scale each scene to W pixels wide, its aspect kept (the --scale that gives W)
        #[arg(long, value_name = "W", conflicts_with_all = ["scale", "height"],
              value_parser = clap::value_parser!(u32).range(1..))]
        width: Option<u32>,
        /// Scale each scene to H pixels high, its aspect kept (the --scale that gives H)
        #[arg(long, value_name = "H", conflicts_with_all = ["scale", "width"],
              value_parser = clap::value_parser!(u32).range(1..))]
        height: Option<u32>,
        /// Draw every curve's control polygon: dots at end points and welds, rings at
        /// interior control points (Hermite: the handles P +- V/3)
        #[arg(long)]
        control_polygon: bool,
        /// Draw frame T (0 to 1) of `vkcurves animate` instead: each curve traced to t = T
        /// with a marker at P(T)
        #[arg(long, value_name = "T", value_parser = parse_at)]
        at: Option<f32>,
        #[command(flatten)]
        frame: FrameFlags,
        #[command(flatten)]
        show: ShowFlags,
        /// Print where the time went on stderr: one line per stage (parse, sampling,
        /// pipelines, upload, eval, binning, raster, readback, encode, write, ...) with its
        /// wall time, and its GPU time from timestamp queries where the device has them
        #[arg(long)]
        timings: bool,
    },
    #[cfg(feature = "view")]
    /// Open a live window on a scene: the pixels of `render`, reloaded when the file changes.
    ///
    /// The window opens at the canvas's size times --scale (smaller where the screen is) and
    /// shows what `render` draws, or `render --at T` once t is set (--at, the wheel, the arrow
    /// keys, Space). Saving the file from an editor redraws it; a broken file keeps the last
    /// good picture and shows the error in the title and on stderr. Control points can be
    /// dragged; Ctrl+S writes them back, the rest of the file unchanged.
    #[command(after_help = crate::view::KEYS_HELP)]
    View {
        /// Scene file (TOML)
        scene: PathBuf,
        /// Start at frame T (0 to 1), as `render --at T`; with --construction, --ghost or
        /// --constant-speed and no --at, t starts at 1 (those draw a frame)
        #[arg(long, value_name = "T", value_parser = parse_at)]
        at: Option<f32>,
        #[command(flatten)]
        frame: FrameFlags,
        #[command(flatten)]
        show: ShowFlags,
        /// Draw every curve's control polygon
        #[arg(long)]
        control_polygon: bool,
        /// Samples per pixel, as for `render`
        #[arg(long, default_value_t = 1)]
        msaa: u32,
        /// Where curve samples are evaluated
        #[arg(long, value_enum, default_value = "compute")]
        eval_stage: Stage,
        /// Multiply the canvas size and stroke widths by K
        #[arg(long, default_value_t = 1.0, value_name = "K", value_parser = parse_scale)]
        scale: f32,
        /// Where `P` writes screenshots (NAME-tT.png)
        #[arg(long, value_name = "DIR", default_value = ".")]
        screenshot_dir: PathBuf,
        /// Test hook: once a frame is shown and no event is pending, write the window's
        /// content (read back from the swapchain) to FILE and exit 0
        #[arg(long, value_name = "FILE", hide = true)]
        screenshot_on_idle: Option<PathBuf>,
        /// Test hook: each time a new picture is shown and no event is pending, write it to
        /// DIR/shot-N.png (N = 0, 1, ...) and print its path on stderr
        #[arg(long, value_name = "DIR", hide = true)]
        idle_screenshots: Option<PathBuf>,
        /// Print each redraw's render and present times on stderr
        #[arg(long, hide = true)]
        frame_times: bool,
    },
    /// Animate a scene as t runs from 0 to 1: an APNG (OUT.png) or a GIF (OUT.gif).
    ///
    /// Frame j of N traces every curve from t = 0 to t_j = j/(N-1) and marks P(t_j). The
    /// scene's [animation] table may set frames, fps, construction, constant_speed and ghost;
    /// the command line wins. The file is written atomically, and loops forever.
    #[command(after_help = "Examples:\n  \
vkcurves animate scenes/fig-4-15-cubic.toml -o cubic.png --construction\n  \
vkcurves animate scenes/fig-4-16-spline.toml -o spline.gif --construction --ghost --fps 25\n\n\
Frames are the same pixels as `vkcurves render SCENE --at t_j` with the same options.")]
    Animate {
        /// Scene file (TOML)
        scene: PathBuf,
        /// Output: .png (APNG) or .gif
        #[arg(short, long)]
        output: PathBuf,
        /// Frame count (default 60, or the scene's)
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(vkcurves::limits::MAX_FRAMES)))]
        frames: Option<u32>,
        /// Frames per second (default 30, or the scene's; a GIF at most 50)
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(vkcurves::limits::MAX_FPS)))]
        fps: Option<u32>,
        #[command(flatten)]
        frame: FrameFlags,
        #[command(flatten)]
        show: ShowFlags,
        /// Samples per pixel, as for render
        #[arg(long, default_value_t = 1)]
        msaa: u32,
        /// Multiply the canvas size and stroke widths by K
        #[arg(long, default_value_t = 1.0, value_name = "K", value_parser = parse_scale)]
        scale: f32,
        /// Draw every curve's control polygon
        #[arg(long)]
        control_polygon: bool,
        /// APNG compression
        #[arg(long, value_enum, default_value = "fast")]
        png_compression: Compression,
        /// Print where the time went on stderr: one line per stage (parse, sampling,
        /// pipelines, upload, eval, binning, raster, readback, encode, write, ...) with its
        /// wall time, and its GPU time from timestamp queries where the device has them
        #[arg(long)]
        timings: bool,
    },
    /// Compare two PNGs with the golden-test metric: exit 0 on match, 1 on mismatch, 2 on error.
    ///
    /// A pixel differs when any channel differs by more than --threshold; the images match
    /// when at most --budget pixels differ. Prints one summary line on stdout.
    Compare {
        /// Reference image
        expected: PathBuf,
        /// Image to check
        actual: PathBuf,
        /// Per-channel tolerance, 0-255
        #[arg(long, default_value_t = Threshold::default().tolerance, value_name = "0-255")]
        threshold: u8,
        /// Differing pixels allowed: a count (25) or a percentage of the image (0.05%)
        #[arg(long, default_value = "0.05%", value_parser = parse_budget)]
        budget: Budget,
        /// Write a picture of the differences here (PNG; red = over the threshold)
        #[arg(long, value_name = "OUT.png")]
        diff: Option<PathBuf>,
    },
    /// Run a golden-image suite: render every DIR/**/NAME.toml in one process and compare it
    /// with NAME.png beside it (or NAME@DRIVER.png, where one exists for the driver this run
    /// uses). Exit 0 all match, 1 any fails or cannot be read, 2 usage or setup error.
    ///
    /// A case's optional [test] table (ignored by `render`) and DIR/vkcurves-test.toml (the
    /// suite's defaults, same keys at top level) set its threshold, render options and
    /// ignored regions (keys below). A case whose [test] table, scene pointer, scene or
    /// reference cannot be read is that case's ERROR; the run goes on and writes every report.
    ///
    /// A missing reference fails with the command that blesses it. --bless writes references
    /// (and nothing else ever writes one): NAME.png where it is missing, NAME@DRIVER.png
    /// where NAME.png was recorded with another driver (its vkcurves-driver chunk says so)
    /// unless --bless-default. Failure images (NAME-expected/-actual/-diff.png) go to --out.
    #[command(
        after_help = "Keys of [test] (and of DIR/vkcurves-test.toml, but scene):\n  \
threshold = 2            per-channel tolerance 0-255 (default 2)\n  \
budget = \"0.1%\"          differing pixels allowed: a count or a percentage (default 0.05%)\n  \
flip_threshold = 0.005   largest mean FLIP error, with --metric flip\n  \
msaa = 4                 render options, as render --msaa / --scale / --control-polygon\n  \
scale = 0.5\n  \
control_polygon = true\n  \
at = 0.3                 draw frame t = 0.3 of `animate` (as render --at), with\n  \
construction = true      its overlays: construction, ghost, constant_speed\n  \
ignore = [[0, 0, 40, 12]]   regions [x, y, width, height] (output pixels, after scale)\n  \
                         left out of the metric, hatched in the diff\n  \
reason = \"why\"           printed with failures\n  \
scene = \"../x.toml\"      draw that scene (relative to this file) instead\n\n\
Examples:\n  \
vkcurves test tests/golden\n  \
vkcurves test tests/golden --filter kind- --junit report.xml --html report.html\n  \
vkcurves test my-plots --bless --filter==axes/log-scale   # write one missing/failing reference\n  \
vkcurves test my-plots --bless missing                     # only the missing ones\n  \
vkcurves test my-plots --shard 2/4 --junit shard-2.xml     # a quarter of the cases, by name\n  \
vkcurves test my-plots --metric flip                       # references from another renderer\n\n\
A case that reuses another scene, my-plots/spline-msaa4.toml:\n  \
[test]\n  scene = \"spline.toml\"\n  msaa = 4\n  threshold = 4\n  reason = \"MSAA edges differ by a level across drivers\""
    )]
    Test {
        /// The suite's directory
        dir: PathBuf,
        /// Write references: `missing` only the missing ones, `changed` (a bare --bless) the
        /// missing, failing and unreadable ones, `all` every case's. Review them before
        /// committing. (After DIR, or as --bless=MODE: `--bless DIR` reads DIR as the mode)
        #[arg(long, value_enum, value_name = "MODE", num_args = 0..=1, default_missing_value = "changed")]
        bless: Option<BlessArg>,
        /// With --bless: write NAME.png even where it was recorded with another driver
        /// (instead of NAME@DRIVER.png beside it)
        #[arg(long, requires = "bless")]
        bless_default: bool,
        /// Only cases whose name (path under DIR without .toml) contains PATTERN; with * or ?,
        /// a glob on the whole name; =NAME for that one case
        #[arg(long, value_name = "PATTERN")]
        filter: Option<String>,
        /// Run part I of N (1 <= I <= N) of the cases, chosen by a hash of each name: a case
        /// stays in its shard as others are added, and the N shards together run every case once
        #[arg(long, value_name = "I/N", value_parser = parse_shard)]
        shard: Option<suite::Shard>,
        /// Write JUnit XML here (for CI)
        #[arg(long, value_name = "FILE.xml")]
        junit: Option<PathBuf>,
        /// Write the results as JSON here: per case its verdict, reference, metric, threshold,
        /// images and timings (schema "vkcurves-test/1": README)
        #[arg(long, value_name = "FILE.json")]
        json: Option<PathBuf>,
        /// Write one self-contained HTML page here: failing cases with a split/zoom viewer of
        /// expected and actual and the diff, passing ones collapsed with a thumbnail
        #[arg(long, value_name = "FILE.html")]
        html: Option<PathBuf>,
        /// Threads that compare and encode PNGs while rendering goes on (default: CPUs, at most 8)
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=64))]
        jobs: Option<u16>,
        /// How images are compared
        #[arg(long, value_enum, default_value = "tolerance")]
        metric: MetricArg,
        /// Where failure images go (not inside DIR)
        #[arg(long, value_name = "DIR", default_value = "target/vkcurves-test")]
        out: PathBuf,
        /// Print where the time went on stderr: one line per stage (parse, sampling,
        /// pipelines, upload, eval, binning, raster, readback, encode, write, ...) with its
        /// wall time, and its GPU time from timestamp queries where the device has them
        #[arg(long)]
        timings: bool,
    },
    /// Report what each curve of a scene is: kind, segments, arc length, tight bounding box,
    /// the continuity at every weld, and cusps (CPU, f64; no GPU needed).
    ///
    /// A weld's continuity is the highest of C0 < G1 < C1 < G2 < C2 that holds within 1e-6
    /// relative (G1: one tangent direction; G2: also one curvature), with the jumps |dP|,
    /// |dP'|, |dP''| in the global t; "none" at a path's move-to. The book's composite spline
    /// (fig. 4.16) comes out C1, not C2 (erratum 4); a B-spline is C2. Lengths and boxes are
    /// of the projected point (x/w, y/w, z/w).
    ///
    /// Example: vkcurves check scenes/fig-4-16-spline.toml --json
    Check {
        /// Scene file (TOML)
        scene: PathBuf,
        /// Print {"curves":[{"index","kind","segments","length","bbox","welds":[{"t",
        /// "continuity","jump"}],"cusps","stationary","inflections","extrema":{"x","y"},"curvature":
        /// {"max_abs","t"}}]} instead of a table
        #[arg(long)]
        json: bool,
    },
    /// The point of each curve nearest to (X, Y): the global minimum over the whole curve,
    /// end points included, on the projected curve (x/w, y/w) in world units.
    ///
    /// Prints CSV `query,curve,t,x,y,distance` (numbers that read back as the same f64), one
    /// row per query and curve.
    ///
    /// Example: vkcurves nearest scenes/fig-4-16-spline.toml 5 3
    Nearest {
        /// Scene file (TOML)
        scene: PathBuf,
        /// The query's x (world units); leave out with --points
        #[arg(allow_negative_numbers = true, required_unless_present = "points")]
        x: Option<f64>,
        /// The query's y
        #[arg(allow_negative_numbers = true, required_unless_present = "points")]
        y: Option<f64>,
        /// Only curve I (its index in file order)
        #[arg(long, value_name = "I")]
        curve: Option<usize>,
        /// Many queries: a CSV file of x,y rows (a first line with no number is a header)
        #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["x", "y"])]
        points: Option<PathBuf>,
        /// Print a JSON array of {"query","curve","t","x","y","distance"} instead
        #[arg(long)]
        json: bool,
    },
    /// Cut a curve at global parameters into pieces with exact control points (de
    /// Casteljau, f64; CPU only): the scene is written again with the pieces where the
    /// curve stood, in order, the other curves and the canvas unchanged.
    ///
    /// Bezier kinds and bezier-spline stay their kind, path stays a path (its move-tos
    /// kept); hermite stays hermite, its velocities rescaled to each piece's parameter,
    /// where a piece is within one segment or cut at welds (else its exact bezier-spline);
    /// catmull-rom and bspline become path data of cubics (bezier-spline if a point has z
    /// or w).
    ///
    /// Example: vkcurves split scenes/fig-4-16-spline.toml --curve 0 --at 0.25,0.5 -o cut.toml
    Split {
        /// Scene file (TOML)
        scene: PathBuf,
        /// The curve to cut (its index in file order)
        #[arg(long, value_name = "I", default_value_t = 0)]
        curve: usize,
        /// Where: global t values strictly between 0 and 1, rising, comma-separated
        #[arg(long, value_name = "T1,T2,...", value_delimiter = ',', required = true)]
        at: Vec<f64>,
        /// Output scene (TOML), written atomically; `-` is stdout (the report then on stderr)
        #[arg(short, long, value_name = "OUT.toml")]
        output: PathBuf,
    },
    /// Offset every curve (or --curve I) by a signed distance: a scene of the offset
    /// curves as SVG path data of cubics (CPU, f64), with the input's canvas, and each
    /// offset in its curve's color and width, in order. Prints the cubics per curve.
    ///
    /// The offset q + D n (n the unit normal to the left of the direction of travel, world
    /// y up) is within --tolerance of the cubics everywhere, both ways. Where D exceeds the
    /// radius of curvature on the side the curve bends to, the offset has cusps: the output
    /// keeps the swallowtail loop between them (as kurbo's CubicOffset does). At a corner
    /// (a weld where the tangent turns) it follows the arc of radius |D| about it: a round
    /// join outside, a small loop inside.
    ///
    /// Example: vkcurves offset scenes/fig-4-15-cubic.toml --distance 0.5 -o parallel.toml
    Offset {
        /// Scene file (TOML)
        scene: PathBuf,
        /// Signed distance in world units: positive to the left of the direction of travel
        #[arg(long, value_name = "D", allow_negative_numbers = true)]
        distance: f64,
        /// Largest distance between the cubics and the true offset, in output pixels
        /// (converted to world units through the view, the finer of x and y)
        #[arg(long, value_name = "PX", default_value_t = 0.1)]
        tolerance: f64,
        /// Only curve I (its index in file order)
        #[arg(long, value_name = "I")]
        curve: Option<usize>,
        /// Output scene (TOML), written atomically; `-` is stdout (the report then on stderr)
        #[arg(short, long, value_name = "OUT.toml")]
        output: PathBuf,
    },
    /// Fit a curve through ordered, possibly noisy points: every point within --tolerance
    /// of it (CPU, f64). Prints the segments, the largest distance found and the corners.
    ///
    /// bezier-spline: a G1 composite cubic by Schneider's least squares with Newton
    /// reparametrisation (Graphics Gems, 1990), each piece the longest run of points one
    /// cubic fits, corners (a turning angle above --corner-angle) kept as C0 welds.
    /// catmull-rom: a centripetal Catmull-Rom spline whose welds are a subset of the points
    /// (the worst point of each segment that misses becomes a weld).
    ///
    /// The scene holds that one curve on a canvas that frames the points (with
    /// --points-from, the scene's canvas and the curve's color and width).
    ///
    /// Example: vkcurves fit samples.csv --tolerance 0.05 -o fitted.toml
    Fit {
        /// CSV of x,y rows in order along the curve (a first line with no number is a header)
        #[arg(value_name = "POINTS.csv", required_unless_present = "points_from")]
        points: Option<PathBuf>,
        /// Refit a curve's own samples instead: curve --curve I of this scene, at the
        /// sample count it is drawn with
        #[arg(long, value_name = "SCENE", conflicts_with = "points")]
        points_from: Option<PathBuf>,
        /// The curve of --points-from
        #[arg(long, value_name = "I", default_value_t = 0, requires = "points_from")]
        curve: usize,
        /// Largest distance from a point to the curve, in the points' units [default: 0.5%
        /// of the diagonal of their bounding box]
        #[arg(long, value_name = "T")]
        tolerance: Option<f64>,
        /// The kind of curve to fit
        #[arg(long, value_enum, default_value = "bezier-spline")]
        kind: FitKindArg,
        /// The points go round: the curve ends where it starts (G1 there for bezier-spline
        /// unless a corner; C0 for catmull-rom, whose ends are reflected)
        #[arg(long)]
        closed: bool,
        /// A turning angle above this many degrees is a corner (bezier-spline: a C0 weld)
        #[arg(
            long,
            value_name = "DEGREES",
            default_value_t = 60.0,
            allow_negative_numbers = true
        )]
        corner_angle: f64,
        /// Output scene (TOML), written atomically; `-` is stdout (the report then on stderr)
        #[arg(short, long, value_name = "OUT.toml")]
        output: PathBuf,
    },
    /// List Vulkan devices, drivers and API versions, and which device would be chosen.
    Info,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum FitKindArg {
    /// A G1 composite cubic Bezier spline (C0 at corners)
    BezierSpline,
    /// A centripetal Catmull-Rom spline (alpha 0.5) through a subset of the points
    CatmullRom,
}

pub(crate) fn parse_at(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(t) if (0.0..=1.0).contains(&t) => Ok(t),
        _ => Err(format!("{s:?} is not a number from 0 to 1")),
    }
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum BlessArg {
    /// Only missing references
    Missing,
    /// Missing, failing and unreadable ones
    Changed,
    /// Every case's
    All,
}

fn parse_shard(s: &str) -> Result<suite::Shard, String> {
    suite::Shard::parse(s)
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum MetricArg {
    /// Pixels over the per-channel threshold, at most budget of them (as `compare`)
    Tolerance,
    /// NVIDIA FLIP's mean perceptual error, at most flip_threshold
    Flip,
}

/// `--scale`: above 0, at most the renderer's limit.
pub(crate) fn parse_scale(s: &str) -> Result<f32, String> {
    let max = vkcurves::limits::MAX_SCALE;
    match s.parse::<f32>() {
        Ok(k) if k > 0.0 && k <= max => Ok(k),
        _ => Err(format!("{s:?} is not a scale above 0 and at most {max}")),
    }
}

pub(crate) fn parse_budget(s: &str) -> Result<Budget, String> {
    Budget::parse(s).ok_or_else(|| format!("{s:?} is not a pixel count or a percentage like 0.1%"))
}

impl Cli {
    /// Whether this is `vkcurves view` (which Ctrl+C ends normally).
    pub(crate) fn is_view(&self) -> bool {
        #[cfg(feature = "view")]
        return matches!(self.command, Command::View { .. });
        #[cfg(not(feature = "view"))]
        false
    }

    /// Whether `--timings` was given.
    pub(crate) fn timings(&self) -> bool {
        match self.command {
            Command::Eval { timings, .. }
            | Command::Render { timings, .. }
            | Command::Animate { timings, .. }
            | Command::Test { timings, .. } => timings,
            _ => false,
        }
    }
}

pub(crate) fn context_options(cli_device: Option<String>) -> Result<ContextOptions> {
    let mut o = ContextOptions::from_env()?;
    if cli_device.is_some() {
        o.device = cli_device;
    }
    Ok(o)
}
