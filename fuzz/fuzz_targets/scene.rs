//! Scene text -> parse, sample counts, CPU evaluation (`vkcurves::testing::fuzzing::scene`).
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| vkcurves::testing::fuzzing::scene(data));
