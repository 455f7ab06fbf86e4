//! `[test]` tables (first byte even) and SVG path data (odd)
//! (`vkcurves::testing::fuzzing::test_and_path`).
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| vkcurves::testing::fuzzing::test_and_path(data));
