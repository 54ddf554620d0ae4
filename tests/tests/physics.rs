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

/// Holds constant inputs on a fresh AirMotor instance and records `outputs` every 10 ms.
fn hold(
    fmu: &Fmu,
    setup: &[(&str, f64)],
    inputs: Vec<(String, f64)>,
    seconds: f64,
    outputs: &[&str],
) -> fmu_host::Run {
    let inst = fmu.instantiate("hold", None, false).expect("instance");
    for (name, value) in setup {
        assert_eq!(inst.set_real(name, *value), 0, "{name}");
    }
    let input = move |_t: f64| inputs.clone();
    simulate(&inst, 0.0, seconds, 0.01, &input, outputs).expect("run")
}

#[test]
fn negative_commands_mirror_the_map_and_pressure_stays_below_the_supply() {
    let fmu = load("AirMotor");
    let outputs = ["speed", "chamber_pressure", "valve_pressure"];
    let cmd = |c: f64| vec![("valve_command".to_owned(), c)];
    let forward = hold(&fmu, &[], cmd(1100.0), 5.0, &outputs);
    let backward = hold(&fmu, &[], cmd(-1100.0), 5.0, &outputs);
    let (f, b) = (forward.column("speed"), backward.column("speed"));
    assert!(f.last().copied().unwrap_or(0.0) > 500.0);
    assert!(
        f.iter().zip(&b).all(|(x, y)| *x == -*y),
        "negative commands do not mirror the map"
    );
    for (supply, command) in [(4.5, 4095.0), (3.0, 1300.0)] {
        let inputs = vec![
            ("valve_command".to_owned(), command),
            ("supply_pressure".to_owned(), supply),
        ];
        let run = hold(&fmu, &[], inputs, 3.0, &outputs);
        let peak = run
            .column("chamber_pressure")
            .into_iter()
            .chain(run.column("valve_pressure"))
            .fold(f64::MIN, f64::max);
        assert!(
            peak <= supply + 1e-12,
            "pressure {peak} bar above the {supply} bar supply"
        );
        assert!(
            peak > 0.8 * supply,
            "the valve should open fully at {command} counts"
        );
    }
}

#[test]
fn a_step_from_900_to_1200_counts_has_a_time_constant_of_0_15_to_0_4_s() {
    let fmu = load("AirMotor");
    let inst = fmu.instantiate("step", None, false).expect("instance");
    let input = |t: f64| {
        vec![(
            "valve_command".to_owned(),
            if t < 5.0 { 900.0 } else { 1200.0 },
        )]
    };
    let run = simulate(&inst, 0.0, 8.0, 0.001, &input, &["speed"]).expect("run");
    let (time, speed) = (run.column("time"), run.column("speed"));
    let at = |t: f64| speed[time.iter().position(|&x| x >= t - 1e-9).expect("time")];
    let (w0, w1) = (at(5.0), at(8.0));
    let k = (0..time.len())
        .find(|&i| time[i] > 5.0 && speed[i] >= w0 + 0.632 * (w1 - w0))
        .expect("rises");
    let tau = time[k] - 5.0;
    assert!(
        (0.15..=0.4).contains(&tau),
        "time constant {tau} s ({w0} -> {w1} rev/min)"
    );
}

#[test]
fn noise_is_off_by_default_and_reproducible_from_its_seed() {
    let fmu = load("AirMotor");
    let run = |enabled: bool, seed: i32| {
        let inst = fmu.instantiate("noise", None, false).expect("instance");
        assert_eq!(inst.set_booleans(&[fmu.vr("noise_enabled")], &[enabled]), 0);
        assert_eq!(inst.set_integers(&[fmu.vr("noise_seed")], &[seed]), 0);
        let input = |_t: f64| vec![("valve_command".to_owned(), 1000.0)];
        simulate(&inst, 0.0, 2.0, 0.01, &input, &["adc_speed"])
            .expect("run")
            .column("adc_speed")
    };
    let quiet = run(false, 1);
    assert_eq!(
        quiet,
        run(false, 2),
        "the seed must not matter with noise off"
    );
    let noisy = run(true, 7);
    assert_eq!(noisy, run(true, 7), "same seed, same noise");
    assert_ne!(noisy, run(true, 8), "another seed, other noise");
    assert_ne!(noisy, quiet);
}

#[test]
fn region_switches_are_bumpless_and_saturation_does_not_wind_up() {
    let fmu = load("AirMotorServo");
    let inst = fmu.instantiate("servo", None, false).expect("instance");
    let (setpoint, command, speed) = (fmu.vr("setpoint"), fmu.vr("valve_command"), fmu.vr("speed"));
    let region = fmu.vr("region");
    assert_eq!(inst.initialize(0.0), 0);
    let schedule = |t: f64| match t {
        t if t < 4.0 => 200.0,
        t if t < 8.0 => 450.0,
        t if t < 12.0 => 620.0,
        t if t < 16.0 => 200.0,
        t if t < 21.0 => 900.0, // beyond the top speed: the valve saturates
        _ => 450.0,
    };
    let (mut last_region, mut last_command) = (0, 0.0);
    let mut switches = 0;
    let (mut saturated_speed, mut recovery_low, mut late_error) = (0.0, f64::MAX, 0.0f64);
    for k in 0..2600 {
        let t = k as f64 * 0.01;
        assert_eq!(inst.set_reals(&[setpoint], &[schedule(t)]), 0);
        assert_eq!(inst.do_step(t, 0.01), 0);
        let r = inst.get_integers(&[region]).expect("region")[0];
        let v = inst.get_reals(&[command, speed]).expect("outputs");
        if k > 0 && r != last_region {
            switches += 1;
            assert!(
                (v[0] - last_command).abs() <= 50.0,
                "t = {t}: command jumps {last_command} -> {} at a region switch",
                v[0]
            );
        }
        if (20.99..21.0).contains(&t) {
            saturated_speed = v[1];
        }
        if t >= 21.0 {
            recovery_low = recovery_low.min(v[1]);
        }
        if t >= 24.0 {
            late_error = late_error.max((v[1] - 450.0).abs() / 450.0);
        }
        (last_region, last_command) = (r, v[0]);
    }
    assert!(switches >= 4, "only {switches} region switches");
    assert!(
        saturated_speed > 600.0,
        "the set-point 900 should saturate the valve ({saturated_speed})"
    );
    let overshoot = (450.0 - recovery_low) / (saturated_speed - 450.0) * 100.0;
    assert!(
        overshoot < 15.0,
        "recovery overshoot after saturation {overshoot:.1} %"
    );
    assert!(
        late_error <= 0.02,
        "not settled 3 s after saturation: {:.1} % off",
        late_error * 100.0
    );
}

#[test]
fn load_torque_is_signed_positive_against_forward_rotation() {
    let fmu = load("AirMotor");
    let speed = |command: f64, load: f64| {
        let inputs = vec![
            ("valve_command".to_owned(), command),
            ("load_torque".to_owned(), load),
        ];
        let run = hold(&fmu, &[], inputs, 4.0, &["speed"]);
        run.rows.last().expect("rows")[1]
    };
    let free = speed(1000.0, 0.0);
    assert!(
        speed(1000.0, 0.2) < free - 30.0,
        "an opposing load slows it"
    );
    assert!(
        speed(1000.0, -0.2) > free + 10.0,
        "an assisting load speeds it up"
    );
    // No air: stiction holds a small load of either sign; a larger one turns the shaft
    // the way it pushes (negative load: forward).
    assert_eq!(speed(0.0, 0.3), 0.0);
    assert_eq!(speed(0.0, -0.3), 0.0);
    assert!(speed(0.0, -1.0) > 50.0);
    assert!(speed(0.0, 1.0) < -50.0);
}
