//! The low-speed local controller's core: a PI law on top of a feed-forward command, with
//! conditional integration (the integral is frozen while the output is clamped and the error
//! pushes further into the limit) and bumpless initialisation from the previous command.

use serde::{Deserialize, Serialize};

/// Gains and limits of a PI controller with feed-forward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PiConfig {
    /// Proportional gain, output units per error unit.
    pub kp: f64,
    /// Integral gain, output units per error unit per second.
    pub ki: f64,
    /// Sample period, s.
    pub ts: f64,
    /// Smallest output.
    pub min: f64,
    /// Largest output.
    pub max: f64,
}

/// PI state: the integral term.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pi {
    /// Integral term, output units.
    integral: f64,
}

impl Pi {
    /// A PI with a zero integral.
    pub fn new() -> Pi {
        Pi { integral: 0.0 }
    }

    /// Integral term, output units.
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// Sets the integral so that the output for `feed_forward` and `error` equals `output`
    /// (bumpless transfer from another controller).
    pub fn track(&mut self, cfg: &PiConfig, output: f64, feed_forward: f64, error: f64) {
        self.integral = output - feed_forward - cfg.kp * error;
    }

    /// One sample: the clamped output for `feed_forward` and `error`.
    pub fn update(&mut self, cfg: &PiConfig, feed_forward: f64, error: f64) -> f64 {
        let base = feed_forward + cfg.kp * error;
        let integrated = self.integral + cfg.ki * cfg.ts * error;
        let raw = base + integrated;
        let winding_up = (raw > cfg.max && error > 0.0) || (raw < cfg.min && error < 0.0);
        if !winding_up {
            self.integral = integrated;
        }
        (base + self.integral).clamp(cfg.min, cfg.max)
    }
}

impl Default for Pi {
    fn default() -> Self {
        Pi::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg() -> PiConfig {
        PiConfig {
            kp: 2.0,
            ki: 4.0,
            ts: 0.01,
            min: -0.05,
            max: 0.05,
        }
    }

    #[test]
    fn proportional_plus_integral() {
        let c = PiConfig {
            min: -1.0e9,
            max: 1.0e9,
            ..cfg()
        };
        let mut pi = Pi::new();
        let u1 = pi.update(&c, 1.0, 0.5);
        assert!((u1 - (1.0 + 1.0 + 0.02)).abs() < 1e-12);
        let u2 = pi.update(&c, 1.0, 0.5);
        assert!((u2 - (1.0 + 1.0 + 0.04)).abs() < 1e-12);
    }

    #[test]
    fn integral_freezes_while_clamped() {
        // The study's example: D(s) = 2 + 4/s, output limited to +-0.05.
        let c = cfg();
        let mut pi = Pi::new();
        for _ in 0..1000 {
            assert_eq!(pi.update(&c, 0.0, 1.0), 0.05);
        }
        assert!(pi.integral() <= 0.05, "wound up to {}", pi.integral());
        // Recovers as soon as the error reverses.
        assert!(pi.update(&c, 0.0, -0.1) < 0.05);
    }

    #[test]
    fn tracking_makes_the_transfer_bumpless() {
        let c = PiConfig {
            min: 0.0,
            max: 4095.0,
            kp: 0.5,
            ki: 2.0,
            ts: 0.01,
        };
        let mut pi = Pi::new();
        pi.track(&c, 950.0, 800.0, 30.0);
        let u = pi.update(&c, 800.0, 30.0);
        assert!((u - 950.0 - 2.0 * 0.01 * 30.0).abs() < 1e-9);
    }
}
