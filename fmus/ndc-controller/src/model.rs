//! The model: crates/control-laws' sampled-data form of the law (docs/model.md §2.3).

use control_laws::NonlinearDamping;

control_laws::sampled_controller!(
    NdcController,
    NonlinearDamping,
    "FlexibleJointNdcController",
    "Sampled-data nonlinear damping controller (PI + nonlinear motor-velocity feedback) for a flexible-joint arm",
    crate::variables::VARIABLES
);
