"""cases.md, the static droplet: the pressure jump against σ/R and the
spurious currents, in the first and the second half of its settled time."""
import math

from .running import rate, run, stopped_early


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
