//! `airmotor`: the command line of the runner. Exit status 0 when all went well, 1 when a
//! criterion failed, 2 for an error (one line on stderr), 130 / 143 when Ctrl-C / SIGTERM
//! stopped it (one line saying what was kept). A panic is a bug: one line asking for a
//! report, and status 2.

use airmotor_runner::import::{Fmu, Interface, Log, Logging};
use airmotor_runner::interrupt;
use airmotor_runner::me::SolverOptions;
use airmotor_runner::record::write_atomic;
use airmotor_runner::run::{RunOptions, run_scenario_with};
use airmotor_runner::scenario::{HardwareChoice, LoadOptions};
use airmotor_runner::simulate::{SimulateOptions, simulate};
use airmotor_runner::solver::SolverKind;
use airmotor_sysid::data::from_csv;
use airmotor_sysid::model::Identified;
use airmotor_sysid::predict::{Mode, Predictor};
use airmotor_sysid::study::spec::ModelSpec;
use airmotor_sysid::study::{self, StudyOptions};
use airmotor_sysid::util::progress::TerminalProgress;
use airmotor_sysid::validate::metrics::metrics;
use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

#[cfg(feature = "hardware")]
#[path = "cli/rig.rs"]
mod rig;

/// Import FMI co-simulation FMUs, run scenario files, identify and validate models.
#[derive(Parser)]
#[command(name = "airmotor", version, about)]
struct Cli {
    /// Turn the FMUs' logging on and print their messages as they arrive: `--log` for every
    /// category an FMU declares but `logCalls`, `--log=logEvents,logCalls` for those.
    #[arg(
        long,
        global = true,
        value_name = "CATEGORY,...",
        num_args = 0..=1,
        require_equals = true,
        default_missing_value = ""
    )]
    log: Option<String>,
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
        /// A start value, `NAME=VALUE` (repeatable; applied after --parameters-file).
        #[arg(long = "start-value", value_name = "NAME=VALUE")]
        start_values: Vec<String>,
        /// Start values from a parameter file (what `airmotor design` writes).
        #[arg(long)]
        parameters_file: Option<PathBuf>,
        /// Where the file's names live in the FMU, e.g. `controller.` for AirMotorServo.
        #[arg(long)]
        parameters_prefix: Option<String>,
        /// A variable to record (repeatable; default: every output).
        #[arg(long = "output-variable", value_name = "NAME")]
        output_variables: Vec<String>,
        /// `cs` (co-simulation), `me` (model exchange: the runner's solver integrates the FMU)
        /// or `auto` (co-simulation where the FMU has it).
        #[arg(long, default_value = "auto")]
        interface: Interface,
        /// Model exchange: `dopri5` (adaptive Dormand-Prince 5(4)), `bdf2` (stiff) or `euler`.
        #[arg(long, default_value = "dopri5")]
        solver: SolverKind,
        /// Model exchange: relative tolerance (default: the FMU's default experiment, else 1e-5).
        #[arg(long)]
        relative_tolerance: Option<f64>,
        /// Model exchange: largest solver step; Euler's fixed step (default: the communication step).
        #[arg(long)]
        max_step: Option<f64>,
        /// Run even a grid of more than 1e8 steps or a CSV estimated above 5 GB.
        #[arg(long)]
        force: bool,
    },
    /// Identify linear and nonlinear (NARX) models from input/output data in a CSV file, and validate them.
    Identify {
        /// The CSV file (header row; `time` optional).
        data: PathBuf,
        /// Input column.
        #[arg(long)]
        input: String,
        /// Output column.
        #[arg(long)]
        output: String,
        /// A model, `KIND:key=value,...` (repeatable): arx, armax, oe, rls, arx-orders, rbf, rrbf, grnn, mlp, anfis, poly.
        #[arg(long = "model", value_name = "SPEC", required = true)]
        models: Vec<String>,
        /// Fraction of the samples for estimation; the rest tests.
        #[arg(long, default_value_t = 0.5)]
        split: f64,
        /// Scale input and output to [-1, 1] (the scaling is stored in the model).
        #[arg(long)]
        normalize: bool,
        /// Remove the means of the estimation set.
        #[arg(long)]
        remove_offset: bool,
        /// Keep only samples whose output lies in LOW:HIGH (an operating region).
        #[arg(long, value_name = "LOW:HIGH")]
        select_output: Option<String>,
        /// Only rows with time >= T.
        #[arg(long)]
        from: Option<f64>,
        /// Only rows with time <= T.
        #[arg(long)]
        to: Option<f64>,
        /// Lags of the correlation tests.
        #[arg(long, default_value_t = 20)]
        lags: usize,
        /// Write the report as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Save each model as DIR/<name>.json (for `airmotor predict`).
        #[arg(long, value_name = "DIR")]
        save_models: Option<PathBuf>,
    },
    /// Predict with a saved model on new data, one step ahead or free run.
    Predict {
        /// A model saved by `identify --save-models`.
        model: PathBuf,
        /// The CSV file.
        data: PathBuf,
        /// Input column.
        #[arg(long)]
        input: String,
        /// Output column (measured, for the fit).
        #[arg(long)]
        output: String,
        /// `osa` (one step ahead) or `free-run` (also `mpo`).
        #[arg(long, default_value = "free-run")]
        mode: String,
        /// Write the measured and the predicted output here (CSV, one row per data row).
        #[arg(long)]
        output_file: Option<PathBuf>,
    },
    /// Design the speed controller from saved models and targets: writes a SpeedController
    /// parameter file and prints the design report.
    Design {
        /// The targets file (TOML; docs/design.md). Flags below add to it or override it.
        #[arg(long)]
        targets: Option<PathBuf>,
        /// The medium region's saved linear model.
        #[arg(long)]
        medium: Option<PathBuf>,
        /// The high region's saved linear model.
        #[arg(long)]
        high: Option<PathBuf>,
        /// The sample period the models were identified at, s (the controller runs at it).
        #[arg(long)]
        sample_period: Option<f64>,
        /// Natural frequency of the dominant pair, rad/s (medium and high, where the targets
        /// file gives none).
        #[arg(long)]
        natural_frequency: Option<f64>,
        /// Damping of the dominant pair.
        #[arg(long)]
        damping: Option<f64>,
        /// Or the 10-90 % rise time, s.
        #[arg(long)]
        rise_time: Option<f64>,
        /// And the overshoot, %.
        #[arg(long)]
        overshoot: Option<f64>,
        /// Auxiliary poles, z-plane, comma-separated (e.g. `0.8,0.8`).
        #[arg(long, value_delimiter = ',')]
        auxiliary: Vec<f64>,
        /// T: `static` (T = S(1)), `dominant` or `poles` (T = P / B(1)).
        #[arg(long)]
        t: Option<String>,
        /// Where to write the parameter file.
        #[arg(long, default_value = "designed.toml")]
        out: PathBuf,
        /// Write the design report as JSON here.
        #[arg(long)]
        report: Option<PathBuf>,
    },
    /// Run a scenario file.
    Run {
        /// The scenario (TOML).
        scenario: PathBuf,
        /// Output folder (default: `out/<scenario name>`); replaced as a whole when the run
        /// finishes, left as it was (the run in `<out>.failed`) when it fails.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Run even a grid of more than 1e8 steps or a CSV estimated above 5 GB.
        #[arg(long)]
        force: bool,
        /// Replace unit UNIT by the device described in DEVICE.toml, at HOST:PORT when given
        /// (repeatable); the run is then paced in real time at the experiment's step.
        #[arg(long = "hardware", value_name = "UNIT=DEVICE.toml[@HOST:PORT]")]
        hardware: Vec<String>,
        /// Stop the experiment at T s instead of the scenario's stop time (a shortened run).
        #[arg(long, value_name = "T")]
        stop_time: Option<f64>,
        /// Run the devices' link threads SCHED_FIFO with memory locked (where the process may).
        #[arg(long)]
        realtime: bool,
        /// Check the scenario, device files, register maps and connections, and say what a run
        /// would do; write nothing and talk to no device.
        #[arg(long)]
        dry_run: bool,
    },
    /// The rig emulator and the probe (Modbus TCP).
    #[cfg(feature = "hardware")]
    Rig {
        #[command(subcommand)]
        command: RigCommand,
    },
}

#[cfg(feature = "hardware")]
#[derive(Subcommand)]
enum RigCommand {
    /// Serve a plant FMU stepped in real time behind a Modbus TCP server laid out by a device
    /// file (the same register map the adapter uses).
    Serve {
        /// The plant FMU (e.g. target/fmu/fmi3/AirMotor.fmu).
        #[arg(long)]
        fmu: PathBuf,
        /// The device file whose register map to serve.
        #[arg(long)]
        device: PathBuf,
        /// TCP port (0: any free port; the address is printed on the first line).
        #[arg(long, default_value_t = 5020)]
        port: u16,
        /// Address to listen on.
        #[arg(long, default_value = "127.0.0.1")]
        bind: String,
        /// The plant's step in real time, s.
        #[arg(long, default_value_t = 0.001)]
        step: f64,
        /// Stop after this many seconds (default: run until SIGINT / SIGTERM).
        #[arg(long)]
        duration: Option<f64>,
        /// A start value or parameter of the FMU, `NAME=VALUE` (repeatable).
        #[arg(long = "start-value", value_name = "NAME=VALUE")]
        start_values: Vec<String>,
        /// Run the plant's loop SCHED_FIFO with memory locked.
        #[arg(long)]
        realtime: bool,
        /// Print one line per write received (`write holding 0 850`).
        #[arg(long)]
        log_writes: bool,
        /// Fault injection: answer every request after the N-th late by --delay-ms.
        #[arg(long, value_name = "N")]
        delay_after: Option<u64>,
        /// Fault injection: how late, ms.
        #[arg(long, default_value_t = 0.0)]
        delay_ms: f64,
        /// Fault injection: stop answering after N requests.
        #[arg(long, value_name = "N")]
        stop_after: Option<u64>,
        /// Fault injection: close the connection on each request after the N-th.
        #[arg(long, value_name = "N")]
        drop_after: Option<u64>,
        /// Fault injection: answer with --exception-code after N requests.
        #[arg(long, value_name = "N")]
        exception_after: Option<u64>,
        /// Fault injection: the exception code.
        #[arg(long, default_value_t = 4)]
        exception_code: u8,
    },
    /// Time a device's requests: round trip median / p99 / max over N cycles.
    Probe {
        /// HOST:PORT (overrides the device file's connection).
        address: String,
        /// The device file.
        #[arg(long)]
        device: PathBuf,
        /// Cycles to time.
        #[arg(long, default_value_t = 1000)]
        count: usize,
        /// Time between cycles, ms (0: back to back).
        #[arg(long, default_value_t = 0.0)]
        interval_ms: f64,
        /// Time the whole cycle, writing the safe values (default: only the reads).
        #[arg(long)]
        exchange: bool,
        /// Per-request timeout, ms.
        #[arg(long, default_value_t = 100.0)]
        timeout_ms: f64,
        /// Write the report as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
    },
}

fn info(path: &std::path::Path) -> Result<()> {
    let fmu = Fmu::open(path)?;
    print!("{}", airmotor_runner::simulate::describe(&fmu));
    Ok(())
}

/// `airmotor identify`.
#[allow(clippy::too_many_arguments)]
fn identify(
    data: &Path,
    input: &str,
    output: &str,
    models: &[String],
    options: StudyOptions,
    select: Option<&str>,
    window: (Option<f64>, Option<f64>),
    json: Option<&Path>,
    save: Option<&Path>,
) -> Result<u8> {
    let specs = models
        .iter()
        .map(|m| ModelSpec::parse(m))
        .collect::<Result<Vec<_>, _>>()?;
    let mut dataset = from_csv(data, input, output, window)?;
    if let Some(range) = select {
        let (low, high) = range
            .split_once(':')
            .with_context(|| format!("--select-output {range}: write LOW:HIGH"))?;
        let low: f64 = low
            .trim()
            .parse()
            .with_context(|| format!("--select-output {range}: {low} is not a number"))?;
        let high: f64 = high
            .trim()
            .parse()
            .with_context(|| format!("--select-output {range}: {high} is not a number"))?;
        dataset = dataset.select_output_range(low, high);
    }
    let report = study::run_with(&dataset, &specs, &options, &mut TerminalProgress::auto())?;
    print!("{}", study::table(&report));
    if let Some(path) = json {
        write_atomic(path, &serde_json::to_vec_pretty(&report)?)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(dir) = save {
        for m in &report.models {
            let path = dir.join(format!("{}.json", m.name));
            write_atomic(&path, &serde_json::to_vec_pretty(&m.model)?)
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    Ok(0)
}

/// `airmotor predict`.
fn predict(
    model: &Path,
    data: &Path,
    input: &str,
    output: &str,
    mode: &str,
    out: Option<&Path>,
) -> Result<u8> {
    let text =
        std::fs::read_to_string(model).with_context(|| format!("reading {}", model.display()))?;
    let model: Identified = serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: not a model saved by `airmotor identify --save-models`",
            model.display()
        )
    })?;
    let mode: Mode = mode.parse().map_err(|e| anyhow::anyhow!("--mode {e}"))?;
    let dataset = from_csv(data, input, output, (None, None))?;
    let prediction = model.predict(&dataset, mode);
    let m = metrics(&dataset.y, &prediction.yhat, &prediction.used);
    println!(
        "{} samples: fit {:.2} %, RMSE {:.6}, MSE {:.6e}",
        m.n, m.fit_percent, m.rmse, m.mse
    );
    if let Some(path) = out {
        let mut text = String::from("\"measured\",\"predicted\"\n");
        for (y, p) in dataset.y.iter().zip(&prediction.yhat) {
            text.push_str(&format!("{y},{p}\n"));
        }
        write_atomic(path, text.as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(0)
}

/// Where bugs are reported.
const REPORT_AT: &str = concat!(env!("CARGO_PKG_REPOSITORY"), "/issues");

/// A panic is a bug: one line saying what failed and where to report it, the temporary
/// files removed, and status 2 (not Rust's 101 with a backtrace hint).
fn install_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        let payload = info.payload();
        let what = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".into());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!(
            "error: internal error: {}{at}; this is a bug in airmotor {}, please report it at {REPORT_AT} with the command you ran",
            what.replace('\n', " "),
            env!("CARGO_PKG_VERSION")
        );
        airmotor_runner::cleanup::try_remove_all();
        std::process::exit(2);
    }));
}

/// The options of `airmotor design` beside the targets file.
struct DesignFlags<'a> {
    medium: Option<&'a Path>,
    high: Option<&'a Path>,
    sample_period: Option<f64>,
    natural_frequency: Option<f64>,
    damping: Option<f64>,
    rise_time: Option<f64>,
    overshoot: Option<f64>,
    auxiliary: &'a [f64],
    t: Option<&'a str>,
}

/// `airmotor design`.
fn design(
    targets: Option<&Path>,
    flags: &DesignFlags<'_>,
    outputs: &airmotor_runner::design::Outputs,
) -> Result<u8> {
    use airmotor_runner::design::{RegionTargets, TargetsFile};
    let (mut file, base) = match targets {
        Some(p) => (
            TargetsFile::read(p)?,
            p.parent().map(Path::to_owned).unwrap_or_default(),
        ),
        None => (TargetsFile::default(), PathBuf::new()),
    };
    let cwd = std::env::current_dir().context("the current directory")?;
    if flags.sample_period.is_some() {
        file.sample_period = flags.sample_period;
    }
    let t_mode = flags
        .t
        .map(|t| {
            serde_json::from_value(serde_json::Value::String(t.to_owned()))
                .with_context(|| format!("--t {t}: use static, dominant or poles"))
        })
        .transpose()?;
    for (flag, section) in [
        (flags.medium, &mut file.medium),
        (flags.high, &mut file.high),
    ] {
        if flag.is_none() && section.is_none() {
            continue;
        }
        let s = section.get_or_insert_with(RegionTargets::default);
        if let Some(m) = flag {
            // A flag's path is relative to the current directory, not the targets file.
            s.model = Some(cwd.join(m).display().to_string());
        }
        let given = s.natural_frequency.is_some() || s.rise_time.is_some();
        if !given {
            s.natural_frequency = flags.natural_frequency;
            s.damping = flags.damping;
            s.rise_time = flags.rise_time;
            s.overshoot_percent = flags.overshoot;
            if s.auxiliary.is_empty() {
                s.auxiliary = flags.auxiliary.to_vec();
            }
        }
        if t_mode.is_some() {
            s.t = t_mode;
        }
    }
    let source = targets
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| "command-line targets".into());
    let (outcome, notes) = airmotor_runner::design::run(&file, &base, outputs, &source)?;
    print!("{}", airmotor_runner::design::report_text(&outcome, &notes));
    eprintln!(
        "{} parameters written to {}",
        outcome.values.len(),
        outputs.parameters.display()
    );
    Ok(0)
}

fn main() -> ExitCode {
    install_panic_hook();
    let cli = Cli::parse();
    if let Err(e) = interrupt::install(std::time::Duration::from_secs(2)) {
        eprintln!("error: cannot install the signal handlers: {e}");
        return ExitCode::from(2);
    }
    // A way for the test suite to reach the panic hook; not in release builds.
    #[cfg(debug_assertions)]
    if std::env::var_os("AIRMOTOR_TEST_PANIC").is_some() {
        panic!("AIRMOTOR_TEST_PANIC is set");
    }
    let logging = Logging::from_flag(cli.log.as_deref());
    let log = Arc::new(Log::new(logging != Logging::Off));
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
            parameters_file,
            parameters_prefix,
            output_variables,
            interface,
            solver,
            relative_tolerance,
            max_step,
            force,
        } => {
            let options = SimulateOptions {
                interface: *interface,
                solver: SolverOptions {
                    solver: *solver,
                    relative_tolerance: *relative_tolerance,
                    max_step: *max_step,
                },
                parameters_file: parameters_file.clone(),
                parameters_prefix: parameters_prefix.clone(),
                start_time: *start_time,
                stop_time: *stop_time,
                step_size: *step_size,
                input_file: input_file.clone(),
                output_file: output_file.clone(),
                start_values: start_values.clone(),
                output_variables: output_variables.clone(),
                logging: logging.clone(),
                force: *force,
            };
            simulate(fmu, &options, log.clone())
                .map(|outcome| {
                    eprintln!(
                        "{} steps, {} rows, written to {}",
                        outcome.steps,
                        outcome.rows,
                        outcome.file.display()
                    );
                    if let Some(me) = outcome.me {
                        eprintln!(
                            "model exchange: {} solver steps ({} rejected, {} evaluations), {} time, {} state and {} step events",
                            me.solver.steps,
                            me.solver.rejected,
                            me.solver.evaluations,
                            me.time_events,
                            me.state_events,
                            me.step_events
                        );
                    }
                    if let Some(t) = &outcome.terminated_by {
                        eprintln!("terminated early by {t}");
                    }
                    0
                })
                .map_err(anyhow::Error::from)
        }
        Command::Identify {
            data,
            input,
            output,
            models,
            split,
            normalize,
            remove_offset,
            select_output,
            from,
            to,
            lags,
            json,
            save_models,
        } => {
            let options = StudyOptions {
                split: *split,
                normalize: *normalize,
                remove_offset: *remove_offset,
                lags: *lags,
            };
            identify(
                data,
                input,
                output,
                models,
                options,
                select_output.as_deref(),
                (*from, *to),
                json.as_deref(),
                save_models.as_deref(),
            )
        }
        Command::Predict {
            model,
            data,
            input,
            output,
            mode,
            output_file,
        } => predict(model, data, input, output, mode, output_file.as_deref()),
        Command::Design {
            targets,
            medium,
            high,
            sample_period,
            natural_frequency,
            damping,
            rise_time,
            overshoot,
            auxiliary,
            t,
            out,
            report,
        } => design(
            targets.as_deref(),
            &DesignFlags {
                medium: medium.as_deref(),
                high: high.as_deref(),
                sample_period: *sample_period,
                natural_frequency: *natural_frequency,
                damping: *damping,
                rise_time: *rise_time,
                overshoot: *overshoot,
                auxiliary,
                t: t.as_deref(),
            },
            &airmotor_runner::design::Outputs {
                parameters: out.clone(),
                report: report.clone(),
            },
        ),
        Command::Run {
            scenario,
            out,
            hardware,
            stop_time,
            realtime,
            dry_run,
            force,
        } => run(
            scenario,
            out.as_deref(),
            hardware,
            (*realtime, *dry_run),
            *stop_time,
            log.clone(),
            LoadOptions {
                logging: logging.clone(),
                force: *force,
            },
        ),
        #[cfg(feature = "hardware")]
        Command::Rig { command } => rig::command(command, log.clone()),
    };
    if !interrupt::claim_exit() {
        // The signal watcher is ending the process (and says what was kept).
        loop {
            std::thread::park();
        }
    }
    match result {
        Ok(code) => ExitCode::from(code),
        Err(_) if interrupt::requested().is_some() => {
            // Stopped by a signal: one line saying what was kept.
            let signal = interrupt::requested().unwrap_or(libc::SIGINT);
            eprintln!("{}", interrupt::line(signal));
            ExitCode::from(interrupt::exit_status(signal))
        }
        Err(error) => {
            // One line: the chain of causes, outermost first (a cause an outer message
            // already ends with is not repeated).
            let mut text: Vec<String> = Vec::new();
            for cause in error.chain().map(|e| e.to_string()) {
                if !text.last().is_some_and(|outer| outer.ends_with(&cause)) {
                    text.push(cause);
                }
            }
            eprintln!("error: {}", text.join(": "));
            ExitCode::from(2)
        }
    }
}

/// `airmotor run`.
fn run(
    scenario: &Path,
    out: Option<&Path>,
    hardware: &[String],
    (realtime, dry_run): (bool, bool),
    stop_time: Option<f64>,
    log: Arc<Log>,
    load: LoadOptions,
) -> Result<u8> {
    let mut choice = HardwareChoice {
        realtime,
        ..HardwareChoice::default()
    };
    for h in hardware {
        let (unit, device) = h
            .split_once('=')
            .with_context(|| format!("--hardware {h}: write UNIT=DEVICE.toml[@HOST:PORT]"))?;
        let unit = unit.trim().to_owned();
        let (device, address) = match device.rsplit_once('@') {
            Some((d, a)) => (d, Some(a)),
            None => (device, None),
        };
        if let Some(a) = address {
            choice.addresses.push((unit.clone(), a.trim().to_owned()));
        }
        choice.swaps.push((unit, PathBuf::from(device.trim())));
    }
    let options = RunOptions {
        load,
        hardware: choice,
        stop_time,
    };
    if dry_run {
        let text = airmotor_runner::run::dry_run(scenario, log, options)
            .with_context(|| format!("checking {}", scenario.display()))?;
        print!("{text}");
        return Ok(0);
    }
    {
        {
            let stem = scenario
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into());
            let out = out
                .map(Path::to_owned)
                .unwrap_or_else(|| PathBuf::from("out").join(stem));
            run_scenario_with(scenario, &out, log.clone(), options)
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
                    for h in &s.hardware {
                        let d = &h.details;
                        eprintln!(
                            "{} ({}): {} slots, {} missed; lateness median {:.0} us, p99 {:.0} us, max {:.0} us; IO median {:.0} us; {}",
                            h.unit,
                            d["address"].as_str().unwrap_or("?"),
                            d["slots"],
                            d["misses"],
                            d["lateness_us"]["median"].as_f64().unwrap_or(f64::NAN),
                            d["lateness_us"]["p99"].as_f64().unwrap_or(f64::NAN),
                            d["lateness_us"]["max"].as_f64().unwrap_or(f64::NAN),
                            d["io_time_us"]["median"].as_f64().unwrap_or(f64::NAN),
                            d["realtime"]["mode"].as_str().unwrap_or("?"),
                        );
                        let safe = &d["safe_state"];
                        eprintln!(
                            "{}: safe values {} ({}), read back {}",
                            h.unit,
                            if safe["written"] == true { "written" } else { "NOT confirmed" },
                            safe["trigger"].as_str().unwrap_or("?"),
                            match safe["read_back"].as_bool() {
                                Some(true) => "equal",
                                Some(false) => "DIFFERENT",
                                None => "not done",
                            }
                        );
                    }
                    if let Some(i) = &s.invalid {
                        eprintln!(
                            "INVALID run: {} stopped it at t = {}: {}",
                            i.unit,
                            i.time.map_or("?".into(), |t| format!("{t}")),
                            i.reason
                        );
                        return stopped_code();
                    }
                    for m in s.identify.values() {
                        eprintln!(
                            "identified {}: test fit OSA {:.1} %, MPO {:.1} %, linear tests {}",
                            m.name,
                            m.test.osa.fit_percent,
                            m.test.mpo.fit_percent,
                            if m.linear_tests_pass { "pass" } else { "fail" }
                        );
                    }
                    for c in &s.criteria {
                        let verdict = if c.pass { "pass" } else { "FAIL" };
                        eprintln!(
                            "{verdict}: {} (measured {} {} {})",
                            c.name, c.measured, c.op, c.bound
                        );
                    }
                    if s.passed { 0 } else { 1 }
                })
        }
    }
}

/// Exit status of a run a device stopped: 128 + the signal for a stop signal, else 1.
fn stopped_code() -> u8 {
    #[cfg(feature = "hardware")]
    if let Some(signal) = airmotor_runner::hardware::stop_signal() {
        return 128 + signal as u8;
    }
    1
}
