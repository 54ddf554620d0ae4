//! Criterion benchmarks of the identification kernels through the library API:
//!
//! - `arx_fit/N`: `identify::arx::fit` (regressors built on the fly, blocked Householder QR,
//!   back-substitution, covariance from `R^-1`) of an ARX(2, 3, 1) structure (p = 5
//!   parameters) on N = 1e3, 1e4, 1e5, 1e6 samples of a simulated 2nd-order system driven by a
//!   PRBS, with noise. Goal: N = 1e6 in <= 10 ms.
//! - `rls_update/n`: one UD (Bierman) RLS update, lambda = 0.95, for n = 5, 11, 21, 35
//!   parameters (ARX(2,3), (5,6), (10,11), (17,18)); each measured iteration is 1000 updates
//!   from a fresh state over precomputed regressors, so the figure per update is the
//!   median / 1000 (criterion's throughput line). Goal: n = 5 in <= 30 ns.
//! - `rls_textbook_update/5`: the textbook update `P = (P - K x' P) / lambda`, for scale.
//! - `rls_run/5`: `identify::rls::run` over 10,000 samples (the whole run: regressors, the
//!   trajectory and error vectors, monitoring), per sample.
//!
//! `benches/peers_identify.py` times numpy on the same sizes. Short runs:
//! `cargo bench -p airmotor-sysid --bench identify -- --warm-up-time 1 --measurement-time 3`.

use airmotor_sysid::data::Dataset;
use airmotor_sysid::estimate::arx;
use airmotor_sysid::estimate::rls::{self, RlsOptions, TextbookRls, UdRls};
use airmotor_sysid::model::Orders;
use airmotor_sysid::rng::SplitMix64 as Rng;
use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

/// Updates per measured RLS iteration.
const BATCH: usize = 1000;

/// Uniform on [-0.5, 0.5) from the benchmark's generator.
fn centred(rng: &mut Rng) -> f64 {
    rng.unit() - 0.5
}

/// `n` samples of `y(t) = 1.5 y(t-1) - 0.7 y(t-2) + u(t-1) + 0.5 u(t-2) + e(t)` driven by a
/// PRBS in {-1, 1} holding each level for 1..=4 samples, `e` uniform with std ~0.03.
fn data(n: usize, seed: u64) -> Dataset {
    let mut rng = Rng::from_state(seed);
    let mut u = Vec::with_capacity(n);
    let mut level = 1.0;
    while u.len() < n {
        let len = 1 + (rng.next_u64() % 4) as usize;
        if rng.next_u64() & 1 == 0 {
            level = -level;
        }
        u.extend(std::iter::repeat_n(level, len.min(n - u.len())));
    }
    let mut y = vec![0.0; n];
    for t in 2..n {
        y[t] =
            1.5 * y[t - 1] - 0.7 * y[t - 2] + u[t - 1] + 0.5 * u[t - 2] + 0.1 * centred(&mut rng);
    }
    Dataset::new(u, y).expect("finite data")
}

/// `Orders` of an ARX structure.
fn orders(na: usize, nb: usize) -> Orders {
    Orders {
        na,
        nb,
        nk: 1,
        ..Orders::default()
    }
}

fn arx_fit(c: &mut Criterion) {
    let mut group = c.benchmark_group("arx_fit");
    for n in [1_000usize, 10_000, 100_000, 1_000_000] {
        let d = data(n, 1);
        let o = orders(2, 3);
        if n >= 100_000 {
            group.sample_size(20);
        }
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &d, |b, d| {
            b.iter(|| arx::fit(black_box(d), o).expect("fit"))
        });
    }
    group.finish();
}

/// `BATCH` regressor rows (flat, `n` per row) and outputs of an ARX(na, nb) structure.
fn rows(na: usize, nb: usize) -> (Vec<f64>, Vec<f64>) {
    let d = data(BATCH + na.max(nb) + 1, 2);
    let (phi, y) = arx::regressors(&d, orders(na, nb));
    let n = na + nb;
    let mut flat = Vec::with_capacity(BATCH * n);
    for r in 0..BATCH {
        flat.extend(phi.row(r).iter());
    }
    (flat, y.as_slice()[..BATCH].to_vec())
}

fn rls_update(c: &mut Criterion) {
    let mut group = c.benchmark_group("rls_update");
    group.throughput(Throughput::Elements(BATCH as u64));
    for (na, nb) in [(2usize, 3usize), (5, 6), (10, 11), (17, 18)] {
        let n = na + nb;
        let (x, y) = rows(na, nb);
        let fresh = UdRls::new(n, 0.95, 1e3).expect("state");
        // The run stays finite and clear of subnormals (their slow path would distort timing).
        let mut check = fresh.clone();
        for (xi, &yi) in x.chunks_exact(n).zip(&y) {
            check.update(xi, yi);
        }
        assert!(
            check.d().iter().all(|&d| d.is_finite() && d > 1e-250),
            "n = {n}: {:?}",
            check.d()
        );
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            b.iter_batched_ref(
                || fresh.clone(),
                |s| {
                    for (xi, &yi) in x.chunks_exact(n).zip(&y) {
                        black_box(s.update(black_box(xi), yi));
                    }
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();

    let mut group = c.benchmark_group("rls_textbook_update");
    group.throughput(Throughput::Elements(BATCH as u64));
    let (x, y) = rows(2, 3);
    let fresh = TextbookRls::new(5, 0.95, 1e3).expect("state");
    group.bench_function(BenchmarkId::from_parameter(5), |b| {
        b.iter_batched_ref(
            || fresh.clone(),
            |s| {
                for (xi, &yi) in x.chunks_exact(5).zip(&y) {
                    black_box(s.update(black_box(xi), yi));
                }
            },
            BatchSize::SmallInput,
        )
    });
    group.finish();

    let mut group = c.benchmark_group("rls_run");
    let d = data(10_000, 3);
    group.throughput(Throughput::Elements(d.len() as u64));
    let opts = RlsOptions::new(orders(2, 3));
    group.bench_function(BenchmarkId::from_parameter(5), |b| {
        b.iter(|| rls::run(black_box(&d), &opts).expect("run"))
    });
    group.finish();
}

criterion_group!(benches, arx_fit, rls_update);
criterion_main!(benches);
