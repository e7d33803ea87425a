"""Parameters change the result; bad values are refused at the end of
initialisation with a message naming the variable and the value; strings
are copied when set."""
import ctypes
import math

import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

from conftest import Unit, fmu_path, runnable

SCENE = "falling_blob"


def final(values: dict, stop: float = 0.3) -> dict:
    result = simulate_fmu(fmu_path(SCENE), stop_time=stop, output_interval=0.1,
                          start_values={**runnable(SCENE), **values})
    return {name: result[name][-1] for name in result.dtype.names}


def test_densities_gravity_and_spacing_change_the_result():
    base = final({})
    heavier = final({"fluid2.density": 4.0})
    # A heavier blob falls faster (reduced gravity (rho2 - rho1)/rho2 grows 1/2 -> 3/4).
    assert heavier["fluid2.centroid_y"] < base["fluid2.centroid_y"] - 0.005
    lighter_medium = final({"fluid1.density": 1.9})
    assert lighter_medium["fluid2.centroid_y"] > base["fluid2.centroid_y"] + 0.005
    stronger = final({"gravity_y": -2.0})
    assert stronger["fluid2.centroid_y"] < base["fluid2.centroid_y"] - 0.005
    finer = final({"numerics.particle_spacing": 0.025})
    # Conforming seeding puts rings along the blob's circle: about 4x the points.
    assert abs(finer["solver.points"] / (4 * base["solver.points"]) - 1) < 0.02
    # On the lattice, exactly 4x.
    coarse = final({"numerics.seeding": "lattice"})
    fine = final({"numerics.seeding": "lattice", "numerics.particle_spacing": 0.025})
    assert fine["solver.points"] == 4 * coarse["solver.points"]
    implicit = final({"numerics.viscosity": "implicit"})
    assert implicit["solver.steps"] != base["solver.steps"]


def test_sigma_changes_the_result():
    def jump(sigma):
        result = simulate_fmu(fmu_path("static_droplet"), stop_time=0.1, output_interval=0.05,
                              start_values={"numerics.particle_spacing": 0.025, "sigma": sigma})
        radius = math.sqrt(result["fluid2.area"][-1] / math.pi)
        return result["fluid2.pressure_jump"][-1], radius

    single, radius = jump(1.0)
    double, _ = jump(2.0)
    assert single == pytest.approx(1.0 / radius, rel=0.05)  # Young–Laplace, 2D: σ/R
    assert double == pytest.approx(2.0 * single, rel=0.05)


def test_an_input_changes_the_result_between_steps():
    unit = Unit(SCENE)
    unit.start(runnable(SCENE), stop=1.0)
    for _ in range(3):
        unit.step(0.05)
    unit.set({"acceleration_x": 3.0})
    for _ in range(3):
        unit.step(0.05)
    assert unit.get(["fluid2.velocity_x"])[0] > 0.02
    with pytest.raises(FMICallException):
        unit.set({"acceleration_x": math.nan})
    assert "acceleration_x" in unit.errors() and "NaN" in unit.errors()
    unit.step(0.05)  # the refused value changed nothing
    assert math.isfinite(unit.get(["fluid2.velocity_x"])[0])
    unit.free(unload=False)


@pytest.mark.parametrize("name, value, words", [
    ("fluid1.density", -1.0, ["fluid1.density", "-1"]),
    ("fluid2.density", math.nan, ["fluid2.density", "NaN"]),
    ("numerics.particle_spacing", -0.01, ["numerics.particle_spacing", "-0.01"]),
    ("numerics.particle_spacing", math.nan, ["numerics.particle_spacing", "NaN"]),
    ("fluid1.viscosity", -1e-3, ["fluid1.viscosity", "-0.001"]),
    ("numerics.cfl", 2.0, ["numerics.cfl", "2"]),
    ("numerics.support_factor", 0.5, ["numerics.support_factor", "0.5"]),
    ("gravity_y", math.inf, ["gravity_y", "inf"]),
])
def test_bad_values_are_refused_naming_the_variable_and_value(name, value, words):
    unit = Unit(SCENE)
    unit.fmu.setupExperiment(startTime=0.0)
    unit.fmu.enterInitializationMode()
    unit.set({**runnable(SCENE), name: value})
    with pytest.raises(FMICallException) as raised:
        unit.fmu.exitInitializationMode()
    assert raised.value.status == 3
    for word in words:
        assert word in unit.errors(), unit.errors()
    # fmi2Reset brings the instance back; good values then run.
    unit.fmu.reset()
    unit.start(runnable(SCENE))
    unit.step(0.01)
    unit.free(unload=False)


@pytest.mark.parametrize("name, value", [("contact_angle.advancing", 200.0),
                                         ("contact_angle.receding", -5.0)])
def test_angles_outside_0_180_are_refused(name, value):
    unit = Unit("sessile_droplet")
    unit.fmu.setupExperiment(startTime=0.0)
    unit.fmu.enterInitializationMode()
    unit.set({name: value})
    with pytest.raises(FMICallException):
        unit.fmu.exitInitializationMode()
    assert name in unit.errors() and str(value).rstrip("0").rstrip(".") in unit.errors()
    unit.free(unload=False)


def test_the_static_angle_is_calculated_from_advancing_and_receding():
    unit = Unit("sessile_droplet")
    unit.fmu.setupExperiment(startTime=0.0)
    unit.fmu.enterInitializationMode()
    unit.set({"contact_angle.advancing": 100.0, "contact_angle.receding": 60.0})
    static = unit.get(["contact_angle.static"])[0]
    assert 60.0 < static < 80.0  # leans to the smaller angle (Eq. 11-12)
    unit.set({"contact_angle.advancing": 45.0, "contact_angle.receding": 45.0})
    assert unit.get(["contact_angle.static"])[0] == pytest.approx(45.0, abs=1e-9)
    unit.free(unload=False)


def test_strings_set_survive_the_caller_freeing_its_buffer():
    unit = Unit(SCENE)
    unit.fmu.setupExperiment(startTime=0.0)
    unit.fmu.enterInitializationMode()
    buffer = ctypes.create_string_buffer(b"implicit", 64)
    vr = (ctypes.c_uint * 1)(unit.vr("numerics.viscosity"))
    values = (ctypes.c_char_p * 1)(ctypes.cast(buffer, ctypes.c_char_p).value)
    values[0] = ctypes.cast(buffer, ctypes.c_char_p)
    assert unit.fmu.fmi2SetString(unit.fmu.component, vr, 1, values) == 0
    ctypes.memset(buffer, ord("X"), 63)  # the caller reuses its buffer
    del buffer
    assert unit.get(["numerics.viscosity"]) == ["implicit"]
    unit.set(runnable(SCENE))
    unit.fmu.exitInitializationMode()
    assert unit.get(["numerics.viscosity"]) == ["implicit"]
    unit.free(unload=False)


def test_fixed_parameters_and_outputs_cannot_be_set_after_initialisation():
    unit = Unit(SCENE)
    unit.start(runnable(SCENE))
    for name in ["fluid2.density", "fluid2.centroid_y"]:
        with pytest.raises(FMICallException):
            unit.set({name: 1.0})
        assert name in unit.errors()
    unit.free(unload=False)
