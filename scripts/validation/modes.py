"""The square droplet's area as a circle with a small mode 4: the linear Lamb
oscillation without the square's corners and large amplitude, its period
and decay; and the same mode at larger amplitudes, beside the inviscid
drop's (scripts/potential_drop.py)."""
import shutil

import numpy as np

import potential_drop

from .measuring import area_change, period_of
from .running import rate, reason, run_to_end, square_variant_fmu, stopped_early
from .square import PeriodRun

SQUARE_RADIUS = 0.075 / np.sqrt(np.pi)


def mode_droplet(spacings, amplitude=0.05, stop=2.8):
    """The ethanol droplet of the square's area as a circle with a small mode 4,
    r = R (1 + ε cos 4φ): the linear Lamb oscillation itself, without the
    square's corners and large amplitude. Its mode-4 amplitude (fluid2.mode4)
    starts at ε; its extrema give the period and the decay, and so do those
    of the width along x (from 2R(1 + ε)). Returns the table's rows, Lamb's
    period T₄ for the mode and the runs' period errors against it."""
    fmu = square_variant_fmu("mode4_droplet", [(
        "rectangle = { min = [0.0625, 0.0625], max = [0.1375, 0.1375] }",
        f"circle = {{ center = [0.1, 0.1], radius = {SQUARE_RADIUS:.7f}, mode = [4.0, {amplitude}] }}")])
    # Lamb's period for the equal-area radius R (1 + ε²/2)^½.
    radius = SQUARE_RADIUS * np.sqrt(1 + amplitude ** 2 / 2)
    t4 = potential_drop.lamb_period(radius, rho=798.88)
    rows, runs = [], []
    try:
        for dr in spacings:
            result, wall, why = run_to_end(fmu, stop, 0.005, {"numerics.particle_spacing": dr})
            if result is None or stopped_early(result, stop) is not None:
                rows.append(f"| {dr:g} | – | – | {wall:.1f} | – | – | – | – | – | stopped: {reason(why)} |")
                continue
            t = result["time"]
            found, period = period_of(t, result["fluid2.mode4"])
            _, width_period = period_of(t, result["fluid2.width"])
            amplitudes = [result["fluid2.mode4"][0]] + [e[1] for e in found]
            # Half the swings between successive extrema (ε₄'s two signs are
            # not read alike: the seeded rings, the lattice).
            swings = [abs(b - a) / 2 for a, b in zip(amplitudes, amplitudes[1:])]
            decay = swings[-1] / swings[0] if len(swings) > 1 else float("nan")
            rows.append(f"| {dr:g} | {int(result['solver.points'][-1])} | {int(result['solver.steps'][-1])} | "
                        f"{wall:.1f} | {rate(result, wall):.2e} | {period:.3f} ({100 * (period / t4 - 1):+.1f} %) | "
                        f"{width_period:.3f} ({100 * (width_period / t4 - 1):+.1f} %) | "
                        f"{' / '.join(f'{a:+.4f}' for a in amplitudes)} | {100 * (1 - decay):.1f} % | "
                        f"{area_change(result):.2f} % |")
            runs.append(PeriodRun(dr, wall, 100 * (period / t4 - 1)))
    finally:
        shutil.rmtree(fmu.parent, ignore_errors=True)
    return rows, t4, runs


def inviscid_modes(amplitudes=(0.05, 0.1, 0.15), n=128, dt=0.002, stop=2.8):
    """The period of the pure mode r = R (1 + ε cos 4φ) of the inviscid drop
    against Lamb's for its area, in %, read as mode_droplet reads the unit's
    (twice the mean spacing of ε₄'s extrema over 2.8 s)."""
    errors = {}
    for amplitude in amplitudes:
        t, eps, area, _ = potential_drop.oscillate(potential_drop.mode_curve(SQUARE_RADIUS, 4, amplitude), n, stop, dt)
        _, period = period_of(t, eps)
        errors[amplitude] = 100 * (period / potential_drop.lamb_period_of_area(area[0]) - 1)
    return errors


def amplitude_study(small_runs, spacings=(0.0025, 0.00125), amplitudes=(0.1, 0.15)):
    """The small mode's period at larger amplitudes: how much of the square's
    longer period (ε₄ = −0.157 at the start) is its amplitude. The table of
    the period's error against each amplitude's T₄, per spacing, with ε = 0.05
    from `small_runs` (dr, wall, error)."""
    errors = {(0.05, dr): error for dr, _, error in small_runs}
    for amplitude in amplitudes:
        _, _, runs = mode_droplet(spacings, amplitude)
        errors.update({(amplitude, dr): error for dr, _, error in runs})
    inviscid = inviscid_modes((0.05, *amplitudes))
    rows = []
    for amplitude in (0.05, *amplitudes):
        cells = [f"{errors[(amplitude, dr)]:+.1f} %" if (amplitude, dr) in errors else "–" for dr in spacings]
        rows.append(f"| {amplitude:g} | {' | '.join(cells)} | {inviscid[amplitude]:+.1f} % |")
    header = (f"| ε | {' | '.join(f'δr = {dr:g}' for dr in spacings)} | inviscid drop (boundary integral) |\n"
              f"|---|{'---|' * (len(spacings) + 1)}")
    return header + "\n" + "\n".join(rows)
