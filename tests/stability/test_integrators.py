"""The monodromy integrators (whirlmb.stability.integrators), the step-error self-check and
the T/N reduction of whirlmb.stability.floquet.

References and tolerances
-------------------------
* Constant coefficients: Φ(T) = expm(A T) exactly (state transition matrix of an LTI
  system). 1e-10 (2-norm, relative) for the adaptive schemes and Magnus (exact for constant
  A). The second-order schemes would need ~10⁵ steps for 1e-10 (error ≈ 3e-5 at 800 steps
  here); instead they must show order 2.00 ± 0.02 between 4000 and 8000 steps, and the
  Richardson extrapolation (4Φ_{2s} − Φ_s)/3 of a clean h² expansion must reach 1e-10.
* Mathieu equation (cases and references of tests/stability/test_floquet.py: Nayfeh & Mook 1979
  §5.2; Kovacic, Rand & Sah 2018): stable/unstable classification by every integrator.
* Convergence order: a one-step scheme of order p has a global error ∝ h^p (Hairer,
  Nørsett & Wanner, *Solving ODEs I*, §II.3); Newmark β = ¼, γ = ½ and generalized-α with
  Chung–Hulbert parameters are second order (Chung & Hulbert, J. Appl. Mech. 60, 1993),
  the two-point Gauss Magnus scheme fourth (Iserles & Nørsett, Phil. Trans. R. Soc. A 357,
  1999). The slope of log(error) against log(steps) over 4 step counts must be −p within
  0.1, against DOP853 at rtol 1e-12 (whose own error, ~1e-11 1/s, is far below the errors
  fitted).
* Thesis eq. 1.32 (Newmark monodromy with matrices at t_n in H₀, t_{n+1} in H₁, as thesis
  §1.4.2.1 states): consistent with (M q)' = M v, (M v)' = −C v − K q instead of the
  equations of motion, so it converges to that system's exponents.
* T/N symmetry (docs/integrators.md "T/N reduction"): Φ(T) = (PᵀΦ(T/N))ᴺ; multipliers equal to
  1e-9, samples equal to 1e-8, and ≈ N× fewer evaluations.
"""

from __future__ import annotations

import dataclasses
import json
from functools import cache

import numpy as np
import pytest
import scipy.linalg as la
from scipy.integrate import solve_ivp

from fem import system as fem_system
from fem.periodic import derivative_coefficients, harmonic_weights
from tests.helpers import MODELS
from tests.models import ONE_DAMPER_OFF, constant_system, hammond_fe, mathieu
from whirlmb.reference_models import hammond_equations
from whirlmb.stability.floquet import (
    exponent_differences,
    floquet,
    monodromy,
    state_permutation,
    symmetry_residual,
)
from whirlmb.stability.integrators import (
    INTEGRATORS,
    FixedStepIntegrator,
    GeneralizedAlpha,
    MonodromyIntegrator,
    expm,
    get_integrator,
    register,
)

FIXED = ["newmark", "newmark-premultiplied", "generalized-alpha", "magnus"]
SECOND_ORDER = ["newmark", "newmark-premultiplied", "generalized-alpha"]


def relative(a, b) -> float:
    return la.norm(a - b, 2) / la.norm(b, 2)


def growth(multipliers, period) -> float:
    """max Re γ = max ln|ρ| / T (1/s)."""
    return float(np.max(np.log(np.abs(multipliers))) / period)


def max_growth(matrix, period) -> float:
    return growth(np.linalg.eigvals(matrix), period)


# ---------------------------------------------------------------- registry


def test_registry_names_orders_and_contract():
    assert set(INTEGRATORS) == {
        "newmark",
        "newmark-premultiplied",
        "generalized-alpha",
        "rk45",
        "dop853",
        "magnus",
    }
    orders = {name: integrator.order for name, integrator in INTEGRATORS.items()}
    assert orders == {
        "newmark": 2,
        "newmark-premultiplied": 2,
        "generalized-alpha": 2,
        "rk45": 5,
        "dop853": 8,
        "magnus": 4,
    }
    for name, integrator in INTEGRATORS.items():
        assert isinstance(integrator, MonodromyIntegrator) and integrator.name == name
        assert integrator.adaptive == (name in ("rk45", "dop853"))
    assert get_integrator("DOP853") is INTEGRATORS["dop853"]
    custom = GeneralizedAlpha(rho_inf=0.5)
    assert get_integrator(custom) is custom
    assert get_integrator("Radau").adaptive  # any scipy OdeSolver
    with pytest.raises(ValueError, match="unknown integrator"):
        get_integrator("euler")
    with pytest.raises(ValueError):
        GeneralizedAlpha(rho_inf=1.5)


def test_registering_a_new_integrator():
    """The base-class contract: a subclass with ``start``/``step`` is usable by floquet."""

    class ForwardEuler(FixedStepIntegrator):
        name, order = "test-euler", 1

        def start(self, system, t0, h):
            return np.eye(2 * system.size), 0

        def step(self, system, t, h, state):
            return state + h * system.state_matrix(t) @ state, 1

    register(ForwardEuler())
    try:
        system = mathieu(0.25, 0.1)
        result = floquet(system, "test-euler", steps=3200)
        assert result.monodromy.integrator == "test-euler" and result.monodromy.nfev == 3200
        # first order: the Richardson estimate of the half-step rerun ≈ the error
        reference = floquet(system)
        assert abs(result.max_growth - reference.max_growth) < 3 * result.growth_error + 1e-6
    finally:
        del INTEGRATORS["test-euler"]


def test_numpy_expm_matches_scipy():
    """The Padé scaling-and-squaring expm used by Magnus equals scipy.linalg.expm (1e-13)."""
    rng = np.random.default_rng(0)
    for scale in (1e-4, 0.1, 1.0, 5.0, 50.0):
        a = rng.normal(size=(10, 10)) * scale / np.sqrt(10)
        assert relative(expm(a), la.expm(a)) < 1e-13


# ---------------------------------------------------------------- constant coefficients


@pytest.mark.parametrize(
    "name, options",
    [
        ("rk45", dict(rtol=1e-12, atol=1e-14)),
        ("dop853", dict(rtol=1e-12, atol=1e-14)),
        ("magnus", dict(steps=50)),
    ],
)
def test_constant_system_exact_to_1e10(name, options):
    system = constant_system(speed=5.0)
    A, period = system.state_matrix(0.0), system.period
    times = period * np.array([0.0, 0.13, 0.5, 0.77])  # off-grid samples too
    result = INTEGRATORS[name].monodromy(system, 0.0, period, sample_times=times, **options)
    assert relative(result.matrix, la.expm(A * period)) < 1e-10
    assert result.nfev > 0 and result.nsteps > 0
    # samples: dense output (adaptive), or cubic Hermite between steps (Magnus), whose
    # error bound h⁴ max‖Φ⁗‖/384 is ≈ (ω_max h)⁴/384 relative, 6e-6 here
    omega_h = np.max(np.abs(la.eigvals(A))) * period / options.get("steps", np.inf)
    for t, sample in zip(times, result.samples):
        assert relative(sample, la.expm(A * t)) < max(1e-9, 2 * omega_h**4 / 384)


@pytest.mark.parametrize("name", SECOND_ORDER)
def test_constant_system_second_order_schemes(name):
    """Order 2.00 ± 0.02 between 4000 and 8000 steps; error < 1e-6 at 8000; the Richardson
    extrapolation (4Φ₈₀₀₀ − Φ₄₀₀₀)/3 matches expm(AT) to 1e-10."""
    system = constant_system(speed=5.0)
    exact = la.expm(system.state_matrix(0.0) * system.period)
    coarse, fine = (
        INTEGRATORS[name].monodromy(system, 0.0, system.period, steps=s).matrix
        for s in (4000, 8000)
    )
    errors = relative(coarse, exact), relative(fine, exact)
    assert abs(np.log2(errors[0] / errors[1]) - 2.0) < 0.02
    assert errors[1] < 1e-6
    assert relative((4 * fine - coarse) / 3, exact) < 1e-10


def test_newmark_premultiplied_is_the_same_map():
    """Newmark on M q'' + … and on q'' + M⁻¹C q' + … are the same map (time-varying M):
    equal to rounding (1e-11) on the FE ground-resonance model."""
    system = fem_system.periodic_system(hammond_fe(), 26.0)
    a, b = (
        monodromy(system, integrator=n, steps=120, reduced=False).matrix
        for n in ("newmark", "newmark-premultiplied")
    )
    assert relative(a, b) < 1e-11


def test_newmark_v2_is_an_alias_of_newmark_premultiplied(tmp_path):
    """The former name ``newmark-v2`` (any case) still selects the premultiplied Newmark, in
    the library and on the command line; results carry the registry name."""
    scheme = INTEGRATORS["newmark-premultiplied"]
    assert get_integrator("newmark-v2") is scheme and get_integrator("Newmark-V2") is scheme
    assert "newmark-v2" not in INTEGRATORS  # one registry entry per scheme
    system = fem_system.periodic_system(hammond_fe(), 26.0)
    assert floquet(system, "newmark-v2", steps=60).monodromy.integrator == "newmark-premultiplied"
    from whirlmb.cli import main

    out = tmp_path / "out.json"
    assert (
        main(
            [
                "stability",
                str(MODELS / "hammond-rigid.toml"),
                "--speeds",
                "26:26:1",
                "--integrator",
                "newmark-v2",
                "--steps",
                "60",
                "--json",
                str(out),
                "--quiet",
            ]
        )
        == 0
    )
    assert json.loads(out.read_text())["integrator"] == "newmark-premultiplied"


# ---------------------------------------------------------------- Mathieu

MATHIEU = [
    (0.25, 0.1, True),
    (0.15, 0.1, False),
    (0.35, 0.1, False),
    (1.0, 0.5, True),
    (0.9, 0.5, False),
    (1.2, 0.5, False),
]


@pytest.mark.parametrize("name", sorted(INTEGRATORS))
def test_mathieu_classification_every_integrator(name):
    """Unstable points: max Re γ > 1e-3 (growth ≈ ε/2 = 0.05 and 0.023); stable ones on
    the unit circle: |ρ| = 1 within 1e-9, or 5e-6 for generalized-α, whose ρ∞ = 0.9 damps
    by ~1e-6 per period at 200 steps (O((ωh)³) per step; the steps are given: without them
    the default chooses its own from the band)."""
    tolerance = 5e-6 if name == "generalized-alpha" else 1e-9
    for delta, epsilon, unstable in MATHIEU:
        result = floquet(mathieu(delta, epsilon), name, steps=200)
        if unstable:
            assert result.max_growth > 1e-3, (delta, epsilon)
        else:
            np.testing.assert_allclose(np.abs(result.multipliers), 1.0, atol=tolerance)
            assert abs(result.max_growth) < tolerance


# ---------------------------------------------------------------- convergence order

SPEED = 26.0  # rad/s, inside the upper unstable band (max Re γ ≈ 1.851 1/s)
STEPS = {2: [40, 80, 160, 320], 4: [10, 20, 40, 80]}


def ground_resonance(kind: str):
    if kind == "equations":
        return hammond_equations(SPEED)
    return fem_system.periodic_system(hammond_fe(), SPEED)


@cache
def reference_multipliers(kind: str) -> np.ndarray:
    system = ground_resonance(kind)
    result = monodromy(
        system, integrator="dop853", rtol=1e-12, atol=1e-14, reduced=False, samples=1
    )
    return np.linalg.eigvals(result.matrix)


@cache
def measured_errors(kind: str, name: str):
    system = ground_resonance(kind)
    reference = reference_multipliers(kind)
    steps = STEPS[INTEGRATORS[name].order]
    errors = []
    for count in steps:
        result = monodromy(system, integrator=name, steps=count, reduced=False, samples=1)
        errors.append(
            np.max(exponent_differences(np.linalg.eigvals(result.matrix), reference, system.period))
        )
    return np.array(steps), np.array(errors)


@pytest.mark.parametrize("kind", ["equations", "fe"])
@pytest.mark.parametrize("name", FIXED)
def test_convergence_order_ground_resonance(kind, name):
    """Slope of log(max |Δγ|) vs log(steps) = −order within 0.1 (measured: −1.999 for the
    second-order schemes, −3.993 for Magnus); the finest run is within 2e-4 1/s (second
    order, 320 steps) or 1e-6 1/s (Magnus, 80 steps) of the reference."""
    steps, errors = measured_errors(kind, name)
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    order = INTEGRATORS[name].order
    assert abs(slope + order) < 0.1, f"{name} on {kind}: slope {slope:.3f}"
    assert errors[-1] < (2e-4 if order == 2 else 1e-6)


@pytest.mark.parametrize("rho_inf", [0.0, 0.5, 1.0])
def test_generalized_alpha_second_order_for_any_rho(rho_inf):
    """Chung–Hulbert parameters with M, C, K all at t_{n+1−α_f}: second order for every
    ρ∞ (slope −2 within 0.1; measured −1.970, −1.995, −1.999) on the rigid model."""
    system = hammond_equations(SPEED)
    reference = reference_multipliers("equations")
    steps = np.array(STEPS[2])
    errors = [
        np.max(
            exponent_differences(
                np.linalg.eigvals(
                    monodromy(
                        system,
                        integrator=GeneralizedAlpha(rho_inf),
                        steps=int(count),
                        reduced=False,
                        samples=1,
                    ).matrix
                ),
                reference,
                system.period,
            )
        )
        for count in steps
    ]
    assert abs(np.polyfit(np.log(steps), np.log(errors), 1)[0] + 2) < 0.1


def test_fe_and_equations_converge_to_the_same_multipliers():
    """The rigid-link FE model and the equations model: same exponents (1e-9 1/s)."""
    fe, eq = reference_multipliers("fe"), reference_multipliers("equations")
    assert np.max(exponent_differences(fe, eq, ground_resonance("fe").period)) < 1e-9


def thesis_newmark(system, steps):
    """Thesis eq. 1.32, Φ ← H₁(t_{n+1})⁻¹ H₀(t_n) Φ with state [q, q']."""
    n, h = system.size, system.period / steps
    beta, gamma = 0.25, 0.5
    phi = np.eye(2 * n)
    for k in range(steps):
        M0, C0, K0 = system.matrices(k * h)
        M1, C1, K1 = system.matrices((k + 1) * h)
        H1 = np.block(
            [[M1 + h * h * beta * K1, beta * h * h * C1], [gamma * h * K1, M1 + gamma * h * C1]]
        )
        H0 = np.block(
            [
                [M0 - h * h * (0.5 - beta) * K0, h * M0 - (0.5 - beta) * h * h * C0],
                [-(1 - gamma) * h * K0, M0 - (1 - gamma) * h * C0],
            ]
        )
        phi = np.linalg.solve(H1, H0 @ phi)
    return phi


def test_thesis_newmark_converges_to_a_different_system():
    """Eq. 1.32 with M(t_n) in H₀ and M(t_{n+1}) in H₁ solves (Mq)' = Mv, (Mv)' = −Cv − Kq:
    on the rigid model at 26 rad/s it converges (800 steps: 1e-3) to that system's
    max Re γ ≈ 1.124 1/s instead of 1.851, while the registry's Newmark (time-varying M
    only on the acceleration) is within 1e-4 of the true value."""
    system = hammond_equations(SPEED)
    n, period = system.size, system.period
    rate = derivative_coefficients(system.mass, system.speed)

    def modified(t, y):
        M, C, K = system.matrices(t)
        dM = np.tensordot(harmonic_weights(system.speed * t), rate, 1)
        A = np.block(
            [
                [-np.linalg.solve(M, dM), np.eye(n)],
                [-np.linalg.solve(M, K), -np.linalg.solve(M, C + dM)],
            ]
        )
        return (A @ y.reshape(2 * n, 2 * n)).ravel()

    wrong_system = (
        solve_ivp(
            modified, (0.0, period), np.eye(2 * n).ravel(), method="DOP853", rtol=1e-11, atol=1e-13
        )
        .y[:, -1]
        .reshape(2 * n, 2 * n)
    )
    wrong = max_growth(wrong_system, period)
    true = growth(reference_multipliers("equations"), period)
    assert abs(wrong - 1.1236) < 1e-3 and abs(true - 1.8513) < 1e-4
    for steps in (200, 800):
        assert abs(max_growth(thesis_newmark(system, steps), period) - wrong) < 1e-3
    correct = max_growth(monodromy(system, integrator="newmark", steps=800).matrix, period)
    assert abs(correct - true) < 1e-4


# ---------------------------------------------------------------- self-checks


def test_step_error_estimate_fixed_step():
    """Richardson estimate of the half-step rerun: within a factor 1.5 of the true error
    of max Re γ (asymptotic regime), and flagged unconverged at 40 steps."""
    system = hammond_equations(SPEED)
    true = growth(reference_multipliers("equations"), system.period)
    result = floquet(system, "newmark", steps=160, reduced=False)
    actual = abs(result.max_growth - true)
    assert actual / 1.5 < result.growth_error < actual * 1.5
    assert result.step_error >= result.growth_error
    assert result.check_nfev > 0 and result.nfev == result.monodromy.nfev + result.check_nfev
    coarse = floquet(system, "newmark", steps=40)
    assert not coarse.converged and any("increase steps" in w for w in coarse.warnings)


def test_step_error_estimate_adaptive_is_conservative():
    """DOP853 at rtol 1e-10: the rtol×100 rerun bounds the actual error; converged."""
    system = hammond_equations(SPEED)
    true = growth(reference_multipliers("equations"), system.period)
    result = floquet(system)
    assert abs(result.max_growth - true) <= result.growth_error + 1e-12
    assert result.step_error < 1e-6 and result.converged and result.warnings == ()


# ---------------------------------------------------------------- T/N reduction


def symmetric_systems():
    return {
        "equations": hammond_equations(SPEED),
        "equations-3": hammond_equations(SPEED, blades=3, c_b=2000.0, c_x=3e4, c_y=1e4),
        "fe": fem_system.periodic_system(hammond_fe(), SPEED),
        "fe-damped": fem_system.periodic_system(
            hammond_fe(c_b=[4067.5] * 4, c_x=5e4, c_y=2.5e4), SPEED
        ),
    }


@pytest.mark.parametrize("kind", ["equations", "equations-3", "fe", "fe-damped"])
def test_symmetry_holds(kind):
    """A(t + T/N) = P A(t) Pᵀ (1e-13 relative) at several t, hub DOFs fixed by P."""
    system = symmetric_systems()[kind]
    assert system.permutation is not None and system.blades > 1
    assert list(system.permutation[:2]) == [0, 1]
    P = state_permutation(system)
    for t in np.linspace(0.0, system.period, 7):
        assert symmetry_residual(system, P, t) < 1e-13


@pytest.mark.parametrize("kind", ["equations", "equations-3", "fe", "fe-damped"])
def test_reduction_same_multipliers_fewer_evaluations(kind):
    """Same multipliers (1e-9) and samples (1e-8) as the full period; DOP853 needs fewer
    than 1/(0.6 N) of the evaluations, fixed-step schemes exactly N× fewer steps."""
    system = symmetric_systems()[kind]
    N = system.blades
    full = floquet(system, reduced=False)
    part = floquet(system)
    assert part.monodromy.reduction == N and full.monodromy.reduction == 1
    cost = np.abs(full.multipliers[:, None] - part.multipliers[None, :])
    assert np.max(np.min(cost, axis=1)) < 1e-9
    assert relative(part.monodromy.matrix, full.monodromy.matrix) < 1e-9
    np.testing.assert_allclose(
        part.monodromy.samples,
        full.monodromy.samples,
        atol=1e-8 * np.max(np.abs(full.monodromy.samples)),
    )
    np.testing.assert_allclose(
        np.sort(part.exponents.real), np.sort(full.exponents.real), atol=1e-9
    )
    assert full.monodromy.nfev > 0.6 * N * part.monodromy.nfev
    fixed_full = monodromy(system, integrator="magnus", steps=96, reduced=False)
    fixed_part = monodromy(system, integrator="magnus", steps=96)
    assert fixed_full.nsteps == N * fixed_part.nsteps
    assert fixed_full.nfev >= 0.95 * N * fixed_part.nfev
    assert relative(fixed_part.matrix, fixed_full.matrix) < 1e-9


def test_reduction_refused_without_symmetry():
    """Dissimilar blades: no permutation, full period. A wrong permutation is detected by
    the built-in check and the full period is integrated, with a warning."""
    dissimilar = hammond_equations(SPEED, **ONE_DAMPER_OFF)
    assert dissimilar.permutation is None
    assert floquet(dissimilar).monodromy.reduction == 1
    system = hammond_equations(SPEED)
    wrong = dataclasses.replace(system, permutation=np.array([0, 1, 5, 2, 3, 4]))
    result = floquet(wrong)
    assert result.monodromy.reduction == 1
    assert any("T/N reduction skipped" in w for w in result.warnings)
    np.testing.assert_allclose(result.max_growth, floquet(system).max_growth, rtol=1e-9)
