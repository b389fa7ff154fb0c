"""whirlmb.stability.hill_spectrum, the dense and shift-invert eigen-solvers of the Hill
problem, against the exact poles of a time-invariant system built from its modes."""

from __future__ import annotations

import numpy as np
import pytest

from fem.periodic import HARMONICS, PeriodicSystem
from tests.helpers import matched_distance
from whirlmb.stability.hill import hill


def modal_system(speed: float = 10.0, seed: int = 5) -> tuple[PeriodicSystem, np.ndarray]:
    """A time-invariant 10-DOF system built from its modes (M = I, K = Φ diag ω² Φᵀ,
    C = Φ diag 2ζω Φᵀ, Φ a random rotation) and its exact poles ``−ζω ± ω√(ζ² − 1)``. Besides
    lightly damped modes it has a strongly growing pair (ζ = −0.7 at 20 rad/s: Re s = 14
    1/s) and an overdamped mode (ζ = 1.5 at 11 rad/s: s = −28.8, −4.2 1/s), which the
    shift-invert search finds beyond its central disk; 45 rad/s and above lie outside the
    band B = 4Ω = 40 rad/s."""
    omega = np.array([4.0, 11.0, 16.0, 20.0, 23.0, 31.0, 45.0, 70.0, 120.0, 200.0])
    zeta = np.array([0.02, 1.5, 0.01, -0.7, 0.03, 0.05, 0.02, 0.01, 0.05, 0.02])
    n = omega.size
    rotation, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(n, n)))
    mass, damping, stiffness = (np.zeros((HARMONICS, n, n)) for _ in range(3))
    mass[0] = np.eye(n)
    damping[0] = rotation @ np.diag(2 * zeta * omega) @ rotation.T
    stiffness[0] = rotation @ np.diag(omega**2) @ rotation.T
    root = np.sqrt((zeta**2 - 1).astype(complex))
    poles = np.concatenate([-zeta * omega + omega * root, -zeta * omega - omega * root])
    labels = tuple(f"q{i}" for i in range(n))
    system = PeriodicSystem(speed, mass, damping, stiffness, np.zeros((HARMONICS, n)), labels)
    return system, poles


@pytest.mark.parametrize("solver", ["dense", "shift-invert"])
def test_lti_every_in_band_exponent_once(solver):
    """Time-invariant: every Hill copy is an exact pole shifted by ilΩ. With the automatic H,
    each pole with |s| ≤ B is found exactly once (1e-9 1/s), Im placed on the pole itself
    — also the growing (Re s = 14 1/s) and overdamped (−28.8 1/s) ones beyond the central
    disk of the shift-invert search — and the result is converged."""
    system, poles = modal_system()
    result = hill(system, solver=solver)
    assert result.solver == solver and result.converged, result.warnings
    assert result.band == pytest.approx(40.0)
    expected = poles[np.abs(poles) <= result.band]
    found = result.exponents[result.in_band]
    assert found.size == expected.size == 12
    assert matched_distance(found, expected) < 1e-9
    assert result.max_growth == pytest.approx(14.0, abs=1e-9)
    if solver == "dense":  # every exponent, the parasitic ones apart
        assert matched_distance(result.exponents, poles) < 1e-9
        assert matched_distance(result.parasitic, poles[np.abs(poles) > 40.0]) < 1e-9
