"""docs/validation.md: the prose of the page in validation.md.in (a
`str.format_map` template: each `{name}` is a table's rows or a measured
number, with its format), filled with the studies' results."""
from pathlib import Path

from .hard_cases import HARD_FRAMES
from .measuring import T4
from .sessile import NON_WETTING_MU1, NON_WETTING_MU2, SESSILE_WINDOW

TEMPLATE = Path(__file__).with_name("validation.md.in")


def lines(rows):
    """A table's rows, one a line."""
    return "\n".join(rows)


def render(*, total_wall, hysing1, hysing2, static, square, inviscid_square, inviscid_times,
           square_against_inviscid, modes, mode_t4, amplitude_table, sessile, spreading,
           spreading_equilibrium, hard, guesses, decay, decay_theory,
           long_static):
    """The page: the template with each study's rows, the total wall time
    (s), the inviscid square's times (2 × first maximum, first minimum,
    period; s), Lamb's period of the small mode (s), the amplitude
    study's table and the decay study's theory (γ₀, γ₁; 1/s)."""
    fields = {
        "total_wall": total_wall,
        "hysing1_rows": lines(hysing1),
        "hysing2_rows": lines(hysing2),
        "static_rows": lines(static),
        "long_static_rows": lines(long_static),
        "square_rows": lines(square),
        "inviscid_rows": lines(inviscid_square),
        "inviscid_slower": [100 * (time / T4 - 1) for time in inviscid_times],
        "square_against_inviscid_rows": lines(square_against_inviscid),
        "mode_t4": mode_t4,
        "mode_rows": lines(modes),
        "amplitude_table": amplitude_table,
        "decay_rows": lines(decay),
        "decay_irrotational": decay_theory[0],
        "decay_layer": decay_theory[1],
        "decay_reference": sum(decay_theory),
        "non_wetting_mu2": NON_WETTING_MU2,
        "non_wetting_mu1": NON_WETTING_MU1,
        "sessile_window": SESSILE_WINDOW,
        "sessile_rows": lines(sessile),
        "spreading_rows": lines(spreading),
        "spreading_equilibrium_rows": lines(spreading_equilibrium),
        "hard_frames": HARD_FRAMES,
        "hard_rows": lines(hard),
        "guess_rows": lines(guesses),
    }
    return TEMPLATE.read_text(encoding="utf-8").format_map(fields)
