//! Which FMI call is legal in which state: one table (after the modelica
//! Reference FMUs' masks). A call outside its states is refused with
//! "illegal call sequence" and changes nothing.

/// The states of a Co-Simulation instance (FMI 2.0, section 4.2.4; this unit
/// never runs steps asynchronously, so it has no stepInProgress or stepCanceled).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum State {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Ready for the next fmi2DoStep.
    StepComplete,
    /// fmi2DoStep returned fmi2Discard.
    StepFailed,
    /// After fmi2Terminate.
    Terminated,
    /// A call returned fmi2Error; only getters, state restore, reset and free remain.
    Error,
}

impl State {
    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// The FMI functions whose legality depends on the state.
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValues,
    SetValues,
    GetFmuState,
    SetFmuState,
    SerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

const INSTANTIATED: u8 = State::Instantiated.bit();
const INITIALIZATION: u8 = State::InitializationMode.bit();
const STEP_COMPLETE: u8 = State::StepComplete.bit();
const STEP_FAILED: u8 = State::StepFailed.bit();
const TERMINATED: u8 = State::Terminated.bit();
const ERROR: u8 = State::Error.bit();
const ANY: u8 = INSTANTIATED | INITIALIZATION | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;

/// The states in which `call` is legal.
pub const fn allowed_states(call: Call) -> u8 {
    match call {
        Call::SetDebugLogging | Call::Reset => ANY,
        Call::SetupExperiment | Call::EnterInitializationMode => INSTANTIATED,
        Call::ExitInitializationMode => INITIALIZATION,
        Call::Terminate => STEP_COMPLETE | STEP_FAILED,
        Call::GetValues => INITIALIZATION | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR,
        // Which variables may be set in which state is checked per variable.
        Call::SetValues => INSTANTIATED | INITIALIZATION | STEP_COMPLETE,
        Call::GetFmuState | Call::SetFmuState | Call::SerializeFmuState => ANY,
        Call::GetDirectionalDerivative => {
            INITIALIZATION | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR
        }
        Call::SetRealInputDerivatives => INSTANTIATED | INITIALIZATION | STEP_COMPLETE,
        Call::GetRealOutputDerivatives => STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR,
        Call::DoStep => STEP_COMPLETE,
        // Only legal while a step is pending, which never happens here.
        Call::CancelStep => 0,
        Call::GetStatus => STEP_COMPLETE | STEP_FAILED | TERMINATED,
    }
}

/// Whether `call` is legal in `state`.
pub const fn is_allowed(call: Call, state: State) -> bool {
    allowed_states(call) & state.bit() != 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_life_cycle_is_legal_and_its_reverse_is_not() {
        use Call::*;
        use State::*;
        for (call, state) in [
            (SetupExperiment, Instantiated),
            (EnterInitializationMode, Instantiated),
            (ExitInitializationMode, InitializationMode),
            (DoStep, StepComplete),
            (Terminate, StepComplete),
            (Reset, Terminated),
            (GetValues, Error),
        ] {
            assert!(is_allowed(call, state), "{call:?} in {state:?}");
        }
        for (call, state) in [
            (DoStep, Instantiated),
            (DoStep, InitializationMode),
            (DoStep, Terminated),
            (ExitInitializationMode, Instantiated),
            (EnterInitializationMode, StepComplete),
            (GetValues, Instantiated),
            (SetValues, Terminated),
            (Terminate, Instantiated),
            (CancelStep, StepComplete),
        ] {
            assert!(!is_allowed(call, state), "{call:?} in {state:?}");
        }
    }
}
