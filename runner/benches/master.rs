//! Criterion benchmarks of the runner's co-simulation master through its library API (the
//! code `airmotor run` and `airmotor simulate` use), on imported `.fmu` archives:
//!
//! - `master_trivial_1e6/csv_every_step`: the Trivial C FMU (`u` in, `y = u` out, no work of
//!   its own), one million 1 ms steps, `u` driven by a signal, `y` written to a CSV row after
//!   every step;
//! - `master_trivial_1e6/csv_decimated_1000`: the same with every 1000th point recorded;
//! - `master_airmotor/prbs_1000x10ms_csv_every_step`: the FMI 2 AirMotor, the 1000-sample PRBS
//!   of `fmu/benches/do_step.rs` on `valve_command` (900 / 1050 counts, the same 16-bit LFSR),
//!   every Float64 output written to CSV after every step;
//! - `startup_open_instantiate_initialise/{Trivial,AirMotor}`: `Fmu::open` (unzip, parse the
//!   XML, load the library), instantiate, initialise, terminate, free and unload.
//!
//! The master benchmarks time instantiation, planning and `Plan::run` (initialisation, every
//! step, every CSV row formatted and written through a 64 KiB buffer, termination) and the
//! instance's release; creating the CSV file and its final flush, fsync and rename are left
//! out (they are per file, not per step). `benches/fmpy_runner.py` runs the same experiments
//! through FMPy, `benches/startup.py` times the command-line start-up, and `benches/run.sh`
//! writes BENCHMARKS.md. Short runs: `cargo bench -p airmotor-runner --bench master --
//! --warm-up-time 1 --measurement-time 3`.

use airmotor_runner::import::{Fmu, Log, Logging};
use airmotor_runner::master::{Algorithm, Drive, Plan, PortRef, Signal, TimeGrid};
use airmotor_runner::record::CsvSink;
use airmotor_runner::unit::{Direction, FmuUnit, PortType, Unit};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Steps of the Trivial experiments.
const TRIVIAL_STEPS: u64 = 1_000_000;
/// Communication step of the Trivial experiments (s).
const TRIVIAL_H: f64 = 0.001;
/// Samples of the AirMotor PRBS experiment.
const PRBS_SAMPLES: u64 = 1000;
/// Communication step of the AirMotor PRBS experiment (s).
const PRBS_H: f64 = 0.01;

/// The packaged FMI 2 AirMotor (`cargo xtask fmu`).
fn air_motor_fmu() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"));
    let target = if target.is_relative() {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join(target)
    } else {
        target
    };
    let path = target.join("fmu/fmi2/AirMotor.fmu");
    assert!(
        path.is_file(),
        "{} does not exist: run `cargo xtask fmu` first",
        path.display()
    );
    path
}

/// 16-bit Galois LFSR, mask 0xB400, seed 0xACE1: the sequence of `fmu/benches/do_step.rs`
/// and `benches/fmpy_prbs.py`, as levels `low` / `high`.
fn prbs_levels(n: u64, low: f64, high: f64) -> Vec<f64> {
    let mut state: u16 = 0xACE1;
    (0..n)
        .map(|_| {
            let bit = state & 1 == 1;
            state >>= 1;
            if bit {
                state ^= 0xB400;
            }
            if bit { high } else { low }
        })
        .collect()
}

/// The index of the port `name` of `unit`.
fn port(unit: &dyn Unit, name: &str) -> usize {
    unit.ports()
        .iter()
        .position(|p| p.name == name)
        .unwrap_or_else(|| panic!("{} has no port `{name}`", unit.name()))
}

/// One experiment on one FMU: what drives which input, what is recorded, how often.
struct Experiment<'a> {
    fmu: &'a Fmu,
    input: &'a str,
    signal: fn() -> Signal,
    /// Recorded ports: `None` for every Float64 output.
    record: Option<&'a [&'a str]>,
    decimation: u64,
    grid: TimeGrid,
}

impl Experiment<'_> {
    /// Instantiates, plans and runs the experiment into a CSV file in `dir`; returns the time
    /// from instantiation to the instance's release (the CSV file's creation and commit are
    /// not included) and the number of rows written.
    fn run(&self, dir: &Path) -> (Duration, u64) {
        let signal = (self.signal)();
        let start = Instant::now();
        let log = Arc::new(Log::new(false));
        let unit = FmuUnit::new(self.fmu, self.fmu.model_identifier(), log, &Logging::Off)
            .expect("instantiate");
        let mut units: Vec<Box<dyn Unit>> = vec![Box::new(unit)];
        let unit = units[0].as_ref();
        let drive = Drive {
            target: PortRef {
                unit: 0,
                port: port(unit, self.input),
            },
            signal,
        };
        let record: Vec<usize> = match self.record {
            Some(names) => names.iter().map(|n| port(unit, n)).collect(),
            None => (0..unit.ports().len())
                .filter(|&p| {
                    let p = &unit.ports()[p];
                    p.direction == Direction::Output && p.ty == PortType::Float64
                })
                .collect(),
        };
        let names: Vec<String> = record
            .iter()
            .map(|&p| unit.ports()[p].name.clone())
            .collect();
        let refs: Vec<PortRef> = record
            .iter()
            .map(|&port| PortRef { unit: 0, port })
            .collect();
        let mut plan = Plan::new(
            &units,
            &[],
            vec![drive],
            &refs,
            self.decimation,
            self.grid,
            Algorithm::GaussSeidel,
        )
        .expect("plan");
        let file = dir.join("results.csv");
        let setup = start.elapsed();
        let mut sink = CsvSink::create(&file, &names).expect("create the CSV file");
        let start = Instant::now();
        let outcome = plan.run(&mut units, &[], &mut sink).expect("run");
        drop(units);
        let elapsed = setup + start.elapsed();
        sink.commit().expect("commit the CSV file");
        assert_eq!(outcome.steps, self.grid.steps(), "every step taken");
        (elapsed, black_box(outcome.rows))
    }
}

/// `iters` runs of `experiment`, timed as [`Experiment::run`] says.
fn timed(experiment: &Experiment<'_>, dir: &Path, iters: u64) -> Duration {
    (0..iters).map(|_| experiment.run(dir).0).sum()
}

fn trivial(c: &mut Criterion) {
    let fmu = Fmu::open(&fmu_host::fixtures::c_fmu("Trivial")).expect("open Trivial.fmu");
    let dir = tempfile::tempdir().expect("temporary folder");
    let grid = TimeGrid {
        start: 0.0,
        stop: TRIVIAL_STEPS as f64 * TRIVIAL_H,
        step: TRIVIAL_H,
    };
    // A cheap signal that still changes every step.
    let signal: fn() -> Signal = || Box::new(|n, _| (n % 1000) as f64);
    let mut group = c.benchmark_group("master_trivial_1e6");
    group.sample_size(10);
    group.throughput(Throughput::Elements(TRIVIAL_STEPS));
    for (id, decimation, rows) in [
        ("csv_every_step", 1, TRIVIAL_STEPS + 1),
        ("csv_decimated_1000", 1000, TRIVIAL_STEPS / 1000 + 1),
    ] {
        let experiment = Experiment {
            fmu: &fmu,
            input: "u",
            signal,
            record: Some(&["y"]),
            decimation,
            grid,
        };
        assert_eq!(experiment.run(dir.path()).1, rows, "{id}: rows written");
        group.bench_function(id, |b| {
            b.iter_custom(|iters| timed(&experiment, dir.path(), iters))
        });
    }
    group.finish();
}

fn air_motor(c: &mut Criterion) {
    let fmu = Fmu::open(&air_motor_fmu()).expect("open AirMotor.fmu");
    let dir = tempfile::tempdir().expect("temporary folder");
    let signal: fn() -> Signal = || {
        let levels = prbs_levels(PRBS_SAMPLES, 900.0, 1050.0);
        Box::new(move |n, _| levels[(n as usize).min(levels.len() - 1)])
    };
    let experiment = Experiment {
        fmu: &fmu,
        input: "valve_command",
        signal,
        record: None,
        decimation: 1,
        grid: TimeGrid {
            start: 0.0,
            stop: PRBS_SAMPLES as f64 * PRBS_H,
            step: PRBS_H,
        },
    };
    assert_eq!(experiment.run(dir.path()).1, PRBS_SAMPLES + 1);
    let mut group = c.benchmark_group("master_airmotor");
    group.sample_size(20);
    group.throughput(Throughput::Elements(PRBS_SAMPLES));
    group.bench_function("prbs_1000x10ms_csv_every_step", |b| {
        b.iter_custom(|iters| timed(&experiment, dir.path(), iters))
    });
    group.finish();
}

/// Opens, instantiates, initialises, terminates and releases `path`.
fn start_up(path: &Path) {
    let fmu = Fmu::open(path).expect("open");
    let log = Arc::new(Log::new(false));
    let mut unit =
        FmuUnit::new(&fmu, fmu.model_identifier(), log, &Logging::Off).expect("instantiate");
    unit.enter_initialization(0.0, Some(1.0), &[])
        .expect("enter initialisation");
    unit.exit_initialization().expect("exit initialisation");
    unit.terminate().expect("terminate");
}

fn startup(c: &mut Criterion) {
    let mut group = c.benchmark_group("startup_open_instantiate_initialise");
    group.sample_size(20);
    for (name, path) in [
        ("Trivial", fmu_host::fixtures::c_fmu("Trivial")),
        ("AirMotor", air_motor_fmu()),
    ] {
        group.bench_with_input(BenchmarkId::from_parameter(name), &path, |b, path| {
            b.iter(|| start_up(path))
        });
    }
    group.finish();
}

criterion_group!(benches, trivial, air_motor, startup);
criterion_main!(benches);
