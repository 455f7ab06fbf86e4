//! The one test binary that touches Vulkan. All tests share one [`Context`] (validation on)
//! through [`common::gpu`]; any validation warning or error fails the test that caused it.
//! Without a Vulkan device these tests fail: they are never skipped.

mod animate;
mod cli;
mod common;
mod eval;
mod examples;
mod fill;
mod full_disk;
mod golden;
mod making;
mod render;
mod stroke;
mod suite;
mod svg;
mod teardown;
mod timings;
mod view;
mod width;
