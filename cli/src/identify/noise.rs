//! The sensors' noise, estimated from the log itself, and copies of the log
//! with as much noise again: the regression's bias from noise in its
//! columns (errors in the variables) is measured by identifying the noisier
//! copies and extrapolated back to no noise (simulation–extrapolation,
//! SIMEX, in the normal equations).
//!
//! - The gyro's and the accelerometer's white noise per sample, per axis:
//!   from the readings' second differences, which cancel the motion (its
//!   second difference over 2 ms is far below the noise) except where the
//!   command jumps; the commands' second differences are regressed out.
//! - The encoders' quantization: uniform over one count, variance 1/12
//!   count², known without estimating.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wip_sim::sensor_log::LogRow;

/// The white noise of a log's inertial channels, per sample (rad/s for the
/// gyro, m/s² for the accelerometer), x, y, z.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct NoiseLevels {
    /// The gyro's, rad/s.
    pub gyro: [f64; 3],
    /// The accelerometer's, m/s².
    pub accelerometer: [f64; 3],
}

/// The standard deviation of a channel's white noise: its second divided
/// differences (steps h₁ before a row and h₂ after, as the loop jitters),
/// `h₁ f_{k+1} − (h₁ + h₂) f_k + h₂ f_{k−1}`, cancel the motion's linear
/// part and hold the noise with variance σ² (h₁² + (h₁ + h₂)² + h₂²), less
/// their regression on what the command's jumps make of them. A jump of the
/// command at t_k steps the accelerations (so an accelerometer's reading,
/// taken under the row before's command, by h₁ Δu_k − h₂ Δu_{k−1}) and kinks
/// the rates (the gyro's reading, and the accelerometer's between jumps, by
/// h₁ h₂ Δu_k): both, for the two wheels' sum and difference.
fn white_noise(rows: &[LogRow], channel: &dyn Fn(&LogRow) -> f64) -> f64 {
    let n = rows.len();
    if n < 8 {
        return 0.0;
    }
    let value = |k: usize| channel(&rows[k]);
    let sum = |k: usize| rows[k].command[0] + rows[k].command[1];
    let difference = |k: usize| rows[k].command[0] - rows[k].command[1];
    let mut normal = nalgebra::Matrix4::<f64>::zeros();
    let mut right = nalgebra::Vector4::<f64>::zeros();
    let mut own = 0.0;
    let mut count = 0.0;
    for k in 2..n - 1 {
        let (h1, h2) = (
            rows[k].time - rows[k - 1].time,
            rows[k + 1].time - rows[k].time,
        );
        let scale = (h1 * h1 + (h1 + h2) * (h1 + h2) + h2 * h2).sqrt();
        let y = (h1 * value(k + 1) - (h1 + h2) * value(k) + h2 * value(k - 1)) / scale;
        let step = |u: &dyn Fn(usize) -> f64| {
            (h1 * (u(k) - u(k - 1)) - h2 * (u(k - 1) - u(k - 2))) / scale
        };
        let kink = |u: &dyn Fn(usize) -> f64| h1 * h2 * (u(k) - u(k - 1)) / scale;
        let x =
            nalgebra::Vector4::new(step(&sum), step(&difference), kink(&sum), kink(&difference));
        normal += x * x.transpose();
        right += x * y;
        own += y * y;
        count += 1.0;
    }
    // The residual sum of squares after the regression, by the
    // pseudo-inverse: the two wheels' commands are often equal, and a
    // constant command explains nothing.
    let explained = normal
        .pseudo_inverse(1e-12 * normal.amax().max(1e-300))
        .map_or(0.0, |inverse| (right.transpose() * inverse * right)[(0, 0)]);
    ((own - explained).max(0.0) / count).sqrt()
}

/// The noise of the log's gyro and accelerometer.
#[must_use]
pub fn estimate(rows: &[LogRow]) -> NoiseLevels {
    NoiseLevels {
        gyro: [0, 1, 2].map(|axis| white_noise(rows, &|r: &LogRow| r.gyro[axis])),
        accelerometer: [0, 1, 2].map(|axis| white_noise(rows, &|r: &LogRow| r.accelerometer[axis])),
    }
}

fn uniform(generator: &mut ChaCha8Rng) -> f64 {
    ((generator.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

fn normal(generator: &mut ChaCha8Rng) -> f64 {
    // Box and Muller.
    let (a, b) = (uniform(generator), uniform(generator));
    (-2.0 * a.ln()).sqrt() * (core::f64::consts::TAU * b).cos()
}

/// A copy of `rows` with as much noise again as `levels` says each channel
/// has, and each encoder's count moved by one with probability 1/12 (half
/// each way: variance 1/12 count², the quantization's), from the seed. A
/// reading at its channel's largest magnitude in the log (a saturated one)
/// is kept as it is.
#[must_use]
pub fn perturbed(rows: &[LogRow], levels: &NoiseLevels, seed: u64) -> Vec<LogRow> {
    let mut generator = ChaCha8Rng::seed_from_u64(seed);
    let largest = |f: &dyn Fn(&LogRow) -> f64| rows.iter().fold(0.0_f64, |m, r| m.max(f(r).abs()));
    let gyro_full: [f64; 3] = [0, 1, 2].map(|a| largest(&|r: &LogRow| r.gyro[a]));
    let accelerometer_full: [f64; 3] = [0, 1, 2].map(|a| largest(&|r: &LogRow| r.accelerometer[a]));
    rows.iter()
        .map(|row| {
            let mut copy = *row;
            for axis in 0..3 {
                let noise = levels.gyro[axis] * normal(&mut generator);
                if row.gyro[axis].abs() < gyro_full[axis] {
                    copy.gyro[axis] += noise;
                }
                let noise = levels.accelerometer[axis] * normal(&mut generator);
                if row.accelerometer[axis].abs() < accelerometer_full[axis] {
                    copy.accelerometer[axis] += noise;
                }
            }
            for count in &mut copy.counts {
                let u = uniform(&mut generator);
                if u < 1.0 / 24.0 {
                    *count -= 1;
                } else if u > 1.0 - 1.0 / 24.0 {
                    *count += 1;
                }
            }
            copy
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log(noise: f64, seed: u64) -> Vec<LogRow> {
        jittered(noise, seed, 0.0)
    }

    /// A log whose rows come every 2 ms ± `jitter` (uniform).
    fn jittered(noise: f64, seed: u64, jitter: f64) -> Vec<LogRow> {
        let mut generator = ChaCha8Rng::seed_from_u64(seed);
        let mut clock = ChaCha8Rng::seed_from_u64(seed + 100);
        (0..20_000)
            .map(|k| {
                let t = k as f64 * 0.002 + jitter * (2.0 * uniform(&mut clock) - 1.0);
                // A motion and a jumping command the estimate must not count
                // as noise; the reading at a row is taken under the command
                // of the row before.
                let command_of = |k: usize| {
                    if (k / 37).is_multiple_of(2) {
                        0.3
                    } else {
                        -0.2
                    }
                };
                let command = command_of(k);
                let acting = command_of(k.max(1) - 1);
                LogRow {
                    time: t,
                    gyro: [0.0, (2.0 * t).sin() + noise * normal(&mut generator), 0.0],
                    accelerometer: [
                        0.5 * (3.0 * t).cos() + 2.0 * acting + noise * normal(&mut generator),
                        0.0,
                        9.81,
                    ],
                    counts: [0, 0],
                    command: [command, command],
                }
            })
            .collect()
    }

    #[test]
    fn the_noise_estimate_finds_white_noise_beside_motion_and_command_jumps() {
        let levels = estimate(&log(0.05, 1));
        for value in [levels.gyro[1], levels.accelerometer[0]] {
            assert!((value / 0.05 - 1.0).abs() < 0.03, "{levels:?}");
        }
        let quiet = estimate(&log(0.0, 1));
        assert!(
            quiet.gyro[1] < 1e-4 && quiet.accelerometer[0] < 1e-3,
            "{quiet:?}"
        );
    }

    #[test]
    fn the_noise_estimate_holds_when_the_loop_jitters() {
        // ± 0.4 ms on a 2 ms loop: the motion's slope no longer cancels in
        // plain second differences; in divided ones it does.
        let levels = estimate(&jittered(5e-4, 4, 4e-4));
        for value in [levels.gyro[1], levels.accelerometer[0]] {
            assert!((value / 5e-4 - 1.0).abs() < 0.05, "{levels:?}");
        }
    }

    #[test]
    fn a_perturbed_copy_doubles_the_noise_variance() {
        let rows = log(0.05, 2);
        let levels = estimate(&rows);
        let copy = perturbed(&rows, &levels, 3);
        let doubled = estimate(&copy);
        assert!(
            (doubled.accelerometer[0] / (0.05 * 2f64.sqrt()) - 1.0).abs() < 0.04,
            "{doubled:?}"
        );
    }
}
