//! The general model (c_x ≠ 0, I_xz ≠ 0, geared rotors J_r, N): which claims
//! of Sections III–VI still hold. The same exact checks run on it; the
//! transcriptions of the paper-model expressions (26)–(27) are left out, since
//! the general g₁\[5\] and g₁\[6\] gain the terms −M_b R c_x sin α + 2 J_r N and
//! M_b R (R c_x sin α − c_x²) − 2 R J_r (1 − N).

use wip_derive::feedback::{derive_feedback, Feedback};
use wip_derive::variables::audit::U;
use wip_derive::variables::{Var, COS_ALPHA, I_WA, I_YY, M_B, M_W, R, SIN_ALPHA};
use wip_derive::{AlgebraError, DerivedModel, Expr};

use crate::check::{Check, Claim, Method, Verdict};

/// The checks of Sections III–VI that are not transcriptions of paper-model
/// expressions, run on the general model; ids and claims are prefixed.
pub fn checks(general: &DerivedModel) -> Result<Vec<Check>, String> {
    let feedback = match derive_feedback(general) {
        Ok(feedback) => feedback,
        Err(e) => {
            return Ok(vec![Claim {
                id: "general.eq24_25.fields",
                equation: "24",
                claim: "general model: the feedback (23) gives the fields (24)-(25)",
                printed: "(24)-(25)",
            }
            .statement(format!("it does not: {e}"), false, Method::Exact)])
        }
    };
    // Section II's structure: with the rotors, E (derived from the motors'
    // power on their rotors) is still the paper's (6), A S = 0, and the energy
    // balance holds with the rotors' kinetic energy in E.
    let section_2 = crate::section2::structural_checks(general)
        .map_err(|e| format!("Section II checks on the general model cannot run: {e}"))?;
    let (section_3, _) = crate::section3::checks(general, &feedback)
        .map_err(|e| format!("Section III checks on the general model cannot run: {e}"))?;
    let section_4 = crate::section4::checks(general, &feedback)
        .map_err(|e| format!("Section IV checks on the general model cannot run: {e}"))?;
    // Sections V-VI: every check reruns, so the report shows which claims the
    // offsets c_x and I_xz change (a sign argument that no longer applies, f_ss
    // no longer odd, ...) and, in each check's derived text, how.
    let section_5 = crate::section5::checks(general, &feedback)
        .map_err(|e| format!("Section V-VI checks on the general model cannot run: {e}"))?;
    let controllers = crate::controllers::checks(general, &feedback).map_err(|e| {
        format!("the Section V-VI controller checks on the general model cannot run: {e}")
    })?;
    let prose = crate::prose::model::checks(general, &feedback)
        .map_err(|e| format!("the prose checks on the general model cannot run: {e}"))?;
    let sign_conditions = sign_conditions(&feedback)
        .map_err(|e| format!("the general model's sign conditions cannot be derived: {e}"))?;
    Ok(section_2
        .into_iter()
        .chain(section_3)
        .chain(section_4)
        .chain(section_5)
        .chain(controllers)
        .chain(prose)
        .filter(|c| c.id != "eq26.g1_5" && c.id != "eq27.g1_6")
        .map(|mut c| {
            c.id = format!("general.{}", c.id);
            c.claim = format!("general model (c_x, I_xz, J_r, N free): {}", c.claim);
            c.required = false;
            c
        })
        .chain(sign_conditions)
        .collect())
}

/// `(1 + u²) e` with sin α = (1 − u²)/(1 + u²), cos α = 2u/(1 + u²), written
/// as `[q₂, q₁, q₀]` of q₂ u² + q₁ u + q₀, or `None` if it is not such a
/// quadratic. As u runs over (0, ∞), α runs over (−π/2, π/2); q₀ is the limit
/// of e as α → π/2 (u → 0) and q₂ its limit as α → −π/2 (u → ∞).
pub fn quadratic_in_u(e: &Expr) -> Result<Option<[Expr; 3]>, AlgebraError> {
    let u = Expr::var(U);
    let one_plus_u_squared = &Expr::one() + &u.pow(2);
    let sine = (&Expr::one() - &u.pow(2)).checked_div(&one_plus_u_squared)?;
    let cosine = (&Expr::int(2) * &u).checked_div(&one_plus_u_squared)?;
    let q = &e.substitute(&[(SIN_ALPHA, &sine), (COS_ALPHA, &cosine)])? * &one_plus_u_squared;
    let at_zero = |x: &Expr| x.substitute(&[(U, &Expr::zero())]);
    let q0 = at_zero(&q)?;
    let q1 = at_zero(&q.partial(U))?;
    let q2 = at_zero(&q.partial(U).partial(U))?.checked_div(&Expr::int(2))?;
    let rest = &q - &(&(&q2 * &u.pow(2)) + &(&(&q1 * &u) + &q0));
    Ok(rest.is_zero().then_some([q2, q1, q0]))
}

/// The corrected sign claims of Section V for the general model: g₁\[5\] and
/// g₁\[6\] gain −M_b R c_x sin α and −M_b R² c_x sin α + M_b R c_x², so the
/// paper's conditions on c_z alone no longer decide their signs. Each check
/// proves that (1 + u²) times the expression is the stated quadratic in u; a
/// quadratic q₂u² + q₁u + q₀ with q₀, q₂ > 0 is positive for every u > 0 when
/// q₁ ≥ 0 or q₁² < 4 q₀ q₂, and negative near u = 0 or u = ∞ when q₀ < 0 or
/// q₂ < 0, which gives the conditions stated.
pub fn sign_conditions(feedback: &Feedback) -> Result<Vec<Check>, AlgebraError> {
    let table_i = |variable: Var| variable.parameter().map_or(f64::NAN, |p| p.table_i);
    let (m_b, m_w, r) = (table_i(M_B), table_i(M_W), table_i(R));
    let (i_wa, i_yy) = (table_i(I_WA), table_i(I_YY));
    let c_x_bound = r + 2.0 * (m_w * r * r + i_wa) / (m_b * r);
    let cases = [
        (
            Claim {
                id: "general.V.g1_5_sign_condition",
                equation: "V",
                claim: "general model (c_x, I_xz, J_r, N free): when is g1[5] > 0 on alpha in (-pi/2, pi/2)? (1 + u^2) g1[5] is the quadratic in u below",
                printed: "g1[5] > 0 unconditionally (paper model, c_x = 0)",
            },
            feedback.g1_5.clone(),
            [
                "M_b*R^2 + 2*M_w*R^2 + 2*I_wa + 2*J_r*N + M_b*R*c_x",
                "2*M_b*R*c_z",
                "M_b*R^2 + 2*M_w*R^2 + 2*I_wa + 2*J_r*N - M_b*R*c_x",
            ],
            format!(
                "with A = M_b R^2 + 2 M_w R^2 + 2 I_wa + 2 J_r N (the rotors add 2 J_r N, not 2 J_r N^2: a reversing gear, N < 0, \
                 lowers A): g1[5] > 0 on all of (-pi/2, pi/2) when A > M_b R |c_x| for c_z >= 0, \
                 or A > M_b R sqrt(c_x^2 + c_z^2) for c_z < 0 (at c_x = 0 the paper model's A + M_b R c_z > 0), and g1[5] < 0 \
                 near alpha = pi/2 or -pi/2 when A < M_b R |c_x|: for c_z >= 0 the centre of mass may lie at most \
                 |c_x| < R + 2 (M_w R^2 + I_wa)/(M_b R) = {c_x_bound:.4} m (Table I) ahead of or behind the axle"
            ),
        ),
        (
            Claim {
                id: "general.V.g1_6_sign_condition",
                equation: "V",
                claim: "general model (c_x, I_xz, J_r, N free): when is g1[6] < 0 on alpha in (-pi/2, pi/2)? (1 + u^2) (-g1[6]) is the quadratic in u below",
                printed: "g1[6] < 0 (paper model, c_x = 0)",
            },
            -&feedback.g1_6,
            [
                "I_yy*R + 2*J_r*R*(1 - N) + M_b*R*(c_x^2 + c_z^2) + M_b*R^2*c_x",
                "2*M_b*R^2*c_z",
                "I_yy*R + 2*J_r*R*(1 - N) + M_b*R*(c_x^2 + c_z^2) - M_b*R^2*c_x",
            ],
            format!(
                "with B = I_yy + 2 J_r (1 - N) (a rotor geared N > 1 lowers it): g1[6] < 0 on all of (-pi/2, pi/2) when \
                 B + M_b (c_x^2 + c_z^2) > M_b R |c_x| for c_z >= 0, or B + M_b (c_x^2 + c_z^2) > M_b R sqrt(c_x^2 + c_z^2) \
                 for c_z < 0, and g1[6] > 0 near alpha = pi/2 or -pi/2 when B + M_b (c_x^2 + c_z^2) < M_b R |c_x|; since \
                 M_b (c_x^2 - R |c_x|) >= -M_b R^2/4, for c_z >= 0 it holds for every c_x when B + M_b c_z^2 > M_b R^2/4 \
                 (Table I, no rotor: I_yy = {i_yy} > M_b R^2/4 = {:.4}); at c_x = 0 it needs 2 J_r (N - 1) < I_yy + M_b c_z^2",
                m_b * r * r / 4.0
            ),
        ),
    ];
    let mut out = Vec::new();
    for (claim, expression, expected, condition) in cases {
        let expected = expected
            .iter()
            .map(|text| Expr::parse(text))
            .collect::<Result<Vec<_>, _>>()?;
        let (holds, derived) = match quadratic_in_u(&expression)? {
            Some(q) => (
                q.iter().zip(&expected).all(|(a, b)| a.equals(b)),
                format!(
                    "(1 + u^2) e = ({}) u^2 + ({}) u + ({}), with sin(alpha) = (1 - u^2)/(1 + u^2), cos(alpha) = 2u/(1 + u^2), u in (0, inf)",
                    q[0].readable(),
                    q[1].readable(),
                    q[2].readable()
                ),
            ),
            None => (false, "not a quadratic in u".to_string()),
        };
        out.push(claim.qualified(derived, holds, Method::Exact, Verdict::Differs, &condition));
    }
    Ok(out)
}
