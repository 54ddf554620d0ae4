//! Build and packaging tasks, run as `cargo xtask <task>`:
//!
//! - `fmu`: writes each model's `modelDescription.xml` (FMI 2 and 3) under `modelDescription/`,
//!   builds the model library in release mode and zips `target/fmu/fmi{2,3}/<Model>.fmu`;
//! - `xml [--check]`: only (re)writes the XML, or checks that the committed files are current;
//! - `simulate FMU [--input CSV] [--output CSV] [--stop-time T] [--step-size H]`: runs one of
//!   our packaged FMUs through its C API over its default experiment (inputs interpolated
//!   linearly between CSV rows, as FMPy does), writing every output as CSV;
//! - `run`: the main job: `fmu`, then the closed loop's set-point staircase, `out/servo.csv`.

mod simulate;

use airmotor_fmu::models::{MODEL_IDENTIFIERS, spec_of};
use anyhow::{Context, Result, bail};
use model_description::{FmiVersion, write_model_description};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use zip::write::SimpleFileOptions;

/// FMI versions with their folder name and platform folder.
const VERSIONS: [(FmiVersion, &str, &str); 2] = [
    (FmiVersion::Fmi2, "fmi2", "linux64"),
    (FmiVersion::Fmi3, "fmi3", "x86_64-linux"),
];

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace")
        .to_path_buf()
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

/// Writes `bytes` to `path` through a temporary file and a rename, so no half file is left.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().context("path has a parent")?;
    fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let tmp = path.with_extension("partial");
    fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}

/// The XML of every model and version with the committed path it belongs at.
fn model_descriptions(root: &Path) -> Vec<(PathBuf, String)> {
    let mut out = Vec::new();
    for id in MODEL_IDENTIFIERS {
        let spec = spec_of(id).expect("listed models have specs");
        for (version, folder, _) in VERSIONS {
            let path = root
                .join("modelDescription")
                .join(id)
                .join(folder)
                .join("modelDescription.xml");
            out.push((path, write_model_description(spec, version)));
        }
    }
    out
}

fn xml(root: &Path, check: bool) -> Result<()> {
    let mut stale = Vec::new();
    for (path, text) in model_descriptions(root) {
        let current = fs::read_to_string(&path).unwrap_or_default();
        if current != text {
            if check {
                stale.push(path.display().to_string());
            } else {
                write_atomic(&path, text.as_bytes())?;
                println!("wrote {}", path.display());
            }
        }
    }
    if !stale.is_empty() {
        bail!(
            "modelDescription files are out of date (run `cargo xtask xml`): {}",
            stale.join(", ")
        );
    }
    Ok(())
}

fn build_library(root: &Path) -> Result<PathBuf> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["build", "--release", "--package", "airmotor-fmu", "--lib"])
        .status()
        .context("running cargo build")?;
    if !status.success() {
        bail!("cargo build --release -p airmotor-fmu failed");
    }
    let lib = target_dir(root).join("release").join("libairmotor_fmu.so");
    if !lib.is_file() {
        bail!("the build did not produce {}", lib.display());
    }
    Ok(lib)
}

/// Zips one FMU: the XML and the library renamed to the model identifier.
fn package(out: &Path, id: &str, xml: &str, platform: &str, library: &[u8]) -> Result<()> {
    let mut bytes = Vec::new();
    {
        let mut zip = zip::ZipWriter::new(std::io::Cursor::new(&mut bytes));
        let options = SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .unix_permissions(0o644);
        zip.start_file("modelDescription.xml", options)?;
        zip.write_all(xml.as_bytes())?;
        zip.add_directory("binaries/", options)?;
        zip.add_directory(format!("binaries/{platform}/"), options)?;
        zip.start_file(
            format!("binaries/{platform}/{id}.so"),
            options.unix_permissions(0o755),
        )?;
        zip.write_all(library)?;
        zip.finish()?;
    }
    write_atomic(out, &bytes)
}

fn fmu(root: &Path) -> Result<()> {
    xml(root, false)?;
    let lib_path = build_library(root)?;
    let library = fs::read(&lib_path).with_context(|| format!("reading {}", lib_path.display()))?;
    let target = target_dir(root).join("fmu");
    for id in MODEL_IDENTIFIERS {
        let spec = spec_of(id).expect("listed models have specs");
        for (version, folder, platform) in VERSIONS {
            let out = target.join(folder).join(format!("{id}.fmu"));
            package(
                &out,
                id,
                &write_model_description(spec, version),
                platform,
                &library,
            )?;
            println!("packaged {}", out.display());
        }
    }
    Ok(())
}

fn main() -> Result<()> {
    let root = workspace_root();
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["fmu"] => fmu(&root),
        ["xml"] => xml(&root, false),
        ["xml", "--check"] => xml(&root, true),
        ["simulate", rest @ ..] => simulate::command(rest),
        ["run"] => {
            fmu(&root)?;
            simulate::main_job(&root)
        }
        _ => bail!(
            "usage: cargo xtask fmu | xml [--check] | run | simulate FMU [--input CSV] [--output CSV] [--stop-time T] [--step-size H]"
        ),
    }
}
