"""cases.md, the static droplet: the pressure jump against σ/R and the
spurious currents, in the first and the second half of its settled time."""
import math

from .running import rate, reason, run, run_to_end, stopped_early


def static_droplet(spacings, ratio):
    """Rows of the droplet at each δr, fluid 2's density and viscosity scaled
    by `ratio` (equal kinematic viscosities)."""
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
        # (src/scene/mod.rs tests); the contour's area is smoothed low by ~0.7 %.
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


# cases.md's long static droplet: La = σρ₂R/μ₂² = 12 000, equal kinematic
# viscosities, to 100 capillary times √(ρ₂R³/σ).
LAPLACE_NUMBER = 12000.0
CAPILLARY_TIMES = 100
# R/δr = 12.5: the static droplet's middle spacing.
LONG_STATIC_SPACING = 0.02
# (name, start values) of the seedings: the lattice, the lattice jittered by
# ±0.1 δr, and the conforming rings for comparison.
SEEDINGS = (("lattice", {"numerics.seeding": "lattice"}),
            ("lattice ± 0.1 δr", {"numerics.seeding": "lattice", "numerics.seeding_jitter": 0.1}),
            ("conforming", {"numerics.seeding": "conforming"}))


def long_static_droplet(spacing, ratios=(1.0, 1000.0), seedings=SEEDINGS):
    """Rows of the static droplet at La = 12 000 run to 100 capillary times
    t_c at one spacing, per density ratio and seeding: the Laplace jump over
    the second half against σ/R; the spurious currents max|u|·√(ρ₂R/σ) in
    the first and the last tenth of the run and over all of it after the
    first capillary time; the droplet's drift (its centroid's distance from
    the start) over R."""
    radius, sigma = 0.25, 1.0
    rows = []
    for ratio in ratios:
        mu2 = math.sqrt(sigma * ratio * radius / LAPLACE_NUMBER)
        t_c = math.sqrt(ratio * radius ** 3 / sigma)
        stop = CAPILLARY_TIMES * t_c
        for name, seeding in seedings:
            values = dict(seeding, **{"numerics.particle_spacing": spacing, "fluid2.density": ratio,
                                      "fluid2.viscosity": mu2, "fluid1.viscosity": mu2 / ratio})
            result, wall, why = run_to_end("static_droplet", stop, t_c / 10, values)
            head = f"| {ratio:g} | {name} | {spacing:g} | {mu2:.3g} | {t_c:.3g} |"
            if result is None or stopped_early(result, stop) is not None:
                reached = "–" if result is None else f"{result['time'][-1] / t_c:.1f} t_c"
                rows.append(f"{head} {wall:.0f} | – | – | – | – | stopped at {reached}: {reason(why)} |")
                continue
            t = result["time"]
            speed = result["max_speed"] * math.sqrt(ratio * radius / sigma)
            jump = result["fluid2.pressure_jump"][t >= stop / 2].mean()
            drift = math.hypot(result["fluid2.centroid_x"][-1] - result["fluid2.centroid_x"][0],
                               result["fluid2.centroid_y"][-1] - result["fluid2.centroid_y"][0])
            first = speed[(t > 0) & (t <= stop / 10)].max()
            last = speed[t >= 0.9 * stop].max()
            rows.append(f"{head} {wall:.0f} | {100 * (jump * radius / sigma - 1):+.2f} % | "
                        f"{first:.1e} → {last:.1e} | {speed[t >= t_c].max():.1e} | {drift / radius:.1e} |")
    return rows
