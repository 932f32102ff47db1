//! The whole verification (every check of `wip_verify::verify_models`: the
//! paper model and the general model's Section III–IV checks; the derivation
//! excluded and included), release build.
//!
//! Run with `cargo bench -p wip-verify --bench verification`. Symbolica's
//! restricted mode allows one thread: criterion runs the routine on one thread.

use criterion::{criterion_group, criterion_main, Criterion};
use wip_derive::feedback::derive_feedback;
use wip_derive::{derive, Variant};

fn verification(c: &mut Criterion) {
    let mut group = c.benchmark_group("verification");
    group.sample_size(10);
    let model = derive(Variant::Paper).expect("the paper model derives");
    let feedback = derive_feedback(&model).expect("the feedback maps derive");
    let general = derive(Variant::General).expect("the general model derives");
    group.bench_function("checks", |b| {
        b.iter(|| {
            wip_verify::verify_models(std::hint::black_box(&model), &feedback, &general)
                .expect("every check runs")
        })
    });
    group.bench_function("derive_and_checks", |b| {
        b.iter(|| wip_verify::verify().expect("every check runs"))
    });
    group.finish();
}

criterion_group!(benches, verification);
criterion_main!(benches);
