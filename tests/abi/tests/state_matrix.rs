//! The misuse matrix, for every FMU the workspace registers (`abi_tests::locate::models`).
//!
//! 1. The state axis: every exported FMI 2.0 function, called with valid arguments, in every
//!    state an instance can reach (instantiated, initialization mode, step complete, terminated,
//!    error; each reached by a real call sequence). Where the standard's table (FMI 2.0.4
//!    §4.2.4, written down independently in `abi_tests::standard::standard_allows`) allows the
//!    call, the answer is fmi2OK (fmi2Discard for a status this synchronous FMU does not have, fmi2Error
//!    for a capability the model description does not declare); where it does not, fmi2Error
//!    and a logStatusError message that names the function. The state afterwards is read back
//!    from a serialized FMU state and must be the one the standard's transition gives (the error
//!    state after any fmi2Error).
//! 2. The argument axis: NULL component, NULL arrays with n > 0, n = 0 with NULL arrays, unknown
//!    value references, the wrong type's accessor, NaN/Inf, fixed parameters after
//!    initialization, bad doStep arguments, freed and foreign FMU states, bad blobs, bad
//!    fmi2Instantiate arguments, unknown log categories and status kinds.
//!
//! Nothing here names a model or a variable: the roles (an input, an output, a tunable and a
//! fixed parameter, an enumeration) come from each model description, and so do the expected
//! cell counts ([`ARGUMENT_AXES`]). The state axis is `abi_tests::state_axis`'s and the cells
//! are run by `abi_tests::cells`, both shared with the Model Exchange matrix. Every failing cell is collected, so one run lists every
//! defect.

#![allow(non_upper_case_globals)] // the standard's constant names, used in patterns

use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

use abi_tests::cells::{self, call, case, Call, Case, Cell, Expect, Interface};
use abi_tests::prelude::*;
use abi_tests::state_axis;
use fmu_framework::fmi2::ffi::*;
use Phase::*;

const CS: Interface = Interface::CoSimulation;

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
                Stranger::OtherModel => other_model(&cell.fmu.model),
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

/// NULL component: each function once, with otherwise valid arguments.
fn null_component(_fmu: &'static Fmu, roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut seen = Vec::new();
    for row in state_axis::rows(CS, roles) {
        if seen.contains(&row.function)
            || matches!(row.function, "fmi2GetTypesPlatform" | "fmi2GetVersion" | "fmi2Instantiate")
        {
            continue;
        }
        seen.push(row.function);
        let expect = if row.frees { Expect::Returned } else { Expect::Refused };
        let label = format!("{} with a NULL component", row.function);
        cases.push(
            case(row.function, StepComplete, label, expect, row.call)
                .words(&["the component is NULL"])
                .with_null_component(),
        );
    }
    cases
}

/// Value arrays: NULL with n > 0, NULL with n = 0, unknown value references (alone and beside a
/// valid one).
fn value_arrays(_fmu: &'static Fmu, roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
    let r = *roles;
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
    cases
}

/// The wrong type's accessor: the Integer, Boolean and String ones on Real variables, the Real ones
/// on an enumeration.
fn wrong_accessor(_fmu: &'static Fmu, roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
    let r = *roles;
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
    cases
}

/// Non-finite values for the input and the parameters; a huge finite one is a value like any other.
fn non_finite(_fmu: &'static Fmu, roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
    let r = *roles;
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
    cases
}

/// fmi2SetupExperiment with a bad tolerance, start or stop time.
fn setup_experiment(_fmu: &'static Fmu, _roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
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
    cases
}

/// Causality and variability: a fixed parameter or enumeration after initialization, an output, a
/// tunable parameter after initialization, a value below min, an enumeration value that is not an
/// item.
fn causality_and_variability(fmu: &'static Fmu, roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
    let r = *roles;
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
    cases
}

/// fmi2DoStep with bad arguments or in a state where it is not allowed, and the restart from a
/// stored FMU state after an error.
fn do_step(_fmu: &'static Fmu, _roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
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
                let good = Cell::reach(cell.fmu, CS, StepComplete).expect("a stepping instance");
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
    cases
}

/// Other pointer arguments: NULL categories, states, sizes and buffers.
fn pointers(_fmu: &'static Fmu, _roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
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
    cases
}

/// The status family: a NULL value pointer, and an unknown status kind.
fn status(_fmu: &'static Fmu, _roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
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
    cases
}

/// The optional capabilities a model does not provide, called with NULL arrays.
fn not_provided(fmu: &'static Fmu, _roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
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
    cases
}

/// fmi2SetDebugLogging with an undeclared category, and with every declared one.
fn log_categories(_fmu: &'static Fmu, _roles: &Roles) -> Vec<Case> {
    vec![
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
        case(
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
        ),
    ]
}

/// FMU states that are not this instance's: freed, another instance's, another model's.
fn strangers(_fmu: &'static Fmu, _roles: &Roles) -> Vec<Case> {
    stranger_cases(StepComplete)
}

/// Blobs that are not states of this model.
fn blobs(_fmu: &'static Fmu, _roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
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
                let other = other_model(&cell.fmu.model);
                Cell::reach(Fmu::load(other), CS, StepComplete).expect("another model").blob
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
    cases
}

/// fmi2Instantiate: NULL is returned, and the reason logged (when there is a logger).
fn instantiate(fmu: &'static Fmu, _roles: &Roles) -> Vec<Case> {
    let mut cases = Vec::new();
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
                    let other = other_model(&cell.fmu.model);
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

/// A part of the argument axis, and the number of cells it must have for a model with these
/// roles and variables.
type Axis = (&'static str, fn(&'static Fmu, &Roles) -> Vec<Case>, fn(&Fmu, &Roles) -> usize);

/// The argument axis, along the sub-axes of the module's doc. The expected counts come from
/// the roles the model has: 151 cells for every model, plus for a fixed Real parameter 4
/// (NaN/±Inf, after initialization), a tunable one 4 (likewise), a parameter with min = 0 one
/// (below it), an enumeration 6 (via the Real accessors 2, after initialization 1, not an
/// item 3).
const ARGUMENT_AXES: [Axis; 14] = [
    // Every function that takes a component but fmi2FreeInstance's relatives without one.
    ("NULL component", null_component, |_, _| {
        Api::NAMES.len() - ["fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate"].len()
    }),
    // vr NULL, value NULL, n = 0, unknown vr for each; two mixed requests.
    ("value arrays", value_arrays, |_, _| ARRAY_FUNCTIONS.len() * 4 + 2),
    ("wrong accessor", wrong_accessor, |_, r| 6 + 2 * count(r.enumeration)),
    // NaN, ±Inf per settable Real; the input at f64::MAX.
    ("non-finite", non_finite, |_, r| 3 * (1 + count(r.fixed) + count(r.tunable)) + 1),
    ("setupExperiment", setup_experiment, |_, _| 6),
    ("causality and variability", causality_and_variability, |fmu, r| {
        let min_zero = fmu.variables.iter().any(|v| v.causality == "parameter" && v.min == Some(0.0));
        1 + count(r.fixed) + count(r.tunable) + usize::from(min_zero) + 4 * count(r.enumeration)
    }),
    ("doStep", do_step, |_, _| 13),
    ("other pointers", pointers, |_, _| 13),
    // Value NULL and kind 99 for each status function.
    ("status", status, |_, _| 2 * state_axis::STATUS_FUNCTIONS),
    ("not provided", not_provided, |_, _| 3),
    ("log categories", log_categories, |_, _| 2),
    // Three kinds of stranger for each of the five state functions that take one.
    ("stranger states", strangers, |_, _| 3 * 5),
    ("bad blobs", blobs, |_, _| 5),
    ("fmi2Instantiate", instantiate, |_, _| 8),
];

fn count<T>(role: Option<T>) -> usize {
    usize::from(role.is_some())
}

/// Every cell of every model, run once per process: (cell count, failing cells against the
/// standard, failing cells in the wording), each as "model: cell: problems".
fn matrix() -> &'static (usize, Vec<String>, Vec<String>) {
    static RESULT: std::sync::OnceLock<(usize, Vec<String>, Vec<String>)> = std::sync::OnceLock::new();
    RESULT.get_or_init(|| {
        let (mut total, mut semantics, mut naming) = (0, Vec::new(), Vec::new());
        for model in models() {
            let fmu = Fmu::load(model);
            let roles = fmu.roles();
            let state = state_axis::state_axis(fmu, CS, &roles);
            state_axis::assert_every_function_has_a_row(model, Api::NAMES, &state);
            let expected_state = state_axis::expected_rows(CS) * Phase::CO_SIMULATION.len();
            assert_eq!(state.len(), expected_state, "{model}: state cells");
            let mut arguments = Vec::new();
            for (axis, make, expected) in ARGUMENT_AXES {
                let cases = make(fmu, &roles);
                assert_eq!(cases.len(), expected(fmu, &roles), "{model}: cells of the argument axis {axis}");
                arguments.extend(cases);
            }
            eprintln!("{model}: {} state cells + {} argument cells", state.len(), arguments.len());
            for cases in [&state, &arguments] {
                let (s, n) = cells::run_all(fmu, CS, cases);
                semantics.extend(s);
                naming.extend(n);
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
    assert!(*total > 0, "no cells");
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
