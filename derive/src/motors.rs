//! The motors' electrical model: a DC motor per wheel, commanded in volts,
//! driving its wheel through the gear of ratio N of the general model.
//!
//! Each motor's winding obeys V = R_m i + L di/dt + k_e ω_m, with ω_m the
//! rotor's rate relative to the body (the stator is fixed in the body), and
//! its rotor feels k_t i. The inductance is neglected: a small DC motor's
//! electrical time constant L/R_m is a fraction of a millisecond (0.1–1 ms),
//! shorter than a 200–1000 Hz loop's sample and far shorter than the
//! pendulum's (tens to hundreds of milliseconds), so the current follows the
//! voltage within a sample. With L = 0 the current is i = (V − k_e ω_m)/R_m.
//!
//! The rotor turns relative to the body at ω_m = N (φ̇ − α̇), the gear
//! multiplies the rotor's torque by N (an ideal gear does no work), so the
//! torque at the wheel, the model's input τ, is τ = N k_t (V − k_e N (φ̇ − α̇))/R_m:
//! the back-EMF is a viscous damping of k_t k_e N²/R_m at the axle. Its
//! inverse gives the voltage that delivers a torque at the current rates. The
//! relative rates are the model's own `axle_rates`, the coefficients of τ in
//! the motors' power.

use crate::algebra::Expr;
use crate::error::DeriveError;
use crate::matrix::Matrix;
use crate::model::{DerivedModel, Variant};
use crate::variables::{
    Var, BACK_EMF_CONSTANT, GEAR_RATIO, INPUTS, RESISTANCE, TORQUE_CONSTANT, VOLTAGE_L, VOLTAGE_R,
};

/// The motors' maps between voltages and torques at the wheels.
#[derive(Clone, Debug)]
pub struct MotorModel {
    /// The wheels' rates relative to the body, (φ̇_r − α̇, φ̇_l − α̇), 2×1.
    pub axle_rates: Matrix,
    /// The windings' currents from the voltages, 2×1 (A).
    pub currents: Matrix,
    /// The torques at the wheels (τ_r, τ_l) from the voltages, 2×1 (N m).
    pub torques_from_voltages: Matrix,
    /// The voltages (V_r, V_l) that deliver the torques τ at the wheels, 2×1 (V).
    pub voltages_from_torques: Matrix,
}

fn var(variable: Var) -> Expr {
    Expr::var(variable)
}

/// Derives the motors' maps for a model: the paper model drives its wheels
/// directly (N = 1), the general model through its gear ratio.
pub fn derive_motors(model: &DerivedModel) -> Result<MotorModel, DeriveError> {
    let gear_ratio = match model.variant {
        Variant::Paper => Expr::one(),
        Variant::General => var(GEAR_RATIO),
    };
    let axle_rates: Vec<Expr> = INPUTS
        .iter()
        .map(|input| model.motor_power_of_state.partial(*input))
        .collect();
    let resistance = var(RESISTANCE);
    let mut currents = Vec::new();
    let mut torques = Vec::new();
    let mut voltages = Vec::new();
    for (rate, (voltage, torque)) in axle_rates
        .iter()
        .zip([(VOLTAGE_R, INPUTS[0]), (VOLTAGE_L, INPUTS[1])])
    {
        let rotor_rate = &gear_ratio * rate;
        let back_emf = &var(BACK_EMF_CONSTANT) * &rotor_rate;
        let current = (&var(voltage) - &back_emf).checked_div(&resistance)?;
        torques.push(&(&gear_ratio * &var(TORQUE_CONSTANT)) * &current);
        currents.push(current);
        // V = R_m i + k_e ω_m with i = τ / (N k_t).
        let needed_current = var(torque).checked_div(&(&gear_ratio * &var(TORQUE_CONSTANT)))?;
        voltages.push(&(&resistance * &needed_current) + &back_emf);
    }
    Ok(MotorModel {
        axle_rates: Matrix::column(axle_rates),
        currents: Matrix::column(currents),
        torques_from_voltages: Matrix::column(torques),
        voltages_from_torques: Matrix::column(voltages),
    })
}
