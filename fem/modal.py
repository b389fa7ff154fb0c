"""Eigen-analysis: undamped and damped modes, state-space poles, MAC and mode tracking.

Dense LAPACK through :mod:`scipy.linalg`; a singular mass matrix (DOFs with stiffness but
no inertia) is handled by the generalised eigenproblem, whose infinite eigenvalues are
dropped. Frequencies in Hz, poles in 1/s (real part) and rad/s (imaginary part).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
from scipy.optimize import linear_sum_assignment


def _dense(a) -> np.ndarray:
    return np.asarray(a.toarray() if hasattr(a, "toarray") else a, dtype=float)


def frequency_hz(values: np.ndarray) -> np.ndarray:
    """``|Im s| / 2π`` (Hz) of eigenvalues or exponents s (1/s, rad/s)."""
    return np.abs(np.asarray(values).imag) / (2.0 * np.pi)


def damping_ratio(values: np.ndarray, at_zero: float = 0.0) -> np.ndarray:
    """``−Re s / |s|`` (thesis eqs. 1.4–1.5); ``at_zero`` where s = 0."""
    values = np.asarray(values)
    magnitude = np.abs(values)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(magnitude > 0.0, -values.real / magnitude, at_zero)


UNSTABLE_TOLERANCE = 1e-9
"""A growth rate counts as unstable above this × ``max(max |γ|, 1)`` (1/s): below it is the
round-off of an eigen-analysis or monodromy of the whole spectrum. The one definition of
"unstable" (:attr:`ExponentSummary.unstable`, :func:`growth_threshold`, :func:`unstable_mask`)."""


def growth_threshold(values, tolerance: float = UNSTABLE_TOLERANCE) -> float:
    """The growth rate (1/s) above which exponents ``values`` count as unstable:
    ``tolerance`` (default :data:`UNSTABLE_TOLERANCE`; a wider, named neutral band for
    exponents that carry a measured error larger than round-off) × ``max(max |γ|, 1)``."""
    values = np.asarray(values)
    scale = float(np.max(np.abs(values))) if values.size else 0.0
    return tolerance * max(scale, 1.0)


def unstable_mask(values, tolerance: float = UNSTABLE_TOLERANCE) -> np.ndarray:
    """Per exponent of ``values`` (1/s, rad/s): is its growth rate above
    :func:`growth_threshold` of them all (a boolean array shaped like ``values``)?"""
    values = np.asarray(values)
    return values.real > growth_threshold(values, tolerance)


class ExponentSummary:
    """Growth rates, stability, frequencies and damping ratios of ``self.exponents``.
    ``unstable_tolerance``: the relative neutral band of :attr:`unstable` (a subclass whose
    exponents carry a larger, measured error names its own)."""

    damping_at_zero = 0.0
    unstable_tolerance = UNSTABLE_TOLERANCE

    @property
    def unstable(self) -> bool:
        """The largest growth rate is positive beyond round-off (:func:`growth_threshold`
        with :attr:`unstable_tolerance`)."""
        return bool(self.exponents.size) and self.max_growth > growth_threshold(
            self.exponents, self.unstable_tolerance
        )

    @property
    def unstable_mask(self) -> np.ndarray:
        """Per exponent: growing beyond round-off (:func:`unstable_mask` with
        :attr:`unstable_tolerance`, so ``unstable == unstable_mask.any()``), e.g. to colour the
        unstable ones in a figure."""
        return unstable_mask(self.exponents, self.unstable_tolerance)

    @property
    def growth_rates(self) -> np.ndarray:
        """Re γ (1/s); positive means unstable."""
        return self.exponents.real

    @property
    def max_growth(self) -> float:
        """max Re γ (1/s); ``-inf`` without exponents."""
        return float(np.max(self.exponents.real)) if self.exponents.size else float("-inf")

    @property
    def is_stable(self) -> bool:
        """True when every Re γ < 0 (asymptotic stability)."""
        return self.max_growth < 0.0

    @property
    def frequency_hz(self) -> np.ndarray:
        return frequency_hz(self.exponents)

    @property
    def damping_ratio(self) -> np.ndarray:
        return damping_ratio(self.exponents, self.damping_at_zero)


@dataclass(frozen=True)
class Modes:
    """Undamped modes: natural frequencies (Hz, ascending) and mass-normalised shapes (columns)."""

    frequency_hz: np.ndarray
    shapes: np.ndarray

    @property
    def angular_frequency(self) -> np.ndarray:
        """rad/s."""
        return 2.0 * np.pi * self.frequency_hz


@dataclass(frozen=True)
class Poles(ExponentSummary):
    """Eigenvalues ``s`` of ``M q'' + C q' + K q = 0`` with their (displacement-part) shapes.

    Sorted by ``|Im s|`` then Re s. ``frequency_hz = |Im s|/2π``, ``damping_ratio = −Re s/|s|``
    (:class:`ExponentSummary`, with ``exponents`` the poles).
    """

    values: np.ndarray
    shapes: np.ndarray

    @property
    def exponents(self) -> np.ndarray:
        """The poles ``s`` (1/s, rad/s)."""
        return self.values


# --- whirl sense ------------------------------------------------------------------------------
FORWARD, BACKWARD, UNDETERMINED = 1, -1, 0
WHIRL_TOLERANCE = 1e-6  # |orbit normal| below this × orbit size: no whirl sense
ORBIT_PRESENCE = 1e-24  # orbit size Σ|u|² at most this × the largest of the modes: none


def whirl_sense(
    orbits,
    spin,
    frequency=None,
    tolerance: float = WHIRL_TOLERANCE,
    presence: float = ORBIT_PRESENCE,
) -> np.ndarray:
    """Whirl sense of modes ``e^{st}``: +1 forward (turning with the rotor), −1 backward, 0
    undetermined.

    ``orbits`` — complex amplitudes ``(k, 3, m)``: k triplets (a node's translations, or its
    rotation vector) of m modes, in one frame with ``spin``; ``(k, 3)`` for a single mode.
    ``spin`` — the rotor's angular-velocity direction (its axis, times the sign of Ω).
    ``frequency`` — ``Im s`` of each mode (rad/s; default +1 for all): the orbit
    ``Re(u e^{iωt})`` runs from ``Re u`` towards ``−sign(ω) Im u``, so its sense about
    ``spin`` is ``−sign(ω) Σ (Re u × Im u)·spin``.

    Undetermined (0): no orbit amplitude (``Σ|u|² ≤ presence ×`` the largest of the modes;
    a caller whose modes carry round-off in these coordinates, e.g. blade modes seen at the
    hub, passes a larger ``presence``), a line or planar motion across the axis
    (``|normal| < tolerance × Σ|u|²``), or a non-oscillating root
    (``|Im s| ≤ 1e-9 max(|s|, 1)``, when ``frequency`` is complex poles)."""
    u = np.asarray(orbits, dtype=complex)
    single = u.ndim == 2
    if single:
        u = u[..., None]
    a = np.asarray(spin, dtype=float)
    normal = -np.einsum("kdm,d->m", np.cross(u.real, u.imag, axis=1), a)
    size = np.sum(np.abs(u) ** 2, axis=(0, 1))
    sense = np.where(normal > 0, FORWARD, BACKWARD)
    if frequency is not None:
        f = np.broadcast_to(np.asarray(frequency), size.shape)
        omega = f.imag if np.iscomplexobj(f) else f
        sense = np.where(omega < 0, -sense, sense)
        scale = np.maximum(np.abs(f), 1.0)
        sense = np.where(np.abs(omega) <= 1e-9 * scale, UNDETERMINED, sense)
    largest = np.max(size, initial=0.0)
    sense = np.where(
        (size <= presence * largest) | (size == 0) | (np.abs(normal) < tolerance * size),
        UNDETERMINED,
        sense,
    )
    return int(sense[0]) if single else sense.astype(int)


def whirl_label(sense) -> str | list[str]:
    """``"FW"``, ``"BW"`` or ``""`` for a :func:`whirl_sense` value (or a list of labels for
    an array of them)."""
    names = {FORWARD: "FW", BACKWARD: "BW", UNDETERMINED: ""}
    if np.ndim(sense) == 0:
        return names[int(sense)]
    return [names[int(s)] for s in np.asarray(sense).ravel()]


def undamped_modes(mass, stiffness, count: int | None = None) -> Modes:
    """Solve ``K φ = ω² M φ``; rigid-body/mechanism modes appear at 0 Hz."""
    M, K = _dense(mass), _dense(stiffness)
    try:
        la.cholesky(M)
        eigenvalues, shapes = la.eigh(K, M)
    except la.LinAlgError:
        eigenvalues, shapes = _singular_mass_modes(M, K)
    eigenvalues = np.clip(eigenvalues, 0.0, None)
    order = np.argsort(eigenvalues)[:count]
    return Modes(np.sqrt(eigenvalues[order]) / (2.0 * np.pi), shapes[:, order])


def _singular_mass_modes(M, K):
    values, vectors = la.eig(K, M)
    finite = np.isfinite(values) & (np.abs(values) < 1e300)
    values, vectors = values[finite].real, vectors[:, finite].real
    norms = np.sqrt(np.abs(np.einsum("ij,ik,kj->j", vectors, M, vectors)))
    return values, vectors / np.where(norms > 0, norms, 1.0)


def poles(mass, damping, stiffness) -> Poles:
    """State-space eigenvalues of ``M q'' + C q' + K q = 0`` (C may hold Coriolis terms).

    With an invertible M the standard problem ``[[0, I], [−M⁻¹K, −M⁻¹C]]`` is solved by
    LAPACK ``geev``, which balances the matrix first: for stiff structures (axial modes,
    penalty springs) this keeps the real parts of a conservative system at round-off
    (measured: 1e-9 1/s instead of 2e-2 1/s from the unbalanced pencil on the rotating
    shaft's Coleman matrices). A singular M falls back to the generalized pencil.
    """
    M, C, K = _dense(mass), _dense(damping), _dense(stiffness)
    n = M.shape[0]
    eye, zero = np.eye(n), np.zeros((n, n))
    if n and np.linalg.cond(M) < 1e12:
        MK, MC = np.hsplit(la.solve(M, np.hstack([K, C])), 2)
        values, vectors = la.eig(np.block([[zero, eye], [-MK, -MC]]))
    else:
        values, vectors = la.eig(
            np.block([[zero, eye], [-K, -C]]), np.block([[eye, zero], [zero, M]])
        )
    finite = np.isfinite(values) & (np.abs(values) < 1e300)
    values, vectors = values[finite], vectors[:n, finite]
    order = np.lexsort((values.real, np.round(np.abs(values.imag), 9)))
    return Poles(values[order], vectors[:, order])


def mac(shapes_a: np.ndarray, shapes_b: np.ndarray) -> np.ndarray:
    """Modal assurance criterion (thesis eq. 2.16), ``|aᴴ b|² / ((aᴴa)(bᴴb))`` for all pairs."""
    a, b = np.atleast_2d(shapes_a), np.atleast_2d(shapes_b)
    cross = np.abs(a.conj().T @ b) ** 2
    norms = np.outer(np.sum(np.abs(a) ** 2, axis=0), np.sum(np.abs(b) ** 2, axis=0))
    return cross / np.where(norms > 0, norms, 1.0)


def track(previous_shapes: np.ndarray, shapes: np.ndarray, conjugate: bool = False) -> np.ndarray:
    """Order of ``shapes`` columns that best continues ``previous_shapes`` (max total MAC).

    Returns index array ``p`` so that ``shapes[:, p[i]]`` continues ``previous_shapes[:, i]``.
    ``conjugate``: a shape may also continue as its complex conjugate (a mode whose
    frequency passes through zero, e.g. in multi-blade coordinates, reappears as the
    conjugate of an upper-half-plane pole).
    """
    similarity = mac(previous_shapes, shapes)
    if conjugate:
        similarity = np.maximum(similarity, mac(previous_shapes, shapes.conj()))
    cost = -similarity
    rows, cols = linear_sum_assignment(cost)
    order = np.empty(len(rows), dtype=int)
    order[rows] = cols
    return order


def modal_damping(mass, stiffness, ratio: float, modes: int) -> np.ndarray:
    """Thesis §2.1 (Géradin & Rixen) damping: ``ratio`` on the first ``modes`` elastic modes,
    a stiffness-proportional tail ``a K`` with ``a = 2 ratio / ω_m`` above them:

        C = a K + Σ_{s≤m} K x_s (2ε/(ω_s³ μ_s) − a/(ω_s² μ_s)) x_sᵀ K,

    so that ``x_sᵀ C x_s = 2 ε ω_s μ_s`` for s ≤ m and ``ε_s = a ω_s / 2`` above.
    Zero-frequency (mechanism) modes are left undamped.
    """
    M, K = _dense(mass), _dense(stiffness)
    result = undamped_modes(M, K)
    omega = result.angular_frequency
    elastic = np.flatnonzero(omega > 1e-6 * max(omega.max(initial=0.0), 1e-300))[:modes]
    if ratio == 0.0 or elastic.size == 0:
        return np.zeros_like(K)
    a = 2.0 * ratio / omega[elastic[-1]]
    C = a * K
    for s in elastic:
        x = result.shapes[:, s]
        mu = x @ M @ x
        Kx = K @ x
        C += np.outer(Kx, Kx) * (2.0 * ratio / (omega[s] ** 3 * mu) - a / (omega[s] ** 2 * mu))
    return C
