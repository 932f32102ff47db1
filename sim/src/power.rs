//! The robot's power path as a builder's robot has it: the motor driver's
//! dead zone and the battery that sags, and what the firmware does about
//! them ([`Compensation`], with `wip_control::motor_map`).
//!
//! - **Dead zone** ([`DeadZoneSetting`]): the driver delivers nothing below a
//!   threshold and rescales the rest to full scale (`wip_control::motor_map::
//!   DeadZone`). Typical: 5–40 % of the duty on hobby H-bridges and gearmotors
//!   (one build: 400 of 1023 PWM counts, 39 %).
//! - **Battery** ([`Battery`]): an open-circuit voltage falling linearly from
//!   full to empty with the charge drawn, and an internal resistance, so that
//!   the supply sags under the motors' current and over the run. The driver
//!   draws I_bat = Σ δ_j i_j from it (an ideal PWM bridge conserves power:
//!   V_bat I_bat = Σ δ_j V_bat i_j, with δ_j the duty the driver delivers
//!   and i_j the winding's current); a braking motor's negative current
//!   charges it. The terminal voltage is taken once per sample, at the
//!   sample's currents, and held over the sample with the duties; the charge
//!   is integrated with the plant. Typical: a 2S lithium pack, 8.4 V full and
//!   about 6.6 V at its cut-off (a 21 % change of loop gain), 0.1–0.3 Ω.
//!
//! Neither exists for the paper's robot; each is off by default.

use wip_control::motor_map::DeadZone;
use wip_dynamics::InvalidValue;

use crate::plant::Drive;

/// The motor driver's dead zone, as a `[imperfections.dead_zone]` table
/// gives it: in one of the driver's units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum DeadZoneSetting {
    /// No dead zone.
    #[default]
    Off,
    /// A fraction of the driver's full scale: of the duty for a voltage
    /// drive, of `motor_torque_limit` for a torque drive; in [0, 0.6].
    Fraction(f64),
    /// Volts of the nominal supply, for a voltage drive: in [0, 0.6 supply].
    Volts(f64),
    /// N m at the wheel, for a torque drive, in [0, 0.6 motor_torque_limit]
    /// (any finite value without a limit).
    Torque(f64),
}

/// The largest dead zone accepted, as a fraction of the driver's full scale
/// (the 39 % of the worst build quoted, with a margin).
pub const MAX_DEAD_ZONE_FRACTION: f64 = 0.6;

impl DeadZoneSetting {
    /// The dead zone in the driver's unit (duty for a voltage drive, N m for
    /// a torque drive), or `None` when off; the error names the key that
    /// does not apply to the drive or is out of its range.
    pub fn resolve(
        &self,
        drive: &Drive,
        motor_torque_limit: f64,
    ) -> Result<Option<DeadZone>, InvalidValue> {
        let fraction = |name: &'static str, value: f64| {
            if value.is_finite() && (0.0..=MAX_DEAD_ZONE_FRACTION).contains(&value) {
                Ok(value)
            } else {
                Err(InvalidValue {
                    name,
                    value,
                    accepted: "in [0, 0.6] of the driver's full scale",
                })
            }
        };
        let zone = match (*self, drive) {
            (DeadZoneSetting::Off, _) => return Ok(None),
            (DeadZoneSetting::Fraction(f), Drive::Voltage(_)) => {
                DeadZone::new(fraction("fraction", f)?, 1.0)
            }
            (DeadZoneSetting::Fraction(f), Drive::Torque) => {
                if !motor_torque_limit.is_finite() {
                    return Err(InvalidValue {
                        name: "fraction",
                        value: f,
                        accepted: "only with a finite motor_torque_limit (a torque drive's full scale); give `torque` in N m instead",
                    });
                }
                DeadZone::new(
                    fraction("fraction", f)? * motor_torque_limit,
                    motor_torque_limit,
                )
            }
            (DeadZoneSetting::Volts(v), Drive::Voltage(motor)) => DeadZone::new(
                fraction("volts", v / motor.supply_voltage).map_err(|e| InvalidValue {
                    value: v,
                    accepted: "in [0, 0.6 supply_voltage] V",
                    ..e
                })?,
                1.0,
            ),
            (DeadZoneSetting::Torque(t), Drive::Torque) => {
                let ok = t.is_finite()
                    && t >= 0.0
                    && (!motor_torque_limit.is_finite()
                        || t <= MAX_DEAD_ZONE_FRACTION * motor_torque_limit);
                if !ok {
                    return Err(InvalidValue {
                        name: "torque",
                        value: t,
                        accepted: "finite, >= 0 and at most 0.6 motor_torque_limit N m",
                    });
                }
                DeadZone::new(t, motor_torque_limit)
            }
            (DeadZoneSetting::Volts(v), Drive::Torque) => {
                return Err(InvalidValue {
                    name: "volts",
                    value: v,
                    accepted: "only with a voltage drive (a robot file's [motor]); a torque drive takes `torque` or `fraction`",
                })
            }
            (DeadZoneSetting::Torque(t), Drive::Voltage(_)) => {
                return Err(InvalidValue {
                    name: "torque",
                    value: t,
                    accepted: "only with a torque drive; a voltage drive takes `volts` or `fraction`",
                })
            }
        };
        zone.map(Some)
    }
}

/// The battery: its open-circuit voltage falls linearly with the charge
/// drawn from `full_voltage` to `empty_voltage` over `capacity`, behind an
/// internal resistance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Battery {
    /// The open-circuit voltage when full, V, in (0, 1000].
    pub full_voltage: f64,
    /// The open-circuit voltage when empty (the cut-off), V, in (0, full).
    pub empty_voltage: f64,
    /// The charge between full and empty, A h, in (0, 1000].
    pub capacity: f64,
    /// The internal resistance, Ω, in [0, 10].
    pub internal_resistance: f64,
    /// The state of charge at the start, in (0, 1] (1 = full).
    pub initial_charge: f64,
}

/// Coulombs per ampere hour.
pub const COULOMBS_PER_AMPERE_HOUR: f64 = 3600.0;

impl Battery {
    /// Checks each field's range; the error names the first one out of it.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        let checks: [(&'static str, f64, bool, &'static str); 5] = [
            (
                "full_voltage",
                self.full_voltage,
                self.full_voltage > 0.0 && self.full_voltage <= 1000.0,
                "in (0, 1000] V",
            ),
            (
                "empty_voltage",
                self.empty_voltage,
                self.empty_voltage > 0.0 && self.empty_voltage < self.full_voltage,
                "in (0, full_voltage) V",
            ),
            (
                "capacity",
                self.capacity,
                self.capacity > 0.0 && self.capacity <= 1000.0,
                "in (0, 1000] A h",
            ),
            (
                "internal_resistance",
                self.internal_resistance,
                self.internal_resistance >= 0.0 && self.internal_resistance <= 10.0,
                "in [0, 10] Ω",
            ),
            (
                "initial_charge",
                self.initial_charge,
                self.initial_charge > 0.0 && self.initial_charge <= 1.0,
                "in (0, 1] (the state of charge; 1 = full)",
            ),
        ];
        for (name, value, ok, accepted) in checks {
            if !ok {
                return Err(InvalidValue {
                    name,
                    value,
                    accepted,
                });
            }
        }
        Ok(())
    }

    /// The open-circuit voltage after `drawn` coulombs beyond the start, V:
    /// linear in the state of charge, held at `empty_voltage` once empty and
    /// at `full_voltage` if charged beyond full.
    #[must_use]
    pub fn open_circuit_voltage(&self, drawn: f64) -> f64 {
        let charge = self.initial_charge - drawn / (self.capacity * COULOMBS_PER_AMPERE_HOUR);
        let charge = charge.clamp(0.0, 1.0);
        self.empty_voltage + charge * (self.full_voltage - self.empty_voltage)
    }

    /// The terminal voltage V with the driver delivering the duties `duties`
    /// to windings of resistance `resistance` whose back-EMFs are
    /// `back_emfs` V: V = V_oc − R_i Σ δ_j i_j with i_j = (δ_j V − e_j)/R_m,
    /// solved for V.
    #[must_use]
    pub fn terminal_voltage(
        &self,
        open_circuit: f64,
        duties: &[f64; 2],
        back_emfs: &[f64; 2],
        resistance: f64,
    ) -> f64 {
        let ratio = self.internal_resistance / resistance;
        let load = duties.iter().map(|d| d * d).sum::<f64>();
        let emf = duties
            .iter()
            .zip(back_emfs)
            .map(|(d, e)| d * e)
            .sum::<f64>();
        (open_circuit + ratio * emf) / (1.0 + ratio * load)
    }
}

/// What the firmware does about the driver and the battery.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Compensation {
    /// The dead zone undone (the firmware knows the plant's threshold, as a
    /// builder measures it by ramping the PWM until the wheel turns).
    pub dead_zone: bool,
    /// The duties computed against the measured supply (the terminal
    /// voltage of the previous sample, an ADC reading) instead of the
    /// nominal one.
    pub supply: bool,
    /// The balance point estimated online (`wip_control::balance`, its
    /// default settings) and the controller's measured pitch corrected by it.
    pub balance_point: bool,
    /// The axle friction fed forward: the firmware adds c_v ω + c_c
    /// tanh(ω/ω_c) at the encoders' axle rates to each command, with the
    /// friction `wip identify` fits from the robot's log (here the plant's
    /// own).
    pub friction: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_terminal_voltage_is_the_open_circuit_voltage_less_the_drop_of_the_current_drawn() {
        let battery = Battery {
            full_voltage: 8.4,
            empty_voltage: 6.6,
            capacity: 1.0,
            internal_resistance: 0.2,
            initial_charge: 1.0,
        };
        let (duties, emfs, resistance) = ([0.5, -0.3], [1.0, -0.5], 2.0);
        let v = battery.terminal_voltage(8.4, &duties, &emfs, resistance);
        // Independently: the current each winding carries at V, and the
        // battery's current the bridge draws.
        let drawn: f64 = duties
            .iter()
            .zip(emfs)
            .map(|(d, e)| d * (d * v - e) / resistance)
            .sum();
        assert!((v - (8.4 - 0.2 * drawn)).abs() < 1e-12, "{v} {drawn}");
        // Half the capacity drawn from full: halfway down.
        let half = 0.5 * COULOMBS_PER_AMPERE_HOUR;
        assert!((battery.open_circuit_voltage(half) - 7.5).abs() < 1e-12);
        assert_eq!(battery.open_circuit_voltage(10.0 * half), 6.6);
        assert!(Battery {
            empty_voltage: 9.0,
            ..battery
        }
        .validate()
        .is_err());
    }
}
