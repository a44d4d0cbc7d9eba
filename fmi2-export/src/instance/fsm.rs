//! The FMI 2.0 Co-Simulation state machine as data (FMI 2.0.4, section 4.2.4, the table of
//! "functions callable in each state").
//!
//! Each [`Call`] has the [`StateSet`] of states it may be called in; one check at the top of
//! every call ([`Call::allowed_in`]) rejects the rest with `illegal call sequence: ...`.
//! `stepInProgress` never occurs: [`crate::Model::do_step`] is synchronous.

use std::fmt;

/// The state of one instance.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum FsmState {
    /// After `fmi2Instantiate` (and `fmi2Reset`): parameters may be set, the experiment set up.
    Instantiated = 0,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode = 1,
    /// After a successful initialization or `fmi2DoStep`: ready for the next step.
    StepComplete = 2,
    /// A step was discarded (never entered by this layer; kept for states restored from hosts'
    /// expectations and for completeness of the table).
    StepFailed = 3,
    /// A step was cancelled (never entered: steps are synchronous).
    StepCanceled = 4,
    /// After `fmi2Terminate`.
    Terminated = 5,
    /// A call returned `fmi2Error` because the model failed; only getters, `fmi2Reset`,
    /// `fmi2FreeInstance` and the FMU-state functions are allowed.
    Error = 6,
    /// A call returned `fmi2Fatal` (a panic); only `fmi2FreeInstance` is allowed.
    Fatal = 7,
}

impl FsmState {
    /// Every state, in discriminant order.
    pub const ALL: [FsmState; 8] = [
        FsmState::Instantiated,
        FsmState::InitializationMode,
        FsmState::StepComplete,
        FsmState::StepFailed,
        FsmState::StepCanceled,
        FsmState::Terminated,
        FsmState::Error,
        FsmState::Fatal,
    ];

    /// The name used in log messages, e.g. `StepComplete`.
    pub fn name(self) -> &'static str {
        match self {
            FsmState::Instantiated => "Instantiated",
            FsmState::InitializationMode => "InitializationMode",
            FsmState::StepComplete => "StepComplete",
            FsmState::StepFailed => "StepFailed",
            FsmState::StepCanceled => "StepCanceled",
            FsmState::Terminated => "Terminated",
            FsmState::Error => "Error",
            FsmState::Fatal => "Fatal",
        }
    }

    /// The state with this discriminant (used by FMU-state deserialization).
    pub fn from_code(code: u8) -> Option<FsmState> {
        FsmState::ALL.get(code as usize).copied()
    }

    /// The discriminant.
    pub fn code(self) -> u8 {
        self as u8
    }
}

impl fmt::Display for FsmState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A set of [`FsmState`]s, as a bit mask.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct StateSet(u16);

impl StateSet {
    /// The empty set.
    pub const NONE: StateSet = StateSet(0);

    /// The set of exactly these states.
    pub const fn of(states: &[FsmState]) -> StateSet {
        let mut bits = 0u16;
        let mut i = 0;
        while i < states.len() {
            bits |= 1 << states[i] as u8;
            i += 1;
        }
        StateSet(bits)
    }

    /// Whether `s` is in the set.
    pub const fn contains(self, s: FsmState) -> bool {
        self.0 & (1 << s as u8) != 0
    }
}

use FsmState::*;

/// Every state but `Fatal` (where only `fmi2FreeInstance` is allowed).
const ANY_BUT_FATAL: StateSet = StateSet::of(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// Where values may be read (getters, directional derivatives).
const READABLE: StateSet = StateSet::of(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// Where values may be written.
const WRITABLE: StateSet = StateSet::of(&[Instantiated, InitializationMode, StepComplete]);
/// Where the `fmi2Get*Status` functions may be called.
const AFTER_STEP: StateSet = StateSet::of(&[StepComplete, StepFailed, StepCanceled, Terminated]);

/// The FMI functions that take an instance (all but `fmi2GetTypesPlatform`, `fmi2GetVersion`
/// and `fmi2Instantiate`).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)] // each variant is the function of the same name
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Call {
    /// The C name, e.g. `fmi2DoStep`.
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFMUstate => "fmi2GetFMUstate",
            Call::SetFMUstate => "fmi2SetFMUstate",
            Call::FreeFMUstate => "fmi2FreeFMUstate",
            Call::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFMUstate => "fmi2SerializeFMUstate",
            Call::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The states this function may be called in (FMI 2.0.4 section 4.2.4), with two
    /// deliberate choices: `fmi2FreeInstance` is also allowed in `Fatal` (the host must be
    /// able to release the memory), and `fmi2CancelStep`, whose only legal state
    /// (`stepInProgress`) never occurs, is accepted everywhere but `Fatal` so that it can
    /// say why it is not supported.
    pub fn allowed_in(self) -> StateSet {
        match self {
            Call::FreeInstance => StateSet::of(&FsmState::ALL),
            Call::SetDebugLogging | Call::Reset => ANY_BUT_FATAL,
            Call::GetFMUstate
            | Call::SetFMUstate
            | Call::FreeFMUstate
            | Call::SerializedFMUstateSize
            | Call::SerializeFMUstate
            | Call::DeSerializeFMUstate => ANY_BUT_FATAL,
            Call::SetupExperiment | Call::EnterInitializationMode => StateSet::of(&[Instantiated]),
            Call::ExitInitializationMode => StateSet::of(&[InitializationMode]),
            Call::Terminate => StateSet::of(&[StepComplete, StepFailed]),
            Call::GetReal
            | Call::GetInteger
            | Call::GetBoolean
            | Call::GetString
            | Call::GetDirectionalDerivative => READABLE,
            Call::SetReal
            | Call::SetInteger
            | Call::SetBoolean
            | Call::SetString
            | Call::SetRealInputDerivatives => WRITABLE,
            Call::GetRealOutputDerivatives => {
                StateSet::of(&[StepComplete, StepFailed, StepCanceled, Terminated, Error])
            }
            Call::DoStep => StateSet::of(&[StepComplete]),
            Call::CancelStep => ANY_BUT_FATAL,
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => AFTER_STEP,
        }
    }
}

impl fmt::Display for Call {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn do_step_only_after_initialization() {
        let m = Call::DoStep.allowed_in();
        for s in FsmState::ALL {
            assert_eq!(m.contains(s), s == StepComplete, "{s}");
        }
    }

    #[test]
    fn only_free_instance_after_fatal() {
        for c in [
            Call::Reset,
            Call::GetReal,
            Call::SetFMUstate,
            Call::SetDebugLogging,
        ] {
            assert!(!c.allowed_in().contains(Fatal), "{c}");
        }
        assert!(Call::FreeInstance.allowed_in().contains(Fatal));
    }

    #[test]
    fn getters_not_in_instantiated() {
        // FMI 2.0.4 table 4.2.4: fmi2GetReal is not callable in `instantiated`.
        assert!(!Call::GetReal.allowed_in().contains(Instantiated));
        assert!(Call::SetReal.allowed_in().contains(Instantiated));
    }

    #[test]
    fn codes_round_trip() {
        for s in FsmState::ALL {
            assert_eq!(FsmState::from_code(s.code()), Some(s));
        }
        assert_eq!(FsmState::from_code(8), None);
    }
}
