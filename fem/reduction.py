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

**Error estimate.** :func:`reduce_system` compares the ``track`` lowest poles of the reduced
time-averaged system with the poles of the unreduced averaged system (one eigen-analysis of
the full averaged system: the poles nearest the origin by shift-invert Arnoldi) and reports the largest distance relative to
``max(|s|, Ω)``. The reduction error of the Floquet exponents themselves is measured
against the full model in ``benchmarks/run.py`` and ``tests/fem/test_reduction.py``.
SI units: s, rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
from scipy.sparse.linalg import eigs

from fem import modal
from fem.assembly import StructureError
from fem.periodic import PeriodicSystem

DEFAULT_TRACK = 8  # averaged-system poles (Im s > 0, lowest |s|) the estimate follows


@dataclass(frozen=True)
class Reduction:
    """Mode counts per block; ``None`` keeps that block's coordinates unreduced.

    ``stationary_modes`` — modes of the stationary structure; ``blade_modes`` — fixed-interface
    modes per blade; ``track`` — poles followed by the error estimate.
    """

    stationary_modes: int | None = None
    blade_modes: int | None = None
    track: int = DEFAULT_TRACK
    static: bool = False
    estimate: bool = True

    def __post_init__(self):
        for name in ("stationary_modes", "blade_modes", "track"):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, (int, np.integer)) or value < 1):
                raise StructureError(
                    f"reduction.{name}", f"must be a whole number of at least 1, got {value!r}"
                )

    def to_dict(self) -> dict:
        return {
            "stationary_modes": self.stationary_modes,
            "blade_modes": self.blade_modes,
            "track": self.track,
            "static": self.static,
            "estimate": self.estimate,
        }


@dataclass(frozen=True)
class ReducedSystem:
    """A reduced periodic system: ``q = basis @ η``; ``error`` the estimate (module docstring)."""

    system: PeriodicSystem
    basis: np.ndarray
    error: float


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


def block_modes(mass: np.ndarray, stiffness: np.ndarray, count: int | None) -> np.ndarray:
    """The lowest ``count`` undamped modes of a block (columns, mass-normalised); the identity
    when ``count`` is None or not smaller than the block."""
    size = mass.shape[0]
    if count is None or count >= size:
        return np.eye(size)
    M, K = 0.5 * (mass + mass.T), 0.5 * (stiffness + stiffness.T)
    try:
        _, vectors = la.eigh(K, M, subset_by_index=[0, count - 1])
    except la.LinAlgError:
        raise StructureError(
            "reduction",
            "a block's averaged mass matrix is not positive "
            "definite: it cannot be reduced by modes",
        ) from None
    return vectors


def static_corrections(system: PeriodicSystem, index: slice, modes: np.ndarray) -> np.ndarray:
    """Static responses ``K₀⁻¹ F`` of a block to the loads its retained ``modes`` do not
    represent: the coupling to every other coordinate (all harmonics of M, C and K) and its
    own damping/gyroscopic and time-varying terms acting on the modes. Deflated against the
    modes (mass inner product) and compressed by an SVD (relative tolerance 1e-8)."""
    rows = np.arange(system.size)[index]
    others = np.setdiff1d(np.arange(system.size), rows)
    loads = [system.damping[0][index, index] @ modes]
    loads += [
        c[index, index] @ modes
        for X in (system.mass, system.damping, system.stiffness)
        for c in X[1:]
    ]
    loads += [
        c[np.ix_(rows, others)] for X in (system.mass, system.damping, system.stiffness) for c in X
    ]
    F = np.hstack(loads)
    F = F[:, np.max(np.abs(F), axis=0) > 0] if F.size else F
    M, K = system.mass[0][index, index], system.stiffness[0][index, index]
    if F.shape[1] == 0 or modes.shape[1] >= modes.shape[0]:
        return np.zeros((modes.shape[0], 0))
    try:
        S = la.solve(0.5 * (K + K.T), F, assume_a="sym")
    except la.LinAlgError:
        return np.zeros((modes.shape[0], 0))
    S -= modes @ (modes.T @ (M @ S))  # M-orthogonal to the modes
    u, sigma, _ = la.svd(S, full_matrices=False)
    keep = sigma > 1e-8 * max(sigma[0] if sigma.size else 0.0, 1e-300)
    return u[:, keep]


def block_basis(
    system: PeriodicSystem, index: slice, count: int | None, static: bool
) -> np.ndarray:
    """Modes of a block, with its static corrections when ``static``, re-diagonalised
    (Rayleigh–Ritz on the averaged M, K: columns mass-normalised, ascending frequency)."""
    M0, K0 = system.mass[0][index, index], system.stiffness[0][index, index]
    modes = block_modes(M0, K0, count)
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


def reduction_basis(system: PeriodicSystem, reduction: Reduction):
    """Block-diagonal basis ``V`` (n × r) and, per reduced coordinate, its label, rotor and
    blade; the reduced ``T/N`` permutation (or None)."""
    parts, shared = [], {}
    for rotor, blade, index in blocks(system):
        count = reduction.stationary_modes if rotor < 0 else reduction.blade_modes
        key = (
            (rotor, index.stop - index.start) if system.permutation is not None else (rotor, blade)
        )
        if rotor < 0 or key not in shared:
            vectors = block_basis(system, index, count, reduction.static)
            if rotor >= 0:
                shared[key] = vectors
        parts.append((rotor, blade, index, vectors if rotor < 0 else shared[key]))
    width = sum(v.shape[1] for *_, v in parts)
    V = np.zeros((system.size, width))
    labels, rotor_of, blade_of, first = [], [], [], {}
    column = 0
    for rotor, blade, index, vectors in parts:
        V[index, column : column + vectors.shape[1]] = vectors
        first[index.start] = column
        prefix = "stationary" if rotor < 0 else system.labels[index.start].split(".")[0]
        reduced = vectors.shape[1] < vectors.shape[0] or not np.array_equal(
            vectors, np.eye(len(vectors))
        )
        labels += [
            f"{prefix}.mode{j + 1}" if reduced else system.labels[index.start + j]
            for j in range(vectors.shape[1])
        ]
        rotor_of += [rotor] * vectors.shape[1]
        blade_of += [blade] * vectors.shape[1]
        column += vectors.shape[1]
    return V, tuple(labels), tuple(rotor_of), tuple(blade_of), _permutation(system, parts, first)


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
    :func:`reduction_basis`) and ``V``; :func:`reduce_system` adds the error estimate."""
    V, labels, rotor_of, blade_of, permutation = reduction_basis(system, reduction)

    def onto(coefficients):
        return np.einsum("ji,hjk,kl->hil", V, coefficients, V, optimize=True)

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
    near ``s = 0.01 i max(Ω, 1)``; all poles by dense eig for small systems)."""
    size = 2 * system.size
    if count >= size - 2 or size <= 200:
        return modal.poles(*system.averaged()).values
    M, C, K = system.averaged()
    A = np.zeros((size, size))
    n = system.size
    A[:n, n:] = np.eye(n)
    A[n:] = -la.solve(M, np.hstack([K, C]), assume_a="sym")
    shift = 0.01j * max(system.speed, 1.0)
    start = np.ones(size, dtype=complex)  # fixed start vector: reproducible results
    return eigs(A.astype(complex), k=count, sigma=shift, v0=start, return_eigenvectors=False)


def estimate_error(reduced: PeriodicSystem, full: PeriodicSystem, track: int) -> float:
    """max over the tracked poles of ``reduced`` of the distance to the nearest pole of the
    unreduced ``full`` system (both time-averaged), relative to ``max(|s|, Ω)``."""
    ours = tracked_poles(reduced, track)
    if ours.size == 0:
        return 0.0
    theirs = lowest_poles(full, 2 * track + 4)
    distance = np.min(np.abs(ours[:, None] - theirs[None, :]), axis=1)
    return float(np.max(distance / np.maximum(np.abs(ours), reduced.speed)))


def reduce_system(system: PeriodicSystem, reduction: Reduction) -> ReducedSystem:
    """Reduce ``system`` (module docstring), with the error estimate (``nan`` when
    ``reduction.estimate`` is False)."""
    reduced, V = reduce_onto(system, reduction)
    error = estimate_error(reduced, system, reduction.track) if reduction.estimate else float("nan")
    return ReducedSystem(reduced, V, error)
