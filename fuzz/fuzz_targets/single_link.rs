//! The single-link pair: FlexibleJointPlant and FlexibleJointController, loaded from their
//! shared libraries (FMU_LIB_DIR) and driven through the C ABI by `fmu_fuzz::fmi2_cs::run`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(init: fmu_fuzz::fmi2_cs::init(fmu_fuzz::fmi2_cs::SINGLE_LINK), |data: &[u8]| fmu_fuzz::fmi2_cs::run(data));
