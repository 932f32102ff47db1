//! The `[sensors]` table of a sensors file (`--sensors FILE`), in the units of
//! a datasheet: °/s, µg, g, Hz. Every table denies unknown keys; every value is
//! checked, and an error names the key as written, its value and the accepted
//! range. A key left out keeps its default ([`SensorConfig::default`], the
//! MPU-6050's figures).

use std::path::Path;

use serde::Deserialize;
use wip_dynamics::sensors::MAX_MOUNT_DISTANCE;
use wip_dynamics::ImuMount;

use crate::input::{check_range, InputError, InputFile};
use crate::sensors::{SensorConfig, DEGREE, STANDARD_GRAVITY};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SensorsDocument {
    sensors: SensorsFile,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SensorsFile {
    seed: Option<u64>,
    imu: Option<ImuFile>,
    gyro: Option<GyroFile>,
    accelerometer: Option<AccelerometerFile>,
    encoders: Option<EncodersFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ImuFile {
    mount_x: Option<f64>,
    mount_z: Option<f64>,
    rate: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GyroFile {
    noise_density: Option<f64>,
    #[serde(default, deserialize_with = "crate::input::exactly_optional")]
    bias: Option<[f64; 3]>,
    bias_random_walk: Option<f64>,
    full_scale: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AccelerometerFile {
    noise_density: Option<f64>,
    #[serde(default, deserialize_with = "crate::input::exactly_optional")]
    bias: Option<[f64; 3]>,
    full_scale: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EncodersFile {
    counts_per_revolution: Option<i64>,
}

/// The largest bias accepted, in the file's units (°/s for the gyro, mg for
/// the accelerometer): ten times the MPU-6050's uncalibrated offsets.
const MAX_GYRO_BIAS: f64 = 200.0;
const MAX_ACCELEROMETER_BIAS: f64 = 500.0;

fn non_negative(name: &str, value: f64, unit: &str) -> Result<f64, InputError> {
    check_range(
        name,
        value,
        (0.0..=1e6).contains(&value),
        &format!("finite, in [0, 1e6] {unit}"),
    )
}

fn positive(name: &str, value: f64, unit: &str) -> Result<f64, InputError> {
    check_range(
        name,
        value,
        value > 0.0 && value <= 1e6,
        &format!("finite, in (0, 1e6] {unit}"),
    )
}

fn bias(name: &str, values: [f64; 3], bound: f64, unit: &str) -> Result<[f64; 3], InputError> {
    for value in values {
        check_range(
            name,
            value,
            value.abs() <= bound,
            &format!("finite, within ±{bound} {unit} on each axis"),
        )?;
    }
    Ok(values)
}

/// Parses the text of a sensors file.
pub fn sensors_from_toml(text: &str) -> Result<SensorConfig, InputError> {
    sensors_from_input(&InputFile::new(KIND, None, text))
}

const KIND: &str = "sensors file";

fn sensors_from_input(input: &InputFile<'_>) -> Result<SensorConfig, InputError> {
    let document: SensorsDocument = input.deserialize()?;
    sensors(document.sensors).map_err(|e| input.locate(e))
}

fn sensors(file: SensorsFile) -> Result<SensorConfig, InputError> {
    let mut config = SensorConfig::default();
    if let Some(seed) = file.seed {
        config.seed = seed;
    }
    if let Some(imu) = file.imu {
        let mount_x = imu.mount_x.unwrap_or(config.mount.x);
        let mount_z = imu.mount_z.unwrap_or(config.mount.z);
        config.mount = ImuMount::new(mount_x, mount_z).map_err(|e| {
            InputError::invalid(
                format!("sensors.imu.mount_{}", e.name),
                e.value,
                format!("finite, within ±{MAX_MOUNT_DISTANCE} m of the axle"),
            )
        })?;
        if let Some(rate) = imu.rate {
            config.imu_rate = Some(positive("sensors.imu.rate", rate, "Hz")?);
        }
    }
    if let Some(gyro) = file.gyro {
        if let Some(value) = gyro.noise_density {
            config.gyro_noise_density =
                non_negative("sensors.gyro.noise_density", value, "°/s/√Hz")? * DEGREE;
        }
        if let Some(values) = gyro.bias {
            config.gyro_bias = bias("sensors.gyro.bias", values, MAX_GYRO_BIAS, "°/s")?
                .map(|value| value * DEGREE);
        }
        if let Some(value) = gyro.bias_random_walk {
            config.gyro_bias_random_walk =
                non_negative("sensors.gyro.bias_random_walk", value, "°/s/√s")? * DEGREE;
        }
        if let Some(value) = gyro.full_scale {
            config.gyro_full_scale = positive("sensors.gyro.full_scale", value, "°/s")? * DEGREE;
        }
    }
    if let Some(accelerometer) = file.accelerometer {
        if let Some(value) = accelerometer.noise_density {
            config.accelerometer_noise_density =
                non_negative("sensors.accelerometer.noise_density", value, "µg/√Hz")?
                    * 1e-6
                    * STANDARD_GRAVITY;
        }
        if let Some(values) = accelerometer.bias {
            config.accelerometer_bias = bias(
                "sensors.accelerometer.bias",
                values,
                MAX_ACCELEROMETER_BIAS,
                "mg",
            )?
            .map(|value| value * 1e-3 * STANDARD_GRAVITY);
        }
        if let Some(value) = accelerometer.full_scale {
            config.accelerometer_full_scale =
                positive("sensors.accelerometer.full_scale", value, "g")? * STANDARD_GRAVITY;
        }
    }
    if let Some(encoders) = file.encoders {
        if let Some(counts) = encoders.counts_per_revolution {
            if !(1..=1_000_000).contains(&counts) {
                return Err(InputError::invalid(
                    "sensors.encoders.counts_per_revolution",
                    counts,
                    "whole numbers in [1, 1000000]",
                ));
            }
            config.counts_per_revolution = counts as u32;
        }
    }
    Ok(config)
}

/// Reads a sensors file (a `[sensors]` table only).
pub fn sensors_from_file(path: &Path) -> Result<SensorConfig, InputError> {
    let text = InputFile::read(KIND, path)?;
    sensors_from_input(&InputFile::new(
        KIND,
        Some(&path.display().to_string()),
        &text,
    ))
}
