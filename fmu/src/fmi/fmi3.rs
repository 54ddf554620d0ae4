//! The FMI 3.0 co-simulation API: the standard's C types and function types, and every
//! function of the standard exported with its exact signature (checked at compile time).
//!
//! # Safety
//! Every exported function is `unsafe extern "C"`: the host must pass pointers as the FMI 3.0
//! standard defines them (instances from `fmi3InstantiateCoSimulation`, arrays of the stated
//! length, NUL-terminated strings). Within that contract nothing here is undefined: NULL
//! pointers, wrong states, unknown value references and panics all become an error status.
#![allow(non_camel_case_types, non_snake_case, clippy::missing_safety_doc)]

use super::instance::{Instance, Status, free_handle, guarded, into_handle, with_instance};
use super::logger::{Logger, c_string};
use super::{c_str, engine_for_token, slice};
use model_description::ScalarType;
use std::ffi::c_char;
use std::ptr::null_mut;

pub use fmi_abi::fmi3::*;
use types::*;

/// Checks each export against its function type: a mismatched parameter does not compile.
macro_rules! check_signatures {
    ($($f:ident: $t:ty),* $(,)?) => { $( const _: $t = $f; )* };
}

check_signatures! {
    fmi3GetVersion: fmi3GetVersionTYPE, fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE,
    fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE,
    fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE,
    fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE,
    fmi3FreeInstance: fmi3FreeInstanceTYPE, fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE,
    fmi3ExitInitializationMode: fmi3InstanceOnlyTYPE, fmi3EnterEventMode: fmi3InstanceOnlyTYPE,
    fmi3Terminate: fmi3InstanceOnlyTYPE, fmi3Reset: fmi3InstanceOnlyTYPE,
    fmi3GetFloat32: fmi3GetTYPE<fmi3Float32>, fmi3GetFloat64: fmi3GetTYPE<fmi3Float64>,
    fmi3GetInt8: fmi3GetTYPE<fmi3Int8>, fmi3GetUInt8: fmi3GetTYPE<fmi3UInt8>,
    fmi3GetInt16: fmi3GetTYPE<fmi3Int16>, fmi3GetUInt16: fmi3GetTYPE<fmi3UInt16>,
    fmi3GetInt32: fmi3GetTYPE<fmi3Int32>, fmi3GetUInt32: fmi3GetTYPE<fmi3UInt32>,
    fmi3GetInt64: fmi3GetTYPE<fmi3Int64>, fmi3GetUInt64: fmi3GetTYPE<fmi3UInt64>,
    fmi3GetBoolean: fmi3GetTYPE<fmi3Boolean>, fmi3GetString: fmi3GetTYPE<fmi3String>,
    fmi3GetBinary: fmi3GetBinaryTYPE, fmi3GetClock: fmi3GetClockTYPE,
    fmi3SetFloat32: fmi3SetTYPE<fmi3Float32>, fmi3SetFloat64: fmi3SetTYPE<fmi3Float64>,
    fmi3SetInt8: fmi3SetTYPE<fmi3Int8>, fmi3SetUInt8: fmi3SetTYPE<fmi3UInt8>,
    fmi3SetInt16: fmi3SetTYPE<fmi3Int16>, fmi3SetUInt16: fmi3SetTYPE<fmi3UInt16>,
    fmi3SetInt32: fmi3SetTYPE<fmi3Int32>, fmi3SetUInt32: fmi3SetTYPE<fmi3UInt32>,
    fmi3SetInt64: fmi3SetTYPE<fmi3Int64>, fmi3SetUInt64: fmi3SetTYPE<fmi3UInt64>,
    fmi3SetBoolean: fmi3SetTYPE<fmi3Boolean>, fmi3SetString: fmi3SetTYPE<fmi3String>,
    fmi3SetBinary: fmi3SetBinaryTYPE, fmi3SetClock: fmi3SetClockTYPE,
    fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE,
    fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE,
    fmi3GetFMUState: fmi3GetFMUStateTYPE, fmi3SetFMUState: fmi3SetFMUStateTYPE,
    fmi3FreeFMUState: fmi3FreeFMUStateTYPE, fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE,
    fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE, fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE,
    fmi3GetDirectionalDerivative: fmi3GetDerivativeTYPE, fmi3GetAdjointDerivative: fmi3GetDerivativeTYPE,
    fmi3EnterConfigurationMode: fmi3InstanceOnlyTYPE, fmi3ExitConfigurationMode: fmi3InstanceOnlyTYPE,
    fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE, fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE,
    fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE, fmi3GetShiftFraction: fmi3GetShiftFractionTYPE,
    fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE, fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE,
    fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE, fmi3SetShiftFraction: fmi3SetShiftFractionTYPE,
    fmi3EvaluateDiscreteStates: fmi3InstanceOnlyTYPE, fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE,
    fmi3EnterContinuousTimeMode: fmi3InstanceOnlyTYPE, fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE,
    fmi3SetTime: fmi3SetTimeTYPE, fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE,
    fmi3GetContinuousStateDerivatives: fmi3GetFloat64ArrayTYPE, fmi3GetEventIndicators: fmi3GetFloat64ArrayTYPE,
    fmi3GetContinuousStates: fmi3GetFloat64ArrayTYPE, fmi3GetNominalsOfContinuousStates: fmi3GetFloat64ArrayTYPE,
    fmi3GetNumberOfEventIndicators: fmi3GetCountTYPE, fmi3GetNumberOfContinuousStates: fmi3GetCountTYPE,
    fmi3EnterStepMode: fmi3InstanceOnlyTYPE, fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE,
    fmi3DoStep: fmi3DoStepTYPE, fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE,
}

/// Returns `"3.0"`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// Enables or disables logging, for all categories or the ones named.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    with_instance(instance, "SetDebugLogging", |inst| {
        // SAFETY: the host passes nCategories strings.
        let Some(list) = (unsafe { slice(categories, nCategories) }) else {
            return inst.fail("SetDebugLogging", "categories is NULL");
        };
        // SAFETY: each entry is a NUL-terminated string.
        let names: Option<Vec<String>> = list
            .iter()
            .map(|&p| unsafe { c_str(p) }.map(str::to_owned))
            .collect();
        match names {
            Some(names) => inst.set_debug_logging(loggingOn, &names),
            None => inst.fail("SetDebugLogging", "a category name is NULL or not UTF-8"),
        }
    })
}

/// Logs why an instantiate call is refused and returns NULL.
fn refuse_instantiate(
    logger: Logger,
    name: Option<&str>,
    function: &str,
    reason: &str,
) -> fmi3Instance {
    let who = c_string(name.unwrap_or("?"));
    logger.log(
        &who,
        Status::Error.code(),
        "logStatusError",
        &format!("{function}: {reason}"),
    );
    null_mut()
}

fn logger_of(environment: fmi3InstanceEnvironment, callback: fmi3LogMessageCallback) -> Logger {
    match callback {
        Some(callback) => Logger::Fmi3 {
            callback,
            environment,
        },
        None => Logger::None,
    }
}

/// Refused: this FMU supports co-simulation only.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    guarded(null_mut(), || {
        // SAFETY: the host passes a NUL-terminated string or NULL.
        let name = unsafe { c_str(instanceName) };
        refuse_instantiate(
            logger_of(instanceEnvironment, logMessage),
            name,
            "fmi3InstantiateModelExchange",
            "this FMU supports co-simulation only",
        )
    })
}

/// Creates a co-simulation instance of the model whose token is `instantiationToken`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    const F: &str = "fmi3InstantiateCoSimulation";
    guarded(null_mut(), || {
        let logger = logger_of(instanceEnvironment, logMessage);
        // SAFETY: the host passes NUL-terminated strings or NULL.
        let (name, token, resources) = unsafe {
            (
                c_str(instanceName),
                c_str(instantiationToken),
                c_str(resourcePath),
            )
        };
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            return refuse_instantiate(logger, name, F, "instanceName must be a non-empty string");
        };
        if eventModeUsed {
            return refuse_instantiate(
                logger,
                Some(name),
                F,
                "eventModeUsed = true, but this FMU has no event mode (hasEventMode = false)",
            );
        }
        if nRequiredIntermediateVariables > 0 {
            return refuse_instantiate(
                logger,
                Some(name),
                F,
                "intermediate variables were requested, but this FMU provides no intermediate update",
            );
        }
        let Some(engine) = token.and_then(engine_for_token) else {
            let token = token.unwrap_or("NULL");
            return refuse_instantiate(
                logger,
                Some(name),
                F,
                &format!(
                    "instantiationToken {token} matches no model of this library; the modelDescription.xml and the binary are from different builds"
                ),
            );
        };
        let instance = Instance::new(name, "fmi3", engine, logger, loggingOn);
        if let Some(path) = resources
            && path.starts_with("file:")
        {
            instance.log(Status::Warning, "logStatusWarning", &format!(
                    "{F}: resourcePath `{path}` is a URI; FMI 3 passes a plain path (ignored: this FMU needs no resources)"
                ));
        }
        into_handle(instance)
    })
}

/// Refused: this FMU supports co-simulation only.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    guarded(null_mut(), || {
        // SAFETY: the host passes a NUL-terminated string or NULL.
        let name = unsafe { c_str(instanceName) };
        refuse_instantiate(
            logger_of(instanceEnvironment, logMessage),
            name,
            "fmi3InstantiateScheduledExecution",
            "this FMU supports co-simulation only",
        )
    })
}

/// Frees an instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    guarded((), || free_handle(instance));
}

/// Records start and stop time and enters initialisation mode.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _toleranceDefined: fmi3Boolean,
    _tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    with_instance(instance, "EnterInitializationMode", |inst| {
        match inst.setup(
            "EnterInitializationMode",
            startTime,
            stopTimeDefined.then_some(stopTime),
        ) {
            Status::Ok => inst.enter_initialization(),
            failed => failed,
        }
    })
}

/// Leaves initialisation mode into step mode: the model is built from its parameters.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    with_instance(
        instance,
        "ExitInitializationMode",
        Instance::exit_initialization,
    )
}

/// Refused: no event mode (hasEventMode = false).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    super::unsupported(instance, "EnterEventMode")
}

/// Ends the run.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    with_instance(instance, "Terminate", Instance::terminate)
}

/// Returns to the state after instantiation.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    with_instance(instance, "Reset", Instance::reset)
}

/// Exports the getter and setter of one FMI 3 scalar type.
macro_rules! accessors {
    ($get:ident, $set:ident, $t:ty, $name:literal, $ty:expr, $to:expr, $from:expr) => {
        #[doc = concat!("Reads ", $name, " variables.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *mut $t,
            nValues: usize,
        ) -> fmi3Status {
            // SAFETY: forwarded under the FMI contract.
            unsafe {
                super::get_values(
                    instance,
                    concat!("Get", $name),
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                    $ty,
                    $name,
                    $to,
                )
            }
        }
        #[doc = concat!("Writes ", $name, " variables.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *const $t,
            nValues: usize,
        ) -> fmi3Status {
            // SAFETY: forwarded under the FMI contract.
            unsafe {
                super::set_values(
                    instance,
                    concat!("Set", $name),
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                    $ty,
                    $name,
                    $from,
                )
            }
        }
    };
}

accessors!(
    fmi3GetFloat64,
    fmi3SetFloat64,
    fmi3Float64,
    "Float64",
    Some(ScalarType::Float64),
    |x| x,
    |x| x
);
accessors!(
    fmi3GetInt32,
    fmi3SetInt32,
    fmi3Int32,
    "Int32",
    Some(ScalarType::Int32),
    |x| x as i32,
    f64::from
);
accessors!(
    fmi3GetBoolean,
    fmi3SetBoolean,
    fmi3Boolean,
    "Boolean",
    Some(ScalarType::Boolean),
    |x| x != 0.0,
    |x| if x { 1.0 } else { 0.0 }
);
// The models have no variables of the remaining types: every value reference is refused.
accessors!(
    fmi3GetFloat32,
    fmi3SetFloat32,
    fmi3Float32,
    "Float32",
    None,
    |x| x as f32,
    f64::from
);
accessors!(
    fmi3GetInt8,
    fmi3SetInt8,
    fmi3Int8,
    "Int8",
    None,
    |x| x as i8,
    f64::from
);
accessors!(
    fmi3GetUInt8,
    fmi3SetUInt8,
    fmi3UInt8,
    "UInt8",
    None,
    |x| x as u8,
    f64::from
);
accessors!(
    fmi3GetInt16,
    fmi3SetInt16,
    fmi3Int16,
    "Int16",
    None,
    |x| x as i16,
    f64::from
);
accessors!(
    fmi3GetUInt16,
    fmi3SetUInt16,
    fmi3UInt16,
    "UInt16",
    None,
    |x| x as u16,
    f64::from
);
accessors!(
    fmi3GetUInt32,
    fmi3SetUInt32,
    fmi3UInt32,
    "UInt32",
    None,
    |x| x as u32,
    f64::from
);
accessors!(
    fmi3GetInt64,
    fmi3SetInt64,
    fmi3Int64,
    "Int64",
    None,
    |x| x as i64,
    |x| x as f64
);
accessors!(
    fmi3GetUInt64,
    fmi3SetUInt64,
    fmi3UInt64,
    "UInt64",
    None,
    |x| x as u64,
    |x| x as f64
);
accessors!(
    fmi3GetString,
    fmi3SetString,
    fmi3String,
    "String",
    None,
    |_| std::ptr::null(),
    |_| f64::NAN
);

/// Reads Binary variables (the models have none).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *mut usize,
    values: *mut fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe {
        super::get_values(
            instance,
            "GetBinary",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            None,
            "Binary",
            |_| std::ptr::null(),
        )
    }
}

/// Writes Binary variables (the models have none).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *const usize,
    values: *const fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe {
        super::set_values(
            instance,
            "SetBinary",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            None,
            "Binary",
            |_| f64::NAN,
        )
    }
}

/// Reads Clock variables (the models have none).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Clock,
) -> fmi3Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe {
        super::get_values(
            instance,
            "GetClock",
            valueReferences,
            nValueReferences,
            values,
            nValueReferences,
            None,
            "Clock",
            |_| false,
        )
    }
}

/// Writes Clock variables (the models have none).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Clock,
) -> fmi3Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe {
        super::set_values(
            instance,
            "SetClock",
            valueReferences,
            nValueReferences,
            values,
            nValueReferences,
            None,
            "Clock",
            |_| f64::NAN,
        )
    }
}

/// Not provided (providesPerElementDependencies = false).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    _valueReference: fmi3ValueReference,
    _nDependencies: *mut usize,
) -> fmi3Status {
    super::unsupported(instance, "GetNumberOfVariableDependencies")
}

/// Not provided (providesPerElementDependencies = false).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    _dependent: fmi3ValueReference,
    _elementIndicesOfDependent: *mut usize,
    _independents: *mut fmi3ValueReference,
    _elementIndicesOfIndependents: *mut usize,
    _dependencyKinds: *mut fmi3DependencyKind,
    _nDependencies: usize,
) -> fmi3Status {
    super::unsupported(instance, "GetVariableDependencies")
}

/// Saves the FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe { super::get_state(instance, FMUState) }
}

/// Restores a saved FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe { super::set_state(instance, FMUState) }
}

/// Frees a saved FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe { super::free_state(instance, FMUState) }
}

/// Size in bytes of a serialised FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe { super::serialized_size(instance, FMUState, size) }
}

/// Serialises an FMU state into the host's buffer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe { super::serialize_state(instance, FMUState, serializedState, size) }
}

/// Rebuilds an FMU state from bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe { super::deserialize_state(instance, serializedState, size, FMUState) }
}

/// Not provided (providesDirectionalDerivatives = false).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    super::unsupported(instance, "GetDirectionalDerivative")
}

/// Not provided (providesAdjointDerivatives = false).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    super::unsupported(instance, "GetAdjointDerivative")
}

/// Refused: the models have no structural parameters.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    super::unsupported(instance, "EnterConfigurationMode")
}

/// Refused: the models have no structural parameters.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    super::unsupported(instance, "ExitConfigurationMode")
}

/// Refused: the models have no clocks.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetIntervalDecimal(
    instance: fmi3Instance,
    _vr: *const fmi3ValueReference,
    _nvr: usize,
    _intervals: *mut fmi3Float64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    super::unsupported(instance, "GetIntervalDecimal")
}

/// Refused: the models have no clocks.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetIntervalFraction(
    instance: fmi3Instance,
    _vr: *const fmi3ValueReference,
    _nvr: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    super::unsupported(instance, "GetIntervalFraction")
}

/// Refused: the models have no clocks.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetShiftDecimal(
    instance: fmi3Instance,
    _vr: *const fmi3ValueReference,
    _nvr: usize,
    _shifts: *mut fmi3Float64,
) -> fmi3Status {
    super::unsupported(instance, "GetShiftDecimal")
}

/// Refused: the models have no clocks.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetShiftFraction(
    instance: fmi3Instance,
    _vr: *const fmi3ValueReference,
    _nvr: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
) -> fmi3Status {
    super::unsupported(instance, "GetShiftFraction")
}

/// Refused: the models have no clocks.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetIntervalDecimal(
    instance: fmi3Instance,
    _vr: *const fmi3ValueReference,
    _nvr: usize,
    _intervals: *const fmi3Float64,
) -> fmi3Status {
    super::unsupported(instance, "SetIntervalDecimal")
}

/// Refused: the models have no clocks.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetIntervalFraction(
    instance: fmi3Instance,
    _vr: *const fmi3ValueReference,
    _nvr: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    super::unsupported(instance, "SetIntervalFraction")
}

/// Refused: the models have no clocks.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetShiftDecimal(
    instance: fmi3Instance,
    _vr: *const fmi3ValueReference,
    _nvr: usize,
    _shifts: *const fmi3Float64,
) -> fmi3Status {
    super::unsupported(instance, "SetShiftDecimal")
}

/// Refused: the models have no clocks.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetShiftFraction(
    instance: fmi3Instance,
    _vr: *const fmi3ValueReference,
    _nvr: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    super::unsupported(instance, "SetShiftFraction")
}

/// Refused (providesEvaluateDiscreteStates = false).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    super::unsupported(instance, "EvaluateDiscreteStates")
}

/// Refused: no event mode (hasEventMode = false).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    _discreteStatesNeedUpdate: *mut fmi3Boolean,
    _terminateSimulation: *mut fmi3Boolean,
    _nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    _valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    _nextEventTimeDefined: *mut fmi3Boolean,
    _nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    super::unsupported(instance, "UpdateDiscreteStates")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    super::unsupported(instance, "EnterContinuousTimeMode")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    _enterEventMode: *mut fmi3Boolean,
    _terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    super::unsupported(instance, "CompletedIntegratorStep")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, _time: fmi3Float64) -> fmi3Status {
    super::unsupported(instance, "SetTime")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    _continuousStates: *const fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    super::unsupported(instance, "SetContinuousStates")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    _derivatives: *mut fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    super::unsupported(instance, "GetContinuousStateDerivatives")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    _eventIndicators: *mut fmi3Float64,
    _nEventIndicators: usize,
) -> fmi3Status {
    super::unsupported(instance, "GetEventIndicators")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    _continuousStates: *mut fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    super::unsupported(instance, "GetContinuousStates")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    _nominals: *mut fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    super::unsupported(instance, "GetNominalsOfContinuousStates")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    _nEventIndicators: *mut usize,
) -> fmi3Status {
    super::unsupported(instance, "GetNumberOfEventIndicators")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    _nContinuousStates: *mut usize,
) -> fmi3Status {
    super::unsupported(instance, "GetNumberOfContinuousStates")
}

/// Refused: step mode is entered by exitInitializationMode (hasEventMode = false).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    super::unsupported(instance, "EnterStepMode")
}

/// Not provided (maxOutputDerivativeOrder = 0).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    _vr: *const fmi3ValueReference,
    _nvr: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _nValues: usize,
) -> fmi3Status {
    super::unsupported(instance, "GetOutputDerivatives")
}

/// Advances from `currentCommunicationPoint` by `communicationStepSize`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    with_instance(instance, "DoStep", |inst| {
        let status = inst.do_step(currentCommunicationPoint, communicationStepSize);
        let time = inst.engine().time();
        // SAFETY: the host passes pointers to its variables (NULL is tolerated).
        unsafe {
            for flag in [eventHandlingNeeded, terminateSimulation, earlyReturn] {
                if let Some(flag) = flag.as_mut() {
                    *flag = false;
                }
            }
            if let Some(t) = lastSuccessfulTime.as_mut() {
                *t = time;
            }
        }
        status
    })
}

/// Refused: the models have no clocks (not scheduled execution).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    _clockReference: fmi3ValueReference,
    _activationTime: fmi3Float64,
) -> fmi3Status {
    super::unsupported(instance, "ActivateModelPartition")
}
