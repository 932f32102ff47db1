//! The table of public functions: each wrapper's name, doc, inputs, output
//! and body, written once and instantiated twice by [`super::model`] (as a
//! free function taking `&Params` and as a method of `Model`). A body names a
//! kernel by its [`Kernel`] and makes the call through a [`KernelCall`].

use proc_macro2::{Ident, TokenStream};
use quote::quote;
use wip_derive::variables::{Var, ALPHA_DOT, THETA_DOT, V};

use crate::kernel::Kernel;

/// How a wrapper body calls a kernel: `call(kernel, bindings)` returns the
/// call's tokens. Each of the kernel's arguments is passed as its
/// [`default_binding`](crate::kernel::default_binding) unless `bindings` gives it other tokens.
pub type KernelCall<'a> = &'a dyn Fn(Kernel, &[(Var, TokenStream)]) -> TokenStream;

/// A body: the tokens of a public function's body, calling kernels.
pub(super) type Body = fn(KernelCall) -> TokenStream;

/// One public function: its name, doc, inputs after the parameters, return
/// type and body.
pub(super) struct Wrapper {
    pub(super) name: &'static str,
    pub(super) doc: &'static str,
    pub(super) inputs: TokenStream,
    pub(super) output: TokenStream,
    pub(super) body: Body,
    /// The general model's body, where it differs (its dynamics are solved
    /// from the reduced equations at run time).
    pub(super) general: Option<Body>,
}

fn k(call: KernelCall, kernel: Kernel, bindings: &[(Var, TokenStream)]) -> TokenStream {
    call(kernel, bindings)
}

/// The paper model's composed IMU kernel at the state's pitch: in the versine
/// near the upright, in cos α tilted beyond (`runtime::near_upright`).
fn composed_imu(call: KernelCall) -> TokenStream {
    let upright = k(call, Kernel::ImuAndJacobians, &[]);
    let tilted = k(call, Kernel::ImuAndJacobiansTilted, &[]);
    quote! {
        if near_upright(cos_alpha) {
            let versine_alpha = versine(sin_alpha, cos_alpha);
            #upright
        } else {
            #tilted
        }
    }
}

pub(super) fn wrappers() -> Vec<Wrapper> {
    vec![
        Wrapper {
            name: "f2",
            doc: "f₂(x): rows 5–7 of the drift f of (13), i.e. [α̈, v̇, θ̈] at zero torque.",
            inputs: quote!(x: &State<T>),
            output: quote!(SVector<T, 3>),
            body: |call| {
                let o = k(call, Kernel::F2, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    let o = #o;
                    SVector::<T, 3>::new(o[0], o[1], o[2])
                }
            },
            general: Some(
                |call| {
                    let r = k(call, Kernel::ReducedTerms, &[]);
                    quote! {
                        let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                        let r = reduced(&#r);
                        solve(&r.mass, &(-r.bias))
                    }
                },
            ),
        },
        Wrapper {
            name: "g",
            doc: "Rows 5–7 of g(x) of (13); columns τ_r and τ_l.",
            inputs: quote!(x: &State<T>),
            output: quote!(SMatrix<T, 3, 2>),
            body: |call| {
                let o = k(call, Kernel::G, &[]);
                quote! {
                    let cos_alpha = cos(x[state::PITCH]);
                    let o = #o;
                    SMatrix::<T, 3, 2>::new(o[0], o[1], o[2], o[3], o[4], o[5])
                }
            },
            general: Some(
                |call| {
                    let r = k(call, Kernel::ReducedTerms, &[]);
                    quote! {
                        let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                        let r = reduced(&#r);
                        solve(&r.mass, &r.input)
                    }
                },
            ),
        },
        Wrapper {
            name: "f2_and_g",
            doc: "f₂(x) and rows 5–7 of g(x) together, sharing one `sin_cos` and every\ncommon subexpression.",
            inputs: quote!(x: &State<T>),
            output: quote!((SVector<T, 3>, SMatrix<T, 3, 2>)),
            body: |call| {
                let o = k(call, Kernel::F2AndG, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    let o = #o;
                    (
                        SVector::<T, 3>::new(o[0], o[1], o[2]),
                        SMatrix::<T, 3, 2>::new(o[3], o[4], o[5], o[6], o[7], o[8]),
                    )
                }
            },
            general: Some(
                |call| {
                    let r = k(call, Kernel::ReducedTerms, &[]);
                    quote! {
                        let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                        let r = reduced(&#r);
                        let rhs = SMatrix::<T, 3, 3>::from_fn(|i, j| if j == 0 { -r.bias[i] } else { r.input[(i, j - 1)] });
                        let o = solve(&r.mass, &rhs);
                        (
                            SVector::<T, 3>::new(o[(0, 0)], o[(1, 0)], o[(2, 0)]),
                            SMatrix::<T, 3, 2>::from_fn(|i, j| o[(i, j + 1)]),
                        )
                    }
                },
            ),
        },
        Wrapper {
            name: "state_derivative",
            doc: "ẋ = f(x) + g(x) u of (13).",
            inputs: quote!(x: &State<T>, u: &Torques<T>),
            output: quote!(State<T>),
            body: |call| {
                let o = k(call, Kernel::StateDerivative, &[]);
                quote! {
                    let (sin_theta, cos_theta) = sin_cos(x[state::YAW]);
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    State::<T>::from(#o)
                }
            },
            general: Some(
                |call| {
                    let r = k(call, Kernel::ReducedTerms, &[]);
                    let q = k(call, Kernel::Kinematics, &[]);
                    quote! {
                        let (sin_theta, cos_theta) = sin_cos(x[state::YAW]);
                        let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                        rate(&#q, &reduced(&#r), u)
                    }
                },
            ),
        },
        Wrapper {
            name: "jacobians",
            doc: "The exact Jacobians (∂ẋ/∂x, ∂ẋ/∂u) of ẋ = f(x) + g(x) u (13) at (x, u).\n\nThe symbolic derivatives of the reduced equations (11) and of the\nkinematic rows are emitted as kernels; differentiating M_r ν̇ = B_r τ − h_r\ngives M_r ∂ν̇/∂x_j = ∂B_r/∂x_j τ − ∂h_r/∂x_j − ∂M_r/∂x_j ν̇, solved here\n(exact up to rounding, no finite differences). ∂ẋ/∂u = g(x).",
            inputs: quote!(x: &State<T>, u: &Torques<T>),
            output: quote!((SMatrix<T, 7, 7>, SMatrix<T, 7, 2>)),
            body: |call| {
                    let r = k(call, Kernel::ReducedTerms, &[]);
                    let d = k(call, Kernel::ReducedDerivatives, &[]);
                    let q = k(call, Kernel::KinematicsJacobian, &[]);
                    quote! {
                        let (sin_theta, cos_theta) = sin_cos(x[state::YAW]);
                        let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                        assemble_jacobians(&reduced(&#r), &#d, &#q, u)
                    }
            },
            general: None,
        },
        Wrapper {
            name: "state_derivative_and_jacobians",
            doc: "ẋ = f(x) + g(x) u of (13) with its exact Jacobians (∂ẋ/∂x, ∂ẋ/∂u) at\n(x, u), in one pass: the reduced equations (11) are evaluated once and\nM_r inverted once for ν̇ = M_r⁻¹ (B_r τ − h_r), for ∂ν̇/∂x (see `jacobians`)\nand for ∂ν̇/∂u = M_r⁻¹ B_r. What an estimator's prediction needs; ẋ agrees\nwith `state_derivative`'s to rounding.",
            inputs: quote!(x: &State<T>, u: &Torques<T>),
            output: quote!((State<T>, SMatrix<T, 7, 7>, SMatrix<T, 7, 2>)),
            body: |call| {
                    let r = k(call, Kernel::ReducedTerms, &[]);
                    let d = k(call, Kernel::ReducedDerivatives, &[]);
                    let q = k(call, Kernel::Kinematics, &[]);
                    let j = k(call, Kernel::KinematicsJacobian, &[]);
                    quote! {
                        let (sin_theta, cos_theta) = sin_cos(x[state::YAW]);
                        let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                        assemble_rate_and_jacobians(&reduced(&#r), &#d, &#q, &#j, u)
                    }
            },
            general: None,
        },
        Wrapper {
            name: "linearize",
            doc: "The linearization (A, B) = (∂ẋ/∂x, ∂ẋ/∂u) at an equilibrium (x_eq, u_eq).\n\nThe state must be an equilibrium of every row but the position's: θ̇, α̇,\nα̈, v̇ and θ̈ within [`Real::EQUILIBRIUM_TOLERANCE`] (1e-9 in f64, 1e-4 in
f32). The position (x_o, y_o) may\nmove: f and g do not depend on it, so a straight motion at constant speed\n(θ̇ = 0, v ≠ 0) is a relative equilibrium whose linearization is the same\nat every point of its path. Otherwise the error names the first row that is\nnot at rest and its residual.",
            inputs: quote!(x_eq: &State<T>, u_eq: &Torques<T>),
            output: quote!(Result<(SMatrix<T, 7, 7>, SMatrix<T, 7, 2>), LinearizeError>),
            body: |call| {
                    let r = k(call, Kernel::ReducedTerms, &[]);
                    let q = k(call, Kernel::Kinematics, &[]);
                    let d = k(call, Kernel::ReducedDerivatives, &[]);
                    let j = k(call, Kernel::KinematicsJacobian, &[]);
                    quote! {
                        let (x, u) = (x_eq, u_eq);
                        check_finite(x, u)?;
                        let (sin_theta, cos_theta) = sin_cos(x[state::YAW]);
                        let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                        let r = reduced(&#r);
                        let x_dot = rate(&#q, &r, u);
                        check_equilibrium(&core::array::from_fn(|i| x_dot[i]))?;
                        Ok(assemble_jacobians(&r, &#d, &#j, u))
                    }
            },
            general: None,
        },
        Wrapper {
            name: "d_alpha",
            doc: "D_α(α) of (80).",
            inputs: quote!(alpha: T),
            output: quote!(T),
            body: |call| {
                let o = k(call, Kernel::DAlpha, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(alpha);
                    #o[0]
                }
            },
            general: None,
        },
        Wrapper {
            name: "g_alpha",
            doc: "G_α(α) of (81).",
            inputs: quote!(alpha: T),
            output: quote!(T),
            body: |call| {
                let o = k(call, Kernel::GAlpha, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(alpha);
                    #o[0]
                }
            },
            general: None,
        },
        Wrapper {
            name: "g1_pitch_and_speed",
            doc: "(g₁\\[5\\], g₁\\[6\\]) of (26)–(27) at pitch α: α̈ and v̇ per unit v₁ after (23).",
            inputs: quote!(alpha: T),
            output: quote!((T, T)),
            body: |call| {
                let o = k(call, Kernel::G1PitchAndSpeed, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(alpha);
                    let o = #o;
                    (o[0], o[1])
                }
            },
            general: None,
        },
        Wrapper {
            name: "f_ss",
            doc: "f_ss(α, θ̇) of (61): the steady heading acceleration at pitch α and yaw rate θ̇.",
            inputs: quote!(alpha: T, theta_dot: T),
            output: quote!(T),
            body: |call| {
                let o = k(call, Kernel::FSs, &[(THETA_DOT, quote!(theta_dot))]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(alpha);
                    #o[0]
                }
            },
            general: Some(
                |call| {
                    let r = k(call, Kernel::ReducedTerms, &[(ALPHA_DOT, quote!(T::zero())), (V, quote!(T::zero())), (THETA_DOT, quote!(theta_dot))]);
                    let g1 = k(call, Kernel::G1PitchAndSpeed, &[]);
                    quote! {
                        // f_ss does not depend on v (its kernel in expanded form
                        // takes α and θ̇ only), so v = 0 here.
                        let (sin_alpha, cos_alpha) = sin_cos(alpha);
                        let r = reduced(&#r);
                        let f2 = solve(&r.mass, &(-r.bias));
                        let g1 = #g1;
                        (g1[0] * f2[1] - g1[1] * f2[0]) / g1[0]
                    }
                },
            ),
        },
        Wrapper {
            name: "v_from_w",
            doc: "(v₁, v₂) from the linearized inputs w = (w₁, w₂), inverting (33)–(34).",
            inputs: quote!(x: &State<T>, w: &SVector<T, 2>),
            output: quote!(SVector<T, 2>),
            body: |call| {
                let o = k(call, Kernel::VFromW, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    SVector::<T, 2>::from(#o)
                }
            },
            general: Some(
                |call| {
                    let r = k(call, Kernel::ReducedTerms, &[]);
                    let g1 = k(call, Kernel::G1PitchAndSpeed, &[]);
                    quote! {
                        let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                        let r = reduced(&#r);
                        let f2 = solve(&r.mass, &(-r.bias));
                        // (34): w₂ = f₂[1] + g₁[5] v₁; (33): w₁ = f₂[3] + v₂.
                        SVector::<T, 2>::new((w[1] - f2[0]) / #g1[0], w[0] - f2[2])
                    }
                },
            ),
        },
        Wrapper {
            name: "torques_from_v",
            doc: "(τ_r, τ_l) from (v₁, v₂) at pitch α, inverting the feedback (23).",
            inputs: quote!(alpha: T, v: &SVector<T, 2>),
            output: quote!(Torques<T>),
            body: |call| {
                let o = k(call, Kernel::TorquesFromV, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(alpha);
                    Torques::<T>::from(#o)
                }
            },
            general: None,
        },
        Wrapper {
            name: "torques_from_w",
            doc: "(τ_r, τ_l) that make θ̈ = w₁ and α̈ = w₂ (43)–(44): (33)–(34), then (23).\n\nTwo kernels in sequence, sharing one `sin_cos`: composing them costs\nfewer operations than the expanded composition.",
            inputs: quote!(x: &State<T>, w: &SVector<T, 2>),
            output: quote!(Torques<T>),
            body: |call| {
                let v = k(call, Kernel::VFromW, &[]);
                let o = k(call, Kernel::TorquesFromV, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    let v = #v;
                    Torques::<T>::from(#o)
                }
            },
            general: Some(
                |call| {
                    let r = k(call, Kernel::ReducedTerms, &[]);
                    let g1 = k(call, Kernel::G1PitchAndSpeed, &[]);
                    let o = k(call, Kernel::TorquesFromV, &[]);
                    quote! {
                        let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                        let r = reduced(&#r);
                        let f2 = solve(&r.mass, &(-r.bias));
                        let v = [(w[1] - f2[0]) / #g1[0], w[0] - f2[2]];
                        Torques::<T>::from(#o)
                    }
                },
            ),
        },
        Wrapper {
            name: "axle_rates",
            doc: "(ω_r, ω_l): each wheel's rate relative to the body, φ̇ − α̇, rad/s.\n\nThe motors' power is τ · ω, so a torque that acts between the\nbody and a wheel about the axle (a motor's, or axle friction's)\nenters (13) through g(x) exactly as the motor torques do.",
            inputs: quote!(x: &State<T>),
            output: quote!(Torques<T>),
            body: |call| {
                let o = k(call, Kernel::AxleRates, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    Torques::<T>::from(#o)
                }
            },
            general: None,
        },
        Wrapper {
            name: "imu",
            doc: "The reading of an IMU fixed to the body at `mount`, in the body frame B\n(x forward, y along the axle toward the left wheel, z along the body\nfrom O), at the state x with the torques u: the gyro's angular velocity\n(rad/s) and the accelerometer's specific force (m/s²), derived by\n`wip_derive::sensors`. The torques enter through the reduced\naccelerations ν̇ = (α̈, v̇, θ̈) of (13). Upright at rest with zero torque it\nreads (0, 0, 0) and (0, 0, g).",
            inputs: quote!(mount: &ImuMount<T>, x: &State<T>, u: &Torques<T>),
            output: quote!(ImuReading<T>),
            body: |call| {
                let o = k(call, Kernel::F2AndG, &[]);
                let h = k(call, Kernel::ImuTerms, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    let o = #o;
                    let acceleration = [
                        o[0] + o[3] * u[input::RIGHT] + o[4] * u[input::LEFT],
                        o[1] + o[5] * u[input::RIGHT] + o[6] * u[input::LEFT],
                        o[2] + o[7] * u[input::RIGHT] + o[8] * u[input::LEFT],
                    ];
                    ImuReading::<T>::from_terms(&#h)
                }
            },
            general: Some(
                |call| {
                    let r = k(call, Kernel::ReducedTerms, &[]);
                    let h = k(call, Kernel::ImuTerms, &[]);
                    quote! {
                        let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                        let acceleration = reduced_accelerations(&reduced(&#r), u);
                        ImuReading::<T>::from_terms(&#h)
                    }
                },
            ),
        },
        Wrapper {
            name: "imu_jacobians",
            doc: "The exact Jacobians (∂h/∂x, ∂h/∂u) of the IMU's reading h = [angular\nvelocity; specific force] of `imu` at (x, u).\n\nThe paper model's reading with the dynamics ν̇ = f₂(x) + g(x) u\nsubstituted is differentiated symbolically and emitted as one kernel (see\n`imu_and_jacobians`, which returns the reading too): the gravity and\ninertial terms that the chain rule ∂h/∂x|ν̇ + ∂h/∂ν̇ ∂ν̇/∂x would add and\ncancel in rounding cancel in the derivation. The general model's,\nwhose composed kernel would cost some 15 000 operations to precompute,\nis that chain rule, through the reading's symbolic derivatives and the\ndynamics' own Jacobians (see `jacobians`).",
            inputs: quote!(mount: &ImuMount<T>, x: &State<T>, u: &Torques<T>),
            output: quote!((SMatrix<T, 6, 7>, SMatrix<T, 6, 2>)),
            body: |call| {
                let o = composed_imu(call);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    let o = #o;
                    let (_, by_state, by_input) = assemble_imu_and_jacobians(&o);
                    (by_state, by_input)
                }
            },
            general: Some(
                |call| {
                    let r = k(call, Kernel::ReducedTerms, &[]);
                    let d = k(call, Kernel::ReducedDerivatives, &[]);
                    let q = k(call, Kernel::KinematicsJacobian, &[]);
                    let h = k(call, Kernel::ImuDerivatives, &[]);
                    quote! {
                        let (sin_theta, cos_theta) = sin_cos(x[state::YAW]);
                        let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                        let versine_alpha = versine(sin_alpha, cos_alpha);
                        let r = reduced(&#r);
                        let (acceleration, a, b) = jacobians_and_accelerations(&r, &#d, &#q, u);
                        assemble_imu_jacobians(&#h, &a, &b)
                    }
                },
            ),
        },
        Wrapper {
            name: "imu_and_jacobians",
            doc: "The IMU's reading h(x, u) of `imu` with its exact Jacobians (∂h/∂x,\n∂h/∂u), from one kernel: the reading with the dynamics ν̇ = f₂(x) + g(x) u\nsubstituted, differentiated symbolically. What an estimator's correction\nneeds, in one pass: it costs less than `imu` and `imu_jacobians` called\napart, and its reading agrees with `imu`'s to rounding.",
            inputs: quote!(mount: &ImuMount<T>, x: &State<T>, u: &Torques<T>),
            output: quote!((ImuReading<T>, SMatrix<T, 6, 7>, SMatrix<T, 6, 2>)),
            body: |call| {
                let o = composed_imu(call);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    let o = #o;
                    assemble_imu_and_jacobians(&o)
                }
            },
            general: Some(
                |call| {
                    let r = k(call, Kernel::ReducedTerms, &[]);
                    let d = k(call, Kernel::ReducedDerivatives, &[]);
                    let q = k(call, Kernel::KinematicsJacobian, &[]);
                    let terms = k(call, Kernel::ImuTerms, &[]);
                    let h = k(call, Kernel::ImuDerivatives, &[]);
                    quote! {
                        let (sin_theta, cos_theta) = sin_cos(x[state::YAW]);
                        let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                        let versine_alpha = versine(sin_alpha, cos_alpha);
                        let r = reduced(&#r);
                        let (acceleration, a, b) = jacobians_and_accelerations(&r, &#d, &#q, u);
                        let (by_state, by_input) = assemble_imu_jacobians(&#h, &a, &b);
                        (ImuReading::<T>::from_terms(&#terms), by_state, by_input)
                    }
                },
            ),
        },
        Wrapper {
            name: "total_energy",
            doc: "The total energy of the state, J, with the potential energy measured\nfrom the ground (the wheels' centres at height R).",
            inputs: quote!(x: &State<T>),
            output: quote!(T),
            body: |call| {
                let o = k(call, Kernel::TotalEnergy, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    #o[0]
                }
            },
            general: None,
        },
        Wrapper {
            name: "torques_from_voltages",
            doc: "(τ_r, τ_l): the torques at the wheels, N m, that the motors deliver at
the terminal voltages `voltages` (V) and the state's rates: τ = N k_t (V −
k_e N (φ̇ − α̇))/R_m (`wip_derive::motors`; the inductance is neglected).
The voltages are taken as given: limit them to the supply first with
[`Motor::limit`](crate::Motor::limit).",
            inputs: quote!(motor: &Motor<T>, x: &State<T>, voltages: &Voltages<T>),
            output: quote!(Torques<T>),
            body: |call| {
                let o = k(call, Kernel::MotorTorques, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    Torques::<T>::from(#o)
                }
            },
            general: None,
        },
        Wrapper {
            name: "voltages_from_torques",
            doc: "(V_r, V_l): the terminal voltages, V, at which the motors deliver the
torques u at the wheels at the state's rates: V = R_m τ/(N k_t) + k_e N
(φ̇ − α̇), the exact inverse of `torques_from_voltages`. Not limited to the
supply: [`Motor::limit`](crate::Motor::limit) does that.",
            inputs: quote!(motor: &Motor<T>, x: &State<T>, u: &Torques<T>),
            output: quote!(Voltages<T>),
            body: |call| {
                let o = k(call, Kernel::MotorVoltages, &[]);
                quote! {
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    Voltages::<T>::from(#o)
                }
            },
            general: None,
        },
    ]
}

/// The names of a wrapper's arguments, from its `inputs` (`x: &State, …`).
pub(super) fn argument_names(inputs: &TokenStream) -> Result<Vec<Ident>, String> {
    let signature: syn::Signature = syn::parse2(quote!(fn f(#inputs)))
        .map_err(|e| format!("a wrapper's inputs `{inputs}` do not parse: {e}"))?;
    signature
        .inputs
        .iter()
        .map(|argument| match argument {
            syn::FnArg::Typed(typed) => match typed.pat.as_ref() {
                syn::Pat::Ident(pattern) => Ok(pattern.ident.clone()),
                other => Err(format!(
                    "a wrapper's argument `{}` is not a name",
                    quote!(#other)
                )),
            },
            syn::FnArg::Receiver(_) => Err("a wrapper's inputs contain `self`".to_string()),
        })
        .collect()
}
