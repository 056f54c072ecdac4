//! Everything specific to FMI 2.0: its C types ([`ffi`]), the functions behind the exports
//! ([`abi`], and the exports themselves in `export.rs`), the table of calls × phases
//! ([`state_machine`]), the printf-style logger callback ([`logging`]) and the
//! modelDescription.xml ([`xml`]). The core (instance, variables, state blob, ODE) knows
//! nothing of it.

pub mod abi;
mod export;
pub mod ffi;
pub mod logging;
pub mod state_machine;
pub mod xml;
