//! The floating-point types the crate computes in: [`Real`], implemented for
//! `f64` (the default everywhere) and `f32` (for microcontrollers whose FPU
//! is single precision only, such as the Cortex-M4F). Written by hand.
//!
//! Every function and type of the crate is generic over `T: Real` with
//! `T = f64` as the default, so that `Params`, `State` and `Model` mean the
//! f64 forms and a firmware names `Model<f32>`. Monomorphization compiles
//! only the precision a program uses, to the same machine code an f32 twin
//! would be, from one source: one emitted file per model, not two.

/// A floating-point type the dynamics can be computed in: nalgebra's
/// `RealField` (the arithmetic, comparisons and elementary functions that
/// matrices need) plus the conversions and the libm calls that keep the f64
/// results bit-identical with and without `std`.
pub trait Real: nalgebra::RealField + Copy {
    /// The type's name, `"f64"` or `"f32"`.
    const NAME: &'static str;
    /// The largest |residual| of a rate that `linearize` accepts as zero, in
    /// the row's SI unit: [`crate::EQUILIBRIUM_TOLERANCE`] in f64, and in f32
    /// a tolerance above the rounding of a rate computed in single precision.
    const EQUILIBRIUM_TOLERANCE: f64;
    /// The machine epsilon, the gap between 1 and the next larger value.
    const EPSILON: f64;
    /// A constant, from its f64 value, rounded to the nearest value of the
    /// type (exact in f64).
    fn constant(value: f64) -> Self;
    /// The value as an f64 (exact for both types).
    fn to_f64(self) -> f64;
    /// The sine and cosine from one range reduction (libm's `sincos`, with
    /// and without `std`).
    fn sine_cosine(self) -> (Self, Self);
    /// The cosine from libm, with and without `std` (faster than glibc's
    /// `cos` on x86-64 Linux, and the same function everywhere).
    fn cosine(self) -> Self;
    /// atan2(self, x) from libm, with and without `std`.
    fn arctangent2(self, x: Self) -> Self;
}

impl Real for f64 {
    const NAME: &'static str = "f64";
    const EQUILIBRIUM_TOLERANCE: f64 = 1e-9;
    const EPSILON: f64 = f64::EPSILON;
    #[inline(always)]
    fn constant(value: f64) -> f64 {
        value
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline]
    fn sine_cosine(self) -> (f64, f64) {
        libm::sincos(self)
    }

    #[inline]
    fn cosine(self) -> f64 {
        libm::cos(self)
    }
    #[inline]
    fn arctangent2(self, x: f64) -> f64 {
        libm::atan2(self, x)
    }
}

impl Real for f32 {
    const NAME: &'static str = "f32";
    // A rate of order 10 rad/s² carries a rounding of about 10 ε_f32 ≈ 1e-6;
    // 1e-4 accepts that with room and still rejects a state off equilibrium.
    const EQUILIBRIUM_TOLERANCE: f64 = 1e-4;
    const EPSILON: f64 = f32::EPSILON as f64;
    #[inline(always)]
    fn constant(value: f64) -> f32 {
        value as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    #[inline]
    fn sine_cosine(self) -> (f32, f32) {
        libm::sincosf(self)
    }

    #[inline]
    fn cosine(self) -> f32 {
        libm::cosf(self)
    }
    #[inline]
    fn arctangent2(self, x: f32) -> f32 {
        libm::atan2f(self, x)
    }
}

/// A value of one precision in another: through f64, so exact from f32 to
/// f64 and rounded to nearest from f64 to f32.
#[inline(always)]
pub fn convert<T: Real, U: Real>(value: T) -> U {
    U::constant(value.to_f64())
}
