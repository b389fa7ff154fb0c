"""Full coupling on the thesis's rotating shaft (§3.4.2, studies/models/rotating-shaft.toml)
against an analytic property (an undamped gyroscopic system is conservative) and a second
method (Floquet against Coleman's exact eigenpairs)."""

import numpy as np
import pytest

from fem import system
from tests.helpers import MODELS
from whirlmb.model import load_model
from whirlmb.stability.coleman import coleman, floquet_residual
from whirlmb.stability.floquet import floquet


@pytest.fixture(scope="module")
def shaft():
    return load_model(MODELS / "rotating-shaft.toml")


@pytest.mark.parametrize("speed", [100.0, 300.0, 500.0])
def test_shaft_coleman_is_conservative(shaft, speed):
    """Undamped gyroscopic system: every exponent on the imaginary axis (analytic property).
    The unbalanced generalized pencil gave 2e-2 1/s here; the balanced standard form 1e-9."""
    transformed = coleman(system.periodic_system(shaft, speed))
    assert transformed.exact
    assert np.max(np.abs(transformed.exponents.real)) < 1e-6


def test_shaft_floquet_agrees_with_coleman(shaft):
    """Second method: Coleman's eigenpairs are eigenpairs of Floquet's monodromy, with a
    residual that falls as Newmark's second order predicts when the step is halved."""
    ps = system.periodic_system(shaft, 250.0)
    coarse = floquet(ps, integrator="newmark", steps=200, check=False)
    fine = floquet(ps, integrator="newmark", steps=400, check=False)
    transformed = coleman(ps)
    r_coarse = floquet_residual(ps, coarse, 16, transformed)
    r_fine = floquet_residual(ps, fine, 16, transformed)
    assert r_fine < 0.02
    assert 3.0 < r_coarse / r_fine < 5.0, (r_coarse, r_fine)
    assert abs(fine.max_growth) < 1e-6
