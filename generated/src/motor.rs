//! The motors' constants and their supply limit, for a robot whose wheels are
//! driven by DC motors commanded in volts. The maps between voltages and
//! torques at the wheels are emitted beside the dynamics
//! (`torques_from_voltages`, `voltages_from_torques`, for both models; the
//! paper model drives its wheels directly, N = 1). Written by hand.

use nalgebra::SVector;

use crate::real::{convert, Real};

/// The motors' terminal voltages `[V_r, V_l]`, V.
pub type Voltages<T = f64> = SVector<T, 2>;

/// One motor's constants; both wheels have the same motor. SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motor<T = f64> {
    /// R_m: the winding's resistance, Ω.
    pub resistance: T,
    /// k_t: the torque constant at the rotor, N m/A.
    pub torque_constant: T,
    /// k_e: the back-EMF constant at the rotor, V s/rad (equal to k_t in SI
    /// units for an ideal motor; datasheets list both).
    pub back_emf_constant: T,
    /// The supply voltage: the driver commands V in [−supply, supply], V.
    pub supply_voltage: T,
}

/// A motor constant out of its range.
pub type MotorError = crate::InvalidValue;

/// The largest accepted supply voltage, V (a 48 V e-scooter battery is
/// about the largest a balancing robot carries).
pub const MAX_SUPPLY_VOLTAGE: f64 = 1000.0;

impl Motor {
    /// A motor whose constants are each finite and > 0, the supply at most
    /// [`MAX_SUPPLY_VOLTAGE`]; the error names the first one that is not.
    pub fn new(
        resistance: f64,
        torque_constant: f64,
        back_emf_constant: f64,
        supply_voltage: f64,
    ) -> Result<Motor, MotorError> {
        let motor = Motor {
            resistance,
            torque_constant,
            back_emf_constant,
            supply_voltage,
        };
        motor.validate()?;
        Ok(motor)
    }

    /// Checks each field's range.
    pub fn validate(&self) -> Result<(), MotorError> {
        for (name, value) in [
            ("resistance", self.resistance),
            ("torque_constant", self.torque_constant),
            ("back_emf_constant", self.back_emf_constant),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(MotorError {
                    name,
                    value,
                    accepted: "finite and > 0",
                });
            }
        }
        if !(self.supply_voltage.is_finite()
            && self.supply_voltage > 0.0
            && self.supply_voltage <= MAX_SUPPLY_VOLTAGE)
        {
            return Err(MotorError {
                name: "supply_voltage",
                value: self.supply_voltage,
                accepted: "finite, > 0 and <= 1000 V",
            });
        }
        Ok(())
    }

    /// The torque at the wheel at stall (zero axle rate) and full supply,
    /// N k_t V_s / R_m, N m, for a gear ratio N.
    #[must_use]
    pub fn stall_torque(&self, gear_ratio: f64) -> f64 {
        (gear_ratio * self.torque_constant * self.supply_voltage / self.resistance).abs()
    }

    /// The back-EMF's viscous damping at the wheel, N² k_t k_e / R_m,
    /// N m s/rad, for a gear ratio N (`motors.back_emf_damping` in the audit).
    #[must_use]
    pub fn back_emf_damping(&self, gear_ratio: f64) -> f64 {
        gear_ratio * gear_ratio * self.torque_constant * self.back_emf_constant / self.resistance
    }
}

impl<T: Real> Motor<T> {
    /// The constants in another precision (rounded to nearest into f32).
    #[must_use]
    pub fn cast<U: Real>(&self) -> Motor<U> {
        Motor {
            resistance: convert(self.resistance),
            torque_constant: convert(self.torque_constant),
            back_emf_constant: convert(self.back_emf_constant),
            supply_voltage: convert(self.supply_voltage),
        }
    }

    /// The voltages limited to the supply, each to [−supply, supply]; a NaN
    /// voltage becomes 0 (the driver's safe output).
    #[must_use]
    pub fn limit(&self, voltages: &Voltages<T>) -> Voltages<T> {
        voltages.map(|v| {
            if v.to_f64().is_nan() {
                T::zero()
            } else {
                v.clamp(-self.supply_voltage, self.supply_voltage)
            }
        })
    }
}
