//! The model: crates/control-laws' sampled-data form of the law (docs/model.md §2.3).

use control_laws::sampled::Sampled;
use control_laws::SlidingMode;
use fmu_framework::{Experiment, Model, ModelError};

#[derive(Clone, Debug, Default)]
pub struct SlidingModeController {
    pub c: Sampled<SlidingMode>,
}

impl Model for SlidingModeController {
    const NAME: &'static str = "FlexibleJointSlidingModeController";
    const DESCRIPTION: &'static str =
        "Sampled-data sliding-mode (variable-structure) controller with fast-mode damping for a flexible-joint arm";

    fn variables() -> &'static [fmu_framework::Variable<Self>] {
        &crate::variables::VARIABLES
    }

    fn initialize(&mut self, _experiment: &Experiment) -> Result<(), ModelError> {
        self.c.initialize();
        Ok(())
    }

    fn update_outputs(&mut self) {
        self.c.update_outputs();
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), ModelError> {
        self.c.do_step(h)
    }

    fn save_internal(&self, out: &mut Vec<f64>) {
        self.c.save_internal(out);
    }

    fn restore_internal(&mut self, values: &[f64]) -> Result<(), ModelError> {
        self.c.restore_internal(values)
    }
}
