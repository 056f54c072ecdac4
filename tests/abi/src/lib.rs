//! No library code: the integration tests in `tests/` load the built FMU shared libraries
//! (`libFlexibleJointPlant.so`, ...) and drive their FMI 2.0 C ABI exactly as an importer would.
//! Run them with `cargo test -p abi-tests`.
pub mod fmi3;
