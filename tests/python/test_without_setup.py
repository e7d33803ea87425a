"""Runs as preCICE's FMI runner calls it: no fmi2SetupExperiment, no stop time."""
import pytest
from fmpy.fmi1 import FMICallException

from conftest import Unit, runnable

SCENE = "falling_blob"


def test_works_without_setup_experiment():
    unit = Unit(SCENE)
    unit.start(runnable(SCENE), setup=False)
    for _ in range(5):
        unit.step(0.05)
    y, steps = unit.get(["fluid2.centroid_y", "solver.steps"])
    assert y < 0.65 and steps > 0
    unit.free(unload=False)


def test_works_without_a_stop_time_and_refuses_to_pass_a_given_one():
    unit = Unit(SCENE)
    unit.start(runnable(SCENE), stop=None)
    unit.step(0.3)
    unit.free(unload=False)
    bounded = Unit(SCENE)
    bounded.start(runnable(SCENE), stop=0.1)
    bounded.step(0.1)
    with pytest.raises(FMICallException):
        bounded.step(0.05)
    assert "stop time" in bounded.errors()
    bounded.free(unload=False)


def test_status_after_a_failed_step_is_consistent():
    unit = Unit(SCENE)
    # A pressure solve capped at one iteration cannot converge: the step is discarded.
    unit.start({**runnable(SCENE), "numerics.ppe_max_iterations": 1}, stop=1.0)
    status = None
    with pytest.raises(FMICallException) as raised:
        unit.step(0.05)
    status = raised.value.status
    assert status == 2  # fmi2Discard
    assert "could not be completed" in unit.errors() and "pressure" in unit.errors()
    assert unit.fmu.getBooleanStatus(3) is True or unit.fmu.getBooleanStatus(3) == 1
    last = unit.fmu.getRealStatus(2)
    assert 0.0 <= last < 0.05
    with pytest.raises(FMICallException):
        unit.fmu.doStep(currentCommunicationPoint=0.05, communicationStepSize=0.05)
    unit.fmu.terminate()
    unit.free(unload=False)
