//! A PI law on top of a feed-forward command, its output clamped, with a choice of
//! anti-windup, and bumpless initialisation from the previous command. The low-speed local
//! controller's core, and the `PiController` FMU's.
//!
//! With `e` the error, `I` the integral term, `v = ff + kp e + I + ki Ts e` the unclamped
//! output and `u = clamp(v)` the output:
//!
//! - **none**: `I += ki Ts e`;
//! - **conditional integration**: `I += ki Ts e` except while `v` is beyond a limit and `e`
//!   pushes further into it (the integral is frozen);
//! - **back-calculation**: `I += ki Ts e + (Ts / Tt) (u - v)`: the integral is driven back
//!   towards the limit with the tracking time constant `Tt`.

use serde::{Deserialize, Serialize};

/// How the integral is kept from winding up while the output is clamped.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum AntiWindup {
    /// No anti-windup.
    None,
    /// Conditional integration.
    Conditional,
    /// Back-calculation with this tracking time constant, s (> 0).
    BackCalculation(f64),
}

impl AntiWindup {
    /// From the FMU parameters: mode 0 none, 1 conditional integration, 2 back-calculation
    /// with `tracking_time`; an error names the parameter `name` (`<prefix>antiwindup`).
    pub fn from_mode(
        mode: i32,
        tracking_time: f64,
        name: &str,
        tt_name: &str,
    ) -> Result<AntiWindup, String> {
        match mode {
            0 => Ok(AntiWindup::None),
            1 => Ok(AntiWindup::Conditional),
            2 if tracking_time.is_finite() && tracking_time > 0.0 => {
                Ok(AntiWindup::BackCalculation(tracking_time))
            }
            2 => Err(format!(
                "parameter `{tt_name}`: {tracking_time} s must be > 0 for back-calculation \
                 (`{name}` = 2)"
            )),
            m => Err(format!(
                "parameter `{name}`: {m} must be 0 (none), 1 (conditional integration) or 2 \
                 (back-calculation)"
            )),
        }
    }
}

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
    /// The anti-windup.
    pub anti_windup: AntiWindup,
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
        match cfg.anti_windup {
            AntiWindup::None => self.integral = integrated,
            AntiWindup::Conditional => {
                let winding_up = (raw > cfg.max && error > 0.0) || (raw < cfg.min && error < 0.0);
                if !winding_up {
                    self.integral = integrated;
                }
            }
            AntiWindup::BackCalculation(tt) => {
                let out = raw.clamp(cfg.min, cfg.max);
                self.integral = integrated + cfg.ts / tt * (out - raw);
            }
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
            anti_windup: AntiWindup::Conditional,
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
    fn without_anti_windup_the_integral_winds_up_and_back_calculation_bounds_it() {
        let run = |anti_windup| {
            let c = PiConfig {
                anti_windup,
                ..cfg()
            };
            let mut pi = Pi::new();
            for _ in 0..1000 {
                pi.update(&c, 0.0, 1.0);
            }
            pi.integral()
        };
        // 10 s of error 1 at ki = 4: the plain integral reaches 40.
        assert!((run(AntiWindup::None) - 40.0).abs() < 1e-9);
        // Back-calculation settles where v - u = ki Tt e, v = kp e + I + ki Ts e, u = 0.05.
        let tt = 0.5;
        let settled = run(AntiWindup::BackCalculation(tt));
        let want = 0.05 + 4.0 * tt - 2.0 - 4.0 * 0.01;
        assert!((settled - want).abs() < 1e-9, "{settled} vs {want}");
        assert!(run(AntiWindup::Conditional) <= 0.05);
        assert!(
            AntiWindup::from_mode(2, 0.0, "aw", "tt")
                .unwrap_err()
                .contains("`tt`")
        );
        assert!(
            AntiWindup::from_mode(3, 1.0, "aw", "tt")
                .unwrap_err()
                .contains("`aw`")
        );
    }

    #[test]
    fn tracking_makes_the_transfer_bumpless() {
        let c = PiConfig {
            min: 0.0,
            max: 4095.0,
            kp: 0.5,
            ki: 2.0,
            ts: 0.01,
            anti_windup: AntiWindup::Conditional,
        };
        let mut pi = Pi::new();
        pi.track(&c, 950.0, 800.0, 30.0);
        let u = pi.update(&c, 800.0, 30.0);
        assert!((u - 950.0 - 2.0 * 0.01 * 30.0).abs() < 1e-9);
    }
}
