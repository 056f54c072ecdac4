//! Instances share nothing: 8 closed loops on 8 threads at once give results bit-identical to
//! the same loops run one after the other, and instances whose calls are interleaved (in one
//! thread, or in lockstep on two) give each the results it gives alone, whatever happens to the
//! other (FMU states taken and restored, errors, resets, another instance freed).

use std::sync::Barrier;

use abi_tests::prelude::*;
use fmu_framework::fmi2::ffi::*;

const LOOPS: usize = 8;

#[test]
fn eight_loops_on_eight_threads_are_bit_identical_to_serial_runs() {
    let pairs = closed_loops();
    assert!(!pairs.is_empty(), "no plant with a partner controller is registered");
    for pair in pairs {
        let steps = 400;
        let serial: Vec<Rows> = (0..LOOPS).map(|k| closed_loop(pair, k, steps, None)).collect();
        let barrier = Barrier::new(LOOPS);
        let parallel: Vec<Rows> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..LOOPS)
                .map(|k| {
                    s.spawn({
                        let barrier = &barrier;
                        move || closed_loop(pair, k, steps, Some(barrier))
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().expect("a loop thread")).collect()
        });
        for (k, (p, s)) in parallel.iter().zip(&serial).enumerate() {
            assert_bit_identical(p, s, &format!("{pair:?}, loop {k} on its own thread"));
        }
        // The loops differ, so that a mix-up between instances would show.
        assert!(serial.windows(2).all(|w| w[0] != w[1]), "{pair:?}: two loops gave the same trajectory");
    }
}

/// `n` steps of one instance of `model` alone, driven from input index `k0` on.
fn alone(model: &str, k0: usize, n: usize) -> Rows {
    let inst = Fmu::load(model).instantiate("alone");
    inst.initialize(DEFAULT_TOLERANCE, &[]);
    inst.run_driven(k0, n)
}

/// B's disturbances, none of which may reach A: an excursion with other inputs undone by an
/// FMU state (so B's own trajectory is unchanged too), and a third instance that fails, is reset
/// and freed.
fn disturb(b: &Instance, j: usize) {
    if j % 25 == 0 {
        let mut state = b.get_state();
        b.run_driven(5000 + j, 3);
        b.ok(b.set_state(state), "fmi2SetFMUstate");
        b.ok(b.free_state(&mut state), "fmi2FreeFMUstate");
    }
    if j % 40 == 0 {
        let c = b.fmu.instantiate("third");
        c.initialize(DEFAULT_TOLERANCE, &[]);
        assert_eq!(c.do_step(0.0, -1.0), fmi2Error);
        assert_eq!(c.do_step(0.0, 1e-3), fmi2Error, "the third instance is in the error state");
        c.ok(c.reset(), "fmi2Reset");
    }
}

#[test]
fn interleaved_instances_never_share_state() {
    let n = 150;
    for model in models() {
        let (solo_a, solo_b) = (alone(model, 0, n), alone(model, 1000, n));
        assert_ne!(solo_a, solo_b, "{model}: A and B must differ for the test to mean anything");
        let fmu = Fmu::load(model);
        let (a, b) = (fmu.instantiate("A"), fmu.instantiate("B"));
        a.initialize(DEFAULT_TOLERANCE, &[]);
        b.initialize(DEFAULT_TOLERANCE, &[]);
        let (mut got_a, mut got_b) = (Vec::new(), Vec::new());
        for j in 0..n {
            got_a.extend(a.run_driven(j, 1));
            disturb(&b, j);
            got_b.extend(b.run_driven(1000 + j, 1));
        }
        assert_bit_identical(&got_a, &solo_a, &format!("{model}: A next to B"));
        assert_bit_identical(&got_b, &solo_b, &format!("{model}: B next to A"));
        assert!(a.log.errors().is_empty(), "{model}: A saw another instance's error: {:?}", a.log.errors());
    }
}

/// An instance may be used from any thread, one call at a time (FMI 2.0 §2.1.3: calls on one
/// instance are not concurrent): A and B of every model step in lockstep on two threads.
#[test]
fn instances_on_two_threads_in_lockstep_never_share_state() {
    let n = 150;
    for model in models() {
        let solo = [alone(model, 0, n), alone(model, 1000, n)];
        let barrier = Barrier::new(2);
        let together: Vec<Rows> = std::thread::scope(|s| {
            let handles: Vec<_> = [0, 1000]
                .into_iter()
                .map(|k0| {
                    let barrier = &barrier;
                    s.spawn(move || {
                        let inst = Fmu::load(model).instantiate(&format!("from {k0}"));
                        inst.initialize(DEFAULT_TOLERANCE, &[]);
                        (0..n)
                            .flat_map(|j| {
                                barrier.wait();
                                if k0 != 0 {
                                    disturb(&inst, j);
                                }
                                inst.run_driven(k0 + j, 1)
                            })
                            .collect()
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().expect("a thread")).collect()
        });
        for (k, (t, s)) in together.iter().zip(&solo).enumerate() {
            assert_bit_identical(t, s, &format!("{model}: instance {k} in lockstep with the other"));
        }
    }
}

/// Model Exchange: an explicit fixed-step RK4 loop over fmi2SetTime / fmi2SetContinuousStates /
/// fmi2GetDerivatives (`Instance::rk4`) of each plant, 8 at once on 8 threads, gives rows
/// bit-identical to the same loops run one after the other.
#[test]
fn eight_model_exchange_rk4_loops_on_eight_threads_are_bit_identical_to_serial_runs() {
    let steps = 300;
    for fmu in Fmu::model_exchange_models() {
        let model = fmu.model.as_str();
        let run = |k: usize, start: Option<&Barrier>| {
            let inst = Fmu::load(model).instantiate_me(&format!("ME loop {k}"));
            inst.initialize_me(&[]);
            if let Some(barrier) = start {
                barrier.wait();
            }
            let rows = inst.rk4(0.0, inst.fmu.step_size, 100 * k, steps);
            assert!(inst.log.errors().is_empty(), "{model} ME loop {k}: {:?}", inst.log.errors());
            assert!(rows.iter().all(|(_, y)| y.iter().all(|v| v.is_finite())), "{model} ME loop {k} diverged");
            rows
        };
        let serial: Vec<Rows> = (0..LOOPS).map(|k| run(k, None)).collect();
        let barrier = Barrier::new(LOOPS);
        let parallel: Vec<Rows> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..LOOPS)
                .map(|k| {
                    s.spawn({
                        let (barrier, run) = (&barrier, &run);
                        move || run(k, Some(barrier))
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().expect("an ME loop thread")).collect()
        });
        for (k, (p, s)) in parallel.iter().zip(&serial).enumerate() {
            assert_bit_identical(p, s, &format!("{model} ME, loop {k} on its own thread"));
        }
        assert!(serial.windows(2).all(|w| w[0] != w[1]), "{model}: two ME loops gave the same trajectory");
        eprintln!("{model}: {LOOPS} ME RK4 loops of {steps} steps, parallel = serial to the bit");
    }
}
