//! An output folder changes as one. A run writes everything into a fresh folder beside the
//! target, `<out>.tmp-<pid>`; only a finished run is swapped in (the old folder renamed
//! away to `<out>.old-<pid>`, the new one renamed in, the old one removed), so the target
//! holds either the previous run or the new one, whole, and never a file of both. A failed
//! run's folder becomes `<out>.failed` instead, and the target keeps its previous results.
//!
//! The target must be new, empty, or a previous run's folder (it holds `summary.json`):
//! swapping replaces the whole folder, so a folder of other files is refused. A symbolic
//! link to a folder is followed: the swap happens where the link points, and the link stays.

use crate::cleanup::{self, Registered};
use std::path::{Path, PathBuf};

/// The file that marks a folder as a run's.
pub const MARKER: &str = "summary.json";

/// Why the output folder cannot be used or swapped.
#[derive(Debug, thiserror::Error)]
#[error("--out {target}: {message}", target = .target.display())]
pub struct OutputError {
    /// The output folder.
    pub target: PathBuf,
    /// What is wrong.
    pub message: String,
}

/// A run being written beside its target folder.
#[derive(Debug)]
pub struct Staging {
    /// The folder swapped (a link's target, resolved).
    resolved: PathBuf,
    /// The folder as the user named it, for messages.
    target: PathBuf,
    folder: PathBuf,
    previous: bool,
    done: bool,
    _registered: Registered,
}

/// `<target><suffix>`: a sibling of the target.
fn sibling(target: &Path, suffix: &str) -> PathBuf {
    let mut name = target.file_name().unwrap_or_default().to_owned();
    name.push(suffix);
    target.with_file_name(name)
}

impl Staging {
    /// Checks `target` and starts a fresh folder beside it; staging and swap folders that
    /// dead processes left beside it are removed first.
    pub fn begin(given: &Path) -> Result<Staging, OutputError> {
        let fail = |message: String| OutputError {
            target: given.to_owned(),
            message,
        };
        let resolved = match std::fs::symlink_metadata(given) {
            Ok(m) if m.file_type().is_symlink() => std::fs::canonicalize(given)
                .map_err(|e| fail(format!("cannot follow the link: {e}")))?,
            _ => given.to_owned(),
        };
        let target = resolved.as_path();
        let Some(name) = target.file_name().map(|n| n.to_string_lossy().into_owned()) else {
            return Err(fail(
                "name a folder of its own (the run replaces the whole folder)".into(),
            ));
        };
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(parent)
            .map_err(|e| fail(format!("cannot create {}: {e}", parent.display())))?;
        for suffix in [".tmp-", ".old-"] {
            let prefix = format!("{name}{suffix}");
            cleanup::sweep(parent, |n| cleanup::pid_after(n, &prefix, '-'));
        }
        let previous = match std::fs::symlink_metadata(target) {
            Err(_) => false,
            Ok(m) if !m.is_dir() => {
                return Err(fail("is a file, not a folder".into()));
            }
            Ok(_) => {
                let marked = target.join(MARKER).is_file();
                let empty = std::fs::read_dir(target)
                    .map_err(|e| fail(format!("cannot list it: {e}")))?
                    .next()
                    .is_none();
                if !marked && !empty {
                    return Err(fail(format!(
                        "holds files but no {MARKER}, so it is not a run's folder; a run \
                         replaces its whole output folder: choose a new or empty one"
                    )));
                }
                marked
            }
        };
        let folder = sibling(target, &format!(".tmp-{}", cleanup::pid()));
        cleanup::remove(&folder);
        let registered = cleanup::register(&folder);
        std::fs::create_dir(&folder)
            .map_err(|e| fail(format!("cannot create {}: {e}", folder.display())))?;
        Ok(Staging {
            resolved: target.to_owned(),
            target: given.to_owned(),
            folder,
            previous,
            done: false,
            _registered: registered,
        })
    }

    /// The folder the run writes into.
    pub fn folder(&self) -> &Path {
        &self.folder
    }

    /// The target folder as named.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Where a failed run goes: `<target>.failed` (beside the folder a link points to: a
    /// rename cannot cross file systems).
    pub fn failed_folder(&self) -> PathBuf {
        if self.target == self.resolved {
            sibling(&self.target, ".failed")
        } else {
            sibling(&self.resolved, ".failed")
        }
    }

    /// What the target holds while the run is not swapped in, as a clause.
    pub fn kept(&self) -> String {
        if self.previous {
            format!("{} keeps its previous results", self.target.display())
        } else {
            format!("nothing was written to {}", self.target.display())
        }
    }

    /// Swaps the finished run in; a `<target>.failed` of an earlier run is removed.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let target = self.target.clone();
        let fail = move |message: String| OutputError {
            target: target.clone(),
            message,
        };
        let old = sibling(&self.resolved, &format!(".old-{}", cleanup::pid()));
        let _old = cleanup::register(&old);
        cleanup::critical(|| -> Result<(), OutputError> {
            let had = self.resolved.exists();
            if had {
                cleanup::remove(&old);
                std::fs::rename(&self.resolved, &old)
                    .map_err(|e| fail(format!("cannot move the previous run aside: {e}")))?;
            }
            if let Err(e) = std::fs::rename(&self.folder, &self.resolved) {
                if had {
                    // Put the previous run back: the target never goes missing.
                    let _ = std::fs::rename(&old, &self.resolved);
                }
                return Err(fail(format!(
                    "cannot move the finished run in from {}: {e}",
                    self.folder.display()
                )));
            }
            self.done = true;
            Ok(())
        })?;
        cleanup::remove(&old);
        cleanup::remove(&self.failed_folder());
        Ok(())
    }

    /// Moves the unfinished run to `<target>.failed` (replacing an earlier one) and returns
    /// that folder; the target is left as it was.
    pub fn fail(mut self) -> Result<PathBuf, OutputError> {
        let failed = self.failed_folder();
        cleanup::critical(|| {
            cleanup::remove(&failed);
            std::fs::rename(&self.folder, &failed).map_err(|e| OutputError {
                target: self.target.clone(),
                message: format!("cannot move the failed run to {}: {e}", failed.display()),
            })?;
            self.done = true;
            Ok(failed)
        })
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        // Neither swapped in nor moved to `.failed` (an interrupted run): remove it.
        if !self.done {
            cleanup::remove(&self.folder);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn files(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .map(|d| {
                d.flatten()
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        names.sort();
        names
    }

    fn run(target: &Path, files: &[&str]) -> Staging {
        let staging = Staging::begin(target).expect("begin");
        for f in files {
            std::fs::write(staging.folder().join(f), *f).expect("write");
        }
        staging
    }

    #[test]
    fn a_finished_run_replaces_the_whole_folder_and_a_failed_one_goes_beside_it() {
        let root = tempfile::tempdir().expect("dir");
        let out = root.path().join("out");
        run(&out, &["summary.json", "results.csv", "comparison.md"])
            .commit()
            .expect("first");
        assert_eq!(
            files(&out),
            ["comparison.md", "results.csv", "summary.json"]
        );
        // A failed run leaves the folder alone.
        let failed = run(&out, &["summary.json", "results.csv"])
            .fail()
            .expect("fail");
        assert_eq!(failed, root.path().join("out.failed"));
        assert_eq!(
            files(&out),
            ["comparison.md", "results.csv", "summary.json"]
        );
        assert_eq!(files(&failed), ["results.csv", "summary.json"]);
        // A finished run leaves no file of the earlier one, and no `.failed` beside it.
        run(&out, &["summary.json", "results.csv"])
            .commit()
            .expect("second");
        assert_eq!(files(&out), ["results.csv", "summary.json"]);
        assert_eq!(files(root.path()), ["out"]);
        // Dropped unfinished (interrupted): nothing of it stays.
        let staging = run(&out, &["results.csv"]);
        let folder = staging.folder().to_owned();
        assert!(folder.exists());
        drop(staging);
        assert!(!folder.exists());
        assert_eq!(files(root.path()), ["out"]);
    }

    #[test]
    fn only_new_empty_or_run_folders_are_targets_and_leftovers_of_dead_runs_go() {
        let root = tempfile::tempdir().expect("dir");
        let home = root.path().join("home");
        std::fs::create_dir(&home).expect("mkdir");
        std::fs::write(home.join("thesis.tex"), "precious").expect("write");
        let e = Staging::begin(&home).expect_err("not a run folder");
        assert!(e.to_string().contains("no summary.json"), "{e}");
        assert!(home.join("thesis.tex").exists());
        let file = root.path().join("file");
        std::fs::write(&file, "x").expect("write");
        assert!(Staging::begin(&file).is_err());
        assert!(Staging::begin(Path::new("/")).is_err());
        let empty = root.path().join("empty");
        std::fs::create_dir(&empty).expect("mkdir");
        run(&empty, &["summary.json"])
            .commit()
            .expect("empty folder");
        // A link to a run folder is followed; the link stays a link.
        let real = root.path().join("real");
        run(&real, &["summary.json"]).commit().expect("real");
        let link = root.path().join("link");
        std::os::unix::fs::symlink(&real, &link).expect("link");
        run(&link, &["summary.json", "results.csv"])
            .commit()
            .expect("through the link");
        assert!(
            std::fs::symlink_metadata(&link)
                .expect("link")
                .file_type()
                .is_symlink()
        );
        assert_eq!(files(&real), ["results.csv", "summary.json"]);
        // A staging folder of a process that died is swept when the next run starts.
        let stale = root.path().join("empty.tmp-4000000000");
        std::fs::create_dir(&stale).expect("mkdir");
        drop(Staging::begin(&empty).expect("begin"));
        assert!(!stale.exists());
    }
}
