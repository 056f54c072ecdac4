//! A framework for FMI 2.0 and FMI 3.0 FMUs in Rust: Co-Simulation, and Model Exchange for
//! models written as an ODE, from one model declaration.
//!
//! A model crate implements [`Model`] (plain Rust physics or control law plus its variable
//! table) and calls [`export_fmu!`] once; the framework provides everything else: the C ABI
//! with its checks, the state machine, logging, FMU states and the model description.
#![deny(unsafe_op_in_unsafe_fn, clippy::undocumented_unsafe_blocks)] // every unsafe block states why it is sound

// The version-neutral core: the model contract, variable tables, the safe instance layer, the
// FMU state format, the ODE face and its integrator, the phases, logging and the checked C
// boundary's machinery, and what every model description shares.
pub mod boundary;
pub mod instance;
pub mod logging;
pub mod lti;
pub mod model;
pub mod ode;
pub mod state_blob;
pub mod state_machine;
pub mod variables;
pub mod xml;

// Each FMI version: C types, the C layer, the call table, the logger callback, the
// description, the exports. One binary serves both (see `export_fmu!`).
pub mod fmi2;
pub mod fmi3;

pub use model::{Capabilities, DefaultExperiment, Experiment, Model, ModelError};
pub use ode::Ode;
pub use variables::{
    decl, quantities, units, Access, Causality, Dependency, EnumType, Field, Range, Variability, Variable,
};

/// `a == b`, usable in a constant (for `export_fmu!`'s check of the model identifier).
pub const fn const_str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The [`Field`] of a place in the model, for a table row: `field!(p.j_m)` reads `m.p.j_m` and
/// writes it, converting through [`Stored`](variables::Stored) (an `f64`, or an [`fmi_enum!`]).
#[macro_export]
macro_rules! field {
    ($($place:tt)+) => {
        $crate::variables::Field {
            get: |m, _| $crate::variables::Stored::to_raw(m.$($place)+),
            set: |m, _, v| m.$($place)+ = $crate::variables::Stored::from_raw(v),
            index: 0,
        }
    };
}

/// The [`Field`] of element `index` of an array in the model: `element!(q, k)` reads `m.q[k]`
/// and writes it, `element!(chain.links, k, m)` reads `m.chain.links[k].m`. The index is a
/// run-time value, so a table can be built by a loop (the rows of an n-joint arm, one per joint).
/// An index beyond the array panics when the first instance is made, which writes every start
/// value through its field: every FMU crate's tests make one.
#[macro_export]
macro_rules! element {
    ($($place:ident).+, $index:expr $(, $($member:ident).+)?) => {
        $crate::variables::Field {
            get: |m, i| $crate::variables::Stored::to_raw(m.$($place).+[i] $($(.$member)+)?),
            set: |m, i, v| m.$($place).+[i] $($(.$member)+)? = $crate::variables::Stored::from_raw(v),
            index: $index,
        }
    };
}

/// Declares an FMI Enumeration once, as a Rust enum: items, values (numbered from 1, as
/// [`EnumType`] requires; checked at compile time) and descriptions (also the items' docs).
/// It gives `TYPE`, the `EnumType` for the variable table and the model description, `value`
/// and `from_value`, and the conversion [`field!`] uses, so a model stores the enum itself
/// and matches it exhaustively.
///
/// ```ignore
/// fmi_enum! {
///     /// Which velocity closes the inner loop.
///     pub enum VelocityFeedback as "VelocityFeedback" {
///         Motor = 1 => "Motor-side encoder",
///         Link = 2 => "Link-side encoder",
///     }
/// }
/// ```
#[macro_export]
macro_rules! fmi_enum {
    ($(#[$meta:meta])* $vis:vis enum $name:ident as $type_name:literal {
        $($item:ident = $value:literal => $description:literal,)+
    }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        $vis enum $name {
            $(#[doc = $description] $item = $value,)+
        }

        impl $name {
            /// The `EnumType` of the model description, from this declaration.
            pub const TYPE: $crate::EnumType =
                $crate::EnumType { name: $type_name, items: &[$((stringify!($item), $description),)+] };

            pub const fn value(self) -> i32 {
                self as i32
            }

            pub fn from_value(value: i32) -> Option<Self> {
                [$(Self::$item,)+].into_iter().find(|item| item.value() == value)
            }
        }

        const _: () = {
            let mut expected = 1;
            $(
                assert!($value == expected, concat!(stringify!($name), ": items are numbered 1, 2, ... in order"));
                expected += 1;
            )+
            let _ = expected;
        };

        /// A placeholder for `Model: Default`: an instance starts from its table's start value.
        impl Default for $name {
            fn default() -> Self {
                [$(Self::$item,)+][0]
            }
        }

        impl $crate::variables::Stored for $name {
            type Raw = i32;
            fn to_raw(self) -> i32 {
                self.value()
            }
            fn from_raw(raw: i32) -> Self {
                // The framework writes only values the variable's EnumType (`TYPE`) accepts.
                Self::from_value(raw).expect("an item of the enumeration's EnumType")
            }
        }
    };
}

/// Exports the FMI 2.0 and the FMI 3.0 API for one model type under the standard names
/// ([`export_fmi2!`], [`export_fmi3!`]) from one binary, plus `fmu_framework_model_description`
/// and `fmu_framework_model_description3`, which return the descriptions this binary was built
/// with (the packaging tool writes each into its `.fmu`).
///
/// One binary serves both editions: the model, its table and its physics are compiled once, so
/// the two editions cannot drift apart, and the registry of live instances keeps each
/// edition's instances to its own functions. Each archive carries the description of its own
/// edition; an importer looks up only the functions of the version and interfaces it declares.
///
/// - `export_fmu!(M)`: a Co-Simulation FMU (every common and Co-Simulation function of
///   `fmi2Functions.h` and `fmi3Functions.h`). No Model Exchange symbol is exported.
/// - `export_fmu!(M, ode = N)`: a model with an [`Ode<N>`](crate::ode::Ode) face and
///   `Capabilities::ODE`: both interfaces in one binary (the Model Exchange functions as well),
///   and directional (FMI 3.0: also adjoint) derivatives from the face's analytic Jacobian.
///
/// It also gives the FMU crate unit tests: the variable table is well formed, the committed
/// `modelDescription.xml` and `modelDescription3.xml` beside the crate's manifest are what the
/// code generates (regenerate them with `UPDATE_MODEL_DESCRIPTIONS=1 cargo test`), and for an
/// Ode face [`ode::check_face`].
#[macro_export]
macro_rules! export_fmu {
    (@checks $model:ty) => {
        #[cfg(test)]
        mod fmu_framework_checks {
            #[allow(unused_imports)] // brings the path of `$model` into scope
            use super::*;

            #[test]
            fn variable_table_is_well_formed() {
                $crate::variables::check_table(<$model as $crate::Model>::variables()).unwrap();
            }
        }

        // The model identifier is the library's name: the packager names the binary after the
        // crate's cdylib, the importer loads it by the identifier in the model description.
        const _: () = assert!(
            $crate::const_str_eq(<$model as $crate::Model>::NAME, env!("CARGO_CRATE_NAME")),
            "Model::NAME must equal the [lib] name of this FMU crate"
        );

        const _: () = assert!(
            <$model as $crate::Model>::CAPABILITIES.co_simulation,
            "the framework serves Co-Simulation only, so every model must declare it"
        );
    };

    ($model:ty) => {
        $crate::export_fmu!(@checks $model);

        const _: () = assert!(
            !<$model as $crate::Model>::CAPABILITIES.model_exchange,
            "Model Exchange needs the model's Ode face: export_fmu!(Model, ode = N)"
        );

        $crate::export_fmi2!($model);
        $crate::export_fmi3!($model);
    };

    ($model:ty, ode = $n:literal) => {
        $crate::export_fmu!(@checks $model);

        const _: () = assert!(
            <$model as $crate::Model>::CAPABILITIES.model_exchange,
            "a model exported with its Ode face declares Capabilities::ODE"
        );

        #[cfg(test)]
        mod fmu_framework_ode_checks {
            #[allow(unused_imports)] // brings the path of `$model` into scope
            use super::*;

            #[test]
            fn ode_face_fits_the_table_and_its_jacobian_is_exact() {
                $crate::ode::check_face::<$model, $n>().unwrap();
            }
        }

        $crate::export_fmi2!($model, ode = $n);
        $crate::export_fmi3!($model, ode = $n);
    };
}
