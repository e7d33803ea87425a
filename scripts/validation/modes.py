"""The square droplet's area as a circle with a small mode 4: the linear Lamb
oscillation without the square's corners and large amplitude, its period
and decay; and the same mode at larger amplitudes, beside the inviscid
drop's (scripts/potential_drop.py)."""
import shutil

import numpy as np

import potential_drop

from .measuring import area_change, decay_of, period_of
from .running import rate, reason, run_to_end, scene_file, square_variant_fmu, stopped_early
from .square import PeriodRun

SQUARE_RADIUS = 0.075 / np.sqrt(np.pi)
# The decay study's spacings: the two finest of the period's (R/δr 24, 34).
DECAY_SPACINGS = (0.00175, 0.00125)


def mode_fmu(amplitude, build=None):
    """The FMU of the ethanol droplet of the square's area as a circle with a
    small mode 4, r = R (1 + ε cos 4φ), packed with this tree's build or
    with `build` (running.build_commit)."""
    return square_variant_fmu("mode4_droplet", [(
        "rectangle = { min = [0.0625, 0.0625], max = [0.1375, 0.1375] }",
        f"circle = {{ center = [0.1, 0.1], radius = {SQUARE_RADIUS:.7f}, mode = [4.0, {amplitude}] }}")],
        build)


def fluids():
    """(ρ, μ) of the droplet and of the outer fluid, and σ, in
    cases/square_droplet.toml."""
    scene = scene_file("square_droplet")
    return ((scene["fluid2"]["density"], scene["fluid1"]["density"]),
            (scene["fluid2"]["viscosity"], scene["fluid1"]["viscosity"]),
            scene["surface_tension"]["sigma"])


def equal_area_radius(amplitude):
    """The radius of the circle of the mode's area, R (1 + ε²/2)^½."""
    return SQUARE_RADIUS * np.sqrt(1 + amplitude ** 2 / 2)


def theory_decay(amplitude):
    """The linear decay rate of the mode (potential_drop.decay_rate: the
    irrotational flows' and the shear layers' parts), 1/s."""
    rho, mu, sigma = fluids()
    return potential_drop.decay_rate(equal_area_radius(amplitude), 4, sigma, rho, mu)


def mode_runs(fmu, spacings, stop):
    """The mode's run to `stop` at each spacing, ε₄ sampled every 5 ms:
    (δr, the result or None where the unit stopped it early, wall time,
    the unit's reason for a stop)."""
    for dr in spacings:
        result, wall, why = run_to_end(fmu, stop, 0.005, {"numerics.particle_spacing": dr})
        stopped = result is None or stopped_early(result, stop) is not None
        yield dr, None if stopped else result, wall, why


def mode_droplet(spacings, amplitude=0.05, stop=2.8, build=None):
    """The linear Lamb oscillation without the square's corners and large
    amplitude (mode_fmu, with `build`). Its mode-4 amplitude (fluid2.mode4)
    starts at ε; its extrema give the period and the decay, and so do those
    of the width along x (from 2R(1 + ε)). Returns the table's rows, Lamb's
    period T₄ for the mode and the runs' period errors against it."""
    fmu = mode_fmu(amplitude, build)
    rho, _, sigma = fluids()
    t4 = potential_drop.lamb_period(equal_area_radius(amplitude), sigma=sigma, rho=sum(rho))
    rows, runs = [], []
    try:
        for dr, result, wall, why in mode_runs(fmu, spacings, stop):
            if result is None:
                rows.append(f"| {dr:g} | – | – | {wall:.1f} | – | – | – | – | – | stopped: {reason(why)} |")
                continue
            t = result["time"]
            found, period = period_of(t, result["fluid2.mode4"])
            _, width_period = period_of(t, result["fluid2.width"])
            amplitudes = [result["fluid2.mode4"][0]] + [e[1] for e in found]
            rows.append(f"| {dr:g} | {int(result['solver.points'][-1])} | {int(result['solver.steps'][-1])} | "
                        f"{wall:.1f} | {rate(result, wall):.2e} | {period:.3f} ({100 * (period / t4 - 1):+.1f} %) | "
                        f"{width_period:.3f} ({100 * (width_period / t4 - 1):+.1f} %) | "
                        f"{' / '.join(f'{a:+.4f}' for a in amplitudes)} | "
                        f"{decay_of(found, result['fluid2.mode4'][0]):.4f} | {area_change(result):.2f} % |")
            runs.append(PeriodRun(dr, wall, 100 * (period / t4 - 1)))
    finally:
        shutil.rmtree(fmu.parent, ignore_errors=True)
    return rows, t4, runs


def mode_decay(spacings, amplitude=0.05, stop=8.0):
    """The small mode's viscous decay over about six periods against linear
    theory (theory_decay, both fluids). Returns the table's rows and the
    theory's two parts (γ₀, γ₁)."""
    fmu = mode_fmu(amplitude)
    irrotational, layer = theory_decay(amplitude)
    reference = irrotational + layer
    rows = []
    try:
        for dr, result, wall, why in mode_runs(fmu, spacings, stop):
            if result is None:
                rows.append(f"| {dr:g} | – | {wall:.1f} | – | – | – | stopped: {reason(why)} |")
                continue
            found, _ = period_of(result["time"], result["fluid2.mode4"])
            gamma = decay_of(found, result["fluid2.mode4"][0])
            rows.append(f"| {dr:g} | {int(result['solver.points'][-1])} | {wall:.1f} | {len(found)} | "
                        f"{gamma:.4f} | {100 * (gamma / reference - 1):+.0f} % | "
                        f"{100 * (gamma / irrotational - 1):+.0f} % |")
    finally:
        shutil.rmtree(fmu.parent, ignore_errors=True)
    return rows, (irrotational, layer)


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
