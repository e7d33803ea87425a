"""The 2D sessile drop under gravity: the reference of cases.md, case 4.

Along the drop's profile the Young–Laplace jump balances the hydrostatic
pressure difference of the two fluids,

    σ κ(z) = Δp_apex + (ρ₂ − ρ₁) g z,        z = depth below the apex,

and the profile meets the wall at the contact angle θ (measured inside the
drop). In arc length s from the apex, with φ the tangent's angle below the
horizontal,

    dx/ds = cos φ,   dz/ds = sin φ,   dφ/ds = κ = b + (Δρ g / σ) z,

from x = z = φ = 0, where b = Δp_apex/σ is the apex curvature. The wall is
where φ reaches θ (z keeps growing while 0 < φ < π, so overhanging profiles
of θ > 90° are fine); there the drop's height is H = z and its wetted length
L = 2x. Its area 2∫ x dz grows with 1/b, so shooting on b with a bracketing
root finder gives the drop of a given area. Without gravity this is the
circular cap (b = 1/R); for wide puddles H → 2 √(σ/(Δρ g)) sin(θ/2) (from
the first integral 1 − cos φ = b z + Δρ g z²/(2σ) at φ = θ, b → 0).
"""
from dataclasses import dataclass
import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq


@dataclass
class SessileDrop:
    """The equilibrium drop: height, wetted length, apex curvature, profile."""
    height: float
    wetted_length: float
    apex_curvature: float
    x: np.ndarray  # profile from the apex to the right contact point, m
    y: np.ndarray  # height above the wall, m


def _profile(b, theta, bond_per_length2, scale):
    """Integrates from the apex until φ = θ; returns (x, z, area) or None.
    Lengths are in units of `scale`; bond_per_length2 = Δρ g scale²/σ."""
    def rhs(_, state):
        x, z, phi, _area = state
        return [math.cos(phi), math.sin(phi), b + bond_per_length2 * z, 2.0 * x * math.sin(phi)]

    def wall(_, state):
        return state[2] - theta
    wall.terminal = True
    wall.direction = 1

    # φ grows at least at rate b, so the wall comes within s = θ/b.
    solution = solve_ivp(rhs, (0.0, 4.0 * theta / b + 10.0), [0.0, 0.0, 0.0, 0.0],
                         events=wall, rtol=1e-10, atol=1e-12, dense_output=False,
                         max_step=min(0.01, theta / b / 200.0))
    if solution.status != 1:
        return None
    x, z, _, area = solution.y_events[0][0]
    return x, z, area, solution.y[0], solution.y[1]


def cap_radius(area, theta):
    """Radius of the circular cap of `area` (m²) and contact angle `theta`
    (rad): A = R²(θ − sin θ cos θ), the drop without gravity."""
    return math.sqrt(area / (theta - math.sin(theta) * math.cos(theta)))


def sessile_drop(area, theta_degrees, sigma, delta_rho, g):
    """The 2D drop of `area` (m², per unit depth) with contact angle
    `theta_degrees` on a horizontal wall, surface tension `sigma`, density
    difference `delta_rho` (drop minus surrounding fluid) and gravity `g`."""
    theta = math.radians(theta_degrees)
    if not 0.0 < theta <= math.pi:
        raise ValueError(f"theta_degrees must lie in (0, 180], got {theta_degrees}")
    # Lengths in units of the cap radius of that area without gravity.
    scale = cap_radius(area, theta)
    bond = delta_rho * g * scale * scale / sigma

    def area_error(log_b):
        profile = _profile(math.exp(log_b), theta, bond, 1.0)
        return (profile[2] if profile else 0.0) - 1.0 * (theta - math.sin(theta) * math.cos(theta))

    # The area falls as b grows. Below b = 1e-8 √Bo the top is flat to
    # within 1e-8 (the profile's first integral, 1 − cos φ = b z + Bo z²/2,
    # leaves φ ≈ b z there): a wider drop is that profile with its flat top
    # extended, at the puddle's height.
    floor = math.log(1e-8 * math.sqrt(bond)) if bond > 0.0 else -40.0
    lo, hi = max(-1.0, floor), 1.0
    while area_error(lo) < 0.0 and lo > floor:
        lo = max(lo - 2.0, floor)
    while area_error(hi) > 0.0:
        hi += 2.0
    extra = 0.0
    if area_error(lo) < 0.0:
        if bond == 0.0:
            raise ValueError("no drop of that area")
        log_b = lo
        extra = -area_error(lo)
    else:
        log_b = brentq(area_error, lo, hi, xtol=1e-13, rtol=1e-13)
    b = math.exp(log_b)
    x_w, z_w, _, xs, zs = _profile(b, theta, bond, 1.0)
    flat = extra / z_w  # the flat top's added width, in units of scale
    xs = np.concatenate([[0.0], np.asarray(xs) + 0.5 * flat]) if flat > 0.0 else np.asarray(xs)
    zs = np.concatenate([[0.0], np.asarray(zs)]) if flat > 0.0 else np.asarray(zs)
    return SessileDrop(height=z_w * scale, wetted_length=(2.0 * x_w + flat) * scale,
                       apex_curvature=b / scale, x=xs * scale, y=(z_w - zs) * scale)


# The contour's height over the wall below which the unit's contact-angle fit
# leaves it out, in spacings (CONTACT_ANGLE_SKIP of src/observables/mod.rs).
CONTACT_ANGLE_SKIP = 2.0


def as_measured(drop, spacing):
    """The wetted length (m) and contact angle (degrees) that the unit's
    outputs read on this profile at its point spacing `spacing` (m): the
    measurement of src/observables/wetting.rs (a circle through each half of
    the contour above CONTACT_ANGLE_SKIP spacings over the wall, its centre on
    the droplet's axis, met with the wall). On a circular cap they are the
    cap's own; on a drop that gravity flattens the circle reads the half's
    mean bend, not the bend at the wall (the 2 mm water drop at 60°: 52.0° and
    a wetted length 3.5 % longer). The unit keeps that circle where its feet
    lie within 3 spacings of the contour's contact points, as they do on these
    drops; on a puddle it fits the ends alone, which this does not follow."""
    skip = CONTACT_ANGLE_SKIP * spacing
    keep = np.asarray(drop.y) >= skip
    x, y = np.asarray(drop.x)[keep], np.asarray(drop.y)[keep]
    # (x − 0)² + y² = 2 y y_c + (R² − y_c²): linear in y_c and R² − y_c².
    design = np.column_stack([2.0 * y, np.ones_like(y)])
    (y_c, c), *_ = np.linalg.lstsq(design, x * x + y * y, rcond=None)
    radius = math.sqrt(c + y_c * y_c)
    half = math.sqrt(max(radius * radius - y_c * y_c, 0.0))
    return 2.0 * half, math.degrees(math.acos(max(-1.0, min(1.0, -y_c / radius))))
