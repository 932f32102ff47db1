//! The sensors' measurement model (`wip_derive::sensors`), not a claim of the
//! paper: what the IMU on the body and the wheel encoders read, proven exactly.
//! The emitted `imu`, `imu_jacobians` and the estimators rely on these.

use wip_derive::sensors::{derive_sensors, with_dynamics, SensorModel};
use wip_derive::variables::{
    ALPHA_DDOT, ALPHA_DOT, COS_ALPHA, D_X, D_Z, G, INPUTS, SIN_ALPHA, TAU_L, TAU_R, THETA_DDOT,
    THETA_DOT, V, V_DOT,
};
use wip_derive::{AlgebraError, DerivedModel, Expr, Matrix, Var};

use crate::check::{difference_text, run_table, show_vector, Check, Claim, Method};

/// The equation column of these checks: they belong to the sensor model.
const EQUATION: &str = "sensors";

/// The sensor model's identities, one function per property, in the order of
/// `verification.json`.
const EQUATIONS: [Equations; 6] = [
    gyro_reads_the_body_rate,
    accelerometer_obeys_the_transport_theorem,
    at_rest_it_reads_gravity,
    upright_at_rest_it_reads_g,
    acceleration_reads_as_false_tilt,
    encoders_read_the_axle_rates,
];

type Equations = fn(&Context) -> Result<Vec<Check>, AlgebraError>;

struct Context<'a> {
    model: &'a DerivedModel,
    sensors: SensorModel,
}

fn var(v: Var) -> Expr {
    Expr::var(v)
}

fn entries(m: &Matrix) -> Vec<Expr> {
    m.entries().to_vec()
}

/// The entry-by-entry difference of two columns, as a check's text, and whether
/// every entry is exactly zero.
fn column_difference(a: &[Expr], b: &[Expr]) -> (String, bool) {
    let differences: Vec<Expr> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let holds = differences.iter().all(Expr::is_zero);
    let text = if holds {
        difference_text(&Expr::zero())
    } else {
        format!("difference: {}", show_vector(&differences))
    };
    (text, holds)
}

fn substitute_all(
    column: &[Expr],
    replacements: &[(Var, &Expr)],
) -> Result<Vec<Expr>, AlgebraError> {
    column.iter().map(|e| e.substitute(replacements)).collect()
}

fn cross(a: &[Expr; 3], b: &[Expr; 3]) -> [Expr; 3] {
    [
        &(&a[1] * &b[2]) - &(&a[2] * &b[1]),
        &(&a[2] * &b[0]) - &(&a[0] * &b[2]),
        &(&a[0] * &b[1]) - &(&a[1] * &b[0]),
    ]
}

/// The gyro reads (−θ̇ sin α, α̇, θ̇ cos α).
fn gyro_reads_the_body_rate(c: &Context) -> Result<Vec<Check>, AlgebraError> {
    let expected = [
        -&(&var(THETA_DOT) * &var(SIN_ALPHA)),
        var(ALPHA_DOT),
        &var(THETA_DOT) * &var(COS_ALPHA),
    ];
    let (derived, holds) = column_difference(&entries(&c.sensors.angular_velocity), &expected);
    Ok(vec![Claim {
        id: "sensors.gyro",
        equation: EQUATION,
        claim: "the gyro on the body reads the body's angular velocity in B, the vector of R^T R' for R = R_z(theta) R_y(alpha)",
        printed: "omega_B = (-theta' sin(alpha), alpha', theta' cos(alpha))",
    }
    .statement(derived, holds, Method::Exact)
    .required()])
}

/// The double time derivative of P = O + R d equals the rigid-body formula
/// a_P = a_O + ω̇ × d + ω × (ω × d), with a_O = (v̇, v θ̇, 0) in the vehicle frame.
fn accelerometer_obeys_the_transport_theorem(c: &Context) -> Result<Vec<Check>, AlgebraError> {
    let (s, co) = (var(SIN_ALPHA), var(COS_ALPHA));
    let (alpha_dot, theta_dot) = (var(ALPHA_DOT), var(THETA_DOT));
    let (alpha_ddot, theta_ddot) = (var(ALPHA_DDOT), var(THETA_DDOT));
    let omega = [-&(&theta_dot * &s), alpha_dot.clone(), &theta_dot * &co];
    // The rate of each body-frame component of ω (ω × ω = 0, so it is the
    // angular acceleration in B).
    let omega_rate = [
        -&(&(&theta_ddot * &s) + &(&(&theta_dot * &alpha_dot) * &co)),
        alpha_ddot,
        &(&theta_ddot * &co) - &(&(&theta_dot * &alpha_dot) * &s),
    ];
    let d = [var(D_X), Expr::zero(), var(D_Z)];
    let tangential = cross(&omega_rate, &d);
    let centripetal = cross(&omega, &cross(&omega, &d));
    // a_O − g⃗ in the vehicle frame, (v̇, v θ̇, g), turned into B by R_y(α)ᵀ.
    let (forward, lateral, vertical) = (var(V_DOT), &var(V) * &theta_dot, var(G));
    let origin = [
        &(&co * &forward) - &(&s * &vertical),
        lateral,
        &(&s * &forward) + &(&co * &vertical),
    ];
    let expected: Vec<Expr> = (0..3)
        .map(|i| &(&origin[i] + &tangential[i]) + &centripetal[i])
        .collect();
    let (derived, holds) = column_difference(&entries(&c.sensors.specific_force), &expected);
    Ok(vec![Claim {
        id: "sensors.accelerometer",
        equation: EQUATION,
        claim: "the accelerometer's specific force R^T (P'' - g_vec), P = O + R (d_x, 0, d_z) differentiated twice through q and restricted to q' = S nu, q'' = S nu' + S' nu, equals the rigid-body formula in B",
        printed: "f_B = R_y^T (v', v theta', g) + omega_B' x d + omega_B x (omega_B x d)",
    }
    .statement(derived, holds, Method::Exact)
    .required()])
}

/// At rest (α̇ = v = θ̇ = 0, ν̇ = 0) the accelerometer reads gravity alone,
/// (−g sin α, 0, g cos α), at any mount.
fn at_rest_it_reads_gravity(c: &Context) -> Result<Vec<Check>, AlgebraError> {
    let zero = Expr::zero();
    let rest: Vec<(Var, &Expr)> = [ALPHA_DOT, V, THETA_DOT, ALPHA_DDOT, V_DOT, THETA_DDOT]
        .into_iter()
        .map(|v| (v, &zero))
        .collect();
    let at_rest = substitute_all(&entries(&c.sensors.specific_force), &rest)?;
    let expected = [
        -&(&var(G) * &var(SIN_ALPHA)),
        Expr::zero(),
        &var(G) * &var(COS_ALPHA),
    ];
    let (derived, holds) = column_difference(&at_rest, &expected);
    Ok(vec![Claim {
        id: "sensors.rest",
        equation: EQUATION,
        claim: "with every rate and acceleration zero the accelerometer reads gravity in B at any mount (d_x, d_z): the tilt is atan2(-f_x, f_z)",
        printed: "f_B = (-g sin(alpha), 0, g cos(alpha))",
    }
    .statement(derived, holds, Method::Exact)])
}

/// The paper model upright at rest with zero torque: the IMU reads (0, 0, 0)
/// and (0, 0, g) at any mount, through the dynamics (ν̇ = f₂ + g u = 0 there).
fn upright_at_rest_it_reads_g(c: &Context) -> Result<Vec<Check>, AlgebraError> {
    let (zero, one) = (Expr::zero(), Expr::one());
    let mut reading = entries(&c.sensors.angular_velocity);
    for e in c.sensors.specific_force.entries() {
        reading.push(with_dynamics(c.model, e)?);
    }
    let upright: Vec<(Var, &Expr)> = [ALPHA_DOT, V, THETA_DOT, SIN_ALPHA, TAU_R, TAU_L]
        .into_iter()
        .map(|v| (v, &zero))
        .chain([(COS_ALPHA, &one)])
        .collect();
    let at_rest = substitute_all(&reading, &upright)?;
    let expected = [
        Expr::zero(),
        Expr::zero(),
        Expr::zero(),
        Expr::zero(),
        Expr::zero(),
        var(G),
    ];
    let (derived, holds) = column_difference(&at_rest, &expected);
    Ok(vec![Claim {
        id: "sensors.upright",
        equation: EQUATION,
        claim: "upright (alpha = 0) at rest with zero torque the IMU of the paper's model reads omega_B = 0 and f_B = (0, 0, g) at any mount: the dynamics give nu' = 0 there",
        printed: "h(x_eq, 0) = (0, 0, 0, 0, 0, g)",
    }
    .statement(derived, holds, Method::Exact)
    .required()])
}

/// At the axle, upright, not pitching or turning, the accelerometer reads
/// (v̇, 0, g): a forward acceleration reads as a tilt of −atan(v̇/g).
fn acceleration_reads_as_false_tilt(c: &Context) -> Result<Vec<Check>, AlgebraError> {
    let (zero, one) = (Expr::zero(), Expr::one());
    let axle: Vec<(Var, &Expr)> = [D_X, D_Z, SIN_ALPHA, ALPHA_DOT, THETA_DOT, ALPHA_DDOT]
        .into_iter()
        .map(|v| (v, &zero))
        .chain([(COS_ALPHA, &one)])
        .collect();
    let at_axle = substitute_all(&entries(&c.sensors.specific_force), &axle)?;
    let expected = [var(V_DOT), Expr::zero(), var(G)];
    let (derived, holds) = column_difference(&at_axle, &expected);
    Ok(vec![Claim {
        id: "sensors.false_tilt",
        equation: EQUATION,
        claim: "an accelerometer at the axle, upright and not pitching or turning, reads (v', 0, g): a forward acceleration v' reads as the tilt atan2(-v', g), -5.82 degrees at 1 m/s^2",
        printed: "f_B = (v', 0, g)",
    }
    .statement(derived, holds, Method::Exact)])
}

/// The encoders' rates are the emitted `axle_rates`, the coefficients of the
/// torques in the motors' power.
fn encoders_read_the_axle_rates(c: &Context) -> Result<Vec<Check>, AlgebraError> {
    let axle_rates: Vec<Expr> = INPUTS
        .iter()
        .map(|input| c.model.motor_power_of_state.partial(*input))
        .collect();
    let (derived, holds) = column_difference(&entries(&c.sensors.encoder_rates), &axle_rates);
    Ok(vec![Claim {
        id: "sensors.encoders",
        equation: EQUATION,
        claim: "the encoders' rates phi_r' - alpha', phi_l' - alpha' on the no-slip manifold are the emitted axle_rates, the torques' coefficients in the motors' power",
        printed: "(phi_r' - alpha', phi_l' - alpha') = d(E^T S nu . tau)/d tau",
    }
    .statement(derived, holds, Method::Exact)
    .required()])
}

/// Every exact identity of the sensor model (`sensors.*`) on a derived model.
pub fn checks(model: &DerivedModel) -> Result<Vec<Check>, String> {
    let sensors = derive_sensors(model).map_err(|e| format!("deriving the sensors: {e}"))?;
    run_table(&Context { model, sensors }, &EQUATIONS).map_err(|e| e.to_string())
}
