//! The pressure control valve: a play (backlash) operator on the command magnitude for
//! hysteresis, a dead band, a monotone command-to-pressure table with linear interpolation,
//! saturation at the supply pressure and a first-order pressure lag.

use super::lag::first_order_lag;
use serde::{Deserialize, Serialize};

/// Number of points of the valve characteristic table.
pub const TABLE_LEN: usize = 8;

/// The play (backlash) operator: its output follows the input only once the input has moved
/// half the play width away from it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Play {
    /// Operator output, counts.
    output: f64,
}

impl Play {
    /// A play operator whose output starts at 0.
    pub fn new() -> Play {
        Play { output: 0.0 }
    }

    /// Moves the operator with `input` (counts) and play width `width` (counts); returns the
    /// output.
    pub fn update(&mut self, input: f64, width: f64) -> f64 {
        let half = 0.5 * width;
        if input > self.output + half {
            self.output = input - half;
        } else if input < self.output - half {
            self.output = input + half;
        }
        self.output
    }

    /// Current output, counts.
    pub fn output(&self) -> f64 {
        self.output
    }
}

impl Default for Play {
    fn default() -> Self {
        Play::new()
    }
}

/// The static valve characteristic: 0 bar up to the dead band, then a monotone table of
/// (counts, bar) points with linear interpolation, flat beyond the last point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValveTable {
    /// Dead band: no pressure at or below this many counts.
    dead_band: f64,
    /// Table abscissae, counts, strictly increasing, all above the dead band.
    xs: [f64; TABLE_LEN],
    /// Table pressures, bar (gauge), non-negative and non-decreasing.
    ps: [f64; TABLE_LEN],
}

impl ValveTable {
    /// A checked table; an error names the first offending parameter (`valve_x<i>`,
    /// `valve_p<i>` or `dead_band`).
    pub fn new(
        dead_band: f64,
        xs: [f64; TABLE_LEN],
        ps: [f64; TABLE_LEN],
    ) -> Result<ValveTable, String> {
        if !dead_band.is_finite() || dead_band < 0.0 {
            return Err(format!(
                "parameter `dead_band`: {dead_band} counts is invalid, it must be finite and >= 0"
            ));
        }
        for i in 0..TABLE_LEN {
            let n = i + 1;
            let (x, p) = (xs[i], ps[i]);
            if !x.is_finite() {
                return Err(format!("parameter `valve_x{n}`: {x} is not a finite count"));
            }
            if !p.is_finite() || p < 0.0 {
                return Err(format!(
                    "parameter `valve_p{n}`: {p} bar is invalid, it must be finite and >= 0"
                ));
            }
            if i == 0 {
                if x <= dead_band {
                    return Err(format!(
                        "parameter `valve_x1`: {x} counts must lie above the dead band \
                         ({dead_band} counts)"
                    ));
                }
            } else {
                if x <= xs[i - 1] {
                    return Err(format!(
                        "parameter `valve_x{n}`: {x} counts must be greater than valve_x{i} \
                         ({} counts); the table abscissae must increase strictly",
                        xs[i - 1]
                    ));
                }
                if p < ps[i - 1] {
                    return Err(format!(
                        "parameter `valve_p{n}`: {p} bar is below valve_p{i} ({} bar); the valve \
                         characteristic must be monotone non-decreasing",
                        ps[i - 1]
                    ));
                }
            }
        }
        Ok(ValveTable { dead_band, xs, ps })
    }

    /// Static pressure for an (unsigned) command of `x` counts, bar (gauge).
    pub fn pressure(&self, x: f64) -> f64 {
        if x <= self.dead_band {
            return 0.0;
        }
        if x < self.xs[0] {
            // From 0 bar at the dead band edge up to the first table point.
            return self.ps[0] * (x - self.dead_band) / (self.xs[0] - self.dead_band);
        }
        for i in 1..TABLE_LEN {
            if x < self.xs[i] {
                let t = (x - self.xs[i - 1]) / (self.xs[i] - self.xs[i - 1]);
                return self.ps[i - 1] + t * (self.ps[i] - self.ps[i - 1]);
            }
        }
        self.ps[TABLE_LEN - 1]
    }
}

/// Valve pressure after a step of `h` s: the static pressure `target` (already limited to the
/// supply) reached through a first-order lag of time constant `tau`, never above `supply`.
pub fn pressure_step(state: f64, target: f64, supply: f64, tau: f64, h: f64) -> f64 {
    first_order_lag(state, target, tau, h).min(supply)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> ValveTable {
        ValveTable::new(
            700.0,
            [750.0, 800.0, 850.0, 900.0, 1000.0, 1100.0, 1300.0, 1500.0],
            [0.7, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 4.5],
        )
        .expect("valid table")
    }

    #[test]
    fn play_has_backlash_of_its_width() {
        let mut play = Play::new();
        assert_eq!(play.update(100.0, 10.0), 95.0);
        // Reversing by less than the width leaves the output where it was.
        assert_eq!(play.update(91.0, 10.0), 95.0);
        assert_eq!(play.update(99.0, 10.0), 95.0);
        // Reversing by more moves it, lagging by half the width on the other side.
        assert_eq!(play.update(80.0, 10.0), 85.0);
        assert_eq!(play.output(), 85.0);
        // Zero width is the identity.
        let mut exact = Play::new();
        assert_eq!(exact.update(123.0, 0.0), 123.0);
        assert_eq!(exact.update(7.0, 0.0), 7.0);
    }

    #[test]
    fn table_interpolates_with_dead_band_and_flat_ends() {
        let t = table();
        assert_eq!(t.pressure(0.0), 0.0);
        assert_eq!(t.pressure(700.0), 0.0);
        assert!((t.pressure(725.0) - 0.35).abs() < 1e-12);
        assert!((t.pressure(750.0) - 0.7).abs() < 1e-12);
        assert!((t.pressure(950.0) - 2.25).abs() < 1e-12);
        assert!((t.pressure(1200.0) - 3.5).abs() < 1e-12);
        assert_eq!(t.pressure(1500.0), 4.5);
        assert_eq!(t.pressure(4095.0), 4.5);
        // Monotone everywhere.
        let mut last = 0.0;
        for x in 0..2000 {
            let p = t.pressure(f64::from(x));
            assert!(p >= last);
            last = p;
        }
    }

    #[test]
    fn bad_tables_name_the_parameter() {
        let xs = [750.0, 800.0, 850.0, 900.0, 1000.0, 1100.0, 1300.0, 1500.0];
        let ps = [0.7, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 4.5];
        let mut bad_x = xs;
        bad_x[3] = 840.0;
        let err = ValveTable::new(700.0, bad_x, ps).unwrap_err();
        assert!(err.starts_with("parameter `valve_x4`"), "{err}");
        let mut bad_p = ps;
        bad_p[5] = 2.0;
        let err = ValveTable::new(700.0, xs, bad_p).unwrap_err();
        assert!(err.starts_with("parameter `valve_p6`"), "{err}");
        let err = ValveTable::new(760.0, xs, ps).unwrap_err();
        assert!(err.starts_with("parameter `valve_x1`"), "{err}");
        let err = ValveTable::new(-1.0, xs, ps).unwrap_err();
        assert!(err.starts_with("parameter `dead_band`"), "{err}");
    }

    #[test]
    fn pressure_lags_and_saturates_at_supply() {
        let mut p = 0.0;
        for _ in 0..60 {
            p = pressure_step(p, 4.0, 4.5, 0.06, 1.0e-3);
        }
        assert!((p - 4.0 * (1.0 - (-1.0f64).exp())).abs() < 1e-9);
        // A supply drop caps the pressure at once.
        assert_eq!(pressure_step(4.0, 4.0, 2.0, 0.06, 1.0e-3), 2.0);
    }
}
