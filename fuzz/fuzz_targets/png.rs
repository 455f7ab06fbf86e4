//! PNG bytes -> decode as `vkcurves compare` does (`vkcurves::testing::fuzzing::png`).
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| vkcurves::testing::fuzzing::png(data));
