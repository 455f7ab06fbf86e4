//! The `vkcurves` command line: evaluate, render and compare curves of the OpenGL
//! SuperBible's chapter 4 on Vulkan.

use anyhow::{bail, Context as _, Result};
use clap::{Parser, Subcommand, ValueEnum};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use vkcurves::animate::{AnimationOptions, Container};
use vkcurves::compare::{diff_image, Budget, Threshold};
use vkcurves::construction::FrameStyle;
use vkcurves::eval::{evaluate_cpu, evaluate_cpu_at, GpuEvaluator};
use vkcurves::limits::DEFAULT_MAX_SAMPLES;
use vkcurves::output_file::OutputFile;
use vkcurves::png_io::{read_png, write_png, write_png_atomic, PngCompression};
use vkcurves::render::{EvalStage, RenderOptions, Renderer};
use vkcurves::sampling::{sample_params, Param};
use vkcurves::scene::Scene;
use vkcurves::shaders::Variant;
use vkcurves::suite;
use vkcurves::vk::{context, Context, ContextOptions};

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
Scenes are TOML files (examples/*.toml; README):\n\n  \
[canvas]\n  width = 800\n  height = 600\n  background = \"#ffffff\"\n  \
view = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }   # the book's ortho(); +y up\n  \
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
    after_help = "Examples:\n  vkcurves render examples/all-kinds.toml -o all-kinds.png\n  \
vkcurves render examples/fig-4-16-spline.toml -o spline.png --control-polygon --scale 2\n  \
vkcurves animate examples/fig-4-15-cubic.toml -o cubic.png --construction\n  \
vkcurves eval examples/fig-4-15-cubic.toml --samples 5\n  \
vkcurves eval examples/all-kinds.toml --backend cpu --derivatives\n  \
vkcurves eval examples/dashes.toml --param arclength --samples 9\n  \
vkcurves check examples/fig-4-16-spline.toml\n  \
vkcurves compare tests/golden/fig-4-15-cubic.png out.png --diff diff.png\n  \
vkcurves test tests/golden --html report.html\n  vkcurves info\n\n\
Exit codes: 0 success; 1 error (or any of several scenes failed); compare and test: \
0 match, 1 mismatch, 2 error; 2 for usage errors. A closed stdout pipe ends quietly."
)]
struct Cli {
    /// Vulkan device: index or part of its name (overrides VKCURVES_DEVICE).
    #[arg(long, global = true)]
    device: Option<String>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Backend {
    /// Vulkan compute shader (glsl/eval.comp)
    Gpu,
    /// CPU reference (src/cpu), f32, same operations as the shader
    Cpu,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    /// curve,sample,t,x,y,z,w[,dx..ddw], numbers in the shortest form that reads back as
    /// the same f32
    Csv,
    /// NumPy structured array with the CSV's columns (curve, sample: <u4; the rest <f4):
    /// numpy.load(FILE), pandas.DataFrame(numpy.load(FILE))
    Npy,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ParamArg {
    /// t_i = i / (n - 1)
    Uniform,
    /// Sample i at i / (n - 1) of the curve's arc length (measured on x/w, y/w, z/w)
    Arclength,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Stage {
    /// A compute pass evaluates every sample on all cores; at --msaa 1 a compute tile
    /// rasterizer strokes them, at --msaa 4 the vertex shader expands quads
    Compute,
    /// The vertex shader evaluates the curve itself, as in the book (slower on lavapipe)
    Vertex,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Compression {
    /// Fast to write (tens of ms for 2048x2048), files somewhat larger
    Fast,
    /// zlib's default level
    Balanced,
    /// Smallest files; seconds for large images
    High,
}

#[derive(Subcommand)]
enum Command {
    /// Evaluate every curve of a scene: one row per sample (CSV on stdout, or -o FILE).
    ///
    /// Columns: curve,sample,t,x,y,z,w (plus dx..dw,ddx..ddw with --derivatives); `curve`
    /// is the curve's index in file order, t_i = i/(n-1).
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
        /// Write to FILE (atomically) instead of stdout; checked before any work
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
        /// Output format
        #[arg(long, value_enum, default_value = "csv")]
        format: Format,
        /// Where samples lie along each curve: uniform in t (t_i = i/(n-1)), or at equal
        /// steps of arc length (the t column then gives the parameter found there). Default:
        /// each curve's `param` (uniform unless the scene says "arclength")
        #[arg(long, value_enum)]
        param: Option<ParamArg>,
        /// Most samples in all curves together, checked before anything is allocated
        /// (2^26 by default: 1 GiB of positions, 3 GiB with derivatives)
        #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_SAMPLES)]
        max_samples: u64,
    },
    /// Draw scenes to PNGs: curves are evaluated on the GPU and stroked as capsules.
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
        /// Output PNG (one scene)
        #[arg(
            short,
            long,
            conflicts_with = "out_dir",
            required_unless_present = "out_dir"
        )]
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
    },
    /// Animate a scene as t runs from 0 to 1: an APNG (OUT.png) or a GIF (OUT.gif).
    ///
    /// Frame j of N traces every curve from t = 0 to t_j = j/(N-1) and marks P(t_j). The
    /// scene's [animation] table may set frames, fps, construction, constant_speed and ghost;
    /// the command line wins. The file is written atomically, and loops forever.
    #[command(after_help = "Examples:\n  \
vkcurves animate examples/fig-4-15-cubic.toml -o cubic.png --construction\n  \
vkcurves animate examples/fig-4-16-spline.toml -o spline.gif --construction --ghost --fps 25\n\n\
Frames are the same pixels as `vkcurves render SCENE --at t_j` with the same options.")]
    Animate {
        /// Scene file (TOML)
        scene: PathBuf,
        /// Output: .png (APNG) or .gif
        #[arg(short, long)]
        output: PathBuf,
        /// Frame count (default 60, or the scene's)
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(vkcurves::scene::MAX_FRAMES)))]
        frames: Option<u32>,
        /// Frames per second (default 30, or the scene's; a GIF at most 50)
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(vkcurves::scene::MAX_FPS)))]
        fps: Option<u32>,
        #[command(flatten)]
        frame: FrameFlags,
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
    /// with NAME.png beside it. Exit 0 all match, 1 any fails, 2 usage or setup error.
    ///
    /// A case's optional [test] table (ignored by `render`) and DIR/vkcurves-test.toml (the
    /// suite's defaults, same keys at top level) set its threshold and render options (keys
    /// below).
    ///
    /// A missing reference fails with the command that blesses it. --bless writes the
    /// references of missing and failing cases (and nothing else ever writes one). Failure
    /// images (NAME-expected/-actual/-diff.png) go to --out.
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
reason = \"why\"           printed with failures\n  \
scene = \"../x.toml\"      draw that scene (relative to this file) instead\n\n\
Examples:\n  \
vkcurves test tests/golden\n  \
vkcurves test tests/golden --filter kind- --junit report.xml --html report.html\n  \
vkcurves test my-plots --bless --filter =axes/log-scale    # write one missing/failing reference\n  \
vkcurves test my-plots --metric flip                       # references from another renderer\n\n\
A case that reuses another scene, my-plots/spline-msaa4.toml:\n  \
[test]\n  scene = \"spline.toml\"\n  msaa = 4\n  threshold = 4\n  reason = \"MSAA edges differ by a level across drivers\""
    )]
    Test {
        /// The suite's directory
        dir: PathBuf,
        /// Write the reference of every missing or failing case (review them before committing)
        #[arg(long)]
        bless: bool,
        /// Only cases whose name (path under DIR without .toml) contains PATTERN; with * or ?,
        /// a glob on the whole name; =NAME for that one case
        #[arg(long, value_name = "PATTERN")]
        filter: Option<String>,
        /// Write JUnit XML here (for CI)
        #[arg(long, value_name = "FILE.xml")]
        junit: Option<PathBuf>,
        /// Write one self-contained HTML page here: failing cases with expected, actual and
        /// diff side by side, passing ones collapsed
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
    /// Example: vkcurves check examples/fig-4-16-spline.toml --json
    Check {
        /// Scene file (TOML)
        scene: PathBuf,
        /// Print {"curves":[{"index","kind","segments","length","bbox","welds":[{"t",
        /// "continuity","jump"}],"cusps"}]} instead of a table
        #[arg(long)]
        json: bool,
    },
    /// List Vulkan devices, drivers and API versions, and which device would be chosen.
    Info,
}

/// What a frame of an animation draws besides the traced curves and markers.
#[derive(clap::Args, Clone, Copy)]
struct FrameFlags {
    /// Draw de Casteljau's construction at t: every level of the nested mix (a color per
    /// level); for splines the active segment's, on its Bezier form
    #[arg(long)]
    construction: bool,
    /// Draw the untraced rest of each curve faintly
    #[arg(long)]
    ghost: bool,
    /// Move at equal arc-length steps: t is the fraction of each curve's length
    #[arg(long)]
    constant_speed: bool,
}

impl FrameFlags {
    /// These flags over the scene's [animation] table: a flag given wins.
    fn style(self, scene: &Scene) -> FrameStyle {
        let a = scene.animation;
        FrameStyle {
            construction: self.construction || a.construction.unwrap_or(false),
            ghost: self.ghost || a.ghost.unwrap_or(false),
            constant_speed: self.constant_speed || a.constant_speed.unwrap_or(false),
        }
    }
}

fn parse_at(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(t) if (0.0..=1.0).contains(&t) => Ok(t),
        _ => Err(format!("{s:?} is not a number from 0 to 1")),
    }
}

/// A progress bar on stderr with rate and ETA, only when stderr is a terminal: nothing on a
/// pipe or in CI logs.
fn progress(len: u64, unit: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let template = format!("{{bar:32}} {{pos}}/{{len}} {unit}, {{per_sec}}, ETA {{eta}}");
    let style = indicatif::ProgressStyle::with_template(&template)
        .expect("a valid template")
        .progress_chars("=> ");
    indicatif::ProgressBar::new(len).with_style(style)
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum MetricArg {
    /// Pixels over the per-channel threshold, at most budget of them (as `compare`)
    Tolerance,
    /// NVIDIA FLIP's mean perceptual error, at most flip_threshold
    Flip,
}

/// `--scale`: above 0, at most the renderer's limit.
fn parse_scale(s: &str) -> Result<f32, String> {
    let max = vkcurves::limits::MAX_SCALE;
    match s.parse::<f32>() {
        Ok(k) if k > 0.0 && k <= max => Ok(k),
        _ => Err(format!("{s:?} is not a scale above 0 and at most {max}")),
    }
}

fn parse_budget(s: &str) -> Result<Budget, String> {
    Budget::parse(s).ok_or_else(|| format!("{s:?} is not a pixel count or a percentage like 0.1%"))
}

fn context_options(cli_device: Option<String>) -> Result<ContextOptions> {
    let mut o = ContextOptions::from_env()?;
    if cli_device.is_some() {
        o.device = cli_device;
    }
    Ok(o)
}

fn main() {
    // Ctrl-C or SIGTERM mid-write: remove the unfinished temporary files, exit 130.
    let _ = ctrlc::set_handler(|| {
        vkcurves::output_file::remove_unfinished();
        std::process::exit(130);
    });
    let cli = Cli::parse();
    // `compare` and `test` have their own exit codes: 1 is a mismatch, so their errors exit
    // with 2.
    let error_code = if matches!(cli.command, Command::Compare { .. } | Command::Test { .. }) {
        2
    } else {
        1
    };
    match run(cli) {
        Ok(code) => std::process::exit(code),
        // The reader went away (`vkcurves eval ... | head`): nothing more to say, as for
        // other Unix tools.
        Err(e) if is_broken_pipe(&e) => std::process::exit(0),
        Err(e) => {
            eprintln!("vkcurves: error: {e:#}");
            std::process::exit(error_code);
        }
    }
}

/// Whether `output` names the same existing file as `input` (an output would replace it).
fn same_file(output: &Path, input: &Path) -> bool {
    match (std::fs::canonicalize(output), std::fs::canonicalize(input)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Opens an output (see [`OutputFile`]) unless it would replace one of `inputs`.
fn create_output(path: &Path, inputs: &[PathBuf]) -> Result<OutputFile> {
    if let Some(input) = inputs.iter().find(|i| same_file(path, i)) {
        bail!(
            "{} is the input {}: writing it would replace it; give another output path",
            path.display(),
            input.display()
        );
    }
    Ok(OutputFile::create(path)?)
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Writes `text` and a newline to stdout, returning failures (a full disk, a closed pipe)
/// instead of panicking as `println!` does.
fn say(text: std::fmt::Arguments<'_>) -> Result<()> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}")
        .and_then(|()| out.flush())
        .context("writing to stdout")
}

fn run(cli: Cli) -> Result<i32> {
    let options = context_options(cli.device)?;
    let done = |r: Result<()>| r.map(|()| 0);
    match cli.command {
        Command::Eval {
            scene,
            samples,
            backend,
            derivatives,
            output,
            format,
            max_samples,
            param,
        } => done(eval(
            &options,
            &scene,
            EvalRequest {
                samples,
                backend,
                derivatives,
                format,
                max_samples,
                param: param.map(|p| match p {
                    ParamArg::Uniform => Param::Uniform,
                    ParamArg::Arclength => Param::ArcLength,
                }),
            },
            output.as_deref(),
        )),
        Command::Render {
            scenes,
            output,
            out_dir,
            msaa,
            eval_stage,
            png_compression,
            scale,
            control_polygon,
            at,
            frame,
        } => {
            if at.is_none() && (frame.construction || frame.ghost || frame.constant_speed) {
                // A usage error: clap's message format and exit code 2.
                use clap::CommandFactory;
                Cli::command()
                    .error(
                        clap::error::ErrorKind::MissingRequiredArgument,
                        "--construction, --ghost and --constant-speed draw a frame: give --at T",
                    )
                    .exit();
            }
            render(
                &options,
                &scenes,
                output.as_deref(),
                out_dir.as_deref(),
                at.map(|t| (t, frame)),
                &RenderOptions {
                    msaa,
                    scale,
                    control_polygon,
                    variant: Variant::Fixed,
                    eval_stage: match eval_stage {
                        Stage::Compute => EvalStage::Compute,
                        Stage::Vertex => EvalStage::Vertex,
                    },
                },
                compression(png_compression),
            )
        }
        Command::Compare {
            expected,
            actual,
            threshold,
            budget,
            diff,
        } => compare(
            &expected,
            &actual,
            Threshold {
                tolerance: threshold,
                budget,
            },
            diff.as_deref(),
        ),
        Command::Check { scene, json } => done(check(&scene, json)),
        Command::Info => done(info(&options)),
        Command::Animate {
            scene,
            output,
            frames,
            fps,
            frame,
            msaa,
            scale,
            control_polygon,
            png_compression,
        } => done(animate(
            &options,
            &scene,
            &output,
            (frames, fps, frame),
            RenderOptions {
                msaa,
                scale,
                control_polygon,
                ..RenderOptions::default()
            },
            compression(png_compression),
        )),
        Command::Test {
            dir,
            bless,
            filter,
            junit,
            html,
            jobs,
            metric,
            out,
        } => test(
            &options,
            &dir,
            filter.as_deref(),
            &suite::RunOptions {
                metric: match metric {
                    MetricArg::Tolerance => suite::Metric::Tolerance,
                    MetricArg::Flip => suite::Metric::Flip,
                },
                bless,
                jobs: jobs.map_or_else(
                    || std::thread::available_parallelism().map_or(1, |n| n.get().min(8)),
                    usize::from,
                ),
                out_dir: out,
            },
            junit.as_deref(),
            html.as_deref(),
        ),
    }
}

fn compression(c: Compression) -> PngCompression {
    match c {
        Compression::Fast => PngCompression::Fast,
        Compression::Balanced => PngCompression::Balanced,
        Compression::High => PngCompression::High,
    }
}

/// `vkcurves animate`: one context and renderer for every frame.
fn animate(
    options: &ContextOptions,
    scene_path: &Path,
    output: &Path,
    (frames, fps, flags): (Option<u32>, Option<u32>, FrameFlags),
    render_options: RenderOptions,
    compression: PngCompression,
) -> Result<()> {
    let Some(container) = Container::for_path(output) else {
        bail!(
            "{}: the output's name must end in .png (APNG) or .gif, e.g. out.png",
            output.display()
        );
    };
    let mut out = create_output(output, &[scene_path.to_path_buf()])?;
    let scene = Scene::load(scene_path)?;
    let settings = AnimationOptions {
        frames: frames
            .or(scene.animation.frames)
            .unwrap_or(vkcurves::animate::DEFAULT_FRAMES),
        fps: fps
            .or(scene.animation.fps)
            .unwrap_or(vkcurves::animate::DEFAULT_FPS),
        style: flags.style(&scene),
        render: render_options,
        compression,
    };
    if container == Container::Gif {
        let lost = vkcurves::animate::gif_colors_lost(&scene, &settings);
        if lost > 0 {
            eprintln!(
                "vkcurves: warning: {lost} of the scene's colors do not fit a GIF's 256-color \
                 palette and are drawn with the nearest entry (an APNG, OUT.png, keeps them)"
            );
        }
    }
    let ctx = Context::new(options)?;
    {
        let renderer = Renderer::new(&ctx)?;
        let bar = progress(u64::from(settings.frames), "frames");
        let shown = out.path().display().to_string();
        vkcurves::animate::animate(
            &ctx,
            &renderer,
            &scene,
            &settings,
            container,
            out.file(),
            &|| bar.inc(1),
        )
        .with_context(|| format!("{}: {shown}", scene_path.display()))?;
        bar.finish_and_clear();
    }
    out.commit()?;
    close(ctx)
}

/// `path` made absolute with its existing part's symlinks resolved, so two spellings of one
/// file compare equal even before it exists.
fn resolved(path: &Path) -> PathBuf {
    let mut rest = Vec::new();
    let mut at = path;
    loop {
        if let Ok(real) = std::fs::canonicalize(at) {
            return rest.iter().rev().fold(real, |p, r| p.join(r));
        }
        match (at.parent(), at.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                at = if parent.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    parent
                };
            }
            _ => return path.to_path_buf(),
        }
    }
}

fn test(
    options: &ContextOptions,
    dir: &Path,
    filter: Option<&str>,
    run_options: &suite::RunOptions,
    junit: Option<&Path>,
    html: Option<&Path>,
) -> Result<i32> {
    if !suite::metric_available(run_options.metric) {
        bail!("--metric flip: this vkcurves was built without the `flip` feature (NVIDIA FLIP)");
    }
    let suite = suite::discover(dir, filter)?;
    // Reports never replace a case, a scene or a reference; failure images stay out of DIR.
    let root = resolved(dir);
    if resolved(&run_options.out_dir).starts_with(&root) {
        bail!(
            "--out {} is inside the suite {}: failure images would mix with references",
            run_options.out_dir.display(),
            dir.display()
        );
    }
    let inputs: Vec<PathBuf> = suite
        .cases
        .iter()
        .flat_map(|c| [&c.case_file, &c.scene_file, &c.reference])
        .map(|p| resolved(p))
        .chain([resolved(&dir.join(suite::DEFAULTS_FILE))])
        .collect();
    let mut reports = Vec::new();
    for (flag, path) in [("--junit", junit), ("--html", html)] {
        let Some(path) = path else { continue };
        let real = resolved(path);
        if inputs.contains(&real) {
            bail!(
                "{flag} {}: that is a case, scene or reference of the suite; give another path",
                path.display()
            );
        }
        // Inside the suite, a .toml report would become a case and a .png one a reference.
        let becomes_input = real.extension().is_some_and(|e| e == "toml" || e == "png");
        if real.starts_with(&root) && becomes_input {
            bail!(
                "{flag} {}: a .toml or .png inside the suite would be read as a case or a \
                 reference; give another path",
                path.display()
            );
        }
        if reports.iter().any(|(_, p, _): &(_, PathBuf, _)| *p == real) {
            bail!("--junit and --html name the same file {}", path.display());
        }
        // Opened now, so a bad path fails before any rendering.
        reports.push((flag, real, OutputFile::create(path)?));
    }
    let ctx = Context::new(options)?;
    let results = {
        let renderer = Renderer::new(&ctx)?;
        let print = |r: &suite::CaseResult| {
            // The exit code carries the verdict; a closed stdout does not change it.
            let _ = say(format_args!("{}", r.line()));
        };
        suite::run(&ctx, &renderer, &suite, run_options, &print)
    };
    let summary = suite::Summary::of(&results);
    let name = dir.display().to_string();
    for (flag, _, mut out) in reports {
        let text = if flag == "--junit" {
            suite::report::junit(&name, &results)
        } else {
            suite::report::html(&name, &results)
        };
        let shown = out.path().display().to_string();
        out.file()
            .write_all(text.as_bytes())
            .with_context(|| format!("writing {shown}"))?;
        out.commit()?;
        let _ = say(format_args!("wrote {shown}"));
    }
    let _ = say(format_args!("{}: {summary}", dir.display()));
    if !summary.success() && summary.failed > 0 {
        let _ = say(format_args!(
            "failure images are in {}; bless intended changes with `vkcurves test {} --bless`",
            run_options.out_dir.display(),
            dir.display()
        ));
    }
    close(ctx)?;
    Ok(if summary.success() { 0 } else { 1 })
}

fn compare(
    expected: &std::path::Path,
    actual: &std::path::Path,
    threshold: Threshold,
    diff: Option<&std::path::Path>,
) -> Result<i32> {
    if let Some(d) = diff {
        for input in [expected, actual] {
            if same_file(d, input) {
                bail!(
                    "--diff {} is {}, an input: give another path",
                    d.display(),
                    input.display()
                );
            }
        }
    }
    let (e, _) = read_png(expected)?;
    let (a, _) = read_png(actual)?;
    let c = vkcurves::compare::compare(&e, &a, threshold)
        .with_context(|| format!("{} vs {}", expected.display(), actual.display()))?;
    if let Some(path) = diff {
        write_png_atomic(
            path,
            &diff_image(&e, &a, threshold.tolerance),
            &[],
            PngCompression::Fast,
        )?;
    }
    let code = if c.matches() { 0 } else { 1 };
    match say(format_args!("{c}")) {
        // The verdict is the exit code; a reader that left does not change it.
        Err(e) if is_broken_pipe(&e) => Ok(code),
        Err(e) => Err(e),
        Ok(()) => Ok(code),
    }
}

/// What `vkcurves eval` was asked for.
struct EvalRequest {
    samples: Option<u32>,
    backend: Backend,
    derivatives: bool,
    format: Format,
    max_samples: u64,
    /// Overrides every curve's `param`.
    param: Option<Param>,
}

fn eval(
    options: &ContextOptions,
    path: &Path,
    request: EvalRequest,
    output: Option<&Path>,
) -> Result<()> {
    let EvalRequest {
        samples,
        backend,
        derivatives,
        format,
        max_samples,
        param,
    } = request;
    // A bad -o fails before any work.
    let mut file = output
        .map(|o| create_output(o, &[path.to_path_buf()]))
        .transpose()?;
    let scene = Scene::load(path)?;
    if let Some(n) = samples {
        if !vkcurves::limits::samples_allowed(i64::from(n)) {
            bail!(
                "--samples must be 1 to {}, got {n}",
                vkcurves::limits::MAX_SAMPLES
            );
        }
    }
    let batch: Vec<_> = scene
        .curves
        .iter()
        .map(|c| {
            (
                &c.curve,
                samples.unwrap_or_else(|| c.sample_count(&scene.canvas, 1.0)),
            )
        })
        .collect();
    // The budget comes before any allocation that scales with it.
    let total: u64 = batch.iter().map(|&(_, n)| u64::from(n)).sum();
    if total > max_samples {
        bail!(
            "the scene asks for {total} samples in all; the limit is {max_samples}: raise it \
             with --max-samples, or ask for fewer curves or samples"
        );
    }
    // Arc-length placement: the parameters at equal length steps, found on the CPU (f64)
    // and evaluated where asked like any others.
    let params: Option<Vec<Vec<f32>>> = scene
        .curves
        .iter()
        .any(|c| param.unwrap_or(c.param) == Param::ArcLength)
        .then(|| {
            scene
                .curves
                .iter()
                .zip(&batch)
                .map(|(c, &(curve, n))| sample_params(curve, n, param.unwrap_or(c.param)))
                .collect()
        });
    let at: Option<Vec<(&vkcurves::Curve, &[f32])>> = params.as_ref().map(|p| {
        batch
            .iter()
            .zip(p)
            .map(|(&(c, _), t)| (c, &t[..]))
            .collect()
    });
    let mut ctx: Option<Context> = None;
    let result = match backend {
        Backend::Cpu => match &at {
            Some(at) => evaluate_cpu_at(at, derivatives)?,
            None => evaluate_cpu(&batch, derivatives)?,
        },
        Backend::Gpu => {
            let ctx = ctx.insert(Context::new(options)?);
            let evaluator = GpuEvaluator::new(ctx, Variant::Fixed)?;
            let r = match &at {
                Some(at) => evaluator.evaluate_at(at, derivatives)?,
                None => evaluator.evaluate(&batch, derivatives)?,
            };
            let messages = ctx.take_validation_messages();
            if !messages.is_empty() {
                bail!("{} Vulkan validation message(s), see above", messages.len());
            }
            r
        }
    };
    let write = |out: &mut dyn Write| -> std::io::Result<()> {
        let mut out = out;
        match format {
            Format::Csv => vkcurves::samples_io::write_csv(&mut out, &result),
            Format::Npy => vkcurves::samples_io::write_npy(&mut out, &result),
        }?;
        out.flush()
    };
    match &mut file {
        Some(f) => {
            let shown = f.path().display().to_string();
            write(f.file()).with_context(|| format!("writing {shown}"))?;
        }
        None => write(&mut std::io::stdout().lock()).context("writing to stdout")?,
    }
    if let Some(f) = file {
        f.commit()?;
    }
    drop(result);
    ctx.map_or(Ok(()), close)
}

/// Destroys the context; with validation on, objects still alive are an error.
fn close(ctx: Context) -> Result<()> {
    let leaks = ctx.close();
    if !leaks.is_empty() {
        bail!(
            "{} Vulkan object(s) outlived the device (validation, see above)",
            leaks.len()
        );
    }
    Ok(())
}

/// Renders each scene with one context and renderer. Returns exit code 1 if any failed.
fn render(
    options: &ContextOptions,
    scenes: &[PathBuf],
    output: Option<&Path>,
    out_dir: Option<&Path>,
    at: Option<(f32, FrameFlags)>,
    render_options: &RenderOptions,
    compression: PngCompression,
) -> Result<i32> {
    if output.is_some() && scenes.len() > 1 {
        bail!(
            "{} scenes but one -o file: use --out-dir DIR for several",
            scenes.len()
        );
    }
    if let Some(dir) = out_dir {
        if !dir.is_dir() {
            bail!("--out-dir {}: not a directory", dir.display());
        }
    }
    let target = |scene: &Path| -> PathBuf {
        match (output, out_dir) {
            (Some(o), _) => o.to_path_buf(),
            (None, Some(d)) => {
                let stem = scene.file_stem().unwrap_or(scene.as_os_str());
                d.join(Path::new(stem).with_extension("png"))
            }
            (None, None) => unreachable!("clap requires -o or --out-dir"),
        }
    };
    // Two scenes with one file name would write one PNG twice.
    let mut names = std::collections::HashSet::new();
    for scene in scenes {
        if !names.insert(target(scene)) {
            bail!(
                "{}: another scene also renders to {}; rename one or render them apart",
                scene.display(),
                target(scene).display()
            );
        }
    }
    // With one scene, a bad -o fails before the context is made.
    let first_out = if scenes.len() == 1 {
        Some(create_output(&target(&scenes[0]), scenes)?)
    } else {
        None
    };
    let ctx = Context::new(options)?;
    let failed = render_all(
        &ctx,
        scenes,
        &target,
        first_out,
        at,
        render_options,
        compression,
    )?;
    close(ctx)?;
    if failed > 0 {
        eprintln!(
            "vkcurves: {failed} of {} scenes failed; the others were written",
            scenes.len()
        );
        return Ok(1);
    }
    Ok(0)
}

/// Renders each scene with one renderer; returns how many failed (each reported on stderr).
fn render_all(
    ctx: &Context,
    scenes: &[PathBuf],
    target: &dyn Fn(&Path) -> PathBuf,
    mut first_out: Option<OutputFile>,
    at: Option<(f32, FrameFlags)>,
    render_options: &RenderOptions,
    compression: PngCompression,
) -> Result<usize> {
    let renderer = Renderer::new(ctx)?;
    let driver = ctx.info().driver_description();
    let mut failed = 0;
    // Many scenes: a progress bar (on a terminal only).
    let bar = if scenes.len() > 1 {
        progress(scenes.len() as u64, "scenes")
    } else {
        indicatif::ProgressBar::hidden()
    };
    for scene_path in scenes {
        let mut one = || -> Result<()> {
            let out = match first_out.take() {
                Some(o) => o,
                None => create_output(&target(scene_path), scenes)?,
            };
            let mut out = out;
            let scene = Scene::load(scene_path)?;
            // Render errors (limits, the device) name the scene; load errors already do.
            let image = match at {
                None => renderer.render(&scene, render_options),
                Some((t, flags)) => {
                    let frame = vkcurves::construction::frame_at(&scene, t, flags.style(&scene));
                    renderer.render_frame(&scene, render_options, &frame)
                }
            }
            .with_context(|| scene_path.display().to_string())?;
            let messages = ctx.take_validation_messages();
            if !messages.is_empty() {
                bail!(
                    "{}: {} Vulkan validation message(s), see above; nothing written",
                    scene_path.display(),
                    messages.len()
                );
            }
            write_png(
                &mut out,
                &image,
                &[("Software", "vkcurves"), ("vkcurves-driver", &driver)],
                compression,
            )?;
            out.commit()?;
            Ok(())
        };
        if let Err(e) = one() {
            if scenes.len() == 1 {
                return Err(e);
            }
            bar.suspend(|| eprintln!("vkcurves: error: {e:#}"));
            failed += 1;
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(failed)
}

fn check(path: &Path, json: bool) -> Result<()> {
    let scene = Scene::load(path)?;
    let reports: Vec<_> = scene
        .curves
        .iter()
        .enumerate()
        .map(|(i, c)| vkcurves::check::check(i, &c.curve))
        .collect();
    let text = if json {
        vkcurves::check::to_json(&reports)
    } else {
        vkcurves::check::to_text(&reports)
    };
    say(format_args!("{}", text.trim_end()))
}

fn info(options: &ContextOptions) -> Result<()> {
    let probe = context::probe(options)?;
    say(format_args!(
        "Vulkan instance version {}",
        vkcurves::vk::conv::api_version_string(probe.instance_version)
    ))?;
    if probe.devices.is_empty() {
        say(format_args!(
            "no devices (install a driver: apt-get install -y mesa-vulkan-drivers)"
        ))?;
    }
    for d in &probe.devices {
        let chosen = if probe.chosen.as_ref().ok() == Some(&d.index) {
            "  <- chosen"
        } else {
            ""
        };
        say(format_args!(
            "{}: {} [{}], Vulkan {}, driver {} ({}){}{}",
            d.index,
            d.name,
            vkcurves::vk::conv::device_type_name(d.device_type),
            vkcurves::vk::conv::api_version_string(d.api_version),
            d.driver_name,
            d.driver_info,
            if d.usable {
                ""
            } else {
                ", unusable: needs Vulkan 1.3"
            },
            chosen
        ))?;
    }
    if let Err(e) = &probe.chosen {
        say(format_args!("no device chosen: {e}"))?;
    }
    say(format_args!(
        "choose with --device INDEX|NAME or VKCURVES_DEVICE"
    ))?;
    Ok(())
}
