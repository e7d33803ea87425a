"""The pressure solve's initial guess: PPE iterations of the static droplet
with each `surface_tension.initial_guess`."""
from .running import run


def guesses():
    """Rows of the mean and largest PPE iterations, the pressure jump and the
    largest speed at t = 0.5 for each initial guess."""
    rows = []
    for guess in ["none", "young_laplace", "printed"]:
        result, wall = run("static_droplet", 0.5, 0.005,
                           {"numerics.particle_spacing": 0.02, "surface_tension.initial_guess": guess})
        iterations = result["solver.ppe_iterations"][1:]
        rows.append(f"| {guess} | {iterations.mean():.2f} | {iterations.max():.0f} | "
                    f"{result['fluid2.pressure_jump'][-1]:.4f} | {result['max_speed'][-1]:.2e} | {wall:.1f} |")
    return rows
