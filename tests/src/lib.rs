//! A small FMI 2.0 / 3.0 co-simulation host for this project's own FMUs: it unpacks a `.fmu`,
//! loads its binary with libloading and drives it through the exported C API, with a logger
//! that records every message. The end-to-end tests and `cargo xtask` use it; the general
//! importer for any FMU is the runner's.

use airmotor_fmu::fmi::fmi2::{self, fmi2CallbackFunctions};
use airmotor_fmu::fmi::fmi3;
use airmotor_fmu::models::spec_of;
use libloading::Library;
use model_description::ModelSpec;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

pub mod fixtures;

/// FMI version of a packaged FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

impl Version {
    /// Folder name under `target/fmu`.
    pub fn folder(self) -> &'static str {
        match self {
            Version::Fmi2 => "fmi2",
            Version::Fmi3 => "fmi3",
        }
    }
}

/// The packaged FMU of a model, as `cargo xtask fmu` writes it.
pub fn packaged(model: &str, version: Version) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf();
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or(root.join("target"));
    target
        .join("fmu")
        .join(version.folder())
        .join(format!("{model}.fmu"))
}

/// One log message the FMU sent.
#[derive(Debug, Clone, PartialEq)]
pub struct LogEntry {
    /// Status code.
    pub status: i32,
    /// Category.
    pub category: String,
    /// The format string the FMU passed (FMI 2 only; FMI 3 has none).
    pub format: String,
    /// The formatted message.
    pub message: String,
}

/// Collected log messages.
#[derive(Debug, Default)]
pub struct Log(Mutex<Vec<LogEntry>>);

impl Log {
    /// A copy of every message so far.
    pub fn entries(&self) -> Vec<LogEntry> {
        self.0.lock().map(|g| g.clone()).unwrap_or_default()
    }
    fn push(&self, entry: LogEntry) {
        if let Ok(mut g) = self.0.lock() {
            g.push(entry);
        }
    }
    /// Every message so far, emptying the log.
    pub fn take(&self) -> Vec<LogEntry> {
        self.0
            .lock()
            .map(|mut g| std::mem::take(&mut *g))
            .unwrap_or_default()
    }
}

/// Reads a C string the FMU passed, copying it at once.
///
/// # Safety
/// `p` must be NULL or a valid NUL-terminated string.
pub unsafe fn copy(p: *const c_char) -> String {
    if p.is_null() {
        return String::new();
    }
    // SAFETY: guaranteed by the caller.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The environment the FMI 2 shim passes back: where to send messages.
#[repr(C)]
struct ShimEnv {
    sink: unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char, *const c_char),
    rust: *const Log,
}

unsafe extern "C" {
    fn host_fmi2_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        format: *const c_char,
        ...
    );
}

unsafe extern "C" fn fmi2_sink(
    rust: *mut c_void,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    // SAFETY: `rust` is the Log the instance owns; the strings are valid for the call.
    unsafe {
        if let Some(log) = rust.cast::<Log>().as_ref() {
            log.push(LogEntry {
                status,
                category: copy(category),
                format: copy(format),
                message: copy(message),
            });
        }
    }
}

/// An FMI 3 `logMessage` callback whose instance environment is a [`Log`].
///
/// # Safety
/// `env` must be NULL or point to a live [`Log`]; the strings must be valid for the call.
pub unsafe extern "C" fn fmi3_logger(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: `env` is the Log the instance owns; the strings are valid for the call.
    unsafe {
        if let Some(log) = env.cast::<Log>().as_ref() {
            log.push(LogEntry {
                status,
                category: copy(category),
                format: String::new(),
                message: copy(message),
            });
        }
    }
}

/// An FMI 2 callback struct whose logger (through the C shim) records into a [`Log`];
/// keep it alive as long as the instance it was passed to.
pub struct Fmi2Logging {
    /// The messages.
    pub log: Box<Log>,
    _shim: Box<ShimEnv>,
    callbacks: Box<fmi2CallbackFunctions>,
}

impl Fmi2Logging {
    /// A new, empty log and the callbacks that fill it.
    pub fn new() -> Fmi2Logging {
        let log = Box::new(Log::default());
        let mut shim = Box::new(ShimEnv {
            sink: fmi2_sink,
            rust: &*log,
        });
        let callbacks = Box::new(fmi2CallbackFunctions {
            // SAFETY: the shim has exactly the logger's (variadic) signature.
            logger: Some(unsafe {
                std::mem::transmute::<*const (), airmotor_fmu::fmi::logger::Fmi2Logger>(
                    host_fmi2_logger as *const (),
                )
            }),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: (&mut *shim as *mut ShimEnv).cast(),
        });
        Fmi2Logging {
            log,
            _shim: shim,
            callbacks,
        }
    }

    /// The callbacks to pass to `fmi2Instantiate`.
    pub fn callbacks(&self) -> *const fmi2CallbackFunctions {
        &*self.callbacks
    }
}

impl Default for Fmi2Logging {
    fn default() -> Self {
        Self::new()
    }
}

/// A loaded FMU binary with its model's spec.
pub struct Fmu {
    /// The FMI version.
    pub version: Version,
    /// The model's interface.
    pub spec: &'static ModelSpec,
    /// The modelDescription.xml inside the archive.
    pub xml: String,
    library: Library,
    _dir: tempfile::TempDir,
}

/// An error from unpacking or loading an FMU.
pub type HostError = String;

impl Fmu {
    /// Unpacks and loads a packaged FMU of this project.
    pub fn load(path: &Path) -> Result<Fmu, HostError> {
        let file = std::fs::File::open(path)
            .map_err(|e| format!("{}: {e} (run `cargo xtask fmu` first)", path.display()))?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
        let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
        zip.extract(dir.path())
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let mut xml = String::new();
        std::fs::File::open(dir.path().join("modelDescription.xml"))
            .and_then(|mut f| f.read_to_string(&mut xml))
            .map_err(|e| format!("modelDescription.xml: {e}"))?;
        let version = if xml.contains("fmiVersion=\"3.0\"") {
            Version::Fmi3
        } else {
            Version::Fmi2
        };
        let id = path
            .file_stem()
            .and_then(|s| s.to_str())
            .ok_or("bad file name")?;
        let spec =
            spec_of(id).ok_or_else(|| format!("{id} is not one of this project's models"))?;
        let platform = if version == Version::Fmi3 {
            "x86_64-linux"
        } else {
            "linux64"
        };
        let so = dir
            .path()
            .join("binaries")
            .join(platform)
            .join(format!("{id}.so"));
        // SAFETY: loading our own FMU binary, whose initialisers have no side effects.
        let library = unsafe { Library::new(&so) }.map_err(|e| format!("{}: {e}", so.display()))?;
        Ok(Fmu {
            version,
            spec,
            xml,
            library,
            _dir: dir,
        })
    }

    /// Whether the binary exports `symbol`.
    pub fn has_symbol(&self, symbol: &str) -> bool {
        // SAFETY: only the address is looked up; nothing is called.
        unsafe { self.library.get::<*const c_void>(symbol.as_bytes()) }.is_ok()
    }

    /// A function of the binary.
    ///
    /// # Safety
    /// `T` must be the function's exact type.
    pub unsafe fn symbol<T: Copy>(&self, name: &str) -> T {
        // SAFETY: guaranteed by the caller; a missing symbol is a broken FMU and a test failure.
        *unsafe { self.library.get::<T>(name.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {e}"))
    }

    /// The GUID / instantiation token written in the FMU's modelDescription.xml.
    pub fn token(&self) -> String {
        let key = if self.version == Version::Fmi2 {
            "guid=\""
        } else {
            "instantiationToken=\""
        };
        self.xml
            .split_once(key)
            .and_then(|(_, rest)| rest.split_once('"'))
            .map(|(token, _)| token.to_owned())
            .unwrap_or_default()
    }

    /// Value reference of a variable by name.
    pub fn vr(&self, name: &str) -> u32 {
        self.spec
            .value_reference(name)
            .unwrap_or_else(|| panic!("no variable {name}"))
    }

    /// A new instance with a recording logger; `token` overrides the GUID / instantiation token.
    pub fn instantiate(
        &self,
        name: &str,
        token: Option<&str>,
        logging_on: bool,
    ) -> Result<Instance<'_>, Box<Log>> {
        let logging = Fmi2Logging::new();
        let token =
            CString::new(token.map(str::to_owned).unwrap_or_else(|| self.token())).expect("token");
        let name = CString::new(name).expect("name");
        let handle = match self.version {
            Version::Fmi2 => {
                // SAFETY: exact FMI 2 signature; all pointers are valid for the call.
                unsafe {
                    let f: fmi2::types::fmi2InstantiateTYPE = self.symbol("fmi2Instantiate");
                    f(
                        name.as_ptr(),
                        fmi2::FMI2_CO_SIMULATION,
                        token.as_ptr(),
                        c"file:///tmp/resources/".as_ptr(),
                        logging.callbacks(),
                        0,
                        c_int::from(logging_on),
                    )
                }
            }
            Version::Fmi3 => {
                // SAFETY: exact FMI 3 signature; all pointers are valid for the call.
                unsafe {
                    let f: fmi3::types::fmi3InstantiateCoSimulationTYPE =
                        self.symbol("fmi3InstantiateCoSimulation");
                    f(
                        name.as_ptr(),
                        token.as_ptr(),
                        c"/tmp/resources/".as_ptr(),
                        false,
                        logging_on,
                        false,
                        false,
                        std::ptr::null(),
                        0,
                        (&*logging.log as *const Log).cast_mut().cast(),
                        Some(fmi3_logger),
                        None,
                    )
                }
            }
        };
        if handle.is_null() {
            return Err(logging.log);
        }
        Ok(Instance {
            fmu: self,
            handle,
            logging,
        })
    }
}

/// A live instance; freed on drop, and it cannot outlive its FMU.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    handle: *mut c_void,
    logging: Fmi2Logging,
}

/// A status code as returned by the FMU (0 OK ... 4 Fatal).
pub type Status = i32;

macro_rules! call {
    ($self:ident, $name2:literal: $t2:ty, $name3:literal: $t3:ty, |$f:ident| $e2:expr, $e3:expr) => {
        match $self.fmu.version {
            // SAFETY: the type is the standard's function type for this symbol.
            Version::Fmi2 => unsafe {
                let $f: $t2 = $self.fmu.symbol($name2);
                $e2
            },
            // SAFETY: the type is the standard's function type for this symbol.
            Version::Fmi3 => unsafe {
                let $f: $t3 = $self.fmu.symbol($name3);
                $e3
            },
        }
    };
}

impl Instance<'_> {
    /// Every message the instance logged.
    pub fn log(&self) -> &Log {
        &self.logging.log
    }

    /// The raw handle, for tests that call functions directly.
    pub fn handle(&self) -> *mut c_void {
        self.handle
    }

    /// Sets up the experiment and enters initialisation mode.
    pub fn enter_initialization(&self, start: f64, stop: Option<f64>) -> Status {
        let h = self.handle;
        call!(self, "fmi2SetupExperiment": fmi2::types::fmi2SetupExperimentTYPE, "fmi3EnterInitializationMode": fmi3::types::fmi3EnterInitializationModeTYPE,
            |f| {
                let s = f(h, 0, 0.0, start, c_int::from(stop.is_some()), stop.unwrap_or(0.0));
                if s != 0 { return s; }
                let e: fmi2::types::fmi2ComponentOnlyTYPE = self.fmu.symbol("fmi2EnterInitializationMode");
                e(h)
            },
            f(h, false, 0.0, start, stop.is_some(), stop.unwrap_or(0.0)))
    }

    /// Calls a function that takes only the instance, by its name without prefix.
    pub fn simple(&self, name: &str) -> Status {
        let prefix = if self.fmu.version == Version::Fmi2 {
            "fmi2"
        } else {
            "fmi3"
        };
        // SAFETY: every instance-only function has the type `fn(instance) -> status`.
        unsafe {
            let f: fmi2::types::fmi2ComponentOnlyTYPE = self.fmu.symbol(&format!("{prefix}{name}"));
            f(self.handle)
        }
    }

    /// Returns to the state after instantiation.
    pub fn reset(&self) -> Status {
        self.simple("Reset")
    }

    /// Exits initialisation mode.
    pub fn exit_initialization(&self) -> Status {
        self.simple("ExitInitializationMode")
    }

    /// Initialises with the default experiment's start and no stop time.
    pub fn initialize(&self, start: f64) -> Status {
        match self.enter_initialization(start, None) {
            0 => self.exit_initialization(),
            s => s,
        }
    }

    /// One communication step.
    pub fn do_step(&self, t: f64, h: f64) -> Status {
        let handle = self.handle;
        let (mut a, mut b, mut c, mut last) = (false, false, false, 0.0);
        call!(self, "fmi2DoStep": fmi2::types::fmi2DoStepTYPE, "fmi3DoStep": fmi3::types::fmi3DoStepTYPE,
            |f| f(handle, t, h, 1),
            f(handle, t, h, true, &mut a, &mut b, &mut c, &mut last))
    }

    /// Reads Real / Float64 variables.
    pub fn get_reals(&self, vrs: &[u32]) -> Result<Vec<f64>, Status> {
        let mut out = vec![0.0; vrs.len()];
        let h = self.handle;
        let s = call!(self, "fmi2GetReal": fmi2::types::fmi2GetRealTYPE, "fmi3GetFloat64": fmi3::types::fmi3GetTYPE<f64>,
            |f| f(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()),
            f(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()));
        if s == 0 { Ok(out) } else { Err(s) }
    }

    /// Reads one Real / Float64 variable by name.
    pub fn real(&self, name: &str) -> f64 {
        self.get_reals(&[self.fmu.vr(name)])
            .map(|v| v[0])
            .unwrap_or(f64::NAN)
    }

    /// Writes Real / Float64 variables.
    pub fn set_reals(&self, vrs: &[u32], values: &[f64]) -> Status {
        let h = self.handle;
        call!(self, "fmi2SetReal": fmi2::types::fmi2SetRealTYPE, "fmi3SetFloat64": fmi3::types::fmi3SetTYPE<f64>,
            |f| f(h, vrs.as_ptr(), vrs.len(), values.as_ptr()),
            f(h, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()))
    }

    /// Writes one Real / Float64 variable by name.
    pub fn set_real(&self, name: &str, value: f64) -> Status {
        self.set_reals(&[self.fmu.vr(name)], &[value])
    }

    /// Reads Integer / Int32 variables.
    pub fn get_integers(&self, vrs: &[u32]) -> Result<Vec<i32>, Status> {
        let mut out = vec![0; vrs.len()];
        let h = self.handle;
        let s = call!(self, "fmi2GetInteger": fmi2::types::fmi2GetIntegerTYPE, "fmi3GetInt32": fmi3::types::fmi3GetTYPE<i32>,
            |f| f(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()),
            f(h, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()));
        if s == 0 { Ok(out) } else { Err(s) }
    }

    /// Writes Integer / Int32 variables.
    pub fn set_integers(&self, vrs: &[u32], values: &[i32]) -> Status {
        let h = self.handle;
        call!(self, "fmi2SetInteger": fmi2::types::fmi2SetIntegerTYPE, "fmi3SetInt32": fmi3::types::fmi3SetTYPE<i32>,
            |f| f(h, vrs.as_ptr(), vrs.len(), values.as_ptr()),
            f(h, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()))
    }

    /// Writes Boolean variables.
    pub fn set_booleans(&self, vrs: &[u32], values: &[bool]) -> Status {
        let h = self.handle;
        let ints: Vec<c_int> = values.iter().map(|&b| c_int::from(b)).collect();
        call!(self, "fmi2SetBoolean": fmi2::types::fmi2SetBooleanTYPE, "fmi3SetBoolean": fmi3::types::fmi3SetTYPE<bool>,
            |f| f(h, vrs.as_ptr(), vrs.len(), ints.as_ptr()),
            f(h, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()))
    }

    /// Sets debug logging for the named categories (all when empty).
    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> Status {
        let names: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).expect("name"))
            .collect();
        let ptrs: Vec<*const c_char> = names.iter().map(|c| c.as_ptr()).collect();
        let h = self.handle;
        call!(self, "fmi2SetDebugLogging": fmi2::types::fmi2SetDebugLoggingTYPE, "fmi3SetDebugLogging": fmi3::types::fmi3SetDebugLoggingTYPE,
            |f| f(h, c_int::from(on), ptrs.len(), ptrs.as_ptr()),
            f(h, on, ptrs.len(), ptrs.as_ptr()))
    }

    /// Saves the FMU state.
    pub fn get_state(&self) -> Result<State<'_>, Status> {
        let mut state = std::ptr::null_mut();
        let h = self.handle;
        let s = call!(self, "fmi2GetFMUstate": fmi2::types::fmi2GetFMUstateTYPE, "fmi3GetFMUState": fmi3::types::fmi3GetFMUStateTYPE,
            |f| f(h, &mut state), f(h, &mut state));
        if s == 0 {
            Ok(State {
                instance: self,
                ptr: state,
            })
        } else {
            Err(s)
        }
    }

    /// Restores an FMU state.
    pub fn set_state(&self, state: &State<'_>) -> Status {
        let h = self.handle;
        call!(self, "fmi2SetFMUstate": fmi2::types::fmi2SetFMUstateTYPE, "fmi3SetFMUState": fmi3::types::fmi3SetFMUStateTYPE,
            |f| f(h, state.ptr), f(h, state.ptr))
    }

    /// Serialises an FMU state.
    pub fn serialize(&self, state: &State<'_>) -> Result<Vec<u8>, Status> {
        let h = self.handle;
        let mut size = 0usize;
        let s = call!(self, "fmi2SerializedFMUstateSize": fmi2::types::fmi2SerializedFMUstateSizeTYPE, "fmi3SerializedFMUStateSize": fmi3::types::fmi3SerializedFMUStateSizeTYPE,
            |f| f(h, state.ptr, &mut size), f(h, state.ptr, &mut size));
        if s != 0 {
            return Err(s);
        }
        let mut bytes = vec![0u8; size];
        let s = call!(self, "fmi2SerializeFMUstate": fmi2::types::fmi2SerializeFMUstateTYPE, "fmi3SerializeFMUState": fmi3::types::fmi3SerializeFMUStateTYPE,
            |f| f(h, state.ptr, bytes.as_mut_ptr().cast(), size), f(h, state.ptr, bytes.as_mut_ptr(), size));
        if s == 0 { Ok(bytes) } else { Err(s) }
    }

    /// Rebuilds an FMU state from bytes.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<State<'_>, Status> {
        let h = self.handle;
        let mut state = std::ptr::null_mut();
        let s = call!(self, "fmi2DeSerializeFMUstate": fmi2::types::fmi2DeSerializeFMUstateTYPE, "fmi3DeserializeFMUState": fmi3::types::fmi3DeserializeFMUStateTYPE,
            |f| f(h, bytes.as_ptr().cast(), bytes.len(), &mut state), f(h, bytes.as_ptr(), bytes.len(), &mut state));
        if s == 0 {
            Ok(State {
                instance: self,
                ptr: state,
            })
        } else {
            Err(s)
        }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        let h = self.handle;
        call!(self, "fmi2FreeInstance": fmi2::types::fmi2FreeInstanceTYPE, "fmi3FreeInstance": fmi3::types::fmi3FreeInstanceTYPE,
            |f| f(h), f(h));
    }
}

/// A saved FMU state, freed on drop.
pub struct State<'a> {
    instance: &'a Instance<'a>,
    ptr: *mut c_void,
}

impl Drop for State<'_> {
    fn drop(&mut self) {
        let i = self.instance;
        let h = i.handle;
        let mut p = self.ptr;
        call!(i, "fmi2FreeFMUstate": fmi2::types::fmi2FreeFMUstateTYPE, "fmi3FreeFMUState": fmi3::types::fmi3FreeFMUStateTYPE,
            |f| f(h, &mut p), f(h, &mut p));
    }
}

/// A run's results: time and the recorded variables per communication point.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Column names: `time`, then the variables.
    pub names: Vec<String>,
    /// Rows of values.
    pub rows: Vec<Vec<f64>>,
}

impl Run {
    /// The CSV text, time first, as FMPy writes results.
    pub fn to_csv(&self) -> String {
        let mut s = self
            .names
            .iter()
            .map(|n| format!("\"{n}\""))
            .collect::<Vec<_>>()
            .join(",");
        s.push('\n');
        for row in &self.rows {
            s.push_str(
                &row.iter()
                    .map(|x| format!("{x:?}"))
                    .collect::<Vec<_>>()
                    .join(","),
            );
            s.push('\n');
        }
        s
    }

    /// A column by name.
    pub fn column(&self, name: &str) -> Vec<f64> {
        let i = self
            .names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[i]).collect()
    }
}

/// Input as a function of time: the values to set before the step that starts at `t`.
pub type Inputs<'a> = &'a dyn Fn(f64) -> Vec<(String, f64)>;

/// Runs an instance from `start` to `stop` with communication step `h` (points `start + n h`,
/// the last step shortened), recording `outputs` at every point.
pub fn simulate(
    inst: &Instance<'_>,
    start: f64,
    stop: f64,
    h: f64,
    inputs: Inputs<'_>,
    outputs: &[&str],
) -> Result<Run, String> {
    let vrs: Vec<u32> = outputs.iter().map(|n| inst.fmu.vr(n)).collect();
    let apply = |t: f64| -> Result<(), String> {
        for (name, v) in inputs(t) {
            if inst.set_real(&name, v) != 0 {
                return Err(format!(
                    "set {name} = {v} at t = {t} failed: {:?}",
                    inst.log().entries().last()
                ));
            }
        }
        Ok(())
    };
    if inst.enter_initialization(start, Some(stop)) != 0 {
        return Err(format!(
            "enter initialization failed: {:?}",
            inst.log().entries()
        ));
    }
    apply(start)?;
    if inst.exit_initialization() != 0 {
        return Err(format!(
            "exit initialization failed: {:?}",
            inst.log().entries()
        ));
    }
    let mut names = vec!["time".to_owned()];
    names.extend(outputs.iter().map(|s| (*s).to_owned()));
    let record = |t: f64| -> Result<Vec<f64>, String> {
        let mut row = vec![t];
        row.extend(
            inst.get_reals(&vrs)
                .map_err(|s| format!("get failed with {s}"))?,
        );
        Ok(row)
    };
    let mut rows = vec![record(start)?];
    let n = ((stop - start) / h - 1e-9).ceil() as u64;
    for k in 0..n {
        let t = start + k as f64 * h;
        let next = (start + (k + 1) as f64 * h).min(stop);
        apply(t)?;
        if inst.do_step(t, next - t) != 0 {
            return Err(format!(
                "doStep at t = {t} failed: {:?}",
                inst.log().entries()
            ));
        }
        rows.push(record(next)?);
    }
    Ok(Run { names, rows })
}

/// Every function of the FMI 2.0 API (an FMU must export them all).
pub const FMI2_FUNCTIONS: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Every function of the FMI 3.0 API (an FMU must export them all).
pub const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];
