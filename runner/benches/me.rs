//! Criterion benchmarks of model exchange: the runner's solvers driving the C test FMUs
//! BouncingBall and VanDerPol (FMI 3, `tests/c_fmus/`) over their default experiments
//! (3 s and 20 s, outputs every 0.01 s and 0.1 s), end to end through `simulate` (open the
//! archive, instantiate, integrate with events, write the CSV):
//!
//! - `me_bouncing_ball/{dopri5,bdf2}`: relative tolerance 1e-6; the bounces are state events
//!   located on the dense output;
//! - `me_bouncing_ball/euler_1e-3`: explicit Euler with a 1 ms step;
//! - `me_van_der_pol/{dopri5,bdf2}` and `/euler_1e-3`: the same on the oscillator.
//!
//! Each benchmark prints the solver's work once (steps, evaluations, events) so that the
//! figures divide into a cost per step and per event; `benches/peers_me.py` times FMPy's
//! CVode and Euler on the same FMUs and `benches/report_me.py` writes the BENCHMARKS.md
//! section. Short runs: `cargo bench -p airmotor-runner --bench me -- --warm-up-time 1
//! --measurement-time 3`.

use airmotor_runner::import::{Interface, Log};
use airmotor_runner::me::SolverOptions;
use airmotor_runner::simulate::{SimulateOptions, simulate};
use airmotor_runner::solver::SolverKind;
use criterion::{Criterion, criterion_group, criterion_main};
use std::sync::Arc;

fn options(solver: SolverKind, out: std::path::PathBuf) -> SimulateOptions {
    let (relative_tolerance, max_step) = match solver {
        SolverKind::Euler => (None, Some(1e-3)),
        _ => (Some(1e-6), None),
    };
    SimulateOptions {
        output_file: Some(out),
        interface: Interface::Me,
        solver: SolverOptions {
            solver,
            relative_tolerance,
            max_step,
        },
        ..Default::default()
    }
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("dir");
    for (group, name) in [
        ("me_bouncing_ball", "fmi3/BouncingBall"),
        ("me_van_der_pol", "fmi3/VanDerPol"),
    ] {
        let path = fmu_host::fixtures::c_fmu(name);
        let mut g = c.benchmark_group(group);
        g.sample_size(20);
        for (id, solver) in [
            ("dopri5", SolverKind::Dopri5),
            ("bdf2", SolverKind::Bdf2),
            ("euler_1e-3", SolverKind::Euler),
        ] {
            let out = dir.path().join(format!("{group}_{id}.csv"));
            let o = options(solver, out);
            let done = simulate(&path, &o, Arc::new(Log::new(false))).expect("simulate");
            let me = done.me.expect("model exchange");
            // One line per experiment for benches/report_me.py.
            println!(
                "ME-WORK {group}/{id} steps={} rejected={} evaluations={} events={} rows={}",
                me.solver.steps,
                me.solver.rejected,
                me.solver.evaluations,
                me.time_events + me.state_events + me.step_events,
                done.rows
            );
            g.bench_function(id, |b| {
                b.iter(|| simulate(&path, &o, Arc::new(Log::new(false))).expect("simulate"))
            });
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
