"""crosscheck.frames: the rotation conventions of the Exudyn twin, against fem.rotations and
analytic values (numpy only)."""

import numpy as np
import pytest

from crosscheck.frames import (
    axis_permutation,
    gimbal_margin,
    rot_x,
    rot_y,
    rot_z,
    rotation_matrix,
    spin_base,
    tait_bryan,
    tait_bryan_rates,
)
from fem.rotations import axis_rotation, rotation_vector
from tests.helpers import random_rotation

pytestmark = pytest.mark.filterwarnings("error::DeprecationWarning")

E = np.eye(3)


@pytest.mark.parametrize("angle", [0.0, 0.3, -1.2, 2.9])
def test_elementary_rotations_are_axis_rotations(angle):
    """Rx, Ry, Rz turn by ``angle`` about x, y, z (right hand): fem.rotations.axis_rotation."""
    for i, rot in enumerate((rot_x, rot_y, rot_z)):
        np.testing.assert_allclose(rot(angle), axis_rotation(E[i], angle), atol=1e-15)
    np.testing.assert_allclose(rot_z(np.pi / 2) @ E[0], E[1], atol=1e-15)


@pytest.mark.parametrize("seed", range(6))
def test_tait_bryan_round_trip(seed):
    """R = Rx(φx) Ry(φy) Rz(φz) with the angles tait_bryan(R) gives for a random rotation,
    and the angles (|φy| < π/2) come back from the matrix they make."""
    R = random_rotation(seed)
    a, b, c = tait_bryan(R)
    np.testing.assert_allclose(rot_x(a) @ rot_y(b) @ rot_z(c), R, atol=1e-12)
    angles = np.random.default_rng(seed).uniform([-np.pi, -1.5, -np.pi], [np.pi, 1.5, np.pi])
    back = tait_bryan(rot_x(angles[0]) @ rot_y(angles[1]) @ rot_z(angles[2]))
    np.testing.assert_allclose(back, angles, atol=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_tait_bryan_rates_give_the_global_angular_velocity(seed):
    """ω = G(φ) φ̇: the global rotation over a small time ε, R(φ + ε φ̇) R(φ)ᵀ = exp(ε ω̃),
    has the rotation vector ε G φ̇ (to O(ε²))."""
    rng = np.random.default_rng(seed)
    phi = rng.uniform([-np.pi, -1.2, -np.pi], [np.pi, 1.2, np.pi])
    rate = rng.standard_normal(3)
    eps = 1e-7

    def R(angles):
        return rot_x(angles[0]) @ rot_y(angles[1]) @ rot_z(angles[2])

    omega = rotation_vector(R(phi + eps * rate) @ R(phi).T) / eps
    np.testing.assert_allclose(omega, tait_bryan_rates(phi) @ rate, atol=1e-6)


@pytest.mark.parametrize("axis", [E[0], E[1], E[2], [0.2, -0.9, 0.3], [0.1, 0.2, -0.95]])
def test_axis_permutation_puts_the_axis_on_z(axis):
    """P is a cyclic permutation (a proper rotation: Pᵀ P = I, det P = 1) with the axis's
    largest component on Exudyn's z."""
    P = axis_permutation(np.asarray(axis, dtype=float))
    np.testing.assert_array_equal(P.T @ P, E)
    assert np.linalg.det(P) == pytest.approx(1.0)
    assert np.sort(P.ravel()).tolist() == [0.0] * 6 + [1.0] * 3
    mapped = P @ np.asarray(axis, dtype=float)
    assert np.argmax(np.abs(mapped)) == 2


@pytest.mark.parametrize("axis", [E[2], -E[2], [0.3, 0.1, 0.9], [-0.5, 0.4, 0.6]])
def test_spin_base_turns_z_onto_the_axis(axis):
    """R0 = Rx(a) Ry(b) and R0 e_z = axis (unit)."""
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    R0, a, b = spin_base(axis)
    np.testing.assert_allclose(R0, rot_x(a) @ rot_y(b), atol=1e-15)
    np.testing.assert_allclose(R0 @ E[2], axis, atol=1e-12)


def test_rotation_matrix_is_the_exponential_of_the_rotation_vector():
    """rotation_matrix(θ) inverts fem.rotations.rotation_vector for |θ| < π, the zero vector
    gives the identity, and θ = φ n is the rotation by φ about n."""
    rng = np.random.default_rng(3)
    for _ in range(5):
        theta = rng.uniform(-1.5, 1.5, 3)
        np.testing.assert_allclose(rotation_vector(rotation_matrix(theta)), theta, atol=1e-12)
    np.testing.assert_array_equal(rotation_matrix(np.zeros(3)), E)
    np.testing.assert_allclose(rotation_matrix([0.0, 0.0, 0.7]), rot_z(0.7), atol=1e-15)


def test_gimbal_margin_measures_the_distance_to_the_singularity():
    """A spin about z from the identity keeps φy = 0 (margin 1); a base tilted by π/2 about y
    puts every angle of the revolution on the singularity (margin 0); in between, |cos b|."""
    assert gimbal_margin(E, E) == pytest.approx(1.0)
    assert gimbal_margin(rot_y(np.pi / 2), E) == pytest.approx(0.0, abs=1e-7)
    assert gimbal_margin(rot_y(0.6), E) == pytest.approx(np.cos(0.6))
