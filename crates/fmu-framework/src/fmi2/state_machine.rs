//! The FMI 2.0 state machines of Co-Simulation and Model Exchange as one table (FMI 2.0.4,
//! section 4.2.4 for Co-Simulation and section 3.2.3 for Model Exchange).
//!
//! An instance serves one interface, the fmuType it was instantiated with ([`Interface`]); the
//! table gives, for each call and interface, the phases in which the standard allows it. The
//! phases of the two machines are disjoint except for the common ones (instantiated,
//! initialization mode, terminated, error), so one [`Phase`] enum serves both: StepComplete
//! is reached only by a Co-Simulation instance, EventMode and ContinuousTimeMode only by a
//! Model Exchange one.

use crate::state_machine::{mask, Rules, CS_READABLE, EVERY, ME_READABLE};
pub use crate::state_machine::{Interface, Phase};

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
}

impl Rules for Call {
    fn allows(self, interface: Interface, phase: Phase) -> bool {
        self.allowed(interface) & phase.bit() != 0
    }

    fn serves(self, interface: Interface) -> bool {
        self.allowed(interface) != 0 || self == Call::CancelStep && interface == CoSimulation
    }

    fn errs_instance(self) -> bool {
        !matches!(self, Call::FreeInstance | Call::Reset)
    }

    fn is_fmu_state(self) -> bool {
        self == Call::FmuState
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
    }
}
