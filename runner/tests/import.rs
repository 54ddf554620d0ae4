//! The importer against our own FMUs (FMI 2 and 3), the independent C test FMUs, and every
//! kind of malformed FMU, each refused with a message that says what is wrong.

use airmotor_runner::import::{Fmu, Log, Status};
use airmotor_runner::simulate::{SimulateOptions, simulate};
use fmu_host::fixtures::{self, Malformed};
use fmu_host::{Version, packaged};
use std::path::Path;
use std::sync::Arc;

fn open(path: &Path) -> Fmu {
    Fmu::open(path).unwrap_or_else(|e| panic!("{e}"))
}

fn refusal(path: &Path) -> String {
    match Fmu::open(path) {
        Ok(fmu) => {
            // Some faults show only when instantiating.
            match fmu.instantiate("x", Arc::new(Log::new(false)), false) {
                Ok(_) => panic!("{} was accepted", path.display()),
                Err(e) => e.to_string(),
            }
        }
        Err(e) => e.to_string(),
    }
}

fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("results");
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(|s| s.trim_matches('"').to_owned())
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
        .collect();
    (header, rows)
}

#[test]
fn our_fmus_import_and_simulate_identically_in_both_versions() {
    let dir = tempfile::tempdir().expect("dir");
    for model in ["AirMotor", "SpeedController", "AirMotorServo"] {
        let mut results = Vec::new();
        for version in [Version::Fmi2, Version::Fmi3] {
            let path = packaged(model, version);
            let fmu = open(&path);
            assert_eq!(fmu.model_identifier(), model);
            let out = dir.path().join(format!("{model}-{}.csv", version.folder()));
            let options = SimulateOptions {
                output_file: Some(out.clone()),
                stop_time: Some(2.0),
                ..Default::default()
            };
            let done = simulate(&path, &options, Arc::new(Log::new(false)))
                .unwrap_or_else(|e| panic!("{model}: {e}"));
            assert_eq!(done.rows, 201);
            results.push(csv(&out));
        }
        assert_eq!(results[0], results[1], "{model}: FMI 2 and FMI 3 differ");
    }
}

#[test]
fn the_c_counter_covers_integers_booleans_strings_discard_and_terminate() {
    let path = fixtures::c_fmu("Counter");
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("counter.csv");
    let log = Arc::new(Log::new(false));
    let options = SimulateOptions {
        output_file: Some(out.clone()),
        stop_time: Some(2.0),
        step_size: Some(0.05),
        start_values: vec!["terminate_at=0.5".into(), "label=abc".into()],
        output_variables: vec!["counter".into(), "flag".into(), "x".into()],
        ..Default::default()
    };
    let done = simulate(&path, &options, log).expect("run");
    assert!(
        done.terminated_by.is_some(),
        "the FMU asked to terminate at 0.5"
    );
    let (header, rows) = csv(&out);
    assert_eq!(header, ["time", "counter", "flag", "x"]);
    let last = rows.last().expect("rows");
    assert!(
        (last[0] - 0.5).abs() < 1e-9,
        "the terminal row is recorded at 0.5: {last:?}"
    );
    assert_eq!(last[1], 5.0, "five increments of 0.1 s");
    // Strings are copied as read.
    let fmu = open(&path);
    let mut inst = fmu
        .instantiate("s", Arc::new(Log::new(false)), false)
        .expect("instance");
    inst.set_string(&[fixtures::counter::LABEL], &["lbl"])
        .expect("set");
    inst.setup_experiment(0.0, None, None).expect("setup");
    inst.enter_initialization_mode().expect("enter");
    inst.exit_initialization_mode().expect("exit");
    inst.do_step(0.0, 0.25).expect("step");
    assert_eq!(
        inst.get_string(&[fixtures::counter::ECHO]).expect("echo"),
        ["lbl:2"]
    );
}

#[test]
fn a_discard_without_terminate_ends_the_run_with_an_error_and_keeps_the_rows() {
    let path = fixtures::c_fmu("Counter");
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("discard.csv");
    let options = SimulateOptions {
        output_file: Some(out.clone()),
        stop_time: Some(1.0),
        step_size: Some(0.1),
        start_values: vec!["discard_at=0.35".into()],
        ..Default::default()
    };
    std::fs::write(&out, "previous good results").expect("write");
    let error = simulate(&path, &options, Arc::new(Log::new(false))).expect_err("discard");
    let text = error.to_string();
    assert!(text.contains("discarded the step at t = 0.35"), "{text}");
    let partial = dir.path().join("discard.failed.csv");
    assert!(
        text.contains(&format!(
            "rows recorded before the failure are in {}",
            partial.display()
        )) && text.contains("keeps its previous results"),
        "{text}"
    );
    assert_eq!(
        std::fs::read_to_string(&out).expect("out"),
        "previous good results",
        "a failed run never replaces the previous results"
    );
    let rows = std::fs::read_to_string(&partial).expect("partial");
    assert_eq!(
        rows.lines().count(),
        1 + 5,
        "header, the rows at 0, 0.1, 0.2, 0.3 and the last time reached, 0.35"
    );
    // A later successful run replaces the results and removes the stale partial file.
    let options = SimulateOptions {
        start_values: vec![],
        ..options
    };
    simulate(&path, &options, Arc::new(Log::new(false))).expect("run");
    assert!(!partial.exists());
    assert_ne!(
        std::fs::read_to_string(&out).expect("out"),
        "previous good results"
    );
}

#[test]
fn the_c_integrator_covers_fmi3_terminate_errors_and_warnings() {
    let path = fixtures::c_fmu("Integrator");
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("int.csv");
    let run = |values: Vec<String>| {
        let log = Arc::new(Log::new(false));
        let options = SimulateOptions {
            output_file: Some(out.clone()),
            stop_time: Some(1.0),
            step_size: Some(0.1),
            start_values: values,
            ..Default::default()
        };
        (simulate(&path, &options, log.clone()), log)
    };
    let (done, _) = run(vec!["stop_at=0.3".into()]);
    let done = done.expect("run");
    assert!(
        done.terminated_by
            .as_deref()
            .is_some_and(|t| t.contains("0.3")),
        "{:?}",
        done.terminated_by
    );
    let (header, rows) = csv(&out);
    let y = header.iter().position(|h| h == "y").expect("y");
    assert!((rows.last().expect("rows")[y] - 0.3).abs() < 1e-9);
    let (failed, _) = run(vec!["fail_at=0.45".into()]);
    let message = failed.expect_err("fails").to_string();
    assert!(
        message.contains("fmi3DoStep returned Error") && message.contains("0.45"),
        "{message}"
    );
    let (warned, log) = run(vec!["warn=true".into()]);
    warned.expect("warnings do not stop the run");
    assert!(
        log.records().iter().any(|r| r.status == Status::Warning),
        "warnings are logged"
    );
}

#[test]
fn malformed_fmus_are_refused_with_a_reason() {
    let expect = [
        (Malformed::BadXml, "modelDescription.xml: line"),
        (Malformed::SchemaOrder, "DefaultExperiment"),
        (Malformed::DuplicateName, "duplicate variable name"),
        (Malformed::MissingStart, "start"),
        (
            Malformed::MissingSymbol,
            "does not export fmi2GetStringStatus",
        ),
        (
            Malformed::WrongPlatformFolder,
            "expected binaries/linux64/Counter.so",
        ),
        (Malformed::GuidMismatch, "fmi2Instantiate"),
        (Malformed::PathTraversal, "absolute path or `..`"),
        (Malformed::AbsolutePath, "absolute path or `..`"),
        (Malformed::Symlink, "symbolic link"),
        (Malformed::OversizedEntry, "more than the limit"),
        (Malformed::NoBinary, "no binaries folder"),
    ];
    for (kind, needle) in expect {
        let message = refusal(&fixtures::malformed(kind));
        assert!(
            message.contains(needle),
            "{kind:?}: `{message}` lacks `{needle}`"
        );
    }
}

#[test]
fn info_lists_capabilities_and_variables() {
    let fmu = open(&packaged("AirMotor", Version::Fmi3));
    let text = airmotor_runner::simulate::describe(&fmu);
    assert!(text.contains("FMI 3.0 co-simulation"));
    assert!(text.contains("get/set state: yes"));
    assert!(text.contains("valve_command") && text.contains("rev/min"));
}

/// The Allocator FMU with these start values: its `zeros` output at the end, and every
/// message the run logged (the instance is freed before `simulate` returns).
fn allocator_run(values: &[&str]) -> (f64, Vec<airmotor_runner::import::LogRecord>) {
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("alloc.csv");
    let log = Arc::new(Log::new(false));
    let options = SimulateOptions {
        output_file: Some(out.clone()),
        start_values: values.iter().map(|v| (*v).to_owned()).collect(),
        output_variables: vec!["zeros".into()],
        ..Default::default()
    };
    simulate(&fixtures::c_fmu("Allocator"), &options, log.clone()).expect("the run succeeds");
    let (_, rows) = csv(&out);
    (rows.last().expect("rows")[1], log.records())
}

#[test]
fn fmi2_memory_callbacks_are_calloc_and_free_and_count_what_is_left() {
    // The FMU calls allocateMemory unchecked: a NULL callback would crash the runner here.
    let (zeros, log) = allocator_run(&[]);
    assert_eq!(zeros, 0.0, "allocateMemory has calloc semantics");
    assert!(log.is_empty(), "nothing to report: {log:?}");

    let (_, log) = allocator_run(&["blocks=5", "size=10", "leak=2"]);
    let leaks: Vec<_> = log.iter().filter(|r| r.category == "memory").collect();
    assert_eq!(leaks.len(), 1, "{log:?}");
    assert_eq!(leaks[0].status, Status::Warning);
    assert!(
        leaks[0]
            .message
            .contains("2 allocation(s) of 160 bytes from allocateMemory unfreed"),
        "{}",
        leaks[0].message
    );

    let (_, log) = allocator_run(&["double_free=true"]);
    let reports: Vec<_> = log.iter().filter(|r| r.category == "memory").collect();
    assert_eq!(reports.len(), 1, "{log:?}");
    assert_eq!(reports[0].status, Status::Error);
    assert!(
        reports[0].message.contains("freed twice") && reports[0].message.contains("ignored"),
        "{}",
        reports[0].message
    );
}
