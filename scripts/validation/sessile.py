"""cases.md, case 3, the sessile droplet: the square on the floor relaxes to
the circular cap of each static contact angle; its height, wetted length and
measured angles against the cap of equal area."""
import shutil
import tempfile

import numpy as np

from .measuring import cap
from .running import last_points, rate, reason, run_to_end, stopped_early

SESSILE_ANGLES = (30.0, 60.0, 90.0, 120.0, 150.0, 180.0)

# The sweep's run length per angle: the 30° square spreads slowly against the
# raised viscosity (at δr 0.003 still +2.8 % high at 20 s, +0.8 % at 40 s).
# (At 180° the droplet has dewetted completely by 8 s, NON_WETTING_MU2 below.)
SESSILE_STOP = {30.0: 40.0}
# The sweep's table also gives the range of the angles and of the wetted
# length over the last seconds of each run: a droplet at rest shows a range
# of 0–2°, one still moving its swing (an end-time reading is one phase of
# it).
SESSILE_WINDOW = 5.0


# The viscosities of the sweep at 180°, Pa·s (elsewhere μ₂ 0.2 and the case's
# μ₁ 1e-5). Nothing holds a droplet that does not wet to the floor: with the
# case's μ₁ the light fluid's stirring carries it off the floor or back onto
# it. With μ₂ 0.5 the droplet at δr 0.003 dewets completely and then
# wets a base of 8–10 mm again (171–173°): the drop's own stirring pushes its
# line out against a pull that vanishes towards 180° (docs/method.md).
NON_WETTING_MU2 = 2.0
NON_WETTING_MU1 = 0.01
NON_WETTING = {"fluid2.viscosity": NON_WETTING_MU2, "fluid1.viscosity": NON_WETTING_MU1}


def sessile_sweep(spacings, default_stop=20.0):
    """cases.md, case 3: the square (0.06² m², 0.06/δr points a side) relaxes
    to the cap of each angle; μ₂ raised to 0.2 Pa·s with implicit viscosity so
    that it comes to rest within `default_stop` (SESSILE_STOP for the slow angles; the
    equilibrium does not depend on μ₂). Returns the table's rows and, per
    angle at the last resolution, fluid 2's points at rest (positions,
    phases, the centroid's x)."""
    rows, shapes = [], {}
    for dr in spacings:
        for angle in SESSILE_ANGLES:
            stop = SESSILE_STOP.get(angle, default_stop)
            values = {"numerics.particle_spacing": dr, "fluid2.viscosity": 0.2,
                      "numerics.viscosity": "implicit",
                      "contact_angle.advancing": angle, "contact_angle.receding": angle,
                      **(NON_WETTING if angle == 180.0 else {})}
            vtk = tempfile.mkdtemp(prefix="mpldd-sessile-")
            result, wall, why = run_to_end("sessile_droplet", stop, 0.5, dict(values, **{
                "output.vtk_dir": vtk, "output.vtk_interval": stop}))
            label = f"| {dr:g} | {angle:g}° | {stop:g} |"
            if result is None or stopped_early(result, stop) is not None or isinstance(why, str):
                rows.append(f"{label} – | – | {wall:.1f} | – | – | – | – | – | – | {reason(why)} |")
                shutil.rmtree(vtk, ignore_errors=True)
                continue
            _, height, length = cap(angle)
            last = {name: result[name][-1] for name in result.dtype.names}
            h_error = 100 * (last["fluid2.height"] / height - 1)
            l_text = (f"{last['fluid2.wetted_length'] * 1000:.1f} mm" if length < 1e-9
                      else f"{100 * (last['fluid2.wetted_length'] / length - 1):+.2f} %")
            late = result["time"] >= stop - SESSILE_WINDOW - 1e-9
            angles = np.concatenate([result["fluid2.contact_angle_left"][late],
                                     result["fluid2.contact_angle_right"][late]])
            wetted = result["fluid2.wetted_length"][late] * 1000
            rows.append(f"{label} {int(last['solver.points'])} | {int(last['solver.steps'])} | {wall:.1f} | "
                        f"{rate(result, wall):.2e} | {h_error:+.2f} % | {l_text} | "
                        f"{last['fluid2.contact_angle_left']:.1f}° / {last['fluid2.contact_angle_right']:.1f}° | "
                        f"{angles.min():.1f}–{angles.max():.1f}° / {wetted.min():.1f}–{wetted.max():.1f} mm | "
                        f"{last['kinetic_energy']:.1e} | "
                        f"{f'μ₂ = {NON_WETTING_MU2:g}, μ₁ = {NON_WETTING_MU1:g} Pa·s' if angle == 180.0 else ''} |")
            if dr == spacings[-1]:
                shapes[angle] = (*last_points(vtk), last["fluid2.centroid_x"])
            shutil.rmtree(vtk, ignore_errors=True)
    return rows, shapes
