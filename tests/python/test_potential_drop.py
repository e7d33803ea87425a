"""The square droplet's reference (scripts/potential_drop.py): the boundary
integral solution of an inviscid drop's oscillation."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import potential_drop as pd  # noqa: E402

RADIUS = 0.075 / np.sqrt(np.pi)


def period_over_lamb(amplitude):
    """Twice the time from the mode's largest ε₄ (at rest, t = 0) to its
    smallest (a parabola through the five samples around it), over Lamb's
    period of the drop's area; and the run's areas and ε₄."""
    t, eps, area, _ = pd.oscillate(pd.mode_curve(RADIUS, 4, amplitude), 64, 0.8, 0.005)
    i = int(np.argmin(eps))
    c = np.polyfit(t[i - 2:i + 3] - t[i], eps[i - 2:i + 3], 2)
    half = t[i] - c[1] / (2 * c[0])
    return 2 * half / pd.lamb_period_of_area(area[0]), area, eps


def test_the_boundary_integral_gives_the_velocity_of_harmonic_potentials():
    """On an ellipse, from the boundary values of Re zⁿ alone, the velocity
    n z̄ⁿ⁻¹ (u + iv of the potential Re zⁿ) at every boundary point."""
    z = pd.equal_arclength(lambda t: 0.05 * np.cos(t) + 0.03j * np.sin(t), 64)
    for n in (1, 2, 5):
        velocity, _ = pd.boundary_velocity(z, (z ** n).real)
        exact = n * np.conj(z) ** (n - 1)
        assert np.abs(velocity - exact).max() < 1e-5 * np.abs(exact).max(), n


def test_the_mode_4_amplitude_reads_as_the_units_and_a_square_as_its_moment():
    """ε(1 + ε²) for r = R(1 + ε cos 4φ) (the unit's contour reads the same,
    observables' contour.mode4_amplitude); the superellipse tends to the
    square's −π²/60 as its corners sharpen."""
    for epsilon in (0.05, -0.1):
        z = pd.equal_arclength(pd.mode_curve(RADIUS, 4, epsilon), 128)
        assert pd.mode4_amplitude(z) == pytest.approx(epsilon * (1 + epsilon ** 2), rel=2e-3)
    square = -np.pi ** 2 / 60
    gaps = [abs(pd.mode4_amplitude(pd.equal_arclength(pd.superellipse(0.075, p), 256)) - square)
            for p in (10, 20, 40)]
    assert gaps[0] > gaps[1] > gaps[2] and gaps[2] < 0.003, gaps


def test_a_small_mode_oscillates_at_lambs_period_and_keeps_its_area():
    """ε = 0.01 (period ε²-close to the linear one): half a period from its
    largest to its smallest ε₄ at T₄/2 within 0.1 %; the area to 1e-9."""
    ratio, area, eps = period_over_lamb(0.01)
    assert ratio == pytest.approx(1.0, rel=1e-3)
    assert np.abs(area / area[0] - 1).max() < 1e-9
    assert eps.min() == pytest.approx(-0.01, rel=0.01)


def test_a_large_mode_is_slower():
    """ε = 0.1: the inviscid mode's period lies several per cent above
    Lamb's (measured +3.7 % for twice the first half period), where ε = 0.01
    is within 0.1 %."""
    ratio, _, _ = period_over_lamb(0.1)
    assert 1.02 < ratio < 1.06, ratio


def test_the_decay_rate_is_lambs_in_a_void_and_the_outer_flows_dissipation():
    """In a void, 2n(n − 1)ν/R² (Lamb); the outer fluid's irrotational share
    equals 2μ∫e:e of its flow A R²ⁿ r⁻ⁿ cos nφ, integrated on a polar grid,
    over 2E with E the cycle's energy ½∫ρ|u|² of both flows (at A = 1)."""
    n, mu, rho = 4, 1e-3, 800.0
    irrotational, layer = pd.decay_rate(RADIUS, n, 0.02, (rho, 0.0), (mu, 0.0))
    assert irrotational == pytest.approx(2 * n * (n - 1) * mu / rho / RADIUS ** 2, rel=1e-12)
    assert layer == 0.0
    mu_out, rho_out = 2e-5, 1.2
    with_outer, _ = pd.decay_rate(RADIUS, n, 0.02, (rho, rho_out), (mu, mu_out))
    # The outer flow's strain: for φ = r⁻ⁿ cos nφ (times R²ⁿ), e:e = 2n²(n+1)² r^(−2n−4).
    r = RADIUS * np.geomspace(1, 200, 20001)
    strain = 2 * n ** 2 * (n + 1) ** 2 * RADIUS ** (4 * n) * r ** (-2 * n - 4)
    dissipation = 2 * mu_out * np.trapezoid(strain * 2 * np.pi * r, r)
    speed2 = lambda rr, k: n ** 2 * rr ** (2 * k)  # |u|² of r^(±n) cos nφ, over cos²+sin²
    inner_energy = 0.5 * rho * np.pi * n * RADIUS ** (2 * n)
    outer_energy = 0.5 * rho_out * np.trapezoid(speed2(r, -n - 1) * RADIUS ** (4 * n) * 2 * np.pi * r, r)
    assert outer_energy == pytest.approx(0.5 * rho_out * np.pi * n * RADIUS ** (2 * n), rel=1e-4)
    # ⟨D⟩ over a cycle is half the peak; E is the peak kinetic energy.
    outer_share = 0.5 * dissipation / (2 * (inner_energy + outer_energy))
    inner_alone = irrotational * rho / (rho + rho_out)
    assert with_outer - inner_alone == pytest.approx(outer_share, rel=1e-4)
