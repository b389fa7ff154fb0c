"""Hill's method: truncated harmonic balance of a periodic system ``x' = A(t) x``.

With ``A(t) = Σ_k A_k e^{ikΩt}`` and a Floquet solution ``x = e^{λt} Σ_m c_m e^{imΩt}``,
equating harmonics gives the eigenvalue problem of the Hill matrix::

    Σ_l (A_{m−l} − i m Ω δ_{ml}) c_l = λ c_m,     m, l = −H … H,

of size ``2n(2H + 1)`` (thesis eq. 1.31; Lazarus & Thomas, C. R. Mécanique 338, 2010).
Each Floquet exponent appears ``2H + 1`` times, shifted by ``ikΩ``; copies near the
truncation edge are inaccurate. The physically meaningful copy is the one whose
eigenvector concentrates on the central harmonics: modes are taken in decreasing order of
the share of harmonic 0 in the displacement part ``Σ_q |c_{m,q}|²`` (the quantity that
picks Floquet's principal harmonic in :mod:`whirlmb.stability.floquet`), skipping any that
repeats an accepted exponent modulo Ω, until 2n are kept. Their ``Im λ`` is therefore
directly comparable with Floquet's shifted exponents, and ``Re λ`` with Floquet's growth
rates.

**Fourier coefficients.** ``A(t) = [[0, I], [−M⁻¹K, −M⁻¹C]]`` with M(t) a trigonometric
polynomial of degree ≤ 2 is *not* a finite Fourier series (M⁻¹ is a rational function of
``e^{iΩt}``); its coefficients decay geometrically. They are computed by an FFT of
``samples`` equispaced values over one period; the coefficients needed, ``|k| ≤ 2H``, are
then aliased only by harmonics ``|k| ≥ samples − 2H``. The default ``samples`` is the
smallest power of two ≥ max(64, 8H), and the result reports ``coefficient_tail``, the
largest coefficient norm with ``|k|`` between ``2H`` and ``samples/2`` relative to
``‖A_0‖`` — a direct measure of what is neglected (truncation) and aliased.

Units: s, rad/s, 1/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem.modal import ExponentSummary
from fem.periodic import PeriodicSystem
from whirlmb.stability.integrators import state_matrix

DEFAULT_HARMONICS = 12


@dataclass(frozen=True)
class HillResult(ExponentSummary):
    """Exponents from the truncated Hill matrix, one per state mode (2n).

    Attributes
    ----------
    exponents : ndarray (2n,) complex
        Selected eigenvalues λ (1/s): ``Re λ`` growth rates, ``Im λ`` of the central copy
        (comparable with :attr:`FloquetResult.exponents`).
    harmonics : int
        H: harmonics −H … H retained.
    speed : float
        Ω (rad/s).
    central_share : ndarray (2n,)
        Share of harmonic 0 in each selected eigenvector's displacement energy.
    edge_share : ndarray (2n,)
        Share of harmonics ±H (the truncation edge): small when H is enough.
    coefficient_tail : float
        ``max_{2H < |k| ≤ samples/2} ‖A_k‖ / ‖A_0‖`` (max-norm): neglected Fourier content.
    eigenvalues : ndarray (2n(2H+1),) complex
        All eigenvalues of the Hill matrix.
    samples : int
        Samples of A(t) per period used for the FFT.
    """

    exponents: np.ndarray
    harmonics: int
    speed: float
    central_share: np.ndarray
    edge_share: np.ndarray
    coefficient_tail: float
    eigenvalues: np.ndarray
    samples: int

    @property
    def exponents_modulo(self) -> np.ndarray:
        """The exponents with ``Im`` wrapped into ``(−Ω/2, Ω/2]``."""
        return wrap(self.exponents, self.speed)

    @property
    def multipliers(self) -> np.ndarray:
        """``e^{λT}`` (Floquet multipliers implied by the exponents)."""
        return np.exp(self.exponents * 2 * np.pi / self.speed)


def wrap(exponents: np.ndarray, speed: float) -> np.ndarray:
    """``Im γ`` wrapped into ``(−Ω/2, Ω/2]`` (the ambiguity of Floquet exponents)."""
    imag = -(np.mod(-exponents.imag + speed / 2, speed) - speed / 2)
    return exponents.real + 1j * imag


def fourier_coefficients(system: PeriodicSystem, samples: int) -> np.ndarray:
    """``A_k``, ``k = 0 … samples−1`` (negative k at the end, FFT order), of ``A(t) =
    Σ A_k e^{ikΩt}`` from ``samples`` equispaced values over one period."""
    period = system.period
    values = np.array([state_matrix(system, period * j / samples) for j in range(samples)])
    return np.fft.fft(values, axis=0) / samples


def hill_matrix(coefficients: np.ndarray, harmonics: int, speed: float) -> np.ndarray:
    """The Hill matrix, blocks ``(m, l)`` = ``A_{m−l} − i m Ω δ_{ml}``, m, l = −H … H."""
    samples, size, _ = coefficients.shape
    count = 2 * harmonics + 1
    out = np.zeros((count * size, count * size), dtype=complex)
    orders = np.arange(-harmonics, harmonics + 1)
    for i, m in enumerate(orders):
        for j, l in enumerate(orders):
            out[i * size : (i + 1) * size, j * size : (j + 1) * size] = coefficients[
                (m - l) % samples
            ]
        out[i * size : (i + 1) * size, i * size : (i + 1) * size] -= 1j * m * speed * np.eye(size)
    return out


def hill(
    system: PeriodicSystem, harmonics: int = DEFAULT_HARMONICS, samples: int | None = None
) -> HillResult:
    """Floquet exponents of ``system`` by Hill's method (see the module docstring).

    Parameters
    ----------
    system : PeriodicSystem
        ``speed > 0``.
    harmonics : int
        H ≥ 0; the Hill matrix has ``2n(2H + 1)`` rows.
    samples : int, optional
        Samples of A(t) per period for the FFT (≥ 4H + 1); default the smallest power of
        two ≥ max(64, 8H).
    """
    if not system.speed > 0:
        raise ValueError(f"speed = {system.speed!r} rad/s: Hill's method needs a periodic system")
    if harmonics < 0:
        raise ValueError(f"harmonics = {harmonics}: cannot be negative")
    if samples is None:
        samples = int(2 ** np.ceil(np.log2(max(64, 8 * harmonics))))
    if samples < 4 * harmonics + 1:
        raise ValueError(f"samples = {samples}: need at least 4H + 1 = {4 * harmonics + 1}")
    speed = float(system.speed)
    coefficients = fourier_coefficients(system, samples)
    scale = np.max(np.abs(coefficients[0]))
    band = np.arange(2 * harmonics + 1, samples // 2 + 1)
    orders = np.concatenate([band, -band]) % samples
    tail = float(np.max(np.abs(coefficients[orders]))) / scale if band.size else 0.0

    size = coefficients.shape[1]
    dofs = size // 2
    count = 2 * harmonics + 1
    eigenvalues, vectors = np.linalg.eig(hill_matrix(coefficients, harmonics, speed))
    blocks = vectors.reshape(count, size, -1)  # (harmonic, state, mode)
    energy = np.sum(np.abs(blocks[:, :dofs, :]) ** 2, axis=1)  # (harmonic, mode)
    energy = energy / np.where(energy.sum(axis=0) > 0, energy.sum(axis=0), 1.0)
    central = energy[harmonics]
    edge = energy[0] + energy[-1] if harmonics > 0 else np.zeros_like(central)

    chosen: list[int] = []
    tolerance = 1e-6 * max(np.max(np.abs(eigenvalues.real)), speed)
    for index in np.argsort(-central, kind="stable"):
        value = eigenvalues[index]
        duplicate = False
        for other in chosen:
            difference = value - eigenvalues[other]
            shift = np.round(difference.imag / speed)
            if (
                shift != 0
                and abs(difference.real) < tolerance
                and abs(difference.imag - shift * speed) < tolerance
            ):
                duplicate = True
                break
        if not duplicate:
            chosen.append(int(index))
        if len(chosen) == size:
            break
    chosen_array = np.array(chosen)
    return HillResult(
        exponents=eigenvalues[chosen_array],
        harmonics=int(harmonics),
        speed=speed,
        central_share=central[chosen_array],
        edge_share=edge[chosen_array],
        coefficient_tail=float(tail),
        eigenvalues=eigenvalues,
        samples=int(samples),
    )
