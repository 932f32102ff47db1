//! The peers compute what wip-dynamics computes: SymPy's printed Rust (whose
//! printer has had precedence bugs) and the dual-number Jacobians, at 1000
//! random points each; and the comparison can fail.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wip_dynamics::{Params, State, Torques};
use wip_peers::{jacobians_by_dual_numbers, sympy};

fn random_point(rng: &mut ChaCha8Rng) -> (Params, State, Torques) {
    // Every field a factor of 0.5 to 2 times its Table I value, drawn in the
    // fields' order.
    let mut p = Params::table_i();
    for (_, value) in p.fields_mut() {
        *value *= rng.random_range(0.5..2.0);
    }
    let x = State::from_fn(|i, _| match i {
        3 => rng.random_range(-1.5..1.5),
        _ => rng.random_range(-3.0..3.0),
    });
    let u = Torques::new(rng.random_range(-20.0..20.0), rng.random_range(-20.0..20.0));
    (p, x, u)
}

/// |a − b| relative to the larger magnitude of the pair, floored at 1e-6 of
/// the reference's largest entry (exact zeros have no relative accuracy).
fn worst_relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            (x - y).abs()
                / x.abs()
                    .max(y.abs())
                    .max(1e-6 * scale)
                    .max(f64::MIN_POSITIVE)
        })
        .fold(0.0, f64::max)
}

fn sympy_f2_and_g(p: &Params, x: &State) -> ([f64; 3], [f64; 6], [f64; 9]) {
    let (s, c) = x[3].sin_cos();
    (
        sympy::f2(p, s, c, x[4], x[5], x[6]),
        sympy::g(p, s, c, x[4], x[5], x[6]),
        sympy::f2_and_g(p, s, c, x[4], x[5], x[6]),
    )
}

#[test]
fn sympy_printed_kernels_equal_the_generated_ones_at_1000_points() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        let (p, x, _) = random_point(&mut rng);
        let (f2, g, joint) = sympy_f2_and_g(&p, &x);
        let (f2_ours, g_ours) = wip_dynamics::f2_and_g(&p, &x);
        let g_ours: Vec<f64> = (0..3)
            .flat_map(|i| (0..2).map(move |j| (i, j)))
            .map(|(i, j)| g_ours[(i, j)])
            .collect();
        worst = worst.max(worst_relative(&f2, f2_ours.as_slice()));
        worst = worst.max(worst_relative(&g, &g_ours));
        worst = worst.max(worst_relative(&joint[..3], f2_ours.as_slice()));
        worst = worst.max(worst_relative(&joint[3..], &g_ours));
    }
    println!("SymPy peer against wip-dynamics, largest relative difference: {worst:e}");
    assert!(worst <= 1e-12, "{worst:e}");
}

#[test]
fn dual_number_jacobians_equal_the_generated_ones_at_1000_points() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        let (p, x, u) = random_point(&mut rng);
        let (a, b) = jacobians_by_dual_numbers(&p, &x, &u);
        let (a_ours, b_ours) = wip_dynamics::jacobians(&p, &x, &u);
        worst = worst.max(worst_relative(a.as_slice(), a_ours.as_slice()));
        worst = worst.max(worst_relative(b.as_slice(), b_ours.as_slice()));
    }
    println!("num-dual Jacobians against wip-dynamics, largest relative difference: {worst:e}");
    assert!(worst <= 1e-10, "{worst:e}");
}

#[test]
fn the_peer_comparison_catches_a_wrong_parameter() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (p, x, u) = random_point(&mut rng);
    let wrong = Params {
        i_wa: p.i_wa * 1.01,
        ..p
    };
    let (f2, _, _) = sympy_f2_and_g(&wrong, &x);
    assert!(worst_relative(&f2, wip_dynamics::f2(&p, &x).as_slice()) > 1e-6);
    let (a, _) = jacobians_by_dual_numbers(&wrong, &x, &u);
    assert!(
        worst_relative(
            a.as_slice(),
            wip_dynamics::jacobians(&p, &x, &u).0.as_slice()
        ) > 1e-6
    );
}
