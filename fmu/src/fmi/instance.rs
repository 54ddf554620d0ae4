//! One FMU instance, for either FMI version: the state machine (each call checked against the
//! mask of states it is allowed in), checked get/set, doStep, FMU states, logging, and the
//! panic guard every exported function goes through.

use super::engine::Engine;
use super::logger::{Logger, c_string};
use crate::models::units::{LOG_CALLS, LOG_ERROR, LOG_EVENTS, LOG_FATAL, LOG_WARNING};
use model_description::{Causality, ScalarType, Variable};
use serde::{Deserialize, Serialize};
use std::ffi::{CString, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// A status code, with the values FMI 2 and FMI 3 share.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    /// All well.
    Ok = 0,
    /// Done, but something deserves attention.
    Warning = 1,
    /// The step was not done; the importer may retry.
    Discard = 2,
    /// The call failed; the instance is in the error state.
    Error = 3,
    /// The instance is unusable.
    Fatal = 4,
}

impl Status {
    /// The C value.
    pub fn code(self) -> c_int {
        self as c_int
    }
}

/// A state of the FMI co-simulation state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// After instantiate (and reset).
    Instantiated,
    /// Between enter and exit initialisation mode.
    InitializationMode,
    /// Stepping.
    StepMode,
    /// After terminate.
    Terminated,
    /// After a call returned an error.
    Error,
    /// After a panic: only freeing is left.
    Fatal,
}

impl Mode {
    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// A set of states, as the mask a call is allowed in.
#[derive(Debug, Clone, Copy)]
pub struct Allowed(u8);

impl Allowed {
    const fn of(modes: &[Mode]) -> Allowed {
        let mut mask = 0;
        let mut i = 0;
        while i < modes.len() {
            mask |= modes[i].bit();
            i += 1;
        }
        Allowed(mask)
    }
    fn contains(self, mode: Mode) -> bool {
        self.0 & mode.bit() != 0
    }
}

use Mode::{Error as ErrorMode, Fatal, InitializationMode, Instantiated, StepMode, Terminated};

/// Where each group of calls is allowed.
pub mod allowed {
    use super::*;
    /// setupExperiment, enterInitializationMode.
    pub const SETUP: Allowed = Allowed::of(&[Instantiated]);
    /// exitInitializationMode.
    pub const EXIT_INIT: Allowed = Allowed::of(&[InitializationMode]);
    /// doStep.
    pub const STEP: Allowed = Allowed::of(&[StepMode]);
    /// terminate.
    pub const TERMINATE: Allowed = Allowed::of(&[StepMode]);
    /// get functions.
    pub const GET: Allowed = Allowed::of(&[InitializationMode, StepMode, Terminated, ErrorMode]);
    /// set functions.
    pub const SET: Allowed = Allowed::of(&[Instantiated, InitializationMode, StepMode]);
    /// FMU state and serialisation, reset, debug logging, status queries.
    pub const ANY_BUT_FATAL: Allowed = Allowed::of(&[
        Instantiated,
        InitializationMode,
        StepMode,
        Terminated,
        ErrorMode,
    ]);
    /// Functions that are never allowed for a co-simulation FMU.
    pub const NEVER: Allowed = Allowed::of(&[]);
}

const CATEGORIES: [&str; 5] = [LOG_EVENTS, LOG_WARNING, LOG_ERROR, LOG_FATAL, LOG_CALLS];
/// Tag of a live instance; a pointer whose target lacks it is refused.
const INSTANCE_MAGIC: u64 = 0x4149_524d_4f54_4f52;
/// Tag of a live FMU state.
const STATE_MAGIC: u64 = 0x4149_524d_5354_4154;

/// A saved FMU state: the engine and the state-machine state.
pub struct Snapshot {
    magic: u64,
    mode: Mode,
    engine: Box<dyn Engine>,
}

/// One instance of one of the library's models.
pub struct Instance {
    magic: u64,
    name: CString,
    logger: Logger,
    enabled: [bool; CATEGORIES.len()],
    mode: Mode,
    engine: Box<dyn Engine>,
    /// Prefix of function names in messages: `fmi2` or `fmi3`.
    api: &'static str,
}

impl Instance {
    /// A new instance in state Instantiated.
    pub fn new(
        name: &str,
        api: &'static str,
        engine: Box<dyn Engine>,
        logger: Logger,
        logging_on: bool,
    ) -> Self {
        Instance {
            magic: INSTANCE_MAGIC,
            name: c_string(name),
            logger,
            enabled: [logging_on; CATEGORIES.len()],
            mode: Instantiated,
            engine,
            api,
        }
    }

    /// The current state.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The engine (for status queries).
    pub fn engine(&self) -> &dyn Engine {
        self.engine.as_ref()
    }

    fn category_enabled(&self, category: &str) -> bool {
        CATEGORIES
            .iter()
            .zip(self.enabled)
            .any(|(c, on)| *c == category && on)
    }

    /// Logs under a category, if the host enabled it (errors and fatal errors always pass).
    pub fn log(&self, status: Status, category: &str, message: &str) {
        let always = matches!(status, Status::Error | Status::Fatal);
        if always || self.category_enabled(category) {
            self.logger
                .log(&self.name, status.code(), category, message);
        }
    }

    /// Whether calls are being logged (to skip formatting them otherwise).
    pub fn logs_calls(&self) -> bool {
        self.category_enabled(LOG_CALLS)
    }

    /// Logs a call under `logCalls`.
    pub fn log_call(&self, text: impl FnOnce() -> String) {
        if self.logs_calls() {
            self.log(Status::Ok, LOG_CALLS, &text());
        }
    }

    /// Logs the reason, moves to the error state and returns Error.
    pub fn fail(&mut self, function: &str, reason: &str) -> Status {
        self.log(
            Status::Error,
            LOG_ERROR,
            &format!("{}{function}: {reason}", self.api),
        );
        if self.mode != Fatal {
            self.mode = ErrorMode;
        }
        Status::Error
    }

    /// Checks that `function` may be called now.
    pub fn check(&mut self, function: &str, allowed: Allowed) -> Result<(), Status> {
        if allowed.contains(self.mode) {
            return Ok(());
        }
        let mode = self.mode;
        if mode == Fatal {
            self.log(Status::Error, LOG_ERROR, &format!("{}{function}: the instance is unusable after an internal failure; only freeInstance is allowed", self.api));
            return Err(Status::Error);
        }
        let reason = if allowed.0 == 0 {
            "not supported by a co-simulation FMU".to_owned()
        } else {
            format!("not allowed in state {mode:?}")
        };
        // A refused call changes nothing, so the instance stays in its state.
        self.log(
            Status::Error,
            LOG_ERROR,
            &format!("{}{function}: {reason}", self.api),
        );
        Err(Status::Error)
    }

    /// Sets debug logging: all categories when `categories` is empty, else only the ones named.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        if let Err(s) = self.check("SetDebugLogging", allowed::ANY_BUT_FATAL) {
            return s;
        }
        for name in categories {
            if !CATEGORIES.contains(&name.as_str()) {
                let known = CATEGORIES.join(", ");
                return self.fail(
                    "SetDebugLogging",
                    &format!("unknown log category `{name}` (known: {known})"),
                );
            }
        }
        // FMI: on with no categories enables all, on with some enables *only* those; off
        // disables the ones named (all when none are).
        for (i, c) in CATEGORIES.iter().enumerate() {
            let named = categories.iter().any(|n| n == c);
            if categories.is_empty() {
                self.enabled[i] = on;
            } else if on {
                self.enabled[i] = named;
            } else if named {
                self.enabled[i] = false;
            }
        }
        Status::Ok
    }

    /// Records start and stop time (FMI 2 setupExperiment, FMI 3 enterInitializationMode).
    pub fn setup(&mut self, function: &str, start: f64, stop: Option<f64>) -> Status {
        if let Err(s) = self.check(function, allowed::SETUP) {
            return s;
        }
        if !start.is_finite() {
            return self.fail(function, &format!("startTime = {start} must be finite"));
        }
        if let Some(stop) = stop
            && (!stop.is_finite() || stop < start)
        {
            return self.fail(
                function,
                &format!("stopTime = {stop} must be finite and >= startTime = {start}"),
            );
        }
        self.engine.setup(start, stop);
        Status::Ok
    }

    /// Enters initialisation mode.
    pub fn enter_initialization(&mut self) -> Status {
        if let Err(s) = self.check("EnterInitializationMode", allowed::SETUP) {
            return s;
        }
        self.mode = InitializationMode;
        Status::Ok
    }

    /// Builds the model if parameters changed, so that outputs are current.
    fn ensure_built(&mut self, function: &str) -> Result<(), Status> {
        if self.mode == InitializationMode
            && self.engine.needs_build()
            && let Err(reason) = self.engine.build()
        {
            return Err(self.fail(function, &reason));
        }
        Ok(())
    }

    /// Exits initialisation mode into step mode.
    pub fn exit_initialization(&mut self) -> Status {
        if let Err(s) = self.check("ExitInitializationMode", allowed::EXIT_INIT) {
            return s;
        }
        if let Err(reason) = self.engine.build() {
            return self.fail("ExitInitializationMode", &reason);
        }
        self.mode = StepMode;
        Status::Ok
    }

    /// Terminates the run.
    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.check("Terminate", allowed::TERMINATE) {
            return s;
        }
        self.mode = Terminated;
        Status::Ok
    }

    /// Back to the freshly instantiated state.
    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.check("Reset", allowed::ANY_BUT_FATAL) {
            return s;
        }
        self.engine.reset();
        self.mode = Instantiated;
        Status::Ok
    }

    fn variable(&self, vr: u32) -> Option<&'static Variable> {
        self.engine.spec().variable(vr)
    }

    fn describe_type(ty: ScalarType, fmi2: bool) -> &'static str {
        match (ty, fmi2) {
            (ScalarType::Float64, true) => "Real",
            (ScalarType::Float64, false) => "Float64",
            (ScalarType::Int32, true) => "Integer",
            (ScalarType::Int32, false) => "Int32",
            (ScalarType::Boolean, _) => "Boolean",
        }
    }

    /// Finds the variable `vr` and checks it has the type `ty` named `type_name` by the call.
    fn typed(
        &self,
        vr: u32,
        ty: Option<ScalarType>,
        type_name: &str,
    ) -> Result<&'static Variable, String> {
        let spec = self.engine.spec();
        let v = self.variable(vr).ok_or_else(|| {
            format!(
                "unknown value reference {vr} (this model has 0..{})",
                spec.variables.len() - 1
            )
        })?;
        if ty != Some(v.ty) {
            let actual = Self::describe_type(v.ty, self.api == "fmi2");
            return Err(format!(
                "variable `{}` (value reference {vr}) is {actual}, not {type_name}",
                v.name
            ));
        }
        Ok(v)
    }

    /// Reads variables of one type; `store(i, value)` receives each value.
    pub fn get(
        &mut self,
        function: &str,
        vrs: &[u32],
        ty: Option<ScalarType>,
        type_name: &str,
        mut store: impl FnMut(usize, f64),
    ) -> Status {
        if let Err(s) = self.check(function, allowed::GET) {
            return s;
        }
        if let Err(s) = self.ensure_built(function) {
            return s;
        }
        for (i, &vr) in vrs.iter().enumerate() {
            match self.typed(vr, ty, type_name) {
                Ok(v) => store(i, self.engine.values()[v.value_reference as usize]),
                Err(reason) => return self.fail(function, &reason),
            }
        }
        Status::Ok
    }

    /// Why `value` may not be written to `v` now, if it may not.
    fn refuse(&self, v: &Variable, value: f64) -> Option<String> {
        let name = &v.name;
        match v.causality {
            Causality::Parameter | Causality::Input => {}
            c => {
                return Some(format!(
                    "variable `{name}` has causality {c:?} and cannot be set"
                ));
            }
        }
        if self.mode == StepMode && !v.settable_in_step_mode() {
            return Some(format!(
                "parameter `{name}` is {:?}: it may be set only before exitInitializationMode",
                v.variability
            ));
        }
        if !value.is_finite() {
            return Some(format!("value {value} for `{name}` is not finite"));
        }
        if let Some(min) = v.min
            && value < min
        {
            return Some(format!("value {value} for `{name}` is below its min {min}"));
        }
        if let Some(max) = v.max
            && value > max
        {
            return Some(format!("value {value} for `{name}` is above its max {max}"));
        }
        None
    }

    /// Writes variables of one type after checking every one (nothing is written on error).
    pub fn set(
        &mut self,
        function: &str,
        vrs: &[u32],
        ty: Option<ScalarType>,
        type_name: &str,
        value: impl Fn(usize) -> f64,
    ) -> Status {
        if let Err(s) = self.check(function, allowed::SET) {
            return s;
        }
        for (i, &vr) in vrs.iter().enumerate() {
            let checked =
                self.typed(vr, ty, type_name)
                    .and_then(|v| match self.refuse(v, value(i)) {
                        Some(reason) => Err(reason),
                        None => Ok(()),
                    });
            if let Err(reason) = checked {
                return self.fail(function, &reason);
            }
        }
        for (i, &vr) in vrs.iter().enumerate() {
            self.engine.set_value(vr as usize, value(i));
        }
        Status::Ok
    }

    /// Advances the model from `t` by `h`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        self.log_call(|| {
            format!(
                "{}DoStep(currentCommunicationPoint = {t}, communicationStepSize = {h})",
                self.api
            )
        });
        if let Err(s) = self.check("DoStep", allowed::STEP) {
            return s;
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                "DoStep",
                &format!("communicationStepSize = {h} must be finite and > 0"),
            );
        }
        let now = self.engine.time();
        if !t.is_finite() || (t - now).abs() > 1e-9 * now.abs().max(1.0) {
            return self.fail(
                "DoStep",
                &format!("currentCommunicationPoint = {t} does not match the FMU's time {now}"),
            );
        }
        if let (_, Some(stop)) = self.engine.experiment()
            && t + h > stop + 1e-9 * stop.abs().max(1.0)
        {
            return self.fail(
                "DoStep",
                &format!("step to {} passes the stop time {stop}", t + h),
            );
        }
        let mut events = Vec::new();
        if let Err(reason) = self.engine.do_step(t, h, &mut events) {
            return self.fail("DoStep", &reason);
        }
        for e in events {
            self.log(Status::Ok, LOG_EVENTS, e);
        }
        Status::Ok
    }

    /// Saves the FMU state.
    pub fn get_state(&mut self) -> Result<Snapshot, Status> {
        self.check("GetFMUState", allowed::ANY_BUT_FATAL)?;
        Ok(Snapshot {
            magic: STATE_MAGIC,
            mode: self.mode,
            engine: self.engine.snapshot(),
        })
    }

    /// Checks a state pointer's target.
    pub fn check_snapshot(&mut self, function: &str, snapshot: &Snapshot) -> Result<(), Status> {
        if snapshot.magic != STATE_MAGIC {
            return Err(self.fail(
                function,
                "the FMU state pointer is not a live state of this FMU",
            ));
        }
        Ok(())
    }

    /// Restores a saved FMU state.
    pub fn set_state(&mut self, snapshot: &Snapshot) -> Status {
        if let Err(s) = self.check("SetFMUState", allowed::ANY_BUT_FATAL) {
            return s;
        }
        if let Err(s) = self.check_snapshot("SetFMUState", snapshot) {
            return s;
        }
        if let Err(reason) = self.engine.restore(snapshot.engine.as_ref()) {
            return self.fail("SetFMUState", &reason);
        }
        self.mode = snapshot.mode;
        Status::Ok
    }

    /// Serialises a saved state, the state-machine state in the header's tag byte.
    pub fn serialize(&mut self, snapshot: &Snapshot) -> Result<Vec<u8>, Status> {
        self.check("SerializeFMUState", allowed::ANY_BUT_FATAL)?;
        self.check_snapshot("SerializeFMUState", snapshot)?;
        Ok(snapshot.engine.encode(snapshot.mode as u8))
    }

    /// Rebuilds a saved state from bytes written by [`Instance::serialize`].
    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<Box<Snapshot>, Status> {
        self.check("DeserializeFMUState", allowed::ANY_BUT_FATAL)?;
        let modes = [
            Instantiated,
            InitializationMode,
            StepMode,
            Terminated,
            ErrorMode,
        ];
        let decoded =
            self.engine
                .decode(bytes)
                .and_then(|(engine, tag)| match modes.get(tag as usize) {
                    Some(&mode) => Ok(Snapshot {
                        magic: STATE_MAGIC,
                        mode,
                        engine,
                    }),
                    None => Err(format!(
                        "the serialised FMU state has an invalid state-machine state {tag}"
                    )),
                });
        decoded
            .map(Box::new)
            .map_err(|reason| self.fail("DeserializeFMUState", &reason))
    }

    /// Logs an unexpected panic and makes the instance unusable.
    fn poison(&mut self, function: &str) {
        self.mode = Fatal;
        self.log(
            Status::Fatal,
            LOG_FATAL,
            &format!(
                "{}{function}: internal failure (panic); the instance is unusable",
                self.api
            ),
        );
    }
}

/// Frees a state made by [`Instance::get_state`] or [`Instance::deserialize`].
pub fn free_snapshot(state: *mut c_void) {
    if state.is_null() {
        return;
    }
    // SAFETY: non-null state pointers handed to the host come from `Box::into_raw` of a
    // `Snapshot`; the host frees each at most once, as the standard requires.
    let mut snapshot = unsafe { Box::from_raw(state.cast::<Snapshot>()) };
    snapshot.magic = 0;
}

/// The snapshot behind a state pointer, if it looks live.
///
/// # Safety
/// `state` must be NULL or a pointer returned by this library and not yet freed.
pub unsafe fn snapshot_ref<'a>(state: *mut c_void) -> Option<&'a mut Snapshot> {
    // SAFETY: guaranteed by the caller; the magic check catches stale or foreign pointers
    // that still point to readable memory.
    let s = unsafe { state.cast::<Snapshot>().as_mut()? };
    (s.magic == STATE_MAGIC).then_some(s)
}

/// Boxes an instance for the host.
pub fn into_handle(instance: Instance) -> *mut c_void {
    Box::into_raw(Box::new(instance)).cast()
}

/// Frees an instance handle.
pub fn free_handle(handle: *mut c_void) {
    // SAFETY: the handle is NULL or came from `into_handle` and is freed once, as the standard
    // requires; the magic check refuses pointers that are not live instances.
    if let Some(instance) = unsafe { handle.cast::<Instance>().as_mut() } {
        if instance.magic != INSTANCE_MAGIC {
            return;
        }
        instance.magic = 0;
        // SAFETY: as above: the pointer came from `Box::into_raw` and is still live.
        drop(unsafe { Box::from_raw(handle.cast::<Instance>()) });
    }
}

/// Runs `body` on the instance behind `handle`, turning a NULL handle into Error and a panic
/// into Fatal (after which the instance answers only errors).
pub fn with_instance(
    handle: *mut c_void,
    function: &str,
    body: impl FnOnce(&mut Instance) -> Status,
) -> c_int {
    // SAFETY: the host passes back the handle it got from instantiate (or NULL); the magic
    // check refuses pointers that are not live instances.
    let Some(instance) = (unsafe { handle.cast::<Instance>().as_mut() }) else {
        return Status::Error.code();
    };
    if instance.magic != INSTANCE_MAGIC {
        return Status::Error.code();
    }
    let result = catch_unwind(AssertUnwindSafe(|| body(&mut *instance)));
    match result {
        Ok(status) => status.code(),
        Err(_) => {
            // A panic while logging must not escape either.
            let _ = catch_unwind(AssertUnwindSafe(|| instance.poison(function)));
            Status::Fatal.code()
        }
    }
}

/// Runs a function that has no instance (version queries, instantiate) under a panic guard.
pub fn guarded<R>(fallback: R, body: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::engine::Core;
    use crate::models::AirMotor;

    fn handle() -> *mut c_void {
        into_handle(Instance::new(
            "t",
            "fmi2",
            Box::new(Core::<AirMotor>::new()),
            Logger::None,
            false,
        ))
    }

    #[test]
    fn a_panic_becomes_fatal_and_then_only_errors() {
        let h = handle();
        let status = with_instance(h, "DoStep", |_| panic!("boom"));
        assert_eq!(status, Status::Fatal.code());
        let after = with_instance(h, "EnterInitializationMode", Instance::enter_initialization);
        assert_eq!(after, Status::Error.code());
        let reset = with_instance(h, "Reset", Instance::reset);
        assert_eq!(reset, Status::Error.code());
        free_handle(h);
    }

    #[test]
    fn a_stale_handle_is_refused() {
        let h = handle();
        // SAFETY: a live handle from `into_handle`.
        let inst = unsafe { &mut *h.cast::<Instance>() };
        inst.magic = 0;
        assert_eq!(
            with_instance(h, "Reset", Instance::reset),
            Status::Error.code()
        );
        inst.magic = INSTANCE_MAGIC;
        free_handle(h);
    }

    #[test]
    fn the_state_machine_follows_the_standard() {
        let mut inst = Instance::new(
            "t",
            "fmi3",
            Box::new(Core::<AirMotor>::new()),
            Logger::None,
            false,
        );
        assert_eq!(inst.exit_initialization(), Status::Error);
        assert_eq!(
            inst.mode(),
            Mode::Instantiated,
            "a refused call changes nothing"
        );
        assert_eq!(
            inst.setup("EnterInitializationMode", 0.0, Some(1.0)),
            Status::Ok
        );
        assert_eq!(inst.enter_initialization(), Status::Ok);
        assert_eq!(inst.exit_initialization(), Status::Ok);
        assert_eq!(inst.mode(), Mode::StepMode);
        assert_eq!(inst.do_step(0.0, 0.5), Status::Ok);
        assert_eq!(inst.do_step(0.5, 0.6), Status::Error, "past the stop time");
        assert_eq!(inst.mode(), Mode::Error);
        assert_eq!(inst.reset(), Status::Ok);
        assert_eq!(inst.mode(), Mode::Instantiated);
    }
}
