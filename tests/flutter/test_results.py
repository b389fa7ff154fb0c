"""Flutter results and the modal system of whirlmb/flutter/results.py: the neutral band of
flutter exponents, the JSON layout of docs/contract/model-format.md ("flutter writes {flutter_speed: m/s
or null, flutter_frequency: rad/s or null, points: [{velocity, exponents, max_growth}]}"),
and the modal basis against the structure's own modes."""

import json

import numpy as np
import pytest

from fem import modal, system
from tests.helpers import model_data, model_from
from tests.models import goland
from whirlmb.errors import ModelError
from whirlmb.flutter.results import (
    PERIODIC_TOLERANCE,
    FlutterPoint,
    FlutterResult,
    modal_aeroelastic,
)


def test_flutter_point_neutral_band():
    """Growth below PERIODIC_TOLERANCE × max(|γ|, 1) is neutral: 1e-5 1/s at |γ| = 100 rad/s
    is not unstable, 1e-3 1/s is."""
    assert PERIODIC_TOLERANCE * 100.0 == pytest.approx(1e-4)
    assert not FlutterPoint(50.0, np.array([1e-5 + 100j, -1.0 + 30j])).unstable
    assert FlutterPoint(50.0, np.array([1e-3 + 100j, -1.0 + 30j])).unstable


def test_json_layout():
    """Exponents as [Re, Im] pairs; no flutter in the range is null; the rotor speed is
    "speed"."""
    points = (FlutterPoint(10.0, np.array([-1.0 + 5j])), FlutterPoint(20.0, np.array([-0.5 + 6j])))
    payload = json.loads(json.dumps(FlutterResult("m", "pk", points, None, None).to_dict()))
    assert payload["command"] == "flutter" and payload["speed"] is None
    assert payload["flutter_speed"] is None and payload["flutter_frequency"] is None
    assert payload["velocities"] == [10.0, 20.0]
    assert payload["points"][1] == {
        "velocity": 20.0,
        "exponents": [[-0.5, 6.0]],
        "max_growth": -0.5,
    }


def test_modal_system_is_the_structure_on_its_modes():
    """Modal mass I and stiffness diag ω², ω the stationary structure's lowest undamped
    frequencies (fem.system.stationary_system().modes(), 1e-9); the strip parts on the same
    basis."""
    model = goland(5)
    ae = modal_aeroelastic(model, 6)
    np.testing.assert_allclose(ae.mass, np.eye(6), atol=1e-10)
    stationary = system.stationary_system(model)
    omega = 2 * np.pi * modal.undamped_modes(stationary.mass, stationary.stiffness, 6).frequency_hz
    np.testing.assert_allclose(np.diag(ae.stiffness), omega**2, rtol=1e-9)
    off = ae.stiffness - np.diag(np.diag(ae.stiffness))
    assert np.abs(off).max() < 1e-9 * omega.max() ** 2
    assert ae.strips.mass.shape == (6, 6)


def test_a_structure_that_cannot_be_built_is_a_model_error():
    """A node both supported and linked: a ModelError naming the model's file and the key
    of the link (supports are applied first)."""
    data = model_data("goland.toml")
    data["nodes"]["extra"] = [0.0, 0.5, 0.0]
    data["rigid"] = [{"from": "root", "to": "extra"}]
    data["supports"].append({"node": "extra", "fix": "all"})
    with pytest.raises(ModelError, match="cannot also") as error:
        modal_aeroelastic(model_from(data, "bad.toml"))
    assert (error.value.file, error.value.key) == ("bad.toml", "rigid[1].to")
