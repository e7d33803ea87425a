"""docs/performance.md: what a step costs, and what accuracy costs in time.

    python scripts/perf.py [--quick] [--before REF [--before-fmu FMU]] [--no-openfoam]

1. `mpldd profile` of the rising bubble with surface tension (cases/
   rising_bubble.toml) at about 10⁴, 2·10⁴, 10⁵, 2·10⁵ and 10⁶ points, on one
   and two threads: point-steps/s, pressure iterations, multigrid setups,
   peak memory per point and each stage's share.
2. A stream figure of this machine (numpy's a = b + s·c on 256 MiB
   arrays, one core) and the bytes the pressure solve moves per iteration against it.
3. Hysing case 1 through the FMU: the errors against wall time of this
   build and of REF (default: the last commit before the faster pressure
   solve), built here and run in the same sweep, interleaved. Where
   OpenFOAM is installed (Debian's openfoam package), its interFoam on the
   same case (../shared/peers/openfoam-hysing, its best settings) runs in
   the same sweep too.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from validation.hysing import hysing  # noqa: E402
from validation.measuring import HYSING  # noqa: E402
from validation.running import build_commit, pack  # noqa: E402
from validation.paths import CASES, DOCS, FMU, MPLDD, ROOT  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Hysing case 1, MooNMD (cases.md).
REFERENCE = HYSING[1]

PLOTS = DOCS / "performance"
BEFORE = "885ca34"
# δr of the rising bubble's 1 × 2 box for about N points (N ≈ 2/δr²), and
# the steps to time there.
SIZES = [(0.01414, 100), (0.01, 100), (0.004472, 20), (0.00316, 10), (0.001414, 4)]
STAGES = ["neighbours", "operators", "interface", "prediction", "pressure", "correction",
          "shifting"]


def profile(spacing, steps, threads):
    """One `mpldd profile` row as a dict of floats."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "profile.csv"
        subprocess.run([str(MPLDD), "profile", str(CASES / "rising_bubble.toml"),
                        "--set", f"numerics.particle_spacing={spacing}",
                        "--set", f"numerics.threads={threads}",
                        "--steps", str(steps), "--csv", str(out)],
                       check=True, stdout=subprocess.DEVNULL)
        with out.open() as f:
            row = next(csv.DictReader(f))
    return {k: float(v) if v else float("nan") for k, v in row.items()}


def stream_bandwidth():
    """GB/s of a = b + s·c on 2 × 256 MiB read and 256 MiB written, best of 5."""
    n = 32 * 1024 * 1024
    b, c = np.random.rand(n), np.random.rand(n)
    a = np.empty_like(b)
    best = float("inf")
    for _ in range(5):
        start = time.perf_counter()
        np.multiply(c, 3.0, out=a)
        np.add(a, b, out=a)
        best = min(best, time.perf_counter() - start)
    # multiply reads c and writes a; add reads a and b and writes a.
    return 5 * 8 * n / best / 1e9


def pressure_bytes_per_iteration(points, nonzeros):
    """Bytes one BiCGSTAB iteration moves through memory: two products with A
    and two V-cycles, each of three fine-level products with A (smoothing
    before, the residual, smoothing after), at 12 B per stored entry (value
    and column) and 16 B per row (x read, y written), plus about twenty
    passes over vectors of the points (8 B each). The coarse levels, about a
    tenth of the fine one, are left out."""
    products = 2 + 2 * 3
    return products * (12 * nonzeros + 16 * points) + 20 * 8 * points


def build_before(ref):
    """The rising-bubble FMU of commit `ref` (its own scene file), built in
    target/perf-before (once per ref)."""
    fmu = ROOT / "target" / "perf-before" / ref / "rising_bubble.fmu"
    if not fmu.exists():
        build = build_commit(ref)
        pack(ROOT / "target" / "perf-before" / ref / "source" / "cases" / "rising_bubble.toml", fmu, build)
    return fmu


def before_label(ref):
    return f"before ({ref})"


def hysing_sweep(spacings, before_fmu, before):
    """(build, δr, wall, run, table row) of each run, the two builds interleaved."""
    out = []
    for dr in spacings:
        for label, fmu in [("this build", FMU / "rising_bubble.fmu"),
                           (before_label(before), before_fmu)]:
            rows, runs = hysing(1, [dr], fmu=fmu)
            if not runs:
                out.append((label, dr, float("nan"), None, rows[0]))
                continue
            out.append((label, dr, runs[0].wall, runs[0], rows[0]))
    return out


PEER = ROOT.parent / "shared" / "peers" / "openfoam-hysing"
OPENFOAM = Path("/usr/share/openfoam/etc/bashrc")
# The peer's settings (its README): its best y_c(3) and c_min, its best v_max.
FOAM_RUNS = [("20×40, 3 outer correctors", "20", "3"), ("40×80, 3 outer correctors", "40", "3")]


def openfoam(label, cells, outer):
    """One interFoam run of the peer: its label, wall time and errors [%]."""
    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "RUN_DIR": tmp, "NOUTER": outer,
               "PY": str(ROOT / ".venv" / "bin" / "python")}
        subprocess.run(["bash", str(PEER / "Allrun"), cells], env=env, check=True,
                       stdout=subprocess.DEVNULL)
        result = json.loads(next(Path(tmp).glob("*/results.json")).read_text())
    return {"label": label, "wall": result["wall_s"],
            "e_y3": 100 * (result["y_c_end"] / REFERENCE["y3"] - 1),
            "e_vmax": 100 * (result["v_max"] / REFERENCE["vmax"] - 1),
            "e_cmin": 100 * (result["c_min"] / REFERENCE["cmin"] - 1)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help="the two smallest sizes only, and no Hysing sweep")
    parser.add_argument("--before", default=BEFORE, help="the commit to compare with")
    parser.add_argument("--before-fmu", help="its rising_bubble FMU, if built already")
    parser.add_argument("--no-openfoam", action="store_true",
                        help="leave out OpenFOAM's interFoam even where it is installed")
    args = parser.parse_args()
    PLOTS.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()

    sizes = SIZES[:2] if args.quick else SIZES
    profiles = []
    for spacing, steps in sizes:
        for threads in (1, 2):
            row = profile(spacing, steps, threads)
            row["spacing"] = spacing
            profiles.append(row)
            print(f"δr {spacing}: {row['points']:.0f} points, {threads} threads: "
                  f"{row['point_steps_per_s']:.3e} point-steps/s", flush=True)
    stream = stream_bandwidth()

    hysing_rows, foam = [], []
    if not args.quick:
        before_fmu = Path(args.before_fmu) if args.before_fmu else build_before(args.before)
        hysing_rows = hysing_sweep([0.04, 0.0286, 0.02, 0.0143], before_fmu, args.before)
        if not args.no_openfoam and OPENFOAM.exists():
            foam = [openfoam(*run) for run in FOAM_RUNS]

    write_page(profiles, stream, hysing_rows, foam, commit, args.before,
               time.perf_counter() - started)


def write_page(profiles, stream, hysing_rows, foam, commit, before, total):
    lines = ["# Performance", "",
             f"Written by `make perf` (`scripts/perf.py`) on commit {commit}, on this "
             f"2-core machine, in {total:.0f} s. The host's speed drifts between "
             "sessions: compare only numbers of one page.", ""]
    lines += ["## The step at each size",
              "",
              "`mpldd profile cases/rising_bubble.toml` (Hysing case 1 with surface tension), "
              "five warm-up steps, then the steps given. Memory: the peak resident size the "
              "run added, per fluid point.", "",
              "| points | threads | steps | point-steps/s | ms/step | PPE iterations | "
              "viscous iterations | multigrid setups | ms/setup | bytes/point |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for r in profiles:
        lines.append(f"| {r['points']:.0f} | {r['threads']:.0f} | {r['steps']:.0f} | "
                     f"{r['point_steps_per_s']:.3g} | {r['ms_per_step']:.1f} | "
                     f"{r['ppe_iterations']:.1f} | {r['viscous_iterations']:.1f} | "
                     f"{r['setups']:.0f} | {r['setup_ms']:.1f} | {r['peak_bytes_per_point']:.0f} |")
    two = [r for r in profiles if r["threads"] == 2]
    one = {r["points"]: r for r in profiles if r["threads"] == 1}
    lines += ["", "Speed-up from one to two threads: " + ", ".join(
        f"{r['points']:.0f} points {r['point_steps_per_s'] / one[r['points']]['point_steps_per_s']:.2f}×"
        for r in two if r["points"] in one) + ".", ""]
    if len(two) >= 2:
        n = np.array([r["points"] for r in two])
        cost = np.array([r["ms_per_step"] for r in two])
        slope = np.polyfit(np.log(n), np.log(cost), 1)[0]
        lines += [f"Cost per step against N on two threads: a fitted power of "
                  f"{slope:.2f} from {n.min():.0f} to {n.max():.0f} points.", ""]
    lines += ["## Where the time goes (two threads)", "",
              "| points | " + " | ".join(STAGES) + " |",
              "|---|" + "---|" * len(STAGES)]
    for r in two:
        total_ms = sum(r[f"{s}_ms"] for s in STAGES)
        lines.append(f"| {r['points']:.0f} | " + " | ".join(
            f"{100 * r[f'{s}_ms'] / total_ms:.0f} % ({r[f'{s}_ms']:.1f} ms)" for s in STAGES) + " |")
    lines += ["", "## The pressure solve against memory bandwidth", "",
              f"Stream figure (numpy a = b + s·c on 256 MiB arrays, one core): {stream:.1f} GB/s.",
              "A BiCGSTAB iteration with one V-cycle per preconditioning moves about "
              "8 × (12 B × nonzeros + 16 B × rows) + 160 B × rows (two products with A, two "
              "V-cycles of three fine-level products each, and the vector updates; "
              "`pressure_bytes_per_iteration` in scripts/perf.py). The pressure stage also "
              "assembles the matrix and, in the steps that need it, builds the hierarchy; "
              "the rate below charges the whole stage to the iterations, so it is a lower "
              "bound of the bandwidth the iterations reach. Where the matrix fits in "
              "this machine's 8 MiB L3 cache the rate is the cache's, not memory's.", "",
              "| points | threads | nonzeros/row | matrix MB | MB per iteration | iterations | "
              "pressure ms/step | GB/s reached | of stream |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in profiles:
        per_iteration = pressure_bytes_per_iteration(r["points"], r["ppe_nonzeros"])
        moved = per_iteration * r["ppe_iterations"]
        rate = moved / (r["pressure_ms"] * 1e-3) / 1e9
        lines.append(f"| {r['points']:.0f} | {r['threads']:.0f} | "
                     f"{r['ppe_nonzeros'] / r['points']:.1f} | {12 * r['ppe_nonzeros'] / 1e6:.1f} | "
                     f"{per_iteration / 1e6:.1f} | "
                     f"{r['ppe_iterations']:.1f} | {r['pressure_ms']:.1f} | {rate:.1f} | "
                     f"{100 * rate / stream:.0f} % |")
    plot_scaling(profiles)
    lines += ["", "![cost per step against N](performance/cost_against_points.png)", ""]
    if hysing_rows:
        lines += ["## Hysing case 1: accuracy against wall time", "",
                  f"Both builds through their FMUs with `fmpy.simulate_fmu`, in one sweep, "
                  f"interleaved; \"{before_label(before)}\" is the FMU of commit {before}. "
                  f"Reference MooNMD: y_c(3) = {REFERENCE['y3']}, v_max = {REFERENCE['vmax']}, "
                  f"c_min = {REFERENCE['cmin']}.", "",
                  "| build | δr | points | steps | wall [s] | point-steps/s | y_c(3) | v_max | "
                  "c_min | mean rel. error y_c / v_c |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for label, dr, wall, run, row in hysing_rows:
            lines.append(f"| {label} " + row)
        for r in foam:
            lines.append(f"| interFoam | {r['label']} | – | – | {r['wall']:.1f} | – | "
                         f"{r['e_y3']:+.2f} % | {r['e_vmax']:+.2f} % | {r['e_cmin']:+.2f} % | – |")
        if not foam:
            lines += ["", "interFoam was not run: OpenFOAM is not installed here "
                      "(`apt-get install openfoam`, ../shared/peers/openfoam-hysing/README.md)."]
        plot_hysing_cost(hysing_rows, foam)
        lines += ["", "![error against wall time](performance/hysing_error_vs_time.png)", ""]
    (DOCS / "performance.md").write_text("\n".join(lines) + "\n")
    print("wrote docs/performance.md")


def plot_scaling(profiles):
    fig, ax = plt.subplots(figsize=(5, 4))
    for threads, marker in [(1, "o-"), (2, "s-")]:
        rows = [r for r in profiles if r["threads"] == threads]
        ax.loglog([r["points"] for r in rows], [r["ms_per_step"] for r in rows], marker,
                  label=f"{threads} thread{'s' if threads > 1 else ''}")
    rows = [r for r in profiles if r["threads"] == 2]
    if rows:
        n0, c0 = rows[0]["points"], rows[0]["ms_per_step"]
        n = np.array([r["points"] for r in rows])
        ax.loglog(n, c0 * (n / n0), "k:", label="∝ N")
        ax.loglog(n, c0 * (n / n0) ** 1.1, "k--", lw=0.8, label="∝ N^1.1")
    ax.set_xlabel("points")
    ax.set_ylabel("ms per step")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(PLOTS / "cost_against_points.png", dpi=120)
    plt.close(fig)


def plot_hysing_cost(hysing_rows, foam):
    ref = {"y_c(3)": REFERENCE["y3"], "v_max": REFERENCE["vmax"], "c_min": REFERENCE["cmin"]}
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.5))
    labels = list(dict.fromkeys(row[0] for row in hysing_rows))
    for label, style in zip(labels, ["-", "--"]):
        runs = [(wall, run) for lab, _, wall, run, _ in hysing_rows if lab == label and run]
        if not runs:
            continue
        walls = [w for w, _ in runs]
        values = {
            "y_c(3)": [abs(r.result["fluid2.centroid_y"][-1] / ref["y_c(3)"] - 1) * 100 for _, r in runs],
            "v_max": [abs(r.result["fluid2.velocity_y"].max() / ref["v_max"] - 1) * 100 for _, r in runs],
            "c_min": [abs(r.result["fluid2.circularity"].min() / ref["c_min"] - 1) * 100 for _, r in runs],
        }
        for ax, (name, errors) in zip(axes, values.items()):
            ax.loglog(walls, errors, "o" + style, label=label)
            for (w, r), e in zip(runs, errors):
                ax.annotate(f"{r.spacing:g}", (w, e), fontsize=7)
            ax.set_title(f"|error| of {name}")
    for r in foam:
        for ax, key in zip(axes, ["e_y3", "e_vmax", "e_cmin"]):
            ax.loglog([r["wall"]], [abs(r[key])], "kx")
            ax.annotate("interFoam " + r["label"].split(",")[0], (r["wall"], abs(r[key])), fontsize=7)
    for ax in axes:
        ax.axhline(0.5, color="k", lw=0.6, ls=":")
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel("%")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(PLOTS / "hysing_error_vs_time.png", dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
