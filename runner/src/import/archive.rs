//! Safe unpacking of a `.fmu` into a temporary folder that is removed when dropped: entries
//! with absolute paths or `..`, links, and entries larger than the limits are refused. The
//! folder is named `airmotor-fmu-<pid>-...` and registered with [`crate::cleanup`], so a
//! signal removes it and the first unpack of a later process sweeps those of dead ones.

use super::ImportError;
use std::fs;
use std::io::{Read, Write};
use std::path::Path;

/// Largest size of one entry, uncompressed.
pub const MAX_ENTRY_BYTES: u64 = 100 * 1024 * 1024;
/// Largest size of all entries together, uncompressed.
pub const MAX_TOTAL_BYTES: u64 = 1024 * 1024 * 1024;

/// Unix file-type bits of a symbolic link in a zip entry's external attributes.
const S_IFLNK: u32 = 0o120000;
const S_IFMT: u32 = 0o170000;

/// Name prefix of the unpack folders in the temporary folder.
pub const PREFIX: &str = "airmotor-fmu-";

/// An unpacked FMU's folder: removed when dropped, and on a signal.
pub struct Unpacked {
    dir: tempfile::TempDir,
    _registered: crate::cleanup::Registered,
}

impl Unpacked {
    /// The folder.
    pub fn path(&self) -> &Path {
        self.dir.path()
    }
}

/// Removes the unpack folders that processes no longer alive left in the temporary folder
/// (once per process); returns what it removed.
pub fn sweep_stale() -> Vec<std::path::PathBuf> {
    static SWEPT: std::sync::Once = std::sync::Once::new();
    let mut removed = Vec::new();
    SWEPT.call_once(|| {
        removed = crate::cleanup::sweep(&std::env::temp_dir(), |name| {
            crate::cleanup::pid_after(name, PREFIX, '-')
        });
    });
    removed
}

/// Unpacks the archive at `path` into a new temporary folder.
pub fn unpack(path: &Path) -> Result<Unpacked, ImportError> {
    sweep_stale();
    let fail = |message: String| ImportError::Archive {
        path: path.to_owned(),
        message,
    };
    let file = fs::File::open(path).map_err(|e| fail(format!("cannot open: {e}")))?;
    let mut zip =
        zip::ZipArchive::new(file).map_err(|e| fail(format!("not a zip archive: {e}")))?;
    let dir = tempfile::Builder::new()
        .prefix(&format!("{PREFIX}{}-", crate::cleanup::pid()))
        .tempdir()
        .map_err(|e| fail(format!("cannot create a temporary folder: {e}")))?;
    let dir = Unpacked {
        _registered: crate::cleanup::register(dir.path()),
        dir,
    };
    let mut total = 0u64;
    for i in 0..zip.len() {
        let mut entry = zip
            .by_index(i)
            .map_err(|e| fail(format!("entry {i}: {e}")))?;
        let name = entry
            .name()
            .map(|n| n.into_owned())
            .map_err(|e| fail(format!("entry {i}: {e}")))?;
        let absolute = name.starts_with('/')
            || name.starts_with('\\')
            || name.as_bytes().get(1) == Some(&b':');
        let Some(relative) = entry.enclosed_name().filter(|_| !absolute) else {
            return Err(fail(format!(
                "entry `{name}` has an absolute path or `..`: it would be written outside the FMU's folder"
            )));
        };
        if entry.unix_mode().is_some_and(|m| m & S_IFMT == S_IFLNK) {
            return Err(fail(format!(
                "entry `{name}` is a symbolic link; an FMU holds regular files only"
            )));
        }
        if entry.size() > MAX_ENTRY_BYTES {
            return Err(fail(format!(
                "entry `{name}` unpacks to {} bytes, more than the limit of {MAX_ENTRY_BYTES}",
                entry.size()
            )));
        }
        let target = dir.path().join(relative);
        if entry.is_dir() {
            fs::create_dir_all(&target).map_err(|e| fail(format!("entry `{name}`: {e}")))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent).map_err(|e| fail(format!("entry `{name}`: {e}")))?;
        }
        // Read at most one byte past the limit, whatever the header claims.
        let mut bytes = Vec::with_capacity(entry.size().min(MAX_ENTRY_BYTES) as usize);
        (&mut entry)
            .take(MAX_ENTRY_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| fail(format!("entry `{name}`: {e}")))?;
        if bytes.len() as u64 > MAX_ENTRY_BYTES {
            return Err(fail(format!(
                "entry `{name}` unpacks to more than the limit of {MAX_ENTRY_BYTES} bytes"
            )));
        }
        total += bytes.len() as u64;
        if total > MAX_TOTAL_BYTES {
            return Err(fail(format!(
                "the archive unpacks to more than the limit of {MAX_TOTAL_BYTES} bytes"
            )));
        }
        fs::File::create(&target)
            .and_then(|mut f| f.write_all(&bytes))
            .map_err(|e| fail(format!("entry `{name}`: {e}")))?;
    }
    Ok(dir)
}
