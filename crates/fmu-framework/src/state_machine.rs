//! The phases of an instance, common to every FMI version, and the contract of a version's
//! table of calls ([`Rules`]).
//!
//! The phase is part of the simulation (an FMU state stores it, the safe instance layer decides
//! with it which variables may change), so it lives in the core; which function is legal in
//! which phase is the standard's, so each version's table lives beside its C layer
//! (`fmi2::state_machine`). The phases of FMI 2.0 and 3.0 that this framework can reach are the
//! same: StepComplete is FMI 3.0's Step Mode, EventMode and ContinuousTimeMode are Model
//! Exchange's in both; a Co-Simulation instance never enters EventMode (no event mode is
//! declared), and configuration modes need structural parameters, which no model has.
//!
//! Steps are synchronous and never answer Discard or Pending, so stepInProgress, stepFailed
//! and stepCanceled cannot be reached; a failed step goes to `Error`. No function answers
//! Fatal: a caught panic is an error of this instance only.

/// The interface an instance serves: the fmuType given to fmi2Instantiate (in FMI 3.0, the
/// fmi3Instantiate* function called).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    pub fn name(self) -> &'static str {
        match self {
            Interface::CoSimulation => "Co-Simulation",
            Interface::ModelExchange => "Model Exchange",
        }
    }

    /// The byte of the FMU state format.
    pub fn code(self) -> u8 {
        self as u8
    }

    pub fn from_code(code: u8) -> Option<Interface> {
        [Interface::CoSimulation, Interface::ModelExchange].into_iter().find(|i| i.code() == code)
    }

    /// The phases an instance of this interface can be in.
    pub fn phases(self) -> &'static [Phase] {
        match self {
            Interface::CoSimulation => &Phase::CO_SIMULATION,
            Interface::ModelExchange => &Phase::MODEL_EXCHANGE,
        }
    }
}

/// Where an instance is in the state machine. The codes (the FMU state format stores them)
/// are stable: the Model Exchange phases were appended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
    EventMode,
    ContinuousTimeMode,
}

impl Phase {
    /// Every phase of either interface.
    pub const ALL: [Phase; 7] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::Terminated,
        Phase::Error,
        Phase::EventMode,
        Phase::ContinuousTimeMode,
    ];
    /// The reachable phases of a Co-Simulation instance.
    pub const CO_SIMULATION: [Phase; 5] =
        [Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete, Phase::Terminated, Phase::Error];
    /// The phases of a Model Exchange instance.
    pub const MODEL_EXCHANGE: [Phase; 6] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::EventMode,
        Phase::ContinuousTimeMode,
        Phase::Terminated,
        Phase::Error,
    ];

    pub const fn bit(self) -> u8 {
        1 << self as u8
    }

    pub fn code(self) -> u8 {
        self as u8
    }

    pub fn from_code(code: u8) -> Option<Phase> {
        Phase::ALL.into_iter().find(|p| p.code() == code)
    }

    /// Whether an instance of `interface` can be in this phase.
    pub fn belongs_to(self, interface: Interface) -> bool {
        interface.phases().contains(&self)
    }

    /// After initialization and before termination: a fixed parameter can no longer change.
    pub fn is_running(self) -> bool {
        matches!(self, Phase::StepComplete | Phase::EventMode | Phase::ContinuousTimeMode)
    }
}

/// The bit set of `phases`, for a version's table.
pub const fn mask(phases: &[Phase]) -> u8 {
    let mut m = 0;
    let mut i = 0;
    while i < phases.len() {
        m |= phases[i].bit();
        i += 1;
    }
    m
}

/// Every phase: calls the standard allows at any time (FMI 2 and FMI 3 alike).
pub const EVERY: u8 = mask(&Phase::ALL);
/// The phases in which a Co-Simulation instance's variables may be read.
pub const CS_READABLE: u8 = mask(&[Phase::InitializationMode, Phase::StepComplete, Phase::Terminated, Phase::Error]);
/// The phases in which a Model Exchange instance's variables may be read.
pub const ME_READABLE: u8 =
    mask(&[Phase::InitializationMode, Phase::EventMode, Phase::ContinuousTimeMode, Phase::Terminated, Phase::Error]);

/// A version's table of the functions that take an instance: when each is legal, and what a
/// refusal does. [`Instance::check_phase`](crate::instance::Instance::check_phase) asks it.
pub trait Rules: Copy {
    /// Whether the standard allows the call for an instance of `interface` in `phase`.
    fn allows(self, interface: Interface, phase: Phase) -> bool;
    /// Whether the call belongs to `interface` at all (legal in some phase of it).
    fn serves(self, interface: Interface) -> bool;
    /// Whether an error in this call leaves the instance in `Error` (all but freeing/resetting it).
    fn errs_instance(self) -> bool;
    /// Whether this is a get/set/free/serialize FMU state call (refused without the capability).
    fn is_fmu_state(self) -> bool;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        for p in Phase::ALL {
            assert_eq!(Phase::from_code(p.code()), Some(p));
        }
        for i in [Interface::CoSimulation, Interface::ModelExchange] {
            assert_eq!(Interface::from_code(i.code()), Some(i));
            assert!(i.phases().iter().all(|p| p.belongs_to(i)));
        }
    }
}
