//! An instance driven through the C ABI: thin wrappers that return the status, and the call
//! sequences tests share (initialization, runs, FMU states).

use std::ffi::CStr;
use std::sync::Arc;

use fmu_framework::fmi2::ffi::*;

use crate::api::Api;
use crate::fmu::Fmu;
use crate::log::Log;
use crate::standard::{blob_phase, Phase};

/// An instance of an FMU, freed on drop. Methods are thin wrappers that return the status.
pub struct Instance {
    pub fmu: &'static Fmu,
    pub c: fmi2Component,
    pub log: Arc<Log>,
}

pub const DEFAULT_TOLERANCE: Option<f64> = None;

impl Instance {
    pub fn api(&self) -> &'static Api {
        &self.fmu.api
    }

    // SAFETY (all wrappers below): `self.c` is a live instance of this library, and every
    // array passed has the length given.

    pub fn setup_experiment(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> fmi2Status {
        let flag = |b: bool| if b { fmi2True } else { fmi2False };
        unsafe {
            (self.api().fmi2SetupExperiment)(
                self.c,
                flag(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                flag(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter_initialization_mode(&self) -> fmi2Status {
        unsafe { (self.api().fmi2EnterInitializationMode)(self.c) }
    }

    pub fn exit_initialization_mode(&self) -> fmi2Status {
        unsafe { (self.api().fmi2ExitInitializationMode)(self.c) }
    }

    pub fn terminate(&self) -> fmi2Status {
        unsafe { (self.api().fmi2Terminate)(self.c) }
    }

    pub fn reset(&self) -> fmi2Status {
        unsafe { (self.api().fmi2Reset)(self.c) }
    }

    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { (self.api().fmi2DoStep)(self.c, t, h, fmi2True) }
    }

    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.api().fmi2SetReal)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_real(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi2Status> {
        let mut values = vec![f64::NAN; vrs.len()];
        match unsafe { (self.api().fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) } {
            fmi2OK => Ok(values),
            status => Err(status),
        }
    }

    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.api().fmi2SetInteger)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// Sets one Real variable by name.
    pub fn set(&self, name: &str, value: f64) -> fmi2Status {
        self.set_real(&[self.fmu.vr(name)], &[value])
    }

    /// Reads one Real variable by name; panics unless fmi2OK.
    pub fn get(&self, name: &str) -> f64 {
        self.get_real(&[self.fmu.vr(name)])
            .unwrap_or_else(|s| panic!("fmi2GetReal({name}) = {s}: {:?}", self.log.errors()))[0]
    }

    pub fn outputs(&self) -> Vec<f64> {
        self.get_real(&self.fmu.outputs())
            .unwrap_or_else(|s| panic!("fmi2GetReal(outputs) = {s}: {:?}", self.log.errors()))
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&CStr]) -> fmi2Status {
        let pointers: Vec<fmi2String> = categories.iter().map(|c| c.as_ptr()).collect();
        let on = if on { fmi2True } else { fmi2False };
        unsafe { (self.api().fmi2SetDebugLogging)(self.c, on, pointers.len(), pointers.as_ptr()) }
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn time(&self) -> Result<f64, fmi2Status> {
        let mut t = f64::NAN;
        match unsafe { (self.api().fmi2GetRealStatus)(self.c, fmi2LastSuccessfulTime, &mut t) } {
            fmi2OK => Ok(t),
            status => Err(status),
        }
    }

    /// Panics with the logged errors unless `status` is fmi2OK.
    pub fn ok(&self, status: fmi2Status, what: &str) {
        assert_eq!(status, fmi2OK, "{what}: status {status}, errors logged: {:?}", self.log.errors());
    }

    /// setupExperiment(start 0), enterInitializationMode, the given Real values, exitInitializationMode.
    pub fn initialize(&self, tolerance: Option<f64>, values: &[(&str, f64)]) {
        self.ok(self.setup_experiment(tolerance, 0.0, None), "fmi2SetupExperiment");
        self.ok(self.enter_initialization_mode(), "fmi2EnterInitializationMode");
        for &(name, value) in values {
            self.ok(self.set(name, value), &format!("fmi2SetReal({name} = {value})"));
        }
        self.ok(self.exit_initialization_mode(), "fmi2ExitInitializationMode");
    }

    /// Steps with the given sizes from the FMU's current time (fmi2LastSuccessfulTime); returns
    /// (time, all outputs) after each step.
    pub fn run(&self, steps: impl IntoIterator<Item = f64>) -> Vec<(f64, Vec<f64>)> {
        let mut t = self.time().expect("fmi2GetRealStatus(fmi2LastSuccessfulTime)");
        steps
            .into_iter()
            .map(|h| {
                self.ok(self.do_step(t, h), &format!("fmi2DoStep({t}, {h})"));
                t += h;
                (t, self.outputs())
            })
            .collect()
    }

    // ---- FMU states ----
    //
    // An fmi2FMUstate is an opaque handle: the framework looks it up in its registry of live
    // states and never dereferences it, so passing any pointer is sound (the misuse tests pass
    // freed and foreign ones on purpose). Hence the `allow`s below.

    pub fn get_state(&self) -> fmi2FMUstate {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        self.ok(unsafe { (self.api().fmi2GetFMUstate)(self.c, &mut state) }, "fmi2GetFMUstate");
        assert!(!state.is_null());
        state
    }

    #[allow(clippy::not_unsafe_ptr_arg_deref)] // an opaque handle, see above
    pub fn set_state(&self, state: fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api().fmi2SetFMUstate)(self.c, state) }
    }

    pub fn free_state(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api().fmi2FreeFMUstate)(self.c, state) }
    }

    #[allow(clippy::not_unsafe_ptr_arg_deref)] // an opaque handle, see above
    pub fn serialize(&self, state: fmi2FMUstate) -> Result<Vec<u8>, fmi2Status> {
        let mut size = 0usize;
        match unsafe { (self.api().fmi2SerializedFMUstateSize)(self.c, state, &mut size) } {
            fmi2OK => {}
            status => return Err(status),
        }
        let mut bytes = vec![0u8; size];
        match unsafe { (self.api().fmi2SerializeFMUstate)(self.c, state, bytes.as_mut_ptr().cast(), size) } {
            fmi2OK => Ok(bytes),
            status => Err(status),
        }
    }

    /// fmi2DeSerializeFMUstate into a new state (*FMUstate = NULL on entry).
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let status =
            unsafe { (self.api().fmi2DeSerializeFMUstate)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
        (status, state)
    }

    /// Frees the instance now (as drop does), e.g. to check that it is clean.
    pub fn free(self) {}

    /// For an instance that a call through the raw API has already freed (fmi2FreeInstance):
    /// releases what the harness holds for it (its log) without calling fmi2FreeInstance again.
    pub fn release_freed(self) {
        let this = std::mem::ManuallyDrop::new(self);
        // SAFETY: `this` is never dropped or used again, so the log is moved out exactly once.
        drop(unsafe { std::ptr::read(&this.log) });
    }

    /// Where the instance is in the state machine, read from a serialized FMU state
    /// (fmi2GetFMUstate, fmi2SerializeFMUstate and fmi2FreeFMUstate are allowed in every state
    /// and change nothing); the log is left as it was.
    pub fn phase(&self) -> Result<Phase, String> {
        let records = self.log.len();
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let status = unsafe { (self.api().fmi2GetFMUstate)(self.c, &mut state) };
        if status != fmi2OK {
            return Err(format!("fmi2GetFMUstate = {status}: {:?}", self.log.errors()));
        }
        let blob = self.serialize(state);
        let freed = self.free_state(&mut state);
        self.log.truncate(records);
        let blob = blob.map_err(|s| format!("fmi2SerializeFMUstate = {s}"))?;
        if freed != fmi2OK {
            return Err(format!("fmi2FreeFMUstate = {freed}"));
        }
        blob_phase(&blob).ok_or_else(|| "no phase in the serialized state".to_string())
    }

    /// Sets every Real input to [`input_value`]`(k, i)`. A source has no inputs: its tunable
    /// Real parameters get 0.1 + [`input_value`]`(k, i)` instead (positive, for those bounded by 0).
    pub fn drive(&self, k: usize) {
        let inputs = self.fmu.real_inputs();
        let (vrs, values): (Vec<u32>, Vec<f64>) = if inputs.is_empty() {
            let tunable =
                self.fmu.variables.iter().filter(|v| v.causality == "parameter" && v.variability == "tunable");
            tunable.filter(|v| v.is_real()).enumerate().map(|(i, v)| (v.vr, 0.1 + input_value(k, i))).unzip()
        } else {
            inputs.iter().enumerate().map(|(i, v)| (v.vr, input_value(k, i))).unzip()
        };
        self.ok(self.set_real(&vrs, &values), "fmi2SetReal(inputs)");
    }

    /// `n` steps of the default step size from the current time, with [`Instance::drive`]`(k0 + k)`
    /// before step k; returns (time, outputs) after each step.
    pub fn run_driven(&self, k0: usize, n: usize) -> Vec<(f64, Vec<f64>)> {
        (k0..k0 + n)
            .flat_map(|k| {
                self.drive(k);
                self.run([self.fmu.step_size])
            })
            .collect()
    }
}

/// A smooth, deterministic input value for step `k` and input `i`, small enough for every
/// model (a torque, an angle, a velocity).
pub fn input_value(k: usize, i: usize) -> f64 {
    0.05 * (0.37 * k as f64 + 1.3 * i as f64).sin()
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: `c` came from fmi2Instantiate and is freed exactly once, here.
        unsafe { (self.api().fmi2FreeInstance)(self.c) }
    }
}

// ---- comparisons --------------------------------------------------------------------------

/// Asserts two runs bit-identical (times and every output).
pub fn assert_bit_identical(a: &[(f64, Vec<f64>)], b: &[(f64, Vec<f64>)], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: different lengths");
    for (k, ((ta, ya), (tb, yb))) in a.iter().zip(b).enumerate() {
        let bits = |y: &[f64]| y.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert!(
            ta.to_bits() == tb.to_bits() && bits(ya) == bits(yb),
            "{what}: step {k} differs: t {ta} vs {tb}, {ya:?} vs {yb:?}"
        );
    }
}
