"""Prestress (fem/prestress.py): the static centrifugal solve, the beams' axial forces and
the geometric stiffness of beams and rigid links, against closed forms."""

import numpy as np

from fem import system
from tests.helpers import model_data, model_from


def test_rigid_blade_lag_frequency_from_link_prestress():
    """REFERENCE_VALUES.md (Hammond blade): on a fixed hub, no lag spring, the rotating-frame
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
