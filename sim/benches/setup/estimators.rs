//! The estimators benchmark's set-up, which `examples/estimator_loop.rs`
//! shares: one reading of the default sensors (an MPU-6050 0.3 m above the
//! axle, 1024-count encoders) at a moving state of Fig. 4's robot.

use wip_control::estimator::{EstimateError, Estimator, SensorReading};
use wip_dynamics::{AnyModel, State, Torques};
use wip_peers::ekf::SeparateKernelsEkf;
use wip_sim::precision::Precision;
use wip_sim::scenario::fig4;
use wip_sim::sensors::{build_estimator, ekf_settings, EstimatorKind, SensorConfig, SensorSuite};

/// The control loop's rate, Hz; the update's period is its reciprocal.
pub const CONTROL_RATE: f64 = 1000.0;

/// The robot, its sensors, the state they read, the torques applied and
/// the reading.
pub struct EstimatorSetup {
    /// Fig. 4's robot.
    pub model: AnyModel,
    /// The default sensors.
    pub config: SensorConfig,
    /// 2 m/s, leaning 3 degrees, pitching and turning.
    pub state: State,
    /// The torques applied, N m.
    pub torques: Torques,
    /// The encoders' counts at the state.
    pub counts: [i64; 2],
    /// The sensors' reading at the state.
    pub reading: SensorReading,
}

impl EstimatorSetup {
    /// The set-up; `None` if Fig. 4's robot is not a valid model.
    pub fn new() -> Option<EstimatorSetup> {
        let run = fig4().runs.remove(0);
        let model = AnyModel::new(&run.simulation.params).ok()?;
        let config = SensorConfig::default();
        let state = State::from([0.0, 0.0, 0.0, 0.05, 0.1, 2.0, 0.2]);
        let torques = Torques::new(5.0, 4.0);
        let mut suite = SensorSuite::new(&config, &model, CONTROL_RATE, &state);
        let counts = suite.counts(&state);
        let reading = suite.read(0.0, &state, &torques);
        Some(EstimatorSetup {
            model,
            config,
            state,
            torques,
            counts,
            reading,
        })
    }

    /// The EKF's update as it was before the composed kernels, the
    /// benchmark's peer.
    pub fn separate_kernels_ekf(&self) -> SeparateKernelsEkf<AnyModel> {
        SeparateKernelsEkf::with_model(
            self.model,
            ekf_settings(&self.config, CONTROL_RATE),
            &self.state,
            self.counts,
        )
    }

    /// An estimator of `kind` in `precision`, started at the state.
    pub fn estimator(
        &self,
        kind: EstimatorKind,
        precision: Precision,
    ) -> Result<Box<dyn Estimator>, EstimateError> {
        build_estimator(
            kind,
            precision,
            &self.model,
            &self.config,
            CONTROL_RATE,
            &self.state,
            self.counts,
        )
    }
}
