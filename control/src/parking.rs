//! A position controller that parks the robot: it drives the axle's midpoint O
//! to the origin and stops there, exponentially near the goal, where the
//! paper's law of Section VI ([`crate::position`]) slows to a crawl.
//!
//! # Why the paper's law crawls
//!
//! The paper's potential V_Σ = k_Σ ρ²/(σ + cos(θ − φ)) of (74) turns the robot
//! through ∂V_Σ/∂θ of (75), which is proportional to ρ²; the radial pull of
//! (76) is proportional to ρ. As O closes in, the turning fades faster than the
//! pull, the heading error stops shrinking, and the approach becomes slow and
//! sub-exponential (ρ(35 s) = 0.40 m from 2.5 m in Fig. 7's set-up).
//!
//! # The law
//!
//! Write O in the robot's frame: d = x_o cos θ + y_o sin θ along the heading
//! and l = x_o sin θ − y_o cos θ across it, so that ρ² = d² + l² and the goal
//! lies at −d ahead and l to the left. With ẋ_o = v cos θ and ẏ_o = v sin θ
//! (the model's first two rows),
//!
//! ```text
//! ḋ = v − θ̇ l,    l̇ = θ̇ d,    ρ ρ̇ = d v.                                   (P1)
//! ```
//!
//! The law sets a reference speed and yaw rate,
//!
//! ```text
//! v_d = −s(d),  s(d) = k_ρ d / √(1 + (k_ρ d / v_max)²)      (|s| < v_max)
//! ω_d = −k_h d l / (d² + l² + ρ_p²)                          (|ω_d| ≤ k_h/2)
//! ```
//!
//! so the robot drives towards the goal, forwards or backwards, whichever is
//! nearer (it never turns more than a quarter turn), and turns until the goal is
//! dead ahead or dead astern. It tracks them by backstepping through the
//! reduced model v̇ = a + δ, θ̈ = w₁ (α held at α_r, so a = f_ss(α_r, θ̇) of
//! (61); δ an unknown constant acceleration the model misses: a gyro bias seen
//! through the lower level, a parameter error, a centre of mass ahead of the
//! axle): with e_v = v − v_d and e_ω = θ̇ − ω_d,
//!
//! ```text
//! a  = v̇_d − k_e e_v − k_p μ(ρ) d − δ̂,    v̇_d = −s′(d) (v − θ̇ l)
//! δ̂̇ = γ e_v   (projected onto |δ̂| ≤ δ_max)
//! w₁ = ω̇_d − k_w e_ω,    ω̇_d = ∂ω_d/∂d (v − θ̇ l) + ∂ω_d/∂l θ̇ d
//! μ(ρ) = 1/√(1 + ρ²/ρ_s²)
//! ```
//!
//! and α_r solves f_ss(α_r, θ̇) = a, saturated at ±α_max (Section VI-B's
//! feasibility). α_r passes through a critically damped filter,
//! α̈_s = ω_s² (α_r − α_s) − 2 ω_s α̇_s, which starts at the measured pitch and
//! at rest, so that the first sample does not step the reference; the
//! lower level is the paper's (79) tracking α_s with its rate and acceleration
//! fed forward, w₂ = α̈_s − k_av (α̇ − α̇_s) − k_a (α − α_s),
//! and the torques come from the inverse maps (33)–(34) and (23). Every
//! quantity is a smooth function of the measured state: no polar angle, no
//! division by ρ, and no decision on a measured rate (the paper's law holds its
//! higher level while |α̇| > ε = 0.001 rad/s, which a gyro's bias of 0.5 °/s
//! almost never lets go: 236 updates in 7000 samples of Fig. 7 with the
//! realistic imperfections).
//!
//! # The speed it feeds back
//!
//! To tip the body forward the wheels first roll backwards: v responds to w₂
//! with the opposite sign (v̇ of (48) has the term (g₁\[6\]/g₁\[5\]) w₂). Fed back
//! through v, that fast counter-motion closes a loop around the pitch level and
//! the first version of this law chattered at about 2 Hz between ±α_max. The
//! law feeds back instead the momentum speed v_m = v − q α̇, q = g₁\[6\]/g₁\[5\]
//! (v_m = z₇/g₁\[5\] of (42)), whose rate is input-free ((45): it is v̇ without
//! the w₂ term, and f_ss at rest). A gyro bias b would offset v_m by −q b, so
//! the estimate is complementary: v̂ = v − q α̇ + LPF_ω_f(q α̇), the encoders' v
//! below ω_f and v_m above it.
//!
//! # The Lyapunov function and its decrease
//!
//! ```text
//! W = k_p ρ_s² (√(1 + ρ²/ρ_s²) − 1) + e_v²/2 + e_ω²/2 + (δ − δ̂)²/(2γ)
//! Ẇ = −k_p μ(ρ) d s(d) − k_e e_v² − k_w e_ω² ≤ 0                          (P2)
//! ```
//!
//! (with (P1): d/dt of the first term is k_p μ d v = k_p μ d (v_d + e_v); the
//! cross terms ±k_p μ d e_v and ±(δ − δ̂) e_v cancel; d s(d) ≥ 0). Both (P1)
//! and (P2) are identities, proven exactly in the audit (`wip-verify`,
//! `parking.*` in `generated/VERIFICATION.md`). What follows for the reduced
//! model while α_r is not saturated and δ̂ not at its bound:
//! - W never increases, so ρ never exceeds the ρ of k_p ρ_s² (√(1 + ρ²/ρ_s²) − 1)
//!   = W(0), and |e_v|, |e_ω|, |δ − δ̂| stay below √(2 W(0)) (times √γ for the last).
//! - Every bounded solution has d, e_v, e_ω → 0 (Barbalat), hence v, θ̇ → 0
//!   and δ̂ → δ; it comes to rest with the goal at d = 0, l = l∞.
//! - The rest points with l∞ ≠ 0 (the goal abeam) are unstable when γ > 0
//!   and k_h l∞²/(l∞² + ρ_p²) > k_ρ: in (d, e_v, δ − δ̂) the linearization
//!   there is [[c, 1, 0], [−k_p μ, −k_e, 1], [0, −γ, 0]] with
//!   c = k_h l∞²/(l∞² + ρ_p²) − k_ρ (e_ω decays on its own), whose determinant
//!   c γ > 0 is the product of its three eigenvalues, so one has a positive
//!   real part; only a set of starts of measure zero ends there. With the
//!   default gains that is every |l∞| > ρ_p √(k_ρ/(k_h − k_ρ)) = 0.71 ρ_p.
//!   Nearer than that the turning fades by design (ρ_p keeps position noise at
//!   the goal from spinning the robot), and a start within it may stop that
//!   far to the side.
//! - With e_v = e_ω = 0 the kinematics give the rate of the heading error
//!   tan ψ = l/d exactly: d/dt (l/d) = −(l/d) [k_h ρ²/(ρ² + ρ_p²) − s(d)/d]   (P3)
//!   with s(d)/d ≤ k_ρ, so it decays exponentially while ρ is well above ρ_p,
//!   and then ρ̇ = −(s(d)/d) ρ cos² ψ: exponential convergence at a rate
//!   approaching k_ρ, not the paper's crawl.
//!
//! # Why the pitch stays small
//!
//! |α_r| ≤ α_max at every sample by construction (the saturation), and the
//! gains keep the demanded acceleration below f_ss(α_max, θ̇) on the
//! documented set-ups so that the saturation, which suspends (P2), is rare
//! and short (counted in [`ParkingStatistics::saturated`]; δ̂ is frozen
//! meanwhile). The filter's step response is monotone, so |α_s| ≤ α_max too,
//! and α follows α_s through the linear lower level α̈ = w₂, whose
//! damping ratio with Table II's gains is 0.80 (1.5 % overshoot). The filter
//! is a third time scale between the two levels (ω_s = 5 rad/s against the
//! lower level's 28.8 rad/s and the outer loop's 0.5 /s): like the lower
//! level, its lag is measured, not covered by the proof.
//!
//! # What is proven and what is measured
//!
//! Proven (exactly, in the audit): (P1), (P2), (P3), |ω_d| ≤ k_h/2, the
//! implemented ω̇_d, and the determinant c γ at the abeam rest points. Proven on
//! paper from them, for the reduced model: the bound on ρ, convergence to rest
//! with d = 0, the instability of the abeam rest points. Only measured (by
//! `wip simulate position`, `position-sweep` and `wip robustness fig7`): that the full model, where
//! α lags α_r and v̇ has the extra terms of (48), behaves like the reduced one
//! (the two levels are a singular perturbation, not a proof), and every figure
//! under noise, bias, delay, saturation and parameter mismatch. The speed
//! estimate v̂ differs from v by a high-passed q α̇; the proof is for the
//! reduced model, where α̇ = 0 and the two agree.

use nalgebra::SVector;
use wip_dynamics::real::convert;
use wip_dynamics::InvalidValue;
use wip_dynamics::{state, Dynamics, Model, Params, Real, State};

use crate::controller::{
    check_measurement, check_period, non_negative, pitch_limit, positive, ControlError,
    ControlOutput, SampledController,
};
use crate::position::pitch_for_acceleration;

/// The gains of the parking law; units on every field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParkingGains<T = f64> {
    /// k_a of (79): pitch stiffness, 1/s².
    pub k_a: T,
    /// k_av of (79): pitch damping, 1/s.
    pub k_av: T,
    /// k_ρ: the approach rate near the goal, 1/s.
    pub approach_rate: T,
    /// v_max: the bound of the reference speed, m/s.
    pub max_speed: T,
    /// k_h: the turning rate towards the line through the goal, 1/s.
    pub turn_rate: T,
    /// ρ_p: the radius within which the turning fades, m.
    pub fade_radius: T,
    /// k_e: the speed-error rate, 1/s.
    pub speed_rate: T,
    /// k_p: the weight of the distance in W, 1/s².
    pub distance_weight: T,
    /// ρ_s: the distance beyond which the pull of W stops growing, m.
    pub distance_scale: T,
    /// k_w: the yaw-rate error rate, 1/s.
    pub yaw_rate: T,
    /// γ: the adaptation gain of δ̂, 1/s.
    pub adaptation: T,
    /// δ_max: the bound of δ̂, as a fraction of f_ss(α_max, 0), in [0, 1).
    pub max_offset_fraction: T,
    /// ω_f: the corner of the speed estimate's complementary filter, rad/s
    /// (below it the estimate is the measured v, above it the momentum speed
    /// v − (g₁\[6\]/g₁\[5\]) α̇).
    pub speed_filter: T,
    /// ω_s: the natural frequency of the critically damped filter that the
    /// pitch reference passes through before the lower level tracks it,
    /// rad/s (it starts at the measured pitch, so the first sample does not
    /// step the reference).
    pub pitch_filter: T,
}

impl ParkingGains<f64> {
    /// The defaults: Table II's lower level (k_a = 828.42 1/s², k_av = 46.05
    /// 1/s), an approach rate of 0.5 /s near the goal, at most 0.3 m/s, turning
    /// at 1.5 /s with a 2 cm fade radius, k_e = 0.6 /s, k_p = 0.02 /s² with
    /// ρ_s = 1 m, k_w = 3 /s, γ = 0.3 /s, δ̂ within 20 % of f_ss(α_max), the
    /// speed filter at 0.2 rad/s and the pitch reference's filter at 5 rad/s.
    /// The linearization at the goal, in (d, e_v, δ − δ̂), has the
    /// characteristic polynomial
    /// s³ + (k_ρ + k_e) s² + (k_ρ k_e + k_p + γ) s + γ k_ρ
    /// = s³ + 1.1 s² + 0.62 s + 0.15, roots −0.46 and −0.32 ± 0.47i;
    /// the tail of Fig. 7's run decays at 0.25 /s (measured from ρ(25 s) to
    /// ρ(35 s)). These gains were chosen on Fig. 7's start (`wip simulate
    /// position`) for the smooth start's goals: a peak torque of 3.27 N m
    /// (the paper law's is 28.72 N m), an effort of 17.8 N² m² s (the paper's
    /// 27.6), ρ < 1 cm from 16.4 s and max |α| = 3.5°. A larger k_p or v_max
    /// spends more effort for a faster approach; a faster pitch filter raises
    /// the peak torque (10 rad/s: about 7 N m), and a slower one lets the
    /// speed loop ring. γ = 0 spends less (12.0) but leaves a gyro bias's
    /// offset of several millimetres.
    #[must_use]
    pub fn default_gains() -> ParkingGains {
        ParkingGains {
            k_a: 828.42,
            k_av: 46.05,
            approach_rate: 0.5,
            max_speed: 0.3,
            turn_rate: 1.5,
            fade_radius: 0.02,
            speed_rate: 0.6,
            distance_weight: 0.02,
            distance_scale: 1.0,
            yaw_rate: 3.0,
            adaptation: 0.3,
            max_offset_fraction: 0.2,
            speed_filter: 0.2,
            pitch_filter: 5.0,
        }
    }

    /// [`ParkingGains::default_gains`] for a robot of another size: the
    /// reference speed's bound times `speed`, the radii times `length`, the
    /// approach's, turning's, speed's and yaw's rates times `rate` and the
    /// distance's weight times `rate`² (the pitch loop's gains, the
    /// adaptation, the bound of δ̂ and the filters kept). With every factor
    /// 1, the defaults exactly.
    #[must_use]
    pub fn scaled(length: f64, speed: f64, rate: f64) -> ParkingGains {
        let defaults = ParkingGains::default_gains();
        ParkingGains {
            approach_rate: defaults.approach_rate * rate,
            max_speed: defaults.max_speed * speed,
            turn_rate: defaults.turn_rate * rate,
            fade_radius: defaults.fade_radius * length,
            speed_rate: defaults.speed_rate * rate,
            distance_weight: defaults.distance_weight * rate * rate,
            distance_scale: defaults.distance_scale * length,
            yaw_rate: defaults.yaw_rate * rate,
            ..defaults
        }
    }
}

impl<T: Real> ParkingGains<T> {
    /// The gains in another precision, each rounded once (to nearest into
    /// f32).
    #[must_use]
    pub fn cast<U: Real>(&self) -> ParkingGains<U> {
        ParkingGains {
            k_a: convert(self.k_a),
            k_av: convert(self.k_av),
            approach_rate: convert(self.approach_rate),
            max_speed: convert(self.max_speed),
            turn_rate: convert(self.turn_rate),
            fade_radius: convert(self.fade_radius),
            speed_rate: convert(self.speed_rate),
            distance_weight: convert(self.distance_weight),
            distance_scale: convert(self.distance_scale),
            yaw_rate: convert(self.yaw_rate),
            adaptation: convert(self.adaptation),
            max_offset_fraction: convert(self.max_offset_fraction),
            speed_filter: convert(self.speed_filter),
            pitch_filter: convert(self.pitch_filter),
        }
    }

    /// Checks every gain; the error names the first invalid one.
    pub fn validate(&self) -> Result<(), ControlError> {
        positive("k_a", self.k_a)?;
        positive("k_av", self.k_av)?;
        positive("approach_rate", self.approach_rate)?;
        positive("max_speed", self.max_speed)?;
        positive("turn_rate", self.turn_rate)?;
        positive("fade_radius", self.fade_radius)?;
        positive("speed_rate", self.speed_rate)?;
        non_negative("distance_weight", self.distance_weight)?;
        positive("distance_scale", self.distance_scale)?;
        positive("yaw_rate", self.yaw_rate)?;
        non_negative("adaptation", self.adaptation)?;
        positive("speed_filter", self.speed_filter)?;
        positive("pitch_filter", self.pitch_filter)?;
        // The filter feeds the lower level, so it must be slower than it: at
        // most the lower level's natural frequency √k_a.
        if self.pitch_filter > self.k_a.sqrt() {
            return Err(ControlError::InvalidSetting(InvalidValue {
                name: "pitch_filter",
                value: self.pitch_filter.to_f64(),
                accepted: "in (0, sqrt(k_a)] rad/s (the lower level's natural frequency)",
            }));
        }
        if !(self.max_offset_fraction.is_finite()
            && self.max_offset_fraction >= T::constant(0.0)
            && self.max_offset_fraction < T::constant(1.0))
        {
            return Err(ControlError::InvalidSetting(InvalidValue {
                name: "max_offset_fraction",
                value: self.max_offset_fraction.to_f64(),
                accepted: "in [0, 1)",
            }));
        }
        Ok(())
    }
}

/// O in the robot's frame: (d, l), d along the heading and l across it (P1).
#[must_use]
pub fn body_frame<T: Real>(state: &State<T>) -> (T, T) {
    let (sin_theta, cos_theta) = state[state::YAW].sin_cos();
    let (x, y) = (state[state::X_O], state[state::Y_O]);
    (x * cos_theta + y * sin_theta, x * sin_theta - y * cos_theta)
}

/// The references and their derivatives at a state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct References<T = f64> {
    /// v_d, m/s.
    pub speed: T,
    /// dv_d/dt along the motion, m/s².
    pub speed_derivative: T,
    /// ω_d, rad/s.
    pub yaw_rate: T,
    /// dω_d/dt along the motion, rad/s².
    pub yaw_rate_derivative: T,
    /// μ(ρ) of W's distance term, dimensionless.
    pub pull: T,
    /// d, m.
    pub along: T,
}

/// Counts of the law's decisions over a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ParkingStatistics {
    /// Updates.
    pub updates: usize,
    /// Updates at which the demanded acceleration exceeded f_ss(α_max, θ̇) and
    /// α_r was saturated at ±α_max (δ̂ frozen).
    pub saturated: usize,
    /// Updates at which δ̂ was at its bound.
    pub offset_at_bound: usize,
    /// Root solves of f_ss(α_r, θ̇) = a that reached the iteration cap.
    pub solver_cap_reached: usize,
    /// The most function evaluations of one root solve.
    pub max_solver_evaluations: usize,
}

/// The parking controller: the law of the module's documentation over the
/// paper's lower level (79).
#[derive(Clone, Debug, PartialEq)]
pub struct ParkingController<M = Model, T = f64> {
    model: M,
    gains: ParkingGains<T>,
    pitch_max: T,
    /// δ_max, m/s².
    max_offset: T,
    /// δ̂, m/s².
    offset: T,
    /// α_r before the filter, rad.
    pitch_reference: T,
    /// The filtered pitch reference α_s and its rate, rad and rad/s; `None`
    /// before the first update, which starts it at the measured pitch.
    smoothed_pitch: Option<(T, T)>,
    /// The complementary filter's state: q α̇ low-passed at ω_f, m/s.
    filtered_pitch_speed: T,
    statistics: ParkingStatistics,
}

impl<T: Real> ParkingController<Model<T>, T> {
    /// The controller on the paper's model; α_max must lie in (0, π/2), and
    /// f_ss(α_max, 0) must be positive (the centre of mass above the axle,
    /// c_z > 0).
    pub fn new(
        params: Params<T>,
        gains: ParkingGains<T>,
        pitch_max: T,
    ) -> Result<ParkingController<Model<T>, T>, ControlError> {
        ParkingController::with_model(Model::new(&params)?, gains, pitch_max)
    }
}

impl<T: Real, M: Dynamics<T>> ParkingController<M, T> {
    /// The controller on `model`; α_max must lie in (0, π/2), and
    /// f_ss(α_max, 0) must be positive (the centre of mass above the axle,
    /// c_z > 0).
    pub fn with_model(
        model: M,
        gains: ParkingGains<T>,
        pitch_max: T,
    ) -> Result<ParkingController<M, T>, ControlError> {
        gains.validate()?;
        pitch_limit("alpha_max", pitch_max)?;
        let acceleration_limit = model.f_ss(pitch_max, T::constant(0.0));
        if !(acceleration_limit.is_finite() && acceleration_limit > T::constant(0.0)) {
            return Err(ControlError::InvalidSetting(InvalidValue {
                name: "c_z",
                value: model.general_params().c_z.to_f64(),
                accepted:
                    "> 0 m (f_ss(α_max, 0) must be positive for the pitch to accelerate the robot)",
            }));
        }
        Ok(ParkingController {
            model,
            gains,
            pitch_max,
            max_offset: gains.max_offset_fraction * acceleration_limit,
            offset: T::constant(0.0),
            pitch_reference: T::constant(0.0),
            smoothed_pitch: None,
            filtered_pitch_speed: T::constant(0.0),
            statistics: ParkingStatistics::default(),
        })
    }

    /// The counts of the law's decisions so far.
    #[must_use]
    pub fn statistics(&self) -> ParkingStatistics {
        self.statistics
    }

    /// δ̂, the estimated acceleration offset, m/s².
    #[must_use]
    pub fn acceleration_offset(&self) -> T {
        self.offset
    }

    /// The references v_d, ω_d and their derivatives along the motion, for
    /// the speed `speed` (m/s; the estimate of [`ParkingController::update`],
    /// or the state's v).
    #[must_use]
    pub fn references(&self, state: &State<T>, speed: T) -> References<T> {
        let g = &self.gains;
        let (along, across) = body_frame(state);
        let yaw_rate = state[state::YAW_RATE];
        let scaled = g.approach_rate * along / g.max_speed;
        let root = (T::constant(1.0) + scaled * scaled).sqrt();
        let along_rate = speed - yaw_rate * across; // (P1)
        let across_rate = yaw_rate * along; // (P1)
                                            // s(d) and s′(d) = k_ρ / (1 + (k_ρ d / v_max)²)^(3/2).
        let reference_speed = -g.approach_rate * along / root;
        let slope = g.approach_rate / (root * root * root);
        let squared = along * along + across * across;
        let denominator = squared + g.fade_radius * g.fade_radius;
        let reference_yaw_rate = -g.turn_rate * along * across / denominator;
        let d_along = -g.turn_rate
            * across
            * (across * across - along * along + g.fade_radius * g.fade_radius)
            / (denominator * denominator);
        let d_across = -g.turn_rate
            * along
            * (along * along - across * across + g.fade_radius * g.fade_radius)
            / (denominator * denominator);
        let pull = T::constant(1.0)
            / (T::constant(1.0) + squared / (g.distance_scale * g.distance_scale)).sqrt();
        References {
            speed: reference_speed,
            speed_derivative: -slope * along_rate,
            yaw_rate: reference_yaw_rate,
            yaw_rate_derivative: d_along * along_rate + d_across * across_rate,
            pull,
            along,
        }
    }

    /// W of (P2) without its last term (δ is unknown): k_p ρ_s² (√(1 + ρ²/ρ_s²) − 1)
    /// + e_v²/2 + e_ω²/2, m²/s².
    #[must_use]
    pub fn lyapunov(&self, state: &State<T>) -> T {
        let g = &self.gains;
        let r = self.references(state, state[state::SPEED]);
        let squared = state[state::X_O] * state[state::X_O] + state[state::Y_O] * state[state::Y_O];
        let scale = g.distance_scale * g.distance_scale;
        let speed_error = state[state::SPEED] - r.speed;
        let yaw_error = state[state::YAW_RATE] - r.yaw_rate;
        g.distance_weight * scale * ((T::constant(1.0) + squared / scale).sqrt() - T::constant(1.0))
            + speed_error * speed_error / T::constant(2.0)
            + yaw_error * yaw_error / T::constant(2.0)
    }
}

impl<T: Real, M: Dynamics<T>> SampledController<T> for ParkingController<M, T> {
    fn update(
        &mut self,
        time: f64,
        state: &State<T>,
        period: T,
    ) -> Result<ControlOutput<T>, ControlError> {
        check_measurement(time, state)?;
        check_period(period)?;
        let g = self.gains;
        let (pitch, pitch_rate, yaw_rate) = (
            state[state::PITCH],
            state[state::PITCH_RATE],
            state[state::YAW_RATE],
        );
        // The speed estimate: the momentum speed v_m = v − q α̇ (q = g₁[6]/g₁[5],
        // v_m = z₇/g₁[5] of (42)), whose derivative has no w₂ term, so that the
        // outer loop does not feed back the wheels' fast counter-motion that
        // tips the body (the non-minimum-phase response of v to w₂); plus
        // q α̇ low-passed at ω_f, so that at low frequency the estimate is the
        // encoders' v and a gyro bias does not offset it.
        let (g15, g16) = self.model.g1_pitch_and_speed(pitch);
        let pitch_speed = g16 / g15 * pitch_rate;
        let speed = state[state::SPEED] - pitch_speed + self.filtered_pitch_speed;
        let blend = T::constant(1.0) - (-g.speed_filter * period).exp();
        self.filtered_pitch_speed += blend * (pitch_speed - self.filtered_pitch_speed);
        let r = self.references(state, speed);
        let speed_error = speed - r.speed;
        let yaw_error = yaw_rate - r.yaw_rate;
        let demand = r.speed_derivative
            - g.speed_rate * speed_error
            - g.distance_weight * r.pull * r.along
            - self.offset;
        let w1 = r.yaw_rate_derivative - g.yaw_rate * yaw_error;
        let limit = self.model.f_ss(self.pitch_max, yaw_rate).abs();
        self.statistics.updates += 1;
        if demand.abs() > limit {
            self.statistics.saturated += 1;
            self.pitch_reference = self.pitch_max.copysign(demand);
        } else {
            let statistics = &mut self.statistics;
            self.pitch_reference = pitch_for_acceleration(
                &self.model,
                demand,
                yaw_rate,
                self.pitch_max,
                self.pitch_reference,
                (
                    &mut statistics.solver_cap_reached,
                    &mut statistics.max_solver_evaluations,
                ),
            );
            // δ̂̇ = γ e_v, projected onto |δ̂| ≤ δ_max; frozen while saturated.
            let next = self.offset + g.adaptation * speed_error * period;
            self.offset = next.clamp(-self.max_offset, self.max_offset);
            if self.offset.abs() >= self.max_offset && g.adaptation > T::constant(0.0) {
                self.statistics.offset_at_bound += 1;
            }
        }
        // The pitch reference passes through a critically damped filter,
        // α̈_s = ω_s² (α_r − α_s) − 2 ω_s α̇_s, started at the measured pitch and
        // at rest, so that no sample steps the reference the lower level
        // tracks, and the filter's monotone step response keeps |α_s| ≤ α_max.
        let (smoothed, smoothed_rate) = self.smoothed_pitch.unwrap_or((pitch, T::constant(0.0)));
        let omega = g.pitch_filter;
        let smoothed_acceleration = omega * omega * (self.pitch_reference - smoothed)
            - T::constant(2.0) * omega * smoothed_rate;
        // (79), tracking α_s with its rate and acceleration fed forward:
        // the error α − α_s obeys (79)'s α̈ = −k_av α̇ − k_a α.
        let w2 = smoothed_acceleration
            - g.k_av * (pitch_rate - smoothed_rate)
            - g.k_a * (pitch - smoothed);
        // The filter's exact step with α_r held: e = α_s − α_r evolves as
        // e(t) = (e₀ + (ė₀ + ω_s e₀) t) e^(−ω_s t).
        let error = smoothed - self.pitch_reference;
        let slope = smoothed_rate + omega * error;
        let decay = (-omega * period).exp();
        self.smoothed_pitch = Some((
            self.pitch_reference + (error + slope * period) * decay,
            (smoothed_rate - omega * slope * period) * decay,
        ));
        let torques = self
            .model
            .torques_from_w(state, &SVector::<T, 2>::new(w1, w2));
        if !torques.iter().all(|t| t.is_finite()) {
            return Err(ControlError::NonFiniteTorques { time });
        }
        Ok(ControlOutput {
            torques,
            pitch_reference: smoothed,
        })
    }
}
