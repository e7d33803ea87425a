"""The area a fluid's points stand for (scripts/point_area.py), as the hard
cases of make validate read it: the cells of all points tile the box, and a
lattice block of fluid 2 stands for its points times the spacing squared,
in the middle of the box and against its wall."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
from point_area import cell_area  # noqa: E402

BOX = ((0.0, 0.0), (0.4, 0.12))
SPACING = 0.004


def lattice():
    """The box's lattice, points half a spacing from its walls."""
    x = np.arange(SPACING / 2, BOX[1][0], SPACING)
    y = np.arange(SPACING / 2, BOX[1][1], SPACING)
    return np.array([(a, b) for a in x for b in y])


def test_the_cells_of_scattered_points_tile_the_box():
    rng = np.random.default_rng(1)
    points = rng.uniform((0.001, 0.001), (0.399, 0.119), size=(500, 2))
    assert cell_area(points, np.full(500, 2), BOX) == pytest.approx(0.4 * 0.12, rel=1e-9)
    half = np.where(points[:, 0] < 0.2, 2, 1)
    assert cell_area(points, half, BOX) + cell_area(points, half, BOX, fluid=1) == pytest.approx(0.048, rel=1e-9)


def block_of(points, bottom):
    """The 15 × 15 points of the lattice in [0.172, 0.232] × [bottom, bottom + 0.06]."""
    return ((points[:, 0] > 0.172) & (points[:, 0] < 0.232)
            & (points[:, 1] > bottom) & (points[:, 1] < bottom + 0.06))


@pytest.mark.parametrize("bottom", [0.032, 0.0])
def test_a_lattice_block_stands_for_its_points(bottom):
    points = lattice()
    block = block_of(points, bottom)
    phase = np.where(block, 2, 1)
    assert block.sum() == 225
    assert cell_area(points, phase, BOX) == pytest.approx(225 * SPACING ** 2, rel=1e-9)


def test_moving_the_points_of_one_fluid_moves_the_boundary_between_the_fluids():
    points = lattice()
    block = block_of(points, 0.0)
    phase = np.where(block, 2, 1)
    # Fluid 2's right-hand column pushed a quarter spacing outwards: the
    # boundary of its cells moves by an eighth of a spacing along its 15
    # rows (less a sliver where the top cell's boundary tilts).
    moved = points.copy()
    edge = block & (points[:, 0] > 0.228)
    assert edge.sum() == 15
    moved[edge, 0] += SPACING / 4
    grown = cell_area(moved, phase, BOX) / (225 * SPACING ** 2) - 1
    assert grown == pytest.approx(15 * SPACING * SPACING / 8 / (225 * SPACING ** 2), rel=0.01)
