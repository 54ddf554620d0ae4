//! Temporary paths of this process (unpacked FMUs, partial files, a run's staging folder):
//! each is registered while it exists, so that a signal can remove them all before the
//! process exits, and each carries the process id in its name, so that a later process
//! sweeps away the ones a killed process left behind.
//!
//! The lowest layer of the runner: it knows nothing of FMUs or runs.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

/// Registered paths, by registration number.
static REGISTRY: Mutex<Vec<(u64, PathBuf)>> = Mutex::new(Vec::new());
/// Next registration number.
static NEXT: AtomicU64 = AtomicU64::new(0);
/// Held while paths move (an output folder swapped in): removal on a signal waits for it.
static CRITICAL: Mutex<()> = Mutex::new(());

/// A registered path; dropping it unregisters the path (it does not remove it).
#[derive(Debug)]
pub struct Registered {
    id: u64,
}

/// Registers `path` (a file or a folder) for removal on a signal.
pub fn register(path: &Path) -> Registered {
    let id = NEXT.fetch_add(1, Ordering::Relaxed);
    lock(&REGISTRY).push((id, path.to_owned()));
    Registered { id }
}

impl Drop for Registered {
    fn drop(&mut self) {
        lock(&REGISTRY).retain(|(id, _)| *id != self.id);
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// Runs `f` while no signal can remove the registered paths (for moves that must finish).
pub fn critical<T>(f: impl FnOnce() -> T) -> T {
    let _guard = lock(&CRITICAL);
    f()
}

/// Removes every registered path (after any critical section has finished); returns how
/// many it removed.
pub fn remove_all() -> usize {
    let _guard = lock(&CRITICAL);
    let paths: Vec<PathBuf> = lock(&REGISTRY).iter().map(|(_, p)| p.clone()).collect();
    paths.iter().filter(|p| remove(p)).count()
}

/// Removes every registered path unless another thread holds the registry (for a panic
/// hook, which must never wait: the panicking thread may hold the lock itself).
pub fn try_remove_all() -> usize {
    let Ok(_guard) = CRITICAL.try_lock() else {
        return 0;
    };
    let Ok(registry) = REGISTRY.try_lock() else {
        return 0;
    };
    let paths: Vec<PathBuf> = registry.iter().map(|(_, p)| p.clone()).collect();
    drop(registry);
    paths.iter().filter(|p| remove(p)).count()
}

/// Removes a file or a folder with its contents; whether something was removed.
pub fn remove(path: &Path) -> bool {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_dir() => std::fs::remove_dir_all(path).is_ok(),
        Ok(_) => std::fs::remove_file(path).is_ok(),
        Err(_) => false,
    }
}

/// Whether a process with this id is alive (or exists under another user).
pub fn pid_alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return false;
    };
    if pid <= 0 {
        return false;
    }
    // SAFETY: signal 0 only checks whether the process exists; nothing is sent.
    let status = unsafe { libc::kill(pid, 0) };
    status == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
}

/// This process's id, as names carry it.
pub fn pid() -> u32 {
    std::process::id()
}

/// Removes the entries of `dir` whose name `pid_of` reads a process id from, when that
/// process is dead (never this process's own); returns what it removed. A folder that cannot
/// be listed gives nothing.
pub fn sweep(dir: &Path, pid_of: impl Fn(&str) -> Option<u32>) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut removed = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if let Some(pid) = pid_of(&name)
            && pid != self::pid()
            && !pid_alive(pid)
            && remove(&entry.path())
        {
            removed.push(entry.path());
        }
    }
    removed
}

/// The process id in `name` if it is `PREFIX<pid>` followed by nothing or by `rest_sep`
/// and anything (`airmotor-fmu-1234-x8Yz`, `results.csv.tmp-1234`).
pub fn pid_after(name: &str, prefix: &str, rest_sep: char) -> Option<u32> {
    let rest = name.strip_prefix(prefix)?;
    let digits = rest.split(rest_sep).next()?;
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    digits.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registered_paths_are_removed_on_request_and_forgotten_when_dropped() {
        let dir = tempfile::tempdir().expect("dir");
        let (a, b) = (dir.path().join("a"), dir.path().join("b"));
        std::fs::create_dir(&a).expect("a");
        std::fs::write(a.join("inside"), "x").expect("inside");
        std::fs::write(&b, "y").expect("b");
        let keep = dir.path().join("keep");
        std::fs::write(&keep, "z").expect("keep");
        let forgotten = register(&keep);
        drop(forgotten);
        let (_ra, _rb) = (register(&a), register(&b));
        assert!(remove_all() >= 2);
        assert!(!a.exists() && !b.exists());
        assert!(keep.exists(), "an unregistered path stays");
    }

    #[test]
    fn only_names_of_dead_processes_are_swept() {
        let dir = tempfile::tempdir().expect("dir");
        // A pid far above any the kernel hands out (pid_max is at most 2^22).
        let dead = 4_000_000_000u32;
        for name in [
            format!("airmotor-fmu-{dead}-abc"),
            format!("airmotor-fmu-{}-abc", pid()),
            "airmotor-fmu-1-abc".to_owned(), // init: alive
            "airmotor-fmu-x-abc".to_owned(),
            "other".to_owned(),
        ] {
            std::fs::create_dir(dir.path().join(name)).expect("mkdir");
        }
        let removed = sweep(dir.path(), |n| pid_after(n, "airmotor-fmu-", '-'));
        assert_eq!(
            removed,
            [dir.path().join(format!("airmotor-fmu-{dead}-abc"))]
        );
        assert_eq!(std::fs::read_dir(dir.path()).expect("list").count(), 4);
        assert_eq!(pid_after("out.tmp-77", "out.tmp-", '-'), Some(77));
        assert_eq!(pid_after("out.tmp-", "out.tmp-", '-'), None);
        assert_eq!(pid_after("out.tmp-7a", "out.tmp-", '-'), None);
        assert!(pid_alive(pid()) && !pid_alive(dead));
    }
}
