//! The FMU Compliance Checker's rules for the logger callback, for every FMU: the logger gets
//! the componentEnvironment the importer passed and the instance name it passed, as the FMU's
//! own copy (another pointer, the same text, still right after the importer's buffer is
//! overwritten and freed); categories are declared ones, with the status that goes with them;
//! two instances never log into each other's environment.

use std::ffi::CStr;
use std::sync::Arc;

use abi_tests::prelude::*;
use fmu_framework::fmi2::ffi::*;

/// Instantiates with logging on from a heap buffer that is overwritten and freed right away,
/// then provokes one message of each declared category.
fn instance_with_messages(fmu: &'static Fmu, name: &str) -> (Instance, usize) {
    let log = Arc::new(Log::default());
    let mut buffer = format!("{name}\0").into_bytes();
    let theirs = buffer.as_ptr() as usize;
    let c = fmu.instantiate_raw(&log, CStr::from_bytes_with_nul(&buffer).unwrap(), fmi2CoSimulation, &fmu.guid, true);
    assert!(!c.is_null(), "{}: {:?}", fmu.model, log.messages());
    buffer.iter_mut().for_each(|b| *b = b'X');
    drop(buffer);
    let inst = Instance { fmu, c, log };

    inst.ok(inst.setup_experiment(None, 0.0, None), "fmi2SetupExperiment"); // logCalls
    inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
    inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
    let mut status = fmi2OK;
    // Not available from a synchronous FMU: fmi2Discard, with a logStatusWarning message.
    assert_eq!(unsafe { (fmu.api.fmi2GetStatus)(inst.c, fmi2DoStepStatus, &mut status) }, fmi2Discard);
    let unknown = fmu.roles().unknown_vr;
    assert_eq!(inst.set_real(&[unknown], &[1.0]), fmi2Error); // logStatusError
    (inst, theirs)
}

#[test]
fn the_logger_gets_the_environment_and_a_copy_of_the_instance_name() {
    for model in models() {
        let fmu = Fmu::load(model);
        let name = format!("{model} #1 (50% duty)");
        let (inst, theirs) = instance_with_messages(fmu, &name);
        let records = inst.log.records();
        for category in ["logCalls", "logStatusWarning", "logStatusError"] {
            assert!(records.iter().any(|r| r.category == category), "{model}: no {category} message: {records:?}");
        }
        let pointers: Vec<usize> = records.iter().map(|r| r.instance_name_ptr).collect();
        for r in &records {
            assert_eq!(r.environment, inst.log.environment(), "{model}: componentEnvironment passed back unchanged");
            assert_eq!(r.instance_name, name, "{model}: the instance name given to fmi2Instantiate");
            assert_ne!(r.instance_name_ptr, theirs, "{model}: the FMU must log with its own copy of the name");
            assert_eq!(r.instance_name_ptr, pointers[0], "{model}: one copy for the instance's life");
            assert!(fmu.log_categories.contains(&r.category), "{model}: undeclared category {}", r.category);
            let expected = match r.category.as_str() {
                "logStatusError" => fmi2Error,
                "logStatusWarning" => fmi2Warning,
                _ => fmi2OK,
            };
            assert_eq!(r.status, expected, "{model}: {r:?}");
            assert_eq!(
                r.message.replace("%%", "").matches('%').count(),
                0,
                "{model}: an unescaped '%' in {:?}",
                r.message
            );
        }
    }
}

#[test]
fn two_instances_log_into_their_own_environments() {
    for model in models() {
        let fmu = Fmu::load(model);
        let (a, _) = instance_with_messages(fmu, "A");
        let (b, _) = instance_with_messages(fmu, "B");
        a.log.clear();
        b.log.clear();
        assert_eq!(a.set_real(&[fmu.roles().unknown_vr], &[1.0]), fmi2Error);
        assert!(b.log.records().is_empty(), "{model}: B got A's message: {:?}", b.log.records());
        let records = a.log.records();
        assert!(
            !records.is_empty()
                && records.iter().all(|r| r.instance_name == "A" && r.environment == a.log.environment()),
            "{model}: {records:?}"
        );
    }
}
