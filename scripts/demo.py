"""The demo: run an FMU of mpldd under fmpy.simulate_fmu and write its
outputs as CSV and a PNG plot.

    python scripts/demo.py target/fmu/rising_bubble.fmu out
"""
import sys
import time
from pathlib import Path

import fmpy
from fmpy.util import write_csv

sys.path.insert(0, str(Path(__file__).parent))
from plot_observables import main as plot  # noqa: E402

# Effects a scene may switch on that this build does not provide yet. The
# unit refuses to run a scene with such an effect on (fmi2Error naming it);
# the demo runs it with the effect off and says so.
UNAVAILABLE = ["effects.contact_angle"]


def main(fmu: str, out_dir: str) -> None:
    description = fmpy.read_model_description(fmu)
    name = description.modelName
    variables = {v.name for v in description.modelVariables}
    start_values = {}
    for switch in UNAVAILABLE:
        if switch in variables:
            start_values[switch] = False
            print(f"note: {name} runs with {switch} = false "
                  "(this effect is not available in this build yet)")
    experiment = description.defaultExperiment
    print(f"{name}: t = 0 .. {experiment.stopTime} s, output every {experiment.stepSize} s")

    def progress(t, _recorder):
        if sys.stderr.isatty():
            print(f"\r  t = {t:.3f} s", end="", file=sys.stderr)
        return True

    started = time.time()
    result = fmpy.simulate_fmu(fmu, start_values=start_values, step_finished=progress)
    wall = time.time() - started
    if sys.stderr.isatty():
        print(file=sys.stderr)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    csv_path = out / f"{name}.csv"
    write_csv(str(csv_path), result)
    last = result[-1]
    print(f"done in {wall:.1f} s wall: {int(last['solver.steps'])} internal steps, "
          f"{int(last['solver.points'])} points")
    print(f"wrote {csv_path}")
    plot(str(csv_path), str(out / f"{name}.png"))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: demo.py scene.fmu out_dir")
    main(sys.argv[1], sys.argv[2])
