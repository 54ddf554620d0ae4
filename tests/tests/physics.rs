//! The rig's behaviour checked through the packaged FMUs (the Rust models have the same
//! checks beside their code): the steady-state map, stiction, hysteresis, and the closed loop.
//! Needs `cargo xtask fmu` first (the README's test command runs it).

use fmu_host::{Fmu, Version, packaged, simulate};

fn load(model: &str) -> Fmu {
    Fmu::load(&packaged(model, Version::Fmi3)).unwrap_or_else(|e| panic!("{e}"))
}

/// Speeds along a slow ramp of the valve command from `from` to `to` counts, after holding
/// `from` for long enough to settle.
fn ramp(fmu: &Fmu, from: f64, to: f64, rate: f64) -> Vec<(f64, f64)> {
    const HOLD: f64 = 5.0;
    let inst = fmu.instantiate("ramp", None, false).expect("instance");
    let duration = (to - from).abs() / rate;
    let command = move |t: f64| from + (to - from) * ((t - HOLD).max(0.0) / duration).min(1.0);
    let input = move |t: f64| vec![("valve_command".to_owned(), command(t))];
    let run = simulate(&inst, 0.0, HOLD + duration, 0.05, &input, &["speed"]).expect("ramp");
    run.rows
        .iter()
        .filter(|r| r[0] >= HOLD)
        .map(|r| (command(r[0]), r[1]))
        .collect()
}

/// The speed on a ramp where the command passes `counts`.
fn speed_at(curve: &[(f64, f64)], counts: f64) -> f64 {
    curve
        .iter()
        .min_by(|a, b| (a.0 - counts).abs().total_cmp(&(b.0 - counts).abs()))
        .map(|p| p.1)
        .expect("non-empty curve")
}

#[test]
fn slow_ramps_reproduce_the_steady_state_map_stiction_and_hysteresis() {
    let fmu = load("AirMotor");
    let up = ramp(&fmu, 600.0, 1350.0, 2.0);
    let down = ramp(&fmu, 1350.0, 600.0, 2.0);
    for (counts, expected, tolerance) in [
        (900.0, 390.0, 15.0),
        (1100.0, 540.0, 15.0),
        (1300.0, 680.0, 20.0),
    ] {
        let speed = speed_at(&up, counts);
        assert!(
            (speed - expected).abs() <= tolerance,
            "{counts} counts: {speed} rev/min, expected {expected} +- {tolerance}"
        );
    }
    assert_eq!(speed_at(&up, 700.0), 0.0, "stuck in the dead band");
    let start = up.iter().find(|p| p.1 > 0.0).expect("starts").0;
    let stop = down.iter().find(|p| p.1 == 0.0).expect("stops").0;
    assert!(start > stop, "starts at {start} counts, stops at {stop}");
    let gap = |c: f64| speed_at(&down, c) - speed_at(&up, c);
    let low = (760..900)
        .step_by(5)
        .map(|c| gap(f64::from(c)))
        .fold(f64::MIN, f64::max);
    assert!(low >= 15.0, "low-region hysteresis only {low} rev/min");
    for c in (900..=1300).step_by(10) {
        assert!(
            gap(f64::from(c)) <= 10.0,
            "hysteresis {} rev/min at {c} counts",
            gap(f64::from(c))
        );
    }
}

#[test]
fn the_closed_loop_settles_at_each_region_set_point() {
    let fmu = load("AirMotorServo");
    let inst = fmu.instantiate("servo", None, false).expect("instance");
    let setpoint = |t: f64| {
        if t < 4.0 {
            200.0
        } else if t < 8.0 {
            450.0
        } else {
            620.0
        }
    };
    let input = move |t: f64| vec![("setpoint".to_owned(), setpoint(t))];
    let run = simulate(&inst, 0.0, 12.0, 0.01, &input, &["speed", "valve_command"]).expect("run");
    for (target, start, band) in [(200.0, 0.0, 0.05), (450.0, 4.0, 0.02), (620.0, 8.0, 0.02)] {
        let window: Vec<_> = run
            .rows
            .iter()
            .filter(|r| r[0] > start && r[0] <= start + 4.0)
            .collect();
        let settled = window
            .iter()
            .filter(|r| r[0] >= start + 3.0)
            .all(|r| (r[1] - target).abs() <= band * target);
        assert!(settled, "set-point {target}: not within {band} after 3 s");
        let peak = window.iter().map(|r| r[1]).fold(f64::MIN, f64::max);
        let previous = if start == 0.0 {
            0.0
        } else {
            run.rows.iter().find(|r| r[0] >= start).expect("row")[1]
        };
        let overshoot = (peak - target) / (target - previous) * 100.0;
        assert!(
            overshoot < 15.0,
            "set-point {target}: overshoot {overshoot:.1} %"
        );
    }
}
