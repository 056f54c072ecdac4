//! In-process tests of the safe instance layer (`fmu_framework::instance::Instance`) with a
//! small model defined here: a first-order lag y' = (k·u − y)/τ with an Ode face and an
//! enumeration. No shared library, no C pointers: each test calls the methods the C layer
//! calls and checks the reasons they give, which is faster and more precise than going through
//! the `.so` (tests/abi does that, for the real FMUs).
#![allow(clippy::disallowed_methods)] // inputs from std's sin, the same on one platform (clippy.toml)

use fmu_framework::decl::{depends, derivative, enumeration, input, output, parameter};
use fmu_framework::fmi2::state_machine::Call;
use fmu_framework::instance::Instance;
use fmu_framework::logging::Logger;
use fmu_framework::ode::{self, Seed, Solver};
use fmu_framework::quantities::{ANGLE, ANGULAR_VELOCITY, TIME, TORQUE};
use fmu_framework::state_machine::{Interface, Phase, Rules};
use fmu_framework::Dependency::Constant;
use fmu_framework::Variability::{Fixed, Tunable};
use fmu_framework::{field, fmi_enum, Capabilities, Experiment, Model, ModelError, Ode, Range, Variable};

fmi_enum! {
    /// How a Co-Simulation step integrates.
    pub enum Integrator as "Integrator" {
        Exact = 1 => "The closed-form solution over the step",
        Euler = 2 => "One explicit Euler step",
    }
}

#[derive(Clone, Default)]
struct Lag {
    u: f64,
    y: f64,
    der_y: f64,
    tau: f64,
    k: f64,
    y_start: f64,
    integrator: Integrator,
    solver: Solver,
}

mod vr {
    pub const U: u32 = 0;
    pub const Y: u32 = 1;
    pub const DER_Y: u32 = 2;
    pub const TAU: u32 = 3;
    pub const K: u32 = 4;
    pub const Y_START: u32 = 5;
    /// Integer value references are a space of their own.
    pub const INTEGRATOR: u32 = 0;
    /// No variable has it.
    pub const UNKNOWN: u32 = 99;
}

const K_RANGE: Range = Range { min: Some(0.0), max: Some(10.0), positive: false };

#[rustfmt::skip] // a table: one variable per row
static VARIABLES: [Variable<Lag>; 7] = [
    input(vr::U, "u", &TORQUE, field!(u), "Input"),
    depends(output(vr::Y, "y", &ANGLE, field!(y), &[], "The lag's state"), &[vr::Y], &[Constant]),
    derivative(vr::DER_Y, "der(y)", &ANGULAR_VELOCITY, vr::Y, field!(der_y), "dy/dt"),
    parameter(vr::TAU, "tau", Tunable, Some(&TIME), 0.5, Range::POSITIVE, field!(tau), "Time constant"),
    parameter(vr::K, "k", Fixed, None, 2.0, K_RANGE, field!(k), "Gain, in [0, 10]"),
    parameter(vr::Y_START, "y_start", Fixed, Some(&ANGLE), 0.25, Range::ANY, field!(y_start), "Initial y"),
    enumeration(vr::INTEGRATOR, "integrator", Fixed, &Integrator::TYPE, 1, field!(integrator), "Step method"),
];

/// |y_start| beyond this is refused by `validate` (a check of the parameters together).
const Y_START_LIMIT: f64 = 100.0;

impl Model for Lag {
    const NAME: &'static str = "Lag";
    const DESCRIPTION: &'static str = "A first-order lag, for the framework's own tests";
    const CAPABILITIES: Capabilities = Capabilities::ODE;

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn validate(&self) -> Result<(), ModelError> {
        if self.y_start.abs() > Y_START_LIMIT {
            return Err(format!("|y_start| = {} exceeds {Y_START_LIMIT}", self.y_start.abs()).into());
        }
        Ok(())
    }

    fn initialize(&mut self, experiment: &Experiment) -> Result<(), ModelError> {
        self.y = self.y_start;
        ode::start(self, experiment);
        Ok(())
    }

    fn update_outputs(&mut self) {
        self.der_y = (self.k * self.u - self.y) / self.tau;
    }

    /// Writes `y` before it knows whether the result is usable: the instance layer must throw
    /// such a half-done step away.
    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), ModelError> {
        let target = self.k * self.u;
        self.y = match self.integrator {
            Integrator::Exact => target + (self.y - target) * (-h / self.tau).exp(),
            Integrator::Euler => self.y + h * (target - self.y) / self.tau,
        };
        if !self.y.is_finite() {
            return Err("y diverged".into());
        }
        Ok(())
    }

    fn save_internal(&self, out: &mut Vec<f64>) {
        ode::save_internal(self, out);
    }

    fn restore_internal(&mut self, values: &[f64]) -> Result<(), ModelError> {
        ode::restore_internal(self, values)
    }
}

impl Ode<1> for Lag {
    fn state(&self) -> [f64; 1] {
        [self.y]
    }
    fn set_state(&mut self, x: [f64; 1]) {
        self.y = x[0];
    }
    fn derivatives(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] {
        [(self.k * self.u - x[0]) / self.tau]
    }
    fn derivatives_direction(&self, _t: f64, x: &[f64; 1], seed: &Seed<'_, 1>) -> [f64; 1] {
        let f = (self.k * self.u - x[0]) / self.tau;
        [(-seed.x[0] + self.k * seed.of(vr::U)) / self.tau - f / self.tau * seed.of(vr::TAU)]
    }
    fn output_direction(&self, _t: f64, _x: &[f64; 1], seed: &Seed<'_, 1>, _output: u32) -> f64 {
        seed.x[0]
    }
    fn solver(&self) -> &Solver {
        &self.solver
    }
    fn solver_mut(&mut self) -> &mut Solver {
        &mut self.solver
    }
}

const GUID: &str = "{11111111-2222-3333-4444-555555555555}";
const H: f64 = 0.01;

fn new(interface: Interface) -> Instance<Lag> {
    let logger = Logger::new(None, false);
    Instance::new(logger, GUID, interface)
}

/// A Co-Simulation instance after initialization (StepComplete at t = 0).
fn running() -> Instance<Lag> {
    let mut inst = new(Interface::CoSimulation);
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(inst.phase(), Phase::StepComplete);
    inst
}

fn real(inst: &mut Instance<Lag>, vr: u32) -> f64 {
    let mut out = [f64::NAN];
    inst.get(&[vr], &mut out).unwrap_or_else(|e| panic!("get({vr}): {e}"));
    out[0]
}

fn integer(inst: &mut Instance<Lag>, vr: u32) -> i32 {
    let mut out = [i32::MIN];
    inst.get(&[vr], &mut out).unwrap_or_else(|e| panic!("get({vr}): {e}"));
    out[0]
}

/// The whole instance as bytes: a new FMU state, serialized, then freed.
fn blob(inst: &mut Instance<Lag>) -> Vec<u8> {
    let state = inst.get_fmu_state(0).unwrap();
    let bytes = inst.serialize_fmu_state(state).unwrap();
    inst.free_fmu_state(state).unwrap();
    bytes
}

fn assert_refused<T: std::fmt::Debug>(result: Result<T, String>, words: &[&str]) {
    match result {
        Err(why) => assert!(words.iter().all(|w| why.contains(w)), "the reason {why:?} lacks one of {words:?}"),
        Ok(v) => panic!("accepted ({v:?}); expected a refusal with {words:?}"),
    }
}

// ---- get and set --------------------------------------------------------------------------

#[test]
fn a_new_instance_has_the_tables_start_values() {
    let mut inst = new(Interface::CoSimulation);
    assert_eq!(inst.phase(), Phase::Instantiated);
    assert_eq!(
        [real(&mut inst, vr::TAU), real(&mut inst, vr::K), real(&mut inst, vr::Y_START), real(&mut inst, vr::U)],
        [0.5, 2.0, 0.25, 0.0]
    );
    assert_eq!(integer(&mut inst, vr::INTEGRATOR), Integrator::Exact.value());
}

#[test]
fn an_unknown_or_wrongly_typed_reference_is_refused_before_anything_is_read_or_written() {
    let mut inst = running();
    let mut out = [-1.0; 2];
    assert_refused(inst.get(&[vr::Y, vr::UNKNOWN], &mut out), &["unknown value reference 99", "Real"]);
    assert_eq!(out, [-1.0; 2], "a refused get wrote values");
    // The Integer space has only the enumeration; Real references are unknown there.
    assert_refused(inst.get(&[vr::TAU], &mut [0i32]), &["unknown value reference 3", "Integer"]);
    assert_refused(inst.set(&[vr::U, vr::UNKNOWN], &[0.3, 0.3]), &["unknown value reference 99"]);
    assert_eq!(real(&mut inst, vr::U), 0.0, "the valid half of a refused set was written");
    assert_refused(inst.set(&[vr::INTEGRATOR + 7], &[1i32]), &["unknown value reference 7", "Integer"]);
}

#[test]
fn a_value_outside_its_range_is_refused_with_the_variables_name_and_changes_nothing() {
    let mut inst = new(Interface::CoSimulation);
    for (vr, x, words) in [
        (vr::TAU, 0.0, ["tau", "not > 0"]),
        (vr::TAU, -1.0, ["tau", "not > 0"]),
        (vr::K, 10.5, ["k", "above its maximum 10"]),
        (vr::K, -0.1, ["k", "below its minimum 0"]),
        (vr::U, f64::NAN, ["u", "not a finite number"]),
        (vr::Y_START, f64::INFINITY, ["y_start", "not a finite number"]),
    ] {
        // Set together with a valid value before it: all or nothing.
        assert_refused(inst.set(&[vr::U, vr], &[0.7, x]), &words);
        assert_eq!(real(&mut inst, vr::U), 0.0, "{words:?}: the valid value beside a refused one was written");
    }
    assert_refused(inst.set(&[vr::INTEGRATOR], &[3i32]), &["integrator = 3 is not an item of Integrator"]);
    assert_refused(inst.set(&[vr::INTEGRATOR], &[0i32]), &["not an item"]);
    assert_eq!(integer(&mut inst, vr::INTEGRATOR), 1);
    inst.set(&[vr::K, vr::INTEGRATOR], &[10.0][..]).unwrap_or_else(|e| panic!("k = 10 is in range: {e}"));
    inst.set(&[vr::INTEGRATOR], &[2i32]).unwrap();
    assert_eq!((real(&mut inst, vr::K), integer(&mut inst, vr::INTEGRATOR)), (10.0, 2));
}

#[test]
fn causality_and_variability_decide_what_may_be_set_when() {
    let mut inst = running();
    assert_refused(inst.set(&[vr::Y], &[1.0]), &["y is an output"]);
    assert_refused(inst.set(&[vr::DER_Y], &[1.0]), &["der(y) is a local variable"]);
    assert_refused(inst.set(&[vr::K], &[1.0]), &["k is a fixed parameter", "after initialization"]);
    assert_refused(inst.set(&[vr::INTEGRATOR], &[2i32]), &["integrator is a fixed parameter"]);
    inst.set(&[vr::TAU, vr::U], &[0.25, 1.0]).expect("a tunable parameter and an input between steps");
    assert_eq!(real(&mut inst, vr::TAU), 0.25);
    // The new τ takes effect in the next step: the exact solution from y(0) = y_start.
    inst.do_step(0.0, H).unwrap();
    let expected = 2.0 + (0.25 - 2.0) * (-H / 0.25f64).exp();
    assert_eq!(real(&mut inst, vr::Y).to_bits(), expected.to_bits());
}

#[test]
fn outputs_are_brought_up_to_date_before_they_are_read() {
    let mut inst = running();
    inst.set(&[vr::U], &[0.5]).unwrap();
    // der(y) = (k u − y)/τ with k = 2, y = y_start = 0.25, τ = 0.5.
    assert_eq!(real(&mut inst, vr::DER_Y), (2.0 * 0.5 - 0.25) / 0.5);
}

// ---- initialization and steps ---------------------------------------------------------------

#[test]
fn a_refused_initialization_changes_nothing() {
    let mut inst = new(Interface::CoSimulation);
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set(&[vr::Y_START], &[2.0 * Y_START_LIMIT]).unwrap(); // each value alone is fine
    let before = blob(&mut inst);
    assert_refused(inst.exit_initialization_mode(), &["y_start"]);
    assert_eq!(inst.phase(), Phase::InitializationMode, "the C layer, not the instance, enters Error");
    assert_eq!(blob(&mut inst), before);
    inst.set(&[vr::Y_START], &[1.0]).unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(real(&mut inst, vr::Y), 1.0);
}

#[test]
fn setup_experiment_checks_its_arguments() {
    let mut inst = new(Interface::CoSimulation);
    assert_refused(inst.setup_experiment(Some(0.0), 0.0, None), &["tolerance"]);
    assert_refused(inst.setup_experiment(Some(1.5), 0.0, None), &["tolerance"]);
    assert_refused(inst.setup_experiment(None, f64::NAN, None), &["startTime"]);
    assert_refused(inst.setup_experiment(None, 1.0, Some(0.5)), &["stopTime 0.5 must be >= startTime 1"]);
    inst.setup_experiment(Some(1e-6), 2.0, Some(f64::INFINITY)).expect("+inf is \"no end\"");
    assert_eq!(inst.time(), 2.0);
}

#[test]
fn a_step_advances_time_and_state_by_the_models_law() {
    let mut inst = running();
    inst.set(&[vr::U], &[1.0]).unwrap();
    let mut y = 0.25;
    for n in 0..5 {
        inst.do_step(n as f64 * H, H).unwrap();
        y = 2.0 + (y - 2.0) * (-H / 0.5f64).exp();
        assert_eq!(real(&mut inst, vr::Y).to_bits(), y.to_bits(), "step {n}");
    }
    assert!((inst.time() - 5.0 * H).abs() < 1e-15);
}

#[test]
fn a_refused_step_changes_nothing() {
    let mut inst = running();
    inst.do_step(0.0, H).unwrap();
    let (t, y) = (inst.time(), real(&mut inst, vr::Y));
    let before = blob(&mut inst);
    for (t_step, h, words) in [
        (t, 0.0, "communicationStepSize 0 must be finite and > 0"),
        (t, -H, "communicationStepSize"),
        (t, f64::NAN, "communicationStepSize"),
        (t + 1.0, H, "does not match the FMU's time"),
        (f64::NAN, H, "currentCommunicationPoint"),
        (t, 1e-30, "below the resolution"),
    ] {
        assert_refused(inst.do_step(t_step, h), &[words]);
        assert_eq!(blob(&mut inst), before, "do_step({t_step}, {h}) changed the instance");
    }
    // A step the model itself fails, after it has written y: thrown away as a whole.
    inst.set(&[vr::U], &[f64::MAX]).unwrap();
    let before = blob(&mut inst);
    assert_refused(inst.do_step(t, 1e3), &["y diverged", "at t = "]);
    assert_eq!((inst.time(), blob(&mut inst)), (t, before), "a failed step left a trace");
    inst.set(&[vr::U], &[0.0]).unwrap();
    assert_eq!(real(&mut inst, vr::Y), y);
    inst.do_step(t, H).expect("the instance steps on after a failed step");
}

// ---- FMU states -----------------------------------------------------------------------------

/// Ten steps with a varying input; y after each, as bits.
fn run(inst: &mut Instance<Lag>) -> Vec<u64> {
    (0..10)
        .map(|n| {
            inst.set(&[vr::U], &[(n as f64 * 0.7).sin()]).unwrap();
            inst.do_step(inst.time(), H).unwrap();
            real(inst, vr::Y).to_bits()
        })
        .collect()
}

#[test]
fn an_fmu_state_encodes_and_decodes_to_an_instance_that_continues_bit_identically() {
    let mut inst = running();
    run(&mut inst);
    let state = inst.get_fmu_state(0).unwrap();
    let bytes = inst.serialize_fmu_state(state).unwrap();
    let first = run(&mut inst);
    // Restored from the live state and from its decoded copy, in this instance and in another.
    inst.set_fmu_state(state).unwrap();
    assert_eq!(run(&mut inst), first, "after fmi2SetFMUstate");
    let copy = inst.deserialize_fmu_state(&bytes).unwrap();
    assert_ne!(copy, state, "deserializing makes a new state");
    assert_eq!(inst.serialize_fmu_state(copy).unwrap(), bytes, "decode then encode gives the same bytes");
    inst.set_fmu_state(copy).unwrap();
    assert_eq!(run(&mut inst), first, "after a decoded state");
    let mut other = new(Interface::CoSimulation);
    let theirs = other.deserialize_fmu_state(&bytes).unwrap();
    other.set_fmu_state(theirs).unwrap();
    assert_eq!(other.phase(), Phase::StepComplete);
    assert_eq!(run(&mut other), first, "in another instance");
}

#[test]
fn an_fmu_state_is_reused_when_asked_and_refused_when_it_is_not_this_instances() {
    let mut inst = running();
    let state = inst.get_fmu_state(0).unwrap();
    run(&mut inst);
    assert_eq!(inst.get_fmu_state(state).unwrap(), state, "fmi2GetFMUstate into an existing state");
    let mut other = running();
    let foreign = other.get_fmu_state(0).unwrap();
    assert_refused(inst.set_fmu_state(foreign), &["not a live FMU state of this instance"]);
    assert_refused(inst.serialize_fmu_state(foreign), &["not a live FMU state"]);
    assert_refused(inst.get_fmu_state(foreign), &["not a live FMU state"]);
    inst.free_fmu_state(state).unwrap();
    assert_refused(inst.set_fmu_state(state), &["not a live FMU state"]);
    assert_refused(inst.free_fmu_state(state), &["not a live FMU state"]);
    inst.free_fmu_state(0).expect("freeing NULL is a no-op");
}

#[test]
fn a_blob_that_is_not_a_state_of_this_model_and_interface_is_refused() {
    let mut inst = running();
    let good = blob(&mut inst);
    let mut flipped = good.clone();
    flipped[good.len() / 2] ^= 0x10;
    for (bytes, words) in [
        (Vec::new(), "bad magic"),
        (good[..good.len() - 1].to_vec(), ""),
        (flipped, ""),
        ([good.as_slice(), &[0]].concat(), ""),
    ] {
        assert_refused(inst.deserialize_fmu_state(&bytes), &[words]);
    }
    let logger = Logger::new(None, false);
    let mut other_guid =
        Instance::<Lag>::new(logger, "{00000000-0000-0000-0000-000000000000}", Interface::CoSimulation);
    assert_refused(other_guid.deserialize_fmu_state(&good), &["GUID"]);
    let mut me = new(Interface::ModelExchange);
    assert_refused(me.deserialize_fmu_state(&good), &["Co-Simulation instance", "this instance is Model Exchange"]);
}

// ---- the error state ------------------------------------------------------------------------

const EVERY_CALL: [Call; 29] = [
    Call::SetDebugLogging,
    Call::FreeInstance,
    Call::SetupExperiment,
    Call::EnterInitializationMode,
    Call::ExitInitializationMode,
    Call::Terminate,
    Call::Reset,
    Call::Get,
    Call::SetReal,
    Call::SetInteger,
    Call::SetBoolean,
    Call::SetString,
    Call::FmuState,
    Call::GetDirectionalDerivative,
    Call::SetRealInputDerivatives,
    Call::GetRealOutputDerivatives,
    Call::DoStep,
    Call::CancelStep,
    Call::GetStatus,
    Call::EnterEventMode,
    Call::NewDiscreteStates,
    Call::EnterContinuousTimeMode,
    Call::CompletedIntegratorStep,
    Call::SetTime,
    Call::SetContinuousStates,
    Call::GetEventIndicators,
    Call::GetContinuousStates,
    Call::GetDerivatives,
    Call::GetNominalsOfContinuousStates,
];

#[test]
fn in_the_error_state_only_reading_states_logging_reset_and_free_are_allowed() {
    let mut inst = running();
    run(&mut inst);
    let good = inst.get_fmu_state(0).unwrap();
    inst.enter_error();
    assert_eq!(inst.phase(), Phase::Error);
    // FMI 2.0.4 §4.2.4, the error column (footnote 7: values readable for debugging).
    let allowed = [
        Call::SetDebugLogging,
        Call::FreeInstance,
        Call::Reset,
        Call::FmuState,
        Call::Get,
        Call::GetDirectionalDerivative,
        Call::GetRealOutputDerivatives,
    ];
    for call in EVERY_CALL {
        match inst.check_phase(call) {
            Ok(()) => assert!(allowed.contains(&call), "{call:?} is allowed in the error state"),
            Err(why) if allowed.contains(&call) => panic!("{call:?} is refused in the error state: {why}"),
            Err(why) if call.serves(Interface::CoSimulation) => {
                assert!(why.contains("not allowed in state Error"), "{call:?}: {why}")
            }
            Err(why) => assert!(why.contains("not a function of Co-Simulation"), "{call:?}: {why}"),
        }
    }
    // FMI 2.0 §2.1.3: the simulation can restart from an FMU state taken before the error.
    inst.set_fmu_state(good).unwrap();
    assert_eq!(inst.phase(), Phase::StepComplete);
    inst.do_step(inst.time(), H).unwrap();
    // Or from scratch: fmi2Reset gives the start values back and keeps the FMU states.
    inst.enter_error();
    inst.reset().unwrap();
    assert_eq!((inst.phase(), inst.time()), (Phase::Instantiated, 0.0));
    assert_eq!(real(&mut inst, vr::U), 0.0);
    inst.set_fmu_state(good).expect("FMU states survive fmi2Reset");
}

// ---- Model Exchange -------------------------------------------------------------------------

#[test]
fn the_ode_face_serves_model_exchange_with_checked_arguments() {
    let mut inst = new(Interface::ModelExchange);
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(inst.phase(), Phase::EventMode);
    assert_eq!(inst.new_discrete_states().unwrap(), Default::default());
    inst.enter_continuous_time_mode().unwrap();
    inst.set(&[vr::U], &[1.5]).unwrap();
    assert_refused(inst.set(&[vr::TAU], &[0.2]), &["tau is a tunable parameter", "Event Mode"]);
    inst.set_time(0.3).unwrap();
    inst.set_continuous_states::<1>(&[2.0]).unwrap();
    let mut x = [0.0];
    inst.get_continuous_states::<1>(&mut x).unwrap();
    assert_eq!(x, [2.0]);
    let mut dx = [f64::NAN];
    inst.get_derivatives::<1>(&mut dx).unwrap();
    assert_eq!(dx, [(2.0 * 1.5 - 2.0) / 0.5]);
    assert_eq!(real(&mut inst, vr::DER_Y), dx[0], "der(y) read as a variable");
    // ∂der(y)/∂y = −1/τ, ∂der(y)/∂u = k/τ, ∂der(y)/∂τ = −der(y)/τ; ∂y/∂y = 1.
    let mut out = [f64::NAN; 2];
    inst.directional_derivative::<1>(&[vr::DER_Y, vr::Y], &[vr::Y], &[1.0], &mut out).unwrap();
    assert_eq!(out, [-1.0 / 0.5, 1.0]);
    inst.directional_derivative::<1>(&[vr::DER_Y], &[vr::U, vr::TAU], &[1.0, 1.0], &mut out[..1]).unwrap();
    assert_eq!(out[0], 2.0 / 0.5 - dx[0] / 0.5);

    let before = blob(&mut inst);
    assert_refused(inst.set_continuous_states::<1>(&[1.0, 2.0]), &["x has 2 elements; this FMU has 1"]);
    assert_refused(inst.set_continuous_states::<1>(&[f64::NAN]), &["x[0]", "not finite"]);
    assert_refused(inst.get_derivatives::<1>(&mut [0.0; 2]), &["derivatives has 2 elements"]);
    assert_refused(inst.set_time(f64::INFINITY), &["not finite"]);
    assert_refused(inst.get_event_indicators(1), &["eventIndicators has 1 elements; this FMU has 0"]);
    assert_refused(inst.directional_derivative::<1>(&[vr::U], &[vr::Y], &[1.0], &mut out[..1]), &["not an unknown"]);
    assert_refused(inst.directional_derivative::<1>(&[vr::Y], &[vr::K], &[1.0], &mut out[..1]), &["not a known"]);
    assert_refused(
        inst.directional_derivative::<1>(&[vr::Y], &[vr::U, vr::U], &[1.0, 1.0], &mut out[..1]),
        &["given twice"],
    );
    assert_eq!(blob(&mut inst), before, "a refused Model Exchange call changed the instance");
    let mut nominal = [0.0];
    inst.get_nominals::<1>(&mut nominal).unwrap();
    assert_eq!(nominal, [1.0]);
}
