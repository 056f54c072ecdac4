//! The importer side of the ABI tests: find (and if needed build) an FMU's shared library,
//! load it with `libloading`, read its model description, and drive instances through the C
//! ABI with a logger that records every message. The integration tests in `tests/`, the
//! `leak_cycles` program and the `bench` example use it as `abi_tests::...`.
//!
//! Nothing here knows a particular model: the FMUs come from the workspace's registry
//! ([`locate::models`]) and `Fmu::load(model)` works the same way for any library built with
//! `fmu_framework::export_fmu!`.
// The harness's inputs may use the C runtime's sin (clippy.toml): they are the same within one
// platform, and tests/platforms.rs, which compares platforms, computes its own without libm.
#![allow(clippy::disallowed_methods)]
#![allow(non_upper_case_globals)] // the standard's constant names, used in patterns

pub mod api;
pub mod calls;
pub mod cells;
pub mod closed_loop;
pub mod cycles;
pub mod description;
pub mod drivers;
pub mod fmi3;
pub mod fmu;
pub mod header_proof;
pub mod instance;
pub mod locate;
pub mod log;
pub mod model_exchange;
pub mod prelude;
pub mod rng;
pub mod standard;
pub mod state_axis;
pub mod timing;
