//! The runner a user can trust, through the `airmotor` binary: an output folder changes as
//! one (a failed run leaves the previous results and puts its own rows in `<out>.failed`),
//! Ctrl-C and SIGTERM leave nothing behind (model exchange as co-simulation), bad values are
//! refused before anything runs, too-big runs ask for `--force`, `--log` shows the FMUs' events, and a panic is one line
//! and status 2.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn fmu(model: &str) -> String {
    fmu_host::packaged(model, fmu_host::Version::Fmi3)
        .display()
        .to_string()
}

/// A plant driven by a constant valve command, with `extra` appended.
fn plant(stop: f64, step: f64, extra: &str) -> String {
    format!(
        "[experiment]\nstop = {stop}\nstep = {step}\n\n[[unit]]\nname = \"plant\"\nfmu = \"{}\"\n{extra}",
        fmu("AirMotor")
    )
}

/// One C test FMU as unit `name` for 1 s at a 0.1 s step, with `extra` appended (keys of
/// the unit first).
fn c_unit(fmu: &str, name: &str, extra: &str) -> String {
    format!(
        "[experiment]\nstop = 1.0\nstep = 0.1\n\n[[unit]]\nname = \"{name}\"\nfmu = \"{}\"\n{extra}",
        fmu_host::fixtures::c_fmu(fmu).display()
    )
}

const DRIVE: &str =
    "\n[[stimulus]]\ninput = \"plant.valve_command\"\nkind = \"constant\"\nvalue = 1000.0\n";

/// A scratch folder with its own temporary folder (so unpacked FMUs can be counted).
struct Scratch {
    dir: tempfile::TempDir,
}

impl Scratch {
    fn new() -> Scratch {
        let dir = tempfile::tempdir().expect("dir");
        std::fs::create_dir(dir.path().join("tmp")).expect("tmp");
        Scratch { dir }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.path(name);
        std::fs::write(&path, text).expect("write");
        path
    }

    fn command(&self, args: &[&str]) -> Command {
        let mut c = Command::new(env!("CARGO_BIN_EXE_airmotor"));
        c.args(args)
            .env("TMPDIR", self.path("tmp"))
            .current_dir(self.dir.path());
        c
    }

    fn airmotor(&self, args: &[&str]) -> Output {
        self.command(args).output().expect("airmotor")
    }

    /// Starts `airmotor ARGS`, waits until a path starting with `prefix` (relative to the
    /// scratch folder, `{pid}` replaced by the child's) exists, sends `signal`, and returns
    /// the output and how long the child took to exit after the signal.
    fn interrupt(&self, args: &[&str], prefix: &str, signal: i32) -> (Output, Duration) {
        let child = self
            .command(args)
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn");
        let prefix = self.path(&prefix.replace("{pid}", &child.id().to_string()));
        stop_when_started(child, &prefix, signal)
    }

    /// `out` holds `before`, nothing else starting with `out` is beside it (no staging,
    /// swap or failed folder), and no unpacked FMU stays in the temporary folder.
    fn assert_untouched(&self, before: &[(String, Vec<u8>)]) {
        assert_eq!(snapshot(&self.path("out")), before);
        let beside: Vec<String> = self
            .names()
            .into_iter()
            .filter(|n| n.starts_with("out"))
            .collect();
        assert_eq!(beside, ["out"]);
        assert!(
            names(&self.path("tmp")).is_empty(),
            "no unpacked FMU stays: {:?}",
            names(&self.path("tmp"))
        );
    }

    /// A `simulate` into `r.csv` that `signal` stopped: its exit status and line, `r.csv` as
    /// it was ("previous"), no `.partial` file beside it and no unpacked FMU.
    fn assert_simulate_discarded(&self, out: &Output, signal: i32) {
        let e = stderr(out);
        assert_eq!(out.status.code(), Some(128 + signal), "{e}");
        let name = if signal == libc::SIGINT {
            "SIGINT"
        } else {
            "SIGTERM"
        };
        assert_eq!(
            e.trim_end(),
            format!(
                "interrupted by {name}: r.csv keeps its previous results; the interrupted run was discarded"
            )
        );
        assert_eq!(
            std::fs::read_to_string(self.path("r.csv")).expect("csv"),
            "previous"
        );
        assert!(
            !self.names().iter().any(|n| n.ends_with(".partial")),
            "{:?}",
            self.names()
        );
        assert!(
            names(&self.path("tmp")).is_empty(),
            "{:?}",
            names(&self.path("tmp"))
        );
    }

    /// Names in the scratch folder (not `tmp`), sorted.
    fn names(&self) -> Vec<String> {
        names(self.dir.path())
            .into_iter()
            .filter(|n| n != "tmp")
            .collect()
    }
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Every file of a folder with its bytes.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    names(dir)
        .into_iter()
        .map(|n| {
            let bytes = std::fs::read(dir.join(&n)).expect("read");
            (n, bytes)
        })
        .collect()
}

#[test]
fn a_failed_run_keeps_the_previous_results_and_puts_its_rows_beside_them() {
    let s = Scratch::new();
    let good = s.write(
        "good.toml",
        &plant(
            1.0,
            0.01,
            &format!("{DRIVE}\n[[criteria]]\ncheck = \"outcome.rows == 101\"\n"),
        ),
    );
    let out = s.airmotor(&["run", good.to_str().expect("path"), "--out", "out"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let before = snapshot(&s.path("out"));
    assert_eq!(
        before.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(),
        ["results.csv", "summary.json"]
    );

    // At t = 0: the FMU refuses a zero inertia when it initialises (0 is inside the declared
    // range, so only the model can say no).
    let at_start = s.write(
        "at_start.toml",
        &plant(
            1.0,
            0.01,
            &format!("parameters = {{ inertia = 0.0 }}\n{DRIVE}"),
        ),
    );
    // Mid-run: the C counter discards the step at 0.35 s without asking to terminate.
    let mid_run = s.write(
        "mid_run.toml",
        &c_unit("Counter", "c", "start = { discard_at = 0.35 }\n"),
    );
    // Identification: the window holds no sample.
    let identify = s.write(
        "identify.toml",
        &plant(
            1.0,
            0.01,
            &format!(
                "{DRIVE}\n[record]\nvariables = [\"plant.valve_command\", \"plant.speed\"]\n\n[[identify]]\nname = \"m\"\ninput = \"plant.valve_command\"\noutput = \"plant.speed\"\nfrom = 50.0\nmodels = [\"arx:na=1,nb=1,nk=1\"]\n"
            ),
        ),
    );
    // A criterion that cannot be evaluated.
    let criteria = s.write(
        "criteria.toml",
        &plant(
            1.0,
            0.01,
            &format!("{DRIVE}\n[[criteria]]\ncheck = \"outcome.rowz == 101\"\n"),
        ),
    );
    for (file, stage, rows, says) in [
        (&at_start, "simulate", 0, "inertia"),
        (&mid_run, "simulate", 5, "discarded the step at t = 0.35"),
        (&identify, "identify", 101, "[[identify]] `m`"),
        (&criteria, "criteria", 101, "did you mean `rows`?"),
    ] {
        let out = s.airmotor(&["run", file.to_str().expect("path"), "--out", "out"]);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{stage}: {e}");
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(e.contains(says), "{e}");
        assert!(
            e.contains(&format!(
                "the {rows} rows recorded before the failure and a summary saying what failed are in out.failed (out keeps its previous results)"
            )),
            "{e}"
        );
        assert_eq!(
            snapshot(&s.path("out")),
            before,
            "{stage}: out is untouched"
        );
        let summary: serde_json::Value = serde_json::from_slice(
            &std::fs::read(s.path("out.failed/summary.json")).expect("failed summary"),
        )
        .expect("json");
        assert_eq!(summary["failed"]["stage"], stage, "{summary}");
        assert_eq!(summary["failed"]["rows"], rows);
        assert_eq!(
            summary["failed"]["partial_results"],
            "out.failed/results.csv"
        );
        assert_eq!(summary["passed"], false);
        let csv = std::fs::read_to_string(s.path("out.failed/results.csv")).expect("rows");
        assert_eq!(csv.lines().count(), 1 + rows as usize, "{stage}");
        assert_eq!(
            s.names()
                .iter()
                .filter(|n| n.starts_with("out"))
                .collect::<Vec<_>>(),
            ["out", "out.failed"],
            "no staging folder is left"
        );
    }

    // A finished run replaces the folder whole: no comparison.md of an earlier study stays,
    // and the stale out.failed goes.
    let study = s.write(
        "study.toml",
        &plant(
            10.0,
            0.01,
            "\n[[stimulus]]\ninput = \"plant.valve_command\"\nkind = \"prbs\"\nlevels = [900.0, 1050.0]\nregister = 7\nclock = 10\nseed = 1\n\n[record]\nvariables = [\"plant.valve_command\", \"plant.adc_speed\"]\n\n[[identify]]\nname = \"m\"\ninput = \"plant.valve_command\"\noutput = \"plant.adc_speed\"\nremove_offset = true\nmodels = [\"arx:na=2,nb=2,nk=1\"]\n",
        ),
    );
    let out = s.airmotor(&["run", study.to_str().expect("path"), "--out", "out"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(s.path("out/comparison.md").exists());
    assert!(!s.path("out.failed").exists());
    let out = s.airmotor(&["run", good.to_str().expect("path"), "--out", "out"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(names(&s.path("out")), ["results.csv", "summary.json"]);

    // A criterion that does not hold is a finished run: status 1, swapped in.
    let failing = s.write(
        "failing.toml",
        &plant(
            1.0,
            0.01,
            &format!("{DRIVE}\n[[criteria]]\ncheck = \"outcome.rows == 5\"\n"),
        ),
    );
    let out = s.airmotor(&["run", failing.to_str().expect("path"), "--out", "out"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let summary = std::fs::read_to_string(s.path("out/summary.json")).expect("summary");
    assert!(summary.contains("\"passed\": false") && summary.contains("failing.toml"));

    // Criteria see the units' log counts (the C integrator warns on every step).
    let warns = s.write(
        "warns.toml",
        &c_unit(
            "Integrator",
            "i",
            "start = { warn = true }\n\n[[criteria]]\ncheck = \"log.warnings >= 1\"\n",
        ),
    );
    let out = s.airmotor(&["run", warns.to_str().expect("path"), "--out", "warns"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));

    // A folder that is not a run's is never replaced.
    std::fs::create_dir(s.path("mine")).expect("mkdir");
    std::fs::write(s.path("mine/notes.txt"), "mine").expect("write");
    let out = s.airmotor(&["run", good.to_str().expect("path"), "--out", "mine"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("no summary.json"), "{}", stderr(&out));
    assert_eq!(names(&s.path("mine")), ["notes.txt"]);
}

#[test]
fn a_failed_simulate_never_replaces_the_previous_csv() {
    let s = Scratch::new();
    let counter = fmu_host::fixtures::c_fmu("Counter");
    let counter = counter.to_str().expect("path");
    let ok = s.airmotor(&[
        "simulate",
        counter,
        "--stop-time",
        "1",
        "--step-size",
        "0.1",
        "--output-file",
        "r.csv",
    ]);
    assert_eq!(ok.status.code(), Some(0), "{}", stderr(&ok));
    let good = std::fs::read(s.path("r.csv")).expect("csv");
    let bad = s.airmotor(&[
        "simulate",
        counter,
        "--stop-time",
        "1",
        "--step-size",
        "0.1",
        "--start-value",
        "discard_at=0.35",
        "--output-file",
        "r.csv",
    ]);
    let e = stderr(&bad);
    assert_eq!(bad.status.code(), Some(2), "{e}");
    assert!(
        e.contains("rows recorded before the failure are in r.failed.csv (r.csv keeps its previous results)"),
        "{e}"
    );
    assert_eq!(std::fs::read(s.path("r.csv")).expect("csv"), good);
    assert_eq!(s.names(), ["r.csv", "r.failed.csv"]);
}

#[test]
fn bad_values_are_refused_before_anything_runs_with_their_position() {
    let s = Scratch::new();
    let cases = [
        (
            "inertia",
            plant(
                1.0,
                0.01,
                &format!("parameters = {{ inertia = -6.0e-3 }}\n{DRIVE}"),
            ),
            ":8:16: plant.inertia: -0.006 kg.m2 is below the min 0 kg.m2 declared for `inertia`",
        ),
        (
            "dac",
            plant(
                1.0,
                0.01,
                "\n[[stimulus]]\ninput = \"plant.valve_command\"\nkind = \"step\"\ninitial = 1000.0\nfinal = 5000.0\ntime = 0.5\n",
            ),
            ":9:1: [[stimulus]] for plant.valve_command: at t = 0.5 s: 5000 count is above the max 4095 count declared for `valve_command`",
        ),
        (
            "seed",
            plant(
                1.0,
                0.01,
                &format!("parameters = {{ noise_seed = 2.5 }}\n{DRIVE}"),
            ),
            "`plant.noise_seed` is Int32; 2.5 is not a Int32 value",
        ),
    ];
    for (name, text, says) in cases {
        let file = s.write(&format!("{name}.toml"), &text);
        let out = s.airmotor(&["run", file.to_str().expect("path"), "--out", "out"]);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{e}");
        assert!(e.contains(&format!("{name}.toml:")), "{name}: {e}");
        assert!(e.contains(says), "{name}: {e}");
        assert!(
            !s.path("out").exists() && !s.path("out.failed").exists(),
            "{name}: nothing written"
        );
    }
    // A wiring the master refuses (a String variable recorded) is refused before the run too.
    let file = s.write(
        "string.toml",
        &c_unit("Counter", "c", "\n[record]\nvariables = [\"c.echo\"]\n"),
    );
    let out = s.airmotor(&["run", file.to_str().expect("path"), "--out", "out"]);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(e.contains("`c.echo` is a String variable"), "{e}");
    assert!(
        !s.path("out").exists() && !s.path("out.failed").exists(),
        "{:?}",
        s.names()
    );
    assert!(
        !s.names().iter().any(|n| n.starts_with("out")),
        "{:?}",
        s.names()
    );
    // The same for simulate: an Int32 start value is not cut to an integer, and a value out
    // of range is refused; the previous CSV stays.
    std::fs::write(s.path("r.csv"), "previous").expect("write");
    let plant = fmu("AirMotor");
    for (value, says) in [
        (
            "noise_seed=2.5",
            "--start-value noise_seed=2.5: 2.5 is not an Int32 value",
        ),
        (
            "inertia=-1",
            "--start-value inertia=-1: -1 kg.m2 is below the min 0 kg.m2",
        ),
        (
            "valve_command=5000",
            "5000 count is above the max 4095 count",
        ),
    ] {
        let out = s.airmotor(&[
            "simulate",
            &plant,
            "--start-value",
            value,
            "--output-file",
            "r.csv",
        ]);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{e}");
        assert!(e.contains(says), "{value}: {e}");
    }
    let input = s.write("valve.csv", "time,valve_command\n0,1000\n1,4500\n");
    let out = s.airmotor(&[
        "simulate",
        &plant,
        "--input-file",
        input.to_str().expect("path"),
        "--stop-time",
        "2",
        "--output-file",
        "r.csv",
    ]);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(
        e.contains(
            "valve.csv: column `valve_command`: at t = 0.89 s: 4115 count is above the max 4095"
        ),
        "{e}"
    );
    assert_eq!(
        std::fs::read_to_string(s.path("r.csv")).expect("csv"),
        "previous"
    );
    assert_eq!(s.names().iter().filter(|n| n.contains("r.")).count(), 1);
}

#[test]
fn runs_past_the_size_limits_ask_for_force_and_say_how_big() {
    let s = Scratch::new();
    let steps = s.write("steps.toml", &plant(2.0e5, 1.0e-3, DRIVE));
    let out = s.airmotor(&["run", steps.to_str().expect("path"), "--out", "out"]);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(
        e.contains("the grid has 200000000 steps, more than 1e8 (its CSV would be about 28.0 GB (200000001 rows x 7 columns x 20 bytes)); pass --force"),
        "{e}"
    );
    let size = s.write("size.toml", &plant(5.0e4, 1.0e-3, DRIVE));
    let e = stderr(&s.airmotor(&["run", size.to_str().expect("path"), "--out", "out"]));
    assert!(
        e.contains(
            "its CSV would be about 7.0 GB (50000001 rows x 7 columns x 20 bytes), more than 5 GB"
        ),
        "{e}"
    );
    // Decimation shrinks the estimate below the limit.
    let decimated = s.write(
        "decimated.toml",
        &plant(
            5.0e4,
            1.0e-3,
            &format!("{DRIVE}\n[record]\ndecimation = 100\n"),
        ),
    );
    let (out, _) = s.interrupt(
        &["run", decimated.to_str().expect("path"), "--out", "out"],
        "out.tmp-",
        libc::SIGTERM,
    );
    assert_eq!(out.status.code(), Some(143), "{}", stderr(&out));
    // --force starts a run past the limits.
    let (out, _) = s.interrupt(
        &[
            "run",
            steps.to_str().expect("path"),
            "--out",
            "out",
            "--force",
        ],
        "out.tmp-",
        libc::SIGTERM,
    );
    assert_eq!(out.status.code(), Some(143), "{}", stderr(&out));
    let plant = fmu("AirMotor");
    let e = stderr(&s.airmotor(&[
        "simulate",
        &plant,
        "--stop-time",
        "2e5",
        "--step-size",
        "1e-3",
    ]));
    assert!(e.contains("more than 1e8") && e.contains("--force"), "{e}");
}

/// Waits until a path starting with `prefix` exists, then sends `signal` to the child;
/// returns its output and how long it took to exit after the signal.
fn stop_when_started(child: std::process::Child, prefix: &Path, signal: i32) -> (Output, Duration) {
    let (dir, start) = (
        prefix.parent().expect("parent").to_owned(),
        prefix
            .file_name()
            .expect("name")
            .to_string_lossy()
            .into_owned(),
    );
    let deadline = Instant::now() + Duration::from_secs(60);
    while !names(&dir).iter().any(|n| n.starts_with(&start)) {
        assert!(
            Instant::now() < deadline,
            "{} never appeared",
            prefix.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    let pid = libc::pid_t::try_from(child.id()).expect("pid");
    // SAFETY: sends a signal to our own child process.
    assert_eq!(unsafe { libc::kill(pid, signal) }, 0);
    let sent = Instant::now();
    let out = child.wait_with_output().expect("wait");
    (out, sent.elapsed())
}

#[test]
fn ctrl_c_and_sigterm_leave_nothing_behind_and_say_what_was_kept() {
    let s = Scratch::new();
    // Stale leftovers of a dead process: swept when the next run starts.
    let dead = 4_000_000_000u32;
    std::fs::create_dir(s.path(&format!("tmp/airmotor-fmu-{dead}-abcdef"))).expect("stale");
    let small = s.write("small.toml", &plant(0.5, 0.01, DRIVE));
    let out = s.airmotor(&["run", small.to_str().expect("path"), "--out", "out"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        names(&s.path("tmp")).is_empty(),
        "{:?}",
        names(&s.path("tmp"))
    );
    let before = snapshot(&s.path("out"));
    std::fs::create_dir(s.path(&format!("out.tmp-{dead}"))).expect("stale staging");

    // SIGINT while the master steps (1e7 steps, about a minute): it stops between steps.
    let long = s.write("long.toml", &plant(1.0e4, 1.0e-3, DRIVE));
    let (out, took) = s.interrupt(
        &["run", long.to_str().expect("path"), "--out", "out"],
        "out.tmp-{pid}",
        libc::SIGINT,
    );
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(130), "{e}");
    assert!(
        took < Duration::from_millis(1500),
        "the master stops between steps: {took:?}"
    );
    assert_eq!(
        e.trim_end(),
        "interrupted by SIGINT: out keeps its previous results; the interrupted run was discarded"
    );
    s.assert_untouched(&before);

    // SIGTERM during a long identification (the master is done, the watcher steps in after
    // its grace period).
    let slow = s.write(
        "slow.toml",
        &plant(
            20.0,
            0.01,
            "\n[[stimulus]]\ninput = \"plant.valve_command\"\nkind = \"prbs\"\nlevels = [900.0, 1050.0]\nregister = 7\nclock = 5\nseed = 1\n\n[record]\nvariables = [\"plant.valve_command\", \"plant.adc_speed\"]\n\n[[identify]]\nname = \"m\"\ninput = \"plant.valve_command\"\noutput = \"plant.adc_speed\"\nnormalize = true\nmodels = [\"mlp:ny=2,nu=2,hidden=30,train=adam,epochs=1000000,val=0,seed=1\"]\n",
        ),
    );
    // results.csv appears in the staging folder when the simulation is over.
    let (out, took) = s.interrupt(
        &["run", slow.to_str().expect("path"), "--out", "out"],
        "out.tmp-{pid}/results.csv",
        libc::SIGTERM,
    );
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(143), "{e}");
    // The training does not look at the flag: the watcher ends the process after its 2 s.
    assert!(
        took >= Duration::from_millis(1900) && took < Duration::from_secs(20),
        "{took:?}"
    );
    assert!(
        e.ends_with("interrupted by SIGTERM: out keeps its previous results; the interrupted run was discarded\n"),
        "{e}"
    );
    s.assert_untouched(&before);

    // simulate: SIGTERM keeps the previous CSV and leaves no `.partial` file.
    std::fs::write(s.path("r.csv"), "previous").expect("write");
    let plant = fmu("AirMotor");
    let (out, _) = s.interrupt(
        &[
            "simulate",
            &plant,
            "--stop-time",
            "1e4",
            "--step-size",
            "1e-3",
            "--output-file",
            "r.csv",
        ],
        ".r.csv.",
        libc::SIGTERM,
    );
    s.assert_simulate_discarded(&out, libc::SIGTERM);
}

#[test]
fn a_model_exchange_fmu_answers_signals_as_a_co_simulation_one_does() {
    // The runner's solver steps the FMU inside the master's communication steps, so the same
    // stop flag ends the run between two of them: simulate and run stop at once, keep the
    // previous results, and leave no partial file, staging folder or unpacked FMU.
    let s = Scratch::new();
    let vdp = fmu_host::fixtures::c_fmu("fmi3/VanDerPol")
        .display()
        .to_string();
    std::fs::write(s.path("r.csv"), "previous").expect("write");
    let (out, took) = s.interrupt(
        &[
            "simulate",
            &vdp,
            "--interface",
            "me",
            "--solver",
            "euler",
            "--stop-time",
            "1e4",
            "--step-size",
            "1e-3",
            "--output-file",
            "r.csv",
        ],
        ".r.csv.",
        libc::SIGINT,
    );
    assert!(took < Duration::from_millis(1500), "{took:?}");
    s.assert_simulate_discarded(&out, libc::SIGINT);

    let short = s.write(
        "short.toml",
        &format!(
            "[experiment]\nstop = 1.0\nstep = 0.01\nsolver = \"dopri5\"\n\n[[unit]]\nname = \"vdp\"\nfmu = \"{vdp}\"\ninterface = \"me\"\n"
        ),
    );
    let out = s.airmotor(&["run", short.to_str().expect("path"), "--out", "out"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let before = snapshot(&s.path("out"));
    let long = s.write(
        "long.toml",
        &format!(
            "[experiment]\nstop = 1.0e4\nstep = 1.0e-3\nsolver = \"euler\"\n\n[[unit]]\nname = \"vdp\"\nfmu = \"{vdp}\"\ninterface = \"me\"\n"
        ),
    );
    let (out, took) = s.interrupt(
        &["run", long.to_str().expect("path"), "--out", "out"],
        "out.tmp-{pid}",
        libc::SIGTERM,
    );
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(143), "{e}");
    assert!(took < Duration::from_millis(1500), "{took:?}");
    assert_eq!(
        e.trim_end(),
        "interrupted by SIGTERM: out keeps its previous results; the interrupted run was discarded"
    );
    s.assert_untouched(&before);
}

#[test]
fn log_shows_the_fmus_events_by_category() {
    let s = Scratch::new();
    // The motor breaks away, the DAC clamps a command above its (lowered) limit, and the
    // valve saturates when the supply drops.
    let file = s.write(
        "events.toml",
        &plant(
            2.0,
            0.01,
            "parameters = { dac_limit = 1200.0 }\n\n[[stimulus]]\ninput = \"plant.valve_command\"\nkind = \"step\"\ninitial = 1000.0\nfinal = 1500.0\ntime = 1.0\n\n[[stimulus]]\ninput = \"plant.supply_pressure\"\nkind = \"step\"\ninitial = 4.5\nfinal = 1.0\ntime = 1.5\n",
        ),
    );
    let path = file.to_str().expect("path");
    let quiet = s.airmotor(&["run", path, "--out", "out"]);
    assert_eq!(quiet.status.code(), Some(0), "{}", stderr(&quiet));
    assert_eq!(
        stderr(&quiet).lines().count(),
        1,
        "without --log only the summary line"
    );
    let out = s.airmotor(&["--log", "run", path, "--out", "out"]);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(0), "{e}");
    for line in [
        "[plant] Ok logEvents: rotor broke away from standstill",
        "[plant] Ok logEvents: DAC clamped the command at dac_limit",
        "[plant] Ok logEvents: valve fully open: the pressure is limited by the supply",
    ] {
        assert!(e.contains(line), "{line} missing in\n{e}");
    }
    assert!(!e.contains("logCalls"), "calls only when asked for");
    let out = s.airmotor(&["run", path, "--out", "out", "--log=logCalls"]);
    let e = stderr(&out);
    assert!(
        e.contains("[plant] Ok logCalls: fmi3DoStep(currentCommunicationPoint = 0"),
        "{e}"
    );
    assert!(!e.contains("logEvents"), "{e}");
    let out = s.airmotor(&["run", path, "--out", "out", "--log=logEvent"]);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(
        e.contains("has no log category `logEvent`; it declares logEvents"),
        "{e}"
    );
    // The controller's events: region switches and clamping at its output limit.
    let servo = s.write(
        "servo.toml",
        &format!(
            "[experiment]\nstop = 6.0\nstep = 0.01\n\n[[unit]]\nname = \"servo\"\nfmu = \"{}\"\n\n[[stimulus]]\ninput = \"servo.setpoint\"\nkind = \"staircase\"\nlevels = [200.0, 620.0, 900.0]\nduration = 2.0\n",
            fmu("AirMotorServo")
        ),
    );
    let out = s.airmotor(&[
        "--log=logEvents",
        "run",
        servo.to_str().expect("path"),
        "--out",
        "servo",
    ]);
    let e = stderr(&out);
    for line in [
        "[servo] Ok logEvents: controller switched region",
        "[servo] Ok logEvents: controller output clamped at command_min/command_max",
    ] {
        assert!(e.contains(line), "{line} missing in\n{e}");
    }
}

#[test]
#[cfg(debug_assertions)]
fn a_panic_is_one_line_asking_for_a_bug_report_and_status_2() {
    let out = Command::new(env!("CARGO_BIN_EXE_airmotor"))
        .args(["info", "x.fmu"])
        .env("AIRMOTOR_TEST_PANIC", "1")
        .output()
        .expect("airmotor");
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.starts_with("error: internal error: AIRMOTOR_TEST_PANIC is set at runner/src/main.rs:")
            && e.contains("this is a bug in airmotor")
            && e.contains("please report it at https://"),
        "{e}"
    );
}
