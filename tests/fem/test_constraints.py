"""Constraint elimination (fem/constraints.py) against rigid-body kinematics by hand
(u_s = u_m + θ × d with numpy's cross product), the bookkeeping of reduced coordinates, and
the energy of a rigid link's second-order kinematics under a static force."""

import numpy as np
import pytest

from fem.assembly import StructureError
from fem.constraints import ConstraintBuilder, Link, link_geometric_stiffness
from tests.helpers import random_rotation

RNG = np.random.default_rng(31)


def test_rigid_link_moves_the_slave_as_a_rigid_body():
    """Full coupling: u_s = Qᵀ (u_m + θ_m × d), θ_s = Qᵀ θ_m; partial coupling keeps the
    translations only (no θ × d, rotations not tied)."""
    d, Q = RNG.normal(size=3), random_rotation(3)
    u, theta = RNG.normal(size=(2, 3))
    master = np.concatenate([u, theta])
    slave = Link(0, d, frame=Q).matrix() @ master
    np.testing.assert_allclose(slave[:3], Q.T @ (u + np.cross(theta, d)), rtol=1e-13)
    np.testing.assert_allclose(slave[3:], Q.T @ theta, rtol=1e-13)
    partial = Link(0, d, frame=Q, rotation_coupled=False, tied=(False,) * 3).matrix() @ master
    np.testing.assert_allclose(partial[:3], Q.T @ u, rtol=1e-13)
    np.testing.assert_array_equal(partial[3:], 0.0)


def test_chain_of_links_is_one_rigid_body_and_hinges_get_their_own_column():
    """Nodes a → b → c linked in a chain, a fixed in z: c moves as u_a + θ_a × (d₁ + d₂);
    a hinge released about c's z adds one column, "c.hinge_rz", that moves c's rz alone."""
    builder = ConstraintBuilder(["a", "b", "c"])
    builder.fix(0, [2])
    d1, d2 = np.array([1.0, 0.0, 0.0]), np.array([0.0, 2.0, 0.5])
    builder.link(1, Link(0, d1))
    builder.link(2, Link(1, d2, released=(2,)))
    T, labels, hinges = builder.build()
    assert labels == ("a.x", "a.y", "a.rx", "a.ry", "a.rz", "c.hinge_rz")
    assert hinges == {(2, 2): 5}
    q = RNG.normal(size=6)
    u_a = np.array([q[0], q[1], 0.0])
    theta_a = q[2:5]
    full = T @ q
    np.testing.assert_allclose(full[12:15], u_a + np.cross(theta_a, d1 + d2), rtol=1e-13)
    np.testing.assert_allclose(full[15:], theta_a + np.array([0.0, 0.0, q[5]]), rtol=1e-13)
    np.testing.assert_allclose(full[6:9], u_a + np.cross(theta_a, d1), rtol=1e-13)


def test_contradictory_constraints_are_refused_with_their_key():
    """A linked node cannot be supported, nor follow two masters; links may not close a loop."""
    builder = ConstraintBuilder(["a", "b"])
    builder.link(1, Link(0, np.ones(3), key="rigid[1].to"))
    with pytest.raises(StructureError, match="follows a link") as error:
        builder.fix(1, [0], key="supports[1]")
    assert error.value.key == "supports[1]"
    with pytest.raises(StructureError, match="already follows node 'a'"):
        builder.link(1, Link(0, np.ones(3), key="rigid[2].to"))
    loop = ConstraintBuilder(["a", "b"])
    loop.link(0, Link(1, np.ones(3), key="rigid[1].to"))
    loop.link(1, Link(0, -np.ones(3), key="rigid[2].to"))
    with pytest.raises(StructureError, match="closed loop"):
        loop.build()


def test_link_geometric_stiffness_is_the_energy_of_the_second_order_kinematics():
    """A slave at offset d passing a static force F to its master: ½ θᵀ K_g θ = −F · ½ θ × (θ × d)
    (the work of F on the second-order displacement of the slave), for random θ; a link in
    tension T along d gives T |d| (I − d̂ d̂ᵀ)."""
    d, F = RNG.normal(size=(2, 3))
    Kg = link_geometric_stiffness([(1, d, F)], 12).toarray()
    np.testing.assert_array_equal(Kg[:9], 0.0)
    block = Kg[9:, 9:]
    for theta in RNG.normal(size=(4, 3)):
        work = -F @ (0.5 * np.cross(theta, np.cross(theta, d)))
        np.testing.assert_allclose(0.5 * theta @ block @ theta, work, rtol=1e-12)
    tension, length = 7.0, 2.0
    axis = np.array([0.0, 0.6, 0.8])
    taut = link_geometric_stiffness([(0, length * axis, tension * axis)], 6).toarray()[3:, 3:]
    np.testing.assert_allclose(taut, tension * length * (np.eye(3) - np.outer(axis, axis)))
    assert link_geometric_stiffness([], 6).nnz == 0
