"""whirlmb.aero.aero_terms: the aerodynamic matrices of a model, strips plus propellers, on
the unreduced stationary DOFs (the sum of the two independent builders)."""

import numpy as np

from fem.system import stationary_component
from tests.helpers import model_data, model_from
from tests.models import goland
from whirlmb.aero import aero_terms
from whirlmb.aero.strips import quasi_steady_matrices


def test_aero_terms_add_strips_and_propellers():
    """aero_terms = quasi-steady strips + propeller matrices (wing-propeller.toml), on the
    same unreduced stationary DOFs; a strips-only model gives the strips alone."""
    from whirlmb.aero.propeller import propeller_matrices

    model = model_from(model_data("wing-propeller.toml"))
    total = aero_terms(model, 60.0, 500.0)
    strips = quasi_steady_matrices(model, 60.0)
    propeller = propeller_matrices(model, 60.0, 500.0)
    for t, s, p in zip(total, strips, propeller):
        assert t.shape == (stationary_component(model).size,) * 2
        np.testing.assert_allclose(t, s + p, rtol=1e-14, atol=0.0)
    assert np.abs(propeller[2]).max() > 0 and np.abs(strips[2]).max() > 0
    alone = aero_terms(goland(), 60.0, 0.0)
    for t, s in zip(alone, quasi_steady_matrices(goland(), 60.0)):
        np.testing.assert_array_equal(t, s)
