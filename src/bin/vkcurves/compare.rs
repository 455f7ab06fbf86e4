//! `vkcurves compare`.

use crate::io::{is_broken_pipe, same_file, say};
use anyhow::{bail, Result};
use vkcurves::compare::{diff_image, Threshold};
use vkcurves::io::{read_png, write_png_atomic, PngCompression};

pub(crate) fn compare(
    expected: &std::path::Path,
    actual: &std::path::Path,
    threshold: Threshold,
    diff: Option<&std::path::Path>,
) -> Result<i32> {
    if let Some(d) = diff {
        crate::io::refuse_stdout("--diff", d, "stdout carries the verdict")?;
        crate::io::check_extension("--diff", d, &["png"], "the diff is a PNG", false)?;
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
    // Images of different sizes are a mismatch (exit 1), as in `test`; --diff shows the
    // overlap.
    let verdict = match vkcurves::compare::compare(&e, &a, threshold) {
        Ok(c) => (c.matches(), c.to_string()),
        Err(size) => (false, format!("MISMATCH: {size}")),
    };
    if let Some(path) = diff {
        write_png_atomic(
            path,
            &diff_image(&e, &a, threshold.tolerance),
            &[],
            PngCompression::Fast,
        )?;
    }
    let code = if verdict.0 { 0 } else { 1 };
    match say(format_args!("{}", verdict.1)) {
        // The verdict is the exit code; a reader that left does not change it.
        Err(e) if is_broken_pipe(&e) => Ok(code),
        Err(e) => Err(e),
        Ok(()) => Ok(code),
    }
}
