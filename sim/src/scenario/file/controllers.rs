//! A scenario file's controller tables, `[velocity]`, `[lqr]`, `[position]`,
//! `[parking]` and `[cascade]`: one parser per controller. Each table has its settings
//! (the targets and limits named here) and any of its controller's gains,
//! named by the controller's gain table (`crate::controller`); any other key
//! is refused, naming the accepted ones.

use core::f64::consts::PI;

use wip_control::lqr_velocity::{LqrVelocityController, LqrWeights};
use wip_control::parking::{ParkingController, ParkingGains};
use wip_control::velocity::{VelocityGains, VelocityTarget};
use wip_dynamics::{state, Params, State};

use super::super::builtin::position_gains;
use super::super::{DEFAULT_SIGMA, LQR_PITCH_LIMIT, MAX_SPEED, RHO_MAX_FACTOR};
use crate::controller::{
    ControllerKind, ControllerSpec, Gain, CASCADE_GAINS, LQR_WEIGHTS, PARKING_GAINS,
    POSITION_GAINS, VELOCITY_GAINS,
};
use crate::input::{check_range, InputError};
use wip_control::cascade::CascadeGains;

/// A controller's table as read: its keys and values, taken one by one.
pub(super) struct ControllerTable {
    kind: ControllerKind,
    values: toml::Table,
    settings: &'static [&'static str],
    needs: &'static str,
}

impl ControllerTable {
    pub(super) fn new(kind: ControllerKind, values: toml::Table) -> Self {
        let (settings, needs): (&'static [&'static str], &'static str) = match kind {
            ControllerKind::Velocity => {
                (&["speed", "heading", "alpha_m"], "speed, heading, alpha_m")
            }
            ControllerKind::Lqr => (&["speed", "heading", "pitch_limit"], "speed, heading"),
            ControllerKind::Position => (&["alpha_max", "sigma", "rho_max"], "alpha_max"),
            ControllerKind::Parking => (&["alpha_max"], "alpha_max"),
            ControllerKind::Cascade => (&["speed", "heading", "pitch_limit"], "speed, heading"),
        };
        ControllerTable {
            kind,
            values,
            settings,
            needs,
        }
    }

    fn key(&self, name: &str) -> String {
        format!("{}.{name}", self.kind.table())
    }

    /// Takes the number `name` (an integer or a float), if the table has it.
    fn number(&mut self, name: &str) -> Result<Option<f64>, InputError> {
        match self.values.remove(name) {
            None => Ok(None),
            Some(toml::Value::Float(value)) => Ok(Some(value)),
            Some(toml::Value::Integer(value)) => Ok(Some(value as f64)),
            Some(other) => Err(InputError::invalid(
                self.key(name),
                other.type_str(),
                "a number",
            )),
        }
    }

    /// Takes the number `name`, which the table must have.
    fn required(&mut self, name: &str) -> Result<f64, InputError> {
        let (table, needs) = (self.kind.table(), self.needs);
        self.number(name)?.ok_or_else(|| {
            InputError::missing(
                self.key(name),
                format!("`{table}.{name}` is missing: [{table}] needs {needs}"),
            )
        })
    }

    /// Sets every remaining key as a gain of `gains`, by the controller's
    /// gain table; a key that is neither a setting nor a gain is refused.
    fn gains<G>(mut self, table: &[Gain<G>], gains: &mut G) -> Result<(), InputError> {
        let keys: Vec<String> = self.values.keys().cloned().collect();
        for key in keys {
            let Some(gain) = table.iter().find(|gain| gain.key == key) else {
                let mut accepted = self.settings.to_vec();
                accepted.extend(table.iter().map(|gain| gain.key));
                return Err(InputError::unknown_key(self.key(&key), accepted));
            };
            if let Some(value) = self.number(&key)? {
                *(gain.field)(gains) = value;
            }
        }
        Ok(())
    }
}

/// A pitch bound in (0, π/2) rad.
fn check_pitch_limit(key: &str, value: f64) -> Result<f64, InputError> {
    check_range(
        key,
        value,
        value > 0.0 && value < PI / 2.0,
        "in (0, π/2) rad",
    )
}

/// The controller of a scenario file's run from its table.
pub(super) fn controller(
    table: ControllerTable,
    params: &Params,
    initial: &State,
    rate: f64,
) -> Result<ControllerSpec, InputError> {
    match table.kind {
        ControllerKind::Velocity => velocity(table, initial),
        ControllerKind::Lqr => lqr(table, params, rate),
        ControllerKind::Position => position(table, params, initial),
        ControllerKind::Parking => parking(table, *params),
        ControllerKind::Cascade => cascade(table, params),
    }
}

fn cascade(mut table: ControllerTable, params: &Params) -> Result<ControllerSpec, InputError> {
    let speed = table.required("speed")?;
    let heading = table.required("heading")?;
    let pitch_limit = table.number("pitch_limit")?.unwrap_or(LQR_PITCH_LIMIT);
    let pitch_limit = check_pitch_limit("cascade.pitch_limit", pitch_limit)?;
    // The gains the file sets, kept when the robot changes; the others are
    // the robot's own (`CascadeGains::for_model`).
    let set_by_user = CASCADE_GAINS
        .iter()
        .enumerate()
        .filter(|(_, gain)| table.values.contains_key(gain.key))
        .fold(0u32, |mask, (k, _)| mask | (1 << k));
    let mut gains = CascadeGains::for_model(params, pitch_limit);
    table.gains(CASCADE_GAINS, &mut gains)?;
    gains.validate().map_err(|e| control_error("cascade", &e))?;
    let speed = check_range(
        "cascade.speed",
        speed,
        speed.abs() <= MAX_SPEED,
        "in [-100, 100] m/s",
    )?;
    let heading = check_range(
        "cascade.heading",
        heading,
        heading.abs() <= 1e3,
        "in [-1e3, 1e3] rad",
    )?;
    Ok(ControllerSpec::Cascade {
        gains,
        set_by_user,
        target: VelocityTarget { speed, heading },
    })
}

fn velocity(mut table: ControllerTable, initial: &State) -> Result<ControllerSpec, InputError> {
    let speed = table.required("speed")?;
    let heading = table.required("heading")?;
    let alpha_m = check_pitch_limit("velocity.alpha_m", table.required("alpha_m")?)?;
    check_range(
        "initial.alpha",
        initial[state::PITCH],
        initial[state::PITCH].abs() < alpha_m,
        "|α(t₀)| < velocity.alpha_m",
    )?;
    let mut gains = VelocityGains::table_i(alpha_m);
    table.gains(VELOCITY_GAINS, &mut gains)?;
    gains
        .validate()
        .map_err(|e| control_error("velocity", &e))?;
    let speed = check_range(
        "velocity.speed",
        speed,
        speed.abs() <= MAX_SPEED,
        "in [-100, 100] m/s",
    )?;
    let heading = check_range(
        "velocity.heading",
        heading,
        heading.abs() <= 1e3,
        "in [-1e3, 1e3] rad",
    )?;
    Ok(ControllerSpec::Velocity {
        gains,
        alpha_m,
        target: VelocityTarget { speed, heading },
    })
}

fn lqr(
    mut table: ControllerTable,
    params: &Params,
    rate: f64,
) -> Result<ControllerSpec, InputError> {
    let speed = table.required("speed")?;
    let heading = table.required("heading")?;
    let pitch_limit = table.number("pitch_limit")?.unwrap_or(LQR_PITCH_LIMIT);
    let pitch_limit = check_pitch_limit("lqr.pitch_limit", pitch_limit)?;
    let mut weights = LqrWeights::default_weights();
    table.gains(LQR_WEIGHTS, &mut weights)?;
    let speed = check_range(
        "lqr.speed",
        speed,
        speed.abs() <= MAX_SPEED,
        "in [-100, 100] m/s",
    )?;
    let heading = check_range(
        "lqr.heading",
        heading,
        heading.abs() <= 1e3,
        "in [-1e3, 1e3] rad",
    )?;
    let target = VelocityTarget { speed, heading };
    // The design runs here, so that bad weights are an error naming them.
    LqrVelocityController::new(params, weights, target, pitch_limit, 1.0 / rate)
        .map_err(|e| control_error("lqr", &e))?;
    Ok(ControllerSpec::Lqr {
        weights,
        pitch_limit,
        target,
    })
}

fn position(
    mut table: ControllerTable,
    params: &Params,
    initial: &State,
) -> Result<ControllerSpec, InputError> {
    let alpha_max = check_pitch_limit("position.alpha_max", table.required("alpha_max")?)?;
    let sigma = table.number("sigma")?.unwrap_or(DEFAULT_SIGMA);
    let sigma = check_range("position.sigma", sigma, sigma > 1.0, "finite and > 1")?;
    let rho0 = initial[state::X_O].hypot(initial[state::Y_O]);
    let rho_max = table
        .number("rho_max")?
        .unwrap_or((RHO_MAX_FACTOR * rho0).max(f64::MIN_POSITIVE));
    // The rule of (77) keeps k_Σ feasible for ρ ≤ ρ_max: a ρ_max below the
    // start's distance designs the law for a robot that is not there.
    let rho_max = check_range(
        "position.rho_max",
        rho_max,
        rho_max > 0.0 && rho_max >= rho0 && rho_max <= 1e4,
        &format!(
            "finite, > 0 m, at least the start's distance rho(0) = {} m (the rule of (77) holds k_sigma feasible for rho <= rho_max) and at most 10 km",
            crate::number::significant(rho0, 6)
        ),
    )?;
    let mut gains = position_gains(params, alpha_max, sigma, rho_max);
    // σ is also a key of the gain table; taken above as a setting (the
    // default gains depend on it), it is no longer among the gains' keys.
    table.gains(POSITION_GAINS, &mut gains)?;
    gains
        .validate()
        .map_err(|e| control_error("position", &e))?;
    Ok(ControllerSpec::Position {
        gains,
        alpha_max,
        rho_max,
    })
}

fn parking(mut table: ControllerTable, params: Params) -> Result<ControllerSpec, InputError> {
    let alpha_max = check_pitch_limit("parking.alpha_max", table.required("alpha_max")?)?;
    let mut gains = ParkingGains::default_gains();
    table.gains(PARKING_GAINS, &mut gains)?;
    gains.validate().map_err(|e| control_error("parking", &e))?;
    // The construction checks what depends on the model (c_z > 0).
    ParkingController::new(params, gains, alpha_max).map_err(|e| control_error("parking", &e))?;
    Ok(ControllerSpec::Parking { gains, alpha_max })
}

/// A controller's refusal of a setting, as an error at its key in the table.
fn control_error(table: &str, error: &wip_control::controller::ControlError) -> InputError {
    match error {
        wip_control::controller::ControlError::InvalidSetting(setting) => {
            InputError::from_invalid_value(table, *setting)
        }
        other => InputError::conflict(table, format!("[{table}]: {other}")),
    }
}
