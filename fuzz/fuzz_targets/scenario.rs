//! libFuzzer target: `fuzz_targets::scenario`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_targets::scenario(data));
