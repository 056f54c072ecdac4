//! The whole life cycle of `FlexibleJointPlant`, driven through the C ABI as an importer does.
#![allow(clippy::disallowed_methods)] // inputs from std's sin, the same on one platform (clippy.toml)

use std::ffi::CStr;
use std::sync::Arc;

use abi_tests::prelude::*;
use fmu_framework::fmi2::ffi::*;

fn plant() -> &'static Fmu {
    Fmu::load(PLANT)
}

/// A configuration that exercises every term of the model: damping, gravity, a twisted and
/// moving initial state.
const CONFIG: &[(&str, f64)] =
    &[("C", 0.002), ("m_link", 0.3), ("theta_l_start", 0.2), ("theta_m_start", 0.25), ("omega_m_start", -1.0)];

fn torque(t: f64) -> f64 {
    0.05 * (2.0 * std::f64::consts::PI * 3.0 * t).sin()
}

/// Position of an output in `Instance::outputs()`.
fn column(name: &str) -> usize {
    plant().outputs().iter().position(|&vr| vr == plant().vr(name)).unwrap_or_else(|| panic!("{name} is no output"))
}

/// Initialises with CONFIG, then 500 steps of 1 ms with a sinusoidal motor torque set at each
/// communication point; returns (t, outputs) from t = 0 on.
fn life_cycle(inst: &Instance) -> Vec<(f64, Vec<f64>)> {
    inst.initialize(DEFAULT_TOLERANCE, CONFIG);
    let mut rows = vec![(0.0, inst.outputs())];
    let (mut t, h) = (0.0, 1e-3);
    for _ in 0..500 {
        inst.ok(inst.set("tau_m", torque(t)), "fmi2SetReal(tau_m)");
        inst.ok(inst.do_step(t, h), "fmi2DoStep");
        t += h;
        rows.push((t, inst.outputs()));
    }
    rows
}

#[test]
fn model_description_is_the_documented_interface() {
    let fmu = plant();
    let committed =
        std::fs::read_to_string(registered(PLANT).model_description()).expect("committed model description");
    assert!(fmu.xml == committed, "the binary exports a model description that differs from the committed file");
    assert!(fmu.guid.starts_with('{') && fmu.guid.ends_with('}') && fmu.guid.len() == 38, "GUID {}", fmu.guid);
    let names = |causality| fmu.with_causality(causality).iter().map(|v| v.name.clone()).collect::<Vec<_>>();
    assert_eq!(names("input"), ["tau_m", "tau_l"]);
    assert_eq!(names("output"), ["theta_l", "omega_l", "theta_m", "omega_m", "tau_s"]);
    for p in [
        "J_m",
        "J_l",
        "K",
        "C",
        "m_link",
        "d_link",
        "g",
        "theta_l_start",
        "omega_l_start",
        "theta_m_start",
        "omega_m_start",
    ] {
        assert_eq!(fmu.variable(p).causality, "parameter", "{p}");
    }
    assert_eq!(fmu.log_categories, ["logStatusError", "logStatusWarning", "logCalls", "logAll"]);
}

#[test]
fn instance_name_is_copied_and_environment_is_passed_back() {
    let fmu = plant();
    let log = Arc::new(Log::default());
    let mut name = b"plant #1\0".to_vec();
    let c = fmu.instantiate_raw(&log, CStr::from_bytes_with_nul(&name).unwrap(), fmi2CoSimulation, &fmu.guid, true);
    assert!(!c.is_null(), "{:?}", log.messages());
    let inst = Instance { fmu, c, log: log.clone() };
    let ours = name.as_ptr() as usize;
    // The importer may reuse its buffer right after fmi2Instantiate returns.
    name[..8].copy_from_slice(b"XXXXXXXX");
    inst.ok(inst.setup_experiment(None, 0.0, None), "fmi2SetupExperiment"); // logged: logCalls
    assert_eq!(inst.set_real(&[4242], &[1.0]), fmi2Error); // logged: logStatusError

    let records = log.records();
    assert!(records.iter().any(|r| r.category == "logCalls" && r.message.contains("fmi2Instantiate")), "{records:?}");
    assert!(
        records.iter().any(|r| r.category == "logCalls" && r.message.contains("fmi2SetupExperiment")),
        "{records:?}"
    );
    assert!(records.iter().any(|r| r.category == "logStatusError" && r.message.contains("4242")), "{records:?}");
    for r in &records {
        assert_eq!(r.environment, log.environment(), "componentEnvironment is passed back unchanged");
        assert_eq!(r.instance_name, "plant #1", "the instance name is the one given at fmi2Instantiate");
        assert_ne!(r.instance_name_ptr, ours, "the FMU must keep its own copy of the instance name");
        assert!(fmu.log_categories.contains(&r.category), "undeclared category {}", r.category);
        let expected = if r.category == "logStatusError" { fmi2Error } else { fmi2OK };
        assert_eq!(r.status, expected, "{r:?}");
    }
}

#[test]
fn full_life_cycle_then_reset_and_again_gives_identical_results() {
    let fmu = plant();
    let inst = fmu.instantiate("life cycle");
    let first = life_cycle(&inst);

    // Initial outputs are the start values; the shaft torque is K·Δθ + C·Δω throughout.
    let y0 = &first[0].1;
    let (tl, wl, tm, wm, ts) =
        (column("theta_l"), column("omega_l"), column("theta_m"), column("omega_m"), column("tau_s"));
    assert_eq!([y0[tl], y0[wl], y0[tm], y0[wm]], [0.2, 0.0, 0.25, -1.0]);
    let (k, c) = (10.658, 0.002);
    for (t, y) in &first {
        let shaft = k * (y[tm] - y[tl]) + c * (y[wm] - y[wl]);
        assert!((y[ts] - shaft).abs() <= 1e-12 * shaft.abs().max(1.0), "t = {t}: tau_s {} vs {shaft}", y[ts]);
        assert!(y.iter().all(|v| v.is_finite()));
    }
    assert!(first.windows(2).any(|w| w[0].1 != w[1].1), "the state must move");

    assert_eq!(inst.time(), Ok(first.last().unwrap().0));
    inst.ok(inst.terminate(), "fmi2Terminate");
    assert_eq!(inst.outputs(), first.last().unwrap().1, "outputs stay readable after fmi2Terminate");
    let mut terminated = fmi2True;
    let status = unsafe { (fmu.api.fmi2GetBooleanStatus)(inst.c, fmi2Terminated, &mut terminated) };
    assert_eq!((status, terminated), (fmi2OK, fmi2False), "the FMU never asks to terminate");

    inst.ok(inst.reset(), "fmi2Reset");
    // After fmi2Reset every variable has its start value again.
    inst.ok(inst.setup_experiment(None, 0.0, None), "fmi2SetupExperiment");
    inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
    assert_eq!(inst.get("C"), 0.0);
    assert_eq!(inst.get("theta_l_start"), 0.0);
    inst.ok(inst.reset(), "fmi2Reset");

    let second = life_cycle(&inst);
    assert_bit_identical(&first, &second, "run after fmi2Reset");
    inst.ok(inst.terminate(), "fmi2Terminate");
    assert!(inst.log.errors().is_empty(), "{:?}", inst.log.errors());
    inst.free();
}

#[test]
fn start_time_and_initial_outputs_follow_the_experiment_and_parameters() {
    let inst = plant().instantiate("start time");
    inst.ok(inst.setup_experiment(Some(1e-8), 10.0, Some(11.0)), "fmi2SetupExperiment");
    inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
    // In initialization mode the outputs are calculated from the parameters as they are set.
    assert_eq!(inst.get("theta_l"), 0.0);
    inst.ok(inst.set("theta_l_start", 0.3), "fmi2SetReal");
    inst.ok(inst.set("theta_m_start", 0.4), "fmi2SetReal");
    assert_eq!(inst.get("theta_l"), 0.3);
    assert!((inst.get("tau_s") - 10.658 * 0.1).abs() < 1e-12, "tau_s = K·(θm − θl) in initialization mode");
    inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
    assert_eq!(inst.time(), Ok(10.0));
    assert_eq!(inst.do_step(0.0, 1e-3), fmi2Error, "the first communication point is the start time");
    let inst = plant().instantiate("start time");
    inst.ok(inst.setup_experiment(Some(1e-8), 10.0, Some(11.0)), "fmi2SetupExperiment");
    inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
    inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
    let rows = inst.run([1e-3; 10]);
    assert_eq!(inst.time(), Ok(rows.last().unwrap().0));
    assert!((rows.last().unwrap().0 - 10.01).abs() < 1e-12);
}

/// Runs CONFIG with constant inputs and the given step sizes.
fn constant_input_run(steps: &[f64]) -> Vec<(f64, Vec<f64>)> {
    let inst = plant().instantiate("step sizes");
    inst.initialize(DEFAULT_TOLERANCE, &[CONFIG, &[("tau_m", 0.02), ("tau_l", 0.01)]].concat());
    inst.run(steps.iter().copied())
}

#[test]
fn changing_step_sizes_give_the_same_trajectory() {
    let uniform = constant_input_run(&[1e-3; 600]);
    let cycle = [[1e-4; 10].as_slice(), &[3e-3, 1e-3]].concat(); // 5 ms per cycle
    let variable = constant_input_run(&cycle.repeat(120));
    let (tl, tm, wl, wm) = (column("theta_l"), column("theta_m"), column("omega_l"), column("omega_m"));
    let mut common_points = 0;
    for (t, y) in &variable {
        let Some((_, u)) = uniform.iter().find(|(tu, _)| (tu - t).abs() < 1e-12) else { continue };
        common_points += 1;
        for (i, bound) in [(tl, 1e-9), (tm, 1e-9), (wl, 1e-7), (wm, 1e-7)] {
            assert!((y[i] - u[i]).abs() <= bound, "t = {t}: output {i} {} vs {} (uniform)", y[i], u[i]);
        }
    }
    assert!(common_points >= 240, "only {common_points} common time points");
    let moved = (uniform.last().unwrap().1[tl] - 0.2).abs();
    assert!(moved > 1e-2, "the link must move for the comparison to mean anything ({moved} rad)");
}

#[test]
fn two_instances_do_not_share_state() {
    let fmu = plant();
    type Setup = (&'static str, &'static [(&'static str, f64)], f64);
    let setups: [Setup; 2] = [("A", CONFIG, 0.05), ("B", &[("K", 5.0), ("theta_m_start", -0.1)], -0.03)];
    let start = |(name, values, tau): Setup| {
        let inst = fmu.instantiate(name);
        inst.initialize(DEFAULT_TOLERANCE, values);
        inst.ok(inst.set("tau_m", tau), "fmi2SetReal(tau_m)");
        inst
    };
    let solo = setups.map(|s| start(s).run([1e-3; 400]));
    assert_ne!(solo[0], solo[1]);

    let [a, b] = setups.map(start);
    assert_ne!(a.c, b.c);
    let (mut got_a, mut got_b) = (Vec::new(), Vec::new());
    for k in 0..300 {
        got_a.extend(a.run([1e-3]));
        got_b.extend(b.run([1e-3]));
        if k == 150 {
            // A third instance fails and is freed meanwhile: A and B do not notice.
            let c = start(setups[0]);
            assert_eq!(c.do_step(-1.0, 1e-3), fmi2Error);
            assert_eq!(c.do_step(0.0, 1e-3), fmi2Error, "C is in the error state");
        }
    }
    assert_bit_identical(&got_a, &solo[0][..300], "A next to B");
    assert_bit_identical(&got_b, &solo[1][..300], "B next to A");
    drop(a);
    assert_bit_identical(&b.run([1e-3; 100]), &solo[1][300..], "B after A was freed");
    assert!(b.log.errors().is_empty(), "B saw another instance's error: {:?}", b.log.errors());
}

#[test]
fn instances_in_parallel_threads_do_not_share_state() {
    let run = |tau: f64| {
        let inst = plant().instantiate(&format!("thread {tau}"));
        inst.initialize(DEFAULT_TOLERANCE, CONFIG);
        inst.ok(inst.set("tau_m", tau), "fmi2SetReal(tau_m)");
        inst.run([1e-3; 300])
    };
    let torques = [0.0, 0.02, -0.04, 0.06];
    let sequential: Vec<_> = torques.iter().map(|&tau| run(tau)).collect();
    let parallel: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = torques.iter().map(|&tau| s.spawn(move || run(tau))).collect();
        handles.into_iter().map(|h| h.join().expect("thread")).collect()
    });
    for (k, (p, q)) in parallel.iter().zip(&sequential).enumerate() {
        assert_bit_identical(p, q, &format!("thread {k}"));
    }
}
