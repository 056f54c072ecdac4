//! A shadow-model fuzzer for the FMI 3.0 editions: random sequences of FMI 3.0 calls, valid or
//! with one bad argument, on an instance of each FMU in each interface it offers. A shadow of
//! the standard's state machine (`abi_tests::fmi3::standard_allows`, independent of the
//! framework's table) predicts each status and the state it leaves; every refusal must log a
//! message naming the function; the state the FMU reports (in its FMU state) must be the
//! shadow's; every value read must be finite. Deterministic seeds: a failure names its seed.

use abi_tests::fmi3::State::{self, *};
use abi_tests::fmi3::{call, provided, standard_allows, sys, Fmu3, Instance, ERROR, FUNCTIONS, OK};
use abi_tests::prelude::{models, Fmu};

/// xorshift64*: small, deterministic, good enough to pick calls.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// The shadow: the state the standard says the instance is in, and its time.
struct Shadow {
    state: State,
    time: f64,
    me: bool,
}

impl Shadow {
    /// The state after `function` answered `status`.
    fn after(&mut self, function: &str, status: sys::fmi3Status) {
        if status != OK {
            self.state = Error;
            return;
        }
        self.state = match function {
            "fmi3EnterInitializationMode" => InitializationMode,
            "fmi3ExitInitializationMode" if self.me => EventMode,
            "fmi3ExitInitializationMode" => StepMode,
            "fmi3EnterContinuousTimeMode" => ContinuousTimeMode,
            "fmi3EnterEventMode" => EventMode,
            "fmi3Terminate" => Terminated,
            "fmi3Reset" => Instantiated,
            _ => self.state,
        };
        match function {
            "fmi3Reset" | "fmi3EnterInitializationMode" => self.time = 0.0,
            "fmi3DoStep" => self.time += 1e-3,
            "fmi3SetTime" => self.time = 0.0,
            _ => {}
        }
    }
}

/// The bad arguments the fuzzer tries: (function, what is wrong).
const BAD: [(&str, &str); 7] = [
    ("fmi3GetFloat64", "nValues"),
    ("fmi3GetFloat64", "unknown value reference"),
    ("fmi3SetFloat64", "not a finite number"),
    ("fmi3DoStep", "communicationStepSize"),
    ("fmi3DoStep", "does not match the FMU's time"),
    ("fmi3SetContinuousStates", "elements"),
    ("fmi3GetContinuousStateDerivatives", "NULL"),
];

/// Calls `function` with the one bad argument `bad` names; the status.
fn call_bad(i: &Instance<'_>, bad: usize, time: f64) -> sys::fmi3Status {
    let (lib, c, fmu) = (&i.fmu.lib, i.c, i.fmu);
    let output = fmu.with("output", "Float64")[0].vr;
    // A settable Float64: an input, or for a model without one (a source) a tunable parameter.
    let tunable = fmu.with("parameter", "Float64").into_iter().find(|v| v.variability == "tunable");
    let input = fmu.with("input", "Float64").first().copied().or(tunable).map_or(output, |v| v.vr);
    let mut y = [0.0f64; 2];
    let x = vec![0.0f64; fmu.nx + 1];
    let (mut b, mut last) = (false, 0.0);
    // SAFETY: header-typed calls on a live instance; every array is at least as long as stated
    // (the bad lengths are checked by the FMU before use, which is what is tested).
    unsafe {
        match bad {
            0 => lib.fmi3GetFloat64(c, &output, 1, y.as_mut_ptr(), 2),
            1 => lib.fmi3GetFloat64(c, &4_000_000, 1, y.as_mut_ptr(), 1),
            2 => lib.fmi3SetFloat64(c, &input, 1, &f64::NAN, 1),
            3 => lib.fmi3DoStep(c, time, -1e-3, false, &mut b, &mut b, &mut b, &mut last),
            4 => lib.fmi3DoStep(c, time + 1.0, 1e-3, false, &mut b, &mut b, &mut b, &mut last),
            5 => lib.fmi3SetContinuousStates(c, x.as_ptr(), x.len()),
            _ => lib.fmi3GetContinuousStateDerivatives(c, std::ptr::null_mut(), fmu.nx.max(1)),
        }
    }
}

/// A valid call, but for the step, which follows the shadow's time.
fn call_valid(i: &Instance<'_>, function: &str, time: f64) -> sys::fmi3Status {
    if function == "fmi3DoStep" {
        let (mut b, mut last) = (false, 0.0);
        // SAFETY: header-typed call on a live instance with valid output pointers.
        return unsafe { i.fmu.lib.fmi3DoStep(i.c, time, 1e-3, false, &mut b, &mut b, &mut b, &mut last) };
    }
    call(i, function)
}

fn all_outputs_finite(i: &Instance<'_>) -> bool {
    let outputs: Vec<u32> = i.fmu.with("output", "Float64").iter().map(|v| v.vr).collect();
    let mut y = vec![f64::NAN; outputs.len()];
    // SAFETY: header-typed call on a live instance, arrays as long as stated.
    let status = unsafe { i.fmu.lib.fmi3GetFloat64(i.c, outputs.as_ptr(), y.len(), y.as_mut_ptr(), y.len()) };
    status == OK && y.iter().all(|v| v.is_finite())
}

fn fuzz(fmu: &Fmu3, me: bool, seed: u64, calls: usize) -> Result<usize, String> {
    let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let mut i = if me { Instance::model_exchange(fmu) } else { Instance::co_simulation(fmu) };
    let mut shadow = Shadow { state: Instantiated, time: 0.0, me };
    let mut refused = 0;
    for step in 0..calls {
        // Mostly the life-cycle and stepping calls, so that every state is visited often.
        let frequent = [
            "fmi3EnterInitializationMode",
            "fmi3ExitInitializationMode",
            "fmi3DoStep",
            "fmi3EnterContinuousTimeMode",
            "fmi3SetFloat64",
            "fmi3GetFloat64",
        ];
        let bad = (rng.below(6) == 0).then(|| rng.below(BAD.len()));
        let function = match bad {
            Some(k) => BAD[k].0,
            None if rng.below(2) == 0 => frequent[rng.below(frequent.len())],
            None => FUNCTIONS[rng.below(FUNCTIONS.len())],
        };
        let before = shadow.state;
        i.log.clear();
        let status = match bad {
            Some(k) => call_bad(&i, k, shadow.time),
            None => call_valid(&i, function, shadow.time),
        };
        let expected = if bad.is_some() || !(standard_allows(function, me, before) && provided(function, fmu)) {
            ERROR
        } else {
            OK
        };
        let context = || {
            format!("{} {} seed {seed} call {step}: {function} in {before:?}", fmu.model, if me { "ME" } else { "CS" })
        };
        if status != expected {
            return Err(format!("{}: status {status}, the shadow expected {expected}: {:?}", context(), i.log.texts()));
        }
        if status != OK {
            refused += 1;
            let texts = i.log.texts();
            let named = texts.iter().any(|m| m.starts_with(&format!("{function}: ")));
            // A bad argument is named when the call itself was legal; else the state is.
            let legal = standard_allows(function, me, before) && provided(function, fmu);
            let why = bad.filter(|_| legal).map_or("", |k| BAD[k].1);
            if !named || !texts.iter().any(|m| m.contains(why)) {
                return Err(format!(
                    "{}: the refusal's message does not name the function or {why:?}: {texts:?}",
                    context()
                ));
            }
        }
        shadow.after(function, status);
        if i.phase_code() != shadow.state as u8 {
            return Err(format!(
                "{}: the FMU is in state {}, the shadow in {:?}",
                context(),
                i.phase_code(),
                shadow.state
            ));
        }
        // Read only where reading is legal (a refused read would itself enter Error).
        if standard_allows("fmi3GetFloat64", me, shadow.state) && !all_outputs_finite(&i) {
            return Err(format!("{}: a non-finite output was read with fmi3OK", context()));
        }
        if shadow.state == Error && rng.below(4) != 0 {
            // SAFETY: header-typed call on a live instance.
            let status = unsafe { fmu.lib.fmi3Reset(i.c) };
            shadow.after("fmi3Reset", status);
        }
    }
    i.free();
    Ok(refused)
}

#[test]
fn random_call_sequences_follow_the_shadow_state_machine() {
    let (mut total, mut refused) = (0, 0);
    for model in models() {
        let fmu = Fmu3::open(model, &Fmu::load(model).path);
        for me in [false, true] {
            if me && !fmu.model_exchange {
                continue;
            }
            for seed in 0..60 {
                refused += fuzz(&fmu, me, seed, 150).unwrap_or_else(|e| panic!("{e}"));
                total += 150;
            }
        }
    }
    eprintln!("FMI 3.0 shadow fuzzer: {total} calls, {refused} refused as the shadow predicted");
    assert!(refused > total / 10 && refused < total, "both answers are exercised: {refused} of {total}");
}

/// The FMI 2.0 edition of the same library as the shadow of the values: random Co-Simulation
/// sequences (inputs, some non-finite; steps, some of a bad size; reads; FMU states saved and
/// restored; resets) applied to an FMI 3.0 and an FMI 2.0 instance alike give the same status
/// and the same outputs, bit for bit, after every call.
fn differential(model: &str, seed: u64, calls: usize) -> Result<(), String> {
    let mut rng = Rng(seed.wrapping_mul(0xd1b5_4a32_d192_ed03) | 1);
    let (fmu2, fmu3) = (Fmu::load(model), Fmu3::open(model, &Fmu::load(model).path));
    let lib = &fmu3.lib;
    let two = fmu2.instantiate("shadow");
    let three = Instance::co_simulation(&fmu3);
    let inputs: Vec<(u32, u32)> = fmu3.with("input", "Float64").iter().map(|v| (fmu2.vr(&v.name), v.vr)).collect();
    let outputs: Vec<(u32, u32)> = fmu3.with("output", "Float64").iter().map(|v| (fmu2.vr(&v.name), v.vr)).collect();
    let (out2, out3): (Vec<u32>, Vec<u32>) = outputs.iter().copied().unzip();
    let init = |two: &abi_tests::instance::Instance, three: &Instance<'_>| {
        two.ok(two.setup_experiment(None, 0.0, None), "fmi2SetupExperiment");
        two.ok(two.enter_initialization_mode(), "fmi2EnterInitializationMode");
        two.ok(two.exit_initialization_mode(), "fmi2ExitInitializationMode");
        assert_eq!(three.enter_initialization_mode(), OK);
        // SAFETY: header-typed call on a live instance.
        assert_eq!(unsafe { lib.fmi3ExitInitializationMode(three.c) }, OK);
    };
    init(&two, &three);
    let (mut t, mut saved2, mut saved3) = (0.0f64, Vec::new(), Vec::new());
    for step in 0..calls {
        let what = rng.below(10);
        let (s2, s3) = match what {
            0..=2 if !inputs.is_empty() => {
                let (vr2, vr3) = inputs[rng.below(inputs.len())];
                let value = match rng.below(12) {
                    0 => f64::NAN,
                    1 => f64::INFINITY,
                    _ => (rng.below(2001) as f64 - 1000.0) * 1e-3,
                };
                // SAFETY: header-typed call on a live instance, one value.
                (two.set_real(&[vr2], &[value]), unsafe { lib.fmi3SetFloat64(three.c, &vr3, 1, &value, 1) })
            }
            3..=6 => {
                let h = if rng.below(15) == 0 { -1e-3 } else { [1e-4, 1e-3, 1e-2][rng.below(3)] };
                let (mut b, mut last) = (false, 0.0);
                let s2 = two.do_step(t, h);
                // SAFETY: header-typed call on a live instance with valid output pointers.
                let s3 = unsafe { lib.fmi3DoStep(three.c, t, h, false, &mut b, &mut b, &mut b, &mut last) };
                if s2 == 0 {
                    t += h;
                }
                (s2, s3)
            }
            7 => {
                saved2.push(two.get_state());
                let mut state: sys::fmi3FMUState = std::ptr::null_mut();
                // SAFETY: header-typed call on a live instance with a valid out pointer.
                let s3 = unsafe { lib.fmi3GetFMUState(three.c, &mut state) };
                saved3.push((state, t));
                (0, s3)
            }
            8 if !saved2.is_empty() => {
                let k = rng.below(saved2.len());
                let s2 = two.set_state(saved2[k]);
                // SAFETY: header-typed call on a live instance with a state it made.
                let s3 = unsafe { lib.fmi3SetFMUState(three.c, saved3[k].0) };
                t = saved3[k].1;
                (s2, s3)
            }
            _ => {
                // After an error only a reset continues; now and then anyway.
                // SAFETY: header-typed call on a live instance.
                let s3 = unsafe { lib.fmi3Reset(three.c) };
                let s2 = two.reset();
                init(&two, &three);
                t = 0.0;
                (s2, s3)
            }
        };
        if s2 != s3 {
            return Err(format!("{model} seed {seed} call {step} ({what}): FMI 2.0 answered {s2}, FMI 3.0 {s3}"));
        }
        // Reads are legal in Step Mode and in Error alike; compare them bit for bit.
        let y2 = two.get_real(&out2);
        let mut y3 = vec![0.0; out3.len()];
        // SAFETY: header-typed call on a live instance, arrays as long as stated.
        let r3 = unsafe { lib.fmi3GetFloat64(three.c, out3.as_ptr(), out3.len(), y3.as_mut_ptr(), y3.len()) };
        let same = match (&y2, r3) {
            (Ok(y2), OK) => y2.iter().zip(&y3).all(|(a, b)| a.to_bits() == b.to_bits()),
            (Err(s), r) => *s == r,
            _ => false,
        };
        if !same {
            return Err(format!("{model} seed {seed} call {step} ({what}): outputs differ: {y2:?} / {r3} {y3:?}"));
        }
    }
    for (mut state, _) in saved3 {
        // SAFETY: header-typed call on a live instance with a state it made.
        unsafe { lib.fmi3FreeFMUState(three.c, &mut state) };
    }
    for mut state in saved2 {
        two.free_state(&mut state);
    }
    Ok(())
}

#[test]
fn the_fmi2_edition_shadows_the_fmi3_values_bit_for_bit() {
    for model in models() {
        for seed in 0..12 {
            differential(model, seed, 200).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}
