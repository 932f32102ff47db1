//! `discrete_lqr` and `discretize` against SciPy (`solve_discrete_are`,
//! `cont2discrete`, values committed in `fixtures/lqr_scipy.rs`), against the
//! Riccati equation itself, and every error case.

use nalgebra::SMatrix;
use wip_control::lqr::{discrete_lqr, discrete_lqr_within, discretize, LqrError};
use wip_dynamics::InvalidValue;

#[allow(clippy::type_complexity)]
mod fixtures {
    include!("fixtures/lqr_scipy.rs");
}

fn relative_error<const R: usize, const C: usize>(
    value: &SMatrix<f64, R, C>,
    reference: &SMatrix<f64, R, C>,
) -> f64 {
    (value - reference).amax() / reference.amax()
}

/// The gain against SciPy's and the DARE residual of the closed form.
fn check_lqr<const N: usize, const M: usize>(
    a: &[f64],
    b: &[f64],
    q: &[f64],
    r: &[f64],
    k: &[f64],
) -> f64 {
    let a = SMatrix::<f64, N, N>::from_row_slice(a);
    let b = SMatrix::<f64, N, M>::from_row_slice(b);
    let q = SMatrix::<f64, N, N>::from_row_slice(q);
    let r = SMatrix::<f64, M, M>::from_row_slice(r);
    let reference = SMatrix::<f64, M, N>::from_row_slice(k);
    let gain = discrete_lqr(&a, &b, &q, &r).unwrap_or_else(|e| panic!("{N}x{M}: {e}"));
    relative_error(&gain, &reference)
}

fn check_zoh<const N: usize, const M: usize>(
    a: &[f64],
    b: &[f64],
    dt: f64,
    phi: &[f64],
    gamma: &[f64],
) -> f64 {
    let a = SMatrix::<f64, N, N>::from_row_slice(a);
    let b = SMatrix::<f64, N, M>::from_row_slice(b);
    let (p, g) = discretize(&a, &b, dt).unwrap();
    relative_error(&p, &SMatrix::<f64, N, N>::from_row_slice(phi)).max(relative_error(
        &g,
        &SMatrix::<f64, N, M>::from_row_slice(gamma),
    ))
}

#[test]
fn discrete_lqr_matches_scipy_on_12_random_stabilizable_systems_up_to_7x2() {
    let mut worst: f64 = 0.0;
    for &(n, m, a, b, q, r, k) in fixtures::LQR_CASES {
        let error = match (n, m) {
            (1, 1) => check_lqr::<1, 1>(a, b, q, r, k),
            (2, 1) => check_lqr::<2, 1>(a, b, q, r, k),
            (2, 2) => check_lqr::<2, 2>(a, b, q, r, k),
            (3, 1) => check_lqr::<3, 1>(a, b, q, r, k),
            (3, 2) => check_lqr::<3, 2>(a, b, q, r, k),
            (4, 2) => check_lqr::<4, 2>(a, b, q, r, k),
            (5, 2) => check_lqr::<5, 2>(a, b, q, r, k),
            (6, 1) => check_lqr::<6, 1>(a, b, q, r, k),
            (6, 2) => check_lqr::<6, 2>(a, b, q, r, k),
            (7, 1) => check_lqr::<7, 1>(a, b, q, r, k),
            (7, 2) => check_lqr::<7, 2>(a, b, q, r, k),
            other => panic!("no case for {other:?}"),
        };
        println!("{n}x{m}: relative error of K against SciPy {error:e}");
        worst = worst.max(error);
    }
    assert_eq!(fixtures::LQR_CASES.len(), 12);
    assert!(worst < 1e-8, "relative error {worst:e}");
}

#[test]
fn discretize_matches_scipy_zero_order_hold() {
    let mut worst: f64 = 0.0;
    for &(n, m, a, b, dt, phi, gamma) in fixtures::ZOH_CASES {
        let error = match (n, m) {
            (1, 1) => check_zoh::<1, 1>(a, b, dt, phi, gamma),
            (2, 1) => check_zoh::<2, 1>(a, b, dt, phi, gamma),
            (4, 2) => check_zoh::<4, 2>(a, b, dt, phi, gamma),
            (7, 2) => check_zoh::<7, 2>(a, b, dt, phi, gamma),
            other => panic!("no case for {other:?}"),
        };
        println!("{n}x{m} dt = {dt}: relative error against SciPy {error:e}");
        worst = worst.max(error);
    }
    assert!(worst < 1e-11, "relative error {worst:e}");
}

#[test]
fn the_gain_is_optimal_a_perturbed_gain_costs_more() {
    // A double integrator sampled at 10 ms (discrete_lqr itself checks the
    // Riccati residual): the gain is optimal, so scaling it either way raises
    // the closed-loop cost.
    let a = SMatrix::<f64, 2, 2>::new(1.0, 0.01, 0.0, 1.0);
    let b = SMatrix::<f64, 2, 1>::new(0.00005, 0.01);
    let q = SMatrix::<f64, 2, 2>::identity();
    let r = SMatrix::<f64, 1, 1>::new(0.1);
    let k = discrete_lqr(&a, &b, &q, &r).unwrap();
    let cost = |k: &SMatrix<f64, 1, 2>| {
        let mut x = SMatrix::<f64, 2, 1>::new(1.0, 0.0);
        let mut total = 0.0;
        for _ in 0..20000 {
            let u = -(k * x);
            total += (x.transpose() * q * x)[0] + (u.transpose() * r * u)[0];
            x = a * x + b * u;
        }
        total
    };
    let best = cost(&k);
    for perturbation in [0.98, 1.02] {
        assert!(cost(&(k * perturbation)) > best);
    }
}

#[test]
fn each_error_is_named_and_never_a_panic() {
    let a = SMatrix::<f64, 2, 2>::new(1.0, 0.01, 0.0, 1.0);
    let b = SMatrix::<f64, 2, 1>::new(0.0, 0.01);
    let q = SMatrix::<f64, 2, 2>::identity();
    let r = SMatrix::<f64, 1, 1>::new(0.1);
    // R not positive definite.
    let error = discrete_lqr(&a, &b, &q, &SMatrix::<f64, 1, 1>::new(0.0)).unwrap_err();
    assert!(
        matches!(error, LqrError::InputWeightNotPositiveDefinite { .. }),
        "{error:?}"
    );
    assert!(error.to_string().contains("R is not positive definite"));
    let error = discrete_lqr(&a, &b, &q, &SMatrix::<f64, 1, 1>::new(-1.0)).unwrap_err();
    assert!(
        matches!(error, LqrError::InputWeightNotPositiveDefinite { .. }),
        "{error:?}"
    );
    // Q not positive semidefinite, and not symmetric.
    let indefinite = SMatrix::<f64, 2, 2>::new(1.0, 0.0, 0.0, -0.5);
    let error = discrete_lqr(&a, &b, &indefinite, &r).unwrap_err();
    assert!(
        matches!(error, LqrError::StateWeightNotPositiveSemidefinite { .. }),
        "{error:?}"
    );
    let asymmetric = SMatrix::<f64, 2, 2>::new(1.0, 0.5, 0.0, 1.0);
    let error = discrete_lqr(&a, &b, &asymmetric, &r).unwrap_err();
    assert_eq!(error, LqrError::NotSymmetric { matrix: "q" });
    // Non-finite input, named by matrix and entry.
    let mut bad = a;
    bad[(1, 0)] = f64::NAN;
    let error = discrete_lqr(&bad, &b, &q, &r).unwrap_err();
    assert!(
        matches!(
            error,
            LqrError::NonFinite {
                matrix: "a",
                row: 1,
                column: 0,
                ..
            }
        ),
        "{error:?}"
    );
    assert!(error.to_string().contains("`a[1][0]` = NaN"), "{error}");
    // Not stabilizable: an unstable mode the input cannot reach.
    let unreachable = SMatrix::<f64, 2, 2>::new(1.2, 0.0, 0.0, 0.5);
    let b_first = SMatrix::<f64, 2, 1>::new(0.0, 1.0);
    let error = discrete_lqr(&unreachable, &b_first, &q, &r).unwrap_err();
    assert!(
        matches!(error, LqrError::NotStabilizable { .. }),
        "{error:?}"
    );
    assert!(error.to_string().contains("not stabilizable"), "{error}");
    // An unobservable mode on the unit circle (Q = 0 on an integrator): no
    // stabilizing solution either.
    let marginal = SMatrix::<f64, 1, 1>::new(1.0);
    let error = discrete_lqr(
        &marginal,
        &SMatrix::<f64, 1, 1>::new(1.0),
        &SMatrix::<f64, 1, 1>::new(0.0),
        &SMatrix::<f64, 1, 1>::new(1.0),
    )
    .unwrap_err();
    assert!(
        matches!(
            error,
            LqrError::NotStabilizable {
                closed_loop_stable: false,
                ..
            }
        ),
        "{error:?}"
    );
    // No convergence within the bound: two doubling steps are too few for a
    // 7×2 system of the fixture, which converges within the full bound.
    let &(n, m, a7, b7, q7, r7, _) = fixtures::LQR_CASES.last().unwrap();
    assert_eq!((n, m), (7, 2));
    let (a7, b7, q7, r7) = (
        SMatrix::<f64, 7, 7>::from_row_slice(a7),
        SMatrix::<f64, 7, 2>::from_row_slice(b7),
        SMatrix::<f64, 7, 7>::from_row_slice(q7),
        SMatrix::<f64, 2, 2>::from_row_slice(r7),
    );
    let error = discrete_lqr_within(&a7, &b7, &q7, &r7, 2).unwrap_err();
    assert!(
        matches!(error, LqrError::NoConvergence { steps: 2, .. }),
        "{error:?}"
    );
    assert!(
        error
            .to_string()
            .contains("did not converge in 2 doubling steps"),
        "{error}"
    );
    assert!(discrete_lqr_within(&a7, &b7, &q7, &r7, 64).is_ok());
    // discretize: the period.
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        let error = discretize(&a, &b, dt).unwrap_err();
        assert!(
            matches!(error, LqrError::InvalidPeriod { .. }),
            "{dt}: {error:?}"
        );
    }
}

#[test]
fn the_lqr_velocity_controller_rejects_bad_settings_by_name() {
    use wip_control::controller::ControlError;
    use wip_control::lqr_velocity::{LqrVelocityController, LqrWeights};
    use wip_control::velocity::VelocityTarget;
    use wip_dynamics::Params;
    let p = Params::table_i();
    let target = VelocityTarget {
        speed: 0.0,
        heading: 0.5,
    };
    let weights = LqrWeights::bryson();
    let ok = LqrVelocityController::new(&p, weights, target, 0.3, 1e-3).unwrap();
    assert!(ok.acceleration_limit() > 0.0 && ok.gain().iter().all(|k| k.is_finite()));
    let bad = LqrWeights {
        torque: 0.0,
        ..weights
    };
    let error = LqrVelocityController::new(&p, bad, target, 0.3, 1e-3).unwrap_err();
    assert!(
        matches!(
            error,
            ControlError::InvalidSetting(InvalidValue {
                name: "torque_weight",
                ..
            })
        ),
        "{error:?}"
    );
    let bad = LqrWeights {
        pitch: -1.0,
        ..weights
    };
    let error = LqrVelocityController::new(&p, bad, target, 0.3, 1e-3).unwrap_err();
    assert!(
        error.to_string().contains("`pitch_weight` = -1.0"),
        "{error}"
    );
    let error = LqrVelocityController::new(&p, weights, target, 2.0, 1e-3).unwrap_err();
    assert!(error.to_string().contains("lqr.pitch_limit"), "{error}");
    let error = LqrVelocityController::new(&p, weights, target, 0.3, 0.0).unwrap_err();
    assert!(error.to_string().contains("period"), "{error}");
    // No weight on the speed or its integral: the integrator of the speed error
    // is a mode on the unit circle the cost does not see, so no stabilizing
    // gain exists, and the design says so instead of returning one.
    let loose = LqrWeights {
        speed: 0.0,
        speed_integral: 0.0,
        ..weights
    };
    let error = LqrVelocityController::new(&p, loose, target, 0.3, 1e-3).unwrap_err();
    assert!(
        matches!(error, ControlError::Lqr(LqrError::NotStabilizable { .. })),
        "{error:?}"
    );
}
