"""Plot the observables of a run (the CSV that `mpldd run --csv` writes) to a PNG."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path: str, png_path: str) -> None:
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{csv_path}: no rows")
    time = [float(r["time"]) for r in rows]
    names = [n for n in rows[0] if n != "time" and not n.startswith("solver.")]
    cols = 3
    lines = (len(names) + cols - 1) // cols
    fig, axes = plt.subplots(lines, cols, figsize=(4 * cols, 2.6 * lines), squeeze=False)
    for ax, name in zip(axes.flat, names):
        ax.plot(time, [float(r[name]) for r in rows], lw=1.5)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("t [s]", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(names):]:
        ax.axis("off")
    fig.suptitle(csv_path, fontsize=10)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    print(f"wrote {png_path}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_observables.py run.csv plot.png")
    main(sys.argv[1], sys.argv[2])
