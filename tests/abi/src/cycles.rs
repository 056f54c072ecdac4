//! One full life of an instance with everything that allocates, for the leak checks (valgrind
//! runs `leak_cycles`; `leaks.rs` counts the memory callbacks).

use fmu_framework::fmi2::ffi::*;

use crate::fmu::Fmu;
use crate::instance::Instance;

/// Debug logging on every 10th cycle, setupExperiment, initialization with the inputs of cycle `k`.
fn initialize(inst: &Instance, k: usize) {
    if k % 10 == 0 {
        inst.ok(inst.set_debug_logging(true, &[]), "fmi2SetDebugLogging");
    }
    inst.ok(inst.setup_experiment(Some(1e-8), 0.0, None), "fmi2SetupExperiment");
    inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
    inst.drive(k);
    inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
}

/// An FMU state taken, serialized, deserialized into a second one and set; both freed.
fn state_round_trip(inst: &Instance) {
    let mut state = inst.get_state();
    let blob = inst.serialize(state).expect("fmi2SerializeFMUstate");
    let (status, mut copy) = inst.deserialize(&blob);
    inst.ok(status, "fmi2DeSerializeFMUstate");
    inst.ok(inst.set_state(copy), "fmi2SetFMUstate");
    inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
    inst.ok(inst.free_state(&mut copy), "fmi2FreeFMUstate");
}

/// fmi2Reset, a second initialization without inputs, fmi2Terminate, free.
fn reset_and_terminate(inst: Instance) {
    inst.ok(inst.reset(), "fmi2Reset");
    inst.ok(inst.setup_experiment(None, 0.0, None), "fmi2SetupExperiment");
    inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
    inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
    inst.ok(inst.terminate(), "fmi2Terminate");
    inst.free();
}

/// One life of an instance with everything that allocates in the FMU: fmi2Instantiate (with
/// counting memory callbacks), setupExperiment, initialization with the inputs set, a step,
/// outputs read, an FMU state taken, serialized, deserialized into a second state and set,
/// both freed, an error message (every 10th cycle with debug logging on), terminate, free.
/// `k` varies the inputs. Panics on any unexpected answer.
pub fn leak_cycle(fmu: &'static Fmu, k: usize) {
    let inst = fmu.instantiate_counting(&format!("cycle {k}"));
    initialize(&inst, k);
    inst.ok(inst.do_step(0.0, fmu.step_size), "fmi2DoStep");
    assert!(inst.outputs().iter().all(|y| y.is_finite()));
    state_round_trip(&inst);
    assert_eq!(inst.set_real(&[fmu.roles().unknown_vr], &[0.0]), fmi2Error, "an unknown vr");
    reset_and_terminate(inst);
}

/// One Model Exchange life of an instance with everything that allocates: fmi2Instantiate
/// (counting memory callbacks), initialization with the inputs set, event mode, continuous-time
/// mode with a few explicit Euler steps over fmi2SetTime / fmi2SetContinuousStates /
/// fmi2GetDerivatives, a directional derivative, an FMU state taken, serialized, deserialized
/// and set, both freed, an error message, event mode again, reset, terminate, free.
pub fn leak_cycle_me(fmu: &'static Fmu, k: usize) {
    let inst = fmu.instantiate_me_counting(&format!("ME cycle {k}"));
    initialize(&inst, k);
    inst.ok(inst.new_discrete_states().0, "fmi2NewDiscreteStates");
    inst.ok(inst.enter_continuous_time_mode(), "fmi2EnterContinuousTimeMode");
    let h = fmu.step_size;
    let mut x = inst.states().expect("fmi2GetContinuousStates");
    for j in 0..3 {
        let dx = inst.f(j as f64 * h, &x);
        x = x.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
    }
    inst.ok(inst.set_states(&x), "fmi2SetContinuousStates");
    inst.ok(inst.completed_integrator_step().0, "fmi2CompletedIntegratorStep");
    assert!(inst.outputs().iter().all(|y| y.is_finite()));
    inst.nominals().expect("fmi2GetNominalsOfContinuousStates");
    let input = fmu.roles().input.vr;
    inst.directional_derivative(&fmu.outputs(), &[input], &[1.0]).expect("fmi2GetDirectionalDerivative");
    state_round_trip(&inst);
    inst.ok(inst.enter_event_mode(), "fmi2EnterEventMode");
    assert_eq!(inst.set_states(&x), fmi2Error, "fmi2SetContinuousStates in event mode");
    reset_and_terminate(inst);
}
