//! The IMU's orientation on the body, found from one still reading and one
//! short motion: the calibration a builder runs once after mounting the
//! board, a few degrees off or turned by 90° or 180°.
//!
//! 1. **Still, upright.** Held with the body upright (its z axis vertical)
//!    and still, the accelerometer reads the specific force (0, 0, g) of B
//!    in its own axes: the mean of the readings is B's z axis in the
//!    sensor's axes.
//! 2. **Tipped forward.** Tipped forward about the axle (α rising: the body's
//!    z axis toward its x axis) and back, the gyro reads (0, α̇, 0) of B:
//!    the mean rate over the forward part is along B's y axis.
//!
//! B's y is made orthogonal to z (Gram–Schmidt: the still reading is the
//! more accurate), x = y × z, and R's rows are B's axes in the sensor's: a
//! reading in B is R times the reading in the sensor's axes (R is the mount's
//! rotation, whose columns are the sensor's axes in B). What the
//! routine cannot know is how upright "upright" was held: a residual tilt is
//! a balance-point offset, for the balance-point estimate.
//!
//! Generic over [`Real`]; no allocation.

use nalgebra::{Matrix3, Vector3};
use wip_dynamics::Real;

/// Why the readings do not determine the orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CalibrationError {
    /// The still reading's length is not g within 10 %: the robot moved, or
    /// the accelerometer's scale is wrong.
    NotStill {
        /// |f|, m/s².
        magnitude: f64,
        /// g, m/s².
        gravity: f64,
    },
    /// The motion's mean rate is below 0.05 rad/s: the robot was not tipped
    /// (or the gyro reads nothing).
    NoMotion {
        /// |ω̄|, rad/s.
        rate: f64,
    },
    /// The motion's axis is within 20° of the vertical: the robot was turned
    /// about its vertical axis rather than tipped about its axle.
    NotAboutTheAxle {
        /// The angle between the motion's axis and the vertical, rad.
        angle: f64,
    },
    /// A reading is not finite.
    NonFinite,
}

impl core::fmt::Display for CalibrationError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CalibrationError::NotStill { magnitude, gravity } => write!(
                f,
                "the still reading's specific force is {magnitude} m/s², not g = {gravity} m/s² within 10 %: hold the robot still and upright"
            ),
            CalibrationError::NoMotion { rate } => write!(
                f,
                "the motion's mean rate is {rate} rad/s, below 0.05 rad/s: tip the robot forward about its axle"
            ),
            CalibrationError::NotAboutTheAxle { angle } => write!(
                f,
                "the motion's axis is {angle} rad from the vertical, within 20°: tip the robot about its axle, do not turn it"
            ),
            CalibrationError::NonFinite => write!(f, "a reading is not finite"),
        }
    }
}

/// The least mean rate of the tipping motion, rad/s.
pub const MIN_MOTION_RATE: f64 = 0.05;

/// The least angle between the motion's axis and the vertical, rad (20°).
pub const MIN_AXIS_ANGLE: f64 = 0.349_065_850_398_865_9;

/// R, whose rows are B's axes in the sensor's: a reading in B is R times
/// the reading in the sensor's axes. `still_specific_force` and
/// `still_rate` are the means of the accelerometer's and the gyro's readings
/// held still and upright (the latter the gyro's bias, which the motion's
/// mean rate is corrected by), `forward_rate` the mean of the gyro's
/// readings while the robot tips forward, `gravity` g.
pub fn imu_orientation<T: Real>(
    still_specific_force: &Vector3<T>,
    still_rate: &Vector3<T>,
    forward_rate: &Vector3<T>,
    gravity: T,
) -> Result<Matrix3<T>, CalibrationError> {
    let forward_rate = &(forward_rate - still_rate);
    let finite = still_specific_force
        .iter()
        .chain(forward_rate.iter())
        .chain(still_rate.iter())
        .all(|v| v.to_f64().is_finite());
    if !finite || !gravity.to_f64().is_finite() {
        return Err(CalibrationError::NonFinite);
    }
    let magnitude = still_specific_force.norm();
    let g = gravity.to_f64();
    if !((magnitude.to_f64() - g).abs() <= 0.1 * g) {
        return Err(CalibrationError::NotStill {
            magnitude: magnitude.to_f64(),
            gravity: g,
        });
    }
    let rate = forward_rate.norm();
    if !(rate.to_f64() >= MIN_MOTION_RATE) {
        return Err(CalibrationError::NoMotion {
            rate: rate.to_f64(),
        });
    }
    let z = still_specific_force / magnitude;
    let y = forward_rate / rate;
    let cosine = y.dot(&z).to_f64().clamp(-1.0, 1.0);
    let angle = libm::acos(cosine.abs());
    if !(angle >= MIN_AXIS_ANGLE) {
        return Err(CalibrationError::NotAboutTheAxle { angle });
    }
    let y = (y - z * y.dot(&z)).normalize();
    let x = y.cross(&z);
    Ok(Matrix3::from_rows(&[
        x.transpose(),
        y.transpose(),
        z.transpose(),
    ]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    fn the_orientation_of_exact_readings_is_the_mount_rotation() {
        for (roll, pitch, yaw) in [
            (0.0, 0.0, 0.0),
            (0.03, -0.035, 0.02),
            (core::f64::consts::PI, 0.0, 0.0),
            (0.0, 0.0, core::f64::consts::FRAC_PI_2),
            (0.1, core::f64::consts::FRAC_PI_2 - 0.2, -2.0),
        ] {
            let mount = *Rotation3::from_euler_angles(roll, pitch, yaw).matrix();
            // The sensor reads Rᵀ of B's vectors.
            let still = mount.transpose() * Vector3::new(0.0, 0.0, 9.81);
            let forward = mount.transpose() * Vector3::new(0.0, 0.7, 0.0);
            let found = imu_orientation(&still, &Vector3::zeros(), &forward, 9.81).unwrap();
            assert!((found - mount).norm() < 1e-12, "{found} vs {mount}");
        }
    }

    #[test]
    fn readings_that_cannot_determine_the_orientation_are_refused_by_name() {
        let up = Vector3::new(0.0, 0.0, 9.81);
        let tip = Vector3::new(0.0, 0.5, 0.0);
        assert!(matches!(
            imu_orientation(&(up * 1.3), &Vector3::zeros(), &tip, 9.81),
            Err(CalibrationError::NotStill { .. })
        ));
        assert!(matches!(
            imu_orientation(&up, &Vector3::zeros(), &(tip * 0.01), 9.81),
            Err(CalibrationError::NoMotion { .. })
        ));
        assert!(matches!(
            imu_orientation(&up, &Vector3::zeros(), &Vector3::new(0.05, 0.0, 0.5), 9.81),
            Err(CalibrationError::NotAboutTheAxle { .. })
        ));
        assert_eq!(
            imu_orientation(
                &up,
                &Vector3::zeros(),
                &Vector3::new(f64::NAN, 0.0, 0.0),
                9.81
            ),
            Err(CalibrationError::NonFinite)
        );
    }
}
