"""What the validation reads off a run (scripts/validation/measuring.py), on
series whose period and decay are known."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
from validation.measuring import decay_of, period_of  # noqa: E402


def damped(t, period=1.3, rate=0.02, offset=0.0):
    """ε₄-like: starts at an extremum, decays at `rate`, sampled as the unit's output."""
    return 0.05 * np.exp(-rate * t) * np.cos(2 * np.pi * t / period) + offset


def test_a_damped_oscillation_gives_its_period_and_decay():
    t = np.arange(0.0, 8.0 + 1e-9, 0.005)
    found, period = period_of(t, damped(t))
    assert len(found) == 12
    assert period == pytest.approx(1.3, rel=2e-3)
    assert decay_of(found, damped(t)[0]) == pytest.approx(0.02, rel=0.02)


def test_the_decay_ignores_an_offset_and_needs_three_swings():
    """Half swings between successive extrema: a constant offset (the two
    signs read differently) does not change γ; too few extrema give NaN."""
    t = np.arange(0.0, 8.0 + 1e-9, 0.005)
    y = damped(t, rate=0.05, offset=0.003)
    found, _ = period_of(t, y)
    assert decay_of(found, y[0]) == pytest.approx(0.05, rel=0.02)
    assert np.isnan(decay_of(found[:1], y[0]))
