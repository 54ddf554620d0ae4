//! Import of any FMI 2.0 / 3.0 co-simulation FMU: safe unpacking ([`archive`]), the parsed
//! `modelDescription.xml`, the binary with every symbol resolved up front ([`binary`]), and a
//! typed, safe instance wrapper ([`instance`]) whose log goes to a shared [`Log`].

pub mod archive;
pub mod binary;
pub mod instance;
mod log;

pub use instance::{Instance, StepOutcome};
pub use log::{Log, LogRecord, Status};

use binary::{Fmi2Functions, Fmi3Functions};
use libloading::Library;
use model_description::{FmiVersion, ModelDescription, read_model_description};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Why an FMU could not be imported or an FMI call failed.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The archive is not a valid, safe zip.
    #[error("{path}: {message}", path = .path.display())]
    Archive {
        /// The `.fmu`.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The modelDescription.xml is missing or invalid.
    #[error("{path}: modelDescription.xml: {message}", path = .path.display())]
    ModelDescription {
        /// The `.fmu`.
        path: PathBuf,
        /// What is wrong, with line and column.
        message: String,
    },
    /// The FMU cannot be used for co-simulation.
    #[error("{path}: {message}", path = .path.display())]
    Unsupported {
        /// The `.fmu`.
        path: PathBuf,
        /// What is missing.
        message: String,
    },
    /// No binary for this platform.
    #[error("the FMU has no binary for this platform: expected {expected} ({present})")]
    NoBinary {
        /// The path that was looked for.
        expected: String,
        /// What the binaries folder holds.
        present: String,
    },
    /// The binary could not be loaded.
    #[error("{path}: cannot load the binary: {message}", path = .path.display())]
    Load {
        /// The binary.
        path: PathBuf,
        /// The loader's message.
        message: String,
    },
    /// The binary lacks a function of the standard.
    #[error("{path}: the binary does not export {symbol}, which FMI requires", path = .path.display())]
    MissingSymbol {
        /// The binary.
        path: PathBuf,
        /// The missing function.
        symbol: &'static str,
    },
    /// An FMI call returned Error or Fatal (or instantiate returned NULL).
    #[error("{instance}: {function} returned {status}{messages}")]
    Call {
        /// Instance name.
        instance: String,
        /// The function called.
        function: &'static str,
        /// Its status.
        status: Status,
        /// The FMU's own messages for the call, `: `-prefixed, or empty.
        messages: String,
    },
    /// The importer refuses a call (wrong use of the API, e.g. a second instance).
    #[error("{0}")]
    Usage(String),
}

/// Which of an FMU's log categories to turn on (errors arrive whatever this says).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum Logging {
    /// Logging off.
    #[default]
    Off,
    /// Every category the FMU declares except `logCalls` (one message per FMI call), or all
    /// when it declares none.
    Default,
    /// These categories, by name.
    Categories(Vec<String>),
}

impl Logging {
    /// From `--log[=CATEGORY,...]`: `None` off, an empty text the default set, else the list.
    pub fn from_flag(flag: Option<&str>) -> Logging {
        match flag {
            None => Logging::Off,
            Some(text) if text.trim().is_empty() => Logging::Default,
            Some(text) => Logging::Categories(
                text.split(',')
                    .map(|c| c.trim().to_owned())
                    .filter(|c| !c.is_empty())
                    .collect(),
            ),
        }
    }

    /// The categories to enable on `fmu`, or why one asked for is not the FMU's; `None`
    /// when logging is off. An empty list means all (the FMI convention).
    pub fn categories(&self, fmu: &Fmu) -> Result<Option<Vec<String>>, String> {
        let declared: Vec<&str> = fmu
            .description
            .log_categories
            .iter()
            .map(|(n, _)| n.as_str())
            .collect();
        match self {
            Logging::Off => Ok(None),
            Logging::Default => {
                let list: Vec<String> = declared
                    .iter()
                    .filter(|&&n| n != "logCalls")
                    .map(|n| (*n).to_owned())
                    .collect();
                // An FMU that declares only `logCalls` keeps logging off by default.
                Ok((declared.is_empty() || !list.is_empty()).then_some(list))
            }
            Logging::Categories(list) => {
                for name in list {
                    if !declared.contains(&name.as_str()) {
                        let known = if declared.is_empty() {
                            "it declares none".to_owned()
                        } else {
                            format!("it declares {}", declared.join(", "))
                        };
                        return Err(format!(
                            "--log {name}: {} has no log category `{name}`; {known}",
                            fmu.path.display()
                        ));
                    }
                }
                Ok(Some(list.clone()))
            }
        }
    }
}

/// The library and the folder it was unpacked into, dropped together (library first).
struct Loaded {
    /// Kept loaded while any instance or function table of it lives.
    _library: Library,
    _dir: archive::Unpacked,
}

/// Model identifiers of FMUs that may be instantiated only once per process and are.
static ONCE_PER_PROCESS: Mutex<Option<HashSet<String>>> = Mutex::new(None);

/// An imported co-simulation FMU, ready to instantiate.
pub struct Fmu {
    /// The parsed model description.
    pub description: ModelDescription,
    /// Where the archive came from.
    pub path: PathBuf,
    /// The folder the archive was unpacked into (resources live below it).
    pub root: PathBuf,
    loaded: Arc<Loaded>,
    api: Api,
}

/// The resolved functions of the FMU's FMI version.
#[derive(Clone, Copy)]
pub(crate) enum Api {
    Fmi2(Fmi2Functions),
    Fmi3(Fmi3Functions),
}

impl Fmu {
    /// Unpacks, parses and loads the FMU at `path`.
    pub fn open(path: &Path) -> Result<Fmu, ImportError> {
        let dir = archive::unpack(path)?;
        let xml_path = dir.path().join("modelDescription.xml");
        let xml =
            std::fs::read_to_string(&xml_path).map_err(|e| ImportError::ModelDescription {
                path: path.to_owned(),
                message: format!("cannot read it from the archive: {e}"),
            })?;
        let description =
            read_model_description(&xml).map_err(|e| ImportError::ModelDescription {
                path: path.to_owned(),
                message: e.to_string(),
            })?;
        let Some(cs) = &description.co_simulation else {
            return Err(ImportError::Unsupported {
                path: path.to_owned(),
                message: "the FMU has no CoSimulation interface (Model Exchange import is not supported yet)".into(),
            });
        };
        let fmi3 = description.fmi_version == FmiVersion::Fmi3;
        let binary = binary::find(dir.path(), &cs.model_identifier, fmi3)?;
        // SAFETY: loading a shared library runs its initialisers; an FMU's binary is code the
        // user asked to run, and it stays loaded while any instance of it lives.
        let library = unsafe { Library::new(&binary) }.map_err(|e| ImportError::Load {
            path: binary.clone(),
            message: e.to_string(),
        })?;
        let api = if fmi3 {
            Api::Fmi3(Fmi3Functions::load(&library, &binary)?)
        } else {
            Api::Fmi2(Fmi2Functions::load(&library, &binary)?)
        };
        let root = dir.path().to_owned();
        Ok(Fmu {
            description,
            path: path.to_owned(),
            root,
            loaded: Arc::new(Loaded {
                _library: library,
                _dir: dir,
            }),
            api,
        })
    }

    /// The FMU's model identifier for co-simulation.
    pub fn model_identifier(&self) -> &str {
        self.description
            .co_simulation
            .as_ref()
            .map(|c| c.model_identifier.as_str())
            .unwrap_or("")
    }

    /// A new instance named `name`, logging into `log`.
    pub fn instantiate(
        &self,
        name: &str,
        log: Arc<Log>,
        logging_on: bool,
    ) -> Result<Instance, ImportError> {
        let once = self
            .description
            .co_simulation
            .as_ref()
            .is_some_and(|c| c.can_be_instantiated_only_once_per_process);
        if once {
            let mut guard = ONCE_PER_PROCESS.lock().unwrap_or_else(|p| p.into_inner());
            let set = guard.get_or_insert_with(HashSet::new);
            if !set.insert(self.model_identifier().to_owned()) {
                return Err(ImportError::Usage(format!(
                    "{}: canBeInstantiatedOnlyOncePerProcess is true and an instance already exists in this process",
                    self.model_identifier()
                )));
            }
        }
        instance::Instance::new(self, name, log, logging_on, self.loaded.clone())
    }

    pub(crate) fn api(&self) -> Api {
        self.api
    }

    /// The resource location: FMI 2 a `file://` URI, FMI 3 a path with a trailing slash.
    pub(crate) fn resources(&self) -> String {
        let dir = self.root.join("resources");
        match self.api {
            Api::Fmi2(_) => format!("file://{}/", percent_encode(&dir.to_string_lossy())),
            Api::Fmi3(_) => format!("{}/", dir.to_string_lossy()),
        }
    }
}

/// Percent-encodes the characters a file URI path may not hold literally.
fn percent_encode(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    for b in path.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => {
                out.push(b as char)
            }
            _ => out.push_str(&format!("%{b:02X}")),
        }
    }
    out
}

/// Releases a once-per-process slot when its instance is freed.
pub(crate) fn release_once(model_identifier: &str) {
    let mut guard = ONCE_PER_PROCESS.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(set) = guard.as_mut() {
        set.remove(model_identifier);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris_are_percent_encoded() {
        assert_eq!(percent_encode("/tmp/a b/res"), "/tmp/a%20b/res");
        assert_eq!(percent_encode("/x/ü"), "/x/%C3%BC");
    }
}
