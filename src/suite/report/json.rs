//! The run as JSON (`vkcurves test --json FILE`), schema [`JSON_SCHEMA`]:
//!
//! ```text
//! {
//!   "schema": "vkcurves-test/1",
//!   "suite": "tests/golden",                  DIR as given
//!   "driver": "llvmpipe (LLVM 15.0.6, 256 bits), llvmpipe Mesa 22.3.6 (LLVM 15.0.6)",
//!   "driver_tag": "llvmpipe",                 NAME@DRIVER.png's DRIVER
//!   "metric": "tolerance" | "flip",
//!   "shard": {"index": 1, "count": 2} | null,
//!   "summary": {"cases": 3, "passed": 1, "failed": 1, "errors": 1, "blessed": 0},
//!   "seconds": 0.42,                          wall clock of the whole run
//!   "cases": [{                               in name order
//!     "name": "sub/c",                        path under DIR without .toml
//!     "verdict": "pass" | "fail" | "error" | "blessed",
//!     "message": "..." | null,                why it failed or erred (the printed line's text)
//!     "case_file": "...", "scene_file": "...",
//!     "reference": {"path": "...", "per_driver": false, "made_with": "..." | null} | null,
//!     "blessed": {"path": "...", "bytes": 2203, "was": "missing" | "unreadable" | "failing"
//!                 | "passing"} | null,
//!     "metric": {"kind": "tolerance", "pixels": 252, "ignored": 4, "differing": 0,
//!                "allowed": 0, "tolerance": 2, "max_channel_diff": 0, "mean_abs_diff": 0.0}
//!             | {"kind": "flip", "mean": 0.0012, "threshold": 0.005} | null,
//!     "threshold": {"tolerance": 2, "budget": {"pixels": 25} | {"percent": 0.1},
//!                   "flip_threshold": 0.005, "reason": "..." | null},
//!     "ignore": [[x, y, width, height], ...],
//!     "images": {"expected": "..." | null, "actual": "..." | null, "diff": "..." | null},
//!     "seconds": {"render": 0.004, "check": 0.001, "total": 0.005}
//!   }]
//! }
//! ```
//!
//! `reference` is null where the case never reached its reference (an unreadable case or
//! scene, a failed render); `metric` where no comparison ran (a missing, unreadable or
//! resized reference). `images` are the failure images written under `--out`. Paths are
//! as the runner shows them (lossy where not UTF-8). Fields may be added in a later version
//! of the same schema; none is removed or changes meaning without a new schema name.

use super::About;
use crate::suite::compare::Budget;
use crate::suite::{CaseResult, Measure, Metric, Outcome, Summary};
use serde_json::{json, Value};
use std::path::Path;

/// The `schema` field of [`json()`]'s output.
pub const JSON_SCHEMA: &str = "vkcurves-test/1";

/// An f32 as the shortest decimal that reads back as it (0.005, not 0.004999999888).
fn short(v: f32) -> Value {
    json!(v.to_string().parse::<f64>().unwrap_or(f64::from(v)))
}

fn path(p: &Path) -> Value {
    Value::String(p.display().to_string())
}

/// The run as JSON text (pretty-printed), in the schema of this module's documentation.
pub fn json(about: &About, results: &[CaseResult]) -> String {
    let s = Summary::of(results);
    let cases: Vec<Value> = results.iter().map(case).collect();
    let doc = json!({
        "schema": JSON_SCHEMA,
        "suite": about.suite,
        "driver": about.driver,
        "driver_tag": about.driver_tag,
        "metric": match about.metric {
            Metric::Tolerance => "tolerance",
            Metric::Flip => "flip",
        },
        "shard": about.shard.map(|s| json!({"index": s.index, "count": s.count})),
        "summary": {
            "cases": results.len(),
            "passed": s.passed,
            "failed": s.failed,
            "errors": s.errors,
            "blessed": s.blessed,
        },
        "seconds": about.seconds,
        "cases": cases,
    });
    let mut text = serde_json::to_string_pretty(&doc).expect("JSON of plain values");
    text.push('\n');
    text
}

fn case(r: &CaseResult) -> Value {
    let settings = &r.case.settings;
    let image = |kind: &str| {
        r.pictures
            .written()
            .find(|(k, _)| *k == kind)
            .map(|(_, p)| path(&p.path))
    };
    let blessed = match &r.outcome {
        Outcome::Blessed {
            bytes,
            was,
            path: p,
        } => json!({
            "path": path(p),
            "bytes": bytes,
            "was": was.strip_prefix("was ").unwrap_or(was),
        }),
        _ => Value::Null,
    };
    let metric = r.measure.as_ref().map(|m| match m {
        Measure::Tolerance {
            comparison: c,
            ignored,
        } => json!({
            "kind": "tolerance",
            "pixels": u64::from(c.width) * u64::from(c.height) - ignored,
            "ignored": ignored,
            "differing": c.differing,
            "allowed": c.allowed,
            "tolerance": c.threshold.tolerance,
            "max_channel_diff": c.max_channel_diff,
            "mean_abs_diff": c.mean_abs_diff,
        }),
        Measure::Flip { mean, threshold } => json!({
            "kind": "flip",
            "mean": short(*mean),
            "threshold": short(*threshold),
        }),
    });
    json!({
        "name": r.case.name,
        "verdict": r.verdict().to_lowercase(),
        "message": r.message(),
        "case_file": path(&r.case.case_file),
        "scene_file": path(&r.case.scene_file),
        "reference": r.reference.as_ref().map(|u| json!({
            "path": path(&u.path),
            "per_driver": u.per_driver,
            "made_with": u.made_with,
        })),
        "blessed": blessed,
        "metric": metric,
        "threshold": {
            "tolerance": settings.threshold.tolerance,
            "budget": match settings.threshold.budget {
                Budget::Pixels(n) => json!({"pixels": n}),
                Budget::Percent(p) => json!({"percent": p}),
            },
            "flip_threshold": short(settings.flip_threshold),
            "reason": settings.reason,
        },
        "ignore": settings
            .ignore
            .iter()
            .map(|g| json!([g.x, g.y, g.width, g.height]))
            .collect::<Vec<_>>(),
        "images": {
            "expected": image("expected"),
            "actual": image("actual"),
            "diff": image("diff"),
        },
        "seconds": {
            "render": r.render_seconds,
            "check": r.check_seconds,
            "total": r.seconds(),
        },
    })
}
