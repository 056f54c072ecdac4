//! The n-link arm with elastic joints and paper 2's controller for it, as FMU models for every n
//! from 1 to [`MAX_LINKS`]: [`plant::Arm<N>`] (the generic chain of `physics::chain`) and
//! [`controller::ArmController<N>`] (the law of `control_laws::arm_n`).
//!
//! One model serves every n. Its variable table is built by a loop over the joints, once per n,
//! with the scalar names FlexibleJointArm2 uses (q1, q2, …, tau_m1, …, Kj1, …, q1_start, …), so
//! an edition at a fixed n is an FMI 2.0 (and 3.0) FMU that any importer reads. An FMU crate
//! exports one n, and that is its whole code:
//!
//! ```ignore
//! fmu_framework::export_fmu!(arm_n::plant::Arm<3>, ode = 12);          // fmus/arm3
//! fmu_framework::export_fmu!(arm_n::controller::ArmController<3>);      // fmus/arm3-controller
//! ```
//!
//! Its model identifier is `FlexibleJointArm<n>` (`…Controller`), which `export_fmu!` checks
//! against the crate's `[lib] name`.
#![forbid(unsafe_code)]

pub mod controller;
pub mod family;
pub mod plant;
pub mod two_links;

pub use physics::chain::MAX_LINKS;

/// An edition's names and descriptions: (plant identifier, controller identifier, plant
/// description, controller description), for n = 1 ..= MAX_LINKS.
macro_rules! editions {
    ($($n:literal $word:literal),+) => {
        [$((
            concat!("FlexibleJointArm", $n),
            concat!("FlexibleJointArm", $n, "Controller"),
            concat!("Planar ", $word, "-link arm in the vertical plane with elastic joints (Spong's model): link and rotor inertias, joint stiffnesses, gravity"),
            concat!("Variable-structure (sliding-mode) controller with PD feedback and fast-mode damping for a ", $word, "-link arm with elastic joints"),
        ),)+]
    };
}

const EDITIONS: [(&str, &str, &str, &str); MAX_LINKS] = editions!(
    1 "one", 2 "two", 3 "three", 4 "four", 5 "five", 6 "six", 7 "seven", 8 "eight"
);

/// "both joints" at n = 2 (FlexibleJointArm2Controller's words), "the joint", "every joint".
fn every_joint(n: usize) -> &'static str {
    match n {
        1 => "the joint",
        2 => "both joints",
        _ => "every joint",
    }
}

/// A string made once for a table that lives as long as the library (a name or a description
/// with a joint number in it): tables are built once per n, so this leaks a bounded amount.
fn text(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

/// A value-reference list made once for a table (ModelStructure dependencies).
fn list<T>(v: Vec<T>) -> &'static [T] {
    Box::leak(v.into_boxed_slice())
}
