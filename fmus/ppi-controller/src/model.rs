//! The model: crates/control-laws' sampled-data form of the law (docs/model.md §2.3).

use control_laws::CascadePpi;

control_laws::sampled_controller!(
    PpiController,
    CascadePpi,
    "FlexibleJointPpiController",
    "Sampled-data cascaded P-PI position controller (inner PI loop on the motor velocity) for a flexible-joint arm",
    crate::variables::VARIABLES
);
