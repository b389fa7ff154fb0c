"""The rotation algebra of fem/rotations.py against a second implementation: numpy's cross
product and scipy.spatial.transform.Rotation (rotation vectors, Rodrigues' formula)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from fem.rotations import axis_rotation, rotation_vector, skew

RNG = np.random.default_rng(20240917)


def test_skew_is_the_cross_product_for_stacks_of_vectors():
    """skew(a) @ b = a × b (numpy.cross), for a (4, 2, 3) stack; skew(a) is antisymmetric."""
    a, b = RNG.normal(size=(2, 4, 2, 3))
    A = skew(a)
    assert A.shape == (4, 2, 3, 3)
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", A, b), np.cross(a, b), rtol=1e-14)
    np.testing.assert_array_equal(A, -np.swapaxes(A, -1, -2))


@pytest.mark.parametrize("angle", [0.0, 0.3, -2.0, np.pi, 5.0])
def test_axis_rotation_is_rodrigues(angle):
    """axis_rotation(a, φ) = scipy's rotation of rotation vector φ a (1e-14): orthonormal,
    det 1, the axis fixed."""
    axis = RNG.normal(size=3)
    axis /= np.linalg.norm(axis)
    R = axis_rotation(axis, angle)
    np.testing.assert_allclose(R, Rotation.from_rotvec(angle * axis).as_matrix(), atol=1e-14)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-14)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, rtol=1e-14)
    np.testing.assert_allclose(R @ axis, axis, atol=1e-14)


def test_quarter_turn_about_z_takes_x_to_y():
    """The sense: a positive angle about +z turns x towards y (right-handed)."""
    np.testing.assert_allclose(
        axis_rotation([0.0, 0.0, 1.0], np.pi / 2) @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15
    )


def test_rotation_vector_is_the_log_map():
    """rotation_vector of random rotations (a (5, 2) stack) = scipy's as_rotvec (1e-12), angle
    in [0, π]; the identity gives 0."""
    rotations = Rotation.random(10, random_state=7)
    matrices = rotations.as_matrix().reshape(5, 2, 3, 3)
    vectors = rotation_vector(matrices)
    assert vectors.shape == (5, 2, 3)
    np.testing.assert_allclose(vectors.reshape(10, 3), rotations.as_rotvec(), atol=1e-12)
    assert np.all(np.linalg.norm(vectors, axis=-1) <= np.pi + 1e-12)
    np.testing.assert_array_equal(rotation_vector(np.eye(3)), np.zeros(3))


@pytest.mark.parametrize("offset", [0.0, 1e-9])
def test_rotation_vector_near_a_half_turn(offset):
    """At (and just below) φ = π the antisymmetric part vanishes: the axis comes from
    R + I = 2 n nᵀ. The result rotates back to R (Rodrigues, 1e-8) with |θ| = φ; at exactly
    π it is ± π n."""
    axis = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    angle = np.pi - offset
    R = axis_rotation(axis, angle)
    theta = rotation_vector(R)
    np.testing.assert_allclose(np.linalg.norm(theta), angle, rtol=1e-8)
    np.testing.assert_allclose(Rotation.from_rotvec(theta).as_matrix(), R, atol=1e-8)
    if offset == 0.0:
        np.testing.assert_allclose(np.abs(theta @ axis), np.pi, rtol=1e-12)
