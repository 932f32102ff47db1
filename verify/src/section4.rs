//! Section IV: the partial feedback linearization. The closed loop after (23)
//! in the inputs (v₁, v₂) (32), the feedback (33)–(34) to (w₁, w₂), the new
//! fields (35) and drift (36), the conditions (37)–(40) on the coordinates φ_i
//! and the choice (41), the coordinate change z = T(x) of (42) with the
//! determinant of its Jacobian in closed form, and the transformed dynamics
//! (43)–(45) component by component. Every check is an exact identity.
//!
//! The printed right-hand sides are written in terms of g₁\[5\], g₁\[6\], f₂\[i\] and
//! their derivatives; each is built here from the derived g₁\[5\], g₁\[6\], f₂ with
//! the printed structure, and compared with what the derivation gives.

use wip_derive::feedback::Feedback;
use wip_derive::model::STATE;
use wip_derive::{AlgebraError, DerivedModel, Expr, Matrix};

use crate::check::{run_table, show_vector, Check, Claim, Method};
use crate::section3::feedback_fields;
use wip_derive::variables::{ALPHA, ALPHA_DOT, THETA, THETA_DOT, V, V_1, V_2, W_1, W_2, X_O, Y_O};

/// The closed loop ẋ after the feedback (33)–(34) as a function of x and (w₁, w₂).
pub fn closed_loop_in_w(
    model: &DerivedModel,
    feedback: &Feedback,
) -> Result<Vec<Expr>, AlgebraError> {
    let (g1, g2) = feedback_fields(feedback);
    Ok((0..7)
        .map(|i| {
            &(model.drift.get(i, 0) + &(g1.get(i, 0) * &feedback.v1_of_w))
                + &(g2.get(i, 0) * &feedback.v2_of_w)
        })
        .collect())
}

/// φ₃ of (41): −x₅ g₁\[6\] + x₆ g₁\[5\].
pub fn phi_3(feedback: &Feedback) -> Result<Expr, AlgebraError> {
    Ok(&(&Expr::var(V) * &feedback.g1_5) - &(&Expr::var(ALPHA_DOT) * &feedback.g1_6))
}

/// The Jacobian dT/dx of z = T(x) = (x₃, x₇, x₄, x₅, x₁, x₂, φ₃) of (42). The
/// angles x₃ = θ and x₄ = α are coordinates, not polynomial variables, so their
/// rows are the unit rows; the last row is the gradient of φ₃.
pub fn coordinate_change_jacobian(feedback: &Feedback) -> Result<Matrix, AlgebraError> {
    let unit = |k: usize| {
        (0..7)
            .map(|j| if j == k { Expr::one() } else { Expr::zero() })
            .collect::<Vec<_>>()
    };
    Ok(Matrix::from_rows(vec![
        unit(2),
        unit(6),
        unit(3),
        unit(4),
        unit(0),
        unit(1),
        gradient(&phi_3(feedback)?),
    ]))
}

/// Σ aᵢ bᵢ.
pub(crate) fn dot(a: &[Expr], b: &[Expr]) -> Expr {
    a.iter()
        .zip(b)
        .fold(Expr::zero(), |sum, (x, y)| &sum + &(x * y))
}

/// The gradient of `e` with respect to the state x of (12).
pub(crate) fn gradient(e: &Expr) -> Vec<Expr> {
    STATE.iter().map(|argument| e.partial(argument)).collect()
}

fn all_equal(pairs: &[(&Expr, &Expr)]) -> bool {
    pairs.iter().all(|(a, b)| a.equals(b))
}

/// The checks of Section IV, one function per equation (or per group of equations that share their algebra), in the order of `verification.json`.
const EQUATIONS: [Equations; 6] = [
    eq32_chains,
    eq33_34_inverse_maps,
    eq35_36_fields_in_w,
    eq37_41_coordinates,
    eq42_jacobian,
    eq43_45_normal_form,
];

type Equations = fn(&Context<'_>) -> Result<Vec<Check>, AlgebraError>;

/// The closed loop of Section IV that Sections IV and V both read: the rows
/// f₂[1..3] of the drift, g₁[5], g₁[6], ẋ in the inputs w of (35)–(36) and φ₃
/// of (41), computed once per section.
pub(crate) struct ClosedLoop<'a> {
    pub(crate) feedback: &'a Feedback,
    /// The drift f of (13).
    pub(crate) f: &'a Matrix,
    /// Its rows f₂[1], f₂[2], f₂[3].
    pub(crate) f2_1: &'a Expr,
    pub(crate) f2_2: &'a Expr,
    pub(crate) f2_3: &'a Expr,
    /// g₁[5] and g₁[6] of (26)–(27).
    pub(crate) g1_5: &'a Expr,
    pub(crate) g1_6: &'a Expr,
    /// ẋ of (35)–(36) in the inputs w.
    pub(crate) in_w: Vec<Expr>,
    /// φ₃ = z₇ of (41)–(42).
    pub(crate) phi3: Expr,
}

impl<'a> ClosedLoop<'a> {
    pub(crate) fn new(
        model: &'a DerivedModel,
        feedback: &'a Feedback,
    ) -> Result<ClosedLoop<'a>, AlgebraError> {
        let f = &model.drift;
        Ok(ClosedLoop {
            feedback,
            f,
            f2_1: f.get(4, 0),
            f2_2: f.get(5, 0),
            f2_3: f.get(6, 0),
            g1_5: &feedback.g1_5,
            g1_6: &feedback.g1_6,
            in_w: closed_loop_in_w(model, feedback)?,
            phi3: phi_3(feedback)?,
        })
    }
}

/// What the equations of Section IV share beyond the closed loop: the fields
/// after (23), the printed fields ḡ₁, ḡ₂ of (35) and the Jacobian of T of (42).
struct Context<'a> {
    closed_loop: ClosedLoop<'a>,
    /// The fields g₁, g₂ after the feedback (23).
    g1: Matrix,
    g2: Matrix,
    /// g₁[6]/g₁[5].
    ratio: Expr,
    /// ḡ₁ = e₇ and ḡ₂ = (0, 0, 0, 0, 1, g₁[6]/g₁[5], 0) as (35) prints them.
    printed_g1_bar: Vec<Expr>,
    printed_g2_bar: Vec<Expr>,
    /// dT/dx of (42).
    jacobian_t: Matrix,
}

impl<'a> std::ops::Deref for Context<'a> {
    type Target = ClosedLoop<'a>;
    fn deref(&self) -> &ClosedLoop<'a> {
        &self.closed_loop
    }
}

impl<'a> Context<'a> {
    fn new(model: &'a DerivedModel, feedback: &'a Feedback) -> Result<Context<'a>, AlgebraError> {
        let (zero, one) = (Expr::zero(), Expr::one());
        let ratio = feedback.g1_6.checked_div(&feedback.g1_5)?;
        let unit = |i: usize, value: &Expr| -> Vec<Expr> {
            (0..7)
                .map(|k| if k == i { value.clone() } else { zero.clone() })
                .collect()
        };
        let printed_g1_bar = unit(6, &one);
        let mut printed_g2_bar = unit(4, &one);
        printed_g2_bar[5] = ratio.clone();
        let (g1, g2) = feedback_fields(feedback);
        Ok(Context {
            closed_loop: ClosedLoop::new(model, feedback)?,
            g1,
            g2,
            ratio,
            printed_g1_bar,
            printed_g2_bar,
            jacobian_t: coordinate_change_jacobian(feedback)?,
        })
    }
}

/// Every check of Section IV.
pub fn checks(model: &DerivedModel, feedback: &Feedback) -> Result<Vec<Check>, AlgebraError> {
    run_table(&Context::new(model, feedback)?, &EQUATIONS)
}

/// (32): the θ and α chains in the inputs v of (23).
fn eq32_chains(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    let v1 = var(V_1);
    let v2 = var(V_2);
    // (32): the θ and α chains in the inputs v of (23).
    let in_v: Vec<Expr> = (0..7)
        .map(|i| &(c.f.get(i, 0) + &(c.g1.get(i, 0) * &v1)) + &(c.g2.get(i, 0) * &v2))
        .collect();
    let printed_32 = [
        (&in_v[2], var(THETA_DOT)),
        (&in_v[6], c.f2_3 + &v2),
        (&in_v[3], var(ALPHA_DOT)),
        (&in_v[4], c.f2_1 + &(c.g1_5 * &v1)),
    ];
    out.push(
        Claim {
            id: "eq32.chains",
            equation: "32",
            claim: "after (23): x3' = x7, x7' = f2[3] + v2, x4' = x5, x5' = f2[1] + g1[5] v1",
            printed: "x3' = x7, x7' = f2[3] + v2; x4' = x5, x5' = f2[1] + g1[5] v1",
        }
        .statement(
            show_vector(&[
                in_v[2].clone(),
                in_v[6].clone(),
                in_v[3].clone(),
                in_v[4].clone(),
            ]),
            printed_32.iter().all(|(d, p)| d.equals(p)),
            Method::Exact,
        ),
    );
    Ok(out)
}

/// (33)–(34): the inverse maps of wip-derive satisfy the printed feedback.
fn eq33_34_inverse_maps(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    let w1 = var(W_1);
    let w2 = var(W_2);
    // (33)–(34): the inverse maps of wip-derive satisfy the printed feedback.
    let w1_of = c.f2_3 + &c.feedback.v2_of_w;
    let w2_of = c.f2_1 + &(c.g1_5 * &c.feedback.v1_of_w);
    out.push(
        Claim {
            id: "eq33_34.feedback",
            equation: "33",
            claim: "w1 = f2[3] + v2 and w2 = f2[1] + g1[5] v1, inverted by the generated maps",
            printed: "w1 = f2[3] + v2, w2 = f2[1] + g1[5] v1",
        }
        .statement(
            format!(
                "f2[3] + v2(w) = {}, f2[1] + g1[5] v1(w) = {}",
                w1_of.canonical_string(),
                w2_of.canonical_string()
            ),
            w1_of.equals(&w1) && w2_of.equals(&w2),
            Method::Exact,
        )
        .required(),
    );
    Ok(out)
}

/// (35)–(36): the fields and the drift in the inputs w.
fn eq35_36_fields_in_w(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    let w1 = var(W_1);
    let w2 = var(W_2);
    let zero = Expr::zero();
    // (35)–(36): the fields and drift in the inputs w.
    let by_w1: Vec<Expr> = c.in_w.iter().map(|e| e.partial(W_1)).collect();
    let by_w2: Vec<Expr> = c.in_w.iter().map(|e| e.partial(W_2)).collect();
    let drift: Vec<Expr> = c
        .in_w
        .iter()
        .map(|e| e.substitute(&[(W_1, &zero), (W_2, &zero)]))
        .collect::<Result<_, _>>()?;
    let affine = c
        .in_w
        .iter()
        .zip(&drift)
        .zip(by_w1.iter().zip(&by_w2))
        .all(|((e, d), (a, b))| e.equals(&(&(d + &(a * &w1)) + &(b * &w2))));
    out.push(
        Claim {
            id: "eq35.g1_bar",
            equation: "35",
            claim: "after (33)-(34), g1_bar = (0 0 0 0 0 0 1)",
            printed: "(0 0 0 0 0 0 1)",
        }
        .statement(
            show_vector(&by_w1),
            affine
                && by_w1
                    .iter()
                    .zip(&c.printed_g1_bar)
                    .all(|(a, b)| a.equals(b)),
            Method::Exact,
        ),
    );
    out.push(
        Claim {
            id: "eq35.g2_bar",
            equation: "35",
            claim: "after (33)-(34), g2_bar = (0 0 0 0 1 g1[6]/g1[5] 0)",
            printed: "(0 0 0 0 1 g1[6]/g1[5] 0)",
        }
        .statement(
            show_vector(&by_w2),
            affine
                && by_w2
                    .iter()
                    .zip(&c.printed_g2_bar)
                    .all(|(a, b)| a.equals(b)),
            Method::Exact,
        ),
    );
    let printed_36 = vec![
        &var(V) * &Expr::cos(THETA),
        &var(V) * &Expr::sin(THETA),
        var(THETA_DOT),
        var(ALPHA_DOT),
        zero.clone(),
        c.f2_2 - &(&c.ratio * c.f2_1),
        zero.clone(),
    ];
    out.push(Claim { id: "eq36.f_bar", equation: "36", claim: "the drift after (33)-(34): (x6 cos x3, x6 sin x3, x7, x5, 0, f2[2] - (g1[6]/g1[5]) f2[1], 0)", printed: "(x6 cos(x3), x6 sin(x3), x7, x5, 0, f2[2] - (g1[6]/g1[5]) f2[1], 0)" }.statement(show_vector(&drift), drift.iter().zip(&printed_36).all(|(a, b)| a.equals(b)), Method::Exact));
    Ok(out)
}

/// (37)–(41): the coordinates φ₁ = x₁, φ₂ = x₂, φ₃ are annihilated by G_m, and φ₃'s gradient.
fn eq37_41_coordinates(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    let zero = Expr::zero();
    // (37)–(41): the coordinates φ₁ = x₁, φ₂ = x₂, φ₃ are annihilated by G_m.
    let mut annihilated = true;
    let mut products = Vec::new();
    for phi in [var(X_O), var(Y_O), c.phi3.clone()] {
        let grad = gradient(&phi);
        for field in [&c.printed_g1_bar, &c.printed_g2_bar] {
            let p = dot(&grad, field);
            annihilated &= p.is_zero();
            products.push(p);
        }
    }
    out.push(
        Claim {
            id: "eq37_41.annihilated",
            equation: "37",
            claim: "grad(phi_i) G_m = 0 for phi1 = x1, phi2 = x2, phi3 = -x5 g1[6] + x6 g1[5] (41)",
            printed: "grad(phi_i) G_m = 0, i = 1, 2, 3",
        }
        .statement(
            format!(
                "grad(phi_i) . (g1_bar, g2_bar) = {}",
                show_vector(&products)
            ),
            annihilated,
            Method::Exact,
        )
        .required(),
    );
    let grad3 = gradient(&c.phi3);
    let printed_39 = [
        (&grad3[6], &zero),
        (&grad3[4], &(-c.g1_6)),
        (&grad3[5], c.g1_5),
    ];
    out.push(Claim { id: "eq38_39.gradient", equation: "39", claim: "grad(phi3): a7 = 0, a5 = -lambda g1[6], a6 = lambda g1[5] with lambda = 1 (38)-(39)", printed: "a7 = 0, a5 = -g1[6], a6 = g1[5]" }.statement(format!(
            "a5 = {}, a6 = {}, a7 = {}",
            grad3[4].canonical_string(),
            grad3[5].canonical_string(),
            grad3[6].canonical_string()
        ), all_equal(&printed_39), Method::Exact));
    let a4 = &grad3[3];
    let a5 = &grad3[4];
    let a6 = &grad3[5];
    let integrability = [
        (&a4.partial(ALPHA_DOT), &a5.partial(ALPHA)),
        (&a5.partial(ALPHA), &(-&c.g1_6.partial(ALPHA))),
        (&a4.partial(V), &a6.partial(ALPHA)),
        (&a6.partial(ALPHA), &c.g1_5.partial(ALPHA)),
    ];
    out.push(Claim { id: "eq40.integrability", equation: "40", claim: "da4/dx5 = da5/dx4 = -lambda dg1[6]/dx4 and da4/dx6 = da6/dx4 = lambda dg1[5]/dx4 (lambda = 1)", printed: "(40)" }.statement(format!("da4/dx5 = {}, da4/dx6 = {}", integrability[0].0.canonical_string(), integrability[2].0.canonical_string()), all_equal(&integrability), Method::Exact));
    Ok(out)
}

/// (42): the Jacobian of the coordinate change T and its determinant in closed form.
fn eq42_jacobian(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    // (42): the Jacobian of T and its determinant in closed form.
    let determinant = c.jacobian_t.determinant();
    out.push(
        Claim { id: "eq42.jacobian_det", equation: "42", claim: "T of (42) is a diffeomorphism on alpha in (-pi/2, pi/2): det dT/dx = -g1[5], nonzero wherever g1[5] > 0 (see V.g1_5_positive)", printed: "T nonsingular" }.statement(format!("det dT/dx = {}", determinant.canonical_string()), determinant.equals(&(-c.g1_5)), Method::Exact)
        .required(),
    );
    Ok(out)
}

/// (43)–(45): ż = (dT/dx) ẋ with ẋ of (35)–(36), component by component, and the internal dynamics.
fn eq43_45_normal_form(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    let w1 = var(W_1);
    let w2 = var(W_2);
    // (43)–(45): ż = (dT/dx) ẋ with ẋ of (35)–(36), component by component.
    let z_dot: Vec<Expr> = (0..7)
        .map(|i| {
            (0..7).fold(Expr::zero(), |sum, j| {
                &sum + &(c.jacobian_t.get(i, j) * &c.in_w[j])
            })
        })
        .collect();
    // The printed right-hand sides in z, rewritten in x with z of (42).
    let speed_of_z = (&c.phi3 + &(c.g1_6 * &var(ALPHA_DOT))).checked_div(c.g1_5)?; // (z7 + g1[6] z4)/g1[5]
    let alpha_dot = var(ALPHA_DOT);
    let printed_z7 = &(&alpha_dot
        * &(&(-&(&alpha_dot * &c.g1_6.partial(ALPHA))) + &(&c.g1_5.partial(ALPHA) * &speed_of_z)))
        + &(c.g1_5 * &(c.f2_2 - &(c.f2_1 * &c.ratio)));
    let printed: Vec<(Claim<'_>, Expr)> = vec![
        (
            Claim {
                id: "eq43.z1",
                equation: "43",
                claim: "the transformed dynamics",
                printed: "z1' = z2",
            },
            var(THETA_DOT),
        ),
        (
            Claim {
                id: "eq43.z2",
                equation: "43",
                claim: "the transformed dynamics",
                printed: "z2' = w1",
            },
            w1.clone(),
        ),
        (
            Claim {
                id: "eq44.z3",
                equation: "44",
                claim: "the transformed dynamics",
                printed: "z3' = z4",
            },
            alpha_dot.clone(),
        ),
        (
            Claim {
                id: "eq44.z4",
                equation: "44",
                claim: "the transformed dynamics",
                printed: "z4' = w2",
            },
            w2.clone(),
        ),
        (
            Claim {
                id: "eq45.z5",
                equation: "45",
                claim: "the transformed dynamics",
                printed: "z5' = ((z7 + g1[6] z4)/g1[5]) cos(z1)",
            },
            &speed_of_z * &Expr::cos(THETA),
        ),
        (
            Claim {
                id: "eq45.z6",
                equation: "45",
                claim: "the transformed dynamics",
                printed: "z6' = ((z7 + g1[6] z4)/g1[5]) sin(z1)",
            },
            &speed_of_z * &Expr::sin(THETA),
        ),
        (
            Claim {
                id: "eq45.z7",
                equation: "45",
                claim: "the transformed dynamics",
                printed: "z7' = z4 (-z4 dg1[6]/dz3 + dg1[5]/dz3 (z7 + g1[6] z4)/g1[5]) + g1[5] (f2[2] - f2[1] g1[6]/g1[5])",
            },
            printed_z7,
        ),
    ];
    for (i, (claim, expected)) in printed.into_iter().enumerate() {
        let holds = z_dot[i].equals(&expected);
        let check = Claim {
            claim: &format!("{}: {}", claim.claim, claim.printed),
            ..claim
        }
        .statement(z_dot[i].canonical_string(), holds, Method::Exact);
        out.push(if i < 4 { check.required() } else { check });
    }
    let inputs_absent = z_dot[4..]
        .iter()
        .all(|e| !e.depends_on(W_1) && !e.depends_on(W_2));
    out.push(Claim { id: "IV.internal_dynamics", equation: "IV", claim: "the inputs are absent from the last three equations of (45): they are the internal dynamics", printed: "z5', z6', z7' free of w1, w2" }.statement(format!("z5', z6', z7' depend on w: {}", !inputs_absent), inputs_absent, Method::Exact));
    Ok(out)
}
