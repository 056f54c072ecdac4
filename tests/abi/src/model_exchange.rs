//! The Model Exchange side of an [`Instance`]: time, continuous states, derivatives, event
//! mode, and a fixed-step RK4 over the C ABI.

use fmu_framework::fmi2::ffi::*;

use crate::api::MeApi;
use crate::instance::Instance;

/// (time, continuous states then outputs) after each step of an ME run.
pub type MeRows = Vec<(f64, Vec<f64>)>;

impl Instance {
    pub fn me(&self) -> &'static MeApi {
        self.fmu.me.as_ref().unwrap_or_else(|| panic!("{} exports no Model Exchange functions", self.fmu.model))
    }

    pub fn set_time(&self, t: f64) -> fmi2Status {
        unsafe { (self.me().fmi2SetTime)(self.c, t) }
    }

    pub fn set_states(&self, x: &[f64]) -> fmi2Status {
        unsafe { (self.me().fmi2SetContinuousStates)(self.c, x.as_ptr(), x.len()) }
    }

    fn vector(
        &self,
        f: unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
        n: usize,
    ) -> Result<Vec<f64>, fmi2Status> {
        let mut v = vec![f64::NAN; n];
        match unsafe { f(self.c, v.as_mut_ptr(), n) } {
            fmi2OK => Ok(v),
            status => Err(status),
        }
    }

    pub fn states(&self) -> Result<Vec<f64>, fmi2Status> {
        self.vector(self.me().fmi2GetContinuousStates, self.fmu.nx)
    }

    pub fn derivatives(&self) -> Result<Vec<f64>, fmi2Status> {
        self.vector(self.me().fmi2GetDerivatives, self.fmu.nx)
    }

    pub fn nominals(&self) -> Result<Vec<f64>, fmi2Status> {
        self.vector(self.me().fmi2GetNominalsOfContinuousStates, self.fmu.nx)
    }

    pub fn event_indicators(&self) -> fmi2Status {
        unsafe { (self.me().fmi2GetEventIndicators)(self.c, std::ptr::null_mut(), 0) }
    }

    pub fn enter_event_mode(&self) -> fmi2Status {
        unsafe { (self.me().fmi2EnterEventMode)(self.c) }
    }

    pub fn new_discrete_states(&self) -> (fmi2Status, fmi2EventInfo) {
        let mut info = fmi2EventInfo { newDiscreteStatesNeeded: 7, terminateSimulation: 7, ..Default::default() };
        let status = unsafe { (self.me().fmi2NewDiscreteStates)(self.c, &mut info) };
        (status, info)
    }

    pub fn enter_continuous_time_mode(&self) -> fmi2Status {
        unsafe { (self.me().fmi2EnterContinuousTimeMode)(self.c) }
    }

    /// (status, enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&self) -> (fmi2Status, fmi2Boolean, fmi2Boolean) {
        let (mut enter, mut terminate) = (7, 7);
        let status = unsafe { (self.me().fmi2CompletedIntegratorStep)(self.c, fmi2True, &mut enter, &mut terminate) };
        (status, enter, terminate)
    }

    pub fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
    ) -> Result<Vec<f64>, fmi2Status> {
        assert_eq!(knowns.len(), seed.len());
        let mut out = vec![f64::NAN; unknowns.len()];
        let status = unsafe {
            (self.api().fmi2GetDirectionalDerivative)(
                self.c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        match status {
            fmi2OK => Ok(out),
            s => Err(s),
        }
    }

    /// setupExperiment(start 0), enterInitializationMode, the given Real values,
    /// exitInitializationMode (into event mode), fmi2NewDiscreteStates, and
    /// fmi2EnterContinuousTimeMode: the standard's way into continuous-time mode.
    pub fn initialize_me(&self, values: &[(&str, f64)]) {
        self.ok(self.setup_experiment(None, 0.0, None), "fmi2SetupExperiment");
        self.ok(self.enter_initialization_mode(), "fmi2EnterInitializationMode");
        for &(name, value) in values {
            self.ok(self.set(name, value), &format!("fmi2SetReal({name} = {value})"));
        }
        self.ok(self.exit_initialization_mode(), "fmi2ExitInitializationMode");
        let (status, info) = self.new_discrete_states();
        self.ok(status, "fmi2NewDiscreteStates");
        assert_eq!((info.newDiscreteStatesNeeded, info.terminateSimulation), (fmi2False, fmi2False));
        self.ok(self.enter_continuous_time_mode(), "fmi2EnterContinuousTimeMode");
    }

    /// The FMU state now, serialized (fmi2GetFMUstate, fmi2SerializeFMUstate, fmi2FreeFMUstate).
    pub fn blob_now(&self) -> Vec<u8> {
        let mut state = self.get_state();
        let blob = self.serialize(state).expect("fmi2SerializeFMUstate");
        self.ok(self.free_state(&mut state), "fmi2FreeFMUstate");
        blob
    }

    /// The derivatives at (t, x): fmi2SetTime, fmi2SetContinuousStates, fmi2GetDerivatives.
    pub fn f(&self, t: f64, x: &[f64]) -> Vec<f64> {
        self.ok(self.set_time(t), "fmi2SetTime");
        self.ok(self.set_states(x), "fmi2SetContinuousStates");
        self.derivatives().unwrap_or_else(|s| panic!("fmi2GetDerivatives = {s}: {:?}", self.log.errors()))
    }

    /// `n` explicit fixed-step RK4 steps of size `h` in continuous-time mode from time `t0`
    /// and the FMU's current states, with [`Instance::drive`]`(k0 + k)` before step k (inputs
    /// held over the step), fmi2CompletedIntegratorStep after each; rows of (t, states, outputs).
    pub fn rk4(&self, t0: f64, h: f64, k0: usize, n: usize) -> MeRows {
        let mut x = self.states().expect("fmi2GetContinuousStates");
        let mut t = t0;
        let axpy = |x: &[f64], a: f64, d: &[f64]| x.iter().zip(d).map(|(x, d)| x + a * d).collect::<Vec<_>>();
        (k0..k0 + n)
            .map(|k| {
                self.drive(k);
                let k1 = self.f(t, &x);
                let k2 = self.f(t + h / 2.0, &axpy(&x, h / 2.0, &k1));
                let k3 = self.f(t + h / 2.0, &axpy(&x, h / 2.0, &k2));
                let k4 = self.f(t + h, &axpy(&x, h, &k3));
                x = (0..x.len()).map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])).collect();
                t = t0 + (k + 1 - k0) as f64 * h;
                self.ok(self.set_time(t), "fmi2SetTime");
                self.ok(self.set_states(&x), "fmi2SetContinuousStates");
                let (status, enter, terminate) = self.completed_integrator_step();
                self.ok(status, "fmi2CompletedIntegratorStep");
                assert_eq!((enter, terminate), (fmi2False, fmi2False), "no events, no termination");
                (t, [x.clone(), self.outputs()].concat())
            })
            .collect()
    }
}
