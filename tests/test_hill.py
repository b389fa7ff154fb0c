"""Hill's method (whirlmb.stability.hill) against Floquet and analytic references.

References and tolerances
-------------------------
* Constant coefficients: the Hill matrix is block diagonal, ``A − imΩ I``; the central
  copies are exactly eig A (1e-10), also where |Im λ| > Ω/2.
* Mathieu equation (tests/test_floquet.py; Nayfeh & Mook 1979 §5.2): Hill's determinant
  method is the classical route to its transition curves; Floquet (DOP853, rtol 1e-12) is
  the reference, 1e-10 once H ≥ 8.
* Hammond ground resonance (thesis §3.4.1.1; REFERENCE_VALUES.md), undamped and with one
  lag damper inoperative: Hill's max Re γ equals Floquet's to 1e-4 relative for H ≥ 2
  (measured: 1e-14 at H = 4), the error decreases with H, and the whole set of exponents,
  Im modulo Ω, agrees to 1e-8 (truncation theory: Lazarus & Thomas, C. R. Mécanique 338,
  2010 — convergence with H is exponential for analytic A(t)).
* Fourier coefficients by FFT: the truncated series reproduces A(t) between the samples.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as la
from scipy.optimize import linear_sum_assignment

from fem import system as fem_system
from tests.test_floquet import constant_system, mathieu
from tests.test_ground_resonance import hammond_fe
from whirlmb.reference_models import hammond_equations
from whirlmb.stability.floquet import floquet
from whirlmb.stability.hill import hill, wrap
from whirlmb.stability.hill_first_order import fourier_coefficients, hill_first_order
from whirlmb.stability.integrators import state_matrix

ONE_DAMPER_OFF = dict(S_b=289.1, c_b=[4067.5] * 3 + [0.0], c_x=51078.7, c_y=25539.3)


def matched_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance after optimal one-to-one matching of two sets of complex values."""
    cost = np.abs(a[:, None] - b[None, :])
    rows, cols = linear_sum_assignment(cost)
    return float(cost[rows, cols].max())


def test_constant_system_gives_eigenvalues_of_A():
    system = constant_system(speed=5.0)
    eigenvalues = la.eigvals(system.state_matrix(0.0))
    assert np.max(np.abs(eigenvalues.imag)) > system.speed / 2
    for harmonics in (0, 3):
        result = hill(system, harmonics)
        assert result.exponents.size == eigenvalues.size
        assert matched_distance(result.exponents, eigenvalues) < 1e-10
        np.testing.assert_allclose(result.central_share, 1.0, atol=1e-12)


@pytest.mark.parametrize("delta, epsilon", [(0.25, 0.1), (1.0, 0.5), (2.0, 0.1), (0.15, 0.1)])
def test_mathieu_matches_floquet(delta, epsilon):
    """Growth rates and exponents modulo Ω (1e-10) with H = 8 (a 34 × 34 Hill matrix); at δ = 1/4 the pair
    ±μ + i/2 shares Im = Ω/2 with its copies ±μ − i/2: exactly one of each family is kept."""
    system = mathieu(delta, epsilon)
    reference = floquet(system, rtol=1e-12, atol=1e-14)
    result = hill(system, 8)
    assert abs(result.max_growth - reference.max_growth) < 1e-10
    assert matched_distance(result.multipliers, reference.multipliers) < 1e-9
    assert np.sort(result.growth_rates) @ [1, 1] == pytest.approx(0.0, abs=1e-10)


@pytest.mark.parametrize("parameters", [{}, ONE_DAMPER_OFF], ids=["undamped", "one-damper-off"])
def test_hammond_hill_agrees_with_floquet(parameters):
    system = hammond_equations(26.0, **parameters)
    reference = floquet(system, rtol=1e-12, atol=1e-14)
    assert reference.max_growth > 0.1  # unstable: 1.851 and 0.319 1/s
    errors, results = [], {}
    for harmonics in (1, 2, 4):
        results[harmonics] = hill(system, harmonics)
        errors.append(
            abs(results[harmonics].max_growth - reference.max_growth) / reference.max_growth
        )
    assert errors[0] > 1e-4  # one harmonic is not enough
    assert errors[1] < 1e-4 and errors[2] < 1e-10
    assert errors[1] < errors[0]
    result = results[4]
    assert result.edge_share.max() < 1e-9 and result.coefficient_tail < 1e-12
    assert matched_distance(result.exponents_modulo, wrap(reference.exponents, system.speed)) < 1e-8
    # Hill's central copies carry Floquet's principal harmonic: Im agrees without wrapping
    assert matched_distance(result.exponents, reference.exponents) < 1e-8


def test_fe_model_time_varying_mass_fourier_series():
    """The FE ground-resonance system (time-varying M): the FFT coefficients rebuild A(t) at
    off-sample times to 1e-12 relative, and Hill matches Floquet (1e-8 relative)."""
    system = fem_system.periodic_system(hammond_fe(), 31.42)
    samples = 64
    coefficients = fourier_coefficients(system, samples)
    orders = np.fft.fftfreq(samples, 1.0 / samples)
    for t in (0.0123, 0.0917):
        phases = np.exp(1j * orders * system.speed * t)
        rebuilt = np.tensordot(phases, coefficients, 1).real
        exact = state_matrix(system, t)
        assert np.max(np.abs(rebuilt - exact)) < 1e-12 * np.max(np.abs(exact))
    reference = floquet(system, rtol=1e-12, atol=1e-14)
    result = hill(system, 4)
    assert abs(result.max_growth - reference.max_growth) <= 1e-8 * max(
        abs(reference.max_growth), 1.0
    )


def test_bad_input():
    with pytest.raises(ValueError):
        hill(hammond_equations(0.0))
    with pytest.raises(ValueError):
        hill(mathieu(0.25, 0.1), 8, samples=16)  # FFT samples: the first-order form only
    with pytest.raises(ValueError):
        hill_first_order(mathieu(0.25, 0.1), 8, samples=16)  # fewer than 4H + 1
    with pytest.raises(ValueError):
        hill(mathieu(0.25, 0.1), -1)
