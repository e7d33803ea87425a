"""What the validation reads off a run, and the references it reads against:
the extrema and periods of an oscillation, area changes, the circular cap of
the sessile droplet, the MooNMD series of the rising bubble."""
import math

import numpy as np

from young_laplace import cap_radius

from .paths import REFERENCE

# cases.md, case 2 (MooNMD column) and case 1 (Lamb).
HYSING = {1: dict(y3=1.0817, vmax=0.2417, cmin=0.9013, series="c1g3l4"),
          2: dict(y3=1.1376, vmax=0.2502, series="c2g3l4")}
T4 = 1.2988


def reference_series(name):
    """A MooNMD series of the rising bubble (columns t, …, circularity, y_c,
    v_c), or None where the reference is not on this machine."""
    path = REFERENCE / f"{name}.txt"
    return np.loadtxt(path) if path.exists() else None


def largest_change(series):
    """The largest change of a series from its first value, % of it."""
    series = np.asarray(series)
    return 100 * np.abs(series / series[0] - 1).max()


def area_change(result):
    """The largest change of fluid 2's (contour) area over a run, % of the first."""
    return largest_change(result["fluid2.area"])


def refined(t, y, i):
    """The extremum at sample i of y(t): the vertex of the parabola through
    the five samples around it, or the sample itself where that vertex falls
    outside them."""
    c = np.polyfit(t[i - 2:i + 3] - t[i], y[i - 2:i + 3], 2)
    if c[0] != 0:
        offset = -c[1] / (2 * c[0])
        if t[i - 2] <= t[i] + offset <= t[i + 2]:
            return t[i] + offset, np.polyval(c, offset)
    return t[i], y[i]


def extrema(t, y):
    """Times and values of the local extrema of y(t) (each refined)."""
    return [refined(t, y, i) for i in range(2, len(t) - 2)
            if (y[i] >= y[i - 1] and y[i] > y[i + 1]) or (y[i] <= y[i - 1] and y[i] < y[i + 1])]


def period_of(t, y):
    """The oscillation of y(t), which starts at an extremum at t = 0: its
    extrema after the start, and the period as twice their mean spacing."""
    found = extrema(t, y)
    times = [e[0] for e in found]
    return found, 2 * np.mean(np.diff([0.0] + times)) if times else float("nan")


def decay_of(found, start):
    """The decay rate of an oscillation from its extrema `found` (t, y) and
    its value at t = 0, 1/s: the least-squares slope of ln(half the swing
    between successive extrema) on the swing's mid time (half swings, since
    the oscillation's two signs need not be read alike). NaN with fewer
    than three swings."""
    points = [(0.0, start)] + list(found)
    times = [0.5 * (a[0] + b[0]) for a, b in zip(points, points[1:])]
    swings = [0.5 * abs(b[1] - a[1]) for a, b in zip(points, points[1:])]
    if len(swings) < 3:
        return float("nan")
    return -np.polyfit(times, np.log(swings), 1)[0]


def lamb_cycle(t, y):
    """The first cycle of y(t) (the width along x, or the mode-4 amplitude):
    mode 4 turns the square into a diamond (y largest) at T4/2 and back (y
    smallest) at T4. Returns (t of the first maximum, t of the first minimum
    after it), each refined by a parabola through five samples."""
    def at(mask, pick):
        k = np.flatnonzero(mask)[pick(y[mask])]
        return refined(t, y, min(max(k, 2), len(t) - 3))[0]
    t_max = at((t > 0.3) & (t < 1.0), np.argmax)
    t_min = at((t > t_max) & (t < t_max + 1.0), np.argmin)
    return t_max, t_min


def cap(theta_degrees, area=0.0036):
    """Radius, height and wetted length of the circular cap of `area` (m²)."""
    theta = math.radians(theta_degrees)
    radius = cap_radius(area, theta)
    return radius, radius * (1 - math.cos(theta)), 2 * radius * math.sin(theta)


def reference_shape(name):
    """A MooNMD bubble shape at t = 3 (points x, y), or None where it is not on this machine."""
    path = REFERENCE / f"{name}s.txt"
    return np.loadtxt(path) if path.exists() else None
