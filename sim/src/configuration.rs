//! What ran: the full configuration of a scenario's runs, as every output
//! records it, and its digest. Two outputs with the same digest came from
//! the same robot, drive, controllers and gains, sensors, estimator,
//! precision, imperfections, safety limits, initial states and horizons.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::scenario::{Run, Scenario};
use crate::simulate::STATE_NAMES;

/// A scenario's configuration: what every run was, and its digest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Configuration {
    /// The robot every run is on: a robot file's name, or where the
    /// parameters come from when no robot file was given.
    pub robot: String,
    /// What fed the controllers: truth, complementary or ekf (the first
    /// run's; every run's is below).
    pub estimator: String,
    /// The float type the controllers and estimators computed in.
    pub precision: String,
    /// How the built-in scenario was scaled to the robot, run by run, when
    /// it was (see `wip_sim::scenario::RobotScaling`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scaled_to_robot: Option<Vec<ScaledRun>>,
    /// Every run.
    pub runs: Vec<RunConfiguration>,
    /// The SHA-256, in hexadecimal, of every run's complete settings (every
    /// value in Rust's round-trip form): equal digests, equal runs.
    pub digest: String,
}

/// One run's configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunConfiguration {
    /// The run's name.
    pub name: String,
    /// Its legend in the figure.
    pub label: String,
    /// The controller: velocity, lqr, position or parking.
    pub controller: String,
    /// Its gains (or weights), by their keys.
    pub gains: BTreeMap<String, f64>,
    /// The plant's parameters, SI units, by their keys.
    pub parameters: BTreeMap<String, f64>,
    /// The parameters the controllers and estimators were designed with,
    /// when they differ from the plant's (`--ignore-rotor`).
    pub design_parameters: Option<BTreeMap<String, f64>>,
    /// The drive: torque, or voltage with its motor.
    pub drive: String,
    /// What fed the controller.
    pub estimator: String,
    /// The float type of the controller and the estimator.
    pub precision: String,
    /// The controller's sample rate, Hz.
    pub sample_rate_hz: f64,
    /// The horizon, s.
    pub horizon_s: f64,
    /// The initial state, by the state's names.
    pub initial_state: BTreeMap<String, f64>,
    /// The sensors (IMU, mount, encoders), every setting.
    pub sensors: String,
    /// The imperfections (noise, bias, delays, limits, friction, mismatch).
    pub imperfections: String,
    /// What the firmware does about the dead zone and the supply, when it
    /// does anything.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub compensation: Option<String>,
    /// The safety layer's limits.
    pub safety: String,
    /// The integrator.
    pub integrator: String,
    /// The schedule of references the LQR baseline follows, with its digest.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub references: Option<String>,
    /// What the run claims.
    pub claim: String,
    /// The bound of the claim's main metric: the speed band (m/s) of a
    /// velocity claim, the bound on ρ at the end (m) of a position claim.
    pub claim_threshold: f64,
}

fn parameters(params: &wip_dynamics::general::Params) -> BTreeMap<String, f64> {
    params
        .fields()
        .iter()
        .map(|(name, value)| ((*name).to_string(), *value))
        .collect()
}

impl RunConfiguration {
    /// The configuration of `run`.
    #[must_use]
    pub fn of(run: &Run) -> RunConfiguration {
        let simulation = &run.simulation;
        let kind = run.controller.kind();
        RunConfiguration {
            name: run.name.clone(),
            label: run.label.clone(),
            controller: kind.table().to_string(),
            gains: kind
                .gain_keys()
                .into_iter()
                .filter_map(|key| Some((key.to_string(), run.controller.gain(key)?)))
                .collect(),
            parameters: parameters(&simulation.params),
            design_parameters: simulation.design.as_ref().map(parameters),
            drive: format!("{:?}", simulation.drive),
            estimator: simulation.estimator.name().to_string(),
            precision: simulation.precision.to_string(),
            sample_rate_hz: 1.0 / simulation.sample_period,
            horizon_s: simulation.horizon,
            initial_state: STATE_NAMES
                .iter()
                .zip(run.initial.iter())
                .map(|(name, value)| ((*name).to_string(), *value))
                .collect(),
            sensors: format!("{:?}", simulation.sensors),
            imperfections: format!("{:?}", simulation.imperfections),
            compensation: (simulation.compensation != crate::power::Compensation::default())
                .then(|| format!("{:?}", simulation.compensation)),
            safety: format!("{:?}", run.safety),
            integrator: format!("{:?}", simulation.integrator),
            references: simulation.references.map(|r| r.source.clone()),
            claim: format!("{:?}", run.claim),
            claim_threshold: match run.claim {
                crate::claim::Claim::Velocity { speed_band, .. } => speed_band,
                crate::claim::Claim::Position { rho_bound, .. } => rho_bound,
            },
        }
    }
}

/// One run's scaling to the robot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScaledRun {
    /// The run.
    pub run: String,
    /// Its factors.
    #[serde(flatten)]
    pub scaling: crate::scenario::RobotScaling,
}

impl Configuration {
    /// The configuration of every run of `scenario`.
    #[must_use]
    pub fn of(scenario: &Scenario) -> Configuration {
        let runs: Vec<RunConfiguration> = scenario.runs.iter().map(RunConfiguration::of).collect();
        Configuration {
            robot: scenario.robot.clone().unwrap_or_else(|| {
                "no robot file: the scenario's own parameters (Table I's for the built-in scenarios)"
                    .to_string()
            }),
            estimator: runs.first().map_or_else(String::new, |r| r.estimator.clone()),
            precision: runs.first().map_or_else(String::new, |r| r.precision.clone()),
            digest: digest(format!("{:?}", scenario.runs).as_bytes()),
            scaled_to_robot: scenario.scaling.as_ref().map(|runs| {
                runs.iter()
                    .map(|(run, scaling)| ScaledRun {
                        run: run.clone(),
                        scaling: *scaling,
                    })
                    .collect()
            }),
            runs,
        }
    }
}

/// The SHA-256 of `bytes`, in lowercase hexadecimal.
#[must_use]
pub fn digest(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes)
        .iter()
        .map(|byte| format!("{byte:02x}"))
        .collect()
}
