//! The Co-Simulation state machine of the FMI guide, section 2, as a state enum and one
//! allowed-state mask per function.

use std::fmt;

/// An FMI 2.0 Co-Simulation instance state (*start/end* is "no instance").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub(crate) enum FmiState {
    Instantiated = 0,
    InitializationMode = 1,
    StepComplete = 2,
    /// Only after an asynchronous DoStep returned Pending: never entered here.
    StepInProgress = 3,
    StepFailed = 4,
    /// Only after CancelStep: never entered here.
    StepCanceled = 5,
    Terminated = 6,
    Error = 7,
    Fatal = 8,
}

impl FmiState {
    /// The state's name as the standard spells it.
    pub(crate) fn name(self) -> &'static str {
        match self {
            FmiState::Instantiated => "instantiated",
            FmiState::InitializationMode => "initializationMode",
            FmiState::StepComplete => "stepComplete",
            FmiState::StepInProgress => "stepInProgress",
            FmiState::StepFailed => "stepFailed",
            FmiState::StepCanceled => "stepCanceled",
            FmiState::Terminated => "terminated",
            FmiState::Error => "error",
            FmiState::Fatal => "fatal",
        }
    }

    const fn bit(self) -> u16 {
        1 << self as u8
    }
}

impl fmt::Display for FmiState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A set of states in which a function may be called.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Mask(u16);

impl Mask {
    const fn of(states: &[FmiState]) -> Mask {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= states[i].bit();
            i += 1;
        }
        Mask(bits)
    }

    pub(crate) const fn contains(self, s: FmiState) -> bool {
        self.0 & s.bit() != 0
    }
}

use FmiState as S;

/// Every state, including fatal (SetDebugLogging, FreeInstance: lenient, freeing is always
/// the right thing to let a master do).
pub(crate) const ANY: Mask = Mask::of(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::StepInProgress,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
    S::Fatal,
]);
/// SetupExperiment, EnterInitializationMode.
pub(crate) const SETUP: Mask = Mask::of(&[S::Instantiated]);
/// ExitInitializationMode.
pub(crate) const EXIT_INIT: Mask = Mask::of(&[S::InitializationMode]);
/// Terminate.
pub(crate) const TERMINATE: Mask = Mask::of(&[S::StepComplete, S::StepFailed]);
/// Reset, and the FMU-state functions.
pub(crate) const RESET: Mask = Mask::of(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
]);
/// The FMU-state functions (same states as Reset).
pub(crate) const FMU_STATE: Mask = RESET;
/// Get{Real,Integer,Boolean,String}: the standard's set plus *instantiated* (lenient: the
/// model answers its start values there).
pub(crate) const GET: Mask = RESET;
/// Set{Real,Integer,Boolean,String}; which variables may be set depends on the state.
pub(crate) const SET: Mask = Mask::of(&[S::Instantiated, S::InitializationMode, S::StepComplete]);
/// DoStep.
pub(crate) const DO_STEP: Mask = Mask::of(&[S::StepComplete]);
/// GetStatus and Get{Real,Integer,Boolean,String}Status.
pub(crate) const STATUS: Mask = Mask::of(&[
    S::StepComplete,
    S::StepInProgress,
    S::StepFailed,
    S::Terminated,
]);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_follow_the_table() {
        assert!(SETUP.contains(S::Instantiated) && !SETUP.contains(S::InitializationMode));
        assert!(EXIT_INIT.contains(S::InitializationMode) && !EXIT_INIT.contains(S::StepComplete));
        assert!(DO_STEP.contains(S::StepComplete) && !DO_STEP.contains(S::StepFailed));
        assert!(TERMINATE.contains(S::StepFailed) && !TERMINATE.contains(S::Error));
        assert!(GET.contains(S::Error) && GET.contains(S::Instantiated) && !GET.contains(S::Fatal));
        assert!(!SET.contains(S::Terminated) && !SET.contains(S::Error));
        assert!(!RESET.contains(S::StepInProgress) && !RESET.contains(S::Fatal));
        assert!(STATUS.contains(S::StepFailed) && !STATUS.contains(S::Error));
        assert!(ANY.contains(S::Fatal));
        assert_eq!(S::InitializationMode.to_string(), "initializationMode");
    }
}
