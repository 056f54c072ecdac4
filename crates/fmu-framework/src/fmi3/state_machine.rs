//! The FMI 3.0 state machines of Co-Simulation and Model Exchange as one table (FMI 3.0.2,
//! sections 3.2 and 4.2 and the common functions of 2.3).
//!
//! The phases are the core's: StepComplete is Step Mode. What this framework never reaches:
//! Configuration and Reconfiguration Mode (no model has structural parameters, so
//! fmi3EnterConfigurationMode is legal in Instantiated but refused), Event Mode of a
//! Co-Simulation instance (hasEventMode="false", eventModeUsed must be false), Intermediate
//! Update Mode (no intermediate update) and Step Discarded (a failed step is an error); Clock
//! Activation Mode belongs to Scheduled Execution, which is not offered.

use crate::state_machine::{mask, Rules, CS_READABLE, EVERY, ME_READABLE};
pub use crate::state_machine::{Interface, Phase};

/// An FMI 3.0 function that takes an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    /// fmi3Get{VariableType}, and the clock getters (no clocks: only empty requests succeed).
    Get,
    /// fmi3Set{VariableType} of Float64 (the only type continuous inputs have).
    SetFloat64,
    /// The other setters, and the clock setters.
    SetOther,
    GetVariableDependencies,
    FmuState,
    GetDirectionalDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    // Co-Simulation (section 4.2.1).
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    // Scheduled Execution: never instantiated.
    ActivateModelPartition,
    // Model Exchange (section 3.2.1).
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOf,
}

use Interface::*;
use Phase::*;

impl Call {
    /// The phases in which the standard allows this call for an instance of `interface`; 0 for
    /// a function of the other interface (or of none that can be instantiated).
    const fn allowed(self, interface: Interface) -> u8 {
        match (self, interface) {
            (Call::SetDebugLogging | Call::FreeInstance | Call::Reset | Call::FmuState, _) => EVERY,
            (Call::GetVariableDependencies, _) => EVERY,
            (Call::EnterInitializationMode | Call::EnterConfigurationMode, _) => mask(&[Instantiated]),
            // Co-Simulation continues in Step Mode (eventModeUsed is false), Model Exchange in
            // Event Mode.
            (Call::ExitInitializationMode, _) => mask(&[InitializationMode]),
            // Only from a configuration mode, which an instance of ours never is.
            (Call::ExitConfigurationMode, _) => 0,
            (Call::Terminate, CoSimulation) => mask(&[StepComplete]),
            (Call::Terminate, ModelExchange) => mask(&[EventMode, ContinuousTimeMode]),
            (Call::Get | Call::GetDirectionalDerivative, CoSimulation) => CS_READABLE,
            (Call::Get | Call::GetDirectionalDerivative, ModelExchange) => ME_READABLE,
            // Which variables may be set in which phase is checked per variable (instance.rs).
            (Call::SetFloat64 | Call::SetOther, CoSimulation) => {
                mask(&[Instantiated, InitializationMode, StepComplete])
            }
            // In Continuous-Time Mode only continuous inputs (all Float64) may change.
            (Call::SetFloat64, ModelExchange) => {
                mask(&[Instantiated, InitializationMode, EventMode, ContinuousTimeMode])
            }
            (Call::SetOther, ModelExchange) => mask(&[Instantiated, InitializationMode, EventMode]),
            // Event Mode of Co-Simulation needs hasEventMode; discrete states need clocks or events.
            (Call::EnterEventMode, CoSimulation) => 0,
            (Call::EnterEventMode, ModelExchange) => mask(&[ContinuousTimeMode]),
            (Call::EvaluateDiscreteStates, _) => 0,
            (Call::UpdateDiscreteStates, CoSimulation) => 0,
            (Call::UpdateDiscreteStates, ModelExchange) => mask(&[EventMode]),
            // Co-Simulation only. fmi3EnterStepMode leaves Event Mode, never reached here.
            (Call::EnterStepMode, CoSimulation) => mask(&[EventMode]),
            (Call::GetOutputDerivatives, CoSimulation) => mask(&[StepComplete, Terminated, Error]),
            (Call::DoStep, CoSimulation) => mask(&[StepComplete]),
            (Call::EnterStepMode | Call::GetOutputDerivatives | Call::DoStep, ModelExchange) => 0,
            (Call::ActivateModelPartition, _) => 0,
            // Model Exchange only (section 3.2.1).
            (Call::EnterContinuousTimeMode, ModelExchange) => mask(&[EventMode]),
            (Call::CompletedIntegratorStep | Call::SetContinuousStates, ModelExchange) => mask(&[ContinuousTimeMode]),
            (Call::SetTime, ModelExchange) => mask(&[EventMode, ContinuousTimeMode]),
            (Call::GetEventIndicators | Call::GetContinuousStates, ModelExchange) => ME_READABLE,
            // The derivatives need the initial state, computed when initialization ends.
            (Call::GetContinuousStateDerivatives, ModelExchange) => {
                mask(&[EventMode, ContinuousTimeMode, Terminated, Error])
            }
            (Call::GetNominalsOfContinuousStates, ModelExchange) => {
                mask(&[Instantiated, EventMode, ContinuousTimeMode, Terminated, Error])
            }
            // The numbers of states and event indicators are structural: known in every phase.
            (Call::GetNumberOf, ModelExchange) => EVERY,
            (
                Call::EnterContinuousTimeMode
                | Call::CompletedIntegratorStep
                | Call::SetTime
                | Call::SetContinuousStates
                | Call::GetContinuousStateDerivatives
                | Call::GetEventIndicators
                | Call::GetContinuousStates
                | Call::GetNominalsOfContinuousStates
                | Call::GetNumberOf,
                CoSimulation,
            ) => 0,
        }
    }
}

impl Rules for Call {
    fn allows(self, interface: Interface, phase: Phase) -> bool {
        self.allowed(interface) & phase.bit() != 0
    }

    /// Functions legal only in a phase this framework never reaches still belong to their
    /// interface: the refusal then says "not allowed in state ...".
    fn serves(self, interface: Interface) -> bool {
        self.allowed(interface) != 0
            || matches!(self, Call::ExitConfigurationMode | Call::EvaluateDiscreteStates)
            || matches!((self, interface), (Call::EnterEventMode | Call::UpdateDiscreteStates, CoSimulation))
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
    fn co_simulation_calls_follow_the_standard() {
        let cs = CoSimulation;
        assert!(Call::EnterInitializationMode.allows(cs, Instantiated));
        assert!(!Call::EnterInitializationMode.allows(cs, InitializationMode));
        assert!(Call::DoStep.allows(cs, StepComplete) && !Call::DoStep.allows(cs, Terminated));
        assert!(!Call::Get.allows(cs, Instantiated) && Call::Get.allows(cs, Error));
        assert!(Call::Reset.allows(cs, Error) && Call::FreeInstance.allows(cs, Error));
        assert!(!Call::EnterEventMode.allows(cs, StepComplete) && Call::EnterEventMode.serves(cs));
        assert!(!Call::SetTime.serves(cs) && !Call::ActivateModelPartition.serves(cs));
    }

    #[test]
    fn model_exchange_calls_follow_the_standard() {
        let me = ModelExchange;
        assert!(Call::SetContinuousStates.allows(me, ContinuousTimeMode));
        assert!(!Call::SetContinuousStates.allows(me, EventMode));
        assert!(Call::EnterEventMode.allows(me, ContinuousTimeMode) && !Call::EnterEventMode.allows(me, EventMode));
        assert!(Call::UpdateDiscreteStates.allows(me, EventMode));
        assert!(!Call::DoStep.serves(me) && Call::GetNumberOf.allows(me, Instantiated));
        for call in [Call::DoStep, Call::SetFloat64, Call::Get] {
            assert!(!call.allows(me, StepComplete), "{call:?}");
        }
    }
}
