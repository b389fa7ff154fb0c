"""Exudyn cross-check of the full (tilting-hub) coupling: the gyroscopic rigid rotor on a
pivot against the analytic whirl frequencies and the FE / Floquet analysis.

References: REFERENCE_VALUES.md "Gyroscopic rigid rotor on a pivot" — whirl frequencies
solve ``I_d ω² ∓ I_p Ω ω − k = 0`` — with the pivot model of tests/test_coupling.py (four
2 kg masses at radius 0.5 m, height 0.3 m, tilt springs 5000 N m/rad: I_p = 2 kg m²,
I_d = 1.72 kg m² about the pivot). The issue asks for 1 %; the simulation is held to the
trapezoidal rule's own period error, ``ω_h = (2/h) arctan(ω h / 2)``, within 1e-5.
"""

import math

import numpy as np
import pytest

from crosscheck.compare import run_crosscheck
from crosscheck.identify import fold_frequency
from crosscheck.whirl import whirl_frequencies
from fem import system
from tests.test_coupling import pivot_rotor
from whirlmb.stability.floquet import floquet

BLADES, MASS, RADIUS, HEIGHT, K = 4, 2.0, 0.5, 0.3, 5000.0
I_P = BLADES * MASS * RADIUS ** 2
I_D = BLADES * MASS * RADIUS ** 2 / 2 + BLADES * MASS * HEIGHT ** 2


def analytic(speed, I_d=I_D):
    """Backward and forward whirl frequencies (rad/s), ascending (REFERENCE_VALUES.md)."""
    return np.sort(np.abs(np.roots([I_d, -I_P * speed, -K])))


def trapezoidal(frequency, step):
    """The frequency the trapezoidal rule (Newmark β = ¼, γ = ½) reproduces at ``step``."""
    return 2.0 / step * np.arctan(frequency * step / 2.0)


@pytest.fixture(scope="module", params=[50.0, 100.0])
def whirl(request):
    return whirl_frequencies(pivot_rotor(), request.param)


def test_whirl_frequencies_match_the_analytic_solution(whirl):
    exact = analytic(whirl.speed)
    np.testing.assert_allclose(whirl.fe, exact, rtol=1e-9, err_msg="FE against analytic")
    np.testing.assert_allclose(whirl.simulated, exact, rtol=1e-2,
                               err_msg="Exudyn against REFERENCE_VALUES.md (issue: 1 %)")
    np.testing.assert_allclose(whirl.simulated, trapezoidal(exact, whirl.step), rtol=1e-5,
                               err_msg="Exudyn against the trapezoidal rule's period error")
    assert max(whirl.uncertainty) < 1e-6 * max(exact)


def test_no_numerical_damping(whirl):
    """Undamped and the trapezoidal rule is non-dissipative: |Re γ| < 1e-7 ω."""
    assert np.all(np.abs(whirl.growth) < 1e-7 * np.asarray(whirl.fe))


def test_whirl_frequencies_match_floquet_modulo_speed(whirl):
    """Floquet exponents are defined modulo Ω: folded, each simulated frequency has a
    Floquet partner within the step's period error (1e-4 ω)."""
    exponents = floquet(system.periodic_system(pivot_rotor(), whirl.speed)).exponents
    assert np.max(np.abs(exponents.real)) < 1e-8
    folded = fold_frequency(np.asarray(exponents).imag, whirl.speed)
    for w in whirl.simulated:
        nearest = np.min(np.abs(folded - fold_frequency(w, whirl.speed)))
        assert nearest < 2e-4 * w, (w, nearest)


def test_json_records_the_exudyn_version(whirl):
    data = whirl.to_dict()
    assert data["exudyn_version"] and data["command"] == "crosscheck-whirl"
    assert len(data["simulated"]) == 2


def test_hub_inertia_adds_to_the_diametral_inertia():
    """A rotary inertia of 0.7 kg m² on the pivot node (a rigid stationary node) adds to I_d."""
    result = whirl_frequencies(pivot_rotor(hub_inertia=0.7), 60.0)
    exact = analytic(60.0, I_D + 0.7)
    np.testing.assert_allclose(result.simulated, trapezoidal(exact, result.step), rtol=1e-5)


def test_partial_coupling_tilt_is_the_bare_hub():
    """Partial coupling: the rotor frame does not tilt, the hub tilts alone at sqrt(k/I_hub)
    at any speed (tests/test_coupling.py's FE statement, here in the simulation)."""
    result = whirl_frequencies(pivot_rotor("partial", hub_inertia=0.7), 100.0)
    exact = np.sqrt(K / 0.7)
    np.testing.assert_allclose(result.fe, exact, rtol=1e-10)
    np.testing.assert_allclose(result.simulated, trapezoidal(exact, result.step), rtol=1e-5)


def test_run_crosscheck_on_the_pivot_is_neutral():
    """The stroboscopic cross-check on the tilting hub: Floquet growth 0, simulated ≈ 0; the
    drive turns at Ω relative to the tilting hub frame (checked inside simulate)."""
    result = run_crosscheck(pivot_rotor(), 80.0, revolutions=20, step=2.5e-4)
    assert abs(result.floquet_max_growth) < 1e-8
    assert abs(result.simulated_growth) < 1e-4 and result.uncertainty < 1e-4
    assert not math.isnan(result.simulated_growth)


@pytest.mark.parametrize("hub_inertia", [0.0, 0.7])
def test_jacobi_integral_of_the_tilting_rotor_is_conserved(hub_inertia):
    """Undamped, stable: with the spin prescribed relative to the tilting hub, the Jacobi
    integral of the tilt coordinates, J = T + V − Ω L (L: the rotor's angular momentum
    about its current, tilted axis; = T₂ − T₀ + V for this axisymmetric rotor), is
    conserved while T + V is not. The perturbation's share (the unperturbed run removes the
    constraint drift) stays within 1e-4 over 10 revolutions (measured 5e-7): the
    trapezoidal rule adds no damping."""
    from crosscheck.builder import build
    from crosscheck.compare import default_perturbation
    from crosscheck.simulate import energy, simulate
    model = pivot_rotor(hub_inertia=hub_inertia)
    speed, step = 100.0, 2.5e-4
    duration = 10 * 2 * np.pi / speed
    steady = build(model, speed, perturbation={})
    reference = energy(steady, simulate(steady, duration, step))
    system = build(model, speed, perturbation=default_perturbation(model, 0.1))
    result = energy(system, simulate(system, duration, step))
    share = result.jacobi - reference.jacobi
    assert share[0] > 0.01
    assert np.ptp(share) < 1e-4 * share[0], f"J varied by {np.ptp(share) / share[0]:.2e}"
    mechanical = result.kinetic + result.potential - reference.kinetic - reference.potential
    assert np.ptp(mechanical) > share[0]
