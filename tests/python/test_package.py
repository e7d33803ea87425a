"""What is built: every FMU validates, its archive has the FMI layout, the
binary exports every FMI 2.0 function and needs only system libraries."""
import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import CONTRACT_SCENES, SCENES, extracted, fmu_path

FMI2_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal
fmi2SetInteger fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate
fmi2FreeFMUstate fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
fmi2GetBooleanStatus fmi2GetStringStatus
""".split()

SYSTEM_LIBRARIES = ("linux-vdso.so", "libc.so", "libm.so", "libgcc_s.so", "ld-linux",
                    "libpthread.so", "libdl.so", "librt.so")


def test_the_contract_scenes_exist():
    assert set(CONTRACT_SCENES) <= set(SCENES)


@pytest.mark.parametrize("scene", SCENES)
def test_validates_without_problems(scene):
    assert validate_fmu(fmu_path(scene)) == []
    fmpy = Path(sys.executable).with_name("fmpy")
    done = subprocess.run([str(fmpy), "validate", fmu_path(scene)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


@pytest.mark.parametrize("scene", SCENES)
def test_archive_layout(scene):
    with zipfile.ZipFile(fmu_path(scene)) as archive:
        names = archive.namelist()
        assert sorted(names) == ["binaries/linux64/mpldd.so", "modelDescription.xml",
                                 "resources/scene.toml"]
        assert all("\\" not in n for n in names)
        assert all(i.compress_type == zipfile.ZIP_DEFLATED for i in archive.infolist())
        scene_text = archive.read("resources/scene.toml").decode()
    assert f'name = "{scene}"' in scene_text
    description = read_model_description(fmu_path(scene))
    assert description.coSimulation.modelIdentifier == "mpldd"
    assert description.modelName == scene
    assert description.coSimulation.canGetAndSetFMUstate
    assert description.coSimulation.canSerializeFMUstate
    assert not description.coSimulation.providesDirectionalDerivative


def test_scene_effects_decide_the_variables():
    def names(scene):
        return {v.name for v in read_model_description(fmu_path(scene)).modelVariables}

    bubble = names("rising_bubble")
    assert {"sigma", "effects.surface_tension", "fluid2.centroid_y", "fluid2.velocity_y",
            "fluid2.circularity", "acceleration_x", "numerics.particle_spacing"} <= bubble
    assert not any(n.startswith("contact_angle.") for n in bubble)
    assert "effects.contact_angle" not in bubble
    blob = names("falling_blob")
    assert "sigma" not in blob and "effects.surface_tension" not in blob
    sessile = names("sessile_droplet")
    assert {"contact_angle.advancing", "contact_angle.receding", "contact_angle.static",
            "contact_angle.velocity_scale", "effects.contact_angle"} <= sessile


# The outputs of the contract (../shared/design/fmu-contract.md) that mean
# something in every scene of a dispersed phase, and those of a droplet on a wall.
CONTRACT_OUTPUTS = {
    "fluid2.centroid_x", "fluid2.centroid_y", "fluid2.velocity_x", "fluid2.velocity_y",
    "fluid2.area", "fluid2.width", "fluid2.height", "fluid2.circularity",
    "fluid2.pressure_jump", "kinetic_energy", "max_speed", "solver.steps", "solver.points",
    "solver.ppe_iterations", "solver.dt",
}
WETTING_OUTPUTS = {"fluid2.wetted_length", "fluid2.contact_angle_left",
                   "fluid2.contact_angle_right"}


@pytest.mark.parametrize("scene", SCENES)
def test_each_scene_exposes_every_contract_output_that_means_something_for_it(scene):
    description = read_model_description(fmu_path(scene))
    names = {v.name for v in description.modelVariables}
    outputs = {v.name for v in description.modelVariables if v.causality == "output"}
    expected = CONTRACT_OUTPUTS | (WETTING_OUTPUTS if "effects.contact_angle" in names else set())
    assert expected <= outputs, sorted(expected - outputs)


def test_start_values_come_from_the_scene():
    description = read_model_description(fmu_path("rising_bubble"))
    start = {v.name: v.start for v in description.modelVariables}
    assert float(start["fluid1.density"]) == 1000.0
    assert float(start["fluid2.density"]) == 100.0
    assert float(start["sigma"]) == 24.5
    assert float(start["gravity_y"]) == -0.98
    assert float(description.defaultExperiment.stopTime) == 3.0
    units = {u.name for u in description.unitDefinitions}
    assert {"kg/m3", "Pa.s", "N/m", "m/s2"} <= units


def test_binary_exports_every_fmi2_function_and_needs_only_system_libraries():
    binary = Path(extracted("falling_blob")) / "binaries" / "linux64" / "mpldd.so"
    symbols = subprocess.run(["nm", "-D", "--defined-only", str(binary)],
                             capture_output=True, text=True, check=True).stdout
    exported = {line.split()[-1] for line in symbols.splitlines() if " T " in line}
    missing = [f for f in FMI2_FUNCTIONS if f not in exported]
    assert not missing, missing
    libraries = subprocess.run(["ldd", str(binary)], capture_output=True, text=True,
                               check=True).stdout
    for line in libraries.splitlines():
        library = line.strip().split()[0]
        assert library.startswith(SYSTEM_LIBRARIES) or library.startswith("/lib"), line


def test_the_binary_is_stripped_and_carries_no_build_paths():
    binary = Path(extracted("falling_blob")) / "binaries" / "linux64" / "mpldd.so"
    sections = subprocess.run(["readelf", "-S", "-W", str(binary)], capture_output=True,
                              text=True, check=True).stdout
    assert ".debug_info" not in sections and ".symtab" not in sections, sections
    data = binary.read_bytes()
    root = Path(__file__).resolve().parents[2]
    cargo_home = Path(os.environ.get("CARGO_HOME", Path.home() / ".cargo"))
    for path in (str(root), str(cargo_home)):
        assert path.encode() not in data, f"{path} is embedded in the binary"
    assert binary.stat().st_size < 8 * 2**20


# The glibc the binary needs at most: README and docs/fmu.md state it.
GLIBC_BASELINE = (2, 34)


def test_the_binary_needs_no_newer_glibc_than_the_stated_baseline():
    binary = Path(extracted("falling_blob")) / "binaries" / "linux64" / "mpldd.so"
    versions = subprocess.run(["readelf", "-V", "-W", str(binary)], capture_output=True,
                              text=True, check=True).stdout
    needed = {tuple(int(p) for p in v.split(".")) for v in re.findall(r"GLIBC_([0-9.]+)", versions)}
    assert needed and max(needed) <= GLIBC_BASELINE, sorted(needed)
    root = Path(__file__).resolve().parents[2]
    stated = "glibc %d.%d" % GLIBC_BASELINE
    for page in ("README.md", "docs/fmu.md"):
        assert stated in (root / page).read_text(), f"{page} does not state {stated}"
