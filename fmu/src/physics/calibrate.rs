//! Steady-state maps of the plant and the calibration of the valve table: the valve pressure
//! that holds a given forward speed (inverting the torque and flow balance), its inverse, and
//! the table that puts the speed-versus-command curve through chosen points.

use super::plant::PlantParams;
use super::valve::TABLE_LEN;
use super::{BAR, RPM_PER_RAD_S};

/// Speeds (rev/min) the default valve table is calibrated to, at the play operator's output
/// (the command minus half the play width when ramping up), one per table point.
pub const DEFAULT_TARGETS: [(f64, f64); TABLE_LEN] = [
    (745.0, 95.0),
    (780.0, 210.0),
    (830.0, 315.0),
    (885.0, 382.5),
    (995.0, 465.0),
    (1095.0, 540.0),
    (1295.0, 680.0),
    (1500.0, 712.0),
];

/// Smallest `x` in `[lo, hi]` with `f(x) >= 0` for an increasing `f`, by bisection.
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) >= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// Grows `hi` by doubling until `f(hi) >= 0`; `None` if that never happens.
fn bracket(lo: f64, f: &impl Fn(f64) -> f64) -> Option<f64> {
    let mut hi = lo.abs().max(1.0e3) * 2.0;
    for _ in 0..80 {
        if f(hi) >= 0.0 {
            return Some(hi);
        }
        hi *= 2.0;
    }
    None
}

/// Steady-state gauge pressures (valve, forward port, reverse port), Pa, that hold the rotor at
/// `speed_rpm` (>= 0, forward) against `load` (N.m, positive against forward rotation, as in
/// [`super::rotor`]); `None` if the exhaust or valve cannot pass the flow, or if the load
/// alone turns the rotor faster than that (the air would have to brake it).
pub fn steady_pressures(p: &PlantParams, speed_rpm: f64, load: f64) -> Option<(f64, f64, f64)> {
    let cfg = p.chamber_config();
    let rotor = p.rotor_config();
    let w = speed_rpm.max(0.0) / RPM_PER_RAD_S;
    let friction = if w > 0.0 {
        rotor.friction(w)
    } else {
        rotor.coulomb
    };
    let torque = friction + load;
    if torque < 0.0 {
        return None;
    }
    let dp = torque / cfg.displacement;
    let atm = cfg.ambient;
    // Exhaust side: what the motor carries must leave through the exhaust.
    let exhaust_gap = |pr: f64| cfg.exhaust.flow(pr + atm, atm) - cfg.motor_flow(pr + dp, pr, w);
    let pr = if w > 0.0 {
        let hi = bracket(0.0, &exhaust_gap)?;
        bisect(0.0, hi, exhaust_gap)
    } else {
        0.0
    };
    let pf = pr + dp;
    let q = cfg.motor_flow(pf, pr, w);
    // Feed side: the valve must deliver it.
    let valve_gap = |pv: f64| cfg.valve.flow(pv + atm, pf + atm) - q;
    let pv = if q > 0.0 {
        let hi = bracket(pf, &valve_gap)?;
        bisect(pf, hi, valve_gap)
    } else {
        pf
    };
    Some((pv, pf, pr))
}

/// Steady-state valve pressure, bar (gauge), that holds `speed_rpm` forward against `load`.
pub fn valve_pressure_for_speed(p: &PlantParams, speed_rpm: f64, load: f64) -> Option<f64> {
    steady_pressures(p, speed_rpm, load).map(|(pv, _, _)| pv / BAR)
}

/// Steady forward speed, rev/min, of a turning rotor at valve pressure `valve_bar` (gauge)
/// against `load`; 0 where the pressure cannot overcome Coulomb friction.
pub fn speed_for_valve_pressure(p: &PlantParams, valve_bar: f64, load: f64) -> f64 {
    let need = |rpm: f64| match valve_pressure_for_speed(p, rpm, load) {
        Some(pv) => pv - valve_bar,
        None => 1.0,
    };
    if need(0.0) >= 0.0 {
        return 0.0;
    }
    let mut hi = 100.0;
    while need(hi) < 0.0 && hi < 1.0e6 {
        hi *= 2.0;
    }
    bisect(0.0, hi, need)
}

/// The valve table pressures (bar) that put the steady forward speed through `targets`
/// (play-operator output in counts, speed in rev/min) with no load; an error if a target
/// cannot be reached or the result is not monotone.
pub fn calibrate_valve_table(
    p: &PlantParams,
    targets: &[(f64, f64); TABLE_LEN],
) -> Result<[f64; TABLE_LEN], String> {
    let mut ps = [0.0; TABLE_LEN];
    for (i, &(x, speed)) in targets.iter().enumerate() {
        ps[i] = valve_pressure_for_speed(p, speed, 0.0)
            .ok_or_else(|| format!("target {speed} rev/min at {x} counts cannot be reached"))?;
        if i > 0 && (x <= targets[i - 1].0 || ps[i] < ps[i - 1]) {
            return Err(format!(
                "target {i} ({x} counts, {speed} rev/min) is not monotone"
            ));
        }
    }
    Ok(ps)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standstill_needs_coulomb_pressure_and_no_flow() {
        let p = PlantParams::default();
        let (pv, pf, pr) = steady_pressures(&p, 0.0, 0.0).expect("reachable");
        assert_eq!(pr, 0.0);
        assert_eq!(pv, pf);
        assert!((pf * p.displacement - p.coulomb_torque).abs() < 1e-12);
    }

    #[test]
    fn speed_and_pressure_maps_are_inverse_and_increasing() {
        let p = PlantParams::default();
        let mut last = 0.0;
        for rpm in [50.0, 200.0, 390.0, 540.0, 680.0, 720.0] {
            let pv = valve_pressure_for_speed(&p, rpm, 0.0).expect("reachable");
            assert!(pv > last);
            last = pv;
            let back = speed_for_valve_pressure(&p, pv, 0.0);
            assert!((back - rpm).abs() < 1e-6, "{rpm} -> {pv} bar -> {back}");
        }
        assert!(
            last < 4.5,
            "top speed needs {last} bar, more than the supply"
        );
        // A load needs more pressure for the same speed.
        let loaded = valve_pressure_for_speed(&p, 390.0, 0.2).expect("reachable");
        assert!(loaded > valve_pressure_for_speed(&p, 390.0, 0.0).unwrap_or(f64::INFINITY));
        // An assisting load (negative) needs less; one that alone turns the rotor faster
        // than asked cannot be held by forward pressure.
        let assisted = valve_pressure_for_speed(&p, 390.0, -0.2).expect("reachable");
        assert!(assisted < valve_pressure_for_speed(&p, 390.0, 0.0).unwrap_or(0.0));
        assert_eq!(valve_pressure_for_speed(&p, 50.0, -5.0), None);
        assert_eq!(speed_for_valve_pressure(&p, 0.1, 0.0), 0.0);
    }

    #[test]
    fn default_table_is_the_calibration_of_the_default_targets() {
        let p = PlantParams::default();
        let ps = calibrate_valve_table(&p, &DEFAULT_TARGETS).expect("calibrates");
        let xs: Vec<f64> = DEFAULT_TARGETS.iter().map(|t| t.0).collect();
        assert_eq!(xs, p.valve_xs().to_vec());
        for (i, (a, b)) in ps.iter().zip(p.valve_ps()).enumerate() {
            assert!(
                (a - b).abs() < 1.0e-3,
                "valve_p{}: calibrated {a:.5}, default {b:.5}",
                i + 1
            );
        }
    }

    #[test]
    fn unreachable_targets_are_reported() {
        let mut targets = DEFAULT_TARGETS;
        targets[7].1 = 1.0e5;
        assert!(calibrate_valve_table(&PlantParams::default(), &targets).is_err());
    }
}
