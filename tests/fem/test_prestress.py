"""Prestress (fem/prestress.py): the static centrifugal solve, the beams' axial forces and
the geometric stiffness of beams and rigid links, against closed forms."""

import numpy as np
import pytest

from fem import prestress, system
from fem.assembly import StructureError
from tests.helpers import model_data, model_from


def test_rigid_blade_lag_frequency_from_link_prestress():
    """docs/contract/reference-values.md (Hammond blade): on a fixed hub, no lag spring, the rotating-frame
    lag frequency is Ω sqrt(e S_b / I_b); all of it comes from the rigid link's geometric
    stiffness minus the centrifugal softening, and the free hinge must not break the
    prestress solve. Tolerance 1e-4 (S_b = m_b·d from the file's rounded cg position)."""
    data = model_data("hammond-rigid.toml")
    data["supports"][0]["fix"] = "all"
    rs = system.fixed_hub_system(model_from(data))
    e, m_b, I_b = 0.3048, 94.9, 1084.7
    S_b = m_b * (3.2668 - e)
    for speed in (10.0, 31.42):
        omega = np.max(rs.poles(speed).values.imag)
        np.testing.assert_allclose(omega, speed * np.sqrt(e * S_b / I_b), rtol=1e-4)


def test_static_solve_on_the_complement_of_a_mechanism():
    """K SPD: the solution of K q = f (numpy.linalg.solve). K singular (a free DOF) with a load
    that does not drive it: the minimum-norm solution (the pseudo-inverse's, 1e-10). A load
    along the mechanism is refused naming the key; no load gives zero."""
    rng = np.random.default_rng(8)
    a = rng.normal(size=(4, 4))
    K = a @ a.T + 4 * np.eye(4)
    f = rng.normal(size=4)
    np.testing.assert_allclose(prestress.static_solve(K, f), np.linalg.solve(K, f), rtol=1e-12)
    singular = np.zeros((5, 5))
    singular[:4, :4] = K  # DOF 5: neither stiffness nor load
    load = np.append(f, 0.0)
    q = prestress.static_solve(singular, load)
    np.testing.assert_allclose(q, np.linalg.pinv(singular) @ load, rtol=1e-10, atol=1e-14)
    with pytest.raises(StructureError, match="mechanism") as error:
        prestress.static_solve(singular, np.append(f, 1.0), key="rotors[1]")
    assert error.value.key == "rotors[1]"
    np.testing.assert_array_equal(prestress.static_solve(K, np.zeros(4)), np.zeros(4))


def test_axial_force_of_a_spinning_bar():
    """The rotating rod (rotating-blade.toml: root on the axis, length L) under its unit-speed
    centrifugal load μ r: N(r) = μ (L² − r²) / 2 at both ends of every element (exact at the
    nodes for linear axial elements, 1e-9 of the root force)."""
    model = model_from(model_data("rotating-blade.toml"))
    blade = system.blade_model(model)
    q0 = prestress.static_solve(blade.stiffness, blade.centrifugal)
    force_1, force_2 = prestress.beam_axial_forces(blade.component, blade.transform @ q0)
    e = blade.component.elements
    mu, length = model.sections["rod"].mass_per_length, model.rotors[0].nodes["tip"][0]
    r1, r2 = (blade.component.positions[n][:, 0] for n in (e.node1, e.node2))
    root = mu * length**2 / 2
    np.testing.assert_allclose(force_1, mu * (length**2 - r1**2) / 2, atol=1e-9 * root)
    np.testing.assert_allclose(force_2, mu * (length**2 - r2**2) / 2, atol=1e-9 * root)
