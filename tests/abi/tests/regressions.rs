//! Regression tests for the defects that AddressSanitizer, coverage-guided fuzzing and a review
//! found in the C boundary (issue 15), each written from the call sequence that showed it:
//!
//! 1. an instance of one FMU, an FMU state or any readable pointer passed as another FMU's
//!    component was read as a component (out-of-bounds reads, crashes);
//! 2. a controller step could carry the time to +inf;
//! 3. a failed controller step left an infinite integrator that its own deserializer refused;
//! 4. a serialized state with a tolerance outside (0, 1) was accepted;
//! 6. fmi2FreeInstance read freed memory to detect a double free; an absurd step size ran the
//!    integrator's whole attempt budget; messages printed 1e300 as 301 digits.
//!
//! (5, the harness's own leak, is covered by running this suite under LeakSanitizer.)
#![allow(non_upper_case_globals)] // the standard's constant names

use std::sync::Arc;

use abi_tests::prelude::*;
use fmu_framework::fmi2::ffi::*;
use fmu_framework::state_blob::crc32;

/// An instance stepped once, so that it has outputs, a state and a time.
fn running(fmu: &'static Fmu, name: &str) -> Instance {
    let inst = fmu.instantiate(name);
    inst.initialize(DEFAULT_TOLERANCE, &[]);
    inst.run([1e-3]);
    inst
}

/// The instance's whole state as bytes (fmi2GetFMUstate + fmi2SerializeFMUstate); the state
/// is freed again and the log left as it was.
fn snapshot(inst: &Instance) -> Vec<u8> {
    let records = inst.log.len();
    let mut state = inst.get_state();
    let blob = inst.serialize(state).unwrap_or_else(|s| panic!("serialize: {s} {:?}", inst.log.errors()));
    inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
    inst.log.truncate(records);
    blob
}

/// Asserts that `inst` logged exactly one new error, naming `function` and every word.
fn assert_one_error(inst: &Instance, before: usize, function: &str, words: &[&str], what: &str) {
    let records = inst.log.records();
    let new = &records[before..];
    assert_eq!(new.len(), 1, "{what}: expected one message in {}'s log, got {new:?}", inst.fmu.model);
    let r = &new[0];
    assert_eq!((r.status, r.category.as_str()), (fmi2Error, "logStatusError"), "{what}: {r:?}");
    assert!(r.message.starts_with(function), "{what}: {:?} does not start with {function}", r.message);
    for w in words {
        assert!(r.message.contains(w), "{what}: {:?} does not say {w:?}", r.message);
    }
    assert_eq!(r.environment, inst.log.environment(), "{what}: the environment is passed back");
}

// ---- 1. foreign instances, FMU states and other pointers as components ---------------------

/// Every function of `fmu` given `c`, which is no instance of it: fmi2Error each time, a message
/// through the logger of `witness` (the latest instance of `fmu` made on this thread), and
/// fmi2FreeInstance does nothing.
fn refused_everywhere(fmu: &'static Fmu, witness: &Instance, c: fmi2Component, what: &str) {
    for (function, call) in component_calls() {
        let before = witness.log.len();
        assert_eq!(call(&fmu.api, c), fmi2Error, "{} {function} with {what}", fmu.model);
        assert_one_error(
            witness,
            before,
            function,
            &["not a live instance", &fmu.model],
            &format!("{function} with {what}"),
        );
    }
    let before = witness.log.len();
    unsafe { (fmu.api.fmi2FreeInstance)(c) };
    assert_one_error(
        witness,
        before,
        "fmi2FreeInstance",
        &["not a live instance"],
        &format!("fmi2FreeInstance with {what}"),
    );
}

#[test]
fn another_fmus_instance_is_refused_by_every_function_and_left_untouched() {
    for a in models() {
        for b in models().into_iter().filter(|&b| b != a) {
            let (fa, fb) = (Fmu::load(a), Fmu::load(b));
            let foreign = running(fb, &format!("{b}-foreign"));
            let witness = running(fa, &format!("{a}-witness"));
            let before = snapshot(&foreign);
            foreign.log.clear();
            refused_everywhere(fa, &witness, foreign.c, &format!("an instance of {b}"));
            assert!(foreign.log.records().is_empty(), "{b}'s logger was called: {:?}", foreign.log.records());
            assert_eq!(snapshot(&foreign), before, "{a}'s functions changed the {b} instance");
            // Both still work.
            assert_eq!(foreign.run([1e-3]).len(), 1);
            assert_eq!(witness.run([1e-3]).len(), 1);
        }
    }
}

#[test]
fn an_fmu_state_a_small_buffer_and_a_stack_address_are_no_components() {
    for model in models() {
        let fmu = Fmu::load(model);
        let witness = running(fmu, &format!("{model}-witness"));
        let mut state = witness.get_state();
        refused_everywhere(fmu, &witness, state, "an FMU state of this FMU");
        // One readable byte: reading a component header from it would overflow (ASan).
        let tiny = Box::into_raw(Box::new(0x5au8));
        refused_everywhere(fmu, &witness, tiny.cast(), "a pointer to one byte");
        assert_eq!(unsafe { Box::from_raw(tiny) }, Box::new(0x5a), "nothing written through it");
        let mut local = [0u64; 2];
        refused_everywhere(fmu, &witness, local.as_mut_ptr().cast(), "a stack address");
        assert_eq!(local, [0, 0]);
        witness.ok(witness.free_state(&mut state), "fmi2FreeFMUstate");
    }
}

#[test]
fn a_null_component_is_reported_through_this_threads_instance() {
    let fmu = Fmu::load(CONTROLLER);
    let witness = fmu.instantiate("witness");
    let before = witness.log.len();
    assert_eq!(unsafe { (fmu.api.fmi2Reset)(std::ptr::null_mut()) }, fmi2Error);
    assert_one_error(&witness, before, "fmi2Reset", &["NULL"], "fmi2Reset(NULL)");
}

#[test]
fn a_message_about_a_bad_pointer_never_reaches_another_threads_instance() {
    let fmu = Fmu::load(PLANT);
    let (made, done) = (Arc::new(std::sync::Barrier::new(2)), Arc::new(std::sync::Barrier::new(2)));
    let (made2, done2) = (Arc::clone(&made), Arc::clone(&done));
    let (send, receive) = std::sync::mpsc::channel();
    let other = std::thread::spawn(move || {
        let inst = fmu.instantiate("other-thread");
        send.send(Arc::clone(&inst.log)).unwrap();
        made2.wait();
        done2.wait(); // live until the call below has been made
        inst.free();
    });
    let log = receive.recv().unwrap();
    made.wait();
    assert_eq!(unsafe { (fmu.api.fmi2Terminate)(std::ptr::null_mut()) }, fmi2Error);
    done.wait();
    other.join().unwrap();
    assert!(log.records().is_empty(), "a thread that made no call was told about it: {:?}", log.records());
}

#[test]
fn a_double_free_is_refused_without_reading_freed_memory() {
    for model in models() {
        let fmu = Fmu::load(model);
        let witness = fmu.instantiate("witness");
        let log = Arc::new(Log::default());
        let c = fmu.instantiate_raw(&log, c"freed-twice", fmi2CoSimulation, &fmu.guid, false);
        assert!(!c.is_null());
        // From the free to the last use of `c`, no other test may be given its address.
        let _no_reuse = no_new_instances();
        unsafe { (fmu.api.fmi2FreeInstance)(c) };
        // The second call is refused from the registry alone (under ASan a read of the freed
        // instance would be a heap-use-after-free report).
        let before = witness.log.len();
        unsafe { (fmu.api.fmi2FreeInstance)(c) };
        assert_one_error(&witness, before, "fmi2FreeInstance", &["not a live instance"], "double free");
        assert_eq!(unsafe { (fmu.api.fmi2DoStep)(c, 0.0, 1e-3, fmi2True) }, fmi2Error, "use after free");
        assert!(log.records().is_empty(), "the freed instance's logger was called: {:?}", log.records());
    }
}

// ---- 2. time cannot leave the finite numbers --------------------------------------------------

#[test]
fn a_step_that_would_end_beyond_the_largest_time_is_refused() {
    for model in models() {
        let fmu = Fmu::load(model);
        let inst = fmu.instantiate("huge-time");
        inst.ok(inst.setup_experiment(None, f64::MAX, None), "fmi2SetupExperiment(startTime = MAX)");
        inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
        inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
        let before = inst.log.len();
        assert_eq!(inst.do_step(f64::MAX, f64::MAX), fmi2Error, "{model}: doStep(MAX, MAX)");
        assert_one_error(&inst, before, "fmi2DoStep", &["beyond the largest time", "1.7976931348623157e308"], model);
        assert_eq!(inst.time(), Err(fmi2Error), "{model}: no status in the error state"); // GetRealStatus refused
        let blob = snapshot(&inst);
        let (status, mut state) = inst.deserialize(&blob);
        assert_eq!(status, fmi2OK, "{model}: its own state reads back: {:?}", inst.log.errors());
        assert_eq!(blob_time(&blob), Some(f64::MAX), "{model}: the time stayed where it was");
        inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");

        // A step too small to move the time is no step either.
        let inst = fmu.instantiate("no-progress");
        inst.ok(inst.setup_experiment(None, 1e20, None), "fmi2SetupExperiment(startTime = 1e20)");
        inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
        inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
        let before = inst.log.len();
        assert_eq!(inst.do_step(1e20, 1e-3), fmi2Error, "{model}: doStep(1e20, 1e-3)");
        assert_one_error(&inst, before, "fmi2DoStep", &["below the resolution", "1e20"], model);
    }
}

// ---- 3. a failed step changes nothing ----------------------------------------------------------

#[test]
fn a_failed_step_leaves_a_state_that_serializes_and_reads_back() {
    for model in models() {
        let fmu = Fmu::load(model);
        let inst = running(fmu, "failing");
        let input = fmu.roles().input;
        inst.ok(inst.set_real(&[input.vr], &[1e308]), &format!("{model}: {} = 1e308", input.name));
        let before_step = snapshot(&inst);
        let status = inst.do_step(1e-3, 1e300);
        // No internal state (a static law, like the arm's controller), a source whose outputs
        // are functions of time alone, or a controller whose law integrates nothing (the
        // sliding mode): its step has nothing that could fail. A plant's integrator must fail.
        let kind = registered(model).kind;
        let nothing_to_fail =
            kind == fmu_registry::Kind::Source || kind == fmu_registry::Kind::Controller && status == fmi2OK;
        if blob_internal_values(&before_step) == Some(0) || nothing_to_fail {
            assert_eq!(status, fmi2OK, "{model}: doStep(h = 1e300)");
            let blob = snapshot(&inst);
            let (status, mut state) = inst.deserialize(&blob);
            assert_eq!(status, fmi2OK, "{model}: {:?}", inst.log.errors());
            inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
            continue;
        }
        assert_eq!(status, fmi2Error, "{model}: doStep(h = 1e300)");
        let message = inst.log.errors().pop().unwrap();
        assert!(message.contains("1e300") && !message.contains("0000000000"), "{model}: {message:?}");
        let after = snapshot(&inst);
        let (status, mut state) = inst.deserialize(&after);
        assert_eq!(status, fmi2OK, "{model}: the state after the failed step reads back: {:?}", inst.log.errors());
        let again = inst.serialize(state).expect("re-serialize");
        assert_eq!(again, after, "{model}: and re-serializes to the same bytes");
        inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
        // Apart from the phase (now Error) and the checksum, nothing changed.
        let phase_at = 12 + fmu.guid.len();
        let strip = |b: &[u8]| {
            let mut b = b[..b.len() - 4].to_vec();
            b[phase_at] = 0;
            b
        };
        assert_eq!(blob_phase(&after), Some(Phase::Error));
        assert_eq!(strip(&after), strip(&before_step), "{model}: the failed step changed the model");
    }
}

// ---- 4. decode applies fmi2SetupExperiment's checks ---------------------------------------------

/// `blob` with the f64 at `at` replaced (and, if given, the flag byte at `flag_at` set), its
/// checksum fixed so that only the content decides.
fn patched(blob: &[u8], at: usize, value: f64, flag: Option<(usize, u8)>) -> Vec<u8> {
    let mut b = blob.to_vec();
    b[at..at + 8].copy_from_slice(&value.to_le_bytes());
    if let Some((i, v)) = flag {
        b[i] = v;
    }
    let body = b.len() - 4;
    let crc = crc32(&b[..body]);
    b[body..].copy_from_slice(&crc.to_le_bytes());
    b
}

#[test]
fn a_state_with_a_tolerance_outside_0_1_is_refused() {
    for model in models() {
        let fmu = Fmu::load(model);
        let inst = fmu.instantiate("tolerance");
        inst.ok(inst.setup_experiment(Some(1e-8), 0.0, None), "fmi2SetupExperiment(tolerance = 1e-8)");
        let blob = snapshot(&inst);
        let g = 12 + fmu.guid.len();
        let (has_tolerance, tolerance) = (g + 3, g + 20);
        assert_eq!(blob[has_tolerance], 1);
        assert_eq!(f64::from_le_bytes(blob[tolerance..tolerance + 8].try_into().unwrap()), 1e-8, "layout");
        for (value, flag, words) in [
            (-0.5, 1, &["tolerance", "-0.5", "(0, 1)"][..]),
            (0.0, 1, &["tolerance", "(0, 1)"]),
            (1.0, 1, &["tolerance", "(0, 1)"]),
            (f64::NAN, 1, &["tolerance"]),
            (0.25, 0, &["tolerance value but no tolerance"]),
        ] {
            let bad = patched(&blob, tolerance, value, Some((has_tolerance, flag)));
            let before = inst.log.len();
            let (status, state) = inst.deserialize(&bad);
            assert_eq!(status, fmi2Error, "{model}: tolerance {value} (flag {flag}) accepted");
            assert!(state.is_null());
            assert_one_error(&inst, before, "fmi2DeSerializeFMUstate", words, &format!("{model}: tolerance {value}"));
            inst.ok(inst.reset(), "fmi2Reset");
            inst.ok(inst.setup_experiment(Some(1e-8), 0.0, None), "fmi2SetupExperiment");
        }
        let (status, mut state) = inst.deserialize(&patched(&blob, tolerance, 0.25, None));
        assert_eq!(status, fmi2OK, "{model}: a tolerance inside (0, 1) is fine: {:?}", inst.log.errors());
        inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
    }
}

#[test]
fn a_plant_state_with_an_integrator_tolerance_outside_0_1_is_refused() {
    // The plants are the models with an ODE face, integrated by the framework's solver.
    let plants = Fmu::model_exchange_models();
    assert!(!plants.is_empty(), "no FMU serves Model Exchange");
    for fmu in plants {
        let model = &fmu.model;
        let inst = running(fmu, "solver");
        let blob = snapshot(&inst);
        // The plants' internal values end with the solver's (next step, rtol, atol).
        let atol = blob.len() - 4 - 8;
        let rtol = atol - 8;
        for (at, value) in [(rtol, -0.5), (atol, -0.5), (rtol, 2.0), (atol, 1e-3)] {
            let before = inst.log.len();
            let (status, _) = inst.deserialize(&patched(&blob, at, value, None));
            assert_eq!(status, fmi2Error, "{model}: solver value {value} accepted");
            assert_one_error(&inst, before, "fmi2DeSerializeFMUstate", &["integrator"], model);
            inst.ok(inst.reset(), "fmi2Reset");
        }
    }
}

// ---- 6. an absurd step fails fast, and says why ----------------------------------------------

#[test]
fn an_absurd_step_size_fails_with_advice_not_after_the_whole_budget() {
    // In motion: a plant at rest stays at rest, which the integrator covers in a few steps.
    for (model, start) in [(PLANT, "omega_m_start"), (ARM2, "dq1_start")] {
        let fmu = Fmu::load(model);
        let inst = fmu.instantiate("absurd");
        inst.initialize(DEFAULT_TOLERANCE, &[(start, 1.0)]);
        inst.run([1e-3]);
        let before = inst.log.len();
        assert_eq!(inst.do_step(1e-3, 4e240), fmi2Error, "{model}: doStep(h = 4e240)");
        assert_one_error(&inst, before, "fmi2DoStep", &["4e240", "smaller communication step"], model);
    }
}

#[test]
fn messages_print_huge_numbers_in_scientific_notation() {
    let fmu = Fmu::load(PLANT);
    let inst = fmu.instantiate("numbers");
    let before = inst.log.len();
    assert_eq!(inst.setup_experiment(Some(1e300), 0.0, None), fmi2Error);
    assert_one_error(&inst, before, "fmi2SetupExperiment", &["tolerance 1e300 must be in (0, 1)"], "tolerance 1e300");
    inst.ok(inst.reset(), "fmi2Reset");
    let before = inst.log.len();
    assert_eq!(inst.set("K", -1e300), fmi2Error);
    assert_one_error(&inst, before, "fmi2SetReal", &["K = -1e300"], "K = -1e300");
}

// ---- found by the coverage-guided fuzzer after Model Exchange landed -----------------------------

#[test]
fn a_non_finite_derivative_local_is_refused_like_an_output() {
    // FlexibleJointPlant: tau_l = 1e308, then fmi2GetReal(der(omega_l)) answered fmi2OK with -inf,
    // and the instance (still stepping) then had a state fmi2SerializeFMUstate refused.
    let fmu = Fmu::load(PLANT);
    let inst = running(fmu, "huge-load");
    inst.ok(inst.set("tau_l", 1e308), "fmi2SetReal(tau_l = 1e308)");
    let before = inst.log.len();
    assert_eq!(inst.get_real(&[fmu.vr("der(omega_l)")]), Err(fmi2Error), "der(omega_l) read with fmi2OK");
    assert_one_error(&inst, before, "fmi2GetReal", &["local der(omega_l)", "not finite"], "der(omega_l)");
    assert_eq!(inst.phase(), Ok(Phase::Error));
    // Every later read refuses too (the values stay stale), and fmi2Reset recovers.
    assert_eq!(inst.get_real(&[fmu.vr("theta_l")]), Err(fmi2Error));
    inst.ok(inst.reset(), "fmi2Reset");
    inst.initialize(DEFAULT_TOLERANCE, &[]);
    assert_eq!(inst.run([1e-3]).len(), 1);
}
