//! `cargo xtask simulate` and `cargo xtask run`: our packaged FMUs driven through their C API.

use crate::write_atomic;
use anyhow::{Context, Result, anyhow, bail};
use fmu_host::{Fmu, Run, simulate};
use model_description::Causality;
use std::path::Path;

/// An input table: column names and rows (time first).
struct Table {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn read(path: &Path) -> Result<Table> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines
            .next()
            .ok_or_else(|| anyhow!("{}: empty file", path.display()))?;
        let names: Vec<String> = header
            .split(',')
            .map(|n| n.trim().trim_matches('"').to_owned())
            .collect();
        if names.first().map(String::as_str) != Some("time") {
            bail!(
                "{}: line 1: the first column must be `time`",
                path.display()
            );
        }
        let mut rows = Vec::new();
        for (i, line) in lines.enumerate() {
            let row: Result<Vec<f64>, _> =
                line.split(',').map(|x| x.trim().parse::<f64>()).collect();
            let row = row.map_err(|e| anyhow!("{}: line {}: {e}", path.display(), i + 2))?;
            if row.len() != names.len() {
                bail!(
                    "{}: line {}: {} values, the header has {}",
                    path.display(),
                    i + 2,
                    row.len(),
                    names.len()
                );
            }
            rows.push(row);
        }
        Ok(Table { names, rows })
    }

    /// Values at `t`: linear interpolation between rows, held before the first and after the last.
    fn at(&self, t: f64) -> Vec<(String, f64)> {
        let i = self.rows.partition_point(|r| r[0] <= t);
        (1..self.names.len())
            .map(|c| {
                let v = match i {
                    0 => self.rows[0][c],
                    i if i == self.rows.len() => self.rows[i - 1][c],
                    i => {
                        let (a, b) = (&self.rows[i - 1], &self.rows[i]);
                        if a[0] == t {
                            a[c]
                        } else {
                            a[c] + (b[c] - a[c]) * (t - a[0]) / (b[0] - a[0])
                        }
                    }
                };
                (self.names[c].clone(), v)
            })
            .collect()
    }
}

/// Runs an FMU over its default experiment (or the given times), recording every output.
fn run_fmu(
    path: &Path,
    input: Option<&Table>,
    stop: Option<f64>,
    step: Option<f64>,
) -> Result<Run> {
    let fmu = Fmu::load(path).map_err(|e| anyhow!(e))?;
    let outputs: Vec<&str> = fmu
        .spec
        .variables
        .iter()
        .filter(|v| {
            v.causality == Causality::Output && v.ty == model_description::ScalarType::Float64
        })
        .map(|v| v.name.as_str())
        .collect();
    let d = fmu.spec.default_experiment;
    let instance = fmu
        .instantiate("xtask", None, false)
        .map_err(|log| anyhow!("instantiate failed: {:?}", log.entries()))?;
    let none = |_t: f64| Vec::new();
    let inputs = |t: f64| input.map(|table| table.at(t)).unwrap_or_default();
    let inputs: &dyn Fn(f64) -> Vec<(String, f64)> = if input.is_some() { &inputs } else { &none };
    simulate(
        &instance,
        d.start_time,
        stop.unwrap_or(d.stop_time),
        step.unwrap_or(d.step_size),
        inputs,
        &outputs,
    )
    .map_err(|e| anyhow!("{}: {e}", path.display()))
}

/// `cargo xtask simulate FMU ...`.
pub fn command(args: &[&str]) -> Result<()> {
    let (fmu, mut rest) = args
        .split_first()
        .ok_or_else(|| anyhow!("simulate needs an FMU path"))?;
    let (mut input, mut output, mut stop, mut step) = (None, None, None, None);
    while let [flag, value, tail @ ..] = rest {
        match *flag {
            "--input" => input = Some(Table::read(Path::new(value))?),
            "--output" => output = Some(value.to_string()),
            "--stop-time" => {
                stop = Some(
                    value
                        .parse()
                        .with_context(|| format!("--stop-time {value}"))?,
                )
            }
            "--step-size" => {
                step = Some(
                    value
                        .parse()
                        .with_context(|| format!("--step-size {value}"))?,
                )
            }
            other => bail!("unknown option {other}"),
        }
        rest = tail;
    }
    if !rest.is_empty() {
        bail!("option {} needs a value", rest[0]);
    }
    let run = run_fmu(Path::new(fmu), input.as_ref(), stop, step)?;
    match output {
        Some(path) => write_atomic(Path::new(&path), run.to_csv().as_bytes()),
        None => {
            print!("{}", run.to_csv());
            Ok(())
        }
    }
}

/// The main job: the closed loop through set-points 200, 450 and 620 rev/min, 4 s each.
pub fn main_job(root: &Path) -> Result<()> {
    let fmu = root.join("target/fmu/fmi3/AirMotorServo.fmu");
    let table = Table {
        names: vec!["time".into(), "setpoint".into()],
        rows: vec![
            vec![0.0, 200.0],
            vec![3.999, 200.0],
            vec![4.0, 450.0],
            vec![7.999, 450.0],
            vec![8.0, 620.0],
        ],
    };
    let run = run_fmu(&fmu, Some(&table), Some(12.0), Some(0.01))?;
    let out = root.join("out/servo.csv");
    write_atomic(&out, run.to_csv().as_bytes())?;
    let speed = run.column("speed");
    let time = run.column("time");
    for (target, end) in [(200.0, 4.0), (450.0, 8.0), (620.0, 12.0)] {
        let i = time
            .iter()
            .position(|&t| t >= end - 1e-9)
            .unwrap_or(time.len() - 1);
        println!(
            "set-point {target:>5} rev/min: speed {:>7.2} rev/min at t = {end} s",
            speed[i]
        );
    }
    println!("wrote {}", out.display());
    Ok(())
}
