//! A continuous-time SISO transfer function, strictly proper, of order up to [`MAX_ORDER`]:
//!
//! ```text
//! G(s) = (n0 + n1 s + ... + n_(n-1) s^(n-1)) / (d0 + d1 s + ... + d_n s^n),  d_n != 0
//! ```
//!
//! realised in controllable canonical form (`x' = A x + B u`, `y = C x`, with
//! `A` the companion matrix of `D / d_n`, `B = e_n`, `C = N / d_n`) and discretised exactly for
//! an input held over each step: `x(t + h) = Phi(h) x(t) + Gamma(h) u` with
//! `[Phi Gamma; 0 1] = exp([A B; 0 0] h)` (nalgebra's Pade scaling-and-squaring `exp`). The
//! matrices of the full internal step are computed once; a shortened last step gets its own.
//! Strictly proper because a direct feedthrough would be an algebraic loop in co-simulation.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Highest order of the transfer function.
pub const MAX_ORDER: usize = 8;

/// The exact discretisation of `(A, B)` over one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Discrete {
    /// Step, s.
    h: f64,
    /// `Phi`, row-major n x n.
    phi: Vec<f64>,
    /// `Gamma`, n.
    gamma: Vec<f64>,
}

/// The transfer function's state and its discretisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Linear {
    /// Order n.
    n: usize,
    /// The companion matrix `A`, row-major.
    a: Vec<f64>,
    /// `C`.
    c: Vec<f64>,
    /// The internal step's discretisation.
    step: Discrete,
    /// State.
    x: Vec<f64>,
}

impl Linear {
    /// The system of order `order` with numerator `num` (`num[i]` multiplies `s^i`) and
    /// denominator `den`, at rest, discretised for `internal_step`; an error names the
    /// parameter at fault (`order`, `num<i>`, `den<i>`, `internal_step`).
    pub fn new(order: i32, num: &[f64], den: &[f64], internal_step: f64) -> Result<Linear, String> {
        let n = usize::try_from(order)
            .ok()
            .filter(|n| (1..=MAX_ORDER).contains(n))
            .ok_or_else(|| format!("parameter `order`: {order} must lie in 1..={MAX_ORDER}"))?;
        if !(internal_step.is_finite() && internal_step > 0.0) {
            return Err(format!(
                "parameter `internal_step`: {internal_step} s must be > 0"
            ));
        }
        for (name, values, limit) in [("num", num, n), ("den", den, n + 1)] {
            for (i, &v) in values.iter().enumerate() {
                if !v.is_finite() {
                    return Err(format!("parameter `{name}{i}`: {v} is not finite"));
                }
                if i >= limit && v != 0.0 {
                    let why = if name == "num" {
                        "the numerator's degree must be below the order (strictly proper: no \
                         direct feedthrough)"
                    } else {
                        "the denominator's degree is the order"
                    };
                    return Err(format!(
                        "parameter `{name}{i}`: {v} but order = {n}: {why}; set it to 0 or raise \
                         `order`"
                    ));
                }
            }
        }
        let lead = den.get(n).copied().unwrap_or(0.0);
        if lead == 0.0 {
            return Err(format!(
                "parameter `den{n}`: the coefficient of s^{n} must not be 0 for order = {n}"
            ));
        }
        let mut a = vec![0.0; n * n];
        for i in 0..n - 1 {
            a[i * n + i + 1] = 1.0;
        }
        for j in 0..n {
            a[(n - 1) * n + j] = -den[j] / lead;
        }
        let c = (0..n)
            .map(|i| num.get(i).copied().unwrap_or(0.0) / lead)
            .collect();
        let step = discretise(n, &a, internal_step);
        if step.phi.iter().chain(&step.gamma).any(|v| !v.is_finite()) {
            return Err(format!(
                "parameter `internal_step`: {internal_step} s overflows exp(A h) for this \
                 denominator (poles too fast or too unstable): shorten the step"
            ));
        }
        Ok(Linear {
            n,
            a,
            c,
            step,
            x: vec![0.0; n],
        })
    }

    /// The internal step, s.
    pub fn internal_step(&self) -> f64 {
        self.step.h
    }

    /// The output `y = C x`.
    pub fn output(&self) -> f64 {
        self.c.iter().zip(&self.x).map(|(c, x)| c * x).sum()
    }

    /// The state.
    pub fn state(&self) -> &[f64] {
        &self.x
    }

    /// Advances by `h` with the input `u` held.
    pub fn step(&mut self, u: f64, h: f64) {
        let shortened;
        let d = if (h - self.step.h).abs() <= 1e-12 * self.step.h {
            &self.step
        } else {
            shortened = discretise(self.n, &self.a, h);
            &shortened
        };
        let n = self.n;
        let next: Vec<f64> = (0..n)
            .map(|i| {
                let row = &d.phi[i * n..(i + 1) * n];
                row.iter().zip(&self.x).map(|(p, x)| p * x).sum::<f64>() + d.gamma[i] * u
            })
            .collect();
        self.x = next;
    }
}

/// `Phi(h)` and `Gamma(h)` from the exponential of the augmented matrix `[A B; 0 0] h`
/// (`B = e_n`).
fn discretise(n: usize, a: &[f64], h: f64) -> Discrete {
    let mut m = DMatrix::<f64>::zeros(n + 1, n + 1);
    for i in 0..n {
        for j in 0..n {
            m[(i, j)] = a[i * n + j] * h;
        }
    }
    m[(n - 1, n)] = h;
    let e = m.exp();
    Discrete {
        h,
        phi: (0..n * n).map(|k| e[(k / n, k % n)]).collect(),
        gamma: (0..n).map(|i| e[(i, n)]).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_integrator_integrates_exactly() {
        // G = 1/s.
        let mut g = Linear::new(1, &[1.0], &[0.0, 1.0], 1e-3).expect("valid");
        for _ in 0..1000 {
            g.step(2.0, 1e-3);
        }
        assert!((g.output() - 2.0).abs() < 1e-12, "{}", g.output());
    }

    #[test]
    fn second_order_step_response_is_the_analytic_one() {
        // G = wn^2 / (s^2 + 2 zeta wn s + wn^2).
        let (wn, zeta) = (3.0f64, 0.4f64);
        let mut g =
            Linear::new(2, &[wn * wn, 0.0], &[wn * wn, 2.0 * zeta * wn, 1.0], 1e-3).expect("valid");
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        for k in 1..=3000 {
            g.step(1.0, 1e-3);
            let t = f64::from(k) * 1e-3;
            let want =
                1.0 - (-zeta * wn * t).exp() * ((wd * t).cos() + zeta * wn / wd * (wd * t).sin());
            assert!(
                (g.output() - want).abs() < 1e-12,
                "t = {t}: {} vs {want}",
                g.output()
            );
        }
    }

    #[test]
    fn a_shortened_step_is_exact_too() {
        let mut a = Linear::new(1, &[1.0], &[1.0, 0.5], 1e-2).expect("valid");
        let mut b = a.clone();
        a.step(1.0, 1e-2);
        b.step(1.0, 4e-3);
        b.step(1.0, 6e-3);
        assert!((a.output() - b.output()).abs() < 1e-14);
    }

    #[test]
    fn bad_parameters_name_the_parameter() {
        let e = |o, n: &[f64], d: &[f64]| Linear::new(o, n, d, 1e-3).expect_err("bad");
        assert!(e(0, &[1.0], &[1.0]).starts_with("parameter `order`"));
        assert!(e(1, &[1.0, 1.0], &[0.0, 1.0]).starts_with("parameter `num1`"));
        assert!(e(1, &[1.0], &[0.0, 0.0]).starts_with("parameter `den1`"));
        assert!(e(1, &[1.0], &[0.0, 1.0, 2.0]).starts_with("parameter `den2`"));
        assert!(
            Linear::new(1, &[1.0], &[0.0, 1.0], 0.0)
                .expect_err("step")
                .starts_with("parameter `internal_step`")
        );
    }
}
