//! The low-speed feed-forward: the inverse of the plant's static map as a monotone table of
//! (speed, command) points, interpolated linearly and held flat beyond its ends.

use serde::{Deserialize, Serialize};

/// Number of points of the feed-forward table.
pub const FF_LEN: usize = 8;

/// The inverse static map: speed (rev/min) to command (counts).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FeedForward {
    /// Speeds, rev/min, strictly increasing.
    speeds: [f64; FF_LEN],
    /// Commands, counts, non-decreasing.
    counts: [f64; FF_LEN],
}

impl FeedForward {
    /// A checked table; an error names the first offending parameter (`ff_speed<i>`,
    /// `ff_count<i>`).
    pub fn new(speeds: [f64; FF_LEN], counts: [f64; FF_LEN]) -> Result<FeedForward, String> {
        for i in 0..FF_LEN {
            let n = i + 1;
            if !speeds[i].is_finite() || speeds[i] < 0.0 {
                return Err(format!(
                    "parameter `ff_speed{n}`: {} rev/min must be finite and >= 0",
                    speeds[i]
                ));
            }
            if !counts[i].is_finite() {
                return Err(format!(
                    "parameter `ff_count{n}`: {} is not finite",
                    counts[i]
                ));
            }
            if i > 0 && speeds[i] <= speeds[i - 1] {
                return Err(format!(
                    "parameter `ff_speed{n}`: {} rev/min must be greater than ff_speed{i} ({})",
                    speeds[i],
                    speeds[i - 1]
                ));
            }
            if i > 0 && counts[i] < counts[i - 1] {
                return Err(format!(
                    "parameter `ff_count{n}`: {} counts is below ff_count{i} ({}); the inverse \
                     map must be non-decreasing",
                    counts[i],
                    counts[i - 1]
                ));
            }
        }
        Ok(FeedForward { speeds, counts })
    }

    /// Feed-forward command, counts, for a speed of `speed` rev/min (>= 0).
    pub fn command(&self, speed: f64) -> f64 {
        if speed <= self.speeds[0] {
            return self.counts[0];
        }
        for i in 1..FF_LEN {
            if speed < self.speeds[i] {
                let t = (speed - self.speeds[i - 1]) / (self.speeds[i] - self.speeds[i - 1]);
                return self.counts[i - 1] + t * (self.counts[i] - self.counts[i - 1]);
            }
        }
        self.counts[FF_LEN - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds_the_ends() {
        let ff = FeedForward::new(
            [0.0, 100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0],
            [730.0, 750.0, 780.0, 830.0, 890.0, 1010.0, 1150.0, 1300.0],
        )
        .expect("valid");
        assert_eq!(ff.command(-5.0), 730.0);
        assert_eq!(ff.command(0.0), 730.0);
        assert!((ff.command(150.0) - 765.0).abs() < 1e-12);
        assert_eq!(ff.command(700.0), 1300.0);
        assert_eq!(ff.command(9000.0), 1300.0);
    }

    #[test]
    fn rejects_non_monotone_tables() {
        let s = [0.0, 100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0];
        let c = [730.0, 750.0, 780.0, 830.0, 890.0, 1010.0, 1150.0, 1300.0];
        let mut bad = s;
        bad[2] = 100.0;
        assert!(
            FeedForward::new(bad, c)
                .unwrap_err()
                .starts_with("parameter `ff_speed3`")
        );
        let mut bad = c;
        bad[7] = 1000.0;
        assert!(
            FeedForward::new(s, bad)
                .unwrap_err()
                .starts_with("parameter `ff_count8`")
        );
    }
}
