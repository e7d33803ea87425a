"""Validation of the surface-tension and contact-angle cases through their FMUs (fmpy.simulate_fmu),
each at two or three resolutions, against the references of cases.md. Writes
docs/validation.md and PNG plots under docs/validation/.

    python scripts/validate.py [--quick] [--before REF] [--only-sessile | --only-spreading | --only-hard | --only-inviscid | --only-decay |
     --only-long-static | --only-square]

Every number in the page is measured by this run on this machine. The
studies, plots and the page's template are in scripts/validation/.
"""
import argparse
import time

from validation import plotting
from validation.guesses import guesses
from validation.hard_cases import hard_cases
from validation.hysing import hysing
from validation.modes import DECAY_SPACINGS, amplitude_study, inviscid_modes, mode_decay, mode_droplet
from validation.paths import DOCS, PLOTS
from validation.reporting import render
from validation.running import build_commit
from validation.sessile import sessile_sweep
from validation.spreading import spreading
from validation.square import (INVISCID_SQUARES, SQUARE_SPACINGS, against_inviscid, in_the_case_box,
                               inviscid_square, square_droplet)
from validation.static_droplet import LONG_STATIC_SPACING, long_static_droplet, static_droplet

# The small mode's runs the cost plot compares with: the commit the
# capillary-accuracy work started from.
MODE_BEFORE = "15d7e80"


def arguments(argv=None):
    """The command line: --quick, and at most one study alone (the first of
    the --only options given, in the order listed, wins)."""
    parser = argparse.ArgumentParser(
        description="Runs the validation cases through their FMUs and writes docs/validation.md "
                    "and the plots in docs/validation/ (about 100 minutes on 2 cores). "
                    "With an --only option, one study alone: it prints its table and writes no page.")
    parser.add_argument("--quick", action="store_true",
                        help="fewer resolutions (and no larger box, amplitude study or hard cases): a quick look")
    parser.add_argument("--before", default=MODE_BEFORE,
                        help="the commit whose small-mode runs the cost plot shows dashed, 'none' for none "
                             f"(default {MODE_BEFORE}: the capillary issue's start)")
    parser.add_argument("--only-sessile", action="store_true",
                        help="the sessile contact-angle sweep alone (prints its table; writes its plot)")
    parser.add_argument("--only-spreading", action="store_true",
                        help="the spreading drops alone (prints both tables; writes their plots)")
    parser.add_argument("--only-hard", action="store_true",
                        help="the hard cases of cases.md alone (prints their table)")
    parser.add_argument("--only-inviscid", action="store_true",
                        help="the square's and the modes' inviscid periods alone (no unit runs; prints them)")
    parser.add_argument("--only-decay", action="store_true",
                        help="the small mode's viscous decay alone (prints its table)")
    parser.add_argument("--only-long-static", action="store_true",
                        help="the static droplet at La 12 000 to 100 capillary times alone (prints its table)")
    parser.add_argument("--only-square", action="store_true",
                        help="the square droplet alone (prints its table; writes its plot)")
    return parser.parse_args(argv)


def main(argv=None):
    """Runs the studies in the page's order, each plot drawn as its study
    ends, and writes the page; with an --only option, that study alone."""
    options = arguments(argv)
    quick = options.quick
    PLOTS.mkdir(parents=True, exist_ok=True)
    if options.only_sessile:
        spacings = [0.004] if quick else [0.004, 0.003]
        rows, shapes = sessile_sweep(spacings)
        plotting.plot_sessile_shapes(shapes, spacings[-1])
        print("\n".join(rows))
        return
    if options.only_spreading:
        rows, equilibrium, curves, runs = spreading([0.0003, 0.0002] if quick else [0.0003, 0.0002, 0.00014])
        plotting.plot_spreading(curves)
        plotting.plot_spreading_equilibrium(runs)
        print("\n".join(rows + [""] + equilibrium))
        return
    if options.only_hard:
        print("\n".join(hard_cases()))
        return
    if options.only_inviscid:
        print("\n".join(inviscid_square()[0]))
        print(inviscid_modes())
        return
    if options.only_decay:
        rows, theory = mode_decay([0.0025] if quick else DECAY_SPACINGS)
        print(f"theory: irrotational {theory[0]:.5f} 1/s, shear layers {theory[1]:.5f} 1/s")
        print("\n".join(rows))
        return
    if options.only_long_static:
        print("\n".join(long_static_droplet(LONG_STATIC_SPACING)))
        return
    if options.only_square:
        rows, runs = square_droplet(SQUARE_SPACINGS)
        plotting.plot_square_droplet(runs)
        print("\n".join(rows))
        return
    started = time.perf_counter()
    h1_rows, h1_runs = hysing(1, [0.04, 0.02] if quick else [0.04, 0.0286, 0.02])
    plotting.plot_hysing(1, h1_runs)
    h2_rows, h2_runs = hysing(2, [0.04] if quick else
                              [0.04, (0.02, "0.02, laplacian stress", {"numerics.viscous_stress": "laplacian"}), 0.02])
    plotting.plot_hysing(2, h2_runs)
    s1 = static_droplet([0.04, 0.02] if quick else [0.04, 0.02, 0.01], 1.0)
    s1000 = static_droplet([0.04] if quick else [0.04, 0.02], 1000.0)
    long_static = [] if quick else long_static_droplet(LONG_STATIC_SPACING)
    sq, square_runs = square_droplet([0.0025] if quick else SQUARE_SPACINGS, () if quick else (0.3,))
    plotting.plot_square_droplet(square_runs)
    inviscid_rows, inviscid = inviscid_square(INVISCID_SQUARES[:2] if quick else INVISCID_SQUARES)
    square_vs_inviscid = against_inviscid(square_runs, inviscid)
    mode_rows, mode_t4, mode_runs = mode_droplet([0.0025] if quick else SQUARE_SPACINGS)
    before_runs = [] if quick or options.before == "none" else \
        mode_droplet(SQUARE_SPACINGS, build=build_commit(options.before))[2]
    plotting.plot_square_cost(in_the_case_box(square_runs), mode_runs, before_runs, options.before)
    amplitudes = amplitude_study(mode_runs) if not quick else ""
    decay_rows, decay_theory = mode_decay([0.0025] if quick else DECAY_SPACINGS)

    sessile_spacings = [0.004] if quick else [0.004, 0.003]
    sessile, sessile_shapes = sessile_sweep(sessile_spacings)
    plotting.plot_sessile_shapes(sessile_shapes, sessile_spacings[-1])
    spread, spread_equilibrium, spread_curves, spread_runs = spreading(
        [0.0003, 0.0002] if quick else [0.0003, 0.0002, 0.00014])
    plotting.plot_spreading(spread_curves)
    plotting.plot_spreading_equilibrium(spread_runs)
    g = guesses()
    hard = [] if quick else hard_cases()
    plotting.plot_hysing_cost(h1_runs)
    total = time.perf_counter() - started
    page = render(total_wall=total, hysing1=h1_rows, hysing2=h2_rows, static=s1 + s1000, square=sq,
                  inviscid_square=inviscid_rows, inviscid_times=inviscid,
                  square_against_inviscid=square_vs_inviscid, modes=mode_rows, mode_t4=mode_t4,
                  amplitude_table=amplitudes, decay=decay_rows, decay_theory=decay_theory,
                  long_static=long_static, sessile=sessile, spreading=spread,
                  spreading_equilibrium=spread_equilibrium, hard=hard, guesses=g)
    (DOCS / "validation.md").write_text(page)
    print(page)


if __name__ == "__main__":
    main()
