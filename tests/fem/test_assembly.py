"""Meshing and sparse assembly of one component (fem/assembly.py) against hand-built dense
sums, the rigid-body mass of the model data and the forces of a two-node spring."""

import pickle

import numpy as np
import pytest

from fem import system
from fem.assembly import (
    StructureError,
    mesh_beams,
    point_mass_blocks,
    scatter,
    scatter_vector,
    spring_blocks,
)
from tests.helpers import model_data, model_from, random_rotation


def test_mesh_names_and_places_the_intermediate_nodes():
    """A beam of 4 elements from root to tip: nodes "<beam>:1" … ":3" equally spaced, the
    elements chained root → 1 → 2 → 3 → tip, each of length L/4."""
    model = model_from(model_data("cantilever.toml"))
    beam = model.beams[0]
    beams = [type(beam)(beam.start, beam.end, beam.section, 4, beam.up, beam.name)]
    names, positions, elements = mesh_beams(dict(model.nodes), beams, model.sections)
    assert names == ("root", "tip", "cantilever:1", "cantilever:2", "cantilever:3")
    np.testing.assert_allclose(positions[2:, 0], [0.25, 0.5, 0.75])
    assert list(zip(elements.node1, elements.node2)) == [(0, 2), (2, 3), (3, 4), (4, 1)]
    np.testing.assert_allclose(elements.length, 0.25, rtol=1e-15)


def test_scatter_sums_overlapping_blocks():
    """scatter / scatter_vector = a dense loop that adds each element block at its DOFs."""
    rng = np.random.default_rng(5)
    dofs = np.array([[0, 1, 2], [2, 3, 4], [4, 0, 5]])
    blocks, vectors = rng.normal(size=(3, 3, 3)), rng.normal(size=(3, 3))
    dense, dense_vector = np.zeros((6, 6)), np.zeros(6)
    for block, vector, index in zip(blocks, vectors, dofs):
        dense[np.ix_(index, index)] += block
        dense_vector[index] += vector
    np.testing.assert_allclose(scatter(blocks, dofs, 6).toarray(), dense, rtol=1e-15)
    np.testing.assert_allclose(scatter_vector(vectors, dofs, 6), dense_vector, rtol=1e-15)


def test_point_mass_in_a_rotated_frame_keeps_its_principal_values():
    """A lumped mass diagonal in a rotated frame: the block is symmetric with eigenvalues
    the masses (kg) and the inertias (kg m²), and along a frame axis it is that axis' value."""
    frame = random_rotation(11)
    block = point_mass_blocks([1.0, 2.0, 3.0], [0.4, 0.5, 0.6], frame)
    np.testing.assert_array_equal(block[:3, 3:], 0.0)
    np.testing.assert_allclose(block, block.T, atol=1e-15)
    np.testing.assert_allclose(np.linalg.eigvalsh(block[:3, :3]), [1.0, 2.0, 3.0], rtol=1e-13)
    np.testing.assert_allclose(np.linalg.eigvalsh(block[3:, 3:]), [0.4, 0.5, 0.6], rtol=1e-13)
    np.testing.assert_allclose(frame[1] @ block[:3, :3] @ frame[1], 2.0, rtol=1e-13)


def test_spring_between_two_nodes_pulls_them_together():
    """f_a = k (u_a − u_b) = −f_b per DOF; the damper likewise with velocities."""
    k, c = np.arange(1.0, 7.0), np.arange(10.0, 16.0)
    stiffness, damping = spring_blocks(k, c)
    u_a, u_b = np.random.default_rng(2).normal(size=(2, 6))
    force = stiffness @ np.concatenate([u_a, u_b])
    np.testing.assert_allclose(force[:6], k * (u_a - u_b), rtol=1e-14)
    np.testing.assert_allclose(force[6:], -k * (u_a - u_b), rtol=1e-14)
    np.testing.assert_allclose((damping @ np.concatenate([u_a, u_b]))[:6], c * (u_a - u_b))


def test_rigid_translation_of_the_component_carries_its_total_mass():
    """uᵀ M u for a unit rigid translation along each axis = ρ A L + the lumped mass in that
    direction (the model data: 7800 kg/m³ × 0.02 × 0.01 m × 1 m, plus 2, 3, 4 kg)."""
    data = model_data("cantilever.toml")
    data["masses"] = [{"node": "tip", "m": [2.0, 3.0, 4.0]}]
    component = system.stationary_component(model_from(data))
    mass = component.mass.toarray()
    for axis, lumped in enumerate((2.0, 3.0, 4.0)):
        u = np.zeros(component.size)
        u[axis::6] = 1.0
        np.testing.assert_allclose(u @ mass @ u, 7800.0 * 0.02 * 0.01 * 1.0 + lumped, rtol=1e-12)


def test_structure_error_pickles_with_its_key():
    """Sweeps send errors back from worker processes: key and reason survive pickling."""
    error = pickle.loads(pickle.dumps(StructureError("nodes.a", "not restrained")))
    assert (error.key, error.reason, str(error)) == (
        "nodes.a",
        "not restrained",
        "nodes.a: not restrained",
    )
    with pytest.raises(ValueError, match="^bad$"):
        raise StructureError("", "bad")
