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

**Error estimate.** :func:`reduce_system` also reduces with twice the mode counts and reports
the largest change of the tracked poles (the ``track`` lowest of the averaged system), relative
to ``max(|s|, Ω)``. It is an estimate: the Floquet exponents against the full model are measured
in ``benchmarks/run.py`` and ``tests/test_reduction.py``. SI units: s, rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from fem import modal
from fem.assembly import StructureError
from fem.periodic import PeriodicSystem

DEFAULT_TRACK = 8         # averaged-system poles (Im s > 0, lowest |s|) the estimate follows


@dataclass(frozen=True)
class Reduction:
    """Mode counts per block; ``None`` keeps that block's coordinates unreduced.

    ``stationary_modes`` — modes of the stationary structure; ``blade_modes`` — fixed-interface
    modes per blade; ``track`` — poles followed by the error estimate.
    """
    stationary_modes: int | None = None
    blade_modes: int | None = None
    track: int = DEFAULT_TRACK

    def __post_init__(self):
        for name in ("stationary_modes", "blade_modes", "track"):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, (int, np.integer)) or value < 1):
                raise StructureError(f"reduction.{name}", f"must be a whole number of at least 1, "
                                                          f"got {value!r}")

    def doubled(self) -> "Reduction":
        def twice(count):
            return None if count is None else 2 * count
        return Reduction(twice(self.stationary_modes), twice(self.blade_modes), self.track)

    def to_dict(self) -> dict:
        return {"stationary_modes": self.stationary_modes, "blade_modes": self.blade_modes,
                "track": self.track}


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
        raise StructureError("reduction", "a block's averaged mass matrix is not positive "
                                          "definite: it cannot be reduced by modes") from None
    return vectors


def reduction_basis(system: PeriodicSystem, reduction: Reduction):
    """Block-diagonal basis ``V`` (n × r) and, per reduced coordinate, its label, rotor and
    blade; the reduced ``T/N`` permutation (or None)."""
    M0, K0 = system.mass[0], system.stiffness[0]
    parts, shared = [], {}
    for rotor, blade, index in blocks(system):
        count = reduction.stationary_modes if rotor < 0 else reduction.blade_modes
        key = (rotor, index.stop - index.start) if system.permutation is not None else (rotor, blade)
        if rotor < 0 or key not in shared:
            vectors = block_modes(M0[index, index], K0[index, index], count)
            if rotor >= 0:
                shared[key] = vectors
        parts.append((rotor, blade, index, vectors if rotor < 0 else shared[key]))
    width = sum(v.shape[1] for *_, v in parts)
    V = np.zeros((system.size, width))
    labels, rotor_of, blade_of, first = [], [], [], {}
    column = 0
    for rotor, blade, index, vectors in parts:
        V[index, column:column + vectors.shape[1]] = vectors
        first[index.start] = column
        prefix = "stationary" if rotor < 0 else system.labels[index.start].split(".")[0]
        reduced = vectors.shape[1] < vectors.shape[0]
        labels += [f"{prefix}.mode{j + 1}" if reduced else system.labels[index.start + j]
                   for j in range(vectors.shape[1])]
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
        if target not in first or not np.array_equal(perm[index], target + np.arange(index.stop - index.start)):
            return None
        out += range(first[target], first[target] + width)
    return np.array(out)


def project(system: PeriodicSystem, reduction: Reduction) -> tuple[PeriodicSystem, np.ndarray]:
    """The system on the reduced coordinates ``η`` (``q = V η``) and ``V``."""
    V, labels, rotor_of, blade_of, permutation = reduction_basis(system, reduction)

    def onto(coefficients):
        return np.einsum('ji,hjk,kl->hil', V, coefficients, V, optimize=True)

    reduced = PeriodicSystem(system.speed, onto(system.mass), onto(system.damping),
                             onto(system.stiffness), system.forcing @ V, labels,
                             system.blades if permutation is not None else 1, permutation,
                             rotor_of, blade_of)
    return reduced, V


def tracked_poles(system: PeriodicSystem, count: int) -> np.ndarray:
    """The ``count`` averaged-system poles with ``Im s > 0`` of smallest |s| (1/s, rad/s)."""
    values = modal.poles(*system.averaged()).values
    upper = values[values.imag > 1e-9 * max(np.max(np.abs(values)), 1.0)]
    return upper[np.argsort(np.abs(upper))][:count]


def estimate_error(reduced: PeriodicSystem, finer: PeriodicSystem, track: int) -> float:
    """max over the tracked poles of ``reduced`` of the distance to the nearest pole of
    ``finer``, relative to ``max(|s|, Ω)``."""
    ours = tracked_poles(reduced, track)
    if ours.size == 0:
        return 0.0
    theirs = modal.poles(*finer.averaged()).values
    distance = np.min(np.abs(ours[:, None] - theirs[None, :]), axis=1)
    return float(np.max(distance / np.maximum(np.abs(ours), reduced.speed)))


def reduce_system(system: PeriodicSystem, reduction: Reduction) -> ReducedSystem:
    """Reduce ``system`` (module docstring), with the doubled-modes error estimate."""
    reduced, V = project(system, reduction)
    finer, _ = project(system, reduction.doubled())
    return ReducedSystem(reduced, V, estimate_error(reduced, finer, reduction.track))
