//! Variable-step BDF2 with Newton's method and a finite-difference Jacobian (see `mod.rs`).

use super::{Rhs, Solver, SolverError, Stats, error_norm, initial_step, reached};
use nalgebra::{DMatrix, DVector};

/// Newton iterations per attempt before the step is cut.
const NEWTON_ITERATIONS: usize = 6;

/// The BDF2 solver.
#[derive(Debug, Clone)]
pub struct Bdf2 {
    rtol: f64,
    atol: f64,
    max_step: f64,
    /// Accepted points, newest last (at most three kept: t_{n-1}, t_n and the one before).
    times: Vec<f64>,
    states: Vec<Vec<f64>>,
    h: f64,
    jacobian: Option<DMatrix<f64>>,
    stats: Stats,
}

impl Bdf2 {
    /// A solver with these tolerances and largest step.
    pub fn new(rtol: f64, atol: f64, max_step: f64) -> Bdf2 {
        Bdf2 {
            rtol,
            atol,
            max_step,
            times: Vec::new(),
            states: Vec::new(),
            h: 0.0,
            jacobian: None,
            stats: Stats::default(),
        }
    }

    /// The Jacobian of f at (t, x) by forward differences.
    fn jacobian(
        &mut self,
        rhs: &mut dyn Rhs,
        t: f64,
        x: &[f64],
        fx: &[f64],
    ) -> Result<DMatrix<f64>, SolverError> {
        let n = x.len();
        let mut j = DMatrix::zeros(n, n);
        let mut xp = x.to_vec();
        let mut fp = vec![0.0; n];
        for c in 0..n {
            let delta = f64::EPSILON.sqrt()
                * x[c]
                    .abs()
                    .max(1e-5 / self.rtol.max(1e-12) * self.atol)
                    .max(1e-8);
            xp[c] = x[c] + delta;
            rhs.eval(t, &xp, &mut fp)?;
            self.stats.evaluations += 1;
            for r in 0..n {
                j[(r, c)] = (fp[r] - fx[r]) / delta;
            }
            xp[c] = x[c];
        }
        Ok(j)
    }

    /// Solves the implicit step to t + h: `Some(x_new)` when Newton converged.
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &mut self,
        rhs: &mut dyn Rhs,
        t_new: f64,
        h: f64,
        gamma: f64,
        constant: &[f64],
        guess: &[f64],
    ) -> Result<Option<Vec<f64>>, SolverError> {
        let n = guess.len();
        let mut x = guess.to_vec();
        let mut f = vec![0.0; n];
        rhs.eval(t_new, &x, &mut f)?;
        self.stats.evaluations += 1;
        if self.jacobian.is_none() {
            self.jacobian = Some(self.jacobian(rhs, t_new, &x, &f)?);
        }
        let j = self.jacobian.as_ref().expect("just computed");
        let m = DMatrix::identity(n, n) - j * (gamma * h);
        let Some(lu) = Some(m.lu()).filter(|lu| lu.is_invertible()) else {
            return Ok(None);
        };
        let mut previous_norm = f64::INFINITY;
        for _ in 0..NEWTON_ITERATIONS {
            // G(x) = x - constant - gamma h f(x)
            let g =
                DVector::from_iterator(n, (0..n).map(|i| x[i] - constant[i] - gamma * h * f[i]));
            let Some(dx) = lu.solve(&g) else {
                return Ok(None);
            };
            for i in 0..n {
                x[i] -= dx[i];
            }
            let norm = error_norm(dx.as_slice(), &x, guess, self.rtol, self.atol);
            if norm <= 1e-3
                || (previous_norm.is_finite() && norm < 0.3 * previous_norm && norm <= 0.1)
            {
                return Ok(Some(x));
            }
            if norm > 2.0 * previous_norm {
                return Ok(None);
            }
            previous_norm = norm;
            rhs.eval(t_new, &x, &mut f)?;
            self.stats.evaluations += 1;
        }
        Ok(None)
    }
}

impl Solver for Bdf2 {
    fn reset(&mut self, rhs: &mut dyn Rhs, t: f64, x: &[f64]) -> Result<(), SolverError> {
        self.times = vec![t];
        self.states = vec![x.to_vec()];
        self.jacobian = None;
        let mut f0 = vec![0.0; x.len()];
        rhs.eval(t, x, &mut f0)?;
        self.stats.evaluations += 1;
        // A first-order start: a small first step.
        self.h = 0.1 * initial_step(rhs, t, x, &f0, 1, self.rtol, self.atol, self.max_step)?;
        self.stats.evaluations += 1;
        Ok(())
    }

    fn step(&mut self, rhs: &mut dyn Rhs, t_end: f64) -> Result<f64, SolverError> {
        let n = self.state().len();
        let t = self.time();
        let mut failures = 0;
        loop {
            let mut h = self.h.min(self.max_step);
            let last = reached(t + h, t_end) || t + h > t_end;
            if last {
                h = t_end - t;
            }
            if h <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
                if last {
                    let x = self.state().to_vec();
                    self.times.push(t_end);
                    self.states.push(x);
                    self.trim();
                    return Ok(t_end);
                }
                return Err(SolverError::StepTooSmall { t, h });
            }
            let t_new = if last { t_end } else { t + h };
            let k = self.times.len();
            let xn = &self.states[k - 1];
            // The formula: BDF1 with one point, BDF2 with two.
            let (gamma, constant, predictor): (f64, Vec<f64>, Vec<f64>) = if k >= 2 {
                let h_old = t - self.times[k - 2];
                let w = h / h_old;
                let a = (1.0 + w).powi(2) / (1.0 + 2.0 * w);
                let b = w * w / (1.0 + 2.0 * w);
                let xo = &self.states[k - 2];
                let constant = (0..n).map(|i| a * xn[i] - b * xo[i]).collect();
                let predictor = (0..n).map(|i| self.extrapolate(i, t_new)).collect();
                ((1.0 + w) / (1.0 + 2.0 * w), constant, predictor)
            } else {
                let mut f = vec![0.0; n];
                rhs.eval(t, xn, &mut f)?;
                self.stats.evaluations += 1;
                let predictor = (0..n).map(|i| xn[i] + h * f[i]).collect();
                (1.0, xn.clone(), predictor)
            };
            match self.solve(rhs, t_new, h, gamma, &constant, &predictor)? {
                None => {
                    failures += 1;
                    self.stats.rejected += 1;
                    // A fresh Jacobian first, then smaller steps.
                    self.jacobian = None;
                    if failures > 20 {
                        return Err(SolverError::Newton { t });
                    }
                    self.h = h * 0.25;
                }
                Some(x_new) => {
                    // Milne's estimate: the BDF2 error is 2/11 of corrector - predictor
                    // (BDF1 with the Euler predictor: 1/2).
                    let c = if k >= 2 { 2.0 / 11.0 } else { 0.5 };
                    let e: Vec<f64> = (0..n).map(|i| c * (x_new[i] - predictor[i])).collect();
                    let err = error_norm(&e, &self.states[k - 1], &x_new, self.rtol, self.atol);
                    let order = if k >= 2 { 3.0 } else { 2.0 };
                    if err <= 1.0 {
                        self.times.push(t_new);
                        self.states.push(x_new);
                        self.trim();
                        self.stats.steps += 1;
                        let factor = if err == 0.0 {
                            2.0
                        } else {
                            (0.9 * err.powf(-1.0 / order)).clamp(0.2, 2.0)
                        };
                        if !last || factor < 1.0 {
                            self.h = h * factor;
                        }
                        if !(0.5..=1.5).contains(&factor) {
                            self.jacobian = None;
                        }
                        return Ok(t_new);
                    }
                    self.stats.rejected += 1;
                    self.h = h * (0.9 * err.powf(-1.0 / order)).clamp(0.1, 0.9);
                }
            }
        }
    }

    fn state(&self) -> &[f64] {
        self.states.last().map(Vec::as_slice).unwrap_or(&[])
    }

    fn time(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }

    fn dense(&self, t: f64, out: &mut [f64]) {
        let k = self.times.len();
        if k < 2 {
            out.copy_from_slice(self.state());
            return;
        }
        // The quadratic through the last three points (the line through two at the start).
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.extrapolate(i, t);
        }
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}

impl Bdf2 {
    /// The quadratic through the last three points (or the line through two) at `t`, element
    /// `i`: the dense output inside the last step, the predictor beyond it.
    fn extrapolate(&self, i: usize, t: f64) -> f64 {
        let k = self.times.len();
        let take = k.min(3);
        let ts = &self.times[k - take..];
        let xs = &self.states[k - take..];
        let mut value = 0.0;
        for a in 0..take {
            let mut l = 1.0;
            for b in 0..take {
                if a != b {
                    l *= (t - ts[b]) / (ts[a] - ts[b]);
                }
            }
            value += l * xs[a][i];
        }
        value
    }

    /// Keeps the last three points.
    fn trim(&mut self) {
        while self.times.len() > 3 {
            self.times.remove(0);
            self.states.remove(0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::tests::run;

    #[test]
    fn solves_a_stiff_linear_problem_in_few_steps() {
        // y' = -1000 (y - cos t) - sin t, y(0) = 1: the solution is cos t; explicit methods
        // need h < 0.002 for stability.
        let mut f = |t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = -1000.0 * (x[0] - t.cos()) - t.sin();
            Ok(())
        };
        let mut s = Bdf2::new(1e-6, 1e-8, f64::INFINITY);
        let x = run(&mut s, &mut f, &[1.0], 2.0);
        assert!((x[0] - 2f64.cos()).abs() < 1e-4, "{}", x[0]);
        assert!(s.stats().steps < 2000, "{:?}", s.stats());
    }

    #[test]
    fn is_second_order_on_the_van_der_pol_oscillator_when_not_stiff() {
        // Compare with a tight Dormand-Prince run.
        let mut f = |_: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = (1.0 - x[0] * x[0]) * x[1] - x[0];
            Ok(())
        };
        let mut reference = crate::solver::DormandPrince::new(1e-11, 1e-13, f64::INFINITY);
        let exact = run(&mut reference, &mut f, &[2.0, 0.0], 5.0);
        for rtol in [1e-4, 1e-6] {
            let mut s = Bdf2::new(rtol, rtol * 1e-2, f64::INFINITY);
            let x = run(&mut s, &mut f, &[2.0, 0.0], 5.0);
            let error = (x[0] - exact[0]).abs().max((x[1] - exact[1]).abs());
            assert!(error < 500.0 * rtol, "rtol {rtol}: {error}");
        }
    }
}
