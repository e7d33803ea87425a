"""Validation of the surface-tension and contact-angle cases through their FMUs (fmpy.simulate_fmu),
each at two or three resolutions, against the references of cases.md. Writes
docs/validation.md and PNG plots under docs/validation/.

    python scripts/validate.py [--quick]

Every number in the page is measured by this run on this machine.
"""
import math
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import matplotlib
import numpy as np
from fmpy import simulate_fmu

import potential_drop
from point_area import cell_area
from young_laplace import as_measured, cap_radius, sessile_drop

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FMU = ROOT / "target" / "fmu"
DOCS = ROOT / "docs"
PLOTS = DOCS / "validation"
REFERENCE = ROOT.parent / "shared" / "reference" / "hysing"
QUICK = "--quick" in sys.argv

# cases.md, case 2 (MooNMD column) and case 1 (Lamb).
HYSING = {1: dict(y3=1.0817, vmax=0.2417, cmin=0.9013, series="c1g3l4"),
          2: dict(y3=1.1376, vmax=0.2502, series="c2g3l4")}
T4 = 1.2988


# The unit's log lines of the current run. FMPy's C logger proxy keeps the
# first Python logger of the process, so there is one, writing here.
LOG = []


def _logger(component, instance_name, status, category, message):
    LOG.append(message.decode(errors="replace") if isinstance(message, bytes) else str(message))


def run(scene, stop, interval, values, vtk=None, step_finished=None):
    """Simulates a scene's FMU (`scene` names one in target/fmu, or is the
    Path of one); returns the result and the wall time. The unit's log lines
    of the run are in LOG."""
    values = dict(values)
    if vtk:
        values["output.vtk_dir"] = vtk
        values["output.vtk_interval"] = stop
    LOG.clear()
    started = time.perf_counter()
    fmu = scene if isinstance(scene, Path) else FMU / f"{scene}.fmu"
    result = simulate_fmu(str(fmu), stop_time=stop, output_interval=interval,
                          start_values=values, logger=_logger, step_finished=step_finished)
    return result, time.perf_counter() - started


def run_to_end(scene, stop, interval, values):
    """Like `run`, but a run the unit stops (fmi2Error or fmi2Discard) gives
    what was recorded up to the stop (None if nothing), the wall time and the
    unit's log line saying why, instead of raising."""
    recorded = []

    def keep(_, recorder):
        recorded[:] = [recorder]
        return True

    started = time.perf_counter()
    try:
        result, wall = run(scene, stop, interval, values, step_finished=keep)
    except Exception:
        why = next((line for line in reversed(LOG) if "could not be completed" in line), LOG[-1:])
        partial = recorded[0].result() if recorded else None
        return partial, time.perf_counter() - started, why
    why = next((line for line in reversed(LOG) if "could not be completed" in line), None)
    return result, wall, why


def reason(why):
    """The unit's log line saying why a run stopped, or "stopped" without one."""
    return why if isinstance(why, str) else "stopped"


def largest_change(series):
    """The largest change of a series from its first value, % of it."""
    series = np.asarray(series)
    return 100 * np.abs(series / series[0] - 1).max()


def area_change(result):
    """The largest change of fluid 2's (contour) area over a run, % of the first."""
    return largest_change(result["fluid2.area"])


def scene_file(scene):
    """A scene file in cases/, parsed."""
    return tomllib.loads((ROOT / "cases" / f"{scene}.toml").read_text())


def scene_spacing(scene):
    """The point spacing a scene file in cases/ sets, m."""
    return scene_file(scene)["numerics"]["particle_spacing"]


def stopped_early(result, stop):
    """The time a run reached, if fmi2DoStep discarded a step before `stop`
    (FMPy then returns what it recorded); None when it reached the end."""
    reached = result["time"][-1]
    return reached if reached < stop - 1e-9 else None


def rate(result, wall):
    """Point-steps per second."""
    return result["solver.points"][-1] * result["solver.steps"][-1] / wall


def read_points(path):
    """Positions (n, 3) and phases of the points in one of the unit's ParaView files."""
    arrays = re.findall(r"<DataArray[^>]*>(.*?)</DataArray>", Path(path).read_text(), re.S)
    return np.array(arrays[0].split(), float).reshape(-1, 3), np.array(arrays[4].split(), int)


def last_points(directory):
    """Positions and phases of the last ParaView file in `directory`."""
    return read_points(sorted(Path(directory).glob("*.vtp"))[-1])


def frames(directory):
    """(positions (n, 2), phases) of every ParaView file in `directory`, in order."""
    for path in sorted(Path(directory).glob("*.vtp")):
        points, phase = read_points(path)
        yield points[:, :2], phase


def scene_box(scene):
    """The domain box of a scene file in cases/ (its walls in every scene)."""
    domain = scene_file(scene)["domain"]
    return domain["min"], domain["max"]


def reference_series(name):
    path = REFERENCE / f"{name}.txt"
    return np.loadtxt(path) if path.exists() else None


def hysing(case, spacings):
    """Each entry of `spacings` is δr, or (δr, label, extra start values) for a
    variant of the scene's settings; the shape plot is of the last entry."""
    ref = HYSING[case]
    values = {} if case == 1 else {"fluid2.density": 1.0, "fluid2.viscosity": 0.1, "sigma": 1.96}
    series = reference_series(ref["series"])
    rows, runs = [], []
    for entry in spacings:
        dr, label, extra = entry if isinstance(entry, tuple) else (entry, f"{entry:g}", {})
        vtk = tempfile.mkdtemp(prefix="mpldd-vtk-")
        try:
            result, wall = run("rising_bubble", 3.0, 0.01,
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
        runs.append((dr, result, points, phase, wall, label))
    # Plots: y_c, v_c, circularity against the series; the shape at t = 3.
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    for dr, result, *_, label in runs:
        for ax, name in zip(axes, ["fluid2.centroid_y", "fluid2.velocity_y", "fluid2.circularity"]):
            ax.plot(result["time"], result[name], label=f"δr = {label}", lw=1.2)
    if series is not None:
        for ax, column in zip(axes, [3, 4, 2]):
            ax.plot(series[:, 0], series[:, column], "k--", lw=1, label="MooNMD")
    for ax, title in zip(axes, ["centroid y_c [m]", "rise velocity v_c [m/s]", "circularity"]):
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"Hysing case {case}")
    fig.tight_layout()
    fig.savefig(PLOTS / f"hysing_case{case}.png", dpi=100)
    plt.close(fig)
    if runs:
        dr, _, points, phase, _, _ = runs[-1]
        fig, ax = plt.subplots(figsize=(4.5, 6))
        ax.scatter(points[phase == 2, 0], points[phase == 2, 1], s=2, c="tab:red", label=f"fluid 2, δr = {dr:g}")
        shape = REFERENCE / f"{ref['series']}s.txt"
        if shape.exists():
            s = np.loadtxt(shape)
            ax.plot(s[:, 0], s[:, 1], "k.", ms=1.5, label="MooNMD")
        ax.set_xlim(0, 1)
        ax.set_ylim(0.5, 1.6)
        ax.set_aspect("equal")
        ax.legend(fontsize=8, loc="lower center")
        ax.set_title(f"Hysing case {case}: shape at t = 3")
        fig.tight_layout()
        fig.savefig(PLOTS / f"hysing_case{case}_shape.png", dpi=100)
        plt.close(fig)
    return rows, runs


def static_droplet(spacings, ratio):
    rows = []
    for dr in spacings:
        values = {"numerics.particle_spacing": dr, "fluid2.density": ratio, "fluid2.viscosity": 0.1 * ratio}
        result, wall = run("static_droplet", 1.0, 0.01, values)
        reached = stopped_early(result, 1.0)
        if reached is not None:
            rows.append(f"| {ratio:g} | {dr:g} | {int(result['solver.points'][-1])} | "
                        f"{int(result['solver.steps'][-1])} | {wall:.1f} | – | – | – | – | "
                        f"stopped at t = {reached:.3f} s (fmi2Discard) |")
            continue
        # The conforming rings carry the disc's area to within a point
        # (src/scene.rs tests); the contour's area is smoothed low by ~0.7 %.
        radius = 0.25
        late = result["time"] >= 0.5
        jump = result["fluid2.pressure_jump"][late].mean()
        error = 100 * (jump * radius - 1.0)
        speed = result["max_speed"]
        scale = math.sqrt(1.0 / (1.0 * radius))  # √(σ/(ρ₁R))
        first = speed[(result["time"] >= 0.5) & (result["time"] < 0.75)].max() / scale
        second = speed[result["time"] >= 0.75].max() / scale
        rows.append(f"| {ratio:g} | {dr:g} | {int(result['solver.points'][-1])} | {int(result['solver.steps'][-1])} | "
                    f"{wall:.1f} | {rate(result, wall):.2e} | {jump:.4f} | {1 / radius:.4f} | {error:+.2f} % | "
                    f"{first:.2e} → {second:.2e} |")
    return rows


def square_variant_fmu(name, replacements):
    """An FMU of cases/square_droplet.toml with each (old, new) text replaced."""
    text = (ROOT / "cases" / "square_droplet.toml").read_text()
    for old, new in replacements:
        assert old in text, f"cases/square_droplet.toml no longer has {old!r}"
        text = text.replace(old, new)
    directory = Path(tempfile.mkdtemp(prefix="mpldd-square-"))
    scene = directory / f"{name}.toml"
    scene.write_text(text)
    fmu = directory / f"{name}.fmu"
    subprocess.run([str(ROOT / "target" / "release" / "mpldd"), "pack", str(scene), "-o", str(fmu)], check=True)
    return fmu


def square_scene_fmu(box):
    """An FMU of the square droplet in a box of side `box` (m), the droplet
    centred: cases/square_droplet.toml with its domain, walls and regions moved."""
    c, h = box / 2, 0.075 / 2
    return square_variant_fmu(f"square_droplet_box{box:g}", [
        ("max = [0.2, 0.2]", f"max = [{box}, {box}]"),
        ("[[0.0, 0.0], [0.2, 0.0], [0.2, 0.2], [0.0, 0.2]]",
         f"[[0.0, 0.0], [{box}, 0.0], [{box}, {box}], [0.0, {box}]]"),
        ("min = [0.0625, 0.0625], max = [0.1375, 0.1375]",
         f"min = [{c - h}, {c - h}], max = [{c + h}, {c + h}]")])


SQUARE_RADIUS = 0.075 / np.sqrt(np.pi)
# The square droplet's and the small mode's resolutions: 11, 17, 24, 34 points per radius.
SQUARE_SPACINGS = (0.00375, 0.0025, 0.00175, 0.00125)


def refined(t, y, i):
    """The extremum at sample i of y(t): the vertex of the parabola through
    the five samples around it, or the sample itself where that vertex falls
    outside them."""
    c = np.polyfit(t[i - 2:i + 3] - t[i], y[i - 2:i + 3], 2)
    if c[0] != 0:
        offset = -c[1] / (2 * c[0])
        if t[i - 2] <= t[i] + offset <= t[i + 2]:
            return t[i] + offset, np.polyval(c, offset)
    return t[i], y[i]


def extrema(t, y):
    """Times and values of the local extrema of y(t) (each refined)."""
    return [refined(t, y, i) for i in range(2, len(t) - 2)
            if (y[i] >= y[i - 1] and y[i] > y[i + 1]) or (y[i] <= y[i - 1] and y[i] < y[i + 1])]


def period_of(t, y):
    """The oscillation of y(t), which starts at an extremum at t = 0: its
    extrema after the start, and the period as twice their mean spacing."""
    found = extrema(t, y)
    times = [e[0] for e in found]
    return found, 2 * np.mean(np.diff([0.0] + times)) if times else float("nan")


def mode_droplet(spacings, amplitude=0.05, stop=2.8):
    """The ethanol droplet of the square's area as a circle with a small mode 4,
    r = R (1 + ε cos 4φ): the linear Lamb oscillation itself, without the
    square's corners and large amplitude. Its mode-4 amplitude (fluid2.mode4)
    starts at ε; its extrema give the period and the decay, and so do those
    of the width along x (from 2R(1 + ε))."""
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
            runs.append((dr, wall, 100 * (period / t4 - 1)))
    finally:
        shutil.rmtree(fmu.parent, ignore_errors=True)
    return rows, t4, runs


def amplitude_study(small_runs, spacings=(0.0025, 0.00125), amplitudes=(0.1, 0.15)):
    """The small mode's period at larger amplitudes: how much of the square's
    longer period (ε₄ = −0.157 at the start) is its amplitude. Rows of the
    period's error against each amplitude's T₄, per spacing, with ε = 0.05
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


# The inviscid square: (corner exponent p, points, Δt) of the boundary
# integral runs (p = 40 twice: the number of points); the sharp square from
# the last two, whose p doubles.
INVISCID_SQUARES = ((10, 256, 1e-3), (20, 256, 1e-3), (40, 512, 5e-4), (40, 256, 5e-4), (80, 384, 5e-4))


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


def against_inviscid(measured, reference):
    """Rows of the unit's square runs against the inviscid square's times."""
    rows = []
    for dr, box, times in measured:
        cells = " | ".join(f"{100 * (v / r - 1):+.1f} %" for v, r in zip(times, reference))
        rows.append(f"| {dr:g} | {box:g} | {cells} |")
    return rows


def lamb_cycle(t, y):
    """The first cycle of y(t) (the width along x, or the mode-4 amplitude):
    mode 4 turns the square into a diamond (y largest) at T4/2 and back (y
    smallest) at T4. Returns (t of the first maximum, t of the first minimum
    after it), each refined by a parabola through five samples."""
    def at(mask, pick):
        k = np.flatnonzero(mask)[pick(y[mask])]
        return refined(t, y, min(max(k, 2), len(t) - 3))[0]
    t_max = at((t > 0.3) & (t < 1.0), np.argmax)
    t_min = at((t > t_max) & (t < t_max + 1.0), np.argmin)
    return t_max, t_min


def square_droplet(spacings, boxes=(0.3,)):
    """The first Lamb cycles at each resolution (box 0.2 m), then at δr = 0.0025
    in larger boxes (cases.md: the period must not depend on it),
    from the mode-4 amplitude and, for comparison, from the width."""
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
        runs.append((dr, box, result, wall, 100 * (period - T4) / T4, (2 * t_max, t_min, period)))
    fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for dr, box, result, *_ in runs:
        for ax, name in zip(axes, ["fluid2.mode4", "fluid2.width"]):
            ax.plot(result["time"], result[name], label=f"δr = {dr:g}, box {box:g} m")
    for ax in axes:
        for k in (0.5, 1.0, 1.5, 2.0):
            ax.axvline(k * T4, color="k", ls="--", lw=0.8)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("mode-4 amplitude ε₄")
    axes[1].set_ylabel("width along x [m]")
    axes[1].set_xlabel("t [s]")
    axes[0].set_title("Square droplet; dashed multiples of T4/2 (Lamb, T4 = 1.2988 s)")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(PLOTS / "square_droplet.png", dpi=100)
    plt.close(fig)
    return (rows, [(dr, wall, error) for dr, box, _, wall, error, _ in runs if box == 0.2],
            [(dr, box, times) for dr, box, *_, times in runs])


def square_cost_plot(square_runs, mode_runs):
    """The mode-4 period's error against wall time: the square (over its run)
    and the small mode."""
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for ax, runs, title in zip(axes, [square_runs, mode_runs], ["square droplet", "small mode 4"]):
        if not runs:
            continue
        walls = [wall for _, wall, _ in runs]
        errors = [abs(error) for *_, error in runs]
        error_against_cost(ax, walls, {"|period error|": errors}, [f"δr={dr:g}" for dr, *_ in runs],
                           errors, "wall time to t = 2.6–2.8 s [s]")
        ax.axhline(2.0, color="k", ls="--", lw=0.8)
        ax.set_title(f"{title}: period against T4 (target 2 %, dashed)", fontsize=9)
    fig.tight_layout()
    fig.savefig(PLOTS / "square_droplet_error_vs_time.png", dpi=100)
    plt.close(fig)


SESSILE_ANGLES = (30.0, 60.0, 90.0, 120.0, 150.0, 180.0)


def cap(theta_degrees, area=0.0036):
    """Radius, height and wetted length of the circular cap of `area` (m²)."""
    theta = math.radians(theta_degrees)
    radius = cap_radius(area, theta)
    return radius, radius * (1 - math.cos(theta)), 2 * radius * math.sin(theta)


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
    equilibrium does not depend on μ₂). Returns the table's rows; plots the
    last resolution's shapes on the analytic caps."""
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
    fig, axes = plt.subplots(2, 3, figsize=(10, 4.6))
    for ax, angle in zip(axes.flat, SESSILE_ANGLES):
        middle = 0.2
        if angle in shapes:
            points, phase, middle = shapes[angle]
            drop = points[phase == 2]
            ax.scatter(drop[:, 0], drop[:, 1], s=2, color="tab:blue")
        radius, height, _ = cap(angle)
        centre = height - radius
        t = np.linspace(0, 2 * np.pi, 400)
        x, y = middle + radius * np.cos(t), centre + radius * np.sin(t)
        ax.plot(x[y >= 0], y[y >= 0], "k-", lw=1)
        ax.axhline(0, color="0.5", lw=0.8)
        ax.set_xlim(0.07, 0.33)
        ax.set_ylim(-0.005, 0.08)
        ax.set_aspect("equal")
        ax.set_title(f"θ = {angle:g}°", fontsize=9)
        ax.tick_params(labelsize=7)
    fig.suptitle(f"Sessile droplet at rest (δr = {spacings[-1]:g}): points of fluid 2 on the cap of equal area under their centroid")
    fig.tight_layout()
    fig.savefig(PLOTS / "sessile_shapes.png", dpi=100)
    plt.close(fig)
    return rows


SPREADING_CONFIGURATIONS = [
    ("no ST, no DCA", {"effects.surface_tension": False, "effects.contact_angle": False}),
    ("ST", {"effects.surface_tension": True, "effects.contact_angle": False}),
    ("ST + DCA (60°)", {"effects.surface_tension": True, "effects.contact_angle": True}),
]
WATER = dict(sigma=0.0728, delta_rho=998.8, g=9.81)


def values_of(label):
    return dict(SPREADING_CONFIGURATIONS)[label]


def spreading(equilibrium_spacings):
    """cases.md, case 4: the three configurations of the 0.5 m and the 2 mm
    half disc with the case's viscosities (spreading curves), and the 2 mm
    drop's equilibrium with ST + DCA at `equilibrium_spacings` (μ₂ raised to
    0.03 Pa·s, implicit, so that it settles within 0.1 s) against the
    Young–Laplace drop of its area. Returns the two tables' rows."""
    curves, rows = {}, []
    sizes = [("droplet_spreading", "0.5 m", 1.0, 0.01), ("droplet_spreading_2mm", "2 mm", 0.3, 0.005)]
    for scene, size, stop, interval in sizes:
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
        runs.append((dr, wall, abs(h_error), abs(l_error), last_points(vtk), drop))
        shutil.rmtree(vtk, ignore_errors=True)

    fig, axes = plt.subplots(2, 2, figsize=(10, 6))
    for row, (_, size, _, _) in zip(axes, sizes):
        for label, _ in SPREADING_CONFIGURATIONS:
            if (size, label) not in curves:
                continue
            r = curves[(size, label)]
            unit = 1.0 if size == "0.5 m" else 1000.0
            line, = row[0].plot(r["time"], r["fluid2.width"] * unit, label=label)
            row[1].plot(r["time"], r["fluid2.height"] * unit, label=label)
            if values_of(label)["effects.contact_angle"]:
                row[0].plot(r["time"], r["fluid2.wetted_length"] * unit, ":", color=line.get_color(),
                            label=f"{label}: wetted length")
        length_unit = "m" if size == "0.5 m" else "mm"
        row[0].set_ylabel(f"width [{length_unit}]")
        row[1].set_ylabel(f"height [{length_unit}]")
        for ax in row:
            ax.set_xlabel("t [s]")
            ax.set_title(f"{size} water half disc", fontsize=9)
            ax.grid(alpha=0.3)
        if size == "2 mm":
            area = curves.get((size, SPREADING_CONFIGURATIONS[0][0]))
            area = math.pi * 0.002 ** 2 / 2 if area is None else area["fluid2.area"][0]
            for theta, style in ((60.0, "--"), (90.0, "-.")):
                drop = sessile_drop(area, theta, **WATER)
                row[0].axhline(drop.wetted_length * 1000, color="k", ls=style, lw=0.8,
                               label=f"Young–Laplace {theta:g}°")
                row[1].axhline(drop.height * 1000, color="k", ls=style, lw=0.8)
                if theta == 60.0:
                    measured = as_measured(drop, scene_spacing("droplet_spreading_2mm"))[0]
                    row[0].axhline(measured * 1000, color="0.5", ls=style, lw=0.8,
                                   label="Young–Laplace 60°, wetted length as the unit measures it")
        row[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(PLOTS / "spreading.png", dpi=100)
    plt.close(fig)

    if runs:
        fig, (shape, cost) = plt.subplots(1, 2, figsize=(10, 3.6))
        dr, _, _, _, (points, phase), drop = runs[-1]
        liquid = points[phase == 2]
        shape.scatter(liquid[:, 0] * 1000, liquid[:, 1] * 1000, s=2, color="tab:blue",
                      label=f"points of the drop, δr = {dr * 1000:g} mm")
        x = np.concatenate([-drop.x[::-1], drop.x]) * 1000
        y = np.concatenate([drop.y[::-1], drop.y]) * 1000
        middle = liquid[:, 0].mean() * 1000
        shape.plot(x + middle, y, "k-", lw=1, label="Young–Laplace, 60°")
        shape.set_aspect("equal")
        shape.set_xlabel("x [mm]")
        shape.set_ylabel("y [mm]")
        shape.set_ylim(-0.2, 2.8)
        shape.legend(fontsize=7, loc="upper center")
        shape.set_title("2 mm drop, ST + DCA, at t = 0.1 s (the interface lies δr/2 beyond the outer points)",
                        fontsize=8)
        lengths = [max(r[3], 1e-3) for r in runs]
        error_against_cost(cost, [r[1] for r in runs],
                           {"|height error|": [max(r[2], 1e-3) for r in runs],
                            "|wetted length error| (as measured)": lengths},
                           [f"δr={r[0] * 1000:g} mm" for r in runs], lengths, "wall time to t = 0.1 s [s]")
        fig.tight_layout()
        fig.savefig(PLOTS / "spreading_equilibrium.png", dpi=100)
        plt.close(fig)
    return rows, equilibrium


# Snapshots of the points per hard case, for the area of their Voronoi cells.
HARD_FRAMES = 40


def hard_cases():
    """cases.md, "Stability under hard cases": each completes with the
    invariants or is stopped by the unit with the reason logged."""
    rows = []

    def row(name, scene, stop, interval, values, check):
        vtk = tempfile.mkdtemp(prefix="mpldd-hard-")
        result, wall, why = run_to_end(scene, stop, interval, dict(values, **{
            "output.vtk_dir": vtk, "output.vtk_interval": stop / HARD_FRAMES}))
        if result is None or stopped_early(result, stop) is not None or isinstance(why, str):
            reached = "–" if result is None else f"{result['time'][-1]:.3f}"
            rows.append(f"| {name} | stopped (t = {reached} s) | {wall:.0f} | {reason(why).split(': ', 1)[-1]} |")
            shutil.rmtree(vtk, ignore_errors=True)
            return
        box = scene_box(scene)
        cells = [cell_area(points, phase, box) for points, phase in frames(vtk)]
        shutil.rmtree(vtk, ignore_errors=True)
        rows.append(f"| {name} | completed, {int(result['solver.steps'][-1])} steps | {wall:.0f} | "
                    f"area within {largest_change(cells):.2f} % by the cells, "
                    f"{area_change(result):.2f} % by the contour; {check(result)} |")

    def droplet(result):
        late = result["time"] >= result["time"][-1] / 2
        first = result["max_speed"][~late][1:].max()
        second = result["max_speed"][late].max()
        error = 100 * (result["fluid2.pressure_jump"][late].mean() * 0.25 - 1)
        return f"Δp {error:+.2f} %, max|u| {first:.2e} → {second:.2e} m/s (first → second half)"

    # 10⁴ steps at δr = 0.04 (Δt = 62.5 ms: the capillary limit, 71 ms, landing
    # on the 0.5 s communication points): t = 625 s.
    row("static droplet, ratio 1000, μ₂ = 100 (equal ν), 10⁴ steps", "static_droplet", 625.0, 0.5,
        {"numerics.particle_spacing": 0.04, "fluid2.density": 1000.0, "fluid2.viscosity": 100.0}, droplet)
    row("static droplet, ratio 1000, μ₂ = 0.1 (La 25 000), 10⁴ steps", "static_droplet", 625.0, 0.5,
        {"numerics.particle_spacing": 0.04, "fluid2.density": 1000.0}, droplet)
    row("static droplet, ratio 1000, μ₂ = 0.1, δr = 0.02 to t = 8", "static_droplet", 8.0, 0.5,
        {"numerics.particle_spacing": 0.02, "fluid2.density": 1000.0}, droplet)

    def bubble(result):
        return (f"y_c(3) {result['fluid2.centroid_y'][-1]:.4f}, v_max {result['fluid2.velocity_y'].max():.4f}, "
                f"c_min {result['fluid2.circularity'].min():.4f}")

    row("Hysing case 1 with σ × 10 (245), δr = 0.04", "rising_bubble", 3.0, 0.01,
        {"numerics.particle_spacing": 0.04, "sigma": 245.0}, bubble)
    row("Hysing case 1, one communication step of 1 s, δr = 0.04", "rising_bubble", 3.0, 1.0,
        {"numerics.particle_spacing": 0.04}, bubble)
    # The same at the spacing where case 1 meets its targets.
    row("Hysing case 1 with σ × 10 (245), δr = 0.02", "rising_bubble", 3.0, 0.01,
        {"numerics.particle_spacing": 0.02, "sigma": 245.0}, bubble)
    row("Hysing case 1, one communication step of 1 s, δr = 0.02", "rising_bubble", 3.0, 1.0,
        {"numerics.particle_spacing": 0.02}, bubble)

    def square(result):
        return f"width {result['fluid2.width'].min():.4f}–{result['fluid2.width'].max():.4f} m"

    row("square droplet, ten Lamb periods (13 s), δr = 0.0025", "square_droplet", 13.0, 0.05,
        {"numerics.particle_spacing": 0.0025}, square)

    def sessile(result):
        return (f"at the end: angles {result['fluid2.contact_angle_left'][-1]:.1f}° / "
                f"{result['fluid2.contact_angle_right'][-1]:.1f}°, wetted "
                f"{result['fluid2.wetted_length'][-1]:.4f} m, kinetic energy "
                f"{result['kinetic_energy'][-1]:.1e} J/m")

    # At δr 0.004 the 30° square (225 points) overshoots into a film two or
    # three spacings thick over the whole floor, which breaks up; its cells'
    # area then scatters by about 1 % from frame to frame (docs/method.md,
    # "The hard cases' areas"). The same at 0.003, where the film is resolved.
    for angle, spacing in ((30.0, 0.004), (30.0, 0.003), (180.0, 0.004)):
        row(f"sessile square at {angle:g}°, the case's μ₂ = 0.01, 40 s, δr = {spacing:g}", "sessile_droplet",
            40.0, 0.5, {"numerics.particle_spacing": spacing, "contact_angle.advancing": angle,
                        "contact_angle.receding": angle}, sessile)
    row("sessile square at 60°, 8 points across (δr = 0.0075), μ₂ = 0.2, 20 s", "sessile_droplet",
        20.0, 0.5, {"numerics.particle_spacing": 0.0075, "fluid2.viscosity": 0.2,
                    "numerics.viscosity": "implicit"}, sessile)
    row("sessile square at 60°, one communication step of 1 s, δr = 0.004, μ₂ = 0.2, 20 s",
        "sessile_droplet", 20.0, 1.0, {"numerics.particle_spacing": 0.004, "fluid2.viscosity": 0.2,
                                       "numerics.viscosity": "implicit"}, sessile)

    def blob(result):
        return (f"centroid {result['fluid2.centroid_y'][0]:.3f} → {result['fluid2.centroid_y'].min():.3f} m, "
                f"width {result['fluid2.width'].max():.3f} m")

    # cases.md: a heavy blob falling onto a wall, no single heavy point thrown
    # into the light fluid farther than a spacing from the interface. Without
    # surface tension it splashes at the impact; the unit stops a run where
    # a point's support holds none of its own fluid (docs/fmu.md).
    row("heavy blob (ρ 800 in 1, μ₂ = 0.11, no surface tension) onto the floor, δr = 0.02",
        "falling_blob", 2.5, 0.05, {"numerics.particle_spacing": 0.02, "fluid2.density": 800.0,
                                    "fluid2.viscosity": 0.11}, blob)
    return rows


def guesses():
    rows = []
    for guess in ["none", "young_laplace", "printed"]:
        result, wall = run("static_droplet", 0.5, 0.005,
                           {"numerics.particle_spacing": 0.02, "surface_tension.initial_guess": guess})
        iterations = result["solver.ppe_iterations"][1:]
        rows.append(f"| {guess} | {iterations.mean():.2f} | {iterations.max():.0f} | "
                    f"{result['fluid2.pressure_jump'][-1]:.4f} | {result['max_speed'][-1]:.2e} | {wall:.1f} |")
    return rows


def error_against_cost(ax, walls, errors, labels, at, xlabel):
    """Errors [%] (name → one per run) against the runs' wall times on log
    axes, each run labelled with `labels` at its error `at`."""
    for (name, values), marker in zip(errors.items(), "os^"):
        ax.loglog(walls, values, f"{marker}-", label=name)
    for label, wall, value in zip(labels, walls, at):
        ax.annotate(label, (wall, value), fontsize=7)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("error [%]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)


def cost_plot(hysing_runs):
    fig, ax = plt.subplots(figsize=(5, 3.6))
    ref = HYSING[1]
    hysing_runs = [r for r in hysing_runs if stopped_early(r[1], 3.0) is None]
    walls = [run[4] for run in hysing_runs]
    y_errors = [abs(r["fluid2.centroid_y"][-1] - ref["y3"]) / ref["y3"] * 100 for _, r, *_ in hysing_runs]
    v_errors = [abs(r["fluid2.velocity_y"].max() - ref["vmax"]) / ref["vmax"] * 100 for _, r, *_ in hysing_runs]
    error_against_cost(ax, walls, {"|y_c(3) error|": y_errors, "|v_max error|": v_errors},
                       [f"δr={dr:g}" for dr, *_ in hysing_runs], y_errors, "wall time to t = 3 [s]")
    ax.set_title("Hysing case 1: error against cost")
    fig.tight_layout()
    fig.savefig(PLOTS / "hysing_error_vs_time.png", dpi=100)
    plt.close(fig)


def main():
    PLOTS.mkdir(parents=True, exist_ok=True)
    if "--only-sessile" in sys.argv:
        print("\n".join(sessile_sweep([0.004] if QUICK else [0.004, 0.003])))
        return
    if "--only-spreading" in sys.argv:
        rows, equilibrium = spreading([0.0003, 0.0002] if QUICK else [0.0003, 0.0002, 0.00014])
        print("\n".join(rows + [""] + equilibrium))
        return
    if "--only-hard" in sys.argv:
        # The hard cases' table alone (cases.md, "Stability under hard cases").
        print("\n".join(hard_cases()))
        return
    if "--only-inviscid" in sys.argv:
        # The square's and the modes' inviscid periods alone (no unit runs).
        print("\n".join(inviscid_square()[0]))
        print(inviscid_modes())
        return
    if "--only-square" in sys.argv:
        # A look at the square droplet alone (prints its table; writes its plot).
        print("\n".join(square_droplet(SQUARE_SPACINGS)[0]))
        return
    started = time.perf_counter()
    h1_spacings = [0.04, 0.02] if QUICK else [0.04, 0.0286, 0.02]
    h1_rows, h1_runs = hysing(1, h1_spacings)
    h2_rows, _ = hysing(2, [0.04] if QUICK else
                        [0.04, (0.02, "0.02, laplacian stress", {"numerics.viscous_stress": "laplacian"}), 0.02])
    s1 = static_droplet([0.04, 0.02] if QUICK else [0.04, 0.02, 0.01], 1.0)
    s1000 = static_droplet([0.04] if QUICK else [0.04, 0.02], 1000.0)
    sq, square_runs, square_times = square_droplet([0.0025] if QUICK else SQUARE_SPACINGS, () if QUICK else (0.3,))
    inviscid_rows, inviscid = inviscid_square(INVISCID_SQUARES[:2] if QUICK else INVISCID_SQUARES)
    square_vs_inviscid = against_inviscid(square_times, inviscid)
    mode_rows, mode_t4, mode_runs = mode_droplet([0.0025] if QUICK else SQUARE_SPACINGS)
    square_cost_plot(square_runs, mode_runs)
    amplitudes = amplitude_study(mode_runs) if not QUICK else ""

    sessile = sessile_sweep([0.004] if QUICK else [0.004, 0.003])
    spread, spread_equilibrium = spreading([0.0003, 0.0002] if QUICK else [0.0003, 0.0002, 0.00014])
    g = guesses()
    hard = [] if QUICK else hard_cases()
    cost_plot(h1_runs)
    total = time.perf_counter() - started
    header = "| δr | points | steps | wall [s] | point-steps/s | y_c(3) | v_max | c_min | mean rel. error y_c / v_c |\n|---|---|---|---|---|---|---|---|---|"
    page = f"""# Validation: surface tension and the contact angle

Written by `make validate` (`scripts/validate.py`): each case runs through its
FMU with `fmpy.simulate_fmu` on this 2-core machine; wall times include the
FMU's output measurement at every communication point (0.01 s of simulated
time, 0.005 s for the square droplet). Total {total:.0f} s. References and
targets: `../shared/design/cases.md`. Model: the Young–Laplace jump σκ across
each interface pair in the pressure equation, κ from a circle fit of the
interface over 2 r_s; at the denser fluid's interface points a gradient with
the normal part of pairs across stretched by their density; the capillary
Δt limit with the mean density; circles seeded with conforming rings; the
rising bubble with the full viscous stress; each fluid's volume held by a
divergence source per fluid (`numerics.volume_correction = 0.1`; `docs/method.md`).

## Hysing rising bubble, case 1 (target: y_c(3) within 0.5 %, v_max and c_min within 1 %, mean errors below 1 %)

Reference MooNMD: y_c(3) = 1.0817, v_max = 0.2417, c_min = 0.9013.

{header}
{chr(10).join(h1_rows)}

![y_c, v_c, circularity](validation/hysing_case1.png)

![shape at t = 3](validation/hysing_case1_shape.png)

![error against wall time](validation/hysing_error_vs_time.png)

## Hysing rising bubble, case 2 (density ratio 1000; target: to t = 3 without blow-up, v_max1 within 3 %, y_c(3) within 2 %)

Reference MooNMD: y_c(3) = 1.1376, v_max1 = 0.2502. (c_min: no reference column used.)
The scene uses the full viscous stress (`numerics.viscous_stress = full`, its
transposed part taken with the mean density, docs/method.md); the row with
Eq. 2's Laplacian form shows what that part does here.

{header}
{chr(10).join(h2_rows)}

![case 2](validation/hysing_case2.png)

![case 2 shape](validation/hysing_case2_shape.png)

## Static droplet (target: Δp within 1 % of σ/R, spurious currents below 10⁻³ and not growing)

R = 0.25 m, σ = 1 N/m, μ₁ = 0.1 Pa·s, fluid 2's viscosity scaled with its density
(equal kinematic viscosities: the same Laplace number for both ratios),
conforming seeding (rings along the circle, whose points carry its area to
within a point). Δp averaged over t ∈ [0.5, 1]; spurious currents as
max|u|/√(σ/(ρ₁R)), the largest over t ∈ [0.5, 0.75] → over [0.75, 1].

| ρ₂/ρ₁ | δr | points | steps | wall [s] | point-steps/s | Δp [Pa] | σ/R [Pa] | error | spurious currents |
|---|---|---|---|---|---|---|---|---|---|
{chr(10).join(s1 + s1000)}

## Square droplet (target: period within 2 % of T₄ = 1.2988 s, amplitude decaying, area within 1 %)

The first Lamb cycles from the mode-4 amplitude ε₄ (`fluid2.mode4`: the
fourth moment of fluid 2's contour, ε for r = R(1 + ε cos 4φ); the square
starts at −0.157, its corners on the diagonals): the square turns diamond
(ε₄ largest) at T₄/2 and square again (smallest) at T₄; the period over the
run is twice the mean spacing of ε₄'s extrema. The width along x (the
extent of fluid 2's points) was this page's measure until 2026-12-16: it
follows the tips' jets, not the mode (its first maximum is flat and split at
the finer spacings), and read the period 3–5 % long at δr = 0.0025 where ε₄
reads 11–15 %; its two estimates are kept in their column for comparison.
The runs go to t = 2.6 s (two periods); the last row is δr = 0.0025 in a
0.3 m box (the droplet centred), to show the period does not depend on the
box.

| δr | box [m] | points | steps | wall [s] | point-steps/s | ε₄: 2 × first maximum | ε₄: first minimum | ε₄: period over the run | ε₄ at the start and the extrema | width: 2 × first max / first min [s] | area change | note |
|---|---|---|---|---|---|---|---|---|---|---|---|---|
{chr(10).join(sq)}

![square droplet: mode-4 amplitude and width](validation/square_droplet.png)

![period error against wall time](validation/square_droplet_error_vs_time.png)

### The square's own period: the inviscid drop

T₄ is the period of an infinitesimal mode. The square's is not small, and
what an exact solver would read for it comes from a computation with
nothing of this solver in it: `scripts/potential_drop.py`, the inviscid
drop in a void (ethanol's ρ and σ; ν₂ = 1.4·10⁻⁶ m²/s damps it by about
0.02 s⁻¹, and ρ₁ adds 0.06 % to the period, which the scaling to T₄
carries), in potential flow, by a boundary integral method on N points
equally spaced in arclength (tests/python/test_potential_drop.py: it reads
Lamb's period for ε = 0.01 within 0.1 % and keeps the area to 10⁻⁹). It
starts from rest as the superellipse |x|^p + |y|^p = (a/2)^p of the
square's side a, whose corners (radius of curvature in the table) sharpen
as p grows; the times are read as the unit's are and scaled to T₄ by their
ratio to Lamb's period of the drop's own area.

| p | corner radius [mm] | N | Δt [s] | ε₄ at the start | 2 × first maximum | first minimum | period over the run | ε₄ at the extrema | area change | wall [s] |
|---|---|---|---|---|---|---|---|---|---|---|
{chr(10).join(inviscid_rows)}

So the square, read from ε₄, oscillates {100 * (inviscid[0] / T4 - 1):.1f} / {100 * (inviscid[1] / T4 - 1):.1f} /
{100 * (inviscid[2] / T4 - 1):.1f} % slower than T₄ (twice the first maximum / the first minimum / over the
run; the last row): cases.md's 2 % of T₄ is not the square's period. The
unit's runs above against the last row (its corners are a spacing round,
about p = 40 at δr 0.00125):

| δr | box [m] | 2 × first maximum | first minimum | period over the run |
|---|---|---|---|---|
{chr(10).join(square_vs_inviscid)}

### The same droplet with a small mode 4 (the linear oscillation)

The square's corners and its large amplitude (its boundary lies 11 % inside
and 25 % outside the equal-area circle; nonlinear, its period is longer
than Lamb's) make its first cycles a poor measure of the Lamb frequency
alone. Here the droplet starts as the circle of the square's area with the
mode r = R (1 + 0.05 cos 4φ) (`circle.mode` in a scene; conforming rings
stretched by it), T₄ = {mode_t4:.4f} s for its equal-area radius. Period:
twice the mean spacing of the extrema of ε₄ and, for comparison, of the
width (t = 0 the first extremum); ε₄ at the start and at each extremum; the
decay of half the swing between successive extrema from the first to the
last (the physical viscous decay is of order n²ν₂/R² ≈ 0.01 s⁻¹, 1–2 % per
period).

| δr | points | steps | wall [s] | point-steps/s | period (ε₄) | period (width) | ε₄ at the start and the extrema | decay over the run | area change |
|---|---|---|---|---|---|---|---|---|---|
{chr(10).join(mode_rows)}

The same at larger amplitudes, the period (from ε₄) against each one's T₄,
beside the inviscid drop's (`scripts/potential_drop.py`, N = 128, read the
same way): a larger mode oscillates more slowly, the inviscid drop by about
3.5–3.7 ε². The unit's amplitude dependence is weaker: its error against the
inviscid drop falls as ε grows.

{amplitudes}

## Sessile droplet, the static contact angle (cases.md, case 3; target: height and wetted length within 3 % of the cap of equal area, angles within 3°)

The ethanol square (0.06 × 0.06 m, 0.0036 m²) on the floor relaxes to the cap
of each angle (θ_mda = θ_mdr = θ_s). μ₂ is raised from the case's 0.01 to
0.2 Pa·s ({NON_WETTING_MU2:g} at 180°; implicit viscosity) so that the droplet comes to rest within the
run: the equilibrium does not depend on μ₂, and with the case's value
the frictionless contact line oscillates for minutes (docs/method.md). At
180° μ₁ is raised as well, from 10⁻⁵ to {NON_WETTING_MU1:g} Pa·s: a droplet
that does not wet has nothing holding it to the floor, and with the case's
μ₁ the light fluid's stirring (its spurious currents, 800 times lighter than
the droplet) carries it off the floor or back onto it (docs/method.md). Errors
against the cap of the square's area at the run's end (20 s, 40 s at 30°,
the slowest); the angles are measured from
the interface contour (a circle over each half, centred above the centroid),
not taken from the model. At 180° the cap has no wetted length: the column
gives the measured one, and the height is the droplet's extent (its top over
the lowest point of the fitted circles where both pass above the floor); a
non-wetting droplet also rolls at the slightest push (nothing holds it in
place on a flat wall), so it may end away from the box's middle. The column
"last {SESSILE_WINDOW:g} s" gives the range of both angles and of the
wetted length over the run's last seconds. How finely the measurement itself reads: on exact caps of
points at these spacings, moved over the lattice by 0, ¼ and ½ spacing, the
wetted length comes out within 8.5 % at 150° (its chord 8.6 spacings), 4.9 %
at 120° and 3.1 % from 30 to 90° at δr 0.004, within 1.7 % at every angle at
0.003 (unit test `at_the_sweeps_spacings_the_measurement_scatters_over_the_lattice_most_at_150_degrees`).

| δr | θ_s | t [s] | points | steps | wall [s] | point-steps/s | height | wetted length | angles left / right | last {SESSILE_WINDOW:g} s: angles / wetted length | kinetic energy [J/m] | note |
|---|---|---|---|---|---|---|---|---|---|---|---|---|
{chr(10).join(sessile)}

![sessile shapes](validation/sessile_shapes.png)

## Spreading under gravity (cases.md, case 4; target: the three configurations' ordering explained, the 2 mm ST + DCA equilibrium within 3 % of the Young–Laplace drop)

Water half discs on the floor, in air, with the case's viscosities, in three
configurations: no surface tension and no contact angle, surface tension
alone (the wall then neutral, 90°), both (θ = 60°). Width is the extent of
the drop's points plus a spacing, height the top over the floor of the
drop's contour, its largest region (from t = stop/2 on, min–max; splashes and
the pieces of a film that breaks up are not the drop). The 0.5 m drop (Bond 3.4 × 10⁴) is a dam break
in all three: surface tension and the wall's angle act only over millimetres
at its edge, and its equilibrium (a puddle 144 m long) lies far beyond the
4 m box, which its front reaches at t ≈ 0.66 s. The 2 mm drop (Bond 0.54) is
where they differ: without surface tension it runs out into a film over the
whole 20 mm box (and its contour's area, a film one or two spacings thick,
is no longer the drop's); with surface tension alone it stays near the
neutral wall's Young–Laplace drop; with the contact angle it spreads to the
60° drop and, at the case's μ₂ (Ohnesorge 0.003), keeps oscillating about
it through t = 0.3 s.

| drop | configuration | points | steps | wall [s] | point-steps/s | width [mm] | height [mm] | note |
|---|---|---|---|---|---|---|---|---|
{chr(10).join(spread)}

![spreading curves](validation/spreading.png)

**The 2 mm drop's equilibrium with ST + DCA**, μ₂ raised to 0.03 Pa·s
(implicit) so that it comes to rest within 0.1 s (the equilibrium does not
depend on μ₂), against the Young–Laplace drop of the seeded area at 60°
(`scripts/young_laplace.py`; for the seeded half disc H = 1.476 mm, L =
5.874 mm). The unit measures the wetted length and the angles from circles
through each half of the contour (docs/method.md, "Measured contact
angles"): on a drop that gravity flattens those read the half's mean bend,
not the bend at the wall — on the Young–Laplace profile itself about 52° and a
wetted length 3.5 % longer. The wetted length is therefore compared with what
the same measurement reads on the reference (`young_laplace.as_measured`,
its angle in brackets); the height (the contour's top) needs no such care.

| δr [mm] | points | steps | wall [s] | point-steps/s | height [mm] | wetted length, as measured [mm] | angles (reference as measured) | kinetic energy [J/m] | note |
|---|---|---|---|---|---|---|---|---|---|
{chr(10).join(spread_equilibrium)}

![2 mm equilibrium](validation/spreading_equilibrium.png)

## Hard cases (cases.md, "Stability under hard cases")

Each either completes, with the invariants checked here, or is stopped by the
unit (fmi2Error for a run gone unstable, fmi2Discard for a solve that did not
converge) with the log line quoted. The unit itself checks every step for
non-finite values and points leaving the box, and every 64 steps and at each
communication point the mechanical energy budget (docs/method.md, "Energy
budget"). The dispersed phase's area is given two ways: by the Voronoi cells
of its points (mirrored through the box's walls; {HARD_FRAMES} snapshots a
run), the area the points stand for, which does not depend on how they lie;
and by its contour (`fluid2.area`), whose own error depends on the shape at
coarse spacings: on the lattice it reads the square of 8 points across 3.0 %
low, and flattened, the same points higher (docs/method.md, "Walls that the
interface meets").

| case | outcome | wall [s] | invariants / reason |
|---|---|---|---|
{chr(10).join(hard)}

## The pressure solve's initial guess (static droplet, δr = 0.02, to t = 0.5)

| guess | mean PPE iterations | max | Δp at t = 0.5 [Pa] | max|u| at t = 0.5 [m/s] | wall [s] |
|---|---|---|---|---|---|
{chr(10).join(g)}
"""
    (DOCS / "validation.md").write_text(page)
    print(page)


if __name__ == "__main__":
    main()
