//! The accuracy of the emitted dynamics in single precision (`wip
//! accuracy`): every public function of both models (the functions a
//! controller or an estimator calls, each made of the emitted kernels, the
//! sines and cosines and the 3×3 solves), in f32 against f64 at seeded random
//! states.
//!
//! Two f32 models are measured, as a firmware would build them:
//! - `f32 precompute`: `Model::<f32>::new` on the parameters rounded to f32,
//!   every parameter-only value computed in f32 (what the free functions
//!   compute on every call), against f64 on the same rounded parameters;
//! - `f64 precompute`: `Model::new(&p)?.cast::<f32>()`, the parameter-only
//!   values computed in f64 at start-up and each rounded once, against f64 on
//!   the parameters as given.
//!
//! Both are given the same f32 inputs, and the f64 reference is computed at
//! those inputs exactly (f32 to f64 is exact), so that what is measured is the
//! functions' own rounding, not the inputs'.
//!
//! The error of one output is |y₃₂ − y₆₄| / max(|y₆₄|, floor), in units of
//! ε_f32 = 2⁻²³. The floor is [`FLOOR_FRACTION`] of that output's RMS over
//! the sample: an output that passes through zero (a Jacobian entry that
//! changes sign, a rate at a turning point) is measured against a hundredth
//! of its typical size there instead of against zero. An output that is zero
//! at every state in f64 (a structural zero) must be exactly zero in f32.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use wip_dynamics::real::convert;
use wip_dynamics::{state, AnyModel, Dynamics, ImuMount, Motor, Real, State, Torques};
use wip_sim::robot::{robot_from_toml, Drive, Robot};

use crate::output::{bytes_writer, write_files_atomically};

/// The floor of the relative error, as a fraction of the output's RMS.
pub const FLOOR_FRACTION: f64 = 0.01;

/// The bound the issue sets: every function within this many ε_f32.
pub const BOUND_IN_EPSILON: f64 = 64.0;

/// The robots measured: Table I (the paper model) and the Balboa (the general
/// model with geared rotors, N = 111, whose reflected inertia N² J_r is many
/// times the wheel's).
const ROBOTS: [(&str, &str); 2] = [
    ("table-i", include_str!("../../robots/table-i.toml")),
    ("balboa", include_str!("../../robots/balboa.toml")),
];

/// The public functions measured, in the order of `evaluate`'s outputs,
/// with each one's number of outputs.
pub const FUNCTIONS: [(&str, usize); 21] = [
    ("f2", 3),
    ("g", 6),
    ("f2_and_g", 9),
    ("state_derivative", 7),
    ("jacobians", 63),
    ("state_derivative_and_jacobians", 70),
    ("linearize", 63),
    ("d_alpha", 1),
    ("g_alpha", 1),
    ("g1_pitch_and_speed", 2),
    ("f_ss", 1),
    ("v_from_w", 2),
    ("torques_from_v", 2),
    ("torques_from_w", 2),
    ("axle_rates", 2),
    ("imu", 6),
    ("imu_jacobians", 54),
    ("imu_and_jacobians", 60),
    ("total_energy", 1),
    ("torques_from_voltages", 2),
    ("voltages_from_torques", 2),
];

/// One random input of every function.
#[derive(Clone, Copy, Debug)]
struct Sample<T: Real> {
    state: State<T>,
    torques: Torques<T>,
    /// The linearized inputs (w₁, w₂), rad/s².
    w: Torques<T>,
    /// The inputs (v₁, v₂) of (23).
    v: Torques<T>,
    voltages: Torques<T>,
    /// An equilibrium: upright, at rest in pitch and yaw, at a random speed
    /// and position, zero torque.
    equilibrium: State<T>,
}

impl<T: Real> Sample<T> {
    /// The sample in another precision: rounded to nearest into f32, exact
    /// back into f64.
    fn cast<U: Real>(&self) -> Sample<U> {
        let c = |m: &Torques<T>| m.map(convert);
        Sample {
            state: self.state.map(convert),
            torques: c(&self.torques),
            w: c(&self.w),
            v: c(&self.v),
            voltages: c(&self.voltages),
            equilibrium: self.equilibrium.map(convert),
        }
    }
}

/// A uniform number in [−1, 1).
fn symmetric(generator: &mut ChaCha8Rng) -> f64 {
    2.0 * ((generator.next_u64() >> 11) as f64 / (1u64 << 53) as f64) - 1.0
}

/// The ranges of the sample: pitch within ±60° of upright, pitch rate
/// ±5 rad/s, speed ±3 m/s, yaw rate ±3 rad/s, heading ±π, position ±10 m;
/// torques within ±τ_hold = m_b g c_z (what holds the body horizontal), w
/// and v of (23) within ±50, voltages within ±the supply.
fn sample(generator: &mut ChaCha8Rng, robot: &Robot, supply: f64) -> Sample<f64> {
    let p = &robot.params;
    let upright = wip_dynamics::general::upright_pitch(p);
    let hold = p.m_b * p.g * p.c_z;
    let mut s = |scale: f64| scale * symmetric(generator);
    let mut state = State::zeros();
    state[state::X_O] = s(10.0);
    state[state::Y_O] = s(10.0);
    state[state::YAW] = s(core::f64::consts::PI);
    state[state::PITCH] = upright + s(60f64.to_radians());
    state[state::PITCH_RATE] = s(5.0);
    state[state::SPEED] = s(3.0);
    state[state::YAW_RATE] = s(3.0);
    let torques = Torques::new(s(hold), s(hold));
    let w = Torques::<f64>::new(s(50.0), s(50.0));
    let v = Torques::<f64>::new(s(50.0), s(50.0));
    let voltages = Torques::<f64>::new(s(supply), s(supply));
    let mut equilibrium = State::zeros();
    equilibrium[state::X_O] = s(10.0);
    equilibrium[state::Y_O] = s(10.0);
    equilibrium[state::YAW] = s(core::f64::consts::PI);
    equilibrium[state::PITCH] = upright;
    equilibrium[state::SPEED] = s(3.0);
    Sample {
        state,
        torques,
        w,
        v,
        voltages,
        equilibrium,
    }
}

/// Every function's outputs at one sample, in the order of [`FUNCTIONS`];
/// `linearize`'s error (a state the f32 check refuses) is an error naming it.
fn evaluate<T: Real, M: Dynamics<T>>(
    model: &M,
    mount: &ImuMount<T>,
    motor: &Motor<T>,
    s: &Sample<T>,
) -> Result<Vec<Vec<f64>>, String> {
    let f = |values: &[T]| values.iter().map(|v| v.to_f64()).collect::<Vec<f64>>();
    let (x, u) = (&s.state, &s.torques);
    let alpha = x[state::PITCH];
    let (f2, g) = model.f2_and_g(x);
    let (a, b) = model.jacobians(x, u);
    let (a_eq, b_eq) = model
        .linearize(&s.equilibrium, &Torques::zeros())
        .map_err(|e| format!("linearize in {}: {e}", T::NAME))?;
    let (pitch, speed) = model.g1_pitch_and_speed(alpha);
    let (h_x, h_u) = model.imu_jacobians(mount, x, u);
    let (rate, a_composed, b_composed) = model.state_derivative_and_jacobians(x, u);
    let (reading, h_x_composed, h_u_composed) = model.imu_and_jacobians(mount, x, u);
    let joined = |m: &[T], n: &[T]| {
        let mut all = f(m);
        all.extend(f(n));
        all
    };
    let mut f2_and_g = f(f2.as_slice());
    f2_and_g.extend(f(g.as_slice()));
    Ok(vec![
        f(model.f2(x).as_slice()),
        f(model.g(x).as_slice()),
        f2_and_g,
        f(model.state_derivative(x, u).as_slice()),
        joined(a.as_slice(), b.as_slice()),
        {
            let mut all = f(rate.as_slice());
            all.extend(joined(a_composed.as_slice(), b_composed.as_slice()));
            all
        },
        joined(a_eq.as_slice(), b_eq.as_slice()),
        f(&[model.d_alpha(alpha)]),
        f(&[model.g_alpha(alpha)]),
        f(&[pitch, speed]),
        f(&[model.f_ss(alpha, x[state::YAW_RATE])]),
        f(model.v_from_w(x, &s.w).as_slice()),
        f(model.torques_from_v(alpha, &s.v).as_slice()),
        f(model.torques_from_w(x, &s.w).as_slice()),
        f(model.axle_rates(x).as_slice()),
        f(&model.imu(mount, x, u).to_array()),
        joined(h_x.as_slice(), h_u.as_slice()),
        {
            let mut all = f(&reading.to_array());
            all.extend(joined(h_x_composed.as_slice(), h_u_composed.as_slice()));
            all
        },
        f(&[model.total_energy(x)]),
        f(model
            .torques_from_voltages(motor, x, &s.voltages)
            .as_slice()),
        f(model.voltages_from_torques(motor, x, u).as_slice()),
    ])
}

/// At one sample, every function's outputs in f32 (as f64) and in f64.
/// The outputs of f32 and of its reference, per function.
type Evaluation = (Vec<Vec<f64>>, Vec<Vec<f64>>);

/// What a pass over the states does with each: its index, its sample and
/// both routes' evaluations.
type Visit<'a> = dyn FnMut(usize, &Sample<f64>, [Evaluation; 2]) -> Result<(), String> + 'a;

/// One function's accuracy on one robot, by one way of building the f32 model.
#[derive(Clone, Debug, Serialize)]
pub struct FunctionAccuracy {
    /// The robot (`table-i`, `balboa`).
    pub robot: String,
    /// `paper` or `general`.
    pub model: String,
    /// The public function (`jacobians`, …).
    pub function: String,
    /// `f32 precompute` or `f64 precompute`.
    pub precompute: String,
    /// The median over states of the largest error over the outputs, ε_f32.
    pub median_epsilon: f64,
    /// The largest error, ε_f32.
    pub worst_epsilon: f64,
    /// The output's index (in the order of the function's `as_slice`:
    /// column-major for matrices, then the second matrix) that gives it.
    pub worst_output: usize,
    /// The state that gives it: [x_o, y_o, θ, α, α̇, v, θ̇].
    pub worst_state: [f64; 7],
    /// Its f64 value there, and the floor of that output.
    pub worst_reference: f64,
    /// The floor of that output.
    pub worst_floor: f64,
    /// The output's sensitivity to rounding at the worst state: the largest
    /// change of the f64 result, in the same units, when every input and
    /// parameter is perturbed by a relative ±ε_f32/2 (64 random draws). An
    /// f32 error of this size is the function's own conditioning there (the
    /// output is a small difference of large terms), not the kernel's order
    /// of evaluation.
    pub sensitivity_epsilon: f64,
    /// The share of states at which some output is above
    /// [`BOUND_IN_EPSILON`].
    pub share_above_bound: f64,
    /// The largest error normwise: |y₃₂ − y₆₄| over the output's RMS, ε_f32.
    pub worst_normwise_epsilon: f64,
    /// The output at which the normwise error is largest.
    pub worst_normwise_output: usize,
}

/// Every function of both robots at `states` seeded random states, in both
/// ways of building the f32 model.
pub fn measure(states: usize, seed: u64) -> Result<Vec<FunctionAccuracy>, String> {
    if states == 0 {
        return Err("`--states` = 0: accepted values are 1 to 10000000".to_string());
    }
    let mut results = Vec::new();
    for (index, (robot_name, text)) in ROBOTS.iter().enumerate() {
        let robot = robot_from_toml(text).map_err(|e| format!("robot {robot_name}: {e}"))?;
        // The paper robot is driven by torque; its motor functions are
        // measured with the Balboa's motor (they do not depend on the rest).
        let motor = match (&robot.drive, ROBOTS.get(1)) {
            (Drive::Voltage(motor), _) => *motor,
            (Drive::Torque, Some((_, balboa))) => {
                match robot_from_toml(balboa).map_err(|e| e.to_string())?.drive {
                    Drive::Voltage(motor) => motor,
                    Drive::Torque => return Err("the Balboa robot has no motor".to_string()),
                }
            }
            (Drive::Torque, None) => return Err("no robot with a motor".to_string()),
        };
        let reference = AnyModel::new(&robot.params).map_err(|e| e.to_string())?;
        let rounded_params = robot.params.cast::<f32>();
        let single = AnyModel::<f32>::new(&rounded_params).map_err(|e| e.to_string())?;
        let reference_rounded =
            AnyModel::new(&rounded_params.cast::<f64>()).map_err(|e| e.to_string())?;
        let cast = reference.cast::<f32>();
        let model_name = match reference {
            AnyModel::Paper(_) => "paper",
            AnyModel::General(_) => "general",
        };
        let (mount32, motor32) = (robot.imu.cast::<f32>(), motor.cast::<f32>());
        let (mount64, motor64) = (mount32.cast::<f64>(), motor32.cast::<f64>());
        let robot_seed = seed.wrapping_add(index as u64);
        // Every pass draws the same states again from the seed: nothing is
        // held per state, so the memory does not grow with `states`.
        let each_state = |visit: &mut Visit<'_>| -> Result<(), String> {
            let mut generator = ChaCha8Rng::seed_from_u64(robot_seed);
            for index in 0..states {
                let drawn = sample(&mut generator, &robot, motor.supply_voltage);
                let s32 = drawn.cast::<f32>();
                let s64 = s32.cast::<f64>();
                // (f32 precompute, f64 precompute): per function, the outputs
                // of f32 and of the reference.
                let routes = [
                    (
                        evaluate(&single, &mount32, &motor32, &s32)?,
                        evaluate(&reference_rounded, &mount64, &motor64, &s64)?,
                    ),
                    (
                        evaluate(&cast, &mount32, &motor32, &s32)?,
                        evaluate(&reference, &mount64, &motor64, &s64)?,
                    ),
                ];
                visit(index, &s64, routes)?;
            }
            Ok(())
        };
        let mut summaries: Vec<Vec<Summary>> = (0..2)
            .map(|_| {
                FUNCTIONS
                    .iter()
                    .map(|(_, count)| Summary::new(*count))
                    .collect()
            })
            .collect();
        // Pass 1: each output's RMS, for its floor.
        each_state(&mut |_, _, routes| {
            for (route, evaluation) in summaries.iter_mut().zip(&routes) {
                for (function, summary) in route.iter_mut().enumerate() {
                    summary.add_square(&evaluation.1[function], FUNCTIONS[function].0)?;
                }
            }
            Ok(())
        })?;
        for summary in summaries.iter_mut().flatten() {
            summary.set_floors(states);
        }
        // Pass 2: the worst errors, the share above the bound and a histogram
        // of each state's largest error, which brackets the median.
        each_state(&mut |_, drawn, routes| {
            for (route, evaluation) in summaries.iter_mut().zip(&routes) {
                for (function, summary) in route.iter_mut().enumerate() {
                    let largest = summary.errors(
                        &evaluation.0[function],
                        &evaluation.1[function],
                        FUNCTIONS[function].0 == "linearize",
                        drawn,
                    );
                    summary.histogram.add(largest);
                }
            }
            Ok(())
        })?;
        for summary in summaries.iter_mut().flatten() {
            summary.histogram.bracket_median(states);
        }
        // Pass 3: the exact median, from the values in its bin alone.
        each_state(&mut |_, _, routes| {
            for (route, evaluation) in summaries.iter_mut().zip(&routes) {
                for (function, summary) in route.iter_mut().enumerate() {
                    let largest =
                        summary.largest_error(&evaluation.0[function], &evaluation.1[function]);
                    summary.histogram.collect(largest);
                }
            }
            Ok(())
        })?;
        // Each route's reference parameters: the rounded ones for the f32
        // precompute, those given for the f64 precompute.
        let routes = [
            ("f32 precompute", rounded_params.cast::<f64>()),
            ("f64 precompute", robot.params),
        ];
        for (route, (name, params)) in summaries.into_iter().zip(routes) {
            for (function, (summary, (function_name, _))) in
                route.into_iter().zip(FUNCTIONS).enumerate()
            {
                let mut result = FunctionAccuracy {
                    robot: (*robot_name).to_string(),
                    model: model_name.to_string(),
                    function: function_name.to_string(),
                    precompute: name.to_string(),
                    median_epsilon: summary.histogram.median(),
                    worst_epsilon: summary.worst_epsilon,
                    worst_output: summary.worst_output,
                    worst_state: summary.worst_state,
                    worst_reference: summary.worst_reference,
                    worst_floor: summary.worst_floor,
                    sensitivity_epsilon: 0.0,
                    share_above_bound: summary.above_bound as f64 / states as f64,
                    worst_normwise_epsilon: summary.worst_normwise_epsilon,
                    worst_normwise_output: summary.worst_normwise_output,
                };
                result.sensitivity_epsilon = sensitivity(
                    &result,
                    function,
                    &params,
                    &mount64,
                    &motor64,
                    &summary.worst_drawn,
                    seed,
                )?;
                results.push(result);
            }
        }
    }
    Ok(results)
}

/// A relative perturbation of ±ε_f32/2.
fn perturb(generator: &mut ChaCha8Rng, value: f64) -> f64 {
    value * (1.0 + 0.5 * f64::from(f32::EPSILON) * symmetric(generator))
}

/// [`FunctionAccuracy::sensitivity_epsilon`] of a function's worst output.
fn sensitivity(
    result: &FunctionAccuracy,
    function: usize,
    params: &wip_dynamics::general::Params,
    mount: &ImuMount,
    motor: &Motor,
    s: &Sample<f64>,
    seed: u64,
) -> Result<f64, String> {
    let model = AnyModel::new(params).map_err(|e| e.to_string())?;
    let exact = evaluate(&model, mount, motor, s)?[function][result.worst_output];
    let mut generator = ChaCha8Rng::seed_from_u64(seed ^ 0x5e45_1714);
    let mut largest = 0.0f64;
    for _ in 0..64 {
        let mut p = *params;
        for (_, value) in p.fields_mut() {
            *value = perturb(&mut generator, *value);
        }
        let mut g = |v: f64| perturb(&mut generator, v);
        let perturbed = Sample {
            state: s.state.map(&mut g),
            torques: s.torques.map(&mut g),
            w: s.w.map(&mut g),
            v: s.v.map(&mut g),
            voltages: s.voltages.map(&mut g),
            // The equilibrium stays one: only its position, heading and speed
            // are perturbed (a perturbed upright pitch is not at rest).
            equilibrium: {
                let mut e = s.equilibrium;
                for i in [state::X_O, state::Y_O, state::YAW, state::SPEED] {
                    e[i] = g(e[i]);
                }
                e
            },
        };
        let mount = ImuMount {
            x: g(mount.x),
            z: g(mount.z),
        };
        let motor = Motor {
            resistance: g(motor.resistance),
            torque_constant: g(motor.torque_constant),
            back_emf_constant: g(motor.back_emf_constant),
            supply_voltage: motor.supply_voltage,
        };
        let model = AnyModel::new(&p).map_err(|e| e.to_string())?;
        let value = evaluate(&model, &mount, &motor, &perturbed)?[function][result.worst_output];
        let change = (value - exact).abs()
            / result.worst_reference.abs().max(result.worst_floor)
            / f64::from(f32::EPSILON);
        largest = largest.max(change);
    }
    Ok(largest)
}

/// One function's errors over the sample, accumulated a state at a time.
struct Summary {
    /// Per output, the sum of the reference's squares, then its floor.
    squares: Vec<f64>,
    floors: Vec<f64>,
    worst_epsilon: f64,
    worst_output: usize,
    worst_state: [f64; 7],
    worst_reference: f64,
    worst_floor: f64,
    worst_drawn: Sample<f64>,
    worst_normwise_epsilon: f64,
    worst_normwise_output: usize,
    above_bound: usize,
    histogram: MedianHistogram,
}

impl Summary {
    fn new(count: usize) -> Summary {
        Summary {
            squares: vec![0.0; count],
            floors: vec![0.0; count],
            worst_epsilon: 0.0,
            worst_output: 0,
            worst_state: [0.0; 7],
            worst_reference: 0.0,
            worst_floor: 0.0,
            worst_drawn: Sample {
                state: State::zeros(),
                torques: Torques::zeros(),
                w: Torques::zeros(),
                v: Torques::zeros(),
                voltages: Torques::zeros(),
                equilibrium: State::zeros(),
            },
            worst_normwise_epsilon: 0.0,
            worst_normwise_output: 0,
            above_bound: 0,
            histogram: MedianHistogram::new(),
        }
    }

    fn add_square(&mut self, reference: &[f64], function: &str) -> Result<(), String> {
        if reference.len() != self.squares.len() {
            return Err(format!(
                "`{function}` gave {} outputs, expected {}",
                reference.len(),
                self.squares.len()
            ));
        }
        for (square, value) in self.squares.iter_mut().zip(reference) {
            *square += value * value;
        }
        Ok(())
    }

    fn set_floors(&mut self, states: usize) {
        self.floors = self
            .squares
            .iter()
            .map(|s| FLOOR_FRACTION * (s / states as f64).sqrt())
            .collect();
    }

    /// The error of one output, ε_f32 (a structural zero's nonzero f32 value
    /// and NaN are infinite).
    fn error(y32: f64, y64: f64, floor: f64) -> f64 {
        let error = if floor == 0.0 {
            if y32 == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        } else {
            (y32 - y64).abs() / y64.abs().max(floor) / f64::from(f32::EPSILON)
        };
        if error.is_nan() {
            f64::INFINITY
        } else {
            error
        }
    }

    /// The largest error over the outputs at one state.
    fn largest_error(&self, single: &[f64], reference: &[f64]) -> f64 {
        single
            .iter()
            .zip(reference)
            .zip(&self.floors)
            .map(|((y32, y64), floor)| Summary::error(*y32, *y64, *floor))
            .fold(0.0, f64::max)
    }

    /// Adds one state's errors to the worst and the share above the bound;
    /// returns the state's largest error.
    fn errors(
        &mut self,
        single: &[f64],
        reference: &[f64],
        at_equilibrium: bool,
        drawn: &Sample<f64>,
    ) -> f64 {
        let mut largest = 0.0f64;
        for (output, ((y32, y64), floor)) in
            single.iter().zip(reference).zip(&self.floors).enumerate()
        {
            let error = Summary::error(*y32, *y64, *floor);
            if *floor > 0.0 {
                let normwise =
                    (y32 - y64).abs() / (floor / FLOOR_FRACTION) / f64::from(f32::EPSILON);
                if normwise > self.worst_normwise_epsilon {
                    self.worst_normwise_epsilon = normwise;
                    self.worst_normwise_output = output;
                }
            }
            largest = largest.max(error);
            if error > self.worst_epsilon {
                self.worst_epsilon = error;
                self.worst_output = output;
                let state = if at_equilibrium {
                    drawn.equilibrium
                } else {
                    drawn.state
                };
                self.worst_state = core::array::from_fn(|i| state[i]);
                self.worst_reference = *y64;
                self.worst_floor = *floor;
                self.worst_drawn = *drawn;
            }
        }
        if !(largest <= BOUND_IN_EPSILON) {
            self.above_bound += 1;
        }
        largest
    }
}

/// Bins per octave of the median's histogram.
const BINS_PER_OCTAVE: f64 = 256.0;
/// The octaves it spans, 2⁻⁶⁴ to 2⁶⁴ ε (values beyond fall in its end bins).
const OCTAVES: f64 = 128.0;

/// The exact median of a stream seen twice, in bounded memory: the first
/// time every value is counted in a logarithmic histogram (zero and infinity
/// in bins of their own), which finds the bin that holds the median; the
/// second time only the values of that bin are kept, and the median is
/// selected among them. The median is the element at index n/2 of the sorted
/// values, as a sort of every value would give it.
struct MedianHistogram {
    counts: Vec<u64>,
    /// The median's bin and how many values lie below it.
    bracket: Option<(usize, u64)>,
    kept: Vec<f64>,
}

impl MedianHistogram {
    fn new() -> MedianHistogram {
        MedianHistogram {
            counts: vec![0; (OCTAVES * BINS_PER_OCTAVE) as usize + 2],
            bracket: None,
            kept: Vec::new(),
        }
    }

    fn bin(&self, value: f64) -> usize {
        let last = self.counts.len() - 1;
        if value == 0.0 {
            0
        } else if !value.is_finite() {
            last
        } else {
            let position = ((value.log2() + OCTAVES / 2.0) * BINS_PER_OCTAVE).floor();
            1 + position.clamp(0.0, (last - 2) as f64) as usize
        }
    }

    fn add(&mut self, value: f64) {
        let bin = self.bin(value);
        self.counts[bin] += 1;
    }

    fn bracket_median(&mut self, states: usize) {
        let rank = (states / 2) as u64;
        let mut below = 0;
        for (bin, count) in self.counts.iter().enumerate() {
            if below + count > rank {
                self.bracket = Some((bin, below));
                return;
            }
            below += count;
        }
    }

    fn collect(&mut self, value: f64) {
        if let Some((bin, _)) = self.bracket {
            if self.bin(value) == bin {
                self.kept.push(value);
            }
        }
    }

    fn median(&self) -> f64 {
        let Some((_, below)) = self.bracket else {
            return f64::NAN;
        };
        let total: u64 = self.counts.iter().sum();
        let rank = usize::try_from(total / 2 - below).unwrap_or(0);
        let mut kept = self.kept.clone();
        kept.sort_by(f64::total_cmp);
        kept.get(rank).copied().unwrap_or(f64::NAN)
    }
}

/// The results as a Markdown table: one row per function, the worst and
/// median of each robot in each way of building the f32 model.
#[must_use]
pub fn markdown(results: &[FunctionAccuracy]) -> String {
    let mut text = String::from(
        "| function | Table I, f32 precompute: worst (median) | Table I, f64 precompute | Balboa, f32 precompute | Balboa, f64 precompute |\n| --- | --- | --- | --- | --- |\n",
    );
    for (function, _) in FUNCTIONS {
        let mut row = format!("| `{function}` |");
        for robot in ["table-i", "balboa"] {
            for route in ["f32 precompute", "f64 precompute"] {
                let cell = results
                    .iter()
                    .find(|r| r.function == function && r.robot == robot && r.precompute == route)
                    .map_or("–".to_string(), |r| {
                        if r.worst_epsilon <= BOUND_IN_EPSILON {
                            format!("{:.1} ({:.2})", r.worst_epsilon, r.median_epsilon)
                        } else {
                            format!(
                                "{:.0} ({:.2}) [{:.0}]",
                                r.worst_epsilon, r.median_epsilon, r.sensitivity_epsilon
                            )
                        }
                    });
                let _ = write!(row, " {cell} |");
            }
        }
        text.push_str(&row);
        text.push('\n');
    }
    text
}

/// The results as CSV: one row per robot, function and precompute.
#[must_use]
pub fn csv(results: &[FunctionAccuracy]) -> String {
    let mut text = String::from("robot,model,function,precompute,median_epsilon,worst_epsilon,worst_output,worst_reference,worst_floor,sensitivity_epsilon,share_above_bound,worst_normwise_epsilon,x_o,y_o,theta,alpha,alpha_dot,v,theta_dot\n");
    for r in results {
        let s = r.worst_state;
        let _ = writeln!(
            text,
            "{},{},{},{},{:.6e},{:.6e},{},{:.9e},{:.9e},{:.6e},{:.6e},{:.6e},{},{},{},{},{},{},{}",
            r.robot,
            r.model,
            r.function,
            r.precompute,
            r.median_epsilon,
            r.worst_epsilon,
            r.worst_output,
            r.worst_reference,
            r.worst_floor,
            r.sensitivity_epsilon,
            r.share_above_bound,
            r.worst_normwise_epsilon,
            s[0],
            s[1],
            s[2],
            s[3],
            s[4],
            s[5],
            s[6]
        );
    }
    text
}

/// Writes `accuracy.csv`, `accuracy.json` and `accuracy.md` into `out`,
/// atomically as a set.
pub fn write_accuracy(
    out: &Path,
    states: usize,
    seed: u64,
    results: &[FunctionAccuracy],
) -> Result<Vec<PathBuf>, String> {
    #[derive(Serialize)]
    struct Report<'a> {
        states: usize,
        seed: u64,
        floor_fraction_of_rms: f64,
        bound_in_epsilon: f64,
        functions: &'a [FunctionAccuracy],
    }
    let json = serde_json::to_vec_pretty(&Report {
        states,
        seed,
        floor_fraction_of_rms: FLOOR_FRACTION,
        bound_in_epsilon: BOUND_IN_EPSILON,
        functions: results,
    })
    .map_err(|e| e.to_string())?;
    write_files_atomically(
        out,
        vec![
            (
                "accuracy.csv".to_string(),
                bytes_writer(csv(results).into_bytes()),
            ),
            ("accuracy.json".to_string(), bytes_writer(json)),
            (
                "accuracy.md".to_string(),
                bytes_writer(markdown(results).into_bytes()),
            ),
        ],
    )
    .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::MedianHistogram;

    #[test]
    fn the_streamed_median_is_the_sorted_median_exactly() {
        // Values spread over many octaves, with zeros, infinities and ties.
        let mut state = 0x1234_5678_u64;
        let mut values: Vec<f64> = (0..10_001)
            .map(|i| {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1);
                match i % 97 {
                    0 => 0.0,
                    1 => f64::INFINITY,
                    2 => 0.5,
                    _ => ((state >> 11) as f64 / (1u64 << 53) as f64) * 2f64.powi((i % 40) - 20),
                }
            })
            .collect();
        let mut histogram = MedianHistogram::new();
        values.iter().for_each(|v| histogram.add(*v));
        histogram.bracket_median(values.len());
        values.iter().for_each(|v| histogram.collect(*v));
        let streamed = histogram.median();
        values.sort_by(f64::total_cmp);
        assert_eq!(streamed, values[values.len() / 2]);
        // And it keeps only the median's bin, not the stream.
        assert!(
            histogram.kept.len() < values.len() / 20,
            "{}",
            histogram.kept.len()
        );
    }
}
