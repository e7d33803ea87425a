"""fmpy.simulate_fmu runs each scene: defaults, a stop time that is not a
multiple of the step, random step sizes, early stop from step_finished."""
import itertools
import math
import random
import sys
from pathlib import Path

import numpy as np
import pytest

from fmpy import simulate_fmu

from conftest import SCENES, Unit, fmu_path, runnable

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
from young_laplace import as_measured, sessile_drop  # noqa: E402


@pytest.mark.parametrize("scene", SCENES)
def test_runs_each_scene_with_its_defaults(scene):
    result = simulate_fmu(fmu_path(scene), stop_time=0.05, start_values=runnable(scene, coarse=False))
    assert result["time"][-1] == pytest.approx(0.05)
    for name in result.dtype.names:
        assert np.all(np.isfinite(result[name])), name
    assert result["solver.steps"][-1] > 0


def test_the_contact_angle_sets_how_far_the_sessile_droplet_spreads():
    """Through the unit's parameters: the square spreads further at 60° than at
    120°, and the angles measured from its shape fall on either side of 90°
    (coarse, 7 points across; μ₂ raised so that it settles within seconds)."""
    final = {}
    for angle in (60.0, 120.0):
        result = simulate_fmu(
            fmu_path("sessile_droplet"), stop_time=3.0, output_interval=0.5,
            start_values={**runnable("sessile_droplet"), "fluid2.viscosity": 0.2,
                          "contact_angle.advancing": angle, "contact_angle.receding": angle})
        final[angle] = result[-1]
    wetted = {a: r["fluid2.wetted_length"] for a, r in final.items()}
    assert wetted[60.0] > 1.4 * wetted[120.0], wetted
    for side in ("left", "right"):
        name = f"fluid2.contact_angle_{side}"
        assert final[60.0][name] < 80.0 and final[120.0][name] > 100.0, (name, final)


def test_hysteresis_pins_the_droplet_under_a_small_tilt_and_lets_it_slide_under_a_large_one():
    """A master tilts gravity through the unit's acceleration_x input once the
    square has settled into a cap (θ_mda 110°, θ_mdr 70°, so θ_s 88°;
    U_ref 0.1 mm/s; 7 points across, μ₂ raised). Hysteresis holds back at most
    σ(cos θ_mdr − cos θ_mda) = 0.0161 N/m of the weight along the wall, which
    is ρ₂·A·a = 0.0057 N/m at a = 0.002 m/s² and 0.142 N/m at 0.05 m/s²: the
    first leans and stops, the second slides, and either way the downhill
    angle exceeds the uphill one."""
    settings = {**runnable("sessile_droplet"), "fluid2.viscosity": 0.2,
                "numerics.viscosity": "implicit", "contact_angle.advancing": 110.0,
                "contact_angle.receding": 70.0, "contact_angle.velocity_scale": 1e-4}
    names = ["fluid2.centroid_x", "fluid2.velocity_x", "fluid2.contact_angle_left",
             "fluid2.contact_angle_right"]
    runs = {}
    for tilt in (0.002, 0.05):
        unit = Unit("sessile_droplet", name=f"tilt {tilt}")
        unit.start(settings, stop=7.0)
        settled = unit.record([0.5] * 8, names)[-1]
        unit.set({"acceleration_x": tilt})
        # The centroid's shift from where it settled, the rest as they are.
        runs[tilt] = [[row[0] - settled[0], *row[1:]] for row in unit.record([0.5] * 6, names)]
        assert not unit.errors(), unit.errors()
        unit.free(unload=False)
    # Measured after 3 s: at 0.002 m/s² moved 1.3 mm, 0.3 mm of it in the last
    # second, at −0.03 mm/s, angles 96.3 / 100.2° (without hysteresis, 88° on
    # both sides: 6.5 mm, 3.4 mm, 3.9 mm/s and accelerating); at 0.05 m/s²
    # after 2.5 s (its front still 4 cm from the side wall) 104 mm at 70 mm/s,
    # angles 56.4 / 117.0°.
    small = runs[0.002]
    (shift, speed, left, right) = small[-1]
    assert 0.0 < shift < 0.003 and shift - small[-3][0] < 0.001 and abs(speed) < 3e-4, small
    assert right > left, small
    (shift, speed, left, right) = runs[0.05][4]
    assert shift > 0.05 and speed > 0.01, runs[0.05]
    assert right > left + 20.0, runs[0.05]


def test_the_2mm_drop_spreads_by_its_configuration_to_the_young_laplace_drop():
    """cases.md, case 4 at the capillary scale (a 2 mm water half disc, Bond
    0.54; δr 0.3 mm, μ₂ raised to 0.03 Pa·s so that it settles within 0.1 s;
    the equilibrium does not depend on μ₂). Without surface tension it keeps
    spreading into a film; with it alone the wall is neutral (90°); with the
    contact angle at 60° it settles on the Young–Laplace drop of its area,
    measured as the unit measures (young_laplace.as_measured)."""
    dr = 0.0003
    final = {}
    for label, st, ca in (("none", False, False), ("st", True, False), ("st+dca", True, True)):
        result = simulate_fmu(
            fmu_path("droplet_spreading_2mm"), stop_time=0.1, output_interval=0.05,
            start_values={"numerics.particle_spacing": dr, "fluid2.viscosity": 0.03,
                          "numerics.viscosity": "implicit", "effects.surface_tension": st,
                          "effects.contact_angle": ca})
        final[label] = {name: result[name][-1] for name in result.dtype.names}
        area = result["fluid2.area"][0]
    widths = {k: v["fluid2.width"] for k, v in final.items()}
    heights = {k: v["fluid2.height"] for k, v in final.items()}
    # Measured: widths 11.1 / 6.2 / 4.5 mm, heights 0.78 / 1.42 / 1.82 mm.
    assert widths["none"] > widths["st+dca"] > widths["st"], widths
    assert heights["none"] < heights["st+dca"] < heights["st"], heights
    assert widths["none"] > 0.01 and heights["none"] < 0.001, final["none"]
    # Against the Young–Laplace drops of the seeded area (measured: heights
    # −1.3 % at 90°, −2.7 % at 60°; wetted length as measured +4.5 %).
    neutral = sessile_drop(area, 90.0, 0.0728, 998.8, 9.81)
    assert heights["st"] == pytest.approx(neutral.height, rel=0.05)
    wetting = sessile_drop(area, 60.0, 0.0728, 998.8, 9.81)
    assert heights["st+dca"] == pytest.approx(wetting.height, rel=0.05)
    length, _ = as_measured(wetting, spacing=dr)
    assert final["st+dca"]["fluid2.wetted_length"] == pytest.approx(length, rel=0.06)


def test_stop_time_that_is_not_a_multiple_of_the_step():
    result = simulate_fmu(fmu_path("falling_blob"), stop_time=0.105, output_interval=0.02,
                          start_values=runnable("falling_blob"))
    assert result["time"][-1] == pytest.approx(0.105, abs=1e-12)
    assert result["solver.steps"][-1] > 0


def outputs_at(unit: Unit, steps: list, names: list) -> dict:
    """Steps through `steps` and records `names` at each communication point."""
    times = [round(t, 9) for t in itertools.accumulate(steps)]
    return dict(zip(times, unit.record(steps, names)))


def test_random_step_sizes_agree_with_fixed_steps_at_the_same_points():
    names = ["fluid2.centroid_y", "fluid2.velocity_y", "kinetic_energy"]
    coarse = runnable("falling_blob")
    fixed = Unit("falling_blob")
    fixed.start(coarse, stop=0.4)
    grid = outputs_at(fixed, [0.05] * 8, names)
    fixed.free(unload=False)

    rng = random.Random(7)
    steps = []
    for _ in range(8):  # each 0.05 s interval cut into 1 to 4 random pieces
        cuts = sorted(rng.uniform(0, 0.05) for _ in range(rng.randint(0, 3)))
        edges = [0.0] + cuts + [0.05]
        steps += [b - a for a, b in zip(edges, edges[1:]) if b - a > 1e-6]
    varied = Unit("falling_blob")
    varied.start(coarse, stop=0.4)
    record = outputs_at(varied, steps, names)
    varied.free(unload=False)
    assert len(steps) > 8
    for t, expected in grid.items():
        got = record[t]
        # Different internal steps: equal to the time-integration error, far below the change.
        assert got[0] == pytest.approx(expected[0], abs=2e-3), t
        assert got[1] == pytest.approx(expected[1], abs=5e-3 + 0.03 * abs(expected[1])), t
        assert got[2] == pytest.approx(expected[2], rel=0.05), t
    # The motion itself is much larger than those tolerances.
    assert abs(grid[0.4][0] - 0.65) > 0.01


def test_step_finished_returning_false_stops_early():
    calls = []

    def step_finished(time, _recorder):
        calls.append(time)
        return len(calls) < 3

    result = simulate_fmu(fmu_path("falling_blob"), stop_time=1.0, output_interval=0.01,
                          start_values=runnable("falling_blob"), step_finished=step_finished)
    assert len(calls) == 3
    assert result["time"][-1] == pytest.approx(0.03)


def test_a_long_communication_step_is_sub_stepped():
    unit = Unit("falling_blob")
    unit.start(runnable("falling_blob"), stop=1.0)
    unit.step(1.0)
    steps, dt = unit.get(["solver.steps", "solver.dt"])
    assert steps > 10 and dt < 0.1
    assert math.isfinite(unit.get(["fluid2.centroid_y"])[0])
    unit.free(unload=False)


def test_the_limit_that_set_the_step_is_an_output():
    # 1 Courant, 2 body force, 3 explicit viscosity, 4 capillary,
    # 5 numerics.max_time_step (docs/fmu.md).
    free = simulate_fmu(fmu_path("falling_blob"), stop_time=0.1, output_interval=0.01,
                        start_values=runnable("falling_blob"))
    assert set(free["solver.dt_limit"][1:]) <= {1, 2, 3}
    capped = simulate_fmu(fmu_path("falling_blob"), stop_time=0.1, output_interval=0.01,
                          start_values={**runnable("falling_blob"),
                                        "numerics.max_time_step": 3e-4})
    limits = set(capped["solver.dt_limit"][1:])
    assert limits == {5}, limits
    # The explicit scheme's limit binds in the falling blob at this spacing;
    # `auto` takes the implicit scheme where it would, so it never reads 3.
    explicit, auto = (simulate_fmu(fmu_path("falling_blob"), stop_time=0.3, output_interval=0.1,
                                   start_values={**runnable("falling_blob"),
                                                 "numerics.viscosity": scheme})
                      for scheme in ("explicit", "auto"))
    assert 3 in set(explicit["solver.dt_limit"][1:])
    assert 3 not in set(auto["solver.dt_limit"][1:])
    assert auto["solver.steps"][-1] < explicit["solver.steps"][-1]
