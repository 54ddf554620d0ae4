//! ODE solvers for model exchange: x' = f(t, x) from a state at t to the next step.
//!
//! - [`Euler`]: explicit Euler with a fixed step (fmusim's and FMPy's `Euler`).
//! - [`DormandPrince`]: the embedded Runge-Kutta pair 5(4) of Dormand and Prince (1980), FSAL,
//!   error per step measured in the weighted RMS norm `atol + rtol * max(|x0|, |x1|)`, step
//!   control `h * clamp(0.9 * err^(-1/5), 0.2, 5)`, and the 4th-order continuous extension of
//!   Hairer, Norsett & Wanner (Solving ODEs I, II.6, the `CONTD5` of `dopri5.f`).
//! - [`Bdf2`]: the variable-step two-step backward differentiation formula for stiff systems:
//!   `x_{n+1} - a x_n + b x_{n-1} = g h f(t_{n+1}, x_{n+1})` with `a = (1+w)^2/(1+2w)`,
//!   `b = w^2/(1+2w)`, `g = (1+w)/(1+2w)`, `w = h_n / h_{n-1}` (backward Euler for the first
//!   step), solved by Newton's method with a finite-difference Jacobian and an LU of
//!   `I - g h J`; the local error is Milne's estimate `2/11 |x_corrector - x_predictor|` with
//!   the quadratic extrapolation of the last three points as predictor; the dense output is
//!   the quadratic through the last three points.
//!
//! Every solver implements [`Solver`]: `reset` at a point (start, or after an event changed
//! the state), `step` toward a bound it never passes, `dense` within the last step (for
//! locating state events), and `state`. The right-hand side is a [`Rhs`], which may fail (an
//! FMU's error) without unwinding.

mod bdf;
mod dopri;

pub use bdf::Bdf2;
pub use dopri::DormandPrince;

/// Why a step failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    /// The right-hand side failed.
    #[error("{0}")]
    Rhs(String),
    /// The step size fell below what the time's precision allows.
    #[error("step size {h:e} at t = {t} is too small: the solver cannot meet the tolerance")]
    StepTooSmall {
        /// Time.
        t: f64,
        /// Step size tried.
        h: f64,
    },
    /// Newton's iteration did not converge even with small steps.
    #[error("Newton's iteration does not converge at t = {t}")]
    Newton {
        /// Time.
        t: f64,
    },
}

/// The right-hand side `dx = f(t, x)`.
pub trait Rhs {
    /// Writes f(t, x) into `dx`.
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SolverError>;
}

impl<F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), SolverError>> Rhs for F {
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SolverError> {
        self(t, x, dx)
    }
}

/// Counters of a solver's work.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
}

/// A one-step-at-a-time ODE solver.
pub trait Solver {
    /// Starts (again) from `x` at `t`: the next step knows nothing of the past.
    fn reset(&mut self, rhs: &mut dyn Rhs, t: f64, x: &[f64]) -> Result<(), SolverError>;
    /// One accepted step from the current time toward `t_end`, never past it; returns the new time.
    fn step(&mut self, rhs: &mut dyn Rhs, t_end: f64) -> Result<f64, SolverError>;
    /// The state at the current time.
    fn state(&self) -> &[f64];
    /// The time of the current state.
    fn time(&self) -> f64;
    /// The solution at `t` within the last step (interpolated).
    fn dense(&self, t: f64, out: &mut [f64]);
    /// Work so far.
    fn stats(&self) -> Stats;
    /// The right-hand side may have jumped at the current point (inputs were set): the next
    /// step must not reuse derivatives from before. By default a full reset.
    fn refresh(&mut self, rhs: &mut dyn Rhs) -> Result<(), SolverError> {
        let (t, x) = (self.time(), self.state().to_vec());
        self.reset(rhs, t, &x)
    }
}

/// The solvers by name, as `--solver` and `[experiment] solver` take them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolverKind {
    /// Explicit Euler, fixed step.
    Euler,
    /// Dormand-Prince 5(4), adaptive (the default).
    #[default]
    Dopri5,
    /// BDF2, adaptive, implicit (stiff systems).
    Bdf2,
}

impl std::str::FromStr for SolverKind {
    type Err = String;
    fn from_str(s: &str) -> Result<SolverKind, String> {
        match s {
            "euler" => Ok(SolverKind::Euler),
            "dopri5" => Ok(SolverKind::Dopri5),
            "bdf2" => Ok(SolverKind::Bdf2),
            other => Err(format!("solver `{other}`: use euler, dopri5 or bdf2")),
        }
    }
}

/// Explicit Euler with a fixed step (the last step before `t_end` shortened to land on it).
#[derive(Debug, Clone)]
pub struct Euler {
    h: f64,
    t: f64,
    t_previous: f64,
    x: Vec<f64>,
    x_previous: Vec<f64>,
    dx: Vec<f64>,
    stats: Stats,
}

impl Euler {
    /// A solver stepping by `h`.
    pub fn new(h: f64) -> Euler {
        Euler {
            h,
            t: 0.0,
            t_previous: 0.0,
            x: Vec::new(),
            x_previous: Vec::new(),
            dx: Vec::new(),
            stats: Stats::default(),
        }
    }
}

/// Whether `t` is `target` up to the precision of the time.
pub(crate) fn reached(t: f64, target: f64) -> bool {
    t >= target - 1e-12 * (1.0 + target.abs())
}

impl Solver for Euler {
    fn reset(&mut self, _rhs: &mut dyn Rhs, t: f64, x: &[f64]) -> Result<(), SolverError> {
        self.t = t;
        self.t_previous = t;
        self.x = x.to_vec();
        self.x_previous = x.to_vec();
        self.dx = vec![0.0; x.len()];
        Ok(())
    }

    fn step(&mut self, rhs: &mut dyn Rhs, t_end: f64) -> Result<f64, SolverError> {
        let mut t_next = self.t + self.h;
        if reached(t_next, t_end) || t_next > t_end {
            t_next = t_end;
        }
        let h = t_next - self.t;
        rhs.eval(self.t, &self.x, &mut self.dx)?;
        self.stats.evaluations += 1;
        self.x_previous.clone_from(&self.x);
        for (x, d) in self.x.iter_mut().zip(&self.dx) {
            *x += h * d;
        }
        self.t_previous = self.t;
        self.t = t_next;
        self.stats.steps += 1;
        Ok(t_next)
    }

    fn state(&self) -> &[f64] {
        &self.x
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn dense(&self, t: f64, out: &mut [f64]) {
        let h = self.t - self.t_previous;
        let s = if h > 0.0 {
            (t - self.t_previous) / h
        } else {
            1.0
        };
        for ((o, a), b) in out.iter_mut().zip(&self.x_previous).zip(&self.x) {
            *o = a + s * (b - a);
        }
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn refresh(&mut self, _rhs: &mut dyn Rhs) -> Result<(), SolverError> {
        // Each step evaluates f at its start: nothing is kept.
        Ok(())
    }
}

/// The weighted RMS norm of `e` with weights `atol + rtol * max(|a|, |b|)`.
pub(crate) fn error_norm(e: &[f64], a: &[f64], b: &[f64], rtol: f64, atol: f64) -> f64 {
    if e.is_empty() {
        return 0.0;
    }
    let sum: f64 = e
        .iter()
        .zip(a.iter().zip(b))
        .map(|(e, (a, b))| {
            let w = atol + rtol * a.abs().max(b.abs());
            (e / w).powi(2)
        })
        .sum();
    (sum / e.len() as f64).sqrt()
}

/// A first step size (Hairer, Norsett & Wanner, II.4): from the sizes of x, f(x) and the
/// change of f over an explicit Euler step, for a method of order `order`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step(
    rhs: &mut dyn Rhs,
    t: f64,
    x: &[f64],
    f0: &[f64],
    order: i32,
    rtol: f64,
    atol: f64,
    max_step: f64,
) -> Result<f64, SolverError> {
    let n = x.len();
    if n == 0 {
        return Ok(max_step);
    }
    let w: Vec<f64> = x.iter().map(|x| atol + rtol * x.abs()).collect();
    let norm =
        |v: &[f64]| (v.iter().zip(&w).map(|(v, w)| (v / w).powi(2)).sum::<f64>() / n as f64).sqrt();
    let (d0, d1) = (norm(x), norm(f0));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(max_step);
    let x1: Vec<f64> = x.iter().zip(f0).map(|(x, f)| x + h0 * f).collect();
    let mut f1 = vec![0.0; n];
    rhs.eval(t + h0, &x1, &mut f1)?;
    let diff: Vec<f64> = f1.iter().zip(f0).map(|(a, b)| a - b).collect();
    let d2 = norm(&diff) / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / f64::from(order + 1))
    };
    Ok((100.0 * h0).min(h1).min(max_step))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = -y, y(0) = 1 and the harmonic oscillator x'' = -x.
    fn decay(_: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SolverError> {
        dx[0] = -x[0];
        Ok(())
    }

    pub(crate) fn run(solver: &mut dyn Solver, rhs: &mut dyn Rhs, x0: &[f64], t1: f64) -> Vec<f64> {
        solver.reset(rhs, 0.0, x0).expect("reset");
        while !reached(solver.time(), t1) {
            solver.step(rhs, t1).expect("step");
        }
        solver.state().to_vec()
    }

    #[test]
    fn euler_is_first_order_and_lands_on_the_end() {
        let mut f = decay;
        let e1 = (run(&mut Euler::new(0.01), &mut f, &[1.0], 1.0)[0] - (-1.0f64).exp()).abs();
        let e2 = (run(&mut Euler::new(0.005), &mut f, &[1.0], 1.0)[0] - (-1.0f64).exp()).abs();
        assert!(
            (e1 / e2 - 2.0).abs() < 0.05,
            "halving h halves the error: {e1} {e2}"
        );
        let mut s = Euler::new(0.3);
        run(&mut s, &mut f, &[1.0], 1.0);
        assert_eq!(s.time(), 1.0);
        assert_eq!(s.stats().steps, 4);
        // (1 - 0.3)^3 (1 - 0.1)
        assert!((s.state()[0] - 0.7f64.powi(3) * 0.9).abs() < 1e-15);
    }

    #[test]
    fn solver_names_parse() {
        assert_eq!("bdf2".parse::<SolverKind>(), Ok(SolverKind::Bdf2));
        assert!("cvode".parse::<SolverKind>().is_err());
    }
}
