//! The prose's checks of the paper's own statements: the body's symmetry, a
//! cross-reference, the torque vector, the integers r_i, the gains' effect,
//! the units of k̂ and ε, the lower-level loops' convergence at the tables'
//! gains and the tables' inertias.

use wip_derive::variables::audit::{
    ALPHA_M, ALPHA_R, E_TRACK, F_SS, K_A, K_AV, K_Q, K_QV, K_R, K_V, V_D, V_SS,
};
use wip_derive::variables::{ALPHA_DOT, TAU_L, THETA_DOT};
use wip_derive::Expr;

use super::{claim, message, reading, sentence_of, Sentence, SENTENCES};
use crate::check::{transcribed, Alternative, Check, Claim, Method, Verdict};
use crate::paper::EQ_6_TAU;
use crate::section3::LieSummary;

/// The rows of a table, in order (the first row is the title's line).
pub fn table_rows(table: &str) -> Vec<&'static Sentence> {
    SENTENCES.iter().filter(|s| s.section == table).collect()
}

/// Row `index` of Table I or II (0: the first line), or an error naming it.
pub fn row(table: &str, index: usize) -> Result<&'static str, String> {
    table_rows(table)
        .get(index)
        .map(|s| s.printed)
        .ok_or_else(|| format!("{table} has no row {index} in the prose inventory"))
}

/// Row `index`'s number, or an error naming the row.
pub fn row_number(table: &str, index: usize) -> Result<f64, String> {
    let printed = row(table, index)?;
    reading::row_value(printed).ok_or_else(|| format!("{table}'s row '{printed}' has no number"))
}

/// Every check of the paper's statements.
pub fn checks(lie: &LieSummary) -> Result<Vec<Check>, String> {
    Ok(vec![
        symmetry(sentence_of("prose.symmetry")?.printed)?,
        cross_reference()?,
        torque_vector()?,
        nonincreasing(lie, sentence_of("prose.r_nonincreasing")?.printed)?,
        gains_set_the_pace()?,
        rate_in_exponent()?,
        rate_in_gate()?,
        subsecond(
            "prose.subsecond",
            "V-A",
            "with Table I's gains the lower-level loops of (50) converge within a second",
            &[("theta", 12, 11), ("alpha", 14, 13)],
            "Table I",
        )?,
        subsecond(
            "prose.subsecond_position",
            "VI-C",
            "with Table II's gains the lower-level loop (79) converges within a second",
            &[("alpha", 3, 2)],
            "Table II",
        )?,
        lower_level_rest()?,
        wheels()?,
        body()?,
    ])
}

/// The entries of a centre of mass (x, y, z) and the products of inertia
/// (xy, xz, yz) a body symmetric under `q` (a diagonal of ±1) must have at 0:
/// a centre entry k with q_k = −1, a product jk with q_j q_k = −1.
fn forced_zero(q: [i32; 3]) -> (Vec<usize>, Vec<(usize, usize)>) {
    let centre = (0..3).filter(|&k| q[k] == -1).collect();
    let products = [(0, 1), (0, 2), (1, 2)]
        .into_iter()
        .filter(|&(j, k)| q[j] * q[k] == -1)
        .collect();
    (centre, products)
}

/// Section II: "I_xz = 0 if we take c_x = 0 and assume that the body is
/// symmetric about the x_b axis", and after (12) "This implies that I_xz = 0
/// and c_x = 0". Decided on the symmetry the sentence names.
pub fn symmetry(printed: &str) -> Result<Check, String> {
    let axis_index = reading::math_segments(printed)
        .into_iter()
        .rev()
        .find_map(|m| match m.chars().next() {
            Some('x') => Some(0),
            Some('y') => Some(1),
            Some('z') => Some(2),
            _ => None,
        })
        .ok_or_else(|| "the symmetry sentence names no axis".to_string())?;
    let about_axis = printed.contains("axis");
    let names = ["x", "y", "z"];
    let q_of = |mirror: bool| {
        let mut q = if mirror { [1; 3] } else { [-1; 3] };
        q[axis_index] = if mirror { -1 } else { 1 };
        q
    };
    let claim_holds = |q: [i32; 3]| {
        let (centre, products) = forced_zero(q);
        // I_xz = 0 and c_x = 0, with c_z free (the model needs c_z != 0).
        centre.contains(&0) && products.contains(&(0, 2)) && !centre.contains(&2)
    };
    let describe = |q: [i32; 3]| {
        let (centre, products) = forced_zero(q);
        format!(
            "forces c_{} = 0 and I_{} = 0",
            centre
                .iter()
                .map(|&k| names[k])
                .collect::<Vec<_>>()
                .join(", c_"),
            products
                .iter()
                .map(|&(j, k)| format!("{}{}", names[j], names[k]))
                .collect::<Vec<_>>()
                .join(", I_")
        )
    };
    let printed_q = q_of(!about_axis);
    // Every mirror and half-turn about a body axis that gives the claim.
    let mut giving = Vec::new();
    for k in 0..3 {
        for mirror in [true, false] {
            let mut q = if mirror { [1; 3] } else { [-1; 3] };
            q[k] = if mirror { -1 } else { 1 };
            if claim_holds(q) {
                giving.push(if mirror {
                    format!("the mirror {0}_b -> -{0}_b", names[k])
                } else {
                    format!("a half-turn about the {}_b axis", names[k])
                });
            }
        }
    }
    // Two unit masses at (1, 0, 1) and (-1, 0, -1): centre 0, I_xz = -sum m x z.
    let masses: [[i32; 3]; 2] = [[1, 0, 1], [-1, 0, -1]];
    let counterexample_i_xz: i32 = -masses.iter().map(|p| p[0] * p[2]).sum::<i32>();
    let derived = format!(
        "the sentence's symmetry ({} the {} axis) {}; the symmetries that give I_xz = 0 and c_x = 0 with c_z free: {}; with c_x = 0 alone, unit masses at (1, 0, 1) and (-1, 0, -1) have I_xz = {counterexample_i_xz}",
        if about_axis { "a half-turn about" } else { "a mirror across" },
        names[axis_index],
        describe(printed_q),
        giving.join(", ")
    );
    let mut check = claim(
        "prose.symmetry",
        "II",
        "a body symmetric about the x_b axis has I_xz = 0 and c_x = 0",
    )?
    .statement(derived, claim_holds(printed_q), Method::Exact);
    if check.verdict == Verdict::Fails && !giving.is_empty() {
        check.verdict = Verdict::Differs;
        check.correction = Some(format!(
            "I_xz = 0 and c_x = 0 (c_z free) follow from {} (a body symmetric front to back), not from symmetry about the {}_b axis, which forces c_z = 0 (no balancing: f_ss = 0) and leaves c_x free; and c_x = 0 alone does not make I_xz zero",
            giving.join(" or "),
            names[axis_index]
        ));
    }
    Ok(check)
}

/// Section II after (5): "A(q) is the nonholonomic constraints matrix derived
/// in the next section": (7) is printed in the section of the sentence after it.
fn cross_reference() -> Result<Check, String> {
    let sentence = sentence_of("prose.cross_reference_7")?;
    let section_of_7 = SENTENCES
        .iter()
        .find(|s| s.place == "after (7)")
        .map(|s| s.section)
        .ok_or_else(|| "the inventory has no sentence after (7)".to_string())?;
    let next = match sentence.section {
        "II" => "III",
        "III" => "IV",
        other => other,
    };
    let says_next = sentence.printed.contains("next section");
    let holds = !says_next || section_of_7 == next;
    let mut check = claim(
        "prose.cross_reference_7",
        "II",
        "the constraint matrix A(q) is derived in the next section",
    )?
    .statement(
        format!(
            "(7) is printed in Section {section_of_7}; the sentence is in Section {}",
            sentence.section
        ),
        holds,
        Method::Exact,
    );
    if !holds {
        check.verdict = Verdict::Differs;
        check.correction = Some(format!(
            "A(q) is (7), two sentences later in Section {section_of_7}, not in Section {next}"
        ));
    }
    Ok(check)
}

/// (6): τ = (τ_r, τ) as printed; the derivation's inputs are (τ_r, τ_l).
fn torque_vector() -> Result<Check, String> {
    let printed = Expr::parse(EQ_6_TAU[1]).ok();
    let reading = transcribed("eq6.tau", "tau_l").map_err(message)?;
    let mut check = claim(
        "prose.torque_vector",
        "II",
        "tau of (6) is the input vector (tau_r, tau_l)",
    )?
    .compare_with(
        printed.as_ref(),
        &Expr::var(TAU_L),
        vec![Alternative::Reading(
            "the second entry is tau_l: its subscript is lost (u = (tau_r, tau_l) in (13))".into(),
            reading,
        )],
    );
    check.derived = format!("inputs ({}, {})", EQ_6_TAU[0], check.derived);
    Ok(check)
}

/// Section III after (31): "they are positive and nonincreasing".
fn nonincreasing(lie: &LieSummary, printed: &str) -> Result<Check, String> {
    let r = &lie.r;
    let decreasing = r.windows(2).all(|w| w[0] >= w[1]);
    let positive = r.iter().all(|&x| x > 0);
    let says_positive = printed.contains(" positive");
    let holds = decreasing && (positive || !says_positive);
    let mut check = claim(
        "prose.r_nonincreasing",
        "III",
        "the integers r_i are positive and nonincreasing, so no more need be computed",
    )?
    .statement(format!("r = {r:?}"), holds, Method::ExactRank);
    if !holds && decreasing {
        check.verdict = Verdict::Differs;
        check.correction = Some(
            "nonnegative, not positive: r2 = 0; being nonincreasing, every later r_i is 0 too, which is why none need be computed"
                .into(),
        );
    }
    Ok(check)
}

/// Section V-B after (58): the gains k_r, k_v set the higher level's pace:
/// α̇_r of (54) is linear and homogeneous in (k_r, k_v).
fn gains_set_the_pace() -> Result<Check, String> {
    let var = Expr::var;
    let gap = &(&var(ALPHA_M) * &var(ALPHA_M)) - &(&var(ALPHA_R) * &var(ALPHA_R));
    let ratio = var(F_SS).checked_div(&var(ALPHA_R)).map_err(message)?;
    let rate = &-&(&var(K_R) * &var(F_SS))
        - &(&(&(&var(K_V) * &gap.pow(2)) * &(&var(V_SS) - &var(V_D))) * &ratio);
    let euler = &rate - &(&(&var(K_R) * &rate.partial(K_R)) + &(&var(K_V) * &rate.partial(K_V)));
    let linear =
        rate.partial(K_R).partial(K_R).is_zero() && rate.partial(K_V).partial(K_V).is_zero();
    let holds = euler.is_zero() && linear;
    Ok(claim(
        "prose.gains_slow",
        "V-B",
        "the higher level's dynamics are slowed by lowering the gains k_r, k_v",
    )?
    .statement(
        format!(
            "alpha_r' of (54) = {}: homogeneous of degree 1 in (k_r, k_v): {holds}, so scaling both by s < 1 scales the reference's rate by s (the factor exp(-k_hat |alpha'|) does not change this)",
            rate.canonical_string()
        ),
        holds,
        Method::Exact,
    ))
}

/// Units: whether `symbol` in a unit of (s, rad) powers `unit` is dimensionless
/// when multiplied (`product`) or comparable (`!product`).
fn dimension_check(symbol: &str, unit: (i32, i32), product: bool) -> Option<bool> {
    let (s, r) = reading::symbol_dimensions(symbol)?;
    Some(if product {
        s + unit.0 == 0 && r + unit.1 == 0
    } else {
        (s, r) == unit
    })
}

/// A dimensional reading: the symbol the sentence prints against the unit the
/// table gives, then with the dot restored.
fn dimensional(
    claim: Claim<'static>,
    symbol: Option<&str>,
    unit_row: &str,
    product: bool,
    correction: &str,
) -> Check {
    let unit = reading::row_unit(unit_row);
    let powers = reading::seconds_and_radians(unit);
    let symbol = symbol.unwrap_or("none");
    let restored = match symbol {
        "alpha" => "alpha_dot",
        "theta" => "theta_dot",
        other => other,
    };
    let printed_fits = powers.and_then(|p| dimension_check(symbol, p, product)) == Some(true);
    let restored_fits = powers.and_then(|p| dimension_check(restored, p, product)) == Some(true);
    let mut check = claim.statement(
        format!(
            "the table's unit {unit} is s^{} rad^{}; {symbol} fits it: {printed_fits}; {restored} fits it: {restored_fits}",
            powers.map_or(0, |p| p.0),
            powers.map_or(0, |p| p.1)
        ),
        printed_fits,
        Method::Dimensions,
    );
    if !printed_fits && restored_fits {
        check.verdict = Verdict::Ocr;
        check.correction = Some(correction.to_string());
    }
    check
}

/// Section V-B: the factor e^{−k̂|α|} with k̂ in s/rad (Table I).
fn rate_in_exponent() -> Result<Check, String> {
    let printed = sentence_of("prose.pitch_rate_factor")?.printed;
    let k_hat_row = table_rows("Table I")
        .into_iter()
        .find(|s| s.printed.contains("\\hat{k}"))
        .ok_or_else(|| "Table I has no k_hat row".to_string())?;
    Ok(dimensional(
        claim(
            "prose.pitch_rate_factor",
            "V-B",
            "(54) is multiplied by exp(-k_hat |alpha|) with k_hat in s/rad, so that alpha_r stays nearly constant while the pitch rate is high",
        )?,
        reading::inside_bars(printed),
        k_hat_row.printed,
        true,
        "read exp(-k_hat |alpha'|): with k_hat in s/rad (Table I) the exponent is a number only for a rate in rad/s, and the next sentence names 'the real pitch rate'; there too 'alpha_r remains small' reads alpha_r' (alpha_r remains almost constant)",
    ))
}

/// Section VI-D: the gate |α| ≤ ε with ε in rad/s (Table II).
fn rate_in_gate() -> Result<Check, String> {
    let printed = sentence_of("prose.gating_rate")?.printed;
    let epsilon_row = table_rows("Table II")
        .into_iter()
        .find(|s| s.printed.contains("\\epsilon"))
        .ok_or_else(|| "Table II has no epsilon row".to_string())?;
    Ok(dimensional(
        claim(
            "prose.gating_rate",
            "VI-D",
            "the higher level runs only when |alpha| <= epsilon, epsilon in rad/s",
        )?,
        reading::inside_bars(printed),
        epsilon_row.printed,
        false,
        "read |alpha'| <= epsilon: Table II gives epsilon in rad/s, a rate, and a settled lower level is one whose pitch rate is small (the pitch itself settles at alpha_r, not 0)",
    ))
}

/// The slowest decay rate of λ² + c λ + k for c, k > 0.
fn slowest_decay(c: f64, k: f64) -> f64 {
    let discriminant = c * c - 4.0 * k;
    if discriminant < 0.0 {
        c / 2.0
    } else {
        (c - discriminant.sqrt()) / 2.0
    }
}

/// The lower-level loops λ² + k_rate λ + k at a table's gains converge to 2 %
/// (an envelope e^{−σ t} down to 1/50) within a second. `loops` names each
/// loop with its (rate gain, gain) rows.
fn subsecond(
    id: &'static str,
    section: &'static str,
    words: &'static str,
    loops: &[(&str, usize, usize)],
    table: &str,
) -> Result<Check, String> {
    let mut parts = Vec::new();
    let mut slow = Vec::new();
    for (name, rate_row, gain_row) in loops {
        let (c, k) = (row_number(table, *rate_row)?, row_number(table, *gain_row)?);
        let sigma = slowest_decay(c, k);
        let time = 50f64.ln() / sigma;
        parts.push(format!(
            "{name}: lambda^2 + {c} lambda + {k}, slowest decay e^(-{} t), 2 % in {} s",
            wip_sim::number::significant(sigma, 3),
            wip_sim::number::significant(time, 2)
        ));
        if time >= 1.0 {
            slow.push((name.to_string(), c, time));
        }
    }
    let mut check =
        claim(id, section, words)?.statement(parts.join("; "), slow.is_empty(), Method::Numeric);
    if let [(name, c, time)] = slow.as_slice() {
        check.verdict = Verdict::Differs;
        check.correction = Some(format!(
            "the {name} loop is not subsecond at {table}'s gains: its rate gain {c} gives an envelope e^(-{} t), {} s to 2 %; a rate gain of at least 2 ln 50 = {} makes it subsecond",
            c / 2.0,
            wip_sim::number::significant(*time, 2),
            wip_sim::number::significant(2.0 * 50f64.ln(), 3)
        ));
    }
    Ok(check)
}

/// Section V-A: "This controller tracks θ̂_d, α_r while taking θ̂, α to 0 in
/// steady state": at rest, (50) leaves only e = 0 for each loop.
fn lower_level_rest() -> Result<Check, String> {
    let var = Expr::var;
    let w_1 = &-&(&var(K_QV) * &var(THETA_DOT)) - &(&var(K_Q) * &var(E_TRACK));
    let w_2 = &-&(&var(K_AV) * &var(ALPHA_DOT)) - &(&var(K_A) * &var(E_TRACK));
    let at_rest = |w: &Expr| {
        w.substitute(&[(THETA_DOT, &Expr::zero()), (ALPHA_DOT, &Expr::zero())])
            .map_err(message)
    };
    let (r1, r2) = (at_rest(&w_1)?, at_rest(&w_2)?);
    // At rest w = 0; w is -k e with k > 0, so e = 0.
    let only_zero = |r: &Expr| {
        (-&r.partial(E_TRACK)).is_positive_for_positive_variables()
            && r.substitute(&[(E_TRACK, &Expr::zero())])
                .is_ok_and(|z| z.is_zero())
    };
    let holds = only_zero(&r1) && only_zero(&r2);
    Ok(claim(
        "prose.lower_level_rest",
        "V-A",
        "the lower level (50) tracks theta_d and alpha_r and takes the rates to 0",
    )?
    .qualified(
        format!(
            "at rest (theta'' = w1 = 0, alpha'' = w2 = 0, rates 0) (50) gives w1 = {}, w2 = {}: zero only for the errors theta - theta_d = 0, alpha - alpha_r = 0",
            r1.canonical_string(),
            r2.canonical_string()
        ),
        holds,
        Method::Exact,
        Verdict::Ocr,
        "read theta_d for theta-hat_d, and theta', alpha' for theta-hat, alpha: at rest (50) leaves theta = theta_d and alpha = alpha_r, and only the rates go to 0 (alpha itself goes to alpha_r, which is not 0 while the vehicle accelerates)",
    ))
}

/// Table I: the wheel is a uniform disc, I_wa = M_w R²/2 and I_wd = I_wa/2 to
/// the printed four decimals.
fn wheels() -> Result<Check, String> {
    let (m_w, r) = (row_number("Table I", 1)?, row_number("Table I", 2)?);
    let (i_wa, i_wd) = (row_number("Table I", 8)?, row_number("Table I", 9)?);
    let disc = m_w * r * r / 2.0;
    let holds = (disc - i_wa).abs() <= 5e-5 && (disc / 2.0 - i_wd).abs() <= 5e-5;
    Ok(claim(
        "prose.table_i.wheel",
        "Table I",
        "Table I's wheel: M_w, R, I_wa and I_wd are those of one body",
    )?
    .statement(
        format!("M_w R^2/2 = {disc} (printed I_wa = {i_wa}); M_w R^2/4 = {} (printed I_wd = {i_wd}): a uniform disc, to the printed four decimals", disc / 2.0),
        holds,
        Method::Numeric,
    ))
}

/// Table I: the body's principal moments obey the triangle inequalities.
fn body() -> Result<Check, String> {
    let (x, y, z) = (
        row_number("Table I", 5)?,
        row_number("Table I", 6)?,
        row_number("Table I", 7)?,
    );
    let holds = x + y >= z && y + z >= x && z + x >= y && x > 0.0 && y > 0.0 && z > 0.0;
    Ok(claim(
        "prose.table_i.body",
        "Table I",
        "Table I's I_xx, I_yy, I_zz are the principal moments of a rigid body",
    )?
    .statement(
        format!(
            "I_xx + I_yy = {} >= I_zz = {z}; I_yy + I_zz = {} >= I_xx = {x}; I_zz + I_xx = {} >= I_yy = {y}",
            wip_sim::number::significant(x + y, 6),
            wip_sim::number::significant(y + z, 6),
            wip_sim::number::significant(z + x, 6)
        ),
        holds,
        Method::Numeric,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_symmetry_check_reads_the_axis_the_sentence_names() {
        let printed = sentence_of("prose.symmetry").unwrap().printed;
        let check = symmetry(printed).unwrap();
        assert_eq!(check.verdict, Verdict::Differs, "{check:#?}");
        // A half-turn about z_b gives the claim as printed; one about y_b
        // forces c_x = c_z = 0 but not I_xz = 0, and the correction names the
        // symmetries that do give it.
        let about_z = symmetry(&printed.replace("$x_b$", "$z_b$")).unwrap();
        assert_eq!(about_z.verdict, Verdict::Matches, "{about_z:#?}");
        let about_y = symmetry(&printed.replace("$x_b$", "$y_b$")).unwrap();
        assert_eq!(about_y.verdict, Verdict::Differs, "{about_y:#?}");
        assert!(
            about_y.derived.contains("forces c_x, c_z = 0"),
            "{}",
            about_y.derived
        );
    }

    #[test]
    fn the_units_read_the_symbol_inside_the_bars() {
        let check = rate_in_exponent().unwrap();
        assert_eq!(check.verdict, Verdict::Ocr, "{check:#?}");
        let printed = sentence_of("prose.pitch_rate_factor").unwrap().printed;
        let row = table_rows("Table I")
            .into_iter()
            .find(|s| s.printed.contains("\\hat{k}"))
            .unwrap()
            .printed;
        let claim = || Claim {
            id: "t",
            equation: "V",
            claim: "",
            printed,
        };
        let dotted = dimensional(
            claim(),
            reading::inside_bars(&printed.replace("|\\alpha|", "|\\dot{\\alpha}|")),
            row,
            true,
            "",
        );
        assert_eq!(dotted.verdict, Verdict::Matches);
        let wrong_unit = dimensional(claim(), Some("alpha"), "$\\hat{k}$ 100 s", true, "");
        assert_eq!(wrong_unit.verdict, Verdict::Fails);
    }

    #[test]
    fn the_heading_loop_of_table_i_is_not_subsecond() {
        let check = subsecond(
            "prose.subsecond",
            "V-A",
            "",
            &[("theta", 12, 11), ("alpha", 14, 13)],
            "Table I",
        )
        .unwrap();
        assert_eq!(check.verdict, Verdict::Differs, "{check:#?}");
        let position = subsecond(
            "prose.subsecond_position",
            "VI-C",
            "",
            &[("alpha", 3, 2)],
            "Table II",
        )
        .unwrap();
        assert_eq!(position.verdict, Verdict::Matches, "{position:#?}");
    }
}
