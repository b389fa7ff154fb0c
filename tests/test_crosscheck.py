"""Exudyn cross-check: nonlinear multibody simulation against the Floquet / FE analysis.

References: Hammond's rigid-blade ground resonance (thesis Table 3.1, REFERENCE_VALUES.md
"Helicopter ground resonance"; studies/models/hammond-rigid.toml) through
``floquet(periodic_system(model, Ω))``, and the rotating cantilever
(studies/models/rotating-blade.toml, REFERENCE_VALUES.md "Rotating uniform cantilever")
through ``fixed_hub_system(model).poles(Ω)``. Tolerances are the issue's: growth within
10 % at unstable speeds, decaying or neutral at stable ones, flap/lag within 2 %, Jacobi
energy within 1 %. Measured agreement is far better (docs/crosscheck.md): growth to ~1e-4
relative, frequencies to 0.2 %, energy to 0.06 %.
"""

import json
import math

import numpy as np
import pytest

from crosscheck.builder import UnsupportedModel, build
from crosscheck.compare import (CrosscheckResult, blade_frequencies, default_perturbation,
                                run_crosscheck)
from crosscheck.plot import plot_crosscheck
from crosscheck.simulate import drive_angle, energy, simulate
from tests.helpers import model_data, model_from
from whirlmb.errors import ModelError
from whirlmb.model import load_model

pytestmark = pytest.mark.filterwarnings("error::DeprecationWarning")

HAMMOND = "studies/models/hammond-rigid.toml"
BLADE = "studies/models/rotating-blade.toml"
BLADE_SCALE = 13.993          # sqrt(EI/(m L⁴)) of the rod, rad/s (model file header)


def hammond(c_b=None, S_b=281.1, c_x=0.0, c_y=0.0, M=(8026.6, 3283.6)):
    """The shipped Hammond model with edited parameters (as tests/test_ground_resonance)."""
    data = model_data("hammond-rigid.toml")
    rotor = data["rotors"][0]
    e, m_b, I_b = 0.3048, 94.9, 1084.7
    rotor["nodes"]["cg"] = [e + S_b / m_b, 0.0, 0.0]
    rotor["masses"][0]["inertia"] = [0.0, 0.0, I_b - m_b * (S_b / m_b) ** 2]
    data["masses"][0]["m"] = [M[0], M[1], 0.0]
    data["springs"][0]["c"] = [c_x, c_y, 0.0, 0.0, 0.0, 0.0]
    if c_b is not None:
        rotor["roots"][0]["c"] = [[c] for c in c_b]
    return model_from(data)


@pytest.fixture(scope="module")
def thesis_model():
    return load_model(HAMMOND)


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
        f"{result.floquet_max_growth:.5f} 1/s")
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


def test_two_stage_support():
    """Generality of the builder: hub on a spring to a second massive node (two-node
    Cartesian spring with a rest length) on a spring to an anchor; Floquet 1.1857 1/s at
    20 rad/s, agreement within 10 % (measured 1e-5)."""
    data = model_data("hammond-rigid.toml")
    data["nodes"].update({"base": [0.0, -1.0, 0.0], "anchor": [0.5, -2.0, 0.0]})
    data["masses"].append({"node": "base", "m": [2000.0, 2000.0, 0.0]})
    data["springs"] = [{"nodes": ["hub", "base"], "k": [2.0e6, 1.5e6, 0, 0, 0, 0]},
                       {"nodes": ["base", "anchor"], "k": [3.0e6, 3.0e6, 0, 0, 0, 0]}]
    data["supports"] += [{"node": "base", "fix": ["z", "rx", "ry", "rz"]},
                         {"node": "anchor", "fix": "all"}]
    result = run_crosscheck(model_from(data), 20.0)
    assert result.labels[:4] == ("hub.x", "hub.y", "base.x", "base.y")
    assert result.floquet_max_growth > 1.0
    assert result.relative_difference < 0.10


def test_rotor_about_the_x_axis():
    """The same rotor spinning about x (blades along y, lag hinge about x, hub free in y, z):
    Exudyn's axes are then a cyclic permutation of the model's; same growth as about z."""
    data = model_data("hammond-rigid.toml")
    data["masses"][0]["m"] = [0.0, 8026.6, 3283.6]
    data["springs"][0]["k"] = [0.0, 1240481.08, 1240481.08, 0.0, 0.0, 0.0]
    data["supports"][0]["fix"] = ["x", "rx", "ry", "rz"]
    rotor = data["rotors"][0]
    rotor["axis"] = [1.0, 0.0, 0.0]
    rotor["nodes"] = {"hinge": [0.0, 0.3048, 0.0], "cg": [0.0, 3.2668, 0.0]}
    rotor["masses"][0]["inertia"] = [252.1, 0.0, 0.0]
    rotor["roots"][0]["hinge"] = ["rx"]
    result = run_crosscheck(model_from(data), 26.0, revolutions=6)
    assert result.floquet_max_growth == pytest.approx(1.8513, abs=1e-4)
    assert result.relative_difference < 0.10


# --- energy ---------------------------------------------------------------------------
def test_jacobi_energy_of_an_undamped_stable_case_is_conserved():
    """With a prescribed spin the drive works on the blades, so kinetic + potential energy
    is not conserved; the Jacobi integral J = T + V − Ω L_z is, exactly, when the hub is
    isotropic (M_x = M_y; Hammond's rotor, stable at 10 rad/s). The perturbation's share,
    J(t) − J_steady(t) (the unperturbed run removes the O(h²) constraint drift of the
    index-2 solver), stays within 1 % over 10 revolutions (measured 0.06 %), and T + V does
    vary by far more than that share."""
    model = hammond(M=(8026.6, 8026.6))
    speed, step = 10.0, 1e-3
    duration = 10 * 2 * np.pi / speed
    steady = build(model, speed, perturbation={})
    reference = energy(steady, simulate(steady, duration, step))
    system = build(model, speed, perturbation=default_perturbation(model, 1e-2))
    history = simulate(system, duration, step)
    result = energy(system, history)
    share = result.jacobi - reference.jacobi
    assert share[0] > 0.5
    assert np.ptp(share) < 0.01 * share[0], f"J varied by {np.ptp(share) / share[0]:.2%}"
    mechanical = result.kinetic + result.potential - reference.kinetic - reference.potential
    assert np.ptp(mechanical) > 10 * share[0]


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


# --- result, output and scope -------------------------------------------------------------
def test_result_json_version_and_rotor_turns(result_26):
    """The JSON has MODEL_FORMAT.md's keys and the Exudyn version; the rotor turned."""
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


def test_drive_turns_at_the_prescribed_speed(thesis_model):
    system = build(thesis_model, 26.0, perturbation={"hub.x": 1e-3})
    history = simulate(system, 0.5, 1e-3)
    angle = drive_angle(system, history, system.drives[0])
    np.testing.assert_allclose(angle, 26.0 * history.time, atol=1e-9)
    assert angle[-1] > 12.9


def test_quiet_and_headless(thesis_model, capfd, tmp_path):
    """Nothing is printed, neither by Python nor by Exudyn's C++ core (capfd sees both), and
    no window opens: the figure is drawn on matplotlib's Agg canvas, without pyplot."""
    result = run_crosscheck(thesis_model, 26.0, revolutions=3)
    figure = plot_crosscheck(result, tmp_path / "crosscheck.png")
    assert (tmp_path / "crosscheck.png").stat().st_size > 1000
    assert figure.canvas.__class__.__name__ == "FigureCanvasAgg"
    captured = capfd.readouterr()
    assert captured.out == "" and captured.err == ""


def _massless_hub_tilt(data):
    data["supports"][0]["fix"] = ["z"]
    data["springs"][0]["k"] = [1e6, 1e6, 0.0, 1e6, 1e6, 0.0]


def _modal_damping(data):
    data["damping"] = {"ratio": 0.01, "modes": 2}


def _anisotropic_blade_mass(data):
    data["rotors"][0]["masses"][0]["m"] = [94.9, 94.9, 0.0]


def _stationary_rigid_link(data):
    data["nodes"]["base"] = [0.0, 0.0, -1.0]
    data["masses"].append({"node": "base", "m": 100.0})
    data["rigid"] = [{"from": "hub", "to": "base"}]
    data["supports"].append({"node": "base", "fix": ["z"]})


@pytest.mark.parametrize("edit, key", [(_massless_hub_tilt, "nodes.hub"),
                                       (_stationary_rigid_link, "rigid[1].to"),
                                       (_modal_damping, "damping"),
                                       (_anisotropic_blade_mass, "rotors[1].masses[1].m")])
def test_unsupported_models_are_refused(edit, key):
    """Free hub rotations without inertia under a partially coupled rotor (nothing holds
    them), a support on a stationary rigid-link slave, modal damping, direction-dependent blade mass: one clear
    ModelError naming the key."""
    data = model_data("hammond-rigid.toml")
    edit(data)
    with pytest.raises(UnsupportedModel) as error:
        build(model_from(data), 20.0)
    assert isinstance(error.value, ModelError)
    assert error.value.key == key
    assert "not supported by the Exudyn cross-check" in str(error.value)


def test_non_finite_values_become_null():
    result = CrosscheckResult(
        model="m", speed=1.0, floquet_max_growth=0.0, simulated_growth=math.nan,
        uncertainty=math.inf, envelope_growth=math.nan, envelope_uncertainty=math.nan,
        frequencies=(), floquet_exponents=np.zeros(0), simulated_exponents=np.zeros(0),
        exudyn_version="x", solver="trapezoidal", step=1e-3, duration=1.0,
        sample_interval=0.1, fit_residual=0.0, perturbation={}, labels=(),
        time=np.zeros(0), response=np.zeros((0, 0)))
    data = json.loads(json.dumps(result.to_dict()))
    assert data["simulated_growth"] is None and data["uncertainty"] is None
