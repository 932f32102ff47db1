//! The curves of a run's figure, at the figure's resolution: the time axis is
//! cut into [`BUCKETS`] equal intervals (about one per pixel column) and each
//! interval keeps its smallest and largest value, in time order. A line
//! through these points covers the same pixels as a line through every
//! sample, so the figure looks as if drawn from every sample, whatever the
//! output rate of the CSV, in memory bounded by the number of buckets.

use wip_control::position::polar;
use wip_dynamics::state;

use crate::simulate::Sample;

/// The number of time intervals of a trace.
pub const BUCKETS: usize = 1500;

/// A quantity drawn against time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// v, m/s.
    Speed,
    /// θ, rad.
    Heading,
    /// α, degrees.
    Pitch,
    /// α_r, degrees.
    PitchReference,
    /// τ_r, N m.
    TorqueRight,
    /// τ_l, N m.
    TorqueLeft,
    /// ρ = |O|, m.
    Distance,
    /// V of (65) or W of the parking law, m²/s² (position runs).
    Lyapunov,
    /// θ̇, rad/s.
    YawRate,
    /// log₁₀ ρ, ρ in m (at least 1e-9 m).
    LogDistance,
    /// The estimator's α, degrees (runs with an estimator).
    EstimatedPitch,
    /// The estimator's α minus the true α, degrees.
    PitchError,
    /// The estimator's pitch-gyro bias, °/s.
    GyroBiasEstimate,
    /// The pitch gyro's true bias, °/s.
    GyroBias,
}

const QUANTITIES: usize = 14;

impl Quantity {
    fn index(self) -> usize {
        self as usize
    }

    fn of(self, sample: &Sample, lyapunov: f64) -> f64 {
        match self {
            Quantity::Speed => sample.state[state::SPEED],
            Quantity::Heading => sample.state[state::YAW].to_degrees(),
            Quantity::Pitch => sample.state[state::PITCH].to_degrees(),
            Quantity::PitchReference => sample.pitch_reference.to_degrees(),
            Quantity::TorqueRight => sample.torques[0],
            Quantity::TorqueLeft => sample.torques[1],
            Quantity::Distance => polar(&sample.state).0,
            Quantity::Lyapunov => lyapunov,
            Quantity::YawRate => sample.state[state::YAW_RATE].to_degrees(),
            Quantity::LogDistance => polar(&sample.state).0.max(1e-9).log10(),
            Quantity::EstimatedPitch => sample
                .estimate
                .map_or(f64::NAN, |e| e.state[state::PITCH].to_degrees()),
            Quantity::PitchError => sample.estimate.map_or(f64::NAN, |e| {
                (e.state[state::PITCH] - sample.state[state::PITCH]).to_degrees()
            }),
            Quantity::GyroBiasEstimate => sample
                .estimate
                .map_or(f64::NAN, |e| e.pitch_gyro_bias.to_degrees()),
            Quantity::GyroBias => sample
                .estimate
                .map_or(f64::NAN, |e| e.true_pitch_gyro_bias.to_degrees()),
        }
    }
}

const ALL: [Quantity; QUANTITIES] = [
    Quantity::Speed,
    Quantity::Heading,
    Quantity::Pitch,
    Quantity::PitchReference,
    Quantity::TorqueRight,
    Quantity::TorqueLeft,
    Quantity::Distance,
    Quantity::Lyapunov,
    Quantity::YawRate,
    Quantity::LogDistance,
    Quantity::EstimatedPitch,
    Quantity::PitchError,
    Quantity::GyroBiasEstimate,
    Quantity::GyroBias,
];

/// The smallest and largest value of one interval, with their times.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Extremes {
    low: (f64, f64),
    high: (f64, f64),
}

/// The traces of one run, built one sample at a time.
#[derive(Clone, Debug, PartialEq)]
pub struct Traces {
    horizon: f64,
    buckets: Vec<[Option<Extremes>; QUANTITIES]>,
    path: Vec<(f64, f64)>,
    last_path_bucket: Option<usize>,
}

impl Traces {
    /// Empty traces over [0, horizon]; a horizon of 0 allocates nothing
    /// (for runs that draw no figure).
    #[must_use]
    pub fn new(horizon: f64) -> Traces {
        let buckets = if horizon > 0.0 { BUCKETS } else { 0 };
        Traces {
            horizon,
            buckets: vec![[None; QUANTITIES]; buckets],
            path: Vec::with_capacity(buckets + 1),
            last_path_bucket: None,
        }
    }

    /// Adds a sample; `lyapunov` is V of (65) at it (NaN where there is none).
    pub fn observe(&mut self, sample: &Sample, lyapunov: f64) {
        if self.buckets.is_empty() {
            return;
        }
        let position = (sample.time / self.horizon * BUCKETS as f64).max(0.0) as usize;
        let bucket = position.min(BUCKETS - 1);
        for quantity in ALL {
            let value = quantity.of(sample, lyapunov);
            if !value.is_finite() {
                continue;
            }
            let point = (sample.time, value);
            let slot = &mut self.buckets[bucket][quantity.index()];
            match slot {
                None => {
                    *slot = Some(Extremes {
                        low: point,
                        high: point,
                    })
                }
                Some(extremes) => {
                    if value < extremes.low.1 {
                        extremes.low = point;
                    }
                    if value > extremes.high.1 {
                        extremes.high = point;
                    }
                }
            }
        }
        // The path of O is smooth: one point per interval, and the last.
        if self.last_path_bucket != Some(bucket) || sample.time >= self.horizon {
            self.path
                .push((sample.state[state::X_O], sample.state[state::Y_O]));
            self.last_path_bucket = Some(bucket);
        }
    }

    /// The points of a quantity against time, in time order.
    #[must_use]
    pub fn points(&self, quantity: Quantity) -> Vec<(f64, f64)> {
        let mut points = Vec::with_capacity(2 * BUCKETS);
        for bucket in &self.buckets {
            if let Some(Extremes { low, high }) = bucket[quantity.index()] {
                if low == high {
                    points.push(low);
                } else if low.0 <= high.0 {
                    points.extend([low, high]);
                } else {
                    points.extend([high, low]);
                }
            }
        }
        points
    }

    /// The path of O, (x_o, y_o), m.
    #[must_use]
    pub fn path(&self) -> &[(f64, f64)] {
        &self.path
    }
}
