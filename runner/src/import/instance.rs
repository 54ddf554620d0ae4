//! A typed, safe FMU instance for either FMI version: it keeps its library alive, turns
//! status codes into results carrying the FMU's own messages, copies strings as soon as they
//! are read, and frees itself on drop.

use super::log::{Log, LogRecord, Status};
use super::{Api, Fmu, ImportError, Loaded, release_once};
use fmi_abi::fmi2::{FMI2_CO_SIMULATION, fmi2CallbackFunctions};
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::sync::Arc;

/// How a step ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepOutcome {
    /// The step reached its end.
    Completed,
    /// The FMU asked to end the simulation; `time` is the last time it reached.
    Terminated {
        /// Last successful time.
        time: f64,
    },
    /// The FMU discarded the step (without asking to terminate), reaching `time`.
    Discarded {
        /// Last successful time.
        time: f64,
    },
}

/// Where the FMU's log messages go.
struct Sink {
    name: String,
    log: Arc<Log>,
}

/// The environment the FMI 2 C shim hands back with each message.
#[repr(C)]
struct ShimEnv {
    sink: unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char),
    rust: *const Sink,
}

unsafe extern "C" {
    fn runner_fmi2_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        format: *const c_char,
        ...
    );
}

/// Copies a C string the FMU passed (NULL becomes empty).
///
/// # Safety
/// `p` must be NULL or a valid NUL-terminated string.
unsafe fn copy(p: *const c_char) -> String {
    if p.is_null() {
        return String::new();
    }
    // SAFETY: guaranteed by the caller.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

unsafe extern "C" fn sink_fmi2(
    rust: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: `rust` is the instance's Sink, alive until the instance is freed; the strings
    // are valid for the duration of the call.
    unsafe {
        if let Some(sink) = rust.cast::<Sink>().as_ref() {
            sink.log.push(LogRecord {
                instance: sink.name.clone(),
                status: Status::from_code(status),
                category: copy(category),
                message: copy(message),
            });
        }
    }
}

unsafe extern "C" fn sink_fmi3(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: as for `sink_fmi2`.
    unsafe { sink_fmi2(env, std::ptr::null(), status, category, message) }
}

/// A live instance of an FMU.
pub struct Instance {
    api: Api,
    handle: *mut c_void,
    sink: Box<Sink>,
    _shim: Box<ShimEnv>,
    _callbacks: Box<fmi2CallbackFunctions>,
    once_per_process: Option<String>,
    start: f64,
    stop: Option<f64>,
    tolerance: Option<f64>,
    // Declared last: the library outlives the instance's own fields.
    _loaded: Arc<Loaded>,
}

impl Instance {
    pub(super) fn new(
        fmu: &Fmu,
        name: &str,
        log: Arc<Log>,
        logging_on: bool,
        loaded: Arc<Loaded>,
    ) -> Result<Instance, ImportError> {
        let sink = Box::new(Sink {
            name: name.to_owned(),
            log,
        });
        let mut shim = Box::new(ShimEnv {
            sink: sink_fmi2,
            rust: &*sink,
        });
        let c_name = CString::new(name)
            .map_err(|_| ImportError::Usage(format!("instance name {name:?} holds a NUL")))?;
        let token = CString::new(fmu.description.token.clone())
            .map_err(|_| ImportError::Usage("the FMU's token holds a NUL".into()))?;
        let resources = CString::new(fmu.resources())
            .map_err(|_| ImportError::Usage("the resource path holds a NUL".into()))?;
        let callbacks = Box::new(fmi2CallbackFunctions {
            // SAFETY: the shim has the logger's exact (variadic) signature.
            logger: Some(unsafe {
                std::mem::transmute::<*const (), fmi_abi::fmi2::Fmi2Logger>(
                    runner_fmi2_logger as *const (),
                )
            }),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: (&mut *shim as *mut ShimEnv).cast(),
        });
        let handle = match fmu.api() {
            // SAFETY: arguments as FMI 2.0 defines them; the callbacks and strings outlive the call
            // (the callbacks and shim for the instance's whole life).
            Api::Fmi2(f) => unsafe {
                (f.instantiate)(
                    c_name.as_ptr(),
                    FMI2_CO_SIMULATION,
                    token.as_ptr(),
                    resources.as_ptr(),
                    &*callbacks,
                    0,
                    c_int::from(logging_on),
                )
            },
            // SAFETY: arguments as FMI 3.0 defines them; the sink outlives the instance.
            Api::Fmi3(f) => unsafe {
                (f.instantiate_co_simulation)(
                    c_name.as_ptr(),
                    token.as_ptr(),
                    resources.as_ptr(),
                    false,
                    logging_on,
                    false,
                    false,
                    std::ptr::null(),
                    0,
                    (&*sink as *const Sink).cast_mut().cast(),
                    Some(sink_fmi3),
                    None,
                )
            },
        };
        let once = fmu
            .description
            .co_simulation
            .as_ref()
            .is_some_and(|c| c.can_be_instantiated_only_once_per_process);
        let once_per_process = once.then(|| fmu.model_identifier().to_owned());
        if handle.is_null() {
            if let Some(id) = &once_per_process {
                release_once(id);
            }
            let messages = sink.log.since(name, 0);
            return Err(ImportError::Call {
                instance: name.to_owned(),
                function: "instantiate",
                status: Status::Error,
                messages,
            });
        }
        Ok(Instance {
            api: fmu.api(),
            handle,
            sink,
            _shim: shim,
            _callbacks: callbacks,
            once_per_process,
            start: 0.0,
            stop: None,
            tolerance: None,
            _loaded: loaded,
        })
    }

    /// The instance's name.
    pub fn name(&self) -> &str {
        &self.sink.name
    }

    /// Turns a status into a result; Warning passes (the FMU has logged why).
    fn check(
        &self,
        function: &'static str,
        code: c_int,
        log_before: usize,
    ) -> Result<Status, ImportError> {
        match Status::from_code(code) {
            Status::Warning => {
                // The FMU may have logged why (if its logging is on); say it happened in any case.
                self.sink.log.push(LogRecord {
                    instance: self.sink.name.clone(),
                    status: Status::Warning,
                    category: "runner".into(),
                    message: format!("{function} returned Warning"),
                });
                Ok(Status::Warning)
            }
            s @ (Status::Ok | Status::Discard | Status::Pending) => Ok(s),
            status => Err(ImportError::Call {
                instance: self.sink.name.clone(),
                function,
                status,
                messages: self.sink.log.since(&self.sink.name, log_before),
            }),
        }
    }

    /// Runs one call and checks its status.
    fn call(
        &self,
        function: &'static str,
        f: impl FnOnce() -> c_int,
    ) -> Result<Status, ImportError> {
        let before = self.sink.log.len();
        let code = f();
        self.check(function, code, before)
    }

    /// Turns the FMU's debug logging on or off for `categories` (all when empty):
    /// `fmi2SetDebugLogging` / `fmi3SetDebugLogging`.
    pub fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[String],
    ) -> Result<(), ImportError> {
        let c: Vec<CString> = categories
            .iter()
            .map(|n| CString::new(n.as_str()))
            .collect::<Result<_, _>>()
            .map_err(|_| ImportError::Usage("a log category name holds a NUL".into()))?;
        let pointers: Vec<*const c_char> = c.iter().map(|s| s.as_ptr()).collect();
        let (h, n, list) = (self.handle, pointers.len(), pointers.as_ptr());
        match self.api {
            // SAFETY: a live instance; `list` points at `n` NUL-terminated strings that outlive
            // the call.
            Api::Fmi2(f) => self.call("fmi2SetDebugLogging", || unsafe {
                (f.set_debug_logging)(h, c_int::from(on), n, list)
            }),
            // SAFETY: as above.
            Api::Fmi3(f) => self.call("fmi3SetDebugLogging", || unsafe {
                (f.set_debug_logging)(h, on, n, list)
            }),
        }
        .map(|_| ())
    }

    /// Records the experiment (FMI 2 setupExperiment; FMI 3 passes it at enterInitializationMode).
    pub fn setup_experiment(
        &mut self,
        start: f64,
        stop: Option<f64>,
        tolerance: Option<f64>,
    ) -> Result<(), ImportError> {
        (self.start, self.stop, self.tolerance) = (start, stop, tolerance);
        let h = self.handle;
        if let Api::Fmi2(f) = self.api {
            // SAFETY: a live instance of this library.
            self.call("fmi2SetupExperiment", || unsafe {
                (f.setup_experiment)(
                    h,
                    c_int::from(tolerance.is_some()),
                    tolerance.unwrap_or(0.0),
                    start,
                    c_int::from(stop.is_some()),
                    stop.unwrap_or(0.0),
                )
            })?;
        }
        Ok(())
    }

    /// Enters initialisation mode.
    pub fn enter_initialization_mode(&mut self) -> Result<(), ImportError> {
        let h = self.handle;
        let (start, stop, tol) = (self.start, self.stop, self.tolerance);
        match self.api {
            // SAFETY: a live instance of this library.
            Api::Fmi2(f) => self.call("fmi2EnterInitializationMode", || unsafe {
                (f.enter_initialization_mode)(h)
            }),
            // SAFETY: a live instance of this library.
            Api::Fmi3(f) => self.call("fmi3EnterInitializationMode", || unsafe {
                (f.enter_initialization_mode)(
                    h,
                    tol.is_some(),
                    tol.unwrap_or(0.0),
                    start,
                    stop.is_some(),
                    stop.unwrap_or(0.0),
                )
            }),
        }
        .map(|_| ())
    }

    /// Exits initialisation mode (into step mode).
    pub fn exit_initialization_mode(&mut self) -> Result<(), ImportError> {
        let h = self.handle;
        match self.api {
            // SAFETY: a live instance of this library.
            Api::Fmi2(f) => self.call("fmi2ExitInitializationMode", || unsafe {
                (f.exit_initialization_mode)(h)
            }),
            // SAFETY: a live instance of this library.
            Api::Fmi3(f) => self.call("fmi3ExitInitializationMode", || unsafe {
                (f.exit_initialization_mode)(h)
            }),
        }
        .map(|_| ())
    }

    /// Writes Float64 (FMI 2 Real) variables.
    pub fn set_f64(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), ImportError> {
        let h = self.handle;
        match self.api {
            // SAFETY: arrays of nvr elements.
            Api::Fmi2(f) => self.call("fmi2SetReal", || unsafe {
                (f.set_real)(h, vrs.as_ptr(), vrs.len(), values.as_ptr())
            }),
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self.call("fmi3SetFloat64", || unsafe {
                (f.set_float64)(h, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
            }),
        }
        .map(|_| ())
    }

    /// Reads Float64 (FMI 2 Real) variables into `out`.
    pub fn get_f64(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ImportError> {
        let h = self.handle;
        match self.api {
            // SAFETY: arrays of nvr elements.
            Api::Fmi2(f) => self.call("fmi2GetReal", || unsafe {
                (f.get_real)(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
            }),
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self.call("fmi3GetFloat64", || unsafe {
                (f.get_float64)(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
            }),
        }
        .map(|_| ())
    }

    /// Writes Int32 (FMI 2 Integer) variables.
    pub fn set_i32(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), ImportError> {
        let h = self.handle;
        match self.api {
            // SAFETY: arrays of nvr elements.
            Api::Fmi2(f) => self.call("fmi2SetInteger", || unsafe {
                (f.set_integer)(h, vrs.as_ptr(), vrs.len(), values.as_ptr())
            }),
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self.call("fmi3SetInt32", || unsafe {
                (f.set_int32)(h, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
            }),
        }
        .map(|_| ())
    }

    /// Reads Int32 (FMI 2 Integer) variables into `out`.
    pub fn get_i32(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), ImportError> {
        let h = self.handle;
        match self.api {
            // SAFETY: arrays of nvr elements.
            Api::Fmi2(f) => self.call("fmi2GetInteger", || unsafe {
                (f.get_integer)(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
            }),
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self.call("fmi3GetInt32", || unsafe {
                (f.get_int32)(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
            }),
        }
        .map(|_| ())
    }

    /// Writes Boolean variables.
    pub fn set_bool(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), ImportError> {
        let h = self.handle;
        match self.api {
            Api::Fmi2(f) => {
                let ints: Vec<c_int> = values.iter().map(|&b| c_int::from(b)).collect();
                // SAFETY: arrays of nvr elements.
                self.call("fmi2SetBoolean", || unsafe {
                    (f.set_boolean)(h, vrs.as_ptr(), vrs.len(), ints.as_ptr())
                })
            }
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self.call("fmi3SetBoolean", || unsafe {
                (f.set_boolean)(h, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
            }),
        }
        .map(|_| ())
    }

    /// Reads Boolean variables into `out`.
    pub fn get_bool(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), ImportError> {
        let h = self.handle;
        match self.api {
            Api::Fmi2(f) => {
                let mut ints = vec![0 as c_int; vrs.len()];
                // SAFETY: arrays of nvr elements.
                self.call("fmi2GetBoolean", || unsafe {
                    (f.get_boolean)(h, vrs.as_ptr(), vrs.len(), ints.as_mut_ptr())
                })?;
                for (o, i) in out.iter_mut().zip(ints) {
                    *o = i != 0;
                }
                Ok(())
            }
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self
                .call("fmi3GetBoolean", || unsafe {
                    (f.get_boolean)(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
                })
                .map(|_| ()),
        }
    }

    /// Writes String variables.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), ImportError> {
        let owned: Vec<CString> = values
            .iter()
            .map(|v| CString::new(*v))
            .collect::<Result<_, _>>()
            .map_err(|_| ImportError::Usage("a string value holds a NUL".into()))?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let h = self.handle;
        match self.api {
            // SAFETY: arrays of nvr elements; the strings live through the call.
            Api::Fmi2(f) => self.call("fmi2SetString", || unsafe {
                (f.set_string)(h, vrs.as_ptr(), vrs.len(), ptrs.as_ptr())
            }),
            // SAFETY: arrays of nvr elements; the strings live through the call.
            Api::Fmi3(f) => self.call("fmi3SetString", || unsafe {
                (f.set_string)(h, vrs.as_ptr(), vrs.len(), ptrs.as_ptr(), ptrs.len())
            }),
        }
        .map(|_| ())
    }

    /// Reads String variables, copied at once (the FMU's buffers are valid only until its next call).
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, ImportError> {
        let mut ptrs = vec![std::ptr::null::<c_char>(); vrs.len()];
        let h = self.handle;
        match self.api {
            // SAFETY: arrays of nvr elements.
            Api::Fmi2(f) => self.call("fmi2GetString", || unsafe {
                (f.get_string)(h, vrs.as_ptr(), vrs.len(), ptrs.as_mut_ptr())
            }),
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self.call("fmi3GetString", || unsafe {
                (f.get_string)(h, vrs.as_ptr(), vrs.len(), ptrs.as_mut_ptr(), ptrs.len())
            }),
        }?;
        // SAFETY: the FMU returned NUL-terminated strings, valid until its next call: now.
        Ok(ptrs.iter().map(|&p| unsafe { copy(p) }).collect())
    }

    /// One communication step from `t` by `h`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, ImportError> {
        let handle = self.handle;
        match self.api {
            Api::Fmi2(f) => {
                // SAFETY: a live instance of this library.
                let status = self.call("fmi2DoStep", || unsafe { (f.do_step)(handle, t, h, 1) })?;
                if status != Status::Discard {
                    return Ok(StepOutcome::Completed);
                }
                let (mut terminated, mut time) = (0 as c_int, t);
                // SAFETY: pointers to our locals; fmi2Terminated = 3, fmi2LastSuccessfulTime = 2.
                unsafe {
                    (f.get_boolean_status)(handle, 3, &mut terminated);
                    (f.get_real_status)(handle, 2, &mut time);
                }
                Ok(if terminated != 0 {
                    StepOutcome::Terminated { time }
                } else {
                    StepOutcome::Discarded { time }
                })
            }
            Api::Fmi3(f) => {
                let (mut event, mut terminate, mut early, mut last) = (false, false, false, t + h);
                // SAFETY: a live instance; the output pointers are our locals.
                let status = self.call("fmi3DoStep", || unsafe {
                    (f.do_step)(
                        handle,
                        t,
                        h,
                        true,
                        &mut event,
                        &mut terminate,
                        &mut early,
                        &mut last,
                    )
                })?;
                Ok(match (terminate, status) {
                    (true, _) => StepOutcome::Terminated { time: last },
                    (false, Status::Discard) => StepOutcome::Discarded { time: last },
                    _ => StepOutcome::Completed,
                })
            }
        }
    }

    /// Ends the run (the instance is freed on drop).
    pub fn terminate(&mut self) -> Result<(), ImportError> {
        let h = self.handle;
        match self.api {
            // SAFETY: a live instance of this library.
            Api::Fmi2(f) => self.call("fmi2Terminate", || unsafe { (f.terminate)(h) }),
            // SAFETY: a live instance of this library.
            Api::Fmi3(f) => self.call("fmi3Terminate", || unsafe { (f.terminate)(h) }),
        }
        .map(|_| ())
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        let h = self.handle;
        match self.api {
            // SAFETY: the handle is live and freed exactly once, here.
            Api::Fmi2(f) => unsafe { (f.free_instance)(h) },
            // SAFETY: the handle is live and freed exactly once, here.
            Api::Fmi3(f) => unsafe { (f.free_instance)(h) },
        }
        if let Some(id) = &self.once_per_process {
            release_once(id);
        }
    }
}
