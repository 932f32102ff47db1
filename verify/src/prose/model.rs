//! The prose's exact checks on a derived model: run on the paper model, and
//! on the general model (ids prefixed `general.` there).

use wip_derive::feedback::Feedback;
use wip_derive::lie::lie_bracket;
use wip_derive::variables::{
    Argument, ALPHA, ALPHA_DOT, COORDINATES, COS_ALPHA, COS_THETA, PHI_L, PHI_R, SIN_ALPHA,
    SIN_THETA, STATE, THETA, THETA_DOT, V, W_2,
};
use wip_derive::{DerivedModel, Expr, Matrix};

use super::{claim, message, reading, sentence_of};
use crate::check::{Check, Claim, Method, Verdict};
use crate::section5::positive_for_either_sign_of_c_z;

/// Every exact prose check on `model`.
pub fn checks(model: &DerivedModel, feedback: &Feedback) -> Result<Vec<Check>, String> {
    let steady = |id: &'static str, section, words, target| -> Result<Check, String> {
        steady_state(
            model,
            feedback,
            claim(id, section, words)?,
            sentence_of(id)?.printed,
            target,
        )
    };
    Ok(vec![
        wheel_angles(model)?,
        truncated_null_space(model, sentence_of("prose.truncated_s")?.printed)?,
        constraints(model)?,
        input_symmetry(model)?,
        functions_of_pitch(feedback)?,
        horizontal_limit(feedback)?,
        steady(
            "prose.steady_state_49",
            "V",
            "(49) is (48) in the steady state the sentence states, with w2 = 0 of (50) (alpha = alpha_r, alpha' = 0)",
            Target::WithoutYaw,
        )?,
        steady(
            "prose.steady_state_61",
            "VI-A",
            "(49) was found with the angular speeds the sentence names gone to zero",
            Target::WithoutYaw,
        )?,
        steady(
            "prose.proof_steady",
            "VI-B",
            "with the quantity the sentence calls negligible set to zero, v' of (48) is f_ss(alpha, theta') of (61)",
            Target::WithYaw,
        )?,
        internal_coordinate(feedback)?,
        positions(model)?,
        in_place_rotation(model)?,
        brockett(model)?,
    ])
}

/// Which f_ss a steady state must give.
#[derive(Clone, Copy)]
pub enum Target {
    /// f_ss(α) of (49), at θ̇ = 0.
    WithoutYaw,
    /// f_ss(α, θ̇) of (61).
    WithYaw,
}

/// The substitutions of a sentence's assignments; `None` for one the model
/// cannot take exactly (a pitch other than 0, a symbol it does not know).
fn substitutions(assignments: &[(&str, i64)]) -> Option<Vec<(wip_derive::variables::Var, Expr)>> {
    let mut out = Vec::new();
    for (name, value) in assignments {
        let n = Expr::int(*value);
        match *name {
            "alpha" if *value == 0 => {
                out.push((SIN_ALPHA, Expr::zero()));
                out.push((COS_ALPHA, Expr::one()));
            }
            "theta" if *value == 0 => {
                out.push((SIN_THETA, Expr::zero()));
                out.push((COS_THETA, Expr::one()));
            }
            "alpha_dot" => out.push((ALPHA_DOT, n)),
            "theta_dot" => out.push((THETA_DOT, n)),
            "v" => out.push((V, n)),
            _ => return None,
        }
    }
    Some(out)
}

/// The steady states of (49) and (61): v̇ of (48) with w₂ = 0 (what (50)
/// gives at α = α_r, α̇ = 0) under the sentence's assignments, against f_ss.
/// As printed first; then read with the dots the OCR drops restored (α for
/// α̇, θ for θ̇); a sentence whose reading does not give f_ss either fails.
pub fn steady_state(
    model: &DerivedModel,
    feedback: &Feedback,
    claim: Claim<'_>,
    printed: &str,
    target: Target,
) -> Result<Check, String> {
    // v̇ of (48): the closed loop's speed row in w, at w₂ = 0.
    let in_w = crate::section4::closed_loop_in_w(model, feedback).map_err(message)?;
    let rate = in_w[5]
        .substitute(&[(W_2, &Expr::zero())])
        .map_err(message)?;
    let wanted = match target {
        Target::WithoutYaw => feedback
            .f_ss
            .substitute(&[(THETA_DOT, &Expr::zero())])
            .map_err(message)?,
        Target::WithYaw => feedback.f_ss.clone(),
    };
    let gives = |assignments: &[(&str, i64)]| -> Result<Option<Expr>, String> {
        let Some(pairs) = substitutions(assignments) else {
            return Ok(None);
        };
        let pairs: Vec<_> = pairs.iter().map(|(v, e)| (*v, e)).collect();
        rate.substitute(&pairs).map(Some).map_err(message)
    };
    let as_printed = reading::assignments(printed);
    let restored: Vec<(&str, i64)> = as_printed
        .iter()
        .map(|(name, value)| {
            let name = match *name {
                "alpha" => "alpha_dot",
                "theta" => "theta_dot",
                other => other,
            };
            (name, *value)
        })
        .collect();
    let show = |a: &[(&str, i64)]| {
        a.iter()
            .map(|(n, v)| format!("{n} = {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let printed_gives = gives(&as_printed)?;
    let restored_gives = gives(&restored)?;
    let matches = |e: &Option<Expr>| e.as_ref().is_some_and(|e| e.equals(&wanted));
    let describe = |e: &Option<Expr>| {
        e.as_ref()
            .map_or_else(|| "not exact".to_string(), Expr::canonical_string)
    };
    let derived = format!(
        "v' of (48) with w2 = 0 at {{{}}} is {}; at {{{}}} it is {}; f_ss is {}",
        show(&as_printed),
        describe(&printed_gives),
        show(&restored),
        describe(&restored_gives),
        wanted.canonical_string()
    );
    let mut check = claim.statement(derived, matches(&printed_gives), Method::Exact);
    if check.verdict == Verdict::Fails && matches(&restored_gives) && !as_printed.is_empty() {
        check.verdict = Verdict::Ocr;
        check.correction = Some(format!(
            "the dots are lost: read {{{}}} for {{{}}} (as printed, the steady state makes v' {} instead of f_ss)",
            show(&restored),
            show(&as_printed),
            describe(&printed_gives)
        ));
    }
    Ok(check)
}

/// Section II after (11): φ_r and φ_l are cyclic (nothing in M, V, E, A or S
/// depends on them), and (9) gives their rates from v and θ̇.
fn wheel_angles(model: &DerivedModel) -> Result<Check, String> {
    let matrices = [
        &model.mass_matrix,
        &model.velocity_terms,
        &model.input_matrix,
        &model.constraint_matrix,
        &model.null_space,
    ];
    let cyclic = matrices.iter().all(|m| {
        m.entries()
            .iter()
            .all(|e| !e.depends_on(PHI_R) && !e.depends_on(PHI_L))
    });
    let s = &model.null_space;
    let nu = [Expr::var(ALPHA_DOT), Expr::var(V), Expr::var(THETA_DOT)];
    let rate = |row: usize| (0..3).fold(Expr::zero(), |sum, j| &sum + &(s.get(row, j) * &nu[j]));
    let parse = |t: &str| Expr::parse(t).map_err(message);
    let right = rate(4).equals(&parse("(v + b*theta_dot)/R")?);
    let left = rate(5).equals(&parse("(v - b*theta_dot)/R")?);
    let reduced = model.drift.rows() == 7;
    let holds = cyclic && right && left && reduced;
    Ok(claim(
        "prose.wheel_angles",
        "II",
        "phi_r, phi_l are decoupled from the rest of the state and found from v, theta' by (9), so the order drops by 2",
    )?
    .qualified(
        format!(
            "M, V, E, A and S free of phi_r, phi_l: {cyclic}; (9) gives phi_r' = (v + b theta')/R: {right}, phi_l' = (v - b theta')/R: {left}; the state (q, nu) of 9 entries becomes x of {} (13)",
            model.drift.rows()
        ),
        holds,
        Method::Exact,
        Verdict::Ocr,
        "(9) gives the rates: read phi_r', phi_l' for phi_r, phi_l (the dots are lost); the angles themselves follow only up to their initial values",
    ))
}

/// Section II before (13): removing S's last two rows leaves S_r of 4 × 3.
fn truncated_null_space(model: &DerivedModel, printed: &str) -> Result<Check, String> {
    let rows = reading::number_after(printed, "_{");
    let columns = reading::number_after(printed, "\\times");
    let s_r = model.null_space.select(&[0, 1, 2, 3], &[0, 1, 2]);
    let derived_shape = (s_r.rows(), model.null_space.columns());
    let printed_shape = rows.zip(columns);
    let as_printed = printed_shape == Some((derived_shape.0 as f64, derived_shape.1 as f64));
    let mut check = claim(
        "prose.truncated_s",
        "II",
        "removing the last two rows of S(q) leaves S_r(q_r) of the printed size",
    )?
    .statement(
        format!(
            "S is {} x {}; without its last two rows S_r is {} x {}; printed {:?}",
            model.null_space.rows(),
            model.null_space.columns(),
            derived_shape.0,
            derived_shape.1,
            printed_shape
        ),
        as_printed,
        Method::Exact,
    );
    if !as_printed && derived_shape == (4, 3) && printed_shape.is_some() {
        check.verdict = Verdict::Differs;
        check.correction = Some(
            "S_r is 4 x 3, not 4 x 2: removing rows leaves S's three columns, one per entry of nu = (alpha', v, theta'), and f1 = S_r nu (eq13.f1)"
                .into(),
        );
    }
    Ok(check)
}

/// Section II before (7): of the three no-slip constraints, the difference of
/// the two rolling ones has constant coefficients (holonomic), and S's
/// columns with their brackets span 5 dimensions of 6.
fn constraints(model: &DerivedModel) -> Result<Check, String> {
    let a = &model.constraint_matrix;
    let coordinates: Vec<Argument> = COORDINATES.iter().map(|c| c.position).collect();
    let difference: Vec<Expr> = (0..6).map(|j| a.get(1, j) - a.get(2, j)).collect();
    let constant = difference
        .iter()
        .all(|e| coordinates.iter().all(|q| !e.depends_on(q)));
    let s = &model.null_space;
    let column = |j: usize| Matrix::from_fn(6, 1, |i, _| s.get(i, j).clone());
    let (s1, s2, s3) = (column(0), column(1), column(2));
    let b12 = lie_bracket(&s1, &s2, &coordinates);
    let b13 = lie_bracket(&s1, &s3, &coordinates);
    let b23 = lie_bracket(&s2, &s3, &coordinates);
    let b223 = lie_bracket(&s2, &b23, &coordinates);
    let b323 = lie_bracket(&s3, &b23, &coordinates);
    let point = crate::section3::rational_point().map_err(message)?;
    let rank =
        crate::section3::exact_rank(&[&s1, &s2, &s3, &b12, &b13, &b23, &b223, &b323], &point)
            .map_err(message)?;
    let holds = constant && rank == 5;
    Ok(claim(
        "prose.constraints",
        "II",
        "the three no-slip constraints A(q) q' = 0 of (7) are nonholonomic",
    )?
    .qualified(
        format!(
            "row 2 - row 3 of A = ({}), free of q: {constant}; the columns of S and their brackets up to depth 3 have rank {rank} of 6 at the rational point",
            difference.iter().map(Expr::canonical_string).collect::<Vec<_>>().join(", ")
        ),
        holds,
        Method::ExactRank,
        Verdict::Differs,
        "two of the three are nonholonomic: row 2 - row 3 of (7), 2 b theta' - R phi_r' + R phi_l' = 0, has constant coefficients and integrates to theta = R (phi_r - phi_l)/(2 b) + theta_0 (holonomic); the motions of (9) fill 5 dimensions of the 6 of q, not 6. (The OCR's 'A q = 0' reads A q' = 0.)",
    ))
}

/// Section III before (23): g₁ and g₂ of (13) share their fifth and sixth
/// entries and have opposite seventh ones.
fn input_symmetry(model: &DerivedModel) -> Result<Check, String> {
    let g = &model.input_fields;
    let fifth = g.get(4, 0).equals(g.get(4, 1));
    let sixth = g.get(5, 0).equals(g.get(5, 1));
    let seventh = (g.get(6, 0) + g.get(6, 1)).is_zero();
    Ok(claim(
        "prose.input_symmetry",
        "III",
        "the fifth and sixth entries of g1 and g2 are equal and the seventh has the opposite sign",
    )?
    .statement(
        format!("g1[5] = g2[5]: {fifth}; g1[6] = g2[6]: {sixth}; g1[7] = -g2[7]: {seventh}"),
        fifth && sixth && seventh,
        Method::Exact,
    ))
}

/// Section IV after (39) and (42): g₁\[5\], g₁\[6\] after (23) depend on α
/// alone among the state's entries.
fn functions_of_pitch(feedback: &Feedback) -> Result<Check, String> {
    let others: Vec<&Argument> = STATE
        .iter()
        .filter(|a| **a != Argument::Angle(ALPHA))
        .collect();
    let only_pitch = |e: &Expr| others.iter().all(|a| !e.depends_on(*a));
    let holds = only_pitch(&feedback.g1_5) && only_pitch(&feedback.g1_6);
    Ok(claim(
        "prose.g1_of_alpha",
        "IV",
        "g1[5] and g1[6] are functions of x4 = alpha only",
    )?
    .statement(
        format!(
            "g1[5] = {}; g1[6] = {}: free of x_o, y_o, theta, alpha', v, theta': {holds}",
            feedback.g1_5.canonical_string(),
            feedback.g1_6.canonical_string()
        ),
        holds,
        Method::Exact,
    ))
}

/// Section V, note 2: g₁\[5\] and g₁\[6\] at the horizontal body (cos α = 0,
/// sin α = ±1) keep their signs for every robot.
fn horizontal_limit(feedback: &Feedback) -> Result<Check, String> {
    let mut values = Vec::new();
    let mut holds = true;
    for sine in [1, -1] {
        let at = |e: &Expr| {
            e.substitute(&[(SIN_ALPHA, &Expr::int(sine)), (COS_ALPHA, &Expr::zero())])
                .map_err(message)
        };
        let g5 = at(&feedback.g1_5)?;
        let minus_g6 = -&at(&feedback.g1_6)?;
        holds &= positive_for_either_sign_of_c_z(&g5).map_err(message)?
            && positive_for_either_sign_of_c_z(&minus_g6).map_err(message)?;
        values.push(format!(
            "sin(alpha) = {sine}: g1[5] = {}, -g1[6] = {}",
            g5.canonical_string(),
            minus_g6.canonical_string()
        ));
    }
    Ok(claim(
        "prose.horizontal_limit",
        "V",
        "the limiting case of the signs g1[5] > 0, g1[6] < 0 is the body pitched horizontal",
    )?
    .qualified(
        format!("at the horizontal body (cos(alpha) = 0): {}", values.join("; ")),
        holds,
        Method::ExactSign,
        Verdict::Differs,
        "at the horizontal body g1[5] = M_b R^2 + 2 M_w R^2 + 2 I_wa > 0 and g1[6] = -R (I_yy + M_b c_z^2) < 0 for every robot and either sign of c_z: the signs do not end there. Where they can end is the upright body, cos(alpha) = 1, for c_z < 0 (V.g1_5_positive, V.g1_6_negative); the horizontal bounds the operating range, not the signs",
    ))
}

/// Section V's remark on the internal dynamics: φ₃ = −α̇ g₁\[6\] + v g₁\[5\] is
/// linear in (α̇, v) with factors bounded in α, so it is bounded when they are
/// and goes to 0 with them.
fn internal_coordinate(feedback: &Feedback) -> Result<Check, String> {
    let phi_3 = crate::section4::phi_3(feedback).map_err(message)?;
    let euler = &phi_3
        - &(&(&Expr::var(ALPHA_DOT) * &phi_3.partial(ALPHA_DOT))
            + &(&Expr::var(V) * &phi_3.partial(V)));
    let linear = euler.is_zero()
        && phi_3.partial(ALPHA_DOT).partial(ALPHA_DOT).is_zero()
        && phi_3.partial(V).partial(V).is_zero();
    let bounded = |e: &Expr| -> Result<bool, String> {
        let denominator = e.numerator().checked_div(e).map_err(message)?;
        Ok(!denominator.depends_on(SIN_ALPHA) && !denominator.depends_on(COS_ALPHA))
    };
    let factors = bounded(&feedback.g1_5)? && bounded(&feedback.g1_6)?;
    Ok(claim(
        "prose.phi3",
        "V-B",
        "phi3 is a linear combination of v and alpha' with factors g1[5], g1[6] bounded in alpha, so it stays bounded (and goes to 0) with them",
    )?
    .statement(
        format!(
            "phi3 = {}: linear in (alpha', v): {linear}; g1[5] and g1[6] polynomials in sin(alpha), cos(alpha) (no alpha in a denominator): {factors}",
            phi_3.canonical_string()
        ),
        linear && factors,
        Method::Exact,
    ))
}

/// Section V's remark: x_o and y_o grow with v; their rates are bounded by |v|.
fn positions(model: &DerivedModel) -> Result<Check, String> {
    let x_rate = model.drift.get(0, 0);
    let y_rate = model.drift.get(1, 0);
    let speed = Expr::var(V);
    let identity = &(&(x_rate * x_rate) + &(y_rate * y_rate)) - &(&speed * &speed);
    let inputs_free = (0..2)
        .all(|i| model.input_fields.get(i, 0).is_zero() && model.input_fields.get(i, 1).is_zero());
    let holds = identity.is_zero() && inputs_free;
    Ok(claim(
        "prose.positions",
        "V-B",
        "as v is bounded, x_o and y_o are bounded (after: phi1 = x_o, phi2 = y_o will not be bounded)",
    )?
    .qualified(
        format!(
            "x_o'^2 + y_o'^2 - v^2 = {} and no input enters x_o', y_o': {holds}",
            identity.canonical_string()
        ),
        holds,
        Method::Exact,
        Verdict::Ocr,
        "read x_o', y_o' for x_o, y_o (the dots are lost): x_o'^2 + y_o'^2 = v^2, so a bounded v bounds the rates; the positions integrate v cos(theta), v sin(theta) and grow without bound at v_d != 0, as the sentence before says",
    ))
}

/// Section VI's opening: upright (α = 0, α̇ = 0) and at rest (v = 0), the
/// point O stays put and the body stays upright at any yaw rate, so an
/// in-place rotation through (43) and (33) is possible.
fn in_place_rotation(model: &DerivedModel) -> Result<Check, String> {
    let at = |e: &Expr| {
        e.substitute(&[
            (SIN_ALPHA, &Expr::zero()),
            (COS_ALPHA, &Expr::one()),
            (ALPHA_DOT, &Expr::zero()),
            (V, &Expr::zero()),
        ])
        .map_err(message)
    };
    let rows = [0, 1, 3, 4, 5, 6];
    let mut zero = Vec::new();
    for row in rows {
        zero.push((row, at(model.drift.get(row, 0))?.is_zero()));
    }
    let holds = zero.iter().all(|(_, z)| *z);
    Ok(claim(
        "prose.in_place_rotation",
        "VI",
        "once the position is reached, the orientation is set by an in-place rotation through the linear subsystem (43) and the feedback (33), (23)",
    )?
    .statement(
        format!(
            "at alpha = 0, alpha' = 0, v = 0 and any theta', the drift's rows x_o', y_o', alpha', alpha'', v', theta'' vanish: {}",
            zero.iter()
                .map(|(row, z)| format!("row {}: {z}", row + 1))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        holds,
        Method::Exact,
    ))
}

/// Section VI: Brockett's necessary condition fails: x_o' and y_o' are
/// v cos θ and v sin θ whatever the input, so near θ = 0 no input gives a
/// small sideways velocity.
fn brockett(model: &DerivedModel) -> Result<Check, String> {
    let v = Expr::var(V);
    let x_rate = model.drift.get(0, 0).equals(&(&v * &Expr::cos(THETA)));
    let y_rate = model.drift.get(1, 0).equals(&(&v * &Expr::sin(THETA)));
    let inputs_free = (0..2)
        .all(|i| model.input_fields.get(i, 0).is_zero() && model.input_fields.get(i, 1).is_zero());
    let holds = x_rate && y_rate && inputs_free;
    Ok(claim(
        "prose.brockett",
        "VI",
        "the system violates a necessary condition of Brockett's theorem",
    )?
    .statement(
        format!(
            "x_o' = v cos(theta): {x_rate}; y_o' = v sin(theta): {y_rate}; no input enters them: {inputs_free}. So (x, u) -> f(x) + g(x) u misses every (x_o', y_o') = (0, e), e != 0, with theta near 0 (it needs cos(theta) = 0): the map is not onto a neighbourhood of 0, which Brockett's condition requires of a continuously stabilizable system"
        ),
        holds,
        Method::Exact,
    ))
}
