//! FMU states: get/set, serialization, and the rejection of anything that is not a state of
//! this instance (or a blob of this model) — never a crash.

use abi_tests::prelude::*;
use fmu_framework::fmi2::ffi::*;
use fmu_framework::state_blob::crc32;

fn plant() -> &'static Fmu {
    Fmu::load(PLANT)
}

const CONFIG: &[(&str, f64)] = &[("C", 0.001), ("m_link", 0.4), ("theta_l_start", 0.3), ("omega_m_start", 2.0)];

/// An instance after initialization with CONFIG and a motor torque.
fn running(name: &str) -> Instance {
    let inst = plant().instantiate(name);
    inst.initialize(DEFAULT_TOLERANCE, CONFIG);
    inst.ok(inst.set("tau_m", 0.04), "fmi2SetReal(tau_m)");
    inst
}

fn steps(n: usize) -> Vec<f64> {
    vec![1e-3; n]
}

/// After rejected calls the instance is still usable: reset and a fresh life cycle work.
fn assert_recovers(inst: Instance) {
    inst.ok(inst.reset(), "fmi2Reset after errors");
    inst.initialize(DEFAULT_TOLERANCE, CONFIG);
    assert_eq!(inst.run(steps(5)).len(), 5);
    inst.free();
}

#[test]
fn get_and_set_state_continue_bit_identically() {
    let inst = running("get/set");
    inst.run(steps(100));
    let saved = inst.get_state();
    let saved_time = inst.time();
    let continued = inst.run(steps(100));

    // Diverge: other input, other tunable parameter, more steps.
    inst.ok(inst.set("tau_m", -0.5), "fmi2SetReal(tau_m)");
    inst.ok(inst.set("C", 0.01), "fmi2SetReal(C)");
    inst.run(steps(50));

    inst.ok(inst.set_state(saved), "fmi2SetFMUstate");
    assert_eq!(inst.time(), saved_time);
    assert_eq!(inst.get("tau_m"), 0.04, "inputs are part of the state");
    assert_eq!(inst.get("C"), 0.001, "tunable parameters are part of the state");
    assert_bit_identical(&inst.run(steps(100)), &continued, "after fmi2SetFMUstate");

    // A state can be set again, and fmi2GetFMUstate into it overwrites it in place.
    let mut reused = saved;
    inst.ok(unsafe { (inst.api().fmi2GetFMUstate)(inst.c, &mut reused) }, "fmi2GetFMUstate into an existing state");
    assert_eq!(reused, saved, "an existing state is reused");
    let now = inst.outputs();
    inst.run(steps(10));
    inst.ok(inst.set_state(saved), "fmi2SetFMUstate");
    assert_eq!(inst.outputs(), now);

    let mut state = saved;
    inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
    assert!(state.is_null(), "fmi2FreeFMUstate sets *FMUstate to NULL");
}

#[test]
fn serialized_state_continues_bit_identically_in_this_and_in_a_new_instance() {
    let inst = running("serialize");
    inst.run(steps(100));
    let mut saved = inst.get_state();
    let blob = inst.serialize(saved).expect("fmi2SerializeFMUstate");
    inst.ok(inst.free_state(&mut saved), "fmi2FreeFMUstate");
    let continued = inst.run(steps(100));

    // Too small a buffer is refused.
    let mut short = vec![0u8; blob.len() - 1];
    let mut state = inst.get_state();
    let status = unsafe { (inst.api().fmi2SerializeFMUstate)(inst.c, state, short.as_mut_ptr().cast(), short.len()) };
    assert_eq!(status, fmi2Error);
    assert!(inst.log.errors().last().is_some_and(|m| m.contains("smaller")), "{:?}", inst.log.errors());
    inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");

    // The same instance, after reset: deserialize, set, continue.
    inst.ok(inst.reset(), "fmi2Reset");
    let (status, restored) = inst.deserialize(&blob);
    inst.ok(status, "fmi2DeSerializeFMUstate");
    inst.ok(inst.set_state(restored), "fmi2SetFMUstate");
    assert_bit_identical(&inst.run(steps(100)), &continued, "same instance after fmi2Reset");

    // A new instance that was never initialized, as an importer restoring from disk.
    let other = plant().instantiate("restored from disk");
    let (status, restored) = other.deserialize(&blob);
    other.ok(status, "fmi2DeSerializeFMUstate");
    other.ok(other.set_state(restored), "fmi2SetFMUstate");
    assert_bit_identical(&other.run(steps(100)), &continued, "new instance");
    assert_eq!(other.serialize(restored).expect("serialize again"), blob, "serialization is stable");
}

fn saved_blob(inst: &Instance) -> Vec<u8> {
    inst.run(steps(20));
    let mut state = inst.get_state();
    let blob = inst.serialize(state).expect("fmi2SerializeFMUstate");
    inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
    blob
}

/// fmi2DeSerializeFMUstate must answer fmi2Error, log why, and leave *FMUstate alone.
fn assert_rejected(inst: &Instance, blob: &[u8], what: &str) {
    let before = inst.log.errors().len();
    let (status, state) = inst.deserialize(blob);
    assert_eq!(status, fmi2Error, "{what}: accepted");
    assert!(state.is_null(), "{what}: *FMUstate was written");
    assert!(inst.log.errors().len() > before, "{what}: no message logged");
}

#[test]
fn every_truncation_of_a_blob_is_rejected() {
    let inst = running("truncated");
    let blob = saved_blob(&inst);
    for len in 0..blob.len() {
        assert_rejected(&inst, &blob[..len], &format!("prefix of {len} of {} bytes", blob.len()));
    }
    let mut longer = blob.clone();
    longer.push(0);
    assert_rejected(&inst, &longer, "one byte appended");
    assert_rejected(&inst, &[], "empty");
    let status =
        unsafe { (inst.api().fmi2DeSerializeFMUstate)(inst.c, std::ptr::null(), 10, &mut std::ptr::null_mut()) };
    assert_eq!(status, fmi2Error, "NULL bytes with a size");
    assert_recovers(inst);
}

#[test]
fn every_flipped_byte_of_a_blob_is_rejected() {
    let inst = running("flipped");
    let blob = saved_blob(&inst);
    for at in 0..blob.len() {
        for mask in [0x01, 0x80, 0xFF] {
            let mut bad = blob.clone();
            bad[at] ^= mask;
            assert_rejected(&inst, &bad, &format!("byte {at} ^ {mask:#04x}"));
        }
    }
    assert_recovers(inst);
}

/// xorshift64*: reproducible noise.
struct Noise(u64);

impl Noise {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next() as u8).collect()
    }
}

#[test]
fn random_bytes_are_rejected() {
    let inst = running("random");
    let blob = saved_blob(&inst);
    let header = 12 + plant().guid.len(); // magic, version, GUID length, GUID
    let mut noise = Noise(0x9E37_79B9_7F4A_7C15);
    for k in 0..300 {
        let n = (noise.next() % (2 * blob.len() as u64)) as usize;
        assert_rejected(&inst, &noise.bytes(n), &format!("random blob #{k} of {n} bytes"));
        // Behind a valid header, so that the body's checks are reached.
        let mut disguised = blob[..header].to_vec();
        disguised.extend(noise.bytes(blob.len() - header));
        assert_rejected(&inst, &disguised, &format!("random body #{k}"));
    }
    assert_recovers(inst);
}

/// Offsets in a blob, following the format documented in fmu_framework::state_blob.
struct Layout {
    guid: std::ops::Range<usize>,
    phase: usize,
    flags: usize,
    time: usize,
    tolerance: usize,
    variable_count: usize,
    /// (vr, kind byte offset, value offset) per variable
    variables: Vec<(u32, usize, usize)>,
    internal_count: usize,
    internal: usize,
}

fn layout(blob: &[u8]) -> Layout {
    let u16_at = |at: usize| u16::from_le_bytes([blob[at], blob[at + 1]]) as usize;
    let u32_at = |at: usize| u32::from_le_bytes(blob[at..at + 4].try_into().unwrap());
    let guid = 12..12 + u16_at(10);
    let phase = guid.end;
    // phase, 3 flags, time, start time, tolerance, interface (format version 2)
    let variable_count = phase + 4 + 24 + 1;
    let mut at = variable_count + 4;
    let variables = (0..u32_at(variable_count))
        .map(|_| {
            let entry = (u32_at(at), at + 4, at + 5);
            at += 5 + if blob[at + 4] == 0 { 8 } else { 4 };
            entry
        })
        .collect();
    let internal_count = at;
    let internal = at + 4;
    assert_eq!(internal + 8 * u32_at(internal_count) as usize + 4, blob.len(), "layout of the blob as documented");
    Layout {
        guid,
        phase,
        flags: phase + 1,
        time: phase + 4,
        tolerance: phase + 20,
        variable_count,
        variables,
        internal_count,
        internal,
    }
}

/// Recomputes the trailing CRC-32, so that only the content check can reject the blob.
fn reseal(mut blob: Vec<u8>) -> Vec<u8> {
    let body = blob.len() - 4;
    let crc = crc32(&blob[..body]);
    blob[body..].copy_from_slice(&crc.to_le_bytes());
    blob
}

#[test]
fn blobs_with_a_valid_checksum_but_invalid_content_are_rejected() {
    let inst = running("crafted");
    let blob = saved_blob(&inst);
    let l = layout(&blob);
    let value_of = |name: &str| l.variables.iter().find(|(vr, ..)| *vr == plant().vr(name)).unwrap().2;
    let put_f64 = |b: &mut Vec<u8>, at: usize, x: f64| b[at..at + 8].copy_from_slice(&x.to_le_bytes());
    type Edit<'a> = Box<dyn Fn(&mut Vec<u8>) + 'a>;
    let cases: Vec<(&str, Edit)> = vec![
        (
            "another model's GUID",
            Box::new(|b| b[l.guid.start + 1] = if b[l.guid.start + 1] == b'0' { b'1' } else { b'0' }),
        ),
        ("format version 1 (before Model Exchange)", Box::new(|b| b[8] = 1)),
        ("format version 3", Box::new(|b| b[8] = 3)),
        ("interface code 2", Box::new(|b| b[l.variable_count - 1] = 2)),
        // A Co-Simulation instance's state that claims to be a Model Exchange one.
        ("interface Model Exchange in StepComplete", Box::new(|b| b[l.variable_count - 1] = 1)),
        ("phase code 9", Box::new(|b| b[l.phase] = 9)),
        ("flag byte 2", Box::new(|b| b[l.flags] = 2)),
        ("time NaN", Box::new(|b| put_f64(b, l.time, f64::NAN))),
        ("tolerance infinite", Box::new(|b| put_f64(b, l.tolerance, f64::INFINITY))),
        ("one variable more", Box::new(|b| b[l.variable_count] += 1)),
        ("a value reference swapped", Box::new(|b| b[l.variables[0].1 - 4] = 200)),
        ("a Real stored as Integer", Box::new(|b| b[l.variables[0].1] = 1)),
        ("theta_l NaN", Box::new(|b| put_f64(b, value_of("theta_l"), f64::NAN))),
        ("omega_m infinite", Box::new(|b| put_f64(b, value_of("omega_m"), f64::NEG_INFINITY))),
        ("two internal values", Box::new(|b| b[l.internal_count] = 2)),
        ("integrator step negative", Box::new(|b| put_f64(b, l.internal, -1e-3))),
        ("integrator tolerance NaN", Box::new(|b| put_f64(b, l.internal + 8, f64::NAN))),
    ];
    inst.ok(inst.deserialize(&reseal(blob.clone())).0, "the resealed original is accepted");
    for (what, edit) in &cases {
        let mut bad = blob.clone();
        edit(&mut bad);
        assert_rejected(&inst, &reseal(bad), what);
    }
    assert_recovers(inst);
}

/// The state blob promises that "values that do not fit the variable table" are rejected: a
/// parameter outside its declared range is such a value, as it could never have been set.
#[test]
fn blobs_with_out_of_range_parameters_are_rejected() {
    let inst = running("out of range");
    let blob = saved_blob(&inst);
    let l = layout(&blob);
    for (name, value) in [("J_m", 0.0), ("J_l", -1.0), ("K", -1.0), ("C", -0.1), ("m_link", -2.0), ("d_link", -0.5)] {
        let at = l.variables.iter().find(|(vr, ..)| *vr == plant().vr(name)).unwrap().2;
        let mut bad = blob.clone();
        bad[at..at + 8].copy_from_slice(&f64::to_le_bytes(value));
        assert_rejected(&inst, &reseal(bad), &format!("{name} = {value}"));
    }
    assert_recovers(inst);
}

#[test]
fn freed_and_foreign_states_are_rejected() {
    let a = running("A");
    let b = running("B");
    a.run(steps(10));
    let mut state = a.get_state();
    let address = state;

    // A state of A is not a state of B.
    let mut size = 0;
    let foreign: [(&str, fmi2Status); 3] = [
        ("fmi2SetFMUstate", b.set_state(address)),
        ("fmi2SerializedFMUstateSize", unsafe { (b.api().fmi2SerializedFMUstateSize)(b.c, address, &mut size) }),
        ("fmi2FreeFMUstate", b.free_state(&mut address.clone())),
    ];
    for (function, status) in foreign {
        assert_eq!(status, fmi2Error, "{function} with another instance's state");
    }
    assert!(b.log.errors().iter().filter(|m| m.contains("not a live FMU state of this instance")).count() >= 3);
    a.ok(a.set_state(address), "A's own state still works");

    // Freed, it is nobody's state.
    a.ok(a.free_state(&mut state), "fmi2FreeFMUstate");
    let freed: [(&str, fmi2Status); 3] = [
        ("fmi2SetFMUstate", a.set_state(address)),
        ("fmi2SerializeFMUstate", a.serialize(address).err().unwrap_or(fmi2OK)),
        ("fmi2FreeFMUstate", a.free_state(&mut address.clone())),
    ];
    for (function, status) in freed {
        assert_eq!(status, fmi2Error, "{function} with a freed state");
    }
    assert_eq!(a.set_state(std::ptr::null_mut()), fmi2Error, "fmi2SetFMUstate(NULL)");
    let mut null: fmi2FMUstate = std::ptr::null_mut();
    a.ok(a.free_state(&mut null), "fmi2FreeFMUstate of a NULL state is a no-op");

    assert_recovers(a);
    assert_recovers(b);
}
