//! The LQR baseline: what most two-wheeled balancing robots run. A
//! discrete-time linear-quadratic regulator on the linearized pitch, speed and
//! yaw dynamics, with the same targets (v_d, θ_d) and the same
//! [`SampledController`] trait as the paper's controller of Section V.
//!
//! Design, at construction, from the parameters:
//! 1. (A, B) = `linearize` of (13) at the upright straight motion at v = v_d
//!    (θ̇ = 0, zero torque; a relative equilibrium), restricted to the states
//!    z = [θ, α, α̇, v, θ̇] (x_o and y_o do not act on the others; y_o is not
//!    controllable at rest, see VERIFICATION.md);
//! 2. augmented with the integral of the speed error, ∫(v − v_ref) dt, so that
//!    a constant disturbance (friction, a gyro bias through the estimate)
//!    leaves no steady speed error;
//! 3. discretized by zero-order hold at the sample period;
//! 4. the gain K of `discrete_lqr` for the diagonal weights [`LqrWeights`].
//!
//! Each update: u = u_ff a_ref − K [θ − θ_d, α − α_ff a_ref, α̇, v − v_ref, θ̇,
//! ∫(v − v_ref)], as a careful engineer would run it:
//! - **A smooth speed reference.** A linear regulator given a 7 m/s step
//!   pitches the body far outside its linear range, so v_ref moves from the
//!   measured speed toward v_d with its acceleration a_ref limited to
//!   f_ss([`PITCH_MARGIN`] × α_lim) of (61) (f_ss(α) is the acceleration
//!   the robot holds with its body at the pitch α, and α_lim is the pitch
//!   bound, the paper's α_m: the margin leaves room for the regulator's
//!   transients, which at α_lim = 45° would otherwise meet a 40° tilt trip) and its jerk to that limit per [`JERK_TIME`]: a_ref never
//!   steps, and it falls to zero as v_ref arrives (the braking rule
//!   |a_ref| ≤ √(2 j |v_d − v_ref|)), so v_ref does not overshoot.
//! - **The steady-ramp feedforward.** A constant acceleration a needs a
//!   constant lean and torque: from the linearization, the α_ff and τ_ff
//!   (equal on both wheels) with α̈ = 0 and v̇ = a per unit a. The
//!   regulator then acts on the deviation from that ramp, not on the ramp.
//! - **Anti-windup.** With the wheels' torque limit known to the design
//!   ([`LqrVelocityController::with_torque_limit`]), the command is clamped
//!   to it, and the speed integral is held while a wheel saturates
//!   (conditional integration), so that it does not wind up and overshoot.
//!
//! Work per update: one 2×6 product and a few comparisons; no allocation.

use nalgebra::{SMatrix, SVector};
use wip_dynamics::real::convert;
use wip_dynamics::InvalidValue;
use wip_dynamics::{state, Dynamics, Model, Params, Real, State};

use crate::controller::{
    check_measurement, check_period, ControlError, ControlOutput, SampledController,
};
use crate::lqr::{discrete_lqr, discretize};

/// The fraction of the pitch bound α_lim at which the robot holds the speed
/// reference's largest acceleration.
pub const PITCH_MARGIN: f64 = 0.6;

/// The time the speed reference takes to reach its acceleration limit from
/// rest at its jerk limit, s: the jerk limit is the acceleration limit over it.
pub const JERK_TIME: f64 = 0.5;

/// The fraction of the wheels' torque limit the steady ramp's feedforward
/// may take: the rest is left to the regulator.
pub const RAMP_TORQUE_MARGIN: f64 = 0.5;

/// The indices of z = [θ, α, α̇, v, θ̇] in the state x.
const STATES: [usize; 5] = [2, 3, 4, 5, 6];

/// The diagonal weights of Q (one per state of z and the speed integral) and
/// R (the same for both torques). Units: 1/(unit of the state)² and 1/(N m)².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LqrWeights {
    /// On the heading error θ − θ_d, 1/rad².
    pub heading: f64,
    /// On the pitch α, 1/rad².
    pub pitch: f64,
    /// On the pitch rate α̇, s²/rad².
    pub pitch_rate: f64,
    /// On the speed error v − v_ref, s²/m².
    pub speed: f64,
    /// On the yaw rate θ̇, s²/rad².
    pub yaw_rate: f64,
    /// On the speed error's integral, 1/m².
    pub speed_integral: f64,
    /// On each torque, 1/(N m)².
    pub torque: f64,
}

impl LqrWeights {
    /// Bryson's rule (1 / the largest acceptable value squared) at a first
    /// guess of tolerances: heading 0.05 rad,
    /// pitch 0.05 rad, pitch rate 0.5 rad/s, speed 0.1 m/s, yaw rate 0.5 rad/s,
    /// speed integral 0.2 m, torque 20 N m.
    #[must_use]
    pub fn bryson() -> LqrWeights {
        let inverse_square = |x: f64| 1.0 / (x * x);
        LqrWeights {
            heading: inverse_square(0.05),
            pitch: inverse_square(0.05),
            pitch_rate: inverse_square(0.5),
            speed: inverse_square(0.1),
            yaw_rate: inverse_square(0.5),
            speed_integral: inverse_square(0.2),
            torque: inverse_square(20.0),
        }
    }

    /// The weights the baseline runs with: Bryson's rule at tolerances chosen
    /// on Fig. 3's set-ups (`wip simulate lqr` for the effort, `wip robustness
    /// fig3 --imperfections cli/scenarios/realistic.toml` for the claim):
    /// heading 1 rad, pitch 0.1 rad, pitch rate 0.5 rad/s, speed 0.3 m/s, yaw
    /// rate 0.5 rad/s, speed integral 3 m, torque 10 N m. Against
    /// [`LqrWeights::bryson`] the states are looser and the torque dearer: the
    /// regulator lets gravity and the wheels' inertia do more of the work, and
    /// the shaped reference with its feedforward carries the manoeuvre. Looser
    /// still (torque 1 N m, or speed 1 m/s) spends less on the ideal plant but
    /// lets the realistic robot's noise and friction push v out of Fig. 3's
    /// 0.05 m/s band.
    #[must_use]
    pub fn default_weights() -> LqrWeights {
        let inverse_square = |x: f64| 1.0 / (x * x);
        LqrWeights {
            heading: inverse_square(1.0),
            pitch: inverse_square(0.1),
            pitch_rate: inverse_square(0.5),
            speed: inverse_square(0.3),
            yaw_rate: inverse_square(0.5),
            speed_integral: inverse_square(3.0),
            torque: inverse_square(10.0),
        }
    }

    /// [`LqrWeights::default_weights`] for a robot of another size: Bryson's
    /// rule at the default tolerances with the speed's times `speed`, the
    /// rates' times `rate`, the speed integral's times `length` and the
    /// torque's times `torque` (the angles' kept). With every factor 1, the
    /// default weights exactly.
    #[must_use]
    pub fn scaled(length: f64, speed: f64, rate: f64, torque: f64) -> LqrWeights {
        let inverse_square = |x: f64| 1.0 / (x * x);
        LqrWeights {
            heading: inverse_square(1.0),
            pitch: inverse_square(0.1),
            pitch_rate: inverse_square(0.5 * rate),
            speed: inverse_square(0.3 * speed),
            yaw_rate: inverse_square(0.5 * rate),
            speed_integral: inverse_square(3.0 * length),
            torque: inverse_square(10.0 * torque),
        }
    }

    /// Each weight with its key in a gains file's `[lqr]` table.
    #[must_use]
    pub fn as_array(&self) -> [(&'static str, f64); 7] {
        [
            ("heading_weight", self.heading),
            ("pitch_weight", self.pitch),
            ("pitch_rate_weight", self.pitch_rate),
            ("speed_weight", self.speed),
            ("yaw_rate_weight", self.yaw_rate),
            ("speed_integral_weight", self.speed_integral),
            ("torque_weight", self.torque),
        ]
    }
}

/// The LQR velocity controller. The gain is designed in f64 (`new`,
/// `with_model`); [`LqrVelocityController::cast`] gives the controller in f32,
/// the gain and every setting rounded once.
#[derive(Clone, Debug, PartialEq)]
pub struct LqrVelocityController<T: Real = f64> {
    gain: SMatrix<T, 2, 6>,
    target: crate::velocity::VelocityTarget<T>,
    acceleration_limit: T,
    jerk_limit: T,
    /// α_ff: the lean a steady unit acceleration needs, rad per m/s².
    feedforward_pitch: T,
    /// τ_ff: the torque per wheel a steady unit acceleration needs, N m per m/s².
    feedforward_torque: T,
    torque_limit: T,
    speed_reference: T,
    acceleration_reference: T,
    speed_integral: T,
    started: bool,
}

impl LqrVelocityController {
    /// Designs the gain for `params` at the sample `period` (s). The
    /// acceleration limit of the speed reference is
    /// f_ss([`PITCH_MARGIN`] × `pitch_limit`) of (61) (`pitch_limit` in (0, π/2) rad).
    pub fn new(
        params: &Params,
        weights: LqrWeights,
        target: crate::velocity::VelocityTarget,
        pitch_limit: f64,
        period: f64,
    ) -> Result<LqrVelocityController, ControlError> {
        let model = Model::new(params)?;
        LqrVelocityController::with_model(&model, weights, target, pitch_limit, period)
    }

    /// Designs the gain for `model` (either model, through [`Dynamics`]) at
    /// the sample `period` (s), as [`LqrVelocityController::new`] does.
    pub fn with_model<M: Dynamics>(
        model: &M,
        weights: LqrWeights,
        target: crate::velocity::VelocityTarget,
        pitch_limit: f64,
        period: f64,
    ) -> Result<LqrVelocityController, ControlError> {
        check_period(period)?;
        for (name, value) in weights.as_array() {
            let accepted = if name == "torque_weight" {
                "finite, > 0 and at most 1e9"
            } else {
                "finite, >= 0 and at most 1e9"
            };
            let valid = value.is_finite()
                && value <= crate::controller::MAX_SETTING
                && (value > 0.0 || (name != "torque_weight" && value == 0.0));
            if !valid {
                return Err(ControlError::InvalidSetting(InvalidValue {
                    name,
                    value,
                    accepted,
                }));
            }
        }
        for (name, value) in [
            ("target.speed", target.speed),
            ("target.heading", target.heading),
        ] {
            if !value.is_finite() {
                return Err(ControlError::InvalidSetting(InvalidValue {
                    name,
                    value,
                    accepted: "finite",
                }));
            }
        }
        if !(pitch_limit > 0.0 && pitch_limit < core::f64::consts::FRAC_PI_2) {
            return Err(ControlError::InvalidSetting(InvalidValue {
                name: "lqr.pitch_limit",
                value: pitch_limit,
                accepted: "in (0, pi/2) rad",
            }));
        }
        let mut straight = State::zeros();
        straight[state::SPEED] = target.speed;
        let (a, b) = model
            .linearize(&straight, &SVector::<f64, 2>::zeros())
            .map_err(|_| {
                ControlError::InvalidSetting(InvalidValue {
                    name: "target.speed",
                    value: target.speed,
                    accepted: "a speed at which straight motion is an equilibrium",
                })
            })?;
        // z = [θ, α, α̇, v, θ̇, ∫(v − v_ref)].
        let mut a_z = SMatrix::<f64, 6, 6>::zeros();
        let mut b_z = SMatrix::<f64, 6, 2>::zeros();
        for (i, &row) in STATES.iter().enumerate() {
            for (j, &column) in STATES.iter().enumerate() {
                a_z[(i, j)] = a[(row, column)];
            }
            for j in 0..2 {
                b_z[(i, j)] = b[(row, j)];
            }
        }
        a_z[(5, 3)] = 1.0;
        let (a_d, b_d) = discretize(&a_z, &b_z, period).map_err(|_| {
            ControlError::InvalidSetting(InvalidValue {
                name: "period",
                value: period,
                accepted: "finite and > 0 s",
            })
        })?;
        let q = SMatrix::<f64, 6, 6>::from_diagonal(&SVector::<f64, 6>::from([
            weights.heading,
            weights.pitch,
            weights.pitch_rate,
            weights.speed,
            weights.yaw_rate,
            weights.speed_integral,
        ]));
        let r = SMatrix::<f64, 2, 2>::identity() * weights.torque;
        let gain = discrete_lqr(&a_d, &b_d, &q, &r).map_err(ControlError::Lqr)?;
        // The steady ramp: α̈ = 0 and v̇ = 1 m/s² at a constant lean α_ff and
        // equal torques τ_ff, from the continuous linearization's α̇ and v rows.
        // [[α̈ per α, α̈ per τ], [v̇ per α, v̇ per τ]] [α_ff, τ_ff]ᵀ = [0, 1]ᵀ,
        // solved by Cramer's rule (no decomposition: nalgebra's needs std).
        let (pitch_by_lean, pitch_by_torque, speed_by_lean, speed_by_torque) = (
            a_z[(2, 1)],
            b_z[(2, 0)] + b_z[(2, 1)],
            a_z[(3, 1)],
            b_z[(3, 0)] + b_z[(3, 1)],
        );
        let determinant = pitch_by_lean * speed_by_torque - pitch_by_torque * speed_by_lean;
        let feedforward = [-pitch_by_torque / determinant, pitch_by_lean / determinant];
        if !(determinant != 0.0 && feedforward.iter().all(|x| x.is_finite())) {
            return Err(ControlError::InvalidSetting(InvalidValue {
                name: "c_z",
                value: model.general_params().c_z,
                accepted: "a robot whose lean can hold a steady acceleration (the ramp's 2x2 system is singular)",
            }));
        }
        let acceleration_limit = model.f_ss(PITCH_MARGIN * pitch_limit, 0.0).abs();
        Ok(LqrVelocityController {
            gain,
            target,
            acceleration_limit,
            jerk_limit: acceleration_limit / JERK_TIME,
            feedforward_pitch: feedforward[0],
            feedforward_torque: feedforward[1],
            torque_limit: f64::INFINITY,
            speed_reference: 0.0,
            acceleration_reference: 0.0,
            speed_integral: 0.0,
            started: false,
        })
    }
}

impl<T: Real> LqrVelocityController<T> {
    /// The controller with the wheels' torque limit known to the design
    /// (N m per wheel, > 0; ∞, the default, for none): the command is clamped
    /// to it, the speed integral is held while a wheel saturates, and the
    /// speed reference's acceleration is lowered, if need be, so that the
    /// ramp's feedforward takes at most [`RAMP_TORQUE_MARGIN`] of the limit.
    pub fn with_torque_limit(
        mut self,
        torque_limit: T,
    ) -> Result<LqrVelocityController<T>, ControlError> {
        if !(torque_limit > T::constant(0.0)) {
            return Err(ControlError::InvalidSetting(InvalidValue {
                name: "lqr.torque_limit",
                value: torque_limit.to_f64(),
                accepted: "> 0 N m (inf for no limit)",
            }));
        }
        self.torque_limit = torque_limit;
        // The ramp's own torque stays within a share of the limit.
        let by_torque =
            T::constant(RAMP_TORQUE_MARGIN) * torque_limit / self.feedforward_torque.abs();
        if by_torque < self.acceleration_limit {
            self.acceleration_limit = by_torque;
            self.jerk_limit = by_torque / T::constant(JERK_TIME);
        }
        Ok(self)
    }

    /// The steady-ramp feedforward per m/s² of acceleration: the lean α_ff
    /// (rad) and the torque per wheel τ_ff (N m).
    #[must_use]
    pub fn ramp_feedforward(&self) -> (T, T) {
        (self.feedforward_pitch, self.feedforward_torque)
    }

    /// The shaped speed reference v_ref (m/s) and its acceleration a_ref
    /// (m/s²) for the next update.
    #[must_use]
    pub fn speed_reference(&self) -> (T, T) {
        (self.speed_reference, self.acceleration_reference)
    }

    /// The speed error's integral ∫(v − v_ref) dt, m.
    #[must_use]
    pub fn speed_integral(&self) -> T {
        self.speed_integral
    }

    /// The speed reference's jerk limit, m/s³.
    #[must_use]
    pub fn jerk_limit(&self) -> T {
        self.jerk_limit
    }

    /// The gain K (2×6, on [θ − θ_d, α, α̇, v − v_ref, θ̇, ∫(v − v_ref)]).
    #[must_use]
    pub fn gain(&self) -> &SMatrix<T, 2, 6> {
        &self.gain
    }

    /// The speed reference's acceleration limit, m/s².
    #[must_use]
    pub fn acceleration_limit(&self) -> T {
        self.acceleration_limit
    }

    /// The controller in another precision: the gain, the feedforward, the
    /// limits and the reference's state each rounded once (to nearest into
    /// f32). The gain is designed in f64 and applied in `U`.
    #[must_use]
    pub fn cast<U: Real>(&self) -> LqrVelocityController<U> {
        let c = convert::<T, U>;
        LqrVelocityController {
            gain: self.gain.map(c),
            target: self.target.cast(),
            acceleration_limit: c(self.acceleration_limit),
            jerk_limit: c(self.jerk_limit),
            feedforward_pitch: c(self.feedforward_pitch),
            feedforward_torque: c(self.feedforward_torque),
            torque_limit: c(self.torque_limit),
            speed_reference: c(self.speed_reference),
            acceleration_reference: c(self.acceleration_reference),
            speed_integral: c(self.speed_integral),
            started: self.started,
        }
    }
}

impl<T: Real> LqrVelocityController<T> {
    /// Replaces the target (v_d, θ_d): the speed reference moves toward the
    /// new v_d within the same acceleration and jerk limits. A target that is
    /// not finite is refused and the old one kept.
    pub fn set_target(
        &mut self,
        target: crate::velocity::VelocityTarget<T>,
    ) -> Result<(), ControlError> {
        if !(target.speed.is_finite() && target.heading.is_finite()) {
            return Err(ControlError::InvalidSetting(InvalidValue {
                name: "target",
                value: if target.speed.is_finite() {
                    target.heading.to_f64()
                } else {
                    target.speed.to_f64()
                },
                accepted: "finite",
            }));
        }
        self.target = target;
        Ok(())
    }

    /// Moves the speed reference one sample toward v_d. The acceleration
    /// moves at most j T toward the braking rule's sign(e) min(a_max,
    /// √(2 j |e′|)), with e = v_d − v_ref and e′ = e − a_ref T what will
    /// remain after this sample: the largest acceleration from which a
    /// ramp-down at the jerk limit ends at v_d. v_ref integrates it
    /// (trapezoidal), and a step that would reach v_d lands on it.
    fn advance_reference(&mut self, period: T) {
        let jerk_step = self.jerk_limit * period;
        let remaining = self.target.speed - self.speed_reference;
        let previous = self.acceleration_reference;
        let ahead = remaining - previous * period;
        let wanted = if ahead * remaining > T::constant(0.0) {
            let braking = (T::constant(2.0) * self.jerk_limit * ahead.abs()).sqrt();
            braking.min(self.acceleration_limit).copysign(remaining)
        } else {
            T::constant(0.0)
        };
        self.acceleration_reference += (wanted - previous).clamp(-jerk_step, jerk_step);
        let change = T::constant(0.5) * (previous + self.acceleration_reference) * period;
        if change.abs() >= remaining.abs() {
            self.speed_reference = self.target.speed;
            self.acceleration_reference = T::constant(0.0);
        } else {
            self.speed_reference += change;
        }
    }
}

impl<T: Real> SampledController<T> for LqrVelocityController<T> {
    fn update(
        &mut self,
        time: f64,
        state: &State<T>,
        period: T,
    ) -> Result<ControlOutput<T>, ControlError> {
        check_measurement(time, state)?;
        check_period(period)?;
        if !self.started {
            // The reference starts at the measured speed, so the first sample
            // sees no speed step.
            self.speed_reference = state[state::SPEED];
            self.started = true;
        }
        let speed_error = state[state::SPEED] - self.speed_reference;
        let pitch_reference = self.feedforward_pitch * self.acceleration_reference;
        let z = SVector::<T, 6>::from([
            state[state::YAW] - self.target.heading,
            state[state::PITCH] - pitch_reference,
            state[state::PITCH_RATE],
            speed_error,
            state[state::YAW_RATE],
            self.speed_integral,
        ]);
        let feedforward = self.feedforward_torque * self.acceleration_reference;
        let demanded = SVector::<T, 2>::repeat(feedforward) - self.gain * z;
        if !demanded.iter().all(|t| t.is_finite()) {
            return Err(ControlError::NonFiniteTorques { time });
        }
        let limit = self.torque_limit;
        let saturated = demanded.iter().any(|t| t.abs() > limit);
        let torques = demanded.map(|t| t.clamp(-limit, limit));
        // Advance the integral (held while a wheel saturates: anti-windup)
        // and the shaped reference over the sample.
        if !saturated {
            self.speed_integral += speed_error * period;
        }
        self.advance_reference(period);
        Ok(ControlOutput {
            torques,
            pitch_reference,
        })
    }
}
