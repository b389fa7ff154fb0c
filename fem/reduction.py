"""Modal reduction of a coupled periodic rotor–hub system (Craig–Bampton style).

The coordinates of a :class:`~fem.periodic.PeriodicSystem` from :func:`fem.system.periodic_system`
come in blocks: the stationary structure's (``rotor_of == -1``, inertial frame), then each
blade's elastic coordinates (rotating frame, root clamped to the hub). Each block is replaced
by its lowest undamped modes of the time-averaged (harmonic 0) matrices:

* **blades** — the fixed-interface modes of the blade: its block of ``(M₀, K₀)`` is the blade
  clamped at the root to a motionless hub, at the system's spin speed (elastic, centrifugal
  and spin-softening stiffness). The hub motion itself lives in the stationary coordinates,
  so these modes plus the stationary block are the Craig–Bampton basis of the blade (the
  interface DOFs are kept exactly, through the stationary structure).
* **stationary structure** — its modes with the rotor attached as the averaged inertia it
  adds at the hub (the stationary block of ``M₀`` holds the blades' rigid-body inertia) and
  blades clamped, i.e. loaded-interface modes. Stiff penalty springs (e.g. a mount made
  rigid with 10⁹ N/m) end up in the discarded high modes, which is what makes the reduced
  system cheap to integrate.

All five harmonics of M, C, K and the forcing are projected on the block-diagonal basis ``V``
(``q = V η``): the time-periodic coupling is kept exactly within the retained subspace.
Identical blades share one basis, so the ``T/N`` permutation symmetry carries over.

**Static corrections** (``static=True``): each block's basis is enriched by the static
responses to the loads its modes leave out (coupling to the other blocks, its own gyroscopic
terms), then re-diagonalised. This makes the reduction exact in the quasi-static limit (e.g.
the blade's axial stretch under Coriolis loads of lag motion) at the price of bringing back
the stiff frequencies that the truncation removed; off by default.

**Mode counts.** Fixed counts per block (``stationary_modes``, ``blade_modes``), or a
frequency ``cutoff`` (rad/s): every mode of the block with ω ≤ cutoff, at least one.

**Error estimate.** :func:`reduce_system` compares poles of the reduced time-averaged system
with the poles of the unreduced averaged system and reports the largest distance relative to
``max(|s|, Ω)``: by default the ``track`` lowest reduced poles (Im s > 0) against the
unreduced poles nearest the origin; with a ``band`` (rad/s), every reduced pole with
``|s| ≤ band`` against all unreduced poles with ``|s| ≤ (1 + BAND_MARGIN) band``. The
unreduced poles come from the shift-invert solver of :mod:`fem.modal` (one sparse LU of the
quadratic pencil, no dense LU of the state matrix). The reduction error of the Floquet
exponents themselves is measured against the full model in ``benchmarks/run.py`` and
``tests/fem/test_reduction.py``.

**Sparse systems** (:attr:`PeriodicSystem.is_sparse`): block modes by shift-invert Lanczos
(:func:`fem.modal.lowest_modes`), static corrections by a sparse LU of the block stiffness,
a sparse block-diagonal ``V`` and ``Vᵀ A V`` of the five harmonics by sparse products; the
reduced system is dense unless it is itself larger than :data:`~fem.periodic.SPARSE_SIZE`.
Dense systems take the dense LAPACK path, as before.
SI units: s, rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, splu

from fem import modal
from fem.assembly import StructureError
from fem.periodic import SPARSE_SIZE, PeriodicSystem

DEFAULT_TRACK = 8  # averaged-system poles (Im s > 0, lowest |s|) the estimate follows
DENSE_BAND_SIZE = 150  # coordinates: up to this, band poles by one dense eig (faster, measured)
BAND_MARGIN = 0.25  # the unreduced poles of a band estimate are found to (1 + this) × band


@dataclass(frozen=True)
class Reduction:
    """Mode counts per block; ``None`` keeps that block's coordinates unreduced, or, with a
    ``cutoff`` (rad/s), keeps every mode of that block with ω ≤ cutoff (at least one).

    ``stationary_modes`` — modes of the stationary structure; ``blade_modes`` — fixed-interface
    modes per blade; ``track`` — poles followed by the error estimate (without a band);
    ``static`` — static corrections; ``estimate`` — compute the error estimate.
    """

    stationary_modes: int | None = None
    blade_modes: int | None = None
    track: int = DEFAULT_TRACK
    static: bool = False
    estimate: bool = True
    cutoff: float | None = None

    def __post_init__(self):
        for name in ("stationary_modes", "blade_modes", "track"):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, (int, np.integer)) or value < 1):
                raise StructureError(
                    f"reduction.{name}", f"must be a whole number of at least 1, got {value!r}"
                )
        c = self.cutoff
        if c is not None and (
            isinstance(c, bool) or not isinstance(c, (int, float, np.number)) or not 0 < c < np.inf
        ):
            raise StructureError(
                "reduction.cutoff", f"must be a positive frequency in rad/s, got {c!r}"
            )

    def count(self, rotor: int) -> int | None:
        """The fixed mode count of a block of ``rotor`` (−1: the stationary structure)."""
        return self.stationary_modes if rotor < 0 else self.blade_modes

    def to_dict(self) -> dict:
        """The settings for the JSON (``cutoff`` only when set: older records stay equal)."""
        out = {
            "stationary_modes": self.stationary_modes,
            "blade_modes": self.blade_modes,
            "track": self.track,
            "static": self.static,
            "estimate": self.estimate,
        }
        if self.cutoff is not None:
            out["cutoff"] = float(self.cutoff)
        return out


@dataclass(frozen=True)
class ReducedSystem:
    """A reduced periodic system: ``q = basis @ η`` (``basis`` dense, or sparse for a sparse
    system); ``error`` the estimate (module docstring), over the poles with ``|s| ≤ band``
    when ``band`` (rad/s) is set, over the ``track`` lowest otherwise."""

    system: PeriodicSystem
    basis: np.ndarray
    error: float
    band: float | None = None


def blocks(system: PeriodicSystem) -> list[tuple[int, int, slice]]:
    """(rotor, blade, coordinates) of each contiguous block; rotor −1 is the stationary one."""
    rotor_of = system.rotor_of or (-1,) * system.size
    blade_of = system.blade_of or (-1,) * system.size
    out, start = [], 0
    for i in range(1, system.size + 1):
        if i == system.size or (rotor_of[i], blade_of[i]) != (rotor_of[start], blade_of[start]):
            out.append((rotor_of[start], blade_of[start], slice(start, i)))
            start = i
    return out


def block_modes(mass, stiffness, count: int | None, cutoff: float | None = None):
    """The lowest undamped modes of a block (columns, mass-normalised): ``count`` of them, or
    with ``count`` None and a ``cutoff`` (rad/s) every mode with ω ≤ cutoff (at least one);
    the identity (sparse for a sparse block) when neither is given or ``count`` is not
    smaller than the block. Dense LAPACK for a dense block; shift-invert Lanczos for a
    sparse one (:func:`fem.modal.lowest_modes`)."""
    size = mass.shape[0]
    if (count is None and cutoff is None) or (count is not None and count >= size):
        return sp.identity(size, format="csr") if sp.issparse(mass) else np.eye(size)
    M, K = 0.5 * (mass + mass.T), 0.5 * (stiffness + stiffness.T)
    try:
        if sp.issparse(M) and size > 2:
            return _sparse_block_modes(M, K, count, cutoff)
        M, K = _dense(M), _dense(K)
        if count is not None:
            _, vectors = la.eigh(K, M, subset_by_index=[0, count - 1])
            return vectors
        values, vectors = la.eigh(K, M, subset_by_value=(-np.inf, cutoff**2))
        if values.size == 0:
            _, vectors = la.eigh(K, M, subset_by_index=[0, 0])
        return vectors
    except (la.LinAlgError, ArpackError, ArpackNoConvergence, RuntimeError):
        raise StructureError(
            "reduction",
            "a block's averaged mass matrix is not positive "
            "definite: it cannot be reduced by modes",
        ) from None


def _sparse_block_modes(M, K, count, cutoff):
    """:func:`block_modes` of a sparse block: the count lowest; for a cutoff, as many as the
    modes below it (:func:`fem.modal.count_modes_below`, Sylvester's inertia: exact), or,
    when that count is unavailable, found by doubling; the dense path near the size."""
    size = M.shape[0]
    if count is None:
        below = modal.count_modes_below(M, K, cutoff)
        count = None if below is None else max(1, below)
    wanted = count if count is not None else 8
    while True:
        if wanted >= size - 1:
            return block_modes(_dense(M), _dense(K), count, cutoff)
        values, vectors = modal.lowest_modes(M, K, wanted)
        if count is not None:
            return vectors
        if values[-1] > cutoff**2:
            return vectors[:, : max(1, int(np.count_nonzero(values <= cutoff**2)))]
        wanted *= 2


def _dense(a) -> np.ndarray:
    return a.toarray() if sp.issparse(a) else np.asarray(a)


def _load_columns(system: PeriodicSystem, index: slice, modes) -> np.ndarray:
    """The loads :func:`static_corrections` answers, as dense columns on the block: its own
    damping and time-varying terms on the modes, and its coupling to every other coordinate
    (all harmonics of M, C, K); zero columns dropped. Loads that reach fewer rows ``R`` than
    there are columns (a stationary structure loaded at its hubs, a small blade coupled to
    every coordinate) are replaced by a basis of their column space, ``E_R Rᵀ`` from a QR of
    those rows — the same span, so the same static responses (:func:`static_corrections`
    keeps only the span), at a cost set by the rows the loads reach, not by the number of
    coordinates. Sparse systems keep the coupling sparse until then."""
    rows = np.arange(system.size)[index]
    others = np.setdiff1d(np.arange(system.size), rows)
    matrices = (system.mass, system.damping, system.stiffness)
    own = [np.asarray(system.damping[0][index, index] @ modes)]
    own += [np.asarray(c[index, index] @ modes) for X in matrices for c in X[1:]]
    if system.is_sparse:
        coupling = [c[rows][:, others] for X in matrices for c in X]
        F = sp.hstack([sp.csr_matrix(x) for x in own] + coupling, format="csc")
        F = F[:, np.flatnonzero(np.diff(F.indptr))].tocsr()  # the non-zero columns
        reached = np.flatnonzero(np.diff(F.indptr))  # the non-zero rows
    else:
        F = np.hstack(own + [c[np.ix_(rows, others)] for X in matrices for c in X])
        F = F[:, np.any(F != 0, axis=0)]
        reached = np.flatnonzero(np.any(F != 0, axis=1))
    if reached.size >= F.shape[1]:
        return _dense(F)
    r = la.qr(_dense(F[reached]).T, mode="r")[0][: reached.size]
    span = np.zeros((rows.size, r.shape[0]))
    span[reached] = r.T
    return span[:, np.any(span != 0, axis=0)]


def static_corrections(system: PeriodicSystem, index: slice, modes: np.ndarray) -> np.ndarray:
    """Static responses ``K₀⁻¹ F`` of a block to the loads its retained ``modes`` do not
    represent: the coupling to every other coordinate (all harmonics of M, C and K) and its
    own damping/gyroscopic and time-varying terms acting on the modes (:func:`_load_columns`).
    Deflated against the modes (mass inner product) and compressed by an SVD (relative
    tolerance 1e-8). A sparse block is solved by one sparse LU."""
    M, K = system.mass[0][index, index], system.stiffness[0][index, index]
    if modes.shape[1] >= modes.shape[0]:
        return np.zeros((modes.shape[0], 0))
    F = _load_columns(system, index, modes)
    if F.shape[1] == 0:
        return np.zeros((modes.shape[0], 0))
    try:
        if sp.issparse(K):
            S = splu(sp.csc_matrix(0.5 * (K + K.T))).solve(F)
        else:
            S = la.solve(0.5 * (K + K.T), F, assume_a="sym")
    except (la.LinAlgError, RuntimeError):
        return np.zeros((modes.shape[0], 0))
    S -= modes @ (modes.T @ (M @ S))  # M-orthogonal to the modes
    u, sigma, _ = la.svd(S, full_matrices=False)
    keep = sigma > 1e-8 * max(sigma[0] if sigma.size else 0.0, 1e-300)
    return u[:, keep]


def block_basis(
    system: PeriodicSystem,
    index: slice,
    count: int | None,
    static: bool,
    cutoff: float | None = None,
):
    """Modes of a block (:func:`block_modes`), with its static corrections when ``static``,
    re-diagonalised (Rayleigh–Ritz on the averaged M, K: columns mass-normalised, ascending
    frequency)."""
    M0, K0 = system.mass[0][index, index], system.stiffness[0][index, index]
    modes = block_modes(M0, K0, count, cutoff)
    if not static or modes.shape[1] >= modes.shape[0]:
        return modes
    extra = static_corrections(system, index, modes)
    if extra.shape[1] == 0:
        return modes
    basis = np.hstack([modes, extra])
    _, vectors = la.eigh(
        basis.T @ (0.5 * (K0 + K0.T)) @ basis, basis.T @ (0.5 * (M0 + M0.T)) @ basis
    )
    return basis @ vectors


def _is_identity(vectors) -> bool:
    if vectors.shape[0] != vectors.shape[1]:
        return False
    if sp.issparse(vectors):
        return (vectors != sp.identity(vectors.shape[0])).nnz == 0
    return np.array_equal(vectors, np.eye(len(vectors)))


def reduction_basis(system: PeriodicSystem, reduction: Reduction):
    """Block-diagonal basis ``V`` (n × r: dense, or csr for a sparse system) and, per reduced
    coordinate, its label, rotor and blade; the reduced ``T/N`` permutation (or None)."""
    parts, shared = [], {}
    for rotor, blade, index in blocks(system):
        count = reduction.count(rotor)
        key = (
            (rotor, index.stop - index.start) if system.permutation is not None else (rotor, blade)
        )
        if rotor < 0 or key not in shared:
            vectors = block_basis(system, index, count, reduction.static, reduction.cutoff)
            if rotor >= 0:
                shared[key] = vectors
        parts.append((rotor, blade, index, vectors if rotor < 0 else shared[key]))
    width = sum(v.shape[1] for *_, v in parts)
    V = _Columns(system.size, width, system.is_sparse)
    labels, rotor_of, blade_of, first = [], [], [], {}
    column = 0
    for rotor, blade, index, vectors in parts:
        V.place(index, column, vectors)
        first[index.start] = column
        prefix = "stationary" if rotor < 0 else system.labels[index.start].split(".")[0]
        reduced = not _is_identity(vectors)
        labels += [
            f"{prefix}.mode{j + 1}" if reduced else system.labels[index.start + j]
            for j in range(vectors.shape[1])
        ]
        rotor_of += [rotor] * vectors.shape[1]
        blade_of += [blade] * vectors.shape[1]
        column += vectors.shape[1]
    permutation = _permutation(system, parts, first)
    return V.result(), tuple(labels), tuple(rotor_of), tuple(blade_of), permutation


class _Columns:
    """The block-diagonal ``V``, block by block: a dense array, or COO triplets → csr."""

    def __init__(self, size: int, width: int, sparse: bool):
        self.shape, self.sparse = (size, width), sparse
        self.parts = [] if sparse else None
        self.dense = None if sparse else np.zeros((size, width))

    def place(self, index: slice, column: int, vectors):
        if not self.sparse:
            self.dense[index, column : column + vectors.shape[1]] = _dense(vectors)
            return
        block = sp.coo_matrix(vectors)
        self.parts.append((index.start + block.row, column + block.col, block.data))

    def result(self):
        if not self.sparse:
            return self.dense
        rows, cols, values = (np.concatenate(p) for p in zip(*self.parts))
        return sp.csr_matrix((values, (rows, cols)), shape=self.shape)


def _permutation(system, parts, first):
    """The blade-to-next-blade permutation on reduced coordinates (identity on stationary)."""
    if system.permutation is None:
        return None
    perm = np.asarray(system.permutation)
    out = []
    for rotor, _, index, vectors in parts:
        width = vectors.shape[1]
        start = first[index.start]
        if rotor < 0:
            if not np.array_equal(perm[index], np.arange(index.start, index.stop)):
                return None
            out += range(start, start + width)
            continue
        target = int(perm[index.start])
        if target not in first or not np.array_equal(
            perm[index], target + np.arange(index.stop - index.start)
        ):
            return None
        out += range(first[target], first[target] + width)
    return np.array(out)


def reduce_onto(system: PeriodicSystem, reduction: Reduction) -> tuple[PeriodicSystem, np.ndarray]:
    """The system on the reduced coordinates ``η`` (``q = V η``, ``V`` from
    :func:`reduction_basis`) and ``V``; :func:`reduce_system` adds the error estimate.
    A sparse system is projected harmonic by harmonic with sparse products; the reduced
    coefficients are dense unless there are more than :data:`~fem.periodic.SPARSE_SIZE`."""
    V, labels, rotor_of, blade_of, permutation = reduction_basis(system, reduction)

    def onto(coefficients):
        if not system.is_sparse:
            return np.einsum("ji,hjk,kl->hil", V, coefficients, V, optimize=True)
        if V.shape[1] > SPARSE_SIZE:
            return tuple(sp.csr_matrix(V.T @ c @ V) for c in coefficients)
        columns = V.toarray()  # n × r, r small: sparse @ dense products, O(nnz r)
        return np.array([np.asarray(V.T @ (c @ columns)) for c in coefficients])

    reduced = PeriodicSystem(
        system.speed,
        onto(system.mass),
        onto(system.damping),
        onto(system.stiffness),
        system.forcing @ V,
        labels,
        system.blades if permutation is not None else 1,
        permutation,
        rotor_of,
        blade_of,
    )
    return reduced, V


def tracked_poles(system: PeriodicSystem, count: int) -> np.ndarray:
    """The ``count`` averaged-system poles with ``Im s > 0`` of smallest ``|s|`` (1/s, rad/s)."""
    values = modal.poles(*system.averaged()).values
    upper = values[values.imag > 1e-9 * max(np.max(np.abs(values)), 1.0)]
    return upper[np.argsort(np.abs(upper))][:count]


def lowest_poles(system: PeriodicSystem, count: int) -> np.ndarray:
    """The ``count`` poles of the averaged system nearest to the origin (shift-invert Arnoldi
    near ``s = 0.01 i max(Ω, 1)`` on one sparse LU of the quadratic pencil,
    :func:`fem.modal.poles_near`; all poles by dense eig for small systems)."""
    size = 2 * system.size
    if count >= size - 2 or size <= 200:
        return modal.poles(*system.averaged()).values
    shift = 0.01j * max(system.speed, 1.0)
    return modal.poles_near(*system.averaged(), count, shift).values


def band_poles(system: PeriodicSystem, band: float) -> np.ndarray:
    """Every pole of the averaged system with ``|s| ≤ band`` (rad/s): the shift-invert disk
    search of :func:`fem.modal.poles_within` (dense or sparse storage); dense eig of all
    poles up to ``DENSE_BAND_SIZE`` coordinates."""
    if system.size <= DENSE_BAND_SIZE:
        return modal.poles(*system.averaged(), bound=band).values
    return modal.poles_within(*system.averaged(), band).values


def estimate_error(
    reduced: PeriodicSystem, full: PeriodicSystem, track: int, band: float | None = None
) -> float:
    """max over the tracked poles of ``reduced`` of the distance to the nearest pole of the
    unreduced ``full`` system (both time-averaged), relative to ``max(|s|, Ω)``. Tracked:
    the ``track`` lowest with Im s > 0, or with a ``band`` (rad/s) every one with
    ``|s| ≤ band`` and Im s ≥ 0, against the unreduced poles with
    ``|s| ≤ (1 + BAND_MARGIN) band``."""
    if band is not None:
        return band_error(reduced, full, band)[0]
    ours = tracked_poles(reduced, track)
    theirs = lowest_poles(full, 2 * track + 4) if ours.size else ours
    return pole_error(ours, theirs, reduced.speed)


def band_error(
    reduced: PeriodicSystem, full: PeriodicSystem, band: float, reference=None
) -> tuple[float, np.ndarray | None]:
    """The band estimate of :func:`estimate_error` and the unreduced poles it compared with
    (``reference``: those poles when already computed, e.g. for several reductions of one
    system; ``None`` is returned when the reduced system has no pole in the band)."""
    ours = band_poles(reduced, band)
    ours = ours[ours.imag >= 0]
    if ours.size and reference is None:
        reference = band_poles(full, (1.0 + BAND_MARGIN) * band)
    return pole_error(ours, reference if ours.size else ours, reduced.speed), reference


def pole_error(ours: np.ndarray, theirs: np.ndarray, speed: float) -> float:
    """Largest distance of the poles ``ours`` from the nearest of ``theirs``, relative to
    ``max(|s|, speed)`` (0 without poles of ours, ``inf`` without poles of theirs)."""
    if ours.size == 0:
        return 0.0
    if theirs.size == 0:
        return float("inf")
    distance = np.min(np.abs(ours[:, None] - theirs[None, :]), axis=1)
    return float(np.max(distance / np.maximum(np.abs(ours), speed)))


def reduce_system(
    system: PeriodicSystem, reduction: Reduction, band: float | None = None
) -> ReducedSystem:
    """Reduce ``system`` (module docstring), with the error estimate (``nan`` when
    ``reduction.estimate`` is False): over the poles with ``|s| ≤ band`` (rad/s) when a
    ``band`` is given, over the ``reduction.track`` lowest otherwise."""
    reduced, V = reduce_onto(system, reduction)
    error = (
        estimate_error(reduced, system, reduction.track, band)
        if reduction.estimate
        else float("nan")
    )
    return ReducedSystem(reduced, V, error, band)
