//! FMI 3.0 Model Exchange of every FMU that offers it (the plants), loaded from their shared
//! libraries (FMU_LIB_DIR) and driven through the C ABI by `fmu_fuzz::fmi3::run`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(init: fmu_fuzz::fmi3::init(true), |data: &[u8]| fmu_fuzz::fmi3::run(data, true));
