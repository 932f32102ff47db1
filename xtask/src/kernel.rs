//! Every kernel of `wip-dynamics`, named once: its function name, its
//! documentation and its arguments. The derivation gives each kernel's outputs
//! (`codegen.rs`); the wrappers call a kernel by this name and take its
//! arguments from this list (`template.rs`), so that a kernel, its callers and
//! its documentation cannot disagree.

use proc_macro2::TokenStream;
use quote::quote;
use wip_derive::model::Variant;
use wip_derive::regressor::{MOMENTUM_ARGUMENTS, REGRESSOR_ARGUMENTS};
use wip_derive::variables::{
    Argument, Var, ALPHA, ALPHA_DDOT, ALPHA_DOT, BACK_EMF_CONSTANT, COS_ALPHA, COS_THETA, D_X, D_Z,
    RESISTANCE, SIN_ALPHA, SIN_THETA, STATE, TAU_L, TAU_R, THETA, THETA_DDOT, THETA_DOT,
    TORQUE_CONSTANT, V, VERSINE_ALPHA, VOLTAGE_L, VOLTAGE_R, V_1, V_2, V_DOT, W_1, W_2, X_O, Y_O,
};

/// Declares [`Kernel`] and [`Kernel::ALL`] from one list, so that the list
/// holds every kernel once, in declaration order.
macro_rules! kernels {
    ($($(#[$doc:meta])* $name:ident,)*) => {
        /// One kernel of the emitted crate.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
        pub enum Kernel {
            $($(#[$doc])* $name,)*
        }

        impl Kernel {
            /// Every kernel, in declaration order: the order of the emitted
            /// files (a model emits those the derivation gives outputs for).
            pub const ALL: [Kernel; [$(Kernel::$name),*].len()] = [$(Kernel::$name),*];
        }
    };
}

kernels! {
    /// f₂ of (14).
    F2,
    /// Rows 5–7 of g of (13).
    G,
    /// f₂ and g in one pass.
    F2AndG,
    /// ẋ of (13).
    StateDerivative,
    /// The reduced equations (11).
    ReducedTerms,
    /// The exact derivatives of the reduced equations.
    ReducedDerivatives,
    /// Rows 1–4 of ẋ.
    Kinematics,
    /// The Jacobian of rows 1–4 of ẋ.
    KinematicsJacobian,
    /// D_α of (80).
    DAlpha,
    /// G_α of (81).
    GAlpha,
    /// g₁\[5\] and g₁\[6\] of (26)–(27).
    G1PitchAndSpeed,
    /// f_ss of (61).
    FSs,
    /// (v₁, v₂) from (w₁, w₂), (33)–(34).
    VFromW,
    /// (τ_r, τ_l) from (v₁, v₂), (23).
    TorquesFromV,
    /// The wheels' rates relative to the body.
    AxleRates,
    /// T + U.
    TotalEnergy,
    /// The IMU's reading from the state and the reduced accelerations.
    ImuTerms,
    /// The exact derivatives of the IMU's reading, in sin α and the versine.
    ImuDerivatives,
    /// The IMU's reading through the dynamics and its exact Jacobians, in
    /// sin α and the versine.
    ImuAndJacobians,
    /// The IMU's reading through the dynamics and its exact Jacobians, in
    /// sin α and cos α.
    ImuAndJacobiansTilted,
    /// The torques at the wheels from the motors' voltages.
    MotorTorques,
    /// The motors' voltages that deliver torques at the wheels.
    MotorVoltages,
    /// The regressor Y(x, ν̇) of the reduced equations and Sᵀ E.
    Regressor,
    /// The exact null space of the regressor's columns.
    RegressorNullSpace,
    /// The regressor in momentum form, P(α, ν) and Q(α, ν, s).
    MomentumRegressor,
}

/// The motors' constants, as the `Motor` argument binds them.
const MOTOR_CONSTANTS: [Var; 3] = [RESISTANCE, TORQUE_CONSTANT, BACK_EMF_CONSTANT];

/// The IMU's arguments: α's sine and cosine, the rates, the reduced
/// accelerations ν̇ = (α̈, v̇, θ̈) and the mount (d_x, d_z).
const IMU_ARGUMENTS: &[Var] = &[
    SIN_ALPHA, COS_ALPHA, ALPHA_DOT, V, THETA_DOT, ALPHA_DDOT, V_DOT, THETA_DDOT, D_X, D_Z,
];

/// The state entries the IMU's reading depends on, in the order of the
/// `imu_derivatives` kernel's columns (it does not depend on x_o, y_o or θ).
pub const IMU_STATE_COLUMNS: [Argument; 4] = [
    Argument::Angle(ALPHA),
    Argument::Var(ALPHA_DOT),
    Argument::Var(V),
    Argument::Var(THETA_DOT),
];

/// The sine and cosine of α with the state's rates: the arguments of the
/// kernels that do not depend on the heading θ.
const STATE_RATES: &[Var] = &[SIN_ALPHA, COS_ALPHA, ALPHA_DOT, V, THETA_DOT];

/// The sine and cosine of θ with the state's rates: the kinematic rows.
const HEADING_AND_RATES: &[Var] = &[SIN_THETA, COS_THETA, ALPHA_DOT, V, THETA_DOT];

impl Kernel {
    /// The function's name in `wip_dynamics::kernels` (and of its
    /// `_precompute`, `_with` forms and of `Model`'s field).
    pub const fn name(self) -> &'static str {
        match self {
            Kernel::F2 => "f2",
            Kernel::G => "g",
            Kernel::F2AndG => "f2_and_g",
            Kernel::StateDerivative => "state_derivative",
            Kernel::ReducedTerms => "reduced_terms",
            Kernel::ReducedDerivatives => "reduced_derivatives",
            Kernel::Kinematics => "kinematics",
            Kernel::KinematicsJacobian => "kinematics_jacobian",
            Kernel::DAlpha => "d_alpha",
            Kernel::GAlpha => "g_alpha",
            Kernel::G1PitchAndSpeed => "g1_pitch_and_speed",
            Kernel::FSs => "f_ss",
            Kernel::VFromW => "v_from_w",
            Kernel::TorquesFromV => "torques_from_v",
            Kernel::AxleRates => "axle_rates",
            Kernel::TotalEnergy => "total_energy",
            Kernel::ImuTerms => "imu_terms",
            Kernel::ImuDerivatives => "imu_derivatives",
            Kernel::ImuAndJacobians => "imu_and_jacobians",
            Kernel::ImuAndJacobiansTilted => "imu_and_jacobians_tilted",
            Kernel::MotorTorques => "motor_torques",
            Kernel::MotorVoltages => "motor_voltages",
            Kernel::Regressor => "regressor",
            Kernel::RegressorNullSpace => "regressor_null_space",
            Kernel::MomentumRegressor => "momentum_regressor",
        }
    }

    /// Its documentation: what it computes and which equations it implements.
    pub const fn doc(self) -> &'static str {
        match self {
            Kernel::F2 => "f₂ of (14): rows 5–7 of the drift f of (13), `[α̈, v̇, θ̈]` at zero torque.",
            Kernel::G => "Rows 5–7 of g of (13), row by row: `[g[5][τ_r], g[5][τ_l], g[6][τ_r], g[6][τ_l], g[7][τ_r], g[7][τ_l]]`. A function of cos α alone (the optimizer refuses to emit it if it depended on anything else), so a caller needs no sine.",
            Kernel::F2AndG => "f₂ of (14) (rows 5–7 of f in (13)) and rows 5–7 of g, columns τ_r and τ_l, in one pass.\n\nReturns `[f₂[1], f₂[2], f₂[3], g[5][τ_r], g[5][τ_l], g[6][τ_r], g[6][τ_l], g[7][τ_r], g[7][τ_l]]`.",
            Kernel::StateDerivative => "The right-hand side ẋ = f(x) + g(x) u of (13), all seven rows.",
            Kernel::ReducedTerms => "The reduced equations (11), Sᵀ M S ν̇ = Sᵀ E τ − Sᵀ(M Ṡ ν + V), ν = [α̇, v, θ̇]: `Sᵀ M S` (3×3, row by row), `Sᵀ(M Ṡ ν + V)` (3) and `Sᵀ E` (3×2, row by row).",
            Kernel::ReducedDerivatives => "Exact derivatives of the reduced equations (11): ∂(Sᵀ M S)/∂α (3×3, row by row), ∂(Sᵀ(M Ṡ ν + V))/∂x (3×7, row by row) and ∂(Sᵀ E)/∂α (3×2, row by row); Sᵀ M S and Sᵀ E depend on α alone.",
            Kernel::Kinematics => "Rows 1–4 of ẋ of (13): `[ẋ_o, ẏ_o, θ̇, α̇]` from q̇ = S ν (9).",
            Kernel::KinematicsJacobian => "∂[ẋ_o, ẏ_o, θ̇, α̇]/∂x (4×7, row by row).",
            Kernel::DAlpha => "D_α of (80), with the sign convention D_α = −R² det of the (α̇, v) block of SᵀMS.",
            Kernel::GAlpha => "G_α of (81): R² times the (θ̇, θ̇) entry of SᵀMS.",
            Kernel::G1PitchAndSpeed => "`[g₁[5], g₁[6]]` of (26)–(27): the pitch and speed accelerations per unit v₁ after the feedback (23).",
            Kernel::FSs => "f_ss(α, θ̇) of (61): the heading acceleration v̇ at α̇ = 0 and w₂ = 0, from (48).",
            Kernel::VFromW => "`[v₁, v₂]` from the linearized inputs (w₁, w₂), inverting (33)–(34).",
            Kernel::TorquesFromV => "`[τ_r, τ_l]` from (v₁, v₂), inverting the feedback (23).",
            Kernel::AxleRates => "`[ω_r, ω_l]`: each wheel's rate relative to the body about the axle, φ̇ − α̇, as a function of the state: the coefficients of τ_r and τ_l in the motors' power Eᵀ S ν. A torque acting between the body and a wheel (a motor's, or axle friction's) has exactly this power per N m.",
            Kernel::TotalEnergy => "The total energy T + U of the state, with the potential energy measured from the ground.",
            Kernel::ImuTerms => "The reading of an IMU fixed to the body at (d_x, 0, d_z) in the body frame B, from the state and the reduced accelerations ν̇ = (α̈, v̇, θ̈): `[ω_x, ω_y, ω_z, f_x, f_y, f_z]`, the gyro's angular velocity (rad/s) and the accelerometer's specific force (m/s²) in B, derived by `wip_derive::sensors`.",
            Kernel::ImuDerivatives => "The exact partial derivatives of `imu_terms`' six outputs: by (α, α̇, v, θ̇) (6×4, row by row), then by ν̇ = (α̈, v̇, θ̈) (6×3, row by row); written in sin α and the versine 1 − cos α, so that the 1 − cos² α of sin² α cancels exactly instead of in rounding near the upright.",
            Kernel::ImuAndJacobians => "The IMU's reading h(x, u) = h(x, f₂(x) + g(x) u), the reduced accelerations of (13) substituted into `imu_terms`' six outputs symbolically, and its exact derivatives, as numerators: the gyro's rows ω themselves, the accelerometer's rows f_i = n_i/δ_i, each δ_i a function of α alone. Returns `[ω, n (6), their derivatives by (α, α̇, v, θ̇) (6×4, row by row), by (τ_r, τ_l) (6×2, row by row), δ (3), ∂δ/∂α (3)]`; ∂f_i = (∂n_i − f_i ∂δ_i)/δ_i. Composed before it is differentiated, so that the gravity and inertial terms which cancel between ∂h/∂x|ν̇ and ∂h/∂ν̇ ∂ν̇/∂x cancel exactly in the derivation instead of in rounding; written in sin α and the versine 1 − cos α instead of cos α, so that the 1 − cos² α of sin² α cancels exactly too, instead of in rounding near the upright. For the body near the upright (cos α ≥ 0.9); beyond, `imu_and_jacobians_tilted`.",
            Kernel::ImuAndJacobiansTilted => "`imu_and_jacobians` written in sin α and cos α, for the tilted body (cos α < 0.9): there the versine's powers (1 − versine)ᵏ, expanded, would cancel in rounding as cos α does not.",
            Kernel::MotorTorques => "`[τ_r, τ_l]`, the torques at the wheels from the motors' voltages: τ = N k_t (V − k_e N (φ̇ − α̇))/R_m, derived by `wip_derive::motors` (inductance neglected).",
            Kernel::Regressor => "The regressor of the reduced equations (11) with the axle friction, derived by `wip_derive::regressor`: Y (3×13, row by row; rows pitch, speed, yaw; columns the standard parameters h_z, I_yy_O, I_zz_O, I_xx_O, h_x, I_xz_O, M_b, M_w, I_wa, I_wd, J_r, c_v, c_c), then Sᵀ E (3×2, row by row), with Y π = Sᵀ E τ exactly. `s_r`, `s_l` are the Coulomb friction's smooth signs of the wheels' relative rates.",
            Kernel::RegressorNullSpace => "The exact null space of the regressor's columns with nothing known, one row of 13 per dependent column (M_w, I_wa, I_wd): Y n = 0 for every row n, proven by `wip_derive::regressor::reduce`.",
            Kernel::MomentumRegressor => "The regressor in momentum form, derived by `wip_derive::regressor::momentum_form`: P (3×13, row by row), the columns of the generalized momentum M(α) ν, then Q (3×13, row by row), with Y(x, ν̇) = d/dt P + Q along every motion exactly (d sin α/dt = α̇ cos α): a regression filters both and needs no acceleration. Rows and columns as `regressor`'s.",
            Kernel::MotorVoltages => "`[V_r, V_l]`, the motors' voltages that deliver the torques τ at the wheels at the current rates: V = R_m τ/(N k_t) + k_e N (φ̇ − α̇), derived by `wip_derive::motors`.",
        }
    }

    /// The non-parameter inputs, in argument order (their names are the
    /// emitted functions' argument names).
    pub const fn arguments(self) -> &'static [Var] {
        match self {
            Kernel::F2
            | Kernel::F2AndG
            | Kernel::ReducedTerms
            | Kernel::ReducedDerivatives
            | Kernel::AxleRates
            | Kernel::TotalEnergy => STATE_RATES,
            Kernel::G => &[COS_ALPHA],
            Kernel::StateDerivative => &[
                SIN_THETA, COS_THETA, SIN_ALPHA, COS_ALPHA, ALPHA_DOT, V, THETA_DOT, TAU_R, TAU_L,
            ],
            Kernel::Kinematics | Kernel::KinematicsJacobian => HEADING_AND_RATES,
            Kernel::DAlpha | Kernel::GAlpha | Kernel::G1PitchAndSpeed => &[SIN_ALPHA, COS_ALPHA],
            Kernel::FSs => &[SIN_ALPHA, COS_ALPHA, THETA_DOT],
            Kernel::VFromW => &[SIN_ALPHA, COS_ALPHA, ALPHA_DOT, V, THETA_DOT, W_1, W_2],
            Kernel::TorquesFromV => &[SIN_ALPHA, COS_ALPHA, V_1, V_2],
            Kernel::ImuTerms => IMU_ARGUMENTS,
            Kernel::ImuDerivatives => &[
                SIN_ALPHA,
                VERSINE_ALPHA,
                ALPHA_DOT,
                V,
                THETA_DOT,
                ALPHA_DDOT,
                V_DOT,
                THETA_DDOT,
                D_X,
                D_Z,
            ],
            Kernel::ImuAndJacobians => &[
                SIN_ALPHA,
                VERSINE_ALPHA,
                ALPHA_DOT,
                V,
                THETA_DOT,
                TAU_R,
                TAU_L,
                D_X,
                D_Z,
            ],
            Kernel::ImuAndJacobiansTilted => &[
                SIN_ALPHA, COS_ALPHA, ALPHA_DOT, V, THETA_DOT, TAU_R, TAU_L, D_X, D_Z,
            ],
            Kernel::Regressor => &REGRESSOR_ARGUMENTS,
            Kernel::RegressorNullSpace => &[],
            Kernel::MomentumRegressor => &MOMENTUM_ARGUMENTS,
            Kernel::MotorTorques => &[
                SIN_ALPHA,
                COS_ALPHA,
                ALPHA_DOT,
                V,
                THETA_DOT,
                VOLTAGE_R,
                VOLTAGE_L,
                MOTOR_CONSTANTS[0],
                MOTOR_CONSTANTS[1],
                MOTOR_CONSTANTS[2],
            ],
            Kernel::MotorVoltages => &[
                SIN_ALPHA,
                COS_ALPHA,
                ALPHA_DOT,
                V,
                THETA_DOT,
                TAU_R,
                TAU_L,
                MOTOR_CONSTANTS[0],
                MOTOR_CONSTANTS[1],
                MOTOR_CONSTANTS[2],
            ],
        }
    }
}

/// The named index of each entry of the state x of (12): the derivation's
/// variable, the emitted constant of `wip_dynamics::state` and its doc.
pub const STATE_INDICES: [(Argument, &str, &str); 7] = [
    (
        Argument::Var(X_O),
        "X_O",
        "x_o: the position of O, the axle's midpoint, along the inertial x axis, m.",
    ),
    (
        Argument::Var(Y_O),
        "Y_O",
        "y_o: the position of O along the inertial y axis, m.",
    ),
    (Argument::Angle(THETA), "YAW", "θ: the heading (yaw), rad."),
    (
        Argument::Angle(ALPHA),
        "PITCH",
        "α: the body's pitch from upright, rad, > 0 leaning forward.",
    ),
    (
        Argument::Var(ALPHA_DOT),
        "PITCH_RATE",
        "α̇: the pitch rate, rad/s.",
    ),
    (Argument::Var(V), "SPEED", "v: the heading speed of O, m/s."),
    (
        Argument::Var(THETA_DOT),
        "YAW_RATE",
        "θ̇: the yaw rate, rad/s.",
    ),
];

/// The named index of each motor torque of u: the derivation's variable,
/// the constant of `wip_dynamics::input` and its doc.
pub const INPUT_INDICES: [(Var, &str, &str); 2] = [
    (TAU_R, "RIGHT", "τ_r: the right wheel's motor torque, N m."),
    (TAU_L, "LEFT", "τ_l: the left wheel's motor torque, N m."),
];

/// The state's index constants in the derivation's order, or the state entry
/// that has no name.
pub fn state_indices() -> Result<Vec<(&'static str, &'static str)>, String> {
    STATE
        .iter()
        .map(|entry| {
            STATE_INDICES
                .iter()
                .find(|(argument, _, _)| argument == entry)
                .map(|(_, constant, doc)| (*constant, *doc))
                .ok_or_else(|| format!("the state entry `{}` has no index name", entry.name()))
        })
        .collect()
}

/// How a wrapper passes an argument to a kernel when it does not say
/// otherwise: the sines and cosines it computed, the state's rates by their
/// index names, the torques u, the linearized inputs w, the inputs v of (23),
/// the reduced accelerations `acceleration` and the IMU's `mount`.
pub fn default_binding(var: Var) -> Option<TokenStream> {
    let locals = [
        (SIN_ALPHA, quote!(sin_alpha)),
        (COS_ALPHA, quote!(cos_alpha)),
        (VERSINE_ALPHA, quote!(versine_alpha)),
        (SIN_THETA, quote!(sin_theta)),
        (COS_THETA, quote!(cos_theta)),
        (W_1, quote!(w[0])),
        (W_2, quote!(w[1])),
        (V_1, quote!(v[0])),
        (V_2, quote!(v[1])),
        (ALPHA_DDOT, quote!(acceleration[0])),
        (V_DOT, quote!(acceleration[1])),
        (THETA_DDOT, quote!(acceleration[2])),
        (D_X, quote!(mount.x)),
        (D_Z, quote!(mount.z)),
        (VOLTAGE_R, quote!(voltages[0])),
        (VOLTAGE_L, quote!(voltages[1])),
        (RESISTANCE, quote!(motor.resistance)),
        (TORQUE_CONSTANT, quote!(motor.torque_constant)),
        (BACK_EMF_CONSTANT, quote!(motor.back_emf_constant)),
    ];
    if let Some((_, tokens)) = locals.iter().find(|(v, _)| *v == var) {
        return Some(tokens.clone());
    }
    if let Some((_, constant, _)) = STATE_INDICES
        .iter()
        .find(|(argument, _, _)| *argument == Argument::Var(var))
    {
        let constant = proc_macro2::Ident::new(constant, proc_macro2::Span::call_site());
        return Some(quote!(x[state::#constant]));
    }
    INPUT_INDICES
        .iter()
        .find(|(v, _, _)| *v == var)
        .map(|(_, constant, _)| {
            let constant = proc_macro2::Ident::new(constant, proc_macro2::Span::call_site());
            quote!(u[input::#constant])
        })
}

/// The variables of a model's parameters, in field order.
pub(crate) fn parameter_variables(variant: Variant) -> Vec<Var> {
    wip_derive::variables::parameters()
        .filter(|(p, _)| variant == Variant::General || !p.general_only)
        .map(|(_, variable)| variable)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kernel_has_its_own_name() {
        let mut names: Vec<&str> = Kernel::ALL.iter().map(|k| k.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), Kernel::ALL.len(), "two kernels share a name");
    }
}
