//! The FMI 3.0 C ABI, written from the standard's definitions: the platform types, the
//! callback types, and one function-pointer type per function of the API.
#![allow(non_camel_case_types, non_snake_case)]

use std::ffi::{c_char, c_int, c_void};

/// FMI 3 `fmi3LogMessageCallback` target.
pub type Fmi3Logger = unsafe extern "C" fn(
    instance_environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

/// `fmi3Instance`.
pub type fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`.
pub type fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`.
pub type fmi3FMUState = *mut c_void;
/// `fmi3ValueReference`.
pub type fmi3ValueReference = u32;
/// `fmi3Float32`.
pub type fmi3Float32 = f32;
/// `fmi3Float64`.
pub type fmi3Float64 = f64;
/// `fmi3Int8`.
pub type fmi3Int8 = i8;
/// `fmi3UInt8`.
pub type fmi3UInt8 = u8;
/// `fmi3Int16`.
pub type fmi3Int16 = i16;
/// `fmi3UInt16`.
pub type fmi3UInt16 = u16;
/// `fmi3Int32`.
pub type fmi3Int32 = i32;
/// `fmi3UInt32`.
pub type fmi3UInt32 = u32;
/// `fmi3Int64`.
pub type fmi3Int64 = i64;
/// `fmi3UInt64`.
pub type fmi3UInt64 = u64;
/// `fmi3Boolean` (C `bool`).
pub type fmi3Boolean = bool;
/// `fmi3Char`.
pub type fmi3Char = c_char;
/// `fmi3String`.
pub type fmi3String = *const fmi3Char;
/// `fmi3Byte`.
pub type fmi3Byte = u8;
/// `fmi3Binary`.
pub type fmi3Binary = *const fmi3Byte;
/// `fmi3Clock` (C `bool`).
pub type fmi3Clock = bool;
/// `fmi3Status` (enum: OK, Warning, Discard, Error, Fatal).
pub type fmi3Status = c_int;
/// `fmi3DependencyKind` (enum).
pub type fmi3DependencyKind = c_int;
/// `fmi3IntervalQualifier` (enum).
pub type fmi3IntervalQualifier = c_int;

/// `fmi3LogMessageCallback`.
pub type fmi3LogMessageCallback = Option<Fmi3Logger>;
/// `fmi3IntermediateUpdateCallback`.
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;
/// `fmi3ClockUpdateCallback`.
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
/// `fmi3LockPreemptionCallback`.
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
/// `fmi3UnlockPreemptionCallback`.
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

/// The function types of the FMI 3.0 standard.
pub mod types {
    use super::*;
    /// `fmi3GetVersionTYPE`.
    pub type fmi3GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
    /// `fmi3SetDebugLoggingTYPE`.
    pub type fmi3SetDebugLoggingTYPE =
        unsafe extern "C" fn(fmi3Instance, fmi3Boolean, usize, *const fmi3String) -> fmi3Status;
    /// `fmi3InstantiateModelExchangeTYPE`.
    pub type fmi3InstantiateModelExchangeTYPE = unsafe extern "C" fn(
        fmi3String,
        fmi3String,
        fmi3String,
        fmi3Boolean,
        fmi3Boolean,
        fmi3InstanceEnvironment,
        fmi3LogMessageCallback,
    ) -> fmi3Instance;
    /// `fmi3InstantiateCoSimulationTYPE`.
    pub type fmi3InstantiateCoSimulationTYPE = unsafe extern "C" fn(
        fmi3String,
        fmi3String,
        fmi3String,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *const fmi3ValueReference,
        usize,
        fmi3InstanceEnvironment,
        fmi3LogMessageCallback,
        fmi3IntermediateUpdateCallback,
    ) -> fmi3Instance;
    /// `fmi3InstantiateScheduledExecutionTYPE`.
    pub type fmi3InstantiateScheduledExecutionTYPE = unsafe extern "C" fn(
        fmi3String,
        fmi3String,
        fmi3String,
        fmi3Boolean,
        fmi3Boolean,
        fmi3InstanceEnvironment,
        fmi3LogMessageCallback,
        fmi3ClockUpdateCallback,
        fmi3LockPreemptionCallback,
        fmi3UnlockPreemptionCallback,
    ) -> fmi3Instance;
    /// `fmi3FreeInstanceTYPE`.
    pub type fmi3FreeInstanceTYPE = unsafe extern "C" fn(fmi3Instance);
    /// `fmi3EnterInitializationModeTYPE`.
    pub type fmi3EnterInitializationModeTYPE = unsafe extern "C" fn(
        fmi3Instance,
        fmi3Boolean,
        fmi3Float64,
        fmi3Float64,
        fmi3Boolean,
        fmi3Float64,
    ) -> fmi3Status;
    /// `fmi3ExitInitializationModeTYPE` (and the other calls that take only the instance).
    pub type fmi3InstanceOnlyTYPE = unsafe extern "C" fn(fmi3Instance) -> fmi3Status;
    /// `fmi3GetXxxTYPE` for a scalar type `T`.
    pub type fmi3GetTYPE<T> = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *mut T,
        usize,
    ) -> fmi3Status;
    /// `fmi3SetXxxTYPE` for a scalar type `T`.
    pub type fmi3SetTYPE<T> = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *const T,
        usize,
    ) -> fmi3Status;
    /// `fmi3GetBinaryTYPE`.
    pub type fmi3GetBinaryTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *mut usize,
        *mut fmi3Binary,
        usize,
    ) -> fmi3Status;
    /// `fmi3SetBinaryTYPE`.
    pub type fmi3SetBinaryTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *const usize,
        *const fmi3Binary,
        usize,
    ) -> fmi3Status;
    /// `fmi3GetClockTYPE`.
    pub type fmi3GetClockTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *mut fmi3Clock,
    ) -> fmi3Status;
    /// `fmi3SetClockTYPE`.
    pub type fmi3SetClockTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *const fmi3Clock,
    ) -> fmi3Status;
    /// `fmi3GetNumberOfVariableDependenciesTYPE`.
    pub type fmi3GetNumberOfVariableDependenciesTYPE =
        unsafe extern "C" fn(fmi3Instance, fmi3ValueReference, *mut usize) -> fmi3Status;
    /// `fmi3GetVariableDependenciesTYPE`.
    pub type fmi3GetVariableDependenciesTYPE = unsafe extern "C" fn(
        fmi3Instance,
        fmi3ValueReference,
        *mut usize,
        *mut fmi3ValueReference,
        *mut usize,
        *mut fmi3DependencyKind,
        usize,
    ) -> fmi3Status;
    /// `fmi3GetFMUStateTYPE`.
    pub type fmi3GetFMUStateTYPE =
        unsafe extern "C" fn(fmi3Instance, *mut fmi3FMUState) -> fmi3Status;
    /// `fmi3SetFMUStateTYPE`.
    pub type fmi3SetFMUStateTYPE = unsafe extern "C" fn(fmi3Instance, fmi3FMUState) -> fmi3Status;
    /// `fmi3FreeFMUStateTYPE`.
    pub type fmi3FreeFMUStateTYPE =
        unsafe extern "C" fn(fmi3Instance, *mut fmi3FMUState) -> fmi3Status;
    /// `fmi3SerializedFMUStateSizeTYPE`.
    pub type fmi3SerializedFMUStateSizeTYPE =
        unsafe extern "C" fn(fmi3Instance, fmi3FMUState, *mut usize) -> fmi3Status;
    /// `fmi3SerializeFMUStateTYPE`.
    pub type fmi3SerializeFMUStateTYPE =
        unsafe extern "C" fn(fmi3Instance, fmi3FMUState, *mut fmi3Byte, usize) -> fmi3Status;
    /// `fmi3DeserializeFMUStateTYPE`.
    pub type fmi3DeserializeFMUStateTYPE =
        unsafe extern "C" fn(fmi3Instance, *const fmi3Byte, usize, *mut fmi3FMUState) -> fmi3Status;
    /// `fmi3GetDirectionalDerivativeTYPE` and `fmi3GetAdjointDerivativeTYPE`.
    pub type fmi3GetDerivativeTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *const fmi3ValueReference,
        usize,
        *const fmi3Float64,
        usize,
        *mut fmi3Float64,
        usize,
    ) -> fmi3Status;
    /// `fmi3GetIntervalDecimalTYPE`.
    pub type fmi3GetIntervalDecimalTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *mut fmi3Float64,
        *mut fmi3IntervalQualifier,
    ) -> fmi3Status;
    /// `fmi3GetIntervalFractionTYPE`.
    pub type fmi3GetIntervalFractionTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *mut fmi3UInt64,
        *mut fmi3UInt64,
        *mut fmi3IntervalQualifier,
    ) -> fmi3Status;
    /// `fmi3GetShiftDecimalTYPE`.
    pub type fmi3GetShiftDecimalTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *mut fmi3Float64,
    ) -> fmi3Status;
    /// `fmi3GetShiftFractionTYPE`.
    pub type fmi3GetShiftFractionTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *mut fmi3UInt64,
        *mut fmi3UInt64,
    ) -> fmi3Status;
    /// `fmi3SetIntervalDecimalTYPE`.
    pub type fmi3SetIntervalDecimalTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *const fmi3Float64,
    ) -> fmi3Status;
    /// `fmi3SetIntervalFractionTYPE`.
    pub type fmi3SetIntervalFractionTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *const fmi3UInt64,
        *const fmi3UInt64,
    ) -> fmi3Status;
    /// `fmi3SetShiftDecimalTYPE`.
    pub type fmi3SetShiftDecimalTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *const fmi3Float64,
    ) -> fmi3Status;
    /// `fmi3SetShiftFractionTYPE`.
    pub type fmi3SetShiftFractionTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *const fmi3UInt64,
        *const fmi3UInt64,
    ) -> fmi3Status;
    /// `fmi3UpdateDiscreteStatesTYPE`.
    pub type fmi3UpdateDiscreteStatesTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ) -> fmi3Status;
    /// `fmi3CompletedIntegratorStepTYPE`.
    pub type fmi3CompletedIntegratorStepTYPE = unsafe extern "C" fn(
        fmi3Instance,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
    ) -> fmi3Status;
    /// `fmi3SetTimeTYPE`.
    pub type fmi3SetTimeTYPE = unsafe extern "C" fn(fmi3Instance, fmi3Float64) -> fmi3Status;
    /// `fmi3SetContinuousStatesTYPE`.
    pub type fmi3SetContinuousStatesTYPE =
        unsafe extern "C" fn(fmi3Instance, *const fmi3Float64, usize) -> fmi3Status;
    /// `fmi3GetContinuousStateDerivativesTYPE` (and GetEventIndicators, GetContinuousStates, GetNominalsOfContinuousStates).
    pub type fmi3GetFloat64ArrayTYPE =
        unsafe extern "C" fn(fmi3Instance, *mut fmi3Float64, usize) -> fmi3Status;
    /// `fmi3GetNumberOfEventIndicatorsTYPE` and `fmi3GetNumberOfContinuousStatesTYPE`.
    pub type fmi3GetCountTYPE = unsafe extern "C" fn(fmi3Instance, *mut usize) -> fmi3Status;
    /// `fmi3GetOutputDerivativesTYPE`.
    pub type fmi3GetOutputDerivativesTYPE = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *const fmi3Int32,
        *mut fmi3Float64,
        usize,
    ) -> fmi3Status;
    /// `fmi3DoStepTYPE`.
    pub type fmi3DoStepTYPE = unsafe extern "C" fn(
        fmi3Instance,
        fmi3Float64,
        fmi3Float64,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ) -> fmi3Status;
    /// `fmi3ActivateModelPartitionTYPE`.
    pub type fmi3ActivateModelPartitionTYPE =
        unsafe extern "C" fn(fmi3Instance, fmi3ValueReference, fmi3Float64) -> fmi3Status;
}
