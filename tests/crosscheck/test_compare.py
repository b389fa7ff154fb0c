"""crosscheck.compare: run_crosscheck against the Floquet / FE analysis, blade_frequencies,
and the result's JSON.

References: Hammond's rigid-blade ground resonance (thesis Table 3.1,
docs/contract/reference-values.md "Helicopter ground resonance"; studies/models/hammond-rigid.toml)
through ``floquet(periodic_system(model, Ω))``, and the rotating cantilever
(studies/models/rotating-blade.toml, docs/contract/reference-values.md "Rotating uniform
cantilever") through ``fixed_hub_system(model).poles(Ω)``. Tolerances are the issue's: growth within
10 % at unstable speeds, decaying or neutral at stable ones, flap/lag within 2 %. Measured
agreement is far better (docs/crosscheck.md): growth to ~1e-4 relative, frequencies to
0.2 %.
"""

import json
import math

import numpy as np
import pytest

from crosscheck.compare import (
    CrosscheckResult,
    blade_frequencies,
    reference_exponents,
    run_crosscheck,
)
from tests.crosscheck.models import BLADE, BLADE_SCALE, hammond
from tests.models import pivot_rotor
from whirlmb.model import load_model

pytestmark = pytest.mark.filterwarnings("error::DeprecationWarning")


@pytest.fixture(scope="module")
def result_26(thesis_model):
    return run_crosscheck(thesis_model, 26.0)


# --- rigid-blade ground resonance -----------------------------------------------------
@pytest.mark.parametrize("speed", [17.0, 26.0, 31.0])
def test_unstable_growth_matches_floquet(thesis_model, speed, result_26):
    """Undamped thesis parameters inside both unstable bands (Floquet 0.934, 1.851, 0.937
    1/s): the identified growth within 10 % (measured: 6e-5, 8e-5, 2e-3 relative at 1 ms),
    and the Floquet rate inside the identification's own error bar widened ×20."""
    result = result_26 if speed == 26.0 else run_crosscheck(thesis_model, speed)
    assert result.floquet_max_growth > 0.5
    assert result.relative_difference < 0.10, (
        f"Ω = {speed}: Exudyn {result.simulated_growth:.5f} vs Floquet "
        f"{result.floquet_max_growth:.5f} 1/s"
    )
    assert result.uncertainty < 1e-3
    assert abs(result.difference) < 20 * result.uncertainty + 5e-3 * result.floquet_max_growth


@pytest.mark.parametrize("speed", [10.0, 38.0])
def test_stable_speeds_are_neutral(thesis_model, speed):
    """Undamped and stable (Floquet |ρ| = 1): no identified mode grows (growth < 0.01 1/s,
    measured 2e-5 and 1e-4), and the response stays of the size of the perturbation."""
    result = run_crosscheck(thesis_model, speed)
    assert abs(result.floquet_max_growth) < 1e-6
    assert result.simulated_growth < 0.01
    hinge = np.abs(result.response[:, 2:]).max()
    assert hinge < 1e-2, f"hinge angles grew to {hinge:.3g} rad"


def test_frequencies_match_floquet_modulo_speed(result_26):
    """The identified modes carry the Floquet frequencies (both folded modulo Ω into
    [0, Ω/2]): the dominant (unstable) mode to 1e-3 rad/s, every significant one to 0.02."""
    dominant = result_26.frequencies[0]
    assert dominant.amplitude == 1.0
    assert abs(dominant.simulated_growth - dominant.floquet_growth) < 1e-3
    assert abs(dominant.simulated_frequency - dominant.floquet_frequency) < 1e-3
    for mode in result_26.frequencies:
        if mode.amplitude > 0.05:
            assert abs(mode.simulated_frequency - mode.floquet_frequency) < 0.02, mode


def test_damped_rotor_identical_blades(thesis_model):
    """Lag dampers of 4067.5 N m s/rad on all blades, thesis parameters otherwise, at 26 rad/s
    (still unstable: Floquet 1.1745 1/s): agreement within 10 % (measured 1e-4)."""
    result = run_crosscheck(hammond(c_b=[4067.5] * 4), 26.0)
    assert result.floquet_max_growth > 1.0
    assert result.relative_difference < 0.10


def test_one_lag_damper_inoperative():
    """Hammond's headline case (S_b = 289.1, hub dampers, blade 4 undamped) at 26 rad/s:
    dissimilar blades, so one sample per revolution over 30 revolutions; Floquet 0.3186 1/s,
    agreement within 10 % (measured 1e-4)."""
    model = hammond(c_b=[4067.5, 4067.5, 4067.5, 0.0], S_b=289.1, c_x=51078.7, c_y=25539.3)
    result = run_crosscheck(model, 26.0)
    assert result.sample_interval == pytest.approx(2 * np.pi / 26.0)
    assert result.floquet_max_growth > 0.1
    assert result.relative_difference < 0.10


def test_step_convergence_near_band_edge(thesis_model):
    """Near the upper edge of the second band (Ω = 31.5, Floquet 0.543 1/s) the error falls
    with the step at second order: 5 ms is visibly off (measured −4.8 %), 1 ms within 1 %."""
    coarse = run_crosscheck(thesis_model, 31.5, step=5e-3)
    fine = run_crosscheck(thesis_model, 31.5, step=1e-3)
    assert abs(fine.difference) < 0.01 * fine.floquet_max_growth
    assert abs(coarse.difference) > 5 * abs(fine.difference)


# --- full coupling ----------------------------------------------------------------------
def test_run_crosscheck_on_the_pivot_is_neutral():
    """The stroboscopic cross-check on the tilting hub: Floquet growth 0, simulated ≈ 0; the
    drive turns at Ω relative to the tilting hub frame (checked inside simulate)."""
    result = run_crosscheck(pivot_rotor(), 80.0, revolutions=20, step=2.5e-4)
    assert abs(result.floquet_max_growth) < 1e-8
    assert abs(result.simulated_growth) < 1e-4 and result.uncertainty < 1e-4
    assert not math.isnan(result.simulated_growth)


# --- flexible blade ---------------------------------------------------------------------
@pytest.mark.parametrize("lam", [1, 3, 5])
def test_flexible_blade_flap_and_lag(lam):
    """Rotating cantilever, 16 geometrically exact beam elements on a fixed hub, λ = Ω /
    13.993 rad/s: rotating-frame first flap and lag frequencies from the simulation
    (Coriolis coupling included) within 2 % of the FE model's (measured ≤ 0.09 % flap,
    ≤ 0.21 % lag; both meshes converge to the same values, docs/crosscheck.md)."""
    model = load_model(BLADE)
    result = blade_frequencies(model, lam * BLADE_SCALE)
    assert result.flap == pytest.approx(result.fe_flap, rel=0.02)
    assert result.lag == pytest.approx(result.fe_lag, rel=0.02)
    assert result.flap_uncertainty < 1e-3 * result.flap
    assert result.lag_uncertainty < 1e-3 * result.lag
    assert result.lag < result.flap, "lag below flap once the blade spins"


def test_flexible_blade_is_neutral():
    """run_crosscheck on the fixed-hub blade (time-invariant in the rotating frame, so the
    reference is the fixed-hub LTI analysis): no growing mode."""
    result = run_crosscheck(load_model(BLADE), 3 * BLADE_SCALE, revolutions=4)
    assert result.reference == "fixed-hub-lti"
    assert result.solver == "generalized-alpha"
    assert abs(result.floquet_max_growth) < 1e-6
    assert result.simulated_growth < 0.05


# --- reference -----------------------------------------------------------------------------
def test_reference_defaults_to_the_exact_method_on_a_moving_hub(thesis_model):
    """Hammond's hub moves and its four blades are identical: the default reference is the
    exact Coleman system, its largest growth at 26 rad/s the thesis's 1.8513 1/s, as
    Floquet's (named, or implied by Floquet options); with one damper inoperative (Coleman
    not exact) it is the default Floquet path; "none" gives no exponents."""
    exponents, method = reference_exponents(thesis_model, 26.0)
    assert method == "coleman"
    assert np.max(exponents.real) == pytest.approx(1.8513, abs=1e-4)
    floquet, method = reference_exponents(thesis_model, 26.0, {"rtol": 1e-10, "atol": 1e-12})
    assert method == "floquet"
    assert np.max(floquet.real) == pytest.approx(np.max(exponents.real), abs=1e-6)
    one_off = hammond(c_b=[4067.5, 4067.5, 4067.5, 0.0])
    _, method = reference_exponents(one_off, 26.0)
    assert method == "default-floquet"
    none, method = reference_exponents(thesis_model, 26.0, method="none")
    assert method == "none" and len(none) == 0


def test_reference_refuses_what_it_cannot_compute(thesis_model):
    """A fixed-hub reference has no aerodynamic loads, an unknown method is named, and
    dissimilar blades (one lag damper inoperative) have no exact Coleman system: ValueError
    each."""
    with pytest.raises(ValueError, match="fixed-hub reference has no aerodynamic loads"):
        reference_exponents(load_model(BLADE), 3 * BLADE_SCALE, velocity=10.0)
    with pytest.raises(ValueError, match="reference 'magic'"):
        reference_exponents(thesis_model, 26.0, method="magic")
    with pytest.raises(ValueError, match="leaves periodic terms"):
        reference_exponents(hammond(c_b=[4067.5, 4067.5, 4067.5, 0.0]), 26.0, method="coleman")


def test_default_floquet_reference_is_the_stability_default_path(thesis_model):
    """``reference="default-floquet"``: the exponents of ``run_stability(model, [Ω],
    "floquet")`` (the default path), the full Floquet's growth within its error estimate;
    no aerodynamic loads (ValueError with an airspeed)."""
    from whirlmb.analysis import run_stability

    exponents, method = reference_exponents(thesis_model, 26.0, method="default-floquet")
    (point,) = run_stability(thesis_model, [26.0], "floquet").points
    assert method == "default-floquet"
    np.testing.assert_array_equal(exponents, point.exponents)
    assert np.max(exponents.real) == pytest.approx(1.8513, abs=1e-4)
    with pytest.raises(ValueError, match="default-floquet reference has no aerodynamic loads"):
        reference_exponents(thesis_model, 26.0, method="default-floquet", velocity=10.0)


# --- result and output ------------------------------------------------------------------
def test_result_json_version_and_rotor_turns(result_26):
    """The JSON has docs/contract/model-format.md's keys and the Exudyn version; the rotor
    turned."""
    import exudyn

    data = json.loads(json.dumps(result_26.to_dict()))
    for key in ("speed", "floquet_max_growth", "simulated_growth"):
        assert key in data
    assert data["exudyn_version"] == exudyn.__version__ == result_26.exudyn_version
    assert data["command"] == "crosscheck" and data["speed"] == 26.0
    assert isinstance(result_26, CrosscheckResult)
    assert result_26.time.shape[0] == result_26.response.shape[0]
    history = json.loads(json.dumps(result_26.to_dict(history=True)))["history"]
    assert len(history["time"]) == len(result_26.time)


def test_non_finite_values_become_null():
    result = CrosscheckResult(
        model="m",
        speed=1.0,
        floquet_max_growth=0.0,
        simulated_growth=math.nan,
        uncertainty=math.inf,
        envelope_growth=math.nan,
        envelope_uncertainty=math.nan,
        frequencies=(),
        floquet_exponents=np.zeros(0),
        simulated_exponents=np.zeros(0),
        exudyn_version="x",
        solver="trapezoidal",
        step=1e-3,
        duration=1.0,
        sample_interval=0.1,
        fit_residual=0.0,
        perturbation={},
        labels=(),
        time=np.zeros(0),
        response=np.zeros((0, 0)),
    )
    data = json.loads(json.dumps(result.to_dict()))
    assert data["simulated_growth"] is None and data["uncertainty"] is None
