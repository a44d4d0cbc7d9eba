//! `fmi2_export::abi::sys` (the mirror the FMU binaries use) is the same as bindgen's output
//! of the official FMI 2.0 headers in `fmi_sys::fmi2`: every typedef is the identical Rust
//! type, every constant has the same value, and the callback struct has the same layout. The
//! exported functions themselves are checked against bindgen's typedefs, too.
#![allow(non_snake_case)]

mod abi_support;
use fmi_sys::fmi2 as bindgen;
use fmi2_export::abi::sys as ours;
use std::marker::PhantomData;
use std::mem::{align_of, offset_of, size_of};

fmi2_export::export_fmu!(abi_support::Lag);

/// Compiles only if both paths name the identical type.
macro_rules! same_types {
    ($($t:ident)*) => {$(
        const _: PhantomData<bindgen::$t> = PhantomData::<ours::$t>;
    )*};
}

same_types! {
    fmi2Component fmi2ComponentEnvironment fmi2FMUstate fmi2ValueReference fmi2Real
    fmi2Integer fmi2Boolean fmi2Char fmi2String fmi2Byte fmi2Status fmi2Type fmi2StatusKind
    fmi2CallbackLogger fmi2CallbackAllocateMemory fmi2CallbackFreeMemory fmi2StepFinished
    fmi2GetTypesPlatformTYPE fmi2GetVersionTYPE fmi2SetDebugLoggingTYPE
    fmi2FreeInstanceTYPE fmi2SetupExperimentTYPE fmi2EnterInitializationModeTYPE
    fmi2ExitInitializationModeTYPE fmi2TerminateTYPE fmi2ResetTYPE fmi2GetRealTYPE
    fmi2GetIntegerTYPE fmi2GetBooleanTYPE fmi2GetStringTYPE fmi2SetRealTYPE fmi2SetIntegerTYPE
    fmi2SetBooleanTYPE fmi2SetStringTYPE fmi2GetFMUstateTYPE fmi2SetFMUstateTYPE
    fmi2FreeFMUstateTYPE fmi2SerializedFMUstateSizeTYPE fmi2SerializeFMUstateTYPE
    fmi2DeSerializeFMUstateTYPE fmi2GetDirectionalDerivativeTYPE
    fmi2SetRealInputDerivativesTYPE fmi2GetRealOutputDerivativesTYPE fmi2DoStepTYPE
    fmi2CancelStepTYPE fmi2GetStatusTYPE fmi2GetRealStatusTYPE fmi2GetIntegerStatusTYPE
    fmi2GetBooleanStatusTYPE fmi2GetStringStatusTYPE
}

/// The 34 exported functions against bindgen's typedefs of the header.
const _: bindgen::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
const _: bindgen::fmi2GetVersionTYPE = Some(fmi2GetVersion);
const _: bindgen::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
// fmi2Instantiate takes `*const fmi2CallbackFunctions`, a struct, which is a distinct
// (nominal) type in each crate: its signature is checked with the struct replaced, and the
// struct's layout by `callback_struct_has_the_header_layout`.
type InstantiateWith<F> = Option<
    unsafe extern "C" fn(
        bindgen::fmi2String,
        bindgen::fmi2Type,
        bindgen::fmi2String,
        bindgen::fmi2String,
        *const F,
        bindgen::fmi2Boolean,
        bindgen::fmi2Boolean,
    ) -> bindgen::fmi2Component,
>;
const _: PhantomData<InstantiateWith<bindgen::fmi2CallbackFunctions>> =
    PhantomData::<bindgen::fmi2InstantiateTYPE>;
const _: PhantomData<InstantiateWith<ours::fmi2CallbackFunctions>> =
    PhantomData::<ours::fmi2InstantiateTYPE>;
const _: InstantiateWith<ours::fmi2CallbackFunctions> = Some(fmi2Instantiate);
const _: bindgen::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
const _: bindgen::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
const _: bindgen::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
const _: bindgen::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
const _: bindgen::fmi2TerminateTYPE = Some(fmi2Terminate);
const _: bindgen::fmi2ResetTYPE = Some(fmi2Reset);
const _: bindgen::fmi2GetRealTYPE = Some(fmi2GetReal);
const _: bindgen::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
const _: bindgen::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
const _: bindgen::fmi2GetStringTYPE = Some(fmi2GetString);
const _: bindgen::fmi2SetRealTYPE = Some(fmi2SetReal);
const _: bindgen::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
const _: bindgen::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
const _: bindgen::fmi2SetStringTYPE = Some(fmi2SetString);
const _: bindgen::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
const _: bindgen::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
const _: bindgen::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
const _: bindgen::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
const _: bindgen::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
const _: bindgen::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
const _: bindgen::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
const _: bindgen::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
const _: bindgen::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
const _: bindgen::fmi2DoStepTYPE = Some(fmi2DoStep);
const _: bindgen::fmi2CancelStepTYPE = Some(fmi2CancelStep);
const _: bindgen::fmi2GetStatusTYPE = Some(fmi2GetStatus);
const _: bindgen::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
const _: bindgen::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
const _: bindgen::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
const _: bindgen::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);

#[test]
fn constants_have_the_header_values() {
    assert_eq!(ours::fmi2TypesPlatform, bindgen::fmi2TypesPlatform);
    assert_eq!(ours::fmi2Version, bindgen::fmi2Version);
    assert_eq!(
        (ours::fmi2True, ours::fmi2False),
        (bindgen::fmi2True, bindgen::fmi2False)
    );
    let status = [
        (ours::fmi2Status_fmi2OK, bindgen::fmi2Status_fmi2OK),
        (
            ours::fmi2Status_fmi2Warning,
            bindgen::fmi2Status_fmi2Warning,
        ),
        (
            ours::fmi2Status_fmi2Discard,
            bindgen::fmi2Status_fmi2Discard,
        ),
        (ours::fmi2Status_fmi2Error, bindgen::fmi2Status_fmi2Error),
        (ours::fmi2Status_fmi2Fatal, bindgen::fmi2Status_fmi2Fatal),
        (
            ours::fmi2Status_fmi2Pending,
            bindgen::fmi2Status_fmi2Pending,
        ),
        (
            ours::fmi2Type_fmi2ModelExchange,
            bindgen::fmi2Type_fmi2ModelExchange,
        ),
        (
            ours::fmi2Type_fmi2CoSimulation,
            bindgen::fmi2Type_fmi2CoSimulation,
        ),
        (
            ours::fmi2StatusKind_fmi2DoStepStatus,
            bindgen::fmi2StatusKind_fmi2DoStepStatus,
        ),
        (
            ours::fmi2StatusKind_fmi2PendingStatus,
            bindgen::fmi2StatusKind_fmi2PendingStatus,
        ),
        (
            ours::fmi2StatusKind_fmi2LastSuccessfulTime,
            bindgen::fmi2StatusKind_fmi2LastSuccessfulTime,
        ),
        (
            ours::fmi2StatusKind_fmi2Terminated,
            bindgen::fmi2StatusKind_fmi2Terminated,
        ),
    ];
    for (a, b) in status {
        assert_eq!(a, b);
    }
}

#[test]
fn callback_struct_has_the_header_layout() {
    type A = ours::fmi2CallbackFunctions;
    type B = bindgen::fmi2CallbackFunctions;
    assert_eq!(
        (size_of::<A>(), align_of::<A>()),
        (size_of::<B>(), align_of::<B>())
    );
    assert_eq!(offset_of!(A, logger), offset_of!(B, logger));
    assert_eq!(offset_of!(A, allocateMemory), offset_of!(B, allocateMemory));
    assert_eq!(offset_of!(A, freeMemory), offset_of!(B, freeMemory));
    assert_eq!(offset_of!(A, stepFinished), offset_of!(B, stepFinished));
    assert_eq!(
        offset_of!(A, componentEnvironment),
        offset_of!(B, componentEnvironment)
    );
    // Same field types, too.
    let b: B = B {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let _a: A = A {
        logger: b.logger,
        allocateMemory: b.allocateMemory,
        freeMemory: b.freeMemory,
        stepFinished: b.stepFinished,
        componentEnvironment: b.componentEnvironment,
    };
}
