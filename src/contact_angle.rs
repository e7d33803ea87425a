//! The contact angle model's angles (method.md, "Dynamic contact angle").
//! For now the static angle θ_s of Eq. 11–12, the FMU's calculated parameter
//! `contact_angle.static`; the dynamic model at the triple line builds on it.

use crate::math::Real;

/// Radius factor r(θ) = (sin³θ / (2 − 3cosθ + cos³θ))^(1/3) of a spherical cap
/// of contact angle θ (Eq. 11, with the printed denominator's typo corrected to
/// the cap volume, Tadmor 2004). Infinite at θ = 0, zero at θ = π.
pub fn cap_radius_factor(theta: Real) -> Real {
    let c = theta.cos();
    let denominator = 2.0 - 3.0 * c + c * c * c;
    if denominator <= 0.0 {
        return Real::INFINITY;
    }
    (theta.sin().max(0.0).powi(3) / denominator).cbrt()
}

/// Static contact angle θ_s = acos((r_A cosθ_mda + r_R cosθ_mdr)/(r_A + r_R))
/// (Eq. 12), radians, from the most stable advancing and receding angles
/// (radians, in [0, π]). Equal angles give that angle; an angle of 0 dominates.
pub fn static_angle(advancing: Real, receding: Real) -> Real {
    let (r_a, r_r) = (cap_radius_factor(advancing), cap_radius_factor(receding));
    let cosine = match (r_a.is_finite(), r_r.is_finite()) {
        (false, false) => return 0.0,
        (false, true) => advancing.cos(),
        (true, false) => receding.cos(),
        (true, true) if r_a + r_r == 0.0 => return std::f64::consts::PI,
        (true, true) => (r_a * advancing.cos() + r_r * receding.cos()) / (r_a + r_r),
    };
    cosine.clamp(-1.0, 1.0).acos()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_angles_give_that_angle() {
        for degrees in [0.0, 1.0, 30.0, 60.0, 90.0, 120.0, 150.0, 179.0, 180.0] {
            let theta = Real::to_radians(degrees);
            let s = static_angle(theta, theta);
            assert!((s - theta).abs() < 1e-9, "{degrees}: {}", s.to_degrees());
        }
    }

    #[test]
    fn hysteresis_lies_between_and_leans_to_the_smaller_angle() {
        let (a, r) = (Real::to_radians(100.0), Real::to_radians(60.0));
        let s = static_angle(a, r);
        assert!(s > r && s < a);
        // The smaller angle has the larger cap radius factor, so θ_s is below the mean.
        assert!(s < 0.5 * (a + r), "{}", s.to_degrees());
        // Cap factor of a half sphere (90°): (1/2)^(1/3).
        assert!((cap_radius_factor(Real::to_radians(90.0)) - 0.5f64.cbrt()).abs() < 1e-12);
    }
}
