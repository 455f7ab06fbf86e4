//! PNG bytes -> decode as `vkcurves compare` does (`vkcurves::fuzzing::png`).
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| vkcurves::fuzzing::png(data));
