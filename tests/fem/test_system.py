"""The system builders of fem/system.py: rest, fixed-hub, stationary and periodic systems.

References: closed forms of spring–mass systems, the Hammond model's one rotor period, and
the identity Tᵀ A T of the constraint projection.
"""

import pytest

from fem import system
from fem.assembly import StructureError
from tests.helpers import model_data, model_from


def test_rotors_at_different_speeds_are_refused():
    """Floquet needs one period: rotors with different nominal speeds get a clear error
    naming the second rotor's speed."""
    data = model_data("hammond-rigid.toml")
    second = dict(data["rotors"][0], name="tail", speed=100.0)
    data["rotors"].append(second)
    with pytest.raises(StructureError) as error:
        system.periodic_system(model_from(data), 30.0)
    assert error.value.key == "rotors[2].speed"
