"""fmi2Instantiate refuses what it must, illegal call orders are refused
without a crash, and log messages arrive unchanged through the "%s" format."""
import ctypes
import pathlib

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2CallbackFunctions

from conftest import Unit, extracted, recording_callbacks, runnable

SCENE = "falling_blob"


def library():
    lib = ctypes.CDLL(str(pathlib.Path(extracted(SCENE)) / "binaries" / "linux64" / "mpldd.so"))
    lib.fmi2Instantiate.restype = ctypes.c_void_p
    lib.fmi2Instantiate.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                                    ctypes.c_char_p, ctypes.c_void_p, ctypes.c_int, ctypes.c_int]
    lib.fmi2FreeInstance.argtypes = [ctypes.c_void_p]
    return lib


def instantiate(name=b"raw", kind=1, guid=None, callbacks=None, location=None):
    from fmpy import read_model_description
    from conftest import fmu_path
    guid = read_model_description(fmu_path(SCENE)).guid.encode() if guid is None else guid
    location = location or pathlib.Path(extracted(SCENE), "resources").as_uri().encode()
    pointer = ctypes.byref(callbacks) if callbacks is not None else None
    return library().fmi2Instantiate(name, kind, guid, location, pointer, 0, 0)


def test_a_good_instantiate_returns_an_instance():
    messages = []
    component = instantiate(callbacks=recording_callbacks(messages))
    assert component
    library().fmi2FreeInstance(component)


@pytest.mark.parametrize("case", ["wrong guid", "empty name", "null name", "model exchange",
                                  "no resources"])
def test_bad_instantiate_returns_null_and_says_why(case):
    messages = []
    args = {
        "wrong guid": dict(guid=b"{00000000-0000-0000-0000-000000000000}"),
        "empty name": dict(name=b""),
        "null name": dict(name=None),
        "model exchange": dict(kind=0),
        "no resources": dict(location=b"file:///nonexistent/resources"),
    }[case]
    name = args.get("name", b"raw")
    callbacks = recording_callbacks(messages, name.decode() if name else "")
    assert not instantiate(callbacks=callbacks, **args)
    assert messages and messages[-1][0] == 3, messages
    text = messages[-1][2]
    assert {"wrong guid": "GUID", "empty name": "name", "null name": "name",
            "model exchange": "fmuType", "no resources": "scene"}[case] in text


def test_null_logger_or_null_callbacks_return_null():
    assert not instantiate(callbacks=fmi2CallbackFunctions())  # logger NULL
    assert not instantiate(callbacks=None)


def test_resource_locations_with_percent_encoding_and_short_file_uri(scratch):
    import shutil
    target = scratch / "a dir with spaces %"
    shutil.copytree(pathlib.Path(extracted(SCENE)) / "resources", target)
    quoted = target.as_uri().encode()  # file:///…/a%20dir%20with%20spaces%20%25
    assert b"%20" in quoted and b"%25" in quoted
    for location in [quoted, b"file:" + quoted[len(b"file://"):]]:  # file:/… too
        component = instantiate(callbacks=recording_callbacks([]), location=location)
        assert component, location
        library().fmi2FreeInstance(component)


def expect_error(call, *args):
    with pytest.raises(FMICallException) as raised:
        call(*args)
    assert raised.value.status == 3


def test_illegal_call_orders_are_refused_and_the_instance_goes_on():
    unit = Unit(SCENE)
    fmu = unit.fmu
    expect_error(fmu.doStep, 0.0, 0.01)                 # before initialisation
    expect_error(fmu.exitInitializationMode)            # not in initialisation mode
    expect_error(fmu.terminate)
    assert "illegal call sequence" in unit.errors()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    expect_error(fmu.enterInitializationMode)           # twice
    expect_error(fmu.setupExperiment, None, 0.0)        # too late
    unit.set(runnable(SCENE))
    fmu.exitInitializationMode()
    expect_error(fmu.doStep, 0.5, 0.01)                 # not the unit's time
    assert "does not match" in unit.errors()
    expect_error(fmu.doStep, 0.0, -0.01)                # negative step
    expect_error(fmu.cancelStep)                        # nothing to cancel
    expect_error(fmu.getDirectionalDerivative, [unit.vr("fluid2.centroid_y")],
                 [unit.vr("acceleration_x")], [1.0])
    expect_error(unit.set, {"fluid1.density": 2.0})     # fixed parameter after init
    unit.step(0.01)                                     # still usable
    fmu.terminate()
    expect_error(fmu.doStep, 0.01, 0.01)                # after terminate
    fmu.reset()
    unit.time = 0.0
    unit.start(runnable(SCENE))
    unit.step(0.01)
    unit.free(unload=False)


def test_a_percent_in_a_message_arrives_unchanged():
    unit = Unit(SCENE)
    unit.fmu.setupExperiment(startTime=0.0)
    unit.fmu.enterInitializationMode()
    expect_error(unit.set, {"numerics.viscosity": "%s%n%d"})
    assert "'%s%n%d'" in unit.errors(), unit.messages
    unit.free(unload=False)


def test_the_format_handed_to_the_logger_is_percent_s():
    raw = []
    callbacks = recording_callbacks(raw, proxy=False)  # the Python logger sees the format
    assert not instantiate(callbacks=callbacks, name=b"")
    assert raw and all(message == "%s" for _, _, message in raw)


def test_debug_logging_follows_the_categories():
    unit = Unit(SCENE, logging=True)
    unit.start(runnable(SCENE))
    unit.step(0.01)
    assert any(c == "logSolver" for _, c, _ in unit.messages)
    unit.fmu.setDebugLogging(False, [])
    count = len(unit.messages)
    unit.step(0.01)
    assert len(unit.messages) == count
    unit.fmu.setDebugLogging(True, ["logSolver"])
    unit.step(0.01)
    assert len(unit.messages) > count
    expect_error(unit.fmu.setDebugLogging, True, ["logNoSuchThing"])
    unit.free(unload=False)


def test_without_logging_no_debug_message_but_errors_go_out():
    unit = Unit(SCENE, logging=False)
    unit.start(runnable(SCENE))
    unit.step(0.01)
    assert unit.messages == []
    expect_error(unit.fmu.doStep, 3.0, 0.01)
    assert len(unit.messages) == 1 and unit.messages[0][1] == "logStatusError"
    unit.free(unload=False)
