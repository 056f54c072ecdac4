//! Cost of the FMI 3.0 calls beside the FMI 2.0 ones, through the C ABI of the same library.
//!
//! `cargo run --release -p abi-tests --example fmi3_bench`: the libraries of `$FMU_LIB_DIR` if
//! set, else target/release, brought up to date by cargo first (as the ABI tests and the `bench`
//! example find them). Also the cost of a family's forwarding (FlexibleJointArmN against
//! FlexibleJointArm3, which it runs inside).

use abi_tests::fmi3::{Fmu3, Instance, OK};
use abi_tests::prelude::Fmu;
use abi_tests::timing::median_ns;

fn running(fmu: &Fmu3) -> Instance<'_> {
    let i = Instance::co_simulation(fmu);
    assert_eq!(i.enter_initialization_mode(), OK);
    // SAFETY: header-typed call on a live instance.
    assert_eq!(unsafe { fmu.lib.fmi3ExitInitializationMode(i.c) }, OK);
    i
}

fn plant_step(h: f64) {
    let steps = (2.0 / h).round() as usize;
    let two = Fmu::load("FlexibleJointPlant");
    let three = Fmu3::open("FlexibleJointPlant", &two.path);
    let ns2 = median_ns(7, steps, || {
        let inst = two.instantiate("bench");
        inst.initialize(None, &[("tau_m", 0.1)]);
        for k in 0..steps {
            assert_eq!(inst.do_step(k as f64 * h, h), 0);
        }
    });
    let tau = three.vr("tau_m");
    let ns3 = median_ns(7, steps, || {
        let i = Instance::co_simulation(&three);
        let (mut b, mut last) = (false, 0.0);
        // SAFETY: header-typed calls on a live instance with valid pointers.
        unsafe {
            assert_eq!(three.lib.fmi3SetFloat64(i.c, &tau, 1, &0.1, 1), OK);
            assert_eq!(i.enter_initialization_mode(), OK);
            assert_eq!(three.lib.fmi3ExitInitializationMode(i.c), OK);
            for k in 0..steps {
                let status = three.lib.fmi3DoStep(i.c, k as f64 * h, h, false, &mut b, &mut b, &mut b, &mut last);
                assert_eq!(status, OK);
            }
        }
    });
    println!("plant doStep h = {h:<6}  fmi2DoStep {ns2:8.0} ns   fmi3DoStep {ns3:8.0} ns");
}

fn controller_calls() {
    let two = Fmu::load("FlexibleJointController");
    let three = Fmu3::open("FlexibleJointController", &two.path);
    let names = ["theta_ref", "omega_ref", "theta_l", "omega_l", "omega_m"];
    let n = 200_000;
    let mut x = [1.0, 0.0, 0.0, 0.0, 0.0];
    let (inputs2, out2): (Vec<u32>, [u32; 1]) = (names.iter().map(|v| two.vr(v)).collect(), [two.vr("tau_m")]);
    let (inputs3, out3): (Vec<u32>, [u32; 1]) = (names.iter().map(|v| three.vr(v)).collect(), [three.vr("tau_m")]);
    let inst = two.instantiate("bench");
    inst.initialize(None, &[]);
    let i = running(&three);
    let mut value = [0.0];
    // Both editions through the raw C calls (no harness helper in the timed loop).
    let set2 = median_ns(5, n, || {
        for k in 0..n {
            x[2] = k as f64 * 1e-6;
            // SAFETY: a live instance, arrays of length 5.
            unsafe { (inst.api().fmi2SetReal)(inst.c, inputs2.as_ptr(), 5, x.as_ptr()) };
        }
    });
    // SAFETY (both loops below): header-typed calls on live instances, arrays as long as stated.
    let set3 = median_ns(5, n, || {
        for k in 0..n {
            x[2] = k as f64 * 1e-6;
            unsafe { three.lib.fmi3SetFloat64(i.c, inputs3.as_ptr(), 5, x.as_ptr(), 5) };
        }
    });
    let get2 = median_ns(5, n, || {
        for _ in 0..n {
            // SAFETY: a live instance, arrays of length 1.
            unsafe { (inst.api().fmi2GetReal)(inst.c, out2.as_ptr(), 1, value.as_mut_ptr()) };
        }
    });
    let get3 = median_ns(5, n, || {
        for _ in 0..n {
            // SAFETY: a live instance, arrays of length 1.
            unsafe { three.lib.fmi3GetFloat64(i.c, out3.as_ptr(), 1, value.as_mut_ptr(), 1) };
        }
    });
    let (mut t2, mut t3, mut b, mut last) = (0.0, 0.0, false, 0.0);
    let step2 = median_ns(5, n, || {
        for _ in 0..n {
            inst.do_step(t2, 1e-3);
            t2 += 1e-3;
        }
    });
    let step3 = median_ns(5, n, || {
        for _ in 0..n {
            // SAFETY: a live instance with valid output pointers.
            unsafe { three.lib.fmi3DoStep(i.c, t3, 1e-3, false, &mut b, &mut b, &mut b, &mut last) };
            t3 += 1e-3;
        }
    });
    println!("controller set 5 inputs   fmi2SetReal {set2:6.0} ns   fmi3SetFloat64 {set3:6.0} ns");
    println!("controller get tau_m      fmi2GetReal {get2:6.0} ns   fmi3GetFloat64 {get3:6.0} ns");
    println!("controller doStep 1 ms    fmi2DoStep  {step2:6.0} ns   fmi3DoStep     {step3:6.0} ns");
}

/// The family's forwarding: FlexibleJointArmN at its default n = 3 against FlexibleJointArm3
/// (the edition it forwards to), and the controllers alike, one 2 s loop of 1 ms steps each:
/// the plant's inputs set, a step, its outputs read; the controller's six input arrays set and
/// its torques read.
fn family_overhead() {
    let steps = 2000;
    for (family, edition) in
        [("FlexibleJointArmN", "FlexibleJointArm3"), ("FlexibleJointArmNController", "FlexibleJointArm3Controller")]
    {
        let mut row = Vec::new();
        for model in [edition, family] {
            let fmu = Fmu3::load(model);
            let inputs: Vec<u32> = fmu.with("input", "Float64").iter().map(|v| v.vr).collect();
            let outputs: Vec<u32> = fmu.with("output", "Float64").iter().map(|v| v.vr).collect();
            let (n_in, n_out) = (fmu.values(&inputs), fmu.values(&outputs));
            let u: Vec<f64> = (0..n_in).map(|j| 0.01 * j as f64).collect();
            let mut y = vec![0.0; n_out];
            let ns = median_ns(9, steps, || {
                let i = running(&fmu);
                let (mut b, mut last) = (false, 0.0);
                // SAFETY: header-typed calls on a live instance, arrays as long as stated.
                unsafe {
                    for k in 0..steps {
                        let lib = &fmu.lib;
                        assert_eq!(lib.fmi3SetFloat64(i.c, inputs.as_ptr(), inputs.len(), u.as_ptr(), n_in), OK);
                        let status =
                            lib.fmi3DoStep(i.c, k as f64 * 1e-3, 1e-3, false, &mut b, &mut b, &mut b, &mut last);
                        assert_eq!(status, OK);
                        assert_eq!(lib.fmi3GetFloat64(i.c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr(), n_out), OK);
                    }
                }
            });
            row.push(ns);
        }
        let (e, f) = (row[0], row[1]);
        println!(
            "set + doStep + get, 1 ms  {edition} {e:7.0} ns   {family} (n = 3) {f:7.0} ns   (+{:.0} ns, {:.2}x)",
            f - e,
            f / e
        );
    }
}

fn main() {
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("load average {}", load.split_whitespace().take(3).collect::<Vec<_>>().join(" "));
    for h in [1e-4, 1e-3, 1e-2] {
        plant_step(h);
    }
    controller_calls();
    family_overhead();
}
