//! An independent numeric derivation of the reduced dynamics that never touches
//! Symbolica: the Lagrangian is written as a plain function from rigid-body
//! kinematics (angular velocities added as vectors, velocities as ω × r), its
//! derivatives come from hyper-dual numbers (exact second derivatives, no finite
//! differences), and the reduction (11) is solved with nalgebra.

use std::ops::{Add, Mul, Neg, Sub};

use nalgebra::{SMatrix, SVector, Vector3};
use wip_dynamics::Params;

/// A hyper-dual number `re + e1 ε₁ + e2 ε₂ + e12 ε₁ε₂` with ε₁² = ε₂² = 0:
/// the ε₁ε₂ part of f(x + ε₁ a + ε₂ b) is the second derivative aᵀ ∇²f b.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HyperDual {
    /// The value.
    pub re: f64,
    /// The ε₁ part (first derivative along the first direction).
    pub e1: f64,
    /// The ε₂ part (first derivative along the second direction).
    pub e2: f64,
    /// The ε₁ε₂ part (the mixed second derivative).
    pub e12: f64,
}

impl HyperDual {
    /// A constant.
    pub fn constant(re: f64) -> HyperDual {
        HyperDual {
            re,
            e1: 0.0,
            e2: 0.0,
            e12: 0.0,
        }
    }

    /// The sine.
    pub fn sin(self) -> HyperDual {
        let (s, c) = self.re.sin_cos();
        HyperDual {
            re: s,
            e1: c * self.e1,
            e2: c * self.e2,
            e12: c * self.e12 - s * self.e1 * self.e2,
        }
    }

    /// The cosine.
    pub fn cos(self) -> HyperDual {
        let (s, c) = self.re.sin_cos();
        HyperDual {
            re: c,
            e1: -s * self.e1,
            e2: -s * self.e2,
            e12: -s * self.e12 - c * self.e1 * self.e2,
        }
    }
}

impl Add for HyperDual {
    type Output = HyperDual;
    fn add(self, o: HyperDual) -> HyperDual {
        HyperDual {
            re: self.re + o.re,
            e1: self.e1 + o.e1,
            e2: self.e2 + o.e2,
            e12: self.e12 + o.e12,
        }
    }
}

impl Sub for HyperDual {
    type Output = HyperDual;
    fn sub(self, o: HyperDual) -> HyperDual {
        self + (-o)
    }
}

impl Neg for HyperDual {
    type Output = HyperDual;
    fn neg(self) -> HyperDual {
        HyperDual {
            re: -self.re,
            e1: -self.e1,
            e2: -self.e2,
            e12: -self.e12,
        }
    }
}

impl Mul for HyperDual {
    type Output = HyperDual;
    fn mul(self, o: HyperDual) -> HyperDual {
        HyperDual {
            re: self.re * o.re,
            e1: self.re * o.e1 + self.e1 * o.re,
            e2: self.re * o.e2 + self.e2 * o.re,
            e12: self.re * o.e12 + self.e1 * o.e2 + self.e2 * o.e1 + self.e12 * o.re,
        }
    }
}

type V3 = [HyperDual; 3];

fn k(x: f64) -> HyperDual {
    HyperDual::constant(x)
}

fn dot(a: &V3, b: &V3) -> HyperDual {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn add3(a: &V3, b: &V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale3(s: HyperDual, a: &V3) -> V3 {
    [s * a[0], s * a[1], s * a[2]]
}

/// The Lagrangian L(q, q̇) with q = [x_o, y_o, θ, α, φ_r, φ_l].
///
/// Frames: yaw θ about Z, then pitch α about the yawed y axis y_v. The body's
/// angular velocity is θ̇ Z + α̇ y_v; its centre of mass is at O + c_z (body z
/// axis), O at height R. The right wheel is at O − b y_v, the left at O + b y_v;
/// each spins at φ̇ about y_v and turns at θ̇ about Z.
pub fn lagrangian(p: &Params, q: &[HyperDual; 6], rate: &[HyperDual; 6]) -> HyperDual {
    let (theta, alpha) = (q[2], q[3]);
    let (st, ct, sa, ca) = (theta.sin(), theta.cos(), alpha.sin(), alpha.cos());
    let zero = k(0.0);
    let z_axis: V3 = [zero, zero, k(1.0)];
    let y_v: V3 = [-st, ct, zero];
    // The body's z axis after yaw then pitch: R_z(θ) R_y(α) e_z.
    let body_z: V3 = [sa * ct, sa * st, ca];
    let origin_velocity: V3 = [rate[0], rate[1], zero];
    let body_omega = add3(&scale3(rate[2], &z_axis), &scale3(rate[3], &y_v));
    let offset = scale3(k(p.c_z), &body_z);
    let center_velocity = add3(&origin_velocity, &cross(&body_omega, &offset));
    // The body's inertia is diagonal in its own frame: project ω on its axes.
    let body_x: V3 = [ca * ct, ca * st, -sa];
    let omega_body = [
        dot(&body_omega, &body_x),
        dot(&body_omega, &y_v),
        dot(&body_omega, &body_z),
    ];
    let half = k(0.5);
    let body_kinetic = half * k(p.m_b) * dot(&center_velocity, &center_velocity)
        + half
            * (k(p.i_xx) * omega_body[0] * omega_body[0]
                + k(p.i_yy) * omega_body[1] * omega_body[1]
                + k(p.i_zz) * omega_body[2] * omega_body[2]);
    let yaw_omega = scale3(rate[2], &z_axis);
    let mut wheels_kinetic = zero;
    for (side, spin_rate) in [(-1.0, rate[4]), (1.0, rate[5])] {
        let wheel_offset = scale3(k(side * p.b), &y_v);
        let wheel_velocity = add3(&origin_velocity, &cross(&yaw_omega, &wheel_offset));
        // Spin about the axle (I_wa) and turning about a vertical diameter (I_wd).
        wheels_kinetic = wheels_kinetic
            + half * k(p.m_w) * dot(&wheel_velocity, &wheel_velocity)
            + half * k(p.i_wa) * spin_rate * spin_rate
            + half * k(p.i_wd) * rate[2] * rate[2];
    }
    let potential = k(p.m_b * p.g) * (k(p.r) + k(p.c_z) * ca) + k(2.0 * p.m_w * p.g * p.r);
    body_kinetic + wheels_kinetic - potential
}

fn lift(values: &[f64; 6]) -> [HyperDual; 6] {
    values.map(k)
}

/// M(q) = ∂²L/∂q̇² and V(q, q̇) = (∂²L/∂q̇∂q) q̇ − ∂L/∂q of (5), numerically.
pub fn mass_matrix_and_velocity_terms(
    p: &Params,
    q: &[f64; 6],
    rate: &[f64; 6],
) -> (SMatrix<f64, 6, 6>, SVector<f64, 6>) {
    let mut mass = SMatrix::<f64, 6, 6>::zeros();
    let mut velocity_terms = SVector::<f64, 6>::zeros();
    for i in 0..6 {
        for j in 0..6 {
            let q_h = lift(q);
            let mut rate_h = lift(rate);
            rate_h[i].e1 = 1.0;
            rate_h[j].e2 = 1.0;
            mass[(i, j)] = lagrangian(p, &q_h, &rate_h).e12;
        }
        // Mixed derivative along q̇ (direction e_i in the rates, q̇ in the coordinates).
        let mut q_h = lift(q);
        let mut rate_h = lift(rate);
        rate_h[i].e1 = 1.0;
        for (j, coordinate) in q_h.iter_mut().enumerate() {
            coordinate.e2 = rate[j];
        }
        let mixed = lagrangian(p, &q_h, &rate_h).e12;
        let mut q_h = lift(q);
        q_h[i].e1 = 1.0;
        let gradient = lagrangian(p, &q_h, &lift(rate)).e1;
        velocity_terms[i] = mixed - gradient;
    }
    (mass, velocity_terms)
}

/// The state derivative of (13) from the numeric Lagrangian: q̇ = S ν with
/// ν = (α̇, v, θ̇), then Sᵀ M S ν̇ = Sᵀ E τ − Sᵀ (M Ṡ ν + V) (11), solved by LU.
/// Returns `None` when Sᵀ M S is singular.
pub fn state_derivative(
    p: &Params,
    x: &SVector<f64, 7>,
    torques: &SVector<f64, 2>,
) -> Option<SVector<f64, 7>> {
    let (theta, alpha_dot, v, theta_dot) = (x[2], x[4], x[5], x[6]);
    let (st, ct) = theta.sin_cos();
    // No slip: ẋ_o = v cos θ, ẏ_o = v sin θ, and each wheel rolls: R φ̇ = v ± b θ̇.
    let mut s = SMatrix::<f64, 6, 3>::zeros();
    s[(0, 1)] = ct;
    s[(1, 1)] = st;
    s[(2, 2)] = 1.0;
    s[(3, 0)] = 1.0;
    s[(4, 1)] = 1.0 / p.r;
    s[(4, 2)] = p.b / p.r;
    s[(5, 1)] = 1.0 / p.r;
    s[(5, 2)] = -p.b / p.r;
    let nu = Vector3::new(alpha_dot, v, theta_dot);
    let rate = s * nu;
    // Ṡ ν: only the first two rows of S depend on θ.
    let mut s_rate_nu = SVector::<f64, 6>::zeros();
    s_rate_nu[0] = -st * theta_dot * v;
    s_rate_nu[1] = ct * theta_dot * v;
    let q = [x[0], x[1], x[2], x[3], 0.0, 0.0];
    let rate_array = [rate[0], rate[1], rate[2], rate[3], rate[4], rate[5]];
    let (mass, velocity_terms) = mass_matrix_and_velocity_terms(p, &q, &rate_array);
    // The motors act between body and wheel about the axle: power τ (φ̇ − α̇).
    let mut e = SMatrix::<f64, 6, 2>::zeros();
    e[(3, 0)] = -1.0;
    e[(3, 1)] = -1.0;
    e[(4, 0)] = 1.0;
    e[(5, 1)] = 1.0;
    let reduced_mass = s.transpose() * mass * s;
    let right = s.transpose() * (e * torques - (mass * s_rate_nu + velocity_terms));
    let nu_dot = reduced_mass.lu().solve(&right)?;
    Some(SVector::<f64, 7>::from([
        rate[0], rate[1], rate[2], rate[3], nu_dot[0], nu_dot[1], nu_dot[2],
    ]))
}
