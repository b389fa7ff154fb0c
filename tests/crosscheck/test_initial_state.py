"""crosscheck.initial_state: the rotating steady state the simulation starts from, the
perturbation on FE labels, and what is written into the Exudyn nodes."""

import numpy as np
import pytest

from crosscheck.builder import build
from crosscheck.initial_state import blade_handle, centrifugal_deflection, parse_label, steady_state
from tests.crosscheck.models import BLADE, hung_mass
from whirlmb.model import load_model

pytestmark = pytest.mark.filterwarnings("error::DeprecationWarning")


def test_labels_are_parsed_as_the_fe_writes_them():
    assert parse_label("hub.x") == ("stationary", "hub", "x")
    assert parse_label("wing.tip.rz") == ("stationary", "wing.tip", "rz")
    assert parse_label("main[2].hinge.rz") == ("blade", "main", 1, "hinge", "rz")
    for bad in ("hub", "hub.q", ".x"):
        with pytest.raises(ValueError, match="bad coordinate label"):
            parse_label(bad)


def test_steady_state_is_the_rigid_rotation(thesis_model):
    """Hub at rest; every rigid blade node turns with the rotor: ω = Ω e_z, v = ω × r."""
    system = build(thesis_model, 26.0)
    states = steady_state(system)
    assert not np.any(states[system.stationary["hub"].node].velocity)
    for b in system.rigid_blades:
        state = states[b.node]
        np.testing.assert_allclose(state.angular_velocity, [0.0, 0.0, 26.0])
        arm = system.blade_frame(0, b.blade) @ b.root_position
        np.testing.assert_allclose(state.velocity, np.cross([0.0, 0.0, 26.0], arm))
    assert blade_handle(system, "main", 2, "hinge") is system.rigid_blades[2]
    assert blade_handle(system, "main", 2, "cg") is None
    assert blade_handle(system, "tail", 0, "hinge") is None


def test_a_hub_velocity_moves_the_rotor_with_it(thesis_model):
    """ "hub.x" = 0.01 m/s is the hub's initial velocity and adds to every blade node's
    (partial coupling: the rotor frame translates with the hub, it does not tilt)."""
    plain = build(thesis_model, 26.0)
    kicked = build(thesis_model, 26.0, perturbation={"hub.x": 0.01})
    assert kicked.perturbation == {"hub.x": 0.01}

    def velocities(system, node):
        return np.asarray(system.mbs.GetNodeParameter(node, "initialVelocities"))

    hub = kicked.stationary["hub"].node
    np.testing.assert_allclose(velocities(kicked, hub), [0.01, 0.0, 0.0])
    for b, b0 in zip(kicked.rigid_blades, plain.rigid_blades):
        difference = velocities(kicked, b.node) - velocities(plain, b0.node)
        np.testing.assert_allclose(difference, [0.01, 0, 0, 0, 0, 0], atol=1e-15)


@pytest.mark.parametrize(
    "label, message",
    [
        ("hub.z", "not a free stationary DOF"),
        ("main[1].hinge.rx", "not a released hinge rotation"),
        ("main[1].tip.rz", "no such blade node"),
    ],
)
def test_perturbations_of_held_coordinates_are_refused(thesis_model, label, message):
    with pytest.raises(ValueError, match=message):
        build(thesis_model, 26.0, perturbation={label: 1e-3})


def test_rigid_link_slaves_cannot_be_perturbed():
    with pytest.raises(ValueError, match="follows a rigid link"):
        build(hung_mass(), 26.0, perturbation={"base.x": 1e-3})


def test_centrifugal_deflection_is_the_rotating_rods_stretch():
    """The flexible blade's steady state: nothing at rest; at 10 rad/s the tip of the steel
    rod (root at the axis, along x) moves out by the axial stretch of a rotating uniform
    rod, u(L) = ρ Ω² L³ / (3 E) = 4.633e-6 m, and not sideways."""
    model = load_model(BLADE)
    assert not any(centrifugal_deflection(model, 0, 0, 0.0).values())
    q0 = centrifugal_deflection(model, 0, 0, 10.0)
    rho, E, L = 7800.0, 210.0e9, 1.5525
    assert q0["tip.x"] == pytest.approx(rho * 10.0**2 * L**3 / (3.0 * E), rel=1e-3)
    assert max(abs(q0[f"tip.{c}"]) for c in ("y", "z", "rx", "ry", "rz")) < 1e-12
