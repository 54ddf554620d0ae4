//! Criterion benchmarks of the GRNN and MLP NARX trainers through the library API, all on the
//! same N = 500 rows:
//!
//! - `grnn_loo/500`: one `grnn::loo_mse` at spread 0.3 (the pairwise squared distances, each
//!   row's nearest neighbour, then the leave-one-out prediction of every row).
//! - `grnn_fit_loo/500`: `grnn::fit` with `spread=loo` (distances once, 30 grid spreads from
//!   0.1 to 100 times the median nearest-neighbour distance, 20 golden-section evaluations).
//! - `mlp_lm/500`: `mlp::fit`, hidden=10 tansig (61 weights), Levenberg-Marquardt, exactly 50
//!   epochs (val=0, goal=0, patience=1000 so nothing stops it earlier), seed 1.
//! - `mlp_adam/500`: the same network by Adam, 50 epochs of minibatches of 64 (8 steps per
//!   epoch, the last of 52 rows), lr=1e-3, val=0, seed 1.
//!
//! The data, for a peer to rebuild exactly: splitmix64 (as in `benches/identify.rs`) seeded
//! with 1; `next_u64` below; `centred() = (next_u64() >> 11) / 2^53 - 0.5`. The input `u` (502
//! samples) is made of runs: `len = 1 + next_u64() % 4`, then `level = 2 * centred()`, and the
//! level repeats `len` times (the last run cut at 502). Then, with `y[0] = y[1] = 0`, for
//! `t = 2..502` in order:
//! `y[t] = 0.6 y[t-1] - 0.2 y[t-2] + 0.8 tanh(1.5 u[t-1]) + 0.3 u[t-2] y[t-1] + 0.1 centred()`.
//! The design has one row per `t = 2..502` (500 rows) with the 4 regressors
//! `[y(t-1), y(t-2), u(t-1), u(t-2)]` (ny = 2, nu = 2, nk = 1) and target `y(t)`; no scaling.
//! The MLP's initial weights come from the project's seeded generator, so a peer times the same
//! work (61 weights, 500 x 61 Jacobian) but not the same numbers.
//!
//! Short runs:
//! `cargo bench -p airmotor-sysid --bench narx_grnn_mlp -- --warm-up-time 1 --measurement-time 3`.

use airmotor_sysid::data::Dataset;
use airmotor_sysid::estimate::narx::grnn::{self, GrnnOptions};
use airmotor_sysid::estimate::narx::mlp::{self, MlpOptions, Train};
use airmotor_sysid::estimate::narx::{Context, Design};
use airmotor_sysid::model::narx::{Lags, Stop};
use airmotor_sysid::rng::SplitMix64 as Rng;
use airmotor_sysid::util::progress::Quiet;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;

/// Rows of every benchmark.
const ROWS: usize = 500;

/// Uniform on [-0.5, 0.5) from the benchmark's generator.
fn centred(rng: &mut Rng) -> f64 {
    rng.unit() - 0.5
}

/// The 500-row design of the simulated nonlinear NARX system (see the top comment).
fn design() -> Design {
    let n = ROWS + 2;
    let mut rng = Rng::from_state(1);
    let mut u = Vec::with_capacity(n);
    while u.len() < n {
        let len = 1 + (rng.next_u64() % 4) as usize;
        let level = 2.0 * centred(&mut rng);
        u.extend(std::iter::repeat_n(level, len.min(n - u.len())));
    }
    let mut y = vec![0.0; n];
    for t in 2..n {
        y[t] = 0.6 * y[t - 1] - 0.2 * y[t - 2]
            + 0.8 * (1.5 * u[t - 1]).tanh()
            + 0.3 * u[t - 2] * y[t - 1]
            + 0.1 * centred(&mut rng);
    }
    let data = Dataset::new(u, y).expect("finite data");
    let lags = Lags {
        ny: 2,
        nu: 2,
        nk: 1,
        ne: 0,
    };
    let d = Design::build(&data, &lags, &[]).expect("design");
    assert_eq!(d.len(), ROWS);
    d
}

/// hidden=10, fixed 50 epochs, no validation, no goal, by `train`.
fn mlp_options(train: Train) -> MlpOptions {
    MlpOptions {
        hidden: vec![10],
        train,
        epochs: Some(50),
        goal: 0.0,
        val: 0.0,
        patience: 1000,
        ..MlpOptions::default()
    }
}

fn grnn_benches(c: &mut Criterion) {
    let d = design();
    let mut group = c.benchmark_group("grnn_loo");
    group.bench_function(BenchmarkId::from_parameter(ROWS), |b| {
        b.iter(|| grnn::loo_mse(black_box(&d), black_box(0.3)))
    });
    group.finish();

    let mut group = c.benchmark_group("grnn_fit_loo");
    group.sample_size(10);
    let opts = GrnnOptions::default();
    group.bench_function(BenchmarkId::from_parameter(ROWS), |b| {
        b.iter(|| grnn::fit(black_box(&d), &opts, &mut Context::new(1, &mut Quiet)).expect("fit"))
    });
    group.finish();
}

fn mlp_benches(c: &mut Criterion) {
    let d = design();
    for (name, train) in [("mlp_lm", Train::Lm), ("mlp_adam", Train::Adam)] {
        let opts = mlp_options(train);
        let (_, t) = mlp::fit(&d, &opts, &mut Context::new(1, &mut Quiet)).expect("fit");
        assert_eq!((t.epochs, t.stop), (50, Stop::EpochLimit), "{name}");
        let mut group = c.benchmark_group(name);
        group.sample_size(10);
        group.bench_function(BenchmarkId::from_parameter(ROWS), |b| {
            b.iter(|| {
                mlp::fit(black_box(&d), &opts, &mut Context::new(1, &mut Quiet)).expect("fit")
            })
        });
        group.finish();
    }
}

criterion_group!(benches, grnn_benches, mlp_benches);
criterion_main!(benches);
