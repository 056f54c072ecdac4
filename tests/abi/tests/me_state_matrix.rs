//! The Model Exchange misuse matrix, for every FMU that serves Model Exchange (today the plants).
//!
//! 1. The state axis: every exported function (the common ones, the Co-Simulation ones and the
//!    Model Exchange ones) called with valid arguments in every state a Model Exchange instance
//!    can reach (instantiated, initialization mode, event mode, continuous-time mode,
//!    terminated, error; each reached by a real call sequence). The expected answer comes from
//!    FMI 2.0.4 §3.2.3 as transcribed independently in `abi_tests::standard`
//!    (`standard_allows_me`, `standard_may_set_me`); the rows are `abi_tests::state_axis`'s and
//!    the cells are run by `abi_tests::cells`, both shared with the Co-Simulation matrix:
//!    fmi2OK where allowed (and the state the standard's transition gives), else fmi2Error
//!    with a logStatusError message naming the function and the state (or the variable, or
//!    "Model Exchange" for a Co-Simulation function), the instance then in the error state and
//!    otherwise unchanged (read back from a serialized FMU state).
//! 2. The argument axis of the Model Exchange functions: NULL arrays with n > 0, wrong nx and
//!    nz, NaN/Inf states and time, NULL result pointers, unknown and illegal knowns and
//!    unknowns in fmi2GetDirectionalDerivative, NULL component.
//!
//! Disagreements between the standard's text and the framework are listed in
//! [`disagreements`]; the main test requires exactly those: any other failing cell fails it,
//! and so does a listed disagreement that no longer fails (the list cannot go stale).

#![allow(non_upper_case_globals)]

use std::ptr::{null, null_mut};

use abi_tests::cells::{self, call, case, Call, Case, Cell, Expect, Interface};
use abi_tests::state_axis;

use abi_tests::prelude::*;
use fmu_framework::fmi2::ffi::*;
use Phase::*;

// ---- the argument axis -------------------------------------------------------------------

const CONT: Phase = ContinuousTimeMode;

/// A refused call with bad arguments.
fn bad(function: &'static str, label: &str, words: &[&str], phase: Phase, f: Call) -> Case {
    case(function, phase, format!("{function} with {label}"), Expect::Error, f).words(words)
}

/// fmi2SetContinuousStates: x NULL, the wrong nx, non-finite states.
fn set_continuous_states() -> Vec<Case> {
    let mut cases = Vec::new();
    cases.push(bad(
        "fmi2SetContinuousStates",
        "x NULL, nx > 0",
        &["NULL"],
        CONT,
        call(|cell, c| unsafe { (cell.me().fmi2SetContinuousStates)(c, null(), cell.nx()) }),
    ));
    for (label, delta) in [("nx - 1", -1isize), ("nx + 1", 1), ("nx = 0", isize::MIN)] {
        cases.push(bad(
            "fmi2SetContinuousStates",
            label,
            &["elements"],
            CONT,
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
            CONT,
            call(move |cell, c| {
                let mut x = vec![0.01; cell.nx()];
                x[1] = value;
                unsafe { (cell.me().fmi2SetContinuousStates)(c, x.as_ptr(), x.len()) }
            }),
        ));
    }
    cases
}

/// The vector getters: a NULL array, the wrong nx.
fn vector_getters() -> Vec<Case> {
    let mut cases = Vec::new();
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
            CONT,
            call(move |cell, c| unsafe { get(cell.me())(c, null_mut(), cell.nx()) }),
        ));
        for (label, delta) in [("nx - 1", -1isize), ("nx + 1", 1)] {
            cases.push(bad(
                name,
                label,
                &["elements"],
                CONT,
                call(move |cell, c| {
                    let n = (cell.nx() as isize + delta) as usize;
                    let mut v = vec![0.0; n + 1];
                    unsafe { get(cell.me())(c, v.as_mut_ptr(), n) }
                }),
            ));
        }
    }
    cases
}

/// fmi2GetEventIndicators: the plants have nz = 0.
fn event_indicators() -> Vec<Case> {
    let mut cases = Vec::new();
    cases.push(bad(
        "fmi2GetEventIndicators",
        "NULL, nz = 1",
        &["NULL"],
        CONT,
        call(|cell, c| unsafe { (cell.me().fmi2GetEventIndicators)(c, null_mut(), 1) }),
    ));
    cases.push(bad(
        "fmi2GetEventIndicators",
        "nz = 1 (the FMU has 0)",
        &["elements"],
        CONT,
        call(|cell, c| unsafe { (cell.me().fmi2GetEventIndicators)(c, [0.0].as_mut_ptr(), 1) }),
    ));
    cases
}

/// fmi2SetTime: a non-finite time.
fn set_time() -> Vec<Case> {
    let mut cases = Vec::new();
    for (label, t) in [("NaN", f64::NAN), ("+Inf", f64::INFINITY), ("-Inf", f64::NEG_INFINITY)] {
        cases.push(bad(
            "fmi2SetTime",
            &format!("time {label}"),
            &["not finite"],
            CONT,
            call(move |cell, c| unsafe { (cell.me().fmi2SetTime)(c, t) }),
        ));
    }
    cases
}

/// NULL result pointers of fmi2NewDiscreteStates and fmi2CompletedIntegratorStep.
fn result_pointers() -> Vec<Case> {
    let mut cases = Vec::new();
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
        CONT,
        call(|cell, c| unsafe { (cell.me().fmi2CompletedIntegratorStep)(c, fmi2True, null_mut(), &mut 0) }),
    ));
    cases.push(bad(
        "fmi2CompletedIntegratorStep",
        "terminateSimulation NULL",
        &["terminateSimulation"],
        CONT,
        call(|cell, c| unsafe { (cell.me().fmi2CompletedIntegratorStep)(c, fmi2True, &mut 0, null_mut()) }),
    ));
    cases
}

/// fmi2GetDirectionalDerivative: unknown and illegal knowns and unknowns, a NaN seed, NULL arrays.
fn directional_derivative() -> Vec<Case> {
    let mut cases = Vec::new();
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
            CONT,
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
    cases
}

/// A NULL component for every Model Exchange function (valid arguments otherwise).
fn null_component() -> Vec<Case> {
    let mut cases = Vec::new();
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
        let label = format!("{function} with a NULL component");
        cases.push(case(function, CONT, label, Expect::Refused, f).words(&["NULL"]).with_null_component());
    }
    cases
}

/// The argument axis of the Model Exchange functions, with the number of cells of each part.
/// A part of the argument axis and the number of cells it must have.
type Axis = (&'static str, fn() -> Vec<Case>, usize);

const ARGUMENT_AXES: [Axis; 7] = [
    ("set continuous states", set_continuous_states, 7),
    ("vector getters", vector_getters, 3 * 3),
    ("event indicators", event_indicators, 2),
    ("set time", set_time, 3),
    ("result pointers", result_pointers, 1 + 2),
    ("directional derivative", directional_derivative, 11),
    ("null component", null_component, MeApi::NAMES.len()),
];

// ---- the matrix ----------------------------------------------------------------------------

const ME: Interface = Interface::ModelExchange;

/// Where the framework does not do what the text of FMI 2.0.4 §3.2.3 says: the cell labels of
/// a model, and why. Reported, not hidden: the main test requires exactly these, and prints
/// each one.
fn disagreements(roles: &Roles) -> Vec<(String, &'static str)> {
    vec![(format!("fmi2SetReal(input {} = 0.01) in Instantiated", roles.input.name), INPUT_BEFORE_INITIALIZATION)]
}

const INPUT_BEFORE_INITIALIZATION: &str = "footnote (1) of the table allows fmi2SetReal in instantiated only for variables with initial = exact or approx (an input has no initial; footnote (2) adds causality = input for initialization mode only); the framework accepts the input, as the CS transcription (standard_allows) and common importers (fmpy sets input start values before fmi2EnterInitializationMode) do";

/// The number of cells run, the failing ones as (model, cell label, problems), and the known
/// disagreements as (model, cell label, why).
type Matrix = (usize, Vec<(String, String, String)>, Vec<(String, String, &'static str)>);

fn matrix() -> &'static Matrix {
    static RESULT: std::sync::OnceLock<Matrix> = std::sync::OnceLock::new();
    RESULT.get_or_init(|| {
        let (mut total, mut failures, mut known) = (0, Vec::new(), Vec::new());
        let fmus = Fmu::model_exchange_models();
        assert!(!fmus.is_empty(), "no FMU under test serves Model Exchange");
        for fmu in fmus {
            let model = fmu.model.as_str();
            assert!(fmu.nx > 0, "{model} serves Model Exchange without continuous states");
            let roles = fmu.roles();
            let state = state_axis::state_axis(fmu, ME, &roles);
            state_axis::assert_every_function_has_a_row(model, Api::NAMES, &state);
            state_axis::assert_every_function_has_a_row(model, MeApi::NAMES, &state);
            let (rows, phases) = (state_axis::expected_rows(ME), Phase::MODEL_EXCHANGE.len());
            assert_eq!(state.len(), rows * phases, "{model}: state cells ({rows} rows x {phases} states)");
            let mut arguments = Vec::new();
            for (axis, make, expected) in ARGUMENT_AXES {
                let cases = make();
                assert_eq!(cases.len(), expected, "{model}: cells of the argument axis {axis}");
                arguments.extend(cases);
            }
            eprintln!("{model}: {} state cells + {} argument cells", state.len(), arguments.len());
            for c in state.iter().chain(&arguments) {
                let verdict = cells::run(fmu, ME, c);
                let problems = [verdict.semantics, verdict.naming].concat();
                if !problems.is_empty() {
                    failures.push((model.to_string(), c.label.clone(), problems.join("; ")));
                }
            }
            known.extend(disagreements(&roles).into_iter().map(|(label, why)| (model.to_string(), label, why)));
            total += state.len() + arguments.len();
        }
        (total, failures, known)
    })
}

#[test]
fn every_function_in_every_model_exchange_state_and_every_argument_misuse() {
    let (total, failures, known) = matrix();
    eprintln!(
        "ME misuse matrix: {total} cells, {} failing, {} of them known disagreements",
        failures.len(),
        known.len()
    );
    let is_known = |m: &str, l: &str| known.iter().any(|(km, kl, _)| km == m && kl == l);
    let unexpected: Vec<String> =
        failures.iter().filter(|(m, l, _)| !is_known(m, l)).map(|(m, l, p)| format!("{m}: {l}: {p}")).collect();
    assert!(unexpected.is_empty(), "{} of {total} cells failed:\n{}", unexpected.len(), unexpected.join("\n"));
    for (m, l, why) in known {
        assert!(
            failures.iter().any(|(fm, fl, _)| fm == m && fl == l),
            "{m}: {l} ({why}) now agrees with the standard: drop it from disagreements()"
        );
        eprintln!("disagreement with FMI 2.0.4 §3.2.3: {m}: {l}: {why}");
    }
}
