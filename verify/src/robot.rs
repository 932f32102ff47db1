//! The paper's claims at one robot's parameters (`cargo xtask audit --robot
//! FILE`): the general model's g₁\[5\], g₁\[6\] and f_ss of (61) with the
//! robot's numbers substituted as exact rationals (the decimal each number is
//! written in), so that each verdict is a proof for that robot, not a sample.
//! The numeric claims (f_ss's range, the largest feasible α_r) are xtask's,
//! computed on the emitted model.

use wip_derive::feedback::Feedback;
use wip_derive::variables::{Var, COS_ALPHA, SIN_ALPHA, THETA_DOT};
use wip_derive::{AlgebraError, Expr};

use crate::general::quadratic_in_u;

/// One claim's verdict at a robot.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotVerdict {
    /// The claim's id (the audit's, where it has one).
    pub id: &'static str,
    /// The claim, in words.
    pub claim: &'static str,
    /// Whether it holds for this robot.
    pub holds: bool,
    /// What the derivation gives at this robot.
    pub detail: String,
}

/// The exact fraction of a finite number's shortest decimal form (Rust's
/// `Display` of an f64 never uses an exponent), or an error naming it.
pub fn exact_decimal(name: &str, value: f64) -> Result<Expr, AlgebraError> {
    let not_exact = || AlgebraError::NotExact(format!("`{name}` = {value} as a decimal fraction"));
    if !value.is_finite() {
        return Err(not_exact());
    }
    let text = format!("{value}");
    let (sign, digits) = match text.strip_prefix('-') {
        Some(rest) => (-1i64, rest),
        None => (1i64, text.as_str()),
    };
    let (whole, fraction) = digits.split_once('.').unwrap_or((digits, ""));
    let fraction = fraction.trim_end_matches('0');
    let numerator: i64 = format!("{whole}{fraction}")
        .parse()
        .map_err(|_| not_exact())?;
    let denominator = 10i64
        .checked_pow(u32::try_from(fraction.len()).map_err(|_| not_exact())?)
        .ok_or_else(not_exact)?;
    Expr::ratio(sign * numerator, denominator)
}

fn is_negative(e: &Expr) -> bool {
    (-e).is_positive_for_positive_variables()
}

fn is_positive(e: &Expr) -> bool {
    e.is_positive_for_positive_variables()
}

/// Whether q₂ u² + q₁ u + q₀, with rational coefficients, is positive for
/// every u > 0, and in words why.
fn positive_for_positive_u(q: &[Expr; 3]) -> (bool, String) {
    let [q2, q1, q0] = q;
    let text = format!(
        "(1 + u^2) e = ({}) u^2 + ({}) u + ({})",
        q2.readable(),
        q1.readable(),
        q0.readable()
    );
    if is_negative(q0) {
        return (
            false,
            format!("{text}: negative near alpha = pi/2 (u -> 0)"),
        );
    }
    if is_negative(q2) {
        return (
            false,
            format!("{text}: negative near alpha = -pi/2 (u -> inf)"),
        );
    }
    if !is_negative(q1) {
        let positive = is_positive(q0) || is_positive(q1) || is_positive(q2);
        return (
            positive,
            format!("{text}: every coefficient >= 0, not all zero: {positive}"),
        );
    }
    // q₁ < 0: positive on u > 0 exactly when the discriminant is negative.
    let discriminant = &q1.pow(2) - &(&Expr::int(4) * &(q0 * q2));
    let positive = is_negative(&discriminant);
    (
        positive,
        format!(
            "{text}: q1 < 0, discriminant q1^2 - 4 q0 q2 = {} {}",
            discriminant.readable(),
            if positive { "< 0" } else { ">= 0" }
        ),
    )
}

/// The exact verdicts of Section V's sign claims and of f_ss's symmetry at
/// the parameters `values` (each a parameter of the general model).
pub fn audit_robot(
    feedback: &Feedback,
    values: &[(Var, f64)],
) -> Result<Vec<RobotVerdict>, AlgebraError> {
    let exact: Vec<(Var, Expr)> = values
        .iter()
        .map(|(variable, value)| Ok((*variable, exact_decimal(variable.name(), *value)?)))
        .collect::<Result<_, AlgebraError>>()?;
    let pairs: Vec<(Var, &Expr)> = exact.iter().map(|(v, e)| (*v, e)).collect();
    let at_robot = |e: &Expr| e.substitute(&pairs);
    let mut out = Vec::new();
    for (id, claim, expression) in [
        (
            "V.g1_5_positive",
            "g1[5] > 0 for alpha in (-pi/2, pi/2): the feedback (23) and the diffeomorphism (42) are defined",
            feedback.g1_5.clone(),
        ),
        (
            "V.g1_6_negative",
            "g1[6] < 0 for alpha in (-pi/2, pi/2) (note 2 of Section V)",
            -&feedback.g1_6,
        ),
    ] {
        let (holds, detail) = match quadratic_in_u(&at_robot(&expression)?)? {
            Some(q) => positive_for_positive_u(&q),
            None => (false, "not a quadratic in u at this robot".to_string()),
        };
        out.push(RobotVerdict {
            id,
            claim,
            holds,
            detail,
        });
    }
    // f_ss(−α, θ̇) = −f_ss(α, θ̇): the controllers' use of f_ss(0) = 0 and
    // of its odd symmetry (Section VI-A).
    let f_ss = at_robot(&feedback.f_ss)?;
    let minus_sine = -&Expr::var(SIN_ALPHA);
    let mirrored = f_ss.substitute(&[(SIN_ALPHA, &minus_sine)])?;
    let odd = (&mirrored + &f_ss).is_zero();
    let at_rest = f_ss.substitute(&[
        (SIN_ALPHA, &Expr::zero()),
        (COS_ALPHA, &Expr::one()),
        (THETA_DOT, &Expr::zero()),
    ])?;
    out.push(RobotVerdict {
        id: "V.f_ss_odd",
        claim: "f_ss(alpha, theta_dot) is odd in alpha, and f_ss(0, 0) = 0: upright is the rest pitch (Section VI-A)",
        holds: odd && at_rest.is_zero(),
        detail: format!(
            "f_ss(-alpha) + f_ss(alpha) = 0: {odd}; f_ss(0, 0) = {}",
            at_rest.readable()
        ),
    });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_decimals_are_the_numbers_as_written() {
        assert!(exact_decimal("a", 2.1073)
            .unwrap()
            .equals(&Expr::ratio(21073, 10000).unwrap()));
        assert!(exact_decimal("b", -2e-8)
            .unwrap()
            .equals(&Expr::ratio(-2, 100_000_000).unwrap()));
        assert!(exact_decimal("c", 110.25)
            .unwrap()
            .equals(&Expr::ratio(441, 4).unwrap()));
        assert!(exact_decimal("d", f64::NAN).is_err());
    }
}
