//! The controller as a sampled-data system (docs/model.md §2.3, "Sampling").
//!
//! At a communication point t_k the importer sets the inputs and reads `tau_m`, which is
//! computed from those inputs and the integrator state at t_k (direct feedthrough).
//! `fmi2DoStep(t_k, h)` then advances the integrator by forward Euler over the step actually
//! given, z_{k+1} = z_k + h·(integrand at t_k), with the inputs last set. The importer holds
//! `tau_m` over the step (zero-order hold).

use fmu_framework::{Experiment, Model, ModelError};

use crate::laws::{self, CascadePpi, Command, Measurement, NonlinearDamping, SlidingMode, VelocityFeedback};

fmu_framework::fmi_enum! {
    /// The control law (the fixed parameter `mode`).
    pub enum ControllerMode as "ControllerMode" {
        NonlinearDamping = 1 => "PI with nonlinear motor-velocity damping (paper 1, eqs. 4-6)",
        CascadePPI = 2 => "Cascaded P position loop and PI velocity loop (paper 1, Fig. 4)",
        SlidingMode = 3 => "Variable-structure control with fast-mode damping (paper 2, eqs. 3-8)",
    }
}

#[derive(Clone, Debug, Default)]
pub struct Controller {
    pub input: Measurement,
    pub tau_m: f64,
    pub mode: ControllerMode,
    pub velocity_feedback: VelocityFeedback,
    pub tau_max: f64,
    pub ndc: NonlinearDamping,
    pub ppi: CascadePpi,
    pub smc: SlidingMode,
    /// The integrator of the active law: z (NDC) or ξ (P-PI); unused by the sliding mode.
    pub integral: f64,
}

impl Controller {
    /// The active law's command for the current inputs and state, before saturation.
    pub fn command(&self) -> Command {
        match self.mode {
            ControllerMode::NonlinearDamping => self.ndc.command(&self.input, self.integral),
            ControllerMode::CascadePPI => self.ppi.command(&self.input, self.velocity_feedback, self.integral),
            ControllerMode::SlidingMode => self.smc.command(&self.input),
        }
    }
}

impl Model for Controller {
    const NAME: &'static str = "FlexibleJointController";
    const STEP_IS_ALL_OR_NOTHING: bool = true; // do_step below
    const DESCRIPTION: &'static str = "Sampled-data position controller for a flexible-joint arm: nonlinear damping (PI + nonlinear motor-velocity feedback), cascaded P-PI, or sliding mode";

    fn variables() -> &'static [fmu_framework::Variable<Self>] {
        &crate::variables::VARIABLES
    }

    fn initialize(&mut self, _experiment: &Experiment) -> Result<(), ModelError> {
        self.integral = 0.0;
        Ok(())
    }

    fn update_outputs(&mut self) {
        self.tau_m = laws::saturate(self.command().torque, self.tau_max);
    }

    /// Forward Euler of the integrator over h; all or nothing (a non-finite result is refused
    /// and leaves the state as it was).
    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), ModelError> {
        let command = self.command();
        let mut next = self.integral;
        if laws::integrates(&command, self.tau_max) {
            next += h * command.integrand;
        }
        if !next.is_finite() {
            return Err("the integrator state is no longer finite".into());
        }
        self.integral = next;
        Ok(())
    }

    fn save_internal(&self, out: &mut Vec<f64>) {
        out.push(self.integral);
    }

    fn restore_internal(&mut self, values: &[f64]) -> Result<(), ModelError> {
        match values {
            &[integral] if integral.is_finite() => {
                self.integral = integral;
                Ok(())
            }
            _ => Err("expected one finite integrator state".into()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_framework::instance::Core;

    fn controller(mode: ControllerMode) -> Controller {
        let mut c = Core::<Controller>::fresh().model;
        c.mode = mode;
        c.initialize(&Experiment { start_time: 0.0, tolerance: None }).unwrap();
        c
    }

    #[test]
    fn defaults_are_the_papers_table_2() {
        let c = controller(ControllerMode::NonlinearDamping);
        assert_eq!(c.ndc, NonlinearDamping::TABLE_2);
        assert_eq!(c.ppi, CascadePpi::TABLE_2);
        assert_eq!(c.velocity_feedback, VelocityFeedback::Motor);
        assert_eq!(c.tau_max, 0.0);
    }

    #[test]
    fn output_is_direct_feedthrough_of_the_inputs_at_the_sample() {
        let mut c = controller(ControllerMode::CascadePPI);
        c.input.theta_ref = 1.0;
        c.update_outputs();
        assert!((c.tau_m - 0.183 * 33.453).abs() < 1e-12);
        c.input.theta_l = 1.0;
        c.update_outputs();
        assert_eq!(c.tau_m, 0.0);
    }

    #[test]
    fn forward_euler_over_the_step_actually_given() {
        let mut c = controller(ControllerMode::NonlinearDamping);
        c.input.theta_ref = 0.5;
        c.do_step(0.0, 1e-3).unwrap();
        assert!((c.integral - 0.5e-3).abs() < 1e-18);
        c.input.theta_ref = -1.0;
        c.do_step(1e-3, 4e-3).unwrap();
        assert!((c.integral - (0.5e-3 - 4e-3)).abs() < 1e-18);
    }

    #[test]
    fn integrator_holds_while_saturated_in_the_same_direction() {
        let mut c = controller(ControllerMode::NonlinearDamping);
        c.tau_max = 0.5;
        c.input.theta_ref = 1.0; // Kp·e = 11.2 N·m ≫ 0.5
        c.update_outputs();
        assert_eq!(c.tau_m, 0.5);
        for k in 0..100 {
            c.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        assert_eq!(c.integral, 0.0, "no wind-up while saturated");
        c.input.theta_ref = 0.01; // unsaturated now: integrates again
        c.do_step(0.1, 1e-3).unwrap();
        assert!(c.integral > 0.0);
    }

    #[test]
    fn sliding_mode_has_no_integrator() {
        let mut c = controller(ControllerMode::SlidingMode);
        c.input.theta_ref = 1.0;
        c.do_step(0.0, 1e-3).unwrap();
        assert_eq!(c.integral, 0.0);
        c.update_outputs();
        assert!(c.tau_m > 0.0);
    }
}
