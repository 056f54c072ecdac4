//! The Model Exchange shadow-model driver (`abi_tests::drivers::me`) from a seeded PRNG:
//! `ME_FUZZ_ITERATIONS` (default 20 000) calls from the seed `ME_FUZZ_SEED` (hex). The
//! cargo-fuzz target `fmi2_me` runs the same driver from the fuzzer's input.

use abi_tests::drivers::me::MeDriver;
use abi_tests::prelude::*;
use abi_tests::rng::Rng;

#[test]
fn random_model_exchange_call_sequences_keep_every_invariant() {
    let iterations: u64 = std::env::var("ME_FUZZ_ITERATIONS").ok().map_or(20_000, |n| n.parse().expect("a number"));
    let seed = std::env::var("ME_FUZZ_SEED").ok().map_or(0x4D45_F022, |s| u64::from_str_radix(&s, 16).expect("hex"));
    let models = Fmu::model_exchange_models();
    assert!(!models.is_empty(), "no FMU under test serves Model Exchange");
    let mut driver = MeDriver::new(Rng(seed));
    for _ in 0..iterations {
        driver.step(&models);
    }
    driver.finish();
    eprintln!(
        "ME fuzz, seed {seed:x}: {iterations} iterations, {} calls, {} state read-backs, phases visited {:?}, {} violations",
        driver.calls,
        driver.checks,
        driver.phases_seen,
        driver.violations.len()
    );
    assert_eq!(driver.phases_seen.len(), 6, "every ME phase visited: {:?}", driver.phases_seen);
    assert!(driver.violations.is_empty(), "violations:\n{}", driver.violations.join("\n"));
}
