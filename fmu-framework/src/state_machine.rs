//! The FMI 2.0 Co-Simulation state machine as one table (FMI 2.0.4, section 4.2.4).
//!
//! doStep here is synchronous and never answers fmi2Discard or fmi2Pending, so the states
//! stepInProgress, stepFailed and stepCanceled cannot be reached; a failed step goes to
//! `Error`. No function answers fmi2Fatal: a caught panic is an error of this instance only.

/// Where an instance is in the state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
}

impl Phase {
    pub const ALL: [Phase; 5] =
        [Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete, Phase::Terminated, Phase::Error];

    const fn bit(self) -> u8 {
        1 << self as u8
    }

    pub fn code(self) -> u8 {
        self as u8
    }

    pub fn from_code(code: u8) -> Option<Phase> {
        Phase::ALL.into_iter().find(|p| p.code() == code)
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
}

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
const READABLE: u8 = mask(&[InitializationMode, StepComplete, Terminated, Error]);

impl Call {
    /// The phases in which the standard allows this call.
    const fn allowed(self) -> u8 {
        match self {
            Call::SetDebugLogging | Call::FreeInstance | Call::Reset | Call::FmuState => EVERY,
            Call::SetupExperiment | Call::EnterInitializationMode => mask(&[Instantiated]),
            Call::ExitInitializationMode => mask(&[InitializationMode]),
            Call::Terminate => mask(&[StepComplete]),
            Call::Get | Call::GetDirectionalDerivative | Call::GetRealOutputDerivatives => READABLE,
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString | Call::SetRealInputDerivatives => {
                mask(&[Instantiated, InitializationMode, StepComplete])
            }
            Call::DoStep => mask(&[StepComplete]),
            // Only legal in stepInProgress, which an instance of ours never is.
            Call::CancelStep => 0,
            Call::GetStatus => mask(&[StepComplete, Terminated]),
        }
    }

    pub fn allows(self, phase: Phase) -> bool {
        self.allowed() & phase.bit() != 0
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
        assert!(Call::SetupExperiment.allows(Instantiated));
        assert!(!Call::SetupExperiment.allows(InitializationMode));
        assert!(Call::ExitInitializationMode.allows(InitializationMode));
        assert!(Call::DoStep.allows(StepComplete));
        assert!(!Call::DoStep.allows(Terminated));
        assert!(!Call::DoStep.allows(Error));
        assert!(!Call::Get.allows(Instantiated));
        assert!(Call::Get.allows(Error));
        assert!(Call::Reset.allows(Error) && Call::FreeInstance.allows(Error));
        assert!(!Call::CancelStep.allows(StepComplete));
        for p in Phase::ALL {
            assert_eq!(Phase::from_code(p.code()), Some(p));
        }
    }
}
