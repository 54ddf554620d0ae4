//! The rotor with Karnopp stick-slip friction under a signed external load: stuck until the
//! net applied torque (motor minus load) exceeds the breakaway torque, then Coulomb + viscous +
//! quadratic drag; a zero crossing of the speed stops the rotor and re-checks breakaway, so
//! reversals pass through standstill.
//!
//! **Sign convention.** Speeds and the motor torque are positive forward. The external
//! `load` torque is positive when it acts *against forward rotation* (a weight the motor lifts
//! while turning forward) and negative when it *assists* it. It is an active load: it acts the
//! same whichever way the shaft turns, so a load larger than the motor torque plus breakaway
//! drives the rotor backwards, and an assisting load above breakaway turns it forward with no
//! air at all. Below breakaway (`|drive - load| <= breakaway`) stiction holds the rotor still.
//! A passive, dissipative load (a brake) is friction: `coulomb` and `viscous`.

use serde::{Deserialize, Serialize};

/// Inertia and friction of the rotor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RotorConfig {
    /// Rotor inertia, kg.m2.
    pub inertia: f64,
    /// Coulomb (kinetic) friction torque, N.m.
    pub coulomb: f64,
    /// Breakaway (static) friction torque, N.m (>= Coulomb).
    pub breakaway: f64,
    /// Viscous friction, N.m per rad/s.
    pub viscous: f64,
    /// Quadratic drag, N.m per (rad/s)^2.
    pub quadratic: f64,
}

impl RotorConfig {
    /// Friction torque opposing a motion at `speed` rad/s (not at standstill), N.m, signed
    /// like the speed.
    pub fn friction(&self, speed: f64) -> f64 {
        speed.signum() * self.coulomb + self.viscous * speed + self.quadratic * speed * speed.abs()
    }
}

/// A change of the rotor's stick state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RotorEvent {
    /// It broke away from standstill.
    BreakAway,
    /// It stuck.
    Stuck,
}

/// Rotor state: speed and whether it is stuck.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rotor {
    /// Shaft speed, rad/s.
    speed: f64,
    /// Held by static friction.
    stuck: bool,
}

impl Rotor {
    /// A rotor stuck at rest.
    pub fn new() -> Rotor {
        Rotor {
            speed: 0.0,
            stuck: true,
        }
    }

    /// Shaft speed, rad/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Whether static friction holds the rotor.
    pub fn is_stuck(&self) -> bool {
        self.stuck
    }

    /// Advances `h` s under motor torque `drive` and external load torque `load` (both N.m;
    /// `drive` positive forward, `load` positive against forward rotation, see the module
    /// comment). A non-finite load counts as 0.
    pub fn step(&mut self, cfg: &RotorConfig, drive: f64, load: f64, h: f64) -> Option<RotorEvent> {
        let load = if load.is_finite() { load } else { 0.0 };
        // Net torque the air and the load apply together, positive forward.
        let applied = drive - load;
        if self.speed == 0.0 {
            let was_stuck = self.stuck;
            if applied.abs() > cfg.breakaway {
                // Breakaway: accelerate from rest, in the direction of the net torque, against
                // kinetic friction.
                let dir = applied.signum();
                self.speed = h * (applied - dir * cfg.coulomb) / cfg.inertia;
                self.stuck = false;
                return was_stuck.then_some(RotorEvent::BreakAway);
            }
            self.stuck = true;
            return (!was_stuck).then_some(RotorEvent::Stuck);
        }
        let w = self.speed;
        let next = w + h * (applied - cfg.friction(w)) / cfg.inertia;
        if next * w > 0.0 {
            self.speed = next;
            return None;
        }
        // Zero crossing: stop here; move on (either way) only if the net torque breaks away again.
        self.speed = 0.0;
        if applied.abs() > cfg.breakaway {
            self.stuck = false;
            None
        } else {
            self.stuck = true;
            Some(RotorEvent::Stuck)
        }
    }
}

impl Default for Rotor {
    fn default() -> Self {
        Rotor::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg() -> RotorConfig {
        RotorConfig {
            inertia: 0.01,
            coulomb: 0.25,
            breakaway: 0.35,
            viscous: 0.01,
            quadratic: 1.0e-4,
        }
    }

    fn run(rotor: &mut Rotor, drive: f64, load: f64, steps: usize) -> Vec<RotorEvent> {
        (0..steps)
            .filter_map(|_| rotor.step(&cfg(), drive, load, 1.0e-3))
            .collect()
    }

    #[test]
    fn stays_stuck_below_breakaway_and_breaks_away_above() {
        let mut r = Rotor::new();
        assert!(run(&mut r, 0.34, 0.0, 1000).is_empty());
        assert_eq!(r.speed(), 0.0);
        assert!(r.is_stuck());
        assert_eq!(run(&mut r, 0.36, 0.0, 1000), vec![RotorEvent::BreakAway]);
        assert!(r.speed() > 0.0 && !r.is_stuck());
        // An opposing load adds to the breakaway torque.
        let mut loaded = Rotor::new();
        assert!(run(&mut loaded, 0.5, 0.2, 1000).is_empty());
    }

    #[test]
    fn keeps_running_above_coulomb_and_stops_below() {
        let mut r = Rotor::new();
        run(&mut r, 1.0, 0.0, 20_000);
        let w = r.speed();
        // Steady state: drive equals friction.
        assert!((cfg().friction(w) - 1.0).abs() < 1e-6, "{w}");
        // Between Coulomb and breakaway it keeps turning (the stick-slip hysteresis).
        run(&mut r, 0.3, 0.0, 20_000);
        assert!(r.speed() > 0.0);
        assert_eq!(run(&mut r, 0.2, 0.0, 20_000), vec![RotorEvent::Stuck]);
        assert_eq!(r.speed(), 0.0);
    }

    #[test]
    fn reversal_passes_through_standstill() {
        let mut r = Rotor::new();
        run(&mut r, 1.0, 0.0, 5000);
        let mut saw_zero = false;
        let mut last = r.speed();
        for _ in 0..20_000 {
            r.step(&cfg(), -1.0, 0.0, 1.0e-3);
            let w = r.speed();
            if w == 0.0 {
                saw_zero = true;
            }
            // Never jumps from one sign to the other in one step.
            assert!(!(last > 0.0 && w < 0.0));
            last = w;
        }
        assert!(saw_zero);
        assert!(r.speed() < 0.0);
        assert!((cfg().friction(r.speed()) + 1.0).abs() < 1e-6);
    }

    #[test]
    fn an_assisting_load_drives_the_rotor_forward_and_an_opposing_one_backward() {
        // No air: an assisting load (negative) above breakaway turns the rotor forward, and
        // settles where friction balances it.
        let mut r = Rotor::new();
        assert_eq!(run(&mut r, 0.0, -0.5, 20_000)[0], RotorEvent::BreakAway);
        assert!(r.speed() > 0.0);
        assert!((cfg().friction(r.speed()) - 0.5).abs() < 1e-6);
        // Below breakaway stiction holds, whichever way the load acts.
        for load in [-0.34, 0.34] {
            let mut r = Rotor::new();
            assert!(run(&mut r, 0.0, load, 5000).is_empty(), "{load}");
            assert_eq!(r.speed(), 0.0);
        }
        // An assisting load helps the motor break away: 0.2 + 0.2 > 0.35.
        let mut r = Rotor::new();
        assert_eq!(run(&mut r, 0.2, -0.2, 10), vec![RotorEvent::BreakAway]);
        // An opposing load larger than the motor torque plus breakaway drives it backwards
        // (an overhauling weight), to where friction balances drive - load.
        let mut r = Rotor::new();
        run(&mut r, 0.5, 1.5, 20_000);
        assert!(r.speed() < 0.0);
        assert!((cfg().friction(r.speed()) - (0.5 - 1.5)).abs() < 1e-6);
        // A forward-turning rotor slows under an opposing load and speeds up under an
        // assisting one.
        let speed_with = |load: f64| {
            let mut r = Rotor::new();
            run(&mut r, 1.0, load, 20_000);
            r.speed()
        };
        assert!(speed_with(0.2) < speed_with(0.0) && speed_with(0.0) < speed_with(-0.2));
    }

    #[test]
    fn the_model_is_mirror_symmetric() {
        let (mut a, mut b) = (Rotor::new(), Rotor::new());
        for k in 0..5000 {
            let drive = 0.8 * (k as f64 * 1e-3).sin();
            let load = 0.3 * (k as f64 * 7e-3).cos();
            let ea = a.step(&cfg(), drive, load, 1e-3);
            let eb = b.step(&cfg(), -drive, -load, 1e-3);
            assert_eq!(ea, eb);
            assert_eq!(a.speed(), -b.speed());
        }
    }
}
