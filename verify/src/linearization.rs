//! The linearization of (13) at the upright equilibrium at rest and along a
//! straight motion at constant speed, and the exact rank of its Kalman
//! controllability matrix: how the accessibility of the nonlinear system
//! (Section III) compares with the controllability of its linearization.

use wip_derive::lie::jacobian;
use wip_derive::{AlgebraError, DerivedModel, Expr, Matrix};

use crate::section3::{at_point, exact_rank, rational_point};
use wip_derive::variables::{
    Var, ALPHA_DOT, COS_ALPHA, COS_THETA, INPUTS, SIN_ALPHA, SIN_THETA, STATE, TAU_L, TAU_R,
    THETA_DOT, V,
};

/// One linearization and its controllability.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearizationCase {
    /// The state and input linearized at.
    pub at: &'static str,
    /// The rank of [B, AB, …, A⁶B] over the rational functions of the
    /// parameters (and of v for the straight motion): exact Gauss–Jordan
    /// elimination with the canonical zero test, so the rank for all
    /// parameters outside a proper algebraic subset.
    pub controllability_rank: usize,
    /// The same rank with Table I's values as rationals (and v = 1 m/s): exact.
    pub rank_at_table_i: usize,
    /// The uncontrollable directions, in words (or "none").
    pub uncontrollable: String,
}

/// Both linearizations.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearizationSummary {
    /// Upright (α = 0), at rest, zero torque.
    pub upright_rest: LinearizationCase,
    /// Upright, moving straight (θ̇ = 0) at a constant speed v ≠ 0, zero torque.
    pub straight_motion: LinearizationCase,
}

fn column_of(model: &DerivedModel) -> Result<Matrix, AlgebraError> {
    let tau_r = Expr::var(TAU_R);
    let tau_l = Expr::var(TAU_L);
    Ok(Matrix::from_fn(7, 1, |i, _| {
        &(model.drift.get(i, 0) + &(model.input_fields.get(i, 0) * &tau_r))
            + &(model.input_fields.get(i, 1) * &tau_l)
    }))
}

/// The Kalman matrix's columns B, AB, …, A⁶B.
fn kalman_columns(a: &Matrix, b: &Matrix) -> Vec<Matrix> {
    let mut columns = Vec::new();
    for j in 0..b.columns() {
        let mut column = b.select(&[0, 1, 2, 3, 4, 5, 6], &[j]);
        for _ in 0..7 {
            let next = a.mul(&column);
            columns.push(column);
            column = next;
        }
    }
    columns
}

fn case(
    model: &DerivedModel,
    at: &'static str,
    point: &[(Var, Expr)],
    table_i_extra: &[(Var, Expr)],
) -> Result<LinearizationCase, String> {
    let text = |e: AlgebraError| e.to_string();
    let column = column_of(model).map_err(text)?;
    let a = jacobian(&column, &STATE)
        .try_map(|e| at_point(e, point))
        .map_err(text)?;
    let b = jacobian(&column, &INPUTS)
        .try_map(|e| at_point(e, point))
        .map_err(text)?;
    // The point is an equilibrium of every row but the position's.
    for (i, row) in STATE.iter().enumerate().skip(2) {
        if !at_point(column.get(i, 0), point).map_err(text)?.is_zero() {
            return Err(format!(
                "the linearization point `{at}` is not an equilibrium of row {}",
                row.name()
            ));
        }
    }
    let columns = kalman_columns(&a, &b);
    let references: Vec<&Matrix> = columns.iter().collect();
    let controllability_rank = exact_rank(&references, &[]).map_err(text)?;
    let mut table_i: Vec<(Var, Expr)> = rational_point()
        .map_err(text)?
        .into_iter()
        .filter(|(variable, _)| variable.parameter().is_some())
        .collect();
    table_i.extend(table_i_extra.iter().cloned());
    let rank_at_table_i = exact_rank(&references, &table_i).map_err(text)?;
    // A state whose row of A and of B is zero is untouched to first order.
    let untouched: Vec<&str> = (0..7)
        .filter(|&i| (0..7).all(|j| a.get(i, j).is_zero()) && (0..2).all(|j| b.get(i, j).is_zero()))
        .map(|i| STATE[i].name())
        .collect();
    let uncontrollable = if controllability_rank == 7 {
        "none".to_string()
    } else if untouched.len() == 7 - controllability_rank {
        format!(
            "{}: its row of A and of B is zero, so no state or input moves it to first order; the other {} directions are controllable",
            untouched.join(", "),
            controllability_rank
        )
    } else {
        format!("a {}-dimensional subspace", 7 - controllability_rank)
    };
    Ok(LinearizationCase {
        at,
        controllability_rank,
        rank_at_table_i,
        uncontrollable,
    })
}

/// Linearizes the model at rest and along a straight motion, exactly.
pub fn summarize(model: &DerivedModel) -> Result<LinearizationSummary, String> {
    let zero = Expr::zero;
    let one = Expr::one;
    let upright = |with_speed: bool| {
        let mut point = vec![
            (SIN_THETA, zero()),
            (COS_THETA, one()),
            (SIN_ALPHA, zero()),
            (COS_ALPHA, one()),
            (ALPHA_DOT, zero()),
            (THETA_DOT, zero()),
            (TAU_R, zero()),
            (TAU_L, zero()),
        ];
        if !with_speed {
            point.push((V, zero()));
        }
        point
    };
    Ok(LinearizationSummary {
        upright_rest: case(
            model,
            "upright (alpha = 0) at rest, zero torque",
            &upright(false),
            &[],
        )?,
        straight_motion: case(
            model,
            "upright, moving straight (theta = 0, theta_dot = 0) at a constant speed v, zero torque",
            &upright(true),
            &[(V, one())],
        )?,
    })
}
