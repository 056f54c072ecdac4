//! Cost of FMI calls through the C ABI, beside the accuracy the plant reaches.
//!
//! `cargo run --release -p abi-tests --example bench`: the libraries of `$FMU_LIB_DIR` if set,
//! else target/release, brought up to date by cargo first (as the ABI tests find them).
//!
//! Accuracy is measured against the closed-form solution of the linear plant (C = 0, no
//! gravity) for a torque step from rest: with J = J_m + J_l and ω² = K(1/J_m + 1/J_l), the centre
//! angle φ = τ t²/(2J) and the deflection δ = τ/(J_m ω²)·(1 − cos ωt) give
//! θ_l = φ − (J_m/J)·δ and θ_m = φ + (J_l/J)·δ.
#![allow(clippy::disallowed_methods)] // inputs from std's sin, the same on one platform (clippy.toml)

use abi_tests::prelude::Fmu;
use abi_tests::timing::median_ns;

const TAU: f64 = 0.1;

fn exact(t: f64, jm: f64, jl: f64, k: f64) -> (f64, f64) {
    let j = jm + jl;
    let w2 = k * (1.0 / jm + 1.0 / jl);
    let phi = TAU * t * t / (2.0 * j);
    let delta = TAU / (jm * w2) * (1.0 - (w2.sqrt() * t).cos());
    (phi - jm / j * delta, phi + jl / j * delta)
}

/// How the plant steps: its `stepping` parameter (1: exact while linear, 2: DOP853).
#[derive(Clone, Copy, PartialEq)]
enum Stepping {
    Exact = 1,
    Dop853 = 2,
}

fn plant_step_cost(h: f64, tolerance: Option<f64>, stepping: Stepping) {
    let plant = Fmu::load("FlexibleJointPlant");
    let steps = (2.0 / h).round() as usize;
    let (vr_l, vr_m) = (plant.vr("theta_l"), plant.vr("theta_m"));
    let mut max_err = 0.0f64;
    let ns = median_ns(7, steps, || {
        let inst = plant.instantiate("bench");
        inst.ok(inst.set_integer(&[plant.vr("stepping")], &[stepping as i32]), "stepping");
        inst.initialize(tolerance, &[("tau_m", TAU)]);
        max_err = 0.0;
        for k in 0..steps {
            let t = k as f64 * h;
            assert_eq!(inst.do_step(t, h), 0);
            if k % 10 == 9 || k + 1 == steps {
                let y = inst.get_real(&[vr_l, vr_m]).unwrap();
                let (l, m) = exact(t + h, 0.00143, 0.00173, 10.658);
                max_err = max_err.max((y[0] - l).abs()).max((y[1] - m).abs());
            }
        }
    });
    let how = match (stepping, tolerance) {
        (Stepping::Exact, _) => "exact".to_string(),
        (Stepping::Dop853, None) => "DOP853 tol 1e-10".to_string(),
        (Stepping::Dop853, Some(t)) => format!("DOP853 tol {t:e}"),
    };
    println!("plant fmi2DoStep  h = {h:<6} {how:<18} {ns:8.0} ns/call   max angle error {max_err:.1e} rad over 2 s");
}

/// The plant with gravity (m_link = 0.5 kg: nonlinear, so DOP853), as the robust study's payloads
/// make it: ns per fmi2DoStep at h = 1 ms over a 2 s torque step.
fn plant_gravity_step_cost() {
    let plant = Fmu::load("FlexibleJointPlant");
    let ns = median_ns(7, 2000, || {
        let inst = plant.instantiate("bench");
        inst.initialize(None, &[("tau_m", TAU), ("m_link", 0.5)]);
        for k in 0..2000 {
            assert_eq!(inst.do_step(k as f64 * 1e-3, 1e-3), 0);
        }
    });
    println!("plant fmi2DoStep  h = 0.001  gravity (m_link 0.5), DOP853 tol 1e-10 {ns:8.0} ns/call");
}

fn controller_costs() {
    let ctrl = Fmu::load("FlexibleJointController");
    let inputs: Vec<u32> =
        ["theta_ref", "omega_ref", "theta_l", "omega_l", "omega_m"].iter().map(|n| ctrl.vr(n)).collect();
    let out = [ctrl.vr("tau_m")];
    let inst = ctrl.instantiate("bench");
    inst.initialize(None, &[]);
    let n = 200_000;
    let mut x = [1.0, 0.0, 0.0, 0.0, 0.0];
    let set = median_ns(5, n, || {
        for k in 0..n {
            x[2] = k as f64 * 1e-6;
            inst.set_real(&inputs, &x);
        }
    });
    let mut value = [0.0];
    let get = median_ns(5, n, || {
        for _ in 0..n {
            // SAFETY: a live instance, arrays of length 1.
            unsafe { (inst.api().fmi2GetReal)(inst.c, out.as_ptr(), 1, value.as_mut_ptr()) };
        }
    });
    let mut t = 0.0;
    let step = median_ns(5, n, || {
        for _ in 0..n {
            inst.do_step(t, 1e-3);
            t += 1e-3;
        }
    });
    println!("controller fmi2SetReal (5 inputs) {set:6.0} ns   fmi2GetReal (tau_m, after a set) {get:6.0} ns   fmi2DoStep {step:6.0} ns");
}

/// A closed-loop step as the project's master makes it, entirely in Rust through the C ABI:
/// the FMUs' share of a co-simulation step.
fn closed_loop_cost(stepping: Stepping) {
    let (plant, ctrl) = (Fmu::load("FlexibleJointPlant"), Fmu::load("FlexibleJointController"));
    let p_out: Vec<u32> = ["theta_l", "omega_l", "theta_m", "omega_m"].iter().map(|n| plant.vr(n)).collect();
    let c_in: Vec<u32> =
        ["theta_ref", "omega_ref", "theta_l", "omega_l", "omega_m"].iter().map(|n| ctrl.vr(n)).collect();
    let (c_out, p_in) = ([ctrl.vr("tau_m")], [plant.vr("tau_m")]);
    let h = 1e-3;
    let ns = median_ns(7, 2000, || {
        let (p, c) = (plant.instantiate("plant"), ctrl.instantiate("controller"));
        p.ok(p.set_integer(&[plant.vr("stepping")], &[stepping as i32]), "stepping");
        p.initialize(None, &[]);
        c.initialize(None, &[]);
        for k in 0..2000 {
            let t = k as f64 * h;
            let y = p.get_real(&p_out).unwrap();
            c.set_real(&c_in, &[1.0, 0.0, y[0], y[1], y[3]]);
            let u = c.get_real(&c_out).unwrap();
            p.set_real(&p_in, &u);
            p.do_step(t, h);
            c.do_step(t, h);
        }
    });
    let how = if stepping == Stepping::Exact { "exact plant steps" } else { "DOP853 plant steps" };
    println!(
        "closed loop (NDC, 1 rad step, {how}), all six calls of one 1 ms step: {ns:.0} ns; a 2 s run: {:.2} ms",
        ns * 2000.0 / 1e6
    );
}

/// Model Exchange of the plants: fmi2GetDerivatives and fmi2GetDirectionalDerivative (one
/// column over all derivatives) per call, through the C ABI, in Continuous-Time Mode at a
/// moving state (the arm's costs include the 2×2 Cholesky solves of M(q)⁻¹).
fn model_exchange_costs(model: &str, n: usize) {
    use fmu_framework::fmi2::ffi::*;
    type SetStates = unsafe extern "C" fn(fmi2Component, *const fmi2Real, usize) -> fmi2Status;
    type GetDerivatives = unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    type Mode = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
    type NewDiscrete = unsafe extern "C" fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status;
    let fmu = Fmu::load(model);
    // SAFETY: the FMU's own library (already loaded by `Fmu::load`); each symbol has the
    // signature of fmi2Functions.h (headers.rs proves it).
    let lib = unsafe { libloading::Library::new(&fmu.path) }.expect("the plant library");
    let (set_states, get_derivatives, enter_ct, new_discrete) = unsafe {
        (
            *lib.get::<SetStates>(b"fmi2SetContinuousStates").unwrap(),
            *lib.get::<GetDerivatives>(b"fmi2GetDerivatives").unwrap(),
            *lib.get::<Mode>(b"fmi2EnterContinuousTimeMode").unwrap(),
            *lib.get::<NewDiscrete>(b"fmi2NewDiscreteStates").unwrap(),
        )
    };
    let log = std::sync::Arc::new(abi_tests::prelude::Log::default());
    let c = fmu.instantiate_raw(&log, c"bench-me", fmi2ModelExchange, &fmu.guid, false);
    assert!(!c.is_null(), "{:?}", log.messages());
    let inst = abi_tests::prelude::Instance { fmu, c, log };
    inst.initialize(None, &[]);
    let nx = fmu.variables.iter().filter(|v| v.name.starts_with("der(")).count();
    let states: Vec<u32> = fmu
        .variables
        .iter()
        .filter(|v| v.name.starts_with("der("))
        .map(|v| fmu.vr(&v.name[4..v.name.len() - 1]))
        .collect();
    let derivatives: Vec<u32> = fmu.variables.iter().filter(|v| v.name.starts_with("der(")).map(|v| v.vr).collect();
    let x: Vec<f64> = (0..nx).map(|i| 0.1 + 0.2 * i as f64).collect();
    let mut dx = vec![0.0; nx];
    let mut info = fmi2EventInfo::default();
    // SAFETY (all calls below): a live ME instance; arrays of the lengths given.
    unsafe {
        assert_eq!(new_discrete(inst.c, &mut info), fmi2OK);
        assert_eq!(enter_ct(inst.c), fmi2OK);
        assert_eq!(set_states(inst.c, x.as_ptr(), nx), fmi2OK);
    }
    let deriv = median_ns(5, n, || {
        for _ in 0..n {
            unsafe { get_derivatives(inst.c, dx.as_mut_ptr(), nx) };
        }
    });
    let set_and_deriv = median_ns(5, n, || {
        for _ in 0..n {
            unsafe {
                set_states(inst.c, x.as_ptr(), nx);
                get_derivatives(inst.c, dx.as_mut_ptr(), nx)
            };
        }
    });
    let (seed, known) = ([1.0], [states[0]]);
    let directional = median_ns(5, n, || {
        for _ in 0..n {
            unsafe {
                (inst.api().fmi2GetDirectionalDerivative)(
                    inst.c,
                    derivatives.as_ptr(),
                    nx,
                    known.as_ptr(),
                    1,
                    seed.as_ptr(),
                    dx.as_mut_ptr(),
                )
            };
        }
    });
    println!(
        "{model} ME ({nx} states): fmi2GetDerivatives {deriv:5.0} ns   fmi2SetContinuousStates + fmi2GetDerivatives {set_and_deriv:5.0} ns   \
         fmi2GetDirectionalDerivative (one column, {nx} derivatives) {directional:5.0} ns"
    );
}

fn main() {
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("load average {}", load.split_whitespace().take(3).collect::<Vec<_>>().join(" "));
    for h in [1e-3, 1e-4, 1e-2] {
        plant_step_cost(h, None, Stepping::Exact);
        plant_step_cost(h, None, Stepping::Dop853);
    }
    for tol in [1e-12, 1e-8] {
        plant_step_cost(1e-3, Some(tol), Stepping::Dop853);
    }
    plant_gravity_step_cost();
    controller_costs();
    closed_loop_cost(Stepping::Exact);
    closed_loop_cost(Stepping::Dop853);
    for fmu in Fmu::model_exchange_models() {
        model_exchange_costs(&fmu.model, 200_000);
    }
}
