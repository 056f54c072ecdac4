//! Serialized FMU states move between processes: a state serialized here is deserialized by
//! another process (this test binary again, running `child_process_worker`), which continues
//! bit-identically and ends in the byte-identical state; truncated, corrupted and foreign
//! (another model's) blobs are refused over there too. Blobs travel through temporary files.

use std::path::{Path, PathBuf};

use abi_tests::prelude::*;
use fmu_framework::fmi2::ffi::*;

/// Steps before the state is saved, and after.
const BEFORE: usize = 40;
const AFTER: usize = 60;

/// The blobs a job hands to the child, by file name; all but `state.bin` must be refused.
const REFUSED: [&str; 4] = ["truncated.bin", "corrupted.bin", "foreign.bin", "empty.bin"];

fn job_dir(model: &str) -> PathBuf {
    std::env::temp_dir().join(format!("abi-tests-cross-process-{}-{model}", std::process::id()))
}

fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

/// The state of `inst` now, serialized.
fn blob_now(inst: &Instance) -> Vec<u8> {
    let mut state = inst.get_state();
    let blob = inst.serialize(state).expect("fmi2SerializeFMUstate");
    inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
    blob
}

#[test]
fn a_state_saved_in_one_process_continues_bit_identically_in_another() {
    for (m, model) in models().into_iter().enumerate() {
        let fmu = Fmu::load(model);
        let inst = fmu.instantiate("saving process");
        inst.initialize(DEFAULT_TOLERANCE, &[]);
        inst.run_driven(0, BEFORE);
        let blob = blob_now(&inst);
        let expected = inst.run_driven(BEFORE, AFTER);
        let final_blob = blob_now(&inst);

        let dir = job_dir(model);
        std::fs::create_dir_all(&dir).expect("a temporary directory");
        let mut corrupted = blob.clone();
        corrupted[blob.len() / 2] ^= 0x04;
        let other = Fmu::load(models()[(m + 1) % models().len()]).instantiate("another model");
        other.initialize(DEFAULT_TOLERANCE, &[]);
        let files: [(&str, &[u8]); 5] = [
            ("state.bin", &blob),
            ("truncated.bin", &blob[..blob.len() - 9]),
            ("corrupted.bin", &corrupted),
            ("foreign.bin", &blob_now(&other)),
            ("empty.bin", &[]),
        ];
        for (name, bytes) in files {
            std::fs::write(dir.join(name), bytes).expect("write a blob");
        }

        let output = this_test_binary()
            .args(["--exact", "child_process_worker", "--ignored", "--nocapture", "--test-threads=1"])
            .env("CROSS_PROCESS_DIR", &dir)
            .env("CROSS_PROCESS_MODEL", model)
            .output()
            .expect("the child process starts");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "{model}: the child failed ({}):\n{stderr}", output.status);

        let continued = rows_from_text(&String::from_utf8(read(&dir, "continued.txt")).unwrap());
        assert_bit_identical(&continued, &expected, &format!("{model}: continued in the other process"));
        assert!(read(&dir, "final.bin") == final_blob, "{model}: the other process ends in another state");
        let refused = String::from_utf8(read(&dir, "refused.txt")).unwrap();
        for name in REFUSED {
            assert!(
                refused.lines().any(|l| l == format!("{name} refused")),
                "{model}: {name} was not refused there:\n{refused}"
            );
        }
        std::fs::remove_dir_all(&dir).expect("clean up");
    }
}

/// The other process's side, started by the test above (ignored when run on its own):
/// refuses the bad blobs, restores `state.bin` into a new, never initialized instance,
/// continues with the same inputs, and writes the rows and its final state.
#[test]
#[ignore = "the child process of a_state_saved_in_one_process_continues_bit_identically_in_another"]
fn child_process_worker() {
    let (Some(dir), Ok(model)) = (std::env::var_os("CROSS_PROCESS_DIR"), std::env::var("CROSS_PROCESS_MODEL")) else {
        eprintln!("only run as the child of a_state_saved_in_one_process_continues_bit_identically_in_another");
        return;
    };
    let dir = PathBuf::from(dir);
    let inst = Fmu::load(&model).instantiate("restoring process");
    let mut refused = String::new();
    for name in REFUSED {
        let errors = inst.log.errors().len();
        let (status, state) = inst.deserialize(&read(&dir, name));
        let logged = inst.log.errors().len() > errors;
        if status == fmi2Error && state.is_null() && logged {
            refused += &format!("{name} refused\n");
        } else {
            refused += &format!("{name}: status {status}, state {state:?}, reason logged: {logged}\n");
        }
    }
    std::fs::write(dir.join("refused.txt"), refused).expect("write");
    inst.ok(inst.reset(), "fmi2Reset"); // the refusals left the instance in the error state

    let (status, state) = inst.deserialize(&read(&dir, "state.bin"));
    inst.ok(status, "fmi2DeSerializeFMUstate");
    inst.ok(inst.set_state(state), "fmi2SetFMUstate");
    let rows = inst.run_driven(BEFORE, AFTER);
    std::fs::write(dir.join("continued.txt"), rows_to_text(&rows)).expect("write");
    std::fs::write(dir.join("final.bin"), blob_now(&inst)).expect("write");
}

/// Model Exchange: an ME state of each plant, taken in continuous-time mode after an explicit
/// RK4 run (`Instance::rk4`), is serialized here, deserialized and set by another process into a
/// fresh ME instance, which continues with the same inputs bit-identically and ends in the
/// byte-identical state; a Co-Simulation state is refused by the ME instance over there.
#[test]
fn a_model_exchange_state_saved_in_one_process_continues_bit_identically_in_another() {
    for fmu in Fmu::model_exchange_models() {
        let model = fmu.model.as_str();
        let inst = fmu.instantiate_me("saving process");
        inst.initialize_me(&[]);
        let h = fmu.step_size;
        inst.rk4(0.0, h, 0, BEFORE);
        let blob = inst.blob_now();
        let t = blob_time(&blob).expect("a time in the blob");
        assert_eq!(blob_phase(&blob), Some(Phase::ContinuousTimeMode));
        let expected = inst.rk4(t, h, BEFORE, AFTER);
        let final_blob = inst.blob_now();

        let dir = job_dir(&format!("{model}-me"));
        std::fs::create_dir_all(&dir).expect("a temporary directory");
        let cs = fmu.instantiate("a Co-Simulation instance");
        cs.initialize(DEFAULT_TOLERANCE, &[]);
        std::fs::write(dir.join("state.bin"), &blob).expect("write");
        std::fs::write(dir.join("cs.bin"), blob_now(&cs)).expect("write");
        let output = this_test_binary()
            .args(["--exact", "model_exchange_child_process_worker", "--ignored", "--nocapture", "--test-threads=1"])
            .env("CROSS_PROCESS_DIR", &dir)
            .env("CROSS_PROCESS_MODEL", model)
            .output()
            .expect("the child process starts");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "{model} ME: the child failed ({}):\n{stderr}", output.status);
        let continued = rows_from_text(&String::from_utf8(read(&dir, "continued.txt")).unwrap());
        assert_bit_identical(&continued, &expected, &format!("{model} ME: continued in the other process"));
        assert!(read(&dir, "final.bin") == final_blob, "{model} ME: the other process ends in another state");
        assert_eq!(String::from_utf8(read(&dir, "refused.txt")).unwrap(), "cs.bin refused\n", "{model} ME");
        std::fs::remove_dir_all(&dir).expect("clean up");
    }
}

/// The other process's side of the test above (ignored when run on its own).
#[test]
#[ignore = "the child process of a_model_exchange_state_saved_in_one_process_continues_bit_identically_in_another"]
fn model_exchange_child_process_worker() {
    let (Some(dir), Ok(model)) = (std::env::var_os("CROSS_PROCESS_DIR"), std::env::var("CROSS_PROCESS_MODEL")) else {
        eprintln!(
            "only run as the child of a_model_exchange_state_saved_in_one_process_continues_bit_identically_in_another"
        );
        return;
    };
    let dir = PathBuf::from(dir);
    let inst = Fmu::load(&model).instantiate_me("restoring process");
    let (status, state) = inst.deserialize(&read(&dir, "cs.bin"));
    let refused = if status == fmi2Error && state.is_null() && !inst.log.errors().is_empty() {
        "cs.bin refused\n".to_string()
    } else {
        format!("cs.bin: status {status}, state {state:?}\n")
    };
    std::fs::write(dir.join("refused.txt"), refused).expect("write");
    inst.ok(inst.reset(), "fmi2Reset");
    let blob = read(&dir, "state.bin");
    let (status, state) = inst.deserialize(&blob);
    inst.ok(status, "fmi2DeSerializeFMUstate");
    inst.ok(inst.set_state(state), "fmi2SetFMUstate");
    let rows = inst.rk4(blob_time(&blob).expect("time"), inst.fmu.step_size, BEFORE, AFTER);
    std::fs::write(dir.join("continued.txt"), rows_to_text(&rows)).expect("write");
    std::fs::write(dir.join("final.bin"), inst.blob_now()).expect("write");
}
