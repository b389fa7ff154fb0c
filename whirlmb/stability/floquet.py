"""Floquet analysis of a time-periodic linear system ``x' = A(t) x``, ``A(t + T) = A(t)``.

The monodromy matrix ``Φ(T)`` is integrated from ``Φ' = A(t) Φ``, ``Φ(0) = I``, over one
period ``T = 2π/Ω`` with :func:`scipy.integrate.solve_ivp` acting on the flattened matrix
(all 2n columns in one solve). Its eigenvalues are the Floquet multipliers ``ρ``, the
characteristic exponents are ``γ = ln ρ / T`` (1/s).

``Im γ`` is only defined modulo ``Ω``: ``e^{γt} p(t)`` with a T-periodic ``p`` is also
``e^{(γ + ikΩ)t} (p(t) e^{−ikΩt})``. Following the periodic Campbell diagram of Riva and of
Bottasso & Cacciola (thesis §1.5), the periodic part ``p(t) = Φ(t) v e^{−γt}`` of each
Floquet solution is sampled at equispaced times of the *same* integration, Fourier
analysed, and ``Im γ`` is shifted by ``kΩ`` so that the harmonic carrying the largest share
of ``Σ|p_q|²`` (displacement components) becomes harmonic 0. The share of every harmonic
(the participation) is kept in the result.

Self-check: Liouville's formula ``det Φ(T) = exp ∫₀ᵀ tr A(t) dt``.

At ``Ω = 0`` the system is time-invariant (infinite period); :func:`floquet` then returns
the eigenvalues of ``A`` (``method="lti-fallback"``). Units: s, rad/s, 1/s, Hz.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
from numpy.polynomial.legendre import leggauss
from scipy.integrate import solve_ivp

from fem.periodic import PeriodicSystem

DEFAULT_SAMPLES = 32        # samples of the periodic eigenvector over one period
LIOUVILLE_POINTS = 64       # Gauss–Legendre points for ∫₀ᵀ tr A dt (tr A: ratio of trig polys)


@dataclass(frozen=True)
class MonodromyResult:
    """The state transition matrix over one period.

    Attributes
    ----------
    matrix : ndarray (2n, 2n)
        Φ(T), the monodromy matrix.
    period : float
        T = 2π/Ω (s).
    nfev : int
        Evaluations of the right-hand side (each one is one ``A(t) Φ`` product).
    method : str
        The ``solve_ivp`` integrator used (e.g. ``"DOP853"``).
    sample_times : ndarray (m,)
        Equispaced times ``t_j = jT/m`` in ``[0, T)`` (s).
    samples : ndarray (m, 2n, 2n)
        Φ(t_j), from the dense output of the same integration.
    """
    matrix: np.ndarray
    period: float
    nfev: int
    method: str
    sample_times: np.ndarray
    samples: np.ndarray


@dataclass(frozen=True)
class FloquetResult:
    """Floquet multipliers, exponents and their harmonic content, one entry per state mode.

    Attributes
    ----------
    exponents : ndarray (2n,) complex
        γ (1/s), with ``Im γ`` shifted to the principal harmonic (see module docstring).
    multipliers : ndarray (2n,) complex or None
        ρ = eig Φ(T) (``None`` for the LTI fallback, where T is infinite).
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

    @property
    def growth_rates(self) -> np.ndarray:
        """Re γ (1/s); positive means unstable."""
        return self.exponents.real

    @property
    def max_growth(self) -> float:
        """max Re γ (1/s)."""
        return float(np.max(self.exponents.real))

    @property
    def is_stable(self) -> bool:
        """True when every Re γ < 0 (asymptotic stability)."""
        return self.max_growth < 0.0

    @property
    def frequency_hz(self) -> np.ndarray:
        """|Im γ| / 2π (Hz) of the principal harmonic."""
        return np.abs(self.exponents.imag) / (2 * np.pi)

    @property
    def damping_ratio(self) -> np.ndarray:
        """−Re γ / |γ| (thesis eqs. 1.4–1.5); NaN where γ = 0."""
        magnitude = np.abs(self.exponents)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(magnitude > 0, -self.exponents.real / magnitude, np.nan)


# --------------------------------------------------------------------------- monodromy

def _require_periodic(system: PeriodicSystem) -> float:
    """The finite period T (s), or ValueError for a time-invariant (Ω ≤ 0) system."""
    if not system.speed > 0:
        raise ValueError(
            f"speed = {system.speed!r} rad/s: the system is time-invariant (infinite period); "
            "use the LTI analysis (floquet() falls back to it at speed 0)")
    return system.period


def _flattened_rhs(system: PeriodicSystem):
    """Right-hand side of ``vec(Φ)' = vec(A(t) Φ)`` for solve_ivp."""
    size = 2 * system.size

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        return (system.state_matrix(t) @ y.reshape(size, size)).ravel()

    return rhs


def monodromy(system: PeriodicSystem, *, rtol: float = 1e-10, atol: float = 1e-12,
              method: str = "DOP853", samples: int = DEFAULT_SAMPLES) -> MonodromyResult:
    """Integrate ``Φ' = A(t) Φ``, ``Φ(0) = I`` over one period T = 2π/Ω.

    Parameters
    ----------
    system : PeriodicSystem
        Must have ``speed > 0``; at ``speed == 0`` (time-invariant, infinite period) a
        ValueError is raised — use the LTI analysis instead.
    rtol, atol : float
        Tolerances of :func:`scipy.integrate.solve_ivp` (on the entries of Φ).
    method : str
        A ``solve_ivp`` method name; an explicit Runge–Kutta scheme (``"DOP853"``,
        ``"RK45"``) suits these non-stiff problems.
    samples : int
        Number m ≥ 1 of equispaced times ``jT/m`` in ``[0, T)`` at which Φ(t) is also
        returned (from the same integration's dense output).
    """
    period = _require_periodic(system)
    if samples < 1:
        raise ValueError(f"samples = {samples}: need at least 1")
    size = 2 * system.size
    sample_times = period * np.arange(samples) / samples
    t_eval = np.append(sample_times, period)
    solution = solve_ivp(_flattened_rhs(system), (0.0, period), np.eye(size).ravel(),
                         method=method, t_eval=t_eval, rtol=rtol, atol=atol)
    if not solution.success:
        raise RuntimeError(f"monodromy integration failed ({method}): {solution.message}")
    states = solution.y.T.reshape(-1, size, size)
    return MonodromyResult(matrix=states[-1], period=period, nfev=int(solution.nfev),
                           method=method, sample_times=sample_times, samples=states[:-1])


# --------------------------------------------------------------------------- checks

def trace_integral(system: PeriodicSystem, points: int = LIOUVILLE_POINTS) -> float:
    """∫₀ᵀ tr A(t) dt by ``points``-point Gauss–Legendre quadrature (dimensionless).

    ``tr A = −tr(M⁻¹C)`` is a ratio of trigonometric polynomials of degree ≤ 2 in Ωt, smooth
    and periodic; 64 points integrate it to rounding for any reasonable M(t).
    """
    period = system.period
    nodes, weights = leggauss(points)
    times = 0.5 * period * (nodes + 1.0)
    traces = np.array([np.trace(system.state_matrix(t)) for t in times])
    return float(0.5 * period * weights @ traces)


def liouville_error(result: MonodromyResult, system: PeriodicSystem) -> float:
    """``|log det Φ(T) − ∫₀ᵀ tr A dt| / T`` (1/s); a negative det Φ counts as ``iπ``."""
    sign, logabsdet = np.linalg.slogdet(result.matrix)
    log_det = logabsdet + np.log(complex(sign)) if sign != 0 else -np.inf
    return float(abs(log_det - trace_integral(system)) / result.period)


# --------------------------------------------------------------------------- harmonics

def periodic_parts(result: MonodromyResult, vectors: np.ndarray,
                   exponents: np.ndarray) -> np.ndarray:
    """``p_k(t_j) = Φ(t_j) v_k e^{−γ_k t_j}`` at the sample times, shape (m, 2n, modes)."""
    decay = np.exp(-np.outer(result.sample_times, exponents))            # (m, modes)
    return (result.samples @ vectors) * decay[:, None, :]


def harmonic_participation(parts: np.ndarray, dofs: int) -> tuple[np.ndarray, np.ndarray]:
    """Energy share of each harmonic in the displacement part of sampled periodic parts.

    ``parts`` has shape (m, 2n, modes) at equispaced times over one period; the first
    ``dofs`` = n state components (displacements) are analysed. Returns ``(harmonics,
    participation)``: harmonic numbers −⌊m/2⌋ … ⌈m/2⌉−1 in increasing order and an array
    (modes, m) of shares summing to 1 per mode.
    """
    count = parts.shape[0]
    coefficients = np.fft.fft(parts[:, :dofs, :], axis=0) / count          # (m, n, modes)
    energy = np.sum(np.abs(coefficients) ** 2, axis=1).T                   # (modes, m)
    energy = np.fft.fftshift(energy, axes=1)
    harmonics = np.fft.fftshift(np.fft.fftfreq(count, 1.0 / count)).astype(int)
    total = energy.sum(axis=1, keepdims=True)
    return harmonics, energy / np.where(total > 0, total, 1.0)


def principal_harmonic_shift(exponents: np.ndarray, speed: float, harmonics: np.ndarray,
                             participation: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Shift ``Im γ`` by ``kΩ`` so the most participating harmonic ``k`` becomes 0.

    Returns the shifted exponents and the participation re-indexed so that column ``j``
    still refers to harmonic ``harmonics[j]``, now relative to the shifted exponent.
    """
    principal = harmonics[np.argmax(participation, axis=1)]                 # (modes,)
    shifted = exponents + 1j * principal * speed
    zero = int(np.flatnonzero(harmonics == 0)[0])
    rolled = np.array([np.roll(row, zero - int(np.flatnonzero(harmonics == k)[0]))
                       for row, k in zip(participation, principal)])
    return shifted, rolled.reshape(participation.shape)


# --------------------------------------------------------------------------- analyses

def lti_fallback(system: PeriodicSystem) -> FloquetResult:
    """Eigen-analysis of the time-invariant ``A`` (used at ``speed == 0``)."""
    matrix = system.state_matrix(0.0)
    eigenvalues, vectors = la.eig(matrix)
    modes = eigenvalues.size
    return FloquetResult(
        exponents=eigenvalues, multipliers=None, eigenvectors=vectors, period=np.inf,
        speed=float(system.speed), harmonics=np.zeros(1, dtype=int),
        participation=np.ones((modes, 1)),
        liouville_error=float(abs(eigenvalues.sum() - np.trace(matrix))),
        method="lti-fallback", monodromy=None)


def floquet(system: PeriodicSystem, **options) -> FloquetResult:
    """Floquet multipliers and exponents of ``system`` (see module docstring).

    ``options`` go to :func:`monodromy` (``rtol``, ``atol``, ``method``, ``samples``). At
    ``speed == 0`` the eigenvalues of the time-invariant ``A`` are returned instead, with
    ``method="lti-fallback"``.
    """
    if system.speed == 0:
        return lti_fallback(system)
    result = monodromy(system, **options)
    multipliers, vectors = la.eig(result.matrix)
    exponents = np.log(multipliers.astype(complex)) / result.period
    parts = periodic_parts(result, vectors, exponents)
    harmonics, participation = harmonic_participation(parts, system.size)
    shifted, participation = principal_harmonic_shift(exponents, system.speed, harmonics,
                                                      participation)
    return FloquetResult(
        exponents=shifted, multipliers=multipliers, eigenvectors=vectors,
        period=result.period, speed=float(system.speed), harmonics=harmonics,
        participation=participation, liouville_error=liouville_error(result, system),
        method="floquet", monodromy=result)
