//! `airmotor design` end to end: saved models (written here as the JSON `identify
//! --save-models` writes) and a targets file in, a SpeedController parameter file and a
//! report out; the file runs in a scenario; every bad input is one line on stderr naming the
//! file at fault, with exit status 2.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace")
        .to_path_buf()
}

fn airmotor(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_airmotor"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("runs")
}

/// A saved linear model: `A y = q^-nk B u + C e`, raw units.
fn model_json(kind: &str, a: &[f64], b: &[f64], c: &[f64], nk: usize) -> String {
    serde_json::json!({
        "kind": kind,
        "orders": {"na": a.len(), "nb": b.len(), "nc": c.len(), "nf": 0, "nk": nk},
        "a": a, "b": b, "c": c, "f": [],
        "covariance": null,
        "noise_variance": 0.0,
        "input_scaling": {"offset": 0.0, "scale": 1.0},
        "output_scaling": {"offset": 0.0, "scale": 1.0},
        "convention": "A(q) y(t) = B(q)/F(q) u(t-nk) + C(q) e(t)"
    })
    .to_string()
}

/// The models the controller's default coefficients were designed from (10 ms samples).
const MEDIUM: ([f64; 2], [f64; 2]) = ([-1.774_097, 0.778_096_4], [-7.859_140e-4, 4.149_995e-3]);
const HIGH: ([f64; 2], [f64; 2]) = ([-1.886_524, 0.890_801_4], [-2.557_386e-4, 2.926_874e-3]);

/// A folder with the two models and a targets file asking for the default design.
fn setup() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("dir");
    let write =
        |name: &str, text: &str| std::fs::write(dir.path().join(name), text).expect("write");
    write(
        "medium.json",
        &model_json("arx", &MEDIUM.0, &MEDIUM.1, &[], 1),
    );
    write("high.json", &model_json("arx", &HIGH.0, &HIGH.1, &[], 1));
    write(
        "targets.toml",
        "sample_period = 0.01\n\n[medium]\nmodel = \"medium.json\"\nnatural_frequency = 4.0\n\
         damping = 0.9\nauxiliary = [0.8, 0.8]\n\n[high]\nmodel = \"high.json\"\n\
         natural_frequency = 4.0\ndamping = 0.9\nauxiliary = [0.9, 0.9]\n",
    );
    dir
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The values of a parameter file, by name.
fn values(path: &Path) -> toml::Table {
    let text = std::fs::read_to_string(path).expect("parameter file");
    let table: toml::Table = toml::from_str(&text).expect("TOML");
    assert_eq!(table["model"].as_str(), Some("SpeedController"));
    table["parameters"]
        .as_table()
        .expect("[parameters]")
        .clone()
}

#[test]
fn the_default_design_reproduces_the_controllers_defaults_and_runs_in_a_scenario() {
    let dir = setup();
    let out = airmotor(
        &[
            "design",
            "--targets",
            "targets.toml",
            "--out",
            "designed.toml",
            "--report",
            "report.json",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("medium region") && text.contains("modulus margin"),
        "{text}"
    );
    let v = values(&dir.path().join("designed.toml"));
    // Every parameter of the model, and the RST coefficients equal to the defaults.
    let defaults = airmotor_fmu::control::controller::ControllerParams::default();
    for (name, want) in [
        ("medium_r1", defaults.medium_r[0]),
        ("medium_s0", defaults.medium_s[0]),
        ("medium_s2", defaults.medium_s[2]),
        ("high_r1", defaults.high_r[0]),
        ("high_s1", defaults.high_s[1]),
    ] {
        let got = v[name].as_float().expect("float");
        assert!(
            (got - want).abs() < 1e-9 * want.abs(),
            "{name}: {got} vs {want}"
        );
    }
    assert_eq!(v["medium_nr"].as_integer(), Some(1));
    assert_eq!(v["medium_t_from_s"].as_bool(), Some(true));
    // The report states the closed loop and the margins.
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("report.json")).expect("report"),
    )
    .expect("JSON");
    let r = &report["design"]["medium"]["robustness"];
    assert_eq!(r["stable"], serde_json::json!(true));
    assert!(r["modulus_margin"].as_f64().expect("number") > 0.3);
    assert_eq!(
        report["design"]["medium"]["neighbours"][0]["region"],
        "high"
    );

    // The file runs: the closed loop of two FMUs and the servo FMU with the prefix.
    let scenario = format!(
        "[experiment]\nstop = 8.0\nstep = 0.01\n\n[[unit]]\nname = \"controller\"\n\
         fmu = \"{fmu}/fmi3/SpeedController.fmu\"\nparameters_file = \"designed.toml\"\n\n\
         [[unit]]\nname = \"plant\"\nfmu = \"{fmu}/fmi3/AirMotor.fmu\"\n\n\
         [[unit]]\nname = \"servo\"\nfmu = \"{fmu}/fmi2/AirMotorServo.fmu\"\n\
         parameters_file = \"designed.toml\"\nparameters_prefix = \"controller.\"\n\n\
         [[connection]]\nfrom = \"controller.valve_command\"\nto = \"plant.valve_command\"\n\n\
         [[connection]]\nfrom = \"plant.adc_speed\"\nto = \"controller.measured_adc\"\n\n\
         [[stimulus]]\ninput = \"controller.setpoint\"\nkind = \"staircase\"\nlevels = [450.0, 620.0]\n\
         duration = 4.0\n\n[[stimulus]]\ninput = \"servo.setpoint\"\nkind = \"staircase\"\n\
         levels = [450.0, 620.0]\nduration = 4.0\n\n[record]\nvariables = [\"plant.speed\", \"servo.speed\"]\n\n\
         [[criteria]]\nsignal = \"plant.speed\"\nmetric = \"steady_state_error\"\ntarget = 620.0\n\
         from = 4.0\nop = \"<=\"\nbound = 6.2\n\n[[criteria]]\nsignal = \"servo.speed\"\n\
         metric = \"steady_state_error\"\ntarget = 620.0\nfrom = 4.0\nop = \"<=\"\nbound = 6.2\n",
        fmu = root().join("target/fmu").display()
    );
    std::fs::write(dir.path().join("loop.toml"), scenario).expect("write");
    let out = airmotor(&["run", "loop.toml", "--out", "out"], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn a_higher_order_model_with_delay_and_observer_runs_in_the_fmu() {
    let dir = setup();
    let write =
        |name: &str, text: &str| std::fs::write(dir.path().join(name), text).expect("write");
    // Third order, two samples of delay, an ARMAX C: R' of degree 3, S of degree 3, T of
    // degree 3 (dominant mode with the observer).
    write(
        "third.json",
        &model_json(
            "armax",
            &[-2.2, 1.6, -0.38],
            &[0.01, 0.02, -0.004],
            &[-0.5],
            2,
        ),
    );
    write(
        "t3.toml",
        "sample_period = 0.01\nmodel_output = \"rpm\"\n\n[medium]\nmodel = \"third.json\"\n\
         natural_frequency = 3.0\ndamping = 0.8\nauxiliary = [0.6]\nt = \"dominant\"\nobserver = true\n",
    );
    let out = airmotor(
        &["design", "--targets", "t3.toml", "--out", "d3.toml"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let v = values(&dir.path().join("d3.toml"));
    assert_eq!(v["medium_nr"].as_integer(), Some(3));
    assert_eq!(v["medium_ns"].as_integer(), Some(3));
    assert_eq!(v["medium_t_from_s"].as_bool(), Some(false));
    assert_eq!(v["medium_nt"].as_integer(), Some(2));
    // The controller FMU takes the set.
    let out = airmotor(
        &[
            "simulate",
            &root()
                .join("target/fmu/fmi2/SpeedController.fmu")
                .display()
                .to_string(),
            "--parameters-file",
            "d3.toml",
            "--stop-time",
            "1",
            "--output-file",
            "sim.csv",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
}

/// Runs `airmotor design` on a targets file and returns its stderr; the run must fail with
/// status 2 and one line.
fn refused(dir: &Path, targets: &str) -> String {
    std::fs::write(dir.join("bad.toml"), targets).expect("write");
    let out = airmotor(
        &["design", "--targets", "bad.toml", "--out", "never.toml"],
        dir,
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        !dir.join("never.toml").exists(),
        "a parameter file was written"
    );
    let e = stderr(&out);
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    e
}

#[test]
fn bad_input_is_refused_naming_the_file_and_what_would_be_right() {
    let dir = setup();
    let d = dir.path();
    let write = |name: &str, text: &str| std::fs::write(d.join(name), text).expect("write");
    let medium = |model: &str, extra: &str| {
        format!(
            "sample_period = 0.01\n[medium]\nmodel = \"{model}\"\nnatural_frequency = 4.0\n\
             damping = 0.9\n{extra}\n"
        )
    };
    // A and B with a common root: A = (1 - 0.9 q^-1), B = 0.1 (1 - 0.9 q^-1).
    write(
        "common.json",
        &model_json("arx", &[-0.9], &[0.1, -0.09], &[], 1),
    );
    let e = refused(d, &medium("common.json", ""));
    assert!(
        e.contains("common.json") && e.contains("share the root z = 0.900000"),
        "{e}"
    );
    // Zero static gain: B(1) = 0 shares the integrator's root.
    write(
        "nogain.json",
        &model_json("arx", &[-0.5], &[0.1, -0.1], &[], 1),
    );
    let e = refused(d, &medium("nogain.json", ""));
    assert!(e.contains("z = 1.000000"), "{e}");
    // Target poles outside the unit circle.
    let e = refused(d, &medium("medium.json", "auxiliary = [1.2]"));
    assert!(
        e.contains("medium.json") && e.contains("outside the unit circle"),
        "{e}"
    );
    let e = refused(
        d,
        "sample_period = 0.01\n[medium]\nmodel = \"medium.json\"\nnatural_frequency = 4.0\ndamping = -0.2\n",
    );
    assert!(e.contains("damping = -0.2"), "{e}");
    // A delay the structure cannot hold, and no delay at all.
    write(
        "late.json",
        &model_json("arx", &[-0.9], &[0.1, 0.05, 0.02], &[], 8),
    );
    let e = refused(d, &medium("late.json", ""));
    assert!(
        e.contains("late.json") && e.contains("nk = 8") && e.contains("up to degree 8"),
        "{e}"
    );
    write("direct.json", &model_json("arx", &[-0.9], &[0.1], &[], 0));
    let e = refused(d, &medium("direct.json", ""));
    assert!(e.contains("direct.json") && e.contains("nk >= 1"), "{e}");
    // A model that is not linear.
    write(
        "narx.json",
        &serde_json::json!({"kind": "rbf", "lags": {"ny": 1, "nu": 1, "nk": 1, "ne": 0}})
            .to_string(),
    );
    let e = refused(d, &medium("narx.json", ""));
    assert!(e.contains("narx.json"), "{e}");
    // Not a model at all, and a targets file with a typo.
    write("junk.json", "{\"kind\": \"arx\"}");
    let e = refused(d, &medium("junk.json", ""));
    assert!(
        e.contains("junk.json") && e.contains("not a model saved by"),
        "{e}"
    );
    let e = refused(
        d,
        "sample_period = 0.01\n[medium]\nmodle = \"medium.json\"\n",
    );
    assert!(e.contains("bad.toml:3:") && e.contains("modle"), "{e}");
}

#[test]
fn a_nonlinear_model_is_refused_where_a_linear_one_is_needed() {
    // A real NARX model: `identify` on generated data, saved as it writes them.
    let dir = tempfile::tempdir().expect("dir");
    let d = dir.path();
    let mut csv = String::from("\"u\",\"y\"\n");
    let (mut y, mut state) = (0.0f64, 1u64);
    for k in 0..400 {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        let u = if k % 7 < 3 { 1.0 } else { 2.0 } + (state >> 40) as f64 / (1u64 << 24) as f64;
        csv.push_str(&format!("{u},{y}\n"));
        y = 0.5 * y + 0.3 * u * u;
    }
    std::fs::write(d.join("data.csv"), csv).expect("write");
    let out = airmotor(
        &[
            "identify",
            "data.csv",
            "--input",
            "u",
            "--output",
            "y",
            "--model",
            "poly:ny=1,nu=1,degree=2,terms=4,name=narx",
            "--save-models",
            "models",
        ],
        d,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let e = refused(
        d,
        "sample_period = 0.01\n[high]\nmodel = \"models/narx.json\"\nnatural_frequency = 4.0\ndamping = 0.9\n",
    );
    assert!(
        e.contains("models/narx.json")
            && e.contains("nonlinear NARX")
            && e.contains("needs a linear model"),
        "{e}"
    );
    // The same model gives the low region's static map at steady state: y = 0.6 u^2.
    std::fs::write(
        d.join("ff.toml"),
        "sample_period = 0.01\nmodel_output = \"rpm\"\n[feed_forward]\nnarx = \"models/narx.json\"\n\
         commands = [0.0, 3.0, 0.25]\npoints = 6\nmoving_speed = 0.01\n",
    )
    .expect("write");
    let out = airmotor(
        &["design", "--targets", "ff.toml", "--out", "ff_out.toml"],
        d,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let v = values(&d.join("ff_out.toml"));
    assert_eq!(v["ff_points"].as_integer(), Some(6));
    let speeds: Vec<f64> = (1..=6)
        .map(|i| v[&format!("ff_speed{i}")].as_float().expect("f"))
        .collect();
    let counts: Vec<f64> = (1..=6)
        .map(|i| v[&format!("ff_count{i}")].as_float().expect("f"))
        .collect();
    assert!(speeds.windows(2).all(|w| w[1] > w[0]), "{speeds:?}");
    for (s, c) in speeds.iter().zip(&counts).skip(1) {
        assert!(
            (0.6 * c * c - s).abs() < 0.02 * s.max(1.0),
            "{s} rev/min at {c}"
        );
    }
}

#[test]
fn a_parameter_file_for_another_fmu_is_refused_by_the_scenario() {
    let dir = setup();
    let d = dir.path();
    let out = airmotor(
        &[
            "design",
            "--targets",
            "targets.toml",
            "--out",
            "designed.toml",
        ],
        d,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let scenario = format!(
        "[experiment]\nstop = 1.0\nstep = 0.01\n\n[[unit]]\nname = \"plant\"\n\
         fmu = \"{}\"\nparameters_file = \"designed.toml\"\n",
        root().join("target/fmu/fmi3/AirMotor.fmu").display()
    );
    std::fs::write(d.join("wrong.toml"), scenario).expect("write");
    let out = airmotor(&["run", "wrong.toml", "--out", "out"], d);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(
        e.contains("designed.toml")
            && e.contains("a parameter set for `SpeedController`")
            && e.contains("unit `plant` is a `AirMotor`")
            && e.contains("wrong.toml:8"),
        "{e}"
    );
    // With a prefix, names that are not there are named.
    let scenario = std::fs::read_to_string(d.join("wrong.toml")).expect("read")
        + "parameters_prefix = \"controller.\"\n";
    std::fs::write(d.join("wrong.toml"), scenario).expect("write");
    let out = airmotor(&["run", "wrong.toml", "--out", "out"], d);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(
        e.contains("unit `plant` has no variable `controller."),
        "{e}"
    );
}
