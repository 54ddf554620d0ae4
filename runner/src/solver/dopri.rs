//! Dormand-Prince 5(4) with step-size control and 4th-order dense output (see `mod.rs`).

use super::{Rhs, Solver, SolverError, Stats, error_norm, initial_step, reached};

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// The 5th-order weights minus the embedded 4th-order ones (the 7th stage is FSAL).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// The dense-output weights of the continuous extension.
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// The Dormand-Prince 5(4) solver.
#[derive(Debug, Clone)]
pub struct DormandPrince {
    rtol: f64,
    atol: f64,
    max_step: f64,
    t: f64,
    x: Vec<f64>,
    h: f64,
    k: [Vec<f64>; 7],
    /// The dense output of the last step: x0, x1 - x0, and the two higher terms.
    cont: [Vec<f64>; 5],
    t_previous: f64,
    h_previous: f64,
    stats: Stats,
    scratch: Vec<f64>,
    x_new: Vec<f64>,
}

impl DormandPrince {
    /// A solver with these tolerances and largest step.
    pub fn new(rtol: f64, atol: f64, max_step: f64) -> DormandPrince {
        DormandPrince {
            rtol,
            atol,
            max_step,
            t: 0.0,
            x: Vec::new(),
            h: 0.0,
            k: Default::default(),
            cont: Default::default(),
            t_previous: 0.0,
            h_previous: 0.0,
            stats: Stats::default(),
            scratch: Vec::new(),
            x_new: Vec::new(),
        }
    }
}

impl Solver for DormandPrince {
    fn reset(&mut self, rhs: &mut dyn Rhs, t: f64, x: &[f64]) -> Result<(), SolverError> {
        let n = x.len();
        self.t = t;
        self.t_previous = t;
        self.h_previous = 0.0;
        self.x = x.to_vec();
        for k in &mut self.k {
            *k = vec![0.0; n];
        }
        for c in &mut self.cont {
            *c = vec![0.0; n];
        }
        self.cont[0].copy_from_slice(x);
        self.scratch = vec![0.0; n];
        self.x_new = vec![0.0; n];
        rhs.eval(t, x, &mut self.k[0])?;
        self.stats.evaluations += 1;
        let f0 = self.k[0].clone();
        self.h = initial_step(rhs, t, x, &f0, 5, self.rtol, self.atol, self.max_step)?;
        self.stats.evaluations += 1;
        Ok(())
    }

    fn step(&mut self, rhs: &mut dyn Rhs, t_end: f64) -> Result<f64, SolverError> {
        let n = self.x.len();
        loop {
            let mut h = self.h.min(self.max_step);
            let last = reached(self.t + h, t_end) || self.t + h > t_end;
            if last {
                h = t_end - self.t;
            }
            if h <= 16.0 * f64::EPSILON * self.t.abs().max(1.0) {
                if last {
                    // Already at the end up to the time's precision.
                    self.t = t_end;
                    return Ok(t_end);
                }
                return Err(SolverError::StepTooSmall { t: self.t, h });
            }
            for s in 1..7 {
                for i in 0..n {
                    let sum: f64 = A[s][..s]
                        .iter()
                        .zip(&self.k[..s])
                        .map(|(a, k)| a * k[i])
                        .sum();
                    self.scratch[i] = self.x[i] + h * sum;
                }
                let (before, after) = self.k.split_at_mut(s);
                let _ = before;
                rhs.eval(self.t + C[s] * h, &self.scratch, &mut after[0])?;
                self.stats.evaluations += 1;
            }
            // Stage 7 was evaluated at the 5th-order solution (FSAL): scratch holds it.
            self.x_new.copy_from_slice(&self.scratch);
            let mut e = vec![0.0; n];
            for (i, e) in e.iter_mut().enumerate() {
                *e = h * (0..7).map(|s| E[s] * self.k[s][i]).sum::<f64>();
            }
            let err = error_norm(&e, &self.x, &self.x_new, self.rtol, self.atol);
            if err <= 1.0 || n == 0 {
                for i in 0..n {
                    let dx = self.x_new[i] - self.x[i];
                    let bspl = h * self.k[0][i] - dx;
                    self.cont[0][i] = self.x[i];
                    self.cont[1][i] = dx;
                    self.cont[2][i] = bspl;
                    self.cont[3][i] = dx - h * self.k[6][i] - bspl;
                    self.cont[4][i] = h * (0..7).map(|s| D[s] * self.k[s][i]).sum::<f64>();
                }
                self.t_previous = self.t;
                self.h_previous = h;
                self.t = if last { t_end } else { self.t + h };
                self.x.copy_from_slice(&self.x_new);
                let (first, rest) = self.k.split_at_mut(1);
                first[0].copy_from_slice(&rest[5]);
                self.stats.steps += 1;
                let factor = if err == 0.0 {
                    5.0
                } else {
                    (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
                };
                // Keep the step the controller wanted, not the one shortened to land on t_end.
                if !last || factor < 1.0 {
                    self.h = h * factor;
                }
                return Ok(self.t);
            }
            self.stats.rejected += 1;
            self.h = h * (0.9 * err.powf(-0.2)).clamp(0.2, 1.0);
        }
    }

    fn state(&self) -> &[f64] {
        &self.x
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn dense(&self, t: f64, out: &mut [f64]) {
        if self.h_previous == 0.0 {
            out.copy_from_slice(&self.x);
            return;
        }
        let s = (t - self.t_previous) / self.h_previous;
        let s1 = 1.0 - s;
        for (i, o) in out.iter_mut().enumerate() {
            let c = &self.cont;
            *o = c[0][i] + s * (c[1][i] + s1 * (c[2][i] + s * (c[3][i] + s1 * c[4][i])));
        }
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn refresh(&mut self, rhs: &mut dyn Rhs) -> Result<(), SolverError> {
        // FSAL: the first stage is f at the current point; evaluate it anew, keep the step size.
        rhs.eval(self.t, &self.x, &mut self.k[0])?;
        self.stats.evaluations += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::tests::run;

    fn oscillator(_: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SolverError> {
        dx[0] = x[1];
        dx[1] = -x[0];
        Ok(())
    }

    #[test]
    fn meets_its_tolerance_on_the_harmonic_oscillator() {
        for rtol in [1e-4, 1e-6, 1e-8] {
            let mut s = DormandPrince::new(rtol, rtol * 1e-2, f64::INFINITY);
            let x = run(&mut s, &mut oscillator, &[1.0, 0.0], 10.0);
            let error = (x[0] - 10f64.cos()).abs().max((x[1] + 10f64.sin()).abs());
            assert!(error < 200.0 * rtol, "rtol {rtol}: error {error}");
            assert_eq!(s.time(), 10.0);
        }
        // Tighter tolerances take more steps.
        let steps = |rtol: f64| {
            let mut s = DormandPrince::new(rtol, rtol * 1e-2, f64::INFINITY);
            run(&mut s, &mut oscillator, &[1.0, 0.0], 10.0);
            s.stats().steps
        };
        assert!(steps(1e-8) > 3 * steps(1e-4));
    }

    #[test]
    fn the_dense_output_is_fourth_order_inside_a_step() {
        // One step of h = 0.5 on y' = y: the continuous extension against exp(t).
        let mut f = |_: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[0];
            Ok(())
        };
        let mut errors = Vec::new();
        for h in [0.4, 0.2] {
            let mut s = DormandPrince::new(1.0, 1.0, h);
            s.reset(&mut f, 0.0, &[1.0]).expect("reset");
            s.step(&mut f, h).expect("step");
            let mut y = [0.0];
            s.dense(h / 2.0, &mut y);
            errors.push((y[0] - (h / 2.0f64).exp()).abs());
            s.dense(h, &mut y);
            assert_eq!(
                y[0],
                s.state()[0],
                "the end of the dense output is the step's end"
            );
        }
        // Local error of a 4th-order interpolant: O(h^5): halving h divides it by about 32.
        assert!(errors[0] / errors[1] > 20.0, "{errors:?}");
    }
}
