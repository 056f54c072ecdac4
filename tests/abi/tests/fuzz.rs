//! A property-based random driver of the C ABI: seeded random call sequences with random
//! arguments against every registered FMU library in this process, every instance shadowed by a model
//! of what the standard and the framework's documented design make it answer.
//!
//! Arguments: value references known, unknown and of the wrong type; values including NaN,
//! ±Inf, huge, subnormal and -0; step sizes including 0, negative, NaN, ±Inf, tiny, large
//! (up to 3 s) and, in a long run, huge (1e3 to 1e300 s, one per 50 000 calls: each may cost the
//! integrator's 100 000 attempts);
//! communication points right, slightly off and wrong; FMU state pointers from a pool holding
//! live, freed, other instances' and other models' states and NULL; serialized states: real
//! blobs of this and other models, mutated ones (bit flips, truncation, extension, random
//! bytes) and mutated ones with a valid checksum.
//!
//! Invariants (each one true by design, see the module docs of fmu_framework):
//! * no crash; every status is fmi2OK, fmi2Discard or fmi2Error (never Warning, Fatal, Pending)
//!   and, where the arguments decide it, exactly the one the shadow predicts;
//! * a call the FMI 2.0 state table does not allow answers fmi2Error; after any fmi2Error the
//!   instance is in the error state (doStep refuses) until fmi2Reset, or until fmi2SetFMUstate
//!   restores a state taken before (FMI 2.0 §2.1.3, fmi2Error);
//! * every fmi2Error on an instance comes with a logStatusError message; fmi2OK and fmi2Discard
//!   with none; every message carries the instance's name and componentEnvironment;
//! * the state machine state and the time (read back from a serialized state, and through
//!   fmi2LastSuccessfulTime) are what the shadow says;
//! * outputs are finite while the instance is not in error, as long as every value it accepted
//!   was of a sane magnitude (0 or 1e-6 <= |x| <= 1e6) and its time stayed below 1e4 s;
//! * a state this FMU serialized always deserializes (in any instance of the model); a blob of
//!   another model, or altered without fixing its checksum, never does; a state pointer that is
//!   not a live state of the instance is always refused, and new states never alias live ones;
//! * allocateMemory/freeMemory are never called (canNotUseMemoryManagementFunctions).
//!
//! Stable Rust only: cargo-fuzz (libFuzzer) and the sanitizers need a nightly toolchain, so
//! this is a shadow-model driver rather than a coverage-guided fuzzer, and memory errors are
//! left to valgrind (`valgrind --error-exitcode=1 target/release/deps/fuzz-* --exact
//! random_call_sequences_keep_every_invariant`; leaks.rs checks leaks).
//!
//! The short run is part of the suite; a long one:
//! `FUZZ_ITERATIONS=1000000 cargo test --release -p abi-tests --test fuzz -- --nocapture`
//! (FUZZ_SEED picks another seed; FUZZ_TRACE=1 prints every call before it is made, to find the
//! last call before a crash).
#![allow(clippy::disallowed_methods)] // inputs from std's sin, the same on one platform (clippy.toml)
#![allow(non_upper_case_globals)] // the standard's constant names, used in patterns

use std::collections::BTreeMap;
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Arc;
use std::time::{Duration, Instant};

use abi_tests::prelude::*;
use abi_tests::rng::Rng;
use fmu_framework::fmi2::ffi::*;
use fmu_framework::state_blob::crc32;
use Phase::*;

// ---- the values it draws ------------------------------------------------------------------

/// The fuzzer's distributions of values and step sizes.
trait Draw {
    fn real(&mut self) -> f64;
    fn step(&mut self, default: f64, huge: bool) -> f64;
}

impl Draw for Rng {
    /// A value from everywhere on the real line, with the corner cases often.
    fn real(&mut self) -> f64 {
        let sign = if self.percent(50) { 1.0 } else { -1.0 };
        match self.below(20) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => sign * 10f64.powf(self.uniform(100.0, 308.0)),
            4 => *self.pick(&[f64::MAX, f64::MIN, f64::MIN_POSITIVE, 5e-324, -0.0, 0.0, f64::EPSILON]),
            5..=7 => sign * 10f64.powf(self.uniform(3.0, 6.0)),
            _ => self.uniform(-2.0, 2.0),
        }
    }
    /// A step size: mostly near the default one, sometimes everything else; a huge one (which
    /// may make the integrator try its 100 000 attempts before it fails) only if `huge`.
    fn step(&mut self, default: f64, huge: bool) -> f64 {
        match self.below(100) {
            0..=2 => 0.0,
            3..=5 => -default * self.uniform(0.0, 10.0),
            6 => f64::NAN,
            7 => *self.pick(&[f64::INFINITY, f64::NEG_INFINITY]),
            8..=9 => 10f64.powf(self.uniform(-300.0, -12.0)),
            10..=11 => self.uniform(0.1, 3.0),
            12 if huge && self.percent(25) => 10f64.powf(self.uniform(3.0, 300.0)),
            _ => default * self.uniform(0.1, 3.0),
        }
    }
}

// ---- the shadow ---------------------------------------------------------------------------

/// Values of a magnitude in [1e-6, 1e6] (or 0) keep every model's outputs finite: a huge
/// value, or a tiny one a model divides by, may not.
fn sane(x: f64) -> bool {
    x == 0.0 || (1e-6..=1e6).contains(&x.abs())
}
/// Times beyond this leave the sane range too (states may grow with time).
const SANE_TIME: f64 = 1e4;
/// The slack fmi2DoStep grants the communication point (fmu_framework::instance::do_step).
fn point_matches(t: f64, time: f64) -> bool {
    t.is_finite() && (t - time).abs() <= 1e-9 * time.abs().max(1.0)
}

/// What an FMU state holds, as far as the shadow needs it.
#[derive(Clone, Copy, Debug)]
struct Snap {
    phase: Phase,
    time: f64,
    start: f64,
    tainted: bool,
}

/// A live instance and what it should be like.
struct Slot {
    fmu: &'static Fmu,
    /// The order of instantiation (1, 2, ...).
    born: u64,
    name: String,
    log: Arc<Log>,
    c: fmi2Component,
    now: Snap,
    /// Its live FMU states, in the order they were made (so that a seed replays exactly,
    /// whatever addresses the allocator hands out).
    states: States,
}

/// Live FMU states by address, in order of creation.
#[derive(Default)]
struct States(Vec<(usize, Snap)>);

impl States {
    fn get(&self, address: &usize) -> Option<&Snap> {
        self.0.iter().find(|(a, _)| a == address).map(|(_, s)| s)
    }
    fn contains_key(&self, address: &usize) -> bool {
        self.get(address).is_some()
    }
    fn insert(&mut self, address: usize, snap: Snap) {
        match self.0.iter_mut().find(|(a, _)| *a == address) {
            Some(entry) => entry.1 = snap,
            None => self.0.push((address, snap)),
        }
    }
    fn remove(&mut self, address: &usize) -> Option<Snap> {
        let at = self.0.iter().position(|(a, _)| a == address)?;
        Some(self.0.remove(at).1)
    }
    fn keys(&self) -> impl Iterator<Item = &usize> + '_ {
        self.0.iter().map(|(a, _)| a)
    }
    fn len(&self) -> usize {
        self.0.len()
    }
}

struct Blob {
    model: &'static str,
    bytes: Vec<u8>,
    snap: Snap,
}

/// A state of the blob (phase, time and start time read from the documented layout).
fn blob_snap(bytes: &[u8], tainted: bool) -> Option<Snap> {
    let phase = blob_phase(bytes)?;
    let time = blob_time(bytes)?;
    let at = 12 + u16::from_le_bytes([bytes[10], bytes[11]]) as usize + 12;
    let start = f64::from_le_bytes(bytes.get(at..at + 8)?.try_into().ok()?);
    Some(Snap { phase, time, start, tainted })
}

/// The status kinds the standard defines.
const KINDS: [fmi2StatusKind; 4] = [fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated];

/// Declares `Op`, the kinds of call, and `ALL_OPS`, every one of them, from one list.
macro_rules! ops {
    ($($op:ident,)+) => {
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
        enum Op {
            $($op,)+
        }

        const ALL_OPS: &[Op] = &[$(Op::$op,)+];
    };
}

ops! {
    Instantiate,
    FreeInstance,
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBooleanOrString,
    SetReal,
    SetInteger,
    SetBooleanOrString,
    DoStep,
    CancelStep,
    NotProvided,
    Status,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    Serialize,
    Deserialize,
    Probe,
    NoComponent,
    NoInstance,
}

use Op::*;

/// What a life cycle usually does next in each state (the rest of the time any op is chosen).
fn likely(phase: Phase) -> &'static [(Op, usize)] {
    match phase {
        Instantiated => &[
            (SetupExperiment, 30),
            (EnterInitializationMode, 40),
            (SetReal, 15),
            (SetInteger, 5),
            (Probe, 5),
            (GetFmuState, 5),
        ],
        InitializationMode => &[
            (SetReal, 30),
            (SetInteger, 10),
            (GetReal, 15),
            (ExitInitializationMode, 35),
            (Probe, 5),
            (GetFmuState, 5),
        ],
        StepComplete => &[
            (DoStep, 40),
            (SetReal, 15),
            (GetReal, 15),
            (Status, 5),
            (GetFmuState, 5),
            (SetFmuState, 5),
            (Serialize, 5),
            (Deserialize, 4),
            (FreeFmuState, 3),
            (Probe, 2),
            (Terminate, 1),
        ],
        Terminated => &[(GetReal, 20), (Status, 20), (Reset, 45), (FreeInstance, 5), (Probe, 10)],
        Error => &[(Reset, 50), (SetFmuState, 25), (GetReal, 10), (FreeInstance, 5), (Probe, 10)],
        // Model Exchange phases: the Co-Simulation instances of this fuzzer never reach them.
        EventMode | ContinuousTimeMode => &[],
    }
}

fn weighted(rng: &mut Rng, table: &[(Op, usize)]) -> Op {
    let total: usize = table.iter().map(|(_, w)| w).sum();
    let mut k = rng.below(total);
    for &(op, w) in table {
        if k < w {
            return op;
        }
        k -= w;
    }
    unreachable!()
}

/// Room reserved for the slowest call's description (never reallocated).
const SLOWEST_ROOM: usize = 2048;

/// At most this many instances live at once, and this many states per instance.
const MAX_SLOTS: usize = 6;
const MAX_STATES: usize = 24;

struct Fuzzer {
    rng: Rng,
    seed: u64,
    slots: Vec<Slot>,
    /// Freed state addresses (of freed states and freed instances), most recent last.
    dead: Vec<usize>,
    blobs: Vec<Blob>,
    calls: u64,
    iteration: u64,
    /// (function, status) → count
    answers: BTreeMap<(&'static str, fmi2Status), u64>,
    /// function → time spent in it
    spent: BTreeMap<&'static str, Duration>,
    /// model → calls on its instances
    per_model: BTreeMap<&'static str, u64>,
    /// invariant → times it was checked (besides status and log, checked at every call)
    checked: BTreeMap<&'static str, u64>,
    violations: Vec<String>,
    violation_count: u64,
    slowest: (Duration, String),
    /// Zeroed, aligned memory that is no component.
    impostor: Vec<u64>,
    trace: bool,
    names: u64,
    /// A slot whose shadow can no longer be trusted (after a violation): freed after the op.
    resync: Option<usize>,
    /// This operation uses valid arguments.
    careful: bool,
    /// How many more steps of 1e3 s and beyond this run may make: one may cost the
    /// integrator's 100 000 attempts (~0.1 s in a release build, ~5 s in a debug one).
    huge_steps: u64,
}

fn name_of(status: fmi2Status) -> &'static str {
    match status {
        fmi2OK => "OK",
        fmi2Warning => "Warning",
        fmi2Discard => "Discard",
        fmi2Error => "Error",
        fmi2Fatal => "Fatal",
        fmi2Pending => "Pending",
        _ => "?",
    }
}

impl Fuzzer {
    fn new(seed: u64) -> Fuzzer {
        Fuzzer {
            rng: Rng(seed),
            seed,
            slots: Vec::new(),
            dead: Vec::new(),
            blobs: Vec::new(),
            calls: 0,
            iteration: 0,
            answers: BTreeMap::new(),
            spent: BTreeMap::new(),
            per_model: BTreeMap::new(),
            checked: BTreeMap::new(),
            violations: Vec::new(),
            violation_count: 0,
            slowest: (Duration::ZERO, String::with_capacity(SLOWEST_ROOM + 4)),
            impostor: vec![0; 1024],
            trace: std::env::var_os("FUZZ_TRACE").is_some(),
            names: 0,
            resync: None,
            careful: false,
            huge_steps: 0,
        }
    }

    fn checked(&mut self, invariant: &'static str) {
        *self.checked.entry(invariant).or_default() += 1;
    }

    fn violation(&mut self, slot: Option<usize>, text: String) {
        self.violation_count += 1;
        if self.violations.len() < 40 {
            let model = slot.map_or("-".to_string(), |i| self.slots[i].fmu.model.clone());
            self.violations.push(format!(
                "seed {:#x}, iteration {}, call {} ({model}): {text}",
                self.seed, self.iteration, self.calls
            ));
        }
        if slot.is_some() {
            self.resync = slot;
        }
    }

    /// Makes one FFI call on slot `i` (or on no instance): applies the state table, checks the
    /// status against `expect` (the answers possible where the table allows the call) and the
    /// log, and moves the shadow to the error state after fmi2Error.
    fn call(
        &mut self,
        i: Option<usize>,
        function: &'static str,
        what: &dyn Fn() -> String,
        expect: &[fmi2Status],
        f: impl FnOnce() -> fmi2Status,
    ) -> fmi2Status {
        let allowed = i.map_or(true, |i| standard_allows(function, self.slots[i].now.phase));
        let expect: &[fmi2Status] = if allowed { expect } else { &[fmi2Error] };
        if self.trace {
            eprintln!("[{}] {} {}", self.calls, i.map_or("-".into(), |i| self.slots[i].name.clone()), what());
        }
        let began = Instant::now();
        let status = f();
        let took = began.elapsed();
        if self.trace {
            eprintln!("    -> {}", name_of(status));
        }
        self.calls += 1;
        *self.answers.entry((function, status)).or_default() += 1;
        *self.spent.entry(function).or_default() += took;
        if let Some(i) = i {
            *self.per_model.entry(self.slots[i].fmu.model.as_str()).or_default() += 1;
        }
        // The description is made for every call, not just for a new slowest one: an allocation
        // that depends on timing would change which addresses the FMU's states get, and with
        // them what a seed replays (freed addresses are reused).
        let described = format!("{}: {}", i.map_or("-", |i| self.slots[i].fmu.model.as_str()), what());
        if took > self.slowest.0 {
            self.slowest.0 = took;
            self.slowest.1.clear();
            self.slowest.1.push_str(&described[..described.len().min(SLOWEST_ROOM)]);
        }
        drop(described);
        if !matches!(status, fmi2OK | fmi2Warning | fmi2Discard | fmi2Error) {
            self.violation(i, format!("{} answered {status}, not a status an FMU may return here", what()));
        } else if !expect.contains(&status) {
            let phase = i.map(|i| self.slots[i].now.phase);
            let errors = i.map(|i| self.slots[i].log.errors()).unwrap_or_default();
            self.violation(
                i,
                format!(
                    "{} in {phase:?} answered {}, expected {:?}; errors logged: {errors:?}",
                    what(),
                    name_of(status),
                    expect.iter().map(|&s| name_of(s)).collect::<Vec<_>>()
                ),
            );
        }
        if let Some(i) = i {
            let records = self.slots[i].log.records();
            self.slots[i].log.clear();
            let slot = &self.slots[i];
            let errors = records.iter().filter(|r| r.status == fmi2Error || r.category == "logStatusError").count();
            let explained = records.iter().any(|r| r.status == fmi2Error && r.category == "logStatusError");
            let strangers = records
                .iter()
                .filter(|r| r.environment != slot.log.environment() || r.instance_name != slot.name)
                .count();
            if status == fmi2Error && !explained {
                self.violation(Some(i), format!("{}: fmi2Error without a logStatusError message", what()));
            } else if status != fmi2Error && errors > 0 && function != "fmi2Instantiate" {
                self.violation(
                    Some(i),
                    format!("{}: {} error messages with status {}: {records:?}", what(), errors, name_of(status)),
                );
            }
            if strangers > 0 {
                self.violation(Some(i), format!("{}: messages with a wrong environment or name: {records:?}", what()));
            }
            if status == fmi2Error && !matches!(function, "fmi2Reset" | "fmi2FreeInstance" | "fmi2Instantiate") {
                self.slots[i].now.phase = Error;
            }
        }
        status
    }

    /// One random operation.
    fn step(&mut self) {
        self.iteration += 1;
        if self.slots.len() < 2 || (self.slots.len() < MAX_SLOTS && self.rng.percent(2)) {
            self.instantiate();
        } else {
            // Mostly what a life cycle does next, with valid arguments (to get deep into the
            // state machine); otherwise any operation with any arguments.
            let i = self.rng.below(self.slots.len());
            let random = self.rng.percent(20);
            let op =
                if random { *self.rng.pick(ALL_OPS) } else { weighted(&mut self.rng, likely(self.slots[i].now.phase)) };
            self.careful = !random && self.rng.percent(85);
            if op == Instantiate {
                self.instantiate()
            } else {
                self.on(i, op)
            }
        }
        if let Some(i) = self.resync.take() {
            // The shadow of this instance can no longer be trusted: start over with a new one.
            self.free_instance(i, false);
        }
    }

    fn pick_model(&mut self) -> &'static Fmu {
        let models = models();
        Fmu::load(models[self.rng.below(models.len())])
    }

    fn instantiate(&mut self) {
        let fmu = self.pick_model();
        self.names += 1;
        let mut name = format!("fuzz {} #{}", fmu.model, self.names);
        let (mut guid, mut ty, mut functions) = (fmu.guid.clone(), fmi2CoSimulation, true);
        let mut valid = true;
        match self.rng.below(40) {
            0 => guid = self.pick_model().guid.clone(),
            1 => guid = "{00000000-0000-0000-0000-000000000000}".into(),
            // A plant serves Model Exchange too, but this fuzzer's shadow model is the
            // Co-Simulation machine: an ME instance of a plant is not made here (me.rs).
            2 if fmu.xml.contains("<ModelExchange") => ty = *self.rng.pick(&[2, u32::MAX]),
            2 => ty = *self.rng.pick(&[fmi2ModelExchange, 2, u32::MAX]),
            3 => name.clear(),
            4 => functions = false,
            _ => {}
        }
        valid &= guid == fmu.guid && ty == fmi2CoSimulation && !name.is_empty() && functions;
        let log = Arc::new(Log::default());
        let callbacks = log.counting_callbacks();
        let (c_name, c_guid) = (CString::new(name.clone()).unwrap(), CString::new(guid.clone()).unwrap());
        let logging = self.rng.percent(20);
        let what = || format!("fmi2Instantiate({name:?}, type {ty}, {guid}, functions: {functions}) of {}", fmu.model);
        if self.trace {
            eprintln!("[{}] {}", self.calls, what());
        }
        let c = unsafe {
            (fmu.api.fmi2Instantiate)(
                c_name.as_ptr(),
                ty,
                c_guid.as_ptr(),
                c"".as_ptr(),
                if functions { &callbacks } else { null() },
                fmi2False,
                if logging { fmi2True } else { fmi2False },
            )
        };
        self.calls += 1;
        *self.answers.entry(("fmi2Instantiate", if c.is_null() { fmi2Error } else { fmi2OK })).or_default() += 1;
        if c.is_null() == valid {
            self.violation(None, format!("{}: returned {c:?}", what()));
        }
        if c.is_null() {
            if functions
                && !log
                    .records()
                    .iter()
                    .any(|r| r.category == "logStatusError" && r.message.contains("fmi2Instantiate"))
            {
                self.violation(None, format!("{}: refused without a logStatusError message", what()));
            }
            return;
        }
        if !valid {
            unsafe { (fmu.api.fmi2FreeInstance)(c) };
            return;
        }
        log.clear();
        let now = Snap { phase: Instantiated, time: 0.0, start: 0.0, tainted: false };
        self.slots.push(Slot { fmu, born: self.names, name, log, c, now, states: States::default() });
    }

    fn free_instance(&mut self, i: usize, counted: bool) {
        let slot = self.slots.swap_remove(i);
        if counted {
            self.calls += 1;
            *self.answers.entry(("fmi2FreeInstance", fmi2OK)).or_default() += 1;
        }
        unsafe { (slot.fmu.api.fmi2FreeInstance)(slot.c) };
        self.dead.extend(slot.states.keys());
        self.trim();
    }

    fn trim(&mut self) {
        if self.dead.len() > 64 {
            self.dead.drain(..self.dead.len() - 64);
        }
        if self.blobs.len() > 32 {
            self.blobs.drain(..self.blobs.len() - 32);
        }
    }

    /// A state pointer from the pool: the slot's own live states, freed ones, other instances'
    /// live states (of any model), and NULL.
    fn pool_state(&mut self, i: usize) -> usize {
        let own: Vec<usize> = self.slots[i].states.keys().copied().collect();
        match self.rng.below(10) {
            0..=5 if !own.is_empty() => *self.rng.pick(&own),
            6 if !self.dead.is_empty() => {
                // A freed address the allocator has since given to a new state is that state
                // now: an address that was never a state stands in for it, so that a seed
                // replays the same calls whatever addresses the allocator hands out.
                let address = *self.rng.pick(&self.dead);
                if self.any_live(address) {
                    self.impostor.as_ptr() as usize + 8
                } else {
                    address
                }
            }
            7 => {
                let others: Vec<usize> = self
                    .slots
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != i)
                    .flat_map(|(_, s)| s.states.keys().copied())
                    .collect();
                if others.is_empty() {
                    0
                } else {
                    *self.rng.pick(&others)
                }
            }
            _ => 0,
        }
    }

    fn any_live(&self, address: usize) -> bool {
        self.slots.iter().any(|s| s.states.contains_key(&address))
    }

    /// Value references for an accessor of Real (or Integer) variables: mostly of that type,
    /// sometimes unknown or of the other type.
    fn vrs(&mut self, fmu: &'static Fmu, real: bool) -> Vec<u32> {
        let n = *self.rng.pick(&[0, 1, 1, 1, 2, 2, 3, 5]);
        let of_type: Vec<u32> =
            fmu.variables.iter().filter(|v| if real { v.is_real() } else { v.is_integer() }).map(|v| v.vr).collect();
        (0..n)
            .map(|_| match self.rng.below(10) {
                0 => fmu.roles().unknown_vr + self.rng.below(3) as u32,
                1 => fmu.variables[self.rng.below(fmu.variables.len())].vr,
                _ if of_type.is_empty() => fmu.roles().unknown_vr,
                _ => *self.rng.pick(&of_type),
            })
            .collect()
    }

    fn variable(fmu: &'static Fmu, vr: u32, real: bool) -> Option<&'static ScalarVariable> {
        fmu.variables.iter().find(|v| v.vr == vr && if real { v.is_real() } else { v.is_integer() })
    }

    /// Makes the call `op` on slot `i`'s instance (one method per kind of call).
    fn on(&mut self, i: usize, op: Op) {
        match op {
            Instantiate => unreachable!(),
            FreeInstance => self.free_instance(i, true),
            SetDebugLogging => self.op_set_debug_logging(i),
            SetupExperiment => self.op_setup_experiment(i),
            EnterInitializationMode => self.op_enter_initialization_mode(i),
            ExitInitializationMode => self.op_exit_initialization_mode(i),
            Terminate => self.op_terminate(i),
            Reset => self.op_reset(i),
            GetReal | GetInteger => self.op_get_real_or_integer(i, op),
            GetBooleanOrString | SetBooleanOrString => self.op_boolean_or_string(i, op),
            SetReal => self.op_set_real(i),
            SetInteger => self.op_set_integer(i),
            DoStep => self.op_do_step(i),
            CancelStep => self.op_cancel_step(i),
            NotProvided => self.op_not_provided(i),
            Status => self.op_status(i),
            GetFmuState => self.op_get_fmu_state(i),
            SetFmuState => self.op_set_fmu_state(i),
            FreeFmuState => self.op_free_fmu_state(i),
            Serialize => self.op_serialize(i),
            Deserialize => self.deserialize(i),
            Probe => self.op_probe(i),
            NoComponent => self.op_no_component(i),
            NoInstance => self.op_no_instance(i),
        }
    }

    fn op_set_debug_logging(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        let mut names: Vec<CString> = Vec::new();
        let mut valid = true;
        for _ in 0..self.rng.below(4) {
            if self.rng.percent(10) {
                names.push(CString::new("logEverything").unwrap());
                valid = false;
            } else {
                names.push(CString::new(self.rng.pick(&fmu.log_categories).as_str()).unwrap());
            }
        }
        let mut pointers: Vec<fmi2String> = names.iter().map(|n| n.as_ptr()).collect();
        if self.rng.percent(3) {
            pointers.push(null());
            valid = false;
        }
        let on = if self.rng.percent(50) { fmi2True } else { fmi2False };
        let (ptr, n) =
            if pointers.is_empty() && self.rng.percent(50) { (null(), 0) } else { (pointers.as_ptr(), pointers.len()) };
        let what = || format!("fmi2SetDebugLogging({on}, {names:?}, NULL entry: {})", pointers.len() > names.len());
        self.call(Some(i), "fmi2SetDebugLogging", &what, &[if valid { fmi2OK } else { fmi2Error }], || unsafe {
            (api.fmi2SetDebugLogging)(c, on, n, ptr)
        });
    }

    fn op_setup_experiment(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        let careful = self.careful;
        let tol_defined = self.rng.percent(50);
        let tol =
            if careful || self.rng.percent(80) { 10f64.powf(self.rng.uniform(-12.0, -2.0)) } else { self.rng.real() };
        let start = match self.rng.below(10) {
            0..=5 => 0.0,
            6..=7 => self.rng.uniform(-100.0, 100.0),
            _ if careful => self.rng.uniform(0.0, 1e3),
            _ => self.rng.real(),
        };
        let stop_defined = self.rng.percent(30);
        let stop = if careful || self.rng.percent(80) { start + self.rng.uniform(0.0, 10.0) } else { self.rng.real() };
        let valid = (!tol_defined || (tol.is_finite() && tol > 0.0 && tol < 1.0))
            && start.is_finite()
            && (!stop_defined || stop >= start); // +inf stopTime means "no end"
        let what =
            || format!("fmi2SetupExperiment(tol {tol_defined}/{tol}, start {start}, stop {stop_defined}/{stop})");
        let flag = |b| if b { fmi2True } else { fmi2False };
        let status =
            self.call(Some(i), "fmi2SetupExperiment", &what, &[if valid { fmi2OK } else { fmi2Error }], || unsafe {
                (api.fmi2SetupExperiment)(c, flag(tol_defined), tol, start, flag(stop_defined), stop)
            });
        if status == fmi2OK {
            let now = &mut self.slots[i].now;
            (now.start, now.time) = (start, start);
            now.tainted |= start.abs() > SANE_TIME;
        }
    }

    fn op_enter_initialization_mode(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        if self.call(
            Some(i),
            "fmi2EnterInitializationMode",
            &|| "fmi2EnterInitializationMode".into(),
            &[fmi2OK],
            || unsafe { (api.fmi2EnterInitializationMode)(c) },
        ) == fmi2OK
        {
            let now = &mut self.slots[i].now;
            (now.phase, now.time) = (InitializationMode, now.start);
        }
    }

    fn op_exit_initialization_mode(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        // Fails if the parameters set do not make a valid model.
        if self.call(
            Some(i),
            "fmi2ExitInitializationMode",
            &|| "fmi2ExitInitializationMode".into(),
            &[fmi2OK, fmi2Error],
            || unsafe { (api.fmi2ExitInitializationMode)(c) },
        ) == fmi2OK
        {
            self.slots[i].now.phase = StepComplete;
        }
    }

    fn op_terminate(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        if self
            .call(Some(i), "fmi2Terminate", &|| "fmi2Terminate".into(), &[fmi2OK], || unsafe { (api.fmi2Terminate)(c) })
            == fmi2OK
        {
            self.slots[i].now.phase = Terminated;
        }
    }

    fn op_reset(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        if self.call(Some(i), "fmi2Reset", &|| "fmi2Reset".into(), &[fmi2OK], || unsafe { (api.fmi2Reset)(c) })
            == fmi2OK
        {
            self.slots[i].now = Snap { phase: Instantiated, time: 0.0, start: 0.0, tainted: false };
        }
    }

    fn op_get_real_or_integer(&mut self, i: usize, op: Op) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        let real = op == GetReal;
        let mut vrs = self.vrs(fmu, real);
        if self.careful {
            vrs.retain(|&vr| Self::variable(fmu, vr, real).is_some());
        }
        let null_vr = !self.careful && !vrs.is_empty() && self.rng.percent(2);
        let null_value = !self.careful && !vrs.is_empty() && self.rng.percent(2);
        let known = vrs.iter().all(|&vr| Self::variable(fmu, vr, real).is_some());
        // Insane inputs or parameters can make an output non-finite: the FMU then refuses
        // the read (fmi2Error) rather than hand out inf or NaN.
        let tainted = self.slots[i].now.tainted && !vrs.is_empty();
        let expect: &[fmi2Status] = if null_vr || null_value || !known {
            &[fmi2Error]
        } else if tainted {
            &[fmi2OK, fmi2Error]
        } else {
            &[fmi2OK]
        };
        let (mut reals, mut ints) = (vec![f64::NAN; vrs.len()], vec![-7; vrs.len()]);
        let vr_ptr = if null_vr { null() } else { vrs.as_ptr() };
        let what = || {
            format!(
                "fmi2Get{}({vrs:?}, NULL vr {null_vr}, NULL value {null_value})",
                if real { "Real" } else { "Integer" }
            )
        };
        let status = if real {
            let v = if null_value { null_mut() } else { reals.as_mut_ptr() };
            self.call(Some(i), "fmi2GetReal", &what, expect, || unsafe { (api.fmi2GetReal)(c, vr_ptr, vrs.len(), v) })
        } else {
            let v = if null_value { null_mut() } else { ints.as_mut_ptr() };
            self.call(Some(i), "fmi2GetInteger", &what, expect, || unsafe {
                (api.fmi2GetInteger)(c, vr_ptr, vrs.len(), v)
            })
        };
        let now = self.slots[i].now;
        if status == fmi2OK && real && now.phase != Error && !now.tainted && !vrs.is_empty() {
            self.checked("values finite");
            if reals.iter().any(|x| !x.is_finite()) {
                self.violation(Some(i), format!("{}: values {reals:?} in {:?}", what(), now.phase));
            }
        }
        if status == fmi2OK && !real {
            for (&vr, &x) in vrs.iter().zip(&ints) {
                let items = Self::variable(fmu, vr, false).map_or(0, |v| v.items) as i32;
                if items > 0 && !(1..=items).contains(&x) {
                    self.violation(Some(i), format!("{}: {x} is not an item", what()));
                }
            }
        }
    }

    fn op_boolean_or_string(&mut self, i: usize, op: Op) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        // Our models have no Boolean or String variables: only an empty request works.
        let n = *self.rng.pick(&[0, 0, 1, 2]);
        let vrs: Vec<u32> = (0..n).map(|_| self.rng.below(40) as u32).collect();
        let expect = if n == 0 { fmi2OK } else { fmi2Error };
        let (mut booleans, mut strings) = ([fmi2False; 2], [null(); 2]);
        let which = self.rng.percent(50);
        let function = match (op == GetBooleanOrString, which) {
            (true, true) => "fmi2GetBoolean",
            (true, false) => "fmi2GetString",
            (false, true) => "fmi2SetBoolean",
            (false, false) => "fmi2SetString",
        };
        let what = || format!("{function}({vrs:?})");
        self.call(Some(i), function, &what, &[expect], || unsafe {
            match function {
                "fmi2GetBoolean" => (api.fmi2GetBoolean)(c, vrs.as_ptr(), n, booleans.as_mut_ptr()),
                "fmi2GetString" => (api.fmi2GetString)(c, vrs.as_ptr(), n, strings.as_mut_ptr()),
                "fmi2SetBoolean" => (api.fmi2SetBoolean)(c, vrs.as_ptr(), n, booleans.as_ptr()),
                _ => (api.fmi2SetString)(c, vrs.as_ptr(), n, strings.as_ptr()),
            }
        });
    }

    fn op_set_real(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        let phase = self.slots[i].now.phase;
        let candidates: Vec<&'static ScalarVariable> = {
            let inputs: Vec<_> = fmu.variables.iter().filter(|v| v.causality == "input" && v.is_real()).collect();
            let parameters: Vec<_> =
                fmu.variables.iter().filter(|v| v.causality == "parameter" && v.is_real()).collect();
            if inputs.is_empty() && parameters.is_empty() {
                return;
            }
            // A source FMU has no inputs: its parameters are all there is to set.
            let careful = self.careful && !inputs.is_empty();
            (0..*self.rng.pick(&[1, 1, 1, 2, 3]))
                .map(|_| {
                    if !inputs.is_empty() && (careful || self.rng.percent(65) || parameters.is_empty()) {
                        *self.rng.pick(&inputs)
                    } else {
                        *self.rng.pick(&parameters)
                    }
                })
                .collect()
        };
        let mut vrs: Vec<u32> = candidates.iter().map(|v| v.vr).collect();
        if !self.careful && self.rng.percent(8) {
            vrs.extend(self.vrs(fmu, true)); // anything: outputs, unknown, integer vrs
        }
        let values: Vec<f64> = vrs
            .iter()
            .map(|&vr| {
                let start = Self::variable(fmu, vr, true).and_then(|v| v.start).unwrap_or(0.0);
                match self.rng.below(10) {
                    _ if self.careful => self.rng.uniform(-0.5, 0.5),
                    0..=3 => self.rng.real(),
                    4..=5 => start * self.rng.uniform(0.5, 1.5),
                    _ => self.rng.uniform(-1.0, 1.0),
                }
            })
            .collect();
        let null_array = !self.careful && self.rng.percent(2);
        let rows: Vec<Option<&ScalarVariable>> = vrs.iter().map(|&vr| Self::variable(fmu, vr, true)).collect();
        let certain_error = null_array
            || rows.iter().zip(&values).any(|(v, &x)| match v {
                None => true,
                Some(v) => {
                    !x.is_finite()
                        || !matches!(v.causality.as_str(), "input" | "parameter")
                        || (phase == StepComplete && v.causality == "parameter" && v.variability == "fixed")
                        || v.min.is_some_and(|m| x < m)
                        || v.max.is_some_and(|m| x > m)
                }
            });
        let certain_ok = !certain_error && rows.iter().all(|v| v.is_some_and(|v| v.causality == "input"));
        let expect: &[fmi2Status] = if certain_error {
            &[fmi2Error]
        } else if certain_ok {
            &[fmi2OK]
        } else {
            &[fmi2OK, fmi2Error]
        };
        let what = || format!("fmi2SetReal({vrs:?} = {values:?}, NULL: {null_array})");
        let v = if null_array { null() } else { values.as_ptr() };
        if self
            .call(Some(i), "fmi2SetReal", &what, expect, || unsafe { (api.fmi2SetReal)(c, vrs.as_ptr(), vrs.len(), v) })
            == fmi2OK
        {
            self.slots[i].now.tainted |= !values.iter().all(|&x| sane(x));
        }
    }

    fn op_set_integer(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        let phase = self.slots[i].now.phase;
        let vrs = self.vrs(fmu, false);
        let values: Vec<i32> = vrs
            .iter()
            .map(|&vr| {
                let items = Self::variable(fmu, vr, false).map_or(1, |v| v.items.max(1)) as i32;
                if self.careful || self.rng.percent(75) {
                    1 + self.rng.below(items as usize) as i32
                } else {
                    *self.rng.pick(&[0, -1, items + 1, i32::MIN, i32::MAX])
                }
            })
            .collect();
        let ok = vrs.iter().zip(&values).all(|(&vr, &x)| {
            Self::variable(fmu, vr, false)
                .is_some_and(|v| x >= 1 && x as usize <= v.items && standard_may_set(v, phase))
        });
        let what = || format!("fmi2SetInteger({vrs:?} = {values:?})");
        self.call(Some(i), "fmi2SetInteger", &what, &[if ok { fmi2OK } else { fmi2Error }], || unsafe {
            (api.fmi2SetInteger)(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        });
    }

    fn op_do_step(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        let now = self.slots[i].now;
        let t = match self.rng.below(100) {
            _ if self.careful => now.time,
            0..=84 => now.time,
            85..=89 => now.time + now.time.abs().max(1.0) * 1e-12,
            90..=94 => now.time + self.rng.uniform(-1.0, 1.0),
            _ => self.rng.real(),
        };
        let h = if self.careful {
            fmu.step_size * self.rng.uniform(0.5, 2.0)
        } else {
            self.rng.step(fmu.step_size, self.huge_steps > 0)
        };
        if h > 1e3 && h.is_finite() {
            self.huge_steps = self.huge_steps.saturating_sub(1);
        }
        let certain_error = !(h.is_finite() && h > 0.0 && point_matches(t, now.time));
        let what = || format!("fmi2DoStep(t = {t:e}, h = {h:e}) at time {:e}", now.time);
        let expect: &[fmi2Status] = if certain_error { &[fmi2Error] } else { &[fmi2OK, fmi2Error] };
        if self.call(Some(i), "fmi2DoStep", &what, expect, || unsafe { (api.fmi2DoStep)(c, t, h, fmi2True) }) == fmi2OK
        {
            let now = &mut self.slots[i].now;
            now.time = t + h;
            now.tainted |= now.time.abs() > SANE_TIME;
        }
    }

    fn op_cancel_step(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        self.call(Some(i), "fmi2CancelStep", &|| "fmi2CancelStep".into(), &[fmi2Error], || unsafe {
            (api.fmi2CancelStep)(c)
        });
    }

    fn op_not_provided(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        let (mut unknown, known, dv, order) = ([self.rng.below(30) as u32], [self.rng.below(30) as u32], [1.0], [1]);
        // A plant provides directional derivatives: ask it for an unknown no variable is.
        if fmu.provides("fmi2GetDirectionalDerivative") {
            unknown[0] += 1000;
        }
        let mut out = [0.0];
        let k = self.rng.below(3);
        let function =
            ["fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives"][k];
        self.call(Some(i), function, &|| function.to_string(), &[fmi2Error], || unsafe {
            match k {
                0 => (api.fmi2GetDirectionalDerivative)(
                    c,
                    unknown.as_ptr(),
                    1,
                    known.as_ptr(),
                    1,
                    dv.as_ptr(),
                    out.as_mut_ptr(),
                ),
                1 => (api.fmi2SetRealInputDerivatives)(c, known.as_ptr(), 1, order.as_ptr(), dv.as_ptr()),
                _ => (api.fmi2GetRealOutputDerivatives)(c, unknown.as_ptr(), 1, order.as_ptr(), out.as_mut_ptr()),
            }
        });
    }

    fn op_status(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        let kind = if self.rng.percent(95) { *self.rng.pick(&KINDS) } else { self.rng.next_u64() as u32 | 4 };
        let k = self.rng.below(5);
        let function = [
            "fmi2GetStatus",
            "fmi2GetRealStatus",
            "fmi2GetIntegerStatus",
            "fmi2GetBooleanStatus",
            "fmi2GetStringStatus",
        ][k];
        let has_value = matches!((k, kind), (1, fmi2LastSuccessfulTime) | (3, fmi2Terminated));
        let expect = if kind > fmi2Terminated {
            fmi2Error
        } else if has_value {
            fmi2OK
        } else {
            fmi2Discard
        };
        let (mut status_value, mut real, mut int, mut boolean, mut string) = (fmi2Fatal, f64::NAN, -1, 7, null());
        let what = || format!("{function}(kind {kind})");
        let status = self.call(Some(i), function, &what, &[expect], || unsafe {
            match k {
                0 => (api.fmi2GetStatus)(c, kind, &mut status_value),
                1 => (api.fmi2GetRealStatus)(c, kind, &mut real),
                2 => (api.fmi2GetIntegerStatus)(c, kind, &mut int),
                3 => (api.fmi2GetBooleanStatus)(c, kind, &mut boolean),
                _ => (api.fmi2GetStringStatus)(c, kind, &mut string),
            }
        });
        let time = self.slots[i].now.time;
        if status == fmi2OK && k == 1 {
            self.checked("fmi2LastSuccessfulTime = shadow time");
        }
        if status == fmi2OK && k == 1 && real.to_bits() != time.to_bits() {
            self.violation(Some(i), format!("fmi2LastSuccessfulTime = {real:e}, the shadow's time is {time:e}"));
        }
        if status == fmi2OK && k == 3 && boolean != fmi2False {
            self.violation(Some(i), format!("fmi2Terminated = {boolean}"));
        }
    }

    fn op_get_fmu_state(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        let existing =
            if self.slots[i].states.len() >= MAX_STATES || self.rng.percent(35) { self.pool_state(i) } else { 0 };
        let own = self.slots[i].states.contains_key(&existing);
        let null_pointer = self.rng.percent(2);
        let expect = if null_pointer || (existing != 0 && !own) { fmi2Error } else { fmi2OK };
        let mut state = existing as fmi2FMUstate;
        let what = || format!("fmi2GetFMUstate(*FMUstate = {existing:#x}, own: {own}, NULL: {null_pointer})");
        let p = if null_pointer { null_mut() } else { &mut state as *mut fmi2FMUstate };
        let snap = self.slots[i].now;
        if self.call(Some(i), "fmi2GetFMUstate", &what, &[expect], || unsafe { (api.fmi2GetFMUstate)(c, p) }) == fmi2OK
        {
            let got = state as usize;
            if (own && got != existing) || (!own && (got == 0 || self.any_live(got))) {
                self.violation(Some(i), format!("{}: returned {got:#x}", what()));
            }
            self.slots[i].states.insert(got, snap);
        }
        if self.slots[i].states.len() > MAX_STATES {
            let first = *self.slots[i].states.keys().next().unwrap();
            self.free_state(i, first);
        }
    }

    fn op_set_fmu_state(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        let own = self.slots[i].states.keys().copied().collect::<Vec<_>>();
        let state = if self.careful && !own.is_empty() { *self.rng.pick(&own) } else { self.pool_state(i) };
        let snap = self.slots[i].states.get(&state).copied();
        let what = || format!("fmi2SetFMUstate({state:#x}, own: {})", snap.is_some());
        if self.call(Some(i), "fmi2SetFMUstate", &what, &[if snap.is_some() { fmi2OK } else { fmi2Error }], || unsafe {
            (api.fmi2SetFMUstate)(c, state as fmi2FMUstate)
        }) == fmi2OK
        {
            if let Some(snap) = snap {
                self.slots[i].now = snap;
            }
        }
    }

    fn op_free_fmu_state(&mut self, i: usize) {
        let state = self.pool_state(i);
        self.free_state(i, state);
    }

    fn op_serialize(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        let state = self.pool_state(i);
        let snap = self.slots[i].states.get(&state).copied();
        let expect = if snap.is_some() { fmi2OK } else { fmi2Error };
        let mut size = usize::MAX;
        let what = || format!("fmi2SerializedFMUstateSize({state:#x}, own: {})", snap.is_some());
        if self.call(Some(i), "fmi2SerializedFMUstateSize", &what, &[expect], || unsafe {
            (api.fmi2SerializedFMUstateSize)(c, state as fmi2FMUstate, &mut size)
        }) != fmi2OK
        {
            return;
        }
        let room = match self.rng.below(10) {
            0 => size.saturating_sub(1 + self.rng.below(size)),
            1 => size + self.rng.below(64),
            _ => size,
        };
        let mut bytes = vec![0u8; room];
        let phase = self.slots[i].now.phase;
        let what = || format!("fmi2SerializeFMUstate({state:#x}, room {room} for {size})");
        let expect = if room >= size { fmi2OK } else { fmi2Error };
        if self.call(Some(i), "fmi2SerializeFMUstate", &what, &[expect], || unsafe {
            (api.fmi2SerializeFMUstate)(c, state as fmi2FMUstate, bytes.as_mut_ptr().cast(), room)
        }) == fmi2OK
        {
            bytes.truncate(size);
            let snap = snap.expect("own state");
            match blob_snap(&bytes, snap.tainted) {
                Some(read) if read.phase == snap.phase && read.time.to_bits() == snap.time.to_bits() => {
                    self.blobs.push(Blob { model: fmu.model.as_str(), bytes, snap });
                    self.trim();
                }
                read => self.violation(
                    Some(i),
                    format!("{}: the blob holds {read:?}, the shadow {snap:?} (instance in {phase:?})", what()),
                ),
            }
        }
    }

    fn op_probe(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c = self.slots[i].c;
        // fmi2GetFMUstate + fmi2SerializeFMUstate + fmi2FreeFMUstate, allowed in every
        // state: the state machine state and the time, as the FMU has them.
        let slot = &self.slots[i];
        let records = slot.log.len();
        let mut state: fmi2FMUstate = null_mut();
        let got = unsafe { (api.fmi2GetFMUstate)(c, &mut state) };
        let blob = if got == fmi2OK { slot.fmu_blob(state) } else { None };
        let freed = if got == fmi2OK { unsafe { (api.fmi2FreeFMUstate)(c, &mut state) } } else { fmi2Error };
        slot.log.truncate(records);
        let now = slot.now;
        self.calls += 4;
        self.checked("state and time = shadow (probe)");
        match blob.as_deref().and_then(|b| blob_snap(b, false)) {
            // An instance whose insane values made an output non-finite is in error, and
            // its state cannot be serialized (the framework refuses such a blob, with the
            // reason): nothing to compare.
            None if got == fmi2OK && freed == fmi2OK && now.tainted && now.phase == Error => {}
            Some(read)
                if got == fmi2OK
                    && freed == fmi2OK
                    && read.phase == now.phase
                    && read.time.to_bits() == now.time.to_bits() => {}
            read => self.violation(
                Some(i),
                format!("probe: the FMU is in {read:?} (statuses {got}, {freed}), the shadow says {now:?}"),
            ),
        }
    }

    fn op_no_component(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let c: fmi2Component = if self.rng.percent(50) { null_mut() } else { self.impostor.as_mut_ptr().cast() };
        let k = self.rng.below(3);
        let function = ["fmi2DoStep", "fmi2GetReal", "fmi2Reset"][k];
        let what = || format!("{function} on {c:?}, which is no component");
        // The refusal is told to the latest instance of this FMU made on this thread.
        let witness = (0..self.slots.len())
            .filter(|&j| std::ptr::eq(self.slots[j].fmu, fmu))
            .max_by_key(|&j| self.slots[j].born)
            .expect("slot i is one");
        let before = self.slots[witness].log.len();
        self.call(None, function, &what, &[fmi2Error], || unsafe {
            match k {
                0 => (api.fmi2DoStep)(c, 0.0, 1e-3, fmi2True),
                1 => (api.fmi2GetReal)(c, [0u32].as_ptr(), 1, &mut 0.0),
                _ => (api.fmi2Reset)(c),
            }
        });
        unsafe { (api.fmi2FreeInstance)(c) };
        let records = self.slots[witness].log.records();
        let told = records[before..]
            .iter()
            .filter(|r| {
                r.category == "logStatusError"
                    && (r.message.contains("is not a live instance") || r.message.contains("the component is NULL"))
            })
            .count();
        if told != 2 || records.len() != before + 2 {
            self.violation(
                Some(witness),
                format!(
                    "{}: expected two refusals in this thread's latest instance's log, got {:?}",
                    what(),
                    &records[before..]
                ),
            );
        }
        self.slots[witness].log.truncate(before);
        if self.impostor.iter().any(|&w| w != 0) {
            self.violation(None, "an FMU wrote through a pointer that is no component".into());
        }
    }

    fn op_no_instance(&mut self, i: usize) {
        let fmu = self.slots[i].fmu;
        let api = &fmu.api;
        let (platform, version) =
            unsafe { (CStr::from_ptr((api.fmi2GetTypesPlatform)()), CStr::from_ptr((api.fmi2GetVersion)())) };
        self.calls += 2;
        if platform != c"default" || version != c"2.0" {
            self.violation(None, format!("fmi2GetTypesPlatform {platform:?}, fmi2GetVersion {version:?}"));
        }
    }

    fn free_state(&mut self, i: usize, state: usize) {
        let (fmu, c) = (self.slots[i].fmu, self.slots[i].c);
        let own = self.slots[i].states.contains_key(&state);
        let mut pointer = state as fmi2FMUstate;
        let expect = if own || state == 0 { fmi2OK } else { fmi2Error };
        let what = || format!("fmi2FreeFMUstate({state:#x}, own: {own})");
        if self.call(Some(i), "fmi2FreeFMUstate", &what, &[expect], || unsafe {
            (fmu.api.fmi2FreeFMUstate)(c, &mut pointer)
        }) == fmi2OK
        {
            if !pointer.is_null() {
                self.violation(Some(i), format!("{}: *FMUstate left {pointer:?}", what()));
            }
            if self.slots[i].states.remove(&state).is_some() {
                self.dead.push(state);
                self.trim();
            }
        }
    }

    /// fmi2DeSerializeFMUstate of a blob from the pool, as it is or altered.
    fn deserialize(&mut self, i: usize) {
        let (fmu, c) = (self.slots[i].fmu, self.slots[i].c);
        if self.blobs.is_empty() {
            return;
        }
        let mine: Vec<usize> = (0..self.blobs.len()).filter(|&k| self.blobs[k].model == fmu.model).collect();
        let k = if self.careful && !mine.is_empty() { *self.rng.pick(&mine) } else { self.rng.below(self.blobs.len()) };
        let (model, mut bytes, snap) = (self.blobs[k].model, self.blobs[k].bytes.clone(), self.blobs[k].snap);
        let original = bytes.clone();
        let mut resealed = false;
        match self.rng.below(10) {
            _ if self.careful => {}
            0..=5 => {}
            6 => {
                let at = self.rng.below(bytes.len());
                bytes[at] ^= 1 << self.rng.below(8);
            }
            7 => bytes.truncate(self.rng.below(bytes.len())),
            8 => {
                if self.rng.percent(50) {
                    bytes.push(self.rng.next_u64() as u8);
                } else {
                    bytes = (0..self.rng.below(600)).map(|_| self.rng.next_u64() as u8).collect();
                }
            }
            _ => {
                // Altered content behind a valid checksum: only the content checks stand guard.
                let at = 12 + self.rng.below(bytes.len().saturating_sub(16).max(1));
                bytes[at] = self.rng.next_u64() as u8;
                let body = bytes.len() - 4;
                let crc = crc32(&bytes[..body]);
                bytes[body..].copy_from_slice(&crc.to_le_bytes());
                resealed = true;
            }
        }
        let same = bytes == original;
        let ours = model == fmu.model;
        self.checked(match (ours, same, resealed) {
            (false, ..) => "another model's blob refused",
            (true, true, _) => "own unaltered blob accepted",
            (true, false, false) => "altered blob refused",
            (true, false, true) => "resealed blob: no crash",
        });
        let expect: &[fmi2Status] = if !ours || (!same && !resealed) {
            &[fmi2Error]
        } else if same {
            &[fmi2OK]
        } else {
            &[fmi2OK, fmi2Error]
        };
        let existing = if self.rng.percent(30) { self.pool_state(i) } else { 0 };
        let own = self.slots[i].states.contains_key(&existing);
        let mut state = existing as fmi2FMUstate;
        let what = || {
            format!("fmi2DeSerializeFMUstate({} bytes of a {model} blob, unaltered: {same}, resealed: {resealed}, into {existing:#x} own: {own})", bytes.len())
        };
        if self.call(Some(i), "fmi2DeSerializeFMUstate", &what, expect, || unsafe {
            (fmu.api.fmi2DeSerializeFMUstate)(c, bytes.as_ptr().cast(), bytes.len(), &mut state)
        }) == fmi2OK
        {
            // Always a new state (FMI 2.0: "constructs a copy"); the one passed in stays live.
            let got = state as usize;
            if got == 0 || self.any_live(got) {
                self.violation(Some(i), format!("{}: returned {got:#x}", what()));
            }
            let read = if same { Some(snap) } else { blob_snap(&bytes, true) };
            match read {
                Some(snap) => {
                    self.slots[i].states.insert(got, snap);
                }
                None => self.violation(Some(i), format!("{}: accepted a blob without a readable state", what())),
            }
        } else if state as usize != existing {
            self.violation(Some(i), format!("{}: a rejected call wrote *FMUstate", what()));
        }
    }

    fn report(&self, elapsed: Duration) -> String {
        let mut by_function: BTreeMap<&str, [u64; 3]> = BTreeMap::new();
        for (&(function, status), &n) in &self.answers {
            let column = match status {
                fmi2OK => 0,
                fmi2Discard => 1,
                _ => 2,
            };
            by_function.entry(function).or_default()[column] += n;
        }
        let table: Vec<String> = by_function
            .iter()
            .map(|(f, [ok, discard, error])| {
                let ms = self.spent.get(f).map_or(0.0, |d| d.as_secs_f64() * 1e3);
                format!("  {f:<30} OK {ok:>8}  Discard {discard:>7}  Error {error:>8}  {ms:>9.1} ms")
            })
            .collect();
        format!(
            "fuzz: seed {:#x}: {} calls ({} operations) in {:.2} s = {:.0} calls/s; calls by model {:?}; {} invariant violations; slowest call {:.1} ms: {}\nchecked besides status and log: {:?}\n{}",
            self.seed,
            self.calls,
            self.iteration,
            elapsed.as_secs_f64(),
            self.calls as f64 / elapsed.as_secs_f64(),
            self.per_model,
            self.violation_count,
            self.slowest.0.as_secs_f64() * 1e3,
            self.slowest.1,
            self.checked,
            table.join("\n")
        )
    }
}

impl Slot {
    /// Serializes one of its states (for the probe), without the shadow.
    fn fmu_blob(&self, state: fmi2FMUstate) -> Option<Vec<u8>> {
        let api = &self.fmu.api;
        let mut size = 0;
        if unsafe { (api.fmi2SerializedFMUstateSize)(self.c, state, &mut size) } != fmi2OK {
            return None;
        }
        let mut bytes = vec![0u8; size];
        (unsafe { (api.fmi2SerializeFMUstate)(self.c, state, bytes.as_mut_ptr().cast(), size) } == fmi2OK)
            .then_some(bytes)
    }
}

/// Runs `calls` FFI calls from `seed`; returns the fuzzer for its figures.
fn fuzz(seed: u64, calls: u64) -> (Fuzzer, Duration) {
    for model in models() {
        Fmu::load(model); // builds outside the timing
    }
    let memory_before = memory_calls();
    let began = Instant::now();
    let mut f = Fuzzer::new(seed);
    // The short run keeps h <= 3 s; a long one makes one huge step per 50 000 calls.
    f.huge_steps = calls / 50_000;
    while f.calls < calls {
        f.step();
    }
    while !f.slots.is_empty() {
        f.free_instance(0, true);
    }
    let elapsed = began.elapsed();
    let memory = memory_calls();
    if memory != memory_before {
        f.violation(None, format!("allocateMemory/freeMemory were called: {memory_before:?} → {memory:?}"));
    }
    (f, elapsed)
}

fn seed() -> u64 {
    std::env::var("FUZZ_SEED").ok().map_or(0x5EED_F00D, |s| {
        let s = s.trim_start_matches("0x");
        u64::from_str_radix(s, 16).expect("FUZZ_SEED in hex")
    })
}

/// The bounded run of the suite: 20 000 calls across every registered FMU.
#[test]
fn random_call_sequences_keep_every_invariant() {
    let (f, elapsed) = fuzz(seed(), 20_000);
    eprintln!("{}", f.report(elapsed));
    assert!(f.violations.is_empty(), "{} violations, the first ones:\n{}", f.violation_count, f.violations.join("\n"));
}

/// The long run: `FUZZ_ITERATIONS=1000000 cargo test --release -p abi-tests --test fuzz -- --nocapture`.
#[test]
fn long_run_if_asked_for() {
    let Some(calls) = std::env::var("FUZZ_ITERATIONS").ok() else {
        eprintln!("FUZZ_ITERATIONS is not set: no long run");
        return;
    };
    let calls: u64 = calls.replace('_', "").parse().expect("FUZZ_ITERATIONS is a number");
    let (f, elapsed) = fuzz(seed() ^ 0x10_0000, calls);
    eprintln!("{}", f.report(elapsed));
    assert!(f.violations.is_empty(), "{} violations, the first ones:\n{}", f.violation_count, f.violations.join("\n"));
}

// ---- regressions: what the fuzzer found, as plain tests ------------------------------------

/// Each input and each parameter without min/max (which fmi2SetReal accepts at any finite
/// value) of every model, set alone to `f64::MAX` during initialization: the instance after
/// fmi2ExitInitializationMode (if it accepted) with its outputs read, as an importer does.
fn at_max_one_by_one(mut each: impl FnMut(&ScalarVariable, &Instance)) {
    for model in models() {
        let fmu = Fmu::load(model);
        let unbounded = fmu.variables.iter().filter(|v| {
            v.is_real() && matches!(v.causality.as_str(), "input" | "parameter") && v.min.is_none() && v.max.is_none()
        });
        for v in unbounded {
            let inst = fmu.instantiate(&format!("{} = f64::MAX", v.name));
            inst.ok(inst.setup_experiment(None, 0.0, None), "fmi2SetupExperiment");
            inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
            inst.ok(inst.set(&v.name, f64::MAX), &format!("fmi2SetReal({} = f64::MAX)", v.name));
            if inst.exit_initialization_mode() == fmi2OK {
                each(v, &inst);
            }
        }
    }
}

/// Found by the long run (seed 0x5efdf00d; first at call 697 655, FlexibleJointController;
/// also FlexibleJointPlant's tau_s and FlexibleJointArm2Controller's tau_m1/tau_m2 in the
/// 10 M run): a state that fmi2SerializeFMUstate wrote is refused by fmi2DeSerializeFMUstate
/// of the same FMU ("serialized state has tau_m = inf is not a finite number"): huge but
/// finite values made an output infinite, the encoder wrote it, the decoder range-checks it.
/// An importer that saved such a state cannot restore it.
#[test]
fn regression_every_serialized_state_deserializes() {
    let mut failures = Vec::new();
    at_max_one_by_one(|v, inst| {
        let mut state = inst.get_state();
        let blob = inst.serialize(state);
        inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
        let Ok(blob) = blob else { return }; // refusing to serialize would be consistent
        let (status, _) = inst.deserialize(&blob);
        if status != fmi2OK {
            failures.push(format!("{} with {} = f64::MAX: {:?}", inst.fmu.model, v.name, inst.log.errors()));
        }
    });
    assert!(
        failures.is_empty(),
        "{} serialized states are refused by their own FMU:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The cause of the previous one: with finite values set, fmi2GetReal answers fmi2OK with
/// outputs that are not finite (Inf or NaN), which the next FMU of a co-simulation refuses as
/// an input.
#[test]
fn regression_outputs_are_finite_or_the_call_fails() {
    let mut failures = Vec::new();
    at_max_one_by_one(|v, inst| {
        let fmu = inst.fmu;
        if let Ok(values) = inst.get_real(&fmu.outputs()) {
            let bad: Vec<String> = fmu
                .with_causality("output")
                .iter()
                .zip(&values)
                .filter(|(_, x)| !x.is_finite())
                .map(|(o, x)| format!("{} = {x}", o.name))
                .collect();
            if !bad.is_empty() {
                failures.push(format!("{} with {} = f64::MAX: fmi2OK and {}", fmu.model, v.name, bad.join(", ")));
            }
        }
    });
    assert!(failures.is_empty(), "{} cases:\n{}", failures.len(), failures.join("\n"));
}
