//! The co-simulation master: fixed communication points `start + n*h` (the last step
//! shortened to land on the stop time), Gauss-Seidel in an order derived from the
//! connections or Jacobi, algebraic loops detected and named before anything runs.

use crate::import::StepOutcome;
use crate::unit::{Direction, Unit, UnitError, Value};
use std::collections::BTreeSet;

/// A port of a unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct PortRef {
    /// Index of the unit.
    pub unit: usize,
    /// Index of the port in the unit's `ports()`.
    pub port: usize,
}

/// An output of one unit feeding an input of another.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Connection {
    /// The output.
    pub from: PortRef,
    /// The input.
    pub to: PortRef,
}

/// How units exchange values within a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Each unit steps with the outputs its predecessors in the order just computed.
    #[default]
    GaussSeidel,
    /// Every unit steps with the outputs of the previous communication point.
    Jacobi,
}

/// The time grid of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeGrid {
    /// Start time, s.
    pub start: f64,
    /// Stop time, s.
    pub stop: f64,
    /// Communication step, s.
    pub step: f64,
}

impl TimeGrid {
    /// Number of communication steps: the last one may be shorter.
    pub fn steps(&self) -> u64 {
        ((self.stop - self.start) / self.step - 1e-9)
            .ceil()
            .max(0.0) as u64
    }

    /// Communication point `n`: `start + n*h`, never past the stop time.
    pub fn point(&self, n: u64) -> f64 {
        (self.start + n as f64 * self.step).min(self.stop)
    }
}

/// A signal driving an input: value at communication point `n`, time `t`.
pub type Signal = Box<dyn Fn(u64, f64) -> f64>;

/// An input driven by a signal.
pub struct Drive {
    /// The input.
    pub target: PortRef,
    /// Its value over time.
    pub signal: Signal,
}

/// Receives the recorded rows.
pub trait Sink {
    /// One row: time and the recorded values in column order.
    fn row(&mut self, time: f64, values: &[f64]) -> std::io::Result<()>;
}

/// Why a run could not be planned or did not finish.
#[derive(Debug, thiserror::Error)]
pub enum MasterError {
    /// The wiring is wrong (said in words, with names).
    #[error("{0}")]
    Plan(String),
    /// Outputs depending directly on inputs form a cycle.
    #[error(
        "algebraic loop: {0} (break it with a unit whose output does not depend directly on its input)"
    )]
    AlgebraicLoop(String),
    /// A unit failed.
    #[error("unit `{unit}` at t = {time}: {source}")]
    Unit {
        /// Unit name.
        unit: String,
        /// Communication point.
        time: f64,
        /// What failed.
        source: UnitError,
    },
    /// A unit discarded a step without asking to terminate.
    #[error(
        "unit `{unit}` discarded the step at t = {time} without asking to terminate (the master does not retry steps)"
    )]
    Discarded {
        /// Unit name.
        unit: String,
        /// Last successful time.
        time: f64,
    },
    /// The recorder failed.
    #[error("writing results: {0}")]
    Sink(#[from] std::io::Error),
    /// The stop flag was raised (a signal): the run ended before `time`.
    #[error("stopped by signal {signal} at t = {time}")]
    Stopped {
        /// The flag's value (the signal number).
        signal: i32,
        /// The communication point reached.
        time: f64,
    },
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunOutcome {
    /// Communication steps taken.
    pub steps: u64,
    /// Rows recorded.
    pub rows: u64,
    /// Time of the last row.
    pub end_time: f64,
    /// Set when a unit asked to terminate before the stop time: `unit at t`.
    pub terminated_by: Option<String>,
}

/// Per unit: what the master writes and reads each step.
#[derive(Debug, Default)]
struct Wiring {
    inputs: Vec<usize>,
    sources: Vec<Source>,
    input_values: Vec<f64>,
    outputs: Vec<usize>,
    output_values: Vec<f64>,
}

/// Where a recorded column's value comes from.
#[derive(Debug, Clone, Copy)]
enum Column {
    /// Output slot `slot` of unit `unit`.
    Port { unit: usize, slot: usize },
    /// Drive number `k`, evaluated at the row's point.
    Drive(usize),
}

#[derive(Debug, Clone, Copy)]
enum Source {
    /// Output slot `slot` of unit `unit` (index into its `output_values`).
    Output { unit: usize, slot: usize },
    /// Drive number `k`.
    Drive(usize),
}

/// A checked plan: units, wiring, order and recording.
pub struct Plan {
    grid: TimeGrid,
    algorithm: Algorithm,
    order: Vec<usize>,
    wiring: Vec<Wiring>,
    drives: Vec<Signal>,
    /// Per recorded column: where its value comes from.
    columns: Vec<Column>,
    decimation: u64,
    /// Checked before every step: non-zero stops the run.
    stop: Option<&'static std::sync::atomic::AtomicI32>,
}

fn port_name(units: &[Box<dyn Unit>], p: PortRef) -> String {
    format!(
        "{}.{}",
        units[p.unit].name(),
        units[p.unit].ports()[p.port].name
    )
}

impl Plan {
    /// Checks the wiring and works out the order; nothing runs yet.
    pub fn new(
        units: &[Box<dyn Unit>],
        connections: &[Connection],
        drives: Vec<Drive>,
        record: &[PortRef],
        decimation: u64,
        grid: TimeGrid,
        algorithm: Algorithm,
    ) -> Result<Plan, MasterError> {
        if !(grid.step.is_finite()
            && grid.step > 0.0
            && grid.start.is_finite()
            && grid.stop >= grid.start)
        {
            return Err(MasterError::Plan(format!(
                "experiment: step = {} must be > 0 and stop = {} >= start = {}",
                grid.step, grid.stop, grid.start
            )));
        }
        let name = |p: PortRef| port_name(units, p);
        let port = |p: PortRef| &units[p.unit].ports()[p.port];
        let mut driven: BTreeSet<PortRef> = BTreeSet::new();
        for c in connections {
            let (from, to) = (port(c.from), port(c.to));
            if from.direction != Direction::Output {
                return Err(MasterError::Plan(format!(
                    "connection {} -> {}: `{}` is not an output",
                    name(c.from),
                    name(c.to),
                    name(c.from)
                )));
            }
            if to.direction != Direction::Input {
                return Err(MasterError::Plan(format!(
                    "connection {} -> {}: `{}` is not an input",
                    name(c.from),
                    name(c.to),
                    name(c.to)
                )));
            }
            if from.ty != to.ty {
                return Err(MasterError::Plan(format!(
                    "connection {} -> {}: types differ ({:?} -> {:?})",
                    name(c.from),
                    name(c.to),
                    from.ty,
                    to.ty
                )));
            }
            if !from.ty.is_numeric() {
                return Err(MasterError::Plan(format!(
                    "connection {} -> {}: {:?} connections are not supported (numbers only)",
                    name(c.from),
                    name(c.to),
                    from.ty
                )));
            }
            if !driven.insert(c.to) {
                return Err(MasterError::Plan(format!(
                    "input `{}` is driven twice",
                    name(c.to)
                )));
            }
        }
        for d in &drives {
            let p = port(d.target);
            if p.direction != Direction::Input {
                return Err(MasterError::Plan(format!(
                    "`{}` is not an input and cannot be driven by a stimulus",
                    name(d.target)
                )));
            }
            if !p.ty.is_numeric() {
                return Err(MasterError::Plan(format!(
                    "`{}` is a {:?} input: stimuli drive numbers only",
                    name(d.target),
                    p.ty
                )));
            }
            if !driven.insert(d.target) {
                return Err(MasterError::Plan(format!(
                    "input `{}` is driven twice (a connection and a stimulus, or two stimuli)",
                    name(d.target)
                )));
            }
        }
        for &r in record {
            if !port(r).ty.is_numeric() {
                return Err(MasterError::Plan(format!(
                    "`{}` is a {:?} variable: only numbers are recorded",
                    name(r),
                    port(r).ty
                )));
            }
        }
        check_algebraic_loops(units, connections)?;
        let order = match algorithm {
            Algorithm::GaussSeidel => gauss_seidel_order(units.len(), connections),
            Algorithm::Jacobi => (0..units.len()).collect(),
        };

        let mut wiring: Vec<Wiring> = (0..units.len()).map(|_| Wiring::default()).collect();
        let slot = |wiring: &mut Vec<Wiring>, p: PortRef| -> usize {
            let w = &mut wiring[p.unit];
            match w.outputs.iter().position(|&o| o == p.port) {
                Some(i) => i,
                None => {
                    w.outputs.push(p.port);
                    w.output_values.push(0.0);
                    w.outputs.len() - 1
                }
            }
        };
        for c in connections {
            let s = slot(&mut wiring, c.from);
            let w = &mut wiring[c.to.unit];
            w.inputs.push(c.to.port);
            w.sources.push(Source::Output {
                unit: c.from.unit,
                slot: s,
            });
            w.input_values.push(0.0);
        }
        let driven_by: Vec<PortRef> = drives.iter().map(|d| d.target).collect();
        let mut signals = Vec::new();
        for (k, d) in drives.into_iter().enumerate() {
            let w = &mut wiring[d.target.unit];
            w.inputs.push(d.target.port);
            w.sources.push(Source::Drive(k));
            w.input_values.push(0.0);
            signals.push(d.signal);
        }
        // An input driven by a stimulus is recorded as the value applied from that point on
        // (input and output then line up for identification); anything else is read back.
        let columns = record
            .iter()
            .map(|&r| match driven_by.iter().position(|&d| d == r) {
                Some(k) => Column::Drive(k),
                None => Column::Port {
                    unit: r.unit,
                    slot: slot(&mut wiring, r),
                },
            })
            .collect();
        Ok(Plan {
            grid,
            algorithm,
            order,
            wiring,
            drives: signals,
            columns,
            decimation: decimation.max(1),
            stop: None,
        })
    }

    /// Stops the run (with [`MasterError::Stopped`]) before the next step once `flag` is
    /// non-zero.
    pub fn stop_when(&mut self, flag: &'static std::sync::atomic::AtomicI32) {
        self.stop = Some(flag);
    }

    /// The order units are stepped in.
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    fn unit_error(
        units: &[Box<dyn Unit>],
        u: usize,
        time: f64,
    ) -> impl FnOnce(UnitError) -> MasterError + '_ {
        move |source| MasterError::Unit {
            unit: units[u].name().to_owned(),
            time,
            source,
        }
    }

    /// Computes unit `u`'s input values at point `n`, time `t`.
    fn gather(&mut self, u: usize, n: u64, t: f64) {
        let (before, rest) = self.wiring.split_at_mut(u);
        let (me, after) = rest.split_first_mut().expect("unit index in range");
        for (value, source) in me.input_values.iter_mut().zip(&me.sources) {
            *value = match *source {
                Source::Drive(k) => (self.drives[k])(n, t),
                Source::Output { unit, slot } if unit < u => before[unit].output_values[slot],
                Source::Output { unit, slot } if unit > u => {
                    after[unit - u - 1].output_values[slot]
                }
                Source::Output { slot, .. } => me.output_values[slot],
            };
        }
    }

    fn write_inputs(
        &mut self,
        units: &mut [Box<dyn Unit>],
        u: usize,
        n: u64,
        t: f64,
    ) -> Result<(), MasterError> {
        self.gather(u, n, t);
        let w = &self.wiring[u];
        if !w.inputs.is_empty() {
            units[u]
                .set_numbers(&w.inputs, &w.input_values)
                .map_err(Self::unit_error(units, u, t))?;
        }
        Ok(())
    }

    fn read_outputs(
        &mut self,
        units: &mut [Box<dyn Unit>],
        u: usize,
        t: f64,
    ) -> Result<(), MasterError> {
        let w = &mut self.wiring[u];
        if !w.outputs.is_empty() {
            let (ports, values) = (&w.outputs, &mut w.output_values);
            units[u]
                .get_numbers(ports, values)
                .map_err(|source| MasterError::Unit {
                    unit: units[u].name().to_owned(),
                    time: t,
                    source,
                })?;
        }
        Ok(())
    }

    fn record(
        &self,
        sink: &mut dyn Sink,
        n: u64,
        t: f64,
        row: &mut Vec<f64>,
    ) -> Result<(), MasterError> {
        row.clear();
        row.extend(self.columns.iter().map(|c| match *c {
            Column::Port { unit, slot } => self.wiring[unit].output_values[slot],
            Column::Drive(k) => (self.drives[k])(n, t),
        }));
        sink.row(t, row)?;
        Ok(())
    }

    /// Initialises every unit with its start values, steps to the stop time, and records.
    pub fn run(
        &mut self,
        units: &mut [Box<dyn Unit>],
        start_values: &[Vec<(usize, Value)>],
        sink: &mut dyn Sink,
    ) -> Result<RunOutcome, MasterError> {
        let grid = self.grid;
        let t0 = grid.start;
        for u in 0..units.len() {
            let values = start_values.get(u).map(Vec::as_slice).unwrap_or(&[]);
            units[u]
                .enter_initialization(t0, Some(grid.stop), values)
                .map_err(Self::unit_error(units, u, t0))?;
        }
        let order = self.order.clone();
        for &u in &order {
            self.write_inputs(units, u, 0, t0)?;
            self.read_outputs(units, u, t0)?;
        }
        for u in 0..units.len() {
            units[u]
                .exit_initialization()
                .map_err(Self::unit_error(units, u, t0))?;
        }
        for &u in &order {
            self.read_outputs(units, u, t0)?;
        }
        let mut row = Vec::with_capacity(self.columns.len());
        self.record(sink, 0, t0, &mut row)?;
        let mut outcome = RunOutcome {
            steps: 0,
            rows: 1,
            end_time: t0,
            terminated_by: None,
        };
        let steps = grid.steps();
        // Steps until the next recorded row: a countdown, not `(n + 1) % decimation`, whose
        // division by a run-time divisor costs more than the rest of a trivial step's bookkeeping.
        let mut until_row = self.decimation;
        for n in 0..steps {
            let t = grid.point(n);
            if let Some(flag) = self.stop {
                let signal = flag.load(std::sync::atomic::Ordering::Relaxed);
                if signal != 0 {
                    return Err(MasterError::Stopped { signal, time: t });
                }
            }
            let h = grid.point(n + 1) - t;
            let mut ended: Option<(usize, StepOutcome)> = None;
            match self.algorithm {
                Algorithm::GaussSeidel => {
                    for &u in &order {
                        self.write_inputs(units, u, n, t)?;
                        let result = units[u]
                            .do_step(t, h)
                            .map_err(Self::unit_error(units, u, t))?;
                        self.read_outputs(units, u, t + h)?;
                        if result != StepOutcome::Completed && ended.is_none() {
                            ended = Some((u, result));
                        }
                    }
                }
                Algorithm::Jacobi => {
                    for &u in &order {
                        self.write_inputs(units, u, n, t)?;
                    }
                    for &u in &order {
                        let result = units[u]
                            .do_step(t, h)
                            .map_err(Self::unit_error(units, u, t))?;
                        if result != StepOutcome::Completed && ended.is_none() {
                            ended = Some((u, result));
                        }
                    }
                    for &u in &order {
                        self.read_outputs(units, u, t + h)?;
                    }
                }
            }
            outcome.steps = n + 1;
            let time = grid.point(n + 1);
            match ended {
                None => {
                    until_row -= 1;
                    if until_row == 0 || n + 1 == steps {
                        until_row = self.decimation;
                        self.record(sink, n + 1, time, &mut row)?;
                        outcome.rows += 1;
                        outcome.end_time = time;
                    }
                }
                Some((u, StepOutcome::Terminated { time })) => {
                    self.record(sink, n + 1, time, &mut row)?;
                    outcome.rows += 1;
                    outcome.end_time = time;
                    outcome.terminated_by = Some(format!("{} at t = {time}", units[u].name()));
                    break;
                }
                Some((u, StepOutcome::Discarded { time })) => {
                    self.record(sink, n + 1, time, &mut row)?;
                    return Err(MasterError::Discarded {
                        unit: units[u].name().to_owned(),
                        time,
                    });
                }
                Some((_, StepOutcome::Completed)) => {}
            }
        }
        for u in 0..units.len() {
            units[u]
                .terminate()
                .map_err(Self::unit_error(units, u, outcome.end_time))?;
        }
        Ok(outcome)
    }
}

/// Fails if outputs that depend directly on inputs form a cycle through connections.
fn check_algebraic_loops(
    units: &[Box<dyn Unit>],
    connections: &[Connection],
) -> Result<(), MasterError> {
    // Nodes: ports. Edges: connection output -> input, and input -> output within a unit
    // where the output depends on that input directly.
    let mut edges: Vec<(PortRef, PortRef)> = connections.iter().map(|c| (c.from, c.to)).collect();
    for (u, unit) in units.iter().enumerate() {
        for (p, port) in unit.ports().iter().enumerate() {
            if port.direction == Direction::Output {
                for i in unit.feedthrough(p) {
                    edges.push((PortRef { unit: u, port: i }, PortRef { unit: u, port: p }));
                }
            }
        }
    }
    edges.sort();
    let nodes: BTreeSet<PortRef> = edges.iter().flat_map(|&(a, b)| [a, b]).collect();
    // Iterative DFS with colours; the stack of the current path names the loop.
    let mut colour: std::collections::BTreeMap<PortRef, u8> =
        nodes.iter().map(|&n| (n, 0)).collect();
    let successors = |n: PortRef| edges.iter().filter(move |e| e.0 == n).map(|e| e.1);
    for &start in &nodes {
        if colour[&start] != 0 {
            continue;
        }
        let mut path: Vec<(PortRef, Vec<PortRef>)> = vec![(start, successors(start).collect())];
        colour.insert(start, 1);
        while let Some((node, next)) = path.last_mut() {
            match next.pop() {
                Some(s) if colour[&s] == 1 => {
                    let from = path.iter().position(|(n, _)| *n == s).unwrap_or(0);
                    let mut names: Vec<String> = path[from..]
                        .iter()
                        .map(|(n, _)| port_name(units, *n))
                        .collect();
                    names.push(port_name(units, s));
                    return Err(MasterError::AlgebraicLoop(names.join(" -> ")));
                }
                Some(s) if colour[&s] == 0 => {
                    colour.insert(s, 1);
                    path.push((s, successors(s).collect()));
                }
                Some(_) => {}
                None => {
                    colour.insert(*node, 2);
                    path.pop();
                }
            }
        }
    }
    Ok(())
}

/// Units in an order where each comes after the units feeding it, cycles broken at the
/// lowest-numbered unit left (declaration order), so the order is deterministic.
fn gauss_seidel_order(n: usize, connections: &[Connection]) -> Vec<usize> {
    let mut placed = vec![false; n];
    let mut order = Vec::with_capacity(n);
    while order.len() < n {
        let ready = (0..n).find(|&u| {
            !placed[u]
                && connections
                    .iter()
                    .all(|c| c.to.unit != u || c.from.unit == u || placed[c.from.unit])
        });
        let u = ready.unwrap_or_else(|| (0..n).find(|&u| !placed[u]).expect("a unit is left"));
        placed[u] = true;
        order.push(u);
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::unit::{Port, PortType};

    /// y = gain * u (direct feedthrough when `through`) or y(t+h) = y + h * u (integrator).
    struct Mock {
        name: &'static str,
        ports: Vec<Port>,
        through: bool,
        u: f64,
        y: f64,
    }

    fn mock(name: &'static str, through: bool) -> Box<dyn Unit> {
        let port = |n: &str, direction| Port {
            name: n.into(),
            vr: 0,
            ty: PortType::Float64,
            direction,
            discrete: false,
            start: None,
            unit: None,
            min: None,
            max: None,
        };
        Box::new(Mock {
            name,
            ports: vec![port("u", Direction::Input), port("y", Direction::Output)],
            through,
            u: 0.0,
            y: 1.0,
        })
    }

    impl Unit for Mock {
        fn name(&self) -> &str {
            self.name
        }
        fn ports(&self) -> &[Port] {
            &self.ports
        }
        fn feedthrough(&self, output: usize) -> Vec<usize> {
            if self.through && output == 1 {
                vec![0]
            } else {
                vec![]
            }
        }
        fn enter_initialization(
            &mut self,
            _: f64,
            _: Option<f64>,
            _: &[(usize, Value)],
        ) -> Result<(), UnitError> {
            Ok(())
        }
        fn exit_initialization(&mut self) -> Result<(), UnitError> {
            Ok(())
        }
        fn set_numbers(&mut self, _: &[usize], values: &[f64]) -> Result<(), UnitError> {
            self.u = values[0];
            if self.through {
                self.y = self.u;
            }
            Ok(())
        }
        fn get_numbers(&mut self, ports: &[usize], out: &mut [f64]) -> Result<(), UnitError> {
            for (o, &p) in out.iter_mut().zip(ports) {
                *o = if p == 0 { self.u } else { self.y };
            }
            Ok(())
        }
        fn get_texts(&mut self, _: &[usize]) -> Result<Vec<String>, UnitError> {
            Ok(vec![])
        }
        fn do_step(&mut self, _: f64, h: f64) -> Result<StepOutcome, UnitError> {
            if !self.through {
                self.y += h * self.u;
            }
            Ok(StepOutcome::Completed)
        }
        fn terminate(&mut self) -> Result<(), UnitError> {
            Ok(())
        }
    }

    struct Rows(Vec<Vec<f64>>);
    impl Sink for Rows {
        fn row(&mut self, time: f64, values: &[f64]) -> std::io::Result<()> {
            self.0.push(
                std::iter::once(time)
                    .chain(values.iter().copied())
                    .collect(),
            );
            Ok(())
        }
    }

    fn wire(a: usize, b: usize) -> Connection {
        Connection {
            from: PortRef { unit: a, port: 1 },
            to: PortRef { unit: b, port: 0 },
        }
    }

    #[test]
    fn a_loop_of_direct_feedthrough_is_named() {
        let units = vec![mock("a", true), mock("b", true)];
        let grid = TimeGrid {
            start: 0.0,
            stop: 1.0,
            step: 0.1,
        };
        let plan = Plan::new(
            &units,
            &[wire(0, 1), wire(1, 0)],
            vec![],
            &[],
            1,
            grid,
            Algorithm::GaussSeidel,
        );
        let Err(MasterError::AlgebraicLoop(names)) = plan else {
            panic!("the loop was not found")
        };
        assert_eq!(names, "a.u -> a.y -> b.u -> b.y -> a.u");
        // With an integrator in the loop there is no algebraic loop.
        let units = vec![mock("a", true), mock("b", false)];
        assert!(
            Plan::new(
                &units,
                &[wire(0, 1), wire(1, 0)],
                vec![],
                &[],
                1,
                grid,
                Algorithm::GaussSeidel
            )
            .is_ok()
        );
    }

    #[test]
    fn gauss_seidel_passes_fresh_outputs_and_jacobi_old_ones() {
        // a: integrator driven by 1, b: integrator driven by a's output.
        let run = |algorithm| {
            let mut units = vec![mock("a", false), mock("b", false)];
            let drive = Drive {
                target: PortRef { unit: 0, port: 0 },
                signal: Box::new(|_, _| 1.0),
            };
            let grid = TimeGrid {
                start: 0.0,
                stop: 0.2,
                step: 0.1,
            };
            let record = [PortRef { unit: 1, port: 1 }];
            let mut plan = Plan::new(
                &units,
                &[wire(0, 1)],
                vec![drive],
                &record,
                1,
                grid,
                algorithm,
            )
            .expect("plan");
            let mut rows = Rows(Vec::new());
            plan.run(&mut units, &[], &mut rows).expect("run");
            rows.0
        };
        // a.y: 1, 1.1, 1.2. Gauss-Seidel: b steps with a.y(t+h); Jacobi: with a.y(t).
        let gs = run(Algorithm::GaussSeidel);
        assert!(
            (gs[2][1] - (1.0 + 0.1 * 1.1 + 0.1 * 1.2)).abs() < 1e-12,
            "{gs:?}"
        );
        let jacobi = run(Algorithm::Jacobi);
        assert!(
            (jacobi[2][1] - (1.0 + 0.1 * 1.0 + 0.1 * 1.1)).abs() < 1e-12,
            "{jacobi:?}"
        );
    }

    #[test]
    fn a_raised_stop_flag_ends_the_run_before_the_next_step() {
        static STOP: std::sync::atomic::AtomicI32 = std::sync::atomic::AtomicI32::new(0);
        let mut units = vec![mock("a", false)];
        let grid = TimeGrid {
            start: 0.0,
            stop: 1.0,
            step: 0.1,
        };
        let record = [PortRef { unit: 0, port: 1 }];
        let mut plan = Plan::new(
            &units,
            &[],
            vec![],
            &record,
            1,
            grid,
            Algorithm::GaussSeidel,
        )
        .expect("plan");
        plan.stop_when(&STOP);
        STOP.store(15, std::sync::atomic::Ordering::Relaxed);
        let mut rows = Rows(Vec::new());
        let e = plan.run(&mut units, &[], &mut rows).expect_err("stopped");
        assert!(
            matches!(e, MasterError::Stopped { signal: 15, time } if time == 0.0),
            "{e}"
        );
        assert_eq!(rows.0.len(), 1, "the initial row only");
    }

    #[test]
    fn grid_points_do_not_drift_and_the_last_step_lands_on_stop() {
        let g = TimeGrid {
            start: 0.0,
            stop: 1.0,
            step: 0.1,
        };
        assert_eq!(g.steps(), 10);
        assert_eq!(g.point(3), 3.0 * 0.1);
        assert_eq!(g.point(10), 1.0);
        let g = TimeGrid {
            start: 0.0,
            stop: 1.05,
            step: 0.1,
        };
        assert_eq!(g.steps(), 11);
        assert_eq!(g.point(11), 1.05);
        let g = TimeGrid {
            start: 0.0,
            stop: 1000.0,
            step: 0.001,
        };
        assert_eq!(g.point(999_999), 999_999.0 * 0.001);
    }

    #[test]
    fn order_follows_connections() {
        let c = |a: usize, b: usize| Connection {
            from: PortRef { unit: a, port: 0 },
            to: PortRef { unit: b, port: 1 },
        };
        assert_eq!(gauss_seidel_order(3, &[c(2, 0), c(0, 1)]), vec![2, 0, 1]);
        // A cycle (plant <-> controller) starts at the first declared unit.
        assert_eq!(gauss_seidel_order(2, &[c(0, 1), c(1, 0)]), vec![0, 1]);
    }
}
