//! The C test FMUs of `fmu_host::fixtures`, driven directly through their C API with
//! libloading (the host in `fmu_host` is specialised to this project's own models): Counter
//! (FMI 2.0) counts, toggles, echoes, discards and terminates; Integrator (FMI 3.0) integrates,
//! stops, fails and warns; both keep to their state machines. Then the malformed archives are
//! checked to be broken in exactly the one way they claim.

use airmotor_fmu::fmi::fmi2::fmi2CallbackFunctions;
use airmotor_fmu::fmi::fmi3::fmi3LogMessageCallback;
use fmu_host::fixtures::{self, Malformed, counter, integrator};
use fmu_host::{FMI2_FUNCTIONS, FMI3_FUNCTIONS, Fmi2Logging, Log, LogEntry, copy, fmi3_logger};
use libloading::Library;
use std::collections::BTreeMap;
use std::ffi::{CString, c_char, c_int, c_void};
use std::io::Read;
use std::path::Path;
use std::ptr::{null, null_mut};

// ---------------------------------------------------------------- loading and logging

/// A C test FMU unpacked into a temporary folder, its binary loaded.
struct Loaded {
    library: Library,
    _dir: tempfile::TempDir,
}

fn extract(fmu: &Path) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = std::fs::File::open(fmu).expect("fmu");
    zip::ZipArchive::new(file)
        .expect("zip")
        .extract(dir.path())
        .expect("extract");
    dir
}

fn load_from(fmu: &Path, binary: &str) -> Loaded {
    let dir = extract(fmu);
    let so = dir.path().join(binary);
    // SAFETY: one of our C test libraries, whose loading runs no initialiser.
    let library = unsafe { Library::new(&so) }.unwrap_or_else(|e| panic!("{}: {e}", so.display()));
    Loaded { library, _dir: dir }
}

fn load(name: &str) -> Loaded {
    let binary = match name {
        "Counter" => "binaries/linux64/Counter.so",
        _ => "binaries/x86_64-linux/Integrator.so",
    };
    load_from(&fixtures::c_fmu(name), binary)
}

impl Loaded {
    fn has(&self, name: &str) -> bool {
        // SAFETY: only the address is looked up.
        unsafe { self.library.get::<*const c_void>(name.as_bytes()) }.is_ok()
    }

    /// A function of the binary.
    ///
    /// # Safety
    /// `T` must be the function's exact type.
    unsafe fn sym<T: Copy>(&self, name: &str) -> T {
        // SAFETY: guaranteed by the caller.
        *unsafe { self.library.get::<T>(name.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {e}"))
    }
}

// ---------------------------------------------------------------- FMI 2.0 (Counter)

type Instantiate2 = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const fmi2CallbackFunctions,
    c_int,
    c_int,
) -> *mut c_void;
type Only2 = unsafe extern "C" fn(*mut c_void) -> c_int;
type Get2<T> = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut T) -> c_int;
type Set2<T> = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const T) -> c_int;
type Status2<T> = unsafe extern "C" fn(*mut c_void, c_int, *mut T) -> c_int;

const FMI2_CO_SIMULATION: c_int = 1;
const FMI2_DO_STEP_STATUS: c_int = 0;
const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
const FMI2_TERMINATED: c_int = 3;
const OK: i32 = 0;
const WARNING: i32 = 1;
const DISCARD: i32 = 2;
const ERROR: i32 = 3;

/// A Counter instance with a recording logger; freed on drop.
struct Counter<'a> {
    fmu: &'a Loaded,
    handle: *mut c_void,
    logging: Fmi2Logging,
}

impl<'a> Counter<'a> {
    fn try_new(
        fmu: &'a Loaded,
        guid: &str,
        fmu_type: c_int,
        logging: bool,
    ) -> Result<Counter<'a>, Vec<LogEntry>> {
        let logging_cb = Fmi2Logging::new();
        let guid = CString::new(guid).expect("guid");
        // SAFETY: the standard's signature; every pointer is valid for the call.
        let handle = unsafe {
            let f: Instantiate2 = fmu.sym("fmi2Instantiate");
            f(
                c"counter1".as_ptr(),
                fmu_type,
                guid.as_ptr(),
                c"file:///tmp/resources".as_ptr(),
                logging_cb.callbacks(),
                0,
                c_int::from(logging),
            )
        };
        if handle.is_null() {
            return Err(logging_cb.log.take());
        }
        Ok(Counter {
            fmu,
            handle,
            logging: logging_cb,
        })
    }

    fn new(fmu: &'a Loaded, logging: bool) -> Counter<'a> {
        Counter::try_new(fmu, counter::GUID, FMI2_CO_SIMULATION, logging)
            .unwrap_or_else(|log| panic!("fmi2Instantiate failed: {log:?}"))
    }

    fn only(&self, name: &str) -> i32 {
        // SAFETY: `name` takes only the instance.
        unsafe { self.fmu.sym::<Only2>(name)(self.handle) }
    }

    fn setup(&self, start: f64, stop: Option<f64>) -> i32 {
        type F = unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int;
        // SAFETY: the standard's signature.
        unsafe {
            self.fmu.sym::<F>("fmi2SetupExperiment")(
                self.handle,
                0,
                0.0,
                start,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    /// Setup, enter and exit initialisation: the exit's status.
    fn initialize(&self) -> i32 {
        assert_eq!(self.setup(0.0, None), OK);
        assert_eq!(self.only("fmi2EnterInitializationMode"), OK);
        self.only("fmi2ExitInitializationMode")
    }

    fn do_step(&self, t: f64, h: f64) -> i32 {
        type F = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;
        // SAFETY: the standard's signature.
        unsafe { self.fmu.sym::<F>("fmi2DoStep")(self.handle, t, h, 1) }
    }

    fn get<T: Copy + Default>(&self, function: &str, vr: u32) -> Result<T, i32> {
        let mut value = T::default();
        // SAFETY: `function` is the getter for `T`; one value reference, one value.
        let status = unsafe { self.fmu.sym::<Get2<T>>(function)(self.handle, &vr, 1, &mut value) };
        if status == OK { Ok(value) } else { Err(status) }
    }

    fn set<T: Copy>(&self, function: &str, vr: u32, value: T) -> i32 {
        // SAFETY: `function` is the setter for `T`; one value reference, one value.
        unsafe { self.fmu.sym::<Set2<T>>(function)(self.handle, &vr, 1, &value) }
    }

    fn integer(&self, vr: u32) -> i32 {
        self.get::<c_int>("fmi2GetInteger", vr)
            .expect("fmi2GetInteger")
    }

    fn boolean(&self, vr: u32) -> bool {
        self.get::<c_int>("fmi2GetBoolean", vr)
            .expect("fmi2GetBoolean")
            != 0
    }

    fn real(&self, vr: u32) -> f64 {
        self.get::<f64>("fmi2GetReal", vr).expect("fmi2GetReal")
    }

    fn string(&self, vr: u32) -> String {
        let p = self
            .get::<usize>("fmi2GetString", vr)
            .expect("fmi2GetString") as *const c_char;
        // SAFETY: the FMU returns a NUL-terminated string valid until its next call.
        unsafe { copy(p) }
    }

    fn set_string(&self, vr: u32, value: &str) -> i32 {
        let value = CString::new(value).expect("string");
        self.set::<*const c_char>("fmi2SetString", vr, value.as_ptr())
    }

    fn status<T: Copy + Default>(&self, function: &str, kind: c_int) -> Result<T, i32> {
        let mut value = T::default();
        // SAFETY: `function` is the status getter for `T`.
        let status = unsafe { self.fmu.sym::<Status2<T>>(function)(self.handle, kind, &mut value) };
        if status == OK { Ok(value) } else { Err(status) }
    }

    fn last_successful_time(&self) -> f64 {
        self.status::<f64>("fmi2GetRealStatus", FMI2_LAST_SUCCESSFUL_TIME)
            .expect("fmi2GetRealStatus")
    }

    fn terminated(&self) -> bool {
        self.status::<c_int>("fmi2GetBooleanStatus", FMI2_TERMINATED)
            .expect("fmi2GetBooleanStatus")
            != 0
    }

    fn set_debug_logging(&self, on: bool, categories: &[&str]) -> i32 {
        type F = unsafe extern "C" fn(*mut c_void, c_int, usize, *const *const c_char) -> c_int;
        let names: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).expect("c"))
            .collect();
        let pointers: Vec<*const c_char> = names.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: the standard's signature; `pointers` holds `len` strings.
        unsafe {
            self.fmu.sym::<F>("fmi2SetDebugLogging")(
                self.handle,
                c_int::from(on),
                pointers.len(),
                pointers.as_ptr(),
            )
        }
    }

    /// The last error message logged.
    fn last_error(&self) -> String {
        let log = self.logging.log.take();
        let error = log.iter().rev().find(|m| m.status >= ERROR);
        error.map(|m| m.message.clone()).unwrap_or_default()
    }
}

impl Drop for Counter<'_> {
    fn drop(&mut self) {
        type F = unsafe extern "C" fn(*mut c_void);
        // SAFETY: the standard's signature; the handle is freed once.
        unsafe { self.fmu.sym::<F>("fmi2FreeInstance")(self.handle) }
    }
}

#[test]
fn counter_counts_toggles_and_echoes() {
    let fmu = load("Counter");
    let c = Counter::new(&fmu, true);
    assert_eq!(c.set_string(counter::LABEL, "tick"), OK);
    assert_eq!(c.initialize(), OK);
    assert_eq!(c.integer(counter::COUNTER), 0);
    assert!(!c.boolean(counter::FLAG));
    assert_eq!(c.string(counter::ECHO), "tick:0");
    assert_eq!(c.string(counter::LABEL), "tick");
    assert_eq!(c.real(counter::PERIOD), 0.1);
    let mut t = 0.0;
    for k in 1..=5 {
        assert_eq!(c.do_step(t, 0.1), OK);
        t += 0.1;
        assert_eq!(c.integer(counter::COUNTER), k);
        assert_eq!(c.boolean(counter::FLAG), k % 2 == 1);
        assert_eq!(c.string(counter::ECHO), format!("tick:{k}"));
        assert_eq!(c.real(counter::X), t);
    }
    // A longer step makes every increment due in it.
    assert_eq!(c.do_step(t, 0.3), OK);
    assert_eq!(c.integer(counter::COUNTER), 8);
    assert_eq!(c.string(counter::ECHO), "tick:8");
    let log = c.logging.log.take();
    assert_eq!(log.len(), 8, "{log:?}");
    for m in &log {
        assert_eq!(
            (m.status, m.category.as_str(), m.format.as_str()),
            (OK, "logEvents", "%s")
        );
    }
    assert_eq!(log[2].message, "counter = 3 at t = 0.3");
}

#[test]
fn counter_holds_while_disabled() {
    let fmu = load("Counter");
    let c = Counter::new(&fmu, false);
    assert_eq!(c.initialize(), OK);
    let mut t = 0.0;
    let mut step = |c: &Counter<'_>| {
        assert_eq!(c.do_step(t, 0.1), OK);
        t += 0.1;
        c.integer(counter::COUNTER)
    };
    assert_eq!([step(&c), step(&c)], [1, 2]);
    assert_eq!(c.set::<c_int>("fmi2SetBoolean", counter::ENABLED, 0), OK);
    assert!(!c.boolean(counter::ENABLED));
    assert_eq!([step(&c), step(&c), step(&c)], [2, 2, 2]);
    assert!(!c.boolean(counter::FLAG));
    assert_eq!(c.set::<c_int>("fmi2SetBoolean", counter::ENABLED, 1), OK);
    assert_eq!(step(&c), 3);
    assert!(c.boolean(counter::FLAG));
}

#[test]
fn counter_terminate_at_discards_and_terminates() {
    let fmu = load("Counter");
    let c = Counter::new(&fmu, true);
    assert_eq!(c.set::<f64>("fmi2SetReal", counter::TERMINATE_AT, 0.35), OK);
    assert_eq!(c.initialize(), OK);
    let mut t = 0.0;
    for _ in 0..3 {
        assert_eq!(c.do_step(t, 0.1), OK);
        t += 0.1;
    }
    assert!(!c.terminated());
    assert_eq!(c.do_step(t, 0.1), DISCARD);
    assert!(c.terminated());
    assert_eq!(c.last_successful_time(), 0.35);
    assert_eq!(c.real(counter::X), 0.35);
    assert_eq!(c.integer(counter::COUNTER), 3);
    assert_eq!(
        c.status::<c_int>("fmi2GetStatus", FMI2_DO_STEP_STATUS),
        Ok(DISCARD)
    );
    let discard = c
        .logging
        .log
        .take()
        .into_iter()
        .find(|m| m.status == DISCARD);
    assert!(
        discard.is_some_and(|m| m.category == "logStatusDiscard" && m.message.contains("terminate_at"))
    );
    // stepFailed: no more steps, but termination.
    assert_eq!(c.do_step(0.35, 0.1), ERROR);
    assert!(c.last_error().contains("stepFailed"));
    assert_eq!(c.only("fmi2Terminate"), OK);
    assert_eq!(c.integer(counter::COUNTER), 3);
}

#[test]
fn counter_discard_at_discards_once_and_continues() {
    let fmu = load("Counter");
    let c = Counter::new(&fmu, false);
    assert_eq!(c.set::<f64>("fmi2SetReal", counter::DISCARD_AT, 0.25), OK);
    assert_eq!(c.initialize(), OK);
    assert_eq!(c.do_step(0.0, 0.1), OK);
    assert_eq!(c.do_step(0.1, 0.1), OK);
    assert_eq!(c.do_step(0.1 + 0.1, 0.1), DISCARD);
    assert!(!c.terminated());
    assert_eq!(c.last_successful_time(), 0.25);
    assert_eq!(c.real(counter::X), 0.25);
    assert_eq!(c.integer(counter::COUNTER), 2);
    // The next step must start where the FMU stopped.
    assert_eq!(c.do_step(0.1 + 0.1 + 0.1, 0.1), ERROR);
    assert!(c.last_error().contains("currentCommunicationPoint"));
    assert_eq!(c.do_step(0.25, 0.05), OK);
    assert_eq!(c.integer(counter::COUNTER), 3);
    let t = 0.25 + 0.05;
    assert_eq!(c.do_step(t, 0.1), OK);
    assert_eq!(c.integer(counter::COUNTER), 4);
    assert_eq!(c.do_step(t + 0.1, 0.1), OK, "the discard happens once");
    assert_eq!(c.only("fmi2Terminate"), OK);
}

#[test]
fn counter_keeps_to_its_state_machine() {
    let fmu = load("Counter");
    let refused = Counter::try_new(&fmu, "{wrong}", FMI2_CO_SIMULATION, false).err();
    let log = refused.expect("a wrong GUID is refused");
    assert!(
        log.iter()
            .any(|m| m.status == ERROR && m.message.contains("GUID")),
        "{log:?}"
    );
    let refused = Counter::try_new(&fmu, counter::GUID, 0, false).err();
    assert!(
        refused.expect("Model Exchange is refused")[0]
            .message
            .contains("co-simulation")
    );

    let c = Counter::new(&fmu, false);
    assert_eq!(
        c.get::<c_int>("fmi2GetInteger", counter::COUNTER),
        Err(ERROR)
    );
    assert!(
        c.last_error().contains("instantiated"),
        "errors are logged with logging off"
    );
    assert_eq!(c.do_step(0.0, 0.1), ERROR);
    assert_eq!(c.only("fmi2ExitInitializationMode"), ERROR);
    assert_eq!(c.set::<f64>("fmi2SetReal", counter::PERIOD, 0.0), ERROR);
    assert!(c.last_error().contains("period must be > 0"));
    assert_eq!(c.set::<f64>("fmi2SetReal", counter::X, 1.0), ERROR);
    assert_eq!(c.set::<f64>("fmi2SetReal", 99, 1.0), ERROR);
    assert_eq!(c.set::<c_int>("fmi2SetInteger", counter::COUNTER, 1), ERROR);
    assert_eq!(c.setup(0.0, Some(1.0)), OK);
    assert_eq!(c.only("fmi2EnterInitializationMode"), OK);
    assert_eq!(c.setup(0.0, Some(1.0)), ERROR);
    assert_eq!(c.string(counter::ECHO), "counter:0");
    assert_eq!(c.only("fmi2ExitInitializationMode"), OK);
    assert_eq!(c.only("fmi2ExitInitializationMode"), ERROR);
    assert_eq!(c.set::<f64>("fmi2SetReal", counter::PERIOD, 0.2), ERROR);
    assert!(c.last_error().contains("fixed parameter"));
    assert_eq!(c.set_string(counter::LABEL, "late"), ERROR);
    assert_eq!(c.set::<c_int>("fmi2SetBoolean", counter::ENABLED, 1), OK);
    assert_eq!(c.do_step(0.0, 0.0), ERROR);
    assert_eq!(c.do_step(0.5, 0.1), ERROR);
    assert_eq!(c.do_step(0.0, 1.5), ERROR);
    assert!(c.last_error().contains("stop time"));

    assert_eq!(c.only("fmi2Reset"), OK);
    assert_eq!(
        c.get::<c_int>("fmi2GetInteger", counter::COUNTER),
        Err(ERROR)
    );
    assert_eq!(c.set::<f64>("fmi2SetReal", counter::PERIOD, 0.2), OK);
    assert_eq!(c.initialize(), OK);
    assert_eq!(c.do_step(0.0, 0.2), OK);
    assert_eq!(c.integer(counter::COUNTER), 1);
    assert_eq!(c.only("fmi2Terminate"), OK);
    assert_eq!(c.do_step(0.2, 0.2), ERROR);
    assert_eq!(c.only("fmi2Terminate"), ERROR);
    assert_eq!(c.integer(counter::COUNTER), 1);
}

#[test]
fn counter_logging_follows_set_debug_logging() {
    let fmu = load("Counter");
    let c = Counter::new(&fmu, true);
    assert_eq!(c.set::<f64>("fmi2SetReal", counter::PERIOD, 0.005), OK);
    assert_eq!(c.initialize(), WARNING);
    let log = c.logging.log.take();
    assert_eq!(log.len(), 1);
    assert_eq!(
        (log[0].status, log[0].category.as_str()),
        (WARNING, "logStatusWarning")
    );
    assert!(log[0].message.contains("period"));

    let c = Counter::new(&fmu, false);
    assert_eq!(c.initialize(), OK);
    assert_eq!(c.do_step(0.0, 0.1), OK);
    assert!(c.logging.log.take().is_empty());
    assert_eq!(c.set_debug_logging(true, &["logEvents"]), OK);
    assert_eq!(c.do_step(0.1, 0.1), OK);
    let log = c.logging.log.take();
    assert_eq!(log.len(), 1);
    assert_eq!(log[0].message, "counter = 2 at t = 0.2");
    assert_eq!(c.set_debug_logging(false, &[]), OK);
    assert_eq!(c.do_step(0.1 + 0.1, 0.1), OK);
    assert!(c.logging.log.take().is_empty());
    assert_eq!(c.set_debug_logging(true, &["logNothing"]), ERROR);
    assert!(c.last_error().contains("logNothing"));
    assert_eq!(c.set_debug_logging(true, &["logAll"]), OK);
    assert_eq!(c.do_step(0.1 + 0.1 + 0.1, 0.1), OK);
    assert_eq!(c.logging.log.take().len(), 1);
}

#[test]
fn counter_exports_the_whole_api_and_refuses_what_it_lacks() {
    let fmu = load("Counter");
    for name in FMI2_FUNCTIONS {
        assert!(fmu.has(name), "{name} missing");
    }
    // SAFETY: fmi2GetVersion / fmi2GetTypesPlatform return static strings.
    unsafe {
        type F = unsafe extern "C" fn() -> *const c_char;
        assert_eq!(copy(fmu.sym::<F>("fmi2GetVersion")()), "2.0");
        assert_eq!(copy(fmu.sym::<F>("fmi2GetTypesPlatform")()), "default");
    }
    let c = Counter::new(&fmu, false);
    assert_eq!(c.initialize(), OK);
    for name in [
        "fmi2EnterEventMode",
        "fmi2EnterContinuousTimeMode",
        "fmi2CancelStep",
    ] {
        assert_eq!(c.only(name), ERROR, "{name}");
        assert!(c.last_error().starts_with(name), "{name} logs why");
    }
    let mut state: *mut c_void = null_mut();
    type GetState = unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int;
    // SAFETY: the standard's signature.
    let status = unsafe { fmu.sym::<GetState>("fmi2GetFMUstate")(c.handle, &mut state) };
    assert_eq!(status, ERROR);
    assert!(c.last_error().contains("canGetAndSetFMUstate"));
    assert_eq!(c.status::<usize>("fmi2GetStringStatus", 1), Err(ERROR));
    assert_eq!(c.status::<c_int>("fmi2GetIntegerStatus", 0), Err(ERROR));
    assert_eq!(
        c.status::<f64>("fmi2GetRealStatus", FMI2_TERMINATED),
        Err(ERROR)
    );
}

// ---------------------------------------------------------------- FMI 3.0 (Integrator)

type IntermediateUpdate3 =
    unsafe extern "C" fn(*mut c_void, f64, bool, bool, bool, bool, *mut bool, *mut f64);
type InstantiateCs3 = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    bool,
    bool,
    bool,
    bool,
    *const u32,
    usize,
    *mut c_void,
    fmi3LogMessageCallback,
    Option<IntermediateUpdate3>,
) -> *mut c_void;
type Only3 = unsafe extern "C" fn(*mut c_void) -> c_int;
type Get3<T> = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut T, usize) -> c_int;
type Set3<T> = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const T, usize) -> c_int;
type DoStep3 = unsafe extern "C" fn(
    *mut c_void,
    f64,
    f64,
    bool,
    *mut bool,
    *mut bool,
    *mut bool,
    *mut f64,
) -> c_int;

/// What fmi3DoStep returned.
#[derive(Debug, PartialEq)]
struct Step {
    status: i32,
    terminate: bool,
    last_successful_time: f64,
}

/// An Integrator instance with a recording logger; freed on drop.
struct Integrator<'a> {
    fmu: &'a Loaded,
    handle: *mut c_void,
    log: Box<Log>,
}

impl<'a> Integrator<'a> {
    fn try_new(
        fmu: &'a Loaded,
        token: &str,
        logging: bool,
        event_mode: bool,
    ) -> Result<Integrator<'a>, Vec<LogEntry>> {
        let log = Box::new(Log::default());
        let token = CString::new(token).expect("token");
        // SAFETY: the standard's signature; every pointer is valid for the call.
        let handle = unsafe {
            fmu.sym::<InstantiateCs3>("fmi3InstantiateCoSimulation")(
                c"integrator1".as_ptr(),
                token.as_ptr(),
                c"/tmp/resources/".as_ptr(),
                false,
                logging,
                event_mode,
                false,
                null(),
                0,
                (&*log as *const Log).cast_mut().cast(),
                Some(fmi3_logger),
                None,
            )
        };
        if handle.is_null() {
            return Err(log.take());
        }
        Ok(Integrator { fmu, handle, log })
    }

    fn new(fmu: &'a Loaded, logging: bool) -> Integrator<'a> {
        Integrator::try_new(fmu, integrator::TOKEN, logging, false)
            .unwrap_or_else(|log| panic!("fmi3InstantiateCoSimulation failed: {log:?}"))
    }

    fn only(&self, name: &str) -> i32 {
        // SAFETY: `name` takes only the instance.
        unsafe { self.fmu.sym::<Only3>(name)(self.handle) }
    }

    fn enter_initialization(&self, start: f64, stop: Option<f64>) -> i32 {
        type F = unsafe extern "C" fn(*mut c_void, bool, f64, f64, bool, f64) -> c_int;
        // SAFETY: the standard's signature.
        unsafe {
            self.fmu.sym::<F>("fmi3EnterInitializationMode")(
                self.handle,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }

    fn initialize(&self) -> i32 {
        assert_eq!(self.enter_initialization(0.0, None), OK);
        self.only("fmi3ExitInitializationMode")
    }

    fn do_step(&self, t: f64, h: f64) -> Step {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: the standard's signature; the outputs are valid for the call.
        let status = unsafe {
            self.fmu.sym::<DoStep3>("fmi3DoStep")(
                self.handle,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        assert!(!event && !early, "no event handling, no early return");
        Step {
            status,
            terminate,
            last_successful_time: last,
        }
    }

    fn get<T: Copy + Default>(&self, function: &str, vr: u32) -> Result<T, i32> {
        let mut value = T::default();
        // SAFETY: `function` is the getter for `T`; one value reference, one value.
        let status =
            unsafe { self.fmu.sym::<Get3<T>>(function)(self.handle, &vr, 1, &mut value, 1) };
        if status == OK { Ok(value) } else { Err(status) }
    }

    fn set<T: Copy>(&self, function: &str, vr: u32, value: T) -> i32 {
        // SAFETY: `function` is the setter for `T`; one value reference, one value.
        unsafe { self.fmu.sym::<Set3<T>>(function)(self.handle, &vr, 1, &value, 1) }
    }

    fn float(&self, vr: u32) -> f64 {
        self.get::<f64>("fmi3GetFloat64", vr)
            .expect("fmi3GetFloat64")
    }

    fn int(&self, vr: u32) -> i32 {
        self.get::<i32>("fmi3GetInt32", vr).expect("fmi3GetInt32")
    }

    fn boolean(&self, vr: u32) -> bool {
        self.get::<bool>("fmi3GetBoolean", vr)
            .expect("fmi3GetBoolean")
    }

    fn string(&self, vr: u32) -> String {
        let p = self
            .get::<usize>("fmi3GetString", vr)
            .expect("fmi3GetString") as *const c_char;
        // SAFETY: the FMU returns a NUL-terminated string valid until its next call.
        unsafe { copy(p) }
    }

    fn last_error(&self) -> String {
        let log = self.log.take();
        let error = log.iter().rev().find(|m| m.status >= ERROR);
        error.map(|m| m.message.clone()).unwrap_or_default()
    }
}

impl Drop for Integrator<'_> {
    fn drop(&mut self) {
        type F = unsafe extern "C" fn(*mut c_void);
        // SAFETY: the standard's signature; the handle is freed once.
        unsafe { self.fmu.sym::<F>("fmi3FreeInstance")(self.handle) }
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[test]
fn integrator_integrates_with_its_internal_step() {
    let fmu = load("Integrator");
    let c = Integrator::new(&fmu, true);
    assert_eq!(c.set::<i32>("fmi3SetInt32", integrator::K, 5), OK);
    assert_eq!(c.initialize(), OK);
    assert_eq!(c.int(integrator::K), 5);
    assert_eq!(c.float(integrator::U), 1.0);
    assert_eq!(c.float(integrator::H), 0.001);
    assert_eq!(c.string(integrator::NAME), "int");
    assert_eq!((c.float(integrator::Y), c.int(integrator::N)), (0.0, 0));
    assert!(!c.boolean(integrator::POSITIVE));
    let mut t = 0.0;
    for _ in 0..10 {
        let step = c.do_step(t, 0.01);
        t += 0.01;
        assert_eq!((step.status, step.terminate), (OK, false));
        assert_eq!(step.last_successful_time, t);
    }
    assert!(close(c.float(integrator::Y), 0.1));
    assert_eq!(c.int(integrator::N), 100);
    assert!(c.boolean(integrator::POSITIVE));
    assert_eq!(c.float(integrator::TIME), t);
    // The input can change between steps.
    assert_eq!(c.set::<f64>("fmi3SetFloat64", integrator::U, -3.0), OK);
    for _ in 0..10 {
        assert_eq!(c.do_step(t, 0.01).status, OK);
        t += 0.01;
    }
    assert!(close(c.float(integrator::Y), -0.2));
    assert_eq!(c.int(integrator::N), 200);
    assert!(!c.boolean(integrator::POSITIVE));
    assert!(c.log.take().is_empty(), "nothing to report");
    assert_eq!(c.only("fmi3Terminate"), OK);

    // A step that is not a multiple of h ends with a shortened internal step.
    let c = Integrator::new(&fmu, false);
    assert_eq!(c.set::<f64>("fmi3SetFloat64", integrator::H, 0.003), OK);
    let name = CString::new("abc").expect("name");
    assert_eq!(
        c.set::<*const c_char>("fmi3SetString", integrator::NAME, name.as_ptr()),
        OK
    );
    assert_eq!(c.initialize(), OK);
    assert_eq!(c.do_step(0.0, 0.01).status, OK);
    assert_eq!(c.int(integrator::N), 4);
    assert!(close(c.float(integrator::Y), 0.01));
    assert_eq!(c.string(integrator::NAME), "abc");
}

#[test]
fn integrator_stop_at_requests_termination() {
    let fmu = load("Integrator");
    let c = Integrator::new(&fmu, true);
    assert_eq!(
        c.set::<f64>("fmi3SetFloat64", integrator::STOP_AT, 0.05),
        OK
    );
    assert_eq!(c.initialize(), OK);
    let step = c.do_step(0.0, 0.02);
    assert_eq!((step.status, step.terminate), (OK, false));
    let step = c.do_step(0.02, 0.02);
    assert_eq!((step.status, step.terminate), (OK, false));
    let step = c.do_step(0.04, 0.02);
    assert_eq!((step.status, step.terminate), (OK, true));
    assert!(close(step.last_successful_time, 0.05));
    assert!(close(c.float(integrator::Y), 0.05));
    assert!(close(c.float(integrator::TIME), 0.05));
    assert_eq!(c.int(integrator::N), 50);
    let log = c.log.take();
    assert_eq!(log.len(), 1);
    assert_eq!((log[0].status, log[0].category.as_str()), (OK, "logEvents"));
    assert!(log[0].message.contains("stop_at"));
    assert_eq!(c.do_step(0.05, 0.02).status, ERROR);
    assert!(c.last_error().contains("fmi3Terminate"));
    assert_eq!(c.only("fmi3Terminate"), OK);
    assert!(close(c.float(integrator::Y), 0.05));
}

#[test]
fn integrator_fail_at_returns_an_error() {
    let fmu = load("Integrator");
    let c = Integrator::new(&fmu, false);
    assert_eq!(
        c.set::<f64>("fmi3SetFloat64", integrator::FAIL_AT, 0.03),
        OK
    );
    assert_eq!(c.initialize(), OK);
    assert_eq!(c.do_step(0.0, 0.02).status, OK);
    let step = c.do_step(0.02, 0.02);
    assert_eq!((step.status, step.terminate), (ERROR, false));
    assert!(close(step.last_successful_time, 0.03));
    let log = c.log.take();
    assert_eq!(log.len(), 1, "errors are logged even with logging off");
    assert_eq!(
        (log[0].status, log[0].category.as_str()),
        (ERROR, "logStatusError")
    );
    assert!(
        log[0].message.contains("fail_at = 0.03"),
        "{}",
        log[0].message
    );
    // The error state: values can be read, nothing else but reset and free.
    assert!(close(c.float(integrator::Y), 0.03));
    assert_eq!(c.do_step(0.03, 0.01).status, ERROR);
    assert_eq!(c.only("fmi3Terminate"), ERROR);
    assert_eq!(c.only("fmi3Reset"), OK);
    assert_eq!(c.initialize(), OK);
    assert_eq!(c.float(integrator::Y), 0.0);
    assert_eq!(c.float(integrator::FAIL_AT), 1e9);
    assert_eq!(c.do_step(0.0, 0.05).status, OK);
}

#[test]
fn integrator_warn_warns_at_every_step() {
    let fmu = load("Integrator");
    let c = Integrator::new(&fmu, true);
    assert_eq!(c.set::<bool>("fmi3SetBoolean", integrator::WARN, true), OK);
    assert_eq!(c.initialize(), OK);
    assert!(c.boolean(integrator::WARN));
    for k in 0..3 {
        assert_eq!(c.do_step(f64::from(k) * 0.5, 0.5).status, WARNING);
    }
    let log = c.log.take();
    assert_eq!(log.len(), 3);
    for m in &log {
        assert_eq!(
            (m.status, m.category.as_str()),
            (WARNING, "logStatusWarning")
        );
    }
    // warn is tunable.
    assert_eq!(c.set::<bool>("fmi3SetBoolean", integrator::WARN, false), OK);
    assert_eq!(c.do_step(1.5, 0.5).status, OK);
    assert!(close(c.float(integrator::Y), 2.0));
}

#[test]
fn integrator_keeps_to_its_state_machine() {
    let fmu = load("Integrator");
    let log = Integrator::try_new(&fmu, "{wrong}", false, false)
        .err()
        .expect("a wrong token is refused");
    assert!(log[0].message.contains("instantiationToken"), "{log:?}");
    let log = Integrator::try_new(&fmu, integrator::TOKEN, false, true)
        .err()
        .expect("event mode is refused");
    assert!(log[0].message.contains("eventModeUsed"), "{log:?}");

    let c = Integrator::new(&fmu, false);
    assert_eq!(c.get::<f64>("fmi3GetFloat64", integrator::Y), Err(ERROR));
    assert!(c.last_error().contains("Instantiated"));
    assert_eq!(c.do_step(0.0, 0.1).status, ERROR);
    assert_eq!(c.only("fmi3ExitInitializationMode"), ERROR);
    assert_eq!(c.set::<f64>("fmi3SetFloat64", integrator::H, -1.0), ERROR);
    assert_eq!(c.set::<f64>("fmi3SetFloat64", integrator::Y, 1.0), ERROR);
    assert_eq!(c.set::<f64>("fmi3SetFloat64", integrator::TIME, 1.0), ERROR);
    assert_eq!(c.enter_initialization(0.0, Some(1.0)), OK);
    assert_eq!(c.enter_initialization(0.0, Some(1.0)), ERROR);
    assert_eq!(c.only("fmi3ExitInitializationMode"), OK);
    let vr = [integrator::Y, integrator::U];
    let mut values = [0.0; 3];
    // SAFETY: the standard's signature; the arrays hold what the counts say.
    let status = unsafe {
        fmu.sym::<Get3<f64>>("fmi3GetFloat64")(c.handle, vr.as_ptr(), 2, values.as_mut_ptr(), 3)
    };
    assert_eq!(status, ERROR);
    assert!(c.last_error().contains("nValues"));
    // SAFETY: as above, with matching counts.
    let status = unsafe {
        fmu.sym::<Get3<f64>>("fmi3GetFloat64")(c.handle, vr.as_ptr(), 2, values.as_mut_ptr(), 2)
    };
    assert_eq!((status, values[..2].to_vec()), (OK, vec![0.0, 1.0]));
    assert_eq!(c.set::<f64>("fmi3SetFloat64", integrator::H, 0.01), ERROR);
    assert_eq!(c.set::<i32>("fmi3SetInt32", integrator::K, 1), ERROR);
    assert_eq!(c.set::<f64>("fmi3SetFloat64", integrator::U, 2.0), OK);
    assert_eq!(c.do_step(0.1, 0.1).status, ERROR);
    assert_eq!(c.do_step(0.0, 0.0).status, ERROR);
    assert_eq!(c.do_step(0.0, 2.0).status, ERROR);
    assert!(c.last_error().contains("stop time"));
    assert_eq!(c.only("fmi3EnterEventMode"), ERROR);
    assert!(c.last_error().contains("hasEventMode"));
    assert_eq!(c.only("fmi3EnterStepMode"), ERROR);
    assert_eq!(c.do_step(0.0, 0.5).status, OK);
    assert!(close(c.float(integrator::Y), 1.0));
    assert_eq!(c.only("fmi3Terminate"), OK);
    assert_eq!(c.do_step(0.5, 0.1).status, ERROR);
    assert_eq!(c.set::<f64>("fmi3SetFloat64", integrator::U, 2.0), ERROR);
}

#[test]
fn integrator_exports_the_whole_api_and_refuses_what_it_lacks() {
    let fmu = load("Integrator");
    for name in FMI3_FUNCTIONS {
        assert!(fmu.has(name), "{name} missing");
    }
    // SAFETY: fmi3GetVersion returns a static string.
    unsafe {
        type F = unsafe extern "C" fn() -> *const c_char;
        assert_eq!(copy(fmu.sym::<F>("fmi3GetVersion")()), "3.0");
    }
    let log = Box::new(Log::default());
    type InstantiateMe3 = unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        bool,
        bool,
        *mut c_void,
        fmi3LogMessageCallback,
    ) -> *mut c_void;
    let token = CString::new(integrator::TOKEN).expect("token");
    // SAFETY: the standard's signature; every pointer is valid for the call.
    let handle = unsafe {
        fmu.sym::<InstantiateMe3>("fmi3InstantiateModelExchange")(
            c"me".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            (&*log as *const Log).cast_mut().cast(),
            Some(fmi3_logger),
        )
    };
    assert!(handle.is_null());
    assert!(log.take()[0].message.contains("co-simulation only"));

    let c = Integrator::new(&fmu, false);
    assert_eq!(c.initialize(), OK);
    for name in [
        "fmi3EnterConfigurationMode",
        "fmi3EvaluateDiscreteStates",
        "fmi3EnterContinuousTimeMode",
    ] {
        assert_eq!(c.only(name), ERROR, "{name}");
        assert!(c.last_error().starts_with(name), "{name} logs why");
    }
    let mut state: *mut c_void = null_mut();
    type GetState = unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int;
    // SAFETY: the standard's signature.
    let status = unsafe { fmu.sym::<GetState>("fmi3GetFMUState")(c.handle, &mut state) };
    assert_eq!(status, ERROR);
    assert!(c.last_error().contains("canGetAndSetFMUState"));
    assert_eq!(c.get::<f32>("fmi3GetFloat32", integrator::Y), Err(ERROR));
    assert!(c.last_error().contains("no Float32 variable"));
}

// ---------------------------------------------------------------- the archives

/// Every entry of an archive: name, whether a symlink, declared size, contents (not read for
/// entries over 10 MB).
type Entries = BTreeMap<String, (bool, u64, Vec<u8>)>;

fn entries(fmu: &Path) -> Entries {
    let file = std::fs::File::open(fmu).expect("fmu");
    let mut zip = zip::ZipArchive::new(file).expect("zip");
    let mut out = BTreeMap::new();
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).expect("entry");
        let mut bytes = Vec::new();
        if entry.size() < 10_000_000 {
            entry.read_to_end(&mut bytes).expect("read");
        }
        out.insert(
            String::from_utf8_lossy(entry.name_raw()).into_owned(),
            (entry.is_symlink(), entry.size(), bytes),
        );
    }
    out
}

fn xml_of(entries: &Entries) -> String {
    String::from_utf8(entries["modelDescription.xml"].2.clone()).expect("UTF-8")
}

/// The names of the root element's children in order, or the parse error.
fn top_level_elements(xml: &str) -> Result<Vec<String>, String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let (mut depth, mut names) = (0, Vec::new());
    loop {
        match reader.read_event().map_err(|e| e.to_string())? {
            Event::Start(e) => {
                if depth == 1 {
                    names.push(e.name().0.to_owned());
                }
                depth += 1;
            }
            Event::Empty(e) if depth == 1 => {
                names.push(e.name().0.to_owned());
            }
            Event::End(_) => depth -= 1,
            Event::Eof => return Ok(names),
            _ => {}
        }
    }
}

#[test]
fn the_valid_archives_hold_the_description_and_the_binary() {
    for (name, binary, version) in [
        (
            "Counter",
            "binaries/linux64/Counter.so",
            "fmiVersion=\"2.0\"",
        ),
        (
            "Integrator",
            "binaries/x86_64-linux/Integrator.so",
            "fmiVersion=\"3.0\"",
        ),
    ] {
        let path = fixtures::c_fmu(name);
        assert_eq!(
            path.file_name().and_then(|n| n.to_str()),
            Some(&*format!("{name}.fmu"))
        );
        assert_eq!(fixtures::c_fmu(name), path, "built once, same path");
        let entries = entries(&path);
        let names: Vec<&str> = entries.keys().map(String::as_str).collect();
        assert_eq!(names, [binary, "modelDescription.xml"]);
        let xml = xml_of(&entries);
        assert_eq!(xml, fixtures::model_description(name));
        assert!(xml.contains(version));
        let elements = top_level_elements(&xml).expect("well-formed");
        let order: Vec<&str> = elements.iter().map(String::as_str).collect();
        assert_eq!(
            order,
            [
                "CoSimulation",
                "LogCategories",
                "DefaultExperiment",
                "ModelVariables",
                "ModelStructure"
            ]
        );
        assert_eq!(
            entries[binary].2,
            std::fs::read(fixtures::c_fmu_library(name)).expect("so")
        );
    }
    assert!(xml_of(&entries(&fixtures::c_fmu("Counter"))).contains(counter::GUID));
    assert!(xml_of(&entries(&fixtures::c_fmu("Integrator"))).contains(integrator::TOKEN));
}

#[test]
fn write_zip_writes_what_it_is_given() {
    let dir = tempfile::tempdir().expect("dir");
    let path = dir.path().join("sub").join("custom.fmu");
    fixtures::write_zip(&path, &[("a/", b""), ("a/b.txt", b"hello"), ("../c", b"x")]);
    let entries = entries(&path);
    assert_eq!(entries["a/b.txt"].2, b"hello");
    assert_eq!(entries["../c"].2, b"x");
    assert!(entries.contains_key("a/"));
}

#[test]
fn each_malformed_archive_breaks_exactly_one_thing() {
    let valid = entries(&fixtures::c_fmu("Counter"));
    let valid_xml = xml_of(&valid);
    let so = "binaries/linux64/Counter.so";
    let mut paths = Vec::new();
    for kind in Malformed::ALL {
        let path = fixtures::malformed(kind);
        assert_eq!(
            path.file_name().and_then(|n| n.to_str()),
            Some("Counter.fmu")
        );
        paths.push(path.clone());
        let mut got = entries(&path);
        let xml = xml_of(&got);
        // What the kind changed; what is left must equal the valid FMU.
        let mut expected = valid.clone();
        match kind {
            Malformed::BadXml => {
                assert!(top_level_elements(&xml).is_err(), "not well-formed");
            }
            Malformed::SchemaOrder => {
                let order = top_level_elements(&xml).expect("well-formed");
                let at = |n: &str| order.iter().position(|e| e == n).expect(n);
                assert!(at("ModelVariables") < at("DefaultExperiment"));
            }
            Malformed::DuplicateName => {
                assert_eq!(xml.matches("name=\"counter\"").count(), 2);
                assert!(!xml.contains("name=\"x\""));
            }
            Malformed::MissingStart => {
                let enabled = &xml[xml.find("name=\"enabled\"").expect("enabled")..];
                let variable = &enabled[..enabled.find("</ScalarVariable>").expect("end")];
                assert!(variable.contains("causality=\"input\"") && !variable.contains("start="));
            }
            Malformed::MissingSymbol => {
                let fmu = load_from(&path, so);
                assert!(!fmu.has("fmi2GetStringStatus"));
                for name in FMI2_FUNCTIONS
                    .iter()
                    .filter(|n| **n != "fmi2GetStringStatus")
                {
                    assert!(fmu.has(name), "{name}");
                }
                assert_ne!(got[so].2, expected[so].2);
                expected.insert(so.to_owned(), got[so].clone());
            }
            Malformed::WrongPlatformFolder => {
                let moved = expected.remove(so).expect("so");
                assert_eq!(got.remove("binaries/win64/Counter.dll"), Some(moved));
            }
            Malformed::GuidMismatch => {
                assert!(!xml.contains(counter::GUID));
                assert!(xml.contains(fixtures::MISMATCHED_GUID));
                let fmu = load_from(&path, so);
                let log =
                    Counter::try_new(&fmu, fixtures::MISMATCHED_GUID, FMI2_CO_SIMULATION, false)
                        .err()
                        .expect("the binary refuses the archive's GUID");
                assert!(log[0].message.contains("GUID"));
            }
            Malformed::PathTraversal => {
                assert!(got.remove("../evil.txt").is_some_and(|(link, _, _)| !link));
            }
            Malformed::AbsolutePath => {
                assert!(
                    got.remove("/tmp/evil.txt")
                        .is_some_and(|(link, _, _)| !link)
                );
            }
            Malformed::Symlink => {
                let link = got.remove("resources/passwd").expect("link");
                assert_eq!(
                    (link.0, link.2.as_slice()),
                    (true, b"/etc/passwd".as_slice())
                );
            }
            Malformed::OversizedEntry => {
                let (link, size, _) = got.remove(fixtures::OVERSIZED_ENTRY_NAME).expect("entry");
                assert!(!link);
                assert_eq!(size, fixtures::OVERSIZED_ENTRY_SIZE);
                assert!(size > fixtures::MAX_ENTRY_SIZE);
                let archive = std::fs::metadata(&path).expect("fmu").len();
                assert!(
                    archive < 3_000_000,
                    "the archive itself is small: {archive} bytes"
                );
            }
            Malformed::NoBinary => {
                assert!(got.keys().all(|n| !n.starts_with("binaries")));
                expected.remove(so);
            }
        }
        if xml != valid_xml {
            assert!(
                matches!(
                    kind,
                    Malformed::BadXml
                        | Malformed::SchemaOrder
                        | Malformed::DuplicateName
                        | Malformed::MissingStart
                        | Malformed::GuidMismatch
                ),
                "{kind:?} changed modelDescription.xml"
            );
            expected.insert(
                "modelDescription.xml".to_owned(),
                got["modelDescription.xml"].clone(),
            );
        }
        assert_eq!(got, expected, "{kind:?} changed more than it says");
    }
    paths.sort();
    paths.dedup();
    assert_eq!(paths.len(), Malformed::ALL.len(), "one archive per kind");
}
