#![no_main]
//! libFuzzer target: `cargo +nightly fuzz run fmi_calls` (harness in tests/fuzz_harness).

#[path = "../../tests/fuzz_harness/mod.rs"]
mod fuzz_harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_harness::fmi_calls(data));
