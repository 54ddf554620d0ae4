//! The FMI 2.0 C ABI, written from the standard's definitions: the platform types, the
//! callback structures, and one function-pointer type per function of the API.
#![allow(non_camel_case_types, non_snake_case)]

use std::ffi::{c_char, c_int, c_uint, c_void};

/// FMI 2 `fmi2CallbackLogger`: variadic, `printf`-style.
pub type Fmi2Logger = unsafe extern "C" fn(
    component_environment: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
    ...
);

/// `fmi2Component`.
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`.
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference`.
pub type fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type fmi2Real = f64;
/// `fmi2Integer`.
pub type fmi2Integer = c_int;
/// `fmi2Boolean`.
pub type fmi2Boolean = c_int;
/// `fmi2Char`.
pub type fmi2Char = c_char;
/// `fmi2String`.
pub type fmi2String = *const fmi2Char;
/// `fmi2Byte`.
pub type fmi2Byte = c_char;
/// `fmi2Status` (enum: OK, Warning, Discard, Error, Fatal, Pending).
pub type fmi2Status = c_int;
/// `fmi2Type` (enum: ModelExchange, CoSimulation).
pub type fmi2Type = c_int;
/// `fmi2StatusKind` (enum: DoStepStatus, PendingStatus, LastSuccessfulTime, Terminated).
pub type fmi2StatusKind = c_int;

/// `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: fmi2Type = 1;
/// `fmi2True`.
pub const FMI2_TRUE: fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: fmi2Boolean = 0;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Logger.
    pub logger: Option<Fmi2Logger>,
    /// Memory allocation (we never use it).
    pub allocateMemory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// Memory release (we never use it).
    pub freeMemory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// Asynchronous step completion (we never use it).
    pub stepFinished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
    /// Passed back to the logger.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// `fmi2EventInfo` (Model Exchange).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2EventInfo {
    /// newDiscreteStatesNeeded.
    pub newDiscreteStatesNeeded: fmi2Boolean,
    /// terminateSimulation.
    pub terminateSimulation: fmi2Boolean,
    /// nominalsOfContinuousStatesChanged.
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    /// valuesOfContinuousStatesChanged.
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    /// nextEventTimeDefined.
    pub nextEventTimeDefined: fmi2Boolean,
    /// nextEventTime.
    pub nextEventTime: fmi2Real,
}

/// The function types of the FMI 2.0 standard.
pub mod types {
    use super::*;
    /// `fmi2GetTypesPlatformTYPE`.
    pub type fmi2GetTypesPlatformTYPE = unsafe extern "C" fn() -> *const c_char;
    /// `fmi2GetVersionTYPE`.
    pub type fmi2GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
    /// `fmi2SetDebugLoggingTYPE`.
    pub type fmi2SetDebugLoggingTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
    /// `fmi2InstantiateTYPE`.
    pub type fmi2InstantiateTYPE = unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component;
    /// `fmi2FreeInstanceTYPE`.
    pub type fmi2FreeInstanceTYPE = unsafe extern "C" fn(fmi2Component);
    /// `fmi2SetupExperimentTYPE`.
    pub type fmi2SetupExperimentTYPE = unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> fmi2Status;
    /// `fmi2EnterInitializationModeTYPE` (and the other calls that take only the instance).
    pub type fmi2ComponentOnlyTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
    /// `fmi2GetRealTYPE`.
    pub type fmi2GetRealTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Real,
    ) -> fmi2Status;
    /// `fmi2GetIntegerTYPE`.
    pub type fmi2GetIntegerTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Integer,
    ) -> fmi2Status;
    /// `fmi2GetBooleanTYPE`.
    pub type fmi2GetBooleanTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Boolean,
    ) -> fmi2Status;
    /// `fmi2GetStringTYPE`.
    pub type fmi2GetStringTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2String,
    ) -> fmi2Status;
    /// `fmi2SetRealTYPE`.
    pub type fmi2SetRealTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
    ) -> fmi2Status;
    /// `fmi2SetIntegerTYPE`.
    pub type fmi2SetIntegerTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
    ) -> fmi2Status;
    /// `fmi2SetBooleanTYPE`.
    pub type fmi2SetBooleanTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Boolean,
    ) -> fmi2Status;
    /// `fmi2SetStringTYPE`.
    pub type fmi2SetStringTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2String,
    ) -> fmi2Status;
    /// `fmi2GetFMUstateTYPE`.
    pub type fmi2GetFMUstateTYPE =
        unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    /// `fmi2SetFMUstateTYPE`.
    pub type fmi2SetFMUstateTYPE = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
    /// `fmi2FreeFMUstateTYPE`.
    pub type fmi2FreeFMUstateTYPE =
        unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    /// `fmi2SerializedFMUstateSizeTYPE`.
    pub type fmi2SerializedFMUstateSizeTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
    /// `fmi2SerializeFMUstateTYPE`.
    pub type fmi2SerializeFMUstateTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
    /// `fmi2DeSerializeFMUstateTYPE`.
    pub type fmi2DeSerializeFMUstateTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2Byte,
        usize,
        *mut fmi2FMUstate,
    ) -> fmi2Status;
    /// `fmi2GetDirectionalDerivativeTYPE`.
    pub type fmi2GetDirectionalDerivativeTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
        *mut fmi2Real,
    ) -> fmi2Status;
    /// `fmi2NewDiscreteStatesTYPE`.
    pub type fmi2NewDiscreteStatesTYPE =
        unsafe extern "C" fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status;
    /// `fmi2CompletedIntegratorStepTYPE`.
    pub type fmi2CompletedIntegratorStepTYPE = unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        *mut fmi2Boolean,
        *mut fmi2Boolean,
    ) -> fmi2Status;
    /// `fmi2SetTimeTYPE`.
    pub type fmi2SetTimeTYPE = unsafe extern "C" fn(fmi2Component, fmi2Real) -> fmi2Status;
    /// `fmi2SetContinuousStatesTYPE`.
    pub type fmi2SetContinuousStatesTYPE =
        unsafe extern "C" fn(fmi2Component, *const fmi2Real, usize) -> fmi2Status;
    /// `fmi2GetDerivativesTYPE` (and GetEventIndicators, GetContinuousStates, GetNominalsOfContinuousStates).
    pub type fmi2GetRealArrayTYPE =
        unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    /// `fmi2SetRealInputDerivativesTYPE`.
    pub type fmi2SetRealInputDerivativesTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *const fmi2Real,
    ) -> fmi2Status;
    /// `fmi2GetRealOutputDerivativesTYPE`.
    pub type fmi2GetRealOutputDerivativesTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *mut fmi2Real,
    ) -> fmi2Status;
    /// `fmi2DoStepTYPE`.
    pub type fmi2DoStepTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
    /// `fmi2GetStatusTYPE`.
    pub type fmi2GetStatusTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status;
    /// `fmi2GetRealStatusTYPE`.
    pub type fmi2GetRealStatusTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status;
    /// `fmi2GetIntegerStatusTYPE`.
    pub type fmi2GetIntegerStatusTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status;
    /// `fmi2GetBooleanStatusTYPE`.
    pub type fmi2GetBooleanStatusTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status;
    /// `fmi2GetStringStatusTYPE`.
    pub type fmi2GetStringStatusTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status;
}
