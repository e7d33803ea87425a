"""The PNGs of docs/validation/, drawn from the studies' runs."""
import math

import matplotlib
import numpy as np

from young_laplace import as_measured, sessile_drop

from .measuring import HYSING, T4, cap, reference_series, reference_shape
from .paths import PLOTS
from .running import scene_spacing, stopped_early
from .sessile import SESSILE_ANGLES
from .spreading import SPREADING_CONFIGURATIONS, SPREADING_SIZES, WATER, values_of

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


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


def plot_hysing(case, runs):
    """The rising bubble's y_c, v_c and circularity against MooNMD's series,
    and the shape at t = 3 of the last run."""
    ref = HYSING[case]
    series = reference_series(ref["series"])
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
        shape = reference_shape(ref["series"])
        if shape is not None:
            ax.plot(shape[:, 0], shape[:, 1], "k.", ms=1.5, label="MooNMD")
        ax.set_xlim(0, 1)
        ax.set_ylim(0.5, 1.6)
        ax.set_aspect("equal")
        ax.legend(fontsize=8, loc="lower center")
        ax.set_title(f"Hysing case {case}: shape at t = 3")
        fig.tight_layout()
        fig.savefig(PLOTS / f"hysing_case{case}_shape.png", dpi=100)
        plt.close(fig)


def plot_hysing_cost(runs):
    """Hysing case 1: the errors of y_c(3) and v_max against wall time."""
    fig, ax = plt.subplots(figsize=(5, 3.6))
    ref = HYSING[1]
    runs = [r for r in runs if stopped_early(r[1], 3.0) is None]
    walls = [run[4] for run in runs]
    y_errors = [abs(r["fluid2.centroid_y"][-1] - ref["y3"]) / ref["y3"] * 100 for _, r, *_ in runs]
    v_errors = [abs(r["fluid2.velocity_y"].max() - ref["vmax"]) / ref["vmax"] * 100 for _, r, *_ in runs]
    error_against_cost(ax, walls, {"|y_c(3) error|": y_errors, "|v_max error|": v_errors},
                       [f"δr={dr:g}" for dr, *_ in runs], y_errors, "wall time to t = 3 [s]")
    ax.set_title("Hysing case 1: error against cost")
    fig.tight_layout()
    fig.savefig(PLOTS / "hysing_error_vs_time.png", dpi=100)
    plt.close(fig)


def plot_square_droplet(runs):
    """The square droplet's mode-4 amplitude and width over time, on the
    multiples of T₄/2."""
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


def plot_square_cost(square_runs, mode_runs, before_runs=(), before=""):
    """The mode-4 period's error against wall time: the square (over its run)
    and the small mode, with the small mode's runs of commit `before`
    (taken in the same sweep) as a dashed line."""
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for ax, runs, title in zip(axes, [square_runs, mode_runs], ["square droplet", "small mode 4"]):
        if not runs:
            continue
        walls = [wall for _, wall, _ in runs]
        errors = [abs(error) for *_, error in runs]
        error_against_cost(ax, walls, {"|period error|": errors}, [f"δr={dr:g}" for dr, *_ in runs],
                           errors, "wall time to t = 2.6–2.8 s [s]")
        if runs is mode_runs and before_runs:
            ax.loglog([wall for _, wall, _ in before_runs], [abs(error) for *_, error in before_runs],
                      "o--", color="0.5", label=f"commit {before}")
            ax.legend(fontsize=7)
        ax.axhline(2.0, color="k", ls="--", lw=0.8)
        ax.set_title(f"{title}: period against T4 (target 2 %, dashed)", fontsize=9)
    fig.tight_layout()
    fig.savefig(PLOTS / "square_droplet_error_vs_time.png", dpi=100)
    plt.close(fig)


def plot_sessile_shapes(shapes, spacing):
    """The sessile droplet's points at rest (δr = `spacing`) on the circular
    cap of equal area under their centroid, one panel per angle."""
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
    fig.suptitle(f"Sessile droplet at rest (δr = {spacing:g}): points of fluid 2 on the cap of equal area under their centroid")
    fig.tight_layout()
    fig.savefig(PLOTS / "sessile_shapes.png", dpi=100)
    plt.close(fig)


def plot_spreading(curves):
    """The spreading curves (width, height; the wetted length with the
    contact angle) of both drops, the 2 mm one on its Young–Laplace drops."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6))
    for row, (_, size, _, _) in zip(axes, SPREADING_SIZES):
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


def plot_spreading_equilibrium(runs):
    """The 2 mm drop at rest on its Young–Laplace drop, and its errors
    against wall time; nothing without a run that came to rest."""
    if not runs:
        return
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
