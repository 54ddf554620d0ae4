//! The low-speed feed-forward: the inverse of the plant's static map as a monotone table of
//! up to [`FF_MAX`] (speed, command) points, interpolated linearly and held flat beyond its
//! ends.

use serde::{Deserialize, Serialize};

/// Most points the feed-forward table holds.
pub const FF_MAX: usize = 16;

/// The inverse static map: speed (rev/min) to command (counts).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FeedForward {
    /// Speeds, rev/min, strictly increasing.
    speeds: Vec<f64>,
    /// Commands, counts, non-decreasing.
    counts: Vec<f64>,
}

impl FeedForward {
    /// A checked table of the first `len` points (2..=FF_MAX); an error names the first
    /// offending parameter (`ff_points`, `ff_speed<i>`, `ff_count<i>`).
    pub fn new(speeds: &[f64], counts: &[f64], len: usize) -> Result<FeedForward, String> {
        if !(2..=speeds.len().min(counts.len()).min(FF_MAX)).contains(&len) {
            return Err(format!(
                "parameter `ff_points`: {len} must lie in 2..={FF_MAX}"
            ));
        }
        for i in 0..len {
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
        Ok(FeedForward {
            speeds: speeds[..len].to_vec(),
            counts: counts[..len].to_vec(),
        })
    }

    /// Feed-forward command, counts, for a speed of `speed` rev/min (>= 0).
    pub fn command(&self, speed: f64) -> f64 {
        if speed <= self.speeds[0] {
            return self.counts[0];
        }
        for i in 1..self.speeds.len() {
            if speed < self.speeds[i] {
                let t = (speed - self.speeds[i - 1]) / (self.speeds[i] - self.speeds[i - 1]);
                return self.counts[i - 1] + t * (self.counts[i] - self.counts[i - 1]);
            }
        }
        self.counts[self.counts.len() - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds_the_ends() {
        let ff = FeedForward::new(
            &[0.0, 100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0],
            &[730.0, 750.0, 780.0, 830.0, 890.0, 1010.0, 1150.0, 1300.0],
            8,
        )
        .expect("valid");
        // A shorter table ends earlier.
        let short = FeedForward::new(&[0.0, 100.0, 0.0], &[730.0, 750.0, 0.0], 2).expect("valid");
        assert_eq!(short.command(500.0), 750.0);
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
            FeedForward::new(&bad, &c, 8)
                .unwrap_err()
                .starts_with("parameter `ff_speed3`")
        );
        let mut bad = c;
        bad[7] = 1000.0;
        assert!(
            FeedForward::new(&s, &bad, 8)
                .unwrap_err()
                .starts_with("parameter `ff_count8`")
        );
        assert!(
            FeedForward::new(&s, &c, 1)
                .unwrap_err()
                .starts_with("parameter `ff_points`")
        );
    }
}
