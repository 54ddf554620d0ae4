//! The probe: round-trip times of a device's cycle requests, the first thing to run on new
//! hardware. By default it only reads (the read requests of the map); `exchange` times the
//! whole cycle, writing the safe values (which leaves the device safe).

use crate::client::Client;
use crate::device::{Access, Device};
use crate::map::IoPlan;
use crate::pacer::{Spread, now_ns, sleep_until};
use std::time::Duration;

/// What the probe measured.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ProbeReport {
    /// `host:port`.
    pub address: String,
    /// The requests timed, one cycle.
    pub requests: Vec<String>,
    /// Cycles timed.
    pub count: usize,
    /// Cycles that failed.
    pub failed: usize,
    /// The first failure.
    pub first_error: Option<String>,
    /// TCP connect time, us.
    pub connect_us: f64,
    /// Round trip of one cycle's requests, us.
    pub round_trip_us: Spread,
}

/// Times `count` cycles against `device`, one every `interval` s (0: back to back).
pub fn probe(
    device: &Device,
    count: usize,
    interval: f64,
    exchange: bool,
    timeout: Duration,
) -> Result<ProbeReport, String> {
    let plan = IoPlan::new(device);
    let mut client = Client::new(device, timeout)?;
    let t = now_ns();
    client.connect(None).map_err(|e| e.to_string())?;
    let connect_us = (now_ns() - t) as f64 / 1e3;
    let ops = if exchange {
        plan.exchange.clone()
    } else {
        plan.read_ops.clone()
    };
    let mut frame = plan.frame();
    if exchange {
        let writes: Vec<_> = crate::map::of(device, Access::Write);
        let safe: Vec<f64> = writes.iter().map(|s| s.safe.unwrap_or(0.0)).collect();
        frame.put(&plan, &writes, &safe);
    }
    let mut times = Vec::with_capacity(count);
    let mut failed = 0;
    let mut first_error = None;
    let start = now_ns();
    let step = (interval * 1e9) as i64;
    for k in 0..count {
        if step > 0 {
            sleep_until(start + k as i64 * step);
        }
        let t = now_ns();
        match client.run(&plan, &ops, &mut frame) {
            Ok(()) => times.push((now_ns() - t) as f64 / 1e3),
            Err(e) => {
                failed += 1;
                first_error.get_or_insert(e.to_string());
            }
        }
    }
    Ok(ProbeReport {
        address: device.address(),
        requests: plan.describe(&ops),
        count,
        failed,
        first_error,
        connect_us,
        round_trip_us: Spread::of(&mut times),
    })
}
