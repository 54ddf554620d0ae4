//! Real-time pacing on a plain thread: sleeps to absolute deadlines on CLOCK_MONOTONIC
//! (`clock_nanosleep` with `TIMER_ABSTIME`, never a relative sleep, so nothing drifts),
//! `deadline = start + k * period`; a slot that has already passed is counted as missed and
//! skipped, never made up in a burst. Where the process may, the thread runs SCHED_FIFO with
//! its memory locked (`--realtime`); otherwise it asks for 1 ns of timer slack.

use serde::Serialize;

/// CLOCK_MONOTONIC now, ns.
pub fn now_ns() -> i64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; CLOCK_MONOTONIC always exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec * 1_000_000_000 + ts.tv_nsec
}

/// Sleeps until CLOCK_MONOTONIC reaches `deadline_ns` (returns at once when it has).
pub fn sleep_until(deadline_ns: i64) {
    let ts = libc::timespec {
        tv_sec: deadline_ns.div_euclid(1_000_000_000),
        tv_nsec: deadline_ns.rem_euclid(1_000_000_000),
    };
    loop {
        // SAFETY: `ts` is a valid timespec; the remainder pointer may be null with TIMER_ABSTIME.
        let rc = unsafe {
            libc::clock_nanosleep(
                libc::CLOCK_MONOTONIC,
                libc::TIMER_ABSTIME,
                &ts,
                std::ptr::null_mut(),
            )
        };
        // Interrupted by a signal: sleep on to the same absolute deadline.
        if rc != libc::EINTR {
            return;
        }
    }
}

/// How the pacing thread is scheduled.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct RealtimeMode {
    /// Whether `--realtime` asked for SCHED_FIFO and locked memory.
    pub requested: bool,
    /// What the thread got, in words (`SCHED_FIFO 80, memory locked` or `SCHED_OTHER, timer slack 1 ns`).
    pub mode: String,
    /// Why the request was refused, if it was.
    pub refused: Option<String>,
}

fn os_error(what: &str) -> String {
    format!("{what}: {}", std::io::Error::last_os_error())
}

/// Priority given to the pacing thread under SCHED_FIFO.
pub const FIFO_PRIORITY: i32 = 80;

/// Sets up the calling thread for pacing: SCHED_FIFO + mlockall when `realtime` and allowed,
/// else timer slack 1 ns (also the fallback when refused).
pub fn setup_thread(realtime: bool) -> RealtimeMode {
    setup_thread_at(realtime, FIFO_PRIORITY)
}

/// [`setup_thread`] with SCHED_FIFO priority `priority` (the master's thread runs one below
/// the link thread, so the link always wins).
pub fn setup_thread_at(realtime: bool, priority: i32) -> RealtimeMode {
    let mut refused = None;
    if realtime {
        let param = libc::sched_param {
            sched_priority: priority,
        };
        // SAFETY: pthread_self() is the calling thread; `param` is a valid sched_param.
        let rc =
            unsafe { libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_FIFO, &param) };
        if rc == 0 {
            // SAFETY: mlockall takes flags only.
            let locked = unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) } == 0;
            let mode = if locked {
                format!("SCHED_FIFO {priority}, memory locked")
            } else {
                format!(
                    "SCHED_FIFO {priority}, memory not locked ({})",
                    os_error("mlockall")
                )
            };
            return RealtimeMode {
                requested: true,
                mode,
                refused: None,
            };
        }
        refused = Some(format!(
            "pthread_setschedparam(SCHED_FIFO, {priority}): {}",
            std::io::Error::from_raw_os_error(rc)
        ));
    }
    // SAFETY: PR_SET_TIMERSLACK takes one unsigned long; the other arguments are ignored.
    let rc = unsafe { libc::prctl(libc::PR_SET_TIMERSLACK, 1 as libc::c_ulong, 0, 0, 0) };
    let mode = if rc == 0 {
        "SCHED_OTHER, timer slack 1 ns".to_owned()
    } else {
        format!("SCHED_OTHER ({})", os_error("PR_SET_TIMERSLACK"))
    };
    RealtimeMode {
        requested: realtime,
        mode,
        refused,
    }
}

/// Absolute deadlines `start + k * period`.
#[derive(Debug, Clone, Copy)]
pub struct Pacer {
    start_ns: i64,
    period_ns: i64,
}

/// Waking at a slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Wake {
    /// The slot woken for.
    pub slot: u64,
    /// Wake time minus the slot's deadline, ns.
    pub lateness_ns: i64,
}

impl Pacer {
    /// Slot 0 at `start_ns`.
    pub fn new(start_ns: i64, period_ns: i64) -> Pacer {
        Pacer {
            start_ns,
            period_ns: period_ns.max(1),
        }
    }

    /// The period, ns.
    pub fn period_ns(&self) -> i64 {
        self.period_ns
    }

    /// Deadline of slot `k`.
    pub fn deadline(&self, k: u64) -> i64 {
        self.start_ns + k as i64 * self.period_ns
    }

    /// The first slot whose deadline is still ahead of `now` (or `k` if it is).
    pub fn next_free(&self, k: u64, now: i64) -> u64 {
        if now < self.deadline(k) {
            return k;
        }
        ((now - self.start_ns) / self.period_ns + 1) as u64
    }

    /// Sleeps until slot `k`'s deadline and says how late the thread woke.
    pub fn wait(&self, k: u64) -> Wake {
        let deadline = self.deadline(k);
        sleep_until(deadline);
        Wake {
            slot: k,
            lateness_ns: now_ns() - deadline,
        }
    }
}

/// Median, 99th percentile and maximum of a sample, in its unit.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Spread {
    /// Median.
    pub median: f64,
    /// 99th percentile (nearest rank).
    pub p99: f64,
    /// Maximum.
    pub max: f64,
}

impl Spread {
    /// Of `values` (sorted in place; empty gives zeros).
    pub fn of(values: &mut [f64]) -> Spread {
        if values.is_empty() {
            return Spread::default();
        }
        values.sort_by(f64::total_cmp);
        let n = values.len();
        let rank = |q: f64| values[((q * n as f64).ceil() as usize).clamp(1, n) - 1];
        let median = if n % 2 == 1 {
            values[n / 2]
        } else {
            0.5 * (values[n / 2 - 1] + values[n / 2])
        };
        Spread {
            median,
            p99: rank(0.99),
            max: values[n - 1],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deadlines_do_not_drift_and_missed_slots_are_skipped() {
        let p = Pacer::new(1_000, 10);
        assert_eq!(p.deadline(0), 1_000);
        assert_eq!(p.deadline(1_000_000), 1_000 + 10_000_000);
        assert_eq!(p.next_free(3, 1_025), 3);
        assert_eq!(p.next_free(3, 1_030), 4);
        assert_eq!(p.next_free(3, 1_059), 6);
    }

    #[test]
    fn sleeping_reaches_the_absolute_deadline() {
        let mode = setup_thread(false);
        assert!(mode.mode.starts_with("SCHED_OTHER"), "{mode:?}");
        let start = now_ns();
        let p = Pacer::new(start, 2_000_000);
        let mut last = 0;
        for k in 1..=5 {
            let w = p.wait(k);
            assert!(w.lateness_ns >= 0, "woke before the deadline: {w:?}");
            last = now_ns();
        }
        // Five periods, whatever the lateness of each wake-up: no accumulated drift.
        assert!(last - start >= 10_000_000);
    }

    #[test]
    fn spread_of_a_sample() {
        let mut v: Vec<f64> = (1..=100).map(f64::from).collect();
        let s = Spread::of(&mut v);
        assert_eq!((s.median, s.p99, s.max), (50.5, 99.0, 100.0));
        assert_eq!(Spread::of(&mut []), Spread::default());
        assert_eq!(Spread::of(&mut [3.0, 1.0, 2.0]).median, 2.0);
    }
}
