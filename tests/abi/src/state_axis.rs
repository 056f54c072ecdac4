//! The state axis of the misuse matrices, for either interface: every exported function with
//! valid arguments (a *row*), in every state; where the standard's table allows the call it must
//! succeed with the row's effect, elsewhere be refused with a reason.

use std::ffi::CStr;
use std::ptr::{null, null_mut};

use fmu_framework::fmi2::ffi::*;

use crate::api::{Api, MeApi};
use crate::cells::{call, case, Call, Case, Cell, Expect, Interface, VOID};
use crate::description::ScalarVariable;
use crate::fmu::{Fmu, Roles};
use crate::standard::{blob_time, standard_allows_me, Phase};

use Phase::*;

/// A function called with valid arguments, and what it does where the standard allows it.
pub struct Row {
    pub function: &'static str,
    pub label: String,
    /// Narrows the standard's column for this very call (the table's footnotes on the
    /// variable set).
    pub allowed: fn(Interface, &Roles, Phase) -> bool,
    /// The answer where allowed.
    pub answer: Expect,
    /// What the refusal message must say besides the function's name (Model Exchange; the
    /// state's name if empty).
    pub refusal_words: fn(Interface, &Roles, Phase) -> Vec<String>,
    /// The state a successful call leads to.
    pub effect: fn(Phase) -> Phase,
    /// The call frees the instance.
    pub frees: bool,
    pub call: Call,
}

pub fn row(function: &'static str, label: impl Into<String>, call: Call) -> Row {
    Row {
        function,
        label: label.into(),
        allowed: |_, _, _| true,
        answer: Expect::Ok,
        refusal_words: |_, _, _| Vec::new(),
        effect: |p| p,
        frees: false,
        call,
    }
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
    fn allowed(mut self, allowed: fn(Interface, &Roles, Phase) -> bool) -> Row {
        self.allowed = allowed;
        self
    }
    fn refusal_words(mut self, words: fn(Interface, &Roles, Phase) -> Vec<String>) -> Row {
        self.refusal_words = words;
        self
    }
}

/// Whether setting `v` (or, without it, an empty request) is allowed in `p`.
fn setting_allowed(i: Interface, p: Phase, function: &str, v: Option<&ScalarVariable>) -> bool {
    v.map_or(i.allows(function, p), |v| i.may_set(v, p))
}

/// What refusing to set `v` in `p` must name: the variable where the function is allowed.
fn setting_words(i: Interface, p: Phase, function: &str, v: Option<&ScalarVariable>) -> Vec<String> {
    match v {
        Some(v) if i.allows(function, p) => vec![v.name.clone()],
        _ => vec![format!("{p:?}")],
    }
}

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

/// The request for an optional variable: its vr, or an empty one.
fn vr_of(v: Option<&'static ScalarVariable>) -> (Vec<u32>, usize) {
    v.map_or((vec![0], 0), |v| (vec![v.vr], 1))
}

/// fmi2SetReal of `v` to its start value; an empty request without `v`.
fn set_start(cell: &Cell, c: fmi2Component, v: Option<&ScalarVariable>) -> fmi2Status {
    let (vr, n, x) = v.map_or((0, 0, 0.0), |v| (v.vr, 1, v.start.expect("start")));
    // SAFETY (every call in the rows): the component is the cell's (or NULL); every other
    // pointer is valid for the length given.
    unsafe { (cell.api().fmi2SetReal)(c, &vr, n, &x) }
}

/// The status kinds, with the one function of the family each belongs to (FMI 2.0 §4.2.3).
pub const STATUS_KINDS: [(fmi2StatusKind, &str); 4] = [
    (fmi2DoStepStatus, "fmi2DoStepStatus"),
    (fmi2PendingStatus, "fmi2PendingStatus"),
    (fmi2LastSuccessfulTime, "fmi2LastSuccessfulTime"),
    (fmi2Terminated, "fmi2Terminated"),
];

/// The five functions of the status family.
pub const STATUS_FUNCTIONS: usize = 5;

/// Every exported function of `interface` with valid arguments; `roles` decides which
/// variables are used (the Integer accessors use the model's enumeration, or an empty request
/// if it has none). Co-Simulation: the 34 common and Co-Simulation functions, fmi2GetFMUstate
/// twice (new, reused), fmi2SetReal three times (input, fixed and tunable parameter), the five
/// status functions with each of the 4 status kinds. Model Exchange: the same with one kind
/// per status function, fmi2GetReal of the derivatives too, and the 10 Model Exchange functions.
pub fn rows(interface: Interface, roles: &Roles) -> Vec<Row> {
    let mut rows = lifecycle_rows(interface);
    rows.extend(value_rows(roles));
    rows.extend(fmu_state_rows());
    rows.extend(derivative_rows(interface));
    rows.extend(status_rows(interface));
    if interface == Interface::ModelExchange {
        rows.push(derivatives_read_row());
        rows.extend(model_exchange_rows());
        for r in &mut rows {
            // A Co-Simulation function's refusal says the instance is Model Exchange.
            if !Phase::MODEL_EXCHANGE.iter().any(|&p| standard_allows_me(r.function, p)) {
                r.refusal_words = |_, _, _| vec!["Model Exchange".to_string()];
            }
        }
    }
    rows
}

/// The number of rows [`rows`] must give: one per exported function, plus the repeated ones.
pub fn expected_rows(interface: Interface) -> usize {
    let repeated_set_real = 2; // input, fixed and tunable parameter
    let repeated_get_fmu_state = 1; // new, reused
    match interface {
        Interface::CoSimulation => {
            Api::NAMES.len() + repeated_get_fmu_state + repeated_set_real + STATUS_FUNCTIONS * (STATUS_KINDS.len() - 1)
        }
        Interface::ModelExchange => {
            let derivatives_read = 1;
            Api::NAMES.len() + repeated_get_fmu_state + derivatives_read + repeated_set_real + MeApi::NAMES.len()
        }
    }
}

/// Platform, version, instantiation, logging and the moves between states.
fn lifecycle_rows(interface: Interface) -> Vec<Row> {
    let instantiate: Call = match interface {
        Interface::CoSimulation => call(|cell, _| second_instance(cell, fmi2CoSimulation)),
        Interface::ModelExchange => call(|cell, _| second_instance(cell, fmi2ModelExchange)),
    };
    vec![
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
        row("fmi2Instantiate", format!("fmi2Instantiate (a second {interface:?} instance)"), instantiate),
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
        // Model Exchange continues in event mode (FMI 2.0.4 §3.2.3).
        row(
            "fmi2ExitInitializationMode",
            "fmi2ExitInitializationMode",
            call(|cell, c| unsafe { (cell.api().fmi2ExitInitializationMode)(c) }),
        )
        .effect(match interface {
            Interface::CoSimulation => |_| StepComplete,
            Interface::ModelExchange => |_| EventMode,
        }),
        row("fmi2Terminate", "fmi2Terminate", call(|cell, c| unsafe { (cell.api().fmi2Terminate)(c) }))
            .effect(|_| Terminated),
        row("fmi2Reset", "fmi2Reset", call(|cell, c| unsafe { (cell.api().fmi2Reset)(c) })).effect(|_| Instantiated),
    ]
}

/// fmi2Instantiate of a second instance of the cell's FMU, freed at once.
fn second_instance(cell: &Cell, ty: fmi2Type) -> fmi2Status {
    let other = cell.fmu.instantiate_raw(&cell.inst.log, c"second", ty, &cell.fmu.guid, false);
    if other.is_null() {
        return fmi2Error;
    }
    unsafe { (cell.api().fmi2FreeInstance)(other) };
    fmi2OK
}

/// The get/set functions: an output, the enumeration (or n = 0), empty Boolean and String
/// requests, and the input and the parameters by the footnotes on settable variables.
fn value_rows(roles: &Roles) -> Vec<Row> {
    vec![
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
        .allowed(|i, r, p| i.may_set(r.input, p))
        .refusal_words(|i, r, p| setting_words(i, p, "fmi2SetReal", Some(r.input))),
        // A model without a fixed (tunable) Real parameter gets an empty request, legal wherever
        // fmi2SetReal is.
        row(
            "fmi2SetReal",
            format!("fmi2SetReal(fixed parameter {} = start)", name_of(roles.fixed)),
            call(|cell, c| set_start(cell, c, cell.roles.fixed)),
        )
        .allowed(|i, r, p| setting_allowed(i, p, "fmi2SetReal", r.fixed))
        .refusal_words(|i, r, p| setting_words(i, p, "fmi2SetReal", r.fixed)),
        row(
            "fmi2SetReal",
            format!("fmi2SetReal(tunable parameter {} = start)", name_of(roles.tunable)),
            call(|cell, c| set_start(cell, c, cell.roles.tunable)),
        )
        .allowed(|i, r, p| setting_allowed(i, p, "fmi2SetReal", r.tunable))
        .refusal_words(|i, r, p| setting_words(i, p, "fmi2SetReal", r.tunable)),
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
        .allowed(|i, r, p| setting_allowed(i, p, "fmi2SetInteger", r.enumeration))
        .refusal_words(|i, r, p| setting_words(i, p, "fmi2SetInteger", r.enumeration)),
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
    ]
}

/// fmi2GetReal of every derivative variable (Model Exchange).
fn derivatives_read_row() -> Row {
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
    )
}

/// The six FMU-state functions, on the cell's state (and fmi2GetFMUstate into a new one).
fn fmu_state_rows() -> Vec<Row> {
    vec![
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
    ]
}

/// fmi2GetDirectionalDerivative (an output by the input in Co-Simulation; derivatives and
/// outputs by a state and the input in Model Exchange), the input and output derivatives,
/// fmi2DoStep and fmi2CancelStep.
fn derivative_rows(interface: Interface) -> Vec<Row> {
    let directional = match interface {
        Interface::CoSimulation => row(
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
        Interface::ModelExchange => row(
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
    };
    vec![
        directional,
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
    ]
}

/// The status family. Co-Simulation: each function with each kind; only fmi2LastSuccessfulTime
/// (Real) and fmi2Terminated (Boolean) have values, every other combination is "not
/// available", i.e. fmi2Discard (FMI 2.0 §4.2.3: the FMU never answers fmi2Pending, so
/// fmi2DoStepStatus and fmi2PendingStatus have nothing to report). Model Exchange: each
/// function once (none of them is part of Model Exchange).
fn status_rows(interface: Interface) -> Vec<Row> {
    let kinds: &[(fmi2StatusKind, &str)] = match interface {
        Interface::CoSimulation => &STATUS_KINDS,
        Interface::ModelExchange => &[],
    };
    let mut rows = Vec::new();
    for &(kind, kind_name) in kinds {
        for (function, f) in status_calls(kind) {
            let has_value = matches!(
                (function, kind),
                ("fmi2GetRealStatus", fmi2LastSuccessfulTime) | ("fmi2GetBooleanStatus", fmi2Terminated)
            );
            let answer = if has_value { Expect::Ok } else { Expect::Discard };
            rows.push(row(function, format!("{function}({kind_name})"), f).answer(answer));
        }
    }
    if interface == Interface::ModelExchange {
        let kind_of = |function: &str| match function {
            "fmi2GetRealStatus" => (fmi2LastSuccessfulTime, "fmi2LastSuccessfulTime"),
            "fmi2GetBooleanStatus" => (fmi2Terminated, "fmi2Terminated"),
            _ => (fmi2DoStepStatus, "fmi2DoStepStatus"),
        };
        for (i, function) in status_calls(fmi2DoStepStatus).map(|(name, _)| name).into_iter().enumerate() {
            let (kind, kind_name) = kind_of(function);
            let f = status_calls(kind).into_iter().nth(i).expect("a status function").1;
            rows.push(row(function, format!("{function}({kind_name})"), f));
        }
    }
    rows
}

/// The five status functions with `kind`, checking the values that are defined.
fn status_calls(kind: fmi2StatusKind) -> [(&'static str, Call); STATUS_FUNCTIONS] {
    [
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
    ]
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

/// The ten Model Exchange functions.
fn model_exchange_rows() -> Vec<Row> {
    vec![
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
    ]
}

/// The cells of the state axis: every row in every state of `interface`. Where the standard
/// allows the call (and the FMU provides the capability it needs), the row's answer and the
/// state its effect gives; elsewhere fmi2Error, the error state, and a reason (in Model
/// Exchange naming the state, the variable or the interface).
pub fn state_axis(fmu: &'static Fmu, interface: Interface, roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
    for r in rows(interface, roles) {
        for &phase in interface.phases() {
            let allowed = interface.allows(r.function, phase) && (r.allowed)(interface, roles, phase);
            let label = format!("{} in {phase:?}", r.label);
            let mut c = if !allowed {
                let mut words = Vec::new();
                if interface.strict_refusals() {
                    words = (r.refusal_words)(interface, roles, phase);
                    if words.is_empty() {
                        words.push(format!("{phase:?}"));
                    }
                }
                let words: Vec<&str> = words.iter().map(String::as_str).collect();
                case(r.function, phase, label, Expect::Error, r.call.clone()).words(&words)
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

/// Asserts that every function `names` lists has a row in the state axis.
pub fn assert_every_function_has_a_row(model: &str, names: &[&str], cases: &[Case]) {
    for name in names {
        assert!(cases.iter().any(|c| c.function == *name), "{model}: {name} has no row");
    }
}
