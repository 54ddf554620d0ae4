//! Ctrl-C (SIGINT) and SIGTERM: the first one sets [`SIGNAL`], which the master checks
//! between steps and a run checks between its stages, so the run stops, removes what it
//! had started and says what was kept. A watcher thread gives that path a grace period;
//! if the main thread is busy in a long computation (an identification) or a second signal
//! arrives, the watcher removes every registered temporary path itself ([`cleanup`]) and
//! exits. A run with devices asks the watcher to wait ([`wait_for_main`]): their link threads
//! end it on the signal, safely, and its rows are kept. Either way the process exits with 128 + the signal (130, 143) and one line on
//! stderr saying what was kept.
//!
//! [`cleanup`]: crate::cleanup

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicI32, AtomicU8, Ordering};
use std::time::{Duration, Instant};

/// The signal received (0: none yet). The master stops when it is set.
pub static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// Who ends the process after a signal: 0 nobody yet, 1 the main thread, 2 the watcher.
static EXITING: AtomicU8 = AtomicU8::new(0);

/// Whether the watcher waits for the main thread however long it takes (until a second
/// signal): set while devices end the run themselves on a signal.
static PATIENT: AtomicBool = AtomicBool::new(false);

/// Makes the watcher wait for the main thread after a signal instead of ending the process
/// after its grace period (a second signal still ends it at once).
pub fn wait_for_main() {
    PATIENT.store(true, Ordering::Relaxed);
}

/// What the process keeps if it is stopped now, as a clause ("out/x keeps its previous results").
static KEPT: Mutex<String> = Mutex::new(String::new());

/// The signal received, if any.
pub fn requested() -> Option<i32> {
    match SIGNAL.load(Ordering::Relaxed) {
        0 => None,
        s => Some(s),
    }
}

/// Says what a stop now would keep (the line printed on a signal ends with it).
pub fn set_kept(text: impl Into<String>) {
    *KEPT.lock().unwrap_or_else(|p| p.into_inner()) = text.into();
}

/// What a stop now would keep.
pub fn kept() -> String {
    let text = KEPT.lock().unwrap_or_else(|p| p.into_inner()).clone();
    if text.is_empty() {
        "nothing was written".into()
    } else {
        text
    }
}

/// The signal's name.
pub fn name(signal: i32) -> String {
    match signal {
        libc::SIGINT => "SIGINT".into(),
        libc::SIGTERM => "SIGTERM".into(),
        s => format!("signal {s}"),
    }
}

/// The exit status after `signal`: 128 + its number, as shells report a process it killed.
pub fn exit_status(signal: i32) -> u8 {
    u8::try_from(128 + signal).unwrap_or(255)
}

/// The one line printed when a signal stops the process.
pub fn line(signal: i32) -> String {
    format!("interrupted by {}: {}", name(signal), kept())
}

/// Called by the main thread before it prints its last words: true if it may go on (and end
/// the process), false if the watcher is already ending it (the caller should then wait).
pub fn claim_exit() -> bool {
    EXITING
        .compare_exchange(0, 1, Ordering::AcqRel, Ordering::Acquire)
        .map_or_else(|who| who == 1, |_| true)
}

/// Installs the handlers for SIGINT and SIGTERM and starts the watcher with `grace`.
pub fn install(grace: Duration) -> std::io::Result<()> {
    let mut signals = signal_hook::iterator::Signals::new([libc::SIGINT, libc::SIGTERM])?;
    std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            let Some(first) = signals.forever().next() else {
                return;
            };
            SIGNAL.store(first, Ordering::Relaxed);
            let deadline = Instant::now() + grace;
            while Instant::now() < deadline || PATIENT.load(Ordering::Relaxed) {
                if signals.pending().next().is_some() {
                    break;
                }
                std::thread::sleep(Duration::from_millis(10));
            }
            if EXITING
                .compare_exchange(0, 2, Ordering::AcqRel, Ordering::Acquire)
                .is_err()
            {
                // The main thread is ending the process.
                return;
            }
            crate::cleanup::remove_all();
            eprintln!("{}", line(first));
            // SAFETY: `_exit` ends the process at once, without running the exit handlers
            // or destructors of loaded libraries while the main thread may still be inside
            // one of them; stderr is unbuffered, so the line is out.
            unsafe { libc::_exit(i32::from(exit_status(first))) }
        })?;
    Ok(())
}
