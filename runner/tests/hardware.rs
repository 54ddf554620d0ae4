//! The hardware adapter end to end, on 127.0.0.1 only, every server started and stopped here
//! on a free port: the study's scenarios through the rig emulator (`airmotor rig serve`) pass
//! their criteria and agree with the pure-FMU run; a libmodbus server (Debian's libmodbus-dev,
//! tests/modbus/server.c) killed mid-run, answering late, refusing requests, and the runner
//! stopped by SIGINT and SIGTERM: each run is marked invalid with its reason, keeps its rows,
//! and the server receives the safe values; mbpoll (Debian) reads and writes the emulator;
//! bad device files and absent devices are refused before anything is written.
//!
//! The real-time runs take the wall time of their experiment; they hold one lock so that two
//! never compete for the machine's two cores.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::{Arc, Mutex, MutexGuard, OnceLock};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace")
        .to_path_buf()
}

fn airmotor() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_airmotor"));
    c.current_dir(root());
    c
}

/// One real-time run at a time.
fn realtime_lock() -> MutexGuard<'static, ()> {
    static LOCK: Mutex<()> = Mutex::new(());
    LOCK.lock().unwrap_or_else(|e| e.into_inner())
}

/// A server process: its port and the lines it printed after the first.
struct Peer {
    child: Child,
    port: u16,
    lines: Arc<Mutex<Vec<String>>>,
}

impl Peer {
    /// Starts `command`, whose first line of stdout ends with the port it listens on.
    fn start(mut command: Command) -> Peer {
        let mut child = command
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start the server");
        let mut out = BufReader::new(child.stdout.take().expect("stdout"));
        let mut first = String::new();
        out.read_line(&mut first).expect("first line");
        let port = first
            .trim()
            .rsplit([' ', ':'])
            .next()
            .and_then(|p| p.parse().ok())
            .unwrap_or_else(|| panic!("no port in {first:?}"));
        let lines = Arc::new(Mutex::new(Vec::new()));
        let sink = lines.clone();
        std::thread::spawn(move || {
            for line in out.lines().map_while(Result::ok) {
                sink.lock().unwrap().push(line);
            }
        });
        Peer { child, port, lines }
    }

    fn lines(&self) -> Vec<String> {
        self.lines.lock().unwrap().clone()
    }

    /// The last write to holding register `address` the server printed.
    fn last_write(&self, address: u16) -> Option<Vec<u16>> {
        let prefix = format!("write holding {address} ");
        self.lines().iter().rev().find_map(|l| {
            l.strip_prefix(&prefix)
                .map(|v| v.split(' ').map(|x| x.parse().unwrap()).collect())
        })
    }

    fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for Peer {
    fn drop(&mut self) {
        self.kill();
    }
}

/// The libmodbus server, built once from tests/modbus/server.c.
fn libmodbus_server() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("modbus_server");
        let status = Command::new("cc")
            .arg(root().join("tests/modbus/server.c"))
            .args(["-O2", "-Wall", "-I/usr/include/modbus", "-lmodbus", "-o"])
            .arg(&out)
            .status()
            .expect("cc");
        assert!(
            status.success(),
            "building tests/modbus/server.c failed: libmodbus-dev is needed (scripts/test.sh installs it; or apt-get install libmodbus-dev)"
        );
        out
    })
}

fn c_server(args: &[&str]) -> Peer {
    let mut c = Command::new(libmodbus_server());
    c.args(["--port", "0", "--set", "holding", "1", "800"])
        .args(args);
    Peer::start(c)
}

fn c_server_on(port: u16, args: &[&str]) -> Peer {
    let mut c = Command::new(libmodbus_server());
    c.args(["--port", &port.to_string(), "--set", "holding", "1", "800"])
        .args(args);
    Peer::start(c)
}

fn emulator(args: &[&str]) -> Peer {
    let mut c = airmotor();
    c.args([
        "rig",
        "serve",
        "--fmu",
        "target/fmu/fmi3/AirMotor.fmu",
        "--device",
        "scenarios/devices/rig-emulator.toml",
        "--port",
        "0",
        "--log-writes",
    ])
    .args(args);
    Peer::start(c)
}

fn summary(out: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("json")
}

/// The recorded column `name` and the times.
fn column(out: &Path, name: &str) -> (Vec<f64>, Vec<f64>) {
    let text = std::fs::read_to_string(out.join("results.csv")).expect("results.csv");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|h| h.trim_matches('"').to_owned())
        .collect();
    let c = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (v[0], v[c])
        })
        .unzip()
}

fn run(args: &[&str]) -> Output {
    airmotor()
        .arg("run")
        .args(args)
        .output()
        .expect("airmotor run")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The pure-FMU run of a scenario (no real time).
fn simulated(scenario: &str, out: &Path) {
    let o = run(&[scenario, "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn closed_loop_through_the_emulator_passes_and_follows_the_simulation() {
    let _rt = realtime_lock();
    let dir = tempfile::tempdir().unwrap();
    let sim = dir.path().join("sim");
    simulated("scenarios/closed_loop.toml", &sim);
    let (t_sim, v_sim) = column(&sim, "plant.speed");
    // The shipped device file, unchanged but for the emulator's port: one FC 23 per cycle.
    // And the same map with `actuation = "immediate"`: the command written when computed.
    let shipped = root().join("scenarios/devices/rig-emulator.toml");
    let immediate = dir.path().join("rig-immediate.toml");
    let text = std::fs::read_to_string(&shipped).unwrap();
    std::fs::write(
        &immediate,
        text.replace("actuation = \"deadline\"", "actuation = \"immediate\""),
    )
    .unwrap();
    let mut deviations = Vec::new();
    for (device, name) in [(shipped, "deadline"), (immediate, "immediate")] {
        let server = emulator(&[]);
        let out = dir.path().join(name);
        let o = run(&[
            "scenarios/closed_loop.toml",
            "--hardware",
            &format!("plant={}@127.0.0.1:{}", device.display(), server.port),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let s = summary(&out);
        assert_eq!(s["valid"], true);
        assert_eq!(s["passed"], true, "{name}: {}", s["criteria"]);
        let h = &s["hardware"][0]["details"];
        assert_eq!(h["safe_state"]["written"], true);
        assert_eq!(h["safe_state"]["read_back"], true);
        assert!(h["slots"].as_u64().unwrap() == 1201, "{h}");
        for key in ["median", "p99", "max"] {
            assert!(h["lateness_us"][key].as_f64().unwrap() >= 0.0);
            assert!(h["io_time_us"][key].as_f64().unwrap() > 0.0);
        }
        let (t, v) = column(&out, "plant.speed");
        let (_, lateness) = column(&out, "plant.rt_lateness_us");
        assert_eq!(t, t_sim);
        assert!(lateness.iter().skip(1).any(|&l| l > 0.0));
        let d: Vec<f64> = v.iter().zip(&v_sim).map(|(a, b)| (a - b).abs()).collect();
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        let max = d.iter().cloned().fold(0.0, f64::max);
        deviations.push((name, mean, max));
        // The emulator received the safe command last.
        assert_eq!(server.last_write(0), Some(vec![0]), "{name}");
    }
    // Immediate actuation has the simulation's timing: the runs differ only by when the
    // emulator's 1 ms plant steps and the host's wake-ups fall (measured: mean 0.1, max 4
    // rev/min during the 200 -> 450 step). One FC 23 per cycle acts one 10 ms period later
    // (measured: mean 0.9, max 8 rev/min). The bounds leave room for a busy machine.
    let (_, mean, max) = deviations[1];
    assert!(mean < 1.0 && max < 20.0, "{deviations:?}");
    let (_, mean, max) = deviations[0];
    assert!(mean < 3.0 && max < 30.0, "{deviations:?}");
}

#[test]
fn the_identification_scenario_through_the_emulator_passes() {
    let _rt = realtime_lock();
    let dir = tempfile::tempdir().unwrap();
    let server = emulator(&[]);
    let out = dir.path().join("id");
    let o = run(&[
        "scenarios/identify_medium.toml",
        "--hardware",
        &format!(
            "plant=scenarios/devices/rig-emulator.toml@127.0.0.1:{}",
            server.port
        ),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&out);
    assert_eq!(s["passed"], true, "{}", s["criteria"]);
    assert!(
        s["identify"]["medium_armax"]["test"]["osa"]["fit_percent"]
            .as_f64()
            .unwrap()
            > 90.0
    );
}

/// A plant-only scenario driving the valve (a 0.5 s hold, then 900 counts), for the fault runs.
fn drive_scenario(dir: &Path, stop: f64) -> PathBuf {
    let file = dir.join("drive.toml");
    std::fs::write(
        &file,
        format!(
            r#"[experiment]
stop = {stop}
step = 0.01

[[unit]]
name = "plant"
fmu = "{}"

[[stimulus]]
input = "plant.valve_command"
kind = "step"
initial = 0.0
final = 900.0
time = 0.5

[record]
variables = ["plant.valve_command", "plant.adc_speed", "plant.speed"]
"#,
            root().join("target/fmu/fmi3/AirMotor.fmu").display()
        ),
    )
    .unwrap();
    file
}

/// `airmotor run SCENARIO --hardware plant=<the emulator's map>@127.0.0.1:PORT --out OUT`,
/// started in the background.
fn spawn_run(scenario: &Path, port: u16, out: &Path) -> Child {
    airmotor()
        .args([
            "run",
            scenario.to_str().unwrap(),
            "--hardware",
            &hardware_arg(port),
            "--out",
        ])
        .arg(out)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits until the run has opened the valve (the server received 900 counts).
fn wait_for_valve(server: &Peer) {
    let start = Instant::now();
    while server.last_write(0) != Some(vec![900]) {
        assert!(
            start.elapsed() < Duration::from_secs(5),
            "{:?}",
            server.lines()
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

fn hardware_arg(port: u16) -> String {
    format!("plant=scenarios/devices/rig-emulator.toml@127.0.0.1:{port}")
}

/// Checks a tripped run: exit 1, invalid with `reason`, rows kept up to the stop.
fn assert_tripped(o: &Output, out: &Path, reason: &str, code: i32) -> serde_json::Value {
    assert_eq!(o.status.code(), Some(code), "{}", stderr(o));
    let s = summary(out);
    assert_eq!(s["valid"], false, "{s}");
    assert_eq!(s["passed"], false);
    let why = s["invalid"]["reason"].as_str().unwrap();
    assert!(why.contains(reason), "{why}");
    let t = s["invalid"]["time"].as_f64().unwrap();
    let (times, _) = column(out, "plant.speed");
    assert!(times.len() > 10, "rows kept: {}", times.len());
    assert!(
        (times.last().unwrap() - t).abs() < 0.5,
        "last row {:?}, stop at {t}",
        times.last()
    );
    assert!(stderr(o).contains("INVALID run"));
    s
}

#[test]
fn a_server_killed_mid_run_gets_the_safe_values_when_it_comes_back() {
    let _rt = realtime_lock();
    let dir = tempfile::tempdir().unwrap();
    let scenario = drive_scenario(dir.path(), 5.0);
    let mut server = c_server(&[]);
    let port = server.port;
    let out = dir.path().join("out");
    let child = spawn_run(&scenario, port, &out);
    // Once the valve has opened, kill the device; it comes back 300 ms later (a module
    // rebooting): past the link-loss time (100 ms), within the safe state's retries (1 s).
    wait_for_valve(&server);
    std::thread::sleep(Duration::from_millis(300));
    server.kill();
    std::thread::sleep(Duration::from_millis(300));
    let back = c_server_on(port, &[]);
    let o = child.wait_with_output().unwrap();
    let s = assert_tripped(&o, &out, "link lost: no good reply", 1);
    let safe = &s["hardware"][0]["details"]["safe_state"];
    assert_eq!(safe["written"], true, "{safe}");
    assert_eq!(safe["read_back"], true);
    assert_eq!(back.last_write(0), Some(vec![0]));
}

#[test]
fn late_replies_trip_the_run_and_the_safe_values_still_arrive() {
    let _rt = realtime_lock();
    let dir = tempfile::tempdir().unwrap();
    let scenario = drive_scenario(dir.path(), 5.0);
    // After 150 requests (about 1.5 s), every reply comes 30 ms late: past the 10 ms timeout.
    let server = c_server(&["--delay-after", "150", "--delay-ms", "30"]);
    let out = dir.path().join("out");
    let o = spawn_run(&scenario, server.port, &out)
        .wait_with_output()
        .unwrap();
    let s = assert_tripped(&o, &out, "no reply within 10 ms", 1);
    assert!(
        s["hardware"][0]["details"]["errors"]["timeouts"]
            .as_u64()
            .unwrap()
            > 0
    );
    assert_eq!(server.last_write(0), Some(vec![0]), "{:?}", server.lines());
    assert_eq!(s["hardware"][0]["details"]["safe_state"]["written"], true);
}

#[test]
fn an_exception_trips_the_run_and_the_plain_safe_write_is_accepted() {
    let _rt = realtime_lock();
    let dir = tempfile::tempdir().unwrap();
    let scenario = drive_scenario(dir.path(), 5.0);
    // After 100 requests the device refuses the cycle's FC 23 (server device failure); a plain
    // FC 16 write is still accepted.
    let server = c_server(&[
        "--exception-after",
        "100",
        "--exception-code",
        "4",
        "--exception-fc",
        "23",
    ]);
    let out = dir.path().join("out");
    let o = spawn_run(&scenario, server.port, &out)
        .wait_with_output()
        .unwrap();
    let s = assert_tripped(&o, &out, "Modbus exception 4 (server device failure)", 1);
    assert_eq!(s["hardware"][0]["details"]["safe_state"]["read_back"], true);
    assert_eq!(server.last_write(0), Some(vec![0]));
}

fn stopped_by(signal: i32, name: &str) {
    let _rt = realtime_lock();
    let dir = tempfile::tempdir().unwrap();
    let scenario = drive_scenario(dir.path(), 10.0);
    let server = c_server(&[]);
    let out = dir.path().join("out");
    let child = spawn_run(&scenario, server.port, &out);
    wait_for_valve(&server);
    // SAFETY: kill(2) on our own child's pid.
    unsafe { libc::kill(child.id() as i32, signal) };
    let o = child.wait_with_output().unwrap();
    let s = assert_tripped(&o, &out, &format!("stopped by {name}"), 128 + signal);
    assert_eq!(
        s["hardware"][0]["details"]["safe_state"]["trigger"],
        "stop signal"
    );
    assert_eq!(server.last_write(0), Some(vec![0]));
}

#[test]
fn sigint_stops_the_run_safe() {
    stopped_by(libc::SIGINT, "SIGINT");
}

#[test]
fn sigterm_stops_the_run_safe() {
    stopped_by(libc::SIGTERM, "SIGTERM");
}

#[test]
fn mbpoll_reads_and_writes_the_emulator() {
    let _rt = realtime_lock();
    let server = emulator(&[]);
    let port = server.port.to_string();
    let mbpoll = |args: &[&str]| {
        let o = Command::new("mbpoll")
            .args(["-m", "tcp", "-p", &port, "-a", "1", "-1", "-0"])
            .args(args)
            .arg("127.0.0.1")
            .output()
            .expect("mbpoll (Debian's mbpoll package; scripts/test.sh installs it)");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let value = |text: &str, address: u16| -> f64 {
        let tag = format!("[{address}]:");
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with(&tag))
            .unwrap_or_else(|| panic!("{text}"));
        line.split_whitespace().last().unwrap().parse().unwrap()
    };
    let at_rest = mbpoll(&["-t", "4", "-r", "1", "-c", "1"]);
    assert_eq!(value(&at_rest, 1), 800.0, "{at_rest}");
    // mbpoll writes the valve command (holding 0); the emulated motor spins up.
    let o = Command::new("mbpoll")
        .args([
            "-m",
            "tcp",
            "-p",
            &port,
            "-a",
            "1",
            "-1",
            "-0",
            "-t",
            "4",
            "-r",
            "0",
            "127.0.0.1",
            "--",
            "1000",
        ])
        .output()
        .unwrap();
    assert!(o.status.success());
    std::thread::sleep(Duration::from_millis(2500));
    let adc = value(&mbpoll(&["-t", "4", "-r", "1", "-c", "1"]), 1);
    // The speed is an f32 in `cdab` order: mbpoll's default float word order (low word first).
    let speed = value(&mbpoll(&["-t", "4:float", "-r", "2", "-c", "1"]), 2);
    assert!((speed - 465.0).abs() < 25.0, "speed {speed}");
    assert!(
        (adc - (800.0 + speed)).abs() < 5.0,
        "adc {adc}, speed {speed}"
    );
    assert!(
        server.lines().iter().any(|l| l == "write holding 0 1000"),
        "{:?}",
        server.lines()
    );
}

#[test]
fn the_probe_times_the_emulator_without_writing() {
    let _rt = realtime_lock();
    let server = emulator(&[]);
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("probe.json");
    let o = airmotor()
        .args(["rig", "probe", &format!("127.0.0.1:{}", server.port)])
        .args([
            "--device",
            "scenarios/devices/rig-emulator.toml",
            "--count",
            "200",
            "--json",
        ])
        .arg(&json)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("200 cycles of [FC 3 read holding 1..4], 0 failed"),
        "{text}"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let rtt = &report["round_trip_us"];
    assert!(rtt["median"].as_f64().unwrap() > 0.0);
    assert!(rtt["p99"].as_f64() >= rtt["median"].as_f64());
    assert!(
        server.lines().is_empty(),
        "the probe wrote: {:?}",
        server.lines()
    );
}

#[test]
fn bad_devices_are_refused_before_any_io() {
    let _rt = realtime_lock();
    let dir = tempfile::tempdir().unwrap();
    let server = c_server(&[]);
    let device =
        std::fs::read_to_string(root().join("scenarios/devices/rig-emulator.toml")).unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let cases = [
        (
            "overlap.toml",
            device.replace("address = 4", "address = 3"),
            "overlap.toml:",
            "signal `chamber_pressure`: holding 3 overlaps `speed` (holding 2..3)",
        ),
        (
            "nosafe.toml",
            device.replace("safe = 0 ", "# "),
            "nosafe.toml:",
            "signal `valve_command` is written but has no safe value",
        ),
        (
            "unknown.toml",
            device.replace("name = \"chamber_pressure\"", "name = \"pressure\""),
            "closed_loop.toml:",
            "variables = \"plant.chamber_pressure\": unit `plant` has no variable `chamber_pressure`",
        ),
    ];
    for (name, text, place, message) in cases {
        let path = write(name, &text);
        for dry in [false, true] {
            let mut args = vec![
                "scenarios/closed_loop.toml".to_owned(),
                "--hardware".into(),
                format!("plant={}@127.0.0.1:{}", path.display(), server.port),
                "--out".into(),
                dir.path().join("out").display().to_string(),
            ];
            if dry {
                args.push("--dry-run".into());
            }
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let o = run(&args);
            assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
            let e = stderr(&o);
            assert!(e.contains(place) && e.contains(message), "{name}: {e}");
            assert_eq!(e.lines().count(), 1, "{e}");
        }
    }
    std::thread::sleep(Duration::from_millis(100));
    assert!(
        server.lines().is_empty(),
        "the device was contacted: {:?}",
        server.lines()
    );
    assert!(!dir.path().join("out").exists());

    // A good file: the dry run says what would happen and still touches nothing.
    let o = run(&[
        "scenarios/closed_loop.toml",
        "--hardware",
        &hardware_arg(server.port),
        "--dry-run",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("each cycle: FC 23 write holding 0, read holding 1..4"),
        "{text}"
    );
    assert!(text.contains("plant.rt_lateness_us"), "{text}");
    assert!(server.lines().is_empty());

    // No device at the address: said with host, port and what was tried; nothing written.
    let free = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = free.local_addr().unwrap().port();
    drop(free);
    let o = run(&[
        "scenarios/closed_loop.toml",
        "--hardware",
        &hardware_arg(port),
        "--out",
        dir.path().join("none").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains(&format!("the device at 127.0.0.1:{port} (unit 1) does not answer: tried a TCP connection (timeout 500 ms)")),
        "{e}"
    );
}
