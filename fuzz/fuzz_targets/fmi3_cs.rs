//! FMI 3.0 Co-Simulation of every FMU, loaded from their shared libraries (FMU_LIB_DIR) and
//! driven through the C ABI by `fmu_fuzz::fmi3::run`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(init: fmu_fuzz::fmi3::init(false), |data: &[u8]| fmu_fuzz::fmi3::run(data, false));
