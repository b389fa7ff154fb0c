"""A component's inertia as weighted points (fem/inertia.py) against the rigid-body values of
the model data (total mass, first moment, polar inertia: sums by hand) and against the
assembled mass matrix of fem.assembly (a second route: element mass matrices)."""

import numpy as np

from fem import system
from fem.inertia import mass_points
from tests.helpers import model_data, model_from

LENGTH, CG, GYRATION = 1.0, (0.003, -0.002), 0.004  # m: the cantilever, its section offsets
TIP_MASS, TIP_INERTIA = (2.0, 3.0, 4.0), (0.1, 0.2, 0.3)  # kg, kg m²


def offset_cantilever():
    """The shipped cantilever (along x, local y = global y) with its mass centre off the
    elastic axis, a torsional radius of gyration and a lumped mass with inertia at the tip."""
    data = model_data("cantilever.toml")
    data["sections"]["bar"]["cg_offset"] = list(CG)
    data["sections"]["bar"]["mass_radius_of_gyration"] = GYRATION
    data["masses"] = [{"node": "tip", "m": list(TIP_MASS), "inertia": list(TIP_INERTIA)}]
    model = model_from(data)
    return model, system.stationary_component(model)


def test_points_carry_the_mass_its_centre_and_the_torsional_inertia():
    """Beam points: Σ W = μ L I, Σ W r = μ L (L/2, c_y, c_z), Σ J = μ ρ_g² L x̂x̂ᵀ (the Gauss
    weights integrate a uniform line exactly); the lumped mass: diag(m) at the tip and its
    inertia diag(I)."""
    model, component = offset_cantilever()
    mu = model.sections["bar"].mass_per_length
    (beam_t, lumped_t), (beam_r, lumped_r) = mass_points(component)
    np.testing.assert_allclose(beam_t.weight.sum(axis=0), mu * LENGTH * np.eye(3), rtol=1e-13)
    first_moment = np.einsum("pij,pj->i", beam_t.weight, beam_t.position)
    np.testing.assert_allclose(
        first_moment, mu * LENGTH * np.array([LENGTH / 2, *CG]), rtol=1e-12, atol=1e-15
    )
    polar = np.zeros((3, 3))
    polar[0, 0] = mu * GYRATION**2 * LENGTH
    np.testing.assert_allclose(beam_r.weight.sum(axis=0), polar, rtol=1e-12, atol=1e-18)
    assert lumped_t.count == lumped_r.count == 1
    np.testing.assert_array_equal(lumped_t.weight[0], np.diag(TIP_MASS))
    np.testing.assert_array_equal(lumped_r.weight[0], np.diag(TIP_INERTIA))
    np.testing.assert_array_equal(lumped_t.position[0], model.nodes["tip"])


def test_points_reproduce_the_assembled_mass_matrix():
    """Σ Nᵀ W N over all points, translational and rotational, at their DOFs = the mass
    matrix assembled from the element matrices and lumped blocks (1e-12 of its largest
    entry): the kinetic energy of the points is the structure's."""
    _, component = offset_cantilever()
    size = component.size
    total = np.zeros((size, size))
    translational, rotational = mass_points(component)
    for group in translational + rotational:
        assert group.maps.shape[2] == group.dofs.shape[1]
        for W, N, dofs in zip(group.weight, group.maps, group.dofs):
            total[np.ix_(dofs, dofs)] += N.T @ W @ N
    reference = component.mass.toarray()
    np.testing.assert_allclose(total, reference, atol=1e-12 * np.abs(reference).max())


def test_a_component_without_beams_has_only_lumped_points():
    """Hammond's blade (a rigid link and a lumped mass, no beam): one translational and one
    rotational group, the blade's 94.9 kg and 252.1 kg m² (thesis Table 3.1)."""
    model = model_from(model_data("hammond-rigid.toml"))
    translational, rotational = mass_points(system.blade_component(model, 0))
    assert len(translational) == len(rotational) == 1
    np.testing.assert_allclose(np.trace(translational[0].weight[0]), 3 * 94.9)
    np.testing.assert_allclose(rotational[0].weight[0][2, 2], 252.1)
