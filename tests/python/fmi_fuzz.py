#!/usr/bin/env python3
"""A seeded FMI 2.0 Co-Simulation fuzzer for the mpldd FMUs.

It drives the unit's binary through ctypes with random mixes of legal and
illegal calls, checks every call against oracles taken from the FMI 2.0
standard and from docs/fmu.md, and runs the sequences in child processes
so that a hang or a crash is a finding rather than the end of the run.

Run it as a script (prints a report; exit status 1 when it found something):

    .venv/bin/python tests/python/fmi_fuzz.py [--sequences N] [--seed S]
        [--fmus DIR] [--deadline SECONDS] [--workers 2] [--out DIR]

or through pytest (tests/python/test_fmi_fuzz.py). Environment variables:

    MPLDD_FUZZ_SEED       base seed (default DEFAULT_SEED)
    MPLDD_FUZZ_SEQUENCES  number of sequences (default DEFAULT_SEQUENCES)
    MPLDD_FUZZ_FMUS       directory of the *.fmu (default ROOT/target/fmu)
    MPLDD_FUZZ_DEADLINE   per-call deadline in seconds (default 20)
    MPLDD_FUZZ_WORKERS    parallel children (default 2)
    MPLDD_FUZZ_OUT        where replay scripts are written (default a temp dir)
    MPLDD_FUZZ_MINIMIZE   seconds spent shrinking each finding's replay (default 10; 0 = off)

How it works
------------
* Every call is one line of Python (see HELPERS) that the child executes with
  exec(); the replay printed for a finding is the same lines behind the same
  HELPERS, so a replay is exactly what ran.
* Sequence `i` of base seed `s` is generated online from random.Random(f"{s}/{i}")
  and the results of the calls so far; the unit is deterministic, so (s, i)
  reproduces it, and the replay reproduces it without the fuzzer.
* A child reports each call to the parent before and after it (JSON lines on a
  pipe). The parent enforces the per-call deadline and resource limits, kills
  a hung or crashed child, records the calls up to the failure and starts a new
  child at the next sequence.
* Findings are deduplicated by (kind, function); each distinct one is shrunk
  (delta debugging, bounded in time) to a short replay. A kind gets a suffix
  when the sequence did something of note first: [after-free], [double-free],
  [stale-state] (the master's undefined behaviour), [crafted-state] (a state
  restored from a blob with a recomputed checksum), [reloaded-state] / [foreign-state] (an
  fmi2SetFMUstate of a blob serialised from a state that fmi2DeSerializeFMUstate
  had overwritten / by another instance: what the model expects afterwards rests
  on that path), [effect-off] (a parameter of an effect switched off).

Oracles (each checked per call; the source is in a comment where it is coded)
------------------------------------------------------------------------------
FMI 2.0 standard:
  illegal-status           a status outside fmi2OK..fmi2Fatal (no fmi2Pending: not asynchronous)
  dostep-accepts-*         fmi2DoStep with h <= 0, non-finite h, a t other than the unit's
                           time (or past the stop time, docs) returns fmi2OK/fmi2Warning
  status-kind-accepted     fmi2Get*Status with a kind that type does not have returns fmi2OK
  get/set-accepts-invalid  an unknown value reference, one of another type, an output or a
                           parameter while stepping, a NULL array, accepted
  boolean-not-0-1, null-string, wrong-version, wrong-types-platform, log-category-undeclared,
  log-wrong-instance-name, status-without-log-message (fmi2Warning/Error/Fatal without a
  message), start-value-mismatch, last-successful-time-wrong, serialize-small-buffer-accepted,
  state-null-accepted, call-after-free-accepted (fmi2DoStep on a freed instance returns fmi2OK)
docs/fmu.md:
  illegal-call-accepted    a call outside the state table's states not refused with fmi2Error
  failed-set-changed-value a set that returned fmi2Error changed a value ("changes nothing")
  value-changed / set-value-not-read-back   a value differs from what was set or read, and
                           no call since may change it
  restore-mismatch         after fmi2SetFMUstate, values (or the run that follows) differ from
                           what the state held ("continues from it bit for bit")
  nondeterministic-run     the same parameters and calls gave other outputs in one sequence
  exit-accepts-invalid-parameter, nonfinite-parameter-after-init,
  parameter-out-of-bounds-after-init   the end of initialisation lets a NaN, an infinity or a
                           value outside the XML bounds through (or advancing < receding)
  nan-output               an output (or, after initialisation, a calculated parameter) reads NaN
  corrupt-blob-accepted    a damaged serialised state not refused with fmi2Error
  instantiate-accepts-invalid / -refuses-valid / -refusal-not-logged   the listed cases
  terminated-status-after-discard, last-successful-time-out-of-range   after fmi2Discard
  debug-logging-accepts-unknown, log-format ("%s"), log-category-disabled
  unsupported-call-accepted
The process (parent): crash (the child died in the call), timeout (no return within the
deadline), resource-threads / resource-memory (beyond MAX_THREADS / MAX_RSS_MIB).
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import random
import struct
import sys
import time
import traceback
from pathlib import Path

# The children import little (they are restarted after every crash and every
# hostile sequence); the parent's modules are imported where they are used.

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
DEFAULT_FMUS = ROOT / "target" / "fmu"
DEFAULT_SEED = 20240917
DEFAULT_SEQUENCES = 2000
DEFAULT_DEADLINE = 20.0
DEFAULT_WORKERS = 2
DEFAULT_MINIMIZE = 10.0
# Resource limits of a child (a call beyond them is a finding, like a hang).
MAX_RSS_MIB = 3072
MAX_THREADS = 256
ADDRESS_SPACE_GIB = 8

# A spacing per scene at which a short run takes milliseconds: conftest.COARSE,
# plus the 2 mm drop (at 1 mm, 120 points).
COARSE = {
    "rising_bubble": 0.05,
    "square_droplet": 0.01,
    "static_droplet": 0.05,
    "sessile_droplet": 0.008,
    "droplet_spreading": 0.1,
    "falling_blob": 0.05,
    "two_layers": 0.05,
    "droplet_spreading_2mm": 0.001,
}
# Communication steps are drawn from [H_LOW, H_HIGH] times this per scene (the
# 2 mm drop's capillary time step is short: its steps cost about 20x more).
H_SCALE = {"droplet_spreading_2mm": 0.1}
H_LOW, H_HIGH = 2e-4, 8e-3

STATUS_NAMES = {0: "fmi2OK", 1: "fmi2Warning", 2: "fmi2Discard", 3: "fmi2Error",
                4: "fmi2Fatal", 5: "fmi2Pending"}
OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4
INT_MIN, INT_MAX = -2**31, 2**31 - 1
F64_MAX = 1.7976931348623157e308

# ---------------------------------------------------------------------------
# HELPERS: the source every call line runs against, in the fuzzer's children
# and in every replay. `lib` is the unit's binary; c, st, blob and size hold a
# sequence's instances, FMU states, serialised states and their sizes.
# ---------------------------------------------------------------------------
HELPERS = r'''
import ctypes, hashlib, math, struct
from collections import defaultdict
P, I, D, Z, U = ctypes.c_void_p, ctypes.c_int, ctypes.c_double, ctypes.c_size_t, ctypes.c_uint
SIG = {
    "fmi2GetTypesPlatform": (P, []), "fmi2GetVersion": (P, []),
    "fmi2Instantiate": (P, [P, I, P, P, P, I, I]), "fmi2FreeInstance": (None, [P]),
    "fmi2SetDebugLogging": (I, [P, I, Z, P]), "fmi2SetupExperiment": (I, [P, I, D, D, I, D]),
    "fmi2EnterInitializationMode": (I, [P]), "fmi2ExitInitializationMode": (I, [P]),
    "fmi2Terminate": (I, [P]), "fmi2Reset": (I, [P]), "fmi2CancelStep": (I, [P]),
    "fmi2GetReal": (I, [P, P, Z, P]), "fmi2GetInteger": (I, [P, P, Z, P]),
    "fmi2GetBoolean": (I, [P, P, Z, P]), "fmi2GetString": (I, [P, P, Z, P]),
    "fmi2SetReal": (I, [P, P, Z, P]), "fmi2SetInteger": (I, [P, P, Z, P]),
    "fmi2SetBoolean": (I, [P, P, Z, P]), "fmi2SetString": (I, [P, P, Z, P]),
    "fmi2GetFMUstate": (I, [P, P]), "fmi2SetFMUstate": (I, [P, P]), "fmi2FreeFMUstate": (I, [P, P]),
    "fmi2SerializedFMUstateSize": (I, [P, P, P]), "fmi2SerializeFMUstate": (I, [P, P, P, Z]),
    "fmi2DeSerializeFMUstate": (I, [P, P, Z, P]),
    "fmi2GetDirectionalDerivative": (I, [P, P, Z, P, Z, P, P]),
    "fmi2SetRealInputDerivatives": (I, [P, P, Z, P, P]),
    "fmi2GetRealOutputDerivatives": (I, [P, P, Z, P, P]),
    "fmi2DoStep": (I, [P, D, D, I]),
    "fmi2GetStatus": (I, [P, I, P]), "fmi2GetRealStatus": (I, [P, I, P]),
    "fmi2GetIntegerStatus": (I, [P, I, P]), "fmi2GetBooleanStatus": (I, [P, I, P]),
    "fmi2GetStringStatus": (I, [P, I, P]),
}
def bind(lib):
    for name, (restype, argtypes) in SIG.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = restype, argtypes
    return lib
STATUS = {0: "fmi2OK", 1: "fmi2Warning", 2: "fmi2Discard", 3: "fmi2Error", 4: "fmi2Fatal", 5: "fmi2Pending"}
LOGS, VERBOSE = [], False
def _text(p):
    return ctypes.string_at(p).decode("utf-8", "replace") if p else None
# The unit calls logger(env, name, status, category, "%s", message): six
# arguments of a variadic call, read here as fixed ones (as x86-64 allows).
LOGGER = ctypes.CFUNCTYPE(None, P, P, I, P, P, P)
def _log(env, name, status, category, fmt, message):
    f = ctypes.string_at(fmt) if fmt else None
    text = _text(message) if f == b"%s" else None  # only "%s" has one string argument
    LOGS.append((_text(name), status, _text(category), f, text))
    if VERBOSE:
        print(f"      log {STATUS.get(status, status)} {_text(category)}: "
              f"{(text if text is not None else 'format %r' % f)[:500]}")
logger = LOGGER(_log)
class Callbacks(ctypes.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", P), ("freeMemory", P),
                ("stepFinished", P), ("componentEnvironment", P)]
cb = Callbacks(logger, None, None, None, None)
cb_nolog = Callbacks()  # logger NULL
c, st, blob, size = defaultdict(lambda: None), defaultdict(P), defaultdict(bytes), defaultdict(int)
_s, _out = None, None
def fbits(b):
    return struct.unpack("<d", struct.pack("<Q", b))[0]
def vrs(*x): return (U * len(x))(*x)
def reals(*x): return (D * len(x))(*x)
def ints(*x): return (I * len(x))(*x)
def strs(*x): return (ctypes.c_char_p * len(x))(*x)
OUT = {"fmi2GetReal": D, "fmi2GetInteger": I, "fmi2GetBoolean": I, "fmi2GetString": ctypes.c_char_p,
       "fmi2GetStatus": I, "fmi2GetRealStatus": D, "fmi2GetIntegerStatus": I,
       "fmi2GetBooleanStatus": I, "fmi2GetStringStatus": ctypes.c_char_p}
def call(name, *args):
    global _s, _out
    _s, _out = getattr(lib, name)(*args), None
    if VERBOSE:
        print(f"  {name} -> {STATUS.get(_s, _s)}")
    return _s
def inst(slot, name, kind, guid, location, callbacks, visible, logging):
    global _s, _out
    c[slot] = lib.fmi2Instantiate(name, kind, guid, location, callbacks, visible, logging)
    _s, _out = None, [c[slot] is not None]
    if VERBOSE:
        print(f"  fmi2Instantiate -> {'an instance' if c[slot] else 'NULL'}")
def free(slot):
    global _s, _out
    lib.fmi2FreeInstance(c[slot])
    _s, _out = None, None
    if VERBOSE:
        print("  fmi2FreeInstance")
def get(name, comp, refs, n, null_out=False):
    """A getter of n values at the value references `refs` (None: a NULL array)."""
    global _out
    out = None if null_out else (OUT[name] * max(n, 1))()
    call(name, comp, vrs(*refs) if refs is not None else None, n, out)
    _out = list(out)[:n] if (_s == 0 and out is not None) else None
    if VERBOSE and _out is not None:
        print(f"      = {_out}")
def status(name, comp, kind, null_out=False):
    global _out
    out = None if null_out else OUT[name]()
    call(name, comp, kind, None if null_out else ctypes.byref(out))
    _out = [out.value] if (_s == 0 and out is not None) else None
    if VERBOSE and _out is not None:
        print(f"      = {_out}")
def state_size(comp, k, null_out=False):
    global _out
    z = Z(0)
    call("fmi2SerializedFMUstateSize", comp, st[k], None if null_out else ctypes.byref(z))
    if _s == 0:
        size[k] = z.value
    _out = [z.value]
def serialize(comp, k, j, n, null_buf=False):
    buf = None if null_buf else ctypes.create_string_buffer(max(n, 1))
    call("fmi2SerializeFMUstate", comp, st[k], buf, n)
    if _s == 0 and buf is not None:
        blob[j] = buf.raw[:min(n, size[k] or n)]
HEADER = 8 + 4 + 64 + 8
def mutate(data, ops):
    """A copy of `data` changed by `ops` (positions are taken modulo the length)."""
    data = bytearray(data)
    for op in ops:
        if op[0] == "flip" and data:
            data[op[1] % len(data)] ^= op[2] or 1
        elif op[0] == "set" and data:
            data[op[1] % len(data)] = op[2] & 255
        elif op[0] == "trunc":
            data = data[:max(0, min(op[1], len(data) - 1))]
        elif op[0] == "append":
            data += bytes.fromhex(op[1])
        elif op[0] == "literal":
            data = bytearray(bytes.fromhex(op[1]))
        elif op[0] == "foreign":
            data = bytearray(b"PK\x03\x04" + bytes(range(256)) * 4)
        elif op[0] == "payload" and len(data) > HEADER + 32:  # a byte inside the payload
            data[HEADER + op[1] % (len(data) - HEADER - 32)] ^= op[2] or 1
        elif op[0] == "fix" and len(data) >= HEADER + 32:  # length and checksum made to agree
            payload = bytes(data[HEADER:len(data) - 32])
            data = data[:76] + len(payload).to_bytes(8, "little") + payload + hashlib.sha256(payload).digest()
    return bytes(data)
def deserialize(comp, j, k, ops=(), null_ptr=False, null_data=False):
    data = mutate(blob[j], ops)
    call("fmi2DeSerializeFMUstate", comp, None if null_data else data, len(data),
         None if null_ptr else ctypes.byref(st[k]))
def platform(name):
    global _s, _out
    p = getattr(lib, name)()
    _s, _out = None, [ctypes.string_at(p) if p else None]
    if VERBOSE:
        print(f"  {name} -> {_out[0]!r}")
def pct(location):
    """`location` with every character of its path percent-encoded."""
    head, _, path = location.partition(b"://")
    return head + b"://" + b"".join(b"%%%02X" % ch if ch != ord("/") else b"/" for ch in path)
'''

# The replay's own beginning: unpack the FMU, load its binary, then HELPERS.
REPLAY_PRELUDE = '''#!/usr/bin/env python3
# Replay of an mpldd FMI fuzzer finding: {kind} in {function}
# {detail}
# From seed {seed}, sequence {index} ({calls} of its {total} calls kept).
# Run: python this_file.py [FMU_DIR]   (needs only the standard library){warning}
import pathlib, sys, tempfile, zipfile
FMUS = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else {fmus!r})
SCENE = {scene!r}
_unpacked = {{}}
def res_of(scene):
    """The file URI of `scene`'s unpacked resources folder."""
    if scene not in _unpacked:
        d = pathlib.Path(tempfile.mkdtemp(prefix="mpldd-replay-"))
        zipfile.ZipFile(FMUS / f"{{scene}}.fmu").extractall(d)
        _unpacked[scene] = d
    return (_unpacked[scene] / "resources").as_uri().encode()
RES = res_of(SCENE)
'''
REPLAY_LOAD = '''lib = bind(ctypes.CDLL(str(_unpacked[SCENE] / "binaries" / "linux64" / "mpldd.so")))
VERBOSE = True
'''

# ---------------------------------------------------------------------------
# Scenes: what a modelDescription.xml says.
# ---------------------------------------------------------------------------


class Var:
    __slots__ = ("name", "vr", "type", "causality", "variability", "start", "min", "max")

    def __init__(self, **kw):
        for k, v in kw.items():
            setattr(self, k, v)

    @property
    def settable(self):
        return self.causality in ("parameter", "input")


def _start(kind, text):
    if text is None:
        return None
    if kind == "Real":
        return float(text)
    if kind == "Integer":
        return int(text)
    if kind == "Boolean":
        return text.strip().lower() in ("true", "1")
    return text


class Scene:
    def __init__(self, name: str, fmu: Path, directory: Path, spec: dict = None):
        self.name, self.fmu, self.dir = name, Path(fmu), Path(directory)
        if spec is not None:  # as the parent read it
            self.__dict__.update({k: v for k, v in spec.items() if k != "vars"})
            self.vars = [Var(**v) for v in spec["vars"]]
            self._index()
            return
        import xml.etree.ElementTree as ET
        root = ET.parse(self.dir / "modelDescription.xml").getroot()
        self.guid = root.get("guid")
        self.categories = [c.get("name") for c in root.iter("Category")]
        experiment = root.find("DefaultExperiment")
        self.step = float(experiment.get("stepSize", "0.01")) if experiment is not None else 0.01
        self.stop_time = float(experiment.get("stopTime", "1")) if experiment is not None else 1.0
        self.vars = []
        for sv in root.iter("ScalarVariable"):
            typed = next(ch for ch in sv if ch.tag in ("Real", "Integer", "Boolean", "String"))
            lo, hi = typed.get("min"), typed.get("max")
            conv = float if typed.tag == "Real" else int
            self.vars.append(Var(name=sv.get("name"), vr=int(sv.get("valueReference")),
                                 type=typed.tag, causality=sv.get("causality", "local"),
                                 variability=sv.get("variability", "continuous"),
                                 start=_start(typed.tag, typed.get("start")),
                                 min=conv(lo) if lo is not None else None,
                                 max=conv(hi) if hi is not None else None))
        self.coarse = COARSE.get(name)
        self.h_scale = H_SCALE.get(name, 1.0)
        self.digest = hashlib.sha256((self.dir / "binaries" / "linux64" / "mpldd.so").read_bytes()).hexdigest()
        self._index()

    def _index(self):
        self.by_vr = {v.vr: v for v in self.vars}
        self.by_name = {v.name: v for v in self.vars}
        self.res = (self.dir / "resources").as_uri().encode()
        self.binary = self.dir / "binaries" / "linux64" / "mpldd.so"

    def spec(self) -> dict:
        return {"guid": self.guid, "categories": self.categories, "step": self.step,
                "stop_time": self.stop_time, "coarse": self.coarse, "h_scale": self.h_scale,
                "digest": self.digest, "vars": [{k: getattr(v, k) for k in Var.__slots__} for v in self.vars]}

    def of(self, kind, causalities=None):
        return [v for v in self.vars if v.type == kind and (causalities is None or v.causality in causalities)]


def fmu_files(fmus: Path) -> list:
    files = sorted(Path(fmus).glob("*.fmu"))
    if not files:
        raise FileNotFoundError(f"no *.fmu in {fmus} (run `make fmu`, or set MPLDD_FUZZ_FMUS)")
    return files


def unpack_all(fmus: Path, into: Path) -> dict:
    """Unpacks every FMU of `fmus` under `into`; {scene: directory}."""
    import zipfile
    out = {}
    for f in fmu_files(fmus):
        d = Path(into) / f.stem
        if not (d / "modelDescription.xml").exists():
            zipfile.ZipFile(f).extractall(d)
        out[f.stem] = str(d)
    return out


# ---------------------------------------------------------------------------
# Literals of the call lines.
# ---------------------------------------------------------------------------


def F(x: float) -> str:
    if math.isnan(x):
        bits = struct.unpack("<Q", struct.pack("<d", x))[0]
        return "math.nan" if bits == 0x7FF8000000000000 else f"fbits({bits:#x})"
    if math.isinf(x):
        return "math.inf" if x > 0 else "-math.inf"
    return repr(float(x))


def Bts(b) -> str:
    if b is None:
        return "None"
    if len(b) > 64 and len(set(b)) == 1:
        return f"{bytes(b[:1])!r} * {len(b)}"
    return repr(bytes(b))


def nanbits(bits):
    return struct.unpack("<d", struct.pack("<Q", bits))[0]


REAL_EDGES = [math.nan, nanbits(0xFFF8000000000000), nanbits(0x7FF0000000000001), math.inf, -math.inf,
              0.0, -0.0, 5e-324, 2.2250738585072014e-308, 1e-300, 1e300, F64_MAX, -F64_MAX, -1.0,
              1.0, 1e-12, -1e-12, -5e-324]
INT_EDGES = [INT_MIN, INT_MAX, -1, 0, 1, 2, 3, 7, 1000, 100000, INT_MIN + 1, INT_MAX - 1]
# Values of numerics.threads in ordinary sequences (huge ones only where asked for).
THREADS = [0, 1, 2, 3, 4, -1, INT_MIN]
BOOL_VALUES = [0, 1, 1, 0, 2, -1, 255, INT_MIN, INT_MAX]
KEYWORDS = {
    "numerics.viscosity": ["explicit", "implicit"],
    "numerics.laplacian": ["ldd", "corrected"],
    "numerics.seeding": ["conforming", "lattice"],
    "numerics.viscous_stress": ["laplacian", "full"],
    "surface_tension.model": ["jump", "csf"],
    "surface_tension.initial_guess": ["young_laplace", "none", "printed"],
    "surface_tension.curvature": ["circle", "height", "divergence"],
    "output.vtk_dir": ["", "vtk", "deeper/vtk/dir"],
}
HOSTILE_STRINGS = [b"", b"%n%s%x%p%n", b"A" * 100000, b"\xff\xfe\xc0\x80", b"\xed\xa0\x80",
                   b" implicit ", b"\t", "\u00e9t\u00e9".encode(), b"IMPLICIT", b"none\x1f",
                   b"/proc/mpldd-nowhere", b"/dev/null/x", None]
BAD_VRS = [0, 5, 99, 124, 999, 2**31, 2**32 - 1]
STATUS_FUNCS = ["fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
                "fmi2GetBooleanStatus", "fmi2GetStringStatus"]
GETTER = {"Real": "fmi2GetReal", "Integer": "fmi2GetInteger", "Boolean": "fmi2GetBoolean",
          "String": "fmi2GetString"}
SETTER = {"Real": "fmi2SetReal", "Integer": "fmi2SetInteger", "Boolean": "fmi2SetBoolean",
          "String": "fmi2SetString"}
NULL_STRING = "\x00NULL"  # a NULL fmi2String in a setter's values (info)
PACK = {"Real": "reals", "Integer": "ints", "Boolean": "ints", "String": "strs"}

# ---------------------------------------------------------------------------
# The model of one instance and the oracles.
# ---------------------------------------------------------------------------

INST, INIT, SC, SF, TERM, ERR = ("Instantiated", "InitializationMode", "StepComplete",
                                 "StepFailed", "Terminated", "Error")
SC_OR_ERR = "StepComplete or Error"  # after fmi2DoStep refused or failed: not known yet
ALL_STATES = {INST, INIT, SC, SF, TERM, ERR}
# docs/fmu.md, "State machine": the states in which a call is legal; any other
# call "is refused with fmi2Error ... and changes nothing". FreeFMUstate is not
# in the table; it frees in any state.
LEGAL = {
    "fmi2SetDebugLogging": ALL_STATES, "fmi2Reset": ALL_STATES,
    "fmi2GetFMUstate": ALL_STATES, "fmi2SetFMUstate": ALL_STATES, "fmi2FreeFMUstate": ALL_STATES,
    "fmi2SerializedFMUstateSize": ALL_STATES, "fmi2SerializeFMUstate": ALL_STATES,
    "fmi2DeSerializeFMUstate": ALL_STATES,
    "fmi2SetupExperiment": {INST}, "fmi2EnterInitializationMode": {INST},
    "fmi2ExitInitializationMode": {INIT},
    **{g: {INIT, SC, SF, TERM, ERR} for g in GETTER.values()},
    **{s: {INST, INIT, SC} for s in SETTER.values()},
    "fmi2DoStep": {SC}, "fmi2Terminate": {SC, SF},
    **{s: {SC, SF, TERM} for s in STATUS_FUNCS},
    "fmi2CancelStep": set(),
    # "refused as unsupported; the XML says so"
    "fmi2GetDirectionalDerivative": set(), "fmi2SetRealInputDerivatives": set(),
    "fmi2GetRealOutputDerivatives": set(),
}
DEBUG_CATEGORIES = ["logEvents", "logSolver"]
STATUS_CATEGORIES = ["logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal"]
CATEGORY_OF_STATUS = {WARNING: "logStatusWarning", DISCARD: "logStatusDiscard",
                      ERROR: "logStatusError", FATAL: "logStatusFatal"}
# Unicode White_Space, what Rust's str::trim removes.
_WS = "\t\n\x0b\x0c\r \x85\xa0\u1680" + "".join(chr(c) for c in range(0x2000, 0x200B)) + \
      "\u2028\u2029\u202f\u205f\u3000"


def same(kind, read, expected):
    if kind == "Real":
        return read == expected or (read != read and expected != expected)
    if kind == "Boolean":
        return bool(read) == bool(expected)
    if kind == "String":
        return expected is None or read in (expected, expected.strip(_WS), expected.strip())
    return read == expected


def show(kind, value):
    if kind == "Real" and isinstance(value, float):
        return F(value).replace("math.", "")
    if kind == "String" and isinstance(value, str) and len(value) > 40:
        return repr(value[:20] + f"...({len(value)} chars)")
    return repr(value)


def effect_of(name):
    """The effects.* switch a variable belongs to (None: always in force)."""
    if name == "sigma" or name.startswith("surface_tension."):
        return "effects.surface_tension"
    if name.startswith("contact_angle."):
        return "effects.contact_angle"
    return None


class Exp:
    """What a variable is expected to read: value, why (start, set, read,
    restore), the call that said so, and failed sets that touched it since."""
    __slots__ = ("value", "why", "at", "failed")

    def __init__(self, value, why, at, failed=()):
        self.value, self.why, self.at, self.failed = value, why, at, failed


class Slot:
    """What the fuzzer knows of one instance. None means unknown."""

    def __init__(self, scene):
        self.scene = scene
        self.state = "NotCreated"
        self.name = None
        self.fresh(None)
        self.debug = None
        self.tainted = False

    def fresh(self, at):
        """As after fmi2Instantiate or fmi2Reset: start values, time 0, no stop."""
        self.time, self.start, self.stop = 0.0, 0.0, None
        self.init_passed = False
        self.discarded = None
        self.expect = {v.vr: Exp(v.start, "start", at) for v in self.scene.vars
                       if v.settable and v.start is not None}
        self.lineage = None
        self.failed_sets = ()
        self.restored = False  # the run continues from an fmi2SetFMUstate

    def snapshot(self):
        return {"scene": self.scene.name, "state": self.state, "time": self.time, "start": self.start,
                "stop": self.stop, "init_passed": self.init_passed, "discarded": self.discarded,
                "expect": dict(self.expect), "lineage": self.lineage, "failed_sets": self.failed_sets,
                "tainted": self.tainted, "restored": self.restored}

    def restore(self, snap, at):
        for k in ("state", "time", "start", "stop", "init_passed", "discarded", "lineage",
                  "failed_sets", "tainted"):
            setattr(self, k, snap[k])
        self.restored = True
        self.expect = {vr: Exp(e.value, "restore", at, e.failed) for vr, e in snap["expect"].items()}

    def unknown(self):
        self.state = self.time = self.init_passed = self.lineage = None
        self.stop = "unknown"
        self.expect = {}
        self.discarded = None

    @property
    def live(self):
        return self.state not in ("NotCreated", "Null", "Freed")

    def params_key(self):
        """The parameters (and inputs) as the run starts, if all known."""
        items = []
        for v in self.scene.vars:
            if v.settable:
                e = self.expect.get(v.vr)
                if e is None:
                    return None
                items.append((v.vr, F(e.value) if v.type == "Real" else repr(e.value)))
        return (tuple(items), F(self.start))


class StateRef:
    """An FMU state the fuzzer holds: the snapshot of the model when it was
    taken (None: unknown content), whether it is freed, crafted, or was
    overwritten by fmi2DeSerializeFMUstate (reloaded)."""

    def __init__(self, snap, crafted=False, owner=None):
        self.snap, self.freed, self.crafted, self.reloaded = snap, False, crafted, False
        self.owner = owner  # the instance slot that made it
        # Its content came through a serialisation of note: "reloaded-state" (of a
        # state a DeSerialize had overwritten) or "foreign-state" (by another instance).
        self.suspect = None


class Finding(dict):
    pass


class Model:
    """Tracks every instance slot, FMU state and blob of a sequence; `apply`
    updates it with a call's result and returns the oracles' findings."""

    def __init__(self, scenes: dict, scene: Scene):
        self.scenes, self.scene = scenes, scene
        self.slots = {}
        self.states = {}  # st slot -> StateRef or None (NULL)
        self.blobs = {}  # blob slot -> (snap or None, valid: bool)
        self.observed = {}  # (lineage, vr) -> value
        self.poisoned = False  # a hostile call ran: the process is suspect afterwards
        self.seen = set()

    def slot(self, k):
        if k not in self.slots:
            self.slots[k] = Slot(self.scene)
        return self.slots[k]

    # Tags: hostile calls whose crash says more about the master than the unit.
    def pre(self, call):
        i, fn, tags = call["i"], call["fn"], []
        k = i.get("slot")
        if k is not None and k in self.slots and self.slots[k].state == "Freed" and fn != "fmi2Instantiate":
            tags.append("double-free" if fn == "fmi2FreeInstance" else "after-free")
        for key in ("st", "into"):
            ref = self.states.get(i.get(key)) if i.get(key) is not None else None
            if ref is not None and ref.freed and not i.get("null_ptr"):
                tags.append("stale-state")
        if fn == "fmi2DeSerializeFMUstate" and any(op[0] == "fix" for op in i.get("ops", ())):
            tags.append("crafted-blob")
        if fn in ("fmi2SerializeFMUstate", "fmi2SerializedFMUstateSize"):
            ref = self.states.get(i.get("st"))
            if ref is not None and ref.reloaded:
                tags.append("serializes-reloaded")  # a state that a DeSerialize overwrote
        if fn in ("fmi2SerializeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SetFMUstate", "fmi2FreeFMUstate"):
            ref = self.states.get(i.get("st"))
            if ref is not None and ref.owner is not None and ref.owner != k:
                tags.append("other-instance")  # another instance's FMU state (FMI 2.0 ties a state to its instance)
        if fn == "fmi2SetFMUstate":
            ref = self.states.get(i.get("st"))
            if ref is not None and ref.suspect:
                tags.append(ref.suspect)  # what the model expects from here on rests on that path
            if ref is not None and ref.crafted:
                tags.append("crafted-state")
        if fn == "stateAlias":
            tags.append("alias")
        if tags:
            self.poisoned = self.poisoned or bool(set(tags) & {"double-free", "after-free", "stale-state"})
        return tags

    def apply(self, at, call, status, out, logs):
        fn, i = call["fn"], call["i"]
        found = []

        def finding(kind, detail):
            found.append(Finding(kind=kind, function=fn, detail=detail, call=at))

        k = i.get("slot")
        s = (self.slot(k) if fn == "fmi2Instantiate" else self.slots.get(k)) if k is not None else None
        before = s.state if s is not None else None
        self._logs = logs
        # FMI 2.0, 2.1.3: a function returns an fmi2Status (0..5); fmi2Pending only
        # from an asynchronous fmi2DoStep, which the XML rules out (canRunAsynchronuously=false).
        if status is not None and status not in (OK, WARNING, DISCARD, ERROR, FATAL):
            finding("illegal-status", f"returned {status}, not an fmi2Status of a synchronous unit")
        if s is not None and s.live and fn != "fmi2Instantiate":
            self._check_logs(s, fn, status, logs, finding)
        handler = getattr(self, "_" + fn, None)
        if handler is not None:
            handler(at, call, i, s, status, out, finding)
        # docs/fmu.md, "State machine": a call outside its states "is refused with fmi2Error".
        if (s is not None and before in ALL_STATES and fn in LEGAL and before not in LEGAL[fn]
                and status is not None and status != ERROR):
            finding("illegal-call-accepted",
                    f"{fn} in state {before} returned {STATUS_NAMES.get(status, status)}; "
                    f"docs/fmu.md: legal only in {sorted(LEGAL[fn]) or 'no state'}, else fmi2Error")
        # One finding per kind and call (the first, with a count of the others).
        first = {}
        for f in found:
            if f["kind"] in first:
                first[f["kind"]]["more"] = first[f["kind"]].get("more", 0) + 1
            else:
                first[f["kind"]] = f
        for f in first.values():
            if f.get("more"):
                f["detail"] += f" (and {f.pop('more')} more in this call)"
        return list(first.values())

    def effect_off(self, s, v):
        """Whether `v` belongs to an effect that its switch has turned off."""
        switch = effect_of(v.name)
        if switch is None or switch not in self.scene.by_name:
            return False
        e = s.expect.get(self.scene.by_name[switch].vr)
        return e is not None and not bool(e.value)

    # -- logging -----------------------------------------------------------
    def _check_logs(self, s, fn, status, logs, finding):
        declared = set(self.scene.categories)
        for name, st, category, fmt, text in logs:
            if fmt != b"%s":
                # docs/fmu.md, "Logging": the format is "%s" and the text its one argument.
                finding("log-format", f"logger called with format {fmt!r}, not '%s'")
            if category not in declared:
                # FMI 2.0, 2.2.4: categories are those of <LogCategories>.
                finding("log-category-undeclared", f"category {category!r} is not declared: {text!r}")
            if st not in (OK, WARNING, DISCARD, ERROR, FATAL):
                finding("log-status", f"logger called with status {st}")
            if s.name is not None and name != s.name:
                # FMI 2.0, 2.1.5: instanceName is the name given to fmi2Instantiate.
                finding("log-wrong-instance-name", f"message of {s.name!r} names {name!r}: {text!r}")
            if s.debug is not None and category in s.debug and not s.debug[category]:
                # docs/fmu.md, "Logging": a category switched off sends nothing.
                finding("log-category-disabled", f"message under {category} while it is off: {text!r}")
        # FMI 2.0, 2.1.3: with fmi2Warning, fmi2Error, fmi2Fatal "function logger
        # was called" (unless the master switched that category off); with
        # fmi2Discard only in debug mode, and docs/fmu.md: a discarded step logs
        # under logStatusDiscard.
        discard_needs_log = fn == "fmi2DoStep" or (s.debug is not None and s.debug.get("logEvents"))
        if (status in CATEGORY_OF_STATUS and not logs and s.debug is not None
                and (status != DISCARD or discard_needs_log)
                and s.debug.get(CATEGORY_OF_STATUS[status], False)):
            finding("status-without-log-message",
                    f"returned {STATUS_NAMES[status]} without a log message")

    # -- instances ---------------------------------------------------------
    def _fmi2Instantiate(self, at, call, i, s, status, out, finding):
        created = bool(out and out[0])
        if i["valid"] and not created:
            # docs/fmu.md, "fmi2Instantiate returns NULL ... for" only the listed cases.
            finding("instantiate-refuses-valid", f"returned NULL for valid arguments ({i['note']})")
        if not i["valid"] and created:
            finding("instantiate-accepts-invalid", f"returned an instance for {', '.join(i['why'])}")
        if not i["valid"] and not created and i["logger"] and not any(l[1] == ERROR for l in self._logs):
            # docs/fmu.md: "fmi2Instantiate returns NULL, with a log line where a logger exists".
            finding("instantiate-refusal-not-logged", f"NULL for {', '.join(i['why'])} without an error message")
        if created:
            s.state = INST
            s.name = i.get("name")
            s.fresh(at)
            s.tainted = False
            lo = i.get("logging")
            s.debug = None if lo not in (0, 1) else {**{c: bool(lo) for c in DEBUG_CATEGORIES},
                                                     **{c: True for c in STATUS_CATEGORIES}}
        else:
            s.state = "Null"
            s.name = None

    def _fmi2FreeInstance(self, at, call, i, s, status, out, finding):
        if s is not None and s.live:
            s.state = "Freed"
            s.name = None
            # FMI 2.0, 2.1.5: fmi2FreeInstance frees all memory the FMU allocated for
            # the instance: its FMU states too (the caller's pointers now dangle).
            for ref in self.states.values():
                if ref is not None and ref.owner == i.get("slot"):
                    ref.freed = True

    def _fmi2GetTypesPlatform(self, at, call, i, s, status, out, finding):
        if out != [b"default"]:  # FMI 2.0, 2.1.4: "default"
            finding("wrong-types-platform", f"returned {out!r}, not 'default'")

    def _fmi2GetVersion(self, at, call, i, s, status, out, finding):
        if out != [b"2.0"]:  # FMI 2.0, 2.1.4: "2.0"
            finding("wrong-version", f"returned {out!r}, not '2.0'")

    def _fmi2SetDebugLogging(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        names, on = i["cats"], i["on"]
        declared = set(self.scene.categories)
        bad = names is None and i["n"] > 0 or any(n not in declared for n in (names or []))
        if bad and status == OK:
            # docs/fmu.md, "Logging": an unknown name is refused.
            finding("debug-logging-accepts-unknown", f"categories {names!r} accepted")
        if s.debug is None:
            return
        if status == OK and on in (0, 1):
            if not names:
                for c in DEBUG_CATEGORIES:
                    s.debug[c] = bool(on)
                for c in STATUS_CATEGORIES:
                    s.debug[c] = True
            else:
                for n in names:
                    if n == "logAll":
                        for c in s.debug:
                            s.debug[c] = bool(on)
                    elif n in s.debug:
                        s.debug[n] = bool(on)
        elif status != ERROR:
            s.debug = None

    def _fmi2SetupExperiment(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        if status == OK and s.state == INST:
            s.start = s.time = i["start"]
            # fmi2True is 1; another non-zero value is no fmi2Boolean (the unit may read it either way).
            s.stop = i["stop"] if i["stopDef"] == 1 else None if i["stopDef"] == 0 else "unknown"
        elif status != ERROR:
            s.time, s.stop = None, "unknown"

    def _fmi2EnterInitializationMode(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        if status == OK and s.state == INST:
            s.state = INIT
        elif status != ERROR:
            s.state = None

    def _fmi2ExitInitializationMode(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        if s.state == INIT and status in (OK, WARNING) and not s.tainted:
            # docs/fmu.md, "Parameters and their checks": fmi2ExitInitializationMode
            # checks every parameter against the table's bounds and for NaN and
            # infinity, then the scene's checks (advancing >= receding, ...).
            for v in self.scene.vars:
                e = s.expect.get(v.vr)
                if not v.settable or e is None or v.type not in ("Real", "Integer"):
                    continue
                bad = None
                if v.type == "Real" and not math.isfinite(e.value):
                    bad = "not finite"
                elif v.min is not None and e.value < v.min or v.max is not None and e.value > v.max:
                    bad = f"outside [{v.min}, {v.max}]"
                if bad:
                    off = self.effect_off(s, v)
                    finding("exit-accepts-invalid-parameter" + ("[effect-off]" if off else ""),
                            f"{v.name} = {show(v.type, e.value)} ({bad}) accepted"
                            + (f" ({effect_of(v.name)} is false)" if off else ""))
            adv, rec = (s.expect.get(self.scene.by_name[n].vr) if n in self.scene.by_name else None
                        for n in ("contact_angle.advancing", "contact_angle.receding"))
            if adv is not None and rec is not None and adv.value < rec.value:
                finding("exit-accepts-invalid-parameter",
                        f"contact_angle.advancing {adv.value} < receding {rec.value} accepted")
        if s.state == INIT:
            if status in (OK, WARNING):
                s.state, s.init_passed = SC, True
                self._drop_outputs(s)
                key = s.params_key()
                s.lineage = ("init", key) if key is not None and not s.tainted else None
            elif status == ERROR:
                s.state = ERR  # "A refused initialisation leaves the instance in the Error state"
            else:
                s.state = None
        elif status != ERROR:
            s.state = None

    def _fmi2Terminate(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        if status == OK and s.state in (SC, SF):
            s.state = TERM
        elif status != ERROR or s.state in (SC, SF):
            s.state = None

    def _fmi2Reset(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        if status == OK:
            s.state = INST
            s.fresh(at)
            s.tainted = False  # fmi2Reset: back to the start values
        elif status != ERROR:
            s.unknown()

    def _fmi2CancelStep(self, at, call, i, s, status, out, finding):
        pass  # LEGAL says: never

    def _drop_outputs(self, s):
        for v in self.scene.vars:
            if not v.settable:
                s.expect.pop(v.vr, None)

    # -- values --------------------------------------------------------------
    def _classify(self, s, kind, vr, setting):
        """Why vr may not be read/set now (None: fine)."""
        v = self.scene.by_vr.get(vr)
        if v is None:
            return f"value reference {vr} is not a variable of scene {self.scene.name}"
        if v.type != kind:
            return f"{v.name} is {v.type}, not {kind}"
        if setting:
            if not v.settable:
                return f"{v.name} is {v.causality}"
            if s.state == SC and v.causality != "input":
                return f"{v.name} is a parameter and the instance is stepping"
        return None

    def _setter(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        kind, refs, n, values = i["kind"], i["vrs"], i["n"], i["values"]
        known = s.state in ALL_STATES
        invalid = []
        if n > 0 and (refs is None or values is None):
            invalid.append("a NULL array")
        elif known:
            final = dict(zip(refs, values))  # a reference given twice: its last value counts
            for vr, val in zip(refs, values):
                why = self._classify(s, kind, vr, True)
                if why is None and kind == "String" and val == NULL_STRING:
                    why = "a NULL string"
                if (why is None and kind == "Real" and s.state == SC and final[vr] is val
                        and not math.isfinite(val)):
                    # docs/fmu.md: an input set between steps is checked at once.
                    why = f"{self.scene.by_vr[vr].name} = {show(kind, val)} between steps"
                if why:
                    invalid.append(why)
        if invalid and status in (OK, WARNING):
            finding("set-accepts-invalid", "; ".join(invalid[:3]))
        valid = [(vr, val) for vr, val in zip(refs or [], values or [])
                 if known and self._classify(s, kind, vr, True) is None]
        dup = len({vr for vr, _ in valid}) != len(valid)
        if status in (OK, WARNING):
            for vr, val in valid:
                if val == NULL_STRING:
                    val = None
                if dup:
                    s.expect.pop(vr, None)
                else:
                    s.expect[vr] = Exp(val, "set", at)
            if valid:
                if s.state == SC:
                    if s.lineage is not None:
                        s.lineage = s.lineage + tuple(("in", vr, F(val) if kind == "Real" else repr(val))
                                                      for vr, val in valid)
                    self._drop_outputs(s)
                else:
                    s.lineage = None
                    self._drop_outputs(s)
            if not known:
                for vr in refs or []:
                    s.expect.pop(vr, None)
                s.lineage = None
        elif status == ERROR:
            # docs/fmu.md: a refused call "changes nothing"; a refused input "changes nothing".
            if valid:
                s.failed_sets = s.failed_sets + (at,)
            for vr, _ in valid:
                e = s.expect.get(vr)
                if e is not None:
                    s.expect[vr] = Exp(e.value, e.why, e.at, e.failed + (at,))
        else:
            for vr in refs or []:
                s.expect.pop(vr, None)
            s.lineage = None

    _fmi2SetReal = _fmi2SetInteger = _fmi2SetBoolean = _fmi2SetString = _setter

    def _getter(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        kind, refs, n = i["kind"], i["vrs"], i["n"]
        invalid = []
        if n > 0 and (refs is None or i.get("null_out")):
            invalid.append("a NULL array")
        else:
            invalid = [w for w in (self._classify(s, kind, vr, False) for vr in refs) if w]
        if invalid and status in (OK, WARNING):
            # FMI 2.0, 2.1.7: value references must be those of variables of this type.
            finding("get-accepts-invalid", "; ".join(invalid[:3]))
        if status != OK or out is None or invalid:
            return
        for vr, raw in zip(refs, out):
            v = self.scene.by_vr[vr]
            value = raw
            if kind == "String":
                if raw is None:
                    finding("null-string", f"{v.name} read as a NULL string")
                    continue
                value = raw.decode("utf-8", "replace")
            if kind == "Boolean" and raw not in (0, 1):
                finding("boolean-not-0-1", f"{v.name} read as {raw}")  # FMI 2.0: fmi2True=1, fmi2False=0
            off = "[effect-off]" if self.effect_off(s, v) else ""
            if kind == "Real" and not s.tainted:
                # docs/fmu.md, "Steps": "none [of the outputs] is ever a silent NaN"; a
                # calculated parameter is computed from parameters checked at the end of
                # initialisation (before that, they may hold anything).
                if math.isnan(value) and (v.causality == "output" or
                                          v.causality == "calculatedParameter" and s.init_passed):
                    finding("nan-output" + off, f"{v.name} read as NaN (state {s.state})")
                if v.settable and s.init_passed and not math.isfinite(value):
                    # docs/fmu.md: exit of initialisation refuses NaN and infinity;
                    # an input between steps is checked at once.
                    finding("nonfinite-parameter-after-init" + off,
                            f"{v.name} = {show(kind, value)} after initialisation")
            if kind in ("Real", "Integer") and v.settable and s.init_passed and not s.tainted and (
                    v.min is not None and value < v.min or v.max is not None and value > v.max):
                finding("parameter-out-of-bounds-after-init" + off,
                        f"{v.name} = {show(kind, value)} outside [{v.min}, {v.max}] after initialisation")
            mismatch = self._expectation(at, s, v, value, finding)
            if s.lineage is not None and not v.settable and not mismatch:
                key = (s.lineage, vr)
                if key in self.observed and not same(kind, value, self.observed[key]):
                    # docs/fmu.md: fmi2SetFMUstate continues "bit for bit"; Reset gives
                    # the start values; no global state: same parameters and calls, same run.
                    why = ("failed-set-changed-value" if s.failed_sets else
                           "restore-mismatch" if s.restored else "nondeterministic-run")
                    detail = (f"{v.name} = {show(kind, value)}, but {show(kind, self.observed[key])} "
                              f"after the same parameters and calls earlier in this sequence"
                              + (" (the run continues from an fmi2SetFMUstate)" if s.restored else ""))
                    if s.failed_sets:
                        detail += f" (failed sets at calls {list(s.failed_sets)} changed the run)"
                    found_kind = why
                    finding(found_kind, detail)
                self.observed[key] = value

    _fmi2GetReal = _fmi2GetInteger = _fmi2GetBoolean = _fmi2GetString = _getter

    def _expectation(self, at, s, v, value, finding):
        e = s.expect.get(v.vr)
        if e is not None and not same(v.type, value, e.value):
            told = show(v.type, e.value)
            got = show(v.type, value)
            since = [a for a in s.failed_sets if a > e.at]
            if not v.settable and since:
                # A derived value (output, calculated parameter) moved after a set that
                # failed: that set changed a parameter it depends on.
                finding("failed-set-changed-value",
                        f"{v.name} reads {got}; it was {told} ({e.why} at call {e.at}) and only sets "
                        f"that failed (calls {since}) came since")
            elif e.failed:
                # docs/fmu.md: a refused call changes nothing (defect class: partial apply).
                finding("failed-set-changed-value",
                        f"{v.name} reads {got}; it was {told} ({e.why} at call {e.at}) and the sets "
                        f"that touched it since failed (calls {list(e.failed)})")
            elif e.why == "restore":
                # docs/fmu.md, "FMU states": fmi2SetFMUstate continues from it bit for bit.
                finding("restore-mismatch", f"{v.name} reads {got} after fmi2SetFMUstate (call {e.at}); "
                                            f"the state held {told}")
            elif e.why == "start":
                # FMI 2.0, 2.2.7: a parameter's start value is its value until set.
                finding("start-value-mismatch", f"{v.name} reads {got}, start value {told}")
            elif e.why == "set":
                finding("set-value-not-read-back", f"{v.name} reads {got}; set to {told} at call {e.at}")
            else:
                finding("value-changed", f"{v.name} reads {got}; read {told} at call {e.at} "
                                         f"and no call since may change it")
        s.expect[v.vr] = Exp(value, "read" if e is None or not same(v.type, value, e.value) else e.why,
                             at if e is None else e.at, e.failed if e is not None else ())
        return e is not None and not same(v.type, value, e.value)

    # -- steps ---------------------------------------------------------------
    def _fmi2DoStep(self, at, call, i, s, status, out, finding):
        if s is None:
            return
        t, h = i["t"], i["h"]
        if s.state == "Freed":
            if status == OK:
                finding("call-after-free-accepted", "fmi2DoStep on a freed instance returned fmi2OK")
            return
        if not s.live:
            return
        accepted = status in (OK, WARNING)
        if s.state == SC_OR_ERR:
            if not accepted:
                return
            s.state = SC  # the step before was refused (Error allows no step): nothing changed
        if s.state != SC:
            if s.state is None and accepted:
                s.state, s.time, s.lineage = SC, None, None
                self._drop_outputs(s)
            return
        reasons, ambiguous = [], False
        if math.isnan(h) or math.isinf(h):
            reasons.append("nonfinite-h")
        elif h <= 0.0:
            reasons.append("nonpositive-h")
        if not math.isfinite(t):
            reasons.append("wrong-time")
        elif s.time is not None:
            off = abs(t - s.time)
            if off > 1e-6 * max(1.0, abs(s.time)):
                reasons.append("wrong-time")
            elif off > 1e-9 * min(max(1.0, abs(t)), max(1.0, abs(s.time))):
                ambiguous = True
        else:
            ambiguous = True
        if s.stop == "unknown":
            ambiguous = True
        elif s.stop is not None and s.time is not None and math.isfinite(h):
            end = s.time + h
            if end > s.stop + 1e-6 * max(1.0, abs(s.stop)):
                reasons.append("past-stop")
            elif end > s.stop:
                ambiguous = True
        if reasons and accepted:
            # FMI 2.0, 4.2.2: communicationStepSize > 0 and currentCommunicationPoint
            # the unit's time; docs/fmu.md, "Steps": a non-finite or negative h, a t
            # that differs from the unit's time, a step past the stop time are refused.
            finding("dostep-accepts-" + reasons[0],
                    f"fmi2DoStep(t={F(t)}, h={F(h)}) at unit time {s.time} (stop {s.stop}) returned "
                    f"{STATUS_NAMES[status]}")
        if reasons and status == ERROR:
            return  # refused: nothing changes
        if accepted:
            if reasons:
                s.time = s.time + h if reasons == ["nonpositive-h"] else None
                s.lineage = None
            else:
                s.time = s.time + h if s.time is not None else None
                if s.lineage is not None:
                    s.lineage = s.lineage + (("step", F(h)),)
            self._drop_outputs(s)
        elif status == DISCARD and not reasons:
            s.state = SF
            s.discarded = (s.time, h)
            s.lineage = None
        elif status == ERROR and not ambiguous:
            # An unstable run enters Error (docs/fmu.md); a refusal (a build may
            # refuse a step it cannot take, e.g. too many internal steps) changes
            # nothing. Which: a status call tells (legal in StepComplete only).
            s.state = SC_OR_ERR
            s.lineage = None
        else:
            s.state = None
            s.lineage = None

    def _status(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        fn, kind = call["fn"], i["kind"]
        meaningful = (fn, kind) in (("fmi2GetRealStatus", 2), ("fmi2GetBooleanStatus", 3))
        if (not meaningful or i.get("null_out")) and status == OK:
            # FMI 2.0, 4.2.3: fmi2StatusKind is 0..3; fmi2LastSuccessfulTime is Real,
            # fmi2Terminated Boolean, the other two only exist while a step is pending
            # (never here); "if a status is required which cannot be retrieved ...
            # it returns fmi2Discard".
            finding("status-kind-accepted", f"{fn}(kind {kind}) returned fmi2OK")
            return
        if s.state == SC_OR_ERR and (fn, kind) == ("fmi2GetRealStatus", 2) and not i.get("null_out"):
            s.state = SC if status == OK else ERR if status == ERROR else None
        if status != OK or not out or s.tainted:
            return
        value = out[0]
        if fn == "fmi2GetBooleanStatus":
            if value not in (0, 1):
                finding("boolean-not-0-1", f"fmi2Terminated read as {value}")
            elif s.state == SF and s.discarded is not None and value != 1:
                # docs/fmu.md: after a discarded step fmi2GetBooleanStatus(fmi2Terminated) answers true.
                finding("terminated-status-after-discard", "fmi2Terminated is false after a discarded step")
        else:
            if s.state == SF and s.discarded is not None and s.discarded[0] is not None:
                t0, h = s.discarded
                if not (t0 - 1e-12 <= value <= t0 + h + 1e-12):
                    # docs/fmu.md: the time of the last completed internal step.
                    finding("last-successful-time-out-of-range",
                            f"fmi2LastSuccessfulTime {value} after a discarded step from {t0} over {h}")
            elif s.state == SC:
                if s.time is None:
                    s.time = value  # the unit's time, learnt
                elif abs(value - s.time) > 1e-12 * max(1.0, abs(s.time)):
                    # FMI 2.0, 4.2.3: the end time of the last successfully completed step.
                    finding("last-successful-time-wrong",
                            f"fmi2LastSuccessfulTime {value} in StepComplete at time {s.time}")

    _fmi2GetStatus = _fmi2GetRealStatus = _fmi2GetIntegerStatus = _status
    _fmi2GetBooleanStatus = _fmi2GetStringStatus = _status

    def _derivative(self, at, call, i, s, status, out, finding):
        if s is not None and s.live and status in (OK, WARNING):
            finding("unsupported-call-accepted", "docs/fmu.md: refused as unsupported; the XML says so")

    _fmi2GetDirectionalDerivative = _fmi2SetRealInputDerivatives = _derivative
    _fmi2GetRealOutputDerivatives = _derivative

    # -- FMU states ------------------------------------------------------------
    def _fmi2GetFMUstate(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        if i.get("null_ptr"):
            if status == OK:
                finding("state-null-accepted", "fmi2GetFMUstate(FMUstate=NULL) returned fmi2OK")
            return
        if status == OK:
            snap = s.snapshot() if s.state is not None else None
            ref = self.states.get(i["st"])
            if ref is not None and not ref.freed:
                ref.snap, ref.crafted, ref.reloaded, ref.suspect = snap, False, False, None  # may be overwritten
            else:
                self.states[i["st"]] = StateRef(snap, owner=i.get("slot"))

    def _fmi2SetFMUstate(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        ref = self.states.get(i["st"]) if i["st"] is not None else None
        if ref is None and status == OK:
            finding("state-null-accepted", "fmi2SetFMUstate(NULL) returned fmi2OK")
            return
        if status == OK:
            if ref.snap is not None and not ref.freed and ref.snap["scene"] == self.scene.name:
                s.restore(ref.snap, at)
            else:
                s.unknown()
                s.tainted = s.tainted or ref.crafted
        elif status != ERROR:
            s.unknown()

    def _fmi2FreeFMUstate(self, at, call, i, s, status, out, finding):
        if i.get("null_ptr"):
            return
        ref = self.states.get(i["st"])
        if status == OK and ref is not None:
            ref.freed = True
            self.states[i["st"]] = None  # the unit sets the caller's pointer to NULL

    def _stateAlias(self, at, call, i, s, status, out, finding):
        self.states[i["dst"]] = self.states.get(i["src"])

    def _fmi2SerializedFMUstateSize(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        ref = self.states.get(i["st"])
        if (ref is None or i.get("null_out")) and status == OK:
            finding("state-null-accepted", "fmi2SerializedFMUstateSize with a NULL argument returned fmi2OK")
        elif status == OK and out and out[0] <= 0:
            finding("state-size-zero", f"fmi2SerializedFMUstateSize gave {out[0]}")

    def _fmi2SerializeFMUstate(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        ref = self.states.get(i["st"])
        size = i.get("known_size")
        if status == OK and (ref is None or i.get("null_buf") and i["n"] > 0):
            finding("state-null-accepted", "fmi2SerializeFMUstate with a NULL argument returned fmi2OK")
        elif status == OK and size and i["n"] < size:
            # FMI 2.0, 2.1.8: the buffer has `size` bytes; a smaller one cannot hold the state.
            finding("serialize-small-buffer-accepted", f"a buffer of {i['n']} bytes for a state of {size}")
        if status == OK and ref is not None and not i.get("null_buf"):
            suspect = ("reloaded-state" if ref.reloaded else
                       "foreign-state" if ref.owner is not None and ref.owner != i.get("slot") else ref.suspect)
            self.blobs[i["blob"]] = (ref.snap if not ref.freed and not ref.crafted else None, True, suspect)

    def _fmi2DeSerializeFMUstate(self, at, call, i, s, status, out, finding):
        if s is None or not s.live:
            return
        ops = [tuple(op) for op in i.get("ops", ())]
        crafted = any(op[0] == "fix" for op in ops)
        source = self.blobs.get(i["blob"])
        intact = source is not None and source[1] and not ops and not i.get("null_data")
        if i.get("null_ptr") or i.get("null_data"):
            if status == OK:
                finding("state-null-accepted", "fmi2DeSerializeFMUstate with a NULL argument returned fmi2OK")
            return
        if not intact and not crafted and status != ERROR and i.get("changed", True):
            # docs/fmu.md, "FMU states": a blob with another marker, version or
            # table, a wrong length or a checksum that does not match is refused
            # with fmi2Error.
            finding("corrupt-blob-accepted",
                    f"a damaged serialised state ({ops or 'not a serialisation'}) returned "
                    f"{STATUS_NAMES.get(status, status)}")
        if status == OK:
            snap = source[0] if intact else None
            ref = self.states.get(i["st"])
            if ref is not None and not ref.freed:
                ref.snap, ref.crafted, ref.reloaded = snap, crafted, True
            else:
                ref = self.states[i["st"]] = StateRef(snap, crafted, owner=i.get("slot"))
            ref.suspect = source[2] if intact else None


# ---------------------------------------------------------------------------
# The generator: one sequence of calls, online, from (seed, index) and the
# results so far.
# ---------------------------------------------------------------------------


def C(k):
    return f"c[{k}]" if k is not None else "None"


def mk(fn, code, **info):
    return {"fn": fn, "code": code, "i": info}


def utf8(b):
    if b is None:
        return None
    try:
        return b.decode("utf-8")
    except UnicodeDecodeError:
        return None


# Kinds of sequence and their shares: ordinary mixes; state-heavy ones; hostile
# masters (free twice, a call after free, a freed FMU state through a copy of
# its pointer: the child restarts after each); two instances; hostile
# fmi2Instantiate arguments; requests no unit can serve in time (a step of
# 1e300 s, 2^31 - 1 threads: each costs up to the deadline).
FAMILIES = [("normal", 0.8515), ("states", 0.07), ("hostile", 0.02), ("pair", 0.035),
            ("instantiate", 0.021), ("expensive", 0.0025)]


class Generator:
    def __init__(self, seed, index, scenes: dict, ns: dict):
        self.rng = rng = random.Random(f"{seed}/{index}")
        self.scenes = scenes
        self.scene = scenes[rng.choice(sorted(scenes))]
        r, acc = rng.random(), 0.0
        for self.family, w in FAMILIES:
            acc += w
            if r < acc:
                break
        self.model = Model(scenes, self.scene)
        self.ns = ns
        self.queue = []
        self.count = 0
        self.budget = rng.choice([5, 8, 12, 16, 20, 25, 30, 45])
        self.coarse = self.family == "expensive" or rng.random() < 0.97
        self.coarse_done = set()
        self.setup_done = set()
        self.n_st = self.n_blob = 0
        self.reinstantiated = 0
        self.hostile_at = int(self.budget * rng.uniform(0.2, 0.8))
        self.ended = False
        self.p_progress = {"states": 0.45, "instantiate": 0.5}.get(self.family, 0.62)

    # -- the driver's interface ---------------------------------------------
    def __iter__(self):
        return self

    def __next__(self):
        call = self._next()
        if call is None:
            raise StopIteration
        self.count += 1
        return call

    def _next(self):
        while self.queue:
            item = self.queue.pop(0)
            call = item() if callable(item) else item
            if call is not None:
                return call
        if self.count == 0:
            return self.start()
        if not self.ended and self.count < self.budget + 40:
            call = self.body()
            if call is not None:
                return call
        if not self.ended:
            self.ended = True
            self.queue.extend(self.epilogue())
            return self._next()
        return None

    def observe(self, call, status, out):
        """Queues the follow-ups a result asks for (read-backs, restores)."""
        rng, fn, i = self.rng, call["fn"], call["i"]
        k = i.get("slot")
        s = self.model.slots.get(k) if k is not None else None
        if s is None or not s.live:
            return
        if fn in SETTER.values() and status == ERROR and i["vrs"] and rng.random() < 0.85:
            kind = i["kind"]
            mine = [vr for vr in i["vrs"] if vr in self.scene.by_vr and self.scene.by_vr[vr].type == kind]
            if mine and s.state in (INIT, SC, SF, TERM, ERR):
                self.queue.insert(0, self.get_call(k, kind, sorted(set(mine))))
        elif fn == "fmi2SetFMUstate" and status == OK and rng.random() < 0.8:
            self.queue[0:0] = self.probe(k)
        elif fn == "fmi2ExitInitializationMode" and status in (OK, WARNING) and rng.random() < 0.4:
            self.queue[0:0] = self.probe(k, outputs=False)
        elif fn == "fmi2DeSerializeFMUstate" and status == OK and rng.random() < 0.6:
            self.queue.insert(0, self.setstate(k, i["st"]))
        elif fn == "fmi2DoStep" and status in (OK, WARNING) and rng.random() < 0.3:
            self.queue[0:0] = self.probe(k, params=False)
        elif fn == "fmi2DoStep" and s.state == SC_OR_ERR and rng.random() < 0.9:
            self.queue.insert(0, self.status_call(k, "fmi2GetRealStatus", 2))
        elif fn == "fmi2GetFMUstate" and status == OK and rng.random() < 0.25:
            self.queue.append(lambda: self.serialize_pair(k, i["st"]))

    # -- plan ---------------------------------------------------------------
    def start(self):
        if self.family == "instantiate":
            call = self.instantiate(0, hostile=1.0)
            self.queue.append(lambda: self.instantiate(0) if not self.model.slot(0).live else None)
            return call
        if self.family == "expensive":
            self.queue.extend(self.expensive())
            return self.instantiate(0)
        if self.family == "pair":
            self.queue.append(self.instantiate(1))
        return self.instantiate(0, hostile=0.05)

    def expensive(self):
        """Asks for what no unit can do in time: a step of 1e300 s, 2^31 - 1 threads."""
        rng, k = self.rng, 0
        v = self.scene.by_name
        calls = [mk("fmi2SetupExperiment", 'call("fmi2SetupExperiment", c[0], 0, 0.0, 0.0, 0, 0.0)',
                    slot=k, tolDef=0, tol=0.0, start=0.0, stopDef=0, stop=0.0),
                 self.simple("fmi2EnterInitializationMode", k),
                 lambda: self.set_coarse(k)]
        if rng.random() < 0.7:
            h = rng.choice([1e300, 1e300, F64_MAX, 1e30])
            calls += [self.simple("fmi2ExitInitializationMode", k),
                      lambda: self.dostep(k, h=h, t=0.0)]
        else:
            n = rng.choice([INT_MAX, INT_MAX, 10**6])
            calls += [self.set_call(k, "Integer", [v["numerics.threads"].vr], [n]),
                      self.simple("fmi2ExitInitializationMode", k)]
        return calls

    def epilogue(self):
        out = []
        if self.rng.random() < 0.85:
            for j in sorted(self.model.states):
                ref = self.model.states[j]
                if ref is not None and not ref.freed:
                    k = next((k for k, s in sorted(self.model.slots.items()) if s.live), None)
                    if k is not None:
                        out.append(mk("fmi2FreeFMUstate", f'call("fmi2FreeFMUstate", c[{k}], ctypes.byref(st[{j}]))',
                                      slot=k, st=j))
        for k in sorted(self.model.slots):
            out.append(lambda k=k: self.free(k) if self.model.slots[k].live else None)
        return out

    def live_slots(self):
        return [k for k, s in sorted(self.model.slots.items()) if (s.live or s.state == "Null") and k < 9]

    def body(self):
        rng = self.rng
        if self.family == "hostile" and self.count >= self.hostile_at:
            self.family = "hostile-done"
            self.queue.extend(self.hostile())
            self.budget = self.count  # and then the epilogue
            return self._next()
        slots = self.live_slots()
        if not slots:
            if self.reinstantiated < 2 and rng.random() < 0.4:
                self.reinstantiated += 1
                return self.instantiate(0, hostile=0.1)
            return None
        k = rng.choice(slots)
        s = self.model.slots[k]
        if s.state == "Null":
            if rng.random() < 0.5 and self.reinstantiated < 3:
                self.reinstantiated += 1
                return self.instantiate(k)
            return self.random_call(k, s)
        if rng.random() < self.p_progress:
            return self.progress(k, s)
        return self.random_call(k, s)

    def coarse_pending(self, k):
        """Whether the spacing is (or may be) finer than COARSE: a run that costs."""
        if not self.coarse:
            return False
        v = self.scene.by_name["numerics.particle_spacing"]
        e = self.model.slots[k].expect.get(v.vr)
        if e is None or not isinstance(e.value, float):
            return True
        return math.isfinite(e.value) and 0 < e.value < self.scene.coarse * 0.999

    def pick(self, table):
        r, acc = self.rng.random() * sum(w for _, w in table), 0.0
        for what, w in table:
            acc += w
            if r < acc:
                return what
        return table[-1][0]

    def progress(self, k, s):
        rng = self.rng
        state = s.state
        coarse_pending = self.coarse_pending(k)
        if state == INST:
            if coarse_pending and rng.random() < 0.35:
                return self.set_coarse(k)
            what = self.pick([("setup", 0.45 if k not in self.setup_done else 0.05), ("enter", 0.35),
                              ("set", 0.2)])
        elif state == INIT:
            if coarse_pending:
                return self.set_coarse(k)
            what = self.pick([("exit", 0.5), ("set", 0.35), ("probe", 0.15)])
        elif state == SC:
            if s.time is None:
                return self.status_call(k, "fmi2GetRealStatus", 2)
            what = self.pick([("dostep", 0.36), ("input", 0.08), ("outputs", 0.1), ("state", 0.12),
                              ("status", 0.04), ("terminate", 0.02), ("reset", 0.02), ("debug", 0.02),
                              ("get", 0.02)])
        elif state == SF:
            what = self.pick([("status", 0.35), ("terminate", 0.25), ("reset", 0.2), ("restore", 0.2)])
        elif state == TERM:
            what = self.pick([("reset", 0.5), ("get", 0.3), ("status", 0.2)])
        elif state == ERR:
            what = self.pick([("reset", 0.55), ("restore", 0.2), ("get", 0.25)])
        else:
            if rng.random() < 0.3:
                return self.status_call(k, "fmi2GetRealStatus", 2)
            return self.random_call(k, s)
        return self.do(what, k, s)

    def do(self, what, k, s):
        rng = self.rng
        if what == "setup":
            self.setup_done.add(k)
            return self.setup(k)
        if what == "exit" and s.state == INIT and self.coarse_pending(k):
            self.queue.append(self.simple("fmi2ExitInitializationMode", k))
            return self.set_coarse(k)  # a coarse run, whatever else happens
        if what in ("enter", "exit", "terminate", "reset"):
            fn = {"enter": "fmi2EnterInitializationMode", "exit": "fmi2ExitInitializationMode",
                  "terminate": "fmi2Terminate", "reset": "fmi2Reset"}[what]
            if what == "reset":
                self.coarse_done.discard(k)
                self.setup_done.discard(k)
            return self.simple(fn, k)
        if what == "set":
            return self.set_call(k)
        if what == "input":
            inputs = [v.vr for v in self.scene.of("Real", ("input",))]
            return self.set_call(k, "Real", [rng.choice(inputs)]) if inputs else self.set_call(k)
        if what == "probe":
            probes = self.probe(k)
            self.queue.extend(probes[1:])
            return probes[0]
        if what == "outputs":
            probes = self.probe(k, params=False)
            self.queue.extend(probes[1:])
            return probes[0]
        if what == "get":
            return self.get_call(k)
        if what == "dostep":
            return self.dostep(k)
        if what == "status":
            return self.status_call(k)
        if what == "state":
            return self.state_op(k, s)
        if what == "restore":
            live = [j for j, ref in self.model.states.items() if ref is not None and not ref.freed]
            return self.setstate(k, rng.choice(live)) if live else self.simple("fmi2Reset", k)
        if what == "debug":
            return self.debug(k)
        raise AssertionError(what)

    def random_call(self, k, s):
        rng = self.rng
        what = self.pick([("set", 0.2), ("get", 0.14), ("dostep", 0.08), ("state", 0.14),
                          ("status", 0.06), ("setup", 0.04), ("enter", 0.04), ("exit", 0.04),
                          ("terminate", 0.03), ("reset", 0.03), ("debug", 0.04), ("cancel", 0.02),
                          ("deriv", 0.02), ("platform", 0.02), ("free", 0.005), ("probe-inst", 0.01)])
        if what == "cancel":
            return self.simple("fmi2CancelStep", k)
        if what == "deriv":
            fn = rng.choice(["fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives",
                             "fmi2GetRealOutputDerivatives"])
            code = {"fmi2GetDirectionalDerivative":
                    f'call("{fn}", {C(k)}, vrs(101), 1, vrs(12), 1, reals(1.0), reals(0.0))',
                    "fmi2SetRealInputDerivatives": f'call("{fn}", {C(k)}, vrs(12), 1, ints(1), reals(0.5))',
                    "fmi2GetRealOutputDerivatives": f'call("{fn}", {C(k)}, vrs(101), 1, ints(1), reals(0.0))'}[fn]
            return mk(fn, code, slot=k)
        if what == "platform":
            fn = rng.choice(["fmi2GetTypesPlatform", "fmi2GetVersion"])
            return mk(fn, f'platform("{fn}")')
        if what == "free":
            return self.free(k)
        if what == "probe-inst":
            j = self.probe_slot = getattr(self, "probe_slot", 8) + 1  # a throw-away instance
            self.queue.insert(0, lambda: self.free(j) if self.model.slot(j).live else None)
            return self.instantiate(j, hostile=0.7)
        return self.do(what, k, s)

    # -- instances --------------------------------------------------------------
    def instantiate(self, k, hostile=0.0):
        rng, scene = self.rng, self.scene
        name, kind, guid, loc, cbx, visible = f"fuzz{k}".encode(), 1, scene.guid.encode(), "RES", \
            "ctypes.byref(cb)", 0
        logging = 1 if rng.random() < 0.12 else 0
        why, note, valid = {}, "valid", True  # why: argument -> what makes it invalid
        if rng.random() < hostile:
            for _ in range(rng.choice([1, 1, 1, 2])):
                what = rng.choice(["name", "kind", "guid", "loc", "loc-ok", "loc-ok", "cb", "odd"])
                if what == "name":
                    name = rng.choice([b"", None, b"   ", b"\xff\xfe", b"%s%n", b"n" * 100000])
                    why.pop("name", None)
                    valid = True
                    if name in (b"", None):
                        why["name"] = f"instance name {name!r}"
                    elif name == b"   ":
                        valid = None  # "empty" or not: the docs do not say
                elif what == "kind":
                    kind = rng.choice([0, 2, -1, INT_MAX])
                    why["kind"] = f"fmuType {kind}"
                elif what == "guid":
                    other = rng.choice([s for s in self.scenes.values() if s.name != scene.name] or [scene])
                    guid = rng.choice([b"{00000000-0000-0000-0000-000000000000}", b"", None,
                                       scene.guid.upper().encode(), scene.guid.encode() + b" ",
                                       other.guid.encode()])
                    why.pop("guid", None)
                    if guid != scene.guid.encode():
                        why["guid"] = f"GUID {guid!r}"
                elif what == "loc":
                    other = rng.choice([s for s in self.scenes.values() if s.name != scene.name] or [scene])
                    loc = rng.choice(["None", 'b""', 'b"file:///nonexistent/resources"',
                                      'b"http://example.com/resources"', 'b"file://otherhost/tmp"',
                                      'RES + b"%zz"', 'b"\\xff"', f'res_of({other.name!r})',
                                      'RES[:-len(b"/resources")]'])
                    why["loc"] = f"resource location {loc}"
                elif what == "loc-ok":
                    loc = rng.choice(['RES.replace(b"file://", b"file://localhost", 1)',
                                      'b"file:" + RES[len(b"file://"):]', 'RES[len(b"file://"):]',
                                      'pct(RES)', 'RES + b"/"'])
                    why.pop("loc", None)
                    note = f"location {loc}"
                elif what == "cb":
                    cbx = rng.choice(["None", "ctypes.byref(cb_nolog)"])
                    why["cb"] = f"callbacks {cbx}"
                else:
                    visible, logging = rng.choice([(1, 0), (0, 2), (1, 1), (INT_MIN, 0)])
        why = sorted(why.values())
        if why:
            valid = False
        # A loggingOn other than fmi2True/fmi2False leaves the debug categories unknown.
        return mk("fmi2Instantiate",
                  f"inst({k}, {Bts(name)}, {kind}, {Bts(guid)}, {loc}, {cbx}, {visible}, {logging})",
                  slot=k, valid=valid, why=why, note=note, name=utf8(name) if name else None,
                  logging=logging, logger=cbx == "ctypes.byref(cb)")

    def free(self, k):
        return mk("fmi2FreeInstance", f"free({k})", slot=k)

    def simple(self, fn, k):
        return mk(fn, f'call("{fn}", {C(k)})', slot=k)

    def setup(self, k):
        rng = self.rng
        tol_def = rng.choice([0, 1, 1])
        tol = rng.choice([1e-6, 1e-4, 0.0, -1.0, math.nan, math.inf, 1e300, 5e-324])
        start = 0.0 if rng.random() < 0.8 else rng.choice(
            [1.0, -1.0, 1e6, 1e12, 1e15, -1e15, 1e300, math.nan, math.inf, -math.inf, 5e-324, -0.0, 0.25])
        stop_def = 1 if rng.random() < 0.5 else rng.choice([0, 0, 2])
        stop = rng.choice([self.scene.stop_time, self.scene.stop_time, start + 0.1, start + 0.05, start,
                           math.inf, math.nan, start - 1.0, 1e300, start + 5e-324,
                           start + 10 * self.scene.step])
        return mk("fmi2SetupExperiment",
                  f'call("fmi2SetupExperiment", {C(k)}, {tol_def}, {F(tol)}, {F(start)}, {stop_def}, {F(stop)})',
                  slot=k, tolDef=tol_def, tol=tol, start=start, stopDef=stop_def, stop=stop)

    def debug(self, k):
        rng = self.rng
        on = rng.choice([0, 1, 1, 2])
        r = rng.random()
        declared = self.scene.categories
        if r < 0.35:
            cats, arr, n = [], "None", 0
        elif r < 0.75:
            cats = rng.sample(declared, rng.randint(1, 3))
            arr, n = None, len(cats)
        else:
            cats = rng.choice([["logNoSuchThing"], [""], [None], ["\udcff"], ["%n%s"],
                               [rng.choice(declared), "logNoSuchThing"], None])
            if cats is None:
                arr, n = "None", rng.choice([1, 2])
            else:
                arr, n = None, len(cats)
        if arr is None:
            items = ", ".join("None" if c is None else (repr(b"\xff") if c == "\udcff" else repr(c.encode()))
                              for c in cats)
            arr = f"strs({items})"
            cats = [None if c is None else ("\ufffd" if c == "\udcff" else c) for c in cats]
        return mk("fmi2SetDebugLogging", f'call("fmi2SetDebugLogging", {C(k)}, {on}, {n}, {arr})',
                  slot=k, on=on, cats=cats, n=n)

    # -- values -----------------------------------------------------------------
    def set_coarse(self, k):
        """Sets numerics.particle_spacing to COARSE (and mostly one worker
        thread: two children share two cores)."""
        self.coarse_done.add(k)
        threads = self.scene.by_name.get("numerics.threads")
        if threads is not None and self.rng.random() < 0.85:
            self.queue.insert(0, self.set_call(k, "Integer", [threads.vr], [1]))
        v = self.scene.by_name["numerics.particle_spacing"]
        refs, values = [v.vr], [self.scene.coarse]
        if self.rng.random() < 0.2:
            others = [w for w in self.scene.of("Real", ("parameter",)) if w.vr != v.vr and w.start is not None]
            w = self.rng.choice(others)
            refs.append(w.vr)
            values.append(w.start)
        return self.set_call(k, "Real", refs, values)

    def pick_vr(self, kind, s, setting):
        rng, scene = self.rng, self.scene
        r = rng.random()
        if r < 0.75:
            if setting:
                causes = ("input",) if s is not None and s.state == SC and kind == "Real" else ("parameter", "input")
                pool = scene.of(kind, causes)
            else:
                pool = scene.of(kind)
            if pool:
                return rng.choice(pool).vr
        if r < 0.85 and scene.of(kind):
            return rng.choice(scene.of(kind)).vr
        if r < 0.93:
            return rng.choice(scene.vars).vr
        foreign = sorted({v.vr for sc in self.scenes.values() for v in sc.vars} - set(scene.by_vr))
        return rng.choice(BAD_VRS + foreign)

    def value_for(self, kind, vr):
        rng = self.rng
        v = self.scene.by_vr.get(vr)
        name = v.name if v is not None else ""
        r = rng.random()
        if kind == "Real":
            if name == "numerics.particle_spacing":
                if r < 0.85:
                    return self.scene.coarse * rng.choice([1.0, 1.0, 1.25, 1.5, 2.0])
                return rng.choice(REAL_EDGES)
            base = v.start if v is not None and v.type == "Real" and v.start else rng.choice([1.0, 0.1])
            if r < 0.55:
                return base * rng.choice([1.0, 1.0, 0.5, 0.8, 1.25, 2.0, -1.0, 0.0])
            if r < 0.92:
                return rng.choice(REAL_EDGES)
            return base * 10 ** rng.uniform(-2, 1)
        if kind == "Integer":
            if name == "numerics.threads":
                return rng.choice(THREADS)
            base = v.start if v is not None and v.type == "Integer" and v.start is not None else 1
            if r < 0.5:
                return rng.choice([base, base, base + 1, base - 1, base * 2, base // 2])
            if r < 0.9:
                return rng.choice(INT_EDGES)
            return rng.randint(-1000, 10000)
        if kind == "Boolean":
            return rng.choice(BOOL_VALUES)
        if name in KEYWORDS and r < 0.6:
            return rng.choice(KEYWORDS[name]).encode()
        if r < 0.75:
            return rng.choice(HOSTILE_STRINGS)
        return rng.choice([w for ws in KEYWORDS.values() for w in ws]).encode()

    def set_call(self, k, kind=None, refs=None, values=None):
        rng = self.rng
        s = self.model.slots.get(k)
        kind = kind or rng.choice(["Real"] * 5 + ["Integer"] * 2 + ["Boolean"] + ["String"] * 2)
        if refs is None:
            n = rng.choice([1, 1, 1, 1, 1, 1, 2, 2, 3, 4, 0])
            refs = [self.pick_vr(kind, s, True) for _ in range(n)]
        if values is None:
            values = [self.value_for(kind, vr) for vr in refs]
        n = len(refs)
        fn = SETTER[kind]
        ref_x, val_x = f"vrs({', '.join(map(str, refs))})", None
        if kind == "Real":
            val_x = f"reals({', '.join(F(x) for x in values)})"
        elif kind in ("Integer", "Boolean"):
            val_x = f"ints({', '.join(str(int(x)) for x in values)})"
        else:
            val_x = f"strs({', '.join(Bts(x) for x in values)})"
        info_values = [x if kind != "String" else (utf8(x) if x is not None else None) for x in values]
        if kind == "Boolean":
            info_values = [int(x) != 0 for x in values]
        if kind == "String":
            # NULL strings: None; invalid UTF-8: a string whose read-back is not checked.
            info_values = [None if x is None else utf8(x) for x in values]
            nulls = [x is None for x in values]
        else:
            nulls = None
        if n and rng.random() < 0.03:
            if rng.random() < 0.5:
                ref_x, refs = "None", None
            else:
                val_x, info_values = "None", None
        info = dict(slot=k, kind=kind, vrs=refs, n=n, values=info_values)
        if nulls is not None and info_values is not None:
            # The model tells a NULL string from an unreadable one by `nulls`.
            info["values"] = [(NULL_STRING if is_null else v) for v, is_null in zip(info_values, nulls)]
        return mk(fn, f'call("{fn}", {C(k)}, {ref_x}, {n}, {val_x})', **info)

    def get_call(self, k, kind=None, refs=None):
        rng = self.rng
        s = self.model.slots.get(k)
        kind = kind or rng.choice(["Real"] * 5 + ["Integer"] * 2 + ["Boolean"] + ["String"] * 2)
        if refs is None:
            n = rng.choice([1, 1, 1, 2, 3, 4, 0])
            refs = [self.pick_vr(kind, s, False) for _ in range(n)]
        n, null_out, ref_x = len(refs), False, repr(list(refs))
        if n and rng.random() < 0.03:
            if rng.random() < 0.5:
                ref_x, refs = "None", None
            else:
                null_out = True
        fn = GETTER[kind]
        return mk(fn, f'get("{fn}", {C(k)}, {ref_x}, {n}{", null_out=True" if null_out else ""})',
                  slot=k, kind=kind, vrs=refs, n=n, null_out=null_out)

    def probe(self, k, params=True, outputs=True):
        """Reads every variable (parameters and outputs apart, as outputs have no
        value before a run exists)."""
        calls = []
        for kind in ("Real", "Integer", "Boolean", "String"):
            for settable in ((True,) if not outputs else (False,) if not params else (True, False)):
                refs = [v.vr for v in self.scene.of(kind) if v.settable == settable]
                if refs:
                    calls.append(self.get_call(k, kind, refs))
        return calls

    def dostep(self, k, h=None, t=None):
        rng = self.rng
        s = self.model.slots.get(k)
        now = s.time if s is not None and isinstance(s.time, float) else 0.0
        if t is None:
            t = now if rng.random() < 0.88 else rng.choice(
                [now + 1.0, now - 0.01, now * (1 + 1e-12), math.nan, math.inf, -math.inf, -1.0, 0.0,
                 now + 1e-3, 1e300, now + 1e-10])
        if h is None:
            r = rng.random()
            scale = self.scene.h_scale
            if r < 0.9:
                h = scale * math.exp(rng.uniform(math.log(H_LOW), math.log(H_HIGH)))
                if not self.coarse:
                    h *= 0.1  # a run at the scene's own resolution: keep it short
            elif r < 0.903:
                h = scale * 0.05
            elif r < 0.92 and s is not None and isinstance(s.stop, float) and math.isfinite(s.stop):
                h = rng.choice([s.stop - now, s.stop - now + 1e-3, (s.stop - now) * 2])
            else:
                h = rng.choice([0.0, -0.0, -0.01, math.nan, math.inf, -math.inf, 1e-300, 5e-324,
                                1e-12, 1e-9, -5e-324, -1e300])
        nsp = rng.choice([0, 0, 1])
        return mk("fmi2DoStep", f'call("fmi2DoStep", {C(k)}, {F(t)}, {F(h)}, {nsp})', slot=k, t=t, h=h)

    def status_call(self, k, fn=None, kind=None):
        rng = self.rng
        fn = fn or rng.choice(STATUS_FUNCS)
        if kind is None:
            right = {"fmi2GetRealStatus": 2, "fmi2GetBooleanStatus": 3}.get(fn)
            kind = right if right is not None and rng.random() < 0.7 else rng.choice(
                [0, 1, 2, 3, 4, 5, -1, 1000, INT_MAX, INT_MIN])
        null_out = rng.random() < 0.03
        return mk(fn, f'status("{fn}", {C(k)}, {kind}{", null_out=True" if null_out else ""})',
                  slot=k, kind=kind, null_out=null_out)

    # -- FMU states ---------------------------------------------------------------
    def live_states(self):
        return [j for j, ref in sorted(self.model.states.items()) if ref is not None and not ref.freed]

    def reusable_states(self):
        """State slots that may be passed again: NULL ones and live states (not
        the dangling pointers of states freed with their instance)."""
        return [j for j, ref in sorted(self.model.states.items()) if ref is None or not ref.freed]

    def getstate(self, k, j=None, null_ptr=False):
        if j is None:
            if self.rng.random() < 0.65 or not self.reusable_states():
                j, self.n_st = self.n_st, self.n_st + 1
            else:
                j = self.rng.choice(self.reusable_states())
        arg = "None" if null_ptr else f"ctypes.byref(st[{j}])"
        return mk("fmi2GetFMUstate", f'call("fmi2GetFMUstate", {C(k)}, {arg})', slot=k, st=j, null_ptr=null_ptr)

    def setstate(self, k, j):
        arg = "None" if j is None else f"st[{j}]"
        return mk("fmi2SetFMUstate", f'call("fmi2SetFMUstate", {C(k)}, {arg})', slot=k, st=j)

    def freestate(self, k, j, null_ptr=False):
        arg = "None" if null_ptr else f"ctypes.byref(st[{j}])"
        return mk("fmi2FreeFMUstate", f'call("fmi2FreeFMUstate", {C(k)}, {arg})', slot=k, st=j, null_ptr=null_ptr)

    def size_call(self, k, j, null_out=False):
        return mk("fmi2SerializedFMUstateSize", f'state_size({C(k)}, {j}{", null_out=True" if null_out else ""})',
                  slot=k, st=j, null_out=null_out)

    def serialize_call(self, k, j):
        rng = self.rng
        known = self.ns["size"].get(j, 0)
        r = rng.random()
        n = known if r < 0.85 or not known else rng.choice([known - 1, known + 7, 0, 1, known // 2])
        null_buf = rng.random() < 0.03
        b, self.n_blob = self.n_blob, self.n_blob + 1
        return mk("fmi2SerializeFMUstate",
                  f'serialize({C(k)}, {j}, {b}, {n}{", null_buf=True" if null_buf else ""})',
                  slot=k, st=j, blob=b, n=n, null_buf=null_buf, known_size=known)

    def serialize_pair(self, k, j):
        self.queue.insert(0, lambda: self.serialize_call(k, j))
        return self.size_call(k, j)

    def mutations(self, data):
        rng = self.rng
        n = len(data)
        if not n:
            return []
        r = rng.random()
        if r < 0.5:
            return []
        if r < 0.9:
            where = rng.choice(["any", "magic", "version", "digest", "length", "checksum", "payload"])
            pos = {"any": rng.randrange(n), "magic": rng.randrange(8), "version": 8 + rng.randrange(4),
                   "digest": 12 + rng.randrange(64), "length": 76 + rng.randrange(8),
                   "checksum": n - 1 - rng.randrange(32), "payload": 84 + rng.randrange(max(1, n - 116))}[where]
            op = rng.choice([[("flip", pos, 1 << rng.randrange(8))], [("trunc", rng.randrange(n))],
                             [("trunc", n - 1)], [("append", "00")],
                             [("append", bytes(rng.randrange(256) for _ in range(rng.randint(1, 16))).hex())],
                             [("foreign",)], [("literal", "")], [("literal", "00")]])
            return op
        # A crafted blob: payload bytes changed and the length and checksum made to agree.
        ops = [("payload", rng.randrange(1 << 30), 1 << rng.randrange(8)) for _ in range(rng.randint(1, 4))]
        if rng.random() < 0.3:
            ops.append(("trunc", rng.randrange(n)))
        return ops + [("fix",)]

    def deserialize_call(self, k):
        rng = self.rng
        blobs = sorted(self.ns["blob"])
        b = rng.choice(blobs) if blobs and rng.random() < 0.95 else self.n_blob + 50
        data = self.ns["blob"].get(b, b"")
        ops = self.mutations(data)
        if not data and rng.random() < 0.5:
            ops = rng.choice([[("foreign",)], [("literal", "00")]])
        changed = self.ns["mutate"](data, ops) != data
        if rng.random() < 0.6 or not self.reusable_states():
            j, self.n_st = self.n_st, self.n_st + 1
        else:
            j = rng.choice(self.reusable_states())
        null_ptr, null_data = rng.random() < 0.02, rng.random() < 0.02
        extra = (", null_ptr=True" if null_ptr else "") + (", null_data=True" if null_data else "")
        return mk("fmi2DeSerializeFMUstate", f'deserialize({C(k)}, {b}, {j}, {ops!r}{extra})',
                  slot=k, blob=b, st=j, ops=ops, null_ptr=null_ptr, null_data=null_data, changed=changed)

    def state_op(self, k, s):
        rng = self.rng
        live = self.live_states()
        r = rng.random()
        if r < 0.28 or not live:
            probes = self.probe(k) if rng.random() < 0.7 and s.state in (INIT, SC, SF, TERM, ERR) else []
            self.queue.extend(probes[1:] + [self.getstate(k, null_ptr=rng.random() < 0.03)])
            return probes[0] if probes else self.queue.pop()
        if self.family == "states" and r < 0.4:
            return self.roundtrip(k)
        if self.family == "pair" and r < 0.3:
            others = [o for o in self.live_slots() if o != k and self.model.slots[o].live]
            if others:
                return self.cross_instance(k, rng.choice(others), s)
        if r < 0.48:
            j = rng.choice(live) if rng.random() < 0.9 else rng.choice(self.reusable_states() + [None])
            return self.setstate(k, j)
        if r < 0.58:
            return self.freestate(k, rng.choice(live), null_ptr=rng.random() < 0.03)
        if r < 0.66:
            return self.size_call(k, rng.choice(live), null_out=rng.random() < 0.03)
        if r < 0.78:
            return self.serialize_pair(k, rng.choice(live))
        if r < 0.9:
            return self.deserialize_call(k)
        return self.roundtrip(k)

    def roundtrip(self, k):
        """Serialised states through several hops: serialise a state, load a
        blob into an existing state, serialise that again, load it into a new
        one and restore it (the model knows what each should hold)."""
        rng = self.rng
        live = self.live_states()
        a = rng.choice(live)
        b = rng.choice(live)
        steps = [lambda: self.size_call(k, a)]
        if rng.random() < 0.5 or not self.ns["blob"]:
            steps = [lambda: self.size_call(k, b), lambda: self.serialize_call(k, b)] + \
                (steps if rng.random() < 0.7 else [])
        last = {}

        def load_into_a():
            blobs = sorted(self.ns["blob"])
            if not blobs:
                return None
            j = blobs[-1]
            return mk("fmi2DeSerializeFMUstate", f"deserialize({C(k)}, {j}, {a}, [])", slot=k, blob=j, st=a,
                      ops=[], changed=False)

        def again():
            call = self.serialize_call(k, a)
            last["blob"] = call["i"]["blob"]
            return call

        def load_new():
            if "blob" not in last:
                return None
            j, self.n_st = self.n_st, self.n_st + 1
            last["st"] = j
            return mk("fmi2DeSerializeFMUstate", f"deserialize({C(k)}, {last['blob']}, {j}, [])", slot=k,
                      blob=last["blob"], st=j, ops=[], changed=False)

        def restore():
            return self.setstate(k, last["st"]) if "st" in last else None

        steps += [load_into_a, again, load_new, restore]
        self.queue.extend(steps[1:])
        return steps[0]()

    def cross_instance(self, k, other, s):
        """One instance's FMU state serialised by another: captured, changed,
        sized by the other, freed, captured again (the allocator tends to give
        the new state the freed one's address), serialised by the other,
        loaded and restored."""
        rng = self.rng
        j1, j2, j3 = self.n_st, self.n_st + 1, self.n_st + 2
        self.n_st += 3
        pool = self.scene.of("Real", ("input",) if s.state == SC else ("parameter", "input"))
        v = rng.choice(pool)
        change = self.set_call(k, "Real", [v.vr], [(v.start or 0.1) * 1.25 + 0.01])
        last = {}

        def serialize_by_other():
            call = self.serialize_call(other, j2)
            last["blob"] = call["i"]["blob"]
            return call

        def load():
            if "blob" not in last:
                return None
            return mk("fmi2DeSerializeFMUstate", f"deserialize({C(k)}, {last['blob']}, {j3}, [])", slot=k,
                      blob=last["blob"], st=j3, ops=[], changed=False)

        self.queue.extend([change, self.size_call(other, j1), self.freestate(k, j1), self.getstate(k, j2),
                           self.size_call(other, j2), serialize_by_other, load, lambda: self.setstate(k, j3)])
        return self.getstate(k, j1)

    # -- hostile masters --------------------------------------------------------------
    def hostile(self):
        """One call sequence no master should make: free twice, a call after free,
        a freed FMU state used through a copy of its pointer."""
        rng = self.rng
        k = next((k for k in self.live_slots() if self.model.slots[k].live), None)
        if k is None:
            return []
        act = rng.choice(["free-twice", "free-twice", "after-free", "after-free", "stale-state"])
        if act == "free-twice":
            return [self.free(k), self.free(k)]
        if act == "after-free":
            then = rng.choice(["dostep", "get", "set", "terminate", "reset", "getstate", "enter", "status",
                               "debug"])
            follow = {"dostep": lambda: self.dostep(k), "get": lambda: self.get_call(k),
                      "set": lambda: self.set_call(k), "terminate": lambda: self.simple("fmi2Terminate", k),
                      "reset": lambda: self.simple("fmi2Reset", k), "getstate": lambda: self.getstate(k),
                      "enter": lambda: self.simple("fmi2EnterInitializationMode", k),
                      "status": lambda: self.status_call(k), "debug": lambda: self.debug(k)}[then]
            return [self.free(k), follow]
        j, self.n_st = self.n_st, self.n_st + 2
        then = rng.choice(["setstate", "freestate", "size", "getstate"])
        follow = {"setstate": lambda: self.setstate(k, j + 1), "freestate": lambda: self.freestate(k, j + 1),
                  "size": lambda: self.size_call(k, j + 1), "getstate": lambda: self.getstate(k, j + 1)}[then]
        return [self.getstate(k, j),
                mk("stateAlias", f"st[{j + 1}] = P(st[{j}].value); _s = _out = None", dst=j + 1, src=j),
                self.freestate(k, j), follow]


# ---------------------------------------------------------------------------
# The child: runs sequences (or replays) and reports every call.
# ---------------------------------------------------------------------------

_LIBS = {}


def library(ns, scene: Scene):
    """The unit's binary for `scene`, loaded once per distinct file (all
    scenes of a build share one)."""
    if scene.digest not in _LIBS:
        import ctypes
        _LIBS[scene.digest] = ns["bind"](ctypes.CDLL(str(scene.binary)))
    return _LIBS[scene.digest]


def clear_dir(path: Path):
    for root, dirs, files in os.walk(path, topdown=False):
        for f in files:
            try:
                os.unlink(os.path.join(root, f))
            except OSError:
                pass
        for d in dirs:
            try:
                os.rmdir(os.path.join(root, d))
            except OSError:
                pass


def namespace(unpacked: dict) -> dict:
    ns = {"__name__": "mpldd_fuzz_calls"}
    exec(HELPERS, ns)
    ns["res_of"] = lambda scene: (Path(unpacked[scene]) / "resources").as_uri().encode()
    return ns


def begin_sequence(ns, scene: Scene):
    from collections import defaultdict
    P = ns["P"]
    ns["c"], ns["st"] = defaultdict(lambda: None), defaultdict(P)
    ns["blob"], ns["size"] = defaultdict(bytes), defaultdict(int)
    ns["RES"], ns["SCENE"], ns["lib"] = scene.res, scene.name, library(ns, scene)


def run_calls(ns, model: Model, source, emit, observe=None) -> bool:
    """Executes the calls of `source`, reporting each before and after; False
    when the harness itself failed."""
    logs = ns["LOGS"]
    for k, call in enumerate(source):
        tags = model.pre(call)
        emit({"t": "b", "k": k, "call": call, "tags": tags})
        del logs[:]
        ns["_s"] = ns["_out"] = None
        t0 = time.perf_counter()
        try:
            exec(call["code"], ns)
        except Exception:
            emit({"t": "x", "k": k, "tb": traceback.format_exc()})
            return False
        ms = (time.perf_counter() - t0) * 1000.0
        status, out = ns["_s"], ns["_out"]
        got = list(logs)
        try:
            found = model.apply(k, call, status, out, got)
        except Exception:
            emit({"t": "x", "k": k, "tb": traceback.format_exc()})
            return False
        if found:
            tail = [f"{STATUS_NAMES.get(l[1], l[1])} {l[2]}: {(l[4] or '')[:300]}" for l in got[-3:]]
            for f in found:
                f["log"] = tail
        emit({"t": "e", "k": k, "s": status, "ms": round(ms, 3), "f": found})
        if observe is not None:
            observe(call, status, out)
    return True


def child_main(unpacked_file: str):
    import resource
    limit = ADDRESS_SPACE_GIB << 30
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    proto = os.fdopen(os.dup(1), "w", buffering=1)
    os.dup2(2, 1)  # anything else written to stdout goes to stderr
    sys.stdout = sys.stderr
    spec = json.loads(Path(unpacked_file).read_text())
    scenes = {name: Scene(name, Path(spec["fmus"]) / f"{name}.fmu", d, spec["scenes"][name])
              for name, d in spec["unpacked"].items()}
    ns = namespace(spec["unpacked"])
    scratch = Path(spec["scratch"]) / f"cwd-{os.getpid()}"
    scratch.mkdir(parents=True, exist_ok=True)
    os.chdir(scratch)

    def emit(message):
        proto.write(json.dumps(message) + "\n")

    for line in sys.stdin:
        cmd = json.loads(line)
        if cmd["cmd"] == "quit":
            break
        if cmd["cmd"] == "seq":
            gen = Generator(cmd["seed"], cmd["index"], scenes, ns)
            begin_sequence(ns, gen.scene)
            emit({"t": "s", "index": cmd["index"], "scene": gen.scene.name, "family": gen.family})
            ok = run_calls(ns, gen.model, gen, emit, gen.observe)
            model = gen.model
        else:  # replay
            scene = scenes[cmd["scene"]]
            begin_sequence(ns, scene)
            model = Model(scenes, scene)
            emit({"t": "s", "index": cmd.get("index"), "scene": scene.name, "family": "replay"})
            ok = run_calls(ns, model, iter(cmd["calls"]), emit)
        leave = model.poisoned or not ok
        emit({"t": "done", "exit": leave})
        if os.listdir(scratch):  # ParaView output and the like
            clear_dir(scratch)
        if leave:
            break
    proto.flush()
    clear_dir(scratch)
    os.rmdir(scratch)
    os._exit(0)


# ---------------------------------------------------------------------------
# The parent: schedules sequences on children, enforces the deadline.
# ---------------------------------------------------------------------------


def proc_status(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            fields = dict(line.split(":", 1) for line in f if ":" in line)
        return int(fields["VmRSS"].split()[0]) // 1024, int(fields["Threads"])
    except (OSError, KeyError, ValueError):
        return 0, 0


class Child:
    def __init__(self, spec_file: str, errdir: Path, n: int):
        self.spec_file, self.errpath, self.n = spec_file, errdir / f"child-{n}.err", n
        self.proc = None
        self.starts = 0

    def start(self):
        import subprocess
        err = open(self.errpath, "ab")
        self.err_offset = err.tell()
        self.proc = subprocess.Popen([sys.executable, str(Path(__file__).resolve()), "--child", self.spec_file],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err,
                                     start_new_session=True)
        err.close()
        self.buf = b""
        self.index = self.scene = None
        self.calls, self.inflight = [], None
        self.statuses = []
        self.exiting = False
        self.starts += 1
        self.last_probe = 0.0

    @property
    def fd(self):
        return self.proc.stdout.fileno()

    def send(self, obj):
        try:
            self.proc.stdin.write((json.dumps(obj) + "\n").encode())
            self.proc.stdin.flush()
            return True
        except (BrokenPipeError, OSError):
            return False

    def read(self):
        """The messages available now; None at end of file."""
        data = os.read(self.fd, 1 << 20)
        if not data:
            return None
        self.buf += data
        *lines, self.buf = self.buf.split(b"\n")
        return [json.loads(line) for line in lines if line.strip()]

    def kill(self):
        if self.proc and self.proc.poll() is None:
            self.proc.kill()
        if self.proc:
            self.proc.wait()

    def stop(self):
        import subprocess
        if self.proc and self.proc.poll() is None:
            self.send({"cmd": "quit"})
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.kill()
        for pipe in (self.proc.stdin, self.proc.stdout):
            try:
                pipe.close()
            except OSError:
                pass

    def stderr_tail(self, limit=600):
        """What the child wrote to stderr during this run: its beginning (the
        reason: a panic, glibc's "double free detected") and its end."""
        try:
            with open(self.errpath, "rb") as f:
                f.seek(self.err_offset)
                text = f.read().decode("utf-8", "replace").strip()
        except OSError:
            return ""
        if len(text) <= limit:
            return text
        return text[:limit // 2] + " [...] " + text[-limit // 2:]


def describe_exit(rc):
    import signal
    if rc is None:
        return "still running"
    if rc < 0:
        try:
            return f"killed by {signal.Signals(-rc).name}"
        except ValueError:
            return f"killed by signal {-rc}"
    return f"exit status {rc}"


class Campaign:
    """Runs sequences [0, sequences) of `seed` on `workers` children."""

    def __init__(self, fmus, seed=DEFAULT_SEED, sequences=DEFAULT_SEQUENCES, deadline=DEFAULT_DEADLINE,
                 workers=DEFAULT_WORKERS, log=print):
        self.fmus = Path(fmus)
        self.seed, self.sequences, self.deadline, self.workers = seed, sequences, deadline, workers
        self.log = log
        import tempfile
        self.tmp = Path(tempfile.mkdtemp(prefix="mpldd-fuzz-"))
        unpacked = unpack_all(self.fmus, self.tmp / "fmus")
        self.scenes = {n: Scene(n, self.fmus / f"{n}.fmu", d) for n, d in unpacked.items()}
        self.spec_file = str(self.tmp / "spec.json")
        Path(self.spec_file).write_text(json.dumps({
            "fmus": str(self.fmus), "unpacked": unpacked, "scratch": str(self.tmp),
            "scenes": {n: sc.spec() for n, sc in self.scenes.items()}}))
        self.findings = {}  # (kind, function) -> {"count", "examples"}
        self.stats = {"sequences": 0, "calls": 0, "restarts": 0, "slow": [], "families": {},
                      "harness": 0, "by_fn": {}}

    def close(self):
        import shutil
        shutil.rmtree(self.tmp, ignore_errors=True)

    # -- findings ---------------------------------------------------------------------
    def record(self, child, kind, function, detail, upto, log=()):
        calls = [dict(c) for c in child.calls[:upto + 1]]
        tags = sorted({t for c in calls for t in c.get("tags", ())})
        kind = qualify(kind, tags)
        finding = {"kind": kind, "function": function, "detail": detail, "seed": self.seed,
                   "index": child.index, "scene": child.scene, "calls": calls, "tags": tags,
                   "log": list(log)}
        entry = self.findings.setdefault((kind, function), {"count": 0, "examples": []})
        entry["count"] += 1
        entry["examples"].append(finding)
        entry["examples"].sort(key=lambda f: (len(f["tags"]), len(f["calls"])))
        del entry["examples"][3:]
        if entry["count"] == 1:
            self.log(f"  finding: {kind} in {function} (seed {self.seed}, sequence {child.index}): {detail[:200]}")

    def handle(self, child, m):
        t = m["t"]
        if t == "s":
            child.scene = m["scene"]
            fam = self.stats["families"]
            fam[m["family"]] = fam.get(m["family"], 0) + 1
        elif t == "b":
            call = m["call"]
            call["tags"] = m["tags"]
            child.calls.append(call)
            child.inflight = (m["k"], call, time.monotonic())
        elif t == "e":
            k = m["k"]
            child.inflight = None
            child.calls[k]["status"] = m["s"]
            self.stats["calls"] += 1
            fn = child.calls[k]["fn"]
            tot = self.stats["by_fn"].setdefault(fn, [0, 0.0])
            tot[0] += 1
            tot[1] += m["ms"] / 1000.0
            if m["ms"] > 1000.0:
                self.stats["slow"].append((m["ms"], child.calls[k]["fn"], child.scene, self.seed, child.index, k))
            for f in m["f"]:
                self.record(child, f["kind"], f["function"], f["detail"], f["call"], f.get("log", ()))
        elif t == "x":
            self.stats["harness"] += 1
            self.record(child, "harness-error", child.calls[m["k"]]["fn"] if m["k"] < len(child.calls) else "?",
                        m["tb"].strip().splitlines()[-1], m["k"], m["tb"].splitlines()[-6:])
        elif t == "done":
            self.stats["sequences"] += 1
            child.index, child.calls, child.inflight = None, [], None
            child.exiting = m["exit"]

    def failed_call(self, child, kind, detail):
        """The child died or was killed: a finding at the call in flight."""
        if child.inflight is not None:
            k, call, _ = child.inflight
            self.record(child, kind, call["fn"], detail, k)
        elif child.index is not None:
            k = len(child.calls) - 1
            fn = child.calls[k]["fn"] if k >= 0 else "(between calls)"
            self.record(child, kind + "-between-calls", fn, detail, k)

    # -- the run -------------------------------------------------------------------------
    def run(self):
        import selectors
        t0 = time.monotonic()
        todo = list(range(self.sequences))
        todo.reverse()
        sel = selectors.DefaultSelector()
        children = [Child(self.spec_file, self.tmp, n) for n in range(self.workers)]
        for ch in children:
            ch.start()
            sel.register(ch.proc.stdout, selectors.EVENT_READ, ch)

        def restart(ch):
            sel.unregister(ch.proc.stdout)
            ch.kill()
            ch.proc.stdout.close()
            ch.proc.stdin.close()
            ch.start()
            self.stats["restarts"] += 1
            sel.register(ch.proc.stdout, selectors.EVENT_READ, ch)

        last_report = t0
        while True:
            for ch in children:
                if ch.index is None and not ch.exiting and todo:
                    ch.index = todo.pop()
                    ch.calls = []
                    if not ch.send({"cmd": "seq", "seed": self.seed, "index": ch.index}):
                        self.failed_call(ch, "crash", "the child is gone")
                        restart(ch)
            if not todo and all(ch.index is None for ch in children):
                break
            for key, _ in sel.select(timeout=0.05):
                ch = key.data
                messages = ch.read()
                if messages is None:
                    rc = ch.proc.wait()
                    if ch.index is not None:
                        self.failed_call(ch, "crash", f"{describe_exit(rc)}; stderr: {ch.stderr_tail() or '(empty)'}")
                    restart(ch)
                    continue
                for m in messages:
                    self.handle(ch, m)
            now = time.monotonic()
            for ch in children:
                if ch.inflight is None:
                    continue
                k, call, since = ch.inflight
                over = None
                if now - since > self.deadline:
                    over = ("timeout", f"no return after {self.deadline:g} s")
                elif now - ch.last_probe > 0.5:
                    ch.last_probe = now
                    rss, threads = proc_status(ch.proc.pid)
                    if rss > MAX_RSS_MIB:
                        over = ("resource-memory", f"{rss} MiB resident (limit {MAX_RSS_MIB})")
                    elif threads > MAX_THREADS:
                        over = ("resource-threads", f"{threads} threads (limit {MAX_THREADS})")
                if over:
                    ch.kill()
                    self.failed_call(ch, over[0], f"{over[1]}, {now - since:.1f} s into the call")
                    restart(ch)
            if now - last_report > 15:
                last_report = now
                done = self.sequences - len(todo) - sum(ch.index is not None for ch in children)
                self.log(f"  ... {done}/{self.sequences} sequences, {self.stats['calls']} calls, "
                         f"{now - t0:.0f} s, {len(self.findings)} distinct findings")
        for ch in children:
            sel.unregister(ch.proc.stdout)
            ch.stop()
        self.stats["seconds"] = time.monotonic() - t0
        import resource
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        self.stats["cpu"] = usage.ru_utime + usage.ru_stime
        return self.findings


# ---------------------------------------------------------------------------
# Shrinking and replays.
# ---------------------------------------------------------------------------

HOSTILE_TAGS = ("double-free", "after-free", "stale-state", "crafted-state")
STATE_TAGS = ("reloaded-state", "foreign-state")


def qualify(kind, tags):
    """The kind of a finding in a sequence with calls tagged `tags`: after
    undefined behaviour of the master (a call after free, ...) a class of its
    own; a restore after a state path of note (a reloaded or another
    instance's state) likewise."""
    if "[" in kind:
        return kind
    hostile = [t for t in HOSTILE_TAGS if t in tags]
    if hostile:
        return f"{kind}[{hostile[0]}]"
    special = [t for t in STATE_TAGS if t in tags]
    if special:  # what the model expects after such a restore rests on the defect
        return f"{kind}[{special[0]}]"
    return kind
OBSERVERS = {"fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2GetTypesPlatform",
             "fmi2GetVersion", "fmi2CancelStep", "fmi2GetDirectionalDerivative",
             "fmi2GetRealOutputDerivatives", "fmi2SetRealInputDerivatives", *STATUS_FUNCS}
PROCESS_KINDS = ("crash", "timeout", "resource")


class Replayer:
    """A child for replays: run(scene, calls) -> the (kind, function) pairs seen."""
    made = 0

    def __init__(self, campaign: Campaign):
        self.campaign = campaign
        Replayer.made += 1
        self.child = Child(campaign.spec_file, campaign.tmp, 100 + Replayer.made)
        self.child.start()
        self.runs = 0

    def run(self, scene, calls, deadline):
        import selectors
        self.runs += 1
        ch = self.child
        if ch.exiting or ch.proc.poll() is not None:
            ch.kill()
            ch.start()
        seen = set()
        self.tags = []  # per call, as this run tagged it
        clean = [{"fn": c["fn"], "code": c["code"], "i": c["i"]} for c in calls]
        ch.calls, ch.inflight, ch.index = [], None, -1
        if not ch.send({"cmd": "replay", "scene": scene, "calls": clean}):
            ch.kill()
            ch.start()
            return seen
        sel = selectors.DefaultSelector()
        sel.register(ch.proc.stdout, selectors.EVENT_READ)
        try:
            while True:
                if sel.select(timeout=0.05):
                    messages = ch.read()
                    if messages is None:
                        ch.proc.wait()
                        if ch.inflight is not None:
                            seen.add(self.qualify("crash", ch.inflight[1]["fn"]))
                        ch.start()
                        return seen
                    for m in messages:
                        if m["t"] == "b":
                            m["call"]["tags"] = m["tags"]
                            self.tags.append(m["tags"])
                            ch.inflight = (m["k"], m["call"], time.monotonic())
                        elif m["t"] == "e":
                            ch.inflight = None
                            seen.update(self.qualify(f["kind"], f["function"]) for f in m["f"])
                        elif m["t"] == "done":
                            ch.exiting = m["exit"]
                            return seen
                if ch.inflight is not None:
                    k, call, since = ch.inflight
                    rss, threads = proc_status(ch.proc.pid)
                    kind = ("timeout" if time.monotonic() - since > deadline else
                            "resource-memory" if rss > MAX_RSS_MIB else
                            "resource-threads" if threads > MAX_THREADS else None)
                    if kind:
                        ch.kill()
                        seen.add(self.qualify(kind, call["fn"]))
                        ch.start()
                        return seen
        finally:
            sel.close()

    def qualify(self, kind, function):
        return qualify(kind, {t for tags in self.tags for t in tags}), function

    def close(self):
        self.child.stop()


def shrink(replayer: Replayer, finding, seconds: float, deadline: float):
    """A shorter list of calls that still shows (kind, function): static slices
    first, then delta debugging over the calls before the failing one."""
    target = (finding["kind"], finding["function"])
    calls = finding["calls"]
    scene = finding["scene"]
    end = time.monotonic() + seconds
    call_deadline = min(deadline, 5.0) if finding["kind"].startswith(PROCESS_KINDS) else deadline

    def test(candidate):
        if time.monotonic() > end:
            return False
        if target in replayer.run(scene, candidate, call_deadline):
            tags[:] = replayer.tags
            return True
        return False

    tags = []

    prefix, last = calls[:-1], calls[-1]
    if finding["kind"].startswith(PROCESS_KINDS):
        quiet = [c for c in prefix if c["fn"] not in OBSERVERS and c.get("status") != ERROR]
        if len(quiet) < len(prefix) and test(quiet + [last]):
            prefix = quiet
        else:
            quiet = [c for c in prefix if c["fn"] not in OBSERVERS]
            if len(quiet) < len(prefix) and test(quiet + [last]):
                prefix = quiet
    n = 2
    while prefix and time.monotonic() < end:
        chunk = max(1, math.ceil(len(prefix) / n))
        parts = [prefix[i:i + chunk] for i in range(0, len(prefix), chunk)]
        for j in range(len(parts)):
            candidate = [c for q, part in enumerate(parts) if q != j for c in part]
            if test(candidate + [last]):
                prefix = candidate
                n = max(n - 1, 2)
                break
        else:
            if chunk == 1:
                break
            n = min(len(prefix), n * 2)
    out = prefix + [last]
    if tags:  # the tags of the run that kept this list
        out = [dict(c, tags=t) for c, t in zip(out, tags + [[]] * (len(out) - len(tags)))]
    return out


def one_line(text, limit=300):
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[:limit] + "..."


def render_replay(finding, fmus, total=None) -> str:
    calls = finding["calls"]
    warning = ""
    if finding["kind"].startswith(("timeout", "resource")):
        warning = ("\n# The last call does not return (or spawns threads without end): run this "
                   "under `timeout 60`.")
    elif finding["kind"].startswith("crash"):
        warning = "\n# The last call kills the process."
    head = REPLAY_PRELUDE.format(warning=warning, kind=finding["kind"], function=finding["function"],
                                 detail=one_line(finding["detail"]), seed=finding["seed"],
                                 index=finding["index"], calls=len(calls), total=total or len(calls),
                                 fmus=str(fmus), scene=finding["scene"])
    return head + HELPERS + REPLAY_LOAD + "\n".join(replay_body(finding)) + "\n"


def replay_body(finding):
    calls = finding["calls"]
    lines = []
    for n, c in enumerate(calls):
        line = c["code"]
        if n == len(calls) - 1:
            line += f"  # <- {finding['kind']}"
        lines.append(line)
    return lines


def finalize(campaign: Campaign, out_dir: Path, minimize: float, log=print):
    """Shrinks one example of each distinct finding (in parallel, one replay
    child per worker, at most `minimize` seconds each) and writes its replay."""
    import queue
    import threading
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    items = sorted(campaign.findings.items())
    work = queue.Queue()
    for n, item in enumerate(items):
        work.put((n, item))
    report = [None] * len(items)

    def worker():
        replayer = None
        try:
            while True:
                try:
                    n, ((kind, function), entry) = work.get_nowait()
                except queue.Empty:
                    return
                finding = dict(entry["examples"][0])
                total = len(finding["calls"])
                if minimize > 0 and kind != "harness-error":
                    replayer = replayer or Replayer(campaign)
                    t0 = time.monotonic()
                    finding["calls"] = shrink(replayer, finding, minimize, campaign.deadline)
                    finding["tags"] = sorted({t for c in finding["calls"] for t in c.get("tags", ())})
                    log(f"  shrunk {kind} in {function}: {total} -> {len(finding['calls'])} calls "
                        f"({time.monotonic() - t0:.1f} s)")
                name = f"{n + 1:02d}-{kind}-{function}".replace("[", "_").replace("]", "")
                path = out_dir / f"{name}.py"
                path.write_text(render_replay(finding, campaign.fmus, total))
                report[n] = {**finding, "count": entry["count"], "replay": str(path), "total": total}
        finally:
            if replayer is not None:
                replayer.close()

    threads = [threading.Thread(target=worker) for _ in range(max(1, campaign.workers))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return report


def format_report(campaign: Campaign, report) -> str:
    st = campaign.stats
    lines = [f"mpldd FMI fuzzer: seed {campaign.seed}, {st['sequences']} sequences, {st['calls']} calls, "
             f"{st.get('seconds', 0):.0f} s ({st.get('cpu', 0):.0f} s CPU of the children), "
             f"{st['restarts']} child restarts, FMUs {campaign.fmus}",
             "families: " + ", ".join(f"{k} {v}" for k, v in sorted(st["families"].items()))]
    if st["slow"]:
        slow = sorted(st["slow"], reverse=True)[:5]
        lines.append("slowest calls: " + "; ".join(f"{fn} {ms / 1000:.1f} s ({scene}, seq {i} call {k})"
                                                   for ms, fn, scene, _, i, k in slow))
    top = sorted(st["by_fn"].items(), key=lambda kv: -kv[1][1])[:6]
    lines.append("time in calls: " + ", ".join(f"{fn} {n}x {t:.1f} s" for fn, (n, t) in top))
    lines.append(f"{len(report)} distinct findings (kind in function):")
    for n, f in enumerate(report):
        tags = f" [{', '.join(f['tags'])}]" if f["tags"] else ""
        lines.append(f"\n[{n + 1}] {f['kind']} in {f['function']} - seen {f['count']}x; "
                     f"scene {f['scene']}, seed {f['seed']}, sequence {f['index']}{tags}")
        lines.append(f"    {one_line(f['detail'], 400)}")
        for l in f.get("log", [])[-2:]:
            lines.append(f"    unit said: {one_line(l, 300)}")
        lines.append(f"    replay ({len(f['calls'])} of {f['total']} calls): {f['replay']}")
        for line in replay_body(f):
            lines.append(f"      {line if len(line) < 400 else line[:400] + ' ...'}")
    return "\n".join(lines)


def settings_from_env(**over):
    env = os.environ
    settings = {
        "seed": int(env.get("MPLDD_FUZZ_SEED", DEFAULT_SEED)),
        "sequences": int(env.get("MPLDD_FUZZ_SEQUENCES", DEFAULT_SEQUENCES)),
        "fmus": Path(env.get("MPLDD_FUZZ_FMUS", DEFAULT_FMUS)),
        "deadline": float(env.get("MPLDD_FUZZ_DEADLINE", DEFAULT_DEADLINE)),
        "workers": int(env.get("MPLDD_FUZZ_WORKERS", DEFAULT_WORKERS)),
        "out": env.get("MPLDD_FUZZ_OUT") or __import__("tempfile").mkdtemp(prefix="mpldd-fuzz-replays-"),
        "minimize": float(env.get("MPLDD_FUZZ_MINIMIZE", DEFAULT_MINIMIZE)),
    }
    settings.update({k: v for k, v in over.items() if v is not None})
    return settings


def fuzz(seed, sequences, fmus, deadline, workers, out, minimize, log=print):
    """Runs a campaign; returns (report text, distinct findings)."""
    campaign = Campaign(fmus, seed=seed, sequences=sequences, deadline=deadline, workers=workers, log=log)
    try:
        log(f"fuzzing {sequences} sequences of seed {seed} on {workers} children "
            f"(deadline {deadline:g} s per call, FMUs {fmus})")
        campaign.run()
        report = finalize(campaign, out, minimize, log)
        return format_report(campaign, report), report
    finally:
        campaign.close()


def show_sequence(seed, index, fmus):
    """Runs one sequence in this process, printing every call (for debugging the fuzzer)."""
    import shutil
    import tempfile
    tmp = Path(tempfile.mkdtemp(prefix="mpldd-fuzz-show-"))
    try:
        unpacked = unpack_all(Path(fmus), tmp)
        scenes = {n: Scene(n, Path(fmus) / f"{n}.fmu", d) for n, d in unpacked.items()}
        ns = namespace(unpacked)
        ns["VERBOSE"] = True
        gen = Generator(seed, index, scenes, ns)
        begin_sequence(ns, gen.scene)
        print(f"# sequence {index} of seed {seed}: scene {gen.scene.name}, family {gen.family}")

        def emit(m):
            if m["t"] == "b":
                print(f"[{m['k']}] {m['call']['code']}" + (f"   # {m['tags']}" if m["tags"] else ""))
            elif m["t"] == "e":
                if m["ms"] > 100:
                    print(f"    ({m['ms'] / 1000:.2f} s)")
                for f in m["f"]:
                    print(f"    FINDING {f['kind']} in {f['function']}: {f['detail']}")
            elif m["t"] == "x":
                print(m["tb"])

        cwd = os.getcwd()
        os.chdir(tmp)
        try:
            run_calls(ns, gen.model, gen, emit, gen.observe)
        finally:
            os.chdir(cwd)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--child"]:
        child_main(argv[1])
        return 0
    import argparse
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seed", type=int)
    p.add_argument("--sequences", type=int)
    p.add_argument("--fmus", type=Path)
    p.add_argument("--deadline", type=float)
    p.add_argument("--workers", type=int)
    p.add_argument("--out")
    p.add_argument("--minimize", type=float, help="seconds to shrink each finding (0: off)")
    p.add_argument("--show", type=int, metavar="INDEX", help="run one sequence here, printing its calls")
    a = p.parse_args(argv)
    s = settings_from_env(seed=a.seed, sequences=a.sequences, fmus=a.fmus, deadline=a.deadline,
                          workers=a.workers, out=a.out, minimize=a.minimize)
    if a.show is not None:
        show_sequence(s["seed"], a.show, s["fmus"])
        return 0
    text, report = fuzz(**s)
    print(text)
    print(f"\nreplay scripts in {s['out']}")
    return 1 if report else 0


if __name__ == "__main__":
    sys.exit(main())
