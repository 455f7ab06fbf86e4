//! Scene text -> parse, sample counts, CPU evaluation (`vkcurves::fuzzing::scene`).
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| vkcurves::fuzzing::scene(data));
