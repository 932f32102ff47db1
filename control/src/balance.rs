//! The balance point found online: a slow estimate of the pitch the design
//! model must add to the measured pitch, for a robot whose centre of mass is
//! not where the design puts it (c_x ≠ 0) or whose IMU is mounted a degree
//! or two off. Either makes the robot "keep leaning more and more forward":
//! the controller holds what it believes is upright, the body is not at its
//! balance, and the wheels accelerate to hold it.
//!
//! # The estimate
//!
//! The momentum speed m = v − q(α) α̇, q = g₁\[6\]/g₁\[5\] (z₇/g₁\[5\] of (42)),
//! has a rate free of the input ((45)): for the reduced model (13),
//!
//! ```text
//! ṁ = F(α, α̇, θ̇) = f₂[v̇] − q(α) f₂[α̈] − q′(α) α̇²
//! ```
//!
//! whatever the torques (the two wheels' columns of g both satisfy
//! g[v̇] = q g[α̈]). If the plant's pitch is the corrected pitch α + β̂ plus
//! an error β − β̂, the measured ṁ is F(α + β) ≈ F(α + β̂) + F_α (β − β̂).
//! The estimate follows
//!
//! ```text
//! β̂̇ = k (ṁ − F(α + β̂, α̇, θ̇)) / F_α,     |β̂| ≤ β_max
//! ```
//!
//! so that β − β̂ decays at the rate k. Sampled, ṁ is never differenced: each
//! update adds k (Δm − T F̄)/F_α with F̄ the trapezoid of F over the sample, so
//! that the speed's noise enters β̂ once (k σ_v/F_α), not once per sample.
//! The controller is given the measurement with its pitch corrected by β̂.
//!
//! Generic over [`Real`] and the model; no allocation; per update four
//! evaluations of f₂ and twelve of g₁ (F at the corrected pitch, at ± a
//! step for F_α, and again at the updated correction for the next sample).

use wip_dynamics::{state, Dynamics, InvalidValue, Real, State};

/// The balance-point estimate's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BalanceSettings<T = f64> {
    /// k: the rate at which the error decays, 1/s, in (0, 10].
    pub rate: T,
    /// β_max: the largest correction, rad, in (0, 0.5].
    pub max_offset: T,
}

impl<T: Real> Default for BalanceSettings<T> {
    /// k = 0.3/s (a 3 s time constant, slower than any balancing loop) and
    /// β_max = 0.2 rad (11°).
    fn default() -> BalanceSettings<T> {
        BalanceSettings {
            rate: T::constant(0.3),
            max_offset: T::constant(0.2),
        }
    }
}

/// The balance-point estimate on the design model `M`.
#[derive(Clone, Copy, Debug)]
pub struct BalancePoint<M, T: Real = f64> {
    model: M,
    settings: BalanceSettings<T>,
    offset: T,
    /// The momentum speed and its rate at the last update, at the corrected
    /// pitch.
    last: Option<(T, T)>,
}

/// The pitch step of the finite differences of q and F, rad.
const STEP: f64 = 1e-3;

impl<M: Dynamics<T>, T: Real> BalancePoint<M, T> {
    /// The estimate, starting at β̂ = 0; the error names a setting out of
    /// its range.
    pub fn new(model: M, settings: BalanceSettings<T>) -> Result<BalancePoint<M, T>, InvalidValue> {
        let rate = settings.rate.to_f64();
        if !(rate > 0.0 && rate <= 10.0) {
            return Err(InvalidValue {
                name: "balance_rate",
                value: rate,
                accepted: "in (0, 10] 1/s",
            });
        }
        let max = settings.max_offset.to_f64();
        if !(max > 0.0 && max <= 0.5) {
            return Err(InvalidValue {
                name: "balance_max_offset",
                value: max,
                accepted: "in (0, 0.5] rad",
            });
        }
        Ok(BalancePoint {
            model,
            settings,
            offset: T::zero(),
            last: None,
        })
    }

    /// β̂, the correction added to the measured pitch, rad.
    pub fn offset(&self) -> T {
        self.offset
    }

    /// q(α) = g₁[6]/g₁[5].
    fn q(&self, pitch: T) -> T {
        let (pitch_row, speed_row) = self.model.g1_pitch_and_speed(pitch);
        speed_row / pitch_row
    }

    /// (m, F) at `x`.
    fn momentum(&self, x: &State<T>) -> (T, T) {
        let pitch = x[state::PITCH];
        let pitch_rate = x[state::PITCH_RATE];
        let h = T::constant(STEP);
        let q = self.q(pitch);
        let q_slope = (self.q(pitch + h) - self.q(pitch - h)) / (h + h);
        let drift = self.model.f2(x);
        let rate = drift[1] - q * drift[0] - q_slope * pitch_rate * pitch_rate;
        (x[state::SPEED] - q * pitch_rate, rate)
    }

    /// The measurement with its pitch corrected, after advancing the
    /// estimate by the sample that ended at it (`period` s long).
    pub fn correct(&mut self, measurement: &State<T>, period: T) -> State<T> {
        let mut x = *measurement;
        x[state::PITCH] += self.offset;
        if let Some((last_momentum, last_rate)) = self.last {
            let (momentum, rate) = self.momentum(&x);
            let h = T::constant(STEP);
            let mut up = x;
            up[state::PITCH] += h;
            let mut down = x;
            down[state::PITCH] -= h;
            let slope = (self.momentum(&up).1 - self.momentum(&down).1) / (h + h);
            let residual =
                momentum - last_momentum - period * (last_rate + rate) / T::constant(2.0);
            let next = self.offset + self.settings.rate * residual / slope;
            // A slope of no use (not finite, or the model's F flat in α) or
            // a residual that is not finite leaves the estimate as it was.
            if next.to_f64().is_finite() {
                let max = self.settings.max_offset;
                self.offset = next.clamp(-max, max);
            }
            x[state::PITCH] = measurement[state::PITCH] + self.offset;
        }
        self.last = Some(self.momentum(&x));
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wip_dynamics::{Model, Params, Torques};

    #[test]
    fn the_momentum_speeds_rate_is_free_of_the_torques() {
        let model = Model::<f64>::new(&Params::table_i()).unwrap();
        let estimate = BalancePoint::new(model, BalanceSettings::default()).unwrap();
        let mut x = State::zeros();
        x[state::PITCH] = 0.1;
        x[state::PITCH_RATE] = 0.4;
        x[state::SPEED] = 0.5;
        x[state::YAW_RATE] = 0.2;
        let (_, rate) = estimate.momentum(&x);
        // d/dt (v − q α̇) from the dynamics at two different torques.
        for torques in [Torques::zeros(), Torques::new(5.0, -2.0)] {
            let dx = model.state_derivative(&x, &torques);
            let h = 1e-6_f64;
            let q_slope = (estimate.q(0.1 + h) - estimate.q(0.1 - h)) / (2.0 * h);
            let exact = dx[state::SPEED]
                - estimate.q(0.1) * dx[state::PITCH_RATE]
                - q_slope * x[state::PITCH_RATE] * x[state::PITCH_RATE];
            assert!((exact - rate).abs() < 1e-6, "{exact} vs {rate}");
        }
    }

    /// A robot resting at a balance point 2° off the design's: its state is
    /// constant, so Δm = 0 and the estimate must move until the design's F
    /// vanishes at the corrected pitch.
    fn converges_on_a_robot_at_rest_off_its_design_balance<T: Real>(tolerance: f64) {
        let model = Model::<f64>::new(&Params::table_i()).unwrap().cast::<T>();
        let mut estimate = BalancePoint::new(model, BalanceSettings::default()).unwrap();
        let balance = 2f64.to_radians();
        let mut x = State::<T>::zeros();
        x[state::PITCH] = T::constant(balance);
        let period = T::constant(0.002);
        let mut corrected = x;
        // 60 s: eighteen time constants of k = 0.3/s (e^-18 of the error left).
        for _ in 0..30_000 {
            corrected = estimate.correct(&x, period);
        }
        let offset = estimate.offset().to_f64();
        assert!(
            (offset + balance).abs() < tolerance,
            "{}: estimate {offset} against {}",
            T::NAME,
            -balance
        );
        assert!(corrected[state::PITCH].to_f64().abs() < tolerance);
    }

    #[test]
    fn the_estimate_finds_a_balance_point_off_the_design_in_f64_and_f32() {
        converges_on_a_robot_at_rest_off_its_design_balance::<f64>(1e-6);
        converges_on_a_robot_at_rest_off_its_design_balance::<f32>(1e-4);
    }

    #[test]
    fn settings_out_of_range_are_refused_by_name() {
        let model = Model::<f64>::new(&Params::table_i()).unwrap();
        let bad = BalancePoint::new(
            model,
            BalanceSettings {
                rate: 0.0,
                max_offset: 0.2,
            },
        );
        assert_eq!(bad.unwrap_err().name, "balance_rate");
        let bad = BalancePoint::new(
            model,
            BalanceSettings {
                rate: 0.3,
                max_offset: 1.0,
            },
        );
        assert_eq!(bad.unwrap_err().name, "balance_max_offset");
    }
}
