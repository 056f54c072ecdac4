//! Memory: the FMUs never call the importer's allocateMemory/freeMemory (they declare
//! canNotUseMemoryManagementFunctions="true"), and full instance life cycles (Co-Simulation,
//! and Model Exchange for the plants) leak nothing
//! under valgrind (the `leak_cycles` program of this crate; valgrind is required).

use std::process::Command;

use abi_tests::prelude::*;

#[test]
fn memory_callbacks_are_never_called() {
    let before = memory_calls();
    for model in models() {
        let fmu = Fmu::load(model);
        for k in 0..200 {
            leak_cycle(fmu, k);
            if fmu.me.is_some() {
                leak_cycle_me(fmu, k);
            }
        }
    }
    let after = memory_calls();
    assert_eq!(after, before, "allocateMemory/freeMemory calls (before, after)");
    assert_eq!(after.0, after.1, "allocateMemory and freeMemory calls balance");
}

/// valgrind's "definitely lost: N bytes" and "ERROR SUMMARY: N errors" (no leak line when
/// "All heap blocks were freed").
fn valgrind_figures(report: &str) -> (u64, u64) {
    let number_after = |key: &str| {
        report.lines().find_map(|l| l.split_once(key)).map(|(_, rest)| {
            rest.split_whitespace().next().unwrap_or("0").replace(',', "").parse::<u64>().expect("a number")
        })
    };
    let lost = if report.contains("All heap blocks were freed") {
        0
    } else {
        number_after("definitely lost:").expect("a leak summary")
    };
    (lost, number_after("ERROR SUMMARY:").expect("an error summary"))
}

#[test]
fn three_hundred_cycles_per_model_leak_nothing_under_valgrind() {
    let version = Command::new("valgrind").arg("--version").output();
    let Ok(version) = version.as_ref().map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string()) else {
        panic!(
            "valgrind is required for this test (apt-get install valgrind), and it is not on PATH: {:?}",
            version.err()
        );
    };
    for model in models() {
        Fmu::load(model); // built now, not by the program under valgrind
    }
    let program = env!("CARGO_BIN_EXE_leak_cycles");
    let output = Command::new("valgrind")
        .args(["--leak-check=full", "--error-exitcode=1", program, "300"])
        .output()
        .expect("valgrind runs");
    let report = String::from_utf8_lossy(&output.stderr);
    let stdout = String::from_utf8_lossy(&output.stdout);
    let (lost, errors) = valgrind_figures(&report);
    eprintln!("{version}, 300 cycles per model: definitely lost {lost} bytes, {errors} errors\n{stdout}");
    assert!(output.status.success(), "valgrind or the program failed ({}):\n{stdout}\n{report}", output.status);
    assert_eq!((lost, errors), (0, 0), "{report}");
    assert!(stdout.contains("allocateMemory calls: 0, freeMemory calls: 0"), "{stdout}");
    // The Model Exchange cycles ran too, for every model that serves it (the plants).
    for fmu in Fmu::model_exchange_models() {
        assert!(stdout.contains(&format!("{}: 300 Model Exchange cycles", fmu.model)), "{stdout}");
    }
    assert!(!Fmu::model_exchange_models().is_empty(), "no FMU serves Model Exchange");
}
