//! The link against the crate's own server on 127.0.0.1: cycles exchange the registers, and
//! every kind of stop (normal end, no answer, exceptions, a dropped connection, a stop flag,
//! a drop without finish) leaves the safe values in the server's image.

use airmotor_hardware::device::{Device, Table};
use airmotor_hardware::link::{Link, LinkOptions, Stopped};
use airmotor_hardware::server::{Image, Injection, Server};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

fn device(port: u16, extra: &str) -> Arc<Device> {
    let text = format!(
        r#"
[connection]
host = "127.0.0.1"
port = {port}
connect_timeout_ms = 200
{extra}
[[signal]]
name = "valve_command"
access = "write"
table = "holding"
address = 0
type = "i16"
limits = [-4095, 4095]
safe = -5

[[signal]]
name = "adc_speed"
access = "read"
table = "holding"
address = 1
limits = [0, 4095]

[[signal]]
name = "speed"
access = "read"
table = "input"
address = 0
type = "f32"
word_order = "cdab"
"#
    );
    Arc::new(Device::parse(Path::new("test.toml"), &text).expect("device"))
}

fn server(injection: Injection) -> (Server, Arc<Device>) {
    let probe = device(1, "");
    let mut image = Image::for_device(&probe);
    image.holding[0] = 1234; // not safe: the test sees the safe value arrive
    image.holding[1] = 800;
    let server =
        Server::start("127.0.0.1:0".parse().unwrap(), image, injection, false).expect("server");
    let port = server.addr.port();
    (server, device(port, ""))
}

fn options(period: f64) -> LinkOptions {
    LinkOptions {
        period,
        realtime: false,
        stop: None,
    }
}

fn safe_in(server: &Server) -> bool {
    server.shared.image().table(Table::Holding)[0] == (-5i16) as u16
}

#[test]
fn cycles_exchange_registers_and_the_end_leaves_the_device_safe() {
    let (server, device) = server(Injection::default());
    let mut link = Link::open(device, options(0.01)).expect("open");
    assert_eq!(link.initial()[0], 800.0);
    link.start(0.0, &[100.0]).expect("slot 0");
    assert_eq!(server.shared.image().holding[0], 100);
    let mut m = [0.0; 2];
    for k in 1..=20u64 {
        server.shared.image().holding[1] = 800 + k as u16;
        let info = link.step(k, &[100.0 + k as f64], &mut m).expect("step");
        // Deadline actuation: the command of step k is written at slot k (unless the machine
        // was too busy for the slot, which the cycle then says).
        if !info.missed {
            assert!(info.io_us > 0.0, "step {k}: {info:?}");
            assert_eq!(server.shared.image().holding[0], 100 + k as u16);
        }
    }
    assert!(m[0] >= 800.0);
    let report = link.finish("end of run");
    let safe = report.safe_state.expect("safe state");
    assert!(safe.written && safe.read_back == Some(true), "{safe:?}");
    assert!(safe_in(&server));
    assert_eq!(report.slots, 21);
    assert!(report.fault.is_none());
    assert_eq!(
        report.requests,
        [
            "FC 23 write holding 0, read holding 1",
            "FC 4 read input 0..1"
        ]
    );
}

fn tripped(injection: Injection, extra_steps: u64) -> (Server, String) {
    let (server, device) = server(injection);
    let mut link = Link::open(device, options(0.005)).expect("open");
    let mut m = [0.0; 2];
    let mut stop = None;
    match link.start(0.0, &[10.0]) {
        Err(s) => stop = Some(s),
        Ok(_) => {
            for k in 1..extra_steps {
                if let Err(s) = link.step(k, &[10.0], &mut m) {
                    stop = Some(s);
                    break;
                }
            }
        }
    }
    let Some(Stopped::Fault(fault)) = stop else {
        panic!("did not trip: {stop:?}")
    };
    let report = link.finish("end of run");
    let safe = report.safe_state.expect("safe");
    assert_eq!(report.fault.as_ref(), Some(&fault));
    assert!(safe.trigger.starts_with("fault"), "{safe:?}");
    (
        server,
        format!("{} | {}", fault.reason, safe.error.unwrap_or_default()),
    )
}

#[test]
fn a_device_that_stops_answering_trips_link_loss() {
    // The open reads 3 requests (2 reads + write read-back); then 10 cycles of 2 requests.
    let injection = Injection {
        stop_after: Some(23),
        ..Injection::default()
    };
    let (server, reason) = tripped(injection, 200);
    assert!(reason.starts_with("link lost: no good reply"), "{reason}");
    // The server no longer answers, so the safe write cannot be confirmed.
    assert!(!safe_in(&server));
}

#[test]
fn an_exception_trips_at_once_and_the_safe_state_is_refused_too() {
    let injection = Injection {
        exception_after: Some(10),
        exception_code: 2,
        ..Injection::default()
    };
    let (_server, reason) = tripped(injection, 200);
    assert!(
        reason.contains("Modbus exception 2 (illegal data address)"),
        "{reason}"
    );
}

#[test]
fn a_dropped_connection_reconnects_or_trips() {
    // Every request after the 10th drops the connection: reconnects succeed but no reply comes.
    let injection = Injection {
        drop_after: Some(10),
        ..Injection::default()
    };
    let (_server, reason) = tripped(injection, 400);
    assert!(reason.starts_with("link lost"), "{reason}");
}

#[test]
fn a_late_reply_is_a_timeout_and_the_safe_state_gets_through_once_it_answers_again() {
    let injection = Injection {
        delay_after: Some(8),
        delay: Duration::from_millis(30),
        ..Injection::default()
    };
    let (server, device) = server(injection);
    let mut link = Link::open(device, options(0.005)).expect("open");
    link.start(0.0, &[10.0]).expect("start");
    let mut m = [0.0; 2];
    let mut fault = None;
    for k in 1..200 {
        if let Err(Stopped::Fault(f)) = link.step(k, &[10.0], &mut m) {
            fault = Some(f);
            break;
        }
    }
    let fault = fault.expect("tripped");
    assert!(
        fault.reason.contains("no reply within 5 ms"),
        "{}",
        fault.reason
    );
    let report = link.finish("end");
    assert!(report.errors.timeouts > 0);
    // Slow replies still arrive within the safe state's retries (1 s): the write lands.
    let safe = report.safe_state.expect("safe");
    assert!(safe_in(&server), "{safe:?}");
}

#[test]
fn the_stop_flag_and_a_drop_both_end_safe() {
    let (server, device) = server(Injection::default());
    static FLAG: AtomicBool = AtomicBool::new(false);
    let flag = &FLAG;
    let mut link = Link::open(
        device.clone(),
        LinkOptions {
            stop: Some(flag),
            ..options(0.005)
        },
    )
    .expect("open");
    link.start(0.0, &[300.0]).expect("start");
    let mut m = [0.0; 2];
    link.step(1, &[300.0], &mut m).expect("step");
    assert!(!safe_in(&server));
    flag.store(true, Ordering::Relaxed);
    let stop = link.step(2, &[300.0], &mut m).expect_err("stopped");
    assert!(matches!(stop, Stopped::Signal(_)), "{stop:?}");
    assert!(safe_in(&server));
    assert_eq!(link.finish("x").safe_state.unwrap().trigger, "stop signal");

    server.shared.image().holding[0] = 1234;
    let mut link = Link::open(device, options(0.005)).expect("open");
    link.start(0.0, &[300.0]).expect("start");
    drop(link);
    assert!(safe_in(&server));
}

#[test]
fn a_device_that_is_not_there_is_named_with_what_was_tried() {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    drop(listener);
    let e = Link::open(device(port, ""), options(0.01))
        .err()
        .expect("refused")
        .to_string();
    assert!(
        e.contains(&format!("the device at 127.0.0.1:{port} (unit 1) does not answer: tried a TCP connection (timeout 200 ms)")),
        "{e}"
    );
}

#[test]
fn the_module_watchdog_is_armed_at_open_and_disarmed_after_a_normal_end() {
    let watchdog = r#"
[watchdog]
setup = [
    { table = "holding", address = 20, value = 10, description = "timeout 1 s" },
    { table = "holding", address = 21, value = 1, description = "enable" },
]
teardown = [{ table = "holding", address = 21, value = 0 }]
"#;
    let probe = device(1, watchdog);
    let image = Image::for_device(&probe);
    assert_eq!(image.holding.len(), 22);
    let server = Server::start(
        "127.0.0.1:0".parse().unwrap(),
        image,
        Injection::default(),
        false,
    )
    .expect("server");
    let device = device(server.addr.port(), watchdog);
    let mut link = Link::open(device, options(0.01)).expect("open");
    assert_eq!(&server.shared.image().holding[20..22], &[10, 1]);
    link.start(0.0, &[50.0]).expect("start");
    let report = link.finish("end of run");
    assert_eq!(report.watchdog_setup, 2);
    assert_eq!(report.safe_state.expect("safe").teardown, 1);
    assert_eq!(&server.shared.image().holding[20..22], &[10, 0]);
    assert!(safe_in(&server));
}

#[test]
fn a_device_that_accepts_but_never_answers_is_refused_before_any_write() {
    let (server, device) = server(Injection {
        stop_after: Some(0),
        ..Injection::default()
    });
    let e = Link::open(device, options(0.001))
        .err()
        .expect("refused")
        .to_string();
    assert!(
        e.contains("does not answer: connected, then FC 3 read holding 1, FC 4 read input 0..1: no reply within 250 ms"),
        "{e}"
    );
    // Only the read was tried: the command register still holds what it held.
    assert_eq!(server.shared.image().holding[0], 1234);
}
