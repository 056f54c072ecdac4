//! The misuse matrix, for every FMU of the workspace.
//!
//! 1. The state axis: every exported FMI 2.0 function, called with valid arguments, in every
//!    state an instance can reach (instantiated, initialization mode, step complete, terminated,
//!    error; each reached by a real call sequence). Where the standard's table (FMI 2.0.4
//!    §4.2.4, written down independently in `common::standard_allows`) allows the call, the
//!    answer is fmi2OK (fmi2Discard for a status this synchronous FMU does not have, fmi2Error
//!    for a capability the model description does not declare); where it does not, fmi2Error
//!    and a logStatusError message that names the function. The state afterwards is read back
//!    from a serialized FMU state and must be the one the standard's transition gives (the error
//!    state after any fmi2Error).
//! 2. The argument axis: NULL component, NULL arrays with n > 0, n = 0 with NULL arrays, unknown
//!    value references, the wrong type's accessor, NaN/Inf, fixed parameters after
//!    initialization, bad doStep arguments, freed and foreign FMU states, bad blobs, bad
//!    fmi2Instantiate arguments, unknown log categories and status kinds.
//!
//! Nothing here names a model's variable: the roles (an input, an output, a tunable and a fixed
//! parameter, an enumeration) come from each model description. Every failing cell is
//! collected, so one run lists every defect.

#![allow(non_upper_case_globals)] // the standard's constant names, used in patterns

mod common;

use std::cell::RefCell;
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};
use std::rc::Rc;

use common::*;
use fmu_framework::fmi2::ffi::*;
use Phase::*;

/// What a cell must answer.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Expect {
    Ok,
    Discard,
    /// fmi2Error and a logStatusError message (status fmi2Error) naming the function.
    Error,
    /// fmi2Error and the instance unchanged. Nothing is logged when there is no instance to log
    /// through (fmi2Instantiate without callbacks); a call with a NULL component is told through
    /// the latest instance of the FMU made on the calling thread: the cell's (see `run`).
    Refused,
    /// fmi2FreeInstance returned (it has no result).
    Returned,
}

/// What a call of a function without a result reports.
const VOID: fmi2Status = 0xFFFF;

/// What a cell's call works on: a fresh instance in the wanted state, a live FMU state of that
/// instance (taken in that state) and the same state serialized.
struct Cell {
    fmu: &'static Fmu,
    roles: Roles,
    inst: Instance,
    state: fmi2FMUstate,
    blob: Vec<u8>,
    /// The FMU's time (fmi2LastSuccessfulTime) in this state.
    time: f64,
    /// What the call itself found wrong (values read back, pointers written).
    problems: RefCell<Vec<String>>,
}

impl Cell {
    fn c(&self) -> fmi2Component {
        self.inst.c
    }
    fn api(&self) -> &'static Api {
        &self.fmu.api
    }
    fn problem(&self, text: String) {
        self.problems.borrow_mut().push(text);
    }
    /// Reads one Real back (in a state where fmi2GetReal is allowed) and compares it.
    fn expect_value(&self, v: &ScalarVariable, expected: f64) {
        match self.inst.get_real(&[v.vr]) {
            Ok(x) if x[0].to_bits() == expected.to_bits() => {}
            other => self.problem(format!("{} reads {other:?}, expected {expected}", v.name)),
        }
    }

    /// A new instance, brought to `phase` by the standard's call sequence.
    fn reach(fmu: &'static Fmu, phase: Phase) -> Result<Cell, String> {
        let inst = fmu.instantiate(&format!("{} in {phase:?}", fmu.model));
        let h = fmu.step_size;
        let mut time = 0.0;
        let step = |what: &str, status: fmi2Status| match status {
            fmi2OK => Ok(()),
            s => Err(format!("reaching {phase:?}: {what} = {s}: {:?}", inst.log.errors())),
        };
        if phase != Instantiated {
            step("fmi2SetupExperiment", inst.setup_experiment(None, 0.0, None))?;
            step("fmi2EnterInitializationMode", inst.enter_initialization_mode())?;
        }
        if matches!(phase, StepComplete | Terminated | Error) {
            step("fmi2ExitInitializationMode", inst.exit_initialization_mode())?;
            step("fmi2DoStep", inst.do_step(0.0, h))?;
            time = h;
        }
        if phase == Terminated {
            step("fmi2Terminate", inst.terminate())?;
        }
        if phase == Error && inst.do_step(time, -h) != fmi2Error {
            return Err("fmi2DoStep with h < 0 was accepted".into());
        }
        match inst.phase() {
            Ok(p) if p == phase => {}
            other => return Err(format!("the call sequence for {phase:?} led to {other:?}")),
        }
        let state = inst.get_state();
        let blob = inst.serialize(state).map_err(|s| format!("fmi2SerializeFMUstate in {phase:?} = {s}"))?;
        inst.log.clear();
        Ok(Cell { fmu, roles: fmu.roles(), inst, state, blob, time, problems: RefCell::default() })
    }
}

/// A call with valid arguments, taking the component separately so that the same call is
/// also made with a NULL component.
type Call = Rc<dyn Fn(&Cell, fmi2Component) -> fmi2Status>;

struct Case {
    label: String,
    function: &'static str,
    phase: Phase,
    expect: Expect,
    /// Words the error message must contain besides the function's name.
    words: Vec<String>,
    /// The state afterwards; `None` when the call frees the instance.
    after: Option<Phase>,
    /// The call is made with NULL instead of the cell's component; the refusal is logged through
    /// the cell's instance, the latest of its FMU made on this thread.
    null_component: bool,
    call: Call,
}

fn case(function: &'static str, phase: Phase, label: impl Into<String>, expect: Expect, call: Call) -> Case {
    let after = match expect {
        Expect::Error => Some(Error),
        _ => Some(phase),
    };
    Case { label: label.into(), function, phase, expect, words: Vec::new(), after, null_component: false, call }
}

impl Case {
    fn words(mut self, words: &[&str]) -> Case {
        self.words = words.iter().map(|w| w.to_string()).collect();
        self
    }
    fn after(mut self, after: Option<Phase>) -> Case {
        self.after = after;
        self
    }
}

fn call(f: impl Fn(&Cell, fmi2Component) -> fmi2Status + 'static) -> Call {
    Rc::new(f)
}

fn status_name(s: fmi2Status) -> String {
    match s {
        fmi2OK => "fmi2OK".into(),
        fmi2Warning => "fmi2Warning".into(),
        fmi2Discard => "fmi2Discard".into(),
        fmi2Error => "fmi2Error".into(),
        fmi2Fatal => "fmi2Fatal".into(),
        fmi2Pending => "fmi2Pending".into(),
        VOID => "(returned)".into(),
        other => format!("status {other}"),
    }
}

/// What is wrong with one cell's answer: against the standard (status, a logged reason, the
/// state afterwards), and in the wording of the reason (it names the function called).
#[derive(Default)]
struct Verdict {
    semantics: Vec<String>,
    naming: Vec<String>,
}

/// Runs one cell.
fn run(fmu: &'static Fmu, case: &Case) -> Verdict {
    let cell = match Cell::reach(fmu, case.phase) {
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
        match errors.iter().find(|r| explains(r)) {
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
    for r in &records {
        // A refused fmi2Instantiate logs under the name it was given.
        let name_ok = case.function == "fmi2Instantiate" || r.instance_name.starts_with(&fmu.model);
        if r.environment != cell.inst.log.environment() || !name_ok {
            problems.push(format!(
                "logger called with environment {:#x} and instance name {:?}",
                r.environment, r.instance_name
            ));
        }
        if !fmu.log_categories.contains(&r.category) {
            problems.push(format!("undeclared log category {}", r.category));
        }
    }
    match case.after {
        None => cell.inst.release_freed(), // freed by the call
        Some(after) => match cell.inst.phase() {
            Ok(p) if p == after => {}
            other => problems.push(format!("state afterwards {other:?}, expected {after:?}")),
        },
    }
    Verdict { semantics: problems, naming }
}

// ---- 1. the state axis ----------------------------------------------------------------------

/// A function called with valid arguments, and what it does where the standard allows it.
struct Row {
    function: &'static str,
    label: String,
    /// Where the standard allows this very call (the function's column of the table, narrowed
    /// by the table's footnotes for the variable set).
    allowed: fn(&Roles, Phase) -> bool,
    /// The answer where allowed.
    answer: Expect,
    /// The state a successful call leads to.
    effect: fn(Phase) -> Phase,
    /// The call frees the instance.
    frees: bool,
    call: Call,
}

fn row(function: &'static str, label: impl Into<String>, call: Call) -> Row {
    Row { function, label: label.into(), allowed: |_, _| true, answer: Expect::Ok, effect: |p| p, frees: false, call }
}

impl Row {
    fn answer(mut self, answer: Expect) -> Row {
        self.answer = answer;
        self
    }
    fn effect(mut self, effect: fn(Phase) -> Phase) -> Row {
        self.effect = effect;
        self
    }
    fn allowed(mut self, allowed: fn(&Roles, Phase) -> bool) -> Row {
        self.allowed = allowed;
        self
    }
}

/// The status kinds, with the one function of the family each belongs to (FMI 2.0 §4.2.3).
const STATUS_KINDS: [(fmi2StatusKind, &str); 4] = [
    (fmi2DoStepStatus, "fmi2DoStepStatus"),
    (fmi2PendingStatus, "fmi2PendingStatus"),
    (fmi2LastSuccessfulTime, "fmi2LastSuccessfulTime"),
    (fmi2Terminated, "fmi2Terminated"),
];

fn ok_if(condition: bool) -> fmi2Status {
    if condition {
        fmi2OK
    } else {
        fmi2Error
    }
}

fn name_of(v: Option<&ScalarVariable>) -> &str {
    v.map_or("(none: n = 0)", |v| v.name.as_str())
}

/// fmi2SetReal of `v` to its start value; an empty request without `v`.
fn set_start(cell: &Cell, c: fmi2Component, v: Option<&ScalarVariable>) -> fmi2Status {
    let (vr, n, x) = v.map_or((0, 0, 0.0), |v| (v.vr, 1, v.start.expect("start")));
    unsafe { (cell.api().fmi2SetReal)(c, &vr, n, &x) }
}

/// Every exported function with valid arguments. `roles` decides which variables are used;
/// the Integer accessors use the model's enumeration, or an empty request if it has none.
fn rows(roles: &Roles) -> Vec<Row> {
    /// The request for an optional variable: its vr, or an empty one.
    fn vr_of(v: Option<&'static ScalarVariable>) -> (Vec<u32>, usize) {
        v.map_or((vec![0], 0), |v| (vec![v.vr], 1))
    }
    let mut rows = vec![
        row(
            "fmi2GetTypesPlatform",
            "fmi2GetTypesPlatform",
            call(|cell, _| ok_if(unsafe { CStr::from_ptr((cell.api().fmi2GetTypesPlatform)()) } == c"default")),
        ),
        row(
            "fmi2GetVersion",
            "fmi2GetVersion",
            call(|cell, _| ok_if(unsafe { CStr::from_ptr((cell.api().fmi2GetVersion)()) } == c"2.0")),
        ),
        row(
            "fmi2Instantiate",
            "fmi2Instantiate (a second instance)",
            call(|cell, _| {
                let other =
                    cell.fmu.instantiate_raw(&cell.inst.log, c"second", fmi2CoSimulation, &cell.fmu.guid, false);
                if other.is_null() {
                    return fmi2Error;
                }
                unsafe { (cell.api().fmi2FreeInstance)(other) };
                fmi2OK
            }),
        ),
        Row {
            frees: true,
            answer: Expect::Returned,
            ..row(
                "fmi2FreeInstance",
                "fmi2FreeInstance",
                call(|cell, c| {
                    unsafe { (cell.api().fmi2FreeInstance)(c) };
                    VOID
                }),
            )
        },
        row(
            "fmi2SetDebugLogging",
            "fmi2SetDebugLogging(on, [logCalls])",
            call(|cell, c| {
                let categories = [c"logCalls".as_ptr()];
                unsafe { (cell.api().fmi2SetDebugLogging)(c, fmi2True, 1, categories.as_ptr()) }
            }),
        ),
        row(
            "fmi2SetupExperiment",
            "fmi2SetupExperiment(no tolerance, 0, no stop)",
            call(|cell, c| unsafe { (cell.api().fmi2SetupExperiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) }),
        ),
        row(
            "fmi2EnterInitializationMode",
            "fmi2EnterInitializationMode",
            call(|cell, c| unsafe { (cell.api().fmi2EnterInitializationMode)(c) }),
        )
        .effect(|_| InitializationMode),
        row(
            "fmi2ExitInitializationMode",
            "fmi2ExitInitializationMode",
            call(|cell, c| unsafe { (cell.api().fmi2ExitInitializationMode)(c) }),
        )
        .effect(|_| StepComplete),
        row("fmi2Terminate", "fmi2Terminate", call(|cell, c| unsafe { (cell.api().fmi2Terminate)(c) }))
            .effect(|_| Terminated),
        row("fmi2Reset", "fmi2Reset", call(|cell, c| unsafe { (cell.api().fmi2Reset)(c) })).effect(|_| Instantiated),
        row(
            "fmi2GetReal",
            format!("fmi2GetReal(output {})", roles.output.name),
            call(|cell, c| {
                let (vr, mut value) = ([cell.roles.output.vr], [f64::NAN]);
                let status = unsafe { (cell.api().fmi2GetReal)(c, vr.as_ptr(), 1, value.as_mut_ptr()) };
                if status == fmi2OK && !value[0].is_finite() {
                    cell.problem(format!("output {} = {}", cell.roles.output.name, value[0]));
                }
                status
            }),
        ),
        row(
            "fmi2GetInteger",
            format!("fmi2GetInteger({})", roles.enumeration.map_or("no variables, n = 0", |v| v.name.as_str())),
            call(|cell, c| {
                let (vr, n) = vr_of(cell.roles.enumeration);
                let mut value = [0];
                let status = unsafe { (cell.api().fmi2GetInteger)(c, vr.as_ptr(), n, value.as_mut_ptr()) };
                if let (fmi2OK, Some(v)) = (status, cell.roles.enumeration) {
                    if value[0] < 1 || value[0] as usize > v.items {
                        cell.problem(format!("{} = {}, not an item", v.name, value[0]));
                    }
                }
                status
            }),
        ),
        row(
            "fmi2GetBoolean",
            "fmi2GetBoolean(n = 0)",
            call(|cell, c| {
                let (vr, mut value) = ([0u32], [fmi2False]);
                unsafe { (cell.api().fmi2GetBoolean)(c, vr.as_ptr(), 0, value.as_mut_ptr()) }
            }),
        ),
        row(
            "fmi2GetString",
            "fmi2GetString(n = 0)",
            call(|cell, c| {
                let (vr, mut value) = ([0u32], [null()]);
                unsafe { (cell.api().fmi2GetString)(c, vr.as_ptr(), 0, value.as_mut_ptr()) }
            }),
        ),
        row(
            "fmi2SetReal",
            format!("fmi2SetReal(input {} = 0.01)", roles.input.name),
            call(|cell, c| {
                let (vr, value) = ([cell.roles.input.vr], [0.01]);
                unsafe { (cell.api().fmi2SetReal)(c, vr.as_ptr(), 1, value.as_ptr()) }
            }),
        )
        .allowed(|roles, p| standard_may_set(roles.input, p)),
        // A model without a fixed (tunable) Real parameter gets an empty request, legal wherever
        // fmi2SetReal is.
        row(
            "fmi2SetReal",
            format!("fmi2SetReal(fixed parameter {} = start)", name_of(roles.fixed)),
            call(|cell, c| set_start(cell, c, cell.roles.fixed)),
        )
        .allowed(|roles, p| roles.fixed.map_or(standard_allows("fmi2SetReal", p), |v| standard_may_set(v, p))),
        row(
            "fmi2SetReal",
            format!("fmi2SetReal(tunable parameter {} = start)", name_of(roles.tunable)),
            call(|cell, c| set_start(cell, c, cell.roles.tunable)),
        )
        .allowed(|roles, p| roles.tunable.map_or(standard_allows("fmi2SetReal", p), |v| standard_may_set(v, p))),
        row(
            "fmi2SetInteger",
            format!(
                "fmi2SetInteger({})",
                roles
                    .enumeration
                    .map_or("no variables, n = 0".into(), |v| format!("{} {} = start", v.variability, v.name))
            ),
            call(|cell, c| {
                let (vr, n) = vr_of(cell.roles.enumeration);
                let value = [cell.roles.enumeration.and_then(|v| v.start).unwrap_or(1.0) as i32];
                unsafe { (cell.api().fmi2SetInteger)(c, vr.as_ptr(), n, value.as_ptr()) }
            }),
        )
        .allowed(|roles, p| roles.enumeration.map_or(standard_allows("fmi2SetInteger", p), |v| standard_may_set(v, p))),
        row(
            "fmi2SetBoolean",
            "fmi2SetBoolean(n = 0)",
            call(|cell, c| {
                let (vr, value) = ([0u32], [fmi2False]);
                unsafe { (cell.api().fmi2SetBoolean)(c, vr.as_ptr(), 0, value.as_ptr()) }
            }),
        ),
        row(
            "fmi2SetString",
            "fmi2SetString(n = 0)",
            call(|cell, c| {
                let (vr, value) = ([0u32], [c"".as_ptr()]);
                unsafe { (cell.api().fmi2SetString)(c, vr.as_ptr(), 0, value.as_ptr()) }
            }),
        ),
        row(
            "fmi2GetFMUstate",
            "fmi2GetFMUstate(new)",
            call(|cell, c| {
                let mut state: fmi2FMUstate = null_mut();
                let status = unsafe { (cell.api().fmi2GetFMUstate)(c, &mut state) };
                if status == fmi2OK && (state.is_null() || state == cell.state) {
                    cell.problem(format!("new state {state:?} (the existing one is {:?})", cell.state));
                }
                status
            }),
        ),
        row(
            "fmi2GetFMUstate",
            "fmi2GetFMUstate(into the existing state)",
            call(|cell, c| {
                let mut state = cell.state;
                let status = unsafe { (cell.api().fmi2GetFMUstate)(c, &mut state) };
                if status == fmi2OK && state != cell.state {
                    cell.problem(format!("the existing state {:?} was not reused ({state:?})", cell.state));
                }
                status
            }),
        ),
        row(
            "fmi2SetFMUstate",
            "fmi2SetFMUstate(a state taken in this state)",
            call(|cell, c| unsafe { (cell.api().fmi2SetFMUstate)(c, cell.state) }),
        ),
        row(
            "fmi2FreeFMUstate",
            "fmi2FreeFMUstate",
            call(|cell, c| {
                let mut state = cell.state;
                let status = unsafe { (cell.api().fmi2FreeFMUstate)(c, &mut state) };
                if status == fmi2OK && !state.is_null() {
                    cell.problem("fmi2FreeFMUstate did not set *FMUstate to NULL".into());
                }
                status
            }),
        ),
        row(
            "fmi2SerializedFMUstateSize",
            "fmi2SerializedFMUstateSize",
            call(|cell, c| {
                let mut size = 0;
                let status = unsafe { (cell.api().fmi2SerializedFMUstateSize)(c, cell.state, &mut size) };
                if status == fmi2OK && size != cell.blob.len() {
                    cell.problem(format!("size {size}, the serialized state has {}", cell.blob.len()));
                }
                status
            }),
        ),
        row(
            "fmi2SerializeFMUstate",
            "fmi2SerializeFMUstate",
            call(|cell, c| {
                let mut bytes = vec![0u8; cell.blob.len()];
                let status = unsafe {
                    (cell.api().fmi2SerializeFMUstate)(c, cell.state, bytes.as_mut_ptr().cast(), bytes.len())
                };
                if status == fmi2OK && bytes != cell.blob {
                    cell.problem("serializing the same state twice gave different bytes".into());
                }
                status
            }),
        ),
        row(
            "fmi2DeSerializeFMUstate",
            "fmi2DeSerializeFMUstate(new state)",
            call(|cell, c| {
                let mut state: fmi2FMUstate = null_mut();
                let status = unsafe {
                    (cell.api().fmi2DeSerializeFMUstate)(c, cell.blob.as_ptr().cast(), cell.blob.len(), &mut state)
                };
                if status == fmi2OK && (state.is_null() || state == cell.state) {
                    cell.problem(format!("deserialized into {state:?}"));
                }
                status
            }),
        ),
        row(
            "fmi2GetDirectionalDerivative",
            "fmi2GetDirectionalDerivative(output by input)",
            call(|cell, c| {
                let (unknown, known, dv, mut out) = ([cell.roles.output.vr], [cell.roles.input.vr], [1.0], [0.0]);
                unsafe {
                    (cell.api().fmi2GetDirectionalDerivative)(
                        c,
                        unknown.as_ptr(),
                        1,
                        known.as_ptr(),
                        1,
                        dv.as_ptr(),
                        out.as_mut_ptr(),
                    )
                }
            }),
        ),
        row(
            "fmi2SetRealInputDerivatives",
            "fmi2SetRealInputDerivatives(input, order 1)",
            call(|cell, c| {
                let (vr, order, value) = ([cell.roles.input.vr], [1], [0.0]);
                unsafe { (cell.api().fmi2SetRealInputDerivatives)(c, vr.as_ptr(), 1, order.as_ptr(), value.as_ptr()) }
            }),
        ),
        row(
            "fmi2GetRealOutputDerivatives",
            "fmi2GetRealOutputDerivatives(output, order 1)",
            call(|cell, c| {
                let (vr, order, mut value) = ([cell.roles.output.vr], [1], [0.0]);
                unsafe {
                    (cell.api().fmi2GetRealOutputDerivatives)(c, vr.as_ptr(), 1, order.as_ptr(), value.as_mut_ptr())
                }
            }),
        ),
        row(
            "fmi2DoStep",
            "fmi2DoStep(current time, default step)",
            call(|cell, c| unsafe { (cell.api().fmi2DoStep)(c, cell.time, cell.fmu.step_size, fmi2True) }),
        )
        .effect(|_| StepComplete),
        row("fmi2CancelStep", "fmi2CancelStep", call(|cell, c| unsafe { (cell.api().fmi2CancelStep)(c) })),
    ];
    // The status family, each function with each kind: only fmi2LastSuccessfulTime (Real) and
    // fmi2Terminated (Boolean) have values; every other combination is "not available", i.e.
    // fmi2Discard (FMI 2.0 §4.2.3: the FMU never answers fmi2Pending, so fmi2DoStepStatus and
    // fmi2PendingStatus have nothing to report).
    for (kind, kind_name) in STATUS_KINDS {
        let family: [(&'static str, Call); 5] = [
            (
                "fmi2GetStatus",
                call(move |cell, c| {
                    let mut value = fmi2Fatal;
                    unsafe { (cell.api().fmi2GetStatus)(c, kind, &mut value) }
                }),
            ),
            (
                "fmi2GetRealStatus",
                call(move |cell, c| {
                    let mut value = f64::NAN;
                    let status = unsafe { (cell.api().fmi2GetRealStatus)(c, kind, &mut value) };
                    if status == fmi2OK && value.to_bits() != cell.time.to_bits() {
                        cell.problem(format!("fmi2LastSuccessfulTime {value}, the FMU's time is {}", cell.time));
                    }
                    status
                }),
            ),
            (
                "fmi2GetIntegerStatus",
                call(move |cell, c| {
                    let mut value = -1;
                    unsafe { (cell.api().fmi2GetIntegerStatus)(c, kind, &mut value) }
                }),
            ),
            (
                "fmi2GetBooleanStatus",
                call(move |cell, c| {
                    let mut value = 7;
                    let status = unsafe { (cell.api().fmi2GetBooleanStatus)(c, kind, &mut value) };
                    if status == fmi2OK && value != fmi2False {
                        cell.problem(format!("fmi2Terminated = {value}: the FMU never asks to terminate"));
                    }
                    status
                }),
            ),
            (
                "fmi2GetStringStatus",
                call(move |cell, c| {
                    let mut value = null();
                    unsafe { (cell.api().fmi2GetStringStatus)(c, kind, &mut value) }
                }),
            ),
        ];
        for (function, f) in family {
            let has_value = matches!(
                (function, kind),
                ("fmi2GetRealStatus", fmi2LastSuccessfulTime) | ("fmi2GetBooleanStatus", fmi2Terminated)
            );
            rows.push(row(function, format!("{function}({kind_name})"), f).answer(if has_value {
                Expect::Ok
            } else {
                Expect::Discard
            }));
        }
    }
    rows
}

/// The cells of the state axis: every row in every state.
fn state_axis(fmu: &'static Fmu, roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
    for r in rows(roles) {
        for phase in Phase::CO_SIMULATION {
            let allowed = standard_allows(r.function, phase) && (r.allowed)(roles, phase);
            let label = format!("{} in {phase:?}", r.label);
            let mut c = if !allowed {
                case(r.function, phase, label, Expect::Error, r.call.clone())
            } else if !fmu.provides(r.function) {
                case(r.function, phase, label, Expect::Error, r.call.clone()).words(&["not provided"])
            } else {
                case(r.function, phase, label, r.answer, r.call.clone()).after(Some((r.effect)(phase)))
            };
            if r.frees {
                c.after = None;
            }
            cases.push(c);
        }
    }
    cases
}

// ---- 2. the argument axis -------------------------------------------------------------------

/// A valid vr for an array function: a Real one for the Real accessors, the enumeration (or
/// an unknown vr) for the Integer ones, and an unknown one for Boolean and String (our models
/// have none of those).
fn valid_vr(name: &str, roles: &Roles) -> u32 {
    match name {
        "fmi2GetReal" => roles.output.vr,
        "fmi2SetReal" => roles.input.vr,
        "fmi2GetInteger" | "fmi2SetInteger" => roles.enumeration.map_or(roles.unknown_vr, |v| v.vr),
        _ => roles.unknown_vr,
    }
}

fn array_call(index: usize, vr: Option<u32>, n: usize, values: bool) -> Call {
    call(move |cell, c| {
        let f = ARRAY_FUNCTIONS[index].1;
        let vrs = [vr.unwrap_or(0); 2];
        let mut storage = Values([0; 64]);
        let vr_ptr = if vr.is_some() { vrs.as_ptr() } else { null() };
        let value_ptr = if values { storage.0.as_mut_ptr().cast() } else { null_mut() };
        unsafe { f(cell.api(), c, vr_ptr, n, value_ptr) }
    })
}

/// Sets `v` to `x` and, after the call, checks that a rejected value changed nothing.
fn set_real_call(v: &'static ScalarVariable, x: f64) -> Call {
    call(move |cell, c| {
        let status = unsafe { (cell.api().fmi2SetReal)(c, &v.vr, 1, &x) };
        if status != fmi2OK {
            cell.expect_value(v, v.start.expect("start"));
        }
        status
    })
}

fn do_step_call(t: fn(&Cell) -> f64, h: fn(&Cell) -> f64) -> Call {
    call(move |cell, c| unsafe { (cell.api().fmi2DoStep)(c, t(cell), h(cell), fmi2True) })
}

/// A state pointer that is not a live state of the cell's instance, and how it was made.
#[derive(Clone, Copy)]
enum Stranger {
    /// One of the instance's own states, freed.
    Freed,
    /// A live state of another instance of the same FMU.
    OtherInstance,
    /// A live state of an instance of another FMU.
    OtherModel,
}

/// Makes a stranger state and calls `f` with it while its owner is alive.
fn with_stranger(cell: &Cell, kind: Stranger, f: impl FnOnce(fmi2FMUstate) -> fmi2Status) -> fmi2Status {
    match kind {
        Stranger::Freed => {
            let mut state = cell.inst.get_state();
            let freed = state;
            cell.inst.ok(cell.inst.free_state(&mut state), "fmi2FreeFMUstate");
            cell.inst.log.clear();
            f(freed)
        }
        Stranger::OtherInstance | Stranger::OtherModel => {
            let model = match kind {
                Stranger::OtherModel => MODELS.iter().copied().find(|&m| m != cell.fmu.model).expect("another model"),
                _ => cell.fmu.model.as_str(),
            };
            let owner = Fmu::load(model).instantiate("owner of a stranger state");
            let state = owner.get_state();
            f(state)
        }
    }
}

fn stranger_cases(phase: Phase) -> Vec<Case> {
    let mut cases = Vec::new();
    let kinds = [
        (Stranger::Freed, "a freed state"),
        (Stranger::OtherInstance, "another instance's state"),
        (Stranger::OtherModel, "another model's state"),
    ];
    for (kind, what) in kinds {
        let functions: [(&'static str, Call); 5] = [
            (
                "fmi2SetFMUstate",
                call(move |cell, c| with_stranger(cell, kind, |s| unsafe { (cell.api().fmi2SetFMUstate)(c, s) })),
            ),
            (
                "fmi2FreeFMUstate",
                call(move |cell, c| {
                    with_stranger(cell, kind, |mut s| unsafe { (cell.api().fmi2FreeFMUstate)(c, &mut s) })
                }),
            ),
            (
                "fmi2SerializedFMUstateSize",
                call(move |cell, c| {
                    with_stranger(cell, kind, |s| unsafe { (cell.api().fmi2SerializedFMUstateSize)(c, s, &mut 0) })
                }),
            ),
            (
                "fmi2SerializeFMUstate",
                call(move |cell, c| {
                    let mut buffer = vec![0u8; 4096];
                    with_stranger(cell, kind, |s| unsafe {
                        (cell.api().fmi2SerializeFMUstate)(c, s, buffer.as_mut_ptr().cast(), buffer.len())
                    })
                }),
            ),
            (
                "fmi2GetFMUstate",
                call(move |cell, c| {
                    with_stranger(cell, kind, |mut s| unsafe { (cell.api().fmi2GetFMUstate)(c, &mut s) })
                }),
            ),
        ];
        for (function, f) in functions {
            cases.push(
                case(function, phase, format!("{function} with {what}"), Expect::Error, f)
                    .words(&["not a live FMU state"]),
            );
        }
    }
    cases
}

/// fmi2DeSerializeFMUstate of a bad blob: fmi2Error, and *FMUstate is left NULL.
fn bad_blob_call(make: fn(&Cell) -> Vec<u8>) -> Call {
    call(move |cell, c| {
        let blob = make(cell);
        let mut state: fmi2FMUstate = null_mut();
        let status = unsafe { (cell.api().fmi2DeSerializeFMUstate)(c, blob.as_ptr().cast(), blob.len(), &mut state) };
        if !state.is_null() {
            cell.problem("a rejected fmi2DeSerializeFMUstate wrote *FMUstate".into());
        }
        status
    })
}

/// fmi2Instantiate with one bad argument, logging into the cell's log: fmi2Error stands for
/// "NULL returned" (the cell's instance is not affected).
fn instantiate_call(
    name: Option<&'static CStr>,
    ty: fmi2Type,
    guid: fn(&Cell) -> Option<String>,
    functions: bool,
) -> Call {
    call(move |cell, _| {
        let callbacks = cell.inst.log.callbacks();
        let guid = guid(cell).map(|g| CString::new(g).unwrap());
        let c = unsafe {
            (cell.api().fmi2Instantiate)(
                name.map_or(null(), CStr::as_ptr),
                ty,
                guid.as_ref().map_or(null(), |g| g.as_ptr()),
                c"".as_ptr(),
                if functions { &callbacks } else { null() },
                fmi2False,
                fmi2False,
            )
        };
        if c.is_null() {
            return fmi2Error;
        }
        unsafe { (cell.api().fmi2FreeInstance)(c) };
        fmi2OK
    })
}

fn argument_axis(fmu: &'static Fmu, roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
    let r = *roles;

    // NULL component: each function once, with otherwise valid arguments.
    let mut seen = Vec::new();
    for row in rows(roles) {
        if seen.contains(&row.function)
            || matches!(row.function, "fmi2GetTypesPlatform" | "fmi2GetVersion" | "fmi2Instantiate")
        {
            continue;
        }
        seen.push(row.function);
        let expect = if row.frees { Expect::Returned } else { Expect::Refused };
        let mut c =
            case(row.function, StepComplete, format!("{} with a NULL component", row.function), expect, row.call)
                .words(&["the component is NULL"]);
        c.null_component = true;
        cases.push(c);
    }

    // Value arrays: NULL with n > 0, NULL with n = 0, unknown value references.
    for (i, (name, _)) in ARRAY_FUNCTIONS.iter().enumerate() {
        let vr = valid_vr(name, roles);
        cases.push(
            case(
                name,
                InitializationMode,
                format!("{name} with vr NULL, n = 1"),
                Expect::Error,
                array_call(i, None, 1, true),
            )
            .words(&["vr is NULL"]),
        );
        cases.push(
            case(
                name,
                InitializationMode,
                format!("{name} with value NULL, n = 1"),
                Expect::Error,
                array_call(i, Some(vr), 1, false),
            )
            .words(&["value is NULL"]),
        );
        cases.push(case(
            name,
            InitializationMode,
            format!("{name} with NULL arrays, n = 0"),
            Expect::Ok,
            array_call(i, None, 0, false),
        ));
        let unknown = r.unknown_vr.to_string();
        cases.push(
            case(
                name,
                InitializationMode,
                format!("{name} with an unknown vr"),
                Expect::Error,
                array_call(i, Some(r.unknown_vr), 1, true),
            )
            .words(&["unknown value reference", &unknown]),
        );
    }
    cases.push(
        case(
            "fmi2GetReal",
            StepComplete,
            "fmi2GetReal of [output, unknown vr]",
            Expect::Error,
            call(|cell, c| {
                let (vrs, mut values) = ([cell.roles.output.vr, cell.roles.unknown_vr], [0.0; 2]);
                unsafe { (cell.api().fmi2GetReal)(c, vrs.as_ptr(), 2, values.as_mut_ptr()) }
            }),
        )
        .words(&["unknown value reference"]),
    );
    cases.push(
        case(
            "fmi2SetReal",
            StepComplete,
            "fmi2SetReal of [input, unknown vr] changes nothing",
            Expect::Error,
            call(|cell, c| {
                let (vrs, values) = ([cell.roles.input.vr, cell.roles.unknown_vr], [0.3; 2]);
                let status = unsafe { (cell.api().fmi2SetReal)(c, vrs.as_ptr(), 2, values.as_ptr()) };
                cell.expect_value(cell.roles.input, cell.roles.input.start.expect("start"));
                status
            }),
        )
        .words(&["unknown value reference"]),
    );

    // The wrong type's accessor.
    let wrong: Vec<(&'static str, u32, &'static str)> = [
        ("fmi2GetInteger", r.output.vr, "a Real output"),
        ("fmi2SetInteger", r.input.vr, "a Real input"),
        ("fmi2GetBoolean", r.output.vr, "a Real output"),
        ("fmi2SetBoolean", r.input.vr, "a Real input"),
        ("fmi2GetString", r.output.vr, "a Real output"),
        ("fmi2SetString", r.input.vr, "a Real input"),
    ]
    .into_iter()
    .chain(
        r.enumeration
            .into_iter()
            .flat_map(|v| [("fmi2GetReal", v.vr, "an enumeration"), ("fmi2SetReal", v.vr, "an enumeration")]),
    )
    .collect();
    for (name, vr, what) in wrong {
        let i = ARRAY_FUNCTIONS.iter().position(|(n, _)| *n == name).unwrap();
        cases.push(
            case(
                name,
                InitializationMode,
                format!("{name} of {what}"),
                Expect::Error,
                array_call(i, Some(vr), 1, true),
            )
            .words(&["unknown value reference"]),
        );
    }

    // Non-finite values; a huge finite one is a value like any other.
    let mut settable = vec![(r.input, StepComplete)];
    settable.extend(r.fixed.map(|v| (v, InitializationMode)));
    settable.extend(r.tunable.map(|v| (v, StepComplete)));
    for (v, phase) in settable {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            cases.push(
                case(
                    "fmi2SetReal",
                    phase,
                    format!("fmi2SetReal({} = {x}) in {phase:?}", v.name),
                    Expect::Error,
                    set_real_call(v, x),
                )
                .words(&[&v.name, "finite"]),
            );
        }
    }
    cases.push(case(
        "fmi2SetReal",
        StepComplete,
        format!("fmi2SetReal({} = f64::MAX)", r.input.name),
        Expect::Ok,
        set_real_call(r.input, f64::MAX),
    ));
    type Experiment = (&'static str, fmi2Boolean, f64, f64, fmi2Boolean, f64, &'static str);
    let experiments: [Experiment; 6] = [
        ("tolerance NaN", fmi2True, f64::NAN, 0.0, fmi2False, 0.0, "tolerance"),
        ("tolerance 0", fmi2True, 0.0, 0.0, fmi2False, 0.0, "tolerance"),
        ("startTime NaN", fmi2False, 0.0, f64::NAN, fmi2False, 0.0, "startTime"),
        ("startTime -Inf", fmi2False, 0.0, f64::NEG_INFINITY, fmi2False, 0.0, "startTime"),
        ("stopTime NaN", fmi2False, 0.0, 0.0, fmi2True, f64::NAN, "stopTime"),
        ("stopTime before startTime", fmi2False, 0.0, 1.0, fmi2True, 0.5, "stopTime"),
    ];
    for (what, tol_defined, tol, start, stop_defined, stop, word) in experiments {
        cases.push(
            case(
                "fmi2SetupExperiment",
                Instantiated,
                format!("fmi2SetupExperiment with {what}"),
                Expect::Error,
                call(move |cell, c| unsafe {
                    (cell.api().fmi2SetupExperiment)(c, tol_defined, tol, start, stop_defined, stop)
                }),
            )
            .words(&[word]),
        );
    }

    // Causality and variability.
    if let Some(v) = r.fixed {
        cases.push(
            case(
                "fmi2SetReal",
                StepComplete,
                format!("fmi2SetReal(fixed {} = start) after initialization", v.name),
                Expect::Error,
                set_real_call(v, v.start.unwrap()),
            )
            .words(&[&v.name, "fixed"]),
        );
    }
    cases.push(
        case(
            "fmi2SetReal",
            InitializationMode,
            format!("fmi2SetReal(output {})", r.output.name),
            Expect::Error,
            call(|cell, c| unsafe { (cell.api().fmi2SetReal)(c, &cell.roles.output.vr, 1, &0.5) }),
        )
        .words(&[&r.output.name, "output"]),
    );
    if let Some(v) = r.tunable {
        cases.push(case(
            "fmi2SetReal",
            StepComplete,
            format!("fmi2SetReal(tunable {} = start) after initialization", v.name),
            Expect::Ok,
            set_real_call(v, v.start.unwrap()),
        ));
    }
    if let Some(v) = fmu.variables.iter().find(|v| v.causality == "parameter" && v.min == Some(0.0)) {
        cases.push(
            case(
                "fmi2SetReal",
                InitializationMode,
                format!("fmi2SetReal({} = -1, below its min)", v.name),
                Expect::Error,
                set_real_call(v, -1.0),
            )
            .words(&[&v.name]),
        );
    }
    if let Some(v) = r.enumeration {
        let items = v.items as i32;
        let set_integer = move |x: i32| call(move |cell, c| unsafe { (cell.api().fmi2SetInteger)(c, &v.vr, 1, &x) });
        cases.push(
            case(
                "fmi2SetInteger",
                StepComplete,
                format!("fmi2SetInteger(fixed {} = start) after initialization", v.name),
                Expect::Error,
                set_integer(v.start.unwrap() as i32),
            )
            .words(&[&v.name, "fixed"]),
        );
        for x in [0, items + 1, i32::MIN] {
            cases.push(
                case(
                    "fmi2SetInteger",
                    InitializationMode,
                    format!("fmi2SetInteger({} = {x}), not an item", v.name),
                    Expect::Error,
                    set_integer(x),
                )
                .words(&[&v.name, "not an item"]),
            );
        }
    }

    // fmi2DoStep.
    let h = |cell: &Cell| cell.fmu.step_size;
    let now = |cell: &Cell| cell.time;
    let steps: [(&str, Phase, Call, Expect, &str); 12] = [
        ("h = 0", StepComplete, do_step_call(now, |_| 0.0), Expect::Error, "communicationStepSize"),
        ("h < 0", StepComplete, do_step_call(now, |c| -c.fmu.step_size), Expect::Error, "communicationStepSize"),
        ("h NaN", StepComplete, do_step_call(now, |_| f64::NAN), Expect::Error, "communicationStepSize"),
        ("h = +Inf", StepComplete, do_step_call(now, |_| f64::INFINITY), Expect::Error, "communicationStepSize"),
        ("t NaN", StepComplete, do_step_call(|_| f64::NAN, h), Expect::Error, "currentCommunicationPoint"),
        ("t = -Inf", StepComplete, do_step_call(|_| f64::NEG_INFINITY, h), Expect::Error, "currentCommunicationPoint"),
        (
            "t ahead of the FMU",
            StepComplete,
            do_step_call(|c| c.time + 10.0 * c.fmu.step_size, h),
            Expect::Error,
            "currentCommunicationPoint",
        ),
        ("t behind the FMU", StepComplete, do_step_call(|_| 0.0, h), Expect::Error, "currentCommunicationPoint"),
        (
            "t off by 1e-12 (rounding of the importer's sum)",
            StepComplete,
            do_step_call(|c| c.time + 1e-12, h),
            Expect::Ok,
            "",
        ),
        ("after fmi2Terminate", Terminated, do_step_call(now, h), Expect::Error, "not allowed"),
        ("in the error state", Error, do_step_call(now, h), Expect::Error, "not allowed"),
        (
            "after fmi2Reset",
            StepComplete,
            call(|cell, c| unsafe {
                cell.inst.ok((cell.api().fmi2Reset)(c), "fmi2Reset");
                (cell.api().fmi2DoStep)(c, cell.time, cell.fmu.step_size, fmi2True)
            }),
            Expect::Error,
            "not allowed",
        ),
    ];
    for (what, phase, f, expect, word) in steps {
        let words: &[&str] = if word.is_empty() { &[] } else { &[word] };
        cases.push(case("fmi2DoStep", phase, format!("fmi2DoStep with {what}"), expect, f).words(words));
    }
    // FMI 2.0 §2.1.3 (fmi2Error): "it can be tried to restart the simulation from a formerly
    // stored FMU state by calling fmi2SetFMUstate".
    cases.push(
        case(
            "fmi2SetFMUstate",
            Error,
            "fmi2SetFMUstate of a state from before the error restarts",
            Expect::Ok,
            call(|cell, c| {
                let good = Cell::reach(cell.fmu, StepComplete).expect("a stepping instance");
                let (status, state) = cell.inst.deserialize(&good.blob);
                cell.inst.ok(status, "fmi2DeSerializeFMUstate");
                let restored = unsafe { (cell.api().fmi2SetFMUstate)(c, state) };
                if restored == fmi2OK {
                    cell.inst.ok(cell.inst.do_step(good.time, cell.fmu.step_size), "fmi2DoStep after the restart");
                }
                restored
            }),
        )
        .after(Some(StepComplete)),
    );

    // Other pointer arguments.
    let pointer_cases: [(&'static str, &str, Call, Expect); 13] = [
        (
            "fmi2SetDebugLogging",
            "categories NULL, n = 1",
            call(|cell, c| unsafe { (cell.api().fmi2SetDebugLogging)(c, fmi2True, 1, null()) }),
            Expect::Error,
        ),
        (
            "fmi2SetDebugLogging",
            "categories NULL, n = 0",
            call(|cell, c| unsafe { (cell.api().fmi2SetDebugLogging)(c, fmi2True, 0, null()) }),
            Expect::Ok,
        ),
        (
            "fmi2SetDebugLogging",
            "a NULL category name",
            call(|cell, c| {
                let categories = [c"logCalls".as_ptr(), null()];
                unsafe { (cell.api().fmi2SetDebugLogging)(c, fmi2True, 2, categories.as_ptr()) }
            }),
            Expect::Error,
        ),
        (
            "fmi2GetFMUstate",
            "FMUstate NULL",
            call(|cell, c| unsafe { (cell.api().fmi2GetFMUstate)(c, null_mut()) }),
            Expect::Error,
        ),
        (
            "fmi2FreeFMUstate",
            "FMUstate NULL (ignored)",
            call(|cell, c| unsafe { (cell.api().fmi2FreeFMUstate)(c, null_mut()) }),
            Expect::Ok,
        ),
        (
            "fmi2FreeFMUstate",
            "*FMUstate NULL (ignored)",
            call(|cell, c| unsafe { (cell.api().fmi2FreeFMUstate)(c, &mut null_mut()) }),
            Expect::Ok,
        ),
        (
            "fmi2SetFMUstate",
            "state NULL",
            call(|cell, c| unsafe { (cell.api().fmi2SetFMUstate)(c, null_mut()) }),
            Expect::Error,
        ),
        (
            "fmi2SerializedFMUstateSize",
            "state NULL",
            call(|cell, c| unsafe { (cell.api().fmi2SerializedFMUstateSize)(c, null_mut(), &mut 0) }),
            Expect::Error,
        ),
        (
            "fmi2SerializedFMUstateSize",
            "size NULL",
            call(|cell, c| unsafe { (cell.api().fmi2SerializedFMUstateSize)(c, cell.state, null_mut()) }),
            Expect::Error,
        ),
        (
            "fmi2SerializeFMUstate",
            "buffer NULL",
            call(|cell, c| unsafe { (cell.api().fmi2SerializeFMUstate)(c, cell.state, null_mut(), cell.blob.len()) }),
            Expect::Error,
        ),
        (
            "fmi2SerializeFMUstate",
            "buffer NULL, size 0",
            call(|cell, c| unsafe { (cell.api().fmi2SerializeFMUstate)(c, cell.state, null_mut(), 0) }),
            Expect::Error,
        ),
        (
            "fmi2DeSerializeFMUstate",
            "serializedState NULL",
            call(|cell, c| unsafe {
                (cell.api().fmi2DeSerializeFMUstate)(c, null(), cell.blob.len(), &mut null_mut())
            }),
            Expect::Error,
        ),
        (
            "fmi2DeSerializeFMUstate",
            "FMUstate NULL",
            call(|cell, c| unsafe {
                (cell.api().fmi2DeSerializeFMUstate)(c, cell.blob.as_ptr().cast(), cell.blob.len(), null_mut())
            }),
            Expect::Error,
        ),
    ];
    for (function, what, f, expect) in pointer_cases {
        cases.push(case(function, StepComplete, format!("{function} with {what}"), expect, f));
    }
    for (function, kind) in [
        ("fmi2GetStatus", fmi2DoStepStatus),
        ("fmi2GetRealStatus", fmi2LastSuccessfulTime),
        ("fmi2GetIntegerStatus", fmi2DoStepStatus),
        ("fmi2GetBooleanStatus", fmi2Terminated),
        ("fmi2GetStringStatus", fmi2PendingStatus),
    ] {
        // The value pointer is NULL (every function of the family writes one value); then an
        // unknown status kind.
        let null_value = call(move |cell, c| unsafe {
            let api = cell.api();
            match function {
                "fmi2GetStatus" => (api.fmi2GetStatus)(c, kind, null_mut()),
                "fmi2GetRealStatus" => (api.fmi2GetRealStatus)(c, kind, null_mut()),
                "fmi2GetIntegerStatus" => (api.fmi2GetIntegerStatus)(c, kind, null_mut()),
                "fmi2GetBooleanStatus" => (api.fmi2GetBooleanStatus)(c, kind, null_mut()),
                _ => (api.fmi2GetStringStatus)(c, kind, null_mut()),
            }
        });
        cases.push(
            case(function, StepComplete, format!("{function} with value NULL"), Expect::Error, null_value)
                .words(&["NULL"]),
        );
        let unknown_kind = call(move |cell, c| unsafe {
            let api = cell.api();
            let mut storage = Values([0; 64]);
            let v = storage.0.as_mut_ptr();
            match function {
                "fmi2GetStatus" => (api.fmi2GetStatus)(c, 99, v.cast()),
                "fmi2GetRealStatus" => (api.fmi2GetRealStatus)(c, 99, v.cast()),
                "fmi2GetIntegerStatus" => (api.fmi2GetIntegerStatus)(c, 99, v.cast()),
                "fmi2GetBooleanStatus" => (api.fmi2GetBooleanStatus)(c, 99, v.cast()),
                _ => (api.fmi2GetStringStatus)(c, 99, v.cast()),
            }
        });
        cases.push(
            case(function, StepComplete, format!("{function} with status kind 99"), Expect::Error, unknown_kind)
                .words(&["99"]),
        );
    }
    let not_provided: [(&'static str, Call); 3] = [
        (
            "fmi2GetDirectionalDerivative",
            call(|cell, c| unsafe {
                (cell.api().fmi2GetDirectionalDerivative)(c, null(), 1, null(), 1, null(), null_mut())
            }),
        ),
        (
            "fmi2SetRealInputDerivatives",
            call(|cell, c| unsafe { (cell.api().fmi2SetRealInputDerivatives)(c, null(), 1, null(), null()) }),
        ),
        (
            "fmi2GetRealOutputDerivatives",
            call(|cell, c| unsafe { (cell.api().fmi2GetRealOutputDerivatives)(c, null(), 1, null(), null_mut()) }),
        ),
    ];
    for (function, f) in not_provided {
        // A plant provides fmi2GetDirectionalDerivative: NULL arrays with n = 1 are refused all the same.
        assert!(
            function == "fmi2GetDirectionalDerivative" || !fmu.provides(function),
            "{}: {function} is provided; give this case valid arrays",
            fmu.model
        );
        cases.push(case(function, StepComplete, format!("{function} with NULL arrays, n = 1"), Expect::Error, f));
    }

    // Log categories.
    cases.push(
        case(
            "fmi2SetDebugLogging",
            StepComplete,
            "fmi2SetDebugLogging with an undeclared category",
            Expect::Error,
            call(|cell, c| {
                let categories = [c"logCalls".as_ptr(), c"logEverything".as_ptr()];
                unsafe { (cell.api().fmi2SetDebugLogging)(c, fmi2True, 2, categories.as_ptr()) }
            }),
        )
        .words(&["logEverything"]),
    );
    cases.push(case(
        "fmi2SetDebugLogging",
        StepComplete,
        "fmi2SetDebugLogging with every declared category",
        Expect::Ok,
        call(|cell, c| {
            let names: Vec<CString> =
                cell.fmu.log_categories.iter().map(|n| CString::new(n.as_str()).unwrap()).collect();
            let pointers: Vec<fmi2String> = names.iter().map(|n| n.as_ptr()).collect();
            unsafe { (cell.api().fmi2SetDebugLogging)(c, fmi2True, pointers.len(), pointers.as_ptr()) }
        }),
    ));

    // FMU states that are not this instance's, and blobs that are not states of this model.
    cases.extend(stranger_cases(StepComplete));
    type MakeBlob = fn(&Cell) -> Vec<u8>;
    let blobs: [(&str, MakeBlob, &str); 5] = [
        ("an empty blob", |_| Vec::new(), "magic"),
        ("a truncated blob", |cell| cell.blob[..cell.blob.len() - 1].to_vec(), ""),
        (
            "a blob with a flipped byte",
            |cell| {
                let mut b = cell.blob.clone();
                let at = b.len() / 2;
                b[at] ^= 0x10;
                b
            },
            "",
        ),
        ("a blob one byte longer", |cell| [cell.blob.as_slice(), &[0]].concat(), ""),
        (
            "another model's blob",
            |cell| {
                let other = MODELS.iter().copied().find(|&m| m != cell.fmu.model).unwrap();
                Cell::reach(Fmu::load(other), StepComplete).expect("another model").blob
            },
            "another model",
        ),
    ];
    for (what, make, word) in blobs {
        let words: &[&str] = if word.is_empty() { &[] } else { &[word] };
        cases.push(
            case(
                "fmi2DeSerializeFMUstate",
                StepComplete,
                format!("fmi2DeSerializeFMUstate of {what}"),
                Expect::Error,
                bad_blob_call(make),
            )
            .words(words),
        );
    }

    // fmi2Instantiate: NULL is returned, and the reason logged (when there is a logger).
    let guid = |cell: &Cell| Some(cell.fmu.guid.clone());
    let instantiations: [(&str, Call, Expect, &str); 8] = [
        (
            "a wrong GUID",
            instantiate_call(
                Some(c"x"),
                fmi2CoSimulation,
                |_| Some("{00000000-0000-0000-0000-000000000000}".into()),
                true,
            ),
            Expect::Error,
            "fmuGUID",
        ),
        (
            "another model's GUID",
            instantiate_call(
                Some(c"x"),
                fmi2CoSimulation,
                |cell| {
                    let other = MODELS.iter().copied().find(|&m| m != cell.fmu.model).unwrap();
                    Some(Fmu::load(other).guid.clone())
                },
                true,
            ),
            Expect::Error,
            "fmuGUID",
        ),
        (
            "a NULL GUID",
            instantiate_call(Some(c"x"), fmi2CoSimulation, |_| None, true),
            Expect::Error,
            "fmuGUID is NULL",
        ),
        (
            "a NULL instance name",
            instantiate_call(None, fmi2CoSimulation, guid, true),
            Expect::Error,
            "instanceName is NULL",
        ),
        (
            "an empty instance name",
            instantiate_call(Some(c""), fmi2CoSimulation, guid, true),
            Expect::Error,
            "instanceName",
        ),
        // Accepted by a plant (it declares <ModelExchange>), refused by a controller.
        (
            "fmuType ModelExchange",
            instantiate_call(Some(c"x"), fmi2ModelExchange, guid, true),
            if fmu.xml.contains("<ModelExchange") { Expect::Ok } else { Expect::Error },
            if fmu.xml.contains("<ModelExchange") { "" } else { "fmuType" },
        ),
        ("fmuType 7", instantiate_call(Some(c"x"), 7, guid, true), Expect::Error, "fmuType 7"),
        ("NULL callback functions", instantiate_call(Some(c"x"), fmi2CoSimulation, guid, false), Expect::Refused, ""),
    ];
    for (what, f, expect, word) in instantiations {
        let words: &[&str] = if word.is_empty() { &[] } else { &[word] };
        cases.push(
            case("fmi2Instantiate", StepComplete, format!("fmi2Instantiate with {what}"), expect, f)
                .words(words)
                .after(Some(StepComplete)),
        );
    }
    cases
}

/// Cells per model: (state axis, argument axis).
///
/// The state axis has 52 rows in 5 states: the 34 exported functions, fmi2GetFMUstate twice
/// (new, reused), fmi2SetReal three times (input, fixed and tunable parameter) and the five
/// status functions with each of the 4 status kinds.
///
/// The argument axis has 151 cells for every model (NULL component 31, value arrays 34, wrong
/// accessor 6, the input's NaN/±Inf/MAX 4, setupExperiment 6, setting an output 1, doStep 13,
/// other pointers 13, status value NULL and kind 99 10, not provided 3, log categories 2,
/// stranger states 15, bad blobs 5, fmi2Instantiate 8), plus per role the model has: a fixed
/// Real parameter 4 (NaN/±Inf, after initialization), a tunable one 4 (likewise), a parameter
/// with min = 0 one (below it), an enumeration 6 (via the Real accessors 2, after
/// initialization 1, not an item 3).
const EXPECTED_CELLS: [(&str, usize, usize); 4] = [
    (PLANT, 52 * 5, 151 + 4 + 4 + 1),
    (CONTROLLER, 52 * 5, 151 + 4 + 1 + 6),
    (ARM2, 52 * 5, 151 + 4 + 1),
    (ARM2_CONTROLLER, 52 * 5, 151 + 4 + 1 + 6),
];

/// Every cell of every model, run once per process: (cell count, failing cells against the
/// standard, failing cells in the wording), each as "model: cell: problems".
fn matrix() -> &'static (usize, Vec<String>, Vec<String>) {
    static RESULT: std::sync::OnceLock<(usize, Vec<String>, Vec<String>)> = std::sync::OnceLock::new();
    RESULT.get_or_init(|| {
        let (mut total, mut semantics, mut naming) = (0, Vec::new(), Vec::new());
        for (model, state_cells, argument_cells) in EXPECTED_CELLS {
            let fmu = Fmu::load(model);
            let roles = fmu.roles();
            let state = state_axis(fmu, &roles);
            let arguments = argument_axis(fmu, &roles);
            for name in Api::NAMES {
                assert!(state.iter().any(|c| c.function == *name), "{model}: {name} has no row");
            }
            eprintln!("{model}: {} state cells + {} argument cells", state.len(), arguments.len());
            assert_eq!((state.len(), arguments.len()), (state_cells, argument_cells), "{model}: cell count");
            for c in state.iter().chain(&arguments) {
                let verdict = run(fmu, c);
                // One line per failing cell, with all its problems.
                for (problems, into) in [(verdict.semantics, &mut semantics), (verdict.naming, &mut naming)] {
                    if !problems.is_empty() {
                        into.push(format!("{model}: {}: {}", c.label, problems.join("; ")));
                    }
                }
            }
            total += state.len() + arguments.len();
        }
        (total, semantics, naming)
    })
}

#[test]
fn every_function_in_every_state_and_every_argument_misuse() {
    let (total, failures, _) = matrix();
    eprintln!("misuse matrix: {total} cells, {} failing", failures.len());
    assert_eq!(*total, EXPECTED_CELLS.iter().map(|(_, s, a)| s + a).sum::<usize>());
    assert!(failures.is_empty(), "{} of {total} cells failed:\n{}", failures.len(), failures.join("\n"));
}

/// Every message of the framework starts with the function it reports on ("fmi2DoStep: ..."),
/// so that an importer's log says which call failed even with logCalls off.
#[test]
fn every_error_message_names_the_function_that_failed() {
    let (total, _, failures) = matrix();
    assert!(
        failures.is_empty(),
        "{} of {total} cells log a reason without the function's name:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
