//! The plant's exact steps (fmu_framework::lti) through the C ABI: against the forced DOP853
//! path, across changes of a tunable parameter that keep the plant linear or make it nonlinear,
//! and across FMU states taken at other parameters.

use abi_tests::prelude::*;

/// An initialized plant instance with `stepping` (1: exact while linear, 2: DOP853) and the
/// default experiment.
fn plant(stepping: i32) -> Instance {
    let fmu = Fmu::load(PLANT);
    let inst = fmu.instantiate("exact steps");
    inst.ok(inst.set_integer(&[fmu.vr("stepping")], &[stepping]), "fmi2SetInteger(stepping)");
    inst.initialize(None, &[]);
    inst
}

fn angles(run: &[(f64, Vec<f64>)], fmu: &Fmu) -> Vec<[f64; 2]> {
    let outputs = fmu.outputs();
    let at = |name: &str| outputs.iter().position(|&vr| vr == fmu.vr(name)).expect("an output");
    let (l, m) = (at("theta_l"), at("theta_m"));
    run.iter().map(|(_, y)| [y[l], y[m]]).collect()
}

fn largest_difference(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    a.iter().zip(b).flat_map(|(p, q)| [(p[0] - q[0]).abs(), (p[1] - q[1]).abs()]).fold(0.0, f64::max)
}

/// Runs `n` driven steps from step `k0`, then sets the tunable parameter `name` to `value` and
/// runs `n` more: the angles of all of them.
fn run_with_change(inst: &Instance, name: &str, value: f64, n: usize) -> Vec<[f64; 2]> {
    let mut run = inst.run_driven(0, n);
    inst.ok(inst.set(name, value), &format!("fmi2SetReal({name})"));
    run.extend(inst.run_driven(n, n));
    angles(&run, inst.fmu)
}

#[test]
fn exact_steps_agree_with_dop853_to_2e_11_rad() {
    let (exact, dop853) = (plant(1), plant(2));
    let fmu = exact.fmu;
    let a = angles(&exact.run_driven(0, 2000), fmu);
    let b = angles(&dop853.run_driven(0, 2000), fmu);
    let d = largest_difference(&a, &b);
    eprintln!("driven plant, 2 s at 1 ms: exact and DOP853 within {d:.2e} rad");
    assert!(d <= 2e-11, "exact and DOP853 steps differ by {d:e} rad");
    assert!(d > 0.0, "the two paths are distinct computations");
}

/// A new damping C recomputes Φ and Γ (a stale pair would drift far from DOP853 at the new C);
/// a link mass makes the plant nonlinear, and back to 0 linear again.
#[test]
fn parameter_changes_switch_and_recompute_the_exact_step() {
    for (name, value) in [("C", 0.02), ("m_link", 0.3)] {
        let (exact, dop853) = (plant(1), plant(2));
        let a = run_with_change(&exact, name, value, 700);
        let b = run_with_change(&dop853, name, value, 700);
        let d = largest_difference(&a, &b);
        eprintln!("{name} = {value} after 0.7 s: exact and DOP853 within {d:.2e} rad");
        assert!(d <= 2e-11, "after {name} = {value}: {d:e} rad");
        // And back: the exact step again at the original parameters.
        let a = run_with_change(&exact, name, 0.0, 300);
        let b = run_with_change(&dop853, name, 0.0, 300);
        let d = largest_difference(&a, &b);
        assert!(d <= 5e-11, "after {name} back to 0: {d:e} rad");
    }
}

/// An FMU state taken at other parameters than the instance has now steps as it did where it
/// was taken: the same bits as the instance that took it, although the instance's cached Φ and
/// Γ are for other parameters.
#[test]
fn a_state_from_other_parameters_steps_with_its_own() {
    let taker = plant(1);
    taker.run_driven(0, 100);
    let mut state = taker.get_state();
    let blob = taker.serialize(state).expect("fmi2SerializeFMUstate");
    let expected = taker.run_driven(100, 200);
    // On the instance that took it, after its C changed (and its cache with it).
    taker.ok(taker.set("C", 0.05), "fmi2SetReal(C)");
    taker.run_driven(300, 50);
    taker.ok(taker.set_state(state), "fmi2SetFMUstate");
    assert_bit_identical(&taker.run_driven(100, 200), &expected, "a state from C = 0 set back after C = 0.05");
    taker.free_state(&mut state);
    // On another instance, stepped at other parameters, through the serialized state.
    let other = plant(1);
    other.ok(other.set("C", 0.05), "fmi2SetReal(C)");
    other.run_driven(0, 50);
    let (status, mut copy) = other.deserialize(&blob);
    other.ok(status, "fmi2DeSerializeFMUstate");
    other.ok(other.set_state(copy), "fmi2SetFMUstate");
    assert_bit_identical(&other.run_driven(100, 200), &expected, "a state from C = 0 on an instance at C = 0.05");
    other.free_state(&mut copy);
}
