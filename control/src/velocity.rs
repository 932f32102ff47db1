//! The velocity controller of Section V: a lower level (50) that tracks the
//! heading θ_d and a pitch reference α_r through the linearized inputs of
//! (43)–(44), and a higher level (54) that moves α_r, the "gas pedal", until
//! the speed the vehicle settles to reaches v_d, inside the barrier of (51).

use wip_dynamics::real::convert;
use wip_dynamics::{state, Dynamics, Model, Params, Real, State};

use crate::controller::{
    check_measurement, check_period, finite, non_negative, pitch_limit, positive, ControlError,
    ControlOutput, SampledController,
};

/// The gains of (50) and (54) and the slowdown factor of Section V-B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityGains<T = f64> {
    /// k_q of (50): heading stiffness, 1/s² (w₁ per rad of heading error).
    pub k_q: T,
    /// k_qv of (50): heading damping, 1/s (w₁ per rad/s of yaw rate).
    pub k_qv: T,
    /// k_a of (50): pitch stiffness, 1/s² (w₂ per rad of pitch error).
    pub k_a: T,
    /// k_av of (50): pitch damping, 1/s (w₂ per rad/s of pitch rate).
    pub k_av: T,
    /// k_r of (54): decay of α_r, rad s/m (α̇_r per m/s² of f_ss).
    pub k_r: T,
    /// k_v of (51), (54): weight of the speed error, 1/(m/s)² per rad⁴ scale.
    pub k_v: T,
    /// k̂ of Section V-B: the right-hand side of (54) is multiplied by
    /// exp(−k̂ |α̇|), so k̂ is in s/rad (Table I) and multiplies the pitch rate.
    pub k_hat: T,
}

impl<T: Real> VelocityGains<T> {
    /// The same in another precision, each field rounded once (to nearest
    /// into f32).
    #[must_use]
    pub fn cast<U: Real>(&self) -> VelocityGains<U> {
        VelocityGains {
            k_q: convert(self.k_q),
            k_qv: convert(self.k_qv),
            k_a: convert(self.k_a),
            k_av: convert(self.k_av),
            k_r: convert(self.k_r),
            k_v: convert(self.k_v),
            k_hat: convert(self.k_hat),
        }
    }

    /// The gains of Table I for the pitch limit α_m (rad): k_q = 100,
    /// k_qv = 5 (the OCR prints the first row as "k_av"), k_a = 1000, k_av = 50,
    /// k_r = 20, k_v = 10/α_m⁴, k̂ = 100.
    #[must_use]
    pub fn table_i(pitch_limit: T) -> VelocityGains<T> {
        VelocityGains {
            k_q: T::constant(100.0),
            k_qv: T::constant(5.0),
            k_a: T::constant(1000.0),
            k_av: T::constant(50.0),
            k_r: T::constant(20.0),
            k_v: T::constant(10.0) / pitch_limit.powi(4),
            k_hat: T::constant(100.0),
        }
    }

    /// Checks every gain; the error names the first invalid one.
    pub fn validate(&self) -> Result<(), ControlError> {
        positive("k_q", self.k_q)?;
        positive("k_qv", self.k_qv)?;
        positive("k_a", self.k_a)?;
        positive("k_av", self.k_av)?;
        positive("k_r", self.k_r)?;
        non_negative("k_v", self.k_v)?;
        non_negative("k_hat", self.k_hat)
    }
}

/// The set-points of Section V: the heading speed v_d and the heading θ_d.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityTarget<T = f64> {
    /// v_d, m/s.
    pub speed: T,
    /// θ_d, rad.
    pub heading: T,
}

impl<T: Real> VelocityTarget<T> {
    /// The same in another precision, each field rounded once (to nearest
    /// into f32).
    #[must_use]
    pub fn cast<U: Real>(&self) -> VelocityTarget<U> {
        VelocityTarget {
            speed: convert(self.speed),
            heading: convert(self.heading),
        }
    }
}

/// The two-level velocity controller of Section V, on the paper's model
/// (`M = Model`, the default) or on any other [`Dynamics`], such as the
/// general model of a geared robot.
#[derive(Clone, Debug, PartialEq)]
pub struct VelocityController<M = Model, T = f64> {
    /// The model with its parameter-only values precomputed (the same
    /// numbers as the free functions, bit for bit, with less work per call).
    model: M,
    gains: VelocityGains<T>,
    pitch_limit: T,
    target: VelocityTarget<T>,
    pitch_reference: T,
}

/// Below this |α_r| (rad), f_ss(α_r)/α_r is taken at this value instead: f_ss is
/// odd and smooth, so the ratio's relative error is of order 1e-12.
const SMALL_PITCH: f64 = 1e-6;

/// The longest RK4 sub-step that advances α_r within a sample period, s. The
/// law's stiffness is about k_r f_ss'(0) (133/s for c_z = 3R), so 1 ms keeps
/// hλ near 0.13.
const REFERENCE_SUBSTEP: f64 = 1e-3;

/// The most RK4 sub-steps per update: 1000 sub-steps of 1 ms cover a period
/// of 1 s (a longer period takes longer sub-steps); this bounds the work of
/// one update.
const MAX_REFERENCE_SUBSTEPS: usize = 1000;

/// The most halvings of a sub-step that would leave A_s; after them the
/// sub-step is dropped (α_r is held), which keeps α_r inside A_s.
const MAX_HALVINGS: usize = 64;

impl<T: Real> VelocityController<Model<T>, T> {
    /// The controller on the paper's model with α_r(t₀) = α(t₀), which must
    /// lie in A_s = {|α| < α_m} (note 1 of Section V).
    pub fn new(
        params: Params<T>,
        gains: VelocityGains<T>,
        pitch_limit_rad: T,
        target: VelocityTarget<T>,
        initial_state: &State<T>,
    ) -> Result<VelocityController<Model<T>, T>, ControlError> {
        let model = Model::new(&params)?;
        VelocityController::with_model(model, gains, pitch_limit_rad, target, initial_state)
    }
}

impl<T: Real, M: Dynamics<T>> VelocityController<M, T> {
    /// The controller on `model`, with α_r(t₀) = α(t₀), which must lie in
    /// A_s = {|α| < α_m} (note 1 of Section V).
    pub fn with_model(
        model: M,
        gains: VelocityGains<T>,
        pitch_limit_rad: T,
        target: VelocityTarget<T>,
        initial_state: &State<T>,
    ) -> Result<VelocityController<M, T>, ControlError> {
        gains.validate()?;
        pitch_limit("alpha_m", pitch_limit_rad)?;
        finite("v_d", target.speed)?;
        finite("theta_d", target.heading)?;
        let pitch = initial_state[state::PITCH];
        if !(pitch.abs() < pitch_limit_rad) {
            return Err(ControlError::PitchOutOfRange {
                time: 0.0,
                pitch: pitch.to_f64(),
                accepted: "|α(t₀)| < α_m (A_s of Section V)",
            });
        }
        Ok(VelocityController {
            model,
            gains,
            pitch_limit: pitch_limit_rad,
            target,
            pitch_reference: pitch,
        })
    }

    /// The current pitch reference α_r, rad.
    #[must_use]
    pub fn pitch_reference(&self) -> T {
        self.pitch_reference
    }

    /// v_ss: the heading speed the vehicle settles to once the pitch rate is
    /// zero. By (46), z₇ = g₁\[5\] v − g₁\[6\] α̇ does not depend on w₂, so when
    /// α̇ → 0 at the present pitch, v → z₇ / g₁\[5\] = v − (g₁\[6\]/g₁\[5\]) α̇.
    #[must_use]
    pub fn settled_speed(&self, state: &State<T>) -> T {
        let (g1_pitch, g1_speed) = self.model.g1_pitch_and_speed(state[state::PITCH]);
        state[state::SPEED] - g1_speed / g1_pitch * state[state::PITCH_RATE]
    }

    /// f_ss(α_r)/α_r, with the limit (56) at α_r = 0.
    fn steady_slope(&self, pitch_reference: T) -> T {
        let small = T::constant(SMALL_PITCH);
        let at = if pitch_reference.abs() < small {
            small
        } else {
            pitch_reference
        };
        self.model.f_ss(at, T::constant(0.0)) / at
    }

    /// dα_r/dt of (54), multiplied by exp(−k̂ |α̇|):
    /// α̇_r = e^{−k̂|α̇|} (−k_r f_ss(α_r) − k_v (α_m² − α_r²)² (v_ss − v_d) f_ss(α_r)/α_r).
    #[must_use]
    pub fn pitch_reference_rate(&self, pitch_reference: T, settled_speed: T, pitch_rate: T) -> T {
        let g = &self.gains;
        let slope = self.steady_slope(pitch_reference);
        let barrier = self.pitch_limit * self.pitch_limit - pitch_reference * pitch_reference;
        let rate = -g.k_r * slope * pitch_reference
            - g.k_v * barrier * barrier * (settled_speed - self.target.speed) * slope;
        (-g.k_hat * pitch_rate.abs()).exp() * rate
    }

    /// Advances α_r over `period` by RK4 with the measured v_ss and α̇ held, in
    /// at most [`MAX_REFERENCE_SUBSTEPS`] equal sub-steps of about 1 ms. A
    /// sub-step that would leave A_s (which the exact flow never does, by the
    /// barrier of (51)) is halved, at most [`MAX_HALVINGS`] times; if it
    /// still would (a far target speed makes the flow stiff: RK4's inner
    /// stages then land outside A_s), the sub-step pursues at the limit
    /// instead of giving up: an Euler step in the direction of the rate at
    /// α_r, at most half the way to the barrier. So α_r always moves toward
    /// where (54) sends it and never leaves A_s.
    fn advance_reference(&mut self, settled_speed: T, pitch_rate: T, period: T) {
        let substeps = ((period / T::constant(REFERENCE_SUBSTEP)).ceil().to_f64() as usize)
            .clamp(1, MAX_REFERENCE_SUBSTEPS);
        let h = period / T::constant(substeps as f64);
        let rate = |a: T| self.pitch_reference_rate(a, settled_speed, pitch_rate);
        let mut a = self.pitch_reference;
        for _ in 0..substeps {
            let k1 = rate(a);
            let k2 = rate(a + h / T::constant(2.0) * k1);
            let k3 = rate(a + h / T::constant(2.0) * k2);
            let k4 = rate(a + h * k3);
            let mut step =
                h / T::constant(6.0) * (k1 + T::constant(2.0) * k2 + T::constant(2.0) * k3 + k4);
            let mut halvings = 0;
            while !((a + step).abs() < self.pitch_limit) || !step.is_finite() {
                halvings += 1;
                if step.is_finite() && halvings <= MAX_HALVINGS {
                    step /= T::constant(2.0);
                } else {
                    step = self.pursuit_step(a, k1, h);
                    break;
                }
            }
            a += step;
        }
        self.pitch_reference = a;
    }
}

impl<T: Real, M: Dynamics<T>> VelocityController<M, T> {
    /// The sub-step of α_r when RK4's cannot stay inside A_s: `h` times the
    /// rate at `a` (`rate`), at most half the way from `a` to the barrier on
    /// the rate's side; zero when the rate is not finite.
    fn pursuit_step(&self, a: T, rate: T, h: T) -> T {
        if !rate.is_finite() {
            return T::constant(0.0);
        }
        let half = T::constant(0.5);
        let step = h * rate;
        if rate > T::constant(0.0) {
            step.min((self.pitch_limit - a) * half)
        } else {
            step.max((-self.pitch_limit - a) * half)
        }
    }
}

impl<T: Real, M: Dynamics<T>> SampledController<T> for VelocityController<M, T> {
    fn update(
        &mut self,
        time: f64,
        state: &State<T>,
        period: T,
    ) -> Result<ControlOutput<T>, ControlError> {
        check_measurement(time, state)?;
        check_period(period)?;
        let (theta, pitch, pitch_rate, yaw_rate) = (
            state[state::YAW],
            state[state::PITCH],
            state[state::PITCH_RATE],
            state[state::YAW_RATE],
        );
        let g = &self.gains;
        let pitch_reference = self.pitch_reference;
        // (50): the lower level on the linear subsystems (43)–(44).
        let w1 = -g.k_qv * yaw_rate - g.k_q * (theta - self.target.heading);
        let w2 = -g.k_av * pitch_rate - g.k_a * (pitch - pitch_reference);
        let torques = self
            .model
            .torques_from_w(state, &nalgebra::SVector::<T, 2>::new(w1, w2));
        if !torques.iter().all(|t| t.is_finite()) {
            return Err(ControlError::NonFiniteTorques { time });
        }
        // (54): the higher level, with v_ss of (46).
        let settled_speed = self.settled_speed(state);
        self.advance_reference(settled_speed, pitch_rate, period);
        Ok(ControlOutput {
            torques,
            pitch_reference,
        })
    }
}
