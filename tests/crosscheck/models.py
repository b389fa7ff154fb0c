"""Models the cross-check tests share: Hammond's rigid-blade ground resonance (thesis
Table 3.1, docs/contract/reference-values.md "Helicopter ground resonance") with edited parameters,
and the rotating cantilever (docs/contract/reference-values.md "Rotating uniform cantilever")."""

from tests.helpers import model_data, model_from

HAMMOND = "studies/models/hammond-rigid.toml"
BLADE = "studies/models/rotating-blade.toml"
BLADE_SCALE = 13.993  # sqrt(EI/(m L⁴)) of the rod, rad/s (model file header)


def hammond(c_b=None, S_b=281.1, c_x=0.0, c_y=0.0, M=(8026.6, 3283.6)):
    """The shipped Hammond model with edited parameters (as tests/test_ground_resonance)."""
    data = model_data("hammond-rigid.toml")
    rotor = data["rotors"][0]
    e, m_b, I_b = 0.3048, 94.9, 1084.7
    rotor["nodes"]["cg"] = [e + S_b / m_b, 0.0, 0.0]
    rotor["masses"][0]["inertia"] = [0.0, 0.0, I_b - m_b * (S_b / m_b) ** 2]
    data["masses"][0]["m"] = [M[0], M[1], 0.0]
    data["springs"][0]["c"] = [c_x, c_y, 0.0, 0.0, 0.0, 0.0]
    if c_b is not None:
        rotor["roots"][0]["c"] = [[c] for c in c_b]
    return model_from(data)


def hung_mass():
    """Hammond's model (thesis parameters) with 100 kg hung from the hub by a stationary
    rigid link: the slave "base" 1 m below, offset (0.3, 0.2) m sideways."""
    data = model_data("hammond-rigid.toml")
    data["nodes"]["base"] = [0.3, 0.2, -1.0]
    data["masses"].append({"node": "base", "m": 100.0})
    data["rigid"] = [{"from": "hub", "to": "base"}]
    return model_from(data)
