"""cases.md, "Stability under hard cases": each run completes with the
invariants checked here (fluid 2's area by its points' Voronoi cells and by
its contour, and what the case is about), or is stopped by the unit with the
reason logged."""
import shutil
import tempfile

from point_area import cell_area

from .measuring import area_change, largest_change
from .running import frames, reason, run_to_end, scene_box, stopped_early

# Snapshots of the points per hard case, for the area of their Voronoi cells.
HARD_FRAMES = 40


def droplet(result):
    """The static droplet's pressure jump against σ/R and its largest speed in
    the first and the second half of the run."""
    late = result["time"] >= result["time"][-1] / 2
    first = result["max_speed"][~late][1:].max()
    second = result["max_speed"][late].max()
    error = 100 * (result["fluid2.pressure_jump"][late].mean() * 0.25 - 1)
    return f"Δp {error:+.2f} %, max|u| {first:.2e} → {second:.2e} m/s (first → second half)"


def bubble(result):
    """The rising bubble's centroid at the end, largest rise velocity and smallest circularity."""
    return (f"y_c(3) {result['fluid2.centroid_y'][-1]:.4f}, v_max {result['fluid2.velocity_y'].max():.4f}, "
            f"c_min {result['fluid2.circularity'].min():.4f}")


def square(result):
    """The square droplet's range of widths."""
    return f"width {result['fluid2.width'].min():.4f}–{result['fluid2.width'].max():.4f} m"


def sessile(result):
    """The sessile droplet's angles, wetted length and kinetic energy at the end."""
    return (f"at the end: angles {result['fluid2.contact_angle_left'][-1]:.1f}° / "
            f"{result['fluid2.contact_angle_right'][-1]:.1f}°, wetted "
            f"{result['fluid2.wetted_length'][-1]:.4f} m, kinetic energy "
            f"{result['kinetic_energy'][-1]:.1e} J/m")


def blob(result):
    """The falling blob's drop of its centroid and its largest width."""
    return (f"centroid {result['fluid2.centroid_y'][0]:.3f} → {result['fluid2.centroid_y'].min():.3f} m, "
            f"width {result['fluid2.width'].max():.3f} m")


def hard_case(name, scene, stop, interval, values, check):
    """The table's row of one hard case: its outcome, wall time and the
    invariants (or the unit's reason for stopping it)."""
    vtk = tempfile.mkdtemp(prefix="mpldd-hard-")
    result, wall, why = run_to_end(scene, stop, interval, dict(values, **{
        "output.vtk_dir": vtk, "output.vtk_interval": stop / HARD_FRAMES}))
    if result is None or stopped_early(result, stop) is not None or isinstance(why, str):
        reached = "–" if result is None else f"{result['time'][-1]:.3f}"
        shutil.rmtree(vtk, ignore_errors=True)
        return f"| {name} | stopped (t = {reached} s) | {wall:.0f} | {reason(why).split(': ', 1)[-1]} |"
    box = scene_box(scene)
    cells = [cell_area(points, phase, box) for points, phase in frames(vtk)]
    shutil.rmtree(vtk, ignore_errors=True)
    return (f"| {name} | completed, {int(result['solver.steps'][-1])} steps | {wall:.0f} | "
            f"area within {largest_change(cells):.2f} % by the cells, "
            f"{area_change(result):.2f} % by the contour; {check(result)} |")


# (name, scene, stop [s], communication interval [s], start values, check).
HARD_CASES = [
    # 10⁴ steps at δr = 0.04 (Δt = 62.5 ms: the capillary limit, 71 ms, landing
    # on the 0.5 s communication points): t = 625 s.
    ("static droplet, ratio 1000, μ₂ = 100 (equal ν), 10⁴ steps", "static_droplet", 625.0, 0.5,
     {"numerics.particle_spacing": 0.04, "fluid2.density": 1000.0, "fluid2.viscosity": 100.0}, droplet),
    ("static droplet, ratio 1000, μ₂ = 0.1 (La 25 000), 10⁴ steps", "static_droplet", 625.0, 0.5,
     {"numerics.particle_spacing": 0.04, "fluid2.density": 1000.0}, droplet),
    ("static droplet, ratio 1000, μ₂ = 0.1, δr = 0.02 to t = 8", "static_droplet", 8.0, 0.5,
     {"numerics.particle_spacing": 0.02, "fluid2.density": 1000.0}, droplet),
    ("Hysing case 1 with σ × 10 (245), δr = 0.04", "rising_bubble", 3.0, 0.01,
     {"numerics.particle_spacing": 0.04, "sigma": 245.0}, bubble),
    ("Hysing case 1, one communication step of 1 s, δr = 0.04", "rising_bubble", 3.0, 1.0,
     {"numerics.particle_spacing": 0.04}, bubble),
    # The same at the spacing where case 1 meets its targets.
    ("Hysing case 1 with σ × 10 (245), δr = 0.02", "rising_bubble", 3.0, 0.01,
     {"numerics.particle_spacing": 0.02, "sigma": 245.0}, bubble),
    ("Hysing case 1, one communication step of 1 s, δr = 0.02", "rising_bubble", 3.0, 1.0,
     {"numerics.particle_spacing": 0.02}, bubble),
    ("square droplet, ten Lamb periods (13 s), δr = 0.0025", "square_droplet", 13.0, 0.05,
     {"numerics.particle_spacing": 0.0025}, square),
    # At δr 0.004 the 30° square (225 points) overshoots into a film two or
    # three spacings thick over the whole floor, which breaks up; its cells'
    # area then scatters by about 1 % from frame to frame (docs/method.md,
    # "The hard cases' areas"). The same at 0.003, where the film is resolved.
    *[(f"sessile square at {angle:g}°, the case's μ₂ = 0.01, 40 s, δr = {spacing:g}", "sessile_droplet",
       40.0, 0.5, {"numerics.particle_spacing": spacing, "contact_angle.advancing": angle,
                   "contact_angle.receding": angle}, sessile)
      for angle, spacing in ((30.0, 0.004), (30.0, 0.003), (180.0, 0.004))],
    ("sessile square at 60°, 8 points across (δr = 0.0075), μ₂ = 0.2, 20 s", "sessile_droplet",
     20.0, 0.5, {"numerics.particle_spacing": 0.0075, "fluid2.viscosity": 0.2,
                 "numerics.viscosity": "implicit"}, sessile),
    ("sessile square at 60°, one communication step of 1 s, δr = 0.004, μ₂ = 0.2, 20 s",
     "sessile_droplet", 20.0, 1.0, {"numerics.particle_spacing": 0.004, "fluid2.viscosity": 0.2,
                                    "numerics.viscosity": "implicit"}, sessile),
    # cases.md: a heavy blob falling onto a wall, no single heavy point thrown
    # into the light fluid farther than a spacing from the interface. Without
    # surface tension it splashes at the impact; the unit stops a run where
    # a point's support holds none of its own fluid (docs/fmu.md).
    ("heavy blob (ρ 800 in 1, μ₂ = 0.11, no surface tension) onto the floor, δr = 0.02",
     "falling_blob", 2.5, 0.05, {"numerics.particle_spacing": 0.02, "fluid2.density": 800.0,
                                 "fluid2.viscosity": 0.11}, blob),
]


def hard_cases():
    """cases.md, "Stability under hard cases": each completes with the
    invariants or is stopped by the unit with the reason logged. Returns the
    table's rows."""
    return [hard_case(*case) for case in HARD_CASES]
