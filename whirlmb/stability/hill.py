"""Hill's method: harmonic balance of ``M(t) q'' + C(t) q' + K(t) q = 0`` on its exact harmonics.

**Equations.** The coefficients of a :class:`~fem.periodic.PeriodicSystem` are exact Fourier
series of degree 2, ``X(t) = Σ_{k=−2}^{2} X_k e^{ikΩt}`` for X = M, C, K, with
``X_{±1} = (X_1c ∓ i X_1s)/2`` and ``X_{±2} = (X_2c ∓ i X_2s)/2``. A Floquet solution is
``q = e^{λt} p(t)`` with a T-periodic ``p``; truncated to harmonics −H … H,
``q = e^{λt} Σ_l c_l e^{ilΩt}``, so ``q' = e^{λt} Σ_l (λ + ilΩ) c_l e^{ilΩt}`` and
``q'' = e^{λt} Σ_l (λ + ilΩ)² c_l e^{ilΩt}``. In ``M(t) q''`` the product
``M_k e^{ikΩt} · c_l e^{ilΩt}`` lands on harmonic ``m = k + l``; equating the harmonics
m = −H … H (dropping those beyond: the truncation) gives the quadratic eigenproblem::

    Σ_l [ (λ + ilΩ)² M_{m−l} + (λ + ilΩ) C_{m−l} + K_{m−l} ] c_l = 0,    m = −H … H,

i.e. ``(λ² M̂ + λ Ĉ + K̂) c = 0``, block-banded (only ``|m − l| ≤ 2``), of order n(2H + 1), with
exact coefficients — no FFT, no M⁻¹ (assembly: :mod:`whirlmb.stability.hill_matrices`,
solution: :mod:`whirlmb.stability.hill_spectrum`). It is the first-order Hill matrix of
``A(t) = [[0, I], [−M⁻¹K, −M⁻¹C]]`` (:mod:`whirlmb.stability.hill_first_order`, thesis
eq. 1.31; Lazarus & Thomas, C. R. Mécanique 338, 2010) without the Fourier series of M⁻¹,
an infinite one; both give the same exponents as H grows (tests: ``test_second_order_equals_first_order``).

**Copies and placement.** Each Floquet exponent appears as ``γ + ikΩ`` for every shift k the
truncation allows; copies whose harmonics reach the truncation edge are inaccurate. Per
copy, ``E_l = Σ_q |c_{l,q}|²`` (displacement energy of harmonic l, normalised to sum 1) is
computed. Copies of one exponent (eigenvalues differing by ``ikΩ``, k ≠ 0, to 1e-6 relative)
form a family; the kept copy is the one whose energy centroid ``Σ l E_l`` is nearest 0
(farthest from both edges) — m of them for an exponent of multiplicity m (m equal
eigenvalues at one shift) — and ``Im`` is then *placed* on its principal harmonic:
``γ = λ + ipΩ`` with ``p = argmax_l E_l``, the rule of :mod:`whirlmb.stability.floquet`, so
Hill's and Floquet's exponents compare without wrapping. The result reports the participation per
harmonic (relative to the placed exponent), the share of the principal harmonic
(``central_share``) and of the edges ``±H`` (``edge_share``).

**Which eigenvalues.** Small problems (linearised order 2N ≤ ``DENSE_LIMIT``) are solved
densely: every eigenvalue, so one copy of all 2n exponents (the centred one). Larger ones
use shift-invert Arnoldi on the strip ``|Im λ| ≤ Ω/2``, where each exponent has one copy,
covered by a central disk and one disk on each side
(:func:`whirlmb.stability.hill_spectrum.window_spectrum`): every exponent with
``|Re γ| ≤ B`` is found, with ~1.2 copies per lightly damped one instead of the ``2B/Ω``
copies that a search over the whole band ``|Im λ| ≤ B`` would return (measured on the FE
model below: 79–91 eigenvalues for 39 in-band exponents). The copies in the strip have their
energy near harmonic ``p ≈ Im γ/Ω``, so the truncation must reach beyond the band:
H ≥ B/Ω plus the exponent's own harmonic spread; the edge share measures that. (A dense
solution keeps the centred copies and needs only the spread; the automatic H is the same
for both solvers, so that they give the same exponents.)

**Band, convergence.** The exponents that decide stability are those with ``|γ| ≤ B`` (the
placed exponent is its own frequency estimate), ``B = 2 · max(N, 2) · Ω`` by default (N the
blades of the T/N symmetry, 1 without), or the ``band`` given. Others are *parasitic*:
reported (``parasitic``) but never taken for the answer (``max_growth`` is the in-band one).
With ``harmonics=None``, H starts at ``⌈B/Ω⌉ + HARMONIC_MARGIN`` and grows by
``HARMONIC_STEP`` (2: both parities, for systems whose harmonics are all even) until, for
the in-band exponents, (i) the edge share is ≤ ``EDGE_TOLERANCE`` and (ii) between the last
two H, every growth rate changes by ≤ ``max(g, DAMPED_SHARE · |Re γ|)`` and the largest by
≤ ``g``, ``g = GROWTH_TOLERANCE · max(Ω, 1 rad/s)`` — the rule shared with Floquet — or
until ``max_harmonics``; ``growth_error``, the change of the largest in-band growth rate,
is then the error of the coarser solution: a conservative estimate for the reported, finer
one. A given H is checked against H + 2 the same way; the change then estimates the error
of the reported solution itself (convergence in H is geometric).

Units: s, rad/s, 1/s.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from scipy.linalg import eigh
from scipy.optimize import linear_sum_assignment

from fem.modal import ExponentSummary
from fem.periodic import PeriodicSystem
from whirlmb.stability.hill_matrices import HillMatrices, hill_matrices
from whirlmb.stability.hill_spectrum import CENTRAL_RADIUS, dense_spectrum, window_spectrum

DEFAULT_HARMONICS = 12  # H of hill_first_order when none is given
HARMONIC_MARGIN = 2  # automatic H starts at ⌈B/Ω⌉ + this
HARMONIC_STEP = 2  # H refinement step
MAX_HARMONICS = 24  # automatic H stops here (or at the start + 4 steps, if larger)
EDGE_TOLERANCE = 1e-6  # in-band edge share accepted (measured: error/Ω ≤ 1e-4 × it)
DENSE_LIMIT = 600  # linearised order 2n(2H+1) up to which every eigenvalue is computed
RESIDUAL_TOLERANCE = 1e-8  # relative backward error of an eigenpair accepted silently
INITIAL_COUNT = 64  # central-disk count without an estimate
DUPLICATE_TOLERANCE = 1e-6  # copies: λ − λ' = ikΩ to this × max(max |Re λ|, Ω)

# the rule shared with Floquet (to be unified with whirlmb.stability.convergence)
BAND_HARMONICS = 2  # B = BAND_HARMONICS · max(N, 2) · Ω
GROWTH_TOLERANCE = 1e-5  # × max(Ω, 1 rad/s), 1/s
DAMPED_SHARE = 0.1  # in-band growth error allowed: max(g, this × |Re γ|)


def band_limit(system: PeriodicSystem, band: float | None = None) -> float:
    """B (rad/s): ``band`` when given, else ``2 · max(N, 2) · Ω`` with N the blades of the
    T/N symmetry (1 when ``system.permutation`` is None)."""
    if band is not None:
        return float(band)
    blades = system.blades if system.permutation is not None else 1
    return float(BAND_HARMONICS * max(blades, 2) * system.speed)


def growth_tolerance(speed: float) -> float:
    """The absolute growth-rate tolerance ``g`` (1/s) at rotor speed ``speed`` (rad/s)."""
    return GROWTH_TOLERANCE * max(float(speed), 1.0)


@dataclass(frozen=True)
class HillResult(ExponentSummary):
    """Floquet exponents from the truncated Hill problem, one per family of copies found.

    Attributes
    ----------
    exponents : ndarray (m,) complex
        γ (1/s): ``Re`` growth rates, ``Im`` placed on the principal harmonic (comparable
        with :attr:`FloquetResult.exponents`). m = 2n when solved densely; with shift-invert,
        the exponents with ``|Re γ| ≤ band`` found in the strip ``|Im λ| ≤ Ω/2``.
    harmonics : int
        H: harmonics −H … H retained.
    speed : float
        Ω (rad/s).
    central_share : ndarray (m,)
        Share of the principal harmonic in each exponent's displacement energy.
    edge_share : ndarray (m,)
        Share of harmonics ±H (the truncation edge): small when H is enough.
    coefficient_tail : float
        Neglected Fourier content of the coefficients relative to the constant part: 0 for
        the exact second-order formulation; see
        :func:`~whirlmb.stability.hill_first_order.hill_first_order` for the FFT one.
    eigenvalues : ndarray complex
        The eigenvalues computed (all of them when solved densely), unplaced.
    samples : int
        FFT samples of A(t) per period (first-order formulation); 0 here (exact harmonics).
    participation : ndarray (m, 4H + 1)
        Share of harmonic k, ``k = −2H … 2H`` (:attr:`participation_harmonics`) relative to the
        placed exponent, in each exponent's displacement energy; rows sum to 1.
    principal : ndarray (m,) int
        p: the harmonic of the computed copy that became harmonic 0 (``γ = λ + ipΩ``).
    band : float
        B (rad/s): exponents with ``|γ| ≤ B`` decide stability.
    in_band : ndarray (m,) bool
        ``|γ| ≤ B``.
    converged : bool
        The in-band exponents pass the rule of the module docstring.
    warnings : tuple of str
        Why not, and notes.
    growth_error : float or None
        Change of the largest in-band growth rate between the last two H (1/s); None
        without a refinement.
    growth_errors : ndarray (m,) or None
        The same per exponent (``inf`` for an exponent without a partner).
    frequency_errors : ndarray (m,) or None
        The change of ``Im γ`` per exponent (rad/s), likewise.
    history : tuple of (int, float)
        (H, largest in-band growth rate) of every solution computed, in order.
    solver : str
        ``"dense"`` or ``"shift-invert"``.
    residual : float
        Largest relative backward error ``‖Q(λ) r‖ / ((|λ|²‖M̂‖ + |λ|‖Ĉ‖ + ‖K̂‖)‖r‖)`` of the
        kept eigenpairs.
    """

    exponents: np.ndarray
    harmonics: int
    speed: float
    central_share: np.ndarray
    edge_share: np.ndarray
    coefficient_tail: float
    eigenvalues: np.ndarray
    samples: int
    participation: np.ndarray | None = None
    principal: np.ndarray | None = None
    band: float = np.inf
    in_band: np.ndarray | None = None
    converged: bool = True
    warnings: tuple[str, ...] = field(default_factory=tuple)
    growth_error: float | None = None
    growth_errors: np.ndarray | None = None
    frequency_errors: np.ndarray | None = None
    history: tuple[tuple[int, float], ...] = ()
    solver: str = "dense"
    residual: float = 0.0

    @property
    def exponents_modulo(self) -> np.ndarray:
        """The exponents with ``Im`` wrapped into ``(−Ω/2, Ω/2]``."""
        return wrap(self.exponents, self.speed)

    @property
    def multipliers(self) -> np.ndarray:
        """``e^{λT}`` (Floquet multipliers implied by the exponents)."""
        return np.exp(self.exponents * 2 * np.pi / self.speed)

    @property
    def participation_harmonics(self) -> np.ndarray:
        """Harmonic numbers ``−2H … 2H`` of the columns of :attr:`participation`."""
        return np.arange(-2 * self.harmonics, 2 * self.harmonics + 1)

    @property
    def _band_mask(self) -> np.ndarray:
        if self.in_band is None:
            return np.ones(self.exponents.shape, dtype=bool)
        return self.in_band

    @property
    def max_growth(self) -> float:
        """Largest in-band ``Re γ`` (1/s); ``-inf`` without in-band exponents."""
        inside = self.exponents.real[self._band_mask]
        return float(np.max(inside)) if inside.size else float("-inf")

    @property
    def parasitic(self) -> np.ndarray:
        """The exponents outside the band (never taken for the answer)."""
        return self.exponents[~self._band_mask]


def wrap(exponents: np.ndarray, speed: float) -> np.ndarray:
    """``Im γ`` wrapped into ``(−Ω/2, Ω/2]`` (the ambiguity of Floquet exponents)."""
    imag = -(np.mod(-exponents.imag + speed / 2, speed) - speed / 2)
    return exponents.real + 1j * imag


# --------------------------------------------------------------------------- copies


def harmonic_energy(coefficients: np.ndarray) -> np.ndarray:
    """``E_l`` per copy from harmonic coefficients (2H + 1, n, modes): shape (2H + 1, modes),
    columns summing to 1."""
    energy = np.sum(np.abs(coefficients) ** 2, axis=1)
    total = energy.sum(axis=0)
    return energy / np.where(total > 0, total, 1.0)


def select_copies(values: np.ndarray, energy: np.ndarray, speed: float, limit: int) -> np.ndarray:
    """Indices of one copy per exponent (module docstring), at most ``limit``, most central
    first. Copies form families (eigenvalues equal up to ``ikΩ``); a family found with m
    equal eigenvalues at one shift (a multiple exponent) keeps m copies, taken in increasing
    distance of their energy centroid from harmonic 0 — so a multiplicity that the Arnoldi
    process found only partly at the most central shift is made up from another shift."""
    harmonics = (energy.shape[0] - 1) // 2
    centroid = np.arange(-harmonics, harmonics + 1) @ energy
    order = np.argsort(np.abs(centroid), kind="stable")
    tolerance = DUPLICATE_TOLERANCE * max(np.max(np.abs(values.real), initial=0.0), speed)
    leaders: list[int] = []  # one eigenvalue per family
    members: list[list[tuple[int, int]]] = []  # per family: (shift, index), most central first
    for index in order:
        difference = values[index] - values[leaders]
        shift = np.round(difference.imag / speed)
        same = (np.abs(difference.real) < tolerance) & (
            np.abs(difference.imag - shift * speed) < tolerance
        )
        hits = np.flatnonzero(same)
        if hits.size:
            members[hits[0]].append((int(shift[hits[0]]), int(index)))
        else:
            leaders.append(int(index))
            members.append([(0, int(index))])
    chosen = []
    for family in members:
        shifts = [shift for shift, _ in family]
        multiplicity = max(shifts.count(shift) for shift in set(shifts))
        chosen += [index for _, index in family[:multiplicity]]
    rank = np.empty(values.size, dtype=int)
    rank[order] = np.arange(values.size)
    return np.array(sorted(chosen, key=lambda index: rank[index])[:limit], dtype=int)


def placed_copies(values: np.ndarray, energy: np.ndarray, speed: float) -> dict:
    """Placement of selected copies (module docstring): exponents, principal harmonic,
    central and edge shares, participation relative to the placed exponent."""
    count, modes = energy.shape
    harmonics = (count - 1) // 2
    peak = np.argmax(energy, axis=0)
    principal = peak - harmonics
    participation = np.zeros((modes, 2 * count - 1))
    for mode in range(modes):  # column j of participation is harmonic j − 2H
        start = 2 * harmonics - peak[mode]
        participation[mode, start : start + count] = energy[:, mode]
    edge = energy[0] + energy[-1] if harmonics > 0 else np.zeros(modes)
    return dict(
        exponents=values + 1j * principal * speed,
        principal=principal,
        central_share=energy[peak, np.arange(modes)],
        edge_share=edge,
        participation=participation,
    )


# --------------------------------------------------------------------------- one H


def _central_count(system: PeriodicSystem, harmonics: int) -> int | None:
    """ARPACK's first count for the central disk: the copies expected there, ≈ 2 × (undamped
    frequencies of the averaged system below (H + ½)Ω) × 2·CENTRAL_RADIUS, plus a margin;
    None above 2000 coordinates (no dense eigen-analysis of the averaged system)."""
    dofs = system.mass[0].shape[0]
    if dofs > 2000:
        return None
    mass, stiffness = (
        x.toarray() if hasattr(x, "toarray") else np.asarray(x)
        for x in (system.mass[0], system.stiffness[0])
    )
    try:
        squares = eigh((stiffness + stiffness.T) / 2, (mass + mass.T) / 2, eigvals_only=True)
    except np.linalg.LinAlgError:
        return None
    limit = ((harmonics + 0.5) * system.speed) ** 2
    low = int(np.count_nonzero(squares <= limit))
    return int(np.ceil(1.15 * 2 * low * 2 * CENTRAL_RADIUS)) + 8


def _next_count(count: int | None, harmonics: int) -> int | None:
    """The central disk's count at H from the eigenvalues it held at H − HARMONIC_STEP,
    scaled by the ratio of harmonics (a fallback for :func:`_central_count`)."""
    if count is None:
        return None
    return int(np.ceil(count * (2 * harmonics + 1) / (2 * (harmonics - HARMONIC_STEP) + 1))) + 8


def _solve(
    system: PeriodicSystem,
    harmonics: int,
    band: float,
    solver: str | None,
    count: int | None,
    previous: HillResult | None = None,
) -> tuple[HillResult, int | None]:
    """The exponents at one H (no convergence verdict) and the number of eigenvalues in the
    central disk (:func:`_next_count` scales it for the next H); with a
    ``previous`` solution the shift-invert search probes where its exponents lay beyond
    the central disk instead of sweeping (:func:`~whirlmb.stability.hill_spectrum.window_spectrum`)."""
    matrices = hill_matrices(system, harmonics)
    dense = solver == "dense" or (solver is None and 2 * matrices.size <= DENSE_LIMIT)
    if dense:
        spectrum = dense_spectrum(matrices)
    else:
        count = _central_count(system, harmonics) or count or INITIAL_COUNT
        sides = None
        if previous is not None:
            sides = previous.exponents.real[previous.in_band]
        spectrum = window_spectrum(matrices, band, count, sides)
        count = int(np.count_nonzero(np.abs(spectrum.values) < CENTRAL_RADIUS * system.speed))
    return _result(matrices, spectrum.values, spectrum.vectors, spectrum.solver, band), count


def _result(
    matrices: HillMatrices, values: np.ndarray, vectors: np.ndarray, solver: str, band: float
) -> HillResult:
    energy = harmonic_energy(matrices.harmonic_coefficients(vectors))
    chosen = select_copies(values, energy, matrices.speed, 2 * matrices.dofs)
    placed = placed_copies(values[chosen], energy[:, chosen], matrices.speed)
    residual = matrices.residuals(values[chosen], vectors[:, chosen])
    in_band = np.abs(placed["exponents"]) <= band
    growth = placed["exponents"].real[in_band]
    return HillResult(
        harmonics=int(matrices.harmonics),
        speed=matrices.speed,
        coefficient_tail=0.0,
        eigenvalues=values,
        samples=0,
        band=band,
        in_band=in_band,
        history=((int(matrices.harmonics), float(growth.max()) if growth.size else -np.inf),),
        solver=solver,
        residual=float(residual.max(initial=0.0)),
        **placed,
    )


# --------------------------------------------------------------------------- convergence


def exponent_changes(fine: HillResult, coarse: HillResult) -> np.ndarray:
    """Per exponent of ``fine``, complex: ``|Δ Re γ| + i |Δ Im γ|`` to its partner in
    ``coarse`` (optimal assignment on ``|γ − γ'|``; ``inf`` without a partner) — the errors
    of :func:`whirlmb.stability.convergence.judge` (Re: growth, Im: frequency)."""
    cost = np.abs(fine.exponents[:, None] - coarse.exponents[None, :])
    changes = np.full(fine.exponents.size, np.inf + 1j * np.inf)
    if cost.size:
        rows, cols = linear_sum_assignment(cost)
        difference = fine.exponents[rows] - coarse.exponents[cols]
        changes[rows] = np.abs(difference.real) + 1j * np.abs(difference.imag)
    return changes


def verdict(result: HillResult, changes: np.ndarray | None) -> tuple[bool, list[str], float | None]:
    """``(converged, reasons, growth_error)`` of ``result`` by the rule of the module docstring;
    ``changes`` from :func:`exponent_changes` (None: no refinement, edge share only)."""
    inside = np.flatnonzero(result.in_band)
    if not inside.size:
        return False, [f"no exponent within the band |γ| ≤ {result.band:.4g} rad/s"], None
    reasons = []
    edge = float(result.edge_share[inside].max())
    if not edge <= EDGE_TOLERANCE:
        reasons.append(
            f"edge share {edge:.1e} of an in-band exponent exceeds {EDGE_TOLERANCE:g} "
            f"at H = {result.harmonics}"
        )
    if result.residual > RESIDUAL_TOLERANCE:
        reasons.append(f"eigenpair backward error {result.residual:.1e} (ARPACK inaccurate)")
    if changes is None:
        return not reasons, reasons, None
    changes = np.asarray(changes).real  # the growth errors: the rule judges those alone
    tolerance = growth_tolerance(result.speed)
    critical = inside[np.argmax(result.exponents.real[inside])]
    growth_error = float(changes[critical])
    if not growth_error <= tolerance:
        reasons.append(
            f"largest growth rate changed by {growth_error:.1e} 1/s between harmonics "
            f"(tolerance {tolerance:.1e})"
        )
    allowed = np.maximum(tolerance, DAMPED_SHARE * np.abs(result.exponents.real))
    loose = inside[~(changes[inside] <= allowed[inside])]
    if loose.size:
        reasons.append(
            f"{loose.size} in-band growth rates changed by more than allowed "
            f"(worst {np.max(changes[loose]):.1e} 1/s)"
        )
    return not reasons, reasons, growth_error


def _judged(result: HillResult, coarse: HillResult | None, notes: list[str], history) -> HillResult:
    """``result`` with ``converged``, ``warnings``, errors and ``history`` filled in."""
    changes = None if coarse is None else exponent_changes(result, coarse)
    converged, reasons, growth_error = verdict(result, changes)
    return replace(
        result,
        converged=bool(converged),
        warnings=tuple(reasons + notes),
        growth_error=growth_error,
        growth_errors=None if changes is None else changes.real,
        frequency_errors=None if changes is None else changes.imag,
        history=tuple(history),
    )


# --------------------------------------------------------------------------- driver


def hill(
    system: PeriodicSystem,
    harmonics: int | None = None,
    *,
    band: float | None = None,
    max_harmonics: int | None = None,
    solver: str | None = None,
    check: bool = True,
    samples: int | None = None,
) -> HillResult:
    """Floquet exponents of ``system`` by Hill's method (see the module docstring).

    Parameters
    ----------
    system : PeriodicSystem
        ``speed > 0``; dense or sparse coefficients.
    harmonics : int, optional
        H ≥ 0; None chooses it (module docstring). The problem has order n(2H + 1).
    band : float, optional
        B (rad/s); default ``2 · max(N, 2) · Ω``.
    max_harmonics : int, optional
        Budget of the automatic H; default ``max(MAX_HARMONICS, start + 4 · HARMONIC_STEP)``.
    solver : {"dense", "shift-invert"}, optional
        Default: dense when ``2n(2H + 1) ≤ DENSE_LIMIT``.
    check : bool
        With a given H: compare with H + 2 for ``growth_error`` (then an estimate of the
        error of the result itself) and ``converged``; without, ``converged`` judges the
        edge share alone.
    samples : None
        Accepted for the former signature only: FFT samples belong to the first-order
        formulation, :func:`~whirlmb.stability.hill_first_order.hill_first_order`.
    """
    if samples is not None:
        raise ValueError(
            f"samples = {samples!r}: the exact harmonics need no FFT; the first-order "
            "formulation takes samples (whirlmb.stability.hill_first_order.hill_first_order)"
        )
    if not system.speed > 0:
        raise ValueError(f"speed = {system.speed!r} rad/s: Hill's method needs a periodic system")
    if harmonics is not None and harmonics < 0:
        raise ValueError(f"harmonics = {harmonics}: cannot be negative")
    if solver not in (None, "dense", "shift-invert"):
        raise ValueError(f"solver = {solver!r}: expected 'dense' or 'shift-invert'")
    limit = band_limit(system, band)
    if not limit > 0:
        raise ValueError(f"band = {band!r} rad/s: must be positive")
    least = int(np.ceil(limit / system.speed)) + 1  # the strip reaches the band's edge
    if harmonics is not None:
        return _given(system, int(harmonics), limit, solver, check, least)
    budget = max_harmonics
    start = least - 1 + HARMONIC_MARGIN
    if budget is None:
        budget = max(MAX_HARMONICS, start + 4 * HARMONIC_STEP)
    start = min(start, budget)
    coarse, count = _solve(system, start, limit, solver, None)
    history, result, current = list(coarse.history), None, start
    while current + HARMONIC_STEP <= budget:
        current += HARMONIC_STEP
        fine, count = _solve(system, current, limit, solver, _next_count(count, current), coarse)
        history += fine.history
        result = _judged(fine, coarse, [], history)
        if result.converged:
            return result
        coarse = fine
    note = f"harmonics budget H = {budget} reached"
    if result is None:
        return _judged(coarse, None, [note], history)
    return replace(result, warnings=result.warnings + (note,))


def _given(
    system: PeriodicSystem, harmonics: int, band: float, solver, check: bool, least: int
) -> HillResult:
    """:func:`hill` at a given H, checked against H + HARMONIC_STEP."""
    result, count = _solve(system, harmonics, band, solver, None)
    notes = []
    if result.solver == "shift-invert" and harmonics < least:
        notes.append(
            f"H = {harmonics} < ⌈B/Ω⌉ + 1 = {least}: exponents beyond (H + ½)Ω have no copy "
            "in the strip searched"
        )
    if not check:
        return _judged(result, None, notes, result.history)
    finer = harmonics + HARMONIC_STEP
    reference, _ = _solve(system, finer, band, solver, _next_count(count, finer), result)
    return _judged(result, reference, notes, result.history + reference.history)
