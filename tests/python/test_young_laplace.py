"""The Young–Laplace sessile-drop reference (scripts/young_laplace.py) in its
two limits: without gravity the circular cap of the same area, and for a wide
puddle the height 2 √(σ/(Δρ g)) sin(θ/2)."""
import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
from young_laplace import as_measured, sessile_drop  # noqa: E402


@pytest.mark.parametrize("theta", [30.0, 60.0, 90.0, 120.0, 150.0])
def test_without_gravity_the_drop_is_the_circular_cap(theta):
    area = 0.0036
    t = math.radians(theta)
    radius = math.sqrt(area / (t - math.sin(t) * math.cos(t)))
    drop = sessile_drop(area, theta, sigma=0.02361, delta_rho=796.88, g=0.0)
    assert drop.height == pytest.approx(radius * (1.0 - math.cos(t)), rel=1e-6)
    assert drop.wetted_length == pytest.approx(2.0 * radius * math.sin(t), rel=1e-6)
    assert drop.apex_curvature == pytest.approx(1.0 / radius, rel=1e-6)


def test_at_180_degrees_without_gravity_a_circle_touches_the_wall():
    drop = sessile_drop(math.pi * 0.03 ** 2, 180.0, sigma=0.02, delta_rho=1000.0, g=0.0)
    assert drop.height == pytest.approx(0.06, rel=1e-6)
    assert drop.wetted_length == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("theta", [60.0, 90.0, 140.0])
def test_a_wide_puddle_has_the_capillary_height(theta):
    sigma, delta_rho, g = 0.0728, 998.8, 9.81
    capillary_length = math.sqrt(sigma / (delta_rho * g))
    drop = sessile_drop(0.5 * math.pi * 0.5 ** 2, theta, sigma, delta_rho, g)  # a 0.5 m half disc
    assert drop.wetted_length > 100 * capillary_length
    assert drop.height == pytest.approx(2.0 * capillary_length * math.sin(math.radians(theta) / 2),
                                        rel=1e-3)


def test_gravity_flattens_the_drop():
    heights = [sessile_drop(math.pi * 0.002 ** 2 / 2, 90.0, 0.0728, 998.8, g).height
               for g in (0.0, 4.9, 9.81, 19.6)]
    assert heights[0] == pytest.approx(0.002, rel=1e-6)
    assert all(a > b for a, b in zip(heights, heights[1:]))


@pytest.mark.parametrize("theta", [30.0, 60.0, 120.0, 170.0])
def test_the_2mm_drop_satisfies_the_profiles_first_integral(theta):
    # 1 − cos θ = b H + Δρ g H² / (2σ) at the wall, b the apex curvature: an
    # identity of the exact profile that the shooting does not impose.
    sigma, delta_rho, g = 0.0728, 998.8, 9.81
    drop = sessile_drop(0.5 * math.pi * 0.002 ** 2, theta, sigma, delta_rho, g)
    b, h = drop.apex_curvature, drop.height
    assert 1.0 - math.cos(math.radians(theta)) == pytest.approx(
        b * h + delta_rho * g * h * h / (2.0 * sigma), rel=1e-6)


@pytest.mark.parametrize("theta", [30.0, 90.0, 150.0])
def test_the_units_measurement_reads_a_cap_exactly_and_a_flattened_drop_flatter(theta):
    # Without gravity the circle through the half profile is the cap itself.
    cap = sessile_drop(0.0036, theta, sigma=0.02361, delta_rho=796.88, g=0.0)
    length, angle = as_measured(cap, spacing=0.004)
    assert length == pytest.approx(cap.wetted_length, rel=1e-6)
    assert angle == pytest.approx(theta, abs=1e-6)
    # The 2 mm water drop: the half's mean bend is gentler than at the wall.
    drop = sessile_drop(0.5 * math.pi * 0.002 ** 2, theta, 0.0728, 998.8, 9.81)
    length, angle = as_measured(drop, spacing=0.0002)
    assert angle < theta - 3.0 and length > drop.wetted_length * 1.02
    # Its feet lie within the 3 spacings of the contact points where the unit
    # keeps that circle (else it fits the end alone, which as_measured does
    # not follow).
    assert (length - drop.wetted_length) / 2 < 3 * 0.0002
