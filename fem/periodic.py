"""The time-periodic linear system of a rotor–hub structure.

``M(t) q'' + C(t) q' + K(t) q = f(t)`` whose coefficients are exact Fourier series in
``Ω t`` with harmonics 0, 1, 2 (the hub–rotor coupling holds only ``cos Ωt`` and
``sin Ωt``, so products of two such factors are all there is). Coefficients are stored
once, as arrays indexed ``[0, 1c, 1s, 2c, 2s]``; evaluation at any ``t`` is a handful of
matrix additions. SI units: s, rad/s; q in m and rad.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

HARMONICS = 5  # constant, cos Ωt, sin Ωt, cos 2Ωt, sin 2Ωt


def harmonic_weights(phase: float) -> np.ndarray:
    """Weights ``[1, cos φ, sin φ, cos 2φ, sin 2φ]`` of the coefficient arrays at ``φ = Ωt``."""
    return np.array([1.0, np.cos(phase), np.sin(phase), np.cos(2 * phase), np.sin(2 * phase)])


def harmonic_rate_weights(phase: float, speed: float) -> np.ndarray:
    """d/dt of :func:`harmonic_weights` at ``φ = Ωt``."""
    return speed * np.array(
        [0.0, -np.sin(phase), np.cos(phase), -2 * np.sin(2 * phase), 2 * np.cos(2 * phase)]
    )


def fit_harmonics(samples: np.ndarray) -> np.ndarray:
    """Exact harmonic coefficients (0..2) of a quantity sampled at φ_j = 2πj/5, j = 0..4.

    ``samples`` has shape (5, ...); a trigonometric polynomial of degree ≤ 2 is determined
    by five equispaced samples, so this is exact, not a fit in the least-squares sense.
    """
    phases = 2 * np.pi * np.arange(HARMONICS) / HARMONICS
    basis = np.array([harmonic_weights(p) for p in phases])  # (5 samples, 5 harmonics)
    return np.tensordot(np.linalg.inv(basis), samples, axes=(1, 0))


def derivative_coefficients(coefficients: np.ndarray, speed: float) -> np.ndarray:
    """Harmonic coefficients of the time derivative of a series with ``coefficients``."""
    c = np.asarray(coefficients)
    out = np.zeros_like(c)
    out[1], out[2] = speed * c[2], -speed * c[1]
    out[3], out[4] = 2 * speed * c[4], -2 * speed * c[3]
    return out


@dataclass(frozen=True)
class PeriodicSystem:
    """``M(t) q'' + C(t) q' + K(t) q = f(t)`` with period ``2π/speed`` (see module docstring).

    Attributes
    ----------
    speed : float
        Ω (rad/s); 0 makes the system time-invariant.
    mass, damping, stiffness : ndarray (5, n, n)
        Harmonic coefficients ``[0, 1c, 1s, 2c, 2s]`` (kg, N s/m, N/m and rotational units).
    forcing : ndarray (5, n)
        Harmonic coefficients of f(t) (N, N m).
    labels : tuple of str
        Name of every coordinate.
    blades : int
        N for the ``T/N`` symmetry: ``A(t + T/N) = P A(t) Pᵀ`` with ``P = permutation``
        (``None`` when the blades are not identical).
    rotor_of, blade_of : tuple of int, optional
        Per coordinate: its rotor and blade number (0-based), −1 for stationary
        coordinates. Blade coordinates of one rotor come blade by blade in the same order,
        which the multi-blade (Coleman) transform relies on.
    """

    speed: float
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    forcing: np.ndarray
    labels: tuple[str, ...]
    blades: int = 1
    permutation: np.ndarray | None = None
    rotor_of: tuple[int, ...] | None = None
    blade_of: tuple[int, ...] | None = None

    @property
    def size(self) -> int:
        return self.mass.shape[1]

    @property
    def period(self) -> float:
        """T = 2π/Ω (s); infinite at Ω = 0."""
        return 2 * np.pi / self.speed if self.speed > 0 else np.inf

    def is_time_invariant(self, tolerance: float = 0.0) -> bool:
        """True when every harmonic above 0 vanishes (to ``tolerance`` relative)."""
        for c in (self.mass, self.damping, self.stiffness):
            scale = max(np.max(np.abs(c[0])), 1e-300)
            if np.max(np.abs(c[1:])) > tolerance * scale:
                return False
        return True

    def matrices(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M, C, K) at time t (s)."""
        w = harmonic_weights(self.speed * t)
        return (
            np.tensordot(w, self.mass, 1),
            np.tensordot(w, self.damping, 1),
            np.tensordot(w, self.stiffness, 1),
        )

    def force(self, t: float) -> np.ndarray:
        return harmonic_weights(self.speed * t) @ self.forcing

    def averaged(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The time-averaged (harmonic 0) matrices (M₀, C₀, K₀)."""
        return self.mass[0], self.damping[0], self.stiffness[0]

    def massless(self) -> np.ndarray:
        """Indices of coordinates with no inertia and no damping at any time."""
        scale = max(np.max(np.abs(self.mass[0])), 1e-300)
        rows = np.max(np.abs(self.mass), axis=(0, 2)) + np.max(np.abs(self.damping), axis=(0, 2))
        return np.flatnonzero(rows <= 1e-14 * scale)

    def condensed(self) -> PeriodicSystem:
        """Static (Guyan) condensation of the massless coordinates — exact, since they carry
        no inertia or damping. Their stiffness coupling must be time-invariant (it is for
        blade DOFs, whose elastic stiffness is constant); a ValueError says otherwise."""
        drop = self.massless()
        if drop.size == 0:
            return self
        keep = np.setdiff1d(np.arange(self.size), drop)
        if np.max(np.abs(self.stiffness[1:][:, drop, :])) > 1e-12 * np.max(
            np.abs(self.stiffness[0])
        ):
            raise ValueError(
                "massless coordinates with time-varying stiffness cannot be condensed: "
                + ", ".join(self.labels[i] for i in drop[:3])
            )
        K0 = self.stiffness[0]
        recovery = -la.solve(K0[np.ix_(drop, drop)], K0[np.ix_(drop, keep)])
        T = np.zeros((self.size, keep.size))
        T[keep, np.arange(keep.size)] = 1.0
        T[drop] = recovery

        def project(c):
            return T.T @ c @ T

        permutation = None
        if self.permutation is not None:
            position = {old: new for new, old in enumerate(keep)}
            permutation = np.array([position[self.permutation[i]] for i in keep])

        def kept(values):
            return None if values is None else tuple(values[i] for i in keep)

        return PeriodicSystem(
            self.speed,
            project(self.mass),
            project(self.damping),
            project(self.stiffness),
            self.forcing @ T,
            kept(self.labels),
            self.blades,
            permutation,
            kept(self.rotor_of),
            kept(self.blade_of),
        )

    def state_matrix(self, t: float) -> np.ndarray:
        """First-order ``A(t)`` of ``x = [q, q']``: ``x' = A(t) x``."""
        M, C, K = self.matrices(t)
        n = self.size
        premultiplied = la.solve(M, np.hstack([K, C]), assume_a="sym")  # M⁻¹[K C]
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -premultiplied[:, :n]
        A[n:, n:] = -premultiplied[:, n:]
        return A
