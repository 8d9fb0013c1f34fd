//! libFuzzer target: `fuzz_targets::ssp`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_targets::ssp(data));
