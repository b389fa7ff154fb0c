"""crosscheck.identify: growth rates and frequencies from a sampled response, on synthetic
records with known exponents (numpy only)."""

import numpy as np
import pytest

from crosscheck.identify import (
    Identification,
    blade_relabelling,
    dmd,
    envelope_growth,
    fold_frequency,
    lifted_snapshots,
    stroboscopic_growth,
)


def two_modes(time, g1=0.5, w1=3.0, g2=-0.2, w2=7.0):
    """Two channels of two damped sinusoids: exponents g1 ± i w1 (dominant) and g2 ± i w2."""
    a = np.exp(g1 * time) * np.cos(w1 * time) + 0.1 * np.exp(g2 * time) * np.sin(w2 * time)
    b = np.exp(g1 * time) * np.sin(w1 * time) - 0.2 * np.exp(g2 * time) * np.cos(w2 * time)
    return np.column_stack([a, b])


def test_dmd_finds_the_exponents():
    """Exact DMD of a noise-free record of two modes: the four exponents to 1e-8."""
    interval = 0.05
    time = np.arange(200) * interval
    snapshots = lifted_snapshots(two_modes(time), 2, 2)  # (x(t_k), x(t_k + Δ/2))
    ident = dmd(snapshots, 2 * interval)
    expected = np.array([0.5 + 3j, 0.5 - 3j, -0.2 + 7j, -0.2 - 7j])
    found = ident.exponents[ident.significant(1e-6)]
    assert len(found) == 4
    for gamma in expected:
        assert np.min(np.abs(found - gamma)) < 1e-8
    assert ident.exponents[ident.dominant()].real == pytest.approx(0.5, abs=1e-8)
    assert ident.residual < 1e-10 and ident.rank == 4


def test_significant_and_dominant_follow_the_amplitudes():
    ident = Identification(
        np.array([1.0, 3.0, -1.0, 2.0 + 1j]),
        np.array([1.0, 1e-4, 0.5, 0.2]),
        np.zeros((1, 4)),
        0.1,
        0.0,
        4,
    )
    assert ident.significant(1e-3).tolist() == [0, 2, 3]
    assert ident.dominant(1e-3) == 3  # 3.0 is below the threshold


def test_lifted_snapshots_stack_phases():
    values = np.arange(20.0)[:, None]
    snapshots = lifted_snapshots(values, 4, 2)
    np.testing.assert_array_equal(snapshots[:3], [[0, 2], [4, 6], [8, 10]])
    assert len(snapshots) == 5  # rows 16, 18 are the last pair
    with pytest.raises(ValueError, match="do not divide"):
        lifted_snapshots(values, 3, 2)


def test_blade_relabelling_follows_the_blades_round():
    """After j intervals T/N, slot i holds the blade that is at blade i's starting azimuth:
    blade (i − j) mod N; other labels stay."""
    labels = ("hub.x", "r[1].a.x", "r[2].a.x", "r[3].a.x")
    relabel = blade_relabelling(labels, 3, True)
    assert relabel(0).tolist() == [0, 1, 2, 3]
    assert relabel(1).tolist() == [0, 3, 1, 2]
    assert relabel(3).tolist() == [0, 1, 2, 3]
    assert blade_relabelling(labels, 3, False) is None


def test_stroboscopic_growth_of_the_dominant_mode():
    """Sampled every 0.01 s, Δ = 0.2 s: the dominant growth 0.5 1/s, its frequency 3 rad/s,
    and halves that agree (noise-free record)."""
    step = 0.01
    time = np.arange(1201) * step
    estimate = stroboscopic_growth(two_modes(time), step, 20, phases=2)
    assert estimate.growth == pytest.approx(0.5, abs=1e-8)
    assert estimate.frequency == pytest.approx(3.0, abs=1e-8)
    assert estimate.uncertainty < 1e-8
    assert all(h == pytest.approx(0.5, abs=1e-8) for h in estimate.halves)


def test_envelope_growth_of_a_growing_sinusoid():
    """Peaks of e^{0.3 t} sin(10 t) per 2π/10 interval: slope 0.3 1/s within 1 %."""
    time = np.linspace(0.0, 20.0, 20001)
    values = (np.exp(0.3 * time) * np.sin(10.0 * time))[:, None]
    growth, uncertainty = envelope_growth(time, values, 2.0 * np.pi / 10.0)
    assert growth == pytest.approx(0.3, rel=1e-2)
    assert uncertainty < 1e-2
    with pytest.raises(ValueError, match="record too short"):
        envelope_growth(time[:2000], np.sin(time[:2000])[:, None], 2.0)


def test_fold_frequency_into_half_the_base():
    np.testing.assert_allclose(fold_frequency([7.0, -12.0, 5.0, 20.0], 10.0), [3.0, 2.0, 5.0, 0.0])
