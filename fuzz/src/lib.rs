//! The drivers of the fuzz targets, one module per interface:
//! - [`fmi2_cs`]: FMI 2.0 Co-Simulation, a pair of FMUs at once (targets `single_link`, `arm2`),
//!   with its own input format and shadow;
//! - [`fmi2_me`]: FMI 2.0 Model Exchange of the plants (target `fmi2_me`);
//! - [`fmi3`]: the FMI 3.0 editions, Co-Simulation and Model Exchange (targets `fmi3_cs`,
//!   `fmi3_me`).
//!
//! The last two read the fuzzer's input as the decisions of the shadow-model drivers the test
//! suite runs from a PRNG (`abi_tests::drivers`), so the invariants are the suite's.
#![allow(non_upper_case_globals)] // the standard's constant names

pub mod fmi2_cs;
pub mod fmi2_me;
pub mod fmi3;

/// The calls one input may make at most (after that the rest of the input is ignored).
const MAX_CALLS: usize = 512;

/// FMU_LIB_DIR must name the directory of the libraries built with the fuzzer's
/// instrumentation (scripts/fuzz.sh does both).
fn require_lib_dir() {
    assert!(
        std::env::var_os("FMU_LIB_DIR").is_some(),
        "set FMU_LIB_DIR to the directory of the instrumented FMU libraries (scripts/fuzz.sh does)"
    );
}

/// Ends an input whose run broke a promise: the message libFuzzer reports with the input.
fn report(broken: &[String], trace: impl IntoIterator<Item = impl AsRef<str>>) -> ! {
    let calls: Vec<String> = trace.into_iter().map(|c| format!("  {}", c.as_ref())).collect();
    panic!("FMU fuzz invariant broken:\n{}\nthe last calls:\n{}", broken.join("\n"), calls.join("\n"));
}
