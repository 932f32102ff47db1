//! The motor map a careful firmware applies between its controller and its
//! motor driver: the two compensations of what a hobby robot's driver and
//! battery do to a command.
//!
//! - **Dead zone.** A motor driver and the motor's static friction leave
//!   commands below a threshold d doing nothing (on one build 400 of 1023 PWM
//!   counts); above it the driver's output rises from zero to full scale U.
//!   [`DeadZone::apply`] is that map, u ↦ sign(u) max(|u| − d, 0) U/(U − d),
//!   and [`DeadZone::invert`] the firmware's rescaling that undoes it,
//!   u ↦ sign(u) (d + |u| (U − d)/U), the map hobby firmwares apply to their
//!   PWM output. The threshold is in the driver's unit: a fraction of the
//!   duty for a voltage drive (U = 1), N m for a torque drive (U its limit, or
//!   no rescaling without one).
//! - **Supply voltage.** A PWM driver delivers the duty times the battery's
//!   voltage, which sags under current and as the battery drains (about 20 %
//!   from full to flat). A firmware that divides its voltage command by the
//!   nominal supply changes its loop gain by as much; dividing by the
//!   measured supply (an ADC on the battery, as multirotor firmwares do:
//!   V_ref / V_bat) keeps the delivered voltage the commanded one.
//!
//! Generic over [`Real`]; no allocation.

use wip_dynamics::{InvalidValue, Real, Torques};

/// A dead zone of threshold d in a driver whose full scale is U: the driver
/// delivers nothing below d and rescales the rest to reach U at U.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeadZone<T = f64> {
    /// d, in the driver's unit, in [0, U).
    pub threshold: T,
    /// U, in the same unit, > d; infinite for a driver without a limit
    /// (then the output above d is not rescaled: u − d).
    pub full_scale: T,
}

impl<T: Real> DeadZone<T> {
    /// The dead zone, if d is finite and in [0, U) and U > 0; the error names
    /// the threshold.
    pub fn new(threshold: T, full_scale: T) -> Result<DeadZone<T>, InvalidValue> {
        let (d, u) = (threshold.to_f64(), full_scale.to_f64());
        if !(d.is_finite() && d >= 0.0 && d < u) {
            return Err(InvalidValue {
                name: "dead_zone",
                value: d,
                accepted: "finite, >= 0 and below the driver's full scale",
            });
        }
        Ok(DeadZone {
            threshold,
            full_scale,
        })
    }

    /// U/(U − d), the slope above the threshold (1 without a full scale).
    fn slope(&self) -> T {
        if self.full_scale.to_f64().is_finite() {
            self.full_scale / (self.full_scale - self.threshold)
        } else {
            T::one()
        }
    }

    /// What the driver delivers for the command `command`:
    /// sign(u) max(|u| − d, 0) U/(U − d).
    #[must_use]
    pub fn apply(&self, command: T) -> T {
        let magnitude = command.abs() - self.threshold;
        if magnitude <= T::zero() {
            T::zero()
        } else {
            command.signum() * magnitude * self.slope()
        }
    }

    /// The command that makes the driver deliver `wanted`: sign(u) (d + |u|
    /// (U − d)/U), and 0 for 0. [`DeadZone::apply`] of it is `wanted` for every
    /// |wanted| ≤ U (to rounding).
    #[must_use]
    pub fn invert(&self, wanted: T) -> T {
        if wanted == T::zero() {
            T::zero()
        } else {
            wanted.signum() * (self.threshold + wanted.abs() / self.slope())
        }
    }
}

/// A measured supply voltage out of its range.
pub type SupplyError = InvalidValue;

/// The firmware's map from the voltages its controller wants at the motors
/// to the PWM duties it writes, with its compensations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorMap<T = f64> {
    /// The supply the duties are computed against without supply
    /// compensation (the battery's nominal voltage), V, > 0.
    pub nominal_supply: T,
    /// Whether the duties are computed against the measured supply.
    pub compensate_supply: bool,
    /// The driver's dead zone in duty (U = 1), when the firmware undoes it.
    pub dead_zone: Option<DeadZone<T>>,
}

impl<T: Real> MotorMap<T> {
    /// The duties, each in [−1, 1], that deliver `voltages` (V) from a supply
    /// measured at `measured_supply` V: v / V_ref clamped to ±1, V_ref the
    /// measured supply if it is compensated and the nominal one otherwise,
    /// then the dead zone undone. The error names a measured supply that is
    /// not finite and > 0 when it is used.
    pub fn duties(&self, voltages: &Torques<T>, measured_supply: T) -> Result<[T; 2], SupplyError> {
        let reference = if self.compensate_supply {
            let value = measured_supply.to_f64();
            if !(value.is_finite() && value > 0.0) {
                return Err(InvalidValue {
                    name: "measured_supply",
                    value,
                    accepted: "finite and > 0 V",
                });
            }
            measured_supply
        } else {
            self.nominal_supply
        };
        let one = T::one();
        let mut duties = [T::zero(); 2];
        for (duty, voltage) in duties.iter_mut().zip(voltages.iter()) {
            let wanted = (*voltage / reference).clamp(-one, one);
            *duty = match &self.dead_zone {
                Some(zone) => zone.invert(wanted).clamp(-one, one),
                None => wanted,
            };
        }
        Ok(duties)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inverse_of_the_dead_zone_delivers_every_command_through_it() {
        for (threshold, full_scale) in [(0.4, 1.0), (0.05, 1.0), (0.3, f64::INFINITY), (0.0, 2.0)] {
            let zone = DeadZone::<f64>::new(threshold, full_scale).unwrap();
            let limit = if full_scale.is_finite() {
                full_scale
            } else {
                5.0
            };
            for k in -100..=100 {
                let wanted = limit * f64::from(k) / 100.0;
                let delivered = zone.apply(zone.invert(wanted));
                assert!(
                    (delivered - wanted).abs() <= 4.0 * f64::EPSILON * limit,
                    "d = {threshold}, U = {full_scale}: {wanted} delivered as {delivered}"
                );
            }
            // Below the threshold nothing is delivered; full scale still is.
            assert_eq!(zone.apply(0.999 * threshold), 0.0);
            if full_scale.is_finite() {
                assert!((zone.apply(full_scale) - full_scale).abs() < 1e-12);
            }
        }
        assert!(DeadZone::<f64>::new(1.0, 1.0).is_err());
        assert!(DeadZone::<f64>::new(-0.1, 1.0).is_err());
        assert!(DeadZone::<f64>::new(f64::NAN, 1.0).is_err());
    }

    #[test]
    fn supply_compensation_delivers_the_commanded_voltage_from_a_sagging_battery() {
        let map = MotorMap::<f64> {
            nominal_supply: 8.4,
            compensate_supply: true,
            dead_zone: None,
        };
        let wanted = Torques::new(3.0_f64, -2.0);
        for battery in [8.4, 7.4, 6.6] {
            let duties = map.duties(&wanted, battery).unwrap();
            assert!((duties[0] * battery - 3.0).abs() < 1e-12);
            assert!((duties[1] * battery + 2.0).abs() < 1e-12);
        }
        // Without it the delivered voltage falls with the battery.
        let plain = MotorMap {
            compensate_supply: false,
            ..map
        };
        let duties = plain.duties(&wanted, 6.6).unwrap();
        assert!((duties[0] * 6.6 - 3.0 * 6.6 / 8.4).abs() < 1e-12);
        assert!(map.duties(&wanted, 0.0).is_err());
        assert!(map.duties(&wanted, f64::NAN).is_err());
    }

    #[test]
    fn the_motor_map_runs_in_single_precision() {
        let map = MotorMap::<f32> {
            nominal_supply: 7.4,
            compensate_supply: true,
            dead_zone: Some(DeadZone::new(0.2_f32, 1.0).unwrap()),
        };
        let duties = map.duties(&Torques::new(1.0_f32, 0.0), 7.0).unwrap();
        let zone = map.dead_zone.unwrap();
        assert!((zone.apply(duties[0]) * 7.0 - 1.0).abs() < 1e-5);
        assert_eq!(duties[1], 0.0);
    }
}
