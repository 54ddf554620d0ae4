//! Scenario files end to end: the shipped scenarios run, and wrong files are refused with
//! the file, line, column and key before anything runs.

use airmotor_runner::import::Log;
use airmotor_runner::run::{RunError, run_scenario};
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace")
        .to_path_buf()
}

/// Runs `file` into a fresh folder; the folder lives as long as the returned guard.
fn run(file: &Path) -> Result<(airmotor_runner::run::Finished, tempfile::TempDir), RunError> {
    let out = tempfile::tempdir().expect("dir");
    run_scenario(file, &out.path().join("out"), Arc::new(Log::new(false))).map(|f| (f, out))
}

#[test]
fn every_shipped_scenario_runs() {
    let mut ran = 0;
    for entry in std::fs::read_dir(root().join("scenarios")).expect("scenarios") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let (finished, _dir) = run(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(finished.summary.outcome.rows > 100, "{}", path.display());
            assert!(finished.summary.outcome.terminated_by.is_none());
            ran += 1;
        }
    }
    assert!(ran >= 6, "only {ran} scenarios");
}

#[test]
fn the_two_fmu_loop_settles_like_the_single_closed_loop_fmu() {
    let (two, _a) = run(&root().join("scenarios/closed_loop.toml")).expect("two FMUs");
    let (one, _b) = run(&root().join("scenarios/closed_loop_servo.toml")).expect("one FMU");
    let speed = |f: &airmotor_runner::run::Finished, name: &str, t: f64| {
        let c = f
            .summary
            .columns
            .iter()
            .position(|n| n == name)
            .expect("column")
            + 1;
        f.rows()
            .expect("rows")
            .into_iter()
            .find(|r| r[0] >= t - 1e-9)
            .expect("row")[c]
    };
    for (t, target) in [(3.9, 200.0), (7.9, 450.0), (11.9, 620.0)] {
        let (a, b) = (speed(&two, "plant.speed", t), speed(&one, "servo.speed", t));
        assert!((a - target).abs() < 0.05 * target, "two FMUs at {t}: {a}");
        assert!((b - target).abs() < 0.05 * target, "one FMU at {t}: {b}");
    }
    assert_eq!(two.summary.order, ["controller", "plant"]);
}

#[test]
fn runs_are_bit_identical() {
    let file = root().join("scenarios/prbs_low.toml");
    let ((a, _a), (b, _b)) = (run(&file).expect("a"), run(&file).expect("b"));
    assert_eq!(a.rows().expect("a rows"), b.rows().expect("b rows"));
}

/// Writes a scenario next to the shipped ones (so FMU paths resolve) and returns its error.
fn error_of(name: &str, text: &str) -> String {
    let dir = tempfile::Builder::new()
        .prefix("scenario-")
        .tempdir_in(root().join("scenarios"))
        .expect("dir");
    let file = dir.path().join(format!("{name}.toml"));
    std::fs::write(&file, text).expect("write");
    match run(&file) {
        Ok(_) => panic!("{name} was accepted"),
        Err(e) => e.to_string(),
    }
}

const PLANT: &str = "[experiment]\nstop = 1.0\nstep = 0.01\n\n[[unit]]\nname = \"plant\"\nfmu = \"../../target/fmu/fmi3/AirMotor.fmu\"\n";

#[test]
fn wrong_scenarios_are_refused_with_position_and_suggestion() {
    let e = error_of(
        "typo",
        &format!("{PLANT}\n[record]\nvariables = [\"plant.sped\"]\n"),
    );
    assert!(
        e.contains("typo.toml:10:") && e.contains("did you mean `speed`?"),
        "{e}"
    );
    let e = error_of(
        "output",
        &format!(
            "{PLANT}\n[[stimulus]]\ninput = \"plant.speed\"\nkind = \"constant\"\nvalue = 1.0\n"
        ),
    );
    assert!(e.contains("is not an input"), "{e}");
    let e = error_of("syntax", &format!("{PLANT}\n[record\n"));
    assert!(e.contains("syntax.toml:9:"), "{e}");
    let e = error_of(
        "key",
        &format!(
            "{PLANT}\n[[stimulus]]\ninput = \"plant.valve_command\"\nkind = \"prbs\"\nlevels = [1.0, 2.0]\nregister = 40\nclock = 1\nseed = 1\n"
        ),
    );
    assert!(e.contains("register"), "{e}");
    let two = "[experiment]\nstop = 1.0\nstep = 0.01\n\n[[unit]]\nname = \"a\"\nfmu = \"../../target/fmu/fmi3/AirMotor.fmu\"\n\n[[unit]]\nname = \"b\"\nfmu = \"../../target/fmu/fmi3/SpeedController.fmu\"\n";
    let e = error_of(
        "inputs",
        &format!("connections = [\"b.setpoint -> a.valve_command\"]\n{two}"),
    );
    assert!(e.contains("is not an output"), "{e}");
    let e = error_of(
        "types",
        &format!("connections = [\"b.region -> a.valve_command\"]\n{two}"),
    );
    assert!(e.contains("types differ"), "{e}");
    let e = error_of(
        "param",
        &format!("{PLANT}parameters = {{ inertia = \"heavy\" }}\n"),
    );
    assert!(e.contains("inertia") && e.contains("Float64"), "{e}");
}

#[test]
fn a_failed_criterion_exits_with_status_1_and_shows_its_value() {
    let dir = tempfile::Builder::new()
        .prefix("scenario-")
        .tempdir_in(root().join("scenarios"))
        .expect("dir");
    let file = dir.path().join("criteria.toml");
    let text = format!(
        "{PLANT}\n[[stimulus]]\ninput = \"plant.valve_command\"\nkind = \"constant\"\nvalue = 1000.0\n\n[[criteria]]\nname = \"impossible\"\nsignal = \"plant.speed\"\nmetric = \"steady_state_error\"\ntarget = 2000.0\nop = \"<=\"\nbound = 1.0\n\n[[criteria]]\ncheck = \"outcome.rows == 101\"\n"
    );
    std::fs::write(&file, text).expect("write");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_airmotor"))
        .args([
            "run",
            file.to_str().expect("path"),
            "--out",
            dir.path().join("out").to_str().expect("path"),
        ])
        .output()
        .expect("airmotor");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("FAIL: impossible (measured"), "{stderr}");
    assert!(stderr.contains("pass: outcome.rows == 101"), "{stderr}");
    let summary = std::fs::read_to_string(dir.path().join("out/summary.json")).expect("summary");
    assert!(summary.contains("\"passed\": false"));
    // An error (not a failed criterion) is status 2 with one line.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_airmotor"))
        .args(["run", "no-such-file.toml"])
        .output()
        .expect("airmotor");
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
}

#[test]
fn the_study_scenario_identifies_and_its_criteria_hold() {
    let (finished, _dir) = run(&root().join("scenarios/study_linear.toml")).expect("study");
    let s = &finished.summary;
    assert_eq!(s.identify.len(), 6);
    assert!(s.passed, "{:?}", s.criteria);
    let low = &s.identify["low_armax"];
    let medium = &s.identify["medium_armax"];
    assert!(low.test.mpo.fit_percent < medium.test.mpo.fit_percent - 10.0);
    assert_eq!(low.parameters.len(), 5);
    assert!(
        s.identify["low_rls"]
            .rls
            .as_ref()
            .is_some_and(|r| r.trajectory.len() > 400)
    );
}

#[test]
fn the_nonlinear_study_beats_the_linear_models_reproducibly() {
    let file = root().join("scenarios/study_nonlinear.toml");
    let (a, b) = (
        tempfile::tempdir().expect("a"),
        tempfile::tempdir().expect("b"),
    );
    let first = run_scenario(&file, a.path(), Arc::new(Log::new(false))).expect("first");
    run_scenario(&file, b.path(), Arc::new(Log::new(false))).expect("second");
    let s = &first.summary;
    assert!(s.passed, "{:?}", s.criteria);
    assert_eq!(s.criteria.len(), 9);
    let kinds: std::collections::BTreeSet<&str> =
        s.identify.values().map(|m| m.kind.as_str()).collect();
    for kind in [
        "arx", "armax", "rls", "rbf", "grnn", "mlp", "anfis", "rrbf", "poly",
    ] {
        assert!(kinds.contains(kind), "{kind} missing: {kinds:?}");
    }
    for m in s.identify.values() {
        assert_eq!(m.correlation.len(), 5, "{}: all five tests", m.name);
        assert!(
            m.test.mpo.mse.is_finite(),
            "{}: free run stays finite",
            m.name
        );
    }
    // Bit for bit: the same scenario and seeds give the same models and the same summary.
    let read = |d: &tempfile::TempDir, f: &str| std::fs::read(d.path().join(f)).expect(f);
    assert_eq!(read(&a, "summary.json"), read(&b, "summary.json"));
    assert_eq!(read(&a, "results.csv"), read(&b, "results.csv"));
    let table = String::from_utf8(read(&a, "comparison.md")).expect("utf8");
    assert!(table.contains("| low_rrbf | rrbf |") && table.contains("| low_armax | armax |"));
}

#[test]
fn the_anti_windup_example_overshoots_less_with_either_scheme() {
    let (finished, _a) = run(&root().join("scenarios/pi_antiwindup.toml")).expect("anti-windup");
    let s = &finished.summary;
    assert!(s.passed, "{:?}", s.criteria);
    let m = |id: &str| s.metrics[id].as_f64().expect("number");
    assert!(m("plain_overshoot") > 50.0, "{:?}", s.metrics);
    for id in ["conditional_overshoot", "backcalc_overshoot"] {
        assert!(m(id) < 10.0, "{id}: {:?}", s.metrics);
    }
    // The runs are bit-identical from run to run.
    let (again, _b) = run(&root().join("scenarios/pi_antiwindup.toml")).expect("again");
    assert_eq!(
        finished.rows().expect("rows"),
        again.rows().expect("rows again")
    );
}
