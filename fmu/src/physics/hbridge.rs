//! The pneumatic H-bridge: routes the valve pressure to the forward or reverse motor port
//! and the other port to the exhaust; a direction change first cuts the supply for a dead
//! time, with both ports venting, before the other side is fed.

use serde::{Deserialize, Serialize};

/// Which port the bridge feeds, and the dead time left on a pending reversal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HBridge {
    /// Side fed when no reversal is pending: +1 forward, -1 reverse, 0 none chosen yet.
    side: i8,
    /// Side that will be fed once the dead time is over.
    pending: i8,
    /// Dead time still to run, s (0: none pending).
    dead_left: f64,
}

/// A dead time remainder below this counts as elapsed (absorbs rounding of summed steps).
const DEAD_TIME_EPS: f64 = 1.0e-9;

impl HBridge {
    /// A bridge at rest that has not chosen a side yet (both ports vent); the first direction
    /// asked for is fed at once, without dead time.
    pub fn new() -> HBridge {
        HBridge {
            side: 0,
            pending: 0,
            dead_left: 0.0,
        }
    }

    /// Asks for side `dir` (+1, -1; 0 keeps the current side); returns true when this starts a
    /// reversal. With `dead_time` 0 the new side is fed at once.
    pub fn request(&mut self, dir: i8, dead_time: f64) -> bool {
        if dir == 0 || self.in_dead_time() || dir == self.side {
            return false;
        }
        if self.side == 0 {
            self.side = dir;
            self.pending = dir;
            return false;
        }
        if dead_time > DEAD_TIME_EPS {
            self.pending = dir;
            self.dead_left = dead_time;
        } else {
            self.side = dir;
            self.pending = dir;
        }
        true
    }

    /// Whether a reversal's dead time is running (both ports vent).
    pub fn in_dead_time(&self) -> bool {
        self.dead_left > 0.0
    }

    /// Side being fed (+1 forward, -1 reverse), or `None` (both vent) during the dead time and
    /// before any side was chosen.
    pub fn feeding(&self) -> Option<i8> {
        if self.in_dead_time() || self.side == 0 {
            None
        } else {
            Some(self.side)
        }
    }

    /// Lets `h` seconds of dead time elapse; the pending side is fed once it is over.
    pub fn advance(&mut self, h: f64) {
        if self.in_dead_time() {
            self.dead_left -= h;
            if self.dead_left <= DEAD_TIME_EPS {
                self.dead_left = 0.0;
                self.side = self.pending;
            }
        }
    }
}

impl Default for HBridge {
    fn default() -> Self {
        HBridge::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_side_is_fed_at_once_and_a_reversal_waits_the_dead_time() {
        let mut b = HBridge::new();
        assert_eq!(b.feeding(), None);
        assert!(!b.request(0, 0.02));
        assert!(!b.request(1, 0.02));
        assert_eq!(b.feeding(), Some(1));
        assert!(!b.request(1, 0.02));
        assert!(!b.request(0, 0.02));
        assert!(b.request(-1, 0.02));
        assert_eq!(b.feeding(), None);
        let mut fed_after = None;
        for k in 1..=30 {
            assert!(!b.request(-1, 0.02));
            b.advance(1.0e-3);
            if fed_after.is_none() && b.feeding().is_some() {
                fed_after = Some(k);
            }
        }
        assert_eq!(fed_after, Some(20));
        assert_eq!(b.feeding(), Some(-1));
    }

    #[test]
    fn zero_dead_time_switches_at_once() {
        let mut b = HBridge::new();
        assert!(!b.request(-1, 0.0));
        assert!(b.request(1, 0.0));
        assert_eq!(b.feeding(), Some(1));
    }

    #[test]
    fn uneven_steps_end_the_dead_time_at_the_same_instant() {
        let mut a = HBridge::new();
        let mut b = HBridge::new();
        for br in [&mut a, &mut b] {
            br.request(1, 0.02);
            br.request(-1, 0.02);
        }
        for _ in 0..9 {
            a.advance(2.0e-3);
        }
        for _ in 0..36 {
            b.advance(0.5e-3);
        }
        assert_eq!((a.feeding(), b.feeding()), (None, None));
        a.advance(2.0e-3);
        for _ in 0..4 {
            b.advance(0.5e-3);
        }
        assert_eq!((a.feeding(), b.feeding()), (Some(-1), Some(-1)));
    }
}
