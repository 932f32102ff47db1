//! The robot's motion reconstructed from its sensor log, as a careful
//! engineer does it offline: the log resampled on a uniform grid; the pitch
//! from the integrated gyro with its bias and drift fitted to the
//! motion-compensated accelerometer over the whole log (so a log that
//! starts while the robot already balances is not mistaken for a still
//! one); the yaw rate from the gyro; the speed from the accelerometer
//! integrated in momentum form (no acceleration enters it), the encoders'
//! below 0.5 Hz.
//!
//! The regression takes the motion at the grid's points ([`Points`]), as
//! the sensors give it there, unfiltered: it filters what it builds from
//! them, and the command, once and alike. The cells' means ([`Motion`]'s
//! own fields, low-passed) serve the validation's predictions and the
//! report.

use wip_dynamics::general::Params;
use wip_dynamics::kernels as paper_kernels;

use super::known::Known;
use super::IdentifyError;
use wip_sim::sensor_log::LogRow;

/// The reconstruction's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Filtering {
    /// The low-pass filter's cutoff, Hz.
    pub cutoff: f64,
    /// The Coulomb friction's smoothing rate ω_c, rad/s: its direction is tanh(ω/ω_c).
    pub coulomb_rate: f64,
}

/// The crossover below which the accelerometer corrects the integrated
/// gyro's pitch, Hz.
pub const PITCH_CROSSOVER: f64 = 0.2;

/// A stretch of the log dropped because a sensor sat at its full scale.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Saturation {
    /// The channel (`gyro_y`, `acc_x`, …).
    pub channel: &'static str,
    /// From, s.
    pub from_s: f64,
    /// To, s.
    pub to_s: f64,
    /// The value it sat at.
    pub value: f64,
}

/// The reconstructed motion at the middles of the grid's cells.
#[derive(Clone, Debug)]
pub struct Motion {
    /// The grid's period, s.
    pub period: f64,
    /// The cells' middle times, s.
    pub time: Vec<f64>,
    /// α, rad.
    pub pitch: Vec<f64>,
    /// α̇, rad/s.
    pub pitch_rate: Vec<f64>,
    /// v, m/s.
    pub speed: Vec<f64>,
    /// θ̇, rad/s.
    pub yaw_rate: Vec<f64>,
    /// The command filtered as the motion, [right, left].
    pub command: Vec<[f64; 2]>,
    /// The command as logged (held over the cell).
    pub raw_command: Vec<[f64; 2]>,
    /// Whether the cell enters the regression (not near a saturated
    /// stretch or the log's ends, where the filter has no data).
    pub usable: Vec<bool>,
    /// The gyro's bias, rad/s: x and z from their mean against the
    /// reconstructed motion, y at the log's middle from the pitch fit.
    pub gyro_bias: [f64; 3],
    /// The y gyro bias's drift, rad/s².
    pub gyro_bias_drift: f64,
    /// The RMS of the accelerometer's pitch against the fitted pitch, rad.
    pub accelerometer_pitch_rms: f64,
    /// The stretches dropped.
    pub saturations: Vec<Saturation>,
    /// The motion at the grid's points, unfiltered, for the regression in
    /// momentum form.
    pub points: Points,
}

/// The motion at the grid's points t_k, as the sensors give it there
/// (not low-passed): the regression's momentum form filters the
/// momentum's columns once, as it does the command.
#[derive(Clone, Debug)]
pub struct Points {
    /// α, rad.
    pub pitch: Vec<f64>,
    /// α̇, rad/s: the gyro less its fitted bias.
    pub pitch_rate: Vec<f64>,
    /// v, m/s: the encoders' below the crossover, the accelerometer's
    /// integrated (the trapezoid rule) above it.
    pub speed: Vec<f64>,
    /// θ̇, rad/s, from the gyro.
    pub yaw_rate: Vec<f64>,
    /// Each wheel's angle relative to the body from its encoder, rad,
    /// [right, left].
    pub wheel_angles: Vec<[f64; 2]>,
    /// The command held from t_k until t_{k+1}, [right, left].
    pub command: Vec<[f64; 2]>,
    /// The accelerometer's integral that the speed comes from.
    pub strapdown: Strapdown,
    /// The Coulomb friction's smoothing rate ω_c, rad/s.
    pub coulomb_rate: f64,
    /// The filter both sides of the regression pass through.
    pub smoother: Smoother,
}

/// The speed from the accelerometer in momentum form: its reading (x and z)
/// is f = A(α) ν̇ + c(α, ν) = d/dt (A ν) − α̇ (∂A/∂α) ν + c, so
/// A(α_k) ν_k = A(α_0) ν_0 + ∫ (f − c + α̇ (∂A/∂α) ν) dt, solved for v with
/// α̇ and θ̇ from the gyro; the encoders' speed below the crossover.
///
/// A reading at t_k is taken before the row's command acts: the left limit
/// of f, which jumps at t_k by A ΔM⁻¹ B Δu. The trapezoid rule over the
/// cell after t_k needs the right limit, so [`Strapdown::speed`] takes the
/// jumps (from the model at an estimate); without them the speed is late
/// by half a step in its command-driven part.
#[derive(Clone, Debug)]
pub struct Strapdown {
    period: f64,
    start: [f64; 2],
    /// f − c + α̇ (∂A/∂α) ν at each point (the reading's left limit).
    integrand: Vec<[f64; 2]>,
    /// A(α) (α̇, 0, θ̇) at each point.
    others: Vec<[f64; 2]>,
    /// A(α) at each point: the reading's coefficients on (α̈, v̇, θ̈).
    pub gain: Vec<[[f64; 3]; 2]>,
    /// The encoders' speed at each point (their quantization differenced).
    encoder_speed: Vec<f64>,
    crossover: Smoother,
}

impl Strapdown {
    /// The speed at the grid's points; `jumps`, where given, is each
    /// reading's jump at its point (right limit less left).
    #[must_use]
    pub fn speed(&self, jumps: Option<&[[f64; 2]]>) -> Vec<f64> {
        let count = self.integrand.len();
        let mut integral = vec![self.start; count];
        for k in 1..count {
            let jump = jumps.map_or([0.0; 2], |j| j[k - 1]);
            for axis in 0..2 {
                integral[k][axis] = integral[k - 1][axis]
                    + 0.5
                        * (self.integrand[k][axis] + self.integrand[k - 1][axis] + jump[axis])
                        * self.period;
            }
        }
        // The integral's drift (the readings' bias integrated), per axis:
        // the slow part of what the encoders' speed leaves unexplained.
        let unexplained: Vec<Vec<f64>> = (0..2)
            .map(|axis| {
                let x: Vec<f64> = (0..count)
                    .map(|k| {
                        integral[k][axis]
                            - self.others[k][axis]
                            - self.gain[k][axis][1] * self.encoder_speed[k]
                    })
                    .collect();
                self.crossover.apply(&x)
            })
            .collect();
        (0..count)
            .map(|k| {
                let unit = [self.gain[k][0][1], self.gain[k][1][1]];
                let target = [0, 1]
                    .map(|axis| integral[k][axis] - self.others[k][axis] - unexplained[axis][k]);
                (unit[0] * target[0] + unit[1] * target[1])
                    / (unit[0] * unit[0] + unit[1] * unit[1])
            })
            .collect()
    }
}

/// The zero-phase low-pass filter of the reconstruction, with its padding.
#[derive(Clone, Copy, Debug)]
pub struct Smoother {
    filter: Butterworth,
    pad: usize,
}

impl Smoother {
    /// The filter at `cutoff` Hz for samples at `rate` Hz.
    #[must_use]
    pub fn new(cutoff: f64, rate: f64) -> Smoother {
        Smoother {
            filter: Butterworth::new(cutoff, rate),
            pad: (3.0 * rate / cutoff).ceil() as usize,
        }
    }

    /// `x` filtered forward and backward.
    #[must_use]
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        self.filter.zero_phase(x, self.pad)
    }
}

/// A second-order Butterworth low-pass section (bilinear transform, the
/// cutoff prewarped), run forward then backward: zero phase, fourth order in
/// magnitude.
#[derive(Clone, Copy, Debug)]
struct Butterworth {
    b: [f64; 3],
    a: [f64; 2],
}

impl Butterworth {
    fn new(cutoff: f64, rate: f64) -> Butterworth {
        let k = (core::f64::consts::PI * cutoff / rate).tan();
        let q = core::f64::consts::FRAC_1_SQRT_2;
        let norm = 1.0 / (1.0 + k / q + k * k);
        let b0 = k * k * norm;
        Butterworth {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - k / q + k * k) * norm],
        }
    }

    fn pass(&self, x: &[f64]) -> Vec<f64> {
        // Started at rest at the first value, so that a constant passes unchanged.
        let first = x.first().copied().unwrap_or(0.0);
        let (mut x1, mut x2, mut y1, mut y2) = (first, first, first, first);
        x.iter()
            .map(|&x0| {
                let y0 = self.b[0] * x0 + self.b[1] * x1 + self.b[2] * x2
                    - self.a[0] * y1
                    - self.a[1] * y2;
                (x2, x1, y2, y1) = (x1, x0, y1, y0);
                y0
            })
            .collect()
    }

    /// Zero-phase filtering: forward, then backward, the ends padded by
    /// odd reflection so that a ramp passes through: about the end's value
    /// on a line fitted to the first (last) quarter of the padding, so that
    /// one noisy end sample does not pin the filtered signal over the
    /// filter's reach.
    fn zero_phase(&self, x: &[f64], pad: usize) -> Vec<f64> {
        let n = x.len();
        if n < 2 {
            return x.to_vec();
        }
        let pad = pad.min(n - 1);
        let window = (pad / 4).clamp(1, n - 1) + 1;
        // The value at the end of the line fitted to `values` (index 0 the end).
        let pivot = |values: &mut dyn Iterator<Item = f64>| {
            let (mut s0, mut s1, mut s2, mut sy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for (i, y) in values.enumerate() {
                let t = i as f64;
                s0 += 1.0;
                s1 += t;
                s2 += t * t;
                sy += y;
                sxy += t * y;
            }
            let determinant = s0 * s2 - s1 * s1;
            if determinant.abs() < 1e-12 {
                sy / s0
            } else {
                (s2 * sy - s1 * sxy) / determinant
            }
        };
        let first = pivot(&mut x[..window].iter().copied());
        let last = pivot(&mut x[n - window..].iter().rev().copied());
        let mut extended = Vec::with_capacity(n + 2 * pad);
        for i in (1..=pad).rev() {
            extended.push(2.0 * first - x[i]);
        }
        extended.extend_from_slice(x);
        for i in 1..=pad {
            extended.push(2.0 * last - x[n - 1 - i]);
        }
        let forward = self.pass(&extended);
        let mut backward: Vec<f64> = forward.into_iter().rev().collect();
        backward = self.pass(&backward);
        backward.reverse();
        backward[pad..pad + n].to_vec()
    }
}

/// The median of positive steps.
fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// Linear interpolation of `values` (at `times`) at `at`, with the index
/// hint advanced monotonically.
fn interpolate(times: &[f64], values: &[f64], at: f64, hint: &mut usize) -> f64 {
    while *hint + 1 < times.len() - 1 && times[*hint + 1] <= at {
        *hint += 1;
    }
    let (t0, t1) = (times[*hint], times[*hint + 1]);
    let w = ((at - t0) / (t1 - t0)).clamp(0.0, 1.0);
    values[*hint] * (1.0 - w) + values[*hint + 1] * w
}

/// The channels that a sensor can saturate, with their readings.
fn channels(rows: &[LogRow]) -> [(&'static str, Vec<f64>); 6] {
    let get = |f: fn(&LogRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    [
        ("gyro_x", get(|r| r.gyro[0])),
        ("gyro_y", get(|r| r.gyro[1])),
        ("gyro_z", get(|r| r.gyro[2])),
        ("acc_x", get(|r| r.accelerometer[0])),
        ("acc_y", get(|r| r.accelerometer[1])),
        ("acc_z", get(|r| r.accelerometer[2])),
    ]
}

/// The stretches where a channel sits at its largest magnitude for three
/// rows or more: a sensor at its full scale (a real motion does not stay
/// exactly at its extreme).
fn saturations(rows: &[LogRow]) -> Vec<Saturation> {
    let mut out = Vec::new();
    for (channel, values) in channels(rows) {
        let peak = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let (low, high) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                (l.min(*v), h.max(*v))
            });
        // A channel that never changes (a sensor off, or a log at rest
        // without noise) has no full scale to sit at.
        if peak == 0.0 || high == low {
            continue;
        }
        let mut k = 0;
        while k < values.len() {
            if values[k].abs() >= peak {
                let start = k;
                while k < values.len() && values[k].abs() >= peak {
                    k += 1;
                }
                if k - start >= 3 {
                    out.push(Saturation {
                        channel,
                        from_s: rows[start].time,
                        to_s: rows[k - 1].time,
                        value: values[start],
                    });
                }
            } else {
                k += 1;
            }
        }
    }
    out
}

/// The fewest rows and seconds a log needs for a filter at `cutoff` Hz: ten
/// of the filter's time constants of data past its edges at each end.
pub fn shortest_log(cutoff: f64) -> f64 {
    (40.0 / cutoff).max(2.0)
}

/// Reconstructs the motion of one log.
pub fn reconstruct(
    rows: &[LogRow],
    known: &Known,
    filtering: &Filtering,
    model: &Params,
    log: &str,
) -> Result<Motion, IdentifyError> {
    let bad = |message: String| IdentifyError::Input(format!("log `{log}`: {message}"));
    let needed = shortest_log(filtering.cutoff);
    if rows.len() < 3 || rows[rows.len() - 1].time - rows[0].time < needed {
        let span = if rows.len() < 2 {
            0.0
        } else {
            rows[rows.len() - 1].time - rows[0].time
        };
        return Err(bad(format!(
            "{} rows spanning {span} s; a filter at {} Hz needs at least {needed} s of log (lower --cutoff or log longer)",
            rows.len(),
            filtering.cutoff
        )));
    }
    let steps: Vec<f64> = rows.windows(2).map(|w| w[1].time - w[0].time).collect();
    let period = median(steps);
    let rate = 1.0 / period;
    if filtering.cutoff >= rate / 4.0 {
        return Err(bad(format!(
            "--cutoff {} Hz is not below a quarter of the log's rate ({} Hz): accepted below {} Hz",
            filtering.cutoff,
            rate,
            rate / 4.0
        )));
    }
    // The encoders: a jump of more than a quarter revolution between rows
    // is no wheel's motion (a wrong counts_per_revolution, or a glitch).
    let per_count = core::f64::consts::TAU / f64::from(known.counts_per_revolution);
    for (k, w) in rows.windows(2).enumerate() {
        for side in 0..2 {
            let jump = (w[1].counts[side] - w[0].counts[side]).unsigned_abs() as f64;
            if jump * per_count > core::f64::consts::FRAC_PI_2 {
                return Err(bad(format!(
                    "line {}: enc_{} jumps by {jump} counts in one row, more than a quarter revolution at encoders.counts_per_revolution = {} (is the known file's count right?)",
                    k + 3,
                    if side == 0 { "right" } else { "left" },
                    known.counts_per_revolution
                )));
            }
        }
    }
    if let super::known::KnownDrive::Voltage(motor) = known.drive {
        for (k, r) in rows.iter().enumerate() {
            for (side, value) in r.command.iter().enumerate() {
                if value.abs() > 1.05 * motor.supply_voltage {
                    return Err(bad(format!(
                        "line {}: u_{} = {value} V exceeds the known supply of {} V (motor.supply_voltage): the log's commands contradict the known file",
                        k + 2,
                        if side == 0 { "right" } else { "left" },
                        motor.supply_voltage
                    )));
                }
            }
        }
    }

    // The uniform grid over the log.
    let t0 = rows[0].time;
    let count = ((rows[rows.len() - 1].time - t0) / period).floor() as usize + 1;
    let times: Vec<f64> = rows.iter().map(|r| r.time).collect();
    let grid: Vec<f64> = (0..count).map(|k| t0 + k as f64 * period).collect();
    let on_grid = |values: &[f64]| -> Vec<f64> {
        let mut hint = 0;
        grid.iter()
            .map(|&t| interpolate(&times, values, t, &mut hint))
            .collect()
    };
    let column = |f: &dyn Fn(&LogRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let held = |side: usize| -> Vec<f64> {
        // A command holds from its row's t until the next row. A row's time
        // as written (a decimal) and the grid's (t₀ + k T) differ by
        // rounding: within a millionth of the period they are the same
        // instant, or the command would act a sample late.
        let mut k = 0;
        grid.iter()
            .map(|&t| {
                while k + 1 < rows.len() && rows[k + 1].time <= t + 1e-6 * period {
                    k += 1;
                }
                rows[k].command[side]
            })
            .collect()
    };
    let filter = Butterworth::new(filtering.cutoff, rate);
    let pad = (3.0 * rate / filtering.cutoff).ceil() as usize;
    let smooth = |x: &[f64]| filter.zero_phase(x, pad);

    let gyro: Vec<Vec<f64>> = (0..3)
        .map(|axis| on_grid(&column(&|r: &LogRow| r.gyro[axis])))
        .collect();
    let accelerometer: Vec<Vec<f64>> = (0..3)
        .map(|axis| smooth(&on_grid(&column(&|r: &LogRow| r.accelerometer[axis]))))
        .collect();
    let wheel: Vec<Vec<f64>> = (0..2)
        .map(|side| {
            smooth(&on_grid(&column(&|r: &LogRow| {
                r.counts[side] as f64 * per_count
            })))
        })
        .collect();
    let raw_command: Vec<[f64; 2]> = {
        let (right, left) = (held(0), held(1));
        right.iter().zip(&left).map(|(r, l)| [*r, *l]).collect()
    };
    let command_filtered: Vec<Vec<f64>> = (0..2)
        .map(|side| smooth(&raw_command.iter().map(|c| c[side]).collect::<Vec<_>>()))
        .collect();
    // Where the pitch gyro sat at its full scale its integral is lost: the
    // reading is bridged linearly across the stretch, and the pitch after it
    // gets an offset of its own in the fit (a segment per stretch).
    let motion_saturations = saturations(rows);
    let gyro_saturations: Vec<(f64, f64)> = motion_saturations
        .iter()
        .filter(|s| s.channel == "gyro_y")
        .map(|s| (s.from_s, s.to_s))
        .collect();
    let mut segment = vec![0usize; count];
    let mut inside = vec![false; count];
    for k in 0..count {
        let t = grid[k];
        segment[k] = gyro_saturations.iter().filter(|(_, to)| t > *to).count();
        inside[k] = gyro_saturations
            .iter()
            .any(|(from, to)| t >= *from - period && t <= *to + period);
    }
    let mut pitch_rate_raw = gyro[1].clone();
    let mut k = 0;
    while k < count {
        if inside[k] {
            let start = k;
            while k < count && inside[k] {
                k += 1;
            }
            let before = if start > 0 {
                pitch_rate_raw[start - 1]
            } else {
                0.0
            };
            let after = if k < count { pitch_rate_raw[k] } else { before };
            let span = (k - start + 1) as f64;
            for (i, value) in pitch_rate_raw[start..k].iter_mut().enumerate() {
                let w = (i + 1) as f64 / span;
                *value = before * (1.0 - w) + after * w;
            }
        } else {
            k += 1;
        }
    }
    let pitch_rate_filtered = smooth(&pitch_rate_raw);

    // The integrated gyro, G(t) = ∫ gyro_y dt (the trapezoid rule).
    let mut integral = vec![0.0; count];
    for k in 1..count {
        integral[k] = integral[k - 1] + 0.5 * (pitch_rate_raw[k] + pitch_rate_raw[k - 1]) * period;
    }
    let (r, b) = (model.r, model.b);
    let mid = |x: &[f64], k: usize| 0.5 * (x[k] + x[k + 1]);
    let cells = count - 1;
    let duration = grid[count - 1] - grid[0];
    let centre = 0.5 * duration;

    // The kinematics at the cells' middles.
    // The rates at the grid's points, for the accelerations (central differences).
    let wheel_rate_at = |side: usize, k: usize| -> f64 {
        let (lo, hi) = (k.saturating_sub(1), (k + 1).min(count - 1));
        (wheel[side][hi] - wheel[side][lo]) / ((hi - lo) as f64 * period)
    };

    // The pitch: α = α₀ + G(t) − b₀ (t − t_c) − b₁ (t − t_c)²/2, fitted to
    // the accelerometer's pitch with the motion's accelerations removed.
    let mut coefficients = [0.0, 0.0, 0.0];
    let mut offsets = vec![0.0; gyro_saturations.len() + 1];
    // A first guess from the raw accelerometer.
    let tilt = |k: usize| accelerometer[0][k].atan2(accelerometer[2][k]);
    let mut accelerometer_pitch: Vec<f64> = (0..count).map(|k| -tilt(k)).collect();
    let mut pitch: Vec<f64> = vec![0.0; count];
    let mut rms = 0.0;
    let g = model.g;
    // Then the gyro's slow wander (a bias's random walk) that a quadratic
    // cannot follow: the pitch corrected by the accelerometer's below a
    // crossover of 0.2 Hz, where its noise (averaged) and the encoders'
    // differenced speed (in its motion compensation) are small.
    let slow = Butterworth::new(PITCH_CROSSOVER.min(filtering.cutoff / 4.0), rate);
    let slow_pad = (3.0 * rate / PITCH_CROSSOVER).ceil() as usize;
    let mut correction = vec![0.0; count];
    let mut correction_rate = vec![0.0; count];
    // The pitch rate: the filtered gyro less its fitted bias and drift, plus
    // the accelerometer's slow correction.
    let rate_of = |coefficients: &[f64; 3], correction_rate: &[f64]| -> Vec<f64> {
        (0..count)
            .map(|k| {
                pitch_rate_filtered[k]
                    - coefficients[1]
                    - coefficients[2] * (grid[k] - grid[0] - centre)
                    + correction_rate[k]
            })
            .collect()
    };
    for iteration in 0..7 {
        if iteration < 4 {
            (offsets, coefficients[1], coefficients[2]) = fit_pitch(
                &grid,
                &integral,
                &accelerometer_pitch,
                centre,
                &segment,
                &inside,
            )?;
        } else {
            let difference: Vec<f64> = (0..count)
                .map(|k| accelerometer_pitch[k] - pitch[k] + correction[k])
                .collect();
            correction = slow.zero_phase(&difference, slow_pad);
            correction_rate = (0..count)
                .map(|k| {
                    let (lo, hi) = (k.saturating_sub(1), (k + 1).min(count - 1));
                    (correction[hi] - correction[lo]) / ((hi - lo) as f64 * period)
                })
                .collect();
        }
        for k in 0..count {
            let s = grid[k] - grid[0] - centre;
            pitch[k] = offsets[segment[k]] + integral[k]
                - coefficients[1] * s
                - 0.5 * coefficients[2] * s * s
                + correction[k];
        }
        let pitch_rate = rate_of(&coefficients, &correction_rate);
        // The motion at the grid's points for the accelerometer's model.
        let speed_at =
            |k: usize| r * (0.5 * (wheel_rate_at(0, k) + wheel_rate_at(1, k)) + pitch_rate[k]);
        let yaw_at = |k: usize| r * (wheel_rate_at(0, k) - wheel_rate_at(1, k)) / (2.0 * b);
        let mut squares = 0.0;
        for k in 0..count {
            let (lo, hi) = (k.saturating_sub(1), (k + 1).min(count - 1));
            let span = (hi - lo) as f64 * period;
            let accelerations = [
                (pitch_rate[hi] - pitch_rate[lo]) / span,
                (speed_at(hi) - speed_at(lo)) / span,
                (yaw_at(hi) - yaw_at(lo)) / span,
            ];
            let (sine, cosine) = pitch[k].sin_cos();
            let predicted = paper_kernels::imu_terms(
                &paper_params(g),
                sine,
                cosine,
                pitch_rate[k],
                speed_at(k),
                yaw_at(k),
                accelerations[0],
                accelerations[1],
                accelerations[2],
                known.imu.0,
                known.imu.1,
            );
            let predicted_tilt = predicted[3].atan2(predicted[5]);
            let error = wrap(predicted_tilt - tilt(k));
            accelerometer_pitch[k] = pitch[k] + error;
            squares += error * error;
        }
        rms = (squares / count as f64).sqrt();
    }
    let pitch_rate_grid = rate_of(&coefficients, &correction_rate);
    let speed_grid: Vec<f64> = (0..count)
        .map(|k| r * (0.5 * (wheel_rate_at(0, k) + wheel_rate_at(1, k)) + pitch_rate_grid[k]))
        .collect();
    let encoder_yaw: Vec<f64> = (0..count)
        .map(|k| r * (wheel_rate_at(0, k) - wheel_rate_at(1, k)) / (2.0 * b))
        .collect();
    // The yaw rate from the gyro, θ̇ = ω_z cos α − ω_x sin α (the body's
    // angular velocity in B is (−θ̇ sin α, α̇, θ̇ cos α)), its x and z biases
    // fitted to the encoders' yaw rate over the whole log: the gyro's noise
    // is far below the encoders' quantization differenced.
    let gyro_x = smooth(&gyro[0]);
    let gyro_z = smooth(&gyro[2]);
    let (bias_x, bias_z) = {
        let mut normal = nalgebra::Matrix2::<f64>::zeros();
        let mut right = nalgebra::Vector2::<f64>::zeros();
        for k in 0..count {
            let (sine, cosine) = pitch[k].sin_cos();
            let row = nalgebra::Vector2::new(-sine, cosine);
            let y = gyro_z[k] * cosine - gyro_x[k] * sine - encoder_yaw[k];
            normal += row * row.transpose();
            right += row * y;
        }
        // b_x is seen only through sin α: regularized toward zero.
        normal[(0, 0)] += 1e-6 * count as f64;
        normal[(1, 1)] += 1e-12 * count as f64;
        let solved = normal.lu().solve(&right).unwrap_or_default();
        (solved[0], solved[1])
    };
    let yaw_grid: Vec<f64> = (0..count)
        .map(|k| {
            let (sine, cosine) = pitch[k].sin_cos();
            (gyro_z[k] - bias_z) * cosine - (gyro_x[k] - bias_x) * sine
        })
        .collect();
    // The encoders' yaw rate against the gyro's: a wrong
    // counts_per_revolution, r or b scales one against the other.
    let (cross, own, gyro_power) = (0..count).fold((0.0, 0.0, 0.0), |(c, o, p), k| {
        (
            c + yaw_grid[k] * encoder_yaw[k],
            o + encoder_yaw[k] * encoder_yaw[k],
            p + yaw_grid[k] * yaw_grid[k],
        )
    });
    let gyro_rms = (gyro_power / count as f64).sqrt();
    let encoder_rms = (own / count as f64).sqrt();
    if gyro_rms.max(encoder_rms) > 0.02 {
        let ratio = if own > 0.0 {
            cross / own
        } else {
            f64::INFINITY
        };
        if !(0.8..=1.25).contains(&ratio) {
            return Err(bad(format!(
                "the encoders' yaw rate (RMS {} rad/s) and the gyro's (RMS {} rad/s) disagree by a factor of {}: encoders.counts_per_revolution = {}, parameters.r or parameters.b does not match the log",
                wip_cli_number(encoder_rms),
                wip_cli_number(gyro_rms),
                wip_cli_number(1.0 / ratio),
                known.counts_per_revolution
            )));
        }
    }
    // An accelerometer whose reading the known mount cannot explain: the
    // known file contradicts the log.
    if rms > 0.2 {
        return Err(bad(format!(
            "the accelerometer's pitch differs from the gyro's by {} rad RMS after the fit: the known mount (imu.x = {}, imu.z = {}) or the log's axes do not match the robot (x forward, y left, z up the body)",
            wip_cli_number(rms),
            known.imu.0,
            known.imu.1
        )));
    }

    // A reading at t_k is the acceleration just before the row's command
    // acts: the end of the cell before, whose mean pitch and yaw
    // accelerations are the backward differences.
    let backward = |x: &[f64], k: usize| {
        let lo = k.saturating_sub(1);
        if lo == k {
            (x[(k + 1).min(count - 1)] - x[k]) / period
        } else {
            (x[k] - x[lo]) / period
        }
    };
    // The heading acceleration: the accelerometer's (its reading is linear
    // in ν̇: v̇ solved from f_x and f_z with α̈ and θ̈ from the gyro) above
    // 0.5 Hz, the encoders' speed differenced below, so that neither the
    // accelerometer's bias nor the encoders' quantization enters.
    let accelerometer_speed_rate: Vec<f64> = (0..count)
        .map(|k| {
            let (sine, cosine) = pitch[k].sin_cos();
            let reading = |v_dot: f64| {
                paper_kernels::imu_terms(
                    &paper_params(g),
                    sine,
                    cosine,
                    pitch_rate_grid[k],
                    speed_grid[k],
                    yaw_grid[k],
                    backward(&pitch_rate_grid, k),
                    v_dot,
                    backward(&yaw_grid, k),
                    known.imu.0,
                    known.imu.1,
                )
            };
            let (zero, one) = (reading(0.0), reading(1.0));
            let (ax, az) = (one[3] - zero[3], one[5] - zero[5]);
            let (rx, rz) = (accelerometer[0][k] - zero[3], accelerometer[2][k] - zero[5]);
            (ax * rx + az * rz) / (ax * ax + az * az)
        })
        .collect();
    let crossover = Butterworth::new(0.5_f64.min(filtering.cutoff / 4.0), rate);
    let slow_pad = (3.0 * rate / 0.5).ceil() as usize;
    // The speed likewise: the encoders' below the crossover, the
    // accelerometer's integrated above it; the wheels' relative rates from
    // it and the gyro's rates, φ̇ − α̇ = (v ± b θ̇)/r − α̇ (the encoders'
    // quantization differenced would make the friction's direction, and a
    // voltage drive's back-EMF, noisy where they matter, near zero rate).
    let mut integrated = vec![0.0; count];
    for k in 1..count {
        integrated[k] = integrated[k - 1]
            + 0.5 * (accelerometer_speed_rate[k] + accelerometer_speed_rate[k - 1]) * period;
    }
    let slow_speed = crossover.zero_phase(&speed_grid, slow_pad);
    let slow_integrated = crossover.zero_phase(&integrated, slow_pad);
    let fused_speed: Vec<f64> = (0..count)
        .map(|k| slow_speed[k] + integrated[k] - slow_integrated[k])
        .collect();
    // The motion at the grid's points as the sensors give it there: the
    // gyro's rates less their biases, and the speed fused from the encoders
    // and the accelerometer's unfiltered reading (its integral by the
    // trapezoid rule, whose cells are smooth between the commands' jumps).
    let pitch_rate_points: Vec<f64> = (0..count)
        .map(|k| {
            pitch_rate_raw[k] - coefficients[1] - coefficients[2] * (grid[k] - grid[0] - centre)
                + correction_rate[k]
        })
        .collect();
    let yaw_points: Vec<f64> = (0..count)
        .map(|k| {
            let (sine, cosine) = pitch[k].sin_cos();
            (gyro[2][k] - bias_z) * cosine - (gyro[0][k] - bias_x) * sine
        })
        .collect();
    let raw_accelerometer: Vec<Vec<f64>> = [0, 2]
        .iter()
        .map(|&axis| on_grid(&column(&|r: &LogRow| r.accelerometer[axis])))
        .collect();
    // The accelerometer's reading f = A(α) ν̇ + c(α, ν) (x and z) is
    // integrated in momentum form, f = d/dt (A ν) − α̇ (∂A/∂α) ν + c, so
    // that no acceleration enters: A(α_k) ν_k = ∫ (f − c + α̇ (∂A/∂α) ν) dt,
    // solved for v with α̇ and θ̇ from the gyro.
    let reading_at = |pitch: f64, nu: [f64; 3], nu_dot: [f64; 3]| -> [f64; 2] {
        let (sine, cosine) = pitch.sin_cos();
        let f = paper_kernels::imu_terms(
            &paper_params(g),
            sine,
            cosine,
            nu[0],
            nu[1],
            nu[2],
            nu_dot[0],
            nu_dot[1],
            nu_dot[2],
            known.imu.0,
            known.imu.1,
        );
        [f[3], f[5]]
    };
    let rest_at = |pitch: f64, nu: [f64; 3]| -> [f64; 2] { reading_at(pitch, nu, [0.0; 3]) };
    let momentum_at = |pitch: f64, nu: [f64; 3]| -> [f64; 2] {
        let (with, rest) = (reading_at(pitch, nu, nu), rest_at(pitch, nu));
        [with[0] - rest[0], with[1] - rest[1]]
    };
    let integrand: Vec<[f64; 2]> = (0..count)
        .map(|k| {
            let nu = [pitch_rate_points[k], fused_speed[k], yaw_points[k]];
            let rest = rest_at(pitch[k], nu);
            let h = 1e-6;
            let (up, down) = (momentum_at(pitch[k] + h, nu), momentum_at(pitch[k] - h, nu));
            [0, 1].map(|axis| {
                raw_accelerometer[axis][k] - rest[axis]
                    + nu[0] * (up[axis] - down[axis]) / (2.0 * h)
            })
        })
        .collect();
    let strapdown = Strapdown {
        period,
        start: momentum_at(
            pitch[0],
            [pitch_rate_points[0], speed_grid[0], yaw_points[0]],
        ),
        integrand,
        others: (0..count)
            .map(|k| momentum_at(pitch[k], [pitch_rate_points[k], 0.0, yaw_points[k]]))
            .collect(),
        gain: (0..count)
            .map(|k| {
                let column = |j: usize| {
                    let mut nu = [0.0; 3];
                    nu[j] = 1.0;
                    momentum_at(pitch[k], nu)
                };
                let (a, b, c) = (column(0), column(1), column(2));
                [[a[0], b[0], c[0]], [a[1], b[1], c[1]]]
            })
            .collect(),
        encoder_speed: speed_grid.clone(),
        crossover: Smoother {
            filter: crossover,
            pad: slow_pad,
        },
    };
    let points = Points {
        pitch: pitch.clone(),
        pitch_rate: pitch_rate_points,
        speed: strapdown.speed(None),
        strapdown,
        yaw_rate: yaw_points,
        wheel_angles: {
            let (right, left) = (
                on_grid(&column(&|r: &LogRow| r.counts[0] as f64 * per_count)),
                on_grid(&column(&|r: &LogRow| r.counts[1] as f64 * per_count)),
            );
            right.iter().zip(&left).map(|(r, l)| [*r, *l]).collect()
        },
        command: raw_command.clone(),
        coulomb_rate: filtering.coulomb_rate,
        smoother: Smoother::new(filtering.cutoff, rate),
    };

    let mut motion = Motion {
        period,
        time: (0..cells).map(|k| grid[k] + 0.5 * period).collect(),
        pitch: (0..cells).map(|k| mid(&pitch, k)).collect(),
        pitch_rate: (0..cells).map(|k| mid(&pitch_rate_grid, k)).collect(),
        speed: (0..cells).map(|k| mid(&fused_speed, k)).collect(),
        yaw_rate: (0..cells).map(|k| mid(&yaw_grid, k)).collect(),
        command: (0..cells)
            .map(|k| [command_filtered[0][k], command_filtered[1][k]])
            .collect(),
        raw_command: raw_command[..cells].to_vec(),
        usable: vec![true; cells],
        gyro_bias: [bias_x, coefficients[1], bias_z],
        gyro_bias_drift: coefficients[2],
        accelerometer_pitch_rms: rms,
        saturations: motion_saturations,
        points,
    };
    // The filter's edges and the saturated stretches (with the filter's
    // reach around them) are dropped.
    let reach = 3.0 / filtering.cutoff;
    for k in 0..cells {
        let t = motion.time[k];
        let near_edge = t - grid[0] < reach || grid[count - 1] - t < reach;
        let near_saturation = motion
            .saturations
            .iter()
            .any(|s| t > s.from_s - reach && t < s.to_s + reach);
        motion.usable[k] = !(near_edge || near_saturation);
    }
    if !motion.usable.iter().any(|u| *u) {
        return Err(bad(
            "no stretch of the log is usable: every sample is within the filter's reach of a saturated stretch or of the log's ends".to_string(),
        ));
    }
    Ok(motion)
}

fn wip_cli_number(value: f64) -> String {
    wip_sim::number::significant(value, 3)
}

/// An angle wrapped to (−π, π].
fn wrap(angle: f64) -> f64 {
    let tau = core::f64::consts::TAU;
    angle - tau * ((angle + core::f64::consts::PI) / tau).floor()
}

/// The paper model's parameters with only g set: the IMU's kernel uses g
/// and the mount alone.
fn paper_params(g: f64) -> wip_dynamics::Params {
    let mut p = wip_dynamics::Params::table_i();
    p.g = g;
    p
}

/// Least squares for the offsets α₀ (one per segment between saturated
/// stretches of the pitch gyro) and the bias (b₀, b₁) in
/// α_acc − G = α₀ − b₀ s − b₁ s²/2, s = t − t_c, the stretches left out.
fn fit_pitch(
    grid: &[f64],
    integral: &[f64],
    accelerometer_pitch: &[f64],
    centre: f64,
    segment: &[usize],
    inside: &[bool],
) -> Result<(Vec<f64>, f64, f64), IdentifyError> {
    let segments = segment.iter().copied().max().unwrap_or(0) + 1;
    let n = segments + 2;
    let mut normal = nalgebra::DMatrix::<f64>::zeros(n, n);
    let mut right = nalgebra::DVector::<f64>::zeros(n);
    for k in 0..grid.len() {
        if inside[k] {
            continue;
        }
        let s = grid[k] - grid[0] - centre;
        let mut row = nalgebra::DVector::<f64>::zeros(n);
        row[segment[k]] = 1.0;
        row[segments] = -s;
        row[segments + 1] = -0.5 * s * s;
        let y = accelerometer_pitch[k] - integral[k];
        normal += &row * row.transpose();
        right += &row * y;
    }
    let solution = normal.lu().solve(&right).ok_or_else(|| {
        IdentifyError::Input(
            "the pitch fit is singular: a stretch between saturations is too short".into(),
        )
    })?;
    Ok((
        (0..segments).map(|i| solution[i]).collect(),
        solution[segments],
        solution[segments + 1],
    ))
}
