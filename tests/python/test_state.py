"""FMU states: roll back, serialise into another process, refuse corrupt blobs."""
import json
import subprocess
import sys
from pathlib import Path

import pytest
from fmpy.fmi1 import FMICallException

from conftest import Unit, runnable

SCENE = "falling_blob"
NAMES = ["fluid2.centroid_y", "fluid2.velocity_y", "kinetic_energy", "solver.steps"]


def steps(unit: Unit, count: int, h: float = 0.02) -> list:
    return unit.record([h] * count, NAMES)


def test_rolling_back_repeats_the_run_exactly():
    unit = Unit(SCENE)
    unit.start(runnable(SCENE), stop=1.0)
    steps(unit, 3)
    state = unit.fmu.getFMUstate()
    time = unit.time
    first = steps(unit, 5)
    unit.fmu.setFMUstate(state)
    unit.time = time
    assert steps(unit, 5) == first
    # The same state restores again.
    unit.fmu.setFMUstate(state)
    unit.time = time
    assert steps(unit, 5) == first
    unit.fmu.freeFMUstate(state)
    unit.free(unload=False)


def test_rolling_back_a_moving_contact_line_repeats_it_exactly():
    """The contact line's speed, averaged over time for Eq. 13, is part of
    the state: a tilted droplet with hysteresis rolls back bit for bit."""
    scene = "sessile_droplet"
    names = ["fluid2.centroid_x", "fluid2.contact_angle_left", "fluid2.contact_angle_right",
             "solver.steps"]
    unit = Unit(scene)
    unit.start({**runnable(scene), "contact_angle.advancing": 110.0,
                "contact_angle.receding": 70.0, "contact_angle.velocity_scale": 0.05},
               stop=2.0)
    unit.set({"acceleration_x": 0.05})
    unit.record([0.25] * 2, names)
    state = unit.fmu.getFMUstate()
    time = unit.time
    first = unit.record([0.25] * 2, names)
    unit.fmu.setFMUstate(state)
    unit.time = time
    assert unit.record([0.25] * 2, names) == first
    unit.fmu.freeFMUstate(state)
    unit.free(unload=False)


def test_state_of_initialisation_and_input_are_restored():
    unit = Unit(SCENE)
    unit.start(runnable(SCENE), stop=1.0)
    state = unit.fmu.getFMUstate()
    unit.set({"acceleration_x": 5.0})
    steps(unit, 2)
    unit.fmu.setFMUstate(state)
    unit.time = 0.0
    assert unit.get(["acceleration_x", "fluid2.centroid_y"])[0] == 0.0
    unit.fmu.freeFMUstate(state)
    unit.free(unload=False)


CONTINUE = r"""
import json, sys
sys.path.insert(0, sys.argv[1])
from conftest import Unit
unit = Unit("falling_blob", "fresh-process")
unit.fmu.setFMUstate(unit.fmu.deSerializeFMUstate(open(sys.argv[2], "rb").read()))
unit.time = float(sys.argv[3])
record = []
for _ in range(4):
    unit.step(0.02)
    record.append(unit.get(["fluid2.centroid_y", "fluid2.velocity_y", "kinetic_energy", "solver.steps"]))
print(json.dumps(record))
"""


def test_a_state_serialised_here_continues_identically_in_a_fresh_process(scratch):
    unit = Unit(SCENE)
    unit.start(runnable(SCENE), stop=1.0)
    steps(unit, 3)
    blob = unit.fmu.serializeFMUstate(unit.fmu.getFMUstate())
    path = scratch / "state.bin"
    path.write_bytes(bytes(blob))
    here = steps(unit, 4)
    unit.free(unload=False)
    done = subprocess.run([sys.executable, "-c", CONTINUE, str(Path(__file__).parent),
                           str(path), repr(0.06)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    there = json.loads(done.stdout.strip().splitlines()[-1])
    assert there == here


@pytest.mark.parametrize("damage", ["flip a payload byte", "truncate", "foreign", "empty",
                                    "wrong version"])
def test_a_corrupt_or_foreign_blob_is_refused(damage):
    unit = Unit(SCENE)
    unit.start(runnable(SCENE), stop=1.0)
    steps(unit, 1)
    blob = bytearray(unit.fmu.serializeFMUstate(unit.fmu.getFMUstate()))
    if damage == "flip a payload byte":
        blob[len(blob) // 2] ^= 0x40
    elif damage == "truncate":
        blob = blob[: len(blob) - 100]
    elif damage == "foreign":
        blob = bytearray(b"PK\x03\x04" + bytes(range(256)) * 4)
    elif damage == "empty":
        blob = bytearray(b"\0")
    else:
        blob[8] += 1
    with pytest.raises(FMICallException) as raised:
        unit.fmu.deSerializeFMUstate(bytes(blob))
    assert raised.value.status == 3
    assert "serialised state" in unit.errors()
    steps(unit, 1)  # the instance goes on
    unit.free(unload=False)
