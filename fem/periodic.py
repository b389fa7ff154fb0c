"""The time-periodic linear system of a rotor–hub structure.

``M(t) q'' + C(t) q' + K(t) q = f(t)`` whose coefficients are exact Fourier series in
``Ω t`` with harmonics 0, 1, 2 (the hub–rotor coupling holds only ``cos Ωt`` and
``sin Ωt``, so products of two such factors are all there is). Coefficients are stored
once, indexed ``[0, 1c, 1s, 2c, 2s]``; evaluation at any ``t`` is a handful of matrix
additions. SI units: s, rad/s; q in m and rad.

Two storages of the matrix coefficients, one behaviour (:attr:`PeriodicSystem.is_sparse`):
a dense ``(5, n, n)`` ndarray, or a tuple of five ``scipy.sparse.csr_matrix`` (n × n) —
memory O(nnz) for large structures. :meth:`PeriodicSystem.dense` and
:meth:`PeriodicSystem.sparse` convert; ``matrices(t)`` and ``averaged()`` return the kind
stored. The forcing is dense ``(5, n)`` in both.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
from scipy.sparse.linalg import splu

HARMONICS = 5  # constant, cos Ωt, sin Ωt, cos 2Ωt, sin 2Ωt

SPARSE_SIZE = 2000
"""Coordinates above which the builders (:func:`fem.system.use_sparse`) and the reduction
(:func:`fem.reduction.reduce_onto`) store a system's matrices sparse by default."""


def max_abs(matrix) -> float:
    """Largest absolute entry of a dense or sparse matrix (0 for an empty one)."""
    if sp.issparse(matrix):
        return float(abs(matrix).max()) if matrix.nnz else 0.0
    return float(np.max(np.abs(matrix), initial=0.0))


def is_sparse_series(coefficients) -> bool:
    """Harmonic coefficients held as a sequence of sparse matrices (not one ndarray)."""
    return isinstance(coefficients, (tuple, list))


def combine(weights, coefficients):
    """``Σ_h w_h X_h``: a matrix from harmonic coefficients (ndarray ``(5, …)`` or a sequence
    of sparse matrices), at weights such as :func:`harmonic_weights`."""
    if is_sparse_series(coefficients):
        empty = sp.csr_matrix(coefficients[0].shape)
        return sum((w * c for w, c in zip(weights, coefficients) if w != 0.0), empty)
    return np.tensordot(weights, coefficients, 1)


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

    ``samples`` has shape (5, ...), or is a list of 5 sparse matrices (then a tuple of 5
    sparse coefficients comes back); a trigonometric polynomial of degree ≤ 2 is determined
    by five equispaced samples, so this is exact, not a fit in the least-squares sense.
    """
    phases = 2 * np.pi * np.arange(HARMONICS) / HARMONICS
    basis = np.array([harmonic_weights(p) for p in phases])  # (5 samples, 5 harmonics)
    if len(samples) and sp.issparse(samples[0]):  # sparse samples: sparse coefficients
        inverse = np.linalg.inv(basis)
        return tuple(sp.csr_matrix(combine(row, samples)) for row in inverse)
    return np.tensordot(np.linalg.inv(basis), np.asarray(samples), axes=(1, 0))


def derivative_coefficients(coefficients, speed: float):
    """Harmonic coefficients of the time derivative of a series with ``coefficients``
    (ndarray ``(5, …)``, or a sequence of five sparse matrices: a tuple back)."""
    if is_sparse_series(coefficients):
        c = coefficients
        empty = sp.csr_matrix(c[0].shape)
        return (empty, speed * c[2], -speed * c[1], 2 * speed * c[4], -2 * speed * c[3])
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
    mass, damping, stiffness : ndarray (5, n, n), or tuple of 5 sparse (n, n)
        Harmonic coefficients ``[0, 1c, 1s, 2c, 2s]`` (kg, N s/m, N/m and rotational units);
        all three stored alike (:attr:`is_sparse`).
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
        return self.mass[0].shape[0]

    @property
    def is_sparse(self) -> bool:
        """The coefficients are tuples of sparse matrices (not dense ``(5, n, n)`` arrays)."""
        return is_sparse_series(self.mass)

    def dense(self) -> PeriodicSystem:
        """The same system with dense ``(5, n, n)`` coefficients (itself when dense)."""
        if not self.is_sparse:
            return self
        return replace(self, **{k: _stacked(getattr(self, k)) for k in _MATRICES})

    def sparse(self) -> PeriodicSystem:
        """The same system with sparse (csr) coefficients (itself when sparse)."""
        if self.is_sparse:
            return self
        return replace(
            self, **{k: tuple(sp.csr_matrix(c) for c in getattr(self, k)) for k in _MATRICES}
        )

    @property
    def period(self) -> float:
        """T = 2π/Ω (s); infinite at Ω = 0."""
        return 2 * np.pi / self.speed if self.speed > 0 else np.inf

    def is_time_invariant(self, tolerance: float = 0.0) -> bool:
        """True when every harmonic above 0 vanishes (to ``tolerance`` relative)."""
        for c in (self.mass, self.damping, self.stiffness):
            scale = max(max_abs(c[0]), 1e-300)
            if max(max_abs(x) for x in c[1:]) > tolerance * scale:
                return False
        return True

    def matrices(self, t: float):
        """(M, C, K) at time t (s): ndarrays, or sparse matrices for a sparse system."""
        w = harmonic_weights(self.speed * t)
        return combine(w, self.mass), combine(w, self.damping), combine(w, self.stiffness)

    def force(self, t: float) -> np.ndarray:
        return harmonic_weights(self.speed * t) @ self.forcing

    def averaged(self):
        """The time-averaged (harmonic 0) matrices (M₀, C₀, K₀), of the kind stored."""
        return self.mass[0], self.damping[0], self.stiffness[0]

    def massless(self) -> np.ndarray:
        """Indices of coordinates with no inertia and no damping at any time."""
        scale = max(max_abs(self.mass[0]), 1e-300)
        if self.is_sparse:
            rows = _row_max(self.mass) + _row_max(self.damping)
        else:
            rows = np.max(np.abs(self.mass), axis=(0, 2)) + np.max(
                np.abs(self.damping), axis=(0, 2)
            )
        return np.flatnonzero(rows <= 1e-14 * scale)

    def condensed(self) -> PeriodicSystem:
        """Static (Guyan) condensation of the massless coordinates — exact, since they carry
        no inertia or damping. Their stiffness coupling must be time-invariant (it is for
        blade DOFs, whose elastic stiffness is constant); a ValueError says otherwise."""
        drop = self.massless()
        if drop.size == 0:
            return self
        keep = np.setdiff1d(np.arange(self.size), drop)
        if max(max_abs(c[drop, :]) for c in self.stiffness[1:]) > 1e-12 * max_abs(
            self.stiffness[0]
        ):
            raise ValueError(
                "massless coordinates with time-varying stiffness cannot be condensed: "
                + ", ".join(self.labels[i] for i in drop[:3])
            )
        if self.is_sparse:
            T = _sparse_guyan_map(self.stiffness[0], drop, keep)

            def project(c):
                return tuple(sp.csr_matrix(T.T @ x @ T) for x in c)

        else:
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
        """First-order ``A(t)`` of ``x = [q, q']``: ``x' = A(t) x`` (dense, 2n × 2n, also for
        a sparse system)."""
        M, C, K = (_as_dense(x) for x in self.matrices(t))
        n = self.size
        premultiplied = la.solve(M, np.hstack([K, C]), assume_a="sym")  # M⁻¹[K C]
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -premultiplied[:, :n]
        A[n:, n:] = -premultiplied[:, n:]
        return A


_MATRICES = ("mass", "damping", "stiffness")


def _as_dense(matrix) -> np.ndarray:
    return matrix.toarray() if sp.issparse(matrix) else np.asarray(matrix)


def _stacked(coefficients) -> np.ndarray:
    """Dense ``(5, n, n)`` from a sequence of sparse coefficients."""
    return np.array([_as_dense(c) for c in coefficients])


def _row_max(coefficients) -> np.ndarray:
    """Per row, the largest |entry| over all sparse harmonic coefficients."""
    rows = [abs(c).max(axis=1).toarray().ravel() for c in coefficients]
    return np.max(rows, axis=0)


def _sparse_guyan_map(stiffness, drop, keep) -> sp.csr_matrix:
    """``T`` (full ← kept, sparse) of the static condensation of ``drop``: identity on the
    kept coordinates, ``−K_dd⁻¹ K_dk`` on the dropped ones, by one sparse LU of ``K_dd``
    solved only for the kept coordinates the dropped ones are coupled to."""
    K0 = sp.csr_matrix(stiffness)
    coupled = K0[drop][:, keep].tocsc()
    columns = np.flatnonzero(np.diff(coupled.indptr))
    recovery = -splu(sp.csc_matrix(K0[drop][:, drop])).solve(coupled[:, columns].toarray())
    r, c = np.nonzero(recovery)
    rows = np.concatenate([keep, drop[r]])
    cols = np.concatenate([np.arange(keep.size), columns[c]])
    values = np.concatenate([np.ones(keep.size), recovery[r, c]])
    return sp.csr_matrix((values, (rows, cols)), shape=(keep.size + drop.size, keep.size))
