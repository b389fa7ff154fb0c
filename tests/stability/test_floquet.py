"""Floquet analysis (whirlmb.stability.floquet) against analytic references.

References
----------
* Constant coefficients: Φ(T) = expm(A T) exactly (the state transition matrix of an LTI
  system); Floquet exponents = eigenvalues of A once the principal harmonic is chosen.
* Mathieu equation q'' + (δ + ε cos t) q = 0 (Ω = 1, T = 2π): transition curves of the
  first tongue δ = 1/4 ± ε/2 + O(ε²), of the second δ = 1 − ε²/12 and δ = 1 + 5ε²/12
  + O(ε⁴) (Nayfeh & Mook, *Nonlinear Oscillations*, 1979, §5.2; Kovacic, Rand & Sah,
  "Mathieu's equation and its generalizations", Appl. Mech. Rev. 70, 2018). At δ = 1/4 the
  growth rate is ε/2 + O(ε²) (half the tongue's width in δ).
* Damped Mathieu q'' + 2ζq' + (δ + ε cos t) q = 0: q = e^{−ζt} u turns it into the undamped
  equation with δ − ζ², so its multipliers are exactly e^{−ζT} times those of the undamped
  one, and det Φ(T) = e^{−2ζT} (Liouville).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.linalg as la

from tests.models import constant_system, mathieu
from whirlmb.stability.floquet import floquet, monodromy

LIOUVILLE_TOL = 1e-8  # 1/s, |log det Φ − ∫tr A| / T at rtol 1e-10


def sorted_complex(values: np.ndarray) -> np.ndarray:
    return values[np.lexsort((values.imag, values.real))]


# ---------------------------------------------------------------- constant coefficients


def test_constant_system_monodromy_is_matrix_exponential():
    """Φ(T) = expm(A T) to 1e-10 relative (2-norm)."""
    system = constant_system(speed=5.0)
    result = monodromy(system)
    exact = la.expm(system.state_matrix(0.0) * system.period)
    assert la.norm(result.matrix - exact, 2) / la.norm(exact, 2) < 1e-10
    assert result.method == "DOP853" and result.nfev > 0
    assert result.samples.shape == (32, 6, 6)


def test_constant_system_exponents_recover_lti_eigenvalues():
    """With the principal harmonic chosen, γ = eig A even where |Im λ| > Ω/2 (1e-8 rel)."""
    system = constant_system(speed=5.0)
    eigenvalues = la.eigvals(system.state_matrix(0.0))
    assert np.max(np.abs(eigenvalues.imag)) > system.speed / 2  # the shift is exercised
    result = floquet(system)
    assert result.method == "floquet"
    np.testing.assert_allclose(
        sorted_complex(result.exponents), sorted_complex(eigenvalues), rtol=1e-8, atol=1e-10
    )
    # constant periodic parts: all participation in harmonic 0
    assert np.all(result.participation[:, result.harmonics == 0] > 1 - 1e-8)
    assert result.liouville_error < LIOUVILLE_TOL


def test_speed_zero_falls_back_to_lti():
    """Ω = 0: monodromy refuses; floquet returns eig A with method 'lti-fallback'."""
    system = dataclasses.replace(constant_system(speed=5.0), speed=0.0)
    with pytest.raises(ValueError):
        monodromy(system)
    result = floquet(system)
    assert result.method == "lti-fallback"
    assert result.multipliers is None and result.monodromy is None
    eigenvalues = la.eigvals(system.state_matrix(0.0))
    np.testing.assert_allclose(
        sorted_complex(result.exponents), sorted_complex(eigenvalues), rtol=1e-12
    )
    magnitude = np.abs(eigenvalues)
    np.testing.assert_allclose(
        sorted(result.damping_ratio), sorted(-eigenvalues.real / magnitude), rtol=1e-12
    )


# ---------------------------------------------------------------- Mathieu


@pytest.mark.parametrize(
    "delta, epsilon, unstable",
    [
        (0.25, 0.1, True),  # inside the first tongue 1/4 ± ε/2
        (0.15, 0.1, False),
        (0.35, 0.1, False),
        (1.0, 0.5, True),  # inside the second tongue [1 − ε²/12, 1 + 5ε²/12]
        (0.9, 0.5, False),
        (1.2, 0.5, False),
    ],
)
def test_mathieu_classification(delta, epsilon, unstable):
    result = floquet(mathieu(delta, epsilon))
    assert result.liouville_error < LIOUVILLE_TOL
    if unstable:
        assert result.max_growth > 1e-3
    else:
        # undamped and stable: on the unit circle (1e-8)
        np.testing.assert_allclose(np.abs(result.multipliers), 1.0, atol=1e-8)
        assert abs(result.max_growth) < 1e-8


def test_mathieu_first_tongue_growth_rate():
    """Growth at δ = 1/4 is ε/2 + O(ε²) (tolerance ε²/10); multipliers are real, negative."""
    epsilon = 0.1
    result = floquet(mathieu(0.25, epsilon))
    assert abs(result.max_growth - epsilon / 2) < epsilon**2 / 10
    assert np.all(result.multipliers.real < 0)
    np.testing.assert_allclose(np.abs(result.multipliers.imag), 0.0, atol=1e-10)
    # ρ < 0: the response is 2T-periodic × growth, frequency Ω/2
    np.testing.assert_allclose(result.frequency_hz * 2 * np.pi, 0.5, rtol=1e-10)
    np.testing.assert_allclose(np.prod(result.multipliers).real, 1.0, rtol=1e-9)


def test_mathieu_principal_harmonic():
    """δ = 2, ε = 0.1: frequency √δ (1e-3 rel, O(ε²) shift), not √δ − Ω from the log."""
    result = floquet(mathieu(2.0, 0.1))
    np.testing.assert_allclose(result.frequency_hz * 2 * np.pi, np.sqrt(2.0), rtol=1e-3)
    np.testing.assert_allclose(result.participation.sum(axis=1), 1.0, rtol=1e-12)
    assert np.all(result.participation[:, result.harmonics == 0] > 0.99)


def test_damped_mathieu_stable_and_multipliers_scale_exactly():
    """ζ = 0.1 > ε/2 at δ = 1/4, ε = 0.1: stable; ρ_damped = e^{−ζT} ρ(δ − ζ²) to 1e-9."""
    delta, epsilon, zeta = 0.25, 0.1, 0.1
    damped = floquet(mathieu(delta, epsilon, zeta))
    assert damped.is_stable
    undamped = floquet(mathieu(delta - zeta**2, epsilon))
    period = 2 * np.pi
    np.testing.assert_allclose(
        sorted_complex(damped.multipliers),
        sorted_complex(np.exp(-zeta * period) * undamped.multipliers),
        rtol=1e-9,
        atol=1e-12,
    )
    np.testing.assert_allclose(
        la.det(damped.monodromy.matrix), np.exp(-2 * zeta * period), rtol=1e-9
    )
    assert damped.liouville_error < LIOUVILLE_TOL


def test_damped_mathieu_inside_tongue_still_unstable_when_damping_small():
    """ζ = 0.02 < ε/2 = 0.05: growth ≈ ε/2 − ζ stays positive (tolerance ε²/10)."""
    result = floquet(mathieu(0.25, 0.1, 0.02))
    undamped = floquet(mathieu(0.25 - 0.02**2, 0.1))
    np.testing.assert_allclose(result.max_growth, undamped.max_growth - 0.02, atol=1e-9)
    assert abs(result.max_growth - (0.05 - 0.02)) < 0.1**2 / 10


def test_results_are_frozen():
    result = floquet(mathieu(0.15, 0.1))
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.method = "x"
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.monodromy.period = 1.0


def test_periodic_parts_are_the_sampled_transition_times_the_eigenvectors():
    """p_k(t_j) = Φ(t_j) v_k e^{−γ_k t_j} by definition: the computed parts (real products,
    conjugate columns conjugated, T/N samples by row permutation) equal the direct complex
    product to round-off on Hammond's four-bladed rotor with one damper off (complex pairs,
    T/N reduction)."""
    from tests.models import ONE_DAMPER_OFF
    from whirlmb.reference_models import hammond_equations
    from whirlmb.stability.floquet import conjugate_partners, periodic_parts

    system = hammond_equations(26.0, **ONE_DAMPER_OFF)
    result = monodromy(system, integrator="magnus", steps=96, samples=16)
    values, vectors = np.linalg.eig(result.base_matrix)
    exponents = np.log(values.astype(complex)) / result.base_period
    assert np.sum(conjugate_partners(vectors, exponents) >= 0) >= 2
    direct = (
        np.einsum("jab,bk->jak", result.samples, vectors)
        * np.exp(-np.outer(result.sample_times, exponents))[:, None, :]
    )
    parts = periodic_parts(result, vectors, exponents)
    assert np.max(np.abs(parts - direct)) <= 1e-12 * np.max(np.abs(direct))


def test_transition_samples_from_the_T_over_N_interval_equal_the_full_period():
    """Φ(t_j) over a whole period from the [0, T/N] integration (Φ(s + kτ) = Pᵏ Φ(s) Ψᵏ, the
    Pᵏ as row permutations) equals the integration over the whole period (Magnus, the same
    step) to round-off: Hammond's rotor assembled from its model file, four identical blades."""
    from fem import system as fem_system
    from tests.models import hammond_fe

    system = fem_system.periodic_system(hammond_fe(), 26.0)
    assert system.permutation is not None and system.blades == 4
    folded = monodromy(system, integrator="magnus", steps=256, samples=16)
    whole = monodromy(system, integrator="magnus", steps=256, samples=16, reduced=False)
    np.testing.assert_allclose(folded.sample_times, whole.sample_times)
    assert np.max(np.abs(folded.samples - whole.samples)) <= 1e-12 * np.max(np.abs(whole.samples))
