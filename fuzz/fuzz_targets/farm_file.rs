//! libFuzzer target: `fuzz_targets::farm_file`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_targets::farm_file(data));
