//! The Lie tools on the derived model: exact bracket identities.

use wip_derive::lie::{jacobian, lie_bracket, lie_derivative};
use wip_derive::model::STATE;
use wip_derive::{Expr, Matrix};
use wip_tests::symbolica_lock;

fn column(model: &wip_derive::DerivedModel, j: usize) -> Matrix {
    model.input_fields.select(&[0, 1, 2, 3, 4, 5, 6], &[j])
}

#[test]
fn lie_bracket_is_antisymmetric_on_the_model_fields() {
    let guard = symbolica_lock();
    let model = wip_tests::paper(&guard);
    let (f, g1) = (&model.drift, &column(model, 0));
    let forward = lie_bracket(f, g1, &STATE);
    let backward = lie_bracket(g1, f, &STATE);
    assert!(forward.add(&backward).is_zero());
    assert!(!forward.is_zero());
}

#[test]
fn input_fields_commute_after_the_feedback_of_eq_23() {
    let guard = symbolica_lock();
    let model = wip_tests::paper(&guard);
    let (g1, g2) = (column(model, 0), column(model, 1));
    // (23): v₁ = (u₁ + u₂)/D_α, v₂ = (u₁ − u₂) R b / G_α, so u = ½(D_α v₁ + G_α v₂/(R b), D_α v₁ − G_α v₂/(R b)).
    let half = Expr::ratio(1, 2).unwrap();
    let rb = Expr::parse("R*b").unwrap();
    let new_g1 = g1.add(&g2).map(|e| &(&half * &model.d_alpha) * e);
    let new_g2 = g1
        .sub(&g2)
        .map(|e| &(&half * &model.g_alpha.checked_div(&rb).unwrap()) * e);
    // (25): the new g₂ is the seventh unit vector.
    let e7 = Matrix::column(
        (0..7)
            .map(|i| if i == 6 { Expr::one() } else { Expr::zero() })
            .collect(),
    );
    assert!(new_g2.equals(&e7), "{:?}", new_g2);
    assert!(lie_bracket(&new_g1, &new_g2, &STATE).is_zero());
    // The raw fields commute too: both depend only on α and have no α component.
    assert!(lie_bracket(&g1, &g2, &STATE).is_zero());
    // The bracket test is not trivially zero: [f, g₁] is not.
    assert!(!lie_bracket(&model.drift, &new_g1, &STATE).is_zero());
}

#[test]
fn lie_derivative_of_the_pitch_along_f_is_the_pitch_rate() {
    let guard = symbolica_lock();
    let model = wip_tests::paper(&guard);
    let pitch = Expr::parse("sin(alpha)").unwrap();
    let rate = lie_derivative(&pitch, &model.drift, &STATE);
    assert!(rate.equals(&Expr::parse("cos(alpha)*alpha_dot").unwrap()));
    let j = jacobian(&model.drift, &STATE);
    assert_eq!((j.rows(), j.columns()), (7, 7));
    assert!(j.get(0, 5).equals(&Expr::parse("cos(theta)").unwrap()));
}
