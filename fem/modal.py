"""Eigen-analysis: undamped and damped modes, state-space poles, MAC and mode tracking.

Two paths, chosen by the input (:data:`SHIFT_INVERT_SIZE`):

* **dense** — LAPACK through :mod:`scipy.linalg`, every eigenvalue: dense input up to
  :data:`SHIFT_INVERT_SIZE` coordinates, or whenever all modes/poles are asked of a small
  system. A singular mass matrix (DOFs with stiffness but no inertia) is handled by the
  generalised eigenproblem, whose infinite eigenvalues are dropped.
* **shift-invert** — ARPACK (:func:`scipy.sparse.linalg.eigsh` / :func:`~scipy.sparse.
  linalg.eigs`) on one sparse LU (:func:`~scipy.sparse.linalg.splu`): the ``count`` lowest
  undamped modes, the ``count`` poles nearest a shift, or every pole with ``|s| ≤ bound``.
  Used for sparse input (``scipy.sparse`` matrices, as large systems are assembled) and
  for dense input larger than :data:`SHIFT_INVERT_SIZE` when only some are asked for.
  Memory O(nnz of the LU), time roughly linear in the size for beam structures.

Frequencies in Hz, poles in 1/s (real part) and rad/s (imaginary part).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
from scipy.optimize import linear_sum_assignment
from scipy.sparse.linalg import LinearOperator, eigs, eigsh, splu

SHIFT_INVERT_SIZE = 500
"""Coordinates above which dense input also goes to the shift-invert path when only some
modes or poles are asked for (sparse input always does). Measured on a beam chain, one BLAS
thread, 16 modes: dense ``eigh`` 0.11 s at 500 coordinates, 1.2 s at 1200, shift-invert
0.03–0.08 s; at 300 both take 0.03 s."""

DENSE_POLES_SIZE = 200
"""Coordinates above which :func:`poles` asked for some poles (``count`` or ``bound``) of
dense input uses shift-invert too: the dense path computes all 2n of them first."""

DEFAULT_POLE_COUNT = 24
"""Poles returned by :func:`poles` for a sparse system above :data:`SHIFT_INVERT_SIZE`
when neither ``count`` nor ``bound`` is given: the 24 nearest the origin."""

SHIFT_BELOW_ZERO = 1e-10
"""The undamped shift-invert solver factors ``K − σ M`` at ``σ = −1e-10 × max diag K /
max diag M`` (1/s²): slightly below 0, so that rigid-body and mechanism modes (ω = 0) are
found and the factor stays regular, yet well below the lowest elastic ω² of a structure."""


def _dense(a) -> np.ndarray:
    return np.asarray(a.toarray() if hasattr(a, "toarray") else a, dtype=float)


def _shift_invert_wanted(count, size: int, *matrices) -> bool:
    """Some (``count``) eigenpairs of sparse input, or of dense input above the size limit."""
    large = size > SHIFT_INVERT_SIZE or any(sp.issparse(a) for a in matrices)
    return large and count is not None and count < size - 1


def _start_vector(size: int, dtype=float) -> np.ndarray:
    """A fixed pseudo-random ARPACK start vector: reproducible results, and (unlike a vector
    of ones) not orthogonal to the antisymmetric modes of a symmetric structure."""
    return np.random.default_rng(12345).uniform(-1.0, 1.0, size).astype(dtype)


def _csc(a, dtype=float) -> sp.csc_matrix:
    return sp.csc_matrix(a, dtype=dtype)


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
    """Solve ``K φ = ω² M φ``; rigid-body/mechanism modes appear at 0 Hz.

    The ``count`` lowest modes (all when None), mass-normalised. Sparse input, or dense
    input above :data:`SHIFT_INVERT_SIZE`, with ``count`` below the size: shift-invert
    Lanczos (:func:`lowest_modes`); otherwise dense ``eigh`` (``eig`` for a singular M)."""
    if _shift_invert_wanted(count, mass.shape[0], mass, stiffness):
        eigenvalues, shapes = lowest_modes(mass, stiffness, count)
    else:
        M, K = _dense(mass), _dense(stiffness)
        try:
            la.cholesky(M)
            eigenvalues, shapes = la.eigh(K, M)
        except la.LinAlgError:
            eigenvalues, shapes = _singular_mass_modes(M, K)
    eigenvalues = np.clip(eigenvalues, 0.0, None)
    order = np.argsort(eigenvalues)[:count]
    return Modes(np.sqrt(eigenvalues[order]) / (2.0 * np.pi), shapes[:, order])


def lowest_modes(mass, stiffness, count: int, shift: float | None = None):
    """The ``count`` lowest eigenpairs ``(ω², shapes)`` of ``K φ = ω² M φ`` (ascending,
    shapes mass-normalised) by ARPACK ``eigsh`` in shift-invert mode on one sparse LU of
    ``K − σ M``; ``shift`` σ (1/s²) defaults to slightly below 0 (:data:`SHIFT_BELOW_ZERO`).
    M may be singular (massless DOFs: their infinite eigenvalues are never the nearest)."""
    M, K = _csc(0.5 * (mass + mass.T)), _csc(0.5 * (stiffness + stiffness.T))
    n = M.shape[0]
    if shift is None:
        scale = np.max(np.abs(K.diagonal()), initial=0.0) / max(
            np.max(np.abs(M.diagonal()), initial=0.0), 1e-300
        )
        shift = -SHIFT_BELOW_ZERO * max(scale, 1e-300)
    for _ in range(3):
        try:
            lu = splu(K - shift * M)
            break
        except RuntimeError:  # exactly singular: the shift hit an eigenvalue
            shift *= 10.0
    else:
        raise la.LinAlgError("K − σM is singular at every trial shift")
    op = LinearOperator((n, n), matvec=lu.solve, dtype=float)
    values, vectors = eigsh(
        K,
        k=count,
        M=M,
        sigma=shift,
        OPinv=op,
        which="LM",
        v0=_start_vector(n),
        ncv=min(n, max(2 * count + 1, 20)),
    )
    order = np.argsort(values)
    values, vectors = values[order], vectors[:, order]
    norms = np.sqrt(np.abs(np.einsum("ij,ij->j", vectors, M @ vectors)))
    return values, vectors / np.where(norms > 0, norms, 1.0)


def _singular_mass_modes(M, K):
    values, vectors = la.eig(K, M)
    finite = np.isfinite(values) & (np.abs(values) < 1e300)
    values, vectors = values[finite].real, vectors[:, finite].real
    norms = np.sqrt(np.abs(np.einsum("ij,ik,kj->j", vectors, M, vectors)))
    return values, vectors / np.where(norms > 0, norms, 1.0)


def poles(
    mass, damping, stiffness, count: int | None = None, *, near: complex = 0.0, bound=None
) -> Poles:
    """State-space eigenvalues of ``M q'' + C q' + K q = 0`` (C may hold Coriolis terms).

    Which poles: all of them by default; the ``count`` nearest ``near`` (1/s, rad/s); or,
    with ``bound`` (rad/s), every pole with ``|s| ≤ bound``. A sparse system larger than
    :data:`SHIFT_INVERT_SIZE` given neither gets the :data:`DEFAULT_POLE_COUNT` nearest 0.
    Sparse input, and dense input above :data:`DENSE_POLES_SIZE` with ``count`` or
    ``bound``, go to the shift-invert path (:func:`poles_near`, :func:`poles_within`);
    otherwise the dense path below computes all poles and the selection is made from them.

    Dense path: with an invertible M the standard problem ``[[0, I], [−M⁻¹K, −M⁻¹C]]`` is
    solved by LAPACK ``geev``, which balances the matrix first: for stiff structures (axial
    modes, penalty springs) this keeps the real parts of a conservative system at round-off
    (measured: 1e-9 1/s instead of 2e-2 1/s from the unbalanced pencil on the rotating
    shaft's Coleman matrices). A singular M falls back to the generalized pencil.
    """
    mass, damping, stiffness = (
        a if sp.issparse(a) else np.asarray(a) for a in (mass, damping, stiffness)
    )
    n = mass.shape[0]
    sparse = any(sp.issparse(a) for a in (mass, damping, stiffness))
    if count is None and bound is None:
        if not (sparse and n > SHIFT_INVERT_SIZE):
            return _all_poles(mass, damping, stiffness)
        count = DEFAULT_POLE_COUNT
    if sparse or n > DENSE_POLES_SIZE:
        if bound is not None:
            return poles_within(mass, damping, stiffness, bound)
        if count < 2 * n - 1:
            return poles_near(mass, damping, stiffness, count, near)
    result = _all_poles(mass, damping, stiffness)
    if bound is not None:
        keep = np.flatnonzero(np.abs(result.values) <= bound)
    else:
        keep = np.sort(np.argsort(np.abs(result.values - near), kind="stable")[:count])
    return Poles(result.values[keep], result.shapes[:, keep])


def _sorted_poles(values, vectors) -> Poles:
    """Poles sorted by |Im s| (to 1e-9) then Re s."""
    order = np.lexsort((values.real, np.round(np.abs(values.imag), 9)))
    return Poles(values[order], vectors[:, order])


def _all_poles(mass, damping, stiffness) -> Poles:
    """Every pole by the dense (balanced ``geev``) path of :func:`poles`."""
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
    return _sorted_poles(values[finite], vectors[:n, finite])


class QuadraticShiftInvert:
    """``(A − σB)⁻¹ B`` of the linearised pencil of ``M q'' + C q' + K q = 0``,

        A = [[0, I], [−K, −C]],   B = [[I, 0], [0, M]],   x = [q, q'],

    applied through ONE sparse LU of the quadratic ``Q(σ) = σ² M + σ C + K`` (n × n, never
    the 2n × 2n pencil): ``(A − σB) y = B x`` gives ``Q(σ) y₁ = −(M x₂ + (C + σM) x₁)`` and
    ``y₂ = x₁ + σ y₁``. Its eigenvalues ``ν = 1/(s − σ)``: the largest are the poles
    nearest σ. A real σ keeps the arithmetic real.

    Arnoldi works on the state scaled to ``x̃ = [√m q, √m q' / ω]`` (``m`` the mass diagonal,
    ``K_ii/ω²`` for a massless coordinate; ``ω`` = ``frequency``, rad/s, the size of the poles
    wanted): the diagonal similarity that LAPACK's balancing finds for the dense path. Without
    it, poles far from σ of a stiff conservative system got real parts of 5e-6 1/s (rotating
    shaft, Coleman matrices, ``|s| ≤ 2e4``); with it 1e-9, as the dense path."""

    def __init__(self, mass, damping, stiffness, shift: complex, frequency: float = 1.0):
        dtype = complex if np.imag(shift) != 0 else float
        self.shift = complex(shift) if dtype is complex else float(np.real(shift))
        self.dtype = dtype
        M, C, K = (_csc(a, dtype) for a in (mass, damping, stiffness))
        self.size = M.shape[0]
        self.mass, self.velocity = M.tocsr(), (C + self.shift * M).tocsr()
        self.lu = splu(sp.csc_matrix(self.shift**2 * M + self.shift * C + K))
        inertia = np.abs(M.diagonal().real)
        inertia = np.where(inertia > 0, inertia, np.abs(K.diagonal().real) / frequency**2)
        d = 1.0 / np.sqrt(np.where(inertia > 0, inertia, 1.0))
        self.scale = np.concatenate([d, frequency * d])  # x = scale · x̃

    def matvec(self, scaled):
        n = self.size
        x = self.scale * np.asarray(scaled).ravel()
        y1 = -self.lu.solve(self.mass @ x[n:] + self.velocity @ x[:n])
        return np.concatenate([y1, x[:n] + self.shift * y1]) / self.scale

    def nearest(self, count: int):
        """The ``count`` poles nearest σ and their displacement shapes (unsorted)."""
        n = 2 * self.size
        op = LinearOperator((n, n), matvec=self.matvec, dtype=self.dtype)
        nu, vectors = eigs(
            op,
            k=count,
            which="LM",
            v0=_start_vector(n, self.dtype),
            ncv=min(n, max(20, (3 * count) // 2 + 10)),  # measured: 25 % faster than 2k + 1
        )
        finite = np.abs(nu) > 0
        shapes = self.scale[: self.size, None] * vectors[: self.size, finite]
        return self.shift + 1.0 / nu[finite], shapes


def poles_near(
    mass, damping, stiffness, count: int, shift: complex = 0.0, frequency: float | None = None
) -> Poles:
    """The ``count`` poles of ``M q'' + C q' + K q = 0`` nearest ``shift`` (1/s, rad/s), by
    ARPACK shift-invert on the linearised pencil through one sparse LU of the quadratic
    (:class:`QuadraticShiftInvert`, ``frequency`` its scaling, default ``max(|shift|, 1)``);
    sorted like :func:`poles`. The shift must not be a pole itself (σ = 0 with rigid-body
    modes: give a shift slightly off the origin)."""
    frequency = max(abs(shift), 1.0) if frequency is None else frequency
    values, shapes = QuadraticShiftInvert(mass, damping, stiffness, shift, frequency).nearest(count)
    return _sorted_poles(values, shapes)


def poles_within(mass, damping, stiffness, bound: float, shift: float | None = None) -> Poles:
    """Every pole with ``|s| ≤ bound`` (rad/s): the poles nearest a real ``shift`` slightly
    below 0 (default ``−1e-3 bound``: rigid-body poles at 0 are found, and the arithmetic is
    real) on one LU, as many as twice the undamped modes below the bound
    (:func:`count_modes_below`) and a margin, then 1.5 times more until the farthest found
    lies beyond the disk — every pole closer than it to the shift has then been found.
    Small systems for which the count would reach the size fall back to the dense path."""
    n = mass.shape[0]
    shift = -1e-3 * bound if shift is None else float(shift)
    operator = QuadraticShiftInvert(mass, damping, stiffness, shift, bound)
    expected = 2 * (count_modes_below(mass, stiffness, (1.0 + 1e-3) * bound + abs(shift)) or 0)
    count = min(max(DEFAULT_POLE_COUNT, int(1.1 * expected) + 8), 2 * n - 2)
    while True:
        values, shapes = operator.nearest(count)
        if np.max(np.abs(values - shift), initial=0.0) > bound + abs(shift):
            break
        if count >= 2 * n - 2 or 3 * count >= 4 * n - 2:
            everything = _all_poles(mass, damping, stiffness)
            values, shapes = everything.values, everything.shapes
            break
        count = (3 * count) // 2
    keep = np.abs(values) <= bound
    return _sorted_poles(values[keep], shapes[:, keep])


def count_modes_below(mass, stiffness, frequency: float) -> int | None:
    """How many undamped modes of the symmetric parts of (M, K) lie below ``frequency``
    (rad/s): the negative pivots of one symmetric sparse LDLᵀ-like factor of
    ``K − ω² M`` (Sylvester's law of inertia); None when the factor needed row pivoting (its
    pivots then say nothing) or ``frequency`` is an eigenvalue."""
    M, K = _csc(0.5 * (mass + mass.T)), _csc(0.5 * (stiffness + stiffness.T))
    try:
        lu = splu(
            sp.csc_matrix(K - frequency**2 * M),
            permc_spec="MMD_AT_PLUS_A",
            diag_pivot_thresh=0.0,
            options={"SymmetricMode": True},
        )
    except RuntimeError:  # exactly singular: the frequency is an eigenvalue
        return None
    if not np.array_equal(lu.perm_r, lu.perm_c):
        return None
    return int(np.count_nonzero(lu.U.diagonal() < 0))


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
    if _shift_invert_wanted(modes, mass.shape[0], mass, stiffness):
        return _modal_damping_shift_invert(mass, stiffness, ratio, modes)
    M, K = _dense(mass), _dense(stiffness)
    result = undamped_modes(M, K)
    return _modal_damping_matrix(M, K, result, ratio, modes)


def _modal_damping_shift_invert(mass, stiffness, ratio, modes):
    """:func:`modal_damping` from the lowest modes only (the count doubled until ``modes``
    elastic ones are among them); dense result (a rank-``modes`` update of ``a K``)."""
    count = modes + 6
    while True:
        result = undamped_modes(mass, stiffness, min(count, mass.shape[0] - 2))
        omega = result.angular_frequency
        elastic = np.count_nonzero(omega > 1e-6 * max(omega.max(initial=0.0), 1e-300))
        if elastic >= modes or count >= mass.shape[0] - 2:
            break
        count *= 2
    return _modal_damping_matrix(mass, stiffness, result, ratio, modes)


def _modal_damping_matrix(M, K, result, ratio, modes):
    """The Géradin–Rixen damping of :func:`modal_damping` from its undamped modes."""
    omega = result.angular_frequency
    elastic = np.flatnonzero(omega > 1e-6 * max(omega.max(initial=0.0), 1e-300))[:modes]
    if ratio == 0.0 or elastic.size == 0:
        return np.zeros(K.shape)
    a = 2.0 * ratio / omega[elastic[-1]]
    C = a * K.toarray() if sp.issparse(K) else a * K
    for s in elastic:
        x = result.shapes[:, s]
        mu = x @ M @ x
        Kx = K @ x
        C += np.outer(Kx, Kx) * (2.0 * ratio / (omega[s] ** 3 * mu) - a / (omega[s] ** 2 * mu))
    return C
