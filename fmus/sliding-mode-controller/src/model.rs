//! The model: crates/control-laws' sampled-data form of the law (docs/model.md §2.3).

use control_laws::SlidingMode;

control_laws::sampled_controller!(
    SlidingModeController,
    SlidingMode,
    "FlexibleJointSlidingModeController",
    "Sampled-data sliding-mode (variable-structure) controller with fast-mode damping for a flexible-joint arm",
    crate::variables::VARIABLES
);
