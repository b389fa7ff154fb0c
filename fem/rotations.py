"""Rotations: cross-product (skew) matrices, rotation about an axis, and the rotation vector.

One home for the small rotation algebra that the elements (:mod:`fem.beam`), the coupling
(:mod:`fem.coupling`), the assembled systems (:mod:`fem.system`), the multi-blade transform
and the Exudyn twin share. Angles in rad; vectors in the frame their caller names.
"""

from __future__ import annotations

import numpy as np


def skew(vectors) -> np.ndarray:
    """Cross-product matrices ``[a]×`` of vectors ``(..., 3)`` → ``(..., 3, 3)``, so that
    ``skew(a) @ b = a × b``."""
    a = np.asarray(vectors, dtype=float)
    out = np.zeros(a.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2], out[..., 1, 2] = -a[..., 2], a[..., 1], -a[..., 0]
    out[..., 1, 0], out[..., 2, 0], out[..., 2, 1] = a[..., 2], -a[..., 1], a[..., 0]
    return out


def axis_rotation(axis, angle: float) -> np.ndarray:
    """The rotation matrix by ``angle`` (rad) about the unit vector ``axis`` (Rodrigues):
    ``I + sin φ [a]× + (1 − cos φ) [a]×²``. For a rotor, the frame of the blade at azimuth
    ``angle`` (``fem.system`` places blade k at ``2πk/N``)."""
    A = skew(np.asarray(axis, dtype=float))
    return np.eye(3) + np.sin(angle) * A + (1.0 - np.cos(angle)) * A @ A


def rotation_vector(R) -> np.ndarray:
    """Rotation vectors (the log map, axis × angle, angle in [0, π]) of rotation matrices
    ``(..., 3, 3)`` → ``(..., 3)``. Near π the axis is taken from the symmetric part
    ``R + I = 2 n nᵀ``."""
    R = np.asarray(R, dtype=float)
    w = 0.5 * np.stack(
        [R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]],
        axis=-1,
    )
    sin = np.linalg.norm(w, axis=-1)
    cos = 0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0)
    angle = np.arctan2(sin, cos)
    with np.errstate(invalid="ignore", divide="ignore"):
        factor = np.where(sin > 1e-12, angle / np.where(sin > 0, sin, 1.0), 1.0)
    out = w * factor[..., None]
    near_pi = (cos < 0.0) & (sin < 1e-6)
    if np.any(near_pi):
        flat_R, flat_out = R.reshape(-1, 3, 3), out.reshape(-1, 3)
        for i in np.flatnonzero(near_pi.ravel()):
            B = 0.5 * (flat_R[i] + np.eye(3))
            j = int(np.argmax(np.diag(B)))
            flat_out[i] = B[:, j] / np.sqrt(B[j, j]) * angle.ravel()[i]
        out = flat_out.reshape(out.shape)
    return out
