#![no_main]
//! libFuzzer target: `cargo +nightly fuzz run scenario_toml` (harness in tests/fuzz_harness).

#[path = "../../tests/fuzz_harness/mod.rs"]
mod fuzz_harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_harness::scenario_toml(data));
