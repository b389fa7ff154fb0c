"""Eigenvalues of the quadratic Hill problem ``Q(λ) r = (λ² M̂ + λ Ĉ + K̂) r = 0``.

**Linearisation.** With ``z = [r; λ r]``, ``A z = λ B z`` where ``A = [[0, I], [−K̂, −Ĉ]]``
and ``B = diag(I, M̂)``: order 2N, N = n(2H + 1).

**Dense** (:func:`dense_spectrum`, small problems): every eigenvalue, from the standard
matrix ``[[0, I], [−M̂⁻¹K̂, −M̂⁻¹Ĉ]]`` (the generalised pencil (A, B) when M̂ is singular;
its infinite eigenvalues are dropped).

**Shift-invert** (:func:`disk`): the eigenvalues nearest a real shift σ are the largest
``θ = 1/(λ − σ)`` of ``(A − σB)⁻¹B``, which ARPACK finds from products with that operator.
Solving ``(A − σB)[u; v] = B[x; y]`` gives, by eliminating ``v = x + σu``::

    u = −Q(σ)⁻¹ (M̂ y + (Ĉ + σ M̂) x),     v = x + σ u,

so one sparse LU of the N × N matrix ``Q(σ)`` serves every product, M̂ is never inverted and
a singular M̂ only adds eigenvalues at infinity, which shift-invert never sees. ARPACK
returns the k eigenvalues nearest σ: all eigenvalues closer than the farthest of them (the
*enumerated radius*) are then known. ``k`` grows until that radius reaches the one asked
for, in proportion to the radius missing (the copies spread along Im λ). The outermost ring is dropped, so that a conjugate pair cut by k (both members
are equally far from a real σ) never leaves one member alone.

**Which region** (:func:`window_spectrum`). Every Floquet exponent γ has a copy ``γ + ikΩ``
in each vertical segment of length Ω of the plane (within the harmonics kept), so the
eigenvalues in the strip ``|Im λ| ≤ Ω/2`` carry every exponent once. A disk of radius r
centred on the real axis at σ holds a whole segment ``|Im λ| ≤ Ω/2`` for every
``|Re λ − σ| ≤ √(r² − Ω²/4)``: it enumerates every exponent with such a growth rate, with
``≈ 2√(r² − (Re λ − σ)²)/Ω`` copies each. One central disk (radius ``CENTRAL_RADIUS · Ω``
at σ = 0; lightly damped exponents, the bulk, get ≈ 1.2 copies each) and, when growth rates
up to ``±reach`` are asked for, one disk on each side covering the rest of
``[−reach, reach]`` (strongly damped or growing exponents: few, each with a few copies) give
every exponent with ``|Re γ| ≤ reach`` with three factorisations. A single disk covering
``|Re λ| ≤ reach`` would hold ``2·reach/Ω`` copies of every exponent of the bulk instead
(≈ 500 eigenvalues instead of ≈ 100 on the 390-DOF ground-resonance model at H = 8). A side
disk is usually (nearly) empty: its nearest eigenvalues are the bulk's, far and alike in
``|θ|``, which Arnoldi separates slowly; few are asked for (``PROBE_COUNT``) with a generous
subspace (``ARNOLDI_VECTORS``): 2–5 s per side disk there, against > 500 s with k = 16 and
ARPACK's default subspace. When a solution at a finer H follows one at a coarser H, the side
disks are replaced by small disks at the growth rates the coarser one found beyond the
central disk (none: no side disk) — the side search is made once, at the first H.
Starting vectors are fixed (seeded), so that results are reproducible.
Units: 1/s, rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
from scipy.sparse.linalg import ArpackNoConvergence, LinearOperator, eigs, splu

from whirlmb.stability.hill_matrices import HillMatrices

CENTRAL_RADIUS = 0.6  # central disk radius / Ω: growth rates |Re| ≤ 0.33 Ω in one factorisation
PROBE_COUNT = 6  # eigenvalues first asked for by a probe beyond the central disk
ARNOLDI_VECTORS = 60  # at least this many Arnoldi vectors (ncv): a probe's few, clustered θ
GROWTH_MARGIN = 1.2  # a count found short grows by this × radius wanted / radius reached
ARPACK_TOLERANCE = 1e-10  # relative accuracy of θ = 1/(λ − σ), hence of λ − σ
RING = 1e-9  # eigenvalues this close (relative) to the enumerated radius are dropped


@dataclass(frozen=True)
class Spectrum:
    """Eigenvalues of ``Q(λ)`` and their real-basis vectors.

    Attributes
    ----------
    values : ndarray (m,) complex
        Eigenvalues λ (1/s, rad/s).
    vectors : ndarray (N, m) complex
        Real-basis vectors r (the displacement part of z).
    solver : str
        ``"dense"`` (every eigenvalue) or ``"shift-invert"``.
    disks : tuple of (float, float, int)
        Per shift-invert disk: centre σ (1/s), enumerated radius, eigenvalues asked for.
    """

    values: np.ndarray
    vectors: np.ndarray
    solver: str
    disks: tuple[tuple[float, float, int], ...] = ()


def dense_spectrum(matrices: HillMatrices) -> Spectrum:
    """Every finite eigenvalue of ``Q(λ)`` by a dense eigen-analysis (module docstring)."""
    size = matrices.size
    mass, damping, stiffness = (
        x.toarray() for x in (matrices.mass, matrices.damping, matrices.stiffness)
    )
    top = np.hstack([np.zeros((size, size)), np.eye(size)])
    try:
        lower = -la.solve(mass, np.hstack([stiffness, damping]))
        values, vectors = la.eig(np.vstack([top, lower]))
    except la.LinAlgError:  # singular M̂: the pencil, without its infinite eigenvalues
        pencil_b = la.block_diag(np.eye(size), mass)
        values, vectors = la.eig(np.vstack([top, -np.hstack([stiffness, damping])]), pencil_b)
        finite = np.isfinite(values)
        values, vectors = values[finite], vectors[:, finite]
    return Spectrum(values, vectors[:size], "dense")


def _factor(matrices: HillMatrices, sigma: float):
    """(LU of Q(σ), σ): σ nudged by 1e-6 Ω when Q(σ) is exactly singular (an eigenvalue)."""
    for attempt in range(3):
        try:
            return splu(matrices.quadratic(sigma), permc_spec="COLAMD"), sigma
        except RuntimeError:  # "Factor is exactly singular"
            sigma = sigma + 1e-6 * matrices.speed * (attempt + 1)
    raise RuntimeError(f"Q(σ) is singular at σ ≈ {sigma:g} 1/s and its neighbours")


def _operator(matrices: HillMatrices, lu, sigma: float) -> LinearOperator:
    """``(A − σB)⁻¹B`` applied through the LU of ``Q(σ)`` (module docstring)."""
    size = matrices.size
    mass = matrices.mass.tocsr()
    shifted = (matrices.damping + sigma * matrices.mass).tocsr()

    def apply(z):
        z = np.ravel(z)
        x, y = z[:size], z[size:]
        u = -lu.solve(mass @ y + shifted @ x)
        return np.concatenate([u, x + sigma * u])

    return LinearOperator((2 * size, 2 * size), matvec=apply, dtype=float)


def disk(
    matrices: HillMatrices, sigma: float, radius: float, count: int
) -> tuple[np.ndarray, np.ndarray, float, float, int]:
    """Every eigenvalue within ``radius`` of the real shift ``sigma`` (module docstring).

    Returns ``(values, vectors, centre, enumerated radius, k)``: the centre actually used
    (σ, unless Q(σ) was singular), the radius within which every eigenvalue is among
    ``values`` (≥ ``radius`` unless the whole spectrum was exhausted) and the last count asked
    of ARPACK, which starts at ``count`` and grows as needed.
    """
    lu, sigma = _factor(matrices, sigma)
    operator = _operator(matrices, lu, sigma)
    largest = 2 * matrices.size - 2  # ARPACK's limit for a real nonsymmetric operator
    start = np.random.default_rng(0).standard_normal(2 * matrices.size)  # reproducible runs
    count = max(1, min(int(count), largest))
    while True:
        try:
            vectors_count = min(max(2 * count + 1, ARNOLDI_VECTORS), 2 * matrices.size)
            theta, vectors = eigs(
                operator, k=count, ncv=vectors_count, which="LM", tol=ARPACK_TOLERANCE, v0=start
            )
        except ArpackNoConvergence:
            if count >= largest:
                raise
            count = min(2 * count, largest)
            continue
        values = sigma + 1.0 / theta
        distance = np.abs(values - sigma)
        enumerated = float(distance.max()) * (1 - RING)
        if enumerated >= radius or count >= largest:
            keep = distance < enumerated
            return values[keep], vectors[: matrices.size, keep], sigma, enumerated, count
        # the count grows about linearly with the radius (copies spread along Im λ)
        wanted = int(np.ceil(GROWTH_MARGIN * count * radius / max(enumerated, 1e-300)))
        count = min(max(wanted, count + PROBE_COUNT), largest)


def _half_width(radius: float, speed: float) -> float:
    """Half the range of growth rates a disk of ``radius`` enumerates: ``√(r² − Ω²/4)``."""
    return float(np.sqrt(max(radius**2 - (speed / 2) ** 2, 0.0)))


def window_spectrum(
    matrices: HillMatrices, reach: float, count: int, sides: np.ndarray | None = None
) -> Spectrum:
    """Eigenvalues carrying every exponent with ``|Re γ| ≤ reach`` (1/s): the central disk
    (``count`` eigenvalues asked for first), then probes along the real axis beyond it
    (module docstring). ``sides``: growth rates of the exponents a previous solution found
    beyond the central disk; given, the probes go there instead of sweeping."""
    speed = matrices.speed
    values, vectors, centre, enumerated, asked = disk(matrices, 0.0, CENTRAL_RADIUS * speed, count)
    parts, disks = [(values, vectors)], [(centre, enumerated, asked)]
    covered = [(centre, enumerated)]

    def probe(at: float, radius: float) -> None:
        found, found_vectors, used, radius_found, k = disk(matrices, at, radius, PROBE_COUNT)
        new = np.ones(found.size, dtype=bool)
        for other, other_radius in covered:  # each eigenvalue once
            new &= np.abs(found - other) >= other_radius
        parts.append((found[new], found_vectors[:, new]))
        disks.append((used, radius_found, k))
        covered.append((used, radius_found))

    half = _half_width(enumerated, speed)
    if sides is None:  # one disk on each side covering the rest of [−reach, reach]
        for low, high in ((centre + half, reach), (-reach, centre - half)):
            if high > low:
                probe((low + high) / 2, float(np.hypot((high - low) / 2, speed / 2)))
    else:
        for rate in np.unique(np.round(np.asarray(sides) / (speed / 2)) * (speed / 2)):
            if half < abs(rate) <= reach:
                probe(float(rate), CENTRAL_RADIUS * speed)
    return Spectrum(
        np.concatenate([p[0] for p in parts]),
        np.hstack([p[1] for p in parts]),
        "shift-invert",
        tuple(disks),
    )
