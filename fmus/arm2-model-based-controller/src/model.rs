//! The model: crates/control-laws' 2-link law with the nominal-model term. Static: `tau_m`
//! follows the inputs at each communication point (direct feedthrough); fmi2DoStep has no state
//! to advance.

use control_laws::arm2::{self, Gains, Inputs};
use fmu_framework::{DefaultExperiment, Model};
use physics::arm2::ArmParams;

#[derive(Clone, Debug)]
pub struct Arm2ModelBasedController {
    pub input: Inputs,
    pub tau_m: [f64; 2],
    pub gains: Gains,
    pub nominal: ArmParams,
}

impl Default for Arm2ModelBasedController {
    fn default() -> Self {
        Arm2ModelBasedController {
            input: Inputs::default(),
            tau_m: [0.0; 2],
            gains: Gains::DEFAULT,
            nominal: ArmParams::DEFAULT,
        }
    }
}

impl Model for Arm2ModelBasedController {
    const NAME: &'static str = "FlexibleJointArm2ModelBasedController";
    const STEP_IS_ALL_OR_NOTHING: bool = true; // no state: Model's do_step does nothing
    const DESCRIPTION: &'static str = "Variable-structure (sliding-mode) controller with PD feedback, fast-mode damping and the nominal-model term for a two-link arm with elastic joints";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { step_size: 1e-4, ..DefaultExperiment::STANDARD };

    fn variables() -> &'static [fmu_framework::Variable<Self>] {
        &crate::variables::VARIABLES
    }

    fn update_outputs(&mut self) {
        let u = arm2::torques(&self.gains, &self.input, Some(&self.nominal));
        self.tau_m = [u[0], u[1]];
    }
}
