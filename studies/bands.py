"""Unstable bands of a speed sweep: every change of the points' verdict between grid
neighbours, each edge located by ``scipy.optimize.brentq`` on the growth rate.

The grid's verdicts bracket each edge; brentq (bisection-safe) shrinks the bracket to
``xtol`` (rad/s). Where the growth rate changes sign (a stable point next to the unstable
one, possibly across a neutral point or two: a damped system), brentq runs on the growth rate
itself. Where the neighbour is neutral (an undamped system: growth zero to round-off outside
the band) it runs on the margin ``max_growth − neutral_band`` of the
:class:`whirlmb.analysis.StabilityPoint`, positive exactly when the verdict is "unstable";
the growth rises as ``a·√(distance)`` from such an edge, so the margin's zero lies within
``(neutral_band / a)²`` of it: far below ``xtol``.
A band narrower than the grid step between two stable points is not seen; the grid step is
the resolution of the search, the edges are exact to ``xtol``.

Units: speeds rad/s, growth rates 1/s, frequencies rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

NEUTRAL_WALK = 2  # neutral grid points crossed to reach a stable one (a damped edge)


@dataclass(frozen=True)
class Band:
    """One unstable band: ``[start, end]`` (rad/s, each within ``xtol`` of the edge; an end
    at the sweep's limit is ``open_start`` / ``open_end``: the band may go on), its largest
    growth rate ``peak_growth`` (1/s) at ``peak_speed`` (rad/s) and the frequency ``|Im γ|``
    (rad/s) of that critical exponent."""

    start: float
    end: float
    peak_speed: float
    peak_growth: float
    frequency: float
    open_start: bool = False
    open_end: bool = False

    @property
    def width(self) -> float:
        """end − start (rad/s)."""
        return self.end - self.start

    def label(self) -> str:
        """``[start, end]`` with ``≤`` / ``≥`` where the band reaches the sweep's limit."""
        low = f"≤ {self.start:.2f}" if self.open_start else f"{self.start:.2f}"
        high = f"≥ {self.end:.2f}" if self.open_end else f"{self.end:.2f}"
        return f"[{low}, {high}]"


@dataclass(frozen=True)
class BandSearch:
    """The bands of one sweep, the edge tolerance ``xtol`` (rad/s) and the points evaluated
    by the search beyond the grid (``evaluations``, with their speeds and points)."""

    bands: tuple[Band, ...]
    xtol: float
    evaluations: int
    speeds: np.ndarray
    points: tuple


def margin(point) -> float:
    """``max_growth − neutral_band`` (1/s): > 0 exactly when the verdict is "unstable"."""
    if point.verdict == "not converged":
        raise ValueError(f"Ω = {point.speed:g} rad/s: not converged, no band edge next to it")
    return float(point.max_growth - point.neutral_band)


def critical_frequency(point) -> float:
    """``|Im γ|`` (rad/s) of the exponent with the largest growth rate."""
    return float(abs(point.exponents[int(np.argmax(point.exponents.real))].imag))


class _Memo:
    """``evaluate(speed)`` once per speed, the points kept in order of evaluation."""

    def __init__(self, evaluate):
        self.evaluate, self.cache = evaluate, {}

    def __call__(self, speed: float):
        key = float(speed)
        if key not in self.cache:
            self.cache[key] = self.evaluate(key)
        return self.cache[key]


def find_bands(
    speeds, points, evaluate, xtol: float = 0.05, peak_xtol: float | None = 0.01
) -> BandSearch:
    """The unstable bands of a sweep (``points`` at ``speeds``, rad/s, ascending).

    ``evaluate(speed)`` returns the :class:`~whirlmb.analysis.StabilityPoint` at one speed
    (the same method as the sweep). Each verdict change between neighbours is an edge,
    located by brentq on :func:`margin` to ``xtol``; each band's peak is refined from its
    largest grid point by a bounded scalar search to ``peak_xtol`` (rad/s; None: the grid's
    largest point is the peak).
    """
    speeds = np.asarray(speeds, dtype=float)
    memo = _Memo(evaluate)
    flags = np.array([p.unstable for p in points], dtype=bool)
    edges = [_edge(memo, speeds, points, i, xtol) for i in np.flatnonzero(flags[1:] != flags[:-1])]
    bounds = ([speeds[0]] if flags[0] else []) + edges + ([speeds[-1]] if flags[-1] else [])
    bands = []
    for start, end in zip(bounds[::2], bounds[1::2]):
        inside = [i for i in np.flatnonzero(flags) if start <= speeds[i] <= end]
        peak = _peak(memo, speeds, points, inside, start, end, peak_xtol)
        bands.append(
            Band(
                float(start),
                float(end),
                float(peak.speed),
                float(peak.max_growth),
                critical_frequency(peak),
                open_start=bool(flags[0] and start == speeds[0]),
                open_end=bool(flags[-1] and end == speeds[-1]),
            )
        )
    extra = tuple(memo.cache.values())
    return BandSearch(
        tuple(bands),
        xtol,
        len(extra),
        np.array(list(memo.cache)),
        extra,
    )


def _edge(memo, speeds, points, i, xtol) -> float:
    """The edge between grid points ``i`` and ``i + 1`` (one unstable, one not): brentq on the
    growth rate itself when a "stable" point is reached from the other one across at most
    ``NEUTRAL_WALK`` "neutral" points (a damped edge: the growth changes sign), else on
    :func:`margin` (the growth leaves the neutral band of an undamped system)."""
    inner, outer = (i + 1, i) if points[i + 1].unstable else (i, i + 1)
    step = outer - inner
    for walk in range(NEUTRAL_WALK + 1):
        j = outer + walk * step
        if not 0 <= j < len(points) or points[j].verdict != "neutral":
            break
    if 0 <= j < len(points) and points[j].verdict == "stable":
        low, high = sorted((speeds[j], speeds[inner]))
        return float(brentq(lambda s: memo(s).max_growth, low, high, xtol=xtol))
    low, high = sorted((speeds[outer], speeds[inner]))
    return float(brentq(lambda s: margin(memo(s)), low, high, xtol=xtol))


def _peak(memo, speeds, points, inside, start, end, xtol):
    """The point of largest growth in ``[start, end]``: the best grid point ``inside``
    (every band holds one: its edges are bracketed by grid verdicts), refined by a bounded
    search over its neighbours' interval."""
    best = points[max(inside, key=lambda i: points[i].max_growth)]
    step = float(np.min(np.diff(speeds))) if speeds.size > 1 else 0.0
    low, high = max(start, best.speed - step), min(end, best.speed + step)
    if xtol is None or high - low <= xtol:
        return best
    found = minimize_scalar(
        lambda s: -memo(s).max_growth, bounds=(low, high), method="bounded", options={"xatol": xtol}
    )
    candidate = memo(float(found.x))
    return candidate if candidate.max_growth > best.max_growth else best
