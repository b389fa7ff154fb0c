"""The rotating uniform cantilever (studies/models/rotating-blade.toml): flap and lag
frequencies against the table of docs/contract/reference-values.md "Rotating uniform cantilever"."""

import numpy as np
import pytest

from fem import system
from tests.helpers import direction_fraction, model_data, model_from

ROTATING_TABLE = {  # docs/contract/reference-values.md: λ: (flap 1, flap 2, flap 3, lag 1, lag 2)
    0: (3.5160, 22.0345, 61.6972, 3.5160, 22.0345),
    1: (3.6816, 22.1810, 61.8418, 3.5432, 22.1585),
    2: (4.1373, 22.6149, 62.2732, 3.6218, 22.5263),
    3: (4.7973, 23.3203, 62.9850, 3.7435, 23.1265),
    4: (5.5850, 24.2733, 63.9668, 3.8977, 23.9415),
    5: (6.4495, 25.4461, 65.2050, 4.0739, 24.9500),
    6: (7.3604, 26.8091, 66.6839, 4.2632, 26.1290),
}


def rotating_blade_frequencies(rs, speed, scale):
    """Nondimensional flap (out of plane, z) and lag (in plane) frequencies, ascending."""
    p = rs.poles(speed)
    flap, lag = [], []
    for s, shape in zip(p.values, p.shapes.T):
        if s.imag <= 0:
            continue
        fraction = direction_fraction(shape, rs.labels, ("z", "rx", "ry"))
        (flap if fraction > 0.5 else lag).append(s.imag / scale)
    return np.sort(flap), np.sort(lag)


@pytest.mark.parametrize("lam", sorted(ROTATING_TABLE))
def test_rotating_cantilever_flap_and_lag(lam):
    """docs/contract/reference-values.md rotating uniform cantilever (hub radius 0): flap within 0.3 %,
    lag within 1 % (Hamza-Cherif & Houmat 2004 for flap 1; converged 120-element model)."""
    data = model_data("rotating-blade.toml")
    data["rotors"][0]["beams"][0]["elements"] = 20
    model = model_from(data)
    section = model.sections["rod"]
    length = model.rotors[0].nodes["tip"][0]
    scale = np.sqrt(section.material.E * section.Iy / (section.mass_per_length * length**4))
    rs = system.fixed_hub_system(model)
    flap, lag = rotating_blade_frequencies(rs, lam * scale, scale)
    ref = ROTATING_TABLE[lam]
    np.testing.assert_allclose(flap[:3], ref[:3], rtol=3e-3, err_msg=f"flap, λ = {lam}")
    np.testing.assert_allclose(lag[:2], ref[3:], rtol=1e-2, err_msg=f"lag, λ = {lam}")
    if lam > 0:
        assert lag[0] < flap[0], "lag drops below flap as the speed grows"
