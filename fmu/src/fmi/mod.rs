//! The FMI plumbing, written once for every model: the instance state machine ([`instance`]),
//! the type-erased model driver ([`engine`]), logging ([`logger`]), and the two thin layers of
//! exported C functions for FMI 2.0 ([`fmi2`]) and FMI 3.0 ([`fmi3`]).

pub mod engine;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod logger;

use crate::models::{AirMotor, AirMotorServo, LinearSystem, Model, PiController, SpeedController};
use engine::{Core, Engine};

/// A fresh engine for the model whose GUID / instantiation token is `token`.
pub fn engine_for_token(token: &str) -> Option<Box<dyn Engine>> {
    fn boxed<M: Model>() -> Box<dyn Engine> {
        Box::new(Core::<M>::new())
    }
    [
        (
            AirMotor::spec().token(),
            boxed::<AirMotor> as fn() -> Box<dyn Engine>,
        ),
        (SpeedController::spec().token(), boxed::<SpeedController>),
        (AirMotorServo::spec().token(), boxed::<AirMotorServo>),
        (LinearSystem::spec().token(), boxed::<LinearSystem>),
        (PiController::spec().token(), boxed::<PiController>),
    ]
    .into_iter()
    .find(|(t, _)| t == token)
    .map(|(_, make)| make())
}

use instance::{Instance, Snapshot, Status, free_snapshot, snapshot_ref, with_instance};
use model_description::ScalarType;
use std::ffi::{CStr, c_char, c_int, c_void};

/// A Rust string from a C string argument (None for NULL or invalid UTF-8).
///
/// # Safety
/// `p` must be NULL or point to a NUL-terminated string valid for the call.
pub(crate) unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-NULL and NUL-terminated, guaranteed by the caller.
    unsafe { CStr::from_ptr(p) }.to_str().ok()
}

/// A slice from a C array argument (empty for n = 0, None for NULL with n > 0).
///
/// # Safety
/// `p` must be NULL or point to `n` valid elements.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    // SAFETY: non-NULL with n elements, guaranteed by the caller.
    (!p.is_null()).then(|| unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable slice from a C array argument (empty for n = 0, None for NULL with n > 0).
///
/// # Safety
/// `p` must be NULL or point to `n` valid, writable elements.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    // SAFETY: non-NULL with n writable elements, guaranteed by the caller.
    (!p.is_null()).then(|| unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// The get functions of both versions: checks the arrays, then reads through the instance.
///
/// # Safety
/// `vr` and `value` must be NULL or point to `nvr` (readable / writable) elements.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn get_values<T>(
    c: *mut c_void,
    function: &str,
    vr: *const u32,
    nvr: usize,
    value: *mut T,
    n_values: usize,
    ty: Option<ScalarType>,
    type_name: &str,
    convert: fn(f64) -> T,
) -> c_int {
    with_instance(c, function, |inst| {
        if n_values != nvr {
            return inst.fail(
                function,
                &format!("nValues = {n_values} must equal nvr = {nvr} (all variables are scalars)"),
            );
        }
        // SAFETY: the host passes arrays of nvr elements, as the standard requires.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return inst.fail(function, "vr or value is NULL");
        };
        inst.get(function, vrs, ty, type_name, |i, x| out[i] = convert(x))
    })
}

/// The set functions of both versions: checks the arrays, then writes through the instance.
///
/// # Safety
/// `vr` and `value` must be NULL or point to `nvr` readable elements.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn set_values<T: Copy>(
    c: *mut c_void,
    function: &str,
    vr: *const u32,
    nvr: usize,
    value: *const T,
    n_values: usize,
    ty: Option<ScalarType>,
    type_name: &str,
    convert: fn(T) -> f64,
) -> c_int {
    with_instance(c, function, |inst| {
        if n_values != nvr {
            return inst.fail(
                function,
                &format!("nValues = {n_values} must equal nvr = {nvr} (all variables are scalars)"),
            );
        }
        // SAFETY: the host passes arrays of nvr elements, as the standard requires.
        let (Some(vrs), Some(input)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            return inst.fail(function, "vr or value is NULL");
        };
        inst.set(function, vrs, ty, type_name, |i| convert(input[i]))
    })
}

/// getFMUstate of both versions: saves into `*state`, reusing a state the host passes back.
///
/// # Safety
/// `state` must be NULL or point to a writable state pointer (NULL or one of this library's).
pub(crate) unsafe fn get_state(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    with_instance(c, "GetFMUState", |inst| {
        // SAFETY: the host passes a pointer to its state variable, as the standard requires.
        let Some(slot) = (unsafe { state.as_mut() }) else {
            return inst.fail("GetFMUState", "FMUState is NULL");
        };
        let snapshot = match inst.get_state() {
            Ok(s) => s,
            Err(status) => return status,
        };
        // SAFETY: a non-NULL *slot is a state this library handed out and has not freed.
        match unsafe { snapshot_ref(*slot) } {
            Some(previous) => *previous = snapshot,
            None if slot.is_null() => *slot = Box::into_raw(Box::new(snapshot)).cast(),
            None => {
                return inst.fail(
                    "GetFMUState",
                    "*FMUState is not NULL and not a state of this FMU",
                );
            }
        }
        Status::Ok
    })
}

/// setFMUstate of both versions.
///
/// # Safety
/// `state` must be NULL or a state pointer of this library not yet freed.
pub(crate) unsafe fn set_state(c: *mut c_void, state: *mut c_void) -> c_int {
    with_instance(c, "SetFMUState", |inst| {
        // SAFETY: guaranteed by the caller.
        match unsafe { snapshot_ref(state) } {
            Some(snapshot) => inst.set_state(snapshot),
            None => inst.fail(
                "SetFMUState",
                "FMUState is NULL or not a live state of this FMU",
            ),
        }
    })
}

/// freeFMUstate of both versions.
///
/// # Safety
/// `state` must be NULL or point to a state pointer of this library (or NULL).
pub(crate) unsafe fn free_state(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    with_instance(c, "FreeFMUState", |_inst| {
        // SAFETY: the host passes a pointer to its state variable, as the standard requires.
        if let Some(slot) = unsafe { state.as_mut() } {
            free_snapshot(*slot);
            *slot = std::ptr::null_mut();
        }
        Status::Ok
    })
}

/// The snapshot behind `state`, serialised.
///
/// # Safety
/// `state` must be NULL or a state pointer of this library not yet freed.
unsafe fn serialized(inst: &mut Instance, state: *mut c_void) -> Result<Vec<u8>, Status> {
    // SAFETY: guaranteed by the caller.
    let snapshot: &Snapshot = match unsafe { snapshot_ref(state) } {
        Some(s) => s,
        None => {
            return Err(inst.fail(
                "SerializeFMUState",
                "FMUState is NULL or not a live state of this FMU",
            ));
        }
    };
    inst.serialize(snapshot)
}

/// serializedFMUstateSize of both versions.
///
/// # Safety
/// `state` as for [`serialized`]; `size` NULL or writable.
pub(crate) unsafe fn serialized_size(
    c: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> c_int {
    with_instance(c, "SerializedFMUStateSize", |inst| {
        // SAFETY: guaranteed by the caller.
        let bytes = match unsafe { serialized(inst, state) } {
            Ok(b) => b,
            Err(s) => return s,
        };
        // SAFETY: the host passes a pointer to its size variable.
        match unsafe { size.as_mut() } {
            Some(size) => *size = bytes.len(),
            None => return inst.fail("SerializedFMUStateSize", "size is NULL"),
        }
        Status::Ok
    })
}

/// serializeFMUstate of both versions.
///
/// # Safety
/// `state` as for [`serialized`]; `out` NULL or `size` writable bytes.
pub(crate) unsafe fn serialize_state(
    c: *mut c_void,
    state: *mut c_void,
    out: *mut u8,
    size: usize,
) -> c_int {
    with_instance(c, "SerializeFMUState", |inst| {
        // SAFETY: guaranteed by the caller.
        let bytes = match unsafe { serialized(inst, state) } {
            Ok(b) => b,
            Err(s) => return s,
        };
        if size < bytes.len() {
            return inst.fail(
                "SerializeFMUState",
                &format!(
                    "the buffer has {size} bytes; the state needs {}",
                    bytes.len()
                ),
            );
        }
        // SAFETY: the host passes a buffer of `size` bytes.
        match unsafe { slice_mut(out, size) } {
            Some(buffer) => buffer[..bytes.len()].copy_from_slice(&bytes),
            None => return inst.fail("SerializeFMUState", "serializedState is NULL"),
        }
        Status::Ok
    })
}

/// deSerializeFMUstate of both versions.
///
/// # Safety
/// `bytes` NULL or `size` readable bytes; `state` NULL or a writable state pointer.
pub(crate) unsafe fn deserialize_state(
    c: *mut c_void,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> c_int {
    with_instance(c, "DeserializeFMUState", |inst| {
        // SAFETY: the host passes `size` bytes and a pointer to its state variable.
        let (Some(bytes), Some(slot)) = (unsafe { slice(bytes, size) }, unsafe { state.as_mut() })
        else {
            return inst.fail("DeserializeFMUState", "serializedState or FMUState is NULL");
        };
        match inst.deserialize(bytes) {
            Ok(snapshot) => {
                // SAFETY: a non-NULL *slot is a state this library handed out.
                match unsafe { snapshot_ref(*slot) } {
                    Some(previous) => *previous = *snapshot,
                    None => *slot = Box::into_raw(snapshot).cast(),
                }
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

/// A call that a co-simulation FMU of this library does not support.
pub(crate) fn unsupported(c: *mut c_void, function: &str) -> c_int {
    with_instance(c, function, |inst| {
        match inst.check(function, instance::allowed::NEVER) {
            Ok(()) => Status::Error,
            Err(status) => status,
        }
    })
}
