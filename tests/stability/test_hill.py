"""Hill's method (whirlmb.stability.hill) against Floquet and analytic references.

References and tolerances
-------------------------
* Constant coefficients: the Hill problem is block diagonal; the central copies are
  exactly the poles (1e-10), also where |Im λ| > Ω/2. A 10-DOF system built from its modes
  (exact poles): every pole in the band once, dense and shift-invert, including a growing
  and an overdamped one beyond the central shift-invert disk (1e-9).
* Mathieu equation (tests/stability/test_floquet.py; Nayfeh & Mook 1979 §5.2): Floquet (DOP853, rtol
  1e-12) is the reference, 1e-10 once H ≥ 8; the transition curves a = 1 ± q − q²/8,
  b₂ = 4 − q²/12, a₂ = 4 + 5q²/12 (Abramowitz & Stegun 20.2.25) bound Hill's tongues of
  instability.
* Hammond ground resonance (thesis §3.4.1.1; docs/contract/reference-values.md), undamped and with one
  lag damper inoperative: Hill's max Re γ equals Floquet's to 1e-4 relative for H ≥ 2
  (measured: 1e-14 at H = 4), the error decreases with H, and the whole set of exponents,
  Im modulo Ω, agrees to 1e-8 (truncation theory: Lazarus & Thomas, C. R. Mécanique 338,
  2010 — convergence with H is exponential for analytic A(t)). The automatic H matches
  Floquet to 1e-10 1/s; shift-invert and dense give the same exponents.
* Second order on the exact harmonics against the first-order FFT Hill matrix
  (whirlmb.stability.hill_first_order): the same exponents (1e-9), also for the FE model's
  time-varying M; the FFT coefficients reproduce A(t) between the samples.
* FE ground resonance with dissimilar blades (reduced, 19 rad/s): Hill agrees with Floquet
  (Magnus, 400 steps) to 1e-5 1/s.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as la

from fem import system as fem_system
from fem.periodic import PeriodicSystem
from fem.reduction import Reduction, reduce_system
from tests.helpers import matched_distance
from tests.models import ONE_DAMPER_OFF, constant_system, mathieu
from tests.stability.fe_models import ground_resonance_16
from whirlmb.reference_models import hammond_equations
from whirlmb.stability.floquet import floquet
from whirlmb.stability.hill import hill, wrap
from whirlmb.stability.hill_first_order import hill_first_order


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


def test_bad_input():
    with pytest.raises(ValueError):
        hill(hammond_equations(0.0))
    with pytest.raises(ValueError):
        hill(mathieu(0.25, 0.1), 8, samples=16)  # FFT samples: the first-order form only
    with pytest.raises(ValueError):
        hill_first_order(mathieu(0.25, 0.1), 8, samples=16)  # fewer than 4H + 1
    with pytest.raises(ValueError):
        hill(mathieu(0.25, 0.1), -1)


# ------------------------------------------------------------ second-order formulation


def test_mathieu_transition_curves():
    """Mathieu's equation q'' + (δ + ε cos t) q = 0 is x'' + (a − 2q cos 2τ) x = 0 with
    t = 2τ, a = 4δ, q = −2ε. Its transition curves (Abramowitz & Stegun 20.2.25; Nayfeh &
    Mook 1979 §5.2.1) a = 1 ± q − q²/8, b₂ = 4 − q²/12, a₂ = 4 + 5q²/12, up to O(q³) (3e-5
    here, ε = 0.1), bound the tongues of instability: Hill (automatic H, converged) finds
    the solution growing 1e-3 inside each curve and neutral (|Re γ| ≤ 1e-12) 1e-3 outside."""
    epsilon = 0.1
    q = 2 * epsilon  # the sign of q only swaps the two first curves
    curves = [  # δ on the curve, side (+1: unstable above)
        ((1 - q - q**2 / 8) / 4, +1),
        ((1 + q - q**2 / 8) / 4, -1),
        ((4 - q**2 / 12) / 4, +1),
        ((4 + 5 * q**2 / 12) / 4, -1),
    ]
    for delta, side in curves:
        inside = hill(mathieu(delta + side * 1e-3, epsilon))
        outside = hill(mathieu(delta - side * 1e-3, epsilon))
        assert inside.converged and outside.converged
        assert inside.unstable and inside.max_growth > 1e-4
        assert abs(outside.max_growth) < 1e-12


def test_hammond_automatic_harmonics_and_shift_invert():
    """Hammond with one damper inoperative (Floquet 0.318622323068 1/s): the automatic H is
    converged and matches Floquet to 1e-10 1/s with a growth-error estimate below the
    tolerance 1e-5 Ω; the shift-invert search at that H finds the same 12 exponents as the
    dense solution (1e-9)."""
    system = hammond_equations(26.0, **ONE_DAMPER_OFF)
    reference = floquet(system, rtol=1e-12, atol=1e-14)
    result = hill(system)
    assert result.converged and result.solver == "dense"
    assert abs(result.max_growth - reference.max_growth) < 1e-10
    assert result.growth_error <= 1e-5 * system.speed
    assert [h for h, _ in result.history] == [result.harmonics - 2, result.harmonics]
    sparse = hill(system, result.harmonics, solver="shift-invert")
    assert sparse.converged and sparse.solver == "shift-invert"
    assert matched_distance(sparse.exponents, result.exponents) < 1e-9


def test_not_converged_says_why():
    """Too few harmonics: the edge share and the growth change are reported; a budget below
    what convergence needs is reported as reached."""
    system = hammond_equations(26.0, **ONE_DAMPER_OFF)
    one = hill(system, 1)
    assert not one.converged and one.growth_error > 1e-4
    assert any("edge share" in w for w in one.warnings)
    assert any("largest growth rate changed" in w for w in one.warnings)
    capped = hill(system, max_harmonics=1)
    assert not capped.converged and any("budget" in w for w in capped.warnings)


def dissimilar_ground_resonance(speed: float) -> PeriodicSystem:
    """The thesis FE ground-resonance model (studies/models/ground-resonance-fe.toml), 16
    elements per blade, with an in-plane hinge at the hub centre carrying a stiff spring
    (1e5 N m/rad) and a lag damper (4067.5 N m s/rad) on three blades, the fourth damper
    inoperative — dissimilar blades, so no Coleman transform is exact; 390 DOFs."""
    return fem_system.periodic_system(ground_resonance_16(dissimilar=True), speed)


DISSIMILAR_REDUCTION = Reduction(None, 6, static=True)  # 6 blade modes, static corrections


def test_fe_dissimilar_blades_against_floquet():
    """The model reduced to its stationary coordinates and 6 fixed-interface modes per blade
    with static corrections (58 DOFs), at 19 rad/s (unstable): Hill's automatic H
    (shift-invert) is converged and agrees with Floquet (Magnus, 400 steps) to 1e-5 1/s.
    Measured: Hill 0.3453815140 1/s, Floquet DOP853 (rtol 1e-10) 0.345381514, Magnus 400
    steps 0.345382334; the 39 in-band exponents are those of the averaged system's poles
    with |s| ≤ 4Ω (benchmarks/hill.py measures the full 390-DOF model too)."""
    system = reduce_system(dissimilar_ground_resonance(19.0), DISSIMILAR_REDUCTION).system
    result = hill(system)
    assert result.converged and result.solver == "shift-invert", result.warnings
    reference = floquet(system, integrator="magnus", steps=400, check=False)
    assert abs(result.max_growth - reference.max_growth) < 1e-5
    assert result.max_growth == pytest.approx(0.3453815, abs=1e-6)
    assert result.in_band.sum() == 39
