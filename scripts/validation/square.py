"""cases.md, the oscillating square droplet: its first Lamb cycles and period
from the mode-4 amplitude ε₄ (and the width, for comparison) against T₄, in
the case's box and larger ones; and the inviscid square of
scripts/potential_drop.py, the period an exact solver would read for it."""
import shutil
import time
from pathlib import Path
from typing import NamedTuple

import numpy as np

import potential_drop

from .measuring import T4, area_change, lamb_cycle, largest_change, period_of
from .running import rate, reason, run_to_end, square_scene_fmu, stopped_early

# The square droplet's and the small mode's resolutions: 11, 17, 24, 34 points per radius.
SQUARE_SPACINGS = (0.00375, 0.0025, 0.00175, 0.00125)

# The inviscid square: (corner exponent p, points, Δt) of the boundary
# integral runs (p = 40 twice: the number of points); the sharp square from
# the last two, whose p doubles.
INVISCID_SQUARES = ((10, 256, 1e-3), (20, 256, 1e-3), (40, 512, 5e-4), (40, 256, 5e-4), (80, 384, 5e-4))


class SquareRun(NamedTuple):
    """A square run that reached t = 2.6 s: its ε₄ period's error against T₄
    (%) and its times (2 × first maximum, first minimum, period), s."""
    spacing: float
    box: float
    result: np.ndarray
    wall: float
    period_error: float
    times: tuple


class PeriodRun(NamedTuple):
    """A run's cost and its period's error, %."""
    spacing: float
    wall: float
    period_error: float


def square_droplet(spacings, boxes=(0.3,)):
    """The first Lamb cycles at each resolution (box 0.2 m), then at δr = 0.0025
    in larger boxes (cases.md: the period must not depend on it),
    from the mode-4 amplitude and, for comparison, from the width. Returns
    the table's rows and the runs that reached the end."""
    rows, runs = [], []
    # The larger boxes at δr = 0.0025, of which the square's side and place
    # are whole numbers (at 0.00175 the lattice cuts the square differently
    # in each box: its ε₄ starts at −0.161 and the period moves by 3 %).
    plans = [(dr, 0.2) for dr in spacings] + [(0.0025, b) for b in boxes]
    for dr, box in plans:
        values = {"numerics.particle_spacing": dr}
        fmu = "square_droplet" if box == 0.2 else square_scene_fmu(box)
        result, wall, why = run_to_end(fmu, 2.6, 0.005, values)
        if isinstance(fmu, Path):
            shutil.rmtree(fmu.parent, ignore_errors=True)
        label = f"| {dr:g} | {box:g} |"
        if result is None:
            rows.append(f"{label} – | – | {wall:.1f} | – | – | – | – | – | – | – | stopped: {reason(why)} |")
            continue
        reached = stopped_early(result, 2.6)
        if reached is not None or isinstance(why, str):
            stop_reason = reason(why).split("completed: ", 1)[-1].split(";")[0]
            rows.append(f"{label} {int(result['solver.points'][-1])} | {int(result['solver.steps'][-1])} | "
                        f"{wall:.1f} | – | – | – | – | – | – | – | stopped at t = {result['time'][-1]:.3f} s: {stop_reason} |")
            continue
        t, mode4 = result["time"], result["fluid2.mode4"]
        t_max, t_min = lamb_cycle(t, mode4)
        found, period = period_of(t, mode4)
        w_max, w_min = lamb_cycle(t, result["fluid2.width"])

        def error(value):
            return f"{value:.3f} ({100 * (value - T4) / T4:+.1f} %)"
        rows.append(f"{label} {int(result['solver.points'][-1])} | {int(result['solver.steps'][-1])} | "
                    f"{wall:.1f} | {rate(result, wall):.2e} | {error(2 * t_max)} | {error(t_min)} | {error(period)} | "
                    f"{' / '.join(f'{a:+.3f}' for a in [mode4[0]] + [e[1] for e in found])} | "
                    f"{2 * w_max:.3f} / {w_min:.3f} | {area_change(result):.2f} % | |")
        runs.append(SquareRun(dr, box, result, wall, 100 * (period - T4) / T4, (2 * t_max, t_min, period)))
    return rows, runs


def in_the_case_box(runs):
    """The period's error against the cost of the square runs in the case's
    0.2 m box."""
    return [PeriodRun(run.spacing, run.wall, run.period_error) for run in runs if run.box == 0.2]


def inviscid_square(plans=INVISCID_SQUARES, stop=2.6):
    """The square's period without the solver (scripts/potential_drop.py: an
    inviscid drop in a void, potential flow, boundary integral): from rest as
    the superellipse |x|^p + |y|^p = (a/2)^p of the square's side, read as the
    unit's runs are (ε₄'s first cycle and its extrema over 2.6 s). Its times
    are scaled to the square's T₄ (cases.md's, with ρ₁ and the area a²) by
    their ratio to Lamb's period of the drop's own area in a void. The
    corners' effect halves as p doubles (p = 10, 20, 40, 80: +1.75, +0.90,
    +0.49 % on twice the first maximum), so the sharp square's times are
    2 T(p) − T(p/2) of the last two plans. Returns the table's rows and those times
    (2 × first maximum, first minimum, period) in s."""
    rows, runs = [], []
    for p, n, dt in plans:
        started = time.perf_counter()
        curve = potential_drop.superellipse(0.075, p)
        t, eps, area, _ = potential_drop.oscillate(curve, n, stop, dt, every=max(1, round(0.005 / dt)))
        wall = time.perf_counter() - started
        scale = T4 / potential_drop.lamb_period_of_area(area[0])
        t_max, t_min = lamb_cycle(t, eps)
        found, period = period_of(t, eps)
        times = tuple(scale * v for v in (2 * t_max, t_min, period))
        corner = 1 / np.abs(potential_drop.curvature(potential_drop.equal_arclength(curve, n))).max()
        rows.append(f"| {p:g} | {1e3 * corner:.1f} | {n} | {dt:g} | {eps[0]:+.4f} | "
                    + " | ".join(f"{v:.3f} ({100 * (v / T4 - 1):+.1f} %)" for v in times)
                    + f" | {' / '.join(f'{e[1]:+.3f}' for e in found)} | {largest_change(area) / 100:.0e} | {wall:.0f} |")
        runs.append((p, times))
    sharp = runs[-1][1]
    if len(runs) > 1 and runs[-1][0] == 2 * runs[-2][0]:
        (p_half, half), (p_last, last) = runs[-2:]
        sharp = tuple(2 * b - a for a, b in zip(half, last))
        rows.append(f"| ∞ (2 × p {p_last:g} − p {p_half:g}) | 0 | | | −π²/60 = {-np.pi ** 2 / 60:+.4f} | "
                    + " | ".join(f"{v:.3f} ({100 * (v / T4 - 1):+.1f} %)" for v in sharp) + " | | | |")
    return rows, sharp


def against_inviscid(runs, reference):
    """Rows of the unit's square runs against the inviscid square's times."""
    rows = []
    for run in runs:
        cells = " | ".join(f"{100 * (v / r - 1):+.1f} %" for v, r in zip(run.times, reference))
        rows.append(f"| {run.spacing:g} | {run.box:g} | {cells} |")
    return rows
