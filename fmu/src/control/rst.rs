//! The medium- and high-speed local controllers: a discrete RST law of any degree up to
//! [`MAX_DEGREE`] in incremental form with integral action,
//!
//! ```text
//! R = (1 - q^-1) R',  R' = 1 + r1 q^-1 + ... + r_nr q^-nr
//! R' du(t) = T r(t) - S y(t),  du(t) = u(t) - u(t-1)
//! S = s0 + s1 q^-1 + ... + s_ns q^-ns,  T = t0 + ... + t_nt q^-nt  (or T = S(1))
//! ```
//!
//! so `du(t) = -r1 du(t-1) - ... + T r - S y` and `u(t) = u(t-1) + du(t)`, clamped. The
//! increments are taken from the commands actually applied (clamped), which keeps the
//! integrator from winding up. The coefficients are FMU parameters a design step writes
//! (`airmotor design`, docs/design.md); the defaults come from the pole-placement design of
//! [`MEDIUM_MODEL`] and [`HIGH_MODEL`] with [`MEDIUM_DESIGN`] and [`HIGH_DESIGN`].

use serde::{Deserialize, Serialize};

/// Highest degree of `R'`, `S` and `T` the controller holds.
pub const MAX_DEGREE: usize = 8;

/// Length of the histories the law needs (`y(t) .. y(t - MAX_DEGREE)`).
pub const HISTORY: usize = MAX_DEGREE + 1;

/// One region's RST law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RstLaw {
    /// r1..r_MAX of `R'` (r0 = 1); those above `nr` are 0.
    pub r: [f64; MAX_DEGREE],
    /// s0..s_MAX of `S`; those above `ns` are 0.
    pub s: [f64; HISTORY],
    /// t0..t_MAX of `T` (unused when `t_from_s`).
    pub t: [f64; HISTORY],
    /// Degree of `R'`.
    pub nr: usize,
    /// Degree of `S`.
    pub ns: usize,
    /// Degree of `T`.
    pub nt: usize,
    /// Whether `T = S(1)`.
    pub t_from_s: bool,
}

/// Past values of the loop in its own direction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct History {
    /// Measured speed y(t), y(t-1), ..., rev/min.
    pub y: [f64; HISTORY],
    /// Set-point r(t), r(t-1), ..., rev/min.
    pub r: [f64; HISTORY],
    /// Applied command magnitudes u(t-1), u(t-2), ..., counts.
    pub u: [f64; HISTORY],
}

impl History {
    /// All zero.
    pub fn new() -> History {
        History {
            y: [0.0; HISTORY],
            r: [0.0; HISTORY],
            u: [0.0; HISTORY],
        }
    }

    /// Shifts in this sample's speed and set-point.
    pub fn push_measurement(&mut self, y: f64, r: f64) {
        self.y.copy_within(0..HISTORY - 1, 1);
        self.y[0] = y;
        self.r.copy_within(0..HISTORY - 1, 1);
        self.r[0] = r;
    }

    /// Shifts in this sample's applied command.
    pub fn push_command(&mut self, u: f64) {
        self.u.copy_within(0..HISTORY - 1, 1);
        self.u[0] = u;
    }

    /// Forgets the commands (a restart from a zero command).
    pub fn clear_commands(&mut self) {
        self.u = [0.0; HISTORY];
    }

    /// Mirrors the loop (a change of direction).
    pub fn mirror(&mut self) {
        self.y = self.y.map(|v| -v);
        self.r = self.r.map(|v| -v);
    }
}

impl Default for History {
    fn default() -> Self {
        History::new()
    }
}

impl RstLaw {
    /// S(1), the integral gain (and `T` when `t_from_s`).
    pub fn s_sum(&self) -> f64 {
        self.s[..=self.ns].iter().sum()
    }

    /// The command increment `du(t)` from the histories (`h.y[0]`, `h.r[0]` this sample's,
    /// `h.u[0]` the last applied command).
    pub fn increment(&self, h: &History) -> f64 {
        let mut du = 0.0;
        for i in 1..=self.nr {
            du -= self.r[i - 1] * (h.u[i - 1] - h.u[i]);
        }
        if self.t_from_s {
            du += self.s_sum() * h.r[0];
        } else {
            for i in 0..=self.nt {
                du += self.t[i] * h.r[i];
            }
        }
        for i in 0..=self.ns {
            du -= self.s[i] * h.y[i];
        }
        du
    }
}

/// A second-order ARX model with one sample of delay: `A(q^-1) y(t) = B(q^-1) u(t-1)`,
/// `A = 1 + a1 q^-1 + a2 q^-2`, `B = b1 + b2 q^-1`: what the default coefficients were
/// designed from.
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
/// double auxiliary pole (z-plane), with `T = S(1)`.
pub const MEDIUM_DESIGN: (f64, f64, f64) = (4.0, 0.9, 0.8);

/// Closed-loop poles of the default high-region design (a slower auxiliary pole keeps the
/// S coefficients, and so the noise gain, small).
pub const HIGH_DESIGN: (f64, f64, f64) = (4.0, 0.9, 0.9);

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> RstLaw {
        let mut s = [0.0; HISTORY];
        s[..3].copy_from_slice(&[3.0, -5.0, 2.5]);
        let mut r = [0.0; MAX_DEGREE];
        r[0] = -0.75;
        RstLaw {
            r,
            s,
            t: [0.0; HISTORY],
            nr: 1,
            ns: 2,
            nt: 0,
            t_from_s: true,
        }
    }

    #[test]
    fn second_order_law_is_the_textbook_increment() {
        let c = law();
        let mut h = History::new();
        h.y[..3].copy_from_slice(&[10.0, 9.0, 8.0]);
        h.r[0] = 12.0;
        h.u[..2].copy_from_slice(&[900.0, 899.0]);
        let want = 0.75 * 1.0 + 0.5 * 12.0 - 3.0 * 10.0 + 5.0 * 9.0 - 2.5 * 8.0;
        assert!((c.increment(&h) - want).abs() < 1e-12);
    }

    #[test]
    fn an_explicit_t_uses_the_set_point_history() {
        let mut c = law();
        c.t_from_s = false;
        c.nt = 1;
        c.t[..2].copy_from_slice(&[0.3, 0.2]);
        let mut h = History::new();
        h.r[..2].copy_from_slice(&[10.0, 5.0]);
        assert!((c.increment(&h) - (0.3 * 10.0 + 0.2 * 5.0)).abs() < 1e-12);
    }

    #[test]
    fn histories_shift_and_mirror() {
        let mut h = History::new();
        for k in 0..12 {
            h.push_measurement(f64::from(k), 2.0 * f64::from(k));
            h.push_command(3.0 * f64::from(k));
        }
        assert_eq!(h.y[0], 11.0);
        assert_eq!(h.y[HISTORY - 1], 11.0 - (HISTORY - 1) as f64);
        assert_eq!(h.u[1], 30.0);
        h.mirror();
        assert_eq!((h.y[0], h.r[0], h.u[0]), (-11.0, -22.0, 33.0));
    }
}
