"""crosscheck.perturbation: the default initial velocities of a cross-check on FE labels."""

import numpy as np
import pytest

from crosscheck.perturbation import (
    DEFAULT_AMPLITUDE,
    blade_directions,
    blade_pattern_perturbation,
    cantilever_perturbation,
    default_perturbation,
)
from tests.crosscheck.models import BLADE
from tests.models import pivot_rotor
from whirlmb.model import load_model

pytestmark = pytest.mark.filterwarnings("error::DeprecationWarning")


def test_default_perturbation_kicks_every_free_coordinate(thesis_model):
    """Each free stationary coordinate and each released hinge of blade 1, at 1e-3."""
    assert default_perturbation(thesis_model) == {
        "hub.x": DEFAULT_AMPLITUDE,
        "hub.y": DEFAULT_AMPLITUDE,
        "main[1].hinge.rz": DEFAULT_AMPLITUDE,
    }
    assert default_perturbation(pivot_rotor(), 0.1) == {"pivot.rx": 0.1, "pivot.ry": 0.1}


def test_cantilever_shape_of_a_flexible_blade():
    """Blade 1 of the rotating rod (along x, spin about z): flap z and lag y velocities
    a φ(s), φ = s²(3 − s)/2 (a at the tip), section rates a φ'(s)/L (x × (z + y)); the root
    is not kicked. It is the whole default perturbation of a blade on a fixed hub."""
    model = load_model(BLADE)
    tip, flap, lag = blade_directions(model, model.rotors[0])
    assert tip == "tip"
    np.testing.assert_array_equal(flap, [0.0, 0.0, 1.0])
    np.testing.assert_allclose(lag, [0.0, 1.0, 0.0])
    kick = cantilever_perturbation(model, 0, 1e-3)
    L = 1.5525
    assert kick["blade[1].tip.y"] == pytest.approx(1e-3)
    assert kick["blade[1].tip.z"] == pytest.approx(1e-3)
    assert kick["blade[1].tip.rz"] == pytest.approx(1.5e-3 / L)
    assert kick["blade[1].tip.ry"] == pytest.approx(-1.5e-3 / L)
    assert not any(label.startswith("blade[1].root.") for label in kick)
    assert default_perturbation(model) == kick


def test_blade_pattern_weights_each_blade():
    """Blade k gets the cantilever kick of blade 1 times weights[k]; weight 0: no entry."""
    model = load_model("studies/models/rotating-shaft.toml")
    rotor = model.rotors[0]
    base = cantilever_perturbation(model, 0, 1e-2)
    pattern = blade_pattern_perturbation(model, [1.0, 0.0, 2.0, 0.5])
    prefix = f"{rotor.name}[1]."
    for label, value in base.items():
        tail = label[len(prefix) :]
        assert pattern[f"{rotor.name}[1].{tail}"] == value
        assert f"{rotor.name}[2].{tail}" not in pattern
        assert pattern[f"{rotor.name}[3].{tail}"] == 2.0 * value
        assert pattern[f"{rotor.name}[4].{tail}"] == 0.5 * value
