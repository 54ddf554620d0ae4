//! Criterion benchmarks of the FMUs through their exported FMI 2.0 C functions, called
//! in-process (no archive, no dynamic loading: the same code the `.so` exports):
//!
//! - `fmi2DoStep/AirMotor/10ms`: one 10 ms communication step of the plant (1 ms internal step);
//! - `prbs_1000x10ms/AirMotor`: a whole 1000-sample experiment at 10 ms - instantiate,
//!   initialise, then per step set `valve_command` from a maximum-length LFSR (900 / 1050 counts),
//!   `fmi2DoStep` and read `speed` - terminate and free;
//! - `prbs_1000x10ms/AirMotorServo`: the same with the closed loop, `setpoint` 400 / 500 rev/min.
//!
//! `benches/fmpy_prbs.py` runs the same experiments through FMPy; `benches/run.sh` runs both
//! and writes BENCHMARKS.md. Short runs: `cargo bench -p airmotor-fmu --bench do_step --
//! --warm-up-time 1 --measurement-time 3`.

use airmotor_fmu::fmi::fmi2::{
    FMI2_CO_SIMULATION, FMI2_FALSE, FMI2_TRUE, fmi2Component, fmi2DoStep,
    fmi2EnterInitializationMode, fmi2ExitInitializationMode, fmi2FreeInstance, fmi2GetReal,
    fmi2Instantiate, fmi2SetReal, fmi2SetupExperiment, fmi2Terminate,
};
use airmotor_fmu::models::spec_of;
use criterion::{Criterion, criterion_group, criterion_main};
use std::ffi::CString;
use std::hint::black_box;

/// Communication step of every benchmark (s).
const H: f64 = 0.01;
/// Samples of a PRBS experiment.
const SAMPLES: u32 = 1000;
/// fmi2OK.
const OK: i32 = 0;

/// A 16-bit Galois LFSR with the maximum-length polynomial x^16 + x^14 + x^13 + x^11 + 1
/// (mask 0xB400, period 65535); `benches/fmpy_prbs.py` has the same one.
struct Lfsr(u16);

impl Lfsr {
    fn new() -> Lfsr {
        Lfsr(0xACE1)
    }

    fn next_bit(&mut self) -> bool {
        let bit = self.0 & 1 == 1;
        self.0 >>= 1;
        if bit {
            self.0 ^= 0xB400;
        }
        bit
    }
}

/// One initialised co-simulation instance; terminated and freed on drop.
struct Slave {
    c: fmi2Component,
    time: f64,
    steps: u64,
}

impl Slave {
    fn new(model: &str) -> Slave {
        let token = CString::new(spec_of(model).expect("a model of the library").token())
            .expect("the token has no NUL");
        // SAFETY: valid NUL-terminated strings; NULL callbacks and resource location are allowed.
        let c = unsafe {
            fmi2Instantiate(
                c"bench".as_ptr(),
                FMI2_CO_SIMULATION,
                token.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate({model}) failed");
        // SAFETY: `c` is a live instance from fmi2Instantiate.
        unsafe {
            assert_eq!(
                fmi2SetupExperiment(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
                OK
            );
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            assert_eq!(fmi2ExitInitializationMode(c), OK);
        }
        Slave {
            c,
            time: 0.0,
            steps: 0,
        }
    }

    fn set(&self, vr: u32, value: f64) {
        // SAFETY: one value reference and one value, both valid for the call.
        let status = unsafe { fmi2SetReal(self.c, &vr, 1, &value) };
        assert_eq!(status, OK, "fmi2SetReal");
    }

    fn get(&self, vr: u32) -> f64 {
        let mut value = f64::NAN;
        // SAFETY: one value reference and room for one value.
        let status = unsafe { fmi2GetReal(self.c, &vr, 1, &mut value) };
        assert_eq!(status, OK, "fmi2GetReal");
        value
    }

    /// One step of `H` from the current communication point (t_n = n H, no drift).
    fn step(&mut self) {
        // SAFETY: `self.c` is a live, initialised instance.
        let status = unsafe { fmi2DoStep(self.c, self.time, H, FMI2_TRUE) };
        assert_eq!(status, OK, "fmi2DoStep at t = {}", self.time);
        self.steps += 1;
        self.time = self.steps as f64 * H;
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        // SAFETY: `self.c` is live until fmi2FreeInstance, called once here.
        unsafe {
            fmi2Terminate(self.c);
            fmi2FreeInstance(self.c);
        }
    }
}

fn vr(model: &str, name: &str) -> u32 {
    spec_of(model)
        .and_then(|s| s.value_reference(name))
        .unwrap_or_else(|| panic!("{model} declares no `{name}`"))
}

/// A whole PRBS experiment; returns the sum of the speeds read so nothing is optimised away.
fn prbs_experiment(model: &str, input: &str, low: f64, high: f64) -> f64 {
    let (u, y) = (vr(model, input), vr(model, "speed"));
    let mut slave = Slave::new(model);
    let mut lfsr = Lfsr::new();
    let mut sum = 0.0;
    for _ in 0..SAMPLES {
        slave.set(u, if lfsr.next_bit() { high } else { low });
        slave.step();
        sum += slave.get(y);
    }
    sum
}

fn do_step(c: &mut Criterion) {
    let mut slave = Slave::new("AirMotor");
    slave.set(vr("AirMotor", "valve_command"), 1000.0);
    // Leave the start-up transient, so the step measured is a running motor's.
    for _ in 0..100 {
        slave.step();
    }
    c.bench_function("fmi2DoStep/AirMotor/10ms", |b| b.iter(|| slave.step()));
    black_box(slave.get(vr("AirMotor", "speed")));
}

fn prbs(c: &mut Criterion) {
    let mut group = c.benchmark_group("prbs_1000x10ms");
    group.sample_size(20);
    group.bench_function("AirMotor", |b| {
        b.iter(|| black_box(prbs_experiment("AirMotor", "valve_command", 900.0, 1050.0)))
    });
    group.bench_function("AirMotorServo", |b| {
        b.iter(|| black_box(prbs_experiment("AirMotorServo", "setpoint", 400.0, 500.0)))
    });
    group.finish();
}

criterion_group!(benches, do_step, prbs);
criterion_main!(benches);
