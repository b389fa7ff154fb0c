"""The system builders of fem/system.py: rest, fixed-hub, stationary and periodic systems.

References: the parallel-axis theorem, the tilt frequency of a rigid rotor at rest, the
Hammond model's one rotor period, and the identity Tᵀ A T of the constraint projection.
"""

import numpy as np
import pytest
import scipy.sparse as sp

from fem import system
from fem.assembly import StructureError
from tests.helpers import model_data, model_from
from tests.models import pivot_rotor


def test_rotors_at_different_speeds_are_refused():
    """Floquet needs one period: rotors with different nominal speeds get a clear error
    naming the second rotor's speed."""
    data = model_data("hammond-rigid.toml")
    second = dict(data["rotors"][0], name="tail", speed=100.0)
    data["rotors"].append(second)
    with pytest.raises(StructureError) as error:
        system.periodic_system(model_from(data), 30.0)
    assert error.value.key == "rotors[2].speed"


def test_rigid_link_gives_the_hub_the_inertia_of_the_offset_mass():
    """A point mass m hung at offset d from a hub whose translations are fixed: on the hub's
    rotations the stationary system's mass is the point's inertia tensor m (|d|² I − d dᵀ)
    (parallel-axis theorem), and the slave has no coordinates of its own."""
    m, d = 2.0, np.array([0.5, 0.2, -0.1])
    model = model_from(
        {
            "model": {"name": "offset-mass"},
            "nodes": {"hub": [0.0, 0.0, 0.0], "tip": list(d)},
            "supports": [{"node": "hub", "fix": ["x", "y", "z"]}],
            "masses": [{"node": "tip", "m": m}],
            "rigid": [{"from": "hub", "to": "tip"}],
        }
    )
    stationary = system.stationary_system(model)
    assert stationary.labels == ("hub.rx", "hub.ry", "hub.rz")
    np.testing.assert_allclose(
        stationary.mass, m * (d @ d * np.eye(3) - np.outer(d, d)), rtol=1e-13, atol=1e-15
    )


def test_rotor_at_rest_tilts_with_its_diametral_inertia():
    """The pivot rotor (tests.models.pivot_rotor: N masses m at radius r, height h) at rest:
    both tilt frequencies are sqrt(k / I_d), I_d = N m r²/2 + N m h² (blades placed at their
    azimuths and attached to the hub, 1e-10)."""
    blades, m, radius, height, k = 4, 2.0, 0.5, 0.3, 5000.0
    rest = system.rest_system(pivot_rotor(blades=blades, m=m, radius=radius, height=height, k=k))
    assert rest.labels == ("pivot.rx", "pivot.ry")
    I_d = blades * m * radius**2 / 2 + blades * m * height**2
    np.testing.assert_allclose(2 * np.pi * rest.modes().frequency_hz, np.sqrt(k / I_d), rtol=1e-10)


def test_fixed_hub_system_needs_a_fully_supported_hub():
    """Hammond's rotor sits on a moving hub: the fixed-hub (rotating-frame) system is refused
    naming the rotor's hub key; with the hub fully supported it is built on the one lag
    coordinate of the blade."""
    data = model_data("hammond-rigid.toml")
    model = model_from(data)
    assert not system.hub_is_fixed(model, model.rotors[0])
    with pytest.raises(StructureError, match="not fully supported") as error:
        system.fixed_hub_system(model)
    assert error.value.key == "rotors[1].hub"
    data["supports"][0]["fix"] = "all"
    assert system.fixed_hub_system(model_from(data)).labels == ("hinge.rz",)  # the lag hinge


def test_project_is_a_congruence():
    """project(T, A) = Tᵀ A T for dense and sparse T: a skew A stays skew."""
    rng = np.random.default_rng(4)
    T = rng.normal(size=(6, 3))
    a = rng.normal(size=(6, 6))
    skew = a - a.T
    projected = system.project(sp.csr_matrix(T), skew)
    np.testing.assert_allclose(projected, T.T @ skew @ T, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(projected, -projected.T, atol=1e-13)
    np.testing.assert_allclose(system.project(T, sp.csr_matrix(a)), T.T @ a @ T, rtol=1e-13)
