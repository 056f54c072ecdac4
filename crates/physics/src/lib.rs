//! The physics and the control-law pieces that more than one FMU uses, in plain safe Rust
//! (docs/model.md): the single-link flexible joint of paper 1, the 2-link elastic-joint arm of
//! paper 2 and its generic n-link form (`chain`, with the dual numbers of `dual`), and the
//! switching function of the variable-structure laws.
#![forbid(unsafe_code)] // physics only: no FFI here

pub mod arm2;
pub mod chain;
pub mod dual;
pub mod single_link;
pub mod sliding;
