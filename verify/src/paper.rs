//! The paper's expressions transcribed as printed, keyed by equation number, in
//! the syntax of [`wip_derive::Expr::parse`] (`x_4` and `α` written `alpha`).
//!
//! Never "fix" a transcription here to make a check pass: the correction belongs
//! in the verdict. Where the OCR text is garbled, a comment says so and which
//! reading is transcribed.

/// (6): the input matrix E, rows q = [x_o, y_o, θ, α, φ_r, φ_l], columns τ_r, τ_l.
pub const EQ_6_E: [[&str; 2]; 6] = [
    ["0", "0"],
    ["0", "0"],
    ["0", "0"],
    ["-1", "-1"],
    ["1", "0"],
    ["0", "1"],
];

/// (7): the constraint matrix A.
pub const EQ_7_A: [[&str; 6]; 3] = [
    ["-sin(theta)", "cos(theta)", "0", "0", "0", "0"],
    ["cos(theta)", "sin(theta)", "b", "0", "-R", "0"],
    ["cos(theta)", "sin(theta)", "-b", "0", "0", "-R"],
];

/// (8): the null space S, columns ν = (α̇, v, θ̇).
pub const EQ_8_S: [[&str; 3]; 6] = [
    ["0", "cos(theta)", "0"],
    ["0", "sin(theta)", "0"],
    ["0", "0", "1"],
    ["1", "0", "0"],
    ["0", "1/R", "b/R"],
    ["0", "1/R", "-b/R"],
];

/// (80): D_α.
pub const EQ_80_D_ALPHA: &str = "M_b^2*cos(alpha)^2*c_z^2*R^2 + ((-M_b^2 - 2*M_w*M_b)*c_z^2 - 2*I_yy*M_w - I_yy*M_b)*R^2 - 2*M_b*c_z^2*I_wa - 2*I_yy*I_wa";

/// (81): G_α. The OCR puts the equation number inside the formula; dropped.
pub const EQ_81_G_ALPHA: &str = "(-M_b*c_z^2 + I_zz - I_xx)*R^2*cos(alpha)^2 + (M_b*c_z^2 + I_xx + 2*I_wd + 2*b^2*M_w)*R^2 + 2*b^2*I_wa";

/// (83): g₁\[5\] over D_α, as printed ("2M_wR² + 2M_wR²" is printed twice).
pub const EQ_83_G1_5_NUMERATOR: &str = "M_b*R^2 + 2*M_w*R^2 + 2*M_w*R^2 + M_b*cos(alpha)*c_z*R";
/// (83): g₁\[6\] over D_α, as printed (no leading minus sign).
pub const EQ_83_G1_6_NUMERATOR: &str = "R*(M_b*cos(alpha)*c_z*R + I_yy + M_b*c_z^2)";
/// (83): g₁\[7\] over G_α. The OCR reads "Rω", which is no symbol of the model;
/// the reading transcribed beside it is "Rb".
pub const EQ_83_G1_7_NUMERATOR_OCR: &str = "R*omega";
/// The reading of (83) g₁\[7\]'s numerator.
pub const EQ_83_G1_7_NUMERATOR_READING: &str = "R*b";

/// (84): g₂\[5\] over D_α.
pub const EQ_84_G2_5_NUMERATOR: &str = "M_b*R^2 + 2*M_w*R^2 + 2*I_wa + M_b*cos(alpha)*c_z*R";
/// (84): g₂\[6\] over D_α.
pub const EQ_84_G2_6_NUMERATOR: &str = "-R*(M_b*cos(alpha)*c_z*R + I_yy + M_b*c_z^2)";
/// (84): g₂\[7\] over G_α.
pub const EQ_84_G2_7_NUMERATOR: &str = "-R*b";

/// (85): H̄. The OCR writes "1/2M_b R^2 I_zz", read as (1/2) M_b R² I_zz.
pub const EQ_85_H_BAR: &str = "1/2*M_b*R^2*I_zz + I_wa*I_zz - M_w*R^2*I_xx - I_wa*I_xx - M_b*c_z^2*M_w*R^2 - M_b*c_z^2*I_wa - 1/2*M_b*R^2*I_xx + M_w*R^2*I_zz";

/// (86): K_α times 4 D_α. The OCR's bracket layout is broken; read as
/// (…) sin α + (…) sin 3α with the two groups as printed.
pub const EQ_86_K_ALPHA_TIMES_4_D_ALPHA: &str = "(-4*I_yy*M_b*R^2*c_z - 3*R^2*M_b^2*c_z^3 + M_b*R^2*c_z*(I_xx - I_zz))*sin(alpha) + (M_b*R^2*c_z*(I_xx - I_zz) + R^2*M_b^2*c_z^3)*sin(3*alpha)";

/// (87): f₂\[1\], the θ̇² part (labelled f₂₁^θ̇; the OCR garbles the labels), with
/// `H` for H̄ and `D` for D_α.
pub const EQ_87_F21_THETA_DOT: &str = "sin(2*alpha)*theta_dot^2*H/D";
/// (87): f₂\[1\], the α̇² part (its underbrace label is garbled).
pub const EQ_87_ALPHA_DOT_PART: &str = "1/2*M_b^2*c_z^2*R^2*sin(2*alpha)*alpha_dot^2/D";
/// (87): f₂\[1\], the gravity part (labelled f₂₁^α), as printed: no denominator.
pub const EQ_87_F21_ALPHA: &str =
    "1/2*(-2*M_b^2*R^2*c_z - 4*I_wa*M_b*c_z - 4*M_w*R^2*M_b*c_z)*g*sin(alpha)";

/// (88): f₂\[2\], the θ̇² part (labelled f₂₂^θ̇), with `K` for K_α.
pub const EQ_88_F22_THETA_DOT: &str = "K*theta_dot^2";
/// (88): f₂\[2\], the gravity part (labelled f₂₂^α).
pub const EQ_88_F22_ALPHA: &str = "1/2*M_b^2*c_z^2*R^2*g*sin(2*alpha)/D";

/// (89): f₂\[3\], with `G` for G_α.
pub const EQ_89_F2_3: &str = "(-(I_xx - I_zz)*R^2 - M_b*c_z^2*R^2)*sin(2*alpha)*alpha_dot*theta_dot/G - sin(alpha)*R^2*M_b*c_z*v*theta_dot/G";

/// (26): g₁\[5\] after the feedback (23) (x₄ = α).
pub const EQ_26_G1_5: &str = "M_b*R^2 + 2*M_w*R^2 + 2*I_wa + M_b*cos(alpha)*c_z*R";
/// (27): g₁\[6\] after the feedback (23).
pub const EQ_27_G1_6: &str = "-R*(M_b*cos(alpha)*c_z*R + I_yy + M_b*c_z^2)";

/// (30): η₇ as printed, (0 0 0 0 0 1 1)ᵀ.
pub const EQ_30_ETA_7: [i64; 7] = [0, 0, 0, 0, 0, 1, 1];

/// Replaces the whole words `D`, `G`, `H`, `K` of a transcription by the
/// parenthesized expressions (as printed) they stand for.
pub fn with_symbols(text: &str, symbols: &[(&str, &str)]) -> String {
    let mut out = String::new();
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        if let Some((_, value)) = symbols.iter().find(|(name, _)| *name == word.as_str()) {
            out.push('(');
            out.push_str(value);
            out.push(')');
        } else {
            out.push_str(word);
        }
        word.clear();
    };
    for c in text.chars() {
        if c.is_alphanumeric() || c == '_' {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
            out.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

/// (56): lim_{α_r → 0} f_ss(α_r)/α_r.
pub const EQ_56_LIMIT: &str = "M_b*R*c_z*g/(M_b*R^2 + 2*M_w*R^2 + c_z*R*M_b + 2*I_wa)";

/// (15): f₁(x) as the OCR prints it, "(cos(θ)v − sin(θ)v − θ − α)ᵀ": the dots
/// over θ and α are lost and the minus signs are the column separators.
pub const EQ_15_F1_OCR: [&str; 4] = ["cos(theta)*v", "sin(theta)*v", "theta", "alpha"];
/// The reading of (15): (v cos θ, v sin θ, θ̇, α̇)ᵀ.
pub const EQ_15_F1_READING: [&str; 4] = ["cos(theta)*v", "sin(theta)*v", "theta_dot", "alpha_dot"];

/// (6): the input vector τ, as printed: the second entry's subscript is lost.
pub const EQ_6_TAU: [&str; 2] = ["tau_r", "tau"];
