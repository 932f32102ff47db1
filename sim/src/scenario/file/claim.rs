//! The `[claim]` table of a scenario file: what a robustness study judges its
//! run by, each key with a default by the controller's kind.

use serde::Deserialize;
use wip_dynamics::{state, State};

use crate::claim::{Claim, HEADING_BAND, SPEED_BAND};
use crate::controller::ControllerSpec;
use crate::input::{check_range, InputError};

/// The `[claim]` table: what a robustness study judges the run by. Every key
/// has a default by the controller's kind (see [`claim_of`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ClaimFile {
    /// Velocity kinds: judged from this time on, s.
    from: Option<f64>,
    /// Velocity kinds: the band of |v − v_d|, m/s.
    speed_band: Option<f64>,
    /// Velocity kinds: the band of |θ − θ_d|, rad.
    heading_band: Option<f64>,
    /// Position kinds: the bound on ρ at the end, m.
    rho_bound: Option<f64>,
}

/// The claim of a scenario file's run: the `[claim]` table's keys, each by
/// default: for a velocity controller or the LQR, |v − v_d| ≤ 0.05 m/s
/// (`speed_band`, [`SPEED_BAND`]) and |θ − θ_d| ≤ 0.01 rad (`heading_band`,
/// [`HEADING_BAND`]) from 90 % of the horizon on (`from`); for a position
/// law, ρ at the end ≤ 0.2 ρ(t₀) (`rho_bound`) with |α| ≤ its α_max. A claim
/// must judge something: `from` lies inside the horizon, and ρ(t₀) > 0 when
/// `rho_bound` is not given.
pub(super) fn claim_of(
    file: Option<ClaimFile>,
    controller: &ControllerSpec,
    horizon: f64,
    initial: &State,
) -> Result<Claim, InputError> {
    let table = file.unwrap_or(ClaimFile {
        from: None,
        speed_band: None,
        heading_band: None,
        rho_bound: None,
    });
    match controller {
        ControllerSpec::Velocity { target, .. }
        | ControllerSpec::Lqr { target, .. }
        | ControllerSpec::Cascade { target, .. } => {
            if table.rho_bound.is_some() {
                return Err(InputError::conflict(
                    "claim.rho_bound",
                    "`claim.rho_bound` applies to a position controller; a velocity controller's claim takes from, speed_band and heading_band",
                ));
            }
            let from = table.from.unwrap_or(0.9 * horizon);
            if !(from.is_finite() && from >= 0.0 && from < horizon) {
                return Err(InputError::invalid(
                    "claim.from",
                    from,
                    format!("in [0, {horizon}) s (before the horizon, so that the claim judges at least one sample)"),
                ));
            }
            let speed_band = table.speed_band.unwrap_or(SPEED_BAND);
            let speed_band = check_range(
                "claim.speed_band",
                speed_band,
                speed_band > 0.0,
                "finite and > 0 m/s",
            )?;
            let heading_band = table.heading_band.unwrap_or(HEADING_BAND);
            let heading_band = check_range(
                "claim.heading_band",
                heading_band,
                heading_band > 0.0,
                "finite and > 0 rad",
            )?;
            Ok(Claim::Velocity {
                speed: target.speed,
                heading: Some(target.heading),
                from,
                speed_band,
                heading_band,
            })
        }
        ControllerSpec::Position { alpha_max, .. } | ControllerSpec::Parking { alpha_max, .. } => {
            if table.from.is_some() || table.speed_band.is_some() || table.heading_band.is_some() {
                return Err(InputError::conflict(
                    "claim",
                    "`claim.from`, `claim.speed_band` and `claim.heading_band` apply to a velocity controller; a position controller's claim takes rho_bound",
                ));
            }
            let rho0 = initial[state::X_O].hypot(initial[state::Y_O]);
            let rho_bound = table.rho_bound.unwrap_or(0.2 * rho0);
            let rho_bound = check_range(
                "claim.rho_bound",
                rho_bound,
                rho_bound > 0.0,
                "finite and > 0 m (by default 0.2 rho(t0), which needs a start away from the origin)",
            )?;
            Ok(Claim::Position {
                rho_bound,
                pitch_bound: *alpha_max,
            })
        }
    }
}
