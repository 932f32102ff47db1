//! The emitted parts of `wip-dynamics` beside the kernels: the parameter
//! types from the description, the state's and inputs' index names, and the
//! public functions with the `Model` type. Everything fixed (the error types,
//! the 3×3 solve, the Jacobians' assembly) is hand-written in
//! `generated/src/runtime.rs`.
//!
//! Every public function is written once here, as a body that calls kernels
//! through a [`KernelCall`]; the emitter instantiates it twice: as a free
//! function taking `&Params` (the kernel computes its parameter-only values on
//! every call) and as a method of `Model` (the values were computed once, by
//! `Model::new`). A body names a kernel by its [`Kernel`], and the call's
//! arguments are made from the kernel's own argument list.

use std::cell::RefCell;
use std::collections::BTreeMap;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;
use wip_derive::description::{Accepted, Parameter};
use wip_derive::variables::{Var, ALPHA_DOT, THETA_DOT, V};

use crate::kernel::{default_binding, state_indices, Kernel, INPUT_INDICES};

fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// Which model a set of wrappers serves.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Flavor {
    /// The paper model, at the crate root.
    Paper,
    /// The general model (c_x, I_xz), in the module `general`.
    General,
}

/// How a wrapper body calls a kernel: `call(kernel, bindings)` returns the
/// call's tokens. Each of the kernel's arguments is passed as its
/// [`default_binding`] unless `bindings` gives it other tokens.
pub type KernelCall<'a> = &'a dyn Fn(Kernel, &[(Var, TokenStream)]) -> TokenStream;

/// A body: the tokens of a public function's body, calling kernels.
type Body = fn(KernelCall) -> TokenStream;

/// One public function: its name, doc, inputs after the parameters, return
/// type and body.
struct Wrapper {
    name: &'static str,
    doc: &'static str,
    inputs: TokenStream,
    output: TokenStream,
    body: Body,
    /// The general model's body, where it differs (its dynamics are solved
    /// from the reduced equations at run time).
    general: Option<Body>,
}

fn k(call: KernelCall, kernel: Kernel, bindings: &[(Var, TokenStream)]) -> TokenStream {
    call(kernel, bindings)
}

fn wrappers() -> Vec<Wrapper> {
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
            doc: "The exact Jacobians (∂h/∂x, ∂h/∂u) of the IMU's reading h = [angular\nvelocity; specific force] of `imu` at (x, u).\n\nThe reading's symbolic derivatives by the state and by the reduced\naccelerations ν̇ are emitted as a kernel; the chain rule through the\ndynamics' own Jacobians (see `jacobians`) gives\n∂h/∂x = ∂h/∂x|ν̇ + ∂h/∂ν̇ ∂ν̇/∂x and ∂h/∂u = ∂h/∂ν̇ ∂ν̇/∂u.",
            inputs: quote!(mount: &ImuMount<T>, x: &State<T>, u: &Torques<T>),
            output: quote!((SMatrix<T, 6, 7>, SMatrix<T, 6, 2>)),
            body: |call| {
                let r = k(call, Kernel::ReducedTerms, &[]);
                let d = k(call, Kernel::ReducedDerivatives, &[]);
                let q = k(call, Kernel::KinematicsJacobian, &[]);
                let h = k(call, Kernel::ImuDerivatives, &[]);
                quote! {
                    let (sin_theta, cos_theta) = sin_cos(x[state::YAW]);
                    let (sin_alpha, cos_alpha) = sin_cos(x[state::PITCH]);
                    let r = reduced(&#r);
                    let acceleration = reduced_accelerations(&r, u);
                    let (a, b) = assemble_jacobians(&r, &#d, &#q, u);
                    assemble_imu_jacobians(&#h, &a, &b)
                }
            },
            general: None,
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

/// `#[doc = …]` attributes, one per line, so that prettyplease prints `///`.
pub fn doc_attributes(doc: &str) -> TokenStream {
    let lines: Vec<String> = doc
        .lines()
        .map(|line| {
            if line.is_empty() {
                String::new()
            } else {
                format!(" {line}")
            }
        })
        .collect();
    quote!(#(#[doc = #lines])*)
}

/// The parameter type `Params` of one model, from the parameter description.
fn params_type(parameters: &[&Parameter], flavor: Flavor) -> TokenStream {
    let fields: Vec<TokenStream> = parameters
        .iter()
        .map(|p| {
            let doc = doc_attributes(&format!("{}: {}, {}.", p.symbol, p.doc, p.unit));
            let field = ident(p.field);
            quote!(#doc pub #field: T,)
        })
        .collect();
    let table: Vec<TokenStream> = parameters
        .iter()
        .map(|p| {
            let field = ident(p.field);
            let value = Literal::f64_unsuffixed(p.table_i);
            quote!(#field: #value,)
        })
        .collect();
    let checks: Vec<TokenStream> = parameters
        .iter()
        .map(|p| {
            let field = ident(p.field);
            let name = p.field;
            let words = p.accepted.words();
            let accepted = match p.accepted {
                Accepted::Positive => quote!(p.#field.is_finite() && p.#field > 0.0),
                Accepted::NonNegative => quote!(p.#field.is_finite() && p.#field >= 0.0),
                Accepted::Finite => quote!(p.#field.is_finite()),
                Accepted::NonZero => quote!(p.#field.is_finite() && p.#field != 0.0),
            };
            quote! {
                if !(#accepted) {
                    return Err(ParamError { name: #name, value: p.#field, accepted: #words });
                }
            }
        })
        .collect();
    let names: Vec<&str> = parameters.iter().map(|p| p.field).collect();
    let casts: Vec<TokenStream> = parameters
        .iter()
        .map(|p| {
            let field = ident(p.field);
            quote!(#field: convert(self.#field),)
        })
        .collect();
    let count = Literal::usize_unsuffixed(names.len());
    let pairs: Vec<TokenStream> = parameters
        .iter()
        .map(|p| {
            let field = ident(p.field);
            let name = p.field;
            quote!((#name, &mut self.#field),)
        })
        .collect();
    let values: Vec<TokenStream> = parameters
        .iter()
        .map(|p| {
            let field = ident(p.field);
            let name = p.field;
            quote!((#name, self.#field),)
        })
        .collect();
    let (doc, table_doc, validate_doc, extra) = match flavor {
        Flavor::Paper => (
            "The physical parameters of the robot (Section II, Table I). SI units.",
            "The parameters of Table I with c_z = R and g = 9.81 m/s².",
            "Checks each field's range (masses, lengths and inertias finite and > 0,\ng finite and >= 0); the error names the first invalid field.",
            quote!(),
        ),
        Flavor::General => (
            "The physical parameters of the general model: the paper's (Section II,\nTable I), the centre of mass's forward offset c_x, the product of inertia\nI_xz, and the motors' rotors (inertia J_r, gear ratio N), which the paper\nmodel sets to c_x = I_xz = J_r = 0, N = 1. SI units.",
            "The parameters of Table I with c_z = R, g = 9.81 m/s², c_x = I_xz = 0 and\nno rotor, J_r = 0, N = 1 (the paper model).",
            "Checks each field's range (masses, lengths and principal inertias finite\nand > 0, g and J_r finite and >= 0, c_x and I_xz finite, N finite and\n!= 0) and that the body's inertia tensor is positive definite\n(I_xz² < I_xx I_zz); the error names the first invalid field.",
            quote! {
                if p.i_xz * p.i_xz >= p.i_xx * p.i_zz {
                    return Err(ParamError {
                        name: "i_xz",
                        value: p.i_xz,
                        accepted: "finite with i_xz^2 < i_xx i_zz (a positive-definite inertia tensor)",
                    });
                }
            },
        ),
    };
    let doc = doc_attributes(doc);
    let table_doc = doc_attributes(table_doc);
    let validate_doc = doc_attributes(validate_doc);
    quote! {
        #doc
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Params<T = f64> {
            #(#fields)*
        }

        impl Params<f64> {
            /// The fields' names, in declaration order (the order of
            /// [`Params::fields`] and [`Params::fields_mut`]).
            pub const FIELD_NAMES: [&str; #count] = [#(#names),*];

            #table_doc
            #[must_use]
            pub fn table_i() -> Params {
                Params { #(#table)* }
            }

            /// Every field's name and value, in the order of [`Params::FIELD_NAMES`].
            #[must_use]
            pub fn fields(&self) -> [(&'static str, f64); #count] {
                [#(#values)*]
            }

            /// Every field's name and a mutable reference to it, in the order
            /// of [`Params::FIELD_NAMES`].
            pub fn fields_mut(&mut self) -> [(&'static str, &mut f64); #count] {
                [#(#pairs)*]
            }

        }

        impl<T: Real> Params<T> {
            #validate_doc
            ///
            /// The checks run on the values in f64 (exact from f32).
            pub fn validate(&self) -> Result<(), ParamError> {
                let p = self.cast::<f64>();
                #(#checks)*
                #extra
                Ok(())
            }

            /// The parameters in another precision: each field through f64,
            /// rounded to nearest into f32.
            #[must_use]
            pub fn cast<U: Real>(&self) -> Params<U> {
                Params { #(#casts)* }
            }
        }
    }
}

/// The free functions, the `Model` type and its methods of one model.
///
/// `precomputed` gives the length of each emitted kernel's precomputed
/// array; a body that calls a kernel the model does not emit, or a kernel
/// argument with no binding, is an error naming both.
fn functions_and_model(
    flavor: Flavor,
    precomputed: &BTreeMap<Kernel, usize>,
) -> Result<TokenStream, String> {
    // The kernels the bodies call, in the order of their first call, and the
    // first error met while making a call.
    let called: RefCell<Vec<Kernel>> = RefCell::new(Vec::new());
    let problem: RefCell<Option<String>> = RefCell::new(None);
    let arguments = |kernel: Kernel, bindings: &[(Var, TokenStream)]| -> Vec<TokenStream> {
        if !called.borrow().contains(&kernel) {
            called.borrow_mut().push(kernel);
        }
        kernel
            .arguments()
            .iter()
            .map(|var| {
                let bound = bindings
                    .iter()
                    .find(|(v, _)| v == var)
                    .map(|(_, tokens)| tokens.clone())
                    .or_else(|| default_binding(*var));
                bound.unwrap_or_else(|| {
                    problem.borrow_mut().get_or_insert(format!(
                        "kernel `{}` takes `{}`, which no wrapper binding supplies",
                        kernel.name(),
                        var.name()
                    ));
                    quote!(0.0)
                })
            })
            .collect()
    };
    let free_call = |kernel: Kernel, bindings: &[(Var, TokenStream)]| -> TokenStream {
        let name = ident(kernel.name());
        let arguments = arguments(kernel, bindings);
        quote!(kernels::#name(p, #(#arguments),*))
    };
    let method_call = |kernel: Kernel, bindings: &[(Var, TokenStream)]| -> TokenStream {
        let field = ident(kernel.name());
        let with = ident(&format!("{}_with", kernel.name()));
        let arguments = arguments(kernel, bindings);
        quote!(kernels::#with(&self.#field, #(#arguments),*))
    };
    let mut free = Vec::new();
    let mut methods = Vec::new();
    let mut trait_methods = Vec::new();
    for wrapper in wrappers() {
        let name = ident(wrapper.name);
        let doc = doc_attributes(wrapper.doc);
        let inputs = &wrapper.inputs;
        let output = &wrapper.output;
        let body = match (flavor, wrapper.general) {
            (Flavor::General, Some(body)) => body,
            _ => wrapper.body,
        };
        let free_body = body(&free_call);
        let method_body = body(&method_call);
        // A `Result` is `#[must_use]` already.
        let must_use = if output.to_string().starts_with("Result") {
            quote!()
        } else {
            quote!(#[must_use])
        };
        free.push(quote! {
            #doc
            #must_use
            pub fn #name<T: Real>(p: &Params<T>, #inputs) -> #output {
                #free_body
            }
        });
        let method_doc = doc_attributes(&format!(
            "[`{}`] with the parameter-only values precomputed.",
            wrapper.name
        ));
        methods.push(quote! {
            #method_doc
            #must_use
            pub fn #name(&self, #inputs) -> #output {
                #method_body
            }
        });
        let names = argument_names(inputs)?;
        trait_methods.push(quote! {
            fn #name(&self, #inputs) -> #output {
                Model::#name(self, #(#names),*)
            }
        });
    }
    let trait_extras = match flavor {
        Flavor::Paper => quote! {
            fn upright_pitch(&self) -> T { T::zero() }
            fn general_params(&self) -> crate::general::Params<T> { crate::general::Params::from(self.params) }
        },
        Flavor::General => quote! {
            fn upright_pitch(&self) -> T { crate::general::upright_pitch(&self.params) }
            fn general_params(&self) -> crate::general::Params<T> { self.params }
        },
    };
    if let Some(problem) = problem.into_inner() {
        return Err(problem);
    }
    let kernel_names = called.into_inner();
    let mut lengths = Vec::new();
    for kernel in &kernel_names {
        let length = precomputed.get(kernel).ok_or_else(|| {
            format!(
                "a wrapper calls kernel `{}`, which this model does not emit",
                kernel.name()
            )
        })?;
        lengths.push(*length);
    }
    let fields: Vec<TokenStream> = kernel_names
        .iter()
        .zip(&lengths)
        .map(|(kernel, length)| {
            let field = ident(kernel.name());
            let length = Literal::usize_unsuffixed(*length);
            quote!(#field: [T; #length],)
        })
        .collect();
    let initializers: Vec<TokenStream> = kernel_names
        .iter()
        .map(|kernel| {
            let field = ident(kernel.name());
            let precompute = ident(&format!("{}_precompute", kernel.name()));
            quote!(#field: kernels::#precompute(p),)
        })
        .collect();
    let casts: Vec<TokenStream> = kernel_names
        .iter()
        .map(|kernel| {
            let field = ident(kernel.name());
            quote!(#field: self.#field.map(convert),)
        })
        .collect();
    Ok(quote! {
        #(#free)*

        /// The model with every parameter-only subexpression of every kernel
        /// computed once, by [`Model::new`]: the same functions as the free
        /// functions of this module, as methods, with less work per call.
        ///
        /// `Model<f32>` computes in single precision. Built by
        /// `Model::<f32>::new` its parameter-only values are computed in f32;
        /// built by `Model::new(&p)?.cast::<f32>()` they are computed in f64
        /// (once, at start-up) and each rounded once to f32, which keeps a
        /// coefficient that cancels (such as I_zz − I_xx) to half an ulp.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Model<T: Real = f64> {
            params: Params<T>,
            #(#fields)*
        }

        impl<T: Real> Model<T> {
            /// Validates the parameters and precomputes every kernel's
            /// parameter-only values, in `T`.
            pub fn new(p: &Params<T>) -> Result<Model<T>, ParamError> {
                p.validate()?;
                Ok(Model { params: *p, #(#initializers)* })
            }

            /// The parameters the model was built from.
            #[must_use]
            pub fn params(&self) -> &Params<T> {
                &self.params
            }

            /// The model in another precision: the parameters and every
            /// precomputed value each rounded once (to nearest into f32),
            /// not recomputed.
            #[must_use]
            pub fn cast<U: Real>(&self) -> Model<U> {
                Model { params: self.params.cast(), #(#casts)* }
            }

            #(#methods)*
        }

        impl<T: Real> crate::Dynamics<T> for Model<T> {
            #trait_extras
            #(#trait_methods)*
        }
    })
}

/// The names of a wrapper's arguments, from its `inputs` (`x: &State, …`).
fn argument_names(inputs: &TokenStream) -> Result<Vec<Ident>, String> {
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

/// `generated/src/gen/dynamics.rs`: the `Dynamics` trait that both models'
/// `Model` implement, one method per wrapper, and `AnyModel`, either model
/// chosen at run time.
pub fn dynamics_rs() -> Result<TokenStream, String> {
    let mut declarations = Vec::new();
    let mut dispatch = Vec::new();
    for wrapper in wrappers() {
        let name = ident(wrapper.name);
        let doc = doc_attributes(wrapper.doc);
        let inputs = &wrapper.inputs;
        let output = &wrapper.output;
        let names = argument_names(inputs)?;
        declarations.push(quote! {
            #doc
            fn #name(&self, #inputs) -> #output;
        });
        dispatch.push(quote! {
            fn #name(&self, #inputs) -> #output {
                match self {
                    AnyModel::Paper(model) => model.#name(#(#names),*),
                    AnyModel::General(model) => model.#name(#(#names),*),
                }
            }
        });
    }
    Ok(quote! {
        //! The functions both models share, as one trait, so that a controller
        //! or an estimator is written once for either; emitted from the same
        //! list as the models' functions.
        #![cfg_attr(rustfmt, rustfmt_skip)]

        use nalgebra::{SMatrix, SVector};

        use crate::motor::{Motor, Voltages};
        use crate::sensors::{ImuMount, ImuReading};
        use crate::{LinearizeError, Real, State, Torques};

        /// A model of the robot's dynamics with its parameter-only values
        /// precomputed: [`crate::Model`] (the paper's) or
        /// [`crate::general::Model`] (the superset: c_x, I_xz, geared rotors).
        /// Every method is the model's own, documented at its free function.
        pub trait Dynamics<T: Real = f64> {
            /// The pitch at which the robot balances at rest (0 in the paper
            /// model; tan α = −c_x/c_z in the general one).
            fn upright_pitch(&self) -> T;
            /// The parameters as the general model's (the paper model's with
            /// c_x = I_xz = J_r = 0, N = 1).
            fn general_params(&self) -> crate::general::Params<T>;
            #(#declarations)*
        }

        /// Either model, chosen at run time (a robot file names its model);
        /// each call goes to that model's own function, so a paper-model run
        /// computes exactly what [`crate::Model`] computes. Both variants hold
        /// their precomputed values inline (about 1 kB each): the crate never
        /// allocates, so neither is boxed.
        #[allow(clippy::large_enum_variant)]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum AnyModel<T: Real = f64> {
            /// The paper's model.
            Paper(crate::Model<T>),
            /// The general model.
            General(crate::general::Model<T>),
        }

        impl<T: Real> AnyModel<T> {
            /// The model in another precision (see [`crate::Model::cast`]).
            #[must_use]
            pub fn cast<U: Real>(&self) -> AnyModel<U> {
                match self {
                    AnyModel::Paper(model) => AnyModel::Paper(model.cast()),
                    AnyModel::General(model) => AnyModel::General(model.cast()),
                }
            }
        }

        impl<T: Real> Dynamics<T> for AnyModel<T> {
            fn upright_pitch(&self) -> T {
                match self {
                    AnyModel::Paper(model) => model.upright_pitch(),
                    AnyModel::General(model) => model.upright_pitch(),
                }
            }
            fn general_params(&self) -> crate::general::Params<T> {
                match self {
                    AnyModel::Paper(model) => model.general_params(),
                    AnyModel::General(model) => model.general_params(),
                }
            }
            #(#dispatch)*
        }
    })
}

/// `generated/src/gen/mod.rs`: the emitted modules.
pub fn gen_mod_rs() -> TokenStream {
    quote! {
        //! Everything `cargo xtask regenerate` emits from the derivation: the
        //! kernels, the parameter types and the public functions of both models.
        //! The crate root re-exports them beside the hand-written runtime.
        #![cfg_attr(rustfmt, rustfmt_skip)]

        pub mod dynamics;
        pub mod general;
        pub mod kernels;
        pub mod paper;
    }
}

/// The index constants of the state and of the inputs, from the derivation's
/// order.
fn index_modules() -> Result<TokenStream, String> {
    let state: Vec<TokenStream> = state_indices()?
        .iter()
        .enumerate()
        .map(|(index, (constant, doc))| {
            let constant = ident(constant);
            let doc = doc_attributes(doc);
            let index = Literal::usize_unsuffixed(index);
            quote!(#doc pub const #constant: usize = #index;)
        })
        .collect();
    let inputs: Vec<TokenStream> = INPUT_INDICES
        .iter()
        .enumerate()
        .map(|(index, (_, constant, doc))| {
            let constant = ident(constant);
            let doc = doc_attributes(doc);
            let index = Literal::usize_unsuffixed(index);
            quote!(#doc pub const #constant: usize = #index;)
        })
        .collect();
    let state_names = wip_derive::variables::STATE.map(|s| s.name());
    Ok(quote! {
        /// The names of the state's entries, in order.
        pub const STATE_NAMES: [&str; 7] = [#(#state_names),*];

        /// The index of each entry of the state x = [x_o, y_o, θ, α, α̇, v, θ̇] of
        /// (12), in the derivation's order: `x[state::PITCH]` is α.
        pub mod state {
            #(#state)*
        }

        /// The index of each motor torque of u = [τ_r, τ_l]: `u[input::LEFT]` is τ_l.
        pub mod input {
            #(#inputs)*
        }
    })
}

/// `generated/src/gen/paper.rs`: the paper model's parameters, index names,
/// free functions and `Model`.
pub fn paper_rs(
    parameters: &[&Parameter],
    precomputed: &BTreeMap<Kernel, usize>,
) -> Result<TokenStream, String> {
    let params = params_type(parameters, Flavor::Paper);
    let functions = functions_and_model(Flavor::Paper, precomputed)?;
    let indices = index_modules()?;
    Ok(quote! {
        //! The paper model (c_x = 0, I_xz = 0): its parameters, the names of the
        //! state's and inputs' entries, the free functions and [`Model`]. The crate
        //! root re-exports all of it.
        #![cfg_attr(rustfmt, rustfmt_skip)]

        use nalgebra::{SMatrix, SVector};

        use super::kernels;
        use crate::runtime::{assemble_jacobians, check_equilibrium, check_finite, cos, rate, reduced, reduced_accelerations, sin_cos};
        use crate::motor::{Motor, Voltages};
        use crate::sensors::{assemble_imu_jacobians, ImuMount, ImuReading};
        use crate::real::convert;
        use crate::{LinearizeError, ParamError, Real, State, Torques};

        #params

        #indices

        #functions
    })
}

/// `generated/src/gen/general/mod.rs`.
pub fn general_rs(
    parameters: &[&Parameter],
    precomputed: &BTreeMap<Kernel, usize>,
) -> Result<TokenStream, String> {
    let params = params_type(parameters, Flavor::General);
    let functions = functions_and_model(Flavor::General, precomputed)?;
    let paper_fields: Vec<TokenStream> = parameters
        .iter()
        .filter(|p| !p.general_only)
        .map(|p| {
            let field = ident(p.field);
            quote!(#field: p.#field,)
        })
        .collect();
    // The paper model is the general one with these at the values it implies
    // (c_x = I_xz = J_r = 0, N = 1), which the description holds as Table I's.
    let implied_fields: Vec<TokenStream> = parameters
        .iter()
        .filter(|p| p.general_only)
        .map(|p| {
            let field = ident(p.field);
            let value = Literal::f64_unsuffixed(p.table_i);
            quote!(#field: T::constant(#value),)
        })
        .collect();
    Ok(quote! {
        //! The general model's parameters, free functions and `Model`, emitted;
        //! `wip_dynamics::general` re-exports them beside the hand-written parts.
        #![cfg_attr(rustfmt, rustfmt_skip)]

        #[rustfmt::skip]
        pub mod kernels;

        use nalgebra::{SMatrix, SVector};

        use crate::runtime::{assemble_jacobians, check_equilibrium, check_finite, rate, reduced, reduced_accelerations, sin_cos, solve};
        use crate::motor::{Motor, Voltages};
        use crate::sensors::{assemble_imu_jacobians, ImuMount, ImuReading};
        use crate::real::convert;
        use crate::{input, state, LinearizeError, ParamError, Real, State, Torques};

        #params

        impl<T: Real> From<crate::Params<T>> for Params<T> {
            /// The paper model's parameters with c_x = I_xz = 0 and a direct
            /// drive without rotor (J_r = 0, N = 1).
            fn from(p: crate::Params<T>) -> Params<T> {
                Params { #(#paper_fields)* #(#implied_fields)* }
            }
        }

        impl<T: Real> Params<T> {
            /// The paper model's part: every field but c_x, I_xz, J_r and N.
            #[must_use]
            pub fn paper(&self) -> crate::Params<T> {
                let p = self;
                crate::Params { #(#paper_fields)* }
            }
        }

        #functions
    })
}
