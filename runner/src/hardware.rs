//! The runner's side of the hardware adapter (cargo feature `hardware`): [`HardwareUnit`], a
//! [`Unit`] that is a device behind Modbus TCP (the same variable names as the FMU it
//! replaces, so connections do not change), the stop signals that send a run's devices to
//! their safe state, the rig emulator's plant (an FMU stepped behind the Modbus server), and
//! the text of a dry run.
//!
//! Everything that talks Modbus lives in the `airmotor-hardware` crate; this file only fits
//! it to the master's `Unit` contract.

use crate::import::StepOutcome;
use crate::unit::{Direction, Port, PortType, Unit, UnitError, UnitReport, Value};
use airmotor_hardware::codec::DataType;
use airmotor_hardware::device::{Access, Device};
use airmotor_hardware::link::{CycleInfo, Link, LinkOptions, LinkReport, Stopped};
use airmotor_hardware::map::IoPlan;
use airmotor_hardware::server::Plant;
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

/// The per-cycle timing ports every hardware unit adds after its signals.
pub const TIMING_PORTS: [(&str, &str, &str); 3] = [
    (
        "rt_lateness_us",
        "us",
        "How late the link thread woke for this cycle's deadline",
    ),
    ("rt_io_us", "us", "Time spent in this cycle's requests"),
    (
        "rt_missed",
        "",
        "1 when the cycle missed its deadline (late, skipped, or no new command)",
    ),
];

static STOP: AtomicBool = AtomicBool::new(false);
static STOP_SIGNAL: AtomicI32 = AtomicI32::new(0);

fn on_stop_signal(signal: libc::c_int) {
    // Only atomics here: async-signal-safe.
    STOP_SIGNAL.store(signal, Ordering::Relaxed);
    STOP.store(true, Ordering::Relaxed);
}

/// Installs SIGINT / SIGTERM actions that raise the stop flag the link threads watch (they
/// then write the safe values and end the run); returns the flag. The actions are added to
/// the process's others (signal-hook's registry), so [`crate::interrupt`] sees the signal too.
pub fn install_stop_handler() -> &'static AtomicBool {
    static INSTALLED: std::sync::Once = std::sync::Once::new();
    INSTALLED.call_once(|| {
        for signal in [libc::SIGINT, libc::SIGTERM] {
            // SAFETY: the action only stores to atomics, which is async-signal-safe.
            let _ =
                unsafe { signal_hook::low_level::register(signal, move || on_stop_signal(signal)) };
        }
    });
    &STOP
}

/// The signal that raised the stop flag, if one did.
pub fn stop_signal() -> Option<i32> {
    match STOP_SIGNAL.load(Ordering::Relaxed) {
        0 => None,
        s => Some(s),
    }
}

/// Points `device` at `address` (`host:port`, IPv6 in brackets).
pub fn set_address(device: &mut Device, address: &str) -> Result<(), String> {
    let (host, port) = address
        .rsplit_once(':')
        .ok_or_else(|| format!("{address}: write HOST:PORT"))?;
    device.host = host.trim_matches(['[', ']']).to_owned();
    device.port = port
        .parse()
        .map_err(|_| format!("{address}: {port} is not a port number"))?;
    Ok(())
}

/// Where each port's value lives.
#[derive(Debug, Clone, Copy)]
enum Slot {
    Command(usize),
    Measurement(usize),
    Lateness,
    Io,
    Missed,
}

/// A device as a unit (see the module comment).
pub struct HardwareUnit {
    name: String,
    device: Arc<Device>,
    ports: Vec<Port>,
    slots: Vec<Slot>,
    options: LinkOptions,
    command: Vec<f64>,
    measurement: Vec<f64>,
    info: CycleInfo,
    start: f64,
    link: Option<Link>,
    stopped: Option<Stopped>,
    report: Option<LinkReport>,
}

fn kind(ty: DataType) -> PortType {
    if ty == DataType::Bool {
        PortType::Boolean
    } else {
        PortType::Float64
    }
}

impl HardwareUnit {
    /// The unit `name` for the device file `file` (at `address`, `host:port`, when given),
    /// for a run with period `period` s; nothing talks to the device until initialisation.
    pub fn new(
        name: &str,
        file: &Path,
        address: Option<&str>,
        period: f64,
        realtime: bool,
    ) -> Result<HardwareUnit, String> {
        let mut device = Device::load(file).map_err(|e| e.to_string())?;
        if let Some(a) = address {
            set_address(&mut device, a)?;
        }
        Ok(HardwareUnit::from_device(
            name,
            Arc::new(device),
            period,
            realtime,
        ))
    }

    /// The unit `name` for a checked device.
    pub fn from_device(name: &str, device: Arc<Device>, period: f64, realtime: bool) -> Self {
        let mut ports = Vec::new();
        let mut slots = Vec::new();
        for (access, direction) in [
            (Access::Write, Direction::Input),
            (Access::Read, Direction::Output),
        ] {
            for (i, s) in device
                .signals
                .iter()
                .filter(|s| s.access == access)
                .enumerate()
            {
                ports.push(Port {
                    name: s.name.clone(),
                    vr: ports.len() as u32,
                    ty: kind(s.codec.ty),
                    direction,
                    discrete: s.codec.ty == DataType::Bool,
                    start: s.safe.map(|v| v.to_string()),
                    unit: s.unit.clone(),
                    // A device clamps commands to its limits rather than refusing them.
                    min: None,
                    max: None,
                });
                slots.push(if access == Access::Write {
                    Slot::Command(i)
                } else {
                    Slot::Measurement(i)
                });
            }
        }
        for ((name, unit, _), slot) in
            TIMING_PORTS
                .iter()
                .zip([Slot::Lateness, Slot::Io, Slot::Missed])
        {
            ports.push(Port {
                name: (*name).into(),
                vr: ports.len() as u32,
                ty: PortType::Float64,
                direction: Direction::Output,
                discrete: true,
                start: None,
                unit: (!unit.is_empty()).then(|| (*unit).into()),
                min: None,
                max: None,
            });
            slots.push(slot);
        }
        let command = device.writes().map(|s| s.safe.unwrap_or(0.0)).collect();
        let measurement = vec![0.0; device.reads().count()];
        HardwareUnit {
            name: name.to_owned(),
            device,
            ports,
            slots,
            options: LinkOptions {
                period,
                realtime,
                stop: Some(&STOP),
            },
            command,
            measurement,
            info: CycleInfo {
                lateness_us: 0.0,
                io_us: 0.0,
                missed: false,
            },
            start: 0.0,
            link: None,
            stopped: None,
            report: None,
        }
    }

    /// The checked device.
    pub fn device(&self) -> &Device {
        &self.device
    }

    fn stop(&mut self, stopped: Stopped, t: f64) -> StepOutcome {
        if let Some(link) = &self.link {
            link.measurement(&mut self.measurement);
        }
        self.info = CycleInfo {
            lateness_us: f64::NAN,
            io_us: f64::NAN,
            missed: true,
        };
        self.stopped = Some(stopped);
        StepOutcome::Terminated { time: t }
    }

    fn finish(&mut self, trigger: &str) {
        if self.report.is_none()
            && let Some(link) = &mut self.link
        {
            self.report = Some(link.finish(trigger));
        }
    }
}

fn other(e: impl std::fmt::Display) -> UnitError {
    UnitError::Other(e.to_string())
}

impl Unit for HardwareUnit {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn feedthrough(&self, _output: usize) -> Vec<usize> {
        // A measurement never depends on the command of the same instant.
        Vec::new()
    }

    fn enter_initialization(
        &mut self,
        start: f64,
        _stop: Option<f64>,
        values: &[(usize, Value)],
    ) -> Result<(), UnitError> {
        for (port, value) in values {
            match (self.slots[*port], value) {
                (Slot::Command(i), Value::Number(x)) => self.command[i] = *x,
                _ => {
                    return Err(other(format!(
                        "{}.{}: only a written signal takes a start value (the first command)",
                        self.name, self.ports[*port].name
                    )));
                }
            }
        }
        self.start = start;
        let link = Link::open(self.device.clone(), self.options.clone()).map_err(other)?;
        self.measurement.copy_from_slice(link.initial());
        self.link = Some(link);
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        if self.options.realtime {
            // The master's thread posts the commands: under --realtime it runs SCHED_FIFO too,
            // one priority below the link thread (the FMUs it steps run there as well).
            airmotor_hardware::pacer::setup_thread_at(
                true,
                airmotor_hardware::pacer::FIFO_PRIORITY - 1,
            );
        }
        let link = self.link.as_mut().expect("initialised");
        match link.start(self.start, &self.command) {
            Ok(info) => {
                self.info = info;
                link.measurement(&mut self.measurement);
                Ok(())
            }
            Err(stopped) => {
                let why = match &stopped {
                    Stopped::Fault(f) => f.reason.clone(),
                    Stopped::Signal(_) => "a stop signal".into(),
                    Stopped::Finish(t) => t.clone(),
                };
                self.stopped = Some(stopped);
                Err(other(format!(
                    "the device stopped the run at its first cycle: {why}"
                )))
            }
        }
    }

    fn set_numbers(&mut self, ports: &[usize], values: &[f64]) -> Result<(), UnitError> {
        for (&p, &v) in ports.iter().zip(values) {
            if let Slot::Command(i) = self.slots[p] {
                self.command[i] = v;
            }
        }
        Ok(())
    }

    fn get_numbers(&mut self, ports: &[usize], out: &mut [f64]) -> Result<(), UnitError> {
        for (&p, o) in ports.iter().zip(out) {
            *o = match self.slots[p] {
                Slot::Command(i) => self.command[i],
                Slot::Measurement(i) => self.measurement[i],
                Slot::Lateness => self.info.lateness_us,
                Slot::Io => self.info.io_us,
                Slot::Missed => f64::from(u8::from(self.info.missed)),
            };
        }
        Ok(())
    }

    fn get_texts(&mut self, _ports: &[usize]) -> Result<Vec<String>, UnitError> {
        Err(other(format!(
            "{}: a device has no String variables",
            self.name
        )))
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, UnitError> {
        if self.stopped.is_some() {
            return Ok(StepOutcome::Terminated { time: t });
        }
        let period = self.options.period;
        let slot = ((t + h - self.start) / period - 1e-6).ceil().max(1.0) as u64;
        let link = self.link.as_mut().expect("initialised");
        match link.step(slot, &self.command, &mut self.measurement) {
            Ok(info) => {
                self.info = info;
                Ok(StepOutcome::Completed)
            }
            Err(stopped) => Ok(self.stop(stopped, t + h)),
        }
    }

    fn terminate(&mut self) -> Result<(), UnitError> {
        let trigger = match &self.stopped {
            Some(Stopped::Fault(f)) => format!("fault: {}", f.reason),
            Some(Stopped::Signal(_)) => "stop signal".into(),
            Some(Stopped::Finish(t)) => t.clone(),
            None => "end of run".into(),
        };
        self.finish(&trigger);
        Ok(())
    }

    fn always_recorded(&self) -> Vec<usize> {
        (self.ports.len() - TIMING_PORTS.len()..self.ports.len()).collect()
    }

    fn report(&mut self) -> Option<UnitReport> {
        self.finish("end of run");
        let report = self.report.as_ref()?;
        let (valid, reason, time) = match &self.stopped {
            Some(Stopped::Fault(f)) => (false, Some(f.reason.clone()), Some(f.time)),
            Some(Stopped::Signal(t)) => (
                false,
                Some(match stop_signal() {
                    Some(libc::SIGINT) => "stopped by SIGINT".to_owned(),
                    Some(libc::SIGTERM) => "stopped by SIGTERM".to_owned(),
                    _ => "stopped by a signal".to_owned(),
                }),
                Some(*t),
            ),
            _ => (true, None, None),
        };
        let safe_ok = report
            .safe_state
            .as_ref()
            .is_some_and(|s| s.written && s.read_back != Some(false));
        let (valid, reason) = if valid && !safe_ok {
            (
                false,
                Some("the safe values were not confirmed by the device".to_owned()),
            )
        } else {
            (valid, reason)
        };
        Some(UnitReport {
            unit: self.name.clone(),
            valid,
            reason,
            time,
            details: serde_json::to_value(report).unwrap_or_default(),
        })
    }
}

/// The text of a dry run for one device: where it is, the requests of a cycle, the signals.
pub fn describe(unit: &str, device: &Device, period: f64) -> String {
    let plan = IoPlan::new(device);
    let ops = match device.cycle.actuation {
        airmotor_hardware::device::Actuation::Deadline => plan.exchange.clone(),
        airmotor_hardware::device::Actuation::Immediate => {
            let mut v = plan.write_ops.clone();
            v.extend(&plan.read_ops);
            v
        }
    };
    let mut text = format!(
        "unit `{unit}`: device {} at {} (unit id {}), period {} ms, actuation {:?}, link loss after {} ms\n  each cycle: {}\n",
        device.file.display(),
        device.address(),
        device.unit_id,
        period * 1000.0,
        device.cycle.actuation,
        device.link_loss(period) * 1000.0,
        plan.describe(&ops).join("; ")
    );
    for s in &device.signals {
        let ty = format!("{:?}", s.codec.ty).to_lowercase();
        let order = if s.codec.ty.width() == 2 {
            format!(" {:?}", s.codec.order).to_lowercase()
        } else {
            String::new()
        };
        text.push_str(&format!(
            "  {:<5} {:<16} {} {} {ty}{order}, value = {} + {} * raw{}{}{}\n",
            if s.access == Access::Write {
                "write"
            } else {
                "read"
            },
            s.name,
            s.table.name(),
            s.address,
            s.codec.offset,
            s.codec.gain,
            s.unit
                .as_deref()
                .map(|u| format!(" {u}"))
                .unwrap_or_default(),
            s.limits
                .map(|[a, b]| format!(", limits [{a}, {b}]"))
                .unwrap_or_default(),
            s.safe.map(|v| format!(", safe {v}")).unwrap_or_default(),
        ));
    }
    text
}

/// A plant FMU (any unit) behind the emulator's server: the device's write signals are its
/// inputs and its read signals its outputs, matched by name.
pub struct UnitPlant {
    unit: Box<dyn Unit>,
    inputs: Vec<usize>,
    outputs: Vec<usize>,
}

impl UnitPlant {
    /// Matches `device`'s signals to `unit`'s variables and initialises it at time 0 with
    /// `values`.
    pub fn new(
        mut unit: Box<dyn Unit>,
        device: &Device,
        values: &[(usize, Value)],
    ) -> Result<UnitPlant, String> {
        let find = |name: &str, direction: Direction| {
            let ports = unit.ports();
            match ports.iter().position(|p| p.name == name) {
                Some(i) if ports[i].direction == direction => Ok(i),
                Some(_) => Err(format!(
                    "device signal `{name}`: the FMU's `{name}` is not an {}",
                    if direction == Direction::Input {
                        "input"
                    } else {
                        "output"
                    }
                )),
                None => {
                    let hint =
                        crate::scenario::closest(name, ports.iter().map(|p| p.name.as_str()))
                            .map(|c| format!(" (did you mean `{c}`?)"))
                            .unwrap_or_default();
                    Err(format!(
                        "device signal `{name}` is not a variable of the FMU{hint}"
                    ))
                }
            }
        };
        let inputs = device
            .writes()
            .map(|s| find(&s.name, Direction::Input))
            .collect::<Result<Vec<_>, _>>()?;
        let outputs = device
            .reads()
            .map(|s| find(&s.name, Direction::Output))
            .collect::<Result<Vec<_>, _>>()?;
        unit.enter_initialization(0.0, None, values)
            .map_err(|e| e.to_string())?;
        let safe: Vec<f64> = device.writes().map(|s| s.safe.unwrap_or(0.0)).collect();
        if !inputs.is_empty() {
            unit.set_numbers(&inputs, &safe)
                .map_err(|e| e.to_string())?;
        }
        unit.exit_initialization().map_err(|e| e.to_string())?;
        Ok(UnitPlant {
            unit,
            inputs,
            outputs,
        })
    }
}

impl Plant for UnitPlant {
    fn outputs(&mut self, out: &mut [f64]) -> Result<(), String> {
        self.unit
            .get_numbers(&self.outputs, out)
            .map_err(|e| e.to_string())
    }

    fn step(&mut self, t: f64, h: f64, inputs: &[f64], out: &mut [f64]) -> Result<(), String> {
        if !self.inputs.is_empty() {
            self.unit
                .set_numbers(&self.inputs, inputs)
                .map_err(|e| e.to_string())?;
        }
        match self.unit.do_step(t, h).map_err(|e| e.to_string())? {
            StepOutcome::Completed => {}
            other => return Err(format!("the plant FMU stopped: {other:?}")),
        }
        self.outputs(out)
    }
}
