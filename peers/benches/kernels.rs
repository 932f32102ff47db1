//! The generated kernels against the peers a user would otherwise pick, side by
//! side in one run: SymPy's cse + Rust printer for f₂, g and f₂ with g, and
//! forward-mode automatic differentiation (num-dual) for the Jacobians. Each
//! generated function is measured twice: the free function taking `&Params`
//! and the `Model` method with the parameter-only values precomputed.
//!
//! `cargo bench -p wip-peers --bench kernels`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use wip_dynamics::{Model, Params, State, Torques};
use wip_peers::{jacobians_by_dual_numbers, sympy};

fn point() -> (Params, State, Torques) {
    let x = State::from([0.3, -0.2, 0.7, 0.12, -0.4, 1.3, 0.25]);
    (Params::table_i(), x, Torques::new(2.5, -1.5))
}

fn kernels(c: &mut Criterion) {
    let (p, x, u) = point();
    let model = Model::new(&p).expect("Table I is valid");
    let sympy_arguments = |x: &State| {
        let (s, c) = x[3].sin_cos();
        (s, c, x[4], x[5], x[6])
    };

    let mut group = c.benchmark_group("f2");
    group.bench_function("wip-dynamics f2(&Params)", |b| {
        b.iter(|| wip_dynamics::f2(black_box(&p), black_box(&x)))
    });
    group.bench_function("wip-dynamics Model::f2", |b| {
        b.iter(|| black_box(&model).f2(black_box(&x)))
    });
    group.bench_function("SymPy cse + rust_code", |b| {
        b.iter(|| {
            let (s, c, ad, v, td) = sympy_arguments(black_box(&x));
            sympy::f2(black_box(&p), s, c, ad, v, td)
        })
    });
    group.finish();

    let mut group = c.benchmark_group("g");
    group.bench_function("wip-dynamics g(&Params)", |b| {
        b.iter(|| wip_dynamics::g(black_box(&p), black_box(&x)))
    });
    group.bench_function("wip-dynamics Model::g", |b| {
        b.iter(|| black_box(&model).g(black_box(&x)))
    });
    // SymPy's g reads cos α only, so its caller computes no sine either.
    group.bench_function("SymPy cse + rust_code", |b| {
        b.iter(|| sympy::g(black_box(&p), 0.0, black_box(&x)[3].cos(), 0.0, 0.0, 0.0))
    });
    group.finish();

    let mut group = c.benchmark_group("f2_and_g");
    group.bench_function("wip-dynamics f2_and_g(&Params)", |b| {
        b.iter(|| wip_dynamics::f2_and_g(black_box(&p), black_box(&x)))
    });
    group.bench_function("wip-dynamics Model::f2_and_g", |b| {
        b.iter(|| black_box(&model).f2_and_g(black_box(&x)))
    });
    group.bench_function("SymPy cse + rust_code", |b| {
        b.iter(|| {
            let (s, c, ad, v, td) = sympy_arguments(black_box(&x));
            sympy::f2_and_g(black_box(&p), s, c, ad, v, td)
        })
    });
    group.bench_function("wip-dynamics general::f2_and_g (solved at run time)", |b| {
        let general = wip_dynamics::general::Params::from(p);
        b.iter(|| wip_dynamics::general::f2_and_g(black_box(&general), black_box(&x)))
    });
    group.finish();

    let mut group = c.benchmark_group("jacobians");
    group.bench_function("wip-dynamics jacobians(&Params)", |b| {
        b.iter(|| wip_dynamics::jacobians(black_box(&p), black_box(&x), black_box(&u)))
    });
    group.bench_function("wip-dynamics Model::jacobians", |b| {
        b.iter(|| black_box(&model).jacobians(black_box(&x), black_box(&u)))
    });
    group.bench_function("num-dual forward AD of SymPy's x'", |b| {
        b.iter(|| jacobians_by_dual_numbers(black_box(&p), black_box(&x), black_box(&u)))
    });
    group.bench_function("wip-dynamics general::jacobians", |b| {
        let general = wip_dynamics::general::Params::from(p);
        b.iter(|| {
            wip_dynamics::general::jacobians(black_box(&general), black_box(&x), black_box(&u))
        })
    });
    group.finish();
}

criterion_group!(benches, kernels);
criterion_main!(benches);
