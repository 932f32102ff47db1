//! The variables of the model description, as typed handles.
//!
//! Every expression of [`crate::algebra`] is a rational function of a fixed
//! list of variables: the physical parameters of [`crate::description`] first,
//! in its order, then the coordinates, the sines and cosines of the angles, the
//! rates, the accelerations, the inputs, and the symbols of the proofs. Each
//! variable is a [`Var`] constant of this module, each angle an [`Angle`], each
//! generalized coordinate a [`Coordinate`]: building, differentiating and
//! substituting with a handle cannot name an unknown variable, so those
//! operations cannot fail for that reason. Names appear only here, in the
//! description, and where text is parsed or printed.

use std::fmt;

use crate::description::PARAMETERS;

/// A variable of the algebra: its position in the fixed variable list.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Var(u16);

impl Var {
    /// The position in the variable list.
    pub const fn index(self) -> usize {
        self.0 as usize
    }

    /// The variable's name (the symbol of the derivation, e.g. `M_b`, `sin_alpha`).
    pub fn name(self) -> &'static str {
        name_of(self.index())
    }

    /// The parameter of the description this variable is, if it is one (the
    /// parameters are the first variables, in the description's order).
    pub fn parameter(self) -> Option<&'static crate::description::Parameter> {
        PARAMETERS.get(self.index())
    }

    /// Every variable, in the list's order.
    pub fn all() -> impl Iterator<Item = Var> {
        (0..COUNT).map(|i| Var(i as u16))
    }
}

impl fmt::Debug for Var {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Var {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An angle, represented in the algebra by its sine and cosine.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Angle {
    name: &'static str,
    sine: Var,
    cosine: Var,
}

impl Angle {
    /// The angle's name (`theta`, `alpha`, ...).
    pub const fn name(self) -> &'static str {
        self.name
    }

    /// The variable `sin_a`.
    pub const fn sine(self) -> Var {
        self.sine
    }

    /// The variable `cos_a`.
    pub const fn cosine(self) -> Var {
        self.cosine
    }
}

impl fmt::Debug for Angle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name)
    }
}

/// What an expression is a function of: a variable, or an angle (whose sine
/// and cosine are variables). Derivatives, Jacobians and Lie derivatives are
/// taken with respect to arguments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Argument {
    /// A variable of the list.
    Var(Var),
    /// An angle.
    Angle(Angle),
}

impl Argument {
    /// The name (of the variable or of the angle).
    pub fn name(self) -> &'static str {
        match self {
            Argument::Var(v) => v.name(),
            Argument::Angle(a) => a.name(),
        }
    }
}

impl From<Var> for Argument {
    fn from(v: Var) -> Argument {
        Argument::Var(v)
    }
}

impl From<Angle> for Argument {
    fn from(a: Angle) -> Argument {
        Argument::Angle(a)
    }
}

impl From<&Var> for Argument {
    fn from(v: &Var) -> Argument {
        Argument::Var(*v)
    }
}

impl From<&Angle> for Argument {
    fn from(a: &Angle) -> Argument {
        Argument::Angle(*a)
    }
}

impl From<&Argument> for Argument {
    fn from(a: &Argument) -> Argument {
        *a
    }
}

/// A generalized coordinate of q (4), with its rate and acceleration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Coordinate {
    /// The coordinate itself (a linear variable or an angle).
    pub position: Argument,
    /// Its time derivative.
    pub rate: Var,
    /// Its second time derivative.
    pub acceleration: Var,
}

/// The position of a parameter's symbol in [`PARAMETERS`], at compile time: a
/// symbol that is not a parameter of the description does not compile. The
/// constants below are the handles the physics code uses; the list of
/// parameters itself (order, units, docs, ranges, Table I) is the description's.
const fn parameter(symbol: &str) -> Var {
    let mut i = 0;
    while i < PARAMETERS.len() {
        if same(PARAMETERS[i].symbol, symbol) {
            return Var(i as u16);
        }
        i += 1;
    }
    panic!("not a parameter of the description")
}

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The parameter `M_b` of [`PARAMETERS`] (its unit, range and value are there).
pub const M_B: Var = parameter("M_b");
/// The parameter `M_w` of [`PARAMETERS`] (its unit, range and value are there).
pub const M_W: Var = parameter("M_w");
/// The parameter `R` of [`PARAMETERS`] (its unit, range and value are there).
pub const R: Var = parameter("R");
/// The parameter `b` of [`PARAMETERS`] (its unit, range and value are there).
pub const B: Var = parameter("b");
/// The parameter `c_x` of [`PARAMETERS`] (its unit, range and value are there).
pub const C_X: Var = parameter("c_x");
/// The parameter `c_z` of [`PARAMETERS`] (its unit, range and value are there).
pub const C_Z: Var = parameter("c_z");
/// The parameter `I_xx` of [`PARAMETERS`] (its unit, range and value are there).
pub const I_XX: Var = parameter("I_xx");
/// The parameter `I_yy` of [`PARAMETERS`] (its unit, range and value are there).
pub const I_YY: Var = parameter("I_yy");
/// The parameter `I_zz` of [`PARAMETERS`] (its unit, range and value are there).
pub const I_ZZ: Var = parameter("I_zz");
/// The parameter `I_xz` of [`PARAMETERS`] (its unit, range and value are there).
pub const I_XZ: Var = parameter("I_xz");
/// The parameter `I_wa` of [`PARAMETERS`] (its unit, range and value are there).
pub const I_WA: Var = parameter("I_wa");
/// The parameter `I_wd` of [`PARAMETERS`] (its unit, range and value are there).
pub const I_WD: Var = parameter("I_wd");
/// The parameter `g` of [`PARAMETERS`] (its unit, range and value are there).
pub const G: Var = parameter("g");
/// The parameter `J_r` of [`PARAMETERS`] (its unit, range and value are there).
pub const ROTOR_INERTIA: Var = parameter("J_r");
/// The parameter `N` of [`PARAMETERS`] (its unit, range and value are there).
pub const GEAR_RATIO: Var = parameter("N");

/// Declares the variables after the parameters, in order: a constant each and
/// the list of their names.
macro_rules! variables {
    (
        model {
            $($(#[doc = $doc:literal])* $constant:ident = $name:literal;)*
        }
        audit {
            $($(#[doc = $audit_doc:literal])* $audit_constant:ident = $audit_name:literal;)*
        }
    ) => {
        #[allow(non_camel_case_types, clippy::upper_case_acronyms, dead_code)]
        #[repr(u16)]
        enum Position {
            $($constant,)*
            $($audit_constant,)*
        }
        $(
            $(#[doc = $doc])*
            pub const $constant: Var = Var(PARAMETERS.len() as u16 + Position::$constant as u16);
        )*
        /// The symbols of the audit's proofs (`wip-verify`): the controllers'
        /// gains and references, the Lyapunov functions' terms, the polar
        /// coordinates of Section VI, the parking law's symbols. The model's
        /// derivation uses none of them; they share the one variable list so
        /// that the audit's expressions live in the same canonical form.
        pub mod audit {
            use super::{Angle, Position, Var, PARAMETERS};
            $(
                $(#[doc = $audit_doc])*
                pub const $audit_constant: Var = Var(PARAMETERS.len() as u16 + Position::$audit_constant as u16);
            )*

            /// The polar angle φ of O (Section VI, Fig. 5).
            pub const PHI: Angle = Angle {
                name: "phi",
                sine: SIN_PHI,
                cosine: COS_PHI,
            };
        }
        const OTHER_NAMES: &[&str] = &[$($name,)* $($audit_name),*];
    };
}

variables! {
    model {
    /// The position of the axle's midpoint O along X (m).
    X_O = "x_o";
    /// The position of O along Y (m).
    Y_O = "y_o";
    /// sin θ, the yaw's sine.
    SIN_THETA = "sin_theta";
    /// cos θ.
    COS_THETA = "cos_theta";
    /// sin α, the pitch's sine.
    SIN_ALPHA = "sin_alpha";
    /// cos α.
    COS_ALPHA = "cos_alpha";
    /// sin φ_r, the right wheel's angle's sine.
    SIN_PHI_R = "sin_phi_r";
    /// cos φ_r.
    COS_PHI_R = "cos_phi_r";
    /// sin φ_l, the left wheel's angle's sine.
    SIN_PHI_L = "sin_phi_l";
    /// cos φ_l.
    COS_PHI_L = "cos_phi_l";
    /// ẋ_o.
    X_O_DOT = "x_o_dot";
    /// ẏ_o.
    Y_O_DOT = "y_o_dot";
    /// θ̇, the yaw rate.
    THETA_DOT = "theta_dot";
    /// α̇, the pitch rate.
    ALPHA_DOT = "alpha_dot";
    /// φ̇_r.
    PHI_R_DOT = "phi_r_dot";
    /// φ̇_l.
    PHI_L_DOT = "phi_l_dot";
    /// ẍ_o.
    X_O_DDOT = "x_o_ddot";
    /// ÿ_o.
    Y_O_DDOT = "y_o_ddot";
    /// θ̈.
    THETA_DDOT = "theta_ddot";
    /// α̈.
    ALPHA_DDOT = "alpha_ddot";
    /// φ̈_r.
    PHI_R_DDOT = "phi_r_ddot";
    /// φ̈_l.
    PHI_L_DDOT = "phi_l_ddot";
    /// The heading speed v of (10).
    V = "v";
    /// The right motor's torque τ_r of (6).
    TAU_R = "tau_r";
    /// The left motor's torque τ_l of (6).
    TAU_L = "tau_l";
    /// The input v₁ after the feedback (23).
    V_1 = "v_1";
    /// The input v₂ after the feedback (23).
    V_2 = "v_2";
    /// The input w₁ after (33)–(34).
    W_1 = "w_1";
    /// The input w₂ after (33)–(34).
    W_2 = "w_2";
    /// v̇, the heading acceleration (the reduced acceleration ν̇ is [α̈, v̇, θ̈]).
    V_DOT = "v_dot";
    /// The IMU's mount along the body's x axis from O (m).
    D_X = "d_x";
    /// The IMU's mount along the body's z axis from O (m).
    D_Z = "d_z";
    /// The right motor's terminal voltage (V).
    VOLTAGE_R = "voltage_r";
    /// The left motor's terminal voltage (V).
    VOLTAGE_L = "voltage_l";
    /// A motor's winding resistance R_m (Ω).
    RESISTANCE = "resistance";
    /// A motor's torque constant k_t (N m/A), at the rotor.
    TORQUE_CONSTANT = "torque_constant";
    /// A motor's back-EMF constant k_e (V s/rad), at the rotor.
    BACK_EMF_CONSTANT = "back_emf_constant";
    /// The body's first moment about O along x, h_x = M_b c_x (kg m): a
    /// parameter of the regressor, in which the equations are linear.
    FIRST_MOMENT_X = "h_x";
    /// The body's first moment about O along z, h_z = M_b c_z (kg m).
    FIRST_MOMENT_Z = "h_z";
    /// The body's moment of inertia about O's x axis, I_xx + M_b c_z² (kg m²).
    AXLE_INERTIA_XX = "I_xx_O";
    /// The body's moment of inertia about the axle, I_yy + M_b (c_x² + c_z²) (kg m²).
    AXLE_INERTIA_YY = "I_yy_O";
    /// The body's moment of inertia about O's z axis, I_zz + M_b c_x² (kg m²).
    AXLE_INERTIA_ZZ = "I_zz_O";
    /// The body's product of inertia about O, I_xz + M_b c_x c_z (kg m²).
    AXLE_INERTIA_XZ = "I_xz_O";
    /// The axle's viscous friction c_v (N m s/rad) at each wheel.
    VISCOUS_FRICTION = "c_v";
    /// The axle's Coulomb friction c_c (N m) at each wheel.
    COULOMB_FRICTION = "c_c";
    /// The right axle's Coulomb friction direction, a smooth sign of its relative rate.
    FRICTION_SIGN_R = "s_r";
    /// The left axle's Coulomb friction direction.
    FRICTION_SIGN_L = "s_l";
    /// 1 − cos α, the pitch's versine: what a kernel reads instead of cos α
    /// where the canonical form's 1 − cos² α (for sin² α) would cancel near
    /// the upright; the caller computes it as sin² α/(1 + cos α) there.
    VERSINE_ALPHA = "versine_alpha";
    }
    audit {
    /// The parking law's gain k_ρ.
    K_RHO = "k_rho";
    /// The parking law's gain k_h.
    K_H = "k_h";
    /// The parking law's gain k_e.
    K_E = "k_e";
    /// The parking law's gain k_p.
    K_P = "k_p";
    /// The parking law's gain k_w.
    K_W = "k_w";
    /// The parking law's adaptation gain γ.
    GAMMA = "gamma";
    /// The parking law's fade radius ρ_p.
    RHO_P = "rho_p";
    /// The parking law's unknown offset δ.
    DELTA = "delta";
    /// Its estimate δ̂.
    DELTA_HAT = "delta_hat";
    /// The value s(d) of the parking law's saturation.
    S_D = "s_d";
    /// Its derivative s′(d).
    S_D_PRIME = "s_d_prime";
    /// The value μ(ρ) of the parking law's pull function.
    MU = "mu";
    /// A tracking error of (50) or (79).
    E_TRACK = "e_track";
    /// The reference pitch α_r.
    ALPHA_R = "alpha_r";
    /// Its rate α̇_r.
    ALPHA_R_DOT = "alpha_r_dot";
    /// The pitch limit α_m.
    ALPHA_M = "alpha_m";
    /// The steady-state speed v_ss.
    V_SS = "v_ss";
    /// Its rate v̇_ss.
    V_SS_DOT = "v_ss_dot";
    /// The target speed v_d.
    V_D = "v_d";
    /// The gain k_q of (50).
    K_Q = "k_q";
    /// The gain k_qv of (50).
    K_QV = "k_qv";
    /// The gain k_a of (50).
    K_A = "k_a";
    /// The gain k_av of (50).
    K_AV = "k_av";
    /// The gain k_r of (54).
    K_R = "k_r";
    /// The gain k_v of (51).
    K_V = "k_v";
    /// The gain k_Σ of (74).
    K_SIGMA = "k_Sigma";
    /// The exponent σ of (74).
    SIGMA = "sigma";
    /// σ − 1 (positive in Proposition 2).
    SIGMA_MINUS_ONE = "sigma_minus_one";
    /// The value f_ss of the steady acceleration.
    F_SS = "f_ss";
    /// Its slope at zero pitch (56).
    F_SS_SLOPE = "f_ss_slope";
    /// The polar radius ρ of O (Section VI).
    RHO = "rho";
    /// Its bound ρ_m.
    RHO_M = "rho_m";
    /// ∂V_Σ/∂ρ of a potential V_Σ.
    V_RHO = "V_rho";
    /// ∂V_Σ/∂φ.
    V_PHI = "V_phi";
    /// ∂V_Σ/∂θ.
    V_THETA = "V_theta";
    /// ξ = cos(θ − φ) of (77).
    XI = "xi";
    /// The largest steady acceleration f_max.
    F_MAX = "f_max";
    /// The height of the centre of mass above the ground, R + c_z.
    H_COM = "h_com";
    /// The variable of a characteristic polynomial.
    LAMBDA = "lambda";
    /// sin φ, the polar angle's sine (Section VI, Fig. 5).
    SIN_PHI = "sin_phi";
    /// cos φ.
    COS_PHI = "cos_phi";
    /// The parameter of sin α = (1 − u²)/(1 + u²), cos α = 2u/(1 + u²): u ∈ (0, ∞)
    /// runs over α ∈ (−π/2, π/2) (for the general model's sign conditions).
    U = "u";
    }
}

/// The number of variables.
pub const COUNT: usize = PARAMETERS.len() + OTHER_NAMES.len();

fn name_of(index: usize) -> &'static str {
    match index.checked_sub(PARAMETERS.len()) {
        None => PARAMETERS[index].symbol,
        Some(other) => OTHER_NAMES[other],
    }
}

/// The yaw θ.
pub const THETA: Angle = Angle {
    name: "theta",
    sine: SIN_THETA,
    cosine: COS_THETA,
};
/// The pitch α.
pub const ALPHA: Angle = Angle {
    name: "alpha",
    sine: SIN_ALPHA,
    cosine: COS_ALPHA,
};
/// The right wheel's angle φ_r.
pub const PHI_R: Angle = Angle {
    name: "phi_r",
    sine: SIN_PHI_R,
    cosine: COS_PHI_R,
};
/// The left wheel's angle φ_l.
pub const PHI_L: Angle = Angle {
    name: "phi_l",
    sine: SIN_PHI_L,
    cosine: COS_PHI_L,
};

/// Every angle.
pub const ANGLES: [Angle; 5] = [THETA, ALPHA, PHI_R, PHI_L, audit::PHI];

const fn linear(position: Var, rate: Var, acceleration: Var) -> Coordinate {
    Coordinate {
        position: Argument::Var(position),
        rate,
        acceleration,
    }
}

const fn angular(position: Angle, rate: Var, acceleration: Var) -> Coordinate {
    Coordinate {
        position: Argument::Angle(position),
        rate,
        acceleration,
    }
}

/// The generalized coordinates q of (4): `[x_o, y_o, θ, α, φ_r, φ_l]`.
pub const COORDINATES: [Coordinate; 6] = [
    linear(X_O, X_O_DOT, X_O_DDOT),
    linear(Y_O, Y_O_DOT, Y_O_DDOT),
    angular(THETA, THETA_DOT, THETA_DDOT),
    angular(ALPHA, ALPHA_DOT, ALPHA_DDOT),
    angular(PHI_R, PHI_R_DOT, PHI_R_DDOT),
    angular(PHI_L, PHI_L_DOT, PHI_L_DDOT),
];

/// The state x of (12): `[x_o, y_o, θ, α, α̇, v, θ̇]`.
pub const STATE: [Argument; 7] = [
    Argument::Var(X_O),
    Argument::Var(Y_O),
    Argument::Angle(THETA),
    Argument::Angle(ALPHA),
    Argument::Var(ALPHA_DOT),
    Argument::Var(V),
    Argument::Var(THETA_DOT),
];

/// The reduced velocities ν of (10): `[α̇, v, θ̇]`.
pub const REDUCED_VELOCITIES: [Var; 3] = [ALPHA_DOT, V, THETA_DOT];

/// The reduced accelerations ν̇ = `[α̈, v̇, θ̈]`, the rates of [`REDUCED_VELOCITIES`].
pub const REDUCED_ACCELERATIONS: [Var; 3] = [ALPHA_DDOT, V_DOT, THETA_DDOT];

/// The inputs u of (13): `[τ_r, τ_l]`.
pub const INPUTS: [Var; 2] = [TAU_R, TAU_L];

/// Every parameter of the description with its variable, in the description's order.
pub fn parameters() -> impl Iterator<Item = (&'static crate::description::Parameter, Var)> {
    PARAMETERS
        .iter()
        .enumerate()
        .map(|(i, p)| (p, Var(i as u16)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_distinct_and_found_again() {
        let names: std::collections::BTreeSet<&str> = Var::all().map(Var::name).collect();
        assert_eq!(names.len(), COUNT);
        for (i, v) in Var::all().enumerate() {
            assert_eq!(v.index(), i);
        }
        for angle in ANGLES {
            assert_eq!(angle.sine().name(), format!("sin_{}", angle.name()));
            assert_eq!(angle.cosine().name(), format!("cos_{}", angle.name()));
        }
        for q in COORDINATES {
            assert_eq!(q.rate.name(), format!("{}_dot", q.position.name()));
            assert_eq!(q.acceleration.name(), format!("{}_ddot", q.position.name()));
        }
    }

    #[test]
    fn parameters_come_first_in_the_description_order() {
        for (i, p) in PARAMETERS.iter().enumerate() {
            assert_eq!(Var::all().nth(i).map(Var::name), Some(p.symbol));
            assert_eq!(
                parameters().nth(i).map(|(q, v)| (q, v.index())),
                Some((p, i))
            );
            assert_eq!(Var::all().nth(i).and_then(Var::parameter), Some(p));
        }
        assert!(Var::all()
            .skip(PARAMETERS.len())
            .all(|v| v.parameter().is_none()));
    }
}
