//! The position controller of Section VI: it drives the axle's midpoint O to the
//! origin. In the polar coordinates (59)–(60) of O, a higher level sets the yaw
//! input w₁ by (62) and the pitch reference α_r by solving (63) on the monotone
//! f_ss(α, θ̇) of (61), with V_Σ of (74); a lower level (79) tracks α_r.

use wip_dynamics::real::convert;
use wip_dynamics::InvalidValue;
use wip_dynamics::{f_ss, state, Dynamics, Model, Params, Real, State};

use crate::controller::{
    check_measurement, check_period, non_negative, pitch_limit, positive, ControlError,
    ControlOutput, SampledController,
};

/// The gains of (62), (63), (74) and (79), and the pitch-rate threshold ε.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionGains<T = f64> {
    /// k_a of (79): pitch stiffness, 1/s².
    pub k_a: T,
    /// k_av of (79): pitch damping, 1/s.
    pub k_av: T,
    /// k_w of (62): yaw damping, 1/s.
    pub k_w: T,
    /// Nominal k_v of (63): speed damping, 1/s; reduced at an instant when the
    /// nominal value makes (63) infeasible (Section VI-B).
    pub k_v: T,
    /// k_Σ of (74), 1/s² (V_Σ is in m²/s²).
    pub k_sigma: T,
    /// σ of (74), > 1, dimensionless.
    pub sigma: T,
    /// ε of Section VI-D: the higher level runs only when |α̇| ≤ ε, rad/s.
    pub epsilon: T,
}

impl<T: Real> PositionGains<T> {
    /// The same in another precision, each field rounded once (to nearest
    /// into f32).
    #[must_use]
    pub fn cast<U: Real>(&self) -> PositionGains<U> {
        PositionGains {
            k_a: convert(self.k_a),
            k_av: convert(self.k_av),
            k_w: convert(self.k_w),
            k_v: convert(self.k_v),
            k_sigma: convert(self.k_sigma),
            sigma: convert(self.sigma),
            epsilon: convert(self.epsilon),
        }
    }

    /// Table II's gains (k_a = 828.42, k_av = 46.05, k_w = 0.2, nominal
    /// k_v = 0.6, ε = 0.001 rad/s) with the k_Σ and σ of (74), which the paper
    /// leaves open.
    #[must_use]
    pub fn table_ii(k_sigma: T, sigma: T) -> PositionGains<T> {
        PositionGains {
            k_a: T::constant(828.42),
            k_av: T::constant(46.05),
            k_w: T::constant(0.2),
            k_v: T::constant(0.6),
            k_sigma,
            sigma,
            epsilon: T::constant(0.001),
        }
    }

    /// Checks every gain; the error names the first invalid one.
    pub fn validate(&self) -> Result<(), ControlError> {
        positive("k_a", self.k_a)?;
        positive("k_av", self.k_av)?;
        positive("k_w", self.k_w)?;
        non_negative("k_v", self.k_v)?;
        positive("k_sigma", self.k_sigma)?;
        if !(self.sigma.is_finite() && self.sigma > T::constant(1.0)) {
            return Err(ControlError::InvalidSetting(InvalidValue {
                name: "sigma",
                value: self.sigma.to_f64(),
                accepted: "finite and > 1",
            }));
        }
        positive("epsilon", self.epsilon)
    }
}

/// Ξ_m / (k_Σ ρ_m) of (78): the largest |(3ξ² + 2σξ − 1)/(σ + ξ)²| over
/// ξ ∈ [−1, 1]. Its derivative vanishes only at ξ_m = −(σ² + 1)/(2σ), and
/// |ξ_m| > 1 for every σ > 1, so the maximum is at an end: at ξ = −1 it is
/// 2/(σ − 1), at ξ = 1 it is 2/(σ + 1). For σ = 2, Ξ_m = 2ρ_m as the paper says.
#[must_use]
pub fn radial_factor_bound<T: Real>(sigma: T) -> T {
    T::constant(2.0) / (sigma - T::constant(1.0))
}

/// The largest k_Σ for which (63) has a solution |α_r| ≤ α_max at v = 0 and
/// θ̇ = 0 whenever ρ ≤ ρ_m: Ξ_m ≤ f_max, i.e. k_Σ ≤ f_max / (ρ_m · 2/(σ − 1)),
/// with f_max = f_ss(α_max, 0).
///
/// The paper prints "K_Σ ≥ f_max/Ξ_m", which contradicts its purpose: Ξ_m
/// grows with k_Σ, so feasibility bounds k_Σ from above.
#[must_use]
pub fn largest_feasible_k_sigma<T: Real>(
    params: &Params<T>,
    pitch_max: T,
    sigma: T,
    rho_max: T,
) -> T {
    let largest =
        f_ss(params, pitch_max, T::constant(0.0)) / (rho_max * radial_factor_bound(sigma));
    // As in `largest_feasible_k_sigma_for`: capped at the largest setting.
    largest.min(T::constant(crate::controller::MAX_SETTING))
}

/// [`largest_feasible_k_sigma`] on any model (f_max = f_ss(α_max, 0) of
/// `model`).
#[must_use]
pub fn largest_feasible_k_sigma_for<T: Real, M: Dynamics<T>>(
    model: &M,
    pitch_max: T,
    sigma: T,
    rho_max: T,
) -> T {
    let largest = model.f_ss(pitch_max, T::constant(0.0)) / (rho_max * radial_factor_bound(sigma));
    // A start at (or next to) the goal makes ρ_max tiny and the rule's k_Σ
    // grow without bound: every k_Σ up to it is feasible, so the largest
    // accepted setting is.
    largest.min(T::constant(crate::controller::MAX_SETTING))
}

/// The polar coordinates (ρ, φ) of O (59): ρ = |O|, φ its polar angle, so that
/// ρ̇ = v cos(θ − φ) and φ̇ = v sin(θ − φ)/ρ as in (60). φ = 0 at ρ = 0.
#[must_use]
pub fn polar<T: Real>(state: &State<T>) -> (T, T) {
    let rho = state[state::X_O].hypot(state[state::Y_O]);
    let phi = if rho > T::constant(0.0) {
        state[state::Y_O].atan2(state[state::X_O])
    } else {
        T::constant(0.0)
    };
    (rho, phi)
}

/// ρ, sin(θ − φ) and ξ = cos(θ − φ) from x_o, y_o and θ without computing φ:
/// cos(θ − φ) = (x_o cos θ + y_o sin θ)/ρ and sin(θ − φ) = (x_o sin θ − y_o cos θ)/ρ.
fn relative_heading<T: Real>(state: &State<T>) -> (T, T, T) {
    let (x, y) = (state[state::X_O], state[state::Y_O]);
    let rho = (x * x + y * y).sqrt();
    let (sin_theta, cos_theta) = state[state::YAW].sin_cos();
    if rho > T::constant(0.0) {
        (
            rho,
            (x * sin_theta - y * cos_theta) / rho,
            (x * cos_theta + y * sin_theta) / rho,
        )
    } else {
        (T::constant(0.0), sin_theta, cos_theta)
    }
}

/// Counts of the higher level's decisions over a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PositionStatistics {
    /// Samples at which the higher level ran (|α̇| ≤ ε).
    pub updates: usize,
    /// Samples at which it held its last output (|α̇| > ε).
    pub holds: usize,
    /// Updates at which the nominal k_v was reduced to keep |α_r| ≤ α_max.
    pub reduced_k_v: usize,
    /// Updates at which even k_v = 0 was infeasible (ρ > ρ_m) and α_r was
    /// saturated at ±α_max.
    pub saturated: usize,
    /// Root solves of (63) that reached the iteration cap
    /// ([`MAX_SOLVER_ITERATIONS`]); each returned the midpoint of its last
    /// bracket, which still contains the root.
    pub solver_cap_reached: usize,
    /// The most function evaluations one root solve took.
    pub max_solver_evaluations: usize,
}

/// The most secant or bisection steps of one root solve of (63). Bisection
/// alone halves the bracket [−α_max, α_max] (at most π rad wide) below the
/// 1e-13 rad tolerance in 45 steps, and a secant step is taken only inside the
/// bracket, which shrinks at every step, so 60 steps are never needed on a
/// monotone f_ss; the cap bounds the work of one update all the same.
pub const MAX_SOLVER_ITERATIONS: usize = 60;

/// The two-level position controller of Section VI.
#[derive(Clone, Debug, PartialEq)]
pub struct PositionController<M = Model, T = f64> {
    /// The model with its parameter-only values precomputed (the same
    /// numbers as the free functions, bit for bit, with less work per call).
    model: M,
    gains: PositionGains<T>,
    pitch_max: T,
    yaw_input: T,
    pitch_reference: T,
    statistics: PositionStatistics,
}

impl<T: Real> PositionController<Model<T>, T> {
    /// The controller on the paper's model; α_max must lie in (0, π/2).
    pub fn new(
        params: Params<T>,
        gains: PositionGains<T>,
        pitch_max: T,
    ) -> Result<PositionController<Model<T>, T>, ControlError> {
        PositionController::with_model(Model::new(&params)?, gains, pitch_max)
    }
}

impl<T: Real, M: Dynamics<T>> PositionController<M, T> {
    /// The controller on `model`; α_max must lie in (0, π/2).
    pub fn with_model(
        model: M,
        gains: PositionGains<T>,
        pitch_max: T,
    ) -> Result<PositionController<M, T>, ControlError> {
        gains.validate()?;
        pitch_limit("alpha_max", pitch_max)?;
        Ok(PositionController {
            model,
            gains,
            pitch_max,
            yaw_input: T::constant(0.0),
            pitch_reference: T::constant(0.0),
            statistics: PositionStatistics::default(),
        })
    }

    /// The counts of the higher level's decisions so far.
    #[must_use]
    pub fn statistics(&self) -> PositionStatistics {
        self.statistics
    }

    /// V_Σ of (74): k_Σ ρ² / (σ + cos(θ − φ)), m²/s².
    #[must_use]
    pub fn potential(&self, state: &State<T>) -> T {
        let (rho, _, xi) = relative_heading(state);
        self.gains.k_sigma * rho * rho / (self.gains.sigma + xi)
    }

    /// V of (65): V_Σ + v²/2 + θ̇²/2.
    #[must_use]
    pub fn lyapunov(&self, state: &State<T>) -> T {
        self.potential(state)
            + state[state::SPEED] * state[state::SPEED] / T::constant(2.0)
            + state[state::YAW_RATE] * state[state::YAW_RATE] / T::constant(2.0)
    }

    /// The potential's terms of the higher level, in closed form ((75), (76)):
    /// (∂V_Σ/∂θ, and the right-hand side of (63) without its −k_v v term, negated):
    /// ∂V_Σ/∂θ = k_Σ ρ² sin(θ−φ)/(σ+ξ)², and
    /// ∂V_Σ/∂ρ cos(θ−φ) + ∂V_Σ/∂φ sin(θ−φ)/ρ = k_Σ ρ (3ξ² + 2σξ − 1)/(σ+ξ)², ξ = cos(θ−φ).
    #[must_use]
    pub fn potential_terms(&self, state: &State<T>) -> (T, T) {
        let (rho, sin_relative, xi) = relative_heading(state);
        let (k, sigma) = (self.gains.k_sigma, self.gains.sigma);
        let denominator = (sigma + xi) * (sigma + xi);
        let d_theta = k * rho * rho * sin_relative / denominator; // (75)
        let radial = k
            * rho
            * (T::constant(3.0) * xi * xi + T::constant(2.0) * sigma * xi - T::constant(1.0))
            / denominator; // (76)
        (d_theta, radial)
    }

    /// Solves (63) for α_r with the feasibility rule of Section VI-B, given the
    /// potential's radial term of (76); counts reductions of k_v and saturations.
    fn pitch_reference_for(&mut self, state: &State<T>, radial: T) -> T {
        let (speed, yaw_rate) = (state[state::SPEED], state[state::YAW_RATE]);
        let demand = -radial; // (63) at k_v = 0.
        let limit = self.model.f_ss(self.pitch_max, yaw_rate).abs();
        let nominal = demand - self.gains.k_v * speed;
        let target = if nominal.abs() <= limit {
            nominal
        } else if demand.abs() <= limit {
            // The largest k_v in [0, nominal] with |demand − k_v v| ≤ limit: the
            // limit of the paper's iterative reduction of k_v.
            self.statistics.reduced_k_v += 1;
            let k_v = if speed > T::constant(0.0) {
                (demand + limit) / speed
            } else {
                (demand - limit) / speed
            };
            demand - k_v.clamp(T::constant(0.0), self.gains.k_v) * speed
        } else {
            self.statistics.saturated += 1;
            return self.pitch_max.copysign(demand);
        };
        let statistics = &mut self.statistics;
        pitch_for_acceleration(
            &self.model,
            target,
            yaw_rate,
            self.pitch_max,
            self.pitch_reference,
            (
                &mut statistics.solver_cap_reached,
                &mut statistics.max_solver_evaluations,
            ),
        )
    }
}

/// The pitch α_r in [−α_max, α_max] with f_ss(α_r, θ̇) = `target` (the nearer
/// end when the target is out of reach), by [`solve_monotone`] from `guess`
/// (the last sample's α_r); counts a solve that reached the iteration cap and
/// the most evaluations of one solve in `counts`. Both position controllers
/// set their pitch reference with it.
pub(crate) fn pitch_for_acceleration<T: Real, M: Dynamics<T>>(
    model: &M,
    target: T,
    yaw_rate: T,
    pitch_max: T,
    guess: T,
    (cap_reached, max_evaluations): (&mut usize, &mut usize),
) -> T {
    let solution = solve_monotone(
        |a| model.f_ss(a, yaw_rate) - target,
        -pitch_max,
        pitch_max,
        guess,
    );
    if !solution.converged {
        *cap_reached += 1;
    }
    *max_evaluations = (*max_evaluations).max(solution.evaluations);
    solution.root
}

/// The result of [`solve_monotone`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Solution<T = f64> {
    /// The root, or the midpoint of the last bracket at the cap.
    pub(crate) root: T,
    /// How many times the function was evaluated.
    pub(crate) evaluations: usize,
    /// False when the iteration cap was reached.
    pub(crate) converged: bool,
}

/// The root of an increasing function on [low, high], or (to within 1e-13)
/// the nearer end when the root lies outside: secant steps from `guess`, kept inside a bracket
/// that shrinks with every evaluation, with bisection whenever a secant step
/// would leave it, at most [`MAX_SOLVER_ITERATIONS`] steps. From the last
/// sample's α_r it takes three to five evaluations.
pub(crate) fn solve_monotone<T: Real>(
    f: impl Fn(T) -> T,
    low: T,
    high: T,
    guess: T,
) -> Solution<T> {
    let done = |root: T, evaluations: usize| Solution {
        root,
        evaluations,
        converged: true,
    };
    let (mut a, mut b) = (low, high);
    let mut x0 = guess.clamp(low, high);
    let mut f0 = f(x0);
    if f0 == T::constant(0.0) {
        return done(x0, 1);
    }
    if f0 < T::constant(0.0) {
        a = x0
    } else {
        b = x0
    }
    let mut x1 = if f0 < T::constant(0.0) {
        (x0 + T::constant(1e-4)).min(high)
    } else {
        (x0 - T::constant(1e-4)).max(low)
    };
    for iteration in 0..MAX_SOLVER_ITERATIONS {
        let f1 = f(x1);
        let evaluations = iteration + 2;
        if f1 == T::constant(0.0) {
            return done(x1, evaluations);
        }
        if f1 < T::constant(0.0) {
            a = a.max(x1)
        } else {
            b = b.min(x1)
        }
        let secant = if f1 != f0 {
            x1 - f1 * (x1 - x0) / (f1 - f0)
        } else {
            T::constant(f64::NAN)
        };
        let next = if secant > a && secant < b {
            secant
        } else {
            (a + b) / T::constant(2.0)
        };
        if (next - x1).abs() < T::constant(1e-13) || b - a < T::constant(1e-13) {
            return done(next, evaluations);
        }
        (x0, f0, x1) = (x1, f1, next);
    }
    Solution {
        root: (a + b) / T::constant(2.0),
        evaluations: MAX_SOLVER_ITERATIONS + 1,
        converged: false,
    }
}

impl<T: Real, M: Dynamics<T>> SampledController<T> for PositionController<M, T> {
    fn update(
        &mut self,
        time: f64,
        state: &State<T>,
        period: T,
    ) -> Result<ControlOutput<T>, ControlError> {
        check_measurement(time, state)?;
        check_period(period)?;
        let (pitch, pitch_rate, yaw_rate) = (
            state[state::PITCH],
            state[state::PITCH_RATE],
            state[state::YAW_RATE],
        );
        // Section VI-D: the higher level runs only when |α̇| ≤ ε (the OCR lost
        // the dot; Table II gives ε in rad/s) and holds its output otherwise;
        // it always runs at the first sample, which has nothing to hold.
        if self.statistics.updates == 0 || pitch_rate.abs() <= self.gains.epsilon {
            let (d_theta, radial) = self.potential_terms(state);
            self.yaw_input = -d_theta - self.gains.k_w * yaw_rate; // (62)
            self.pitch_reference = self.pitch_reference_for(state, radial); // (63)
            self.statistics.updates += 1;
        } else {
            self.statistics.holds += 1;
        }
        // (79), with the pitch rate in the damping term (the OCR lost its dot).
        let w2 = -self.gains.k_av * pitch_rate - self.gains.k_a * (pitch - self.pitch_reference);
        let torques = self
            .model
            .torques_from_w(state, &nalgebra::SVector::<T, 2>::new(self.yaw_input, w2));
        if !torques.iter().all(|t| t.is_finite()) {
            return Err(ControlError::NonFiniteTorques { time });
        }
        Ok(ControlOutput {
            torques,
            pitch_reference: self.pitch_reference,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::solve_monotone;

    #[test]
    fn solve_monotone_finds_the_root_or_the_nearer_end() {
        let f = |x: f64| x * x * x + x - 0.5;
        for guess in [-1.0, 0.0, 0.3, 1.0] {
            let solution = solve_monotone(f, -1.0, 1.0, guess);
            assert!(
                solution.converged && solution.evaluations <= 12,
                "guess {guess}: {solution:?}"
            );
            assert!(
                f(solution.root).abs() < 1e-12,
                "guess {guess}: f({}) = {}",
                solution.root,
                f(solution.root)
            );
        }
        assert!((solve_monotone(|x: f64| x - 5.0, -1.0, 1.0, 0.0).root - 1.0).abs() < 1e-12);
        assert!((solve_monotone(|x: f64| x + 5.0, -1.0, 1.0, 0.0).root + 1.0).abs() < 1e-12);
    }

    #[test]
    fn solve_monotone_stops_at_the_cap_and_says_so() {
        // A step function has no root a secant can find: bisection alone
        // narrows the bracket, and a function that is never zero and jumps at an
        // irrational point keeps it from meeting the tolerance early.
        let jump = core::f64::consts::FRAC_1_SQRT_2 / 3.0;
        let solution = solve_monotone(|x| if x < jump { -1.0 } else { 1.0 }, -1e6, 1e6, 0.0);
        assert!(!solution.converged, "{solution:?}");
        assert_eq!(solution.evaluations, super::MAX_SOLVER_ITERATIONS + 1);
        assert!((solution.root - jump).abs() < 1e-6, "{solution:?}");
    }
}
