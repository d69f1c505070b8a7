//! Bounded property-based fuzzing (issue 19) on stable Rust: the harnesses of
//! `tests/fuzz_harness` (also the `cargo fuzz` targets in `fuzz/`) on random bytes, 4 096
//! cases of each parser and 1 024 call sequences and states, so CI runs them in about a
//! second. `PROPTEST_CASES=N` runs N of each.

mod fuzz_harness;

use proptest::prelude::*;

fn config(cases: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(cases);
    ProptestConfig {
        cases,
        // Inputs are byte strings: shrinking them is cheap and the reported case minimal.
        max_shrink_iters: 2_000,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config(4096))]

    #[test]
    fn scenario_parser(data in proptest::collection::vec(any::<u8>(), 0..600)) {
        fuzz_harness::scenario_toml(&data);
    }

    #[test]
    fn gfc_loader(data in proptest::collection::vec(any::<u8>(), 0..600)) {
        fuzz_harness::gfc(&data);
    }

    #[test]
    fn ephemeris_loader(data in proptest::collection::vec(any::<u8>(), 0..400)) {
        fuzz_harness::ephemeris(&data);
    }
}

proptest! {
    #![proptest_config(config(1024))]

    #[test]
    fn fmu_state_deserialization(data in proptest::collection::vec(any::<u8>(), 0..200)) {
        fuzz_harness::fmu_state(&data);
    }

    #[test]
    fn fmi_call_sequences(data in proptest::collection::vec(any::<u8>(), 0..96)) {
        fuzz_harness::fmi_calls(&data);
    }
}
