"""Soak: 1,000 instantiate / setup / 10 steps / FMU state / free cycles, four
threads each driving its own instance. Resident memory stays flat after a
warm-up, no file descriptor leaks and no thread is left behind.

The FMUs are the project's (conftest's target/fmu); MPLDD_FMU_DIR points the
test at another directory of FMUs (e.g. ones frozen from a commit)."""
import math
import os
import tempfile
import threading
import time
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

import conftest
from conftest import COARSE, recording_callbacks

SCENE = "falling_blob"
DRIVERS = 4              # Python threads, each with its own instance
CYCLES = 1000            # in all, DRIVERS * 250
WARM_UP = 100            # cycles before the reference sample of the resident memory
SAMPLE_EVERY = 20        # cycles between two samples
STEPS = 10               # fmi2DoStep calls per cycle
H = 0.002                # communication step
WORKERS = 2              # numerics.threads of every instance (its own pool)
RSS_LIMIT_KIB = 5 * 1024
TREND_LIMIT_KIB = 2 * 1024
OUTPUTS = ["fluid2.centroid_y", "fluid2.velocity_y", "fluid2.area", "kinetic_energy",
           "max_speed", "solver.dt"]
FMI2_OK = 0


# --- what the process holds ------------------------------------------------

def resident_kib() -> int:
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))


def open_fds() -> list:
    """The process's open descriptors, each with what it points to (the
    descriptor of the listing itself is gone by the time it is read)."""
    out = []
    for fd in sorted(os.listdir("/proc/self/fd"), key=int):
        try:
            out.append(f"{fd} -> {os.readlink(f'/proc/self/fd/{fd}')}")
        except OSError:
            pass  # the listing's own descriptor, closed meanwhile
    return out


def threads() -> list:
    """The names (comm) of the process's threads."""
    names = []
    for task in os.listdir("/proc/self/task"):
        try:
            with open(f"/proc/self/task/{task}/comm") as f:
                names.append(f.read().strip())
        except OSError:
            pass  # the thread ended meanwhile
    return sorted(names)


def workers(names=None) -> list:
    return [n for n in (threads() if names is None else names) if n.startswith("mpldd")]


# --- the FMU ----------------------------------------------------------------

_unpacked = {}


def unpacked() -> tuple:
    """(directory, model description) of the scene: conftest's extraction of
    target/fmu, or one of MPLDD_FMU_DIR's FMU if that is set."""
    if SCENE not in _unpacked:
        other = os.environ.get("MPLDD_FMU_DIR")
        if other:
            path = Path(other) / f"{SCENE}.fmu"
            if not path.exists():
                pytest.fail(f"{path} is missing (MPLDD_FMU_DIR={other})")
            directory = extract(str(path), tempfile.mkdtemp(prefix=f"mpldd-soak-{SCENE}-"))
        else:
            path = Path(conftest.fmu_path(SCENE))
            directory = conftest.extracted(SCENE)
        _unpacked[SCENE] = (directory, read_model_description(str(path)))
    return _unpacked[SCENE]


class Driver:
    """One library handle and one set of callbacks, instantiated and freed
    again cycle after cycle (the library stays loaded between cycles)."""

    def __init__(self, name: str):
        directory, description = unpacked()
        self.name = name
        self.messages = []
        self.callbacks = recording_callbacks(self.messages, name)
        self.fmu = FMU2Slave(guid=description.guid, unzipDirectory=directory,
                             modelIdentifier="mpldd", instanceName=name)
        refs = {v.name: v.valueReference for v in description.modelVariables}
        self.spacing = refs["numerics.particle_spacing"]
        self.threads = refs["numerics.threads"]
        self.outputs = [refs[n] for n in OUTPUTS]
        self.state_bytes = 0

    def errors(self, worst: int = 2) -> str:
        """The messages logged with a status of `worst` (fmi2Discard) or worse."""
        return "\n".join(m for s, _, m in self.messages if s >= worst)[-2000:]

    def cycle(self, base_threads=None) -> list:
        """instantiate / setup / initialise / 10 steps (an FMU state got,
        serialised, restored from the bytes and freed half-way) / outputs / free."""
        fmu = self.fmu
        fmu.instantiate(callbacks=self.callbacks, loggingOn=False)
        try:
            # FMPy raises on a status worse than a warning; these must be fmi2OK.
            assert fmu.setupExperiment(startTime=0.0, stopTime=1.0) == FMI2_OK, self.errors()
            assert fmu.enterInitializationMode() == FMI2_OK, self.errors()
            fmu.setReal([self.spacing], [COARSE[SCENE]])
            fmu.setInteger([self.threads], [WORKERS])
            assert fmu.exitInitializationMode() == FMI2_OK, self.errors()
            if base_threads is not None:
                # Counted, not named: a worker names itself once it runs.
                seen = threads()
                assert len(seen) == len(base_threads) + WORKERS, \
                    f"instance {self.name}'s pool of {WORKERS}: {base_threads} -> {seen}"
            t = 0.0
            for k in range(STEPS):
                if k == STEPS // 2:
                    state = fmu.getFMUstate()
                    blob = fmu.serializeFMUstate(state)
                    copy = fmu.deSerializeFMUstate(blob)
                    fmu.setFMUstate(copy)
                    fmu.freeFMUstate(copy)
                    fmu.freeFMUstate(state)
                    assert blob, "an empty serialised FMU state"
                    self.state_bytes = len(blob)
                status = fmu.fmi2DoStep(fmu.component, t, H, 1)
                assert status == FMI2_OK, \
                    f"{self.name}: fmi2DoStep at t = {t} returned {status}\n{self.errors()}"
                t += H
            values = fmu.getReal(self.outputs)
            assert all(math.isfinite(v) for v in values), dict(zip(OUTPUTS, values))
            return values
        finally:
            fmu.fmi2FreeInstance(fmu.component)
            fmu.component = None

    def close(self) -> None:
        self.fmu.freeLibrary()


# --- the tests ----------------------------------------------------------------

def test_free_instance_joins_its_workers_before_it_returns():
    """Single-threaded: while an instance lives its pool runs; the moment
    fmi2FreeInstance returns, none of its threads and descriptors remain."""
    before_fds, before_threads = open_fds(), threads()
    driver = Driver("joins")
    base = threads()
    for cycle in range(20):
        driver.cycle(base_threads=base)
        assert not driver.errors(worst=1), driver.errors(worst=1)
        left = threads()
        assert left == base, f"cycle {cycle}: right after fmi2FreeInstance: {base} -> {left}"
        fds = open_fds()
        assert fds == before_fds, f"cycle {cycle}: descriptors {before_fds} -> {fds}"
    driver.close()
    assert threads() == before_threads


def test_soak_a_thousand_cycles_on_four_threads():
    before_fds, before_threads = open_fds(), threads()
    unpacked()  # before the clock: extraction is no part of the soak

    lock = threading.Lock()
    done = [0]
    samples = []          # (cycles completed, VmRSS KiB)
    failures = []
    state_bytes = set()
    stop = threading.Event()

    def drive(index: int):
        driver = None
        try:
            driver = Driver(f"soak-{index}")
            for _ in range(CYCLES // DRIVERS):
                if stop.is_set():
                    break
                driver.cycle()
                assert not driver.errors(worst=1), driver.errors(worst=1)
                with lock:
                    done[0] += 1
                    if done[0] % SAMPLE_EVERY == 0:
                        samples.append((done[0], resident_kib()))
            state_bytes.add(driver.state_bytes)
        except BaseException as error:  # reported by the main thread
            failures.append(f"soak-{index}: {error!r}")
            stop.set()
        finally:
            if driver is not None:
                driver.close()

    start = time.perf_counter()
    pool = [threading.Thread(target=drive, args=(k,), name=f"soak-{k}") for k in range(DRIVERS)]
    for t in pool:
        t.start()
    for t in pool:
        t.join()
    seconds = time.perf_counter() - start
    assert not failures, failures[0]
    assert done[0] == CYCLES

    # Threads: every instance is freed, so no worker of any may be left (none
    # beyond those before, which are no soak instance's); the Python drivers
    # themselves are gone once the kernel has reaped them.
    left = workers()[len(workers(before_threads)):]
    after_threads = threads()
    deadline = time.monotonic() + 2.0
    while after_threads != before_threads and time.monotonic() < deadline:
        time.sleep(0.01)
        after_threads = threads()
    after_fds = open_fds()

    # Both sides are peaks (a sample's value depends on how far the other
    # instances are through their cycles): the warm-up's last samples' highest
    # against the highest after it.
    warm = max(kib for n, kib in samples if WARM_UP * 0.6 <= n <= WARM_UP)
    after = [kib for n, kib in samples if n > WARM_UP]
    peak = max(after)
    head, tail = after[:5], after[-5:]
    trend = sum(tail) / len(tail) - sum(head) / len(head)
    report = (f"{CYCLES} cycles in {seconds:.1f} s, FMU state {sorted(state_bytes)} bytes; "
              f"VmRSS KiB at the end of the warm-up ({WARM_UP} cycles) {warm}, max after {peak} "
              f"(+{peak - warm}), last {after[-1]}, trend (last 5 - first 5 after warm-up) "
              f"{trend:+.0f}; samples (cycle, KiB) {samples}; "
              f"fds before {len(before_fds)} after {len(after_fds)}; "
              f"threads before {len(before_threads)} {before_threads} "
              f"after {len(after_threads)} {after_threads}; mpldd workers left {left}")
    print(report)
    assert not left, f"worker threads left behind: {left}\n{report}"
    assert after_threads == before_threads, f"threads left behind\n{report}"
    assert after_fds == before_fds, \
        f"descriptors {sorted(set(after_fds) - set(before_fds))} leaked\n{report}"
    assert peak - warm <= RSS_LIMIT_KIB, f"resident memory grew {peak - warm} KiB\n{report}"
    assert trend <= TREND_LIMIT_KIB, f"resident memory climbs {trend:.0f} KiB\n{report}"
