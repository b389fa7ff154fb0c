"""The centrifugal load of a spinning bar and its geometric stiffness: Code_Aster SSLV104
(docs/contract/reference-values.md), the analytic axial displacement and thesis Fig. 2.3."""

import numpy as np

from fem import system
from tests.helpers import model_from


def sslv104_model():
    """Code_Aster SSLV104 (docs/contract/reference-values.md): bar 0.04 × 0.04 m, L = 0.5 m along
    (1,1,1)/√3, spin axis (1,0,−1), Ω = 3000 rad/s, clamped on the axis."""
    tip = list(0.5 * np.ones(3) / np.sqrt(3))
    data = {
        "model": {"name": "sslv104"},
        "materials": {"steel": {"E": 2e11, "rho": 7800.0, "nu": 0.0}},
        "sections": {"bar": {"material": "steel", "shape": "rectangle", "b": 0.04, "h": 0.04}},
        "nodes": {"hub": [0.0, 0.0, 0.0]},
        "supports": [{"node": "hub", "fix": "all"}],
        "rotors": [
            {
                "name": "bar",
                "hub": "hub",
                "axis": [1.0, 0.0, -1.0],
                "blades": 1,
                "coupling": "full",
                "speed": 3000.0,
                "nodes": {"root": [0.0, 0.0, 0.0], "tip": tip},
                "beams": [{"from": "root", "to": "tip", "section": "bar", "elements": 20}],
                "roots": [{"node": "root"}],
            }
        ],
    }
    return model_from(data, "sslv104")


def tip_displacement(rs, speed, with_geometric):
    K = rs.stiffness + (speed**2 * rs.geometric if with_geometric else 0.0)
    q = np.linalg.solve(K, speed**2 * rs.centrifugal)
    return np.array([q[rs.labels.index(f"tip.{d}")] for d in "xyz"])


def test_sslv104_tip_displacement():
    """docs/contract/reference-values.md, SSLV104: each global tip component u_r/√3 = ρΩ²L³/(3√3 E)
    = 8.4438e-3 m (Code_Aster 8.4439e-3) within 0.1 %."""
    rs = system.fixed_hub_system(sslv104_model())
    analytic = 7800 * 3000.0**2 * 0.5**3 / (3 * 2e11) / np.sqrt(3)
    np.testing.assert_allclose(
        tip_displacement(rs, 3000.0, False),
        analytic,
        rtol=1e-3,
        err_msg="SSLV104 tip displacement vs analytic (0.1 %)",
    )


def test_sslv104_geometric_stiffness_stiffens():
    """Thesis Fig. 2.3: adding K_g of the centrifugal tension makes the bar stiffer, so the
    displacement is smaller (and still along the bar)."""
    rs = system.fixed_hub_system(sslv104_model())
    plain = tip_displacement(rs, 3000.0, False)
    stiffened = tip_displacement(rs, 3000.0, True)
    assert np.all(stiffened < plain)
    np.testing.assert_allclose(
        stiffened / np.linalg.norm(stiffened), np.ones(3) / np.sqrt(3), atol=1e-9
    )
