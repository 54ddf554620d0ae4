//! `airmotor rig serve` (the rig emulator: a plant FMU stepped in real time behind a Modbus
//! TCP server) and `airmotor rig probe` (round-trip times of a device), at the CLI edge.

use crate::RigCommand;
use airmotor_hardware::device::Device;
use airmotor_hardware::probe::probe;
use airmotor_hardware::server::{Image, Injection, Server, emulate};
use airmotor_runner::hardware::{UnitPlant, install_stop_handler, set_address};
use airmotor_runner::import::{Fmu, Log, Logging};
use airmotor_runner::record::write_atomic;
use airmotor_runner::unit::{FmuUnit, PortType, Unit, Value};
use anyhow::{Context, Result, bail};
use std::io::Write;
use std::net::{SocketAddr, ToSocketAddrs};
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

/// Runs a `rig` subcommand.
pub fn command(command: &RigCommand, log: Arc<Log>) -> Result<u8> {
    match command {
        RigCommand::Serve {
            fmu,
            device,
            port,
            bind,
            step,
            duration,
            start_values,
            realtime,
            log_writes,
            delay_after,
            delay_ms,
            stop_after,
            drop_after,
            exception_after,
            exception_code,
        } => {
            let injection = Injection {
                delay_after: *delay_after,
                delay: Duration::from_secs_f64(delay_ms.max(0.0) / 1000.0),
                stop_after: *stop_after,
                drop_after: *drop_after,
                exception_after: *exception_after,
                exception_code: *exception_code,
            };
            if !(step.is_finite() && *step > 0.0) {
                bail!("--step {step}: give the plant's step in seconds, > 0");
            }
            serve(
                fmu,
                device,
                (bind, *port),
                *step,
                *duration,
                start_values,
                (*realtime, *log_writes),
                injection,
                log,
            )
        }
        RigCommand::Probe {
            address,
            device,
            count,
            interval_ms,
            exchange,
            timeout_ms,
            json,
        } => {
            let mut d = Device::load(device)?;
            set_address(&mut d, address).map_err(anyhow::Error::msg)?;
            let report = probe(
                &d,
                *count,
                interval_ms / 1000.0,
                *exchange,
                Duration::from_secs_f64(timeout_ms / 1000.0),
            )
            .map_err(anyhow::Error::msg)
            .with_context(|| format!("probing {}", d.address()))?;
            let r = &report.round_trip_us;
            println!(
                "{}: {} cycles of [{}], {} failed; connect {:.0} us; round trip median {:.1} us, p99 {:.1} us, max {:.1} us",
                report.address,
                report.count,
                report.requests.join("; "),
                report.failed,
                report.connect_us,
                r.median,
                r.p99,
                r.max
            );
            if let Some(e) = &report.first_error {
                println!("first error: {e}");
            }
            if let Some(path) = json {
                write_atomic(path, &serde_json::to_vec_pretty(&report)?)
                    .with_context(|| format!("writing {}", path.display()))?;
            }
            Ok(u8::from(report.failed > 0))
        }
    }
}

/// `NAME=VALUE` start values checked against the FMU's variables.
fn start_values(unit: &dyn Unit, given: &[String]) -> Result<Vec<(usize, Value)>> {
    given
        .iter()
        .map(|text| {
            let (name, value) = text
                .split_once('=')
                .with_context(|| format!("--start-value {text}: write NAME=VALUE"))?;
            let (name, value) = (name.trim(), value.trim());
            let index = unit
                .ports()
                .iter()
                .position(|p| p.name == name)
                .with_context(|| {
                    format!("--start-value {text}: the FMU has no variable `{name}`")
                })?;
            let v = match (unit.ports()[index].ty, value) {
                (PortType::Boolean, "true") => Value::Number(1.0),
                (PortType::Boolean, "false") => Value::Number(0.0),
                (PortType::String, v) => Value::Text(v.to_owned()),
                (_, v) => Value::Number(
                    v.parse()
                        .with_context(|| format!("--start-value {text}: {v} is not a number"))?,
                ),
            };
            Ok((index, v))
        })
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn serve(
    fmu: &Path,
    device: &Path,
    (bind, port): (&str, u16),
    step: f64,
    duration: Option<f64>,
    given: &[String],
    (realtime, log_writes): (bool, bool),
    injection: Injection,
    log: Arc<Log>,
) -> Result<u8> {
    let device = Device::load(device)?;
    let fmu_file = Fmu::open(fmu).with_context(|| format!("opening {}", fmu.display()))?;
    let unit = FmuUnit::new(&fmu_file, "plant", log, &Logging::Off)?;
    let values = start_values(&unit, given)?;
    let mut plant = UnitPlant::new(Box::new(unit), &device, &values)
        .map_err(anyhow::Error::msg)
        .with_context(|| format!("{} behind {}", fmu.display(), device.file.display()))?;
    let addr: SocketAddr = (bind, port)
        .to_socket_addrs()
        .with_context(|| format!("--bind {bind}"))?
        .next()
        .with_context(|| format!("--bind {bind}: no address"))?;
    let server = Server::start(addr, Image::for_device(&device), injection, log_writes)
        .with_context(|| format!("listening on {addr}"))?;
    println!("listening on {}", server.addr);
    std::io::stdout().flush()?;
    let stop = install_stop_handler();
    let report = emulate(&device, &server, &mut plant, step, realtime, duration, stop)
        .map_err(anyhow::Error::msg)?;
    eprintln!(
        "emulator: {} plant steps of {} ms, {} missed; lateness median {:.0} us, p99 {:.0} us, max {:.0} us; {} requests answered; {}",
        report.steps,
        step * 1000.0,
        report.misses,
        report.lateness_us.median,
        report.lateness_us.p99,
        report.lateness_us.max,
        server
            .shared
            .requests
            .load(std::sync::atomic::Ordering::Relaxed),
        report.realtime.mode
    );
    Ok(0)
}
