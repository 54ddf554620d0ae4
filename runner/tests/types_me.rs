//! The importer on the C test FMUs that cover every FMI 3 type, arrays sized by structural
//! parameters, and model exchange (state, time and step events, terminate) in both FMI
//! versions; model-exchange results against their known solutions.

use airmotor_runner::import::{Fmu, Interface, Log, Logging};
use airmotor_runner::me::SolverOptions;
use airmotor_runner::simulate::{SimulateOptions, Simulated, simulate};
use airmotor_runner::solver::SolverKind;
use fmu_host::fixtures;
use std::path::Path;
use std::sync::Arc;

/// The header and the rows as text cells (array columns keep their spaces).
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("results");
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(|s| s.trim_matches('"').to_owned())
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter().map(|r| r[i].parse().expect("number")).collect()
}

fn run(name: &str, options: SimulateOptions) -> (Simulated, Vec<String>, Vec<Vec<String>>) {
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("out.csv");
    let options = SimulateOptions {
        output_file: Some(out.clone()),
        ..options
    };
    let log = Arc::new(Log::new(false));
    let done = simulate(&fixtures::c_fmu(name), &options, log.clone())
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(
        log.records()
            .iter()
            .all(|r| r.status < airmotor_runner::import::Status::Error),
        "{name}: errors logged: {:?}",
        log.records()
    );
    let (header, rows) = csv(&out);
    (done, header, rows)
}

#[test]
fn every_c_test_fmu_opens_through_each_interface_it_has() {
    for name in fixtures::c_fmu_names() {
        let path = fixtures::c_fmu(name);
        let fmu = Fmu::open(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        let d = &fmu.description;
        if d.model_exchange.is_some() {
            Fmu::open_with(&path, Interface::Me).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        if d.co_simulation.is_none() {
            let refused = Fmu::open_with(&path, Interface::Cs).err().expect("no CS");
            assert!(
                refused.to_string().contains("no CoSimulation interface"),
                "{refused}"
            );
        }
    }
}

#[test]
fn feedthrough_passes_every_fmi3_type_from_an_input_file() {
    let dir = tempfile::tempdir().expect("dir");
    let input = dir.path().join("in.csv");
    std::fs::write(
        &input,
        "time,Float32_continuous_input,Float64_continuous_input,Float64_discrete_input,Int8_input,\
UInt8_input,Int16_input,UInt16_input,Int32_input,UInt32_input,Int64_input,UInt64_input,\
Boolean_input,String_input,Binary_input,Enumeration_input,Float64_array_input\n\
0,0.5,1,2,-128,255,-32768,65535,-2147483648,4294967295,-9007199254740992,9007199254740992,true,\"a, b\",00ff,1,1 2 3\n\
1,1.5,3,4,127,0,32767,0,2147483647,0,9007199254740992,0,false,xyz,deadbeef,2,4 5 6\n",
    )
    .expect("input");
    let (done, header, rows) = run(
        "Feedthrough",
        SimulateOptions {
            input_file: Some(input),
            start_values: vec!["Float64_fixed_parameter=7".into()],
            ..Default::default()
        },
    );
    assert_eq!(done.rows, 21);
    // Every numeric output is recorded; the array is one column.
    assert!(
        header.contains(&"Float64_array_output".to_owned()),
        "{header:?}"
    );
    assert!(!header.contains(&"String_output".to_owned()));
    let at = |row: usize, name: &str| {
        let i = header.iter().position(|h| h == name).expect(name);
        rows[row][i].clone()
    };
    // The row at t = 0.6 shows the inputs set at t = 0.5 (the step's start, as FMPy records
    // co-simulation): continuous inputs interpolated, discrete held.
    assert_eq!(at(6, "Float32_continuous_output"), "1");
    assert_eq!(at(6, "Float64_continuous_output"), "2");
    assert_eq!(at(6, "Float64_discrete_output"), "2");
    assert_eq!(at(6, "Int8_output"), "-128");
    assert_eq!(at(6, "UInt32_output"), "4294967295");
    assert_eq!(at(6, "Int64_output"), "-9007199254740992");
    assert_eq!(at(6, "Boolean_output"), "1");
    assert_eq!(at(6, "Enumeration_output"), "1");
    assert_eq!(at(6, "Float64_array_output"), "2.5 3.5 4.5");
    assert_eq!(at(6, "Float64_fixed_output"), "7");
    assert_eq!(at(20, "Int16_output"), "32767");
    assert_eq!(at(20, "Enumeration_output"), "2");
    assert_eq!(at(20, "Float64_array_output"), "4 5 6");

    // Strings and binaries arrive as written (read back through the instance).
    let fmu = Fmu::open(&fixtures::c_fmu("Feedthrough")).expect("open");
    let mut unit =
        airmotor_runner::unit::FmuUnit::new(&fmu, "ft", Arc::new(Log::new(false)), &Logging::Off)
            .expect("unit");
    use airmotor_runner::unit::Unit;
    let find = |u: &airmotor_runner::unit::FmuUnit, n: &str| {
        u.ports().iter().position(|p| p.name == n).expect(n)
    };
    let (s_in, s_out, b_in, b_out) = (
        find(&unit, "String_input"),
        find(&unit, "String_output"),
        find(&unit, "Binary_input"),
        find(&unit, "Binary_output"),
    );
    unit.enter_initialization(0.0, None, &[]).expect("init");
    unit.set_texts(&[s_in, b_in], &["a, b", "00ff7f"])
        .expect("texts");
    assert_eq!(
        unit.get_texts(&[s_out, b_out]).expect("texts"),
        ["a, b", "00ff7f"]
    );
}

#[test]
fn bad_values_name_the_variable_and_the_type() {
    let dir = tempfile::tempdir().expect("dir");
    let input = dir.path().join("in.csv");
    std::fs::write(&input, "time,UInt8_input\n0,256\n").expect("input");
    let error = simulate(
        &fixtures::c_fmu("Feedthrough"),
        &SimulateOptions {
            input_file: Some(input.clone()),
            output_file: Some(dir.path().join("o.csv")),
            ..Default::default()
        },
        Arc::new(Log::new(false)),
    )
    .expect_err("out of range");
    let text = error.to_string();
    assert!(text.contains("line 2") && text.contains("UInt8"), "{text}");
    std::fs::write(&input, "time,Float64_array_input\n0,1 2\n").expect("input");
    let error = simulate(
        &fixtures::c_fmu("Feedthrough"),
        &SimulateOptions {
            input_file: Some(input),
            output_file: Some(dir.path().join("o.csv")),
            ..Default::default()
        },
        Arc::new(Log::new(false)),
    )
    .expect_err("two of three");
    assert!(error.to_string().contains("3 elements"), "{error}");
}

#[test]
fn structural_parameters_size_the_arrays() {
    let dir = tempfile::tempdir().expect("dir");
    let input = dir.path().join("in.csv");
    std::fs::write(&input, "time,u\n0,1 2 3\n").expect("input");
    let (_, header, rows) = run(
        "Matrix",
        SimulateOptions {
            input_file: Some(input),
            ..Default::default()
        },
    );
    assert_eq!(header, ["time", "y"]);
    // A = [1 2 3; 4 5 6], u = (1, 2, 3)
    assert_eq!(rows[0][1], "14 32");
    let input = dir.path().join("in2.csv");
    std::fs::write(&input, "time,u[2]\n0,1\n").expect("input");
    let (_, header, rows) = run(
        "Matrix",
        SimulateOptions {
            input_file: Some(input),
            start_values: vec!["m=3".into(), "n=2".into(), "A=1 0 0 1 2 2".into()],
            ..Default::default()
        },
    );
    assert_eq!(header, ["time", "y"]);
    // A = [1 0; 0 1; 2 2], u = (0, 1)
    assert_eq!(rows[3][1], "0 1 2");
}

#[test]
fn ranges_are_checked_before_the_run_for_every_type_and_each_array_element() {
    let dir = tempfile::tempdir().expect("dir");
    let refused = |path: &Path, options: SimulateOptions| {
        let out = dir.path().join("o.csv");
        let e = simulate(
            path,
            &SimulateOptions {
                output_file: Some(out.clone()),
                ..options
            },
            Arc::new(Log::new(false)),
        )
        .expect_err("refused")
        .to_string();
        assert!(!out.exists(), "nothing written: {e}");
        e
    };
    // simulate: an array element past the array's max, a structural parameter past its max,
    // an Int8 start value beyond its type.
    let matrix = fixtures::c_fmu("Matrix");
    let start = |values: &[&str]| SimulateOptions {
        start_values: values.iter().map(|v| (*v).to_owned()).collect(),
        ..Default::default()
    };
    let e = refused(&matrix, start(&["A=1 2 3 4 500 6"]));
    assert!(
        e.contains("--start-value A=1 2 3 4 500 6: 500 is above the max 100 declared for `A[2,2]`"),
        "{e}"
    );
    let e = refused(&matrix, start(&["m=9"]));
    assert!(
        e.contains("--start-value m=9: 9 is above the max 8 declared for `m`"),
        "{e}"
    );
    let e = refused(&fixtures::c_fmu("Feedthrough"), start(&["Int8_input=128"]));
    assert!(
        e.contains("128 is not an Int8 value (a whole number from -128 to 127)"),
        "{e}"
    );
    // A scenario: the same checks with the file's position, and a stimulus of an Int16 input
    // that leaves its type's range during the run is refused before it starts.
    let scenario = |matrix_keys: &str, rest: &str| {
        let file = dir.path().join("s.toml");
        std::fs::write(
            &file,
            format!(
                "[experiment]\nstop = 1.0\nstep = 0.25\n\n[[unit]]\nname = \"m\"\nfmu = \"{}\"\n{matrix_keys}\n\n[[unit]]\nname = \"ft\"\nfmu = \"{}\"\n{rest}",
                matrix.display(),
                fixtures::c_fmu("Feedthrough").display()
            ),
        )
        .expect("scenario");
        let out = dir.path().join("out");
        let e = match airmotor_runner::run::run_scenario(&file, &out, Arc::new(Log::new(false))) {
            Ok(_) => panic!("{matrix_keys} {rest}: not refused"),
            Err(e) => format!("{e:#}"),
        };
        assert!(!out.exists(), "nothing written: {e}");
        assert!(e.contains("s.toml:"), "the file is named: {e}");
        e
    };
    let e = scenario("start = { A = [1.0, 2.0, 3.0, 4.0, 500.0, 6.0] }", "");
    assert!(
        e.contains("m.A[2,2]: 500 is above the max 100 declared for `A[2,2]`"),
        "{e}"
    );
    let e = scenario("parameters = { m = 9 }", "");
    assert!(
        e.contains(":8:20: m.m: 9 is above the max 8 declared for `m`"),
        "{e}"
    );
    let e = scenario(
        "",
        "\n[[stimulus]]\ninput = \"ft.Int16_input\"\nkind = \"ramp\"\nsegments = [[0.0, 0.0], [1.0, 40000.0]]\n",
    );
    assert!(
        e.contains(
            "[[stimulus]] for ft.Int16_input: at t = 1 s: 40000 is not an Int16 value (a whole number from -32768 to 32767)"
        ),
        "{e}"
    );
}

fn me(solver: SolverKind, rtol: Option<f64>, max_step: Option<f64>) -> SimulateOptions {
    SimulateOptions {
        interface: Interface::Me,
        solver: SolverOptions {
            solver,
            relative_tolerance: rtol,
            max_step,
        },
        ..Default::default()
    }
}

/// The bouncing ball's height after the bounces, from the closed form.
fn ball_height(t: f64) -> f64 {
    let (g, e) = (9.81, 0.7);
    let mut t0 = 0.0;
    let (mut h0, mut v0) = (1.0f64, 0.0f64);
    loop {
        // Time to the ground from (h0, v0): h0 + v0 s - g s^2 / 2 = 0.
        let s = (v0 + (v0 * v0 + 2.0 * g * h0).sqrt()) / g;
        if t <= t0 + s {
            let s = t - t0;
            return h0 + v0 * s - 0.5 * g * s * s;
        }
        let v_impact = v0 - g * s;
        t0 += s;
        h0 = 0.0;
        v0 = -e * v_impact;
        if v0 < 0.1 {
            return 0.0;
        }
    }
}

#[test]
fn model_exchange_bouncing_ball_locates_its_state_events() {
    for name in ["fmi2/BouncingBall", "fmi3/BouncingBall"] {
        let (done, header, rows) = run(name, me(SolverKind::Dopri5, Some(1e-8), None));
        let me = done.me.expect("model exchange");
        assert!(me.state_events >= 8, "{name}: {me:?}");
        let t = column(&header, &rows, "time");
        let h = column(&header, &rows, "h");
        let worst = t
            .iter()
            .zip(&h)
            .map(|(&t, &h)| (h - ball_height(t)).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-5, "{name}: |h - closed form| up to {worst}");
        assert!(
            h.iter().all(|&h| h >= -1e-9),
            "{name}: the ball went through the floor"
        );
    }
}

#[test]
fn model_exchange_solvers_agree_on_van_der_pol_and_dahlquist() {
    let x0 = |options| {
        let (_, header, rows) = run("fmi3/VanDerPol", options);
        column(&header, &rows, "x0")
    };
    let dopri = x0(me(SolverKind::Dopri5, Some(1e-9), None));
    let bdf = x0(me(SolverKind::Bdf2, Some(1e-7), None));
    let euler = x0(me(SolverKind::Euler, None, Some(1e-4)));
    let gap = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    assert!(gap(&dopri, &bdf) < 1e-3, "BDF2: {}", gap(&dopri, &bdf));
    assert!(
        gap(&dopri, &euler) < 5e-3,
        "Euler h = 1e-4: {}",
        gap(&dopri, &euler)
    );
    // FMI 2 and FMI 3 builds of the same model integrate identically.
    let (_, header, rows) = run("fmi2/VanDerPol", me(SolverKind::Dopri5, Some(1e-9), None));
    assert_eq!(column(&header, &rows, "x0"), dopri);

    for name in ["fmi2/Dahlquist", "fmi3/Dahlquist"] {
        let (_, header, rows) = run(name, me(SolverKind::Dopri5, Some(1e-10), None));
        let t = column(&header, &rows, "time");
        let x = column(&header, &rows, "x");
        for (t, x) in t.iter().zip(&x) {
            assert!((x - (-t).exp()).abs() < 1e-8, "{name}: x({t}) = {x}");
        }
        // Co-simulation: the FMU's own Euler with step 0.1, exactly (1 - 0.1)^n.
        let (_, header, rows) = run(name, SimulateOptions::default());
        let x = column(&header, &rows, "x");
        assert!((x[10] - 0.9f64.powi(10)).abs() < 1e-12, "{name}: {}", x[10]);
    }
}

#[test]
fn model_exchange_time_events_step_events_and_terminate() {
    for name in ["fmi2/Stair", "fmi3/Stair"] {
        for start in [vec![], vec!["step_events=true".to_owned()]] {
            let (done, header, rows) = run(
                name,
                SimulateOptions {
                    start_values: start.clone(),
                    ..me(SolverKind::Dopri5, None, None)
                },
            );
            let t = column(&header, &rows, "time");
            let c = column(&header, &rows, "counter");
            for (t, c) in t.iter().zip(&c) {
                // Recorded after the event at each whole second.
                assert_eq!(*c, 1.0 + (t + 1e-9).floor(), "{name} {start:?}: t = {t}");
            }
            let me = done.me.expect("me");
            if start.is_empty() {
                assert_eq!((me.time_events, me.step_events), (10, 0), "{me:?}");
            } else {
                assert_eq!(me.time_events, 0, "{me:?}");
                assert!(me.step_events >= 9, "{me:?}");
            }
        }
        let (done, _, rows) = run(
            name,
            SimulateOptions {
                start_values: vec!["stop_count=4".into()],
                ..me(SolverKind::Euler, None, None)
            },
        );
        assert!(
            done.terminated_by
                .as_deref()
                .is_some_and(|t| t.contains("t = 3")),
            "{:?}",
            done.terminated_by
        );
        assert_eq!(
            rows.last().expect("rows")[0],
            "3",
            "the terminal row is recorded"
        );
    }
}

/// A copy of a C test FMU with its modelDescription.xml edited and extra entries.
fn variant(
    dir: &Path,
    name: &str,
    edit: impl Fn(&str) -> String,
    extra: &[(&str, &[u8])],
) -> std::path::PathBuf {
    let file = std::fs::File::open(fixtures::c_fmu(name)).expect("fmu");
    let mut zip = zip::ZipArchive::new(file).expect("zip");
    let mut entries: Vec<(String, Vec<u8>)> = Vec::new();
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).expect("entry");
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut entry, &mut bytes).expect("read");
        let entry_name = entry.name().expect("name").into_owned();
        if entry_name == "modelDescription.xml" {
            bytes = edit(std::str::from_utf8(&bytes).expect("utf8")).into_bytes();
        }
        entries.push((entry_name, bytes));
    }
    let model = name.rsplit('/').next().expect("name");
    let path = dir.join(format!("{model}.fmu"));
    let mut all: Vec<(&str, &[u8])> = entries
        .iter()
        .map(|(n, b)| (n.as_str(), b.as_slice()))
        .collect();
    all.extend_from_slice(extra);
    fixtures::write_zip(&path, &all);
    path
}

/// `airmotor simulate ARGS`: exit code, stderr, and how long it took.
fn cli(args: &[&str]) -> (i32, String, std::time::Duration) {
    let started = std::time::Instant::now();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_airmotor"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        started.elapsed(),
    )
}

#[test]
fn what_is_not_supported_is_refused_at_once_with_what_is_missing() {
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("o.csv");
    let out = out.to_str().expect("utf8");
    let cases: Vec<(std::path::PathBuf, Vec<&str>, &str)> = vec![
        (
            fixtures::c_fmu("fmi3/BouncingBall"),
            vec!["--interface", "cs"],
            "no CoSimulation interface, only ModelExchange",
        ),
        (
            variant(
                dir.path(),
                "Integrator",
                |x| x.replace("<CoSimulation", "<ScheduledExecution"),
                &[],
            ),
            vec![],
            "only ScheduledExecution",
        ),
        (
            variant(
                dir.path(),
                "fmi3/VanDerPol",
                |x| x.to_owned(),
                &[(
                    "extra/org.fmi-standard.fmi-ls-dae/fmi-ls-manifest.xml",
                    b"<fmiLayeredStandardManifest/>",
                )],
            ),
            vec![],
            "needs a DAE solver",
        ),
    ];
    for (path, extra, needle) in cases {
        let mut args = vec![
            "simulate",
            path.to_str().expect("utf8"),
            "--output-file",
            out,
        ];
        args.extend(extra);
        let (code, stderr, took) = cli(&args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{args:?}: `{stderr}` lacks `{needle}`"
        );
        assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
        assert!(took.as_secs_f64() < 1.0, "{args:?} took {took:?}");
    }
    // A missing symbol names the archive and the entry, never the folder it was unpacked to.
    let path = fixtures::malformed(fixtures::Malformed::MissingSymbol);
    let (code, stderr, _) = cli(&[
        "simulate",
        path.to_str().expect("utf8"),
        "--output-file",
        out,
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains(
            "Counter.fmu: binaries/linux64/Counter.so does not export fmi2GetStringStatus"
        ),
        "{stderr}"
    );
    assert!(!stderr.contains("airmotor-fmu-"), "{stderr}");
}

#[test]
fn a_model_exchange_unit_connects_to_co_simulation_units_in_a_scenario() {
    // Dahlquist by model exchange feeds the Feedthrough's array input element-wise; the
    // Feedthrough passes it on.
    let dir = tempfile::tempdir().expect("dir");
    let me_fmu = fixtures::c_fmu("fmi3/Dahlquist");
    let cs_fmu = fixtures::c_fmu("Feedthrough");
    std::fs::write(
        dir.path().join("mixed.toml"),
        format!(
            r#"description = "model exchange feeding co-simulation"

[experiment]
stop = 2.0
step = 0.1
solver = "dopri5"
relative_tolerance = 1e-9

[[unit]]
name = "ode"
fmu = "{}"
interface = "me"

[[unit]]
name = "ft"
fmu = "{}"
start = {{ Float64_array_input = [5.0, 6.0, 7.0] }}

[[connection]]
from = "ode.x"
to = "ft.Float64_array_input[2]"

[record]
variables = ["ode.x", "ft.Float64_array_output[1]", "ft.Float64_array_output[2]"]
"#,
            me_fmu.display(),
            cs_fmu.display()
        ),
    )
    .expect("scenario");
    let out = dir.path().join("out");
    let finished = airmotor_runner::run::run_scenario(
        &dir.path().join("mixed.toml"),
        &out,
        Arc::new(Log::new(false)),
    )
    .unwrap_or_else(|e| panic!("{e:#}"));
    assert_eq!(finished.summary.outcome.rows, 21);
    let (header, rows) = csv(&out.join(&finished.summary.results));
    let x = column(&header, &rows, "ode.x");
    let passed = column(&header, &rows, "ft.Float64_array_output[2]");
    let held = column(&header, &rows, "ft.Float64_array_output[1]");
    for k in 0..x.len() {
        let t = 0.1 * k as f64;
        assert!((x[k] - (-t).exp()).abs() < 1e-7, "x({t}) = {}", x[k]);
        assert_eq!(held[k], 5.0, "the other elements keep their start values");
        if k > 0 {
            // Gauss-Seidel: the ODE steps first, the Feedthrough gets x at the step's end... or
            // its start, by the order; either way one of the two.
            assert!(passed[k] == x[k] || passed[k] == x[k - 1], "k = {k}");
        }
    }
}

#[test]
fn the_resource_folder_reaches_the_fmu_in_both_versions() {
    for name in ["fmi2/Resource", "fmi3/Resource"] {
        let (_, header, rows) = run(name, SimulateOptions::default());
        assert_eq!(
            column(&header, &rows, "y")[0],
            2026.0,
            "{name}: read resources/y.txt"
        );
    }
}
