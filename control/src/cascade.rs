//! The cascaded PID that hobby balancing robots run (Pololu's Balboa
//! example, most Arduino and ESP32 balancers): no model at run time, two
//! loops one inside the other, and a heading loop beside them.
//!
//! - **Speed loop** (outer, PI): the encoders' speed low-passed over
//!   `speed_filter` s, its error e_v = v_d − v̄ turned into a pitch reference
//!   α_ref = k_vp e_v + k_vi ∫e_v, limited to ±`pitch_limit` (to speed up,
//!   lean forward).
//! - **Angle loop** (inner, PID with the gyro as its D term): the wheels'
//!   summed torque u = k_ap (α − α_ref) + k_ai ∫(α − α_ref) + k_ad α̇ (a body
//!   leaning forward is caught by driving the wheels forward under it).
//! - **Heading loop** (PD): the wheels' torque difference
//!   d = k_hp (θ_d − θ) − k_hd θ̇.
//!
//! Each wheel gets (u ± d)/2, limited to ±`torque_limit`. Each integrator
//! stops while its loop's output is at its limit and its error would push it
//! further (conditional integration, the anti-windup of most firmwares).
//!
//! [`CascadeGains::for_model`] gives gains from the robot's own physics, so
//! that a builder starts from gains of the right size for their robot:
//! the angle loop places the pitch's poles at twice the body's fall rate
//! √(g/c_z), critically damped but for a 0.7 damping ratio, the speed loop a
//! tenth as fast, the heading loop at 5 rad/s. `wip tune` tunes them on the
//! realistic robot.
//!
//! Generic over [`Real`]; no allocation; bounded work per update.

use wip_dynamics::real::convert;
use wip_dynamics::{state, Real, State, Torques};

use crate::controller::{
    check_measurement, check_period, finite, non_negative, pitch_limit, positive, ControlError,
    ControlOutput, SampledController,
};

/// The cascade's gains and limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadeGains<T = f64> {
    /// k_ap: the angle loop's proportional gain, N m/rad (the two wheels'
    /// torque together).
    pub angle_p: T,
    /// k_ai: the angle loop's integral gain, N m/(rad s).
    pub angle_i: T,
    /// k_ad: the angle loop's derivative gain, on the gyro's pitch rate,
    /// N m s/rad.
    pub angle_d: T,
    /// k_vp: the speed loop's proportional gain, rad per m/s.
    pub speed_p: T,
    /// k_vi: the speed loop's integral gain, rad per m.
    pub speed_i: T,
    /// The time constant of the speed's low-pass, s (> 0).
    pub speed_filter: T,
    /// k_hp: the heading loop's proportional gain, N m/rad (the torques'
    /// difference).
    pub heading_p: T,
    /// k_hd: the heading loop's derivative gain, N m s/rad.
    pub heading_d: T,
    /// The speed loop's limit on the pitch reference, rad, in (0, π/2).
    pub pitch_limit: T,
    /// Each wheel's torque limit, N m, > 0 (∞ for none: the safety layer's
    /// and the motors' limits still apply).
    pub torque_limit: T,
}

impl<T: Real> CascadeGains<T> {
    /// Gains of the right size for the robot `p` with the pitch reference
    /// limited to `pitch_limit` rad (see the module's documentation): with
    /// M = m_b g c_z the body's gravity stiffness, J = I_yy + m_b c_z² its
    /// inertia about the axle and ω_a = 2 √(g/c_z), k_ap = M + J ω_a²,
    /// k_ad = 1.4 J ω_a, k_ai = 0; ω_v = ω_a/10, k_vp = ω_v/g,
    /// k_vi = k_vp ω_v/4; the speed filtered over 20 ms; with the yaw
    /// inertia J_z = I_zz + 2 (I_wd + m_w b²) + 2 I_wa b²/R² and
    /// ω_h = 5 rad/s, k_hp = J_z ω_h² R/b and k_hd = 1.4 J_z ω_h R/b.
    #[must_use]
    pub fn for_model(p: &wip_dynamics::Params, pitch_limit: f64) -> CascadeGains<T> {
        let stiffness = p.m_b * p.g * p.c_z;
        let inertia = p.i_yy + p.m_b * p.c_z * p.c_z;
        let angle_rate = 2.0 * libm::sqrt(p.g / p.c_z);
        let speed_rate = angle_rate / 10.0;
        let yaw_inertia =
            p.i_zz + 2.0 * (p.i_wd + p.m_w * p.b * p.b) + 2.0 * p.i_wa * p.b * p.b / (p.r * p.r);
        let heading_rate = 5.0;
        let lever = p.r / p.b;
        let speed_p = speed_rate / p.g;
        CascadeGains {
            angle_p: T::constant(stiffness + inertia * angle_rate * angle_rate),
            angle_i: T::constant(0.0),
            angle_d: T::constant(1.4 * inertia * angle_rate),
            speed_p: T::constant(speed_p),
            speed_i: T::constant(speed_p * speed_rate / 4.0),
            speed_filter: T::constant(0.02),
            heading_p: T::constant(yaw_inertia * heading_rate * heading_rate * lever),
            heading_d: T::constant(1.4 * yaw_inertia * heading_rate * lever),
            pitch_limit: T::constant(pitch_limit),
            torque_limit: T::constant(f64::INFINITY),
        }
    }

    /// The same in another precision, each field rounded once.
    #[must_use]
    pub fn cast<U: Real>(&self) -> CascadeGains<U> {
        CascadeGains {
            angle_p: convert(self.angle_p),
            angle_i: convert(self.angle_i),
            angle_d: convert(self.angle_d),
            speed_p: convert(self.speed_p),
            speed_i: convert(self.speed_i),
            speed_filter: convert(self.speed_filter),
            heading_p: convert(self.heading_p),
            heading_d: convert(self.heading_d),
            pitch_limit: convert(self.pitch_limit),
            torque_limit: convert(self.torque_limit),
        }
    }

    /// Checks every gain and limit; the error names the first invalid one.
    pub fn validate(&self) -> Result<(), ControlError> {
        positive("angle_p", self.angle_p)?;
        non_negative("angle_i", self.angle_i)?;
        non_negative("angle_d", self.angle_d)?;
        non_negative("speed_p", self.speed_p)?;
        non_negative("speed_i", self.speed_i)?;
        positive("speed_filter", self.speed_filter)?;
        non_negative("heading_p", self.heading_p)?;
        non_negative("heading_d", self.heading_d)?;
        pitch_limit("pitch_limit", self.pitch_limit)?;
        let limit = self.torque_limit.to_f64();
        if !(limit > 0.0) {
            return Err(ControlError::InvalidSetting(wip_dynamics::InvalidValue {
                name: "torque_limit",
                value: limit,
                accepted: "> 0 N m (inf for none)",
            }));
        }
        Ok(())
    }
}

/// The cascade's set-points: the speed v_d and the heading θ_d.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadeTarget<T = f64> {
    /// v_d, m/s.
    pub speed: T,
    /// θ_d, rad.
    pub heading: T,
}

/// The cascaded PID controller.
#[derive(Clone, Copy, Debug)]
pub struct CascadeController<T: Real = f64> {
    gains: CascadeGains<T>,
    target: CascadeTarget<T>,
    filtered_speed: Option<T>,
    speed_integral: T,
    angle_integral: T,
    pitch_reference: T,
}

impl<T: Real> CascadeController<T> {
    /// The controller, its integrators empty; the error names a gain or a
    /// set-point out of its range.
    pub fn new(
        gains: CascadeGains<T>,
        target: CascadeTarget<T>,
    ) -> Result<CascadeController<T>, ControlError> {
        gains.validate()?;
        finite("speed", target.speed)?;
        finite("heading", target.heading)?;
        Ok(CascadeController {
            gains,
            target,
            filtered_speed: None,
            speed_integral: T::zero(),
            angle_integral: T::zero(),
            pitch_reference: T::zero(),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &CascadeGains<T> {
        &self.gains
    }

    /// The pitch reference of the last update, rad.
    pub fn pitch_reference(&self) -> T {
        self.pitch_reference
    }
}

/// `value` limited to ±`limit`, and whether it was.
fn limited<T: Real>(value: T, limit: T) -> (T, bool) {
    if value > limit {
        (limit, true)
    } else if value < -limit {
        (-limit, true)
    } else {
        (value, false)
    }
}

impl<T: Real> SampledController<T> for CascadeController<T> {
    fn update(
        &mut self,
        time: f64,
        state: &State<T>,
        period: T,
    ) -> Result<ControlOutput<T>, ControlError> {
        check_measurement(time, state)?;
        check_period(period)?;
        let g = self.gains;
        // The speed loop on the filtered speed.
        let speed = state[state::SPEED];
        let blend = T::one() - (-period / g.speed_filter).exp();
        let filtered = match self.filtered_speed {
            Some(previous) => previous + blend * (speed - previous),
            None => speed,
        };
        self.filtered_speed = Some(filtered);
        let speed_error = self.target.speed - filtered;
        let (pitch_reference, speed_saturated) = limited(
            g.speed_p * speed_error + g.speed_i * self.speed_integral,
            g.pitch_limit,
        );
        if !speed_saturated || speed_error * pitch_reference < T::zero() {
            self.speed_integral += speed_error * period;
        }
        // The angle loop, its derivative term on the gyro's rate.
        let pitch_error = state[state::PITCH] - pitch_reference;
        let summed_limit = g.torque_limit + g.torque_limit;
        let (summed, angle_saturated) = limited(
            g.angle_p * pitch_error
                + g.angle_i * self.angle_integral
                + g.angle_d * state[state::PITCH_RATE],
            summed_limit,
        );
        if !angle_saturated || pitch_error * summed < T::zero() {
            self.angle_integral += pitch_error * period;
        }
        // The heading loop.
        let difference = g.heading_p * (self.target.heading - state[state::YAW])
            - g.heading_d * state[state::YAW_RATE];
        let half = T::constant(0.5);
        let right = limited((summed + difference) * half, g.torque_limit).0;
        let left = limited((summed - difference) * half, g.torque_limit).0;
        if !(right.is_finite() && left.is_finite()) {
            return Err(ControlError::NonFiniteTorques { time });
        }
        self.pitch_reference = pitch_reference;
        Ok(ControlOutput {
            torques: Torques::new(right, left),
            pitch_reference,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wip_dynamics::{state_derivative, Params};

    /// Table I from a 0.1 rad tilt at rest to `target`, at 500 Hz over
    /// `horizon` s; the last state.
    fn run(target: CascadeTarget, horizon: f64) -> State {
        let p = Params::table_i();
        let mut controller =
            CascadeController::new(CascadeGains::for_model(&p, 0.2), target).unwrap();
        let mut x = State::zeros();
        x[state::PITCH] = 0.1;
        let period = 0.002;
        for k in 0..(horizon / period) as usize {
            let u = controller
                .update(k as f64 * period, &x, period)
                .unwrap()
                .torques;
            let f = |y: &State| state_derivative(&p, y, &u);
            let h = period / 4.0;
            for _ in 0..4 {
                let k1 = f(&x);
                let k2 = f(&(x + k1 * (h / 2.0)));
                let k3 = f(&(x + k2 * (h / 2.0)));
                let k4 = f(&(x + k3 * h));
                x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            }
            assert!(x[state::PITCH].abs() < 0.5, "fell at {k}: {x}");
        }
        x
    }

    #[test]
    fn the_cascade_with_its_model_gains_balances_table_i_and_reaches_speed_and_heading() {
        let x = run(
            CascadeTarget {
                speed: 1.0,
                heading: 0.5,
            },
            30.0,
        );
        assert!((x[state::SPEED] - 1.0).abs() < 0.01, "{x}");
        assert!((x[state::YAW] - 0.5).abs() < 0.01, "{x}");
        assert!(x[state::PITCH].abs() < 0.01, "{x}");
    }

    #[test]
    fn the_integrators_stop_while_their_loop_is_saturated() {
        let p = Params::table_i();
        let gains = CascadeGains::<f64> {
            torque_limit: 1.0,
            ..CascadeGains::for_model(&p, 0.2)
        };
        let mut controller = CascadeController::new(
            gains,
            CascadeTarget {
                speed: 50.0,
                heading: 0.0,
            },
        )
        .unwrap();
        let x = State::zeros();
        for k in 0..1000 {
            let output = controller.update(f64::from(k) * 0.002, &x, 0.002).unwrap();
            assert!(output.torques.iter().all(|t: &f64| t.abs() <= 1.0));
            assert!(output.pitch_reference.abs() <= 0.2);
        }
        // The speed error of 50 m/s for 2 s would have wound the integral
        // to 100 m; saturated from the first sample, it never moved.
        assert_eq!(controller.speed_integral, 0.0);
    }

    #[test]
    fn gains_out_of_range_are_refused_by_name() {
        let p = Params::table_i();
        let good = CascadeGains::<f64>::for_model(&p, 0.2);
        for (gains, name) in [
            (
                CascadeGains {
                    angle_p: -1.0,
                    ..good
                },
                "angle_p",
            ),
            (
                CascadeGains {
                    speed_filter: 0.0,
                    ..good
                },
                "speed_filter",
            ),
            (
                CascadeGains {
                    pitch_limit: 2.0,
                    ..good
                },
                "pitch_limit",
            ),
            (
                CascadeGains {
                    torque_limit: 0.0,
                    ..good
                },
                "torque_limit",
            ),
        ] {
            match CascadeController::new(
                gains,
                CascadeTarget {
                    speed: 0.0,
                    heading: 0.0,
                },
            ) {
                Err(ControlError::InvalidSetting(setting)) => assert_eq!(setting.name, name),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}
