"""crosscheck.whirl: whirl_frequencies of the full (tilting-hub) coupling — the gyroscopic
rigid rotor on a pivot against the analytic whirl frequencies and the FE / Floquet
analysis — and the multi-blade coordinates of the simulated response.

References: docs/contract/reference-values.md "Gyroscopic rigid rotor on a pivot" — whirl
frequencies solve ``I_d ω² ∓ I_p Ω ω − k = 0`` — with the pivot model of tests/models.py
(four 2 kg masses at radius 0.5 m, height 0.3 m, tilt springs 5000 N m/rad: I_p = 2 kg m²,
I_d = 1.72 kg m² about the pivot). The issue asks for 1 %; the simulation is held to the
trapezoidal rule's own period error, ``ω_h = (2/h) arctan(ω h / 2)``, within 1e-5.
"""

import numpy as np
import pytest

from crosscheck.identify import fold_frequency
from crosscheck.whirl import coleman_reference, fe_poles, to_multiblade, whirl_frequencies
from fem import system
from tests.crosscheck.models import hammond
from tests.models import pivot_rotor
from whirlmb.stability.floquet import floquet

BLADES, MASS, RADIUS, HEIGHT, K = 4, 2.0, 0.5, 0.3, 5000.0
I_P = BLADES * MASS * RADIUS**2
I_D = BLADES * MASS * RADIUS**2 / 2 + BLADES * MASS * HEIGHT**2


def analytic(speed, I_d=I_D):
    """Backward and forward whirl frequencies (rad/s), ascending
    (docs/contract/reference-values.md)."""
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
    np.testing.assert_allclose(
        whirl.simulated,
        exact,
        rtol=1e-2,
        err_msg="Exudyn against docs/contract/reference-values.md (issue: 1 %)",
    )
    np.testing.assert_allclose(
        whirl.simulated,
        trapezoidal(exact, whirl.step),
        rtol=1e-5,
        err_msg="Exudyn against the trapezoidal rule's period error",
    )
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
    at any speed (tests/fem/test_coupling.py's FE statement, here in the simulation)."""
    result = whirl_frequencies(pivot_rotor("partial", hub_inertia=0.7), 100.0)
    exact = np.sqrt(K / 0.7)
    np.testing.assert_allclose(result.fe, exact, rtol=1e-10)
    np.testing.assert_allclose(result.simulated, trapezoidal(exact, result.step), rtol=1e-5)


def test_periodic_systems_have_no_whirl_frequencies(thesis_model):
    """Hammond's anisotropic hub (M_x ≠ M_y) makes the system time-periodic: fe_poles
    refuses it; dissimilar blades (one lag damper inoperative) leave periodic terms in the
    Coleman system: coleman_reference refuses them. ValueError, naming the model."""
    with pytest.raises(ValueError, match="time-periodic"):
        fe_poles(thesis_model, 26.0)
    with pytest.raises(ValueError, match="not isotropic"):
        coleman_reference(hammond(c_b=[4067.5, 4067.5, 4067.5, 0.0]), 26.0)


def test_multiblade_coordinates_invert_the_coleman_basis(thesis_model):
    """Blade coordinates made from chosen multi-blade coordinates by the Coleman basis
    ``q_k = Σ_j w_j(ψ_k) y_j`` (collective, cos ψ, sin ψ, differential (−1)^k for N = 4)
    come back as those coordinates; stationary ones pass through unchanged."""
    speed, t = 26.0, np.linspace(0.0, 0.5, 11)
    psi = speed * t[:, None] + 2.0 * np.pi * np.arange(4)[None, :] / 4
    y = {
        "collective": 0.1 + 0 * t,
        "cos1": np.sin(t),
        "sin1": t**2,
        "differential": 0.3 * np.cos(3 * t),
    }
    q = (
        y["collective"][:, None]
        + y["cos1"][:, None] * np.cos(psi)
        + y["sin1"][:, None] * np.sin(psi)
        + y["differential"][:, None] * (-1.0) ** np.arange(4)
    )
    labels = ("hub.x",) + tuple(f"main[{k + 1}].hinge.rz" for k in range(4))
    response = np.column_stack([np.cos(t), q])
    out_labels, values = to_multiblade(labels, response, t, thesis_model, speed)
    assert out_labels == (
        "hub.x",
        "main{collective}.hinge.rz",
        "main{cos1}.hinge.rz",
        "main{sin1}.hinge.rz",
        "main{differential2}.hinge.rz",
    )
    np.testing.assert_array_equal(values[:, 0], np.cos(t))
    for j, kind in enumerate(("collective", "cos1", "sin1", "differential")):
        np.testing.assert_allclose(values[:, j + 1], y[kind], atol=1e-12)
