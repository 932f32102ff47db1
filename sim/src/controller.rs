//! Which controller a run uses, with its settings, and one table per
//! controller of its gains: each gain's key (in scenario, gains and bounds
//! files and in `wip tune`'s knobs), its field, and whether and how widely
//! `wip tune` searches it by default. Every file that names gains reads it
//! from here, so a misspelled gain is refused in every file and a new
//! controller adds its gains in one place.

use serde::{Deserialize, Serialize};
use wip_control::cascade::CascadeGains;
use wip_control::lqr_velocity::LqrWeights;
use wip_control::parking::ParkingGains;
use wip_control::position::PositionGains;
use wip_control::velocity::{VelocityGains, VelocityTarget};

use crate::input::InputError;

/// Which controller a run uses, with its settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControllerSpec {
    /// The velocity controller of Section V.
    Velocity {
        /// Gains of (50), (54).
        gains: VelocityGains,
        /// α_m, rad.
        alpha_m: f64,
        /// v_d and θ_d.
        target: VelocityTarget,
    },
    /// The LQR baseline (`wip_control::lqr_velocity`).
    Lqr {
        /// The weights of Q and R.
        weights: LqrWeights,
        /// The pitch bound α_lim whose f_ss limits the speed reference's
        /// acceleration, rad.
        pitch_limit: f64,
        /// v_d and θ_d.
        target: VelocityTarget,
    },
    /// The position controller of Section VI.
    Position {
        /// Gains of (62), (63), (74), (79).
        gains: PositionGains,
        /// α_max, rad.
        alpha_max: f64,
        /// ρ_m used to choose k_Σ, m.
        rho_max: f64,
    },
    /// The parking law (`wip_control::parking`).
    Parking {
        /// Its gains.
        gains: ParkingGains,
        /// α_max, rad.
        alpha_max: f64,
    },
    /// The cascaded PID of hobby firmwares (`wip_control::cascade`).
    Cascade {
        /// Its gains and limits: [`CascadeGains::for_model`] of the design's
        /// parameters but for those the user set.
        gains: CascadeGains,
        /// Which of [`CASCADE_GAINS`] the user set (bit k: the k-th), kept
        /// when the robot changes; the others follow the robot.
        set_by_user: u32,
        /// v_d and θ_d.
        target: VelocityTarget,
    },
}

/// The kind of a run's controller: the `controller` key of a scenario file
/// and of `summary.json`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ControllerKind {
    /// The velocity controller of Section V.
    Velocity,
    /// The LQR baseline.
    Lqr,
    /// The position controller of Section VI.
    Position,
    /// The parking law.
    Parking,
    /// The cascaded PID.
    Cascade,
}

impl ControllerSpec {
    /// Which kind of controller this is.
    #[must_use]
    pub fn kind(&self) -> ControllerKind {
        match self {
            ControllerSpec::Velocity { .. } => ControllerKind::Velocity,
            ControllerSpec::Lqr { .. } => ControllerKind::Lqr,
            ControllerSpec::Position { .. } => ControllerKind::Position,
            ControllerSpec::Parking { .. } => ControllerKind::Parking,
            ControllerSpec::Cascade { .. } => ControllerKind::Cascade,
        }
    }
}

impl ControllerKind {
    /// Every kind, in the order of the tables of a gains file.
    pub const ALL: [ControllerKind; 5] = [
        ControllerKind::Velocity,
        ControllerKind::Lqr,
        ControllerKind::Position,
        ControllerKind::Parking,
        ControllerKind::Cascade,
    ];

    /// The name of its table in scenario and gains files (`velocity`, `lqr`,
    /// `position`, `parking`, `cascade`), which is also its `controller`
    /// value.
    #[must_use]
    pub fn table(self) -> &'static str {
        match self {
            ControllerKind::Velocity => "velocity",
            ControllerKind::Lqr => "lqr",
            ControllerKind::Position => "position",
            ControllerKind::Parking => "parking",
            ControllerKind::Cascade => "cascade",
        }
    }

    /// The keys of its gains, in the order of its table.
    #[must_use]
    pub fn gain_keys(self) -> Vec<&'static str> {
        match self {
            ControllerKind::Velocity => keys(VELOCITY_GAINS),
            ControllerKind::Lqr => keys(LQR_WEIGHTS),
            ControllerKind::Position => keys(POSITION_GAINS),
            ControllerKind::Parking => keys(PARKING_GAINS),
            ControllerKind::Cascade => keys(CASCADE_GAINS),
        }
    }

    /// The gains `wip tune` searches by default and how, in the order of
    /// its table.
    #[must_use]
    pub fn default_tuning(self) -> Vec<(&'static str, Search)> {
        fn tuned<G>(table: &[Gain<G>]) -> Vec<(&'static str, Search)> {
            table
                .iter()
                .filter_map(|gain| gain.search.map(|search| (gain.key, search)))
                .collect()
        }
        match self {
            ControllerKind::Velocity => tuned(VELOCITY_GAINS),
            ControllerKind::Lqr => tuned(LQR_WEIGHTS),
            ControllerKind::Position => tuned(POSITION_GAINS),
            ControllerKind::Parking => tuned(PARKING_GAINS),
            ControllerKind::Cascade => tuned(CASCADE_GAINS),
        }
    }
}

/// One gain of a controller.
pub struct Gain<G: 'static> {
    /// Its key in every file that names gains.
    pub key: &'static str,
    /// Its field in the controller's gains.
    pub field: fn(&mut G) -> &mut f64,
    /// How `wip tune` searches it by default; `None`: it is not tuned unless
    /// a bounds file names it.
    pub search: Option<Search>,
}

/// How `wip tune` searches a gain by default: over its logarithm, from
/// default/factor to default·factor, and at most `ceiling`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Search {
    /// The factor of the bounds around the default.
    pub factor: f64,
    /// The upper bound's cap (infinite where there is none).
    pub ceiling: f64,
}

/// Tuned by default within 1/10 and 10 times the default.
const TENFOLD: Option<Search> = Some(Search {
    factor: 10.0,
    ceiling: f64::INFINITY,
});

/// Tuned by default within 1/100 and 100 times the default.
const HUNDREDFOLD: Option<Search> = Some(Search {
    factor: 100.0,
    ceiling: f64::INFINITY,
});

fn keys<G>(table: &[Gain<G>]) -> Vec<&'static str> {
    table.iter().map(|gain| gain.key).collect()
}

/// The paper's velocity controller, (50) and (54): `wip tune` searches k_r,
/// k_a and k_av (listed first, in the order of the search).
pub const VELOCITY_GAINS: &[Gain<VelocityGains>] = &[
    Gain {
        key: "k_r",
        field: |g| &mut g.k_r,
        search: TENFOLD,
    },
    Gain {
        key: "k_a",
        field: |g| &mut g.k_a,
        search: TENFOLD,
    },
    Gain {
        key: "k_av",
        field: |g| &mut g.k_av,
        search: TENFOLD,
    },
    Gain {
        key: "k_q",
        field: |g| &mut g.k_q,
        search: None,
    },
    Gain {
        key: "k_qv",
        field: |g| &mut g.k_qv,
        search: None,
    },
    Gain {
        key: "k_v",
        field: |g| &mut g.k_v,
        search: None,
    },
    Gain {
        key: "k_hat",
        field: |g| &mut g.k_hat,
        search: None,
    },
];

/// The LQR baseline's weights of Q and R: `wip tune` searches all seven
/// within 1/100 and 100 times.
pub const LQR_WEIGHTS: &[Gain<LqrWeights>] = &[
    Gain {
        key: "heading_weight",
        field: |w| &mut w.heading,
        search: HUNDREDFOLD,
    },
    Gain {
        key: "pitch_weight",
        field: |w| &mut w.pitch,
        search: HUNDREDFOLD,
    },
    Gain {
        key: "pitch_rate_weight",
        field: |w| &mut w.pitch_rate,
        search: HUNDREDFOLD,
    },
    Gain {
        key: "speed_weight",
        field: |w| &mut w.speed,
        search: HUNDREDFOLD,
    },
    Gain {
        key: "yaw_rate_weight",
        field: |w| &mut w.yaw_rate,
        search: HUNDREDFOLD,
    },
    Gain {
        key: "speed_integral_weight",
        field: |w| &mut w.speed_integral,
        search: HUNDREDFOLD,
    },
    Gain {
        key: "torque_weight",
        field: |w| &mut w.torque,
        search: HUNDREDFOLD,
    },
];

/// The paper's position controller, (62), (63), (74) and (79): `wip tune`
/// searches Table II's k_a, k_av, k_w and k_v.
pub const POSITION_GAINS: &[Gain<PositionGains>] = &[
    Gain {
        key: "k_a",
        field: |g| &mut g.k_a,
        search: TENFOLD,
    },
    Gain {
        key: "k_av",
        field: |g| &mut g.k_av,
        search: TENFOLD,
    },
    Gain {
        key: "k_w",
        field: |g| &mut g.k_w,
        search: TENFOLD,
    },
    Gain {
        key: "k_v",
        field: |g| &mut g.k_v,
        search: TENFOLD,
    },
    Gain {
        key: "k_sigma",
        field: |g| &mut g.k_sigma,
        search: None,
    },
    Gain {
        key: "sigma",
        field: |g| &mut g.sigma,
        search: None,
    },
    Gain {
        key: "epsilon",
        field: |g| &mut g.epsilon,
        search: None,
    },
];

/// The parking law: `wip tune` searches its lower level (k_a, k_av), its
/// outer gains and its pitch filter within 1/10 and 10 times, the filter at
/// most 25 rad/s (a filter above √k_a is refused, so such a candidate fails
/// every trial).
pub const PARKING_GAINS: &[Gain<ParkingGains>] = &[
    Gain {
        key: "k_a",
        field: |g| &mut g.k_a,
        search: TENFOLD,
    },
    Gain {
        key: "k_av",
        field: |g| &mut g.k_av,
        search: TENFOLD,
    },
    Gain {
        key: "approach_rate",
        field: |g| &mut g.approach_rate,
        search: TENFOLD,
    },
    Gain {
        key: "max_speed",
        field: |g| &mut g.max_speed,
        search: TENFOLD,
    },
    Gain {
        key: "turn_rate",
        field: |g| &mut g.turn_rate,
        search: TENFOLD,
    },
    Gain {
        key: "fade_radius",
        field: |g| &mut g.fade_radius,
        search: None,
    },
    Gain {
        key: "speed_rate",
        field: |g| &mut g.speed_rate,
        search: TENFOLD,
    },
    Gain {
        key: "distance_weight",
        field: |g| &mut g.distance_weight,
        search: TENFOLD,
    },
    Gain {
        key: "distance_scale",
        field: |g| &mut g.distance_scale,
        search: None,
    },
    Gain {
        key: "yaw_rate",
        field: |g| &mut g.yaw_rate,
        search: TENFOLD,
    },
    Gain {
        key: "adaptation",
        field: |g| &mut g.adaptation,
        search: TENFOLD,
    },
    Gain {
        key: "max_offset_fraction",
        field: |g| &mut g.max_offset_fraction,
        search: None,
    },
    Gain {
        key: "speed_filter",
        field: |g| &mut g.speed_filter,
        search: None,
    },
    Gain {
        key: "pitch_filter",
        field: |g| &mut g.pitch_filter,
        search: Some(Search {
            factor: 10.0,
            ceiling: 25.0,
        }),
    },
];

/// The cascaded PID: `wip tune` searches its loops' proportional and
/// derivative gains and the speed loop's integral gain within 1/10 and 10
/// times the robot's defaults; the angle loop's integral gain (0 by default)
/// and the limits only where a bounds file names them.
pub const CASCADE_GAINS: &[Gain<CascadeGains>] = &[
    Gain {
        key: "angle_p",
        field: |g| &mut g.angle_p,
        search: TENFOLD,
    },
    Gain {
        key: "angle_d",
        field: |g| &mut g.angle_d,
        search: TENFOLD,
    },
    Gain {
        key: "speed_p",
        field: |g| &mut g.speed_p,
        search: TENFOLD,
    },
    Gain {
        key: "speed_i",
        field: |g| &mut g.speed_i,
        search: TENFOLD,
    },
    Gain {
        key: "heading_p",
        field: |g| &mut g.heading_p,
        search: TENFOLD,
    },
    Gain {
        key: "heading_d",
        field: |g| &mut g.heading_d,
        search: TENFOLD,
    },
    Gain {
        key: "angle_i",
        field: |g| &mut g.angle_i,
        search: None,
    },
    Gain {
        key: "speed_filter",
        field: |g| &mut g.speed_filter,
        search: None,
    },
    Gain {
        key: "torque_limit",
        field: |g| &mut g.torque_limit,
        search: None,
    },
];

/// The cascade's gains for the robot `params` with the pitch reference
/// limited to `pitch_limit`: [`CascadeGains::for_model`], then the gains of
/// `user` whose bit is set in `set_by_user`.
#[must_use]
pub fn cascade_gains(
    params: &wip_dynamics::Params,
    pitch_limit: f64,
    user: &CascadeGains,
    set_by_user: u32,
) -> CascadeGains {
    let mut gains = CascadeGains::for_model(params, pitch_limit);
    let mut given = *user;
    for (k, gain) in CASCADE_GAINS.iter().enumerate() {
        if set_by_user & (1 << k) != 0 {
            *(gain.field)(&mut gains) = *(gain.field)(&mut given);
        }
    }
    gains
}

/// Sets `key` of `gains` from `table`; `false` if the table has no such key.
fn set_in<G>(table: &[Gain<G>], gains: &mut G, key: &str, value: f64) -> bool {
    match table.iter().find(|gain| gain.key == key) {
        Some(gain) => {
            *(gain.field)(gains) = value;
            true
        }
        None => false,
    }
}

/// The value of `key` in `gains`.
fn get_in<G: Copy>(table: &[Gain<G>], gains: &G, key: &str) -> Option<f64> {
    let mut copy = *gains;
    table
        .iter()
        .find(|gain| gain.key == key)
        .map(|gain| *(gain.field)(&mut copy))
}

impl ControllerSpec {
    /// The value of the gain `key`, if the controller has one.
    #[must_use]
    pub fn gain(&self, key: &str) -> Option<f64> {
        match self {
            ControllerSpec::Velocity { gains, .. } => get_in(VELOCITY_GAINS, gains, key),
            ControllerSpec::Lqr { weights, .. } => get_in(LQR_WEIGHTS, weights, key),
            ControllerSpec::Position { gains, .. } => get_in(POSITION_GAINS, gains, key),
            ControllerSpec::Parking { gains, .. } => get_in(PARKING_GAINS, gains, key),
            ControllerSpec::Cascade { gains, .. } => get_in(CASCADE_GAINS, gains, key),
        }
    }

    /// Sets the gain `key` to `value` (finite); an unknown key is an error
    /// naming the accepted ones, under the controller's table.
    pub fn set_gain(&mut self, key: &str, value: f64) -> Result<(), InputError> {
        let table = self.kind().table();
        if !value.is_finite() {
            return Err(InputError::invalid(
                format!("{table}.{key}"),
                value,
                "finite",
            ));
        }
        let known = match self {
            ControllerSpec::Velocity { gains, .. } => set_in(VELOCITY_GAINS, gains, key, value),
            ControllerSpec::Lqr { weights, .. } => set_in(LQR_WEIGHTS, weights, key, value),
            ControllerSpec::Position { gains, .. } => set_in(POSITION_GAINS, gains, key, value),
            ControllerSpec::Parking { gains, .. } => set_in(PARKING_GAINS, gains, key, value),
            ControllerSpec::Cascade {
                gains, set_by_user, ..
            } => {
                if let Some(k) = CASCADE_GAINS.iter().position(|gain| gain.key == key) {
                    *set_by_user |= 1 << k;
                }
                set_in(CASCADE_GAINS, gains, key, value)
            }
        };
        if known {
            Ok(())
        } else {
            Err(InputError::unknown_key(
                format!("{table}.{key}"),
                self.kind().gain_keys(),
            ))
        }
    }
}
