//! `airmotor`: the command line of the runner. Exit status 0 when all went well, 1 when a
//! criterion failed, 2 for an error (one line on stderr).

use airmotor_runner::import::{Fmu, Log};
use airmotor_runner::run::run_scenario;
use airmotor_runner::simulate::{SimulateOptions, simulate};
use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

/// Import FMI co-simulation FMUs, run scenario files, identify and validate models.
#[derive(Parser)]
#[command(name = "airmotor", version, about)]
struct Cli {
    /// Print every message the FMUs log as it arrives.
    #[arg(long, global = true)]
    log: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Show an FMU's version, capabilities, default experiment and variables.
    Info {
        /// The `.fmu` file.
        fmu: PathBuf,
    },
    /// Simulate one FMU (fmusim / FMPy semantics).
    Simulate {
        /// The `.fmu` file.
        fmu: PathBuf,
        /// Start time (default: the FMU's default experiment, else 0).
        #[arg(long)]
        start_time: Option<f64>,
        /// Stop time (default: the FMU's default experiment, else start + 1).
        #[arg(long)]
        stop_time: Option<f64>,
        /// Communication step (default: the default experiment's step, else (stop - start) / 500).
        #[arg(long)]
        step_size: Option<f64>,
        /// CSV with `time` and input columns (continuous inputs interpolated, discrete held).
        #[arg(long)]
        input_file: Option<PathBuf>,
        /// Where to write the results (default: `<model>_out.csv`).
        #[arg(long)]
        output_file: Option<PathBuf>,
        /// A start value, `NAME=VALUE` (repeatable).
        #[arg(long = "start-value", value_name = "NAME=VALUE")]
        start_values: Vec<String>,
        /// A variable to record (repeatable; default: every output).
        #[arg(long = "output-variable", value_name = "NAME")]
        output_variables: Vec<String>,
    },
    /// Run a scenario file.
    Run {
        /// The scenario (TOML).
        scenario: PathBuf,
        /// Output folder (default: `out/<scenario name>`).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

fn info(path: &std::path::Path) -> Result<()> {
    let fmu = Fmu::open(path)?;
    print!("{}", airmotor_runner::simulate::describe(&fmu));
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let log = Arc::new(Log::new(cli.log));
    let result: Result<u8> = match &cli.command {
        Command::Info { fmu } => info(fmu).map(|_| 0),
        Command::Simulate {
            fmu,
            start_time,
            stop_time,
            step_size,
            input_file,
            output_file,
            start_values,
            output_variables,
        } => {
            let options = SimulateOptions {
                start_time: *start_time,
                stop_time: *stop_time,
                step_size: *step_size,
                input_file: input_file.clone(),
                output_file: output_file.clone(),
                start_values: start_values.clone(),
                output_variables: output_variables.clone(),
            };
            simulate(fmu, &options, log.clone())
                .map(|outcome| {
                    eprintln!(
                        "{} steps, {} rows, written to {}",
                        outcome.steps,
                        outcome.rows,
                        outcome.file.display()
                    );
                    0
                })
                .map_err(anyhow::Error::from)
        }
        Command::Run { scenario, out } => {
            let stem = scenario
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into());
            let out = out
                .clone()
                .unwrap_or_else(|| PathBuf::from("out").join(stem));
            run_scenario(scenario, &out, log.clone())
                .with_context(|| format!("running {}", scenario.display()))
                .map(|finished| {
                    let s = &finished.summary;
                    eprintln!(
                        "{}: {} steps, {} rows -> {}",
                        s.scenario,
                        s.outcome.steps,
                        s.outcome.rows,
                        out.join(&s.results).display()
                    );
                    if let Some(t) = &s.outcome.terminated_by {
                        eprintln!("terminated early by {t}");
                    }
                    0
                })
        }
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(error) => {
            // One line: the chain of causes, outermost first.
            let text: Vec<String> = error.chain().map(|e| e.to_string()).collect();
            eprintln!("error: {}", text.join(": "));
            ExitCode::from(2)
        }
    }
}
