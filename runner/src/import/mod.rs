//! Import of any FMI 2.0 / 3.0 FMU, co-simulation or model exchange: safe unpacking
//! ([`archive`]), the parsed `modelDescription.xml`, the binary with every symbol of the
//! chosen interface resolved up front ([`binary`]), and a typed, safe instance wrapper
//! ([`instance`]) whose log goes to a shared [`Log`].

pub mod archive;
pub mod binary;
pub mod instance;
mod layered;
mod log;
pub mod memory;

pub use instance::{EventInfo, Fmi3Value, Instance, MeArray, StepOutcome};
pub use log::{Log, LogRecord, Status};

use binary::{
    Fmi2CsFunctions, Fmi2Functions, Fmi2MeFunctions, Fmi3CsFunctions, Fmi3Functions,
    Fmi3MeFunctions,
};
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
    #[error("{path}: the FMU has no binary for this platform: expected {expected} ({present})", path = .path.display())]
    NoBinary {
        /// The `.fmu`.
        path: PathBuf,
        /// The path that was looked for.
        expected: String,
        /// What the binaries folder holds.
        present: String,
    },
    /// The binary could not be loaded.
    #[error("{path}: {entry}: cannot load the binary: {message}", path = .path.display())]
    Load {
        /// The `.fmu`.
        path: PathBuf,
        /// The binary's path inside the archive.
        entry: String,
        /// The loader's message.
        message: String,
    },
    /// The binary lacks a function of the standard.
    #[error("{path}: {entry} does not export {symbol}, which FMI requires", path = .path.display())]
    MissingSymbol {
        /// The `.fmu`.
        path: PathBuf,
        /// The binary's path inside the archive.
        entry: String,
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

/// Which interface of an FMU to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Interface {
    /// Co-simulation where the FMU has it, else model exchange.
    #[default]
    Auto,
    /// Co-simulation.
    Cs,
    /// Model exchange (the runner integrates the FMU with its own solver).
    Me,
}

impl std::str::FromStr for Interface {
    type Err = String;
    fn from_str(s: &str) -> Result<Interface, String> {
        match s {
            "auto" => Ok(Interface::Auto),
            "cs" => Ok(Interface::Cs),
            "me" => Ok(Interface::Me),
            other => Err(format!("interface `{other}`: use cs, me or auto")),
        }
    }
}

/// An imported FMU, ready to instantiate through one interface.
pub struct Fmu {
    /// The parsed model description.
    pub description: ModelDescription,
    /// Where the archive came from.
    pub path: PathBuf,
    /// The folder the archive was unpacked into (resources live below it).
    pub root: PathBuf,
    /// The interface in use (never `Auto`).
    pub interface: Interface,
    model_identifier: String,
    loaded: Arc<Loaded>,
    api: Api,
    kind: Kind,
}

/// The resolved functions common to the FMU's FMI version.
#[derive(Clone, Copy)]
pub(crate) enum Api {
    Fmi2(Fmi2Functions),
    Fmi3(Fmi3Functions),
}

/// The resolved functions of the interface in use.
#[derive(Clone, Copy)]
pub(crate) enum Kind {
    Cs2(Fmi2CsFunctions),
    Me2(Fmi2MeFunctions),
    Cs3(Fmi3CsFunctions),
    Me3(Fmi3MeFunctions),
}

impl Fmu {
    /// Unpacks, parses and loads the FMU at `path` for co-simulation where it has it, else
    /// model exchange.
    pub fn open(path: &Path) -> Result<Fmu, ImportError> {
        Fmu::open_with(path, Interface::Auto)
    }

    /// Unpacks, parses and loads the FMU at `path` for `interface`.
    pub fn open_with(path: &Path, interface: Interface) -> Result<Fmu, ImportError> {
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
        let unsupported = |message: String| ImportError::Unsupported {
            path: path.to_owned(),
            message,
        };
        let cs = description
            .co_simulation
            .as_ref()
            .map(|c| c.model_identifier.clone());
        let me = description.model_exchange.clone();
        let (interface, model_identifier) = match (interface, cs, me) {
            (Interface::Auto | Interface::Cs, Some(id), _) => (Interface::Cs, id),
            (Interface::Auto | Interface::Me, _, Some(id)) => (Interface::Me, id),
            (Interface::Cs, None, Some(_)) => {
                return Err(unsupported(
                    "the FMU has no CoSimulation interface, only ModelExchange (use --interface me, or interface = \"me\")".into(),
                ));
            }
            (Interface::Me, Some(_), None) => {
                return Err(unsupported(
                    "the FMU has no ModelExchange interface, only CoSimulation (use --interface cs)".into(),
                ));
            }
            _ => {
                let what = if description.scheduled_execution.is_some() {
                    "only ScheduledExecution, which the runner does not support (it needs a scheduler activating model partitions by clock)"
                } else {
                    "neither CoSimulation nor ModelExchange"
                };
                return Err(unsupported(format!("the FMU has {what}")));
            }
        };
        layered::refuse_unsupported(dir.path(), &description, interface).map_err(unsupported)?;
        let fmi3 = description.fmi_version == FmiVersion::Fmi3;
        let binary = binary::find(dir.path(), &model_identifier, fmi3).map_err(|e| match e {
            ImportError::NoBinary {
                expected, present, ..
            } => ImportError::NoBinary {
                path: path.to_owned(),
                expected,
                present,
            },
            other => other,
        })?;
        let entry = format!(
            "binaries/{}/{model_identifier}.so",
            binary::platform_folder(fmi3)
        );
        // SAFETY: loading a shared library runs its initialisers; an FMU's binary is code the
        // user asked to run, and it stays loaded while any instance of it lives.
        let library = unsafe { Library::new(&binary) }.map_err(|e| ImportError::Load {
            path: path.to_owned(),
            entry: entry.clone(),
            // The loader names the unpacked file: name the archive's entry instead.
            message: e
                .to_string()
                .replace(&binary.to_string_lossy().into_owned(), &entry),
        })?;
        let (api, kind) = if fmi3 {
            let api = Api::Fmi3(Fmi3Functions::load(&library, path, &entry)?);
            let kind = match interface {
                Interface::Me => Kind::Me3(Fmi3MeFunctions::load(&library, path, &entry)?),
                _ => Kind::Cs3(Fmi3CsFunctions::load(&library, path, &entry)?),
            };
            (api, kind)
        } else {
            let api = Api::Fmi2(Fmi2Functions::load(&library, path, &entry)?);
            let kind = match interface {
                Interface::Me => Kind::Me2(Fmi2MeFunctions::load(&library, path, &entry)?),
                _ => Kind::Cs2(Fmi2CsFunctions::load(&library, path, &entry)?),
            };
            (api, kind)
        };
        let root = dir.path().to_owned();
        Ok(Fmu {
            description,
            path: path.to_owned(),
            root,
            interface,
            model_identifier,
            loaded: Arc::new(Loaded {
                _library: library,
                _dir: dir,
            }),
            api,
            kind,
        })
    }

    /// The model identifier of the interface in use.
    pub fn model_identifier(&self) -> &str {
        &self.model_identifier
    }

    /// Whether only one instance per process is allowed (CS: its flag; ME: FMI 2's / 3's).
    fn once_per_process(&self) -> bool {
        self.interface == Interface::Cs
            && self
                .description
                .co_simulation
                .as_ref()
                .is_some_and(|c| c.can_be_instantiated_only_once_per_process)
    }

    /// A new instance named `name`, logging into `log`.
    pub fn instantiate(
        &self,
        name: &str,
        log: Arc<Log>,
        logging_on: bool,
    ) -> Result<Instance, ImportError> {
        if self.once_per_process() {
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

    pub(crate) fn kind(&self) -> Kind {
        self.kind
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
