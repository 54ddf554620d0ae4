//! The medium- and high-speed local controllers: a discrete RST law in incremental form with
//! integral action, `(1 - q^-1)(1 + r1 q^-1) u = S(1) r - (s0 + s1 q^-1 + s2 q^-2) y`, and the
//! pole-placement design that computes its coefficients from a second-order ARX model.

use serde::{Deserialize, Serialize};

/// Coefficients of `R = (1 - q^-1)(1 + r1 q^-1)`, `S = s0 + s1 q^-1 + s2 q^-2`, `T = S(1)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RstCoefficients {
    /// R coefficient r1 (besides the integrator).
    pub r1: f64,
    /// S coefficient s0.
    pub s0: f64,
    /// S coefficient s1.
    pub s1: f64,
    /// S coefficient s2.
    pub s2: f64,
}

impl RstCoefficients {
    /// S(1) = s0 + s1 + s2, also the (scalar) T polynomial: unit static gain.
    pub fn s_sum(&self) -> f64 {
        self.s0 + self.s1 + self.s2
    }

    /// The command increment `du(t)` from set-point `r` = r(t), outputs `y` = [y(t), y(t-1),
    /// y(t-2)] and the previous increment `du1` = du(t-1).
    pub fn increment(&self, r: f64, y: [f64; 3], du1: f64) -> f64 {
        -self.r1 * du1 + self.s_sum() * r - self.s0 * y[0] - self.s1 * y[1] - self.s2 * y[2]
    }
}

/// A second-order ARX model with one sample of delay: `A(q^-1) y(t) = B(q^-1) u(t-1)`,
/// `A = 1 + a1 q^-1 + a2 q^-2`, `B = b1 + b2 q^-1`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArxModel {
    /// A coefficient a1.
    pub a1: f64,
    /// A coefficient a2.
    pub a2: f64,
    /// B coefficient b1 (acts on u(t-1)).
    pub b1: f64,
    /// B coefficient b2 (acts on u(t-2)).
    pub b2: f64,
}

/// ARX model of the default plant's medium region: least squares on a PRBS between 900 and
/// 1050 counts, 10 ms samples, ADC counts (rev/min) per DAC count.
pub const MEDIUM_MODEL: ArxModel = ArxModel {
    a1: -1.774_097,
    a2: 0.778_096_4,
    b1: -7.859_140e-4,
    b2: 4.149_995e-3,
};

/// ARX model of the default plant's high region: least squares on a PRBS between 1050 and
/// 1300 counts, 10 ms samples.
pub const HIGH_MODEL: ArxModel = ArxModel {
    a1: -1.886_524,
    a2: 0.890_801_4,
    b1: -2.557_386e-4,
    b2: 2.926_874e-3,
};

/// Closed-loop poles of the default medium-region design: natural frequency (rad/s), damping,
/// double auxiliary pole.
pub const MEDIUM_DESIGN: (f64, f64, f64) = (4.0, 0.9, 0.8);

/// Closed-loop poles of the default high-region design (a slower auxiliary pole keeps the
/// S coefficients, and so the noise gain, small).
pub const HIGH_DESIGN: (f64, f64, f64) = (4.0, 0.9, 0.9);

/// Solves the 4x4 system `m x = v` by Gaussian elimination with partial pivoting.
fn solve4(mut m: [[f64; 4]; 4], mut v: [f64; 4]) -> Option<[f64; 4]> {
    let scale = m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    for col in 0..4 {
        let piv = (col..4).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        if m[piv][col].abs() <= 1.0e-12 * scale {
            return None;
        }
        m.swap(col, piv);
        v.swap(col, piv);
        let pivot = m[col];
        for row in col + 1..4 {
            let f = m[row][col] / pivot[col];
            for (x, p) in m[row][col..].iter_mut().zip(&pivot[col..]) {
                *x -= f * p;
            }
            v[row] -= f * v[col];
        }
    }
    let mut x = [0.0; 4];
    for row in (0..4).rev() {
        let tail: f64 = (row + 1..4).map(|k| m[row][k] * x[k]).sum();
        x[row] = (v[row] - tail) / m[row][row];
    }
    Some(x)
}

/// The RST coefficients that place the closed-loop characteristic polynomial
/// `A (1 - q^-1)(1 + r1 q^-1) + q^-1 B S` at `P = 1 + p[0] q^-1 + ... + p[3] q^-4`.
///
/// An error if A (with the integrator) and B share a root, so the poles cannot be placed.
pub fn pole_placement(model: &ArxModel, p: [f64; 4]) -> Result<RstCoefficients, String> {
    let ArxModel { a1, a2, b1, b2 } = *model;
    // A' = A (1 - q^-1) = 1 + al1 q^-1 + al2 q^-2 + al3 q^-3.
    let (al1, al2, al3) = (a1 - 1.0, a2 - a1, -a2);
    let m = [
        [1.0, b1, 0.0, 0.0],
        [al1, b2, b1, 0.0],
        [al2, 0.0, b2, b1],
        [al3, 0.0, 0.0, b2],
    ];
    let v = [p[0] - al1, p[1] - al2, p[2] - al3, p[3]];
    let x = solve4(m, v).ok_or_else(|| {
        "pole placement: the model's A(1 - q^-1) and B share a root (not coprime)".to_owned()
    })?;
    Ok(RstCoefficients {
        r1: x[0],
        s0: x[1],
        s1: x[2],
        s2: x[3],
    })
}

/// A desired closed-loop polynomial: a dominant pair of natural frequency `wn` (rad/s) and
/// damping `zeta` (< 1), plus a double real pole at `aux` (in the z-plane), sample period `ts`.
pub fn desired_polynomial(wn: f64, zeta: f64, aux: f64, ts: f64) -> [f64; 4] {
    let decay = (-zeta * wn * ts).exp();
    let wd = wn * (1.0 - zeta * zeta).max(0.0).sqrt() * ts;
    // Dominant: 1 + d1 q^-1 + d2 q^-2; auxiliary: (1 - aux q^-1)^2.
    let (d1, d2) = (-2.0 * decay * wd.cos(), decay * decay);
    let (e1, e2) = (-2.0 * aux, aux * aux);
    [d1 + e1, d2 + d1 * e1 + e2, d1 * e2 + d2 * e1, d2 * e2]
}

/// Product of two polynomials in q^-1 (coefficient lists from q^0).
#[cfg(test)]
fn convolve(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> ArxModel {
        // A lagged plant: poles 0.95 and 0.8, unit-ish gain.
        ArxModel {
            a1: -1.75,
            a2: 0.76,
            b1: 0.006,
            b2: 0.004,
        }
    }

    #[test]
    fn places_the_closed_loop_poles() {
        let p = desired_polynomial(8.0, 0.9, 0.5, 0.01);
        let c = pole_placement(&model(), p).expect("coprime");
        let m = model();
        let a_int = convolve(&[1.0, m.a1, m.a2], &[1.0, -1.0]);
        let ar = convolve(&a_int, &[1.0, c.r1]);
        let bs = convolve(&[0.0, m.b1, m.b2], &[c.s0, c.s1, c.s2]);
        let closed: Vec<f64> = ar
            .iter()
            .zip(bs.iter().chain([0.0].iter()))
            .map(|(x, y)| x + y)
            .collect();
        let want = [1.0, p[0], p[1], p[2], p[3]];
        for (k, (x, y)) in closed.iter().zip(want).enumerate() {
            assert!((x - y).abs() < 1e-9, "coefficient {k}: {x} vs {y}");
        }
    }

    #[test]
    fn closed_loop_on_the_model_tracks_without_static_error() {
        let m = model();
        let c = pole_placement(&m, desired_polynomial(8.0, 0.9, 0.5, 0.01)).expect("coprime");
        let (mut y, mut u) = ([0.0f64; 3], [0.0f64; 3]);
        let mut peak = 0.0f64;
        for _ in 0..300 {
            // Plant: y(t) = -a1 y(t-1) - a2 y(t-2) + b1 u(t-1) + b2 u(t-2).
            let yt = -m.a1 * y[0] - m.a2 * y[1] + m.b1 * u[0] + m.b2 * u[1];
            y = [yt, y[0], y[1]];
            let du = c.increment(100.0, y, u[0] - u[1]);
            u = [u[0] + du, u[0], u[1]];
            peak = peak.max(yt);
        }
        assert!((y[0] - 100.0).abs() < 1e-6, "final {}", y[0]);
        assert!(peak < 110.0, "overshoot to {peak}");
    }

    #[test]
    fn common_factor_is_reported() {
        let m = ArxModel {
            a1: -1.0,
            a2: 0.0,
            b1: 0.0,
            b2: 0.0,
        };
        assert!(pole_placement(&m, desired_polynomial(8.0, 0.9, 0.5, 0.01)).is_err());
    }
}
