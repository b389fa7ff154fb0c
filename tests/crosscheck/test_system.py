"""crosscheck.system: the record of a built twin — which Exudyn node holds which model
node, the drives, the blades and their frames."""

import numpy as np
import pytest

from crosscheck.builder import build
from crosscheck.system import AXIS_INDEX, DOFS, ExudynSystem, FlexibleBlade, RigidBlade
from fem.rotations import axis_rotation
from tests.crosscheck.models import BLADE
from tests.models import pivot_rotor
from whirlmb.model import load_model

pytestmark = pytest.mark.filterwarnings("error::DeprecationWarning")


def test_coordinate_names_and_axes():
    """DOFS in the FE's order; AXIS_INDEX the axis of each translation and rotation."""
    assert DOFS == ("x", "y", "z", "rx", "ry", "rz")
    assert all(AXIS_INDEX[d] == DOFS.index(d) % 3 for d in DOFS)


def test_hammond_record(thesis_model):
    """Hammond's rotor on its in-plane hub: the hub a point node (its rotations supported)
    with its free x, y, one drive on it (partial coupling: no hub frame node), four rigid
    blades at azimuths 2πk/4 whose frames are the model's blade frames."""
    system = build(thesis_model, 26.0)
    assert isinstance(system, ExudynSystem)
    assert system.speed == 26.0 and system.exudyn_version
    np.testing.assert_array_equal(system.P, np.eye(3))  # spin axis z already
    hub = system.stationary["hub"]
    assert not hub.rigid and hub.free == (0, 1) and hub.rotations == ()
    np.testing.assert_allclose(hub.mass, [8026.6, 3283.6, 0.0])
    drive = system.drive(0)
    assert drive is system.drives[0] and drive.hub == "hub" and drive.frame_node is None
    assert [b.blade for b in system.rigid_blades] == [0, 1, 2, 3]
    assert all(isinstance(b, RigidBlade) and b.hinge == ("rz",) for b in system.rigid_blades)
    assert system.rotor_nodes(0) == [b.node for b in system.rigid_blades]
    for b in system.rigid_blades:
        assert b.azimuth == pytest.approx(np.pi / 2 * b.blade)
        np.testing.assert_allclose(
            system.blade_frame(0, b.blade), axis_rotation([0.0, 0.0, 1.0], b.azimuth), atol=1e-15
        )
    assert len(system.springs) == 1 and system.hinge_springs == []


def test_full_coupling_has_a_tilting_hub_frame():
    """The pivot rotor (free tilts, full coupling): the pivot is a rigid node, its drive has
    the hub frame node that tilts with it."""
    system = build(pivot_rotor(hub_inertia=0.7), 50.0)
    pivot = system.stationary["pivot"]
    assert pivot.rigid and pivot.rotations == (0, 1)
    assert system.drive(0).frame_node is not None
    np.testing.assert_allclose(pivot.inertia, [0.7] * 3)


def test_flexible_blade_record():
    """The rotating cantilever: one flexible blade, its beam nodes in the record (the root
    included), node frames orthonormal."""
    model = load_model(BLADE)
    system = build(model, 20.0)
    (blade,) = system.flexible_blades
    assert isinstance(blade, FlexibleBlade) and blade.root in blade.names
    assert len(blade.nodes) == len(blade.names) == len(blade.positions)
    assert system.rotor_nodes(0) == list(blade.nodes)
    np.testing.assert_allclose(
        np.einsum("nij,nkj->nik", blade.frames, blade.frames),
        np.broadcast_to(np.eye(3), blade.frames.shape),
        atol=1e-12,
    )
