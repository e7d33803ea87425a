"""The FMI 2.0 Co-Simulation fuzzer (fmi_fuzz.py) against the FMUs.

test_the_fuzzer_finds_nothing runs a seeded campaign of random legal and
illegal call sequences (MPLDD_FUZZ_SEED, MPLDD_FUZZ_SEQUENCES, MPLDD_FUZZ_FMUS,
MPLDD_FUZZ_DEADLINE, MPLDD_FUZZ_WORKERS, MPLDD_FUZZ_OUT, MPLDD_FUZZ_MINIMIZE;
see fmi_fuzz.py) and fails listing every distinct finding (kind in function)
with the path of a self-contained replay script and its calls. It takes about
two minutes with the defaults on two idle cores.
"""
import os
from pathlib import Path

import pytest

import fmi_fuzz


def fmus_or_fail(settings) -> Path:
    fmus = Path(settings["fmus"])
    if not list(fmus.glob("*.fmu")):
        pytest.fail(f"no *.fmu in {fmus}: run `make fmu` first (or set MPLDD_FUZZ_FMUS)")
    return fmus


def test_a_sequence_is_reproducible_from_its_seed_and_index(tmp_path):
    """Sequence i of seed s is the same calls each time (what makes a seed a replay)."""
    settings = fmi_fuzz.settings_from_env()
    fmus = fmus_or_fail(settings)
    unpacked = fmi_fuzz.unpack_all(fmus, tmp_path / "fmus")
    scenes = {n: fmi_fuzz.Scene(n, fmus / f"{n}.fmu", d) for n, d in unpacked.items()}
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        runs = []
        for _ in range(2):
            ns = fmi_fuzz.namespace(unpacked)
            lines = []
            for index in range(4):
                gen = fmi_fuzz.Generator(settings["seed"], index, scenes, ns)
                if gen.family in ("hostile", "expensive"):
                    continue  # these end the process or take the deadline
                fmi_fuzz.begin_sequence(ns, gen.scene)
                emit = lambda m: lines.append(m["call"]["code"]) if m["t"] == "b" else None
                assert fmi_fuzz.run_calls(ns, gen.model, gen, emit, gen.observe)
            runs.append(lines)
        assert runs[0] and runs[0] == runs[1]
    finally:
        os.chdir(cwd)


def test_the_fuzzer_finds_nothing(tmp_path):
    settings = fmi_fuzz.settings_from_env()
    fmus_or_fail(settings)
    if "MPLDD_FUZZ_OUT" not in os.environ:
        settings["out"] = str(tmp_path / "replays")
    text, report = fmi_fuzz.fuzz(**settings)
    print(text)
    if report:
        lines = [f"{len(report)} distinct findings of the FMI fuzzer (seed {settings['seed']}, "
                 f"{settings['sequences']} sequences, FMUs {settings['fmus']}):"]
        for n, f in enumerate(report):
            tags = f" [{', '.join(f['tags'])}]" if f["tags"] else ""
            lines.append(f"\n[{n + 1}] {f['kind']} in {f['function']} ({f['count']}x){tags}: "
                         f"{fmi_fuzz.one_line(f['detail'], 300)}")
            lines.append(f"    replay: python {f['replay']}")
            lines += [f"      {line[:300]}" for line in fmi_fuzz.replay_body(f)]
        pytest.fail("\n".join(lines), pytrace=False)
