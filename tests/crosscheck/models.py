"""Models the cross-check tests share: Hammond's rigid-blade ground resonance (thesis
Table 3.1, docs/contract/reference-values.md "Helicopter ground resonance") with edited
parameters (``hammond``: tests.models.hammond_fe), the model hung from its hub, and the
rotating cantilever (docs/contract/reference-values.md "Rotating uniform cantilever")."""

from tests.helpers import model_data, model_from
from tests.models import hammond_fe as hammond  # noqa: F401 (the shipped model, edited)

HAMMOND = "studies/models/hammond-rigid.toml"
BLADE = "studies/models/rotating-blade.toml"
BLADE_SCALE = 13.993  # sqrt(EI/(m L⁴)) of the rod, rad/s (model file header)


def hung_mass():
    """Hammond's model (thesis parameters) with 100 kg hung from the hub by a stationary
    rigid link: the slave "base" 1 m below, offset (0.3, 0.2) m sideways."""
    data = model_data("hammond-rigid.toml")
    data["nodes"]["base"] = [0.3, 0.2, -1.0]
    data["masses"].append({"node": "base", "m": 100.0})
    data["rigid"] = [{"from": "hub", "to": "base"}]
    return model_from(data)
