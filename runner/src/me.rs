//! Model exchange inside a unit: the runner integrates an ME FMU from one communication point
//! to the next with a solver of [`crate::solver`], as fmusim and FMPy do.
//!
//! Between communication points: solver steps, each ending early at the next time event;
//! after each accepted step the event indicators are compared with their values after the
//! last step (a state event is a change `z < 0 -> z >= 0` or `z > 0 -> z <= 0`, FMPy's rule)
//! and the crossing located on the solver's dense output by the Illinois method (the time
//! reported is the end of the final bracket, after the crossing); then
//! `completedIntegratorStep` (step events, terminate). At a time, state or step event: Event
//! Mode, `newDiscreteStates` / `updateDiscreteStates` until no further update is needed,
//! Continuous-Time Mode, and the solver restarts from the (possibly changed) states.
//! `terminateSimulation` ends the run at that time. Inputs are held over the communication
//! step (the master sets them at its start).

use crate::import::{EventInfo, Fmu, ImportError, Instance, MeArray, StepOutcome};
use crate::solver::{
    Bdf2, DormandPrince, Euler, Rhs, Solver, SolverError, SolverKind, Stats, reached,
};
use crate::unit::UnitError;

/// How a model-exchange unit is integrated.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SolverOptions {
    /// The method (default Dormand-Prince 5(4)).
    pub solver: SolverKind,
    /// Relative tolerance (default: the FMU's default experiment, else 1e-5 as FMPy).
    pub relative_tolerance: Option<f64>,
    /// Largest step (default: no limit for the adaptive solvers; for Euler its fixed step,
    /// else the communication step).
    pub max_step: Option<f64>,
}

/// What the driver counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct MeStats {
    /// Solver work.
    pub solver: Stats,
    /// Time events handled.
    pub time_events: u64,
    /// State events handled.
    pub state_events: u64,
    /// Step events handled.
    pub step_events: u64,
}

/// The model-exchange state of a unit.
pub struct MeDriver {
    nx: usize,
    nz: usize,
    options: SolverOptions,
    rtol: f64,
    solver: Option<Box<dyn Solver>>,
    z: Vec<f64>,
    z_previous: Vec<f64>,
    x: Vec<f64>,
    next_time_event: Option<f64>,
    t: f64,
    stats: MeStats,
}

/// The FMU as a right-hand side: set time and states, get the derivatives.
struct FmuRhs<'a> {
    instance: &'a mut Instance,
}

fn rhs_error(e: ImportError) -> SolverError {
    SolverError::Rhs(e.to_string())
}

impl Rhs for FmuRhs<'_> {
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SolverError> {
        self.instance.set_time(t).map_err(rhs_error)?;
        if !x.is_empty() {
            self.instance.set_continuous_states(x).map_err(rhs_error)?;
            self.instance
                .get_me_array(MeArray::Derivatives, dx)
                .map_err(rhs_error)?;
        }
        Ok(())
    }
}

fn solver_error(e: SolverError) -> UnitError {
    UnitError::Other(format!("solver: {e}"))
}

/// Iterations of the Illinois method at most.
const ROOT_ITERATIONS: usize = 100;

impl MeDriver {
    /// A driver for `fmu` (its numbers of states and event indicators from the model description).
    pub fn new(fmu: &Fmu, options: &SolverOptions) -> Result<MeDriver, String> {
        let d = &fmu.description;
        let nx = d.derivatives.len();
        let nz = match d.fmi_version {
            model_description::FmiVersion::Fmi2 => {
                d.number_of_event_indicators.unwrap_or(0) as usize
            }
            model_description::FmiVersion::Fmi3 => d.event_indicators.len(),
        };
        let rtol = options
            .relative_tolerance
            .or(d.default_experiment.and_then(|e| e.tolerance))
            .unwrap_or(1e-5);
        if !(rtol > 0.0 && rtol < 1.0) {
            return Err(format!("relative tolerance {rtol} must be in (0, 1)"));
        }
        if let Some(h) = options.max_step.filter(|h| !(*h > 0.0 && h.is_finite())) {
            return Err(format!("max step {h} must be a positive number of seconds"));
        }
        Ok(MeDriver {
            nx,
            nz,
            options: *options,
            rtol,
            solver: None,
            z: vec![0.0; nz],
            z_previous: vec![0.0; nz],
            x: vec![0.0; nx],
            next_time_event: None,
            t: 0.0,
            stats: MeStats::default(),
        })
    }

    /// The relative tolerance in use (passed to the FMU at setup).
    pub fn tolerance(&self) -> f64 {
        self.rtol
    }

    /// What the driver did so far.
    pub fn stats(&self) -> MeStats {
        let mut s = self.stats;
        if let Some(solver) = &self.solver {
            s.solver = solver.stats();
        }
        s
    }

    /// After exitInitializationMode (the FMU is in Event Mode): the initial event iteration,
    /// Continuous-Time Mode, the solver started. `Err` if the FMU asks to terminate at once.
    pub fn start(&mut self, instance: &mut Instance, t0: f64) -> Result<(), UnitError> {
        self.t = t0;
        let info = self.event_iteration(instance)?;
        if info.terminate {
            return Err(UnitError::Other(
                "the FMU asked to terminate during its initial event iteration".into(),
            ));
        }
        instance.enter_continuous_time_mode()?;
        self.restart(instance)
    }

    /// Event iteration until the FMU needs no further update (or asks to terminate).
    fn event_iteration(&mut self, instance: &mut Instance) -> Result<EventInfo, UnitError> {
        for _ in 0..1000 {
            let info = instance.update_discrete_states()?;
            if info.terminate || !info.discrete_states_need_update {
                self.next_time_event = info.next_event_time;
                return Ok(info);
            }
        }
        Err(UnitError::Other(format!(
            "no fixed point after 1000 event iterations at t = {}",
            self.t
        )))
    }

    /// Reads the states and indicators at the current time and starts the solver from them.
    fn restart(&mut self, instance: &mut Instance) -> Result<(), UnitError> {
        instance.set_time(self.t)?;
        if self.nx > 0 {
            instance.get_me_array(MeArray::States, &mut self.x)?;
        }
        if self.nz > 0 {
            instance.get_me_array(MeArray::EventIndicators, &mut self.z_previous)?;
        }
        let mut solver: Box<dyn Solver> = match self.solver.take() {
            Some(s) => s,
            None => self.new_solver(instance)?,
        };
        let x = self.x.clone();
        solver
            .reset(&mut FmuRhs { instance }, self.t, &x)
            .map_err(solver_error)?;
        self.solver = Some(solver);
        // The solver probed other points: leave the FMU at the current one.
        instance.set_time(self.t)?;
        if self.nx > 0 {
            instance.set_continuous_states(&self.x)?;
        }
        Ok(())
    }

    fn new_solver(&self, instance: &mut Instance) -> Result<Box<dyn Solver>, UnitError> {
        let mut nominal = vec![1.0; self.nx];
        if self.nx > 0 {
            instance.get_me_array(MeArray::Nominals, &mut nominal)?;
        }
        // Absolute tolerance: the relative one times the states' nominal values (FMPy, CVode).
        let nominal = nominal
            .iter()
            .map(|n| n.abs())
            .fold(f64::INFINITY, f64::min);
        let atol = self.rtol
            * if nominal.is_finite() && nominal > 0.0 {
                nominal
            } else {
                1.0
            };
        let max_step = self.options.max_step.unwrap_or(f64::INFINITY);
        Ok(match self.options.solver {
            SolverKind::Euler => Box::new(Euler::new(max_step)),
            SolverKind::Dopri5 => Box::new(DormandPrince::new(self.rtol, atol, max_step)),
            SolverKind::Bdf2 => Box::new(Bdf2::new(self.rtol, atol, max_step)),
        })
    }

    /// The event indicators at `t` on the last step's dense output (the FMU is left there).
    fn indicators_at(&mut self, instance: &mut Instance, t: f64) -> Result<(), UnitError> {
        instance.set_time(t)?;
        if self.nx > 0 {
            let solver = self.solver.as_ref().expect("started");
            solver.dense(t, &mut self.x);
            instance.set_continuous_states(&self.x)?;
        }
        instance.get_me_array(MeArray::EventIndicators, &mut self.z)?;
        Ok(())
    }

    /// Whether indicator `i` crossed from `a` to `b` (FMPy's rule).
    fn crossed(a: f64, b: f64) -> bool {
        (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0)
    }

    /// Locates the first crossing in (ta, tb] (z at ta in `z_previous`, at tb in `z`) by the
    /// Illinois method; returns the end of the final bracket, with the FMU and `z` there.
    fn locate(&mut self, instance: &mut Instance, ta: f64, tb: f64) -> Result<f64, UnitError> {
        let (mut a, mut b) = (ta, tb);
        let mut za = self.z_previous.clone();
        let mut zb = self.z.clone();
        let (mut scale_a, mut scale_b) = (1.0, 1.0);
        let mut kept: i8 = 0; // +1: a was kept last time, -1: b was kept
        let tol = 1e-12 * (1.0 + tb.abs());
        for _ in 0..ROOT_ITERATIONS {
            if b - a <= tol {
                break;
            }
            // The earliest secant estimate among the crossing indicators.
            let mut t = b;
            for i in 0..self.nz {
                if Self::crossed(za[i], zb[i]) {
                    let (fa, fb) = (za[i] * scale_a, zb[i] * scale_b);
                    let estimate = if fb != fa {
                        b - fb * (b - a) / (fb - fa)
                    } else {
                        0.5 * (a + b)
                    };
                    t = t.min(estimate);
                }
            }
            // Stay strictly inside the bracket.
            let margin = 0.01 * (b - a);
            t = t.clamp(a + margin, b - margin);
            self.indicators_at(instance, t)?;
            let early = (0..self.nz).any(|i| Self::crossed(za[i], self.z[i]));
            if early {
                b = t;
                zb.clone_from(&self.z);
                scale_b = 1.0;
                if kept == 1 {
                    scale_a *= 0.5;
                }
                kept = 1;
            } else {
                a = t;
                za.clone_from(&self.z);
                scale_a = 1.0;
                if kept == -1 {
                    scale_b *= 0.5;
                }
                kept = -1;
            }
        }
        self.indicators_at(instance, b)?;
        Ok(b)
    }

    /// Event Mode at the current time: the iteration, then back to Continuous-Time Mode and a
    /// restarted solver. `true` when the FMU asks to terminate.
    fn handle_event(&mut self, instance: &mut Instance) -> Result<bool, UnitError> {
        instance.enter_event_mode()?;
        let info = self.event_iteration(instance)?;
        if info.terminate {
            return Ok(true);
        }
        instance.enter_continuous_time_mode()?;
        self.restart(instance)?;
        Ok(false)
    }

    /// Integrates from `t0` (the driver's time) to `t1`.
    pub fn advance(
        &mut self,
        instance: &mut Instance,
        t0: f64,
        t1: f64,
    ) -> Result<StepOutcome, UnitError> {
        if (t0 - self.t).abs() > 1e-9 * (1.0 + t0.abs()) {
            return Err(UnitError::Other(format!(
                "the step starts at t = {t0}, but the unit is at t = {}",
                self.t
            )));
        }
        // The master set the inputs at t0: derivatives may have jumped.
        if let Some(solver) = self.solver.as_mut().filter(|_| self.nx > 0) {
            solver
                .refresh(&mut FmuRhs { instance })
                .map_err(solver_error)?;
        }
        while !reached(self.t, t1) {
            let target = match self.next_time_event {
                Some(te) if te <= t1 || reached(t1, te) => te.max(self.t),
                _ => t1,
            };
            let t_start = self.t;
            let t_new = if self.nx > 0 {
                let solver = self.solver.as_mut().expect("started");
                solver
                    .step(&mut FmuRhs { instance }, target)
                    .map_err(solver_error)?
            } else {
                target
            };
            instance.set_time(t_new)?;
            if self.nx > 0 {
                let solver = self.solver.as_ref().expect("started");
                self.x.copy_from_slice(solver.state());
                instance.set_continuous_states(&self.x)?;
            }
            let mut state_event = false;
            self.t = t_new;
            if self.nz > 0 {
                instance.get_me_array(MeArray::EventIndicators, &mut self.z)?;
                if (0..self.nz).any(|i| Self::crossed(self.z_previous[i], self.z[i])) {
                    self.t = self.locate(instance, t_start, t_new)?;
                    state_event = true;
                }
            }
            let (step_event, terminate) = instance.completed_integrator_step()?;
            if terminate {
                return Ok(StepOutcome::Terminated { time: self.t });
            }
            let time_event = self.next_time_event.is_some_and(|te| reached(self.t, te));
            if time_event || state_event || step_event {
                self.stats.time_events += u64::from(time_event);
                self.stats.state_events += u64::from(state_event);
                self.stats.step_events += u64::from(step_event);
                if self.handle_event(instance)? {
                    return Ok(StepOutcome::Terminated { time: self.t });
                }
            } else {
                self.z_previous.clone_from(&self.z);
            }
        }
        self.t = t1;
        Ok(StepOutcome::Completed)
    }
}
