//! The FMI 2 memory callbacks every FMI 2 instance gets: `allocateMemory` with `calloc`
//! semantics and `freeMemory`, keeping a table of live allocations.
//!
//! The callbacks carry no environment pointer, so an allocation is attributed to the instance
//! whose FMI call is running on this thread ([`Scope`], set around every call). At
//! `fmi2FreeInstance` whatever that instance still holds is reported as a leak ([`finish`]);
//! a `freeMemory` of a pointer the table does not hold is reported (as a double free if the
//! table freed it before) and not passed to `free`, so an FMU's double free cannot corrupt
//! the runner's heap.

use super::log::{Log, LogRecord, Status};
use std::cell::Cell;
use std::collections::{HashMap, HashSet};
use std::ffi::c_void;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

unsafe extern "C" {
    fn calloc(nobj: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

thread_local! {
    /// The owner of the FMI call running on this thread (0: none).
    static CURRENT: Cell<u64> = const { Cell::new(0) };
}

/// Freed addresses remembered to tell a double free from a stray pointer (bounded).
const FREED_MEMORY: usize = 1 << 16;

/// Where an owner's reports go.
struct Owner {
    name: String,
    log: Arc<Log>,
}

/// The live allocations (address -> owner, bytes), the recently freed addresses, the owners.
#[derive(Default)]
struct Table {
    live: HashMap<usize, (u64, usize)>,
    freed: HashSet<usize>,
    owners: HashMap<u64, Owner>,
}

static TABLE: Mutex<Option<Table>> = Mutex::new(None);
static NEXT_OWNER: AtomicU64 = AtomicU64::new(1);

fn with_table<R>(f: impl FnOnce(&mut Table) -> R) -> R {
    let mut guard = TABLE.lock().unwrap_or_else(|p| p.into_inner());
    f(guard.get_or_insert_with(Table::default))
}

/// A new owner whose reports go to `log` under the instance name `name`.
pub(crate) fn register(name: &str, log: Arc<Log>) -> u64 {
    let id = NEXT_OWNER.fetch_add(1, Ordering::Relaxed);
    with_table(|t| {
        t.owners.insert(
            id,
            Owner {
                name: name.to_owned(),
                log,
            },
        )
    });
    id
}

/// What an owner still held when it finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Leak {
    /// Allocations never freed.
    pub allocations: usize,
    /// Their bytes.
    pub bytes: usize,
}

/// Forgets the owner and its live allocations (they are not freed: the FMU may still refer to
/// them), and says what they were.
pub(crate) fn finish(id: u64) -> Leak {
    with_table(|t| {
        t.owners.remove(&id);
        let mut leak = Leak::default();
        t.live.retain(|_, &mut (owner, bytes)| {
            if owner == id {
                leak.allocations += 1;
                leak.bytes += bytes;
                false
            } else {
                true
            }
        });
        leak
    })
}

/// Attributes the callbacks made on this thread to an owner until dropped.
pub(crate) struct Scope {
    previous: u64,
}

impl Scope {
    /// Makes `id` the current owner.
    #[inline]
    pub(crate) fn enter(id: u64) -> Scope {
        Scope {
            previous: CURRENT.with(|c| c.replace(id)),
        }
    }
}

impl Drop for Scope {
    #[inline]
    fn drop(&mut self) {
        CURRENT.with(|c| c.set(self.previous));
    }
}

/// Reports a misuse to the current owner's log (or stderr when no instance call is running).
fn report(owner: u64, message: String) {
    let target = with_table(|t| {
        t.owners
            .get(&owner)
            .map(|o| (o.name.clone(), o.log.clone()))
    });
    match target {
        Some((name, log)) => log.push(LogRecord {
            instance: name,
            status: Status::Error,
            category: "memory".into(),
            message,
        }),
        None => eprintln!("airmotor: {message}"),
    }
}

/// `allocateMemory`: `nobj * size` zeroed bytes, or NULL.
pub(crate) unsafe extern "C" fn allocate(nobj: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc takes any sizes (it checks the product for overflow) and returns NULL or
    // memory of nobj * size zeroed bytes.
    let p = unsafe { calloc(nobj, size) };
    if !p.is_null() {
        let owner = CURRENT.with(Cell::get);
        let bytes = nobj.saturating_mul(size);
        with_table(|t| {
            t.freed.remove(&(p as usize));
            t.live.insert(p as usize, (owner, bytes));
        });
    }
    p
}

/// `freeMemory`: frees what `allocate` returned; anything else is reported, not freed.
pub(crate) unsafe extern "C" fn release(obj: *mut c_void) {
    if obj.is_null() {
        return;
    }
    let address = obj as usize;
    let known = with_table(|t| match t.live.remove(&address) {
        Some(_) => {
            if t.freed.len() >= FREED_MEMORY {
                t.freed.clear();
            }
            t.freed.insert(address);
            Ok(())
        }
        None => Err(t.freed.contains(&address)),
    });
    match known {
        // SAFETY: `obj` came from calloc in `allocate` and has not been freed since.
        Ok(()) => unsafe { free(obj) },
        Err(twice) => {
            let what = if twice {
                "freed twice"
            } else {
                "never allocated through allocateMemory"
            };
            report(
                CURRENT.with(Cell::get),
                format!(
                    "freeMemory({obj:p}): the FMU released memory {what}; the call was ignored"
                ),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn allocations_are_zeroed_counted_and_a_second_free_is_caught() {
        let log = Arc::new(Log::new(false));
        let id = register("m", log.clone());
        let _scope = Scope::enter(id);
        // SAFETY: the callbacks as an FMU would call them.
        unsafe {
            let a = allocate(4, 8).cast::<u64>();
            assert!(std::slice::from_raw_parts(a, 4).iter().all(|&x| x == 0));
            let b = allocate(1, 3);
            release(a.cast());
            release(a.cast());
            let mut stray = 0u8;
            release((&mut stray as *mut u8).cast());
            let _ = b;
        }
        let records = log.records();
        assert_eq!(records.len(), 2, "{records:?}");
        assert!(records[0].message.contains("freed twice"));
        assert!(records[1].message.contains("never allocated"));
        assert_eq!(
            finish(id),
            Leak {
                allocations: 1,
                bytes: 3
            }
        );
    }
}
