//! The same FMUs on every platform (x86-64 Linux, Windows x64, aarch64 Linux):
//!
//! - each library exports the committed FMI 2.0 and FMI 3.0 model descriptions (so the GUID and
//!   the instantiation token are the same everywhere);
//! - every closed loop of a plant and a controller that couple by name gives the same
//!   trajectory on every platform, within 1e-12 (relative to max(1, |value|), so 1e-12 rad for
//!   an angle), and the comparison says where it is bit-identical;
//! - an FMU state serialized on one platform (FMI 2.0 Co-Simulation and Model Exchange, FMI 3.0
//!   Co-Simulation) is read back on every other: it deserializes, re-serializes to the same
//!   bytes, and a Co-Simulation state continues there as it did where it was written.
//!
//! Run alone (`cargo test`), the test plays every part on this platform, through a temporary
//! folder. scripts/cross-test.sh runs it on all three platforms with `PLATFORM_EXCHANGE=<dir>`:
//! first `PLATFORM_PASS=write` on each, which leaves `<dir>/<platform>/`, then
//! `PLATFORM_PASS=check` with `PLATFORM_PEERS=<platform>,...`, which compares this platform's
//! results with each peer's and reads each peer's states. The inputs are computed without any
//! libm function, so that the harness feeds the same bits everywhere.

use std::path::{Path, PathBuf};

use abi_tests::fmi3::{sys, Fmu3, Instance as Instance3, OK};
use abi_tests::prelude::*;

/// The FMI 3.0 platform tuple of this build: x86_64-linux, x86_64-windows, aarch64-linux.
fn this_platform() -> String {
    let os = if cfg!(windows) { "windows" } else { std::env::consts::OS };
    format!("{}-{os}", std::env::consts::ARCH)
}

/// Steps before a state is saved, and after.
const BEFORE: usize = 300;
const AFTER: usize = 200;
/// Closed-loop length: 2 s at the default step size of 1 ms.
const LOOP_STEPS: usize = 2000;
/// Agreement between platforms, relative to max(1, |value|).
const TOLERANCE: f64 = 1e-12;

/// A smooth input for step `k`, input `i`, from arithmetic alone (a parabolic wave of period
/// 40 steps, amplitude 0.05): the same bits on every platform.
fn wave(k: usize, i: usize) -> f64 {
    let phase = ((k + 7 * i) % 40) as f64 / 40.0; // [0, 1)
    let s = if phase < 0.5 { 4.0 * phase * (1.0 - 2.0 * phase) } else { -4.0 * (phase - 0.5) * (2.0 - 2.0 * phase) };
    0.05 * s
}

/// The value references driven: the Real inputs, or for a source its tunable Real parameters
/// (which then get 0.1 + |wave|, positive for those bounded below by 0).
fn driven(fmu: &Fmu) -> (Vec<u32>, bool) {
    let inputs = fmu.real_inputs();
    if !inputs.is_empty() {
        return (inputs.iter().map(|v| v.vr).collect(), false);
    }
    let tunable = fmu.variables.iter().filter(|v| v.causality == "parameter" && v.variability == "tunable");
    (tunable.filter(|v| v.is_real()).map(|v| v.vr).collect(), true)
}

fn inputs_at(k: usize, n: usize, source: bool) -> Vec<f64> {
    (0..n).map(|i| if source { 0.1 + wave(k, i).abs() } else { wave(k, i) }).collect()
}

/// FMI 2.0 Co-Simulation: `n` steps from input index `k0` on.
fn run2(inst: &Instance, k0: usize, n: usize) -> Rows {
    let (vrs, source) = driven(inst.fmu);
    (k0..k0 + n)
        .flat_map(|k| {
            inst.ok(inst.set_real(&vrs, &inputs_at(k, vrs.len(), source)), "fmi2SetReal(inputs)");
            inst.run([inst.fmu.step_size])
        })
        .collect()
}

/// FMI 3.0 Co-Simulation: the same inputs and steps as [`run2`], starting at time `t0`.
fn run3(i: &Instance3<'_>, two: &Fmu, k0: usize, n: usize, t0: f64) -> Rows {
    let fmu = i.fmu;
    let (vrs, source) = driven(two);
    let outputs: Vec<u32> = fmu.with("output", "Float64").iter().map(|v| v.vr).collect();
    let (mut b, mut last) = (false, 0.0);
    let mut t = t0;
    (k0..k0 + n)
        .map(|k| {
            let u = inputs_at(k, vrs.len(), source);
            let mut y = vec![0.0; outputs.len()];
            // SAFETY: header-typed calls on a live instance, arrays as long as stated.
            unsafe {
                assert_eq!(fmu.lib.fmi3SetFloat64(i.c, vrs.as_ptr(), vrs.len(), u.as_ptr(), u.len()), OK);
                let status = fmu.lib.fmi3DoStep(i.c, t, two.step_size, false, &mut b, &mut b, &mut b, &mut last);
                assert_eq!(status, OK, "{}: {:?}", fmu.model, i.log.texts());
                assert_eq!(fmu.lib.fmi3GetFloat64(i.c, outputs.as_ptr(), y.len(), y.as_mut_ptr(), y.len()), OK);
            }
            t += two.step_size;
            (t, y)
        })
        .collect()
}

fn running3(fmu: &Fmu3) -> Instance3<'_> {
    let i = Instance3::co_simulation(fmu);
    assert_eq!(i.enter_initialization_mode(), OK);
    // SAFETY: header-typed call on a live instance.
    assert_eq!(unsafe { fmu.lib.fmi3ExitInitializationMode(i.c) }, OK);
    i
}

/// fmi3DeserializeFMUState + fmi3SetFMUState into `i`; the state's re-serialization.
fn restore3(i: &Instance3<'_>, bytes: &[u8]) -> Vec<u8> {
    let lib = &i.fmu.lib;
    let mut state: sys::fmi3FMUState = std::ptr::null_mut();
    // SAFETY: header-typed calls on a live instance; `bytes` is as long as stated.
    unsafe {
        let status = lib.fmi3DeserializeFMUState(i.c, bytes.as_ptr(), bytes.len(), &mut state);
        assert_eq!(status, OK, "{}: fmi3DeserializeFMUState: {:?}", i.fmu.model, i.log.texts());
        assert_eq!(lib.fmi3SetFMUState(i.c, state), OK, "{:?}", i.log.texts());
        assert_eq!(lib.fmi3FreeFMUState(i.c, &mut state), OK);
    }
    i.blob()
}

/// The blob of a state of `inst` now.
fn blob2(inst: &Instance) -> Vec<u8> {
    let mut state = inst.get_state();
    let blob = inst.serialize(state).expect("fmi2SerializeFMUstate");
    inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
    blob
}

/// `bytes` deserialized and set into `inst`; the state's re-serialization.
fn restore2(inst: &Instance, bytes: &[u8]) -> Vec<u8> {
    let (status, mut state) = inst.deserialize(bytes);
    inst.ok(status, "fmi2DeSerializeFMUstate");
    inst.ok(inst.set_state(state), "fmi2SetFMUstate");
    let again = inst.serialize(state).expect("fmi2SerializeFMUstate");
    inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
    again
}

// ---- what a platform leaves for the others ----------------------------------------------

fn write(dir: &Path, name: &str, bytes: &[u8]) {
    std::fs::write(dir.join(name), bytes).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()));
}

fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name))
        .unwrap_or_else(|e| panic!("{}: {e} (did its write pass run?)", dir.join(name).display()))
}

fn loop_file(pair: (&str, &str)) -> String {
    format!("loop-{}-{}.rows", pair.0, pair.1)
}

/// This platform's results into `dir`: every closed loop, and per model the FMI 2.0 CS, FMI
/// 2.0 ME and FMI 3.0 CS states after `BEFORE` steps with the rows that followed them.
fn write_pass(dir: &Path) {
    std::fs::create_dir_all(dir).expect("the exchange folder");
    let pairs = coupled_pairs();
    assert!(!pairs.is_empty(), "no plant and controller couple by name");
    for pair in pairs {
        write(dir, &loop_file(pair), rows_to_text(&closed_loop(pair, 0, LOOP_STEPS, None)).as_bytes());
    }
    for model in models() {
        let fmu = Fmu::load(model);
        let inst = fmu.instantiate("writer");
        inst.initialize(DEFAULT_TOLERANCE, &[]);
        run2(&inst, 0, BEFORE);
        write(dir, &format!("{model}.fmi2.state"), &blob2(&inst));
        write(dir, &format!("{model}.fmi2.rows"), rows_to_text(&run2(&inst, BEFORE, AFTER)).as_bytes());

        if fmu.me.is_some() {
            let me = fmu.instantiate_me("writer");
            me.initialize_me(&[]);
            me.rk4(0.0, fmu.step_size, 0, 20);
            write(dir, &format!("{model}.me.state"), &me.blob_now());
        }

        let three = Fmu3::open(model, &fmu.path);
        let i = running3(&three);
        run3(&i, fmu, 0, BEFORE, 0.0);
        write(dir, &format!("{model}.fmi3.state"), &i.blob());
        let t0 = BEFORE as f64 * fmu.step_size;
        write(dir, &format!("{model}.fmi3.rows"), rows_to_text(&run3(&i, fmu, BEFORE, AFTER, t0)).as_bytes());
    }
}

// ---- comparing with a peer ----------------------------------------------------------------

/// The largest difference between two runs, relative to max(1, |value|), and whether they are
/// bit-identical; panics when they differ in length, in time, or by more than [`TOLERANCE`].
fn compare(ours: &Rows, theirs: &Rows, what: &str) -> (f64, bool) {
    assert_eq!(ours.len(), theirs.len(), "{what}: a different number of steps");
    let mut worst: f64 = 0.0;
    let mut identical = true;
    for (k, ((ta, ya), (tb, yb))) in ours.iter().zip(theirs).enumerate() {
        assert!(ta.to_bits() == tb.to_bits() && ya.len() == yb.len(), "{what}: step {k} differs in time or width");
        for (j, (a, b)) in ya.iter().zip(yb).enumerate() {
            identical &= a.to_bits() == b.to_bits();
            let d = (a - b).abs() / a.abs().max(1.0);
            assert!(d <= TOLERANCE, "{what}: output {j} at step {k} (t = {ta}): {a:e} here, {b:e} there");
            worst = worst.max(d);
        }
    }
    (worst, identical)
}

fn report(peer: &str, what: &str, (worst, identical): (f64, bool)) {
    let verdict = if identical { "bit-identical".to_string() } else { format!("max rel. difference {worst:.1e}") };
    eprintln!("platforms: {} vs {peer}: {what}: {verdict}", this_platform());
}

/// Compares this platform's results (in `ours`) with a peer's (in `theirs`), and reads the
/// peer's states here.
fn check_pass(ours: &Path, theirs: &Path, peer: &str) {
    for pair in coupled_pairs() {
        let (a, b) = (read(ours, &loop_file(pair)), read(theirs, &loop_file(pair)));
        let (a, b) =
            (rows_from_text(std::str::from_utf8(&a).unwrap()), rows_from_text(std::str::from_utf8(&b).unwrap()));
        report(peer, &format!("closed loop {} + {}", pair.0, pair.1), compare(&a, &b, &format!("{pair:?} vs {peer}")));
    }
    for model in models() {
        let fmu = Fmu::load(model);
        let rows = |dir: &Path, name: &str| rows_from_text(std::str::from_utf8(&read(dir, name)).unwrap());

        // FMI 2.0 Co-Simulation: read back, the same bytes, and the same continuation.
        let blob = read(theirs, &format!("{model}.fmi2.state"));
        let inst = fmu.instantiate("reader");
        assert!(restore2(&inst, &blob) == blob, "{model}: {peer}'s FMI 2.0 state re-serializes to other bytes here");
        let continued = run2(&inst, BEFORE, AFTER);
        let what = format!("{model}: {peer}'s FMI 2.0 state continued here");
        let ours_continued = rows(ours, &format!("{model}.fmi2.rows"));
        compare(&continued, &rows(theirs, &format!("{model}.fmi2.rows")), &format!("{what}, against {peer}'s"));
        report(peer, &format!("{model} FMI 2.0 state continued"), compare(&continued, &ours_continued, &what));

        if fmu.me.is_some() {
            let blob = read(theirs, &format!("{model}.me.state"));
            let me = fmu.instantiate_me("reader");
            assert!(
                restore2(&me, &blob) == blob,
                "{model}: {peer}'s Model Exchange state re-serializes to other bytes"
            );
        }

        let three = Fmu3::open(model, &fmu.path);
        let blob = read(theirs, &format!("{model}.fmi3.state"));
        let i = running3(&three);
        assert!(restore3(&i, &blob) == blob, "{model}: {peer}'s FMI 3.0 state re-serializes to other bytes here");
        let t0 = BEFORE as f64 * fmu.step_size;
        let continued = run3(&i, fmu, BEFORE, AFTER, t0);
        let what = format!("{model}: {peer}'s FMI 3.0 state continued here");
        compare(&continued, &rows(theirs, &format!("{model}.fmi3.rows")), &format!("{what}, against {peer}'s"));
        let ours_continued = rows(ours, &format!("{model}.fmi3.rows"));
        report(peer, &format!("{model} FMI 3.0 state continued"), compare(&continued, &ours_continued, &what));
    }
}

#[test]
fn every_library_exports_the_committed_descriptions() {
    for model in models() {
        let fmu = Fmu::load(model);
        let committed = |name: &str| {
            let path = registered(model).dir.join(name);
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        };
        assert!(fmu.xml == committed("modelDescription.xml"), "{model}: the FMI 2.0 description differs here");
        let three = Fmu3::open(model, &fmu.path);
        assert!(three.xml == committed("modelDescription3.xml"), "{model}: the FMI 3.0 description differs here");
    }
}

#[test]
fn closed_loops_and_fmu_states_agree_across_platforms() {
    let me = this_platform();
    let Some(exchange) = std::env::var_os("PLATFORM_EXCHANGE").map(PathBuf::from) else {
        // Alone: this platform writes, then reads its own results as a peer's.
        let dir = std::env::temp_dir().join(format!("abi-tests-platforms-{}", std::process::id()));
        write_pass(&dir);
        check_pass(&dir, &dir, &me);
        std::fs::remove_dir_all(&dir).expect("clean up");
        return;
    };
    match std::env::var("PLATFORM_PASS").as_deref() {
        Ok("write") => write_pass(&exchange.join(&me)),
        Ok("check") => {
            let peers = std::env::var("PLATFORM_PEERS").expect("PLATFORM_PEERS: the platforms to compare with");
            let peers: Vec<&str> = peers.split(',').map(str::trim).filter(|p| !p.is_empty()).collect();
            assert!(peers.iter().any(|p| *p != me), "PLATFORM_PEERS names no platform but this one ({me})");
            for peer in peers {
                check_pass(&exchange.join(&me), &exchange.join(peer), peer);
            }
        }
        other => panic!("PLATFORM_PASS must be write or check with PLATFORM_EXCHANGE, not {other:?}"),
    }
}
