//! [`Timings`]: where a job's time goes, stage by stage (`--timings` on the command line).
//!
//! A [`Timings`] accumulates named stages: wall time measured on the CPU clock
//! ([`std::time::Instant`]) around each piece of work, and, for work submitted to the GPU, the
//! time the device itself reports from timestamp queries where its queue has them
//! (`timestampValidBits > 0`; lavapipe's has 64 bits at 1 ns a tick). Give one to a
//! [`crate::Renderer`] or an [`crate::Evaluator`] (`set_timings`) and they record their stages
//! into it: `sampling` (the draw list: sample counts and dash intervals), `pipelines`
//! (compiled at first use), `upload` (buffers, inputs and descriptor sets), `eval` (the
//! compute pass), `binning` (segments into tiles, on the CPU), `raster` (the tile or quad
//! rasterizer's submission), `readback` (the image out of mapped memory, alpha made
//! straight); the command line adds `context`, `parse`, `encode`, `write` and `teardown`.
//!
//! Stages nest: time spent in a stage opened inside another one on the same thread counts
//! for the inner stage only, so a thread's stages never overlap and, with the time outside
//! any stage, add up to the wall time since [`Timings::new`]. Stages recorded on other
//! threads (the animation's encoder, a suite's comparison workers) run beside those and are
//! listed apart.
//!
//! ```
//! use std::time::Duration;
//! let timings = vkcurves::Timings::new();
//! {
//!     let _outer = timings.stage("render");
//!     timings.time("encode", || std::thread::sleep(Duration::from_millis(2)));
//! }
//! timings.add("write", Duration::from_millis(1));
//! let stages = timings.stages();
//! let names: Vec<_> = stages.iter().map(|s| s.name).collect();
//! assert_eq!(names, ["render", "encode", "write"]);
//! // The inner stage's time is not counted twice: the stages fit in the whole.
//! let sum: Duration = stages.iter().map(|s| s.wall).sum();
//! assert!(sum <= timings.elapsed() + Duration::from_millis(1));
//! assert!(stages[1].wall >= Duration::from_millis(2));
//! // One line per stage, then what was outside any stage and the total.
//! let report = timings.report();
//! assert!(report.lines().any(|l| l.starts_with("timings: encode")));
//! assert!(report.lines().any(|l| l.starts_with("timings: total")));
//! ```

use crate::gpu::vk::command::{submit_and_wait, submit_and_wait_timed, GpuSpans, Recorder};
use crate::gpu::vk::{Context, VkError};
use std::cell::RefCell;
use std::fmt::Write as _;
use std::marker::PhantomData;
use std::sync::Mutex;
use std::thread::ThreadId;
use std::time::{Duration, Instant};

/// One stage's accumulated time ([`Timings::stages`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Stage {
    /// The stage's name, e.g. `"binning"`.
    pub name: &'static str,
    /// Wall time spent in the stage, stages nested in it on the same thread excluded (zero
    /// for a stage that only the GPU reported).
    pub wall: Duration,
    /// Time the GPU reported for the stage's work from timestamp queries, if it did.
    pub gpu: Option<Duration>,
    /// How many times the stage was entered (or its time added): the larger of its wall
    /// and its GPU records.
    pub calls: u32,
    /// Whether the stage ran on a thread other than the one that made the [`Timings`], beside
    /// the others (its time overlaps theirs).
    pub beside: bool,
}

/// Named stages' wall (and GPU) times, accumulated from any thread; see the [module
/// docs](self).
#[derive(Debug)]
pub struct Timings {
    start: Instant,
    thread: ThreadId,
    stages: Mutex<Vec<Acc>>,
    /// Where GPU times come from, once a submission has been timed.
    gpu_clock: Mutex<Option<String>>,
}

/// A stage's sums so far.
#[derive(Debug)]
struct Acc {
    name: &'static str,
    beside: bool,
    wall: Duration,
    gpu: Option<Duration>,
    wall_calls: u32,
    gpu_calls: u32,
}

impl Default for Timings {
    fn default() -> Self {
        Timings::new()
    }
}

thread_local! {
    /// The stages open on this thread, innermost last: the [`Timings`] each belongs to (by
    /// address) and the time spent so far in stages nested inside it.
    static OPEN: RefCell<Vec<(usize, Duration)>> = const { RefCell::new(Vec::new()) };
}

/// Times a stage until dropped ([`Timings::stage`]). Not `Send`: it must end on the thread
/// where it began, as nesting is tracked per thread.
#[must_use = "the stage ends when the guard is dropped"]
pub struct StageGuard<'t> {
    timings: &'t Timings,
    name: &'static str,
    start: Instant,
    depth: usize,
    _not_send: PhantomData<*const ()>,
}

impl Drop for StageGuard<'_> {
    fn drop(&mut self) {
        let elapsed = self.start.elapsed();
        let me = self.timings as *const Timings as usize;
        let nested = OPEN.with(|open| {
            let mut open = open.borrow_mut();
            let nested = open.get(self.depth).map_or(Duration::ZERO, |e| e.1);
            // (Truncating also drops entries of guards leaked inside this one.)
            open.truncate(self.depth);
            if let Some(parent) = open.iter_mut().rev().find(|e| e.0 == me) {
                parent.1 += elapsed;
            }
            nested
        });
        self.timings
            .record(self.name, elapsed.saturating_sub(nested), None);
    }
}

impl Timings {
    /// Starts the clock: [`Timings::elapsed`] and the report's total count from here.
    pub fn new() -> Timings {
        Timings {
            start: Instant::now(),
            thread: std::thread::current().id(),
            stages: Mutex::new(Vec::new()),
            gpu_clock: Mutex::new(None),
        }
    }

    /// Times stage `name` until the guard is dropped, excluding stages opened inside it on
    /// this thread.
    pub fn stage(&self, name: &'static str) -> StageGuard<'_> {
        // Listed from its start, so the report follows the order stages begin in.
        self.entry(name, |_| ());
        let depth = OPEN.with(|open| {
            let mut open = open.borrow_mut();
            open.push((self as *const Timings as usize, Duration::ZERO));
            open.len() - 1
        });
        StageGuard {
            timings: self,
            name,
            start: Instant::now(),
            depth,
            _not_send: PhantomData,
        }
    }

    /// Runs `f` as stage `name` ([`Timings::stage`]).
    pub fn time<T>(&self, name: &'static str, f: impl FnOnce() -> T) -> T {
        let _stage = self.stage(name);
        f()
    }

    /// Adds `wall` to stage `name`, measured by the caller (not subtracted from an open
    /// stage: add only time spent outside the stages).
    pub fn add(&self, name: &'static str, wall: Duration) {
        self.record(name, wall, None);
    }

    /// Adds GPU time (from timestamp queries) to stage `name`.
    pub fn add_gpu(&self, name: &'static str, gpu: Duration) {
        self.record(name, Duration::ZERO, Some(gpu));
    }

    /// Runs `f` on stage `name`'s sums for this thread (made, empty, if new).
    fn entry(&self, name: &'static str, f: impl FnOnce(&mut Acc)) {
        let beside = std::thread::current().id() != self.thread;
        let mut stages = self.stages.lock().unwrap_or_else(|e| e.into_inner());
        let at = match stages
            .iter()
            .position(|s| s.name == name && s.beside == beside)
        {
            Some(at) => at,
            None => {
                stages.push(Acc {
                    name,
                    beside,
                    wall: Duration::ZERO,
                    gpu: None,
                    wall_calls: 0,
                    gpu_calls: 0,
                });
                stages.len() - 1
            }
        };
        f(&mut stages[at]);
    }

    fn record(&self, name: &'static str, wall: Duration, gpu: Option<Duration>) {
        self.entry(name, |s| match gpu {
            Some(g) => {
                s.gpu = Some(s.gpu.unwrap_or_default() + g);
                s.gpu_calls += 1;
            }
            None => {
                s.wall += wall;
                s.wall_calls += 1;
            }
        });
    }

    /// Says where GPU times come from (or why there are none), for the report.
    pub(crate) fn set_gpu_clock(&self, text: String) {
        let mut clock = self.gpu_clock.lock().unwrap_or_else(|e| e.into_inner());
        clock.get_or_insert(text);
    }

    /// Every stage so far, in the order each first began (or had time added).
    pub fn stages(&self) -> Vec<Stage> {
        self.stages
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .iter()
            .map(|a| Stage {
                name: a.name,
                wall: a.wall,
                gpu: a.gpu,
                calls: a.wall_calls.max(a.gpu_calls),
                beside: a.beside,
            })
            .collect()
    }

    /// Wall time since [`Timings::new`].
    pub fn elapsed(&self) -> Duration {
        self.start.elapsed()
    }

    /// The stages as lines of text, each starting `timings: `: a header, one line per stage
    /// (wall ms, GPU ms where the device reported them, calls), the time outside any stage,
    /// the total since [`Timings::new`], the stages that ran beside them on other threads,
    /// and where the times come from.
    pub fn report(&self) -> String {
        let total = self.elapsed();
        let stages = self.stages();
        let ms = |d: Duration| format!("{:.3}", d.as_secs_f64() * 1e3);
        let mut out = String::new();
        let mut line = |name: &str, wall: String, gpu: String, calls: String| {
            let _ = writeln!(out, "timings: {name:<18} {wall:>10} {gpu:>10} {calls:>6}");
        };
        line("stage", "wall ms".into(), "GPU ms".into(), "calls".into());
        let gpu = |s: &Stage| s.gpu.map_or("-".into(), ms);
        // A stage with GPU time only ran inside another stage's submission.
        let wall = |s: &Stage| {
            if s.wall.is_zero() && s.gpu.is_some() {
                "-".to_string()
            } else {
                ms(s.wall)
            }
        };
        let mut in_stages = Duration::ZERO;
        for s in stages.iter().filter(|s| !s.beside) {
            in_stages += s.wall;
            line(s.name, wall(s), gpu(s), s.calls.to_string());
        }
        line(
            "(outside stages)",
            ms(total.saturating_sub(in_stages)),
            String::new(),
            String::new(),
        );
        line("total", ms(total), String::new(), String::new());
        for s in stages.iter().filter(|s| s.beside) {
            let name = format!("{} (beside)", s.name);
            line(&name, wall(s), gpu(s), s.calls.to_string());
        }
        let clock = self
            .gpu_clock
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone();
        let _ = writeln!(
            out,
            "timings: wall times from the CPU clock; {}",
            clock.as_deref().unwrap_or("no GPU work was timed")
        );
        if stages.iter().any(|s| s.wall.is_zero() && s.gpu.is_some()) {
            let _ = writeln!(
                out,
                "timings: a stage with GPU time but no wall time ran inside another stage's \
                 submission (its wall time is that stage's)"
            );
        }
        if stages.iter().any(|s| s.beside) {
            let _ = writeln!(
                out,
                "timings: \"(beside)\" stages ran on other threads at the same time as the \
                 ones above, so they are not part of the total"
            );
        }
        out
    }
}

impl std::fmt::Display for Timings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.report())
    }
}

/// A guard timing `name` when there are timings: the renderer's and evaluator's one-line
/// instrumentation.
pub(crate) fn stage<'t>(
    timings: Option<&'t Timings>,
    name: &'static str,
) -> Option<StageGuard<'t>> {
    timings.map(|t| t.stage(name))
}

/// Runs `f` as stage `name` when there are timings.
pub(crate) fn time<T>(timings: Option<&Timings>, name: &'static str, f: impl FnOnce() -> T) -> T {
    let _stage = stage(timings, name);
    f()
}

/// [`submit_and_wait`] timed as stage `stage`: its wall time, and with timings on a device
/// whose queue has timestamps, the GPU time of each span the recording marks (the first is
/// `first_span`, each [`Recorder::span`] starts another).
pub(crate) fn submit<'a>(
    ctx: &'a Context,
    timings: Option<&Timings>,
    (stage, first_span): (&'static str, &'static str),
    record: impl FnOnce(&Recorder<'a>),
) -> Result<(), VkError> {
    let Some(t) = timings else {
        return submit_and_wait(ctx, record);
    };
    let _stage = t.stage(stage);
    match submit_and_wait_timed(ctx, first_span, record)? {
        GpuSpans::Timed { spans, clock } => {
            t.set_gpu_clock(clock);
            for (span, gpu) in spans {
                t.add_gpu(span, gpu);
            }
        }
        GpuSpans::Unsupported(why) => t.set_gpu_clock(format!(
            "no GPU times: {why}, so the GPU stages are wall times on the CPU clock"
        )),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: Duration = Duration::from_millis(1);

    #[test]
    fn stages_accumulate_in_first_seen_order() {
        let t = Timings::new();
        t.add("parse", 3 * MS);
        t.add("eval", 2 * MS);
        t.add("parse", 4 * MS);
        t.add_gpu("eval", MS);
        t.add_gpu("eval", MS);
        let s = t.stages();
        assert_eq!(s.len(), 2);
        assert_eq!(
            (s[0].name, s[0].wall, s[0].gpu, s[0].calls),
            ("parse", 7 * MS, None, 2)
        );
        // One wall record and two GPU ones: entered twice.
        assert_eq!(
            (s[1].name, s[1].wall, s[1].gpu, s[1].calls),
            ("eval", 2 * MS, Some(2 * MS), 2)
        );
    }

    /// Nested stages are exclusive: outer + inner is the outer's whole, never more; so a
    /// thread's stages fit in the elapsed time.
    #[test]
    fn nested_stages_are_not_counted_twice() {
        let t = Timings::new();
        let outer_start = Instant::now();
        {
            let _outer = t.stage("outer");
            std::thread::sleep(2 * MS);
            {
                let _inner = t.stage("inner");
                std::thread::sleep(5 * MS);
                let _deeper = t.stage("deeper");
                std::thread::sleep(MS);
            }
            std::thread::sleep(MS);
        }
        let outer_whole = outer_start.elapsed();
        let s = t.stages();
        let names: Vec<_> = s.iter().map(|s| s.name).collect();
        assert_eq!(names, ["outer", "inner", "deeper"]);
        let sum: Duration = s.iter().map(|s| s.wall).sum();
        assert!(sum <= outer_whole, "{sum:?} > {outer_whole:?}");
        assert!(sum <= t.elapsed());
        // Each stage's exclusive time is at least what it slept itself.
        assert!(
            s[2].wall >= MS && s[1].wall >= 5 * MS && s[0].wall >= 3 * MS,
            "{s:?}"
        );
        // The inner sleeps are not in the outer's exclusive time.
        let inclusive_outer = s[0].wall + s[1].wall + s[2].wall;
        assert!(s[0].wall < inclusive_outer - 5 * MS);
    }

    /// Stages of two Timings on one thread nest independently of each other.
    #[test]
    fn nesting_is_per_timings() {
        let (a, b) = (Timings::new(), Timings::new());
        {
            let _a = a.stage("a");
            let _b = b.stage("b");
            std::thread::sleep(2 * MS);
        }
        // `b` is not nested in `a`'s stage as far as `a` knows: a's wall is its whole.
        assert!(a.stages()[0].wall >= 2 * MS);
        assert!(b.stages()[0].wall >= 2 * MS);
    }

    #[test]
    fn other_threads_are_beside() {
        let t = Timings::new();
        t.add("render", 5 * MS);
        std::thread::scope(|s| {
            s.spawn(|| t.add("encode", 7 * MS));
        });
        let st = t.stages();
        assert_eq!(
            st.iter().map(|s| (s.name, s.beside)).collect::<Vec<_>>(),
            [("render", false), ("encode", true)]
        );
        let report = t.report();
        assert!(report.contains("timings: encode (beside)"), "{report}");
        assert!(report.contains("not part of the total"), "{report}");
    }

    #[test]
    fn report_lists_every_stage_and_the_rest() {
        let t = Timings::new();
        t.add("parse", 2 * MS);
        t.add_gpu("raster", 3 * MS);
        t.set_gpu_clock("GPU times from timestamp queries".into());
        let r = t.report();
        let lines: Vec<&str> = r.lines().collect();
        assert!(lines.iter().all(|l| l.starts_with("timings: ")), "{r}");
        assert!(
            lines[1].starts_with("timings: parse") && lines[1].contains("2.000"),
            "{r}"
        );
        assert!(
            lines[2].starts_with("timings: raster") && lines[2].contains("3.000"),
            "{r}"
        );
        assert!(r.contains("inside another stage's submission"), "{r}");
        assert!(lines[3].starts_with("timings: (outside stages)"), "{r}");
        assert!(lines[4].starts_with("timings: total"), "{r}");
        assert!(r.contains("from timestamp queries"), "{r}");
        assert!(!r.contains("beside"), "{r}");
    }
}
