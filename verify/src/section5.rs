//! Sections V and VI: the signs of g₁\[5\] and g₁\[6\] on the operating range and
//! the exact condition on c_z for each, the speed (46), Γ of (47), the speed's
//! rate (48), f_ss of (49) and (61) in closed form, its oddness and
//! monotonicity, the sign property (55) and the limit (56).
//!
//! A sign on α ∈ (−π/2, π/2) is proven exactly: the expression is shown to be
//! affine in cos α (and free of sin α), so on cos α ∈ (0, 1] its sign is
//! decided at the two ends, and each end is a polynomial in the parameters
//! whose coefficients are all positive (so it is positive for every positive
//! set of parameters), or the condition on c_z is stated.

use wip_derive::feedback::Feedback;
use wip_derive::{AlgebraError, DerivedModel, Expr};

use crate::check::{run_table, transcribed, Check, Claim, Method, Verdict};
use crate::paper::EQ_56_LIMIT;
use crate::section2::row_parts;
use crate::section4::{dot, gradient, ClosedLoop};
use wip_derive::variables::audit::H_COM;
use wip_derive::variables::{ALPHA, ALPHA_DOT, COS_ALPHA, C_Z, R, SIN_ALPHA, THETA_DOT, V, W_2};

/// Whether `e` is free of sin α and affine in cos α; returns its values at
/// cos α = 0 and cos α = 1 if so.
fn affine_in_cos_alpha(e: &Expr) -> Result<Option<(Expr, Expr)>, AlgebraError> {
    if e.depends_on(SIN_ALPHA) || !e.partial(COS_ALPHA).partial(COS_ALPHA).is_zero() {
        return Ok(None);
    }
    let at = |c: i64| e.substitute(&[(COS_ALPHA, &Expr::int(c))]);
    Ok(Some((at(0)?, at(1)?)))
}

/// Whether `e` is positive for every positive value of every variable, with
/// c_z of either sign (c_z is a signed offset: Fig. 2 draws negative values).
pub(crate) fn positive_for_either_sign_of_c_z(e: &Expr) -> Result<bool, AlgebraError> {
    let flipped = e.substitute(&[(C_Z, &-&Expr::var(C_Z))])?;
    Ok(e.is_positive_for_positive_variables() && flipped.is_positive_for_positive_variables())
}

/// A sign claim on α ∈ (−π/2, π/2) for an expression affine in cos α: it must
/// be positive at cos α = 0 for all parameters, and its value at cos α = 1 must
/// be `expected_at_one`. If that value is positive for either sign of c_z the
/// claim matches; otherwise it holds exactly under `condition` (`differs`).
fn sign_check(
    claim: Claim<'_>,
    e: &Expr,
    condition: &str,
    expected_at_one: &Expr,
) -> Result<Check, AlgebraError> {
    let ends = affine_in_cos_alpha(e)?;
    let (holds, derived) = match &ends {
        Some((at_zero, at_one)) => (
            positive_for_either_sign_of_c_z(at_zero)? && at_one.equals(expected_at_one),
            format!(
                "affine in cos(alpha); {} at cos(alpha) = 0 (positive for all parameters), {} at cos(alpha) = 1",
                at_zero.canonical_string(),
                at_one.canonical_string()
            ),
        ),
        None => (false, format!("not affine in cos(alpha): {}", e.canonical_string())),
    };
    let unconditional = match &ends {
        Some((_, at_one)) => positive_for_either_sign_of_c_z(at_one)?,
        None => false,
    };
    let mut check = claim.statement(derived, holds, Method::ExactSign);
    if holds && !unconditional {
        // A physical robot has its centre of mass above the ground: at α = 0 its
        // height is h_com = R + c_z > 0. If the value at cos α = 1 is positive for
        // every positive h_com (c_z = h_com − R), the claim fails only for robots
        // that cannot exist.
        let physical = match &ends {
            Some((_, at_one)) => at_one
                .substitute(&[(C_Z, &(&Expr::var(H_COM) - &Expr::var(R)))])?
                .is_positive_for_positive_variables(),
            None => false,
        };
        if physical {
            check.verdict = Verdict::HoldsForPhysicalRobots;
            check.correction = Some(format!(
                "{condition}. Every physical robot has c_z > -R (its centre of mass above the ground, at height \
                 h_com = R + c_z > 0 for alpha = 0), and the value at cos(alpha) = 1 with c_z = h_com - R has \
                 positive coefficients: it fails only for a centre of mass below the ground"
            ));
        } else {
            check.verdict = Verdict::Differs;
            check.correction = Some(condition.to_string());
        }
    }
    Ok(check)
}

/// f_ss(α) = f_ss(α, 0) written as sin α · h(cos α), shared by the checks of
/// (55)–(58) and (73).
pub struct SteadyAcceleration {
    /// f_ss(α, 0).
    pub steady: Expr,
    /// h = f_ss(α, 0)/sin α.
    pub per_sine: Expr,
    /// Whether h is free of sin α (not so for the general model, where f_ss(0) ≠ 0).
    pub free_of_sine: bool,
    /// The certificate of (55): h free of sin α, with coefficients of one sign.
    pub positive: bool,
    /// h(1), the limit (56), when h is free of sin α; h itself otherwise (and
    /// the checks that use it fail).
    pub limit: Expr,
}

impl SteadyAcceleration {
    /// The decomposition of the derived f_ss.
    pub fn of(feedback: &Feedback) -> Result<SteadyAcceleration, AlgebraError> {
        let steady = feedback.f_ss.substitute(&[(THETA_DOT, &Expr::zero())])?;
        let per_sine = steady.checked_div(&Expr::sin(ALPHA))?;
        let free_of_sine = !per_sine.depends_on(SIN_ALPHA);
        let positive = free_of_sine && per_sine.is_positive_for_positive_variables();
        let limit = if free_of_sine {
            per_sine.substitute(&[(COS_ALPHA, &Expr::one())])?
        } else {
            per_sine.clone()
        };
        Ok(SteadyAcceleration {
            steady,
            per_sine,
            free_of_sine,
            positive,
            limit,
        })
    }
}

/// The checks of Section V, one function per equation (or per claim of the text), in the order of `verification.json`.
const EQUATIONS: [Equations; 8] = [
    signs_of_g1_5_and_g1_6,
    eq46_speed,
    eq47_gamma,
    eq48_speed_rate,
    eq49_61_f_ss,
    f_ss_closed_form_odd_monotone,
    eq55_56_sign_and_limit,
    range_grows_with_yaw_rate,
];

type Equations = fn(&Context<'_>) -> Result<Vec<Check>, AlgebraError>;

/// What the equations of Section V share beyond the closed loop of
/// Section IV: Γ of (47) and the steady acceleration of (49).
struct Context<'a> {
    closed_loop: ClosedLoop<'a>,
    /// Γ ≡ ż₇ + α̇² ∂g₁[6]/∂α of (47).
    gamma: Expr,
    /// f_ss(α) = f_ss(α, 0) as sin α · h(cos α).
    acceleration: SteadyAcceleration,
    /// f_ss(α) itself.
    steady: Expr,
}

impl<'a> std::ops::Deref for Context<'a> {
    type Target = ClosedLoop<'a>;
    fn deref(&self) -> &ClosedLoop<'a> {
        &self.closed_loop
    }
}

impl<'a> Context<'a> {
    fn new(model: &'a DerivedModel, feedback: &'a Feedback) -> Result<Context<'a>, AlgebraError> {
        let closed_loop = ClosedLoop::new(model, feedback)?;
        let z7_dot = dot(&gradient(&closed_loop.phi3), &closed_loop.in_w);
        let gamma = &z7_dot + &(&Expr::var(ALPHA_DOT).pow(2) * &feedback.g1_6.partial(ALPHA));
        let acceleration = SteadyAcceleration::of(feedback)?;
        let steady = acceleration.steady.clone();
        Ok(Context {
            closed_loop,
            gamma,
            acceleration,
            steady,
        })
    }
}

/// Every check of Sections V and VI.
pub fn checks(model: &DerivedModel, feedback: &Feedback) -> Result<Vec<Check>, AlgebraError> {
    run_table(&Context::new(model, feedback)?, &EQUATIONS)
}

/// Section IV after (36), note 2 of Section V: g₁[5] > 0 and g₁[6] < 0 on the operating range.
fn signs_of_g1_5_and_g1_6(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let parse = |text: &str| Expr::parse(text);
    // g₁[5] > 0 and g₁[6] < 0 on the operating range (Section IV after (36), note 2 of Section V).
    out.push(
        sign_check(
            Claim {
                id: "V.g1_5_positive",
                equation: "V",
                claim: "g1[5] > 0 for alpha in (-pi/2, pi/2), 'unconditionally' (Section IV after (36); note 2 of Section V)",
                printed: "g1[5] > 0 unconditionally",
            },
            c.g1_5,
            "holds exactly when M_b R (R + c_z) + 2 M_w R^2 + 2 I_wa > 0, i.e. c_z > -R - 2 (M_w R^2 + I_wa)/(M_b R) \
             (-1.43 R for Table I); in particular for every c_z >= -R, not for every c_z",
            &parse("M_b*R*(R + c_z) + 2*M_w*R^2 + 2*I_wa")?,
        )?
        .required(),
    );
    out.push(
        sign_check(
            Claim {
                id: "V.g1_6_negative",
                equation: "V",
                claim: "g1[6] < 0 for alpha in (-pi/2, pi/2) (note 2 of Section V)",
                printed: "g1[6] < 0",
            },
            &(-c.g1_6),
            "holds exactly when I_yy + M_b c_z (c_z + R) > 0: for every c_z >= 0 or c_z <= -R, and for every c_z when \
             I_yy > M_b R^2 / 4 (Table I: 1.8229 > 0.5469, so for every c_z there)",
            &parse("R*(I_yy + M_b*c_z*(c_z + R))")?,
        )?,
    );
    Ok(out)
}

/// (46): v from z₇ = φ₃ and z₄ = α̇.
fn eq46_speed(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    // (46): v from z₇ = φ₃ and z₄ = α̇.
    let alpha_dot = var(ALPHA_DOT);
    let speed = (&c.phi3 + &(c.g1_6 * &alpha_dot)).checked_div(c.g1_5)?;
    out.push(
        Claim {
            id: "eq46.speed",
            equation: "46",
            claim: "v = (z7 + g1[6] z4)/g1[5]",
            printed: "v = (z7 + g1[6] z4)/g1[5]",
        }
        .statement(
            speed.canonical_string(),
            speed.equals(&var(V)),
            Method::Exact,
        )
        .required(),
    );
    Ok(out)
}

/// (47): Γ ≡ ż₇ + α̇² ∂g₁[6]/∂α.
fn eq47_gamma(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    let alpha_dot = var(ALPHA_DOT);
    // (47): Γ ≡ ż₇ + α̇² ∂g₁[6]/∂α = (v α̇) ∂g₁[5]/∂α + g₁[5] f₂[2] − g₁[6] f₂[1].
    let printed_gamma = &(&(&var(V) * &alpha_dot) * &c.g1_5.partial(ALPHA))
        + &(&(c.g1_5 * c.f2_2) - &(c.g1_6 * c.f2_1));
    out.push(Claim { id: "eq47.gamma", equation: "47", claim: "Gamma = z7' + alpha_dot^2 dg1[6]/dalpha = (v alpha_dot) dg1[5]/dalpha + g1[5] f2[2] - g1[6] f2[1]", printed: "(v alpha_dot) dg1[5]/dalpha + g1[5] f2[2] - g1[6] f2[1]" }.statement(c.gamma.canonical_string(), c.gamma.equals(&printed_gamma), Method::Exact));
    Ok(out)
}

/// (48): both lines for v̇ against the derived closed loop.
fn eq48_speed_rate(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    let alpha_dot = var(ALPHA_DOT);
    // (48): both lines for v̇ against the derived closed loop.
    let w2 = var(W_2);
    let line_1 = &(&c.gamma + &(c.g1_6 * &w2)).checked_div(c.g1_5)?
        - &(&(&var(V) * &alpha_dot) * &c.g1_5.partial(ALPHA)).checked_div(c.g1_5)?;
    let line_2 =
        (&(&(c.g1_5 * c.f2_2) - &(c.f2_1 * c.g1_6)) + &(c.g1_6 * &w2)).checked_div(c.g1_5)?;
    out.push(
        Claim { id: "eq48.speed_rate", equation: "48", claim: "v' = (Gamma + g1[6] w2)/g1[5] - (v alpha_dot)/g1[5] dg1[5]/dalpha = (g1[5] f2[2] - f2[1] g1[6] + g1[6] w2)/g1[5]", printed: "(48), both lines" }.statement(c.in_w[5].canonical_string(), c.in_w[5].equals(&line_1) && c.in_w[5].equals(&line_2), Method::Exact)
        .required(),
    );
    Ok(out)
}

/// (49) and (61): f_ss from the underbraced parts of (87)–(88).
fn eq49_61_f_ss(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    // (49) and (61): f_ss from the underbraced parts of (87)–(88), derived.
    let (Some(row_1), Some(row_2)) = (row_parts(c.f2_1)?, row_parts(c.f2_2)?) else {
        out.push(
            Claim {
                id: "eq49.f_ss",
                equation: "49",
                claim: "f2 rows split into the underbraced parts",
                printed: "(87)-(88)",
            }
            .statement("they do not".into(), false, Method::Exact),
        );
        return Ok(out);
    };
    let ratio = c.g1_6.checked_div(c.g1_5)?;
    let printed_49 =
        (&(c.g1_5 * &row_2.at_rest) - &(&row_1.at_rest * c.g1_6)).checked_div(c.g1_5)?;
    out.push(
        Claim { id: "eq49.f_ss", equation: "49", claim: "f_ss(alpha) = (g1[5] f22^alpha - f21^alpha g1[6])/g1[5], with the underbraced parts of (87)-(88) as derived", printed: "(g1[5] f22^alpha - f21^alpha g1[6])/g1[5]" }.statement(c.steady.canonical_string(), c.steady.equals(&printed_49), Method::Exact)
        .required(),
    );
    let printed_61 = &(&row_2.at_rest + &row_2.theta_dot_squared)
        - &(&(&row_1.at_rest + &row_1.theta_dot_squared) * &ratio);
    out.push(
        Claim { id: "eq61.f_ss", equation: "61", claim: "f_ss(alpha, theta_dot) = (f22^alpha + f22^theta_dot) - (f21^alpha + f21^theta_dot) g1[6]/g1[5], parts as derived", printed: "(f22^alpha + f22^theta_dot) - (f21^alpha + f21^theta_dot) g1[6]/g1[5]" }.statement(c.feedback.f_ss.canonical_string(), c.feedback.f_ss.equals(&printed_61), Method::Exact)
        .required(),
    );
    Ok(out)
}

/// Section V: f_ss in closed form, odd, and increasing on the operating range.
fn f_ss_closed_form_odd_monotone(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let parse = |text: &str| Expr::parse(text);
    // f_ss in closed form: M_b c_z R g sin α / g₁[5], whose derivative in α is
    // M_b c_z R g ((M_b R² + 2 M_w R² + 2 I_wa) cos α + M_b c_z R)/g₁[5]².
    let closed = (&parse("M_b*c_z*R*g")? * &Expr::sin(ALPHA)).checked_div(c.g1_5)?;
    out.push(
        Claim {
            id: "V.f_ss_closed_form",
            equation: "49",
            claim: "f_ss(alpha) in closed form (derived, not printed)",
            printed: "(not printed)",
        }
        .statement(
            c.steady.canonical_string(),
            c.steady.equals(&closed),
            Method::Exact,
        ),
    );
    let odd = |e: &Expr| -> Result<bool, AlgebraError> {
        Ok(e.substitute(&[(SIN_ALPHA, &-&Expr::sin(ALPHA))])?
            .equals(&-e))
    };
    let steady_odd = odd(&c.steady)?;
    let full_odd = odd(&c.feedback.f_ss)?;
    out.push(Claim { id: "V.f_ss_odd", equation: "V", claim: "f_ss(alpha) is odd on (-pi/2, pi/2), and f_ss(alpha, theta_dot) of (61) stays odd in alpha (Section VI-A)", printed: "odd" }.statement(format!("f_ss(-alpha) = -f_ss(alpha): {steady_odd}; f_ss(-alpha, theta_dot) = -f_ss(alpha, theta_dot): {full_odd}"), steady_odd && full_odd, Method::Exact));
    let slope = c.steady.partial(ALPHA);
    let slope_numerator = &slope * &c.g1_5.pow(2);
    let k1 = parse("M_b*R^2 + 2*M_w*R^2 + 2*I_wa")?;
    let expected_numerator =
        &parse("M_b*c_z*R*g")? * &(&(&k1 * &Expr::cos(ALPHA)) + &parse("M_b*c_z*R")?);
    let increasing = slope_numerator.equals(&expected_numerator)
        && expected_numerator.is_positive_for_positive_variables();
    let mut monotone = Claim {
        id: "V.f_ss_monotone",
        equation: "V",
        claim: "f_ss(alpha) is monotonic on (-pi/2, pi/2) (for c_z = R and 3R of Table I; Fig. 2)",
        printed: "monotonic",
    }
    .statement(
        format!(
            "df_ss/dalpha * g1[5]^2 = {}",
            slope_numerator.canonical_string()
        ),
        increasing,
        Method::ExactSign,
    );
    if increasing {
        monotone.correction = Some(
            "strictly increasing for every c_z > 0 (so for c_z = R and 3R): the slope's numerator M_b c_z R g \
             (K cos(alpha) + M_b c_z R), K = M_b R^2 + 2 M_w R^2 + 2 I_wa, has positive coefficients; for \
             -K/(M_b R) < c_z < 0 (Fig. 2's dotted curves, -1.43 R for Table I) the slope changes sign where \
             cos(alpha) = M_b |c_z| R / K, so those curves are not monotonic on the whole range"
                .into(),
        );
        monotone.verdict = Verdict::Differs;
    }
    out.push(monotone);
    Ok(out)
}

/// (55) and (56): f_ss = sin α · h(cos α) with h > 0 for c_z > 0, and h(1) is the limit.
fn eq55_56_sign_and_limit(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    // (55) and (56): f_ss = sin α · h(cos α) with h > 0 for c_z > 0, and h(1) is the limit.
    let SteadyAcceleration {
        per_sine,
        free_of_sine,
        positive,
        limit,
        ..
    } = &c.acceleration;
    let mut sign_55 = Claim {
        id: "eq55.sign",
        equation: "55",
        claim: "alpha_r f_ss(alpha_r) > 0 for alpha_r != 0",
        printed: "alpha_r f_ss(alpha_r) > 0",
    }
    .statement(
        format!(
            "f_ss = sin(alpha) h(cos alpha), h = {}",
            per_sine.canonical_string()
        ),
        *positive,
        Method::ExactSign,
    );
    if sign_55.verdict == Verdict::Matches {
        sign_55.verdict = Verdict::MatchesUnderConvention;
        sign_55.correction = Some(
            "for c_z > 0 (the centre of mass above the axle, as in Table I): h > 0 has positive coefficients. \
             For c_z < 0 the sign reverses (alpha_r f_ss < 0), and oddness alone, which the paper cites, does not imply (55)"
                .into(),
        );
    }
    out.push(sign_55);
    let printed_56 = transcribed("eq56", EQ_56_LIMIT)?;
    out.push(
        Claim {
            id: "eq56.limit",
            equation: "56",
            claim: "lim f_ss(alpha_r)/alpha_r as alpha_r -> 0",
            printed: EQ_56_LIMIT,
        }
        .compare_with(free_of_sine.then_some(&printed_56), limit, vec![]),
    );
    Ok(out)
}

/// Section VI-A: the range of f_ss grows with |θ̇|.
fn range_grows_with_yaw_rate(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    let parse = |text: &str| Expr::parse(text);
    // Section VI-A: the range of f_ss grows with |θ̇|: f_ss(α, θ̇) − f_ss(α, 0) =
    // θ̇² sin α · N(cos α)/g₁[5], and N must be positive on the range.
    let theta_term = (&c.feedback.f_ss - &c.steady)
        .checked_div(&var(THETA_DOT).pow(2))?
        .checked_div(&Expr::sin(ALPHA))?;
    let numerator = &theta_term * c.g1_5;
    let ends = if theta_term.depends_on(THETA_DOT) {
        None
    } else {
        affine_in_cos_alpha(&numerator)?
    };
    let mut table_i_at_2r = crate::section3::rational_point()?;
    for (name, value) in table_i_at_2r.iter_mut() {
        if *name == C_Z {
            *value = Expr::ratio(1, 2)?;
        }
    }
    let (holds, derived) = match &ends {
        Some((at_zero, at_one)) => {
            let at_table = crate::section3::at_point(at_one, &table_i_at_2r)?;
            (
                at_zero.is_positive_for_positive_variables()
                    && at_one.equals(&parse("R*(I_xx - I_zz + M_b*c_z*(c_z + R))")?)
                    && at_table.is_positive_for_positive_variables(),
                format!(
                    "f_ss(alpha, theta_dot) - f_ss(alpha, 0) = theta_dot^2 sin(alpha) N(cos alpha)/g1[5], N affine: {} at cos(alpha) = 0, {} at cos(alpha) = 1 ({} for Table I with c_z = 2R)",
                    at_zero.canonical_string(),
                    at_one.canonical_string(),
                    at_table.canonical_string()
                ),
            )
        }
        None => (
            false,
            format!(
                "the theta_dot part is not theta_dot^2 sin(alpha) N(cos alpha)/g1[5]: {}",
                theta_term.canonical_string()
            ),
        ),
    };
    let mut grows = Claim {
        id: "VI.f_ss_range_grows",
        equation: "VI",
        claim: "f_ss(alpha_r, theta_dot) increases in range as |theta_dot| increases (Fig. 6)",
        printed: "increases in range",
    }
    .statement(derived, holds, Method::ExactSign);
    if holds {
        grows.verdict = Verdict::Differs;
        grows.correction = Some(
            "holds (for c_z > 0) exactly when I_xx - I_zz + M_b c_z (c_z + R) > 0; Table I has I_xx > I_zz, so it holds \
             there for every c_z > 0, but not for every body (a body with I_zz > I_xx + M_b c_z (c_z + R) loses range)"
                .into(),
        );
    }
    out.push(grows);
    Ok(out)
}
