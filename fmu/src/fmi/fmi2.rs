//! The FMI 2.0 co-simulation API: the standard's C types and function types, and every
//! function of the standard exported with its exact signature (checked at compile time).
//!
//! # Safety
//! Every exported function is `unsafe extern "C"`: the host must pass pointers as the FMI 2.0
//! standard defines them (instances from `fmi2Instantiate`, arrays of the stated length,
//! NUL-terminated strings). Within that contract nothing here is undefined: NULL pointers,
//! wrong states, unknown value references and panics all become an error status.
#![allow(non_camel_case_types, non_snake_case, clippy::missing_safety_doc)]

use super::instance::{
    Instance, Status, allowed, free_handle, guarded, into_handle, with_instance,
};
use super::logger::{Logger, c_string};
use super::{c_str, engine_for_token, slice};
use model_description::ScalarType;
use std::ffi::{c_char, c_int};
use std::ptr::null_mut;

pub use fmi_abi::fmi2::*;
use types::*;

/// Checks each export against its function type: a mismatched parameter does not compile.
macro_rules! check_signatures {
    ($($f:ident: $t:ty),* $(,)?) => { $( const _: $t = $f; )* };
}

check_signatures! {
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE, fmi2GetVersion: fmi2GetVersionTYPE,
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE, fmi2Instantiate: fmi2InstantiateTYPE,
    fmi2FreeInstance: fmi2FreeInstanceTYPE, fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    fmi2EnterInitializationMode: fmi2ComponentOnlyTYPE, fmi2ExitInitializationMode: fmi2ComponentOnlyTYPE,
    fmi2Terminate: fmi2ComponentOnlyTYPE, fmi2Reset: fmi2ComponentOnlyTYPE,
    fmi2GetReal: fmi2GetRealTYPE, fmi2GetInteger: fmi2GetIntegerTYPE, fmi2GetBoolean: fmi2GetBooleanTYPE,
    fmi2GetString: fmi2GetStringTYPE, fmi2SetReal: fmi2SetRealTYPE, fmi2SetInteger: fmi2SetIntegerTYPE,
    fmi2SetBoolean: fmi2SetBooleanTYPE, fmi2SetString: fmi2SetStringTYPE,
    fmi2GetFMUstate: fmi2GetFMUstateTYPE, fmi2SetFMUstate: fmi2SetFMUstateTYPE,
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE, fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE, fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
    fmi2EnterEventMode: fmi2ComponentOnlyTYPE, fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE,
    fmi2EnterContinuousTimeMode: fmi2ComponentOnlyTYPE, fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE,
    fmi2SetTime: fmi2SetTimeTYPE, fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE,
    fmi2GetDerivatives: fmi2GetRealArrayTYPE, fmi2GetEventIndicators: fmi2GetRealArrayTYPE,
    fmi2GetContinuousStates: fmi2GetRealArrayTYPE, fmi2GetNominalsOfContinuousStates: fmi2GetRealArrayTYPE,
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
    fmi2DoStep: fmi2DoStepTYPE, fmi2CancelStep: fmi2ComponentOnlyTYPE,
    fmi2GetStatus: fmi2GetStatusTYPE, fmi2GetRealStatus: fmi2GetRealStatusTYPE,
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE, fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
    fmi2GetStringStatus: fmi2GetStringStatusTYPE,
}

/// Returns `"default"`, the platform of the standard's type definitions.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// Returns `"2.0"`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// Enables or disables logging, for all categories or the ones named.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    with_instance(c, "SetDebugLogging", |inst| {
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
            Some(names) => inst.set_debug_logging(loggingOn != FMI2_FALSE, &names),
            None => inst.fail("SetDebugLogging", "a category name is NULL or not UTF-8"),
        }
    })
}

/// Creates an instance of the model whose GUID is `fmuGUID`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    guarded(null_mut(), || {
        // SAFETY: the host passes NULL or a valid callback struct.
        let callbacks = unsafe { functions.as_ref() };
        let logger = match callbacks.and_then(|f| f.logger.map(|l| (l, f.componentEnvironment))) {
            Some((callback, environment)) => Logger::Fmi2 {
                callback,
                environment,
            },
            None => Logger::None,
        };
        // SAFETY: the host passes NUL-terminated strings or NULL.
        let (name, guid, resources) = unsafe {
            (
                c_str(instanceName),
                c_str(fmuGUID),
                c_str(fmuResourceLocation),
            )
        };
        let refuse = |reason: &str| {
            let who = c_string(name.unwrap_or("?"));
            logger.log(
                &who,
                Status::Error.code(),
                "logStatusError",
                &format!("fmi2Instantiate: {reason}"),
            );
            null_mut()
        };
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            return refuse("instanceName must be a non-empty string");
        };
        if fmuType != FMI2_CO_SIMULATION {
            return refuse(&format!(
                "fmuType = {fmuType}: this FMU supports co-simulation only (fmi2CoSimulation = 1)"
            ));
        }
        let Some(engine) = guid.and_then(engine_for_token) else {
            return refuse(&format!(
                "fmuGUID {} matches no model of this library; the modelDescription.xml and the binary are from different builds",
                guid.unwrap_or("NULL")
            ));
        };
        let instance = Instance::new(name, "fmi2", engine, logger, loggingOn != FMI2_FALSE);
        if let Some(location) = resources
            && !location.starts_with("file:")
        {
            instance.log(Status::Warning, "logStatusWarning", &format!(
                    "fmi2Instantiate: fmuResourceLocation `{location}` is not a file: URI (ignored: this FMU needs no resources)"
                ));
        }
        into_handle(instance)
    })
}

/// Frees an instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    guarded((), || free_handle(c));
}

/// Records tolerance, start and stop time.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    with_instance(c, "SetupExperiment", |inst| {
        inst.setup(
            "SetupExperiment",
            startTime,
            (stopTimeDefined != FMI2_FALSE).then_some(stopTime),
        )
    })
}

/// Enters initialisation mode.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(c, "EnterInitializationMode", Instance::enter_initialization)
}

/// Leaves initialisation mode: the model is built from its parameters.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(c, "ExitInitializationMode", Instance::exit_initialization)
}

/// Ends the run.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    with_instance(c, "Terminate", Instance::terminate)
}

/// Returns to the state after instantiation.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with_instance(c, "Reset", Instance::reset)
}

fn real(x: f64) -> f64 {
    x
}
fn integer(x: f64) -> c_int {
    x as c_int
}
fn boolean(x: f64) -> c_int {
    c_int::from(x != 0.0)
}
fn from_integer(x: c_int) -> f64 {
    f64::from(x)
}
fn from_boolean(x: c_int) -> f64 {
    if x != FMI2_FALSE { 1.0 } else { 0.0 }
}

/// Reads Real variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe {
        super::get_values(
            c,
            "GetReal",
            vr,
            nvr,
            value,
            nvr,
            Some(ScalarType::Float64),
            "Real",
            real,
        )
    }
}

/// Reads Integer variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe {
        super::get_values(
            c,
            "GetInteger",
            vr,
            nvr,
            value,
            nvr,
            Some(ScalarType::Int32),
            "Integer",
            integer,
        )
    }
}

/// Reads Boolean variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe {
        super::get_values(
            c,
            "GetBoolean",
            vr,
            nvr,
            value,
            nvr,
            Some(ScalarType::Boolean),
            "Boolean",
            boolean,
        )
    }
}

/// Reads String variables (this library's models have none).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe {
        super::get_values(c, "GetString", vr, nvr, value, nvr, None, "String", |_| {
            std::ptr::null()
        })
    }
}

/// Writes Real variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe {
        super::set_values(
            c,
            "SetReal",
            vr,
            nvr,
            value,
            nvr,
            Some(ScalarType::Float64),
            "Real",
            real,
        )
    }
}

/// Writes Integer variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe {
        super::set_values(
            c,
            "SetInteger",
            vr,
            nvr,
            value,
            nvr,
            Some(ScalarType::Int32),
            "Integer",
            from_integer,
        )
    }
}

/// Writes Boolean variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe {
        super::set_values(
            c,
            "SetBoolean",
            vr,
            nvr,
            value,
            nvr,
            Some(ScalarType::Boolean),
            "Boolean",
            from_boolean,
        )
    }
}

/// Writes String variables (this library's models have none).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe {
        super::set_values(c, "SetString", vr, nvr, value, nvr, None, "String", |_| {
            f64::NAN
        })
    }
}

/// Saves the FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe { super::get_state(c, FMUstate) }
}

/// Restores a saved FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe { super::set_state(c, FMUstate) }
}

/// Frees a saved FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe { super::free_state(c, FMUstate) }
}

/// Size in bytes of a serialised FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe { super::serialized_size(c, FMUstate, size) }
}

/// Serialises an FMU state into the host's buffer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe { super::serialize_state(c, FMUstate, serializedState.cast(), size) }
}

/// Rebuilds an FMU state from bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded under the FMI contract.
    unsafe { super::deserialize_state(c, serializedState.cast(), size, FMUstate) }
}

/// Not provided (providesDirectionalDerivative = false).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _u: *const fmi2ValueReference,
    _nu: usize,
    _k: *const fmi2ValueReference,
    _nk: usize,
    _dk: *const fmi2Real,
    _du: *mut fmi2Real,
) -> fmi2Status {
    super::unsupported(c, "GetDirectionalDerivative")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    super::unsupported(c, "EnterEventMode")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    _eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    super::unsupported(c, "NewDiscreteStates")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    super::unsupported(c, "EnterContinuousTimeMode")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    _enterEventMode: *mut fmi2Boolean,
    _terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    super::unsupported(c, "CompletedIntegratorStep")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, _time: fmi2Real) -> fmi2Status {
    super::unsupported(c, "SetTime")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    _x: *const fmi2Real,
    _nx: usize,
) -> fmi2Status {
    super::unsupported(c, "SetContinuousStates")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    _derivatives: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    super::unsupported(c, "GetDerivatives")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    _eventIndicators: *mut fmi2Real,
    _ni: usize,
) -> fmi2Status {
    super::unsupported(c, "GetEventIndicators")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    _x: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    super::unsupported(c, "GetContinuousStates")
}

/// Model Exchange only: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    _x_nominal: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    super::unsupported(c, "GetNominalsOfContinuousStates")
}

/// Not provided (canInterpolateInputs = false).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    super::unsupported(c, "SetRealInputDerivatives")
}

/// Not provided (maxOutputDerivativeOrder = 0).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    super::unsupported(c, "GetRealOutputDerivatives")
}

/// Advances from `currentCommunicationPoint` by `communicationStepSize`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "DoStep", |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

/// Refused: doStep is synchronous, so no step is ever in progress.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    with_instance(c, "CancelStep", |inst| {
        inst.fail(
            "CancelStep",
            "no asynchronous step is in progress: fmi2DoStep always completes before it returns",
        )
    })
}

/// `fmi2DoStepStatus`.
const DO_STEP_STATUS: fmi2StatusKind = 0;
/// `fmi2LastSuccessfulTime`.
const LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
/// `fmi2Terminated`.
const TERMINATED: fmi2StatusKind = 3;

/// Writes a status value through `out`, or fails for a NULL pointer or an unsupported kind.
fn status_query<T>(
    c: fmi2Component,
    function: &str,
    kind: fmi2StatusKind,
    out: *mut T,
    answer: impl FnOnce(&Instance, fmi2StatusKind) -> Option<T>,
) -> fmi2Status {
    with_instance(c, function, |inst| {
        if let Err(s) = inst.check(function, allowed::ANY_BUT_FATAL) {
            return s;
        }
        let Some(value) = answer(inst, kind) else {
            return inst.fail(function, &format!("status kind {kind} is not available: doStep is synchronous, so only fmi2DoStepStatus, fmi2LastSuccessfulTime and fmi2Terminated are answered"));
        };
        // SAFETY: the host passes a pointer to its variable.
        match unsafe { out.as_mut() } {
            Some(out) => *out = value,
            None => return inst.fail(function, "value is NULL"),
        }
        Status::Ok
    })
}

/// Status of the last doStep (always complete).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    status_query(c, "GetStatus", s, value, |_, k| {
        (k == DO_STEP_STATUS).then_some(Status::Ok.code())
    })
}

/// The last successful time.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    status_query(c, "GetRealStatus", s, value, |inst, k| {
        (k == LAST_SUCCESSFUL_TIME).then(|| inst.engine().time())
    })
}

/// No integer status kind exists: refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    status_query(c, "GetIntegerStatus", s, value, |_, _| None)
}

/// Whether the FMU asked to terminate (never).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    status_query(c, "GetBooleanStatus", s, value, |_, k| {
        (k == TERMINATED).then_some(FMI2_FALSE)
    })
}

/// Pending status text: refused, no step is ever pending.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    status_query(c, "GetStringStatus", s, value, |_, _| None)
}
