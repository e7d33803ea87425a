//! The kernels: the LDD weight function W_ij = W(|x_ij| / r_s), and the
//! Wendland kernel that smooths the phase indicator of the contour
//! (geometry2d::contour).

use crate::core::math::Real;

/// Weight of a neighbour at distance `distance` for support radius `radius`:
/// W(q) = (1 − q)², q = r / r_s, zero for q ≥ 1. Dimensionless.
#[inline]
pub fn weight(distance: Real, radius: Real) -> Real {
    let q = distance / radius;
    if q >= 1.0 {
        0.0
    } else {
        (1.0 - q) * (1.0 - q)
    }
}

/// dW/dr of [`weight`], 1/m.
#[inline]
pub fn weight_derivative(distance: Real, radius: Real) -> Real {
    let q = distance / radius;
    if q >= 1.0 {
        0.0
    } else {
        -2.0 * (1.0 - q) / radius
    }
}

/// Wendland C2 kernel shape (1 − q)⁴ (1 + 4q), unnormalised, for q = r / R < 1.
#[inline]
pub fn wendland_c2(q: Real) -> Real {
    let s = 1.0 - q;
    let s2 = s * s;
    s2 * s2 * (1.0 + 4.0 * q)
}
