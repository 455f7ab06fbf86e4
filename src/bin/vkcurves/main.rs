//! The `vkcurves` command line: evaluate, render and compare curves of the OpenGL
//! SuperBible's chapter 4 on Vulkan.

mod animate;
mod args;
mod check;
mod compare;
mod eval;
mod fit;
mod flags;
mod info;
mod io;
mod offset;
mod render;
mod split;
mod test;
#[cfg(feature = "view")]
mod view;

use anyhow::Result;
use args::{BlessArg, Cli, Command, Compression, MetricArg, ParamArg, Stage};
use clap::Parser;
use eval::EvalRequest;
use io::is_broken_pipe;
use vkcurves::compare::Threshold;
use vkcurves::io::PngCompression;
use vkcurves::sampling::Param;
use vkcurves::suite;
use vkcurves::{EvalStage, RenderOptions};

fn main() {
    let cli = Cli::parse();
    if cli.timings() {
        io::start_timings();
    }
    on_signals(cli.is_view());
    // `compare` and `test` have their own exit codes: 1 is a mismatch, so their errors exit
    // with 2.
    let error_code = if matches!(cli.command, Command::Compare { .. } | Command::Test { .. }) {
        2
    } else {
        1
    };
    let result = run(cli);
    io::print_timings();
    match result {
        Ok(code) => std::process::exit(code),
        // The reader went away (`vkcurves eval ... | head`): nothing more to say, as for
        // other Unix tools.
        Err(e) if is_broken_pipe(&e) => std::process::exit(0),
        Err(e) => {
            eprintln!("vkcurves: error: {}{}", io::one_line(&e), io::hint(&e));
            std::process::exit(error_code);
        }
    }
}

/// SIGINT (Ctrl-C), SIGTERM or SIGHUP mid-write: remove the unfinished temporary files (no
/// output is created or put in place after that, on any thread), say on stderr which files
/// were written before the signal (a `test --bless` may have replaced references whose lines
/// were not printed yet), and exit 128 + the signal's number (130, 143, 129), as a shell
/// reports a process the signal killed. A viewer is closed by them (that is how it ends): it
/// tears down and exits 0.
fn on_signals(view: bool) {
    let interrupted = move |code: i32| {
        let written = vkcurves::io::remove_unfinished();
        if !written.is_empty() && !view {
            use std::io::Write as _;
            let list: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
            let _ = writeln!(
                std::io::stderr().lock(),
                "vkcurves: interrupted; written before the signal ({}): {}",
                list.len(),
                list.join(" ")
            );
        }
        #[cfg(feature = "view")]
        if view {
            return view::interrupt();
        }
        let _ = view;
        std::process::exit(code);
    };
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        if let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
            std::thread::spawn(move || {
                for signal in signals.forever() {
                    interrupted(128 + signal);
                }
            });
        }
    }
    #[cfg(not(unix))]
    let _ = ctrlc::set_handler(move || interrupted(130));
}

fn run(cli: Cli) -> Result<i32> {
    let options = args::context_options(cli.device)?;
    let done = |r: Result<()>| r.map(|()| 0);
    match cli.command {
        Command::Eval {
            scene,
            samples,
            backend,
            derivatives,
            curvature,
            output,
            format,
            max_samples,
            param,
            timings: _,
        } => done(eval::eval(
            &options,
            &scene,
            EvalRequest {
                samples,
                backend,
                output: match (curvature, derivatives) {
                    (true, _) => vkcurves::EvalOutput::Curvature,
                    (false, d) => d.into(),
                },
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
            width,
            height,
            control_polygon,
            at,
            frame,
            show,
            timings: _,
        } => {
            if output.is_none() && out_dir.is_none() {
                usage_error(
                    "render",
                    "render needs -o OUT.png (or OUT.svg, or - for a PNG on stdout) for one \
                     scene, or --out-dir DIR to write each scene as DIR/NAME.png",
                );
            }
            if at.is_none()
                && (frame.construction
                    || frame.ghost
                    || frame.constant_speed
                    || frame.curve.is_some())
            {
                // A usage error: clap's message format and exit code 2, with render's usage.
                usage_error(
                    "render",
                    "--construction, --ghost, --constant-speed and --curve draw a frame: give --at T",
                );
            }
            render::render(
                &options,
                &scenes,
                output.as_deref(),
                out_dir.as_deref(),
                render::Frame {
                    size: match (width, height) {
                        (Some(w), _) => Some(render::Size::Width(w)),
                        (_, Some(h)) => Some(render::Size::Height(h)),
                        _ => None,
                    },
                    at: at.map(|t| (t, frame)),
                },
                &RenderOptions {
                    msaa,
                    scale,
                    control_polygon,
                    eval_stage: match eval_stage {
                        Stage::Compute => EvalStage::Compute,
                        Stage::Vertex => EvalStage::Vertex,
                    },
                    overlays: show.overlays(),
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
        } => compare::compare(
            &expected,
            &actual,
            Threshold {
                tolerance: threshold,
                budget,
            },
            diff.as_deref(),
        ),
        Command::Check { scene, json } => done(check::check(&scene, json)),
        Command::Nearest {
            scene,
            x,
            y,
            curve,
            points,
            json,
        } => done(check::nearest(
            &scene,
            x.zip(y),
            points.as_deref(),
            curve,
            json,
        )),
        Command::Info => done(info::info(&options)),
        Command::Split {
            scene,
            curve,
            at,
            output,
        } => done(split::split(&scene, curve, &at, &output)),
        Command::Offset {
            scene,
            distance,
            tolerance,
            curve,
            output,
        } => done(offset::offset(&scene, distance, tolerance, curve, &output)),
        Command::Fit {
            points,
            points_from,
            curve,
            tolerance,
            kind,
            closed,
            corner_angle,
            output,
        } => {
            let source = match (points, points_from) {
                (_, Some(scene)) => fit::Source::Scene { scene, curve },
                (Some(p), None) => fit::Source::Csv(p),
                (None, None) => unreachable!("clap requires POINTS.csv or --points-from"),
            };
            let kind = match kind {
                args::FitKindArg::BezierSpline => vkcurves::fit::FitKind::BezierSpline,
                args::FitKindArg::CatmullRom => vkcurves::fit::FitKind::CatmullRom,
            };
            done(fit::fit(
                &source,
                tolerance,
                kind,
                closed,
                corner_angle,
                &output,
            ))
        }
        Command::Animate {
            scene,
            output,
            frames,
            fps,
            frame,
            show,
            msaa,
            scale,
            control_polygon,
            png_compression,
            timings: _,
        } => done(animate::animate(
            &options,
            &scene,
            &output,
            (frames, fps, frame),
            RenderOptions {
                msaa,
                scale,
                control_polygon,
                overlays: show.overlays(),
                ..RenderOptions::default()
            },
            compression(png_compression),
        )),
        #[cfg(feature = "view")]
        Command::View {
            scene,
            at,
            frame,
            show,
            control_polygon,
            msaa,
            eval_stage,
            scale,
            screenshot_dir,
            screenshot_on_idle,
            idle_screenshots,
            frame_times,
        } => view::view(
            &options,
            view::ViewArgs {
                scene,
                at,
                frame,
                render: RenderOptions {
                    msaa,
                    scale,
                    control_polygon,
                    eval_stage: match eval_stage {
                        Stage::Compute => EvalStage::Compute,
                        Stage::Vertex => EvalStage::Vertex,
                    },
                    overlays: show.overlays(),
                },
                screenshot_dir,
                screenshot_on_idle,
                idle_screenshots,
                frame_times,
            },
        ),
        Command::Test {
            dir,
            bless,
            bless_default,
            filter,
            shard,
            junit,
            json,
            html,
            jobs,
            metric,
            out,
            timings: _,
        } => test::test(
            &options,
            &test::Request {
                dir: &dir,
                filter: filter.as_deref(),
                shard,
                junit: junit.as_deref(),
                json: json.as_deref(),
                html: html.as_deref(),
            },
            &suite::RunOptions {
                metric: match metric {
                    MetricArg::Tolerance => suite::Metric::Tolerance,
                    MetricArg::Flip => suite::Metric::Flip,
                },
                bless: bless.map(|b| match b {
                    BlessArg::Missing => suite::BlessMode::Missing,
                    BlessArg::Changed => suite::BlessMode::Changed,
                    BlessArg::All => suite::BlessMode::All,
                }),
                bless_default,
                jobs: jobs.map_or_else(
                    || std::thread::available_parallelism().map_or(1, |n| n.get().min(8)),
                    usize::from,
                ),
                out_dir: out,
                keep_images: html.is_some(),
            },
        ),
    }
}

/// A usage error of `command` (clap's format, that subcommand's usage line, exit code 2).
fn usage_error(command: &str, message: &str) -> ! {
    use clap::CommandFactory;
    let mut cli = Cli::command();
    cli.build();
    match cli.find_subcommand_mut(command) {
        Some(sub) => sub
            .error(clap::error::ErrorKind::MissingRequiredArgument, message)
            .exit(),
        None => cli
            .error(clap::error::ErrorKind::MissingRequiredArgument, message)
            .exit(),
    }
}

fn compression(c: Compression) -> PngCompression {
    match c {
        Compression::Fast => PngCompression::Fast,
        Compression::Balanced => PngCompression::Balanced,
        Compression::High => PngCompression::High,
    }
}
