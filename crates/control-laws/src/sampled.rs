//! One law as a sampled-data controller (docs/model.md §2.3), the body of each per-law FMU.
//!
//! Exactly what `FlexibleJointController` does for its active law: at t_k the output is the
//! saturated command of the inputs and the integrator state at t_k (direct feedthrough);
//! `fmi2DoStep(t_k, h)` advances the integrator by forward Euler over the step given, unless the
//! anti-windup holds it. A test of the per-law FMUs compares them with the combined FMU bit for bit.

use fmu_framework::ModelError;

use crate::single_link::{self, CascadePpi, Command, Measurement, NonlinearDamping, SlidingMode, VelocityFeedback};

/// A law the sampled-data form can run.
pub trait Law: Copy + Default + PartialEq + std::fmt::Debug + Send + 'static {
    /// The command for the measurement `m` and the integrator state.
    fn sample(&self, m: &Measurement, integral: f64) -> Command;
}

impl Law for NonlinearDamping {
    fn sample(&self, m: &Measurement, z: f64) -> Command {
        self.command(m, z)
    }
}

/// The per-law P-PI closes its inner loop on the motor velocity (paper 1, Fig. 4): the choice
/// `velocity_feedback` is an enumeration of the combined controller only (docs/ssp.md).
impl Law for CascadePpi {
    fn sample(&self, m: &Measurement, xi: f64) -> Command {
        self.command(m, VelocityFeedback::Motor, xi)
    }
}

impl Law for SlidingMode {
    fn sample(&self, m: &Measurement, _integral: f64) -> Command {
        self.command(m)
    }
}

/// A law with its inputs, torque limit and integrator state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sampled<L> {
    pub input: Measurement,
    pub tau_m: f64,
    pub tau_max: f64,
    pub law: L,
    /// z (NDC) or ξ (P-PI); stays 0 for a law without an integrator.
    pub integral: f64,
}

impl<L: Law> Sampled<L> {
    pub fn command(&self) -> Command {
        self.law.sample(&self.input, self.integral)
    }

    pub fn initialize(&mut self) {
        self.integral = 0.0;
    }

    pub fn update_outputs(&mut self) {
        self.tau_m = single_link::saturate(self.command().torque, self.tau_max);
    }

    /// Forward Euler of the integrator over h; all or nothing (a non-finite result is refused
    /// and leaves the state as it was).
    pub fn do_step(&mut self, h: f64) -> Result<(), ModelError> {
        let command = self.command();
        let mut next = self.integral;
        if single_link::integrates(&command, self.tau_max) {
            next += h * command.integrand;
        }
        if !next.is_finite() {
            return Err("the integrator state is no longer finite".into());
        }
        self.integral = next;
        Ok(())
    }

    pub fn save_internal(&self, out: &mut Vec<f64>) {
        out.push(self.integral);
    }

    pub fn restore_internal(&mut self, values: &[f64]) -> Result<(), ModelError> {
        match values {
            &[integral] if integral.is_finite() => {
                self.integral = integral;
                Ok(())
            }
            _ => Err("expected one finite integrator state".into()),
        }
    }
}

/// The model of a per-law FMU: `$model` holds a [`Sampled`] law in `c`, and its [`Model`] impl
/// (`fmu_framework::Model`) runs it; the FMU gives its own identifier (the crate's [lib] name,
/// which `export_fmu!` checks), description and table.
///
/// ```text
/// control_laws::sampled_controller!(NdcController, NonlinearDamping, "FlexibleJointNdcController",
///     "Sampled-data nonlinear damping controller ...", crate::variables::VARIABLES);
/// ```
#[macro_export]
macro_rules! sampled_controller {
    ($model:ident, $law:ty, $name:literal, $description:literal, $table:path) => {
        #[derive(Clone, Debug, Default)]
        pub struct $model {
            pub c: $crate::sampled::Sampled<$law>,
        }

        impl $crate::__fmu::Model for $model {
            const NAME: &'static str = $name;
            const DESCRIPTION: &'static str = $description;
            const STEP_IS_ALL_OR_NOTHING: bool = true; // Sampled::do_step

            fn variables() -> &'static [$crate::__fmu::Variable<Self>] {
                &$table
            }

            fn initialize(&mut self, _experiment: &$crate::__fmu::Experiment) -> Result<(), $crate::__fmu::ModelError> {
                self.c.initialize();
                Ok(())
            }

            fn update_outputs(&mut self) {
                self.c.update_outputs();
            }

            fn do_step(&mut self, _t: f64, h: f64) -> Result<(), $crate::__fmu::ModelError> {
                self.c.do_step(h)
            }

            fn save_internal(&self, out: &mut Vec<f64>) {
                self.c.save_internal(out);
            }

            fn restore_internal(&mut self, values: &[f64]) -> Result<(), $crate::__fmu::ModelError> {
                self.c.restore_internal(values)
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ppi_per_law_is_the_motor_feedback_law_with_saturation_and_anti_windup() {
        let mut c = Sampled { law: CascadePpi::TABLE_2, tau_max: 1.0, ..Sampled::default() };
        c.input.theta_ref = 1.0;
        c.update_outputs();
        assert_eq!(c.tau_m, 1.0, "0.183·33.453 = 6.1 N·m clipped to 1");
        c.do_step(1e-3).unwrap();
        assert_eq!(c.integral, 0.0, "saturated: the integrator holds");
        c.tau_max = 0.0;
        c.do_step(1e-3).unwrap();
        assert!((c.integral - 1e-3 * 33.453).abs() < 1e-15);
    }

    #[test]
    fn sliding_mode_keeps_no_state_and_a_bad_blob_is_refused() {
        let mut c = Sampled { law: SlidingMode::DEFAULT, ..Sampled::default() };
        c.input.theta_ref = 1.0;
        c.do_step(1e-3).unwrap();
        assert_eq!(c.integral, 0.0);
        assert!(c.restore_internal(&[f64::NAN]).is_err());
        assert!(c.restore_internal(&[1.0, 2.0]).is_err());
        let mut saved = Vec::new();
        Sampled { integral: 0.25, ..c }.save_internal(&mut saved);
        c.restore_internal(&saved).unwrap();
        assert_eq!(c.integral, 0.25);
    }
}
