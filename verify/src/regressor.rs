//! The regressor of the reduced equations (`wip_derive::regressor`), for
//! identification: not a claim of the paper. Each identity is proven on both
//! models; the base parameters are found by exact column reduction for the
//! parameters a builder measures (the masses) and for none; a mutated
//! regressor and a wrong dependency must both be refused.

use wip_derive::motors::derive_motors;
use wip_derive::regressor::{
    derive_regressor, physical_identifiability, reduce, Reduction, Regressor,
};
use wip_derive::variables::{
    Var, AXLE_INERTIA_XX, AXLE_INERTIA_ZZ, COULOMB_FRICTION, C_X, C_Z, FIRST_MOMENT_Z, GEAR_RATIO,
    I_WA, I_WD, I_XX, I_XZ, I_YY, I_ZZ, M_B, M_W, ROTOR_INERTIA, VISCOUS_FRICTION,
};
use wip_derive::{DerivedModel, Expr, Variant};

use crate::check::{Check, Claim, Method};

/// The equation column of these checks.
const EQUATION: &str = "regressor";

/// The known parameters a builder measures with a scale (the ruler's r and b,
/// g and the gear's N are the columns' coefficients).
const MEASURED: [Var; 2] = [M_B, M_W];

/// The physical parameters whose identifiability is reported, per model.
fn reported_parameters(variant: Variant) -> Vec<Var> {
    let mut out = vec![C_Z, I_YY, I_XX, I_ZZ, I_WA, I_WD];
    if variant == Variant::General {
        out.extend([C_X, I_XZ, ROTOR_INERTIA]);
    }
    out.extend([VISCOUS_FRICTION, COULOMB_FRICTION]);
    out
}

/// The checks and the report's section on the regressor of both models.
pub fn checks(
    paper: &DerivedModel,
    general: &DerivedModel,
) -> Result<(Vec<Check>, String), String> {
    let mut out = Vec::new();
    let mut text = String::from(
        "## The regressor and its base parameters (identification)\n\nThe reduced equations with the axle friction, `SᵀMS ν̇ + Sᵀ(MṠν + V) + SᵀE (c_v ω + c_c s) = SᵀE τ`, are linear in the standard parameters of the body about O (its mass M_b, its first moments h = M_b (c_x, c_z), its inertia about O, I_O = I_G + M_b (|c|² 1 − c cᵀ)), the wheels' M_w, I_wa, I_wd, the rotors' J_r and the friction c_v, c_c: `Y(x, ν̇) π = SᵀE τ` (`wip_derive::regressor`, emitted as `wip_dynamics::regressor`). With a voltage drive the same regressor holds with π divided by the motors' gain N k_t/R_m and c_v replaced by c_v + N² k_t k_e/R_m: without R_m (and k_t) every identified parameter is known only up to one common factor, and the back-EMF cannot be told from viscous friction.\n\nThe base parameters below come from exact column reduction (the columns at rational points of the state, r, b, g, N symbolic); every dependency is then proven on the full columns. A physical parameter is identifiable when every standard parameter it is made of is a base parameter alone.\n\n",
    );
    let mut regressors = Vec::new();
    for model in [paper, general] {
        let variant = model.variant;
        let regressor = derive_regressor(model)
            .map_err(|e| format!("deriving the {variant} model's regressor: {e}"))?;
        out.extend(
            identities(&regressor, model)
                .map_err(|e| format!("the {variant} regressor's identities cannot run: {e}"))?,
        );
        for (known, label) in [
            (&MEASURED[..], "m_b and m_w known"),
            (&[][..], "nothing known"),
        ] {
            let reduction = reduce(&regressor, known)
                .map_err(|e| format!("reducing the {variant} regressor ({label}): {e}"))?;
            out.push(base_check(&regressor, &reduction, label));
            text.push_str(&reduction_text(&regressor, &reduction, label));
        }
        regressors.push(regressor);
    }
    out.push(special_case(&regressors[0], &regressors[1]).map_err(|e| e.to_string())?);
    out.extend(mutations(&regressors[1]).map_err(|e| e.to_string())?);
    Ok((out, text))
}

fn identities(regressor: &Regressor, model: &DerivedModel) -> Result<Vec<Check>, String> {
    let variant = regressor.variant;
    let mut out = Vec::new();
    let free = regressor.columns.entries().iter().all(|e| {
        regressor
            .parameters
            .iter()
            .chain([C_X, C_Z, I_XX, I_YY, I_ZZ, I_XZ].iter())
            .all(|p| !e.depends_on(*p))
    });
    let in_standard =
        wip_derive::regressor::physical_value(regressor, &regressor.times_parameters())
            .map_err(|e| e.to_string())?;
    let id = format!("regressor.{variant}.linear");
    let claim = format!(
        "{variant} model: Y(x, nu') pi equals the reduced equations with friction, Y free of every parameter of pi ({} columns)",
        regressor.parameters.len()
    );
    out.push(
        Claim { id: &id, equation: EQUATION, claim: &claim, printed: "" }
            .statement(
                format!(
                    "columns free of pi: {free}; Y pi at pi's physical values minus the derived equations: {}",
                    if in_standard.equals(&regressor.equations) { "0" } else { "nonzero" }
                ),
                free && in_standard.equals(&regressor.equations),
                Method::Exact,
            )
            .required(),
    );
    let momentum = wip_derive::regressor::momentum_form(regressor);
    out.push(exact_identity(
        &format!("regressor.{variant}.momentum_form"),
        &format!("{variant} model: Y(x, nu') = d/dt P(alpha, nu) + Q(alpha, nu, s) along every motion, P = M(alpha) nu the momentum's columns and Q = Y(x, 0) - alpha' dP/dalpha, both free of the accelerations (the regression of `wip identify` needs none)"),
        momentum.as_ref().map(|form| {
            format!(
                "Y - dP/dt - Q = 0 exactly; P has {} nonzero entries of {}",
                form.momentum.entries().iter().filter(|e| !e.is_zero()).count(),
                form.momentum.entries().len()
            )
        }),
    ));
    let motors = derive_motors(model).map_err(|e| e.to_string())?;
    let voltage = wip_derive::regressor::voltage_drive_identity(regressor, &motors);
    out.push(exact_identity(
        &format!("regressor.{variant}.voltage_drive"),
        &format!("{variant} model: with tau = (N k_t/R_m)(V - N k_e omega), the equations over N k_t/R_m are Y pi' = S^T E V, pi' = pi R_m/(N k_t) with c_v + N^2 k_t k_e/R_m"),
        voltage.as_ref().map(|(gain, damping)| {
            format!(
                "gain {}, back-EMF damping {}",
                gain.readable(),
                damping.readable()
            )
        }),
    ));
    Ok(out)
}

/// A required exact check of an identity the derivation proves (`Ok` with
/// what it found) or refuses (`Err`).
fn exact_identity(
    id: &str,
    claim: &str,
    proof: Result<String, &wip_derive::error::DeriveError>,
) -> Check {
    let holds = proof.is_ok();
    Claim {
        id,
        equation: EQUATION,
        claim,
        printed: "",
    }
    .statement(
        proof.unwrap_or_else(|e| e.to_string()),
        holds,
        Method::Exact,
    )
    .required()
}

fn base_check(regressor: &Regressor, reduction: &Reduction, label: &str) -> Check {
    let variant = regressor.variant;
    let slug = if reduction.known.is_empty() {
        "nothing_known"
    } else {
        "masses_known"
    };
    let id = format!("regressor.{variant}.base.{slug}");
    let claim = format!(
        "{variant} model, {label}: {} base parameters of {} unknown columns; each dependency proven on the full columns, the base columns independent",
        reduction.rank(),
        reduction.unknown.len()
    );
    let derived = format!(
        "base: {}; dependent: {}",
        reduction
            .base
            .iter()
            .map(|b| b.physical.readable())
            .collect::<Vec<_>>()
            .join("; "),
        reduction
            .dependencies
            .iter()
            .map(|(d, _)| d.name())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Claim {
        id: &id,
        equation: EQUATION,
        claim: &claim,
        printed: "",
    }
    .statement(derived, true, Method::Exact)
    .required()
}

fn reduction_text(regressor: &Regressor, reduction: &Reduction, label: &str) -> String {
    let variant = regressor.variant;
    let mut text = format!(
        "### The {variant} model, {label}\n\n{} base parameters:\n\n| base parameter | in physical terms |\n|---|---|\n",
        reduction.rank()
    );
    for b in &reduction.base {
        text.push_str(&format!(
            "| {} | `{}` |\n",
            b.pivot.name(),
            b.physical.readable()
        ));
    }
    text.push('\n');
    if !reduction.dependencies.is_empty() {
        text.push_str(&format!(
            "Dependent columns (unidentifiable alone): {}.\n\n",
            reduction
                .dependencies
                .iter()
                .map(|(d, _)| format!("`{}`", d.name()))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    if !reduction.absorbed_known.is_empty() {
        text.push_str(&format!(
            "Known parameters whose columns lie in the span of the unknown ones (they would not be identifiable, so they fix no scale): {}.\n\n",
            reduction
                .absorbed_known
                .iter()
                .map(|d| format!("`{}`", d.name()))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    if !reduction.known.is_empty() {
        text.push_str("| physical parameter | identifiable | through |\n|---|---|---|\n");
        for p in reported_parameters(variant) {
            let (alone, through) = physical_identifiability(regressor, reduction, p);
            let why = if alone {
                "alone".to_string()
            } else {
                through
                    .iter()
                    .filter_map(|b| reduction.base.iter().find(|base| base.pivot == *b))
                    .map(|b| format!("`{}`", b.physical.readable()))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            text.push_str(&format!(
                "| {} | {} | {} |\n",
                p.name(),
                if alone { "yes" } else { "only in combination" },
                why
            ));
        }
        text.push('\n');
    }
    text
}

/// The paper model's regressor is the general one's at N = 1 on the paper's
/// columns.
fn special_case(paper: &Regressor, general: &Regressor) -> Result<Check, wip_derive::AlgebraError> {
    let one = Expr::one();
    let mut holds = true;
    for p in &paper.parameters {
        let (Some(a), Some(b)) = (paper.column(*p), general.column(*p)) else {
            holds = false;
            continue;
        };
        let b = b.try_map(|e| e.substitute(&[(GEAR_RATIO, &one)]))?;
        holds &= a.equals(&b);
    }
    Ok(Claim {
        id: "regressor.paper_is_general_at_n_1",
        equation: EQUATION,
        claim: "the paper model's regressor columns are the general model's at N = 1 (c_x = I_xz = J_r = 0 drop their columns)",
        printed: "",
    }
    .statement(format!("every shared column equal: {holds}"), holds, Method::Exact)
    .required())
}

/// A mutated regressor (one column's entries doubled) and a wrong dependency
/// (I_wd's column as the sum of the I_xx_O and I_zz_O columns) must both be refused by the
/// identities above.
fn mutations(general: &Regressor) -> Result<Vec<Check>, wip_derive::AlgebraError> {
    let mut mutated = general.clone();
    let j = general
        .parameters
        .iter()
        .position(|p| *p == FIRST_MOMENT_Z)
        .unwrap_or(0);
    for i in 0..3 {
        let doubled = &Expr::int(2) * general.columns.get(i, j);
        mutated.columns.set(i, j, doubled);
    }
    let refused = wip_derive::regressor::physical_value(&mutated, &mutated.times_parameters())
        .map(|m| !m.equals(&mutated.equations))
        .unwrap_or(true);
    let wd = general.column(I_WD);
    let xx = general.column(AXLE_INERTIA_XX);
    let zz = general.column(AXLE_INERTIA_ZZ);
    let wrong_dependency_refused = match (wd, xx, zz) {
        (Some(wd), Some(xx), Some(zz)) => {
            let half = &Expr::one().checked_div(&Expr::int(2))?;
            !wd.sub(&xx.add(&zz)).is_zero() && wd.map(|e| e * half).sub(&xx.add(&zz)).is_zero()
        }
        _ => false,
    };
    Ok(vec![Claim {
        id: "regressor.mutation",
        equation: EQUATION,
        claim: "a regressor with the h_z column doubled fails the identity Y pi = equations, and the wrong dependency Y_I_wd = Y_I_xx_O + Y_I_zz_O is refused while the true one, 2 (Y_I_xx_O + Y_I_zz_O), holds",
        printed: "",
    }
    .statement(
        format!("mutated column refused: {refused}; wrong dependency refused: {wrong_dependency_refused}"),
        refused && wrong_dependency_refused,
        Method::Exact,
    )
    .required()])
}
