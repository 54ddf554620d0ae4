//! Design targets: the desired closed-loop poles, written as a dominant continuous-time pair
//! (natural frequency and damping, or the rise time and overshoot they follow from) plus
//! auxiliary poles, and mapped to the z-plane with the sample period.
//!
//! The mapping, stated once:
//!
//! - **overshoot -> damping**: the step response of `wn^2 / (s^2 + 2 zeta wn s + wn^2)`
//!   overshoots by `Mp = exp(-pi zeta / sqrt(1 - zeta^2))`, so
//!   `zeta = -ln(Mp) / sqrt(pi^2 + ln(Mp)^2)`; no overshoot gives `zeta = 1`;
//! - **rise time -> natural frequency**: the 10 %-90 % rise time (the criteria's `rise_time`)
//!   is `tr = x(zeta) / wn`, where `x(zeta)` is found on the exact step response
//!   `1 - exp(-zeta x) sin(sqrt(1 - zeta^2) x + acos zeta) / sqrt(1 - zeta^2)` (or
//!   `1 - (1 + x) exp(-x)` for `zeta = 1`) by bisection, so `wn = x(zeta) / tr`;
//! - **continuous -> discrete**: each pole `s` becomes `z = exp(s Ts)`: the dominant pair
//!   `z = exp(-zeta wn Ts) exp(+-i wn sqrt(1 - zeta^2) Ts)` (two real poles
//!   `exp(-wn (zeta -+ sqrt(zeta^2 - 1)) Ts)` for `zeta > 1`), i.e.
//!   `P_D = 1 - 2 exp(-zeta wn Ts) cos(wd Ts) q^-1 + exp(-2 zeta wn Ts) q^-2`;
//! - **auxiliary poles**: z-plane values directly, or time constants `tau` (`z = exp(-Ts/tau)`).

use crate::poly::{Complex, Poly};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The dominant pair, as the user wrote it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Dominant {
    /// Natural frequency (rad/s) and damping (> 0).
    Frequency {
        /// Natural frequency, rad/s.
        natural_frequency: f64,
        /// Damping ratio.
        damping: f64,
    },
    /// 10-90 % rise time (s) and overshoot (% of the step, 0 <= overshoot < 100).
    Response {
        /// 10-90 % rise time, s.
        rise_time: f64,
        /// Overshoot, % of the step.
        overshoot_percent: f64,
    },
}

/// Desired closed-loop poles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoleTargets {
    /// The dominant pair.
    pub dominant: Dominant,
    /// Auxiliary real poles in the z-plane (each in (-1, 1)).
    #[serde(default)]
    pub auxiliary: Vec<f64>,
    /// Auxiliary real poles as continuous-time constants, s (`z = exp(-Ts / tau)`).
    #[serde(default)]
    pub auxiliary_time_constants: Vec<f64>,
}

/// Why targets cannot be met.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct TargetError(pub String);

/// The dominant pair as `(natural frequency rad/s, damping)`.
pub fn frequency_and_damping(d: &Dominant) -> Result<(f64, f64), TargetError> {
    match *d {
        Dominant::Frequency {
            natural_frequency,
            damping,
        } => {
            if !(natural_frequency.is_finite() && natural_frequency > 0.0) {
                return Err(TargetError(format!(
                    "natural_frequency = {natural_frequency} rad/s: must be > 0"
                )));
            }
            if !(damping.is_finite() && damping > 0.0) {
                return Err(TargetError(format!(
                    "damping = {damping}: must be > 0 (a pole on or right of the imaginary axis is not a target)"
                )));
            }
            Ok((natural_frequency, damping))
        }
        Dominant::Response {
            rise_time,
            overshoot_percent,
        } => {
            if !(rise_time.is_finite() && rise_time > 0.0) {
                return Err(TargetError(format!(
                    "rise_time = {rise_time} s: must be > 0"
                )));
            }
            if !(0.0..100.0).contains(&overshoot_percent) {
                return Err(TargetError(format!(
                    "overshoot_percent = {overshoot_percent}: must lie in [0, 100)"
                )));
            }
            let zeta = damping_for_overshoot(overshoot_percent);
            Ok((rise_x(zeta) / rise_time, zeta))
        }
    }
}

/// Damping of the second-order system that overshoots by `percent` %.
pub fn damping_for_overshoot(percent: f64) -> f64 {
    if percent <= 0.0 {
        return 1.0;
    }
    let l = (percent / 100.0).ln();
    -l / (PI * PI + l * l).sqrt()
}

/// Overshoot (%) of the second-order step response with damping `zeta`.
pub fn overshoot_for_damping(zeta: f64) -> f64 {
    if zeta >= 1.0 {
        0.0
    } else {
        100.0 * (-PI * zeta / (1.0 - zeta * zeta).sqrt()).exp()
    }
}

/// Unit-step response of `1 / (s^2 + 2 zeta s + 1)` (wn = 1) at normalised time `x`.
pub fn step_response(zeta: f64, x: f64) -> f64 {
    if (zeta - 1.0).abs() < 1e-12 {
        1.0 - (1.0 + x) * (-x).exp()
    } else if zeta < 1.0 {
        let w = (1.0 - zeta * zeta).sqrt();
        1.0 - (-zeta * x).exp() * (w * x + zeta.acos()).sin() / w
    } else {
        let r = (zeta * zeta - 1.0).sqrt();
        let (p1, p2) = (zeta - r, zeta + r);
        1.0 - (p2 * (-p1 * x).exp() - p1 * (-p2 * x).exp()) / (p2 - p1)
    }
}

/// `wn * t` at which the step response first reaches `level` (bisection on the rising part).
fn reach(zeta: f64, level: f64) -> f64 {
    // Before the first peak the response rises monotonically; for zeta >= 1 it always does.
    let mut hi = if zeta < 1.0 {
        PI / (1.0 - zeta * zeta).sqrt()
    } else {
        1.0
    };
    while zeta >= 1.0 && step_response(zeta, hi) < level {
        hi *= 2.0;
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if step_response(zeta, mid) < level {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-15 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// The 10-90 % rise time of the second-order response, times `wn`.
pub fn rise_x(zeta: f64) -> f64 {
    reach(zeta, 0.9) - reach(zeta, 0.1)
}

/// The z-plane poles of the dominant pair at sample period `ts`.
pub fn dominant_poles(wn: f64, zeta: f64, ts: f64) -> [Complex; 2] {
    if zeta < 1.0 {
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let z = Complex::from_polar((-zeta * wn * ts).exp(), wd * ts);
        [z, z.conj()]
    } else {
        let r = (zeta * zeta - 1.0).sqrt();
        [
            Complex::new((-wn * (zeta - r) * ts).exp(), 0.0),
            Complex::new((-wn * (zeta + r) * ts).exp(), 0.0),
        ]
    }
}

/// The desired polynomial's parts: the dominant pair and the auxiliary poles, z-plane.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesiredPoles {
    /// Natural frequency, rad/s.
    pub natural_frequency: f64,
    /// Damping.
    pub damping: f64,
    /// Dominant pair, z-plane.
    #[serde(serialize_with = "crate::poly::serialize_roots")]
    pub dominant: Vec<Complex>,
    /// Auxiliary poles, z-plane.
    #[serde(serialize_with = "crate::poly::serialize_roots")]
    pub auxiliary: Vec<Complex>,
}

impl DesiredPoles {
    /// `P_D`, the dominant pair's polynomial.
    pub fn dominant_polynomial(&self) -> Poly {
        Poly::from_roots(&self.dominant)
    }

    /// The auxiliary poles' polynomial.
    pub fn auxiliary_polynomial(&self) -> Poly {
        Poly::from_roots(&self.auxiliary)
    }
}

/// Maps targets to z-plane poles at sample period `ts`; an error says which target is wrong.
pub fn desired_poles(t: &PoleTargets, ts: f64) -> Result<DesiredPoles, TargetError> {
    if !(ts.is_finite() && ts > 0.0) {
        return Err(TargetError(format!("sample period {ts} s: must be > 0")));
    }
    let (wn, zeta) = frequency_and_damping(&t.dominant)?;
    if zeta < 1.0 && wn * (1.0 - zeta * zeta).sqrt() * ts >= PI {
        return Err(TargetError(format!(
            "natural_frequency = {wn} rad/s: the damped frequency is above the Nyquist frequency \
             pi/Ts = {:.4} rad/s of the sample period {ts} s",
            PI / ts
        )));
    }
    let mut auxiliary = Vec::new();
    for &z in &t.auxiliary {
        if !(z.is_finite() && z.abs() < 1.0) {
            return Err(TargetError(format!(
                "auxiliary pole z = {z}: outside the unit circle (|z| must be < 1 for a stable loop)"
            )));
        }
        auxiliary.push(Complex::new(z, 0.0));
    }
    for &tau in &t.auxiliary_time_constants {
        if !(tau.is_finite() && tau > 0.0) {
            return Err(TargetError(format!(
                "auxiliary time constant {tau} s: must be > 0 (a pole with tau <= 0 is outside the unit circle)"
            )));
        }
        auxiliary.push(Complex::new((-ts / tau).exp(), 0.0));
    }
    Ok(DesiredPoles {
        natural_frequency: wn,
        damping: zeta,
        dominant: dominant_poles(wn, zeta, ts).to_vec(),
        auxiliary,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overshoot_and_damping_are_inverse() {
        for zeta in [0.2, 0.5, 0.7, 0.9, 0.99] {
            let mp = overshoot_for_damping(zeta);
            assert!((damping_for_overshoot(mp) - zeta).abs() < 1e-12, "{zeta}");
        }
        assert_eq!(damping_for_overshoot(0.0), 1.0);
    }

    #[test]
    fn rise_time_matches_the_simulated_step_response() {
        for zeta in [0.3, 0.7, 1.0, 1.5] {
            let x = rise_x(zeta);
            // Measure the 10-90 % rise on a fine grid of the exact response.
            let h = 1e-5;
            let first = |level: f64| {
                (0..)
                    .map(|k| f64::from(k) * h)
                    .find(|&t| step_response(zeta, t) >= level)
                    .expect("reaches")
            };
            let measured = first(0.9) - first(0.1);
            assert!((x - measured).abs() < 2.0 * h, "{zeta}: {x} vs {measured}");
        }
        // Franklin, Powell and Emami-Naeini's fit (1 - 0.4167 zeta + 2.917 zeta^2) / wn gives
        // 2.138 / wn for zeta = 0.7.
        assert!((rise_x(0.7) - 2.138).abs() < 0.02, "{}", rise_x(0.7));
    }

    #[test]
    fn poles_map_to_the_z_plane() {
        let t = PoleTargets {
            dominant: Dominant::Frequency {
                natural_frequency: 4.0,
                damping: 0.9,
            },
            auxiliary: vec![0.8, 0.8],
            auxiliary_time_constants: vec![],
        };
        let d = desired_poles(&t, 0.01).expect("valid");
        let p = d.dominant_polynomial();
        let decay = (-0.9 * 4.0 * 0.01f64).exp();
        let wd = 4.0 * (1.0f64 - 0.81).sqrt() * 0.01;
        assert!((p.coeff(1) + 2.0 * decay * wd.cos()).abs() < 1e-15);
        assert!((p.coeff(2) - decay * decay).abs() < 1e-15);
        let response = PoleTargets {
            dominant: Dominant::Response {
                rise_time: 0.5,
                overshoot_percent: 5.0,
            },
            auxiliary: vec![],
            auxiliary_time_constants: vec![0.05],
        };
        let d = desired_poles(&response, 0.01).expect("valid");
        assert!((overshoot_for_damping(d.damping) - 5.0).abs() < 1e-9);
        assert!((rise_x(d.damping) / d.natural_frequency - 0.5).abs() < 1e-12);
        assert!((d.auxiliary[0].re - (-0.2f64).exp()).abs() < 1e-15);
    }

    #[test]
    fn bad_targets_say_what_is_wrong() {
        let mut t = PoleTargets {
            dominant: Dominant::Frequency {
                natural_frequency: 4.0,
                damping: 0.9,
            },
            auxiliary: vec![1.2],
            auxiliary_time_constants: vec![],
        };
        let e = desired_poles(&t, 0.01).expect_err("outside");
        assert!(e.0.contains("outside the unit circle"), "{e}");
        t.auxiliary = vec![];
        t.dominant = Dominant::Frequency {
            natural_frequency: 4.0,
            damping: -0.1,
        };
        assert!(desired_poles(&t, 0.01).is_err());
        t.dominant = Dominant::Frequency {
            natural_frequency: 400.0,
            damping: 0.5,
        };
        assert!(
            desired_poles(&t, 0.01)
                .expect_err("nyquist")
                .0
                .contains("Nyquist")
        );
    }
}
