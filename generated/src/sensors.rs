//! The IMU's types, written by hand: where it is mounted, what it reads, and
//! the assembly of its Jacobians from the emitted kernels. The reading itself
//! is emitted (`imu`, `imu_jacobians`, derived by `wip_derive::sensors`).
//!
//! Axes of the body frame B: x forward, y along the axle toward the left
//! wheel, z along the body from O, the axle's midpoint; α > 0 leans forward.

use nalgebra::{SMatrix, Vector3};

use crate::real::{convert, Real};
use crate::state;

/// Where the IMU is fixed on the body: at (x, 0, z) in the body frame B from
/// O, the axle's midpoint, in m.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ImuMount<T = f64> {
    /// Along the body's x axis (forward), m.
    pub x: T,
    /// Along the body's z axis (up the body from the axle), m.
    pub z: T,
}

/// The accepted magnitude of a mount coordinate, m.
pub const MAX_MOUNT_DISTANCE: f64 = 10.0;

/// An IMU mount coordinate (`x` or `z`) out of its range.
pub type MountError = crate::InvalidValue;

impl ImuMount {
    /// A mount at (x, 0, z) in B, m; each coordinate finite and within
    /// [`MAX_MOUNT_DISTANCE`] of O.
    pub fn new(x: f64, z: f64) -> Result<ImuMount, MountError> {
        for (name, value) in [("x", x), ("z", z)] {
            if !(value.is_finite() && value.abs() <= MAX_MOUNT_DISTANCE) {
                return Err(MountError {
                    name,
                    value,
                    accepted: "finite, within 10 m of the axle",
                });
            }
        }
        Ok(ImuMount { x, z })
    }
}

impl<T: Real> ImuMount<T> {
    /// The mount in another precision (rounded to nearest into f32).
    #[must_use]
    pub fn cast<U: Real>(&self) -> ImuMount<U> {
        ImuMount {
            x: convert(self.x),
            z: convert(self.z),
        }
    }
}

/// What an IMU on the body reads, in the body frame B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuReading<T: Real = f64> {
    /// The gyro: the body's angular velocity, rad/s.
    pub angular_velocity: Vector3<T>,
    /// The accelerometer: the specific force at the mount (its acceleration
    /// minus gravity), m/s².
    pub specific_force: Vector3<T>,
}

impl<T: Real> ImuReading<T> {
    /// The reading from the `imu_terms` kernel's outputs.
    #[must_use]
    pub fn from_terms(o: &[T; 6]) -> ImuReading<T> {
        ImuReading {
            angular_velocity: Vector3::new(o[0], o[1], o[2]),
            specific_force: Vector3::new(o[3], o[4], o[5]),
        }
    }

    /// The six values [angular velocity; specific force], the rows of
    /// `imu_jacobians`.
    #[must_use]
    pub fn to_array(&self) -> [T; 6] {
        let (w, f) = (self.angular_velocity, self.specific_force);
        [w[0], w[1], w[2], f[0], f[1], f[2]]
    }

    /// The reading in another precision (rounded to nearest into f32).
    #[must_use]
    pub fn cast<U: Real>(&self) -> ImuReading<U> {
        ImuReading {
            angular_velocity: self.angular_velocity.map(convert),
            specific_force: self.specific_force.map(convert),
        }
    }
}

/// The state entries of the `imu_and_jacobians` kernel's block of
/// derivatives by the state, in order.
const IMU_STATE_COLUMNS: [usize; 4] = [
    state::PITCH,
    state::PITCH_RATE,
    state::SPEED,
    state::YAW_RATE,
];

/// (h, ∂h/∂x, ∂h/∂u) from the `imu_and_jacobians` kernel's outputs: the
/// numerators of the reading (the gyro's rows, then the accelerometer's),
/// their derivatives by (α, α̇, v, θ̇) (6×4, row by row) and by u (6×2, row by
/// row), then the accelerometer's denominators δ and their ∂δ/∂α. Each of
/// its rows is f = n/δ, ∂f/∂α = (∂n/∂α − f ∂δ/∂α)/δ and ∂f/∂y = (∂n/∂y)/δ
/// for every other y; the reading depends on neither x_o, y_o nor θ.
pub(crate) fn assemble_imu_and_jacobians<T: Real>(
    o: &[T; 48],
) -> (ImuReading<T>, SMatrix<T, 6, 7>, SMatrix<T, 6, 2>) {
    let mut reading = [o[0], o[1], o[2], o[3], o[4], o[5]];
    let mut by_state = SMatrix::<T, 6, 7>::zeros();
    let mut by_input = SMatrix::<T, 6, 2>::from_fn(|i, j| o[30 + 2 * i + j]);
    for i in 0..6 {
        for (k, column) in IMU_STATE_COLUMNS.iter().enumerate() {
            by_state[(i, *column)] = o[6 + 4 * i + k];
        }
    }
    for i in 3..6 {
        let reciprocal = T::one() / o[39 + i];
        reading[i] = o[i] * reciprocal;
        by_state[(i, state::PITCH)] -= reading[i] * o[42 + i];
        for column in IMU_STATE_COLUMNS {
            by_state[(i, column)] *= reciprocal;
        }
        for j in 0..2 {
            by_input[(i, j)] *= reciprocal;
        }
    }
    (ImuReading::from_terms(&reading), by_state, by_input)
}

/// (∂h/∂x, ∂h/∂u) from the reading's derivatives (`imu_derivatives`: by
/// (α, α̇, v, θ̇), then by ν̇) and the dynamics' Jacobians (A, B): by the
/// chain rule, ∂h/∂x = ∂h/∂x|ν̇ + ∂h/∂ν̇ A[5..7] and ∂h/∂u = ∂h/∂ν̇ B[5..7].
pub(crate) fn assemble_imu_jacobians<T: Real>(
    d: &[T; 42],
    a: &SMatrix<T, 7, 7>,
    b: &SMatrix<T, 7, 2>,
) -> (SMatrix<T, 6, 7>, SMatrix<T, 6, 2>) {
    let by_acceleration = SMatrix::<T, 6, 3>::from_fn(|i, j| d[24 + 3 * i + j]);
    let mut by_state = by_acceleration * a.fixed_rows::<3>(4);
    for i in 0..6 {
        for (k, column) in IMU_STATE_COLUMNS.iter().enumerate() {
            by_state[(i, *column)] += d[4 * i + k];
        }
    }
    (by_state, by_acceleration * b.fixed_rows::<3>(4))
}
