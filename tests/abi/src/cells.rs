//! The engine of the misuse matrices (`state_matrix.rs` for Co-Simulation, `me_state_matrix.rs`
//! for Model Exchange): a *cell* is one call made on a fresh instance brought to one state by
//! the standard's call sequence; its answer, its log and the state afterwards are checked
//! against what the cell expects. The state axis (every function with valid arguments in every
//! state) is built for both interfaces by [`crate::state_axis`]; each test file adds its own
//! argument axis.

use std::cell::RefCell;
use std::ptr::null_mut;
use std::rc::Rc;

use fmu_framework::fmi2::ffi::*;

use crate::api::{Api, MeApi};
use crate::description::ScalarVariable;
use crate::fmu::{Fmu, Roles};
use crate::instance::Instance;
use crate::log::LogRecord;
use crate::standard::{blob_time, standard_allows, standard_allows_me, standard_may_set, standard_may_set_me, Phase};

use Phase::*;

/// Which of the standard's state machines a matrix walks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    /// The states an instance of this interface can reach.
    pub fn phases(self) -> &'static [Phase] {
        match self {
            Interface::CoSimulation => &Phase::CO_SIMULATION,
            Interface::ModelExchange => &Phase::MODEL_EXCHANGE,
        }
    }

    /// The standard's table (FMI 2.0.4 §4.2.4 or §3.2.3, transcribed in [`crate::standard`]).
    pub fn allows(self, function: &str, phase: Phase) -> bool {
        match self {
            Interface::CoSimulation => standard_allows(function, phase),
            Interface::ModelExchange => standard_allows_me(function, phase),
        }
    }

    /// The table's footnotes on which variables may be set where.
    pub fn may_set(self, v: &ScalarVariable, phase: Phase) -> bool {
        match self {
            Interface::CoSimulation => standard_may_set(v, phase),
            Interface::ModelExchange => standard_may_set_me(v, phase),
        }
    }

    pub fn fmi_type(self) -> fmi2Type {
        match self {
            Interface::CoSimulation => fmi2CoSimulation,
            Interface::ModelExchange => fmi2ModelExchange,
        }
    }

    /// The Model Exchange matrix asks more of a refusal than the Co-Simulation one does: its
    /// message says why (the state, the variable, or "Model Exchange"), and the instance is
    /// otherwise unchanged (its serialized state, phase aside, is the same).
    pub fn strict_refusals(self) -> bool {
        self == Interface::ModelExchange
    }
}

/// What a call of a function without a result reports.
pub const VOID: fmi2Status = 0xFFFF;

/// What a cell must answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Expect {
    Ok,
    Discard,
    /// fmi2Error and a logStatusError message (status fmi2Error) naming the function.
    Error,
    /// fmi2Error and the instance unchanged. Nothing is logged when there is no instance to log
    /// through (fmi2Instantiate without callbacks); a call with a NULL component is told through
    /// the latest instance of the FMU made on the calling thread: the cell's (see [`run`]).
    Refused,
    /// fmi2FreeInstance returned (it has no result).
    Returned,
}

/// What a cell's call works on: a fresh instance in the wanted state, a live FMU state of that
/// instance (taken in that state) and the same state serialized.
pub struct Cell {
    pub interface: Interface,
    pub fmu: &'static Fmu,
    pub roles: Roles,
    pub inst: Instance,
    pub state: fmi2FMUstate,
    pub blob: Vec<u8>,
    /// The FMU's time in this state.
    pub time: f64,
    /// What the call itself found wrong (values read back, pointers written).
    problems: RefCell<Vec<String>>,
}

impl Cell {
    pub fn c(&self) -> fmi2Component {
        self.inst.c
    }
    pub fn api(&self) -> &'static Api {
        &self.fmu.api
    }
    pub fn me(&self) -> &'static MeApi {
        self.inst.me()
    }
    pub fn nx(&self) -> usize {
        self.fmu.nx
    }
    pub fn problem(&self, text: String) {
        self.problems.borrow_mut().push(text);
    }

    /// Reads one Real back (in a state where fmi2GetReal is allowed) and compares it.
    pub fn expect_value(&self, v: &ScalarVariable, expected: f64) {
        match self.inst.get_real(&[v.vr]) {
            Ok(x) if x[0].to_bits() == expected.to_bits() => {}
            other => self.problem(format!("{} reads {other:?}, expected {expected}", v.name)),
        }
    }

    /// The derivative variables' value references, in state order.
    pub fn derivative_vrs(&self) -> Vec<u32> {
        self.fmu.variables.iter().filter(|v| v.name.starts_with("der(")).map(|v| v.vr).collect()
    }

    /// The states' value references, in state order.
    pub fn state_vrs(&self) -> Vec<u32> {
        self.fmu
            .variables
            .iter()
            .filter(|v| v.name.starts_with("der("))
            .map(|v| self.fmu.vr(&v.name[4..v.name.len() - 1]))
            .collect()
    }

    /// A new instance of `interface`, brought to `phase` by the standard's call sequence.
    pub fn reach(fmu: &'static Fmu, interface: Interface, phase: Phase) -> Result<Cell, String> {
        let (inst, time) = match interface {
            Interface::CoSimulation => reach_co_simulation(fmu, phase)?,
            Interface::ModelExchange => reach_model_exchange(fmu, phase)?,
        };
        match inst.phase() {
            Ok(p) if p == phase => {}
            other => return Err(format!("the call sequence for {phase:?} led to {other:?}")),
        }
        let state = inst.get_state();
        let blob = inst.serialize(state).map_err(|s| format!("fmi2SerializeFMUstate in {phase:?} = {s}"))?;
        let time = match time {
            Some(t) => t,
            None => blob_time(&blob).ok_or("no time in the blob")?,
        };
        inst.log.clear();
        Ok(Cell { interface, fmu, roles: fmu.roles(), inst, state, blob, time, problems: RefCell::default() })
    }
}

fn step(inst: &Instance, phase: Phase, what: &str, status: fmi2Status) -> Result<(), String> {
    match status {
        fmi2OK => Ok(()),
        s => Err(format!("reaching {phase:?}: {what} = {s}: {:?}", inst.log.errors())),
    }
}

/// A Co-Simulation instance in `phase`, and its time (a step has been made from StepComplete on).
fn reach_co_simulation(fmu: &'static Fmu, phase: Phase) -> Result<(Instance, Option<f64>), String> {
    let inst = fmu.instantiate(&format!("{} in {phase:?}", fmu.model));
    let h = fmu.step_size;
    let mut time = 0.0;
    if phase != Instantiated {
        step(&inst, phase, "fmi2SetupExperiment", inst.setup_experiment(None, 0.0, None))?;
        step(&inst, phase, "fmi2EnterInitializationMode", inst.enter_initialization_mode())?;
    }
    if matches!(phase, StepComplete | Terminated | Error) {
        step(&inst, phase, "fmi2ExitInitializationMode", inst.exit_initialization_mode())?;
        step(&inst, phase, "fmi2DoStep", inst.do_step(0.0, h))?;
        time = h;
    }
    if phase == Terminated {
        step(&inst, phase, "fmi2Terminate", inst.terminate())?;
    }
    if phase == Error && inst.do_step(time, -h) != fmi2Error {
        return Err("fmi2DoStep with h < 0 was accepted".into());
    }
    Ok((inst, Some(time)))
}

/// A Model Exchange instance in `phase`; its time is read from its serialized state.
fn reach_model_exchange(fmu: &'static Fmu, phase: Phase) -> Result<(Instance, Option<f64>), String> {
    let inst = fmu.instantiate_me(&format!("{} in {phase:?}", fmu.model));
    let h = fmu.step_size;
    if phase != Instantiated {
        step(&inst, phase, "fmi2SetupExperiment", inst.setup_experiment(None, 0.0, None))?;
        step(&inst, phase, "fmi2EnterInitializationMode", inst.enter_initialization_mode())?;
    }
    if matches!(phase, EventMode | ContinuousTimeMode | Terminated | Error) {
        step(&inst, phase, "fmi2ExitInitializationMode", inst.exit_initialization_mode())?;
        step(&inst, phase, "fmi2NewDiscreteStates", inst.new_discrete_states().0)?;
    }
    if matches!(phase, ContinuousTimeMode | Terminated | Error) {
        // One explicit Euler step, so that time and states are not the initial ones.
        step(&inst, phase, "fmi2EnterContinuousTimeMode", inst.enter_continuous_time_mode())?;
        inst.drive(3);
        let x = inst.states().map_err(|s| format!("fmi2GetContinuousStates = {s}"))?;
        let dx = inst.derivatives().map_err(|s| format!("fmi2GetDerivatives = {s}"))?;
        step(&inst, phase, "fmi2SetTime", inst.set_time(h))?;
        let x: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + 0.05 + h * d).collect();
        step(&inst, phase, "fmi2SetContinuousStates", inst.set_states(&x))?;
        step(&inst, phase, "fmi2CompletedIntegratorStep", inst.completed_integrator_step().0)?;
    }
    if phase == Terminated {
        step(&inst, phase, "fmi2EnterEventMode", inst.enter_event_mode())?;
        step(&inst, phase, "fmi2Terminate", inst.terminate())?;
    }
    if phase == Error && inst.set_time(f64::NAN) != fmi2Error {
        return Err("fmi2SetTime(NaN) was accepted".into());
    }
    Ok((inst, None))
}

/// A serialized state with the phase code zeroed and the checksum dropped: what a refused
/// call must not change.
pub fn masked(blob: &[u8]) -> Vec<u8> {
    let mut b = blob[..blob.len().saturating_sub(4)].to_vec();
    let at = 12 + u16::from_le_bytes([b[10], b[11]]) as usize;
    b[at] = 0;
    b
}

/// A call with valid arguments, taking the component separately so that the same call is
/// also made with a NULL component.
pub type Call = Rc<dyn Fn(&Cell, fmi2Component) -> fmi2Status>;

pub fn call(f: impl Fn(&Cell, fmi2Component) -> fmi2Status + 'static) -> Call {
    Rc::new(f)
}

/// One cell: a call in a state and what it must do.
pub struct Case {
    pub label: String,
    pub function: &'static str,
    pub phase: Phase,
    pub expect: Expect,
    /// Words the error message must contain besides the function's name.
    pub words: Vec<String>,
    /// The state afterwards; `None` when the call frees the instance.
    pub after: Option<Phase>,
    /// The call is made with NULL instead of the cell's component; the refusal is logged through
    /// the cell's instance, the latest of its FMU made on this thread.
    pub null_component: bool,
    pub call: Call,
}

/// A cell whose state afterwards is the error state if it must fail, else the state it starts in.
pub fn case(function: &'static str, phase: Phase, label: impl Into<String>, expect: Expect, call: Call) -> Case {
    let after = Some(if expect == Expect::Error { Error } else { phase });
    Case { label: label.into(), function, phase, expect, words: Vec::new(), after, null_component: false, call }
}

impl Case {
    pub fn words(mut self, words: &[&str]) -> Case {
        self.words = words.iter().map(|w| w.to_string()).collect();
        self
    }
    pub fn after(mut self, after: Option<Phase>) -> Case {
        self.after = after;
        self
    }
    /// Made with a NULL component: refused (or, for fmi2FreeInstance, returned), the instance
    /// left in `after`.
    pub fn with_null_component(mut self) -> Case {
        self.null_component = true;
        self
    }
}

/// A status as the cells' messages name it: [`VOID`] is a void function's "(returned)".
pub fn status_name(s: fmi2Status) -> String {
    if s == VOID {
        "(returned)".into()
    } else {
        fmi2_status_name(s)
    }
}

/// The standard's name of a status an FMI 2.0 function returned ("status N" for any other value).
pub fn fmi2_status_name(s: fmi2Status) -> String {
    match s {
        fmi2OK => "fmi2OK".into(),
        fmi2Warning => "fmi2Warning".into(),
        fmi2Discard => "fmi2Discard".into(),
        fmi2Error => "fmi2Error".into(),
        fmi2Fatal => "fmi2Fatal".into(),
        fmi2Pending => "fmi2Pending".into(),
        other => format!("status {other}"),
    }
}

/// What is wrong with one cell's answer: against the standard (status, a logged reason, the
/// state afterwards), and in the wording of the reason (it names the function called).
#[derive(Default)]
pub struct Verdict {
    pub semantics: Vec<String>,
    pub naming: Vec<String>,
}

/// Runs one cell on a fresh instance of `fmu`.
pub fn run(fmu: &'static Fmu, interface: Interface, case: &Case) -> Verdict {
    let cell = match Cell::reach(fmu, interface, case.phase) {
        Ok(cell) => cell,
        Err(e) => return Verdict { semantics: vec![e], naming: Vec::new() },
    };
    let c = if case.null_component { null_mut() } else { cell.c() };
    let status = (case.call)(&cell, c);
    let records = cell.inst.log.records();
    let mut problems = cell.problems.take();

    let expected = match case.expect {
        Expect::Ok => fmi2OK,
        Expect::Discard => fmi2Discard,
        Expect::Error | Expect::Refused => fmi2Error,
        Expect::Returned => VOID,
    };
    if status != expected {
        problems.push(format!("answered {}, expected {}", status_name(status), status_name(expected)));
    }
    let naming = check_reason(interface, case, &records, &mut problems);
    check_logger_arguments(&cell, case, &records, &mut problems);
    match case.after {
        None => cell.inst.release_freed(), // freed by the call
        Some(after) => {
            match cell.inst.phase() {
                Ok(p) if p == after => {}
                other => problems.push(format!("state afterwards {other:?}, expected {after:?}")),
            }
            let refused = matches!(case.expect, Expect::Error | Expect::Refused);
            if refused && interface.strict_refusals() {
                check_unchanged(&cell, case, &mut problems);
            }
        }
    }
    Verdict { semantics: problems, naming }
}

/// An error cell (or a NULL component) logs a logStatusError message with the case's words
/// that names the function (a missing name is a naming problem, returned); any other cell
/// logs no error.
fn check_reason(interface: Interface, case: &Case, records: &[LogRecord], problems: &mut Vec<String>) -> Vec<String> {
    let is_error = |r: &&LogRecord| r.status == fmi2Error || r.category == "logStatusError";
    let errors: Vec<&LogRecord> = records.iter().filter(is_error).collect();
    let mut naming = Vec::new();
    if case.expect == Expect::Error || case.null_component {
        let explains = |r: &&&LogRecord| {
            r.category == "logStatusError"
                && r.status == fmi2Error
                && case.words.iter().all(|w| r.message.contains(w.as_str()))
        };
        let messages: Vec<&str> = errors.iter().map(|r| r.message.as_str()).collect();
        // The Model Exchange matrix accepts any explaining message that names the function; the
        // Co-Simulation one requires the first explaining message to name it.
        let names = |r: &&&LogRecord| r.message.contains(case.function);
        let named = errors.iter().find(|r| explains(r) && names(r)).filter(|_| interface.strict_refusals());
        match named.or_else(|| errors.iter().find(|r| explains(r))) {
            None => problems.push(format!("no logStatusError message with {:?}; logged: {messages:?}", case.words)),
            Some(r) if !r.message.contains(case.function) => {
                naming.push(format!("{:?} does not name {}", r.message, case.function))
            }
            Some(_) => {}
        }
    } else if !errors.is_empty() {
        problems
            .push(format!("unexpected error messages: {:?}", errors.iter().map(|r| &r.message).collect::<Vec<_>>()));
    }
    naming
}

/// Every message goes to the cell's logger environment under an instance name of the FMU, in
/// a declared category.
fn check_logger_arguments(cell: &Cell, case: &Case, records: &[LogRecord], problems: &mut Vec<String>) {
    for r in records {
        // A refused fmi2Instantiate logs under the name it was given.
        let name_ok = case.function == "fmi2Instantiate" || r.instance_name.starts_with(&cell.fmu.model);
        if r.environment != cell.inst.log.environment() || !name_ok {
            problems.push(format!(
                "logger called with environment {:#x} and instance name {:?}",
                r.environment, r.instance_name
            ));
        }
        if !cell.fmu.log_categories.contains(&r.category) {
            problems.push(format!("undeclared log category {}", r.category));
        }
    }
}

/// A refused call changes nothing but the phase (and not even that with a NULL component).
fn check_unchanged(cell: &Cell, case: &Case, problems: &mut Vec<String>) {
    let mut state: fmi2FMUstate = null_mut();
    let n = cell.inst.log.len();
    // SAFETY: a live instance and a valid out pointer.
    let got = unsafe { (cell.api().fmi2GetFMUstate)(cell.c(), &mut state) };
    let now = if got == fmi2OK { cell.inst.serialize(state).ok() } else { None };
    cell.inst.free_state(&mut state);
    cell.inst.log.truncate(n);
    match now {
        Some(now) if case.expect == Expect::Refused && now != cell.blob => {
            problems.push("a call with a NULL component changed the instance".into())
        }
        Some(now) if masked(&now) != masked(&cell.blob) => {
            problems.push("the refused call changed the instance (serialized state differs)".into())
        }
        Some(_) => {}
        None => problems.push("the state could not be read back".into()),
    }
}

/// Runs every case on `fmu`; one line "model: cell: problems" per failing cell, against the
/// standard and in the wording of the reasons.
pub fn run_all(fmu: &'static Fmu, interface: Interface, cases: &[Case]) -> (Vec<String>, Vec<String>) {
    let (mut semantics, mut naming) = (Vec::new(), Vec::new());
    for c in cases {
        let verdict = run(fmu, interface, c);
        for (problems, into) in [(verdict.semantics, &mut semantics), (verdict.naming, &mut naming)] {
            if !problems.is_empty() {
                into.push(format!("{}: {}: {}", fmu.model, c.label, problems.join("; ")));
            }
        }
    }
    (semantics, naming)
}
