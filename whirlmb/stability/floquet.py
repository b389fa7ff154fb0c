"""Floquet analysis of a time-periodic linear system ``x' = A(t) x``, ``A(t + T) = A(t)``.

The monodromy matrix ``Φ(T)`` is integrated from ``Φ' = A(t) Φ``, ``Φ(0) = I``, over one
period ``T = 2π/Ω`` by an integrator of the registry
:data:`whirlmb.stability.integrators.INTEGRATORS` (default ``"dop853"``; all 2n columns in
one recursion). Its eigenvalues are the Floquet multipliers ``ρ``, the characteristic
exponents are ``γ = ln ρ / T`` (1/s).

**T/N reduction.** With N identical, equally spaced blades (``system.blades = N > 1`` and
``system.permutation`` set), ``A(t + τ) = P A(t) Pᵀ``, ``τ = T/N``, where ``(P x)_i =
x[perm_i]`` on both halves of the state ``[q, q']``. Then ``Φ(t + τ) = P Φ(t) Pᵀ Φ(τ)``, so
``Φ(kτ) = Pᵏ Ψᵏ`` with ``Ψ = Pᵀ Φ(τ)`` and, since ``Pᴺ = I``, ``Φ(T) = Ψᴺ``: one N-th of
the period is integrated. The eigenvectors of Ψ are those of Φ(T), ``ρ = μᴺ`` for the
eigenvalues μ of Ψ and ``γ = ln μ / τ``. Samples over ``[0, T)`` are rebuilt as
``Φ(s + kτ) = Pᵏ Φ(s) Ψᵏ``. The symmetry is verified numerically at one time before use.

``Im γ`` is only defined modulo ``Ω``: ``e^{γt} p(t)`` with a T-periodic ``p`` is also
``e^{(γ + ikΩ)t} (p(t) e^{−ikΩt})``. Following the periodic Campbell diagram of Riva and of
Bottasso & Cacciola (thesis §1.5), the periodic part ``p(t) = Φ(t) v e^{−γt}`` of each
Floquet solution is sampled at equispaced times of the *same* integration, Fourier
analysed, and ``Im γ`` is shifted by ``kΩ`` so that the harmonic carrying the largest share
of ``Σ|p_q|²`` (displacement components) becomes harmonic 0. The share of every harmonic
(the participation) is kept in the result.

**Self-checks.** Liouville's formula ``det Φ(T) = exp ∫₀ᵀ tr A(t) dt``; and an estimate of
the exponent error: fixed-step integrators are rerun with half the steps and the
difference of the exponents (modes matched by nearest multiplier) is Richardson-scaled by
``1/(r^p − 1)`` (p the order, r the step ratio); adaptive ones are rerun with ``rtol`` and
``atol`` × 100 and the difference is taken as it is (a conservative bound: it is the
error of the looser run). ``converged`` and ``warnings`` of the result report both checks.

At ``Ω = 0`` the system is time-invariant (infinite period); :func:`floquet` then returns
the eigenvalues of ``A`` (``method="lti-fallback"``). Units: s, rad/s, 1/s, Hz.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as la
from numpy.polynomial.legendre import leggauss
from scipy.optimize import linear_sum_assignment

from fem.modal import ExponentSummary
from fem.periodic import PeriodicSystem
from whirlmb.stability.integrators import (
    DEFAULT_ATOL,
    DEFAULT_RTOL,
    DEFAULT_STEPS,
    MonodromyIntegrator,
    get_integrator,
    state_matrix,
)

DEFAULT_SAMPLES = 32  # samples of the periodic eigenvector over one period
LIOUVILLE_POINTS = 64  # Gauss–Legendre points for ∫₀ᵀ tr A dt (tr A: ratio of trig polys)
CHECK_TOLERANCE = 1e-5  # converged: estimated error / max(|γ|, Ω) below this, per mode
LOOSE_FACTOR = 100.0  # adaptive self-check: rerun with rtol, atol × this
SYMMETRY_TOLERANCE = 1e-9  # relative residual of A(t + T/N) = P A(t) Pᵀ accepted


@dataclass(frozen=True)
class MonodromyResult:
    """The state transition matrix over one period.

    Attributes
    ----------
    matrix : ndarray (2n, 2n)
        Φ(T), the monodromy matrix (``Ψᴺ`` with the T/N reduction).
    period : float
        T = 2π/Ω (s).
    nfev : int
        Coefficient evaluations of the integration (see
        :mod:`whirlmb.stability.integrators`; for ``solve_ivp`` schemes, right-hand sides).
    method : str
        Display name of the integrator (``"DOP853"``, ``"RK45"``, ``"newmark"`` …).
    sample_times : ndarray (m,)
        Equispaced times ``t_j = jT/m`` in ``[0, T)`` (s).
    samples : ndarray (m, 2n, 2n)
        Φ(t_j), from the same integration.
    integrator : str
        Registry name (``"dop853"`` …).
    nsteps : int
        Accepted steps.
    steps : int or None
        Fixed steps per period actually used (``N·⌈steps/N⌉`` with the reduction).
    rtol, atol : float or None
        Tolerances of adaptive schemes.
    reduction : int
        N when only ``[0, T/N]`` was integrated, else 1.
    reduced_matrix : ndarray (2n, 2n) or None
        ``Ψ = Pᵀ Φ(T/N)`` (``Φ(T) = Ψᴺ``), ``None`` without the reduction.
    """

    matrix: np.ndarray
    period: float
    nfev: int
    method: str
    sample_times: np.ndarray
    samples: np.ndarray
    integrator: str = "dop853"
    nsteps: int = 0
    steps: int | None = None
    rtol: float | None = None
    atol: float | None = None
    reduction: int = 1
    reduced_matrix: np.ndarray | None = None

    @property
    def base_period(self) -> float:
        """The integrated interval: T/N with the reduction, else T (s)."""
        return self.period / self.reduction

    @property
    def base_matrix(self) -> np.ndarray:
        """Ψ with the reduction, else Φ(T): the matrix whose eigenvalues are computed."""
        return self.matrix if self.reduced_matrix is None else self.reduced_matrix


@dataclass(frozen=True)
class FloquetResult(ExponentSummary):
    """Floquet multipliers, exponents and their harmonic content, one entry per state mode.

    Attributes
    ----------
    exponents : ndarray (2n,) complex
        γ (1/s), with ``Im γ`` shifted to the principal harmonic (see module docstring).
    multipliers : ndarray (2n,) complex or None
        ρ = eig Φ(T) (``μᴺ`` with the reduction; ``None`` for the LTI fallback).
    eigenvectors : ndarray (2n, 2n) complex
        Columns: eigenvectors of Φ(T) (of A for the LTI fallback), i.e. the Floquet
        solutions' initial states ``x(0) = p(0)``.
    period : float
        T (s); ``inf`` for the LTI fallback.
    speed : float
        Ω (rad/s).
    harmonics : ndarray (m,) int
        Harmonic numbers ``k`` (multiples of Ω) of the columns of ``participation``,
        relative to the shifted exponent: harmonic 0 has frequency ``Im γ``.
    participation : ndarray (2n, m)
        Share of harmonic ``k`` in ``Σ|p_q(t)|²`` of each mode's periodic part; rows sum to
        1. Harmonics beyond ±m/2 alias onto the sampled ones.
    liouville_error : float
        ``|log det Φ(T) − ∫₀ᵀ tr A dt| / T`` (1/s): the error of ``Σγ`` implied by Liouville's
        formula. For the LTI fallback ``|Σλ − tr A|``.
    method : str
        ``"floquet"`` or ``"lti-fallback"``.
    monodromy : MonodromyResult or None
        The integration behind the result (``None`` for the LTI fallback).
    step_error : float or None
        Estimated error of the exponents, max over modes (1/s; see module docstring);
        ``None`` when the check was not run.
    growth_error : float or None
        The same estimate for ``max Re γ`` alone (1/s).
    converged : bool
        Every mode's estimated error and the Liouville error are within ``tolerance``
        relative to ``max(|γ_k|, Ω)`` (summed over modes for Liouville); True for the LTI
        fallback. Without the step check only the Liouville error is judged.
    warnings : tuple of str
        Why ``converged`` is False, and notes (e.g. a T/N reduction that was refused).
    check_nfev : int
        Evaluations spent by the step-error rerun.
    """

    exponents: np.ndarray
    multipliers: np.ndarray | None
    eigenvectors: np.ndarray
    period: float
    speed: float
    harmonics: np.ndarray
    participation: np.ndarray
    liouville_error: float
    method: str
    monodromy: MonodromyResult | None = None
    step_error: float | None = None
    growth_error: float | None = None
    converged: bool = True
    warnings: tuple[str, ...] = field(default_factory=tuple)
    check_nfev: int = 0

    damping_at_zero = np.nan  # damping_ratio: NaN where γ = 0 (ExponentSummary)

    @property
    def nfev(self) -> int:
        """All coefficient evaluations: the integration plus the self-check rerun."""
        return (self.monodromy.nfev if self.monodromy is not None else 0) + self.check_nfev


# --------------------------------------------------------------------------- symmetry


def _require_periodic(system: PeriodicSystem) -> float:
    """The finite period T (s), or ValueError for a time-invariant (Ω ≤ 0) system."""
    if not system.speed > 0:
        raise ValueError(
            f"speed = {system.speed!r} rad/s: the system is time-invariant (infinite period); "
            "use the LTI analysis (floquet() falls back to it at speed 0)"
        )
    return system.period


def state_permutation(system: PeriodicSystem) -> np.ndarray | None:
    """The 2n × 2n matrix ``P``, ``(P x)_i = x[perm_i]`` on q and on q' (``None`` without
    a permutation)."""
    if system.permutation is None:
        return None
    perm = np.asarray(system.permutation, dtype=int)
    n = system.size
    if perm.shape != (n,) or sorted(perm.tolist()) != list(range(n)):
        raise ValueError(f"system.permutation is not a permutation of {n} coordinates")
    index = np.concatenate([perm, perm + n])
    P = np.zeros((2 * n, 2 * n))
    P[np.arange(2 * n), index] = 1.0
    return P


def symmetry_residual(system: PeriodicSystem, P: np.ndarray, t: float | None = None) -> float:
    """``‖A(t + T/N) − P A(t) Pᵀ‖ / ‖A(t)‖`` (max norm) at ``t`` (default 0.37 T/N)."""
    tau = system.period / system.blades
    t = 0.37 * tau if t is None else t
    A, shifted = state_matrix(system, t), state_matrix(system, t + tau)
    return float(np.max(np.abs(shifted - P @ A @ P.T)) / np.max(np.abs(A)))


def _reduction(system: PeriodicSystem, reduced: bool) -> tuple[int, np.ndarray | None, str]:
    """(N, P, note): N > 1 and P when the T/N reduction applies, else (1, None, why)."""
    if not reduced or system.permutation is None or system.blades <= 1:
        return 1, None, ""
    N, P = system.blades, state_permutation(system)
    if not np.array_equal(np.linalg.matrix_power(P, N), np.eye(P.shape[0])):
        return 1, None, f"T/N reduction skipped: the permutation has no period {N}"
    residual = symmetry_residual(system, P)
    if residual > SYMMETRY_TOLERANCE:
        return (
            1,
            None,
            (f"T/N reduction skipped: A(t + T/N) ≠ P A(t) Pᵀ (relative residual {residual:.1e})"),
        )
    return N, P, ""


# --------------------------------------------------------------------------- monodromy


def monodromy(
    system: PeriodicSystem,
    *,
    integrator: str | MonodromyIntegrator | None = None,
    steps: int | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    method: str | None = None,
    samples: int = DEFAULT_SAMPLES,
    reduced: bool = True,
) -> MonodromyResult:
    """Integrate ``Φ' = A(t) Φ``, ``Φ(0) = I`` over one period T = 2π/Ω.

    Parameters
    ----------
    system : PeriodicSystem
        Must have ``speed > 0``; at ``speed == 0`` (time-invariant, infinite period) a
        ValueError is raised — use the LTI analysis instead.
    integrator : str or MonodromyIntegrator
        A registry name (``"dop853"`` default, ``"rk45"``, ``"newmark"``,
        ``"newmark-premultiplied"`` (alias ``"newmark-v2"``), ``"generalized-alpha"``,
        ``"magnus"``), another ``scipy.integrate`` solver name, or an instance. ``method`` is an older alias (``method="DOP853"``).
    steps : int
        Fixed-step schemes: steps per period (default 200); with the reduction
        ``⌈steps/N⌉`` steps over T/N (the same step length).
    rtol, atol : float
        Adaptive schemes: tolerances on the entries of Φ (default 1e-10, 1e-12).
    samples : int
        Number m ≥ 1 of equispaced times ``jT/m`` in ``[0, T)`` at which Φ(t) is also
        returned (from the same integration).
    reduced : bool
        Use the T/N reduction when the system's symmetry allows (module docstring).
    """
    if samples < 1:
        raise ValueError(f"samples = {samples}: need at least 1")
    return _monodromy(system, integrator, steps, rtol, atol, method, samples, reduced)[0]


def _monodromy(system, integrator, steps, rtol, atol, method, samples, reduced):
    period = _require_periodic(system)
    if samples < 0:
        raise ValueError(f"samples = {samples}: cannot be negative")
    scheme = get_integrator(integrator if integrator is not None else (method or "dop853"))
    N, P, note = _reduction(system, reduced)
    tau = period / N
    sample_times = period * np.arange(samples) / samples
    sector = np.minimum(np.floor(sample_times / tau + 1e-12).astype(int), N - 1)
    offsets = np.maximum(sample_times - sector * tau, 0.0)
    unique, where = np.unique(np.round(offsets / tau, 12), return_inverse=True)
    if scheme.adaptive:
        options = dict(
            rtol=DEFAULT_RTOL if rtol is None else rtol, atol=DEFAULT_ATOL if atol is None else atol
        )
        per_period = None
    else:
        per_sector = max(1, -(-int(DEFAULT_STEPS if steps is None else steps) // N))
        options = dict(steps=per_sector)
        per_period = per_sector * N
    transition = scheme.monodromy(system, 0.0, tau, sample_times=unique * tau, **options)
    if N == 1:
        matrix, reduced_matrix = transition.matrix, None
        values = transition.samples[where] if samples else transition.samples[:0]
    else:
        reduced_matrix = P.T @ transition.matrix
        powers = [np.eye(P.shape[0])]
        for _ in range(N):
            powers.append(reduced_matrix @ powers[-1])
        matrix = powers[N]
        perm_powers = [np.linalg.matrix_power(P, k) for k in range(N)]
        values = np.array(
            [perm_powers[k] @ transition.samples[w] @ powers[k] for k, w in zip(sector, where)]
        ).reshape(samples, *matrix.shape)
    result = MonodromyResult(
        matrix=matrix,
        period=period,
        nfev=transition.nfev,
        method=scheme.label or scheme.name,
        sample_times=sample_times,
        samples=values,
        integrator=scheme.name,
        nsteps=transition.nsteps,
        steps=per_period,
        rtol=transition.rtol,
        atol=transition.atol,
        reduction=N,
        reduced_matrix=reduced_matrix,
    )
    return result, scheme, note


# --------------------------------------------------------------------------- checks


def trace_integral(system: PeriodicSystem, points: int = LIOUVILLE_POINTS) -> float:
    """∫₀ᵀ tr A(t) dt by ``points``-point Gauss–Legendre quadrature (dimensionless).

    ``tr A = −tr(M⁻¹C)`` is a ratio of trigonometric polynomials of degree ≤ 2 in Ωt, smooth
    and periodic; 64 points integrate it to rounding for any reasonable M(t).
    """
    period = system.period
    nodes, weights = leggauss(points)
    times = 0.5 * period * (nodes + 1.0)
    traces = np.array([np.trace(state_matrix(system, t)) for t in times])
    return float(0.5 * period * weights @ traces)


def log_det(result: MonodromyResult) -> complex:
    """``log det Φ(T)`` (``N log det Ψ`` with the reduction: det P = 1); a negative
    determinant counts as ``iπ``."""
    sign, logabsdet = np.linalg.slogdet(result.base_matrix)
    if sign == 0:
        return complex(-np.inf)
    return result.reduction * (logabsdet + np.log(complex(sign)))


def liouville_error(result: MonodromyResult, system: PeriodicSystem) -> float:
    """``|log det Φ(T) − ∫₀ᵀ tr A dt| / T`` (1/s)."""
    return float(abs(log_det(result) - trace_integral(system)) / result.period)


def _base_eigenvalues(result: MonodromyResult):
    """Eigenvalues and eigenvectors of Ψ (reduced) or Φ(T), and the interval they span."""
    values, vectors = np.linalg.eig(result.base_matrix)
    return values.astype(complex), vectors


def exponent_differences(fine: np.ndarray, coarse: np.ndarray, interval: float) -> np.ndarray:
    """``|ln(μ_f / μ_c)| / interval`` per mode, coarse values matched to fine ones by
    nearest multiplier (optimal assignment); the ratio avoids the branch of the log."""
    cost = np.abs(fine[:, None] - coarse[None, :])
    rows, cols = linear_sum_assignment(cost)
    out = np.empty(fine.size)
    with np.errstate(divide="ignore", invalid="ignore"):
        out[rows] = np.abs(np.log(fine[rows] / coarse[cols])) / interval
    return np.where(np.isfinite(out), out, np.inf)


# --------------------------------------------------------------------------- harmonics


def periodic_parts(
    result: MonodromyResult, vectors: np.ndarray, exponents: np.ndarray
) -> np.ndarray:
    """``p_k(t_j) = Φ(t_j) v_k e^{−γ_k t_j}`` at the sample times, shape (m, 2n, modes)."""
    decay = np.exp(-np.outer(result.sample_times, exponents))  # (m, modes)
    m, k, _ = result.samples.shape  # one 2-D product: numpy's stacked complex matmul is slow
    return (result.samples.reshape(m * k, k) @ vectors).reshape(m, k, -1) * decay[:, None, :]


def harmonic_participation(parts: np.ndarray, dofs: int) -> tuple[np.ndarray, np.ndarray]:
    """Energy share of each harmonic in the displacement part of sampled periodic parts.

    ``parts`` has shape (m, 2n, modes) at equispaced times over one period; the first
    ``dofs`` = n state components (displacements) are analysed. Returns ``(harmonics,
    participation)``: harmonic numbers −⌊m/2⌋ … ⌈m/2⌉−1 in increasing order and an array
    (modes, m) of shares summing to 1 per mode.
    """
    count = parts.shape[0]
    coefficients = np.fft.fft(parts[:, :dofs, :], axis=0) / count  # (m, n, modes)
    energy = np.sum(np.abs(coefficients) ** 2, axis=1).T  # (modes, m)
    energy = np.fft.fftshift(energy, axes=1)
    harmonics = np.fft.fftshift(np.fft.fftfreq(count, 1.0 / count)).astype(int)
    total = energy.sum(axis=1, keepdims=True)
    return harmonics, energy / np.where(total > 0, total, 1.0)


def principal_harmonic_shift(
    exponents: np.ndarray, speed: float, harmonics: np.ndarray, participation: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Shift ``Im γ`` by ``kΩ`` so the most participating harmonic ``k`` becomes 0.

    Returns the shifted exponents and the participation re-indexed so that column ``j``
    still refers to harmonic ``harmonics[j]``, now relative to the shifted exponent.
    """
    principal = harmonics[np.argmax(participation, axis=1)]  # (modes,)
    shifted = exponents + 1j * principal * speed
    zero = int(np.flatnonzero(harmonics == 0)[0])
    rolled = np.array(
        [
            np.roll(row, zero - int(np.flatnonzero(harmonics == k)[0]))
            for row, k in zip(participation, principal)
        ]
    )
    return shifted, rolled.reshape(participation.shape)


# --------------------------------------------------------------------------- analyses


def lti_fallback(system: PeriodicSystem) -> FloquetResult:
    """Eigen-analysis of the time-invariant ``A`` (used at ``speed == 0``)."""
    matrix = system.state_matrix(0.0)
    eigenvalues, vectors = la.eig(matrix)
    modes = eigenvalues.size
    return FloquetResult(
        exponents=eigenvalues,
        multipliers=None,
        eigenvectors=vectors,
        period=np.inf,
        speed=float(system.speed),
        harmonics=np.zeros(1, dtype=int),
        participation=np.ones((modes, 1)),
        liouville_error=float(abs(eigenvalues.sum() - np.trace(matrix))),
        method="lti-fallback",
        monodromy=None,
        step_error=0.0,
        growth_error=0.0,
    )


def floquet(
    system: PeriodicSystem,
    integrator: str | MonodromyIntegrator | None = None,
    steps: int | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    *,
    reduced: bool = True,
    samples: int = DEFAULT_SAMPLES,
    check: bool = True,
    tolerance: float = CHECK_TOLERANCE,
    method: str | None = None,
) -> FloquetResult:
    """Floquet multipliers and exponents of ``system`` (see module docstring).

    ``integrator``, ``steps``, ``rtol``, ``atol``, ``samples``, ``reduced``, ``method`` as
    for :func:`monodromy`. ``check`` runs the step-error self-check (one more integration:
    half the steps, or tolerances × 100); ``tolerance`` sets ``converged``. At
    ``speed == 0`` the eigenvalues of the time-invariant ``A`` are returned instead, with
    ``method="lti-fallback"``.
    """
    if system.speed == 0:
        return lti_fallback(system)
    result, scheme, note = _monodromy(
        system, integrator, steps, rtol, atol, method, samples, reduced
    )
    interval = result.base_period
    base, vectors = _base_eigenvalues(result)
    multipliers = base**result.reduction
    exponents = np.log(base) / interval
    parts = periodic_parts(result, vectors, exponents)
    harmonics, participation = harmonic_participation(parts, system.size)
    shifted, participation = principal_harmonic_shift(
        exponents, system.speed, harmonics, participation
    )
    liouville = liouville_error(result, system)
    warnings = [note] if note else []

    scale = np.maximum(np.abs(shifted), system.speed)
    step_error = growth_error = None
    check_nfev = 0
    converged = liouville <= tolerance * scale.sum()
    if not converged:
        warnings.append(
            f"Liouville error {liouville:.1e} 1/s exceeds {tolerance:g} × Σ max(|γ|, Ω)"
        )
    if check and not scheme.adaptive and result.steps // result.reduction < 2:
        converged = False
        step_error = growth_error = float("inf")
        warnings.append("one step per integrated interval: no step-halving check possible")
    elif check:
        if scheme.adaptive:
            loose = dict(rtol=result.rtol * LOOSE_FACTOR, atol=result.atol * LOOSE_FACTOR)
            coarse, _, _ = _monodromy(
                system, scheme, None, loose["rtol"], loose["atol"], None, 0, reduced
            )
            factor = 1.0
        else:
            per_sector = result.steps // result.reduction
            coarse_sector = max(1, per_sector // 2)
            coarse, _, _ = _monodromy(
                system, scheme, coarse_sector * result.reduction, None, None, None, 0, reduced
            )
            ratio = per_sector / coarse_sector
            factor = 1.0 / (ratio**scheme.order - 1.0) if ratio > 1 else 1.0
        check_nfev = coarse.nfev
        coarse_base, _ = _base_eigenvalues(coarse)
        per_mode = factor * exponent_differences(base, coarse_base, interval)
        step_error = float(np.max(per_mode))
        coarse_growth = np.max(np.log(np.abs(coarse_base))) / interval
        growth_error = float(factor * abs(np.max(exponents.real) - coarse_growth))
        worst = float(np.max(per_mode / scale))
        if not worst <= tolerance:
            converged = False
            advice = "increase steps" if not scheme.adaptive else "tighten rtol/atol"
            warnings.append(
                f"estimated exponent error {step_error:.1e} 1/s is {worst:.1e} of "
                f"max(|γ|, Ω) (tolerance {tolerance:g}): {advice}"
            )
    return FloquetResult(
        exponents=shifted,
        multipliers=multipliers,
        eigenvectors=vectors,
        period=result.period,
        speed=float(system.speed),
        harmonics=harmonics,
        participation=participation,
        liouville_error=liouville,
        method="floquet",
        monodromy=result,
        step_error=step_error,
        growth_error=growth_error,
        converged=bool(converged),
        warnings=tuple(warnings),
        check_nfev=check_nfev,
    )
