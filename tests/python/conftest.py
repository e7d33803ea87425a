"""Shared helpers of the FMPy tests: where the FMUs are, a manual instance
with a logger that records every message, and coarse settings per scene."""
import ctypes
import shutil
import tempfile
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "target" / "fmu"
SCENES = sorted(p.stem for p in (ROOT / "cases").glob("*.toml"))
CONTRACT_SCENES = ["rising_bubble", "square_droplet", "sessile_droplet",
                   "droplet_spreading", "static_droplet"]

# A spacing per scene at which a short run takes well under a second.
COARSE = {
    "rising_bubble": 0.05,
    "square_droplet": 0.01,
    "static_droplet": 0.05,
    "sessile_droplet": 0.008,
    "droplet_spreading": 0.1,
    "falling_blob": 0.05,
    "two_layers": 0.05,
}


def fmu_path(scene: str) -> str:
    path = FMU_DIR / f"{scene}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `make fmu` first")
    return str(path)


def runnable(scene: str, coarse: bool = True) -> dict:
    """Start values that run `scene` coarse (if asked)."""
    return {"numerics.particle_spacing": COARSE[scene]} if coarse else {}


_extracted = {}


def extracted(scene: str) -> str:
    """The FMU unpacked once per test session."""
    if scene not in _extracted:
        _extracted[scene] = extract(fmu_path(scene), tempfile.mkdtemp(prefix=f"mpldd-{scene}-"))
    return _extracted[scene]


# FMPy's C logger proxy keeps one Python logger for the whole process, so
# every recording instance shares one dispatcher that routes by instance name.
_routes = {}


def _dispatch(_env, name, status, category, message):
    messages = _routes.get(name.decode() if name else "")
    if messages is not None:
        messages.append((status, category.decode(), message.decode(errors="replace")))


def recording_callbacks(messages: list, name: str = "raw", proxy: bool = True) -> fmi2CallbackFunctions:
    """Callbacks whose logger appends (status, category, message) to `messages`
    for the instance called `name`. With `proxy`, FMPy's C proxy formats the
    variadic message first (as a real environment does); without it the Python
    logger sees the format string itself."""
    callbacks = fmi2CallbackFunctions()
    if proxy:
        _routes[name] = messages
        callbacks.logger = fmi2CallbackLoggerTYPE(_dispatch)
        addLoggerProxy(ctypes.byref(callbacks))
    else:
        def logger(_env, _name, status, category, message):
            messages.append((status, category.decode(), message.decode(errors="replace")))
        callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    return callbacks


class Unit:
    """One instance of a scene's FMU, driven by hand."""

    def __init__(self, scene: str, name: str = "instance", logging: bool = False,
                 directory: str | None = None):
        self.scene = scene
        self.description = read_model_description(fmu_path(scene))
        self.variables = {v.name: v for v in self.description.modelVariables}
        self.messages = []
        self.callbacks = recording_callbacks(self.messages, name)
        self.fmu = FMU2Slave(guid=self.description.guid,
                             unzipDirectory=directory or extracted(scene),
                             modelIdentifier="mpldd", instanceName=name)
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging)
        self.time = 0.0

    def vr(self, name: str) -> int:
        return self.variables[name].valueReference

    def set(self, values: dict) -> None:
        for name, value in values.items():
            kind = self.variables[name].type
            vr = [self.vr(name)]
            if kind == "Real":
                self.fmu.setReal(vr, [float(value)])
            elif kind == "Integer":
                self.fmu.setInteger(vr, [int(value)])
            elif kind == "Boolean":
                self.fmu.setBoolean(vr, [bool(value)])
            else:
                self.fmu.setString(vr, [str(value)])

    def get(self, names: list) -> list:
        out = []
        for name in names:
            kind = self.variables[name].type
            vr = [self.vr(name)]
            if kind == "Real":
                out.append(self.fmu.getReal(vr)[0])
            elif kind == "Integer":
                out.append(self.fmu.getInteger(vr)[0])
            elif kind == "Boolean":
                out.append(self.fmu.getBoolean(vr)[0])
            else:
                out.append(self.fmu.getString(vr)[0].decode())
        return out

    def start(self, values: dict | None = None, stop: float | None = None,
              setup: bool = True) -> None:
        if setup:
            self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
        self.fmu.enterInitializationMode()
        self.set(values or {})
        self.fmu.exitInitializationMode()
        self.time = 0.0

    def step(self, h: float) -> int:
        status = self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h
        return status

    def record(self, steps: list, names: list) -> list:
        """Takes the communication steps `steps` and returns `names` after each."""
        values = []
        for h in steps:
            self.step(h)
            values.append(self.get(names))
        return values

    def outputs(self) -> list:
        return [v.name for v in self.description.modelVariables if v.causality == "output"]

    def free(self, unload: bool = True) -> None:
        self.fmu.freeInstance()
        if unload:
            self.fmu.freeLibrary()

    def errors(self) -> str:
        return "\n".join(m for s, _, m in self.messages if s >= 2)


@pytest.fixture
def scratch():
    directory = tempfile.mkdtemp(prefix="mpldd-test-")
    yield Path(directory)
    shutil.rmtree(directory, ignore_errors=True)
