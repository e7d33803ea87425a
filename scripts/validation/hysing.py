"""cases.md, the Hysing rising bubble (cases 1 and 2): the centroid at t = 3,
the largest rise velocity and the smallest circularity against MooNMD's, and
the mean errors of the centroid's and the velocity's series."""
import shutil
import tempfile
from typing import NamedTuple

import numpy as np

from .measuring import HYSING, reference_series
from .running import last_points, rate, run, stopped_early


class HysingRun(NamedTuple):
    """A run that reached t = 3: its outputs, fluid 2's points at the end."""
    spacing: float
    result: np.ndarray
    points: np.ndarray
    phase: np.ndarray
    wall: float
    label: str


def hysing(case, spacings, fmu="rising_bubble"):
    """Each entry of `spacings` is δr, or (δr, label, extra start values) for a
    variant of the scene's settings; `fmu` names the scene's FMU in
    target/fmu, or is the Path of one. Returns the table's rows and the runs
    that reached t = 3."""
    ref = HYSING[case]
    values = {} if case == 1 else {"fluid2.density": 1.0, "fluid2.viscosity": 0.1, "sigma": 1.96}
    series = reference_series(ref["series"])
    rows, runs = [], []
    for entry in spacings:
        dr, label, extra = entry if isinstance(entry, tuple) else (entry, f"{entry:g}", {})
        vtk = tempfile.mkdtemp(prefix="mpldd-vtk-")
        try:
            result, wall = run(fmu, 3.0, 0.01,
                               {**values, **extra, "numerics.particle_spacing": dr}, vtk)
            points, phase = last_points(vtk)
        except Exception as error:  # a run that stops is a result too
            rows.append(f"| {label} | – | – | – | – | – | – | – | stopped: {error} |")
            continue
        finally:
            shutil.rmtree(vtk, ignore_errors=True)
        reached = stopped_early(result, 3.0)
        if reached is not None:
            rows.append(f"| {label} | {int(result['solver.points'][-1])} | {int(result['solver.steps'][-1])} | "
                        f"{wall:.1f} | – | – | – | – | stopped at t = {reached:.3f} s: fmi2Discard, "
                        "the pressure solve diverged |")
            continue
        t, y, v, c = (result["time"], result["fluid2.centroid_y"], result["fluid2.velocity_y"],
                      result["fluid2.circularity"])
        y3, vmax, cmin = y[-1], v.max(), c.min()
        e_y3 = 100 * (y3 - ref["y3"]) / ref["y3"]
        e_v = 100 * (vmax - ref["vmax"]) / ref["vmax"]
        e_c = 100 * (cmin - ref["cmin"]) / ref["cmin"] if "cmin" in ref else float("nan")
        if series is not None:
            mask = t >= 0.1
            ry = np.interp(t[mask], series[:, 0], series[:, 3])
            rv = np.interp(t[mask], series[:, 0], series[:, 4])
            mean_y = 100 * np.mean(np.abs(y[mask] - ry) / ry)
            mean_v = 100 * np.mean(np.abs(v[mask] - rv) / np.abs(rv))
        else:
            mean_y = mean_v = float("nan")
        points_n = int(result["solver.points"][-1])
        steps = int(result["solver.steps"][-1])
        circularity = f"{cmin:.4f} ({e_c:+.1f} %)" if "cmin" in ref else f"{cmin:.4f}"
        rows.append(f"| {label} | {points_n} | {steps} | {wall:.1f} | {rate(result, wall):.2e} | "
                    f"{y3:.4f} ({e_y3:+.2f} %) | {vmax:.4f} ({e_v:+.2f} %) | {circularity} | "
                    f"{mean_y:.2f} % / {mean_v:.2f} % |")
        runs.append(HysingRun(dr, result, points, phase, wall, label))
    return rows, runs
