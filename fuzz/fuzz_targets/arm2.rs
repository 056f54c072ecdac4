//! The 2-link pair: FlexibleJointArm2 and FlexibleJointArm2Controller, loaded from their shared
//! libraries (FMU_LIB_DIR) and driven through the C ABI by `fmu_fuzz::fmi2_cs::run`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(init: fmu_fuzz::fmi2_cs::init(fmu_fuzz::fmi2_cs::ARM2), |data: &[u8]| fmu_fuzz::fmi2_cs::run(data));
