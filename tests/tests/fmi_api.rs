//! The packaged FMUs driven through their C API as a host would: symbols, the state machine,
//! strictness, FMU states, logging, threads, and FMI 2 / FMI 3 / in-process agreement.
//! Needs `cargo xtask fmu` first (the README's test command runs it).

use fmu_host::{FMI2_FUNCTIONS, FMI3_FUNCTIONS, Fmu, Instance, Version, packaged, simulate};
use std::ffi::c_void;

const MODELS: [&str; 5] = [
    "AirMotor",
    "SpeedController",
    "AirMotorServo",
    "LinearSystem",
    "PiController",
];
const VERSIONS: [Version; 2] = [Version::Fmi2, Version::Fmi3];

fn load(model: &str, version: Version) -> Fmu {
    Fmu::load(&packaged(model, version)).unwrap_or_else(|e| panic!("{e}"))
}

fn instance<'a>(fmu: &'a Fmu, logging: bool) -> Instance<'a> {
    fmu.instantiate("test", None, logging)
        .unwrap_or_else(|log| panic!("instantiate: {:?}", log.entries()))
}

fn last_error(inst: &Instance<'_>) -> String {
    inst.log()
        .entries()
        .iter()
        .rev()
        .find(|e| e.status >= 3)
        .map(|e| e.message.clone())
        .unwrap_or_default()
}

#[test]
fn every_function_of_both_standards_is_exported() {
    for model in MODELS {
        let fmu2 = load(model, Version::Fmi2);
        let missing: Vec<_> = FMI2_FUNCTIONS
            .iter()
            .filter(|f| !fmu2.has_symbol(f))
            .collect();
        assert!(missing.is_empty(), "{model} FMI 2 lacks {missing:?}");
        let fmu3 = load(model, Version::Fmi3);
        let missing: Vec<_> = FMI3_FUNCTIONS
            .iter()
            .filter(|f| !fmu3.has_symbol(f))
            .collect();
        assert!(missing.is_empty(), "{model} FMI 3 lacks {missing:?}");
    }
}

#[test]
fn the_packaged_xml_is_the_one_generated_from_the_variable_table() {
    for model in MODELS {
        for (version, v) in [
            (Version::Fmi2, model_description::FmiVersion::Fmi2),
            (Version::Fmi3, model_description::FmiVersion::Fmi3),
        ] {
            let fmu = load(model, version);
            assert_eq!(
                fmu.xml,
                model_description::write_model_description(fmu.spec, v),
                "{model}"
            );
            let committed = std::fs::read_to_string(
                std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("../modelDescription")
                    .join(model)
                    .join(version.folder())
                    .join("modelDescription.xml"),
            )
            .expect("committed XML");
            assert_eq!(
                committed, fmu.xml,
                "{model}: committed modelDescription is stale (cargo xtask xml)"
            );
        }
    }
}

/// A varying input for each model so the runs exercise the dynamics.
fn stimulus(model: &str) -> impl Fn(f64) -> Vec<(String, f64)> + '_ {
    move |t: f64| {
        let level = |a: f64, b: f64| if ((t * 2.0) as i64) % 2 == 0 { a } else { b };
        match model {
            "AirMotor" => vec![("valve_command".into(), level(900.0, 1150.0))],
            "SpeedController" => vec![
                ("setpoint".into(), level(300.0, 500.0)),
                ("measured_adc".into(), 800.0 + 100.0 * t),
            ],
            "LinearSystem" => vec![("u".into(), level(1.0, -0.5))],
            "PiController" => vec![
                ("setpoint".into(), level(0.1, -0.1)),
                ("measurement".into(), 0.02 * t),
            ],
            _ => vec![("setpoint".into(), level(300.0, 500.0))],
        }
    }
}

fn float_outputs(fmu: &Fmu) -> Vec<&str> {
    fmu.spec
        .variables
        .iter()
        .filter(|v| {
            v.causality == model_description::Causality::Output
                && v.ty == model_description::ScalarType::Float64
        })
        .map(|v| v.name.as_str())
        .collect()
}

#[test]
fn fmi2_and_fmi3_give_bit_identical_runs() {
    for model in MODELS {
        let runs: Vec<_> = VERSIONS
            .iter()
            .map(|&v| {
                let fmu = load(model, v);
                let inst = instance(&fmu, false);
                let outputs = float_outputs(&fmu);
                simulate(&inst, 0.0, 3.0, 0.01, &stimulus(model), &outputs).expect("run")
            })
            .collect();
        assert_eq!(runs[0], runs[1], "{model}");
        assert!(runs[0].rows.len() == 301);
    }
}

#[test]
fn calls_in_the_wrong_state_or_with_bad_arguments_fail_cleanly() {
    for version in VERSIONS {
        let fmu = load("AirMotor", version);
        let inst = instance(&fmu, false);
        assert_eq!(inst.do_step(0.0, 0.01), 3, "doStep before initialisation");
        assert!(
            last_error(&inst).contains("not allowed in state Instantiated"),
            "{}",
            last_error(&inst)
        );
        assert!(
            inst.get_reals(&[fmu.vr("speed")]).is_err(),
            "get before initialisation"
        );
        // Bad values are refused before anything is written.
        let valve = fmu.vr("valve_command");
        assert_eq!(inst.set_reals(&[valve], &[f64::NAN]), 3);
        assert!(last_error(&inst).contains("not finite"));
        assert_eq!(inst.reset(), 0);
        assert_eq!(inst.set_reals(&[valve], &[5000.0]), 3);
        assert!(
            last_error(&inst).contains("above its max 4095"),
            "{}",
            last_error(&inst)
        );
        assert_eq!(inst.reset(), 0);
        assert_eq!(inst.set_reals(&[9999], &[1.0]), 3);
        assert!(last_error(&inst).contains("unknown value reference 9999"));
        assert_eq!(inst.reset(), 0);
        assert_eq!(
            inst.set_reals(&[fmu.vr("speed")], &[1.0]),
            3,
            "outputs cannot be set"
        );
        assert_eq!(inst.reset(), 0);
        assert_eq!(
            inst.get_integers(&[valve]).err(),
            None.or(Some(3)),
            "wrong type"
        );
        assert_eq!(inst.reset(), 0);
        assert_eq!(inst.initialize(0.0), 0);
        assert!(inst.get_integers(&[valve]).is_err());
        assert!(
            last_error(&inst).contains("is Real, not Integer")
                || last_error(&inst).contains("is Float64, not Int32")
        );
        assert_eq!(inst.reset(), 0);
        assert_eq!(inst.initialize(0.0), 0);
        let inertia = fmu.vr("inertia");
        assert_eq!(
            inst.set_reals(&[inertia], &[1.0e-3]),
            3,
            "fixed parameter in step mode"
        );
        assert!(last_error(&inst).contains("may be set only before exitInitializationMode"));
        assert_eq!(inst.reset(), 0);
        assert_eq!(inst.initialize(0.0), 0);
        assert_eq!(
            inst.do_step(0.5, 0.01),
            3,
            "communication point off the FMU's time"
        );
        assert!(last_error(&inst).contains("does not match the FMU's time"));
        assert_eq!(inst.reset(), 0);
        assert_eq!(inst.initialize(0.0), 0);
        assert_eq!(inst.do_step(0.0, -0.01), 3);
        assert_eq!(inst.reset(), 0);
        // NULL arrays with a count.
        assert_eq!(inst.initialize(0.0), 0);
        let status = match version {
            // SAFETY: exact signature; NULL is what is being tested.
            Version::Fmi2 => unsafe {
                let f: airmotor_fmu::fmi::fmi2::types::fmi2GetRealTYPE = fmu.symbol("fmi2GetReal");
                f(inst.handle(), std::ptr::null(), 1, std::ptr::null_mut())
            },
            // SAFETY: exact signature; NULL is what is being tested.
            Version::Fmi3 => unsafe {
                let f: airmotor_fmu::fmi::fmi3::types::fmi3GetTYPE<f64> =
                    fmu.symbol("fmi3GetFloat64");
                f(inst.handle(), std::ptr::null(), 1, std::ptr::null_mut(), 1)
            },
        };
        assert_eq!(status, 3);
        assert!(last_error(&inst).contains("NULL"));
        // A NULL instance is refused, not dereferenced.
        // SAFETY: exact signature; NULL is what is being tested.
        let null_status = unsafe {
            let f: airmotor_fmu::fmi::fmi2::types::fmi2ComponentOnlyTYPE =
                fmu.symbol(if version == Version::Fmi2 {
                    "fmi2Terminate"
                } else {
                    "fmi3Terminate"
                });
            f(std::ptr::null_mut::<c_void>())
        };
        assert_eq!(null_status, 3);
        // Unsupported functions answer an error with a reason.
        assert_eq!(inst.reset(), 0);
        assert_eq!(inst.simple("EnterEventMode"), 3);
        assert!(last_error(&inst).contains("not supported by a co-simulation FMU"));
    }
}

#[test]
fn fmi3_counts_must_match() {
    let fmu = load("AirMotor", Version::Fmi3);
    let inst = instance(&fmu, false);
    assert_eq!(inst.initialize(0.0), 0);
    let vr = [fmu.vr("speed")];
    let mut out = [0.0; 2];
    // SAFETY: exact signature; the arrays are valid for the lengths passed.
    let s = unsafe {
        let f: airmotor_fmu::fmi::fmi3::types::fmi3GetTYPE<f64> = fmu.symbol("fmi3GetFloat64");
        f(inst.handle(), vr.as_ptr(), 1, out.as_mut_ptr(), 2)
    };
    assert_eq!(s, 3);
    assert!(last_error(&inst).contains("nValues = 2 must equal nvr = 1"));
}

#[test]
fn a_foreign_token_is_refused_with_a_reason() {
    for version in VERSIONS {
        let fmu = load("AirMotor", version);
        let log =
            match fmu.instantiate("bad", Some("{00000000-0000-0000-0000-000000000000}"), false) {
                Ok(_) => panic!("instantiated with a foreign token"),
                Err(log) => log,
            };
        let entries = log.entries();
        assert!(
            entries
                .iter()
                .any(|e| e.status == 3 && e.message.contains("matches no model")),
            "{entries:?}"
        );
    }
}

#[test]
fn saved_states_continue_bit_identically_and_survive_serialisation() {
    for model in MODELS {
        for version in VERSIONS {
            let fmu = load(model, version);
            let input = stimulus(model);
            let outputs = float_outputs(&fmu);
            let vrs: Vec<u32> = outputs.iter().map(|n| fmu.vr(n)).collect();
            let step = |inst: &Instance<'_>, from: usize, to: usize| -> Vec<Vec<f64>> {
                (from..to)
                    .map(|k| {
                        let t = k as f64 * 0.01;
                        for (n, v) in input(t) {
                            assert_eq!(inst.set_real(&n, v), 0);
                        }
                        assert_eq!(inst.do_step(t, 0.01), 0);
                        inst.get_reals(&vrs).expect("get")
                    })
                    .collect()
            };
            let a = instance(&fmu, false);
            assert_eq!(a.initialize(0.0), 0);
            step(&a, 0, 100);
            let saved = a.get_state().expect("get state");
            let bytes = a.serialize(&saved).expect("serialise");
            let straight = step(&a, 100, 250);
            assert_eq!(a.set_state(&saved), 0);
            let restored = step(&a, 100, 250);
            assert_eq!(
                straight, restored,
                "{model} {version:?}: restored run differs"
            );
            // A fresh instance continues from the deserialised state.
            let b = instance(&fmu, false);
            let state = b.deserialize(&bytes).expect("deserialise");
            assert_eq!(b.set_state(&state), 0);
            assert_eq!(
                step(&b, 100, 250),
                straight,
                "{model} {version:?}: deserialised run differs"
            );
            // Damaged or foreign bytes are refused with a reason.
            let mut damaged = bytes.clone();
            damaged[20] ^= 0xff;
            assert!(b.deserialize(&damaged).is_err());
            assert!(b.deserialize(b"not a state at all").is_err());
            assert!(last_error(&b).contains("bad magic"), "{}", last_error(&b));
            let mut future = bytes.clone();
            future[16] = 99;
            assert!(b.deserialize(&future).is_err());
            assert!(
                last_error(&b).contains("format version 99"),
                "{}",
                last_error(&b)
            );
        }
    }
    let motor = load("AirMotor", Version::Fmi2);
    let servo = load("AirMotorServo", Version::Fmi2);
    let m = instance(&motor, false);
    let s = instance(&servo, false);
    let bytes = m.serialize(&m.get_state().expect("state")).expect("bytes");
    assert!(s.deserialize(&bytes).is_err());
    assert!(
        last_error(&s).contains("belongs to another model"),
        "{}",
        last_error(&s)
    );
}

#[test]
fn the_fmi2_logger_always_gets_a_percent_s_format_and_categories_are_honoured() {
    let fmu = load("AirMotorServo", Version::Fmi2);
    let inst = instance(&fmu, false);
    assert_eq!(inst.set_debug_logging(true, &["noSuchCategory"]), 3);
    assert!(last_error(&inst).contains("unknown log category `noSuchCategory`"));
    assert_eq!(inst.reset(), 0);
    assert_eq!(inst.initialize(0.0), 0);
    let before = inst.log().entries().len();
    for k in 0..100 {
        assert_eq!(inst.do_step(k as f64 * 0.01, 0.01), 0);
    }
    assert_eq!(
        inst.log().entries().len(),
        before,
        "logging is off: nothing but errors"
    );
    assert_eq!(inst.set_debug_logging(true, &["logCalls"]), 0);
    assert_eq!(inst.do_step(1.0, 0.01), 0);
    let entries = inst.log().entries();
    let calls: Vec<_> = entries
        .iter()
        .filter(|e| e.category == "logCalls")
        .collect();
    assert_eq!(calls.len(), 1, "{entries:?}");
    assert!(
        calls[0]
            .message
            .contains("fmi2DoStep(currentCommunicationPoint = 1")
    );
    assert!(entries.iter().all(|e| e.format == "%s"), "{entries:?}");
    // Categories named with logging on are the only ones on: events stay quiet.
    assert_eq!(inst.set_debug_logging(true, &[]), 0);
    assert_eq!(inst.set_debug_logging(true, &["logCalls"]), 0);
    assert_eq!(inst.set_real("setpoint", 450.0), 0);
    let before = inst.log().entries().len();
    for k in 0..200 {
        assert_eq!(inst.do_step(1.01 + k as f64 * 0.01, 0.01), 0);
    }
    let entries = &inst.log().entries()[before..];
    assert!(
        entries.iter().all(|e| e.category == "logCalls"),
        "{entries:?}"
    );
    assert_eq!(inst.set_debug_logging(true, &["logEvents"]), 0);
    assert_eq!(inst.set_real("setpoint", 0.0), 0);
    let before = inst.log().entries().len();
    for k in 0..300 {
        assert_eq!(inst.do_step(3.01 + k as f64 * 0.01, 0.01), 0);
    }
    let entries = &inst.log().entries()[before..];
    assert!(!entries.is_empty() && entries.iter().all(|e| e.category == "logEvents"));
}

#[test]
fn instances_on_many_threads_match_one_alone() {
    let fmu = load("AirMotorServo", Version::Fmi3);
    let run = |setpoint: f64| {
        let inst = instance(&fmu, false);
        let input = move |_t: f64| vec![("setpoint".to_owned(), setpoint)];
        simulate(&inst, 0.0, 2.0, 0.01, &input, &["speed", "valve_command"]).expect("run")
    };
    let alone: Vec<_> = [250.0, 450.0, 600.0, 350.0]
        .iter()
        .map(|&s| run(s))
        .collect();
    let threaded: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = [250.0, 450.0, 600.0, 350.0]
            .iter()
            .map(|&s| scope.spawn(move || run(s)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("thread"))
            .collect()
    });
    assert_eq!(alone, threaded);
}

#[test]
fn multiples_of_the_internal_step_give_the_same_trajectory() {
    let fmu = load("AirMotor", Version::Fmi2);
    let run = |h: f64, internal: f64| {
        let inst = instance(&fmu, false);
        assert_eq!(inst.set_real("internal_step", internal), 0);
        let input = |_t: f64| vec![("valve_command".to_owned(), 1000.0)];
        simulate(&inst, 0.0, 1.0, h, &input, &["speed", "chamber_pressure"]).expect("run")
    };
    let at = |r: &fmu_host::Run, t: f64| {
        let i = r
            .rows
            .iter()
            .position(|row| (row[0] - t).abs() < 1e-9)
            .expect("point");
        r.rows[i][1..].to_vec()
    };
    let reference = run(0.05, 1e-3);
    for h in [1e-3, 2e-3, 5e-3, 0.01, 0.025] {
        let r = run(h, 1e-3);
        for k in 1..=20 {
            let t = k as f64 * 0.05;
            for (a, b) in at(&r, t).iter().zip(at(&reference, t)) {
                assert!(
                    (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                    "h = {h}, t = {t}: {a} vs {b}"
                );
            }
        }
    }
    // A step that is no multiple converges to the fine-grid trajectory as the internal step shrinks.
    let truth = run(0.05, 1e-5);
    let error = |internal: f64| {
        let r = run(0.0015, internal);
        (1..=6)
            .map(|k| (at(&r, k as f64 * 0.15)[0] - at(&truth, k as f64 * 0.15)[0]).abs())
            .fold(0.0, f64::max)
    };
    let (coarse, fine) = (error(1e-3), error(1e-4));
    assert!(
        fine < coarse,
        "error {fine} at 0.1 ms is not below {coarse} at 1 ms"
    );
    assert!(fine < 1.0, "error {fine} rev/min at 0.1 ms internal step");
}
