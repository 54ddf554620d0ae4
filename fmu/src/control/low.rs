//! The low-speed local controller: a feed-forward from the inverse static map driven by a
//! rate-limited set-point, a PI with anti-windup on the error between a first-order model of
//! the expected response and the measured speed (model following: the integral only sees
//! what the feed-forward got wrong), and an inverse of the valve's play on the output.

use super::feedforward::FeedForward;
use super::pi::{Pi, PiConfig};
use serde::{Deserialize, Serialize};

/// Gains and time constants of the low-speed controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LowConfig {
    /// PI gains, sample period and output limits.
    pub pi: PiConfig,
    /// Largest rate of the shaped set-point feeding the feed-forward, rev/min per s (0: none).
    pub shaping_rate: f64,
    /// Time constant of the expected response the PI compares the speed with, s (0: none).
    pub model_time_constant: f64,
    /// Width of the valve play the output inverts, counts (0: none).
    pub play: f64,
    /// Time constant with which the offset taken over from another controller fades, s.
    pub transfer_time_constant: f64,
}

/// State of the low-speed controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LowController {
    /// Shaped set-point, rev/min.
    shaped: f64,
    /// Expected speed (model output), rev/min.
    model: f64,
    /// The PI on the model-following error.
    pi: Pi,
    /// Estimated output of the valve's play operator, counts.
    valve: f64,
    /// Last command, counts.
    last: f64,
    /// Fading offset that made the take-over from another controller bumpless, counts.
    transfer: f64,
}

/// Retained fraction of a first-order lag's deviation after `ts` s (0 for no lag).
fn keep(ts: f64, tau: f64) -> f64 {
    if tau > 0.0 { (-ts / tau).exp() } else { 0.0 }
}

impl LowController {
    /// A controller at rest.
    pub fn new() -> LowController {
        LowController {
            shaped: 0.0,
            model: 0.0,
            pi: Pi::new(),
            valve: 0.0,
            last: 0.0,
            transfer: 0.0,
        }
    }

    /// Restarts from measured speed `y` (rev/min) and a zero command.
    pub fn reset(&mut self, y: f64) {
        let y = y.max(0.0);
        *self = LowController {
            shaped: y,
            model: y,
            ..LowController::new()
        };
    }

    /// Expected speed of the model-following loop, rev/min.
    pub fn model(&self) -> f64 {
        self.model
    }

    /// Takes over from another controller whose last command was `u_prev` (counts), at
    /// measured speed `y`: shaping and model restart from `y` and the difference between
    /// `u_prev` and the feed-forward becomes an offset that fades with the transfer time
    /// constant, so that the command continues from `u_prev` without a jump.
    pub fn take_over(&mut self, map: &FeedForward, y: f64, u_prev: f64) {
        let y = y.max(0.0);
        self.shaped = y;
        self.model = y;
        self.valve = u_prev;
        self.last = u_prev;
        self.pi = Pi::new();
        self.transfer = u_prev - map.command(y);
    }

    /// One sample with set-point `r` and measured speed `y` (rev/min): the command, counts.
    pub fn update(&mut self, cfg: &LowConfig, map: &FeedForward, r: f64, y: f64) -> f64 {
        let ts = cfg.pi.ts;
        // The model's expectation for this instant against the measurement.
        let error = self.model - y;
        self.shaped = if cfg.shaping_rate > 0.0 {
            let step = cfg.shaping_rate * ts;
            self.shaped + (r - self.shaped).clamp(-step, step)
        } else {
            r
        };
        // What the valve should see, then the command that makes its play output that.
        let ff = map.command(self.shaped) + self.transfer;
        let wanted = self.pi.update(&cfg.pi, ff, error);
        self.transfer *= keep(ts, cfg.transfer_time_constant);
        let half = 0.5 * cfg.play;
        let u = if wanted > self.valve {
            self.valve = wanted;
            wanted + half
        } else if wanted < self.valve {
            self.valve = wanted;
            wanted - half
        } else {
            self.last
        };
        self.last = u.clamp(cfg.pi.min, cfg.pi.max);
        // Expected response to the new command by the next sample.
        self.model = self.shaped + (self.model - self.shaped) * keep(ts, cfg.model_time_constant);
        self.last
    }
}

impl Default for LowController {
    fn default() -> Self {
        LowController::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::valve::Play;

    fn map() -> FeedForward {
        FeedForward::new(
            &[0.0, 100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0],
            &[730.0, 750.0, 780.0, 830.0, 890.0, 1010.0, 1150.0, 1300.0],
            8,
        )
        .expect("valid")
    }

    fn cfg() -> LowConfig {
        LowConfig {
            pi: PiConfig {
                kp: 0.2,
                ki: 1.0,
                ts: 0.01,
                min: 0.0,
                max: 1500.0,
                anti_windup: crate::control::pi::AntiWindup::Conditional,
            },
            shaping_rate: 1500.0,
            model_time_constant: 0.4,
            play: 10.0,
            transfer_time_constant: 0.2,
        }
    }

    #[test]
    fn feed_forward_alone_when_the_speed_follows_the_model() {
        let (c, m) = (cfg(), map());
        let mut low = LowController::new();
        let mut valve = Play::new();
        let mut u = 0.0;
        for _ in 0..500 {
            // A plant that behaves exactly like the model.
            let y = low.model();
            u = low.update(&c, &m, 200.0, y);
            valve.update(u, c.play);
        }
        assert!((u - (780.0 + 5.0)).abs() < 1e-9, "{u}");
        assert!((valve.output() - 780.0).abs() < 1e-9);
        assert_eq!(low.pi.integral(), 0.0);
        // Going down, the play is inverted the other way: the valve still sees the map.
        for _ in 0..500 {
            let y = low.model();
            u = low.update(&c, &m, 100.0, y);
            valve.update(u, c.play);
        }
        assert!((u - (750.0 - 5.0)).abs() < 1e-9, "{u}");
        assert!((valve.output() - 750.0).abs() < 1e-9);
    }

    #[test]
    fn integral_corrects_a_wrong_feed_forward() {
        let (c, m) = (cfg(), map());
        let mut low = LowController::new();
        let mut u = 0.0;
        for _ in 0..3000 {
            // The speed stays 20 rev/min short of the model: the PI must add command.
            let y = low.model() - 20.0;
            u = low.update(&c, &m, 200.0, y);
        }
        assert!(u > 785.0 + 20.0, "{u}");
    }

    #[test]
    fn take_over_is_bumpless() {
        let (c, m) = (cfg(), map());
        let mut low = LowController::new();
        low.take_over(&m, 450.0, 1000.0);
        let u = low.update(&c, &m, 200.0, 450.0);
        // One sample moves the shaped set-point 15 rev/min, on a map slope of 1.2 counts each,
        // plus half the play.
        assert!((u - 1000.0).abs() <= 1.2 * 15.0 + 5.0 + 1e-9, "{u}");
        // And it then heads for the new set-point's feed-forward.
        let mut last = u;
        for _ in 0..300 {
            let y = low.model();
            last = low.update(&c, &m, 200.0, y);
        }
        assert!(last < 900.0, "{last}");
    }
}
