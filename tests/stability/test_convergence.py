"""The shared rule of which exponents decide stability and whether they are converged
(whirlmb.stability.convergence), checked against exact eigenpairs and constructed cases."""

import numpy as np
import pytest

from fem import modal
from whirlmb.reference_models import hammond_equations
from whirlmb.stability.convergence import (
    BAND_FLOOR,
    DAMPED_SHARE,
    GROWTH_TOLERANCE,
    band_limit,
    judge,
    match,
    place,
    velocity_quotients,
)


def gyroscopic_system():
    """Two DOFs with damping and a skew gyroscopic coupling: poles from LAPACK are the
    reference (exact eigenpairs)."""
    M = np.diag([2.0, 3.0])
    G = np.array([[0.0, 4.0], [-4.0, 0.0]])
    C = 0.1 * np.eye(2) + G
    K = np.diag([50.0, 80.0])
    return M, C, K


def test_velocity_quotient_of_an_exact_mode_is_its_pole():
    """For e^{λt} u the state is [u, λu] and qᴴMq̇ / qᴴMq = λ exactly, whatever M."""
    M, C, K = gyroscopic_system()
    poles = modal.poles(M, C, K)
    states = np.vstack([poles.shapes, poles.shapes * poles.values])
    np.testing.assert_allclose(velocity_quotients(M, states), poles.values, rtol=1e-12)


def test_placement_undoes_aliasing_beyond_any_sampling():
    """An exponent known modulo Ω (here aliased by −17Ω, beyond the 32 samples of a
    participation analysis) returns to the harmonic its estimate names; halfway between two
    harmonics it is flagged ambiguous."""
    speed = 10.0
    true = np.array([-0.3 + 173.0j, -0.3 - 173.0j])
    aliased = true - 1j * 17 * speed * np.sign(true.imag)
    placed, ambiguous = place(aliased, true, speed)
    np.testing.assert_allclose(placed, true, rtol=1e-14)
    assert not ambiguous.any()
    _, halfway = place(aliased, true + 0.5j * speed, speed)
    assert halfway.all()


def test_matching_follows_the_eigenvectors_in_a_cluster():
    """Nearly equal multipliers (a cluster of four blade modes) whose perturbation exceeds
    their spacing: the nearest-value assignment alone swaps partners, the MAC term keeps them."""
    rng = np.random.default_rng(3)
    vectors = np.linalg.qr(rng.normal(size=(6, 6)) + 1j * rng.normal(size=(6, 6)))[0]
    fine = np.exp(1j * np.array([0.10, 0.1001, 0.1002, 0.1003, 1.0, 2.0]))
    order = np.array([2, 0, 3, 1, 5, 4])  # the coarse run lists them differently
    coarse = np.empty_like(fine)
    coarse[order] = fine * np.exp(1j * 0.002 * np.array([1, -1, 1, -1, 1, 1]))
    coarse_vectors = np.empty_like(vectors)
    coarse_vectors[:, order] = vectors
    np.testing.assert_array_equal(match(fine, vectors, coarse, coarse_vectors), order)


def test_judge_holds_near_neutral_modes_absolutely_and_damped_ones_relatively():
    speed = 20.0
    tolerance = GROWTH_TOLERANCE * speed
    exponents = np.array([0.5 + 10j, -1e-4 + 30j, -5.0 + 50j, -300.0 + 0j])
    in_band = np.array([True, True, True, False])
    ok = np.array([0.5 * tolerance, 0.5 * tolerance, 0.5 * DAMPED_SHARE * 5.0, 1e3])
    assert judge(exponents, ok + 0j, in_band, speed).converged  # the parasitic one is not judged
    loose = ok.copy()
    loose[1] = 2 * tolerance  # a near-neutral mode whose sign is not settled
    verdict = judge(exponents, loose + 0j, in_band, speed)
    assert not verdict.converged and "1 in-band growth rates" in verdict.reasons[0]
    shaky = ok + 1j * np.array([0.01, 0.0, 0.0, 0.0])  # the unstable mode's frequency
    assert not judge(exponents, shaky, in_band, speed).converged


@pytest.mark.parametrize("speed", [2.0, 30.0])
def test_band_covers_the_blade_passage_harmonics_or_the_lowest_modes(speed):
    """Hammond's rigid-blade model (4 blades): B = 2·4·Ω at the operating speed; at a low
    speed the floor 10ω₁ keeps the hub and lag modes in the band."""
    system = hammond_equations(speed)
    M, _, K = system.averaged()
    omega = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real))
    lowest = omega[omega > 1e-6][0]
    band = band_limit(system)
    assert band == pytest.approx(max(2 * 4 * speed, BAND_FLOOR * lowest), rel=1e-9)
    assert band_limit(system, band=123.0) == 123.0
