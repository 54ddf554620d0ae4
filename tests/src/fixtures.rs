//! Test fixtures for FMU importers: FMUs written in C on one harness (`tests/c_fmus/`),
//! independent of this project's own models, packaged as `.fmu` archives, and broken variants
//! of one of them. [`c_fmu_names`] lists them all (`docs/import.md` says what each covers:
//! every FMI 3 type, arrays, model exchange, resources, memory callbacks).
//!
//! * [`c_fmu`]`("Counter")`: FMI 2.0 co-simulation, `binaries/linux64/Counter.so`; see
//!   [`counter`] for its variables.
//! * [`c_fmu`]`("Integrator")`: FMI 3.0 co-simulation, `binaries/x86_64-linux/Integrator.so`;
//!   see [`integrator`].
//! * [`c_fmu`]`("Trivial")`: FMI 2.0 co-simulation, `binaries/linux64/Trivial.so`: one Real
//!   input `u` (value reference 0), one Real output `y = u` (1), no internal work - for
//!   benchmarks of an importer's own cost per step.
//! * [`c_fmu`]`("Allocator")`: FMI 2.0 co-simulation, `binaries/linux64/Allocator.so`: takes all
//!   its memory from the importer's `allocateMemory` / `freeMemory`, calling them unchecked;
//!   parameters `blocks`, `size`, `leak` (blocks not freed at fmi2FreeInstance) and
//!   `double_free`; output `zeros` (0 when allocateMemory has calloc semantics).
//! * [`malformed`]: a `.fmu` derived from the valid Counter with exactly one thing broken.
//!
//! The sources are in `tests/c_fmus/`: one model file per FMU on the shared harness
//! (`tests/c_fmus/harness/`); `build.rs` compiles them with the C compiler that `cc` finds. Archives are written once per process under this crate's `OUT_DIR`, each to a
//! temporary file that is then renamed into place, so parallel tests and test processes can
//! share them. Every fixture function panics if it cannot build its fixture.

use std::collections::BTreeSet;
use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, PoisonError};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

/// The `Counter` FMU (FMI 2.0 co-simulation, model identifier `Counter`).
///
/// `counter` increments every `period` seconds of simulated time (at `start + k·period`)
/// while `enabled` is true (increments that fall due while it is false are skipped); `flag`
/// toggles at every increment; `echo` is `label + ":" + counter`; `x` is the FMU's time.
/// Every increment is logged with status OK in category `logEvents`. If `period < 0.01`,
/// `fmi2ExitInitializationMode` logs a warning (`logStatusWarning`) and returns fmi2Warning.
/// Messages are sent only while their category is enabled (`loggingOn` of fmi2Instantiate,
/// then fmi2SetDebugLogging), except errors, which are always sent; the logger always gets the
/// format `"%s"` and the message as its one argument.
///
/// `terminate_at`: the step whose end reaches it returns fmi2Discard, computed up to
/// `terminate_at`; then fmi2GetBooleanStatus(fmi2Terminated) is true,
/// fmi2GetRealStatus(fmi2LastSuccessfulTime) is `terminate_at`, and the instance is in
/// stepFailed (fmi2DoStep refused; Get, the status functions, Terminate, Reset allowed).
/// `discard_at`: the first step with `t < discard_at <= t + h` returns fmi2Discard once,
/// computed up to `discard_at` (the last successful time; not terminated); the next fmi2DoStep
/// must start at `discard_at` and continues normally. fmi2GetStatus(fmi2DoStepStatus) gives
/// the last fmi2DoStep's status; fmi2GetStringStatus and fmi2GetIntegerStatus return
/// fmi2Error (nothing is ever pending).
///
/// fmi2Instantiate refuses (NULL, with a logged error) a GUID other than [`counter::GUID`],
/// Model Exchange, and an empty instance name. fmi2DoStep refuses a communication point other
/// than the FMU's time, a step size ≤ 0 and a step past a defined stop time. Parameters are
/// fixed (settable until fmi2ExitInitializationMode), `enabled` also in stepComplete. FMU
/// states, directional derivatives, input / output derivatives, asynchronous steps and every
/// Model Exchange function return fmi2Error with a logged message. Memory comes from
/// `calloc` (`canNotUseMemoryManagementFunctions = true`).
pub mod counter {
    /// The GUID in modelDescription.xml, checked by fmi2Instantiate.
    pub const GUID: &str = "{3f1a9c52-7d4e-4b8a-9c61-5e2f0d8b7a13}";
    /// `counter`: Integer output (discrete, initial exact, start 0).
    pub const COUNTER: u32 = 0;
    /// `period`: Real parameter (fixed, start 0.1, must be > 0).
    pub const PERIOD: u32 = 1;
    /// `enabled`: Boolean input (discrete, start true).
    pub const ENABLED: u32 = 2;
    /// `flag`: Boolean output (discrete, initial exact, start false).
    pub const FLAG: u32 = 3;
    /// `label`: String parameter (fixed, start "counter").
    pub const LABEL: u32 = 4;
    /// `echo`: String output (discrete, calculated): `label:counter`, e.g. `counter:3`.
    pub const ECHO: u32 = 5;
    /// `terminate_at`: Real parameter (fixed, start 1e9).
    pub const TERMINATE_AT: u32 = 6;
    /// `discard_at`: Real parameter (fixed, start 1e9).
    pub const DISCARD_AT: u32 = 7;
    /// `x`: Real output (continuous, calculated): the FMU's time.
    pub const X: u32 = 8;
}

/// The `Integrator` FMU (FMI 3.0 co-simulation, model identifier `Integrator`).
///
/// `y` integrates `u` by explicit Euler with the fixed internal step `h` (a communication step
/// of length H takes `ceil(H/h)` internal steps, the last shortened to end on the
/// communication point); `n` counts internal steps; `positive` is `y > 0`; `k` and `name` are
/// plain parameters the equations do not use.
///
/// `stop_at`: the step whose end reaches it is computed up to `stop_at`, sets
/// `*terminateSimulation = true` and `*lastSuccessfulTime = stop_at`, logs in `logEvents`, and
/// returns fmi3OK (fmi3Warning if `warn`); after it only fmi3Terminate (and Get, Reset,
/// FreeInstance) is accepted.
/// `fail_at` (checked first when both fall in one step): the step whose end reaches it is
/// computed up to `fail_at`, logs an error naming `fail_at` and returns fmi3Error; the
/// instance is then in its error state (Get, Reset and FreeInstance only). `warn`: every
/// successful fmi3DoStep logs a warning (`logStatusWarning`) and returns fmi3Warning.
///
/// fmi3InstantiateCoSimulation refuses (NULL, with a logged error) an instantiation token
/// other than [`integrator::TOKEN`], `eventModeUsed = true`, required intermediate variables
/// and an empty instance name; Model Exchange and Scheduled Execution are refused too. Log
/// messages follow the same rules as Counter's (categories `logEvents`, `logStatusWarning`,
/// `logStatusError`). Getters and setters need `nValues == nValueReferences`. `u` and `warn`
/// can be set in Step Mode; the other parameters until fmi3ExitInitializationMode. Every
/// function of the API is exported; the unsupported ones return fmi3Error with a message.
pub mod integrator {
    /// The instantiation token in modelDescription.xml, checked by fmi3InstantiateCoSimulation.
    pub const TOKEN: &str = "{b2d4e6f8-1a3c-4e5f-8a7b-9c0d1e2f3a4b}";
    /// `time`: Float64, the independent variable.
    pub const TIME: u32 = 0;
    /// `u`: Float64 input (continuous, start 1).
    pub const U: u32 = 1;
    /// `y`: Float64 output (continuous, calculated, 0 at the start time).
    pub const Y: u32 = 2;
    /// `h`: Float64 parameter (fixed, start 0.001, must be > 0): the internal step.
    pub const H: u32 = 3;
    /// `k`: Int32 parameter (fixed, start 2).
    pub const K: u32 = 4;
    /// `n`: Int32 output (discrete, calculated): internal steps so far.
    pub const N: u32 = 5;
    /// `positive`: Boolean output (discrete, calculated): `y > 0`.
    pub const POSITIVE: u32 = 6;
    /// `name`: String parameter (fixed, start "int").
    pub const NAME: u32 = 7;
    /// `stop_at`: Float64 parameter (fixed, start 1e9).
    pub const STOP_AT: u32 = 8;
    /// `fail_at`: Float64 parameter (fixed, start 1e9).
    pub const FAIL_AT: u32 = 9;
    /// `warn`: Boolean parameter (tunable, start false).
    pub const WARN: u32 = 10;
}

/// The largest uncompressed size of one archive entry that an importer is expected to
/// extract (100 MiB); [`Malformed::OversizedEntry`] exceeds it.
pub const MAX_ENTRY_SIZE: u64 = 100 * 1024 * 1024;

/// The uncompressed size of the entry of [`Malformed::OversizedEntry`] (200 MiB of zeros,
/// about 1.3 MB compressed).
pub const OVERSIZED_ENTRY_SIZE: u64 = 200 * 1024 * 1024;

/// The name of the entry of [`Malformed::OversizedEntry`].
pub const OVERSIZED_ENTRY_NAME: &str = "resources/zeros.bin";

/// A C test FMU: its fixture name, model identifier, FMI version, XML and library.
struct CFmu {
    name: &'static str,
    model: &'static str,
    fmi3: bool,
    xml: &'static str,
    library: &'static str,
    /// Files under `resources/` in the archive.
    resources: &'static [(&'static str, &'static [u8])],
}

/// Every C test FMU (the libraries are built by `build.rs`).
const C_FMUS: &[CFmu] = &[
    CFmu {
        name: "Counter",
        model: "Counter",
        fmi3: false,
        xml: include_str!("../c_fmus/Counter/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_COUNTER"),
        resources: &[],
    },
    CFmu {
        name: "Integrator",
        model: "Integrator",
        fmi3: true,
        xml: include_str!("../c_fmus/Integrator/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_INTEGRATOR"),
        resources: &[],
    },
    CFmu {
        name: "Trivial",
        model: "Trivial",
        fmi3: false,
        xml: include_str!("../c_fmus/Trivial/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_TRIVIAL"),
        resources: &[],
    },
    CFmu {
        name: "Allocator",
        model: "Allocator",
        fmi3: false,
        xml: include_str!("../c_fmus/Allocator/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_ALLOCATOR"),
        resources: &[],
    },
    CFmu {
        name: "Feedthrough",
        model: "Feedthrough",
        fmi3: true,
        xml: include_str!("../c_fmus/Feedthrough/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_FEEDTHROUGH"),
        resources: &[],
    },
    CFmu {
        name: "Matrix",
        model: "Matrix",
        fmi3: true,
        xml: include_str!("../c_fmus/Matrix/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_MATRIX"),
        resources: &[],
    },
    CFmu {
        name: "fmi2/BouncingBall",
        model: "BouncingBall",
        fmi3: false,
        xml: include_str!("../c_fmus/BouncingBall/fmi2/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_BOUNCINGBALL2"),
        resources: &[],
    },
    CFmu {
        name: "fmi3/BouncingBall",
        model: "BouncingBall",
        fmi3: true,
        xml: include_str!("../c_fmus/BouncingBall/fmi3/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_BOUNCINGBALL3"),
        resources: &[],
    },
    CFmu {
        name: "fmi2/VanDerPol",
        model: "VanDerPol",
        fmi3: false,
        xml: include_str!("../c_fmus/VanDerPol/fmi2/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_VANDERPOL2"),
        resources: &[],
    },
    CFmu {
        name: "fmi3/VanDerPol",
        model: "VanDerPol",
        fmi3: true,
        xml: include_str!("../c_fmus/VanDerPol/fmi3/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_VANDERPOL3"),
        resources: &[],
    },
    CFmu {
        name: "fmi2/Stair",
        model: "Stair",
        fmi3: false,
        xml: include_str!("../c_fmus/Stair/fmi2/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_STAIR2"),
        resources: &[],
    },
    CFmu {
        name: "fmi3/Stair",
        model: "Stair",
        fmi3: true,
        xml: include_str!("../c_fmus/Stair/fmi3/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_STAIR3"),
        resources: &[],
    },
    CFmu {
        name: "fmi2/Dahlquist",
        model: "Dahlquist",
        fmi3: false,
        xml: include_str!("../c_fmus/Dahlquist/fmi2/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_DAHLQUIST2"),
        resources: &[],
    },
    CFmu {
        name: "fmi3/Dahlquist",
        model: "Dahlquist",
        fmi3: true,
        xml: include_str!("../c_fmus/Dahlquist/fmi3/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_DAHLQUIST3"),
        resources: &[],
    },
    CFmu {
        name: "fmi2/Resource",
        model: "Resource",
        fmi3: false,
        xml: include_str!("../c_fmus/Resource/fmi2/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_RESOURCE2"),
        resources: &[("y.txt", b"2026\n")],
    },
    CFmu {
        name: "fmi3/Resource",
        model: "Resource",
        fmi3: true,
        xml: include_str!("../c_fmus/Resource/fmi3/modelDescription.xml"),
        library: env!("AIRMOTOR_C_FMU_RESOURCE3"),
        resources: &[("y.txt", b"2026\n")],
    },
];

/// The names [`c_fmu`] takes.
pub fn c_fmu_names() -> Vec<&'static str> {
    C_FMUS.iter().map(|f| f.name).collect()
}

fn c_fmu_entry(name: &str) -> &'static CFmu {
    C_FMUS
        .iter()
        .find(|f| f.name == name)
        .unwrap_or_else(|| panic!("no C test FMU {name:?} (there are {:?})", c_fmu_names()))
}

const COUNTER_XML: &str = include_str!("../c_fmus/Counter/modelDescription.xml");

/// The platform folder and library path inside the archive of a C FMU.
fn binary_entry(name: &str) -> String {
    let f = c_fmu_entry(name);
    let folder = if f.fmi3 { "x86_64-linux" } else { "linux64" };
    format!("binaries/{folder}/{}.so", f.model)
}

/// The modelDescription.xml of a C test FMU (see [`c_fmu_names`]), as packaged.
pub fn model_description(name: &str) -> &'static str {
    c_fmu_entry(name).xml
}

/// The shared library that `build.rs` compiled for a C test FMU (see [`c_fmu_names`]).
pub fn c_fmu_library(name: &str) -> PathBuf {
    PathBuf::from(c_fmu_entry(name).library)
}

/// The Counter library built with `-DOMIT_FMI2_GET_STRING_STATUS`: no `fmi2GetStringStatus`.
fn counter_without_get_string_status() -> PathBuf {
    PathBuf::from(env!("AIRMOTOR_C_FMU_COUNTER_NO_GET_STRING_STATUS"))
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn fixture_dir() -> PathBuf {
    Path::new(env!("OUT_DIR")).join("fixtures")
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a
/// reader never sees a partial file.
fn write_atomically(path: &Path, bytes: &[u8]) {
    let dir = path.parent().expect("a fixture path has a folder");
    std::fs::create_dir_all(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let mut file =
        tempfile::NamedTempFile::new_in(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    file.write_all(bytes)
        .and_then(|()| file.flush())
        .unwrap_or_else(|e| panic!("{}: {e}", file.path().display()));
    file.persist(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

/// Builds the file at `path` with `build` unless this process already did, and returns `path`.
fn once(path: PathBuf, build: impl FnOnce() -> Vec<u8>) -> PathBuf {
    static DONE: Mutex<BTreeSet<PathBuf>> = Mutex::new(BTreeSet::new());
    let mut done = DONE.lock().unwrap_or_else(PoisonError::into_inner);
    if !done.contains(&path) {
        write_atomically(&path, &build());
        done.insert(path.clone());
    }
    path
}

/// One entry of an archive to write.
enum Entry {
    /// A regular file (deflated), or a directory if the name ends with `/`.
    File(String, Vec<u8>),
    /// A symbolic link to the target.
    Symlink(String, String),
    /// A one-entry zip archive whose entry is copied verbatim (headers and compressed data).
    Raw(Vec<u8>),
}

fn zip_bytes(entries: &[Entry]) -> Vec<u8> {
    let fail = |e: zip::result::ZipError| -> ! { panic!("writing a fixture archive: {e}") };
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let deflated = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    for entry in entries {
        match entry {
            Entry::File(name, _) if name.ends_with('/') => zip
                .add_directory(name.as_str(), SimpleFileOptions::default())
                .unwrap_or_else(|e| fail(e)),
            Entry::File(name, bytes) => {
                let mode = if name.ends_with(".so") || name.ends_with(".dll") {
                    0o755
                } else {
                    0o644
                };
                zip.start_file(name.as_str(), deflated.unix_permissions(mode))
                    .unwrap_or_else(|e| fail(e));
                zip.write_all(bytes)
                    .unwrap_or_else(|e| panic!("writing {name}: {e}"));
            }
            Entry::Symlink(name, target) => zip
                .add_symlink(name.as_str(), target.as_str(), SimpleFileOptions::default())
                .unwrap_or_else(|e| fail(e)),
            Entry::Raw(archive) => {
                let mut source =
                    ZipArchive::new(Cursor::new(archive.as_slice())).unwrap_or_else(|e| fail(e));
                let file = source.by_index_raw(0).unwrap_or_else(|e| fail(e));
                zip.raw_copy_file(file).unwrap_or_else(|e| fail(e));
            }
        }
    }
    zip.finish().unwrap_or_else(|e| fail(e)).into_inner()
}

/// Writes a zip archive (deflated entries; a name ending with `/` is a directory) to `path`,
/// creating its folder. Names are written as given, unchecked, so any archive can be made.
pub fn write_zip(path: &Path, entries: &[(&str, &[u8])]) {
    let entries: Vec<Entry> = entries
        .iter()
        .map(|(name, bytes)| Entry::File((*name).to_owned(), bytes.to_vec()))
        .collect();
    write_atomically(path, &zip_bytes(&entries));
}

/// The entries of a valid C test FMU.
fn valid_entries(name: &str) -> Vec<Entry> {
    let mut entries = vec![
        Entry::File(
            "modelDescription.xml".to_owned(),
            model_description(name).as_bytes().to_vec(),
        ),
        Entry::File(binary_entry(name), read(&c_fmu_library(name))),
    ];
    for (file, bytes) in c_fmu_entry(name).resources {
        entries.push(Entry::File(format!("resources/{file}"), bytes.to_vec()));
    }
    entries
}

/// A valid `.fmu` of a C test FMU (see [`c_fmu_names`]: "Counter" is FMI 2.0 with
/// `binaries/linux64/Counter.so`, "fmi3/BouncingBall" FMI 3.0 with
/// `binaries/x86_64-linux/BouncingBall.so`), with just its modelDescription.xml and binary.
/// The file is `valid/<name>.fmu` under the fixture folder, so it is named after its model.
pub fn c_fmu(name: &str) -> PathBuf {
    let path = fixture_dir().join("valid").join(format!("{name}.fmu"));
    once(path, || zip_bytes(&valid_entries(name)))
}

/// A kind of broken FMU: each is the valid Counter with exactly one thing changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Malformed {
    /// modelDescription.xml is not well-formed: the end tag `</ModelStructure>` reads
    /// `</ModelStructur>`.
    BadXml,
    /// Schema order violated: `<DefaultExperiment>` comes after `</ModelVariables>` (the
    /// schema wants it before `<ModelVariables>`). Well-formed otherwise.
    SchemaOrder,
    /// Two variables named `counter`: the variable `x` (value reference 8) is renamed.
    DuplicateName,
    /// The input `enabled` has no start value (FMI 2.0 requires one for inputs).
    MissingStart,
    /// The binary lacks `fmi2GetStringStatus` (built with `-DOMIT_FMI2_GET_STRING_STATUS`).
    MissingSymbol,
    /// The binary is only in `binaries/win64/Counter.dll` (the Linux library under a Windows
    /// name): nothing for linux64.
    WrongPlatformFolder,
    /// modelDescription.xml's guid differs from the one the binary checks: fmi2Instantiate
    /// returns NULL.
    GuidMismatch,
    /// An extra entry `../evil.txt` that would land outside the extraction folder.
    PathTraversal,
    /// An extra entry with the absolute name `/tmp/evil.txt`.
    AbsolutePath,
    /// An extra entry `resources/passwd` that is a symbolic link to `/etc/passwd`.
    Symlink,
    /// An extra entry [`OVERSIZED_ENTRY_NAME`] of [`OVERSIZED_ENTRY_SIZE`] zeros (declared and
    /// real), over the [`MAX_ENTRY_SIZE`] limit, though the archive is small.
    OversizedEntry,
    /// No `binaries/` folder at all.
    NoBinary,
}

impl Malformed {
    /// Every kind, in declaration order.
    pub const ALL: [Malformed; 12] = [
        Malformed::BadXml,
        Malformed::SchemaOrder,
        Malformed::DuplicateName,
        Malformed::MissingStart,
        Malformed::MissingSymbol,
        Malformed::WrongPlatformFolder,
        Malformed::GuidMismatch,
        Malformed::PathTraversal,
        Malformed::AbsolutePath,
        Malformed::Symlink,
        Malformed::OversizedEntry,
        Malformed::NoBinary,
    ];
}

/// The GUID written into the modelDescription.xml of [`Malformed::GuidMismatch`].
pub const MISMATCHED_GUID: &str = "{00000000-0000-4000-8000-000000000000}";

/// `text` with the one occurrence of `from` replaced (panics unless there is exactly one, so a
/// fixture cannot silently stop breaking what it claims to).
fn replace_once(text: &str, from: &str, to: &str) -> String {
    assert_eq!(
        text.matches(from).count(),
        1,
        "{from:?} must occur once in the Counter modelDescription.xml"
    );
    text.replacen(from, to, 1)
}

/// The Counter modelDescription.xml with `<DefaultExperiment .../>` moved after
/// `</ModelVariables>`.
fn default_experiment_last(xml: &str) -> String {
    let start = xml.find("  <DefaultExperiment").expect("DefaultExperiment");
    let end = start + xml[start..].find('\n').expect("line end") + 1;
    let line = &xml[start..end];
    let without = format!("{}{}", &xml[..start], &xml[end..]);
    replace_once(
        &without,
        "</ModelVariables>\n",
        &format!("</ModelVariables>\n{line}"),
    )
}

fn malformed_entries(kind: Malformed) -> Vec<Entry> {
    let mut xml = COUNTER_XML.to_owned();
    let mut binary = Some((binary_entry("Counter"), c_fmu_library("Counter")));
    let mut extra = None;
    match kind {
        Malformed::BadXml => xml = replace_once(&xml, "</ModelStructure>", "</ModelStructur>"),
        Malformed::SchemaOrder => xml = default_experiment_last(&xml),
        Malformed::DuplicateName => xml = replace_once(&xml, "name=\"x\"", "name=\"counter\""),
        Malformed::MissingStart => {
            xml = replace_once(&xml, "<Boolean start=\"true\"/>", "<Boolean/>")
        }
        Malformed::MissingSymbol => {
            binary = Some((binary_entry("Counter"), counter_without_get_string_status()));
        }
        Malformed::WrongPlatformFolder => {
            binary = Some((
                "binaries/win64/Counter.dll".to_owned(),
                c_fmu_library("Counter"),
            ));
        }
        Malformed::GuidMismatch => xml = replace_once(&xml, counter::GUID, MISMATCHED_GUID),
        Malformed::PathTraversal => {
            extra = Some(Entry::File(
                "../evil.txt".to_owned(),
                b"written outside the extraction folder\n".to_vec(),
            ));
        }
        Malformed::AbsolutePath => {
            extra = Some(Entry::File(
                "/tmp/evil.txt".to_owned(),
                b"written to an absolute path\n".to_vec(),
            ));
        }
        Malformed::Symlink => {
            extra = Some(Entry::Symlink(
                "resources/passwd".to_owned(),
                "/etc/passwd".to_owned(),
            ));
        }
        Malformed::OversizedEntry => {
            extra = Some(Entry::Raw(zip_of_zeros(
                OVERSIZED_ENTRY_NAME,
                OVERSIZED_ENTRY_SIZE,
            )));
        }
        Malformed::NoBinary => binary = None,
    }
    let mut entries = vec![Entry::File(
        "modelDescription.xml".to_owned(),
        xml.into_bytes(),
    )];
    if let Some((name, library)) = binary {
        entries.push(Entry::File(name, read(&library)));
    }
    entries.extend(extra);
    entries
}

/// A `.fmu` derived from the valid Counter FMU with exactly one thing broken, as `kind`
/// describes. The file is named `Counter.fmu`, in a folder of its own per kind.
pub fn malformed(kind: Malformed) -> PathBuf {
    let path = fixture_dir()
        .join("malformed")
        .join(format!("{kind:?}"))
        .join("Counter.fmu");
    once(path, || zip_bytes(&malformed_entries(kind)))
}

// ---------------------------------------------------------------- a big entry, made cheaply

/// The CRC-32 polynomial in reflected bit order.
const CRC_POLY: u32 = 0xedb8_8320;

/// `a · b` modulo the CRC-32 polynomial, in reflected order (bit 31 is the coefficient of x^0).
fn mult_mod_p(a: u32, mut b: u32) -> u32 {
    let mut product = 0;
    for power in 0..32 {
        if a & (1 << (31 - power)) != 0 {
            product ^= b;
        }
        b = if b & 1 != 0 {
            (b >> 1) ^ CRC_POLY
        } else {
            b >> 1
        };
    }
    product
}

/// x^e modulo the CRC-32 polynomial.
fn x_pow_mod_p(mut e: u64) -> u32 {
    let mut result = 1 << 31;
    let mut square = 1 << 30;
    while e != 0 {
        if e & 1 != 0 {
            result = mult_mod_p(result, square);
        }
        square = mult_mod_p(square, square);
        e >>= 1;
    }
    result
}

/// The CRC-32 of `n` zero bytes: each zero byte multiplies the register by x^8.
fn crc32_of_zeros(n: u64) -> u32 {
    mult_mod_p(x_pow_mod_p(8 * n), 0xffff_ffff) ^ 0xffff_ffff
}

/// Deflate's bit order: values least significant bit first.
#[derive(Default)]
struct Bits {
    out: Vec<u8>,
    pending: u64,
    count: u32,
}

impl Bits {
    fn put(&mut self, value: u32, bits: u32) {
        self.pending |= u64::from(value) << self.count;
        self.count += bits;
        while self.count >= 8 {
            self.out.push(self.pending as u8);
            self.pending >>= 8;
            self.count -= 8;
        }
    }

    fn finish(mut self) -> Vec<u8> {
        if self.count > 0 {
            self.out.push(self.pending as u8);
        }
        self.out
    }
}

/// A raw deflate stream of `n` zero bytes: one fixed-Huffman block holding a literal 0, then
/// matches of length 258 at distance 1, then literals for the rest.
fn deflate_zeros(n: u64) -> Vec<u8> {
    // Fixed Huffman codes (RFC 1951 3.2.6), bit-reversed because Huffman codes are sent most
    // significant bit first: literal 0 = 00110000, length 258 (code 285) = 11000101 followed
    // by distance 1 (code 0) = 00000, end of block (code 256) = 0000000.
    const LITERAL_ZERO: u32 = 0b0000_1100;
    const MATCH_258_DISTANCE_1: u32 = 0b1010_0011;
    let mut bits = Bits::default();
    bits.put(1, 1); // BFINAL
    bits.put(1, 2); // BTYPE = 01: fixed Huffman codes
    let mut left = n;
    if left > 0 {
        bits.put(LITERAL_ZERO, 8);
        left -= 1;
    }
    while left >= 258 {
        bits.put(MATCH_258_DISTANCE_1, 13);
        left -= 258;
    }
    for _ in 0..left {
        bits.put(LITERAL_ZERO, 8);
    }
    bits.put(0, 7); // end of block
    bits.finish()
}

/// A zip archive with one deflated entry `name` of `size` zero bytes (under 4 GiB).
fn zip_of_zeros(name: &str, size: u64) -> Vec<u8> {
    let size = u32::try_from(size).expect("under 4 GiB: no ZIP64");
    let data = deflate_zeros(u64::from(size));
    let compressed = u32::try_from(data.len()).expect("small");
    let crc = crc32_of_zeros(u64::from(size));
    let name_len = u16::try_from(name.len()).expect("short name");
    const DOS_DATE_1980_01_01: u16 = (1 << 5) | 1;
    let mut out = Vec::with_capacity(data.len() + 128);
    // local file header
    out.extend(0x0403_4b50u32.to_le_bytes());
    out.extend(20u16.to_le_bytes()); // version needed: 2.0 (deflate)
    out.extend(0u16.to_le_bytes()); // flags
    out.extend(8u16.to_le_bytes()); // method: deflate
    out.extend(0u16.to_le_bytes()); // time
    out.extend(DOS_DATE_1980_01_01.to_le_bytes());
    out.extend(crc.to_le_bytes());
    out.extend(compressed.to_le_bytes());
    out.extend(size.to_le_bytes());
    out.extend(name_len.to_le_bytes());
    out.extend(0u16.to_le_bytes()); // extra field length
    out.extend(name.as_bytes());
    out.extend(&data);
    // central directory
    let directory = u32::try_from(out.len()).expect("small");
    out.extend(0x0201_4b50u32.to_le_bytes());
    out.extend(0x031eu16.to_le_bytes()); // made by: Unix, spec 3.0
    out.extend(20u16.to_le_bytes());
    out.extend(0u16.to_le_bytes());
    out.extend(8u16.to_le_bytes());
    out.extend(0u16.to_le_bytes());
    out.extend(DOS_DATE_1980_01_01.to_le_bytes());
    out.extend(crc.to_le_bytes());
    out.extend(compressed.to_le_bytes());
    out.extend(size.to_le_bytes());
    out.extend(name_len.to_le_bytes());
    out.extend(0u16.to_le_bytes()); // extra field length
    out.extend(0u16.to_le_bytes()); // comment length
    out.extend(0u16.to_le_bytes()); // disk number
    out.extend(0u16.to_le_bytes()); // internal attributes
    out.extend((0o100_644u32 << 16).to_le_bytes()); // external attributes: regular file
    out.extend(0u32.to_le_bytes()); // local header offset
    out.extend(name.as_bytes());
    let directory_size = u32::try_from(out.len()).expect("small") - directory;
    // end of central directory
    out.extend(0x0605_4b50u32.to_le_bytes());
    out.extend(0u16.to_le_bytes());
    out.extend(0u16.to_le_bytes());
    out.extend(1u16.to_le_bytes());
    out.extend(1u16.to_le_bytes());
    out.extend(directory_size.to_le_bytes());
    out.extend(directory.to_le_bytes());
    out.extend(0u16.to_le_bytes());
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;

    fn crc32_bitwise(bytes: &[u8]) -> u32 {
        let mut crc = 0xffff_ffffu32;
        for &b in bytes {
            crc ^= u32::from(b);
            for _ in 0..8 {
                crc = if crc & 1 != 0 {
                    (crc >> 1) ^ CRC_POLY
                } else {
                    crc >> 1
                };
            }
        }
        crc ^ 0xffff_ffff
    }

    #[test]
    fn crc_of_zeros_matches_the_bytewise_crc() {
        for n in [0usize, 1, 2, 7, 258, 1000, 65_537] {
            assert_eq!(
                crc32_of_zeros(n as u64),
                crc32_bitwise(&vec![0; n]),
                "n = {n}"
            );
        }
    }

    #[test]
    fn the_zip_crate_reads_the_hand_made_entry_back() {
        for n in [0u64, 1, 259, 300_000] {
            let bytes = zip_of_zeros("zeros.bin", n);
            let mut archive = ZipArchive::new(Cursor::new(bytes)).expect("archive");
            let mut file = archive.by_index(0).expect("entry");
            assert_eq!(file.size(), n);
            let mut data = Vec::new();
            file.read_to_end(&mut data)
                .expect("inflates with a matching CRC");
            assert_eq!(data.len() as u64, n);
            assert!(data.iter().all(|&b| b == 0));
        }
    }
}
