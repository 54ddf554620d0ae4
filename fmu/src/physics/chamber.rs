//! Air flow and the motor's two port chambers: ISO 6358 sonic-conductance flow (choked below
//! the critical pressure ratio, elliptic above it, linearised near ratio 1 so explicit
//! integration stays stable), and lumped isothermal chambers fed by the valve, drained by the
//! motor's displacement and vented through the exhaust.

use serde::{Deserialize, Serialize};

/// ISO 8778 reference pressure (ANR), Pa: flows are volumes at this pressure and 20 degC.
pub const P_ANR: f64 = 1.0e5;

/// One flow path (a valve or the exhaust) in ISO 6358 terms.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlowPath {
    /// Sonic conductance, m3/(s.Pa) (ANR volume flow per upstream absolute pressure).
    pub conductance: f64,
    /// Critical pressure ratio b: the flow is choked at and below it.
    pub critical_ratio: f64,
    /// Pressure ratio above which the flow is linear in the pressure difference.
    pub laminar_ratio: f64,
}

impl FlowPath {
    /// Flow function psi(r) of the downstream/upstream pressure ratio r in [0, 1].
    fn psi(&self, r: f64) -> f64 {
        let b = self.critical_ratio;
        if r <= b {
            1.0
        } else if r < self.laminar_ratio {
            let x = (r - b) / (1.0 - b);
            (1.0 - x * x).max(0.0).sqrt()
        } else {
            let x = (self.laminar_ratio - b) / (1.0 - b);
            let psi_lam = (1.0 - x * x).max(0.0).sqrt();
            psi_lam * (1.0 - r).max(0.0) / (1.0 - self.laminar_ratio)
        }
    }

    /// Signed ANR volume flow, m3/s, from absolute pressure `p1` to `p2` (both Pa).
    pub fn flow(&self, p1: f64, p2: f64) -> f64 {
        if p1 >= p2 {
            if p1 <= 0.0 {
                return 0.0;
            }
            self.conductance * p1 * self.psi(p2.max(0.0) / p1)
        } else {
            -self.flow(p2, p1)
        }
    }

    /// Largest slope of the flow with respect to either pressure, m3/(s.Pa): that of the
    /// laminar part near ratio 1.
    pub fn max_slope(&self) -> f64 {
        let b = self.critical_ratio;
        let x = (self.laminar_ratio - b) / (1.0 - b);
        let psi_lam = (1.0 - x * x).max(0.0).sqrt();
        self.conductance * psi_lam / (1.0 - self.laminar_ratio)
    }
}

/// Geometry and flow paths of the two port chambers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChamberConfig {
    /// Volume of each port chamber (manifold, hose, dead volume), m3.
    pub volume: f64,
    /// Motor displacement, m3/rad.
    pub displacement: f64,
    /// Valve to port flow path.
    pub valve: FlowPath,
    /// Port to atmosphere flow path of the exhaust.
    pub exhaust: FlowPath,
    /// Ambient (exhaust) pressure, Pa absolute.
    pub ambient: f64,
}

impl ChamberConfig {
    /// Rate (1/s) of the fastest pressure mode: explicit Euler needs `h * rate <= 1`.
    pub fn stiffness(&self) -> f64 {
        P_ANR * self.valve.max_slope().max(self.exhaust.max_slope()) / self.volume
    }

    /// ANR volume flow the motor carries from the forward to the reverse port, m3/s, at
    /// shaft speed `speed` (rad/s): displacement times speed at the inlet port's pressure.
    pub fn motor_flow(&self, p_fwd: f64, p_rev: f64, speed: f64) -> f64 {
        let inlet = if speed >= 0.0 { p_fwd } else { p_rev };
        (inlet + self.ambient).max(0.0) * self.displacement * speed / P_ANR
    }
}

/// Gauge pressures of the forward and reverse port chambers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Chambers {
    /// Forward port chamber, Pa (gauge).
    pub p_fwd: f64,
    /// Reverse port chamber, Pa (gauge).
    pub p_rev: f64,
}

impl Chambers {
    /// Both chambers at ambient pressure.
    pub fn new() -> Chambers {
        Chambers {
            p_fwd: 0.0,
            p_rev: 0.0,
        }
    }

    /// Pressure difference driving the motor forward, Pa.
    pub fn differential(&self) -> f64 {
        self.p_fwd - self.p_rev
    }

    /// Pressure of the driving (higher) side, Pa (gauge); continuous through reversals.
    pub fn driving(&self) -> f64 {
        self.p_fwd.max(self.p_rev)
    }

    /// Advances `h` s (explicit Euler) with valve pressure `p_valve` (Pa gauge) routed to the
    /// port `feeding` (+1 forward, -1 reverse, `None`: both vent) and shaft speed `speed`
    /// (rad/s); returns the ANR volume flow the motor carried, m3/s.
    pub fn step(
        &mut self,
        cfg: &ChamberConfig,
        p_valve: f64,
        feeding: Option<i8>,
        speed: f64,
        h: f64,
    ) -> f64 {
        let atm = cfg.ambient;
        let pf = self.p_fwd + atm;
        let pr = self.p_rev + atm;
        let pv = p_valve + atm;
        let vent_f = -cfg.exhaust.flow(pf, atm);
        let vent_r = -cfg.exhaust.flow(pr, atm);
        let (in_f, in_r) = match feeding {
            Some(1) => (cfg.valve.flow(pv, pf), vent_r),
            Some(_) => (vent_f, cfg.valve.flow(pv, pr)),
            None => (vent_f, vent_r),
        };
        let motor = cfg.motor_flow(self.p_fwd, self.p_rev, speed);
        let k = P_ANR / cfg.volume * h;
        // Isothermal at the reference temperature: dp/dt = p_ANR / V * (ANR volume inflow).
        self.p_fwd = (self.p_fwd + k * (in_f - motor)).max(-atm);
        self.p_rev = (self.p_rev + k * (in_r + motor)).max(-atm);
        motor
    }
}

impl Default for Chambers {
    fn default() -> Self {
        Chambers::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path() -> FlowPath {
        FlowPath {
            conductance: 4.0e-9,
            critical_ratio: 0.3,
            laminar_ratio: 0.995,
        }
    }

    fn cfg() -> ChamberConfig {
        ChamberConfig {
            volume: 5.0e-5,
            displacement: 5.0e-6,
            valve: path(),
            exhaust: FlowPath {
                conductance: 1.2e-8,
                ..path()
            },
            ambient: 101_325.0,
        }
    }

    #[test]
    fn flow_is_choked_below_critical_ratio_and_zero_at_equal_pressure() {
        let f = path();
        let choked = f.flow(5.0e5, 1.0e5);
        assert!((choked - 4.0e-9 * 5.0e5).abs() < 1e-15);
        assert_eq!(f.flow(5.0e5, 1.5e5), choked);
        assert_eq!(f.flow(3.0e5, 3.0e5), 0.0);
        // Antisymmetric.
        assert_eq!(f.flow(2.0e5, 3.0e5), -f.flow(3.0e5, 2.0e5));
        assert_eq!(f.flow(0.0, 0.0), 0.0);
    }

    #[test]
    fn flow_is_continuous_and_monotone_in_downstream_pressure() {
        let f = path();
        let p1 = 4.0e5;
        let mut last = f.flow(p1, 0.0);
        for i in 1..=4000 {
            let p2 = p1 * f64::from(i) / 4000.0;
            let q = f.flow(p1, p2);
            assert!(q <= last + 1e-18, "not monotone at {p2}");
            assert!((last - q) < 0.02 * f.flow(p1, 0.0), "jump at {p2}");
            last = q;
        }
        assert_eq!(last, 0.0);
        // Linear near ratio 1: half the difference, half the flow.
        let q1 = f.flow(p1, p1 * 0.998);
        let q2 = f.flow(p1, p1 * 0.999);
        assert!((q1 - 2.0 * q2).abs() < 1e-12 * q1.abs().max(1e-30));
        assert!(f.max_slope() * p1 * 0.002 >= q1 * 0.999_999);
    }

    #[test]
    fn fed_chamber_fills_to_valve_pressure_and_vents_to_ambient() {
        let c = cfg();
        assert!(c.stiffness() * 1.0e-3 < 1.0);
        let mut ch = Chambers::new();
        for _ in 0..2000 {
            ch.step(&c, 3.0e5, Some(1), 0.0, 1.0e-3);
            assert!(ch.p_fwd <= 3.0e5 + 1e-6);
        }
        assert!((ch.p_fwd - 3.0e5).abs() < 10.0, "{}", ch.p_fwd);
        assert_eq!(ch.p_rev, 0.0);
        let mut last = ch.p_fwd;
        for _ in 0..2000 {
            ch.step(&c, 3.0e5, None, 0.0, 1.0e-3);
            assert!(ch.p_fwd <= last && ch.p_fwd >= 0.0);
            last = ch.p_fwd;
        }
        assert!(ch.p_fwd < 100.0);
    }

    #[test]
    fn running_motor_draws_pressure_down_and_loads_the_exhaust_side() {
        let c = cfg();
        let mut ch = Chambers::new();
        for _ in 0..3000 {
            ch.step(&c, 3.0e5, Some(1), 0.0, 1.0e-3);
        }
        let still = ch.p_fwd;
        let mut carried = 0.0;
        for _ in 0..3000 {
            carried = ch.step(&c, 3.0e5, Some(1), 60.0, 1.0e-3);
        }
        assert!(ch.p_fwd < still - 0.1e5, "{} vs {}", ch.p_fwd, still);
        assert!(ch.p_rev > 0.0);
        // Steady state: what the motor carries leaves through the exhaust.
        let vent = c.exhaust.flow(ch.p_rev + c.ambient, c.ambient);
        assert!(
            (vent - carried).abs() < 1e-3 * carried,
            "{vent} vs {carried}"
        );
    }
}
