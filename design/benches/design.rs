//! Benchmarks of one pole-assignment design (criterion): the Sylvester solve alone, the
//! robustness figures on 2048 frequencies alone, and both together (`place` + `analyse`), for
//! the medium region's second-order model and a third-order model with two samples of delay.
//! `benches/peers_design.py` times python-control and numpy on the same jobs.

use airmotor_design::placement::{Plant, RstTargets, TMode, place};
use airmotor_design::robust::{GRID, analyse};
use airmotor_design::targets::{Dominant, PoleTargets};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

/// The medium region's ARX(2,2,1) model of the default plant, 10 ms samples.
fn medium() -> Plant {
    Plant {
        a: vec![-1.774_097, 0.778_096_4],
        b: vec![-7.859_140e-4, 4.149_995e-3],
        nk: 1,
        c: vec![],
        ts: 0.01,
    }
}

/// A third-order model with three B coefficients and two samples of delay.
fn third_order() -> Plant {
    Plant {
        a: vec![-2.2, 1.6, -0.38],
        b: vec![0.01, 0.02, -0.004],
        nk: 2,
        c: vec![],
        ts: 0.05,
    }
}

fn targets() -> RstTargets {
    RstTargets {
        poles: PoleTargets {
            dominant: Dominant::Frequency {
                natural_frequency: 4.0,
                damping: 0.9,
            },
            auxiliary: vec![0.8, 0.8],
            auxiliary_time_constants: vec![],
        },
        t: TMode::Static,
        observer: false,
    }
}

fn bench(c: &mut Criterion) {
    let t = targets();
    for (name, plant) in [("arx221", medium()), ("arx332_nk2", third_order())] {
        let mut g = c.benchmark_group(format!("design/{name}"));
        g.bench_function("sylvester", |b| {
            b.iter(|| place(black_box(&plant), black_box(&t), 8).expect("coprime"))
        });
        let d = place(&plant, &t, 8).expect("coprime");
        let (a, bd) = (plant.a_poly(), plant.bd_poly());
        g.bench_function("margins_2048", |b| {
            b.iter(|| {
                analyse(
                    black_box(&a),
                    black_box(&bd),
                    &d.rst.r,
                    &d.rst.s,
                    plant.ts,
                    GRID,
                )
            })
        });
        g.bench_function("design_and_margins_2048", |b| {
            b.iter(|| {
                let d = place(black_box(&plant), black_box(&t), 8).expect("coprime");
                analyse(&a, &bd, &d.rst.r, &d.rst.s, plant.ts, GRID)
            })
        });
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
