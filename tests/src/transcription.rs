//! A plain transcription of the appendix formulas (80)–(89), with the
//! corrections that the derivation requires, written the way a person would type
//! them from the paper: one call per trigonometric function, one division per
//! entry. It is the baseline of the generated code's benchmark, and a test checks
//! it against the generated code, so the corrections are checked too.
//!
//! Corrections to the printed text (OCR reading in brackets):
//! - (83) g₁\[5\]: the printed "2M_wR² + 2M_wR²" is "2M_wR² + 2I_wa", as in (26) and (84).
//! - (83) g₁\[6\]: the entry carries a minus sign, as in (27) and (84).
//! - (83) g₁\[7\]: the garbled "Rω/G_α" is Rb/G_α, the negative of (84).
//! - (87) f₂\[1\]: the gravity term is divided by D_α like the other two.
//! - (88) f₂\[2\]: the text lacks the pitch-rate term
//!   −(M_b R² c_z I_yy + M_b² R² c_z³) sin α α̇² / D_α.

use wip_dynamics::{Params, State};

/// f₂ (rows 5–7 of f) and rows 5–7 of g, transcribed from (80)–(89).
pub fn f2_and_g(p: &Params, x: &State) -> ([f64; 3], [[f64; 2]; 3]) {
    let (m_b, m_w, r, c_z, b) = (p.m_b, p.m_w, p.r, p.c_z, p.b);
    let (i_xx, i_yy, i_zz, i_wa, i_wd, g) = (p.i_xx, p.i_yy, p.i_zz, p.i_wa, p.i_wd, p.g);
    let alpha = x[3];
    let (alpha_dot, v, theta_dot) = (x[4], x[5], x[6]);
    let r2 = r * r;
    // (80)
    let d_alpha = m_b * m_b * alpha.cos().powi(2) * c_z * c_z * r2
        + ((-m_b * m_b - 2.0 * m_w * m_b) * c_z * c_z - 2.0 * i_yy * m_w - i_yy * m_b) * r2
        - 2.0 * m_b * c_z * c_z * i_wa
        - 2.0 * i_yy * i_wa;
    // (81)
    let g_alpha = (-m_b * c_z * c_z + i_zz - i_xx) * r2 * alpha.cos().powi(2)
        + (m_b * c_z * c_z + i_xx + 2.0 * i_wd + 2.0 * b * b * m_w) * r2
        + 2.0 * b * b * i_wa;
    // (83)–(84), corrected.
    let g_5 = (m_b * r2 + 2.0 * m_w * r2 + 2.0 * i_wa + m_b * alpha.cos() * c_z * r) / d_alpha;
    let g_6 = -(r * (m_b * alpha.cos() * c_z * r + i_yy + m_b * c_z * c_z)) / d_alpha;
    let g_7 = r * b / g_alpha;
    // (85)
    let h_bar = 0.5 * m_b * r2 * i_zz + i_wa * i_zz
        - m_w * r2 * i_xx
        - i_wa * i_xx
        - m_b * c_z * c_z * m_w * r2
        - m_b * c_z * c_z * i_wa
        - 0.5 * m_b * r2 * i_xx
        + m_w * r2 * i_zz;
    // (86)
    let k_alpha = ((-4.0 * i_yy * m_b * r2 * c_z - 3.0 * r2 * m_b * m_b * c_z.powi(3)
        + m_b * r2 * c_z * (i_xx - i_zz))
        * alpha.sin()
        + (m_b * r2 * c_z * (i_xx - i_zz) + r2 * m_b * m_b * c_z.powi(3)) * (3.0 * alpha).sin())
        / (4.0 * d_alpha);
    // (87), corrected.
    let f2_1 = (2.0 * alpha).sin() * theta_dot * theta_dot * h_bar / d_alpha
        + 0.5 * m_b * m_b * c_z * c_z * r2 * (2.0 * alpha).sin() * alpha_dot * alpha_dot / d_alpha
        + 0.5
            * (-2.0 * m_b * m_b * r2 * c_z - 4.0 * i_wa * m_b * c_z - 4.0 * m_w * r2 * m_b * c_z)
            * g
            * alpha.sin()
            / d_alpha;
    // (88), corrected.
    let f2_2 = k_alpha * theta_dot * theta_dot
        + 0.5 * m_b * m_b * c_z * c_z * r2 * g * (2.0 * alpha).sin() / d_alpha
        - (m_b * r2 * c_z * i_yy + m_b * m_b * r2 * c_z.powi(3))
            * alpha.sin()
            * alpha_dot
            * alpha_dot
            / d_alpha;
    // (89)
    let f2_3 =
        (-(i_xx - i_zz) * r2 - m_b * c_z * c_z * r2) * (2.0 * alpha).sin() * alpha_dot * theta_dot
            / g_alpha
            - alpha.sin() * r2 * m_b * c_z * v * theta_dot / g_alpha;
    ([f2_1, f2_2, f2_3], [[g_5, g_5], [g_6, g_6], [g_7, -g_7]])
}
