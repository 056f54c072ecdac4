//! The contract between a model and the framework. A model is plain Rust: it knows nothing of
//! C, of value references, or of the FMI state machine.

use crate::variables::Variable;

/// `DefaultExperiment` of the model description.
#[derive(Clone, Copy, Debug)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub tolerance: f64,
    pub step_size: f64,
}

impl DefaultExperiment {
    /// A 2 s run from 0 at 1 ms communication steps, tolerance 1e-10 (docs/model.md §3's step
    /// experiment); a plant's integrator uses the tolerance when the importer gives none.
    pub const STANDARD: DefaultExperiment =
        DefaultExperiment { start_time: 0.0, stop_time: 2.0, tolerance: 1e-10, step_size: 1e-3 };
}

/// What a model offers an importer. The model description declares exactly this, and the C
/// layer refuses what is not declared (fmi2Instantiate refuses an fmuType that is not offered).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    /// Co-Simulation: the model advances itself ([`Model::do_step`]).
    pub co_simulation: bool,
    /// Model Exchange: the importer integrates the model's [`Ode`](crate::ode::Ode) face with
    /// its own solver. Only a model exported with its Ode face (`export_fmu!(M, ode = N)`) can
    /// declare it, and such a model also provides exact directional derivatives from it.
    pub model_exchange: bool,
    /// FMU states can be got, set and serialized ([`Model::save_internal`] and
    /// [`Model::restore_internal`] make them complete).
    pub fmu_states: bool,
}

impl Capabilities {
    /// A sampled-data or static model: Co-Simulation only.
    pub const CO_SIMULATION: Capabilities =
        Capabilities { co_simulation: true, model_exchange: false, fmu_states: true };
    /// A model written as an ODE ([`Ode`](crate::ode::Ode)): both interfaces from the same
    /// physics, with directional derivatives from its analytic Jacobian.
    pub const ODE: Capabilities = Capabilities { co_simulation: true, model_exchange: true, fmu_states: true };
}

/// What the framework tells a model about the experiment (fmi2SetupExperiment).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    pub start_time: f64,
    /// Relative tolerance the importer asked for; `None` means the default.
    pub tolerance: Option<f64>,
}

impl Experiment {
    /// The checks of fmi2SetupExperiment, applied wherever an experiment enters an instance
    /// (also from a serialized FMU state): a tolerance in (0, 1), a finite start time.
    pub fn check(&self) -> Result<(), String> {
        if let Some(tol) = self.tolerance {
            if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
                return Err(format!("tolerance {} must be in (0, 1)", crate::logging::Num(tol)));
            }
        }
        if !self.start_time.is_finite() {
            return Err(format!("startTime {} is not finite", crate::logging::Num(self.start_time)));
        }
        Ok(())
    }
}

/// An error of a model computation, reported to the importer as an Error status.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelError(pub String);

impl<S: Into<String>> From<S> for ModelError {
    fn from(s: S) -> Self {
        ModelError(s.into())
    }
}

/// A co-simulation model.
///
/// The framework owns the variable values through the fields of [`Model::variables`]: it writes
/// the table's start values into a fresh `Self::default()`, and at every `fmi2Get*` it first
/// lets the model bring its outputs up to date. Every method but [`Model::variables`] has the
/// default of a static model: a law of its inputs and parameters without internal state.
/// A plant written as an ODE implements [`Ode`](crate::ode::Ode) as well and forwards
/// `do_step`, `save_internal` and `restore_internal` to the helpers of [`crate::ode`].
pub trait Model: Default + Clone + Send + 'static {
    /// modelName, modelIdentifier, and the file name of the shared library.
    const NAME: &'static str;
    const DESCRIPTION: &'static str;
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment::STANDARD;
    const CAPABILITIES: Capabilities = Capabilities::CO_SIMULATION;

    /// The variable table, in the order of `ModelVariables`.
    fn variables() -> &'static [Variable<Self>];

    /// Checks the parameters together (the table already checked each value on its own).
    /// Called when initialization ends and before a step that follows a parameter change.
    fn validate(&self) -> Result<(), ModelError> {
        Ok(())
    }

    /// Brings the model to the initial state its parameters describe (initialization mode).
    fn initialize(&mut self, _experiment: &Experiment) -> Result<(), ModelError> {
        Ok(())
    }

    /// Computes the outputs from the current state and inputs.
    fn update_outputs(&mut self) {}

    /// Advances the model from `t` to `t + h`; inputs are held constant over the step.
    fn do_step(&mut self, _t: f64, _h: f64) -> Result<(), ModelError> {
        Ok(())
    }

    /// True if [`Model::do_step_cached`] changes nothing when it fails (an ODE model's step is
    /// computed aside and committed on success, [`crate::ode::step`]): the framework then steps
    /// the model in place instead of stepping a copy that replaces it on success.
    const STEP_IS_ALL_OR_NOTHING: bool = false;

    /// [`Model::do_step`] with the instance's cache of exact-step matrices, which the framework
    /// keeps outside the model's state (an ODE model's steps use it, [`crate::lti`]).
    fn do_step_cached(&mut self, t: f64, h: f64, _cache: &mut crate::lti::StepCache) -> Result<(), ModelError> {
        self.do_step(t, h)
    }

    /// State that is not a variable (integrator memory, controller states), for FMU state
    /// serialization. Restoring it with [`Model::restore_internal`] must make the model
    /// continue bit-identically.
    fn save_internal(&self, _out: &mut Vec<f64>) {}

    /// Inverse of [`Model::save_internal`]; rejects a vector of the wrong length or content.
    fn restore_internal(&mut self, values: &[f64]) -> Result<(), ModelError> {
        if values.is_empty() {
            Ok(())
        } else {
            Err("this model has no internal state".into())
        }
    }
}
