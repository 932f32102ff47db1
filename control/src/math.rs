//! The float functions the controllers need, for either float type: with the
//! `std` feature they are std's (through nalgebra's `RealField`, so that the
//! simulator, which enables it, reproduces the runs of earlier versions bit
//! for bit); without it they come from libm, as in `wip-dynamics`.

use wip_dynamics::Real;

pub(crate) fn exp<T: Real>(x: T) -> T {
    x.exp()
}
pub(crate) fn sqrt<T: Real>(x: T) -> T {
    x.sqrt()
}
pub(crate) fn sin_cos<T: Real>(x: T) -> (T, T) {
    x.sin_cos()
}
pub(crate) fn hypot<T: Real>(x: T, y: T) -> T {
    x.hypot(y)
}
pub(crate) fn atan2<T: Real>(y: T, x: T) -> T {
    y.atan2(x)
}
pub(crate) fn ceil<T: Real>(x: T) -> T {
    x.ceil()
}
pub(crate) fn powi<T: Real>(x: T, n: i32) -> T {
    x.powi(n)
}
