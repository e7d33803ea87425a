"""The FMPy calls of the validation: a scene's run, a run to its end or to the
unit's stop, variants of a scene file, and what a run leaves behind (the
unit's log lines, its ParaView files)."""
import re
import subprocess
import tempfile
import time
import tomllib
from pathlib import Path

import numpy as np
from fmpy import simulate_fmu

from .paths import CASES, FMU, MPLDD, ROOT

# The unit's log lines of the current run. FMPy's C logger proxy keeps the
# first Python logger of the process, so there is one, writing here.
LOG = []


def _logger(component, instance_name, status, category, message):
    LOG.append(message.decode(errors="replace") if isinstance(message, bytes) else str(message))


def run(scene, stop, interval, values, vtk=None, step_finished=None):
    """Simulates a scene's FMU (`scene` names one in target/fmu, or is the
    Path of one); returns the result and the wall time. The unit's log lines
    of the run are in LOG."""
    values = dict(values)
    if vtk:
        values["output.vtk_dir"] = vtk
        values["output.vtk_interval"] = stop
    LOG.clear()
    started = time.perf_counter()
    fmu = scene if isinstance(scene, Path) else FMU / f"{scene}.fmu"
    result = simulate_fmu(str(fmu), stop_time=stop, output_interval=interval,
                          start_values=values, logger=_logger, step_finished=step_finished)
    return result, time.perf_counter() - started


def run_to_end(scene, stop, interval, values):
    """Like `run`, but a run the unit stops (fmi2Error or fmi2Discard) gives
    what was recorded up to the stop (None if nothing), the wall time and the
    unit's log line saying why, instead of raising."""
    recorded = []

    def keep(_, recorder):
        recorded[:] = [recorder]
        return True

    started = time.perf_counter()
    try:
        result, wall = run(scene, stop, interval, values, step_finished=keep)
    except Exception:
        why = next((line for line in reversed(LOG) if "could not be completed" in line), LOG[-1:])
        partial = recorded[0].result() if recorded else None
        return partial, time.perf_counter() - started, why
    why = next((line for line in reversed(LOG) if "could not be completed" in line), None)
    return result, wall, why


def reason(why):
    """The unit's log line saying why a run stopped, or "stopped" without one."""
    return why if isinstance(why, str) else "stopped"


def stopped_early(result, stop):
    """The time a run reached, if fmi2DoStep discarded a step before `stop`
    (FMPy then returns what it recorded); None when it reached the end."""
    reached = result["time"][-1]
    return reached if reached < stop - 1e-9 else None


def rate(result, wall):
    """Point-steps per second."""
    return result["solver.points"][-1] * result["solver.steps"][-1] / wall


def scene_file(scene):
    """A scene file in cases/, parsed."""
    return tomllib.loads((CASES / f"{scene}.toml").read_text())


def scene_spacing(scene):
    """The point spacing a scene file in cases/ sets, m."""
    return scene_file(scene)["numerics"]["particle_spacing"]


def scene_box(scene):
    """The domain box of a scene file in cases/ (its walls in every scene)."""
    domain = scene_file(scene)["domain"]
    return domain["min"], domain["max"]


def build_commit(ref):
    """The release binary and library of commit `ref`, built once in
    target/perf-before/REF from `git archive` (the before-runs of make perf
    and of make validate)."""
    home = ROOT / "target" / "perf-before" / ref
    binary = home / "target" / "release" / "mpldd"
    library = home / "target" / "release" / "libmpldd.so"
    if not (binary.exists() and library.exists()):
        source = home / "source"
        source.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", ref], check=True,
                                 capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(source)], input=archive, check=True)
        subprocess.run(["cargo", "build", "--release", "--target-dir", str(home / "target")],
                       cwd=source, check=True)
    return binary, library


def pack(scene, fmu, build=None):
    """Packs a scene file into an FMU with this tree's build, or with the
    (binary, library) of `build_commit`."""
    if build is None:
        subprocess.run([str(MPLDD), "pack", str(scene), "-o", str(fmu)], check=True)
    else:
        binary, library = build
        subprocess.run([str(binary), "pack", str(scene), "-o", str(fmu), "--library", str(library)],
                       check=True)
    return fmu


def square_variant_fmu(name, replacements, build=None):
    """An FMU of cases/square_droplet.toml with each (old, new) text replaced
    (packed as `pack` does with `build`)."""
    text = (CASES / "square_droplet.toml").read_text()
    for old, new in replacements:
        assert old in text, f"cases/square_droplet.toml no longer has {old!r}"
        text = text.replace(old, new)
    directory = Path(tempfile.mkdtemp(prefix="mpldd-square-"))
    scene = directory / f"{name}.toml"
    scene.write_text(text)
    return pack(scene, directory / f"{name}.fmu", build)


def square_scene_fmu(box):
    """An FMU of the square droplet in a box of side `box` (m), the droplet
    centred: cases/square_droplet.toml with its domain, walls and regions moved."""
    c, h = box / 2, 0.075 / 2
    return square_variant_fmu(f"square_droplet_box{box:g}", [
        ("max = [0.2, 0.2]", f"max = [{box}, {box}]"),
        ("[[0.0, 0.0], [0.2, 0.0], [0.2, 0.2], [0.0, 0.2]]",
         f"[[0.0, 0.0], [{box}, 0.0], [{box}, {box}], [0.0, {box}]]"),
        ("min = [0.0625, 0.0625], max = [0.1375, 0.1375]",
         f"min = [{c - h}, {c - h}], max = [{c + h}, {c + h}]")])


def read_points(path):
    """Positions (n, 3) and phases of the points in one of the unit's ParaView files."""
    arrays = re.findall(r"<DataArray[^>]*>(.*?)</DataArray>", Path(path).read_text(), re.S)
    return np.array(arrays[0].split(), float).reshape(-1, 3), np.array(arrays[4].split(), int)


def last_points(directory):
    """Positions and phases of the last ParaView file in `directory`."""
    return read_points(sorted(Path(directory).glob("*.vtp"))[-1])


def frames(directory):
    """(positions (n, 2), phases) of every ParaView file in `directory`, in order."""
    for path in sorted(Path(directory).glob("*.vtp")):
        points, phase = read_points(path)
        yield points[:, :2], phase
