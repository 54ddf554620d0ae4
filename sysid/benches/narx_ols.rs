//! Criterion benchmarks of orthogonal least squares selection and the RBF network built on it,
//! through the library API. The data are the same in every benchmark: `n + 4` samples of the
//! simulated nonlinear (bilinear) system
//!
//! ```text
//! y(t) = 0.6 y(t-1) - 0.2 y(t-2) + 0.5 u(t-1) + 0.3 u(t-2) - 0.2 y(t-1) u(t-1)
//!        + 0.1 u(t-1)^2 + e(t)
//! ```
//!
//! with `u` uniform on [-1, 1), `e` uniform with std ~0.02 (splitmix64, seed 1, `y(0..3) = 0`),
//! and the NARX design `ny = 3, nu = 4, nk = 1`: n rows of the 7 regressors
//! `x = [y(t-1), y(t-2), y(t-3), u(t-1), u(t-2), u(t-3), u(t-4)]`, target `y(t)`.
//!
//! - `ols_select/n` (n = 500, 100,000): `narx::ols::forward_select` over the 35 candidate
//!   columns made of the 35 monomials of degree 1 and 2 of `x` (no constant): first the 7
//!   linear terms `x1 .. x7`, then the 28 products `x_i x_j`, `i <= j`, in the order
//!   `x1 x1, x1 x2, .., x1 x7, x2 x2, .., x7 x7`; exactly 10 terms (tolerance 0, max 10),
//!   the candidate matrix built outside the measurement. Goal: n = 1e5 in <= 50 ms on two
//!   cores. The Python peer (SysIdentPy FROLS with 10 terms fixed, same 35 candidates) does the
//!   same job.
//! - `rbf_fit/ols/500`: `narx::rbf::fit` with the spec `rbf:` defaults (OLS centre selection
//!   among all 500 training rows, 10 Gaussian units, spread 1, bias first) on n = 500.
//!
//! Short runs:
//! `cargo bench -p airmotor-sysid --bench narx_ols -- --warm-up-time 1 --measurement-time 3`.

use airmotor_sysid::data::Dataset;
use airmotor_sysid::estimate::narx::ols::{self, OlsStop};
use airmotor_sysid::estimate::narx::rbf::{self, RbfOptions};
use airmotor_sysid::estimate::narx::{Context, Design, Keys};
use airmotor_sysid::model::narx::Lags;
use airmotor_sysid::rng::SplitMix64 as Rng;
use airmotor_sysid::util::progress::Quiet;
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::DMatrix;
use std::hint::black_box;

/// Uniform on [-0.5, 0.5) from the benchmark's generator.
fn centred(rng: &mut Rng) -> f64 {
    rng.unit() - 0.5
}

/// The NARX design (`ny = 3, nu = 4, nk = 1`) of `n` rows of the bilinear system above.
fn design(n: usize) -> Design {
    let mut rng = Rng::from_state(1);
    let len = n + 4;
    let u: Vec<f64> = (0..len).map(|_| 2.0 * centred(&mut rng)).collect();
    let mut y = vec![0.0; len];
    for t in 3..len {
        y[t] = 0.6 * y[t - 1] - 0.2 * y[t - 2] + 0.5 * u[t - 1] + 0.3 * u[t - 2]
            - 0.2 * y[t - 1] * u[t - 1]
            + 0.1 * u[t - 1] * u[t - 1]
            + 0.07 * centred(&mut rng);
    }
    let data = Dataset::new(u, y).expect("finite data");
    let lags = Lags {
        ny: 3,
        nu: 4,
        nk: 1,
        ne: 0,
    };
    let d = Design::build(&data, &lags, &[]).expect("design");
    assert_eq!(d.len(), n);
    d
}

/// The 35 candidates: `x1 .. x7`, then `x_i x_j` for `i <= j` in row-major order.
fn candidates(x: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, d) = x.shape();
    let mut p = DMatrix::zeros(n, d + d * (d + 1) / 2);
    let mut c = 0;
    for i in 0..d {
        p.set_column(c, &x.column(i));
        c += 1;
    }
    for i in 0..d {
        for j in i..d {
            p.set_column(c, &x.column(i).component_mul(&x.column(j)));
            c += 1;
        }
    }
    p
}

fn ols_select(c: &mut Criterion) {
    let mut group = c.benchmark_group("ols_select");
    let stop = OlsStop {
        tolerance: 0.0,
        max_terms: 10,
    };
    for n in [500usize, 100_000] {
        let d = design(n);
        let p = candidates(&d.x);
        let s = ols::forward_select(&p, &d.y, &stop).expect("select");
        assert_eq!(s.terms.len(), 10, "{s:?}");
        if n >= 100_000 {
            group.sample_size(20);
        }
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &(p, d.y), |b, (p, y)| {
            b.iter(|| ols::forward_select(black_box(p), black_box(y), &stop).expect("select"))
        });
    }
    group.finish();
}

fn rbf_fit(c: &mut Criterion) {
    let mut group = c.benchmark_group("rbf_fit");
    let d = design(500);
    let keys = Keys {
        spec: "rbf:".into(),
        pairs: Vec::new(),
    };
    let opts = RbfOptions::parse(&keys).expect("options");
    group.bench_with_input(BenchmarkId::new("ols", 500), &d, |b, d| {
        b.iter(|| {
            let mut quiet = Quiet;
            let mut ctx = Context::new(1, &mut quiet);
            rbf::fit(black_box(d), &opts, &mut ctx).expect("fit")
        })
    });
    group.finish();
}

criterion_group!(benches, ols_select, rbf_fit);
criterion_main!(benches);
