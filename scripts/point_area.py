"""The area a fluid's points stand for: the sum of their Voronoi cells in the
box, a measure that does not depend on how the points lie (the contour's
area does, by up to a few per cent at 8 points across; docs/method.md)."""
import numpy as np
from scipy.spatial import Voronoi


def cell_area(points, phase, box, fluid=2):
    """Sum of the Voronoi cells of the points of `fluid` (`points` (n, 2),
    `phase` (n,)), the points mirrored through the four sides of `box` =
    ((x0, y0), (x1, y1)) so that the cells close at its walls: the cells of
    all points tile the box."""
    points = np.asarray(points, float)
    (x0, y0), (x1, y1) = box
    images = [points]
    for axis, low, high in ((0, x0, x1), (1, y0, y1)):
        for wall in (low, high):
            image = points.copy()
            image[:, axis] = 2 * wall - image[:, axis]
            images.append(image)
    voronoi = Voronoi(np.vstack(images))
    total = 0.0
    for i in np.flatnonzero(np.asarray(phase) == fluid):
        cell = voronoi.vertices[voronoi.regions[voronoi.point_region[i]]]
        x, y = cell[:, 0], cell[:, 1]
        total += 0.5 * abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1)))
    return total
