"""cases.md, case 4, spreading under gravity: the water half discs of 0.5 m
and 2 mm in three configurations (spreading curves), and the 2 mm drop's
equilibrium with surface tension and the contact angle against the
Young–Laplace drop of its area."""
import shutil
import tempfile
from typing import NamedTuple

from young_laplace import as_measured, sessile_drop

from .running import last_points, rate, reason, run_to_end, stopped_early

SPREADING_CONFIGURATIONS = [
    ("no ST, no DCA", {"effects.surface_tension": False, "effects.contact_angle": False}),
    ("ST", {"effects.surface_tension": True, "effects.contact_angle": False}),
    ("ST + DCA (60°)", {"effects.surface_tension": True, "effects.contact_angle": True}),
]
# (scene, the drop's size, stop [s], communication interval [s]).
SPREADING_SIZES = [("droplet_spreading", "0.5 m", 1.0, 0.01), ("droplet_spreading_2mm", "2 mm", 0.3, 0.005)]
WATER = dict(sigma=0.0728, delta_rho=998.8, g=9.81)


def values_of(label):
    """The start values of a spreading configuration by its label."""
    return dict(SPREADING_CONFIGURATIONS)[label]


class EquilibriumRun(NamedTuple):
    """A 2 mm drop at rest: its height's and wetted length's (as measured)
    errors in %, its points and the Young–Laplace drop of its area."""
    spacing: float
    wall: float
    height_error: float
    length_error: float
    points: tuple
    drop: object


def spreading(equilibrium_spacings):
    """cases.md, case 4: the three configurations of the 0.5 m and the 2 mm
    half disc with the case's viscosities (spreading curves), and the 2 mm
    drop's equilibrium with ST + DCA at `equilibrium_spacings` (μ₂ raised to
    0.03 Pa·s, implicit, so that it settles within 0.1 s) against the
    Young–Laplace drop of its area. Returns the two tables' rows, the curves
    by (size, configuration) and the equilibrium runs that came to the end."""
    curves, rows = {}, []
    for scene, size, stop, interval in SPREADING_SIZES:
        for label, values in SPREADING_CONFIGURATIONS:
            result, wall, why = run_to_end(scene, stop, interval, values)
            if result is None:
                rows.append(f"| {size} | {label} | – | – | {wall:.1f} | – | – | – | "
                            f"{reason(why)} |")
                continue
            curves[(size, label)] = result
            note = "" if stopped_early(result, stop) is None and not isinstance(why, str) else \
                f"stopped at t = {result['time'][-1]:.3f}: {reason(why)}"
            late = result["time"] >= 0.5 * result["time"][-1]
            rows.append(f"| {size} | {label} | {int(result['solver.points'][-1])} | "
                        f"{int(result['solver.steps'][-1])} | {wall:.1f} | {rate(result, wall):.2e} | "
                        f"{result['fluid2.width'][late].min() * 1000:.2f}–{result['fluid2.width'][late].max() * 1000:.2f} | "
                        f"{result['fluid2.height'][late].min() * 1000:.2f}–{result['fluid2.height'][late].max() * 1000:.2f} | {note} |")
    equilibrium, runs = [], []
    for dr in equilibrium_spacings:
        values = {"numerics.particle_spacing": dr, "fluid2.viscosity": 0.03,
                  "numerics.viscosity": "implicit"}
        vtk = tempfile.mkdtemp(prefix="mpldd-spreading-")
        result, wall, why = run_to_end("droplet_spreading_2mm", 0.1, 0.005, dict(values, **{
            "output.vtk_dir": vtk, "output.vtk_interval": 0.1}))
        if result is None or stopped_early(result, 0.1) is not None or isinstance(why, str):
            equilibrium.append(f"| {dr * 1000:g} | – | – | {wall:.1f} | – | – | – | – | – | "
                               f"{reason(why)} |")
            shutil.rmtree(vtk, ignore_errors=True)
            continue
        drop = sessile_drop(result["fluid2.area"][0], 60.0, **WATER)
        length, angle = as_measured(drop, spacing=dr)
        last = {name: result[name][-1] for name in result.dtype.names}
        h_error = 100 * (last["fluid2.height"] / drop.height - 1)
        l_error = 100 * (last["fluid2.wetted_length"] / length - 1)
        equilibrium.append(
            f"| {dr * 1000:g} | {int(last['solver.points'])} | {int(last['solver.steps'])} | {wall:.1f} | "
            f"{rate(result, wall):.2e} | {last['fluid2.height'] * 1000:.3f} ({h_error:+.2f} %) | "
            f"{last['fluid2.wetted_length'] * 1000:.3f} ({l_error:+.2f} %) | "
            f"{last['fluid2.contact_angle_left']:.1f}° / {last['fluid2.contact_angle_right']:.1f}° ({angle:.1f}°) | "
            f"{last['kinetic_energy']:.1e} | |")
        runs.append(EquilibriumRun(dr, wall, abs(h_error), abs(l_error), last_points(vtk), drop))
        shutil.rmtree(vtk, ignore_errors=True)
    return rows, equilibrium, curves, runs
