"""Rotation matrices and angle conventions of the Exudyn twin.

Exudyn's global axes are a cyclic permutation ``P`` of the model's (``Exudyn = P · model``,
a proper rotation, :func:`axis_permutation`); its rigid-body nodes (``NodeRigidBodyRxyz``)
carry Tait–Bryan angles ``(φx, φy, φz)`` with ``R = Rx(φx) Ry(φy) Rz(φz)``
(:func:`tait_bryan`), singular at ``|φy| = π/2`` (:func:`gimbal_margin`); their rates map
to the global angular velocity by ``ω = G(φ) φ̇`` (:func:`tait_bryan_rates`). A rotor's
drive frame is ``R0 Rz(Ωt)`` with ``R0 = Rx(a) Ry(b)`` (:func:`spin_base`).

The cross-product matrix, the axis rotation (Rodrigues) and the rotation vector (log map)
are :mod:`fem.rotations`'. Angles in rad, rotation matrices 3×3 (columns: the rotated
axes in the fixed ones).
"""

from __future__ import annotations

import numpy as np

from fem.rotations import axis_rotation


def rot_x(a) -> np.ndarray:
    """Rotation by ``a`` (rad) about x."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a) -> np.ndarray:
    """Rotation by ``a`` (rad) about y."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a) -> np.ndarray:
    """Rotation by ``a`` (rad) about z."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_matrix(vector) -> np.ndarray:
    """Rotation matrix of a rotation vector (axis × angle, rad; Rodrigues)."""
    v = np.asarray(vector, dtype=float)
    angle = float(np.linalg.norm(v))
    if angle < 1e-300:
        return np.eye(3)
    return axis_rotation(v / angle, angle)


def axis_permutation(axis) -> np.ndarray:
    """Cyclic permutation ``P`` (Exudyn = P · model) putting ``axis``'s largest component on z."""
    dominant = int(np.argmax(np.abs(axis)))
    order = {2: (0, 1, 2), 0: (1, 2, 0), 1: (2, 0, 1)}[dominant]
    P = np.zeros((3, 3))
    P[np.arange(3), order] = 1.0
    return P


def spin_base(axis) -> tuple[np.ndarray, float, float]:
    """``(R0, a, b)`` with ``R0 = Rx(a) Ry(b)`` and ``R0 e_z = axis`` (unit, Exudyn axes)."""
    ax = np.asarray(axis, dtype=float)
    b = float(np.arcsin(np.clip(ax[0], -1.0, 1.0)))
    a = float(np.arctan2(-ax[1], ax[2]))
    return rot_x(a) @ rot_y(b), a, b


def tait_bryan(R) -> list:
    """Tait–Bryan angles (φx, φy, φz) of ``R = Rx(φx) Ry(φy) Rz(φz)``."""
    R = np.asarray(R, dtype=float)
    return [
        float(np.arctan2(-R[1, 2], R[2, 2])),
        float(np.arcsin(np.clip(R[0, 2], -1.0, 1.0))),
        float(np.arctan2(-R[0, 1], R[0, 0])),
    ]


def tait_bryan_rates(angles) -> np.ndarray:
    """``G`` with global angular velocity ``ω = G φ̇`` (Exudyn's RotXYZ2G)."""
    c0, s0 = np.cos(angles[0]), np.sin(angles[0])
    c1, s1 = np.cos(angles[1]), np.sin(angles[1])
    return np.array([[1.0, 0.0, s1], [0.0, c0, -c1 * s0], [0.0, s0, c0 * c1]])


def gimbal_margin(R0, Q) -> float:
    """Smallest ``|cos φy|`` of the Tait–Bryan angles of ``R0 Rz(θ) Q`` over a revolution
    (0 at the singularity, 1 farthest from it)."""
    theta = np.linspace(0.0, 2.0 * np.pi, 145)
    R = np.einsum("ij,tjk,kl->til", R0, np.array([rot_z(t) for t in theta]), Q)
    return float(np.min(np.sqrt(np.clip(1.0 - R[:, 0, 2] ** 2, 0.0, 1.0))))
