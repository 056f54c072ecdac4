//! The FMI 2.0 state machines of Co-Simulation and Model Exchange as one table (FMI 2.0.4,
//! section 4.2.4 for Co-Simulation and section 3.2.3 for Model Exchange).
//!
//! An instance serves one interface, the fmuType it was instantiated with ([`Interface`]); the
//! table gives, for each call and interface, the phases in which the standard allows it. The
//! phases of the two machines are disjoint except for the common ones (instantiated,
//! initialization mode, terminated, error), so one [`Phase`] enum serves both: StepComplete
//! is reached only by a Co-Simulation instance, EventMode and ContinuousTimeMode only by a
//! Model Exchange one.
//!
//! doStep here is synchronous and never answers fmi2Discard or fmi2Pending, so the states
//! stepInProgress, stepFailed and stepCanceled cannot be reached; a failed step goes to
//! `Error`. No function answers fmi2Fatal: a caught panic is an error of this instance only.

/// The interface an instance serves: the fmuType given to fmi2Instantiate.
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

    const fn bit(self) -> u8 {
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

/// An FMI function that takes an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    // Model Exchange (FMI 2.0.4, section 3.2.2).
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetEventIndicators,
    GetContinuousStates,
    GetDerivatives,
    GetNominalsOfContinuousStates,
}

use Interface::*;
use Phase::*;

const fn mask(phases: &[Phase]) -> u8 {
    let mut m = 0;
    let mut i = 0;
    while i < phases.len() {
        m |= phases[i].bit();
        i += 1;
    }
    m
}

const EVERY: u8 = mask(&Phase::ALL);
const CS_READABLE: u8 = mask(&[InitializationMode, StepComplete, Terminated, Error]);
const ME_READABLE: u8 = mask(&[InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error]);

impl Call {
    /// The phases in which the standard allows this call for an instance of `interface`; 0 for
    /// a function of the other interface.
    const fn allowed(self, interface: Interface) -> u8 {
        match (self, interface) {
            (Call::SetDebugLogging | Call::FreeInstance | Call::Reset | Call::FmuState, _) => EVERY,
            (Call::SetupExperiment | Call::EnterInitializationMode, _) => mask(&[Instantiated]),
            // Co-Simulation continues in StepComplete, Model Exchange in EventMode.
            (Call::ExitInitializationMode, _) => mask(&[InitializationMode]),
            (Call::Terminate, CoSimulation) => mask(&[StepComplete]),
            (Call::Terminate, ModelExchange) => mask(&[EventMode, ContinuousTimeMode]),
            (Call::Get | Call::GetDirectionalDerivative, CoSimulation) => CS_READABLE,
            (Call::Get | Call::GetDirectionalDerivative, ModelExchange) => ME_READABLE,
            // Which variables may be set in which phase is checked per variable (instance.rs).
            (Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString, CoSimulation) => {
                mask(&[Instantiated, InitializationMode, StepComplete])
            }
            // In continuous-time mode only continuous Real inputs may change (FMI 2.0.4 §3.2.3:
            // the other setters have no entry in that column).
            (Call::SetReal, ModelExchange) => mask(&[Instantiated, InitializationMode, EventMode, ContinuousTimeMode]),
            (Call::SetInteger | Call::SetBoolean | Call::SetString, ModelExchange) => {
                mask(&[Instantiated, InitializationMode, EventMode])
            }
            // Co-Simulation only.
            (Call::GetRealOutputDerivatives, CoSimulation) => CS_READABLE,
            (Call::SetRealInputDerivatives, CoSimulation) => mask(&[Instantiated, InitializationMode, StepComplete]),
            (Call::DoStep, CoSimulation) => mask(&[StepComplete]),
            // Only legal in stepInProgress, which an instance of ours never is.
            (Call::CancelStep, CoSimulation) => 0,
            (Call::GetStatus, CoSimulation) => mask(&[StepComplete, Terminated]),
            (
                Call::GetRealOutputDerivatives
                | Call::SetRealInputDerivatives
                | Call::DoStep
                | Call::CancelStep
                | Call::GetStatus,
                ModelExchange,
            ) => 0,
            // Model Exchange only (FMI 2.0.4, section 3.2.3).
            (Call::EnterEventMode, ModelExchange) => mask(&[EventMode, ContinuousTimeMode]),
            (Call::NewDiscreteStates | Call::EnterContinuousTimeMode, ModelExchange) => mask(&[EventMode]),
            (Call::CompletedIntegratorStep | Call::SetContinuousStates, ModelExchange) => mask(&[ContinuousTimeMode]),
            (Call::SetTime, ModelExchange) => mask(&[EventMode, ContinuousTimeMode]),
            (Call::GetEventIndicators | Call::GetContinuousStates, ModelExchange) => ME_READABLE,
            (Call::GetDerivatives, ModelExchange) => mask(&[EventMode, ContinuousTimeMode, Terminated, Error]),
            (Call::GetNominalsOfContinuousStates, ModelExchange) => {
                mask(&[Instantiated, EventMode, ContinuousTimeMode, Terminated, Error])
            }
            (
                Call::EnterEventMode
                | Call::NewDiscreteStates
                | Call::EnterContinuousTimeMode
                | Call::CompletedIntegratorStep
                | Call::SetTime
                | Call::SetContinuousStates
                | Call::GetEventIndicators
                | Call::GetContinuousStates
                | Call::GetDerivatives
                | Call::GetNominalsOfContinuousStates,
                CoSimulation,
            ) => 0,
        }
    }

    pub fn allows(self, interface: Interface, phase: Phase) -> bool {
        self.allowed(interface) & phase.bit() != 0
    }

    /// Whether the call belongs to `interface` at all (legal in some phase of it).
    pub fn serves(self, interface: Interface) -> bool {
        self.allowed(interface) != 0 || self == Call::CancelStep && interface == CoSimulation
    }

    /// Whether an error in this call leaves the instance in `Error` (all but freeing/resetting it).
    pub fn errs_instance(self) -> bool {
        !matches!(self, Call::FreeInstance | Call::Reset)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn life_cycle_calls_follow_the_standard() {
        let cs = CoSimulation;
        assert!(Call::SetupExperiment.allows(cs, Instantiated));
        assert!(!Call::SetupExperiment.allows(cs, InitializationMode));
        assert!(Call::ExitInitializationMode.allows(cs, InitializationMode));
        assert!(Call::DoStep.allows(cs, StepComplete));
        assert!(!Call::DoStep.allows(cs, Terminated));
        assert!(!Call::DoStep.allows(cs, Error));
        assert!(!Call::Get.allows(cs, Instantiated));
        assert!(Call::Get.allows(cs, Error));
        assert!(Call::Reset.allows(cs, Error) && Call::FreeInstance.allows(cs, Error));
        assert!(!Call::CancelStep.allows(cs, StepComplete));
        for p in Phase::ALL {
            assert_eq!(Phase::from_code(p.code()), Some(p));
        }
    }

    #[test]
    fn model_exchange_calls_follow_the_standard() {
        let me = ModelExchange;
        assert!(Call::SetContinuousStates.allows(me, ContinuousTimeMode));
        assert!(!Call::SetContinuousStates.allows(me, EventMode));
        assert!(!Call::GetDerivatives.allows(me, InitializationMode) && !Call::GetDerivatives.allows(me, Instantiated));
        assert!(Call::GetDerivatives.allows(me, Terminated));
        assert!(Call::GetNominalsOfContinuousStates.allows(me, Instantiated));
        assert!(Call::Terminate.allows(me, EventMode) && Call::Terminate.allows(me, ContinuousTimeMode));
        assert!(!Call::DoStep.serves(me) && !Call::GetStatus.serves(me));
        assert!(!Call::GetDerivatives.serves(CoSimulation) && Call::CancelStep.serves(CoSimulation));
        // No call of an interface is allowed in a phase of the other one.
        for call in [Call::DoStep, Call::GetStatus, Call::SetReal, Call::Get] {
            assert!(!call.allows(me, StepComplete), "{call:?}");
        }
        for call in [Call::SetTime, Call::SetReal, Call::Get, Call::Terminate] {
            assert!(!call.allows(CoSimulation, EventMode) && !call.allows(CoSimulation, ContinuousTimeMode));
        }
        for i in [CoSimulation, ModelExchange] {
            assert_eq!(Interface::from_code(i.code()), Some(i));
            assert!(i.phases().iter().all(|p| p.belongs_to(i)));
        }
    }
}
