"""The time-periodic system (fem/periodic.py): its harmonic series against direct evaluation
and finite differences, the first-order form against a hand-built one, and the static
condensation of a massless node against springs in series, k₁k₂/(k₁ + k₂)."""

import numpy as np
import pytest

from fem.periodic import (
    HARMONICS,
    PeriodicSystem,
    derivative_coefficients,
    fit_harmonics,
    harmonic_rate_weights,
    harmonic_weights,
)

RNG = np.random.default_rng(17)


def series(coefficients, phase):
    """a₀ + a₁ cos φ + b₁ sin φ + a₂ cos 2φ + b₂ sin 2φ, written out."""
    a0, a1, b1, a2, b2 = coefficients
    return (
        a0
        + a1 * np.cos(phase)
        + b1 * np.sin(phase)
        + a2 * np.cos(2 * phase)
        + b2 * np.sin(2 * phase)
    )


def test_five_samples_determine_the_harmonics_exactly():
    """fit_harmonics of a degree-2 trigonometric polynomial (2×3 matrices) sampled at
    φ_j = 2πj/5 returns its coefficients (1e-13)."""
    coefficients = RNG.normal(size=(HARMONICS, 2, 3))
    phases = 2 * np.pi * np.arange(HARMONICS) / HARMONICS
    samples = np.array([series(coefficients, p) for p in phases])
    np.testing.assert_allclose(fit_harmonics(samples), coefficients, atol=1e-13)


def test_weights_and_their_rates_against_finite_differences():
    """harmonic_weights(φ) · c is the series; d/dt of it, at speed Ω, is harmonic_rate_weights ·
    c = harmonic_weights · derivative_coefficients(c), as a central difference gives (1e-8)."""
    coefficients, speed, t, h = RNG.normal(size=HARMONICS), 3.7, 0.41, 1e-6
    assert harmonic_weights(speed * t) @ coefficients == pytest.approx(
        series(coefficients, speed * t), rel=1e-14
    )
    difference = (series(coefficients, speed * (t + h)) - series(coefficients, speed * (t - h))) / (
        2 * h
    )
    rate = harmonic_rate_weights(speed * t, speed) @ coefficients
    np.testing.assert_allclose(rate, difference, rtol=1e-8)
    np.testing.assert_allclose(
        harmonic_weights(speed * t) @ derivative_coefficients(coefficients, speed), rate, rtol=1e-12
    )


def spring_chain(speed=2.0, mass=3.0, k1=40.0, k2=10.0, stiffness_harmonic=0.0):
    """ground —k₁— massless node —k₂— mass m: coordinates (node, mass)."""
    M, C, K = (np.zeros((HARMONICS, 2, 2)) for _ in range(3))
    M[0] = np.diag([0.0, mass])
    K[0] = [[k1 + k2, -k2], [-k2, k2]]
    K[1] = [[stiffness_harmonic, 0.0], [0.0, 0.0]]
    return PeriodicSystem(speed, M, C, K, np.zeros((HARMONICS, 2)), ("node.x", "mass.x"))


def test_massless_node_condenses_to_springs_in_series():
    """Static condensation of the massless node leaves m q'' + k₁k₂/(k₁ + k₂) q = 0."""
    chain = spring_chain()
    np.testing.assert_array_equal(chain.massless(), [0])
    condensed = chain.condensed()
    assert condensed.labels == ("mass.x",)
    np.testing.assert_allclose(condensed.mass[0], [[3.0]])
    np.testing.assert_allclose(condensed.stiffness[0], [[40.0 * 10.0 / 50.0]], rtol=1e-14)
    with pytest.raises(ValueError, match="time-varying stiffness"):
        spring_chain(stiffness_harmonic=1.0).condensed()


def test_state_matrix_and_period():
    """A(t) = [[0, I], [−M⁻¹K, −M⁻¹C]] of M(t), C(t), K(t) evaluated by hand (1e-12); the
    period is 2π/Ω, infinite at rest; only harmonic 0: time-invariant."""
    n, speed, t = 3, 5.0, 0.3
    a = RNG.normal(size=(HARMONICS, n, n))
    mass = np.einsum("hij,hkj->hik", a, a) * 0.1
    mass[0] += 4 * np.eye(n)
    damping, stiffness = RNG.normal(size=(2, HARMONICS, n, n))
    system = PeriodicSystem(
        speed, mass, damping, stiffness, np.zeros((HARMONICS, n)), ("a", "b", "c")
    )
    M, C, K = (series(c, speed * t) for c in (mass, damping, stiffness))
    inverse = np.linalg.inv(M)
    expected = np.block([[np.zeros((n, n)), np.eye(n)], [-inverse @ K, -inverse @ C]])
    np.testing.assert_allclose(system.state_matrix(t), expected, rtol=1e-12, atol=1e-12)
    assert system.period == pytest.approx(2 * np.pi / speed)
    assert not system.is_time_invariant()
    only_constant = np.array([1.0, 0.0, 0.0, 0.0, 0.0])[:, None, None]
    rest = PeriodicSystem(
        0.0,
        mass * only_constant,
        damping * only_constant,
        stiffness * only_constant,
        np.zeros((HARMONICS, n)),
        ("a", "b", "c"),
    )
    assert rest.period == np.inf and rest.is_time_invariant()
