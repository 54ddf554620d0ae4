//! A typed, safe FMU instance for either FMI version: it keeps its library alive, turns
//! status codes into results carrying the FMU's own messages, copies strings as soon as they
//! are read, and frees itself on drop.

use super::binary::Fmi3Functions;
use super::log::{Log, LogRecord, Status};
use super::memory;
use super::{Api, Fmu, ImportError, Kind, Loaded, release_once};
use fmi_abi::fmi2::{FMI2_CO_SIMULATION, fmi2CallbackFunctions, fmi2EventInfo};
use fmi_abi::fmi3::types as t3;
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

/// What one pass of a model-exchange event iteration reported.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EventInfo {
    /// Another pass is needed before leaving Event Mode.
    pub discrete_states_need_update: bool,
    /// The FMU asks to end the simulation.
    pub terminate: bool,
    /// The nominals of the continuous states changed.
    pub nominals_changed: bool,
    /// The continuous states changed (the solver must restart from them).
    pub values_changed: bool,
    /// The next time event, if any.
    pub next_event_time: Option<f64>,
}

/// The model-exchange array getters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeArray {
    /// Continuous states.
    States,
    /// Their derivatives.
    Derivatives,
    /// Event indicators.
    EventIndicators,
    /// Nominal values of the states.
    Nominals,
}

/// A value type of FMI 3's typed getters and setters.
pub trait Fmi3Value: Copy + Default + 'static {
    /// The type's name (`Float32`).
    const NAME: &'static str;
    /// The getter's name (`fmi3GetFloat32`).
    const GET: &'static str;
    /// The setter's name (`fmi3SetFloat32`).
    const SET: &'static str;
    /// The getter of a binary.
    fn getter(f: &Fmi3Functions) -> t3::fmi3GetTYPE<Self>;
    /// The setter of a binary.
    fn setter(f: &Fmi3Functions) -> t3::fmi3SetTYPE<Self>;
}

macro_rules! fmi3_value {
    ($($t:ty, $name:literal, $get:ident, $set:ident;)*) => {$(
        impl Fmi3Value for $t {
            const NAME: &'static str = $name;
            const GET: &'static str = concat!("fmi3Get", $name);
            const SET: &'static str = concat!("fmi3Set", $name);
            fn getter(f: &Fmi3Functions) -> t3::fmi3GetTYPE<Self> {
                f.$get
            }
            fn setter(f: &Fmi3Functions) -> t3::fmi3SetTYPE<Self> {
                f.$set
            }
        }
    )*};
}

fmi3_value! {
    f32, "Float32", get_float32, set_float32;
    f64, "Float64", get_float64, set_float64;
    i8, "Int8", get_int8, set_int8;
    u8, "UInt8", get_uint8, set_uint8;
    i16, "Int16", get_int16, set_int16;
    u16, "UInt16", get_uint16, set_uint16;
    i32, "Int32", get_int32, set_int32;
    u32, "UInt32", get_uint32, set_uint32;
    i64, "Int64", get_int64, set_int64;
    u64, "UInt64", get_uint64, set_uint64;
    bool, "Boolean", get_boolean, set_boolean;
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
    kind: Kind,
    handle: *mut c_void,
    sink: Box<Sink>,
    _shim: Box<ShimEnv>,
    _callbacks: Box<fmi2CallbackFunctions>,
    /// The owner of this instance's FMI 2 allocations in the memory table (0 for FMI 3).
    memory: u64,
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
            allocateMemory: Some(memory::allocate),
            freeMemory: Some(memory::release),
            stepFinished: None,
            componentEnvironment: (&mut *shim as *mut ShimEnv).cast(),
        });
        let memory = match fmu.api() {
            Api::Fmi2(_) => memory::register(name, sink.log.clone()),
            Api::Fmi3(_) => 0,
        };
        let scope = memory::Scope::enter(memory);
        let env = (&*sink as *const Sink).cast_mut().cast();
        let handle = match (fmu.api(), fmu.kind()) {
            // SAFETY: arguments as FMI 2.0 defines them; the callbacks and strings outlive the call
            // (the callbacks and shim for the instance's whole life).
            (Api::Fmi2(f), kind) => unsafe {
                (f.instantiate)(
                    c_name.as_ptr(),
                    if matches!(kind, Kind::Me2(_)) {
                        0
                    } else {
                        FMI2_CO_SIMULATION
                    },
                    token.as_ptr(),
                    resources.as_ptr(),
                    &*callbacks,
                    0,
                    c_int::from(logging_on),
                )
            },
            // SAFETY: arguments as FMI 3.0 defines them; the sink outlives the instance.
            (Api::Fmi3(_), Kind::Me3(m)) => unsafe {
                (m.instantiate_model_exchange)(
                    c_name.as_ptr(),
                    token.as_ptr(),
                    resources.as_ptr(),
                    false,
                    logging_on,
                    env,
                    Some(sink_fmi3),
                )
            },
            // SAFETY: arguments as FMI 3.0 defines them; the sink outlives the instance.
            (Api::Fmi3(_), Kind::Cs3(c)) => unsafe {
                (c.instantiate_co_simulation)(
                    c_name.as_ptr(),
                    token.as_ptr(),
                    resources.as_ptr(),
                    false,
                    logging_on,
                    false,
                    false,
                    std::ptr::null(),
                    0,
                    env,
                    Some(sink_fmi3),
                    None,
                )
            },
            (Api::Fmi3(_), _) => std::ptr::null_mut(),
        };
        let once_per_process = fmu
            .once_per_process()
            .then(|| fmu.model_identifier().to_owned());
        drop(scope);
        if handle.is_null() {
            if memory != 0 {
                memory::finish(memory);
            }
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
            kind: fmu.kind(),
            handle,
            sink,
            _shim: shim,
            _callbacks: callbacks,
            memory,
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

    /// Runs one call and checks its status; FMI 2 memory callbacks made during it are the
    /// instance's.
    fn call(
        &self,
        function: &'static str,
        f: impl FnOnce() -> c_int,
    ) -> Result<Status, ImportError> {
        let before = self.sink.log.len();
        let code = {
            let _scope = memory::Scope::enter(self.memory);
            f()
        };
        self.check(function, code, before)
    }

    /// [`Instance::call`] for the numeric getters and setters, the per-step hot path, without
    /// the memory scope: an FMU that allocates in them is still served and checked (the table
    /// holds every allocation), only its leak report at freeInstance misses those blocks.
    #[inline]
    fn call_values(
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
        match &self.api {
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
        match &self.api {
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
        match &self.api {
            // SAFETY: arrays of nvr elements.
            Api::Fmi2(f) => self.call_values("fmi2SetReal", || unsafe {
                (f.set_real)(h, vrs.as_ptr(), vrs.len(), values.as_ptr())
            }),
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self.call_values("fmi3SetFloat64", || unsafe {
                (f.set_float64)(h, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
            }),
        }
        .map(|_| ())
    }

    /// Reads Float64 (FMI 2 Real) variables into `out`.
    pub fn get_f64(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ImportError> {
        let h = self.handle;
        match &self.api {
            // SAFETY: arrays of nvr elements.
            Api::Fmi2(f) => self.call_values("fmi2GetReal", || unsafe {
                (f.get_real)(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
            }),
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self.call_values("fmi3GetFloat64", || unsafe {
                (f.get_float64)(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
            }),
        }
        .map(|_| ())
    }

    /// Writes Int32 (FMI 2 Integer) variables.
    pub fn set_i32(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), ImportError> {
        let h = self.handle;
        match &self.api {
            // SAFETY: arrays of nvr elements.
            Api::Fmi2(f) => self.call_values("fmi2SetInteger", || unsafe {
                (f.set_integer)(h, vrs.as_ptr(), vrs.len(), values.as_ptr())
            }),
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self.call_values("fmi3SetInt32", || unsafe {
                (f.set_int32)(h, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
            }),
        }
        .map(|_| ())
    }

    /// Reads Int32 (FMI 2 Integer) variables into `out`.
    pub fn get_i32(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), ImportError> {
        let h = self.handle;
        match &self.api {
            // SAFETY: arrays of nvr elements.
            Api::Fmi2(f) => self.call_values("fmi2GetInteger", || unsafe {
                (f.get_integer)(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
            }),
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self.call_values("fmi3GetInt32", || unsafe {
                (f.get_int32)(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
            }),
        }
        .map(|_| ())
    }

    /// Writes Boolean variables.
    pub fn set_bool(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), ImportError> {
        let h = self.handle;
        match &self.api {
            Api::Fmi2(f) => {
                let ints: Vec<c_int> = values.iter().map(|&b| c_int::from(b)).collect();
                // SAFETY: arrays of nvr elements.
                self.call_values("fmi2SetBoolean", || unsafe {
                    (f.set_boolean)(h, vrs.as_ptr(), vrs.len(), ints.as_ptr())
                })
            }
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self.call_values("fmi3SetBoolean", || unsafe {
                (f.set_boolean)(h, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
            }),
        }
        .map(|_| ())
    }

    /// Reads Boolean variables into `out`.
    pub fn get_bool(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), ImportError> {
        let h = self.handle;
        match &self.api {
            Api::Fmi2(f) => {
                let mut ints = vec![0 as c_int; vrs.len()];
                // SAFETY: arrays of nvr elements.
                self.call_values("fmi2GetBoolean", || unsafe {
                    (f.get_boolean)(h, vrs.as_ptr(), vrs.len(), ints.as_mut_ptr())
                })?;
                for (o, i) in out.iter_mut().zip(ints) {
                    *o = i != 0;
                }
                Ok(())
            }
            // SAFETY: arrays of nvr elements.
            Api::Fmi3(f) => self
                .call_values("fmi3GetBoolean", || unsafe {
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
        match &self.api {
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
        match &self.api {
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
        match &self.kind {
            Kind::Cs2(f) => {
                // SAFETY: a live instance of this library.
                let status = self.call("fmi2DoStep", || unsafe { (f.do_step)(handle, t, h, 1) })?;
                if status != Status::Discard {
                    return Ok(StepOutcome::Completed);
                }
                let (mut terminated, mut time) = (0 as c_int, t);
                let _scope = memory::Scope::enter(self.memory);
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
            Kind::Cs3(f) => {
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
            Kind::Me2(_) | Kind::Me3(_) => Err(ImportError::Usage(
                "doStep on a model-exchange instance: the runner's solver steps it".into(),
            )),
        }
    }

    /// Reads FMI 3 variables of type `T` (all elements of arrays, in order) into `out`.
    pub fn get3<T: Fmi3Value>(&mut self, vrs: &[u32], out: &mut [T]) -> Result<(), ImportError> {
        let h = self.handle;
        let Api::Fmi3(f) = &self.api else {
            return Err(ImportError::Usage(format!("{} is an FMI 3 type", T::NAME)));
        };
        let get = T::getter(f);
        // SAFETY: arrays of nvr value references and out.len() values.
        self.call_values(T::GET, || unsafe {
            get(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
        })
        .map(|_| ())
    }

    /// Writes FMI 3 variables of type `T` (all elements of arrays, in order).
    pub fn set3<T: Fmi3Value>(&mut self, vrs: &[u32], values: &[T]) -> Result<(), ImportError> {
        let h = self.handle;
        let Api::Fmi3(f) = &self.api else {
            return Err(ImportError::Usage(format!("{} is an FMI 3 type", T::NAME)));
        };
        let set = T::setter(f);
        // SAFETY: arrays of nvr value references and values.len() values.
        self.call_values(T::SET, || unsafe {
            set(h, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
        })
        .map(|_| ())
    }

    /// Reads FMI 3 Binary variables, copied at once.
    pub fn get_binary(&mut self, vrs: &[u32]) -> Result<Vec<Vec<u8>>, ImportError> {
        let h = self.handle;
        let Api::Fmi3(f) = &self.api else {
            return Err(ImportError::Usage("Binary is an FMI 3 type".into()));
        };
        let mut sizes = vec![0usize; vrs.len()];
        let mut ptrs = vec![std::ptr::null::<u8>(); vrs.len()];
        // SAFETY: arrays of nvr elements.
        self.call("fmi3GetBinary", || unsafe {
            (f.get_binary)(
                h,
                vrs.as_ptr(),
                vrs.len(),
                sizes.as_mut_ptr(),
                ptrs.as_mut_ptr(),
                ptrs.len(),
            )
        })?;
        Ok(ptrs
            .iter()
            .zip(&sizes)
            .map(|(&p, &n)| {
                if p.is_null() || n == 0 {
                    Vec::new()
                } else {
                    // SAFETY: the FMU returned n bytes at p, valid until its next call: now.
                    unsafe { std::slice::from_raw_parts(p, n) }.to_vec()
                }
            })
            .collect())
    }

    /// Writes FMI 3 Binary variables.
    pub fn set_binary(&mut self, vrs: &[u32], values: &[&[u8]]) -> Result<(), ImportError> {
        let h = self.handle;
        let Api::Fmi3(f) = &self.api else {
            return Err(ImportError::Usage("Binary is an FMI 3 type".into()));
        };
        let sizes: Vec<usize> = values.iter().map(|v| v.len()).collect();
        let ptrs: Vec<*const u8> = values.iter().map(|v| v.as_ptr()).collect();
        // SAFETY: arrays of nvr elements; the bytes live through the call.
        self.call("fmi3SetBinary", || unsafe {
            (f.set_binary)(
                h,
                vrs.as_ptr(),
                vrs.len(),
                sizes.as_ptr(),
                ptrs.as_ptr(),
                ptrs.len(),
            )
        })
        .map(|_| ())
    }

    /// FMI 3: enters Configuration Mode (structural parameters may be set), or leaves it.
    pub fn configuration_mode(&mut self, enter: bool) -> Result<(), ImportError> {
        let h = self.handle;
        let Api::Fmi3(f) = &self.api else {
            return Err(ImportError::Usage(
                "Configuration Mode is an FMI 3 state".into(),
            ));
        };
        if enter {
            // SAFETY: a live instance of this library.
            self.call("fmi3EnterConfigurationMode", || unsafe {
                (f.enter_configuration_mode)(h)
            })
        } else {
            // SAFETY: a live instance of this library.
            self.call("fmi3ExitConfigurationMode", || unsafe {
                (f.exit_configuration_mode)(h)
            })
        }
        .map(|_| ())
    }

    /// Whether the instance is for model exchange.
    pub fn is_model_exchange(&self) -> bool {
        matches!(self.kind, Kind::Me2(_) | Kind::Me3(_))
    }

    fn not_me(&self) -> ImportError {
        ImportError::Usage("a model-exchange call on a co-simulation instance".into())
    }

    /// ME: enters Event Mode.
    pub fn enter_event_mode(&mut self) -> Result<(), ImportError> {
        let h = self.handle;
        match (&self.api, &self.kind) {
            (_, Kind::Me2(m)) => {
                // SAFETY: a live instance of this library.
                self.call("fmi2EnterEventMode", || unsafe { (m.enter_event_mode)(h) })
            }
            (Api::Fmi3(f), Kind::Me3(_)) => {
                // SAFETY: a live instance of this library.
                self.call("fmi3EnterEventMode", || unsafe { (f.enter_event_mode)(h) })
            }
            _ => Err(self.not_me()),
        }
        .map(|_| ())
    }

    /// ME: one pass of the event iteration (fmi2NewDiscreteStates / fmi3UpdateDiscreteStates).
    pub fn update_discrete_states(&mut self) -> Result<EventInfo, ImportError> {
        let h = self.handle;
        match (&self.api, &self.kind) {
            (_, Kind::Me2(m)) => {
                let mut info = fmi2EventInfo {
                    newDiscreteStatesNeeded: 0,
                    terminateSimulation: 0,
                    nominalsOfContinuousStatesChanged: 0,
                    valuesOfContinuousStatesChanged: 0,
                    nextEventTimeDefined: 0,
                    nextEventTime: 0.0,
                };
                // SAFETY: a live instance; `info` is ours.
                self.call("fmi2NewDiscreteStates", || unsafe {
                    (m.new_discrete_states)(h, &mut info)
                })?;
                Ok(EventInfo {
                    discrete_states_need_update: info.newDiscreteStatesNeeded != 0,
                    terminate: info.terminateSimulation != 0,
                    nominals_changed: info.nominalsOfContinuousStatesChanged != 0,
                    values_changed: info.valuesOfContinuousStatesChanged != 0,
                    next_event_time: (info.nextEventTimeDefined != 0).then_some(info.nextEventTime),
                })
            }
            (Api::Fmi3(f), Kind::Me3(_)) => {
                let (mut update, mut terminate, mut nominals, mut values, mut defined, mut next) =
                    (false, false, false, false, false, 0.0);
                // SAFETY: a live instance; the outputs are our locals.
                self.call("fmi3UpdateDiscreteStates", || unsafe {
                    (f.update_discrete_states)(
                        h,
                        &mut update,
                        &mut terminate,
                        &mut nominals,
                        &mut values,
                        &mut defined,
                        &mut next,
                    )
                })?;
                Ok(EventInfo {
                    discrete_states_need_update: update,
                    terminate,
                    nominals_changed: nominals,
                    values_changed: values,
                    next_event_time: defined.then_some(next),
                })
            }
            _ => Err(self.not_me()),
        }
    }

    /// ME: enters Continuous-Time Mode.
    pub fn enter_continuous_time_mode(&mut self) -> Result<(), ImportError> {
        let h = self.handle;
        match &self.kind {
            // SAFETY: a live instance of this library.
            Kind::Me2(m) => self.call("fmi2EnterContinuousTimeMode", || unsafe {
                (m.enter_continuous_time_mode)(h)
            }),
            // SAFETY: a live instance of this library.
            Kind::Me3(m) => self.call("fmi3EnterContinuousTimeMode", || unsafe {
                (m.enter_continuous_time_mode)(h)
            }),
            _ => Err(self.not_me()),
        }
        .map(|_| ())
    }

    /// ME: tells the FMU an integrator step was accepted; `(enter event mode, terminate)`.
    pub fn completed_integrator_step(&mut self) -> Result<(bool, bool), ImportError> {
        let h = self.handle;
        match &self.kind {
            Kind::Me2(m) => {
                let (mut event, mut terminate) = (0 as c_int, 0 as c_int);
                // SAFETY: a live instance; the outputs are our locals.
                self.call("fmi2CompletedIntegratorStep", || unsafe {
                    (m.completed_integrator_step)(h, 1, &mut event, &mut terminate)
                })?;
                Ok((event != 0, terminate != 0))
            }
            Kind::Me3(m) => {
                let (mut event, mut terminate) = (false, false);
                // SAFETY: a live instance; the outputs are our locals.
                self.call("fmi3CompletedIntegratorStep", || unsafe {
                    (m.completed_integrator_step)(h, true, &mut event, &mut terminate)
                })?;
                Ok((event, terminate))
            }
            _ => Err(self.not_me()),
        }
    }

    /// ME: sets the time.
    pub fn set_time(&mut self, t: f64) -> Result<(), ImportError> {
        let h = self.handle;
        match &self.kind {
            // SAFETY: a live instance of this library.
            Kind::Me2(m) => self.call("fmi2SetTime", || unsafe { (m.set_time)(h, t) }),
            // SAFETY: a live instance of this library.
            Kind::Me3(m) => self.call("fmi3SetTime", || unsafe { (m.set_time)(h, t) }),
            _ => Err(self.not_me()),
        }
        .map(|_| ())
    }

    /// ME: sets the continuous states.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ImportError> {
        let h = self.handle;
        match &self.kind {
            // SAFETY: an array of nx values.
            Kind::Me2(m) => self.call("fmi2SetContinuousStates", || unsafe {
                (m.set_continuous_states)(h, x.as_ptr(), x.len())
            }),
            // SAFETY: an array of nx values.
            Kind::Me3(m) => self.call("fmi3SetContinuousStates", || unsafe {
                (m.set_continuous_states)(h, x.as_ptr(), x.len())
            }),
            _ => Err(self.not_me()),
        }
        .map(|_| ())
    }

    /// ME: one of the array getters (states, derivatives, event indicators, nominals).
    pub fn get_me_array(&mut self, which: MeArray, out: &mut [f64]) -> Result<(), ImportError> {
        let h = self.handle;
        let (name, f) = match (self.kind, which) {
            (Kind::Me2(m), MeArray::States) => ("fmi2GetContinuousStates", m.get_continuous_states),
            (Kind::Me2(m), MeArray::Derivatives) => ("fmi2GetDerivatives", m.get_derivatives),
            (Kind::Me2(m), MeArray::EventIndicators) => {
                ("fmi2GetEventIndicators", m.get_event_indicators)
            }
            (Kind::Me2(m), MeArray::Nominals) => (
                "fmi2GetNominalsOfContinuousStates",
                m.get_nominals_of_continuous_states,
            ),
            (Kind::Me3(m), MeArray::States) => ("fmi3GetContinuousStates", m.get_continuous_states),
            (Kind::Me3(m), MeArray::Derivatives) => (
                "fmi3GetContinuousStateDerivatives",
                m.get_continuous_state_derivatives,
            ),
            (Kind::Me3(m), MeArray::EventIndicators) => {
                ("fmi3GetEventIndicators", m.get_event_indicators)
            }
            (Kind::Me3(m), MeArray::Nominals) => (
                "fmi3GetNominalsOfContinuousStates",
                m.get_nominals_of_continuous_states,
            ),
            _ => return Err(self.not_me()),
        };
        // SAFETY: FMI 2's and FMI 3's array getters have the same C signature (instance,
        // double*, size_t); `out` holds out.len() values.
        self.call(name, || unsafe { f(h, out.as_mut_ptr(), out.len()) })
            .map(|_| ())
    }

    /// Ends the run (the instance is freed on drop).
    pub fn terminate(&mut self) -> Result<(), ImportError> {
        let h = self.handle;
        match &self.api {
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
        match &self.api {
            Api::Fmi2(f) => {
                let scope = memory::Scope::enter(self.memory);
                // SAFETY: the handle is live and freed exactly once, here.
                unsafe { (f.free_instance)(h) };
                drop(scope);
                let leak = memory::finish(self.memory);
                if leak.allocations > 0 {
                    self.sink.log.push(LogRecord {
                        instance: self.sink.name.clone(),
                        status: Status::Warning,
                        category: "memory".into(),
                        message: format!(
                            "fmi2FreeInstance left {} allocation(s) of {} bytes from allocateMemory unfreed: the FMU leaks memory",
                            leak.allocations, leak.bytes
                        ),
                    });
                }
            }
            // SAFETY: the handle is live and freed exactly once, here.
            Api::Fmi3(f) => unsafe { (f.free_instance)(h) },
        }
        if let Some(id) = &self.once_per_process {
            release_once(id);
        }
    }
}
