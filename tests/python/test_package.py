"""What is built: every FMU validates, its archive has the FMI layout, the
binary exports every FMI 2.0 function and needs only system libraries."""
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
    assert "sigma" not in blob and "fluid2.pressure_jump" not in blob
    sessile = names("sessile_droplet")
    assert {"contact_angle.advancing", "contact_angle.receding", "contact_angle.static",
            "contact_angle.velocity_scale", "effects.contact_angle"} <= sessile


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
