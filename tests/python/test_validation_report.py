"""The page of make validate (scripts/validation/reporting.py and its
template validation.md.in) and the command line of scripts/validate.py,
without a run: every placeholder of the template is filled, each table's
rows land under its header, and the options keep their spellings."""
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))

from validate import arguments  # noqa: E402
from validation.reporting import render  # noqa: E402

TABLES = ["hysing1", "hysing2", "static", "square", "inviscid_square", "square_against_inviscid", "modes",
          "sessile", "spreading", "spreading_equilibrium", "hard", "guesses", "decay",
          "long_static"]


def page():
    rows = {name: [f"| {name} row {k} |" for k in range(2)] for name in TABLES}
    return render(total_wall=1234.4, inviscid_times=(1.3, 1.4, 1.5), mode_t4=1.23456,
                  amplitude_table="| ε | amplitude table |", decay_theory=(0.019, 0.0012), **rows)


def test_every_table_lands_under_a_header_once():
    text = page()
    lines = text.splitlines()
    for name in TABLES:
        first = lines.index(f"| {name} row 0 |")
        assert lines[first + 1] == f"| {name} row 1 |"
        assert lines[first - 1].startswith("|---|"), name
        assert text.count(f"| {name} row 0 |") == 1
    assert "| ε | amplitude table |" in lines


def test_the_numbers_are_formatted_as_the_prose_reads_them():
    text = page()
    assert text.startswith("# Validation: surface tension and the contact angle\n")
    assert text.endswith("| guesses row 1 |\n")
    assert "Total 1234 s." in text
    assert "T₄ = 1.2346 s" in text
    assert "together γ = 0.0202 s⁻¹" in text
    assert "oscillates 0.1 / 7.8 /\n15.5 % slower than T₄" in text
    assert "{" not in text and "}" not in text


@pytest.mark.parametrize("argv, study", [
    ([], None), (["--quick"], None), (["--only-sessile", "--quick"], "only_sessile"),
    (["--only-spreading"], "only_spreading"), (["--only-hard"], "only_hard"),
    (["--only-inviscid"], "only_inviscid"), (["--only-decay"], "only_decay"),
    (["--only-long-static"], "only_long_static"), (["--only-square"], "only_square")])
def test_the_options_keep_their_spellings(argv, study):
    options = arguments(argv)
    assert options.quick == ("--quick" in argv)
    chosen = [name for name in ("only_sessile", "only_spreading", "only_hard", "only_inviscid", "only_decay",
                                        "only_long_static", "only_square")
              if getattr(options, name)]
    assert chosen == ([study] if study else [])


def test_a_misspelt_option_is_refused():
    with pytest.raises(SystemExit):
        arguments(["--only-sesile"])
