//! The gain scheduler: picks the operating region (1 low, 2 medium, 3 high) from a scheduling
//! speed, with a hysteresis band around each boundary so that it does not chatter.

use serde::{Deserialize, Serialize};

/// Region boundaries and their hysteresis bands, rev/min.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SchedulerConfig {
    /// Low/medium boundary.
    pub low_medium: f64,
    /// Full width of the band around the low/medium boundary.
    pub low_medium_band: f64,
    /// Medium/high boundary.
    pub medium_high: f64,
    /// Full width of the band around the medium/high boundary.
    pub medium_high_band: f64,
}

/// The region the scheduler is in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scheduler {
    /// 1 low, 2 medium, 3 high.
    region: i32,
}

impl Scheduler {
    /// A scheduler in the low region.
    pub fn new() -> Scheduler {
        Scheduler { region: 1 }
    }

    /// Current region: 1 low, 2 medium, 3 high.
    pub fn region(&self) -> i32 {
        self.region
    }

    /// Moves to the region of scheduling speed `v` (rev/min); a boundary is crossed only once
    /// `v` is past the far edge of its band. Returns the new region.
    pub fn update(&mut self, cfg: &SchedulerConfig, v: f64) -> i32 {
        let up1 = cfg.low_medium + 0.5 * cfg.low_medium_band;
        let down1 = cfg.low_medium - 0.5 * cfg.low_medium_band;
        let up2 = cfg.medium_high + 0.5 * cfg.medium_high_band;
        let down2 = cfg.medium_high - 0.5 * cfg.medium_high_band;
        self.region = match self.region {
            1 if v > up2 => 3,
            1 if v > up1 => 2,
            2 if v > up2 => 3,
            2 if v < down1 => 1,
            3 if v < down1 => 1,
            3 if v < down2 => 2,
            r => r,
        };
        self.region
    }
}

impl Default for Scheduler {
    fn default() -> Self {
        Scheduler::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg() -> SchedulerConfig {
        SchedulerConfig {
            low_medium: 390.0,
            low_medium_band: 10.0,
            medium_high: 540.0,
            medium_high_band: 10.0,
        }
    }

    #[test]
    fn picks_regions_with_hysteresis() {
        let c = cfg();
        let mut s = Scheduler::new();
        assert_eq!(s.update(&c, 200.0), 1);
        assert_eq!(s.update(&c, 394.0), 1);
        assert_eq!(s.update(&c, 396.0), 2);
        assert_eq!(s.update(&c, 386.0), 2);
        assert_eq!(s.update(&c, 384.0), 1);
        assert_eq!(s.update(&c, 620.0), 3);
        assert_eq!(s.update(&c, 536.0), 3);
        assert_eq!(s.update(&c, 534.0), 2);
        assert_eq!(s.update(&c, 100.0), 1);
    }

    #[test]
    fn does_not_chatter_on_a_noisy_boundary() {
        let c = cfg();
        let mut s = Scheduler::new();
        s.update(&c, 450.0);
        let mut switches = 0;
        let mut last = s.region();
        for k in 0..1000 {
            let v = 390.0 + 4.0 * if k % 2 == 0 { 1.0 } else { -1.0 };
            let r = s.update(&c, v);
            switches += usize::from(r != last);
            last = r;
        }
        assert_eq!(switches, 0);
    }
}
