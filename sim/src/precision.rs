//! The controller's float type in a run: f64 (the default) or f32, as on a
//! microcontroller whose FPU is single precision only. The plant, the
//! sensors and the simulator's safety layer stay in f64; with f32 the
//! controller is built on the design model cast to f32 (its parameter-only
//! values computed in f64 and rounded once), its gains and set-points rounded
//! once, and every update runs in f32 on the measurement rounded to f32. An
//! estimator in the loop runs in f32 too, on the sensors' readings rounded to
//! f32.

use core::fmt;
use core::str::FromStr;

use wip_control::controller::{ControlError, ControlOutput, SampledController};
use wip_control::estimator::{Estimate, EstimateError, Estimator, SensorReading};
use wip_dynamics::{State, Torques};

/// The float type the controller computes in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Precision {
    /// Double precision (the default).
    #[default]
    F64,
    /// Single precision.
    F32,
}

impl Precision {
    /// Its name, `f64` or `f32`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        }
    }
}

impl fmt::Display for Precision {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Precision {
    type Err = String;
    fn from_str(text: &str) -> Result<Precision, String> {
        match text {
            "f64" => Ok(Precision::F64),
            "f32" => Ok(Precision::F32),
            other => Err(format!(
                "invalid precision `{other}`: accepted values are f64 and f32"
            )),
        }
    }
}

/// An f32 controller in the f64 loop: the measurement and the period are
/// rounded to f32 at each sample, the torques and the pitch reference come
/// back exactly (f32 to f64 is exact).
#[derive(Clone, Debug, PartialEq)]
pub struct SinglePrecision<C> {
    inner: C,
}

impl<C> SinglePrecision<C> {
    /// Wraps `controller`.
    pub fn new(controller: C) -> SinglePrecision<C> {
        SinglePrecision { inner: controller }
    }

    /// The f32 controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }
}

impl<C: SampledController<f32>> SampledController for SinglePrecision<C> {
    fn update(
        &mut self,
        time: f64,
        measurement: &State,
        period: f64,
    ) -> Result<ControlOutput, ControlError> {
        let output =
            self.inner
                .update(time, &measurement.map(|value| value as f32), period as f32)?;
        Ok(ControlOutput {
            torques: output.torques.map(f64::from),
            pitch_reference: f64::from(output.pitch_reference),
        })
    }
}

/// An f32 estimator in the f64 loop: the reading, the torques and the period
/// rounded to f32 at each sample, the estimate back exactly.
#[derive(Clone, Debug, PartialEq)]
pub struct SinglePrecisionEstimator<E> {
    inner: E,
}

impl<E> SinglePrecisionEstimator<E> {
    /// Wraps `estimator`.
    pub fn new(estimator: E) -> SinglePrecisionEstimator<E> {
        SinglePrecisionEstimator { inner: estimator }
    }
}

impl<E: Estimator<f32>> Estimator for SinglePrecisionEstimator<E> {
    fn update(
        &mut self,
        reading: &SensorReading,
        applied: &Torques,
        period: f64,
    ) -> Result<Estimate, EstimateError> {
        let estimate = self.inner.update(
            &SensorReading {
                imu: reading.imu.map(|r| r.cast()),
                encoder_counts: reading.encoder_counts,
            },
            &applied.map(|v| v as f32),
            period as f32,
        )?;
        Ok(Estimate {
            state: estimate.state.map(f64::from),
            gyro_bias: estimate.gyro_bias.map(f64::from),
        })
    }
}
