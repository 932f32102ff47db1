//! The 35 s closed-loop run of Fig. 7 (position controller, one RK4 step per
//! sample) at the built-in 200 Hz and at 1 kHz, and the 30 s Fig. 3 run with
//! c_z = 3R at the built-in 1 kHz, in one criterion run.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use wip_sim::run::run;
use wip_sim::scenario::{fig3, fig7};
use wip_sim::simulate::Integrator;

fn closed_loop(c: &mut Criterion) {
    let fig7 = fig7().runs.remove(0);
    let mut fig7_fast = fig7.clone();
    fig7_fast.simulation.sample_period = 1e-3;
    fig7_fast.simulation.integrator = Integrator::Rk4 { step: 1e-3 };
    let fig3 = fig3().runs.remove(1);
    c.bench_function("fig7 35 s at 200 Hz", |b| {
        b.iter(|| run(black_box(&fig7)).map(|r| r.samples.len()))
    });
    c.bench_function("fig7 35 s at 1 kHz", |b| {
        b.iter(|| run(black_box(&fig7_fast)).map(|r| r.samples.len()))
    });
    c.bench_function("fig3 c_z = 3R 30 s at 1 kHz", |b| {
        b.iter(|| run(black_box(&fig3)).map(|r| r.samples.len()))
    });
}

criterion_group!(benches, closed_loop);
criterion_main!(benches);
