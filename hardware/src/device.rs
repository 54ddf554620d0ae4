//! The device file (TOML): where the remote IO is, how each signal sits in its registers and
//! scales to engineering units, its limits and safe values, the fault policy, and the module's
//! own watchdog. [`Device::load`] checks all of it before anything talks to the device; every
//! error names the file, line and column, and what would be right.

use crate::codec::{Codec, DataType, WordOrder};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A device-file error: where in which file, and what is wrong.
#[derive(Debug, thiserror::Error)]
#[error("{file}:{line}:{column}: {message}", file = .file.display())]
pub struct DeviceError {
    /// The device file.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong, naming the key.
    pub message: String,
}

/// A Modbus data table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Table {
    /// Read/write bits (FC 1, 5, 15).
    Coil,
    /// Read-only bits (FC 2).
    Discrete,
    /// Read/write 16-bit registers (FC 3, 6, 16, 23).
    Holding,
    /// Read-only 16-bit registers (FC 4).
    Input,
}

impl Table {
    /// Whether the table holds bits.
    pub fn is_bits(self) -> bool {
        matches!(self, Table::Coil | Table::Discrete)
    }

    /// Whether a client can write it.
    pub fn is_writable(self) -> bool {
        matches!(self, Table::Coil | Table::Holding)
    }

    /// The name used in the device file.
    pub fn name(self) -> &'static str {
        match self {
            Table::Coil => "coil",
            Table::Discrete => "discrete",
            Table::Holding => "holding",
            Table::Input => "input",
        }
    }
}

/// Which way a signal goes, seen from the host.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Access {
    /// The host writes it every cycle (a command: an input of the unit).
    Write,
    /// The host reads it every cycle (a measurement: an output of the unit).
    Read,
}

/// When a cycle's command reaches the device.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Actuation {
    /// With the next deadline's exchange: one request per cycle (FC 23 where allowed), the
    /// process-image cycle of a PLC; the command acts one period later than in simulation.
    #[default]
    Deadline,
    /// As soon as the step hands it over, then the measurement at the deadline: two requests
    /// per cycle, the same timing as the simulated plant.
    Immediate,
}

fn default_port() -> u16 {
    502
}
fn default_unit_id() -> u8 {
    1
}
fn default_connect_ms() -> f64 {
    1000.0
}
fn yes() -> bool {
    true
}

/// The `[connection]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectionSpec {
    /// Host name or address.
    pub host: Spanned<String>,
    /// TCP port (default 502).
    #[serde(default = "default_port")]
    pub port: u16,
    /// Modbus unit identifier (default 1).
    #[serde(default = "default_unit_id")]
    pub unit_id: u8,
    /// TCP connect timeout, ms (default 1000).
    #[serde(default = "default_connect_ms")]
    pub connect_timeout_ms: f64,
    /// Per-request timeout, ms (default: one period of the run).
    pub request_timeout_ms: Option<Spanned<f64>>,
}

/// The `[cycle]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CycleSpec {
    /// Whether the device accepts FC 23 (read/write multiple registers).
    #[serde(default = "yes")]
    pub read_write_multiple: bool,
    /// `deadline` (default) or `immediate`.
    #[serde(default)]
    pub actuation: Actuation,
}

impl Default for CycleSpec {
    fn default() -> Self {
        CycleSpec {
            read_write_multiple: true,
            actuation: Actuation::Deadline,
        }
    }
}

fn five() -> u32 {
    5
}
fn ten_percent() -> f64 {
    10.0
}
fn two_hundred() -> u32 {
    200
}
fn twenty() -> u32 {
    20
}

/// The `[faults]` table: when a run stops itself.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FaultSpec {
    /// Link loss: no good reply for this long, ms (default: the longer of 5 periods and 100 ms).
    pub link_loss_ms: Option<f64>,
    /// Abort after this many consecutive missed deadlines (default 5).
    #[serde(default = "five")]
    pub max_consecutive_misses: u32,
    /// Abort when more than this percentage of the last `window` cycles missed (default 10).
    #[serde(default = "ten_percent")]
    pub max_miss_percent: f64,
    /// The window of the percentage, cycles (default 200).
    #[serde(default = "two_hundred")]
    pub window: u32,
    /// Misses in the first cycles are counted but do not trip (default 20).
    #[serde(default = "twenty")]
    pub ignore_first: u32,
}

impl Default for FaultSpec {
    fn default() -> Self {
        FaultSpec {
            link_loss_ms: None,
            max_consecutive_misses: five(),
            max_miss_percent: ten_percent(),
            window: two_hundred(),
            ignore_first: twenty(),
        }
    }
}

fn thousand() -> f64 {
    1000.0
}

/// The `[safe_state]` table.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SafeStateSpec {
    /// Read the safe values back after writing them (default true).
    #[serde(default = "yes")]
    pub read_back: bool,
    /// Keep trying to reach the device for this long when it does not answer, ms (default 1000).
    #[serde(default = "thousand")]
    pub retry_ms: f64,
}

impl Default for SafeStateSpec {
    fn default() -> Self {
        SafeStateSpec {
            read_back: true,
            retry_ms: thousand(),
        }
    }
}

/// One register or bit written to configure the module.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RegisterWrite {
    /// `holding` or `coil`.
    pub table: Spanned<Table>,
    /// Protocol address (0-based).
    pub address: Spanned<u16>,
    /// Raw value (0 or 1 for a coil).
    pub value: Spanned<u16>,
    /// What the write does, for the reader.
    #[serde(default)]
    pub description: Option<String>,
}

/// The `[watchdog]` table: the module's own communication watchdog (WAGO / ADAM style), so it
/// goes to its safe outputs even when the host dies.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WatchdogSpec {
    /// Written once, after the configuration is checked and before the first cycle.
    #[serde(default)]
    pub setup: Vec<RegisterWrite>,
    /// Written after the safe state at a normal end (e.g. to disarm the watchdog).
    #[serde(default)]
    pub teardown: Vec<RegisterWrite>,
}

/// A `[[signal]]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignalSpec {
    /// Variable name (the unit's port; the same as the FMU's).
    pub name: Spanned<String>,
    /// `write` (a command) or `read` (a measurement).
    pub access: Spanned<Access>,
    /// `holding`, `input`, `coil` or `discrete`.
    pub table: Spanned<Table>,
    /// Protocol address (0-based: holding register 40001 is address 0).
    pub address: Spanned<u16>,
    /// Raw type (default `u16` for registers, `bool` for bits).
    #[serde(rename = "type")]
    pub ty: Option<Spanned<DataType>>,
    /// Byte order of 32-bit types (default `abcd`).
    pub word_order: Option<Spanned<WordOrder>>,
    /// Engineering units per raw count (default 1).
    pub gain: Option<Spanned<f64>>,
    /// Engineering value at raw 0 (default 0).
    pub offset: Option<Spanned<f64>>,
    /// The engineering unit.
    #[serde(default)]
    pub unit: Option<String>,
    /// `[min, max]` in engineering units: commands are clamped, measurements outside trip the run.
    pub limits: Option<Spanned<[f64; 2]>>,
    /// The value written on every stop (required for `write` signals).
    pub safe: Option<Spanned<f64>>,
    /// What the signal is, for the reader.
    #[serde(default)]
    pub description: Option<String>,
}

/// A whole device file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeviceFile {
    /// One line about the device.
    #[serde(default)]
    pub description: Option<String>,
    /// Where it is.
    pub connection: ConnectionSpec,
    /// How a cycle talks to it.
    #[serde(default)]
    pub cycle: CycleSpec,
    /// When a run stops itself.
    #[serde(default)]
    pub faults: FaultSpec,
    /// The safe state.
    #[serde(default)]
    pub safe_state: SafeStateSpec,
    /// The module's watchdog.
    #[serde(default)]
    pub watchdog: Option<WatchdogSpec>,
    /// The signals.
    #[serde(rename = "signal", default)]
    pub signals: Vec<SignalSpec>,
}

/// One checked signal.
#[derive(Debug, Clone, Serialize)]
pub struct Signal {
    /// Variable name.
    pub name: String,
    /// Direction.
    pub access: Access,
    /// Table.
    pub table: Table,
    /// First address.
    pub address: u16,
    /// Type, byte order and scaling.
    pub codec: Codec,
    /// Engineering unit.
    pub unit: Option<String>,
    /// Limits in engineering units.
    pub limits: Option<[f64; 2]>,
    /// Safe value (write signals).
    pub safe: Option<f64>,
    /// Description.
    pub description: Option<String>,
}

impl Signal {
    /// Registers (or bits) it occupies.
    pub fn width(&self) -> u16 {
        self.codec.ty.width()
    }
}

/// A checked device.
#[derive(Debug, Clone)]
pub struct Device {
    /// The file it came from.
    pub file: PathBuf,
    /// Description.
    pub description: Option<String>,
    /// Host.
    pub host: String,
    /// Port.
    pub port: u16,
    /// Unit identifier.
    pub unit_id: u8,
    /// Connect timeout, s.
    pub connect_timeout: f64,
    /// Per-request timeout, s (None: one period).
    pub request_timeout: Option<f64>,
    /// Cycle options.
    pub cycle: CycleSpec,
    /// Fault policy.
    pub faults: FaultSpec,
    /// Safe-state options.
    pub safe_state: SafeStateSpec,
    /// Watchdog configuration.
    pub watchdog: Option<WatchdogSpec>,
    /// Signals in file order.
    pub signals: Vec<Signal>,
}

/// Line and column (1-based) of byte offset `at` in `text`.
pub(crate) fn position(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at.min(text.len())];
    let line = 1 + before.bytes().filter(|&b| b == b'\n').count();
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

struct Checker<'a> {
    file: &'a Path,
    text: &'a str,
}

impl Checker<'_> {
    fn error(&self, span: std::ops::Range<usize>, message: impl Into<String>) -> DeviceError {
        let (line, column) = position(self.text, span.start);
        DeviceError {
            file: self.file.to_owned(),
            line,
            column,
            message: message.into(),
        }
    }
}

impl Device {
    /// Reads and checks a device file.
    pub fn load(file: &Path) -> Result<Device, DeviceError> {
        let text = std::fs::read_to_string(file).map_err(|e| DeviceError {
            file: file.to_owned(),
            line: 1,
            column: 1,
            message: format!("cannot read the device file: {e}"),
        })?;
        Device::parse(file, &text)
    }

    /// Parses and checks device-file text (`file` names it in errors).
    pub fn parse(file: &Path, text: &str) -> Result<Device, DeviceError> {
        let c = Checker { file, text };
        let spec: DeviceFile = toml::from_str(text)
            .map_err(|e| c.error(e.span().unwrap_or(0..0), e.message().trim().to_owned()))?;
        check(&c, spec)
    }

    /// `host:port`.
    pub fn address(&self) -> String {
        if self.host.contains(':') {
            format!("[{}]:{}", self.host, self.port)
        } else {
            format!("{}:{}", self.host, self.port)
        }
    }

    /// The signals the host writes, in file order.
    pub fn writes(&self) -> impl Iterator<Item = &Signal> {
        self.signals.iter().filter(|s| s.access == Access::Write)
    }

    /// The signals the host reads, in file order.
    pub fn reads(&self) -> impl Iterator<Item = &Signal> {
        self.signals.iter().filter(|s| s.access == Access::Read)
    }

    /// The signal named `name`.
    pub fn signal(&self, name: &str) -> Option<&Signal> {
        self.signals.iter().find(|s| s.name == name)
    }

    /// The link-loss time for a run with period `period` s.
    pub fn link_loss(&self, period: f64) -> f64 {
        self.faults
            .link_loss_ms
            .map(|ms| ms / 1000.0)
            .unwrap_or_else(|| (5.0 * period).max(0.1))
    }
}

fn finite_positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

fn check(c: &Checker<'_>, spec: DeviceFile) -> Result<Device, DeviceError> {
    let conn = &spec.connection;
    if conn.host.get_ref().trim().is_empty() {
        return Err(c.error(conn.host.span(), "host = \"\": name the device's address"));
    }
    if !finite_positive(conn.connect_timeout_ms) {
        let at = c.text.find("connect_timeout_ms").unwrap_or(0);
        return Err(c.error(
            at..at,
            format!(
                "connect_timeout_ms = {}: must be > 0",
                conn.connect_timeout_ms
            ),
        ));
    }
    if let Some(t) = &conn.request_timeout_ms
        && !finite_positive(*t.get_ref())
    {
        return Err(c.error(
            t.span(),
            format!("request_timeout_ms = {}: must be > 0", t.get_ref()),
        ));
    }
    let f = &spec.faults;
    let faults_at = c.text.find("[faults]").unwrap_or(0);
    if let Some(ms) = f.link_loss_ms
        && !finite_positive(ms)
    {
        return Err(c.error(
            faults_at..faults_at,
            format!("link_loss_ms = {ms}: must be > 0"),
        ));
    }
    if f.max_consecutive_misses == 0 {
        return Err(c.error(
            faults_at..faults_at,
            "max_consecutive_misses = 0: a run would stop at its first miss; give 1 or more",
        ));
    }
    if !(f.max_miss_percent > 0.0 && f.max_miss_percent <= 100.0) || f.window == 0 {
        return Err(c.error(
            faults_at..faults_at,
            format!(
                "max_miss_percent = {} over window = {}: give a percentage in (0, 100] over 1 or more cycles",
                f.max_miss_percent, f.window
            ),
        ));
    }
    if !(spec.safe_state.retry_ms.is_finite() && spec.safe_state.retry_ms >= 0.0) {
        let at = c.text.find("retry_ms").unwrap_or(0);
        return Err(c.error(
            at..at,
            format!("retry_ms = {}: must be >= 0", spec.safe_state.retry_ms),
        ));
    }
    if spec.signals.is_empty() {
        return Err(c.error(
            0..0,
            "the device has no [[signal]]: give at least one, with name, access, table and address",
        ));
    }
    let mut signals: Vec<Signal> = Vec::new();
    // (table, first, end, name, span) of everything that occupies an address.
    let mut used: Vec<(Table, u32, u32, String)> = Vec::new();
    for s in &spec.signals {
        let name = s.name.get_ref();
        let span = s.name.span();
        if !name
            .chars()
            .next()
            .is_some_and(|ch| ch.is_ascii_alphabetic())
            || !name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
        {
            return Err(c.error(
                span,
                format!("name = \"{name}\": use letters, digits and `_`, starting with a letter"),
            ));
        }
        if signals.iter().any(|o| &o.name == name) {
            return Err(c.error(
                span,
                format!("name = \"{name}\": two signals have this name"),
            ));
        }
        let table = *s.table.get_ref();
        let access = *s.access.get_ref();
        if access == Access::Write && !table.is_writable() {
            return Err(c.error(
                s.table.span(),
                format!(
                    "signal `{name}`: a `write` signal needs a writable table (`holding` or `coil`), not `{}`",
                    table.name()
                ),
            ));
        }
        let ty = match &s.ty {
            Some(t) => *t.get_ref(),
            None if table.is_bits() => DataType::Bool,
            None => DataType::U16,
        };
        let ty_span = s.ty.as_ref().map(Spanned::span).unwrap_or(span.clone());
        if table.is_bits() != (ty == DataType::Bool) {
            return Err(c.error(
                ty_span,
                if table.is_bits() {
                    format!(
                        "signal `{name}`: a `{}` holds one bit: type = \"bool\"",
                        table.name()
                    )
                } else {
                    format!(
                        "signal `{name}`: type = \"bool\" needs a `coil` or `discrete` table, not `{}`",
                        table.name()
                    )
                },
            ));
        }
        if let Some(order) = &s.word_order
            && ty.width() != 2
        {
            return Err(c.error(
                order.span(),
                format!("signal `{name}`: word_order applies to u32, i32 and f32, not {ty:?}")
                    .replace("U16", "u16")
                    .replace("I16", "i16")
                    .replace("Bool", "bool"),
            ));
        }
        let gain = s.gain.as_ref().map_or(1.0, |g| *g.get_ref());
        let offset = s.offset.as_ref().map_or(0.0, |o| *o.get_ref());
        if ty == DataType::Bool && (s.gain.is_some() || s.offset.is_some()) {
            let at = s.gain.as_ref().or(s.offset.as_ref()).map(Spanned::span);
            return Err(c.error(
                at.unwrap_or(span.clone()),
                format!("signal `{name}`: a bit has no gain or offset (its value is 0 or 1)"),
            ));
        }
        if !(gain.is_finite() && gain != 0.0) {
            let at = s.gain.as_ref().map(Spanned::span).unwrap_or(span.clone());
            return Err(c.error(
                at,
                format!("signal `{name}`: gain = {gain} must be finite and not 0"),
            ));
        }
        if !offset.is_finite() {
            let at = s.offset.as_ref().map(Spanned::span).unwrap_or(span.clone());
            return Err(c.error(
                at,
                format!("signal `{name}`: offset = {offset} must be finite"),
            ));
        }
        let codec = Codec {
            ty,
            order: s
                .word_order
                .as_ref()
                .map_or(WordOrder::Abcd, |o| *o.get_ref()),
            gain,
            offset,
        };
        let limits = s.limits.as_ref().map(|l| *l.get_ref());
        if let (Some([lo, hi]), Some(at)) = (limits, s.limits.as_ref().map(Spanned::span))
            && !(lo.is_finite() && hi.is_finite() && lo < hi)
        {
            return Err(c.error(
                at,
                format!("signal `{name}`: limits = [{lo}, {hi}]: give [min, max] with min < max"),
            ));
        }
        // The engineering range the raw type can carry.
        let (rlo, rhi) = ty.raw_range();
        let (elo, ehi) = {
            let (a, b) = (codec.to_value(rlo), codec.to_value(rhi));
            (a.min(b), a.max(b))
        };
        if let (Some([lo, hi]), Some(at)) = (limits, s.limits.as_ref().map(Spanned::span))
            && access == Access::Write
            && (lo < elo - 1e-9 * elo.abs() || hi > ehi + 1e-9 * ehi.abs())
        {
            return Err(c.error(
                at,
                format!(
                    "signal `{name}`: limits = [{lo}, {hi}] reach past what a {} with gain {gain} and offset {offset} can carry ([{elo}, {ehi}])",
                    format!("{ty:?}").to_lowercase()
                ),
            ));
        }
        let safe = s.safe.as_ref().map(|v| *v.get_ref());
        match (access, &s.safe) {
            (Access::Write, None) => {
                return Err(c.error(
                    span,
                    format!(
                        "signal `{name}` is written but has no safe value: add `safe = VALUE` (what the device must hold when the run stops, e.g. the valve's vent command)"
                    ),
                ));
            }
            (Access::Read, Some(v)) => {
                return Err(c.error(
                    v.span(),
                    format!(
                        "signal `{name}` is read, not written: a safe value applies to `write` signals only"
                    ),
                ));
            }
            (Access::Write, Some(v)) => {
                let x = *v.get_ref();
                let inside = limits.is_none_or(|[lo, hi]| x >= lo && x <= hi);
                if !x.is_finite() || !inside || x < elo || x > ehi {
                    return Err(c.error(
                        v.span(),
                        format!(
                            "signal `{name}`: safe = {x} lies outside its limits {}",
                            match limits {
                                Some([lo, hi]) => format!("[{lo}, {hi}]"),
                                None => format!("(the type carries [{elo}, {ehi}])"),
                            }
                        ),
                    ));
                }
                let (raw, _) = codec.to_raw(x);
                if (codec.to_value(raw) - x).abs() > 1e-9 * x.abs().max(1.0) && ty.is_integer() {
                    return Err(c.error(
                        v.span(),
                        format!(
                            "signal `{name}`: safe = {x} is not a whole number of raw counts (gain {gain}, offset {offset}); the nearest is {}",
                            codec.to_value(raw)
                        ),
                    ));
                }
            }
            (Access::Read, None) => {}
        }
        let address = *s.address.get_ref();
        let end = u32::from(address) + u32::from(ty.width());
        if end > 65536 {
            return Err(c.error(
                s.address.span(),
                format!(
                    "signal `{name}`: address {address} + {} registers passes 65535",
                    ty.width()
                ),
            ));
        }
        if let Some((_, a, b, other)) = used
            .iter()
            .find(|(t, a, b, _)| *t == table && u32::from(address) < *b && end > *a)
        {
            let span = |a: u32, b: u32| {
                if b == a + 1 {
                    format!("{} {a}", table.name())
                } else {
                    format!("{} {a}..{}", table.name(), b - 1)
                }
            };
            return Err(c.error(
                s.address.span(),
                format!(
                    "signal `{name}`: {} overlaps `{other}` ({})",
                    span(u32::from(address), end),
                    span(*a, *b)
                ),
            ));
        }
        used.push((table, u32::from(address), end, name.clone()));
        signals.push(Signal {
            name: name.clone(),
            access,
            table,
            address,
            codec,
            unit: s.unit.clone(),
            limits,
            safe,
            description: s.description.clone(),
        });
    }
    if let Some(w) = &spec.watchdog {
        for r in w.setup.iter().chain(&w.teardown) {
            let table = *r.table.get_ref();
            if !table.is_writable() {
                return Err(c.error(
                    r.table.span(),
                    format!(
                        "watchdog: table = \"{}\" is read-only; a watchdog is configured through `holding` or `coil`",
                        table.name()
                    ),
                ));
            }
            if table.is_bits() && *r.value.get_ref() > 1 {
                return Err(c.error(
                    r.value.span(),
                    format!("watchdog: a coil takes 0 or 1, not {}", r.value.get_ref()),
                ));
            }
            let a = u32::from(*r.address.get_ref());
            if let Some((_, _, _, other)) = used
                .iter()
                .find(|(t, lo, hi, _)| *t == table && a >= *lo && a < *hi)
            {
                return Err(c.error(
                    r.address.span(),
                    format!(
                        "watchdog: {} {a} is signal `{other}`'s register; configuration registers must be separate",
                        table.name()
                    ),
                ));
            }
        }
    }
    let writes: Vec<&Signal> = signals
        .iter()
        .filter(|s| s.access == Access::Write)
        .collect();
    if writes.is_empty() && spec.watchdog.is_none() {
        // A read-only device is fine (a sensor box); nothing to make safe.
    }
    Ok(Device {
        file: c.file.to_owned(),
        description: spec.description,
        host: conn.host.get_ref().trim().to_owned(),
        port: conn.port,
        unit_id: conn.unit_id,
        connect_timeout: conn.connect_timeout_ms / 1000.0,
        request_timeout: conn
            .request_timeout_ms
            .as_ref()
            .map(|t| t.get_ref() / 1000.0),
        cycle: spec.cycle,
        faults: spec.faults,
        safe_state: spec.safe_state,
        watchdog: spec.watchdog,
        signals,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
[connection]
host = "127.0.0.1"
port = 5020

[[signal]]
name = "valve_command"
access = "write"
table = "holding"
address = 0
type = "i16"
limits = [-4095, 4095]
safe = 0

[[signal]]
name = "adc_speed"
access = "read"
table = "holding"
address = 1

[[signal]]
name = "speed"
access = "read"
table = "input"
address = 0
type = "f32"
word_order = "cdab"
"#;

    fn error(text: &str) -> String {
        Device::parse(Path::new("dev.toml"), text)
            .expect_err("accepted")
            .to_string()
    }

    #[test]
    fn a_good_file_loads() {
        let d = Device::parse(Path::new("dev.toml"), GOOD).expect("good");
        assert_eq!(d.address(), "127.0.0.1:5020");
        assert_eq!(d.signals.len(), 3);
        assert_eq!(d.signal("speed").unwrap().codec.order, WordOrder::Cdab);
        assert_eq!(d.writes().count(), 1);
        assert_eq!(d.link_loss(0.01), 0.1);
        assert_eq!(d.link_loss(0.1), 0.5);
    }

    #[test]
    fn mistakes_are_named_with_their_place() {
        let e = error(&GOOD.replace("safe = 0\n", ""));
        assert!(
            e.starts_with("dev.toml:7:8: signal `valve_command` is written but has no safe value"),
            "{e}"
        );
        let e = error(&GOOD.replace("address = 1", "address = 0"));
        assert!(
            e.contains(
                "dev.toml:19:11: signal `adc_speed`: holding 0 overlaps `valve_command` (holding 0)"
            ),
            "{e}"
        );
        let e = error(&GOOD.replace("table = \"input\"", "table = \"holding\""));
        assert!(
            e.contains("signal `speed`: holding 0..1 overlaps `valve_command`"),
            "{e}"
        );
        let e = error(&GOOD.replace("safe = 0", "safe = 5000"));
        assert!(
            e.contains("safe = 5000 lies outside its limits [-4095, 4095]"),
            "{e}"
        );
        let e = error(&GOOD.replace("type = \"f32\"", "type = \"f64\""));
        assert!(e.contains("dev.toml:26:8: unknown variant `f64`"), "{e}");
        let e = error(&GOOD.replace("port = 5020", "port = 5020\nspeed = 1"));
        assert!(e.contains("unknown field `speed`"), "{e}");
        let e = error(&GOOD.replace(
            "table = \"holding\"\naddress = 0",
            "table = \"input\"\naddress = 9",
        ));
        assert!(e.contains("a `write` signal needs a writable table"), "{e}");
        let e = error(&GOOD.replace("type = \"i16\"", "type = \"bool\""));
        assert!(
            e.contains("type = \"bool\" needs a `coil` or `discrete` table"),
            "{e}"
        );
        let e = error(&GOOD.replace("type = \"i16\"", "type = \"i16\"\ngain = 0.0"));
        assert!(e.contains("gain = 0 must be finite and not 0"), "{e}");
        let e = error(&GOOD.replace("limits = [-4095, 4095]", "limits = [-40000, 4095]"));
        assert!(e.contains("reach past what a i16"), "{e}");
        let e = error(
            &GOOD
                .replace("type = \"i16\"", "type = \"i16\"\ngain = 2.0")
                .replace("safe = 0", "safe = 3"),
        );
        assert!(
            e.contains(
                "safe = 3 is not a whole number of raw counts (gain 2, offset 0); the nearest is 4"
            ),
            "{e}"
        );
        let e = error(
            &GOOD
                .replace("word_order = \"cdab\"", "")
                .replace("type = \"i16\"", "type = \"i16\"\nword_order = \"cdab\""),
        );
        assert!(
            e.contains("word_order applies to u32, i32 and f32, not i16"),
            "{e}"
        );
        let e = error(&format!(
            "{GOOD}\n[watchdog]\nsetup = [{{ table = \"holding\", address = 1, value = 10 }}]\n"
        ));
        assert!(
            e.contains("watchdog: holding 1 is signal `adc_speed`'s register"),
            "{e}"
        );
    }
}
