//! Criterion benchmarks of ANFIS hybrid learning (`identify::narx::anfis`):
//!
//! - `anfis_epoch/500`: one hybrid epoch (forward pass, consequents by Householder least
//!   squares over 500 rows x 27 columns, analytic premise gradient, step) of a first-order
//!   Sugeno ANFIS with 2 inputs and a 3 x 3 grid partition (9 rules, Gaussian MFs), each
//!   measured epoch from the same initial premises. Goal: <= 0.5 ms (anfis-toolbox in Python
//!   takes ~14 ms for the same epoch).
//! - `anfis_fit/500`: `anfis::fit` with 100 epochs on the same data (initialisation, the
//!   epochs, the best model kept, the final MSE).
//!
//! Data, so that a Python peer can do the same job: N = 500 rows; splitmix64 seeded with 1
//! (state += 0x9E3779B97F4A7C15, the usual mix), each draw `u = (next >> 11) / 2^53` in [0, 1);
//! row r takes x1 = 2u - 1, then x2 = 2u - 1 (two consecutive draws); the target is the static
//! map `y = sin(pi x1) x2`. Grid MFs: centres -1, 0, 1 on each input (the data's range, which is
//! within [-1, 1)), sigma = 0.5 / sqrt(2 ln 2) so neighbours cross at 0.5; initial step 0.01.
//!
//! Short runs:
//! `cargo bench -p airmotor-sysid --bench narx_anfis -- --warm-up-time 1 --measurement-time 3`.

use airmotor_sysid::estimate::narx::anfis::{self, AnfisOptions, Hybrid, PartitionChoice};
use airmotor_sysid::estimate::narx::{Context, Design};
use airmotor_sysid::rng::SplitMix64 as Rng;
use airmotor_sysid::util::progress::Quiet;
use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::{DMatrix, DVector};
use std::hint::black_box;

/// Rows of the benchmark problem.
const N: usize = 500;

/// Uniform on [-1, 1) from the benchmark's generator.
fn symmetric(rng: &mut Rng) -> f64 {
    2.0 * rng.unit() - 1.0
}

/// `n` rows of `y = sin(pi x1) x2` with `x1, x2` uniform on [-1, 1) (see the top comment).
fn data(n: usize) -> Design {
    let mut rng = Rng::from_state(1);
    let mut flat = Vec::with_capacity(2 * n);
    for _ in 0..n {
        flat.push(symmetric(&mut rng));
        flat.push(symmetric(&mut rng));
    }
    let x = DMatrix::from_row_slice(n, 2, &flat);
    let y = DVector::from_fn(n, |r, _| {
        (std::f64::consts::PI * x[(r, 0)]).sin() * x[(r, 1)]
    });
    Design {
        x,
        y,
        rows: (0..n).collect(),
    }
}

/// Grid 3 x 3, 100 epochs, step 0.01.
fn options() -> AnfisOptions {
    AnfisOptions {
        mfs: 3,
        partition: PartitionChoice::Grid,
        epochs: 100,
        ..AnfisOptions::default()
    }
}

fn anfis_epoch(c: &mut Criterion) {
    let design = data(N);
    let opts = options();
    let mut quiet = Quiet;
    let mut ctx = Context::new(1, &mut quiet);
    let fresh = Hybrid::new(&design, &opts, &mut ctx).expect("workspace");
    assert_eq!(fresh.rules(), 9);
    let mut group = c.benchmark_group("anfis_epoch");
    group.bench_function(BenchmarkId::from_parameter(N), |b| {
        b.iter_batched_ref(
            || fresh.clone(),
            |h| black_box(h.epoch()),
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

fn anfis_fit(c: &mut Criterion) {
    let design = data(N);
    let opts = options();
    {
        let mut quiet = Quiet;
        let mut ctx = Context::new(1, &mut quiet);
        let (_, t) = anfis::fit(&design, &opts, &mut ctx).expect("fit");
        eprintln!(
            "anfis_fit/{N}: {} epochs ({:?}), MSE {:.3e} -> {:.3e}",
            t.epochs, t.stop, t.history[0], t.error
        );
    }
    let mut group = c.benchmark_group("anfis_fit");
    group.sample_size(20);
    group.bench_function(BenchmarkId::from_parameter(N), |b| {
        b.iter(|| {
            let mut quiet = Quiet;
            let mut ctx = Context::new(1, &mut quiet);
            anfis::fit(black_box(&design), &opts, &mut ctx).expect("fit")
        })
    });
    group.finish();
}

criterion_group!(benches, anfis_epoch, anfis_fit);
criterion_main!(benches);
