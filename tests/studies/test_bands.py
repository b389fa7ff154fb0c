"""studies.bands: unstable bands of a sweep, edges by brentq on the growth rate, against
growth curves whose edges are known: a square-root band from a neutral background (an
undamped resonance, edges 2 and 4 rad/s) and a slow sign change at 6.3 rad/s that stays
unstable to the sweep's end (a damped, dissipation-induced one)."""

import numpy as np
import pytest

from studies.bands import find_bands
from whirlmb.analysis import StabilityPoint

STIFF = -1.0 + 1000.0j  # sets the neutral band: 1e-9 × 1000 = 1e-6 1/s


def growth(speed):
    if 2.0 < speed < 4.0:
        return np.sqrt((speed - 2.0) * (4.0 - speed))
    return 1e-5 * (speed - 6.3) if speed > 5.0 else 0.0


def point(speed):
    return StabilityPoint(speed, np.array([growth(speed) + (3.0 + speed) * 1j, STIFF]))


@pytest.fixture(scope="module")
def search():
    speeds = np.arange(0.0, 10.0 + 1e-9, 0.25)
    return find_bands(speeds, [point(s) for s in speeds], point, xtol=0.05)


def test_square_root_band_edges_within_xtol(search):
    band = search.bands[0]
    assert abs(band.start - 2.0) <= 0.05 and abs(band.end - 4.0) <= 0.05
    assert not band.open_start and not band.open_end
    assert abs(band.peak_speed - 3.0) <= 0.05 and band.peak_growth == pytest.approx(1.0, abs=1e-3)
    assert band.frequency == pytest.approx(3.0 + band.peak_speed)


def test_damped_edge_is_the_growth_sign_change_not_the_neutral_band(search):
    """The growth crosses zero at 6.3 rad/s but leaves the neutral band (1e-6 1/s) only at
    6.4: brentq runs on the growth itself across the neutral grid point at 6.25."""
    assert point(6.25).verdict == "neutral" and point(6.0).verdict == "stable"
    band = search.bands[1]
    assert abs(band.start - 6.3) <= 0.05
    assert band.open_end and band.end == 10.0 and "≥ 10.00" in band.label()
    assert len(search.bands) == 2 and search.evaluations > 0
