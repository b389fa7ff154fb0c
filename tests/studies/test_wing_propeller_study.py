"""Full coupling on the thesis's rotating shaft (§3.4.2) and wing–propeller (§4.3) models,
against analytic properties and a second method (studies/rotating_shaft.py,
studies/wing_propeller.py)."""

import numpy as np
import pytest

from fem import system
from studies import rotating_shaft, wing_propeller
from whirlmb.campbell import run_campbell
from whirlmb.model import load_model
from whirlmb.stability.coleman import coleman, floquet_residual
from whirlmb.stability.floquet import floquet


@pytest.fixture(scope="module")
def shaft():
    return load_model(rotating_shaft.MODEL)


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


def test_wing_propeller_rigid_limit_matches_gyroscopic_formula():
    """Stiff wing and blades: the nacelle–rotor whirl frequencies solve
    I_d ω² ∓ I_p Ω ω − k = 0 (REFERENCE_VALUES.md, gyroscopic rigid rotor on a pivot),
    with I_d and I_p of the model's masses."""
    model = wing_propeller.model_variant("full", stiff=True)
    diametral, polar = wing_propeller.model_inertia(model)
    speeds = [0.0, 400.0, 600.0]
    campbell = run_campbell(model, speeds, "coleman", count=4)
    for i, speed in enumerate(speeds):
        fe = np.sort(2 * np.pi * campbell.frequency_hz[i])[:2]
        analytic = wing_propeller.rigid_mount_whirl(speed, diametral, polar)
        np.testing.assert_allclose(fe, analytic, rtol=1e-3, err_msg=f"Ω = {speed}")
        if speed > 0:
            assert campbell.whirl[i][int(np.argmin(campbell.frequency_hz[i]))] == "BW"


def test_partial_coupling_loses_the_gyroscopic_splitting():
    """Partial coupling (the thesis's choice) cannot carry the hub's rotations to the rotor:
    the mount pair does not move with speed, while full coupling splits it."""
    speeds = [400.0, 600.0]
    partial = run_campbell(wing_propeller.model_variant("partial"), speeds, "coleman", count=6)
    full = run_campbell(wing_propeller.model_variant("full"), speeds, "coleman", count=6)
    p0, p1 = (np.array(wing_propeller.mount_modes(partial, i)) for i in range(2))
    f0, f1 = (np.array(wing_propeller.mount_modes(full, i)) for i in range(2))
    np.testing.assert_allclose(p1, p0, rtol=1e-4)
    assert f1[0] < f0[0] and f1[1] > f0[1]
    assert (f1[1] - f1[0]) - (f0[1] - f0[0]) > 5.0  # rad/s over 200 rad/s
