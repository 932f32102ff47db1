//! Gear backlash: the play between each motor's rotor and its wheel, as a
//! physical state of the plant.
//!
//! The general model couples each rotor rigidly to its wheel through the
//! gear: the rotor turns relative to the body at ω = N (φ̇ − α̇), and its
//! kinetic energy ½ J_r (α̇ + ω)² is part of the mass matrix. With backlash
//! the rotor is a body of its own inside the gap. Its state, per wheel, is
//! the lead δ = ψ/N − (φ − α) of the rotor's angle ψ relative to the body
//! (brought to the wheel's side by the gear) over the wheel's, and the
//! rotor's rate ω relative to the body. The gear transmits nothing while
//! |δ| < play/2, and in contact a torque at the wheel
//! τ_w = k (δ ∓ play/2) + d δ̇, δ̇ = ω/N − (φ̇ − α̇) (a stiff tooth with a
//! little damping, which pushes and never pulls).
//!
//! The equations, from the Lagrangian of the robot without rotors (the
//! general model at J_r = 0, whose reduced terms M, h and B = Sᵀ E are
//! emitted) plus the rotors' ½ J_r Σ (α̇ + ω_j)² and the gear's potential:
//!
//! - the rotor: J_r (α̈ + ω̇_j) = τ_m,j − τ_w,j / N, with τ_m the motor's
//!   torque on its rotor (k_t i for a voltage drive, the commanded wheel
//!   torque over N for a torque drive);
//! - the robot: M ν̇ = B (τ_w + τ_f) − h − e_α Σ_j (τ_m,j − τ_w,j / N), the
//!   last term the rotors' reaction on the body's pitch (ν = [α̇, v, θ̇],
//!   e_α its first axis), τ_f the axle friction.
//!
//! Engaged with a rigid tooth (δ ≡ 0) these are the general model's own
//! equations; the energy E = E_robot(J_r = 0) + ½ J_r Σ (α̇ + ω_j)² +
//! Σ ½ k (|δ_j| − play/2)₊² changes only by the motors', the friction's and
//! the tooth damper's power, which `tests/builder.rs` measures.

use nalgebra::{Matrix3, Matrix3x2, SVector, Vector3};
use wip_dynamics::general::{kernels, Params as GeneralParams};
use wip_dynamics::{state, AnyModel, Dynamics, InvalidValue, State, Torques};

/// The largest play accepted, rad at the wheel (11.5°): a gearbox looser
/// than that is broken, not worn.
pub const MAX_PLAY: f64 = 0.2;

/// The largest contact frequency accepted, Hz: far above any balancing
/// loop, and a bound on the integration's work.
pub const MAX_CONTACT_FREQUENCY: f64 = 2000.0;

/// The contact frequency when a file does not give it, Hz: a small plastic
/// gear train's (the Balboa's reflected rotor, 2.4e-4 kg m², on a tooth that
/// gives 0.5° at the stall torque's 0.23 N m: 24 N m/rad, 50 Hz).
pub const DEFAULT_CONTACT_FREQUENCY: f64 = 50.0;

/// The damping ratio when a file does not give it: a lightly damped tooth.
pub const DEFAULT_DAMPING_RATIO: f64 = 0.1;

/// The backlash at each wheel as an `[imperfections.backlash]` table gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Backlash {
    /// The angle of play at the wheel, rad, in (0, [`MAX_PLAY`]]: how far the
    /// wheel turns with the rotor held before the teeth meet on the other
    /// side.
    pub play: f64,
    /// The frequency of the rotor against the tooth's stiffness in contact,
    /// Hz, in (0, [`MAX_CONTACT_FREQUENCY`]]: k = (2π f)² N² J_r at the wheel.
    pub contact_frequency: f64,
    /// The tooth's damping as a ratio of the rotor's critical damping in
    /// contact, in [0, 1]: d = 2 ζ √(k N² J_r) at the wheel.
    pub damping_ratio: f64,
}

impl Backlash {
    /// Checks the table's own ranges; the error names the key.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        if !(self.play > 0.0 && self.play <= MAX_PLAY) {
            return Err(InvalidValue {
                name: "play",
                value: self.play,
                accepted: "in (0, 0.2] rad at the wheel",
            });
        }
        if !(self.contact_frequency > 0.0 && self.contact_frequency <= MAX_CONTACT_FREQUENCY) {
            return Err(InvalidValue {
                name: "contact_frequency",
                value: self.contact_frequency,
                accepted: "in (0, 2000] Hz",
            });
        }
        if !(0.0..=1.0).contains(&self.damping_ratio) {
            return Err(InvalidValue {
                name: "damping_ratio",
                value: self.damping_ratio,
                accepted: "in [0, 1]",
            });
        }
        Ok(())
    }

    /// Whether the robot `params` has a gear to play: a gear (|N| > 1)
    /// turning a rotor of its own inertia (J_r > 0).
    #[must_use]
    pub fn applies_to(params: &GeneralParams) -> bool {
        params.gear_ratio.abs() > 1.0 && params.rotor_inertia > 0.0
    }

    /// The gear of the robot `params` with this backlash; the error names
    /// what the robot lacks: a gear (|N| > 1) and a rotor (J_r > 0).
    pub fn gear(&self, params: &GeneralParams) -> Result<Gear, InvalidValue> {
        self.validate()?;
        let ratio = params.gear_ratio;
        if !(ratio.abs() > 1.0) {
            return Err(InvalidValue {
                name: "play",
                value: self.play,
                accepted:
                    "only on a geared robot (|gear_ratio| > 1): a direct drive has no gear to play",
            });
        }
        let rotor_inertia = params.rotor_inertia;
        if !(rotor_inertia > 0.0) {
            return Err(InvalidValue {
                name: "play",
                value: self.play,
                accepted: "only on a robot with its rotors' inertia (rotor_inertia > 0): inside the gap the rotor is a body of its own",
            });
        }
        let reflected = ratio * ratio * rotor_inertia;
        let omega = core::f64::consts::TAU * self.contact_frequency;
        let stiffness = omega * omega * reflected;
        let mut decoupled_params = *params;
        decoupled_params.rotor_inertia = 0.0;
        let decoupled = AnyModel::new(&decoupled_params)?;
        Ok(Gear {
            play: self.play,
            stiffness,
            damping: 2.0 * self.damping_ratio * (stiffness * reflected).sqrt(),
            ratio,
            rotor_inertia,
            decoupled_params,
            decoupled,
        })
    }
}

/// The gear with its play, on its robot: what the plant integrates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gear {
    /// The play at the wheel, rad.
    pub play: f64,
    /// The tooth's stiffness at the wheel, N m/rad.
    pub stiffness: f64,
    /// The tooth's damping at the wheel, N m s/rad.
    pub damping: f64,
    /// N.
    pub ratio: f64,
    /// J_r, kg m².
    pub rotor_inertia: f64,
    /// The robot's parameters without the rotors (J_r = 0).
    pub decoupled_params: GeneralParams,
    /// The robot's model without the rotors.
    pub decoupled: AnyModel,
}

/// The rotors' state inside their gears, per wheel [right, left].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GearState {
    /// δ: the rotor's lead over its wheel, rad at the wheel.
    pub lead: [f64; 2],
    /// ω: the rotor's rate relative to the body, rad/s at the rotor.
    pub rotor_rate: [f64; 2],
}

/// The robot's state and its rotors' as one vector, the order the
/// integrators take: [x; δ_r, δ_l; ω_r, ω_l].
pub type GearedState = SVector<f64, 11>;

impl GearState {
    /// The robot's state `x` and these rotors as one [`GearedState`].
    #[must_use]
    pub fn pack(&self, x: &State) -> GearedState {
        let mut out = GearedState::zeros();
        out.fixed_rows_mut::<7>(0).copy_from(x);
        out[7] = self.lead[0];
        out[8] = self.lead[1];
        out[9] = self.rotor_rate[0];
        out[10] = self.rotor_rate[1];
        out
    }

    /// The robot's state and its rotors from a [`GearedState`].
    #[must_use]
    pub fn unpack(y: &GearedState) -> (State, GearState) {
        (
            y.fixed_rows::<7>(0).into_owned(),
            GearState {
                lead: [y[7], y[8]],
                rotor_rate: [y[9], y[10]],
            },
        )
    }
}

/// The time derivative of the plant with its gears.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GearedRates {
    /// ẋ of the robot's state.
    pub state: State,
    /// δ̇ per wheel, rad/s.
    pub lead: [f64; 2],
    /// ω̇ per wheel, rad/s².
    pub rotor_rate: [f64; 2],
    /// ν̇ = [α̈, v̇, θ̈] (what the IMU reads).
    pub accelerations: Vector3<f64>,
}

impl GearedRates {
    /// The rates in the order of [`GearedState`].
    #[must_use]
    pub fn packed(&self) -> GearedState {
        GearState {
            lead: self.lead,
            rotor_rate: self.rotor_rate,
        }
        .pack(&self.state)
    }
}

impl Gear {
    /// The teeth's contact frequency, Hz: √(k/(N² J_r))/2π.
    #[must_use]
    pub fn contact_frequency(&self) -> f64 {
        (self.stiffness / (self.ratio * self.ratio * self.rotor_inertia)).sqrt()
            / core::f64::consts::TAU
    }

    /// The rotors centred in their gaps, turning with their wheels.
    #[must_use]
    pub fn centred(&self, x: &State) -> GearState {
        let rates = self.decoupled.axle_rates(x);
        GearState {
            lead: [0.0; 2],
            rotor_rate: [self.ratio * rates[0], self.ratio * rates[1]],
        }
    }

    /// The tooth's penetration past the gap for the lead δ, rad (0 inside).
    #[must_use]
    pub fn penetration(&self, lead: f64) -> f64 {
        let half = 0.5 * self.play;
        if lead > half {
            lead - half
        } else if lead < -half {
            lead + half
        } else {
            0.0
        }
    }

    /// The torque the gear transmits to the wheel, N m, at the lead δ and its
    /// rate: nothing inside the gap; in contact the tooth's spring and
    /// damper, never pulling (the damper cannot change the torque's sign).
    #[must_use]
    pub fn contact_torque(&self, lead: f64, lead_rate: f64) -> f64 {
        let penetration = self.penetration(lead);
        if penetration == 0.0 {
            return 0.0;
        }
        let torque = self.stiffness * penetration + self.damping * lead_rate;
        if penetration > 0.0 {
            torque.max(0.0)
        } else {
            torque.min(0.0)
        }
    }

    /// The leads' rates δ̇ = ω/N − (φ̇ − α̇) at the state.
    #[must_use]
    pub fn lead_rates(&self, x: &State, gear: &GearState) -> [f64; 2] {
        self.lead_rates_at(&self.decoupled.axle_rates(x), gear)
    }

    /// The leads' rates at the wheels' rates relative to the body
    /// `axle_rates` (φ̇ − α̇ per wheel).
    fn lead_rates_at(&self, axle_rates: &Torques, gear: &GearState) -> [f64; 2] {
        [0, 1].map(|j| gear.rotor_rate[j] / self.ratio - axle_rates[j])
    }

    /// The torques the teeth transmit at the leads and their rates, N m.
    fn contact_torques(&self, gear: &GearState, lead_rates: &[f64; 2]) -> Torques {
        Torques::new(
            self.contact_torque(gear.lead[0], lead_rates[0]),
            self.contact_torque(gear.lead[1], lead_rates[1]),
        )
    }

    /// The torques the gears transmit to the wheels, N m.
    #[must_use]
    pub fn wheel_torques(&self, x: &State, gear: &GearState) -> Torques {
        self.contact_torques(gear, &self.lead_rates(x, gear))
    }

    /// The rates of the robot and its rotors under the motors' torques on
    /// their rotors (`rotor_torques`, N m) and the axle friction `friction`
    /// (N m at each wheel).
    #[must_use]
    pub fn rates(
        &self,
        x: &State,
        gear: &GearState,
        rotor_torques: &[f64; 2],
        friction: &Torques,
    ) -> GearedRates {
        // The reduced terms of the robot without rotors: M (row by row), h
        // and B (row by row); the wheels' rates relative to the body are
        // Bᵀ ν.
        let (sin_alpha, cos_alpha) = x[state::PITCH].sin_cos();
        let (pitch_rate, speed, yaw_rate) =
            (x[state::PITCH_RATE], x[state::SPEED], x[state::YAW_RATE]);
        let terms = kernels::reduced_terms(
            &self.decoupled_params,
            sin_alpha,
            cos_alpha,
            pitch_rate,
            speed,
            yaw_rate,
        );
        let mass = Matrix3::from_row_slice(&terms[0..9]);
        let bias = Vector3::new(terms[9], terms[10], terms[11]);
        let input = Matrix3x2::from_row_slice(&terms[12..18]);
        let axle_rates = input.transpose() * Vector3::new(pitch_rate, speed, yaw_rate);
        let lead_rates = self.lead_rates_at(&axle_rates, gear);
        let wheel = self.contact_torques(gear, &lead_rates);
        // Each rotor's net torque, J_r (α̈ + ω̇): its reaction acts on the
        // body's pitch.
        let net = [
            rotor_torques[0] - wheel[0] / self.ratio,
            rotor_torques[1] - wheel[1] / self.ratio,
        ];
        let mut force = input * (wheel + friction) - bias;
        force[0] -= net[0] + net[1];
        let accelerations = mass
            .lu()
            .solve(&force)
            .unwrap_or_else(|| Vector3::repeat(f64::NAN));
        // The kinematic rows q̇ = S ν (9), the dynamic rows from the solve
        // above.
        let (sin_theta, cos_theta) = x[state::YAW].sin_cos();
        let [x_o, y_o, yaw, pitch] = kernels::kinematics(
            &self.decoupled_params,
            sin_theta,
            cos_theta,
            pitch_rate,
            speed,
            yaw_rate,
        );
        let rates = State::from_column_slice(&[
            x_o,
            y_o,
            yaw,
            pitch,
            accelerations[0],
            accelerations[1],
            accelerations[2],
        ]);
        let pitch_acceleration = accelerations[0];
        GearedRates {
            state: rates,
            lead: lead_rates,
            rotor_rate: [
                net[0] / self.rotor_inertia - pitch_acceleration,
                net[1] / self.rotor_inertia - pitch_acceleration,
            ],
            accelerations,
        }
    }

    /// The energy of the robot with its rotors and teeth, J: the robot's
    /// without rotors, the rotors' kinetic and the teeth's potential.
    #[must_use]
    pub fn total_energy(&self, x: &State, gear: &GearState) -> f64 {
        let pitch_rate = x[state::PITCH_RATE];
        let rotors: f64 = gear
            .rotor_rate
            .iter()
            .map(|rate| 0.5 * self.rotor_inertia * (pitch_rate + rate).powi(2))
            .sum();
        let teeth: f64 = gear
            .lead
            .iter()
            .map(|lead| 0.5 * self.stiffness * self.penetration(*lead).powi(2))
            .sum();
        self.decoupled.total_energy(x) + rotors + teeth
    }

    /// The power the teeth's dampers dissipate, W (≥ 0).
    #[must_use]
    pub fn damper_power(&self, x: &State, gear: &GearState) -> f64 {
        let lead_rates = self.lead_rates(x, gear);
        (0..2)
            .map(|j| {
                let penetration = self.penetration(gear.lead[j]);
                if penetration == 0.0 {
                    return 0.0;
                }
                let spring = self.stiffness * penetration;
                let torque = self.contact_torque(gear.lead[j], lead_rates[j]);
                (torque - spring) * lead_rates[j]
            })
            .sum()
    }
}
