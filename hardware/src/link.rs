//! The real-time link to a device: a dedicated thread (not async) that owns the connection,
//! wakes at absolute deadlines, exchanges the cycle's registers, applies the fault policy,
//! and on every stop writes the safe values, reads them back, and records what it did.
//!
//! The thread is the device's guardian: the master only posts commands and waits for
//! measurements. Whatever ends the run (the end of the experiment, a criterion, a fault, a stop
//! signal, an error elsewhere or a panic reaching [`Link`]'s `Drop`), the thread leaves the
//! device in its safe state before it exits.
//!
//! Slots: slot 0 is the exchange at the start (wall time `t0`), slot `k` the exchange at
//! `t0 + k * period`, which the master's step `k - 1` (from `start + (k-1) h` to
//! `start + k h`) waits for.

use crate::client::{Client, IoError};
use crate::device::{Access, Actuation, Device, Table};
use crate::map::{Frame, IoPlan, Op, out_of_limits};
use crate::pacer::{Pacer, RealtimeMode, Spread, now_ns, setup_thread};
use serde::Serialize;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::Duration;

/// How a link runs.
#[derive(Debug, Clone)]
pub struct LinkOptions {
    /// The period, s (the experiment's step).
    pub period: f64,
    /// Ask for SCHED_FIFO and locked memory.
    pub realtime: bool,
    /// Set from outside (a signal handler) to stop the run; the link then goes safe.
    pub stop: Option<&'static AtomicBool>,
}

/// Why the link could not start: nothing was written to the device.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// The device did not answer.
    #[error("{device}: the device at {address} (unit {unit_id}) does not answer: {tried}")]
    NoAnswer {
        /// Device file.
        device: String,
        /// `host:port`.
        address: String,
        /// Modbus unit id.
        unit_id: u8,
        /// What was tried and what happened.
        tried: String,
    },
    /// The address does not resolve.
    #[error("{device}: {message}")]
    Address {
        /// Device file.
        device: String,
        /// What failed.
        message: String,
    },
}

/// What ended a run early.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fault {
    /// Why, in words.
    pub reason: String,
    /// Scenario time of the slot that tripped, s.
    pub time: f64,
    /// The slot.
    pub slot: u64,
}

/// Why the link stopped before the master did.
#[derive(Debug, Clone, PartialEq)]
pub enum Stopped {
    /// The fault policy tripped.
    Fault(Fault),
    /// The stop flag was raised (a signal): at this scenario time.
    Signal(f64),
    /// The master finished the run (internal: the link thread's normal way out).
    Finish(String),
}

/// One cycle as the master sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleInfo {
    /// Wake time minus deadline, us (NaN for a skipped slot).
    pub lateness_us: f64,
    /// Time spent in requests, us (NaN for a skipped slot).
    pub io_us: f64,
    /// Whether the slot missed its deadline.
    pub missed: bool,
}

/// A slot skipped because the one before ran past it.
const SKIPPED: CycleInfo = CycleInfo {
    lateness_us: f64::NAN,
    io_us: f64::NAN,
    missed: true,
};

/// What the safe state did.
#[derive(Debug, Clone, Serialize)]
pub struct SafeReport {
    /// What stopped the run.
    pub trigger: String,
    /// The safe values, by signal.
    pub values: BTreeMap<String, f64>,
    /// Whether the device acknowledged the write.
    pub written: bool,
    /// Whether reading back gave the safe values (None: not read back).
    pub read_back: Option<bool>,
    /// Write attempts made.
    pub attempts: u32,
    /// The last error, if the write or the read-back failed.
    pub error: Option<String>,
    /// Time from the stop to the acknowledged write, ms.
    pub took_ms: f64,
    /// Watchdog teardown writes done.
    pub teardown: usize,
}

/// Request outcomes over a run.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Errors {
    /// Requests that timed out.
    pub timeouts: u64,
    /// Modbus exceptions.
    pub exceptions: u64,
    /// Connection failures.
    pub link: u64,
    /// Replies that did not match.
    pub protocol: u64,
}

/// Everything the link records, for summary.json.
#[derive(Debug, Clone, Serialize)]
pub struct LinkReport {
    /// The device file.
    pub device: String,
    /// `host:port`.
    pub address: String,
    /// Scheduling of the link thread.
    pub realtime: RealtimeMode,
    /// Period, s.
    pub period_s: f64,
    /// `deadline` or `immediate`.
    pub actuation: Actuation,
    /// The requests of one cycle.
    pub requests: Vec<String>,
    /// Per-request timeout, ms.
    pub request_timeout_ms: f64,
    /// Link-loss time, ms.
    pub link_loss_ms: f64,
    /// Slots run (exchanged or skipped), slot 0 included.
    pub slots: u64,
    /// Slots that missed their deadline (late, skipped, or without a new command).
    pub misses: u64,
    /// Slots skipped because the one before ran past them.
    pub skipped: u64,
    /// Longest run of consecutive misses.
    pub max_consecutive_misses: u64,
    /// Wake-up lateness, us.
    pub lateness_us: Spread,
    /// Request time per cycle, us.
    pub io_time_us: Spread,
    /// Failed requests by kind.
    pub errors: Errors,
    /// Connections made (1 when the link never broke).
    pub connections: u64,
    /// Commands clamped to their limits.
    pub clamped_commands: u64,
    /// Watchdog setup writes done at start.
    pub watchdog_setup: usize,
    /// Set when the fault policy tripped.
    pub fault: Option<Fault>,
    /// What the safe state did.
    pub safe_state: Option<SafeReport>,
}

/// The fault policy's memory.
#[derive(Debug)]
struct Policy {
    max_consecutive: u64,
    window: usize,
    max_in_window: f64,
    ignore_first: u64,
    consecutive: u64,
    ring: Vec<bool>,
    in_window: u64,
}

impl Policy {
    fn new(device: &Device) -> Policy {
        let f = &device.faults;
        Policy {
            max_consecutive: u64::from(f.max_consecutive_misses),
            window: f.window as usize,
            max_in_window: f.max_miss_percent / 100.0 * f64::from(f.window),
            ignore_first: u64::from(f.ignore_first),
            consecutive: 0,
            ring: vec![false; f.window as usize],
            in_window: 0,
        }
    }

    /// Counts slot `k`'s deadline outcome; Some(reason) when the policy trips.
    fn deadline(&mut self, k: u64, missed: bool) -> Option<String> {
        if k < self.ignore_first {
            return None;
        }
        let i = (k - self.ignore_first) as usize % self.window;
        self.in_window = self.in_window - u64::from(self.ring[i]) + u64::from(missed);
        self.ring[i] = missed;
        self.consecutive = if missed { self.consecutive + 1 } else { 0 };
        if self.consecutive >= self.max_consecutive {
            return Some(format!(
                "{} consecutive deadlines missed (the limit is {})",
                self.consecutive, self.max_consecutive
            ));
        }
        if self.in_window as f64 > self.max_in_window {
            return Some(format!(
                "{} of the last {} deadlines missed (more than {} %)",
                self.in_window,
                self.window,
                100.0 * self.max_in_window / self.window as f64
            ));
        }
        None
    }
}

/// Master <-> link thread.
#[derive(Debug)]
struct State {
    /// The command for `command_slot` (write signals, file order).
    command: Vec<f64>,
    command_slot: u64,
    /// The latest measurement (read signals, file order) and the last slot done.
    measurement: Vec<f64>,
    done: Option<u64>,
    cycles: Vec<CycleInfo>,
    /// Set by the master: stop at the next wake-up, with this trigger.
    finish: Option<String>,
    stopped: Option<Stopped>,
    report: Option<LinkReport>,
}

#[derive(Debug)]
struct Shared {
    state: Mutex<State>,
    cv: Condvar,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        // A panic while holding the lock leaves plain data behind: carry on with it.
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// Everything the thread needs, moved into it at start.
struct Worker {
    device: Arc<Device>,
    plan: IoPlan,
    client: Client,
    options: LinkOptions,
    realtime: RealtimeMode,
    shared: Arc<Shared>,
    start_time: f64,
    report: LinkReport,
    last_good_ns: i64,
}

/// A link to a device (see the module comment).
pub struct Link {
    device: Arc<Device>,
    plan: IoPlan,
    options: LinkOptions,
    shared: Arc<Shared>,
    /// Before start: the client; after: None (the thread owns it).
    client: Option<Client>,
    report: Option<LinkReport>,
    thread: Option<JoinHandle<()>>,
    initial: Vec<f64>,
    watchdog_setup: usize,
    last_slot: u64,
}

fn writes_of(device: &Device) -> Vec<&crate::device::Signal> {
    crate::map::of(device, Access::Write)
}

fn reads_of(device: &Device) -> Vec<&crate::device::Signal> {
    crate::map::of(device, Access::Read)
}

/// The safe values of `device` encoded into a frame of `plan`.
fn safe_frame(device: &Device, plan: &IoPlan) -> (Frame, BTreeMap<String, f64>) {
    let writes = writes_of(device);
    let values: Vec<f64> = writes.iter().map(|s| s.safe.unwrap_or(0.0)).collect();
    let mut frame = plan.frame();
    frame.put(plan, &writes, &values);
    let named = writes
        .iter()
        .zip(&values)
        .map(|(s, &v)| (s.name.clone(), v))
        .collect();
    (frame, named)
}

/// How long the safe state waits for each reply (at least; the cycle's timeout if longer).
const SAFE_REPLY_TIMEOUT: Duration = Duration::from_millis(250);

/// Writes the safe values, retrying for the device's `retry_ms`, then reads them back.
fn make_safe(
    device: &Device,
    plan: &IoPlan,
    client: &mut Client,
    trigger: &str,
    normal_end: bool,
) -> SafeReport {
    let (frame, values) = safe_frame(device, plan);
    let started = now_ns();
    let give_up = started + (device.safe_state.retry_ms * 1e6) as i64;
    let mut report = SafeReport {
        trigger: trigger.to_owned(),
        values,
        written: false,
        read_back: None,
        attempts: 0,
        error: None,
        took_ms: 0.0,
        teardown: 0,
    };
    if plan.write_blocks.is_empty() {
        report.written = true;
        return report;
    }
    let mut scratch = frame.clone();
    // A slow reply is still an acknowledgement here: wait longer than a cycle would.
    let cycle_timeout = client.timeout();
    client.set_timeout(
        cycle_timeout
            .max(SAFE_REPLY_TIMEOUT)
            .min(Duration::from_secs_f64(
                device.safe_state.retry_ms.max(1.0) / 1000.0,
            )),
    );
    loop {
        report.attempts += 1;
        let left = Duration::from_nanos((give_up - now_ns()).max(1_000_000) as u64);
        let r = client
            .connect(Some(left))
            .and_then(|()| client.run(plan, &plan.write_ops, &mut scratch));
        match r {
            Ok(()) => {
                report.written = true;
                report.error = None;
                break;
            }
            Err(e) => {
                report.error = Some(e.to_string());
                if now_ns() >= give_up {
                    break;
                }
                std::thread::sleep(Duration::from_millis(20).min(left));
            }
        }
    }
    report.took_ms = (now_ns() - started) as f64 / 1e6;
    let report = read_back(device, plan, client, &frame, report, normal_end);
    client.set_timeout(cycle_timeout);
    report
}

/// Reads the safe values back and, at a normal end, disarms the watchdog.
fn read_back(
    device: &Device,
    plan: &IoPlan,
    client: &mut Client,
    frame: &Frame,
    mut report: SafeReport,
    normal_end: bool,
) -> SafeReport {
    if report.written && device.safe_state.read_back {
        let mut ok = true;
        for (w, b) in plan.write_blocks.iter().enumerate() {
            let mut got = vec![0u16; usize::from(b.count)];
            match client.read(b.table, b.address, b.count, &mut got) {
                Ok(()) if got == frame.write[w] => {}
                Ok(()) => {
                    ok = false;
                    report.error = Some(format!(
                        "read back {} {}: {:?}, expected {:?}",
                        b.table.name(),
                        b.address,
                        got,
                        frame.write[w]
                    ));
                }
                Err(e) => {
                    ok = false;
                    report.error = Some(format!("read back: {e}"));
                }
            }
        }
        report.read_back = Some(ok);
    }
    if normal_end
        && report.written
        && let Some(w) = &device.watchdog
    {
        for r in &w.teardown {
            if client
                .write(
                    *r.table.get_ref(),
                    *r.address.get_ref(),
                    &[*r.value.get_ref()],
                )
                .is_ok()
            {
                report.teardown += 1;
            }
        }
    }
    report
}

impl Link {
    /// Connects, reads every signal once (proving the device answers), and configures the
    /// module's watchdog. Nothing is written before the read succeeded.
    pub fn open(device: Arc<Device>, options: LinkOptions) -> Result<Link, StartError> {
        let plan = IoPlan::new(&device);
        let timeout = device.request_timeout.unwrap_or(options.period).max(1e-4);
        let mut client = Client::new(&device, Duration::from_secs_f64(timeout)).map_err(|m| {
            StartError::Address {
                device: device.file.display().to_string(),
                message: m,
            }
        })?;
        let no_answer = |tried: String| StartError::NoAnswer {
            device: device.file.display().to_string(),
            address: device.address(),
            unit_id: device.unit_id,
            tried,
        };
        client.connect(None).map_err(|e| {
            no_answer(format!(
                "tried a TCP connection (timeout {} ms): {e}",
                device.connect_timeout * 1000.0
            ))
        })?;
        // The first requests wait as long as the safe state would: the cycle's timeout (one
        // period by default) is for a running loop, not for a device just reached.
        client.set_timeout(Duration::from_secs_f64(timeout).max(SAFE_REPLY_TIMEOUT));
        let mut frame = plan.frame();
        let mut probe_ops = plan.read_ops.clone();
        // Writes are read first too (they must exist and be readable for the read-back).
        let write_reads: Vec<(Table, u16, u16)> = plan
            .write_blocks
            .iter()
            .map(|b| (b.table, b.address, b.count))
            .collect();
        let tried = plan.describe(&probe_ops).join(", ");
        client
            .run(&plan, &probe_ops, &mut frame)
            .map_err(|e| no_answer(format!("connected, then {tried}: {e}")))?;
        for (table, address, count) in write_reads {
            let mut buf = vec![0; usize::from(count)];
            client.read(table, address, count, &mut buf).map_err(|e| {
                no_answer(format!(
                    "connected, then read {} {address} x{count} (the write signals, for the read-back): {e}",
                    table.name()
                ))
            })?;
        }
        probe_ops.clear();
        client.set_timeout(Duration::from_secs_f64(timeout));
        let reads = reads_of(&device);
        let mut initial = vec![0.0; reads.len()];
        frame.get(&plan, &reads, &mut initial);
        let mut watchdog_setup = 0;
        if let Some(w) = &device.watchdog {
            for r in &w.setup {
                client
                    .write(
                        *r.table.get_ref(),
                        *r.address.get_ref(),
                        &[*r.value.get_ref()],
                    )
                    .map_err(|e| {
                        no_answer(format!(
                            "connected and read; then the watchdog setup write {} {} = {}: {e}",
                            r.table.get_ref().name(),
                            r.address.get_ref(),
                            r.value.get_ref()
                        ))
                    })?;
                watchdog_setup += 1;
            }
        }
        let shared = Arc::new(Shared {
            state: Mutex::new(State {
                command: writes_of(&device)
                    .iter()
                    .map(|s| s.safe.unwrap_or(0.0))
                    .collect(),
                command_slot: 0,
                measurement: initial.clone(),
                done: None,
                cycles: Vec::new(),
                finish: None,
                stopped: None,
                report: None,
            }),
            cv: Condvar::new(),
        });
        Ok(Link {
            device,
            plan,
            options,
            shared,
            client: Some(client),
            report: None,
            thread: None,
            initial,
            watchdog_setup,
            last_slot: 0,
        })
    }

    /// The measurement read at open (read signals, file order).
    pub fn initial(&self) -> &[f64] {
        &self.initial
    }

    /// The plan of requests.
    pub fn plan(&self) -> &IoPlan {
        &self.plan
    }

    fn empty_report(&self, realtime: RealtimeMode, client: &Client) -> LinkReport {
        let ops = match self.device.cycle.actuation {
            Actuation::Deadline => self.plan.exchange.clone(),
            Actuation::Immediate => {
                let mut v = self.plan.write_ops.clone();
                v.extend(&self.plan.read_ops);
                v
            }
        };
        LinkReport {
            device: self.device.file.display().to_string(),
            address: self.device.address(),
            realtime,
            period_s: self.options.period,
            actuation: self.device.cycle.actuation,
            requests: self.plan.describe(&ops),
            request_timeout_ms: client.timeout().as_secs_f64() * 1000.0,
            link_loss_ms: self.device.link_loss(self.options.period) * 1000.0,
            slots: 0,
            misses: 0,
            skipped: 0,
            max_consecutive_misses: 0,
            lateness_us: Spread::default(),
            io_time_us: Spread::default(),
            errors: Errors::default(),
            connections: client.connects,
            clamped_commands: 0,
            watchdog_setup: self.watchdog_setup,
            fault: None,
            safe_state: None,
        }
    }

    /// Starts the link thread at scenario time `start_time` with the first `command`, and
    /// waits for slot 0's exchange.
    pub fn start(&mut self, start_time: f64, command: &[f64]) -> Result<CycleInfo, Stopped> {
        let client = self.client.take().expect("a link starts once");
        {
            let mut s = self.shared.lock();
            s.command.copy_from_slice(command);
            s.command_slot = 0;
        }
        let worker = Worker {
            device: self.device.clone(),
            plan: self.plan.clone(),
            report: self.empty_report(
                RealtimeMode {
                    requested: self.options.realtime,
                    mode: String::new(),
                    refused: None,
                },
                &client,
            ),
            client,
            options: self.options.clone(),
            realtime: RealtimeMode {
                requested: false,
                mode: String::new(),
                refused: None,
            },
            shared: self.shared.clone(),
            start_time,
            last_good_ns: now_ns(),
        };
        let handle = std::thread::Builder::new()
            .name("airmotor-link".into())
            .spawn(move || worker.run())
            .expect("spawn the link thread");
        self.thread = Some(handle);
        self.wait(0, &mut [])
    }

    /// Posts the command for slot `slot` and waits for that slot's exchange; copies the
    /// measurement into `measurement`.
    pub fn step(
        &mut self,
        slot: u64,
        command: &[f64],
        measurement: &mut [f64],
    ) -> Result<CycleInfo, Stopped> {
        {
            let mut s = self.shared.lock();
            s.command.copy_from_slice(command);
            s.command_slot = slot;
        }
        self.shared.cv.notify_all();
        self.wait(slot, measurement)
    }

    fn wait(&mut self, slot: u64, measurement: &mut [f64]) -> Result<CycleInfo, Stopped> {
        let mut s = self.shared.lock();
        loop {
            if let Some(stop) = &s.stopped {
                return Err(stop.clone());
            }
            if s.done.is_some_and(|d| d >= slot) {
                break;
            }
            s = self.shared.cv.wait(s).unwrap_or_else(|e| e.into_inner());
        }
        measurement.copy_from_slice(&s.measurement[..measurement.len()]);
        self.last_slot = slot;
        Ok(s.cycles[slot as usize])
    }

    /// The latest measurement.
    pub fn measurement(&self, out: &mut [f64]) {
        let s = self.shared.lock();
        out.copy_from_slice(&s.measurement[..out.len()]);
    }

    /// The safe state done from the calling thread (the link thread never ran, or died).
    fn safe_without_thread(&self, mut client: Client, mode: &str, trigger: &str) -> LinkReport {
        let realtime = RealtimeMode {
            requested: self.options.realtime,
            mode: mode.into(),
            refused: None,
        };
        let mut r = self.empty_report(realtime, &client);
        r.safe_state = Some(make_safe(
            &self.device,
            &self.plan,
            &mut client,
            trigger,
            false,
        ));
        r
    }

    /// Stops the link (if it runs), makes the device safe, and returns the report.
    /// `trigger` says what stopped the run; later calls return the same report.
    pub fn finish(&mut self, trigger: &str) -> LinkReport {
        if let Some(r) = &self.report {
            return r.clone();
        }
        let report = match self.thread.take() {
            Some(handle) => {
                {
                    let mut s = self.shared.lock();
                    if s.finish.is_none() {
                        s.finish = Some(trigger.to_owned());
                    }
                }
                self.shared.cv.notify_all();
                let _ = handle.join();
                self.shared.lock().report.take()
            }
            None => self
                .client
                .take()
                .map(|client| self.safe_without_thread(client, "not started", trigger)),
        };
        let report = report.unwrap_or_else(|| {
            // The thread died without a report (a panic inside the safe state itself).
            let client = Client::new(
                &self.device,
                Duration::from_secs_f64(self.options.period.max(0.05)),
            )
            .expect("resolved before");
            self.safe_without_thread(client, "unknown", trigger)
        });
        self.report = Some(report.clone());
        report
    }
}

impl Drop for Link {
    fn drop(&mut self) {
        if self.report.is_none() {
            let r = self.finish("the run stopped on an error or a panic");
            if let Some(s) = &r.safe_state {
                eprintln!(
                    "{}: safe values {} ({})",
                    r.address,
                    if s.written {
                        "written"
                    } else {
                        "NOT confirmed"
                    },
                    s.values
                        .iter()
                        .map(|(k, v)| format!("{k} = {v}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                );
            }
        }
    }
}

impl Worker {
    fn time_of(&self, slot: u64) -> f64 {
        self.start_time + slot as f64 * self.options.period
    }

    fn fault(&self, reason: String, slot: u64) -> Stopped {
        Stopped::Fault(Fault {
            reason,
            time: self.time_of(slot),
            slot,
        })
    }

    fn run(mut self) {
        self.realtime = setup_thread(self.options.realtime);
        self.report.realtime = self.realtime.clone();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.cycle_loop()));
        let (trigger, normal) = match outcome {
            Ok(Ok(trigger)) => (trigger, true),
            Ok(Err(stopped)) => {
                let trigger = match &stopped {
                    Stopped::Fault(f) => format!("fault: {}", f.reason),
                    Stopped::Signal(_) => "stop signal".to_owned(),
                    Stopped::Finish(t) => t.clone(),
                };
                if let Stopped::Fault(f) = &stopped {
                    self.report.fault = Some(f.clone());
                }
                // Safe first, then tell the master.
                let safe = make_safe(&self.device, &self.plan, &mut self.client, &trigger, false);
                self.report.safe_state = Some(safe);
                let mut s = self.shared.lock();
                s.stopped = Some(stopped);
                drop(s);
                self.shared.cv.notify_all();
                // Wait for the master to collect the report.
                let mut s = self.shared.lock();
                while s.finish.is_none() {
                    s = self.shared.cv.wait(s).unwrap_or_else(|e| e.into_inner());
                }
                drop(s);
                (String::new(), false)
            }
            Err(_) => ("a panic in the link thread".to_owned(), false),
        };
        if self.report.safe_state.is_none() {
            if !normal {
                // After a panic the connection's state is unknown: start afresh.
                self.client.disconnect();
            }
            let safe = make_safe(&self.device, &self.plan, &mut self.client, &trigger, normal);
            self.report.safe_state = Some(safe);
            if !normal {
                let mut s = self.shared.lock();
                s.stopped.get_or_insert(Stopped::Fault(Fault {
                    reason: trigger.clone(),
                    time: f64::NAN,
                    slot: 0,
                }));
            }
        }
        self.summarise();
        let mut s = self.shared.lock();
        s.report = Some(self.report.clone());
        drop(s);
        self.shared.cv.notify_all();
    }

    fn summarise(&mut self) {
        let s = self.shared.lock();
        let (mut lateness, mut io): (Vec<f64>, Vec<f64>) = s
            .cycles
            .iter()
            .filter(|c| !c.lateness_us.is_nan())
            .map(|c| (c.lateness_us, c.io_us))
            .unzip();
        let mut run = 0;
        let mut longest = 0;
        for c in &s.cycles {
            run = if c.missed { run + 1 } else { 0 };
            longest = longest.max(run);
        }
        self.report.slots = s.cycles.len() as u64;
        self.report.misses = s.cycles.iter().filter(|c| c.missed).count() as u64;
        self.report.skipped = s.cycles.iter().filter(|c| c.lateness_us.is_nan()).count() as u64;
        self.report.max_consecutive_misses = longest;
        drop(s);
        self.report.lateness_us = Spread::of(&mut lateness);
        self.report.io_time_us = Spread::of(&mut io);
        self.report.connections = self.client.connects;
    }

    fn count(&mut self, e: &IoError) {
        let errors = &mut self.report.errors;
        match e {
            IoError::Timeout(_) => errors.timeouts += 1,
            IoError::Exception { .. } => errors.exceptions += 1,
            IoError::Link(_) => errors.link += 1,
            IoError::Protocol(_) => errors.protocol += 1,
        }
    }

    /// Runs the requests `ops`; on failure says whether the run must stop now.
    fn exchange(&mut self, ops: &[Op], frame: &mut Frame, slot: u64) -> Result<bool, Stopped> {
        if ops.is_empty() {
            return Ok(true);
        }
        let left = self.last_good_ns + self_link_loss(self) - now_ns();
        if !self.client.is_connected()
            && let Err(e) = self
                .client
                .connect(Some(Duration::from_nanos(left.max(1_000_000) as u64)))
        {
            self.count(&e);
            return self.link_failed(e, slot);
        }
        match self.client.run(&self.plan, ops, frame) {
            Ok(()) => {
                self.last_good_ns = now_ns();
                Ok(true)
            }
            Err(e) => {
                self.count(&e);
                match &e {
                    // Busy and acknowledge are transient: judged like a lost reply.
                    IoError::Exception { code, .. } if *code != 5 && *code != 6 => {
                        Err(Stopped::Fault(Fault {
                            reason: format!("the device refused a request: {e}"),
                            time: self.time_of(slot),
                            slot,
                        }))
                    }
                    _ => self.link_failed(e, slot),
                }
            }
        }
    }

    fn link_failed(&mut self, e: IoError, slot: u64) -> Result<bool, Stopped> {
        let silent = now_ns() - self.last_good_ns;
        if silent > self_link_loss(self) {
            return Err(Stopped::Fault(Fault {
                reason: format!(
                    "link lost: no good reply from {} for {:.0} ms (limit {:.0} ms); last error: {e}",
                    self.client.address(),
                    silent as f64 / 1e6,
                    self.report.link_loss_ms
                ),
                time: self.time_of(slot),
                slot,
            }));
        }
        Ok(false)
    }

    fn publish(&mut self, slot: u64, info: CycleInfo, measurement: Option<&[f64]>) {
        let mut s = self.shared.lock();
        while s.cycles.len() < slot as usize {
            s.cycles.push(SKIPPED);
        }
        s.cycles.push(info);
        if let Some(m) = measurement {
            s.measurement.copy_from_slice(m);
        }
        s.done = Some(slot);
        drop(s);
        self.shared.cv.notify_all();
    }

    /// Copies the master's command for slot `k` into `command` (waiting for it until the
    /// deadline when `wait`); Ok(true) when it had not come (the master is late and the last
    /// command is kept), Err when the master asked to stop.
    fn take_command(
        &self,
        k: u64,
        pacer: &Pacer,
        wait: bool,
        command: &mut [f64],
    ) -> Result<bool, Stopped> {
        let mut s = self.shared.lock();
        while wait && k > 0 && s.command_slot < k && s.finish.is_none() {
            let left = pacer.deadline(k) - now_ns();
            if left <= 0 {
                break;
            }
            s = self
                .shared
                .cv
                .wait_timeout(s, Duration::from_nanos(left as u64))
                .unwrap_or_else(|e| e.into_inner())
                .0;
        }
        if let Some(trigger) = &s.finish {
            return Err(Stopped::Finish(trigger.clone()));
        }
        command.copy_from_slice(&s.command);
        Ok(k > 0 && s.command_slot < k)
    }

    /// The cycles; returns the trigger of a normal stop, or why the link stopped itself.
    fn cycle_loop(&mut self) -> Result<String, Stopped> {
        match self.cycles() {
            Err(Stopped::Finish(trigger)) => Ok(trigger),
            other => other,
        }
    }

    fn cycles(&mut self) -> Result<String, Stopped> {
        let device = self.device.clone();
        let writes = writes_of(&device);
        let reads = reads_of(&device);
        let mut frame = self.plan.frame();
        let mut command = vec![0.0; writes.len()];
        let mut measurement = vec![0.0; reads.len()];
        let mut policy = Policy::new(&device);
        let period_ns = (self.options.period * 1e9).round() as i64;
        let pacer = Pacer::new(now_ns(), period_ns);
        let immediate = device.cycle.actuation == Actuation::Immediate;
        let exchange_ops = self.plan.exchange.clone();
        let write_ops = self.plan.write_ops.clone();
        let read_ops = self.plan.read_ops.clone();
        let mut k: u64 = 0;
        loop {
            // The command for this slot: in `immediate` mode written as soon as it arrives,
            // in `deadline` mode taken at the deadline.
            let mut io_ns = 0;
            let mut master_late = false;
            let mut ok = true;
            if immediate {
                master_late = self.take_command(k, &pacer, true, &mut command)?;
                let clamped = frame.put(&self.plan, &writes, &command);
                self.report.clamped_commands += u64::from(clamped.to_limits);
                if !master_late {
                    let t = now_ns();
                    ok = self.exchange(&write_ops, &mut frame, k)?;
                    io_ns += now_ns() - t;
                }
            }
            let wake = pacer.wait(k);
            if self
                .options
                .stop
                .as_ref()
                .is_some_and(|f| f.load(Ordering::Relaxed))
            {
                return Err(Stopped::Signal(self.time_of(k)));
            }
            if !immediate {
                master_late = self.take_command(k, &pacer, false, &mut command)?;
                let clamped = frame.put(&self.plan, &writes, &command);
                self.report.clamped_commands += u64::from(clamped.to_limits);
            }
            let t = now_ns();
            let ops = if immediate { &read_ops } else { &exchange_ops };
            let read_ok = self.exchange(ops, &mut frame, k)?;
            ok &= read_ok;
            let end = now_ns();
            io_ns += end - t;
            if read_ok {
                frame.get(&self.plan, &reads, &mut measurement);
                if let Some(what) = out_of_limits(&reads, &measurement) {
                    self.publish(
                        k,
                        CycleInfo {
                            lateness_us: wake.lateness_ns as f64 / 1e3,
                            io_us: io_ns as f64 / 1e3,
                            missed: false,
                        },
                        Some(&measurement),
                    );
                    return Err(Stopped::Fault(Fault {
                        reason: format!("measurement out of range: {what}"),
                        time: self.time_of(k),
                        slot: k,
                    }));
                }
            }
            let next = pacer.next_free(k + 1, end);
            let late = next > k + 1 || wake.lateness_ns >= period_ns;
            let missed = master_late || late;
            self.publish(
                k,
                CycleInfo {
                    lateness_us: wake.lateness_ns as f64 / 1e3,
                    io_us: io_ns as f64 / 1e3,
                    missed,
                },
                read_ok.then_some(measurement.as_slice()),
            );
            // Overruns caused by a failed request are the link-loss rule's to judge.
            let judged = if ok { missed } else { false };
            if let Some(reason) = policy.deadline(k, judged) {
                return Err(self.fault(reason, k));
            }
            if next > k + 1 {
                // Release the master through the skipped slots, then judge them.
                self.publish(next - 1, SKIPPED, None);
                for skipped in k + 1..next {
                    if let Some(reason) = policy.deadline(skipped, ok) {
                        return Err(self.fault(reason, skipped));
                    }
                }
            }
            k = next;
        }
    }
}

fn self_link_loss(w: &Worker) -> i64 {
    (w.report.link_loss_ms * 1e6) as i64
}
