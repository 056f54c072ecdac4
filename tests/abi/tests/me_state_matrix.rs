//! The Model Exchange misuse matrix, for every FMU that serves Model Exchange (the two plants).
//!
//! 1. The state axis: every exported function (the common ones, the Co-Simulation ones and the
//!    Model Exchange ones) called with valid arguments in every state a Model Exchange instance
//!    can reach (instantiated, initialization mode, event mode, continuous-time mode,
//!    terminated, error; each reached by a real call sequence). The expected answer comes from
//!    FMI 2.0.4 §3.2.3 as transcribed independently in `common::standard_allows_me` and
//!    `common::standard_may_set_me`: fmi2OK where allowed (and the state the standard's
//!    transition gives), else fmi2Error with a logStatusError message naming the function and
//!    the state (or the variable, or "Model Exchange" for a Co-Simulation function), the
//!    instance then in the error state and otherwise unchanged (read back from a serialized
//!    FMU state).
//! 2. The argument axis of the Model Exchange functions: NULL arrays with n > 0, wrong nx and
//!    nz, NaN/Inf states and time, NULL result pointers, unknown and illegal knowns and
//!    unknowns in fmi2GetDirectionalDerivative, NULL component.
//!
//! Disagreements between the standard's text and the framework are listed in
//! [`DISAGREEMENTS`]; the main test requires exactly those, and `strictly_the_standard`
//! (ignored) fails on them.

#![allow(non_upper_case_globals)]

mod common;

use std::cell::RefCell;
use std::ffi::CStr;
use std::ptr::{null, null_mut};
use std::rc::Rc;

use common::*;
use fmu_framework::fmi2::ffi::*;
use Phase::*;

/// What a call of a function without a result reports.
const VOID: fmi2Status = 0xFFFF;

struct Cell {
    fmu: &'static Fmu,
    roles: Roles,
    inst: Instance,
    state: fmi2FMUstate,
    blob: Vec<u8>,
    /// The FMU's time in this state (from the serialized state).
    time: f64,
    problems: RefCell<Vec<String>>,
}

impl Cell {
    fn c(&self) -> fmi2Component {
        self.inst.c
    }
    fn api(&self) -> &'static Api {
        &self.fmu.api
    }
    fn me(&self) -> &'static MeApi {
        self.inst.me()
    }
    fn problem(&self, text: String) {
        self.problems.borrow_mut().push(text);
    }
    fn nx(&self) -> usize {
        self.fmu.nx
    }

    /// A new Model Exchange instance, brought to `phase` by the standard's call sequence.
    fn reach(fmu: &'static Fmu, phase: Phase) -> Result<Cell, String> {
        let inst = fmu.instantiate_me(&format!("{} in {phase:?}", fmu.model));
        let h = fmu.step_size;
        let step = |what: &str, status: fmi2Status| match status {
            fmi2OK => Ok(()),
            s => Err(format!("reaching {phase:?}: {what} = {s}: {:?}", inst.log.errors())),
        };
        if phase != Instantiated {
            step("fmi2SetupExperiment", inst.setup_experiment(None, 0.0, None))?;
            step("fmi2EnterInitializationMode", inst.enter_initialization_mode())?;
        }
        if matches!(phase, EventMode | ContinuousTimeMode | Terminated | Error) {
            step("fmi2ExitInitializationMode", inst.exit_initialization_mode())?;
            step("fmi2NewDiscreteStates", inst.new_discrete_states().0)?;
        }
        if matches!(phase, ContinuousTimeMode | Terminated | Error) {
            // One explicit Euler step, so that time and states are not the initial ones.
            step("fmi2EnterContinuousTimeMode", inst.enter_continuous_time_mode())?;
            inst.drive(3);
            let x = inst.states().map_err(|s| format!("fmi2GetContinuousStates = {s}"))?;
            let dx = inst.derivatives().map_err(|s| format!("fmi2GetDerivatives = {s}"))?;
            step("fmi2SetTime", inst.set_time(h))?;
            let x: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + 0.05 + h * d).collect();
            step("fmi2SetContinuousStates", inst.set_states(&x))?;
            step("fmi2CompletedIntegratorStep", inst.completed_integrator_step().0)?;
        }
        if phase == Terminated {
            step("fmi2EnterEventMode", inst.enter_event_mode())?;
            step("fmi2Terminate", inst.terminate())?;
        }
        if phase == Error && inst.set_time(f64::NAN) != fmi2Error {
            return Err("fmi2SetTime(NaN) was accepted".into());
        }
        match inst.phase() {
            Ok(p) if p == phase => {}
            other => return Err(format!("the call sequence for {phase:?} led to {other:?}")),
        }
        let state = inst.get_state();
        let blob = inst.serialize(state).map_err(|s| format!("fmi2SerializeFMUstate in {phase:?} = {s}"))?;
        let time = blob_time(&blob).ok_or("no time in the blob")?;
        inst.log.clear();
        Ok(Cell { fmu, roles: fmu.roles(), inst, state, blob, time, problems: RefCell::default() })
    }

    /// The derivative variables' and the states' value references, in state order.
    fn derivative_vrs(&self) -> Vec<u32> {
        self.fmu.variables.iter().filter(|v| v.name.starts_with("der(")).map(|v| v.vr).collect()
    }
    fn state_vrs(&self) -> Vec<u32> {
        self.fmu
            .variables
            .iter()
            .filter(|v| v.name.starts_with("der("))
            .map(|v| self.fmu.vr(&v.name[4..v.name.len() - 1]))
            .collect()
    }
}

/// A serialized state with the phase code zeroed and the checksum dropped: what must not change.
fn masked(blob: &[u8]) -> Vec<u8> {
    let mut b = blob[..blob.len().saturating_sub(4)].to_vec();
    let at = 12 + u16::from_le_bytes([b[10], b[11]]) as usize;
    b[at] = 0;
    b
}

type Call = Rc<dyn Fn(&Cell, fmi2Component) -> fmi2Status>;

fn call(f: impl Fn(&Cell, fmi2Component) -> fmi2Status + 'static) -> Call {
    Rc::new(f)
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Expect {
    Ok,
    Returned,
    /// fmi2Error, a message naming the function and the words, the error state, nothing else changed.
    Error,
    /// fmi2Error for a NULL component: logged through the cell's instance, which stays as it was.
    Refused,
}

struct Case {
    label: String,
    function: &'static str,
    phase: Phase,
    expect: Expect,
    words: Vec<String>,
    /// The state afterwards (None: freed).
    after: Option<Phase>,
    null_component: bool,
    call: Call,
}

fn case(
    function: &'static str,
    phase: Phase,
    label: impl Into<String>,
    expect: Expect,
    words: &[&str],
    call: Call,
) -> Case {
    Case {
        label: label.into(),
        function,
        phase,
        expect,
        words: words.iter().map(|w| w.to_string()).collect(),
        after: Some(if expect == Expect::Error { Error } else { phase }),
        null_component: false,
        call,
    }
}

fn run(fmu: &'static Fmu, case: &Case) -> Vec<String> {
    let cell = match Cell::reach(fmu, case.phase) {
        Ok(cell) => cell,
        Err(e) => return vec![e],
    };
    let c = if case.null_component { null_mut() } else { cell.c() };
    let status = (case.call)(&cell, c);
    let records = cell.inst.log.records();
    let mut problems = cell.problems.take();
    let expected = match case.expect {
        Expect::Ok => fmi2OK,
        Expect::Returned => VOID,
        Expect::Error | Expect::Refused => fmi2Error,
    };
    if status != expected {
        problems.push(format!("answered {status}, expected {expected}"));
    }
    let errors: Vec<&LogRecord> =
        records.iter().filter(|r| r.status == fmi2Error || r.category == "logStatusError").collect();
    if matches!(case.expect, Expect::Error | Expect::Refused) {
        let fits = |r: &&&LogRecord| {
            r.category == "logStatusError"
                && r.status == fmi2Error
                && r.message.contains(case.function)
                && case.words.iter().all(|w| r.message.contains(w.as_str()))
        };
        if !errors.iter().any(|r| fits(&r)) {
            let messages: Vec<&str> = errors.iter().map(|r| r.message.as_str()).collect();
            problems.push(format!(
                "no logStatusError message naming {} with {:?}; logged: {messages:?}",
                case.function, case.words
            ));
        }
    } else if !errors.is_empty() {
        problems
            .push(format!("unexpected error messages: {:?}", errors.iter().map(|r| &r.message).collect::<Vec<_>>()));
    }
    for r in &records {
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
        None => cell.inst.release_freed(),
        Some(after) => {
            match cell.inst.phase() {
                Ok(p) if p == after => {}
                other => problems.push(format!("state afterwards {other:?}, expected {after:?}")),
            }
            // A refused call changes nothing but the phase (and not even that with a NULL component).
            if matches!(case.expect, Expect::Error | Expect::Refused) {
                let mut state: fmi2FMUstate = null_mut();
                let n = cell.inst.log.len();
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
        }
    }
    problems
}

// ---- 1. the state axis ----------------------------------------------------------------------

struct Row {
    function: &'static str,
    label: String,
    /// Narrows the standard's column for this call (which variable is set).
    allowed: fn(&Roles, Phase) -> bool,
    /// What the refusal message must contain besides the function's name, where refused.
    refusal_words: fn(&Roles, Phase) -> Vec<String>,
    effect: fn(Phase) -> Phase,
    frees: bool,
    call: Call,
}

fn row(function: &'static str, label: impl Into<String>, call: Call) -> Row {
    Row {
        function,
        label: label.into(),
        allowed: |_, _| true,
        refusal_words: |_, _| Vec::new(),
        effect: |p| p,
        frees: false,
        call,
    }
}

impl Row {
    fn effect(mut self, effect: fn(Phase) -> Phase) -> Row {
        self.effect = effect;
        self
    }
    fn allowed(mut self, allowed: fn(&Roles, Phase) -> bool, words: fn(&Roles, Phase) -> Vec<String>) -> Row {
        self.allowed = allowed;
        self.refusal_words = words;
        self
    }
}

fn ok_if(condition: bool) -> fmi2Status {
    if condition {
        fmi2OK
    } else {
        fmi2Error
    }
}

/// fmi2SetReal of `v` to its start value; an empty request without `v`.
fn set_start(cell: &Cell, c: fmi2Component, v: Option<&ScalarVariable>) -> fmi2Status {
    let (vr, n, x) = v.map_or((0, 0, 0.0), |v| (v.vr, 1, v.start.expect("start")));
    unsafe { (cell.api().fmi2SetReal)(c, &vr, n, &x) }
}

/// A vector getter with nx values, which must come back finite where answered fmi2OK.
fn vector_call(
    name: &'static str,
    get: fn(&MeApi) -> unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
) -> Call {
    call(move |cell, c| {
        let mut v = vec![f64::NAN; cell.nx()];
        let status = unsafe { get(cell.me())(c, v.as_mut_ptr(), v.len()) };
        if status == fmi2OK && !v.iter().all(|x| x.is_finite()) {
            cell.problem(format!("{name} gave {v:?}"));
        }
        status
    })
}

fn rows(roles: &Roles) -> Vec<Row> {
    let name_of = |v: Option<&ScalarVariable>| v.map_or("(none: n = 0)".to_string(), |v| v.name.clone());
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
            "fmi2Instantiate (a second ME instance)",
            call(|cell, _| {
                let other =
                    cell.fmu.instantiate_raw(&cell.inst.log, c"second", fmi2ModelExchange, &cell.fmu.guid, false);
                if other.is_null() {
                    return fmi2Error;
                }
                unsafe { (cell.api().fmi2FreeInstance)(other) };
                fmi2OK
            }),
        ),
        Row {
            frees: true,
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
        // Model Exchange continues in event mode (FMI 2.0.4 §3.2.3).
        row(
            "fmi2ExitInitializationMode",
            "fmi2ExitInitializationMode",
            call(|cell, c| unsafe { (cell.api().fmi2ExitInitializationMode)(c) }),
        )
        .effect(|_| EventMode),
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
                    cell.problem(format!("output = {}", value[0]));
                }
                status
            }),
        ),
        row(
            "fmi2GetReal",
            "fmi2GetReal(every derivative variable)",
            call(|cell, c| {
                let vrs = cell.derivative_vrs();
                let mut values = vec![f64::NAN; vrs.len()];
                let status = unsafe { (cell.api().fmi2GetReal)(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
                if status == fmi2OK && !values.iter().all(|v| v.is_finite()) {
                    cell.problem(format!("derivatives read {values:?}"));
                }
                status
            }),
        ),
        row(
            "fmi2GetInteger",
            "fmi2GetInteger(n = 0)",
            call(|cell, c| unsafe { (cell.api().fmi2GetInteger)(c, [0].as_ptr(), 0, [0].as_mut_ptr()) }),
        ),
        row(
            "fmi2GetBoolean",
            "fmi2GetBoolean(n = 0)",
            call(|cell, c| unsafe { (cell.api().fmi2GetBoolean)(c, [0].as_ptr(), 0, [0].as_mut_ptr()) }),
        ),
        row(
            "fmi2GetString",
            "fmi2GetString(n = 0)",
            call(|cell, c| unsafe { (cell.api().fmi2GetString)(c, [0].as_ptr(), 0, [null()].as_mut_ptr()) }),
        ),
        row(
            "fmi2SetReal",
            format!("fmi2SetReal(input {} = 0.01)", roles.input.name),
            call(|cell, c| unsafe { (cell.api().fmi2SetReal)(c, &cell.roles.input.vr, 1, &0.01) }),
        )
        .allowed(
            |r, p| standard_may_set_me(r.input, p),
            |r, p| {
                if standard_allows_me("fmi2SetReal", p) {
                    vec![r.input.name.clone()]
                } else {
                    vec![format!("{p:?}")]
                }
            },
        ),
        row(
            "fmi2SetReal",
            format!("fmi2SetReal(fixed parameter {} = start)", name_of(roles.fixed)),
            call(|cell, c| set_start(cell, c, cell.roles.fixed)),
        )
        .allowed(
            |r, p| r.fixed.map_or(standard_allows_me("fmi2SetReal", p), |v| standard_may_set_me(v, p)),
            |r, p| match r.fixed {
                Some(v) if standard_allows_me("fmi2SetReal", p) => vec![v.name.clone()],
                _ => vec![format!("{p:?}")],
            },
        ),
        row(
            "fmi2SetReal",
            format!("fmi2SetReal(tunable parameter {} = start)", name_of(roles.tunable)),
            call(|cell, c| set_start(cell, c, cell.roles.tunable)),
        )
        .allowed(
            |r, p| r.tunable.map_or(standard_allows_me("fmi2SetReal", p), |v| standard_may_set_me(v, p)),
            |r, p| match r.tunable {
                Some(v) if standard_allows_me("fmi2SetReal", p) => vec![v.name.clone()],
                _ => vec![format!("{p:?}")],
            },
        ),
        row(
            "fmi2SetInteger",
            "fmi2SetInteger(n = 0)",
            call(|cell, c| unsafe { (cell.api().fmi2SetInteger)(c, [0].as_ptr(), 0, [0].as_ptr()) }),
        ),
        row(
            "fmi2SetBoolean",
            "fmi2SetBoolean(n = 0)",
            call(|cell, c| unsafe { (cell.api().fmi2SetBoolean)(c, [0].as_ptr(), 0, [0].as_ptr()) }),
        ),
        row(
            "fmi2SetString",
            "fmi2SetString(n = 0)",
            call(|cell, c| unsafe { (cell.api().fmi2SetString)(c, [0].as_ptr(), 0, [c"".as_ptr()].as_ptr()) }),
        ),
        row(
            "fmi2GetFMUstate",
            "fmi2GetFMUstate(new)",
            call(|cell, c| {
                let mut state: fmi2FMUstate = null_mut();
                let status = unsafe { (cell.api().fmi2GetFMUstate)(c, &mut state) };
                if status == fmi2OK && (state.is_null() || state == cell.state) {
                    cell.problem(format!("new state {state:?}"));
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
                    cell.problem("the existing state was not reused".into());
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
                    cell.problem("*FMUstate not set to NULL".into());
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
                    cell.problem(format!("size {size}, the blob has {}", cell.blob.len()));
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
            "fmi2GetDirectionalDerivative(derivatives and outputs by a state and the input)",
            call(|cell, c| {
                let unknowns = [cell.derivative_vrs(), cell.fmu.outputs()].concat();
                let knowns = [cell.state_vrs()[0], cell.roles.input.vr];
                let (seed, mut out) = ([1.0, 0.5], vec![f64::NAN; unknowns.len()]);
                let status = unsafe {
                    (cell.api().fmi2GetDirectionalDerivative)(
                        c,
                        unknowns.as_ptr(),
                        unknowns.len(),
                        knowns.as_ptr(),
                        2,
                        seed.as_ptr(),
                        out.as_mut_ptr(),
                    )
                };
                if status == fmi2OK && !out.iter().all(|v| v.is_finite()) {
                    cell.problem(format!("dvUnknown {out:?}"));
                }
                status
            }),
        ),
        // The Co-Simulation functions: not part of Model Exchange, refused in every state.
        row(
            "fmi2SetRealInputDerivatives",
            "fmi2SetRealInputDerivatives(input, order 1)",
            call(|cell, c| unsafe { (cell.api().fmi2SetRealInputDerivatives)(c, &cell.roles.input.vr, 1, &1, &0.0) }),
        ),
        row(
            "fmi2GetRealOutputDerivatives",
            "fmi2GetRealOutputDerivatives(output, order 1)",
            call(|cell, c| unsafe {
                (cell.api().fmi2GetRealOutputDerivatives)(c, &cell.roles.output.vr, 1, &1, &mut 0.0)
            }),
        ),
        row(
            "fmi2DoStep",
            "fmi2DoStep(current time, default step)",
            call(|cell, c| unsafe { (cell.api().fmi2DoStep)(c, cell.time, cell.fmu.step_size, fmi2True) }),
        ),
        row("fmi2CancelStep", "fmi2CancelStep", call(|cell, c| unsafe { (cell.api().fmi2CancelStep)(c) })),
        row(
            "fmi2GetStatus",
            "fmi2GetStatus(fmi2DoStepStatus)",
            call(|cell, c| unsafe { (cell.api().fmi2GetStatus)(c, fmi2DoStepStatus, &mut 0) }),
        ),
        row(
            "fmi2GetRealStatus",
            "fmi2GetRealStatus(fmi2LastSuccessfulTime)",
            call(|cell, c| unsafe { (cell.api().fmi2GetRealStatus)(c, fmi2LastSuccessfulTime, &mut 0.0) }),
        ),
        row(
            "fmi2GetIntegerStatus",
            "fmi2GetIntegerStatus(fmi2DoStepStatus)",
            call(|cell, c| unsafe { (cell.api().fmi2GetIntegerStatus)(c, fmi2DoStepStatus, &mut 0) }),
        ),
        row(
            "fmi2GetBooleanStatus",
            "fmi2GetBooleanStatus(fmi2Terminated)",
            call(|cell, c| unsafe { (cell.api().fmi2GetBooleanStatus)(c, fmi2Terminated, &mut 0) }),
        ),
        row(
            "fmi2GetStringStatus",
            "fmi2GetStringStatus(fmi2DoStepStatus)",
            call(|cell, c| unsafe { (cell.api().fmi2GetStringStatus)(c, fmi2DoStepStatus, &mut null()) }),
        ),
        // Model Exchange.
        row("fmi2EnterEventMode", "fmi2EnterEventMode", call(|cell, c| unsafe { (cell.me().fmi2EnterEventMode)(c) }))
            .effect(|_| EventMode),
        row(
            "fmi2NewDiscreteStates",
            "fmi2NewDiscreteStates",
            call(|cell, c| {
                let mut info = fmi2EventInfo {
                    newDiscreteStatesNeeded: 7,
                    terminateSimulation: 7,
                    nextEventTimeDefined: 7,
                    ..Default::default()
                };
                let status = unsafe { (cell.me().fmi2NewDiscreteStates)(c, &mut info) };
                if status == fmi2OK && info != (fmi2EventInfo::default()) {
                    cell.problem(format!("event info {info:?}: the plants have no events"));
                }
                status
            }),
        ),
        row(
            "fmi2EnterContinuousTimeMode",
            "fmi2EnterContinuousTimeMode",
            call(|cell, c| unsafe { (cell.me().fmi2EnterContinuousTimeMode)(c) }),
        )
        .effect(|_| ContinuousTimeMode),
        row(
            "fmi2CompletedIntegratorStep",
            "fmi2CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint)",
            call(|cell, c| {
                let (mut enter, mut terminate) = (7, 7);
                let status =
                    unsafe { (cell.me().fmi2CompletedIntegratorStep)(c, fmi2True, &mut enter, &mut terminate) };
                if status == fmi2OK && (enter, terminate) != (fmi2False, fmi2False) {
                    cell.problem(format!("enterEventMode {enter}, terminateSimulation {terminate}"));
                }
                status
            }),
        ),
        row(
            "fmi2SetTime",
            "fmi2SetTime(time + 0.25)",
            call(|cell, c| {
                let t = cell.time + 0.25;
                let status = unsafe { (cell.me().fmi2SetTime)(c, t) };
                if status == fmi2OK {
                    let blob = cell.inst.blob_now();
                    if blob_time(&blob) != Some(t) {
                        cell.problem(format!("time afterwards {:?}, set {t}", blob_time(&blob)));
                    }
                    cell.inst.log.clear();
                }
                status
            }),
        ),
        row(
            "fmi2SetContinuousStates",
            "fmi2SetContinuousStates(0.01, 0.02, ...)",
            call(|cell, c| {
                let x: Vec<f64> = (1..=cell.nx()).map(|i| 0.01 * i as f64).collect();
                let status = unsafe { (cell.me().fmi2SetContinuousStates)(c, x.as_ptr(), x.len()) };
                if status == fmi2OK {
                    match cell.inst.states() {
                        Ok(back) if back == x => {}
                        other => cell.problem(format!("states read back {other:?}, set {x:?}")),
                    }
                }
                status
            }),
        ),
        row(
            "fmi2GetEventIndicators",
            "fmi2GetEventIndicators(NULL, nz = 0)",
            call(|cell, c| unsafe { (cell.me().fmi2GetEventIndicators)(c, null_mut(), 0) }),
        ),
        row(
            "fmi2GetContinuousStates",
            "fmi2GetContinuousStates(nx)",
            vector_call("fmi2GetContinuousStates", |m| m.fmi2GetContinuousStates),
        ),
        row(
            "fmi2GetDerivatives",
            "fmi2GetDerivatives(nx)",
            vector_call("fmi2GetDerivatives", |m| m.fmi2GetDerivatives),
        ),
        row(
            "fmi2GetNominalsOfContinuousStates",
            "fmi2GetNominalsOfContinuousStates(nx)",
            vector_call("fmi2GetNominalsOfContinuousStates", |m| m.fmi2GetNominalsOfContinuousStates),
        ),
    ];
    for r in &mut rows {
        // A Co-Simulation function's refusal says the instance is Model Exchange.
        if !Phase::MODEL_EXCHANGE.iter().any(|&p| standard_allows_me(r.function, p)) {
            r.refusal_words = |_, _| vec!["Model Exchange".to_string()];
        }
    }
    rows
}

fn state_axis(fmu: &'static Fmu, roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
    for r in rows(roles) {
        for phase in Phase::MODEL_EXCHANGE {
            let allowed = standard_allows_me(r.function, phase) && (r.allowed)(roles, phase);
            let label = format!("{} in {phase:?}", r.label);
            let mut c = if allowed {
                let mut c = case(
                    r.function,
                    phase,
                    label,
                    if r.frees { Expect::Returned } else { Expect::Ok },
                    &[],
                    r.call.clone(),
                );
                c.after = Some((r.effect)(phase));
                c
            } else {
                let mut words = (r.refusal_words)(roles, phase);
                if words.is_empty() {
                    words.push(format!("{phase:?}"));
                }
                let words: Vec<&str> = words.iter().map(String::as_str).collect();
                case(r.function, phase, label, Expect::Error, &words, r.call.clone())
            };
            if r.frees {
                c.after = None;
            }
            cases.push(c);
        }
    }
    let _ = fmu;
    cases
}

// ---- 2. the argument axis -------------------------------------------------------------------

fn argument_axis() -> Vec<Case> {
    let mut cases = Vec::new();
    let cont = ContinuousTimeMode;
    let bad = |function: &'static str, label: &str, words: &[&str], phase: Phase, f: Call| {
        case(function, phase, format!("{function} with {label}"), Expect::Error, words, f)
    };
    // fmi2SetContinuousStates.
    cases.push(bad(
        "fmi2SetContinuousStates",
        "x NULL, nx > 0",
        &["NULL"],
        cont,
        call(|cell, c| unsafe { (cell.me().fmi2SetContinuousStates)(c, null(), cell.nx()) }),
    ));
    for (label, delta) in [("nx - 1", -1isize), ("nx + 1", 1), ("nx = 0", isize::MIN)] {
        cases.push(bad(
            "fmi2SetContinuousStates",
            label,
            &["elements"],
            cont,
            call(move |cell, c| {
                let n = if delta == isize::MIN { 0 } else { (cell.nx() as isize + delta) as usize };
                let x = vec![0.01; n + 1];
                unsafe { (cell.me().fmi2SetContinuousStates)(c, x.as_ptr(), n) }
            }),
        ));
    }
    for (label, value) in [("x[1] = NaN", f64::NAN), ("x[1] = +Inf", f64::INFINITY), ("x[1] = -Inf", f64::NEG_INFINITY)]
    {
        cases.push(bad(
            "fmi2SetContinuousStates",
            label,
            &["x[1]", "not finite"],
            cont,
            call(move |cell, c| {
                let mut x = vec![0.01; cell.nx()];
                x[1] = value;
                unsafe { (cell.me().fmi2SetContinuousStates)(c, x.as_ptr(), x.len()) }
            }),
        ));
    }
    // The vector getters.
    type Getter = fn(&MeApi) -> unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    let getters: [(&'static str, Getter); 3] = [
        ("fmi2GetContinuousStates", |m| m.fmi2GetContinuousStates),
        ("fmi2GetDerivatives", |m| m.fmi2GetDerivatives),
        ("fmi2GetNominalsOfContinuousStates", |m| m.fmi2GetNominalsOfContinuousStates),
    ];
    for (name, get) in getters {
        cases.push(bad(
            name,
            "a NULL array, nx > 0",
            &["NULL"],
            cont,
            call(move |cell, c| unsafe { get(cell.me())(c, null_mut(), cell.nx()) }),
        ));
        for (label, delta) in [("nx - 1", -1isize), ("nx + 1", 1)] {
            cases.push(bad(
                name,
                label,
                &["elements"],
                cont,
                call(move |cell, c| {
                    let n = (cell.nx() as isize + delta) as usize;
                    let mut v = vec![0.0; n + 1];
                    unsafe { get(cell.me())(c, v.as_mut_ptr(), n) }
                }),
            ));
        }
    }
    // fmi2GetEventIndicators: the plants have nz = 0.
    cases.push(bad(
        "fmi2GetEventIndicators",
        "NULL, nz = 1",
        &["NULL"],
        cont,
        call(|cell, c| unsafe { (cell.me().fmi2GetEventIndicators)(c, null_mut(), 1) }),
    ));
    cases.push(bad(
        "fmi2GetEventIndicators",
        "nz = 1 (the FMU has 0)",
        &["elements"],
        cont,
        call(|cell, c| unsafe { (cell.me().fmi2GetEventIndicators)(c, [0.0].as_mut_ptr(), 1) }),
    ));
    // fmi2SetTime.
    for (label, t) in [("NaN", f64::NAN), ("+Inf", f64::INFINITY), ("-Inf", f64::NEG_INFINITY)] {
        cases.push(bad(
            "fmi2SetTime",
            &format!("time {label}"),
            &["not finite"],
            cont,
            call(move |cell, c| unsafe { (cell.me().fmi2SetTime)(c, t) }),
        ));
    }
    // Result pointers.
    cases.push(bad(
        "fmi2NewDiscreteStates",
        "fmi2EventInfo NULL",
        &["NULL"],
        EventMode,
        call(|cell, c| unsafe { (cell.me().fmi2NewDiscreteStates)(c, null_mut()) }),
    ));
    cases.push(bad(
        "fmi2CompletedIntegratorStep",
        "enterEventMode NULL",
        &["enterEventMode"],
        cont,
        call(|cell, c| unsafe { (cell.me().fmi2CompletedIntegratorStep)(c, fmi2True, null_mut(), &mut 0) }),
    ));
    cases.push(bad(
        "fmi2CompletedIntegratorStep",
        "terminateSimulation NULL",
        &["terminateSimulation"],
        cont,
        call(|cell, c| unsafe { (cell.me().fmi2CompletedIntegratorStep)(c, fmi2True, &mut 0, null_mut()) }),
    ));
    // fmi2GetDirectionalDerivative: (label, words, unknowns, knowns, seed, NULL pointer at)
    type Pick = fn(&Cell) -> (Vec<u32>, Vec<u32>, Vec<f64>);
    let dd: [(&str, &[&str], Pick, u8); 11] = [
        (
            "an unknown vr as known",
            &["vKnown_ref[0]", "no Real variable"],
            |cell| (cell.derivative_vrs(), vec![cell.roles.unknown_vr], vec![1.0]),
            0,
        ),
        (
            "an unknown vr as unknown",
            &["vUnknown_ref[1]", "no Real variable"],
            |cell| (vec![cell.derivative_vrs()[0], cell.roles.unknown_vr], vec![cell.roles.input.vr], vec![1.0]),
            0,
        ),
        (
            "the input as unknown",
            &["vUnknown_ref[0]", "not an unknown"],
            |cell| (vec![cell.roles.input.vr], vec![cell.state_vrs()[0]], vec![1.0]),
            0,
        ),
        (
            "a derivative as known",
            &["vKnown_ref[0]", "not a known"],
            |cell| (vec![cell.roles.output.vr], vec![cell.derivative_vrs()[0]], vec![1.0]),
            0,
        ),
        (
            "a fixed parameter as known",
            &["vKnown_ref[1]", "not a known"],
            |cell| {
                (vec![cell.roles.output.vr], vec![cell.roles.input.vr, cell.roles.fixed.unwrap().vr], vec![1.0, 1.0])
            },
            0,
        ),
        (
            "a known given twice",
            &["vKnown_ref[1]", "twice"],
            |cell| (cell.derivative_vrs(), vec![cell.roles.input.vr; 2], vec![1.0, 1.0]),
            0,
        ),
        (
            "a NaN seed",
            &["dvKnown[0]", "not finite"],
            |cell| (cell.derivative_vrs(), vec![cell.roles.input.vr], vec![f64::NAN]),
            0,
        ),
        (
            "vUnknown_ref NULL",
            &["vUnknown_ref", "NULL"],
            |cell| (cell.derivative_vrs(), vec![cell.roles.input.vr], vec![1.0]),
            1,
        ),
        (
            "vKnown_ref NULL",
            &["vKnown_ref", "NULL"],
            |cell| (cell.derivative_vrs(), vec![cell.roles.input.vr], vec![1.0]),
            2,
        ),
        ("dvKnown NULL", &["dvKnown", "NULL"], |cell| (cell.derivative_vrs(), vec![cell.roles.input.vr], vec![1.0]), 3),
        (
            "dvUnknown NULL",
            &["dvUnknown", "NULL"],
            |cell| (cell.derivative_vrs(), vec![cell.roles.input.vr], vec![1.0]),
            4,
        ),
    ];
    for (label, words, pick, null_at) in dd {
        cases.push(bad(
            "fmi2GetDirectionalDerivative",
            label,
            words,
            cont,
            call(move |cell, c| {
                let (u, k, s) = pick(cell);
                let mut out = vec![0.0; u.len()];
                let p = |i: u8, ptr: *const u32| if null_at == i { null() } else { ptr };
                unsafe {
                    (cell.api().fmi2GetDirectionalDerivative)(
                        c,
                        p(1, u.as_ptr()),
                        u.len(),
                        p(2, k.as_ptr()),
                        k.len(),
                        if null_at == 3 { null() } else { s.as_ptr() },
                        if null_at == 4 { null_mut() } else { out.as_mut_ptr() },
                    )
                }
            }),
        ));
    }
    // A NULL component for every Model Exchange function (valid arguments otherwise).
    let null_calls: [(&'static str, Call); 10] = [
        ("fmi2EnterEventMode", call(|cell, c| unsafe { (cell.me().fmi2EnterEventMode)(c) })),
        (
            "fmi2NewDiscreteStates",
            call(|cell, c| unsafe { (cell.me().fmi2NewDiscreteStates)(c, &mut fmi2EventInfo::default()) }),
        ),
        ("fmi2EnterContinuousTimeMode", call(|cell, c| unsafe { (cell.me().fmi2EnterContinuousTimeMode)(c) })),
        (
            "fmi2CompletedIntegratorStep",
            call(|cell, c| unsafe { (cell.me().fmi2CompletedIntegratorStep)(c, fmi2True, &mut 0, &mut 0) }),
        ),
        ("fmi2SetTime", call(|cell, c| unsafe { (cell.me().fmi2SetTime)(c, 0.5) })),
        (
            "fmi2SetContinuousStates",
            call(|cell, c| unsafe { (cell.me().fmi2SetContinuousStates)(c, vec![0.0; cell.nx()].as_ptr(), cell.nx()) }),
        ),
        ("fmi2GetEventIndicators", call(|cell, c| unsafe { (cell.me().fmi2GetEventIndicators)(c, null_mut(), 0) })),
        (
            "fmi2GetContinuousStates",
            call(|cell, c| unsafe {
                (cell.me().fmi2GetContinuousStates)(c, vec![0.0; cell.nx()].as_mut_ptr(), cell.nx())
            }),
        ),
        (
            "fmi2GetDerivatives",
            call(|cell, c| unsafe { (cell.me().fmi2GetDerivatives)(c, vec![0.0; cell.nx()].as_mut_ptr(), cell.nx()) }),
        ),
        (
            "fmi2GetNominalsOfContinuousStates",
            call(|cell, c| unsafe {
                (cell.me().fmi2GetNominalsOfContinuousStates)(c, vec![0.0; cell.nx()].as_mut_ptr(), cell.nx())
            }),
        ),
    ];
    for (function, f) in null_calls {
        let mut c = case(function, cont, format!("{function} with a NULL component"), Expect::Refused, &["NULL"], f);
        c.null_component = true;
        c.after = Some(cont);
        cases.push(c);
    }
    cases
}

// ---- the expected counts ------------------------------------------------------------------

/// The state axis: 48 rows (the 34 common and Co-Simulation functions, fmi2GetFMUstate twice,
/// fmi2GetReal twice (an output, the derivatives), fmi2SetReal three times (input, fixed and
/// tunable parameter), and the 10 Model Exchange functions) in the 6 Model Exchange states.
const STATE_ROWS: usize = 34 + 1 + 1 + 2 + 10;
const ME_STATES: usize = 6;
/// The argument axis: fmi2SetContinuousStates 7 (NULL, nx - 1, nx + 1, nx = 0, NaN, ±Inf),
/// the three vector getters 3 each (NULL, nx - 1, nx + 1), fmi2GetEventIndicators 2, fmi2SetTime
/// 3 (NaN, ±Inf), fmi2NewDiscreteStates 1 and fmi2CompletedIntegratorStep 2 (NULL results),
/// fmi2GetDirectionalDerivative 11, a NULL component for each of the 10 ME functions.
const ARGUMENT_CELLS: usize = 7 + 3 * 3 + 2 + 3 + 1 + 2 + 11 + 10;
const MODELS_ME: [&str; 2] = [PLANT, ARM2];

/// Where the framework does not do what the text of FMI 2.0.4 §3.2.3 says: (model, cell label,
/// why). Reported, not hidden: the main test requires exactly these, `strictly_the_standard`
/// fails on them.
const INPUT_BEFORE_INITIALIZATION: &str = "footnote (1) of the table allows fmi2SetReal in instantiated only for variables with initial = exact or approx (an input has no initial; footnote (2) adds causality = input for initialization mode only); the framework accepts the input, as the CS transcription (standard_allows) and common importers (fmpy sets input start values before fmi2EnterInitializationMode) do";
const DISAGREEMENTS: [(&str, &str, &str); 2] = [
    (PLANT, "fmi2SetReal(input tau_m = 0.01) in Instantiated", INPUT_BEFORE_INITIALIZATION),
    (ARM2, "fmi2SetReal(input tau_m1 = 0.01) in Instantiated", INPUT_BEFORE_INITIALIZATION),
];

/// The number of cells run, and the failing ones as (model, cell label, problems).
type Matrix = (usize, Vec<(String, String, String)>);

fn matrix() -> &'static Matrix {
    static RESULT: std::sync::OnceLock<Matrix> = std::sync::OnceLock::new();
    RESULT.get_or_init(|| {
        let mut total = 0;
        let mut failures = Vec::new();
        for model in MODELS_ME {
            let fmu = Fmu::load(model);
            assert!(fmu.me.is_some() && fmu.nx > 0, "{model} serves Model Exchange");
            let roles = fmu.roles();
            let state = state_axis(fmu, &roles);
            let arguments = argument_axis();
            for name in Api::NAMES.iter().chain(MeApi::NAMES) {
                assert!(state.iter().any(|c| c.function == *name), "{model}: {name} has no row");
            }
            eprintln!(
                "{model}: {} state cells ({STATE_ROWS} rows x {ME_STATES} states) + {} argument cells (7 + 3*3 + 2 + 3 + 1 + 2 + 11 + 10)",
                state.len(),
                arguments.len()
            );
            assert_eq!((state.len(), arguments.len()), (STATE_ROWS * ME_STATES, ARGUMENT_CELLS), "{model}: cell count");
            for c in state.iter().chain(&arguments) {
                let problems = run(fmu, c);
                if !problems.is_empty() {
                    failures.push((model.to_string(), c.label.clone(), problems.join("; ")));
                }
            }
            total += state.len() + arguments.len();
        }
        (total, failures)
    })
}

#[test]
fn every_function_in_every_model_exchange_state_and_every_argument_misuse() {
    let (total, failures) = matrix();
    let expected_total = MODELS_ME.len() * (STATE_ROWS * ME_STATES + ARGUMENT_CELLS);
    eprintln!(
        "ME misuse matrix: {total} cells = {} models x ({STATE_ROWS} x {ME_STATES} + {ARGUMENT_CELLS}), {} failing, {} of them known disagreements",
        MODELS_ME.len(),
        failures.len(),
        DISAGREEMENTS.len()
    );
    assert_eq!(*total, expected_total);
    let known = |m: &str, l: &str| DISAGREEMENTS.iter().any(|(dm, dl, _)| *dm == m && *dl == l);
    let unexpected: Vec<String> =
        failures.iter().filter(|(m, l, _)| !known(m, l)).map(|(m, l, p)| format!("{m}: {l}: {p}")).collect();
    assert!(unexpected.is_empty(), "{} of {total} cells failed:\n{}", unexpected.len(), unexpected.join("\n"));
    for (m, l, why) in DISAGREEMENTS {
        assert!(
            failures.iter().any(|(fm, fl, _)| fm == m && fl == l),
            "{m}: {l} ({why}) now agrees with the standard: drop it from DISAGREEMENTS"
        );
        eprintln!("disagreement with FMI 2.0.4 §3.2.3: {m}: {l}: {why}");
    }
}

/// Fails while the framework disagrees with the standard's text anywhere ([`DISAGREEMENTS`]).
#[test]
#[ignore = "the framework disagrees with FMI 2.0.4 §3.2.3 in the cells of DISAGREEMENTS (reported, not fixed here)"]
fn strictly_the_standard() {
    let (total, failures) = matrix();
    let all: Vec<String> = failures.iter().map(|(m, l, p)| format!("{m}: {l}: {p}")).collect();
    assert!(all.is_empty(), "{} of {total} cells disagree with the standard:\n{}", all.len(), all.join("\n"));
}
