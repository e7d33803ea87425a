"""What docs/fmu.md promises at the edges: each refusal, each limit and each
status it names, one test each. The defects a hostile master found are here
as the tests that would have found them."""
import ctypes
import math
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from fmpy.fmi1 import FMICallException

from conftest import Unit, runnable

SCENE = "falling_blob"
OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3
HERE = Path(__file__).resolve().parent


def status_of(call, *args, **kwargs):
    try:
        call(*args, **kwargs)
    except FMICallException as e:
        return e.status
    return OK


def started(values=None, scene=SCENE, start=0.0, stop=None, **kwargs):
    unit = Unit(scene, **kwargs)
    unit.fmu.setupExperiment(startTime=start, stopTime=stop)
    unit.fmu.enterInitializationMode()
    unit.set({**runnable(scene), **(values or {})})
    unit.fmu.exitInitializationMode()
    unit.time = start
    return unit


def in_child(body: str) -> subprocess.CompletedProcess:
    """Runs `body` in a fresh Python with the FMPy helpers of conftest, so
    that a crash is seen as the child's exit code, not as this process dying."""
    script = textwrap.dedent(f"""
        import ctypes, sys
        sys.path.insert(0, {str(HERE)!r})
        from conftest import Unit, runnable
        """) + textwrap.dedent(body)
    return subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120)


# ---------------------------------------------------------------- steps

def test_a_step_of_1e300_is_refused_at_once_and_the_unit_goes_on():
    unit = started()
    assert status_of(unit.fmu.doStep, 0.0, 1e300) == ERROR
    assert "numerics.max_internal_steps" in unit.errors()
    assert "1e300" in unit.errors()
    assert status_of(unit.step, 0.01) == OK
    unit.free(unload=False)


@pytest.mark.parametrize("h", [0.0, -0.0, -0.01, math.nan, math.inf])
def test_a_step_size_that_is_not_positive_and_finite_is_refused(h):
    unit = started()
    assert status_of(unit.fmu.doStep, 0.0, h) == ERROR
    assert "communicationStepSize" in unit.errors()
    assert unit.get(["solver.steps"]) == [0]  # nothing happened
    assert status_of(unit.step, 0.01) == OK
    unit.free(unload=False)


def test_a_step_below_the_resolution_of_the_time_is_refused():
    unit = started(start=1e20)
    assert status_of(unit.fmu.doStep, 1e20, 1.0) == ERROR
    assert "resolution" in unit.errors() and "1e20" in unit.errors()
    unit.free(unload=False)


def test_a_start_time_where_the_internal_step_cannot_advance_is_discarded():
    # At t = 1e20 the spacing of doubles is 16384 s: h = 1e7 is representable,
    # an internal step of milliseconds is not.
    unit = started({"numerics.max_internal_steps": 2_000_000_000}, start=1e20)
    assert status_of(unit.fmu.doStep, 1e20, 1e7) == DISCARD
    assert "below the resolution of the time" in unit.errors()
    assert unit.fmu.getRealStatus(2) == 1e20  # fmi2LastSuccessfulTime
    unit.free(unload=False)


def test_a_start_time_of_1e300_cannot_hang_a_step():
    unit = started(start=1e300)
    assert status_of(unit.fmu.doStep, 1e300, 1.0) == ERROR      # t + h == t
    assert status_of(unit.fmu.doStep, 1e300, 1e300) == ERROR    # too many steps
    assert status_of(unit.fmu.doStep, 1e300, 1e290) == ERROR
    unit.free(unload=False)


def test_a_step_longer_than_the_internal_step_limit_is_refused_up_front():
    unit = started({"numerics.max_internal_steps": 5})
    assert status_of(unit.fmu.doStep, 0.0, 10.0) == ERROR
    assert "numerics.max_internal_steps = 5" in unit.errors()
    assert unit.get(["solver.steps"]) == [0]
    assert status_of(unit.step, 0.05) == OK  # within the limit
    unit.free(unload=False)


def largest_accepted_step(values: dict) -> float:
    """The longest first step the unit accepts with `values` (by bisection on
    a log scale: the unit's own estimate, not a copy of it)."""
    low, high = 1e-3, 1e3
    for _ in range(24):
        mid = math.sqrt(low * high)
        trial = started(values, name="probe")
        accepted = status_of(trial.fmu.doStep, 0.0, mid) != ERROR
        trial.free(unload=False)
        low, high = (mid, high) if accepted else (low, mid)
    return low


def test_a_step_whose_internal_steps_shrink_stops_at_the_limit_with_discard():
    # From rest the body-force limit sets dt (g raised so that it binds
    # before the viscous one); as the blob falls faster the Courant limit
    # takes over and each step gets shorter, so a step within the limit at
    # its start runs into it.
    values = {"numerics.max_internal_steps": 30, "gravity_y": -10.0}
    h = largest_accepted_step(values)
    unit = started(values)
    assert status_of(unit.fmu.doStep, 0.0, h) == DISCARD, unit.messages
    assert "numerics.max_internal_steps = 30" in unit.errors()
    reached = unit.fmu.getRealStatus(2)  # fmi2LastSuccessfulTime
    steps, y = unit.get(["solver.steps", "fluid2.centroid_y"])
    assert 0.0 < reached < h and steps == 30
    assert y < 0.65  # the outputs are those at the time reached
    assert status_of(unit.fmu.doStep, reached, 0.01) == ERROR  # stepFailed: no more steps
    unit.fmu.terminate()
    unit.free(unload=False)


def test_the_status_of_a_step_that_never_pends_is_discard():
    unit = started()
    unit.step(0.01)
    for kind in (0, 1):  # fmi2DoStepStatus, fmi2PendingStatus
        assert status_of(unit.fmu.getStatus, kind) == DISCARD
    assert status_of(unit.fmu.getIntegerStatus, 2) == DISCARD  # no Integer status exists
    assert unit.fmu.getRealStatus(2) == pytest.approx(0.01)
    unit.free(unload=False)


# ---------------------------------------------------------------- values

@pytest.mark.parametrize("name, value, scene", [
    ("numerics.threads", 2147483647, SCENE),
    ("numerics.max_time_step", math.inf, SCENE),
    ("numerics.ppe_max_iterations", 2147483647, SCENE),
    ("numerics.particle_spacing", 0.5, "static_droplet"),
    ("numerics.particle_spacing", 1e-6, SCENE),
])
def test_a_value_that_cannot_run_is_refused_at_initialisation_naming_it(name, value, scene):
    unit = Unit(scene)
    unit.fmu.setupExperiment(startTime=0.0)
    unit.fmu.enterInitializationMode()
    unit.set({name: value})
    assert status_of(unit.fmu.exitInitializationMode) == ERROR
    assert name in unit.errors(), unit.messages
    unit.fmu.reset()
    unit.start(runnable(scene))  # fmi2Reset brings the start values back
    assert status_of(unit.step, 0.01) == OK
    unit.free(unload=False)


def test_a_grid_too_coarse_for_the_droplet_names_the_region_and_the_spacing_to_take():
    unit = Unit("static_droplet")
    unit.fmu.enterInitializationMode()
    unit.set({"numerics.particle_spacing": 0.5})
    assert status_of(unit.fmu.exitInitializationMode) == ERROR
    assert "regions[1]" in unit.errors() and "at most 0.125 m" in unit.errors(), unit.errors()
    unit.free(unload=False)


def test_a_failed_set_changes_nothing():
    unit = started()
    ax, ay = unit.vr("acceleration_x"), unit.vr("acceleration_y")
    # A valid and an invalid element: the input is checked between steps.
    assert status_of(unit.fmu.setReal, [ax, ay], [1.0, math.nan]) == ERROR
    assert unit.get(["acceleration_x", "acceleration_y"]) == [0.0, 0.0]
    # A valid element and an unknown value reference.
    assert status_of(unit.fmu.setReal, [ax, 999999], [1.0, 1.0]) == ERROR
    assert unit.get(["acceleration_x"]) == [0.0]
    unit.free(unload=False)
    # Before the run: a parameter and an output (which cannot be set).
    unit = Unit(SCENE)
    unit.fmu.enterInitializationMode()
    rho, yc = unit.vr("fluid2.density"), unit.vr("fluid2.centroid_y")
    assert status_of(unit.fmu.setReal, [rho, yc], [3.0, 0.0]) == ERROR
    assert unit.get(["fluid2.density"]) == [2.0]
    unit.free(unload=False)


def test_a_string_that_is_not_utf8_is_refused_naming_the_variable(scratch):
    unit = Unit(SCENE)
    unit.fmu.enterInitializationMode()
    bad = str(scratch).encode() + b"/\xff\xfe"
    vr = (ctypes.c_uint * 1)(unit.vr("output.vtk_dir"))
    value = (ctypes.c_char_p * 1)(bad)
    assert status_of(unit.fmu.fmi2SetString, unit.fmu.component, vr, 1, value) == ERROR
    assert "output.vtk_dir" in unit.errors() and "UTF-8" in unit.errors()
    assert unit.get(["output.vtk_dir"]) == [""]
    unit.set(runnable(SCENE))
    unit.fmu.exitInitializationMode()
    assert list(scratch.iterdir()) == []
    unit.free(unload=False)


def test_a_tolerance_that_is_not_positive_is_refused():
    unit = Unit(SCENE)
    for tolerance in (-1.0, 0.0, math.nan, math.inf):
        assert status_of(unit.fmu.setupExperiment, tolerance, 0.0) == ERROR
    assert "tolerance = -1" in unit.errors()
    unit.fmu.setupExperiment(tolerance=1e-4, startTime=0.0)  # a valid one is logged, not used
    unit.free(unload=False)


def test_an_unwritable_vtk_dir_is_refused_at_initialisation(scratch):
    blocked = scratch / "file"
    blocked.write_text("not a directory")
    unit = Unit(SCENE)
    unit.fmu.enterInitializationMode()
    unit.set({**runnable(SCENE), "output.vtk_dir": str(blocked / "frames")})
    assert status_of(unit.fmu.exitInitializationMode) == ERROR
    assert "output.vtk_dir" in unit.errors()
    unit.free(unload=False)


def test_no_message_prints_a_number_with_hundreds_of_digits():
    unit = started(start=1e300, logging=True)
    status_of(unit.fmu.doStep, 1e300, 1e300)
    status_of(unit.fmu.doStep, 1e300, 1.0)
    texts = [m for _, _, m in unit.messages]
    assert texts and all(not re.search(r"\d{25}", m) for m in texts), texts
    unit.free(unload=False)


# ---------------------------------------------------------------- instances

def test_an_empty_or_relative_resource_location_is_refused():
    from fmpy import read_model_description
    from conftest import fmu_path, recording_callbacks
    from test_instantiate import library
    guid = read_model_description(fmu_path(SCENE)).guid.encode()
    for location in (b"", b"resources", b"./resources"):
        messages = []
        callbacks = recording_callbacks(messages)
        assert not library().fmi2Instantiate(b"raw", 1, guid, location,
                                             ctypes.byref(callbacks), 0, 0)
        assert any("resource location" in m for _, _, m in messages), messages


def test_freeing_an_instance_twice_or_calling_it_after_free_does_not_crash():
    done = in_child("""
        unit = Unit("falling_blob")
        unit.start(runnable("falling_blob"))
        lib, c = unit.fmu.dll, unit.fmu.component
        lib.fmi2FreeInstance.argtypes = [ctypes.c_void_p]
        lib.fmi2DoStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
        lib.fmi2Reset.argtypes = [ctypes.c_void_p]
        lib.fmi2FreeInstance(c)
        lib.fmi2FreeInstance(c)
        print(lib.fmi2DoStep(c, 0.0, 0.01, 1), lib.fmi2Reset(c))
        again = Unit("falling_blob", "again")  # the library still serves new instances
        again.start(runnable("falling_blob"))
        print(again.step(0.01) or 0)  # FMPy returns None for fmi2OK
        """)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["3", "3", "0"], done.stdout


def test_a_freed_or_foreign_state_is_refused():
    a, b = started(name="a"), started(name="b")
    state = a.fmu.getFMUstate()
    assert status_of(b.fmu.setFMUstate, state) == ERROR  # another instance's
    assert "not a live state of this instance" in b.errors()
    a.fmu.freeFMUstate(state)
    assert status_of(a.fmu.setFMUstate, state) == ERROR  # freed
    a.free(unload=False)
    b.free(unload=False)
