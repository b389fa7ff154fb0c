"""The wing–propeller study (studies/wing_propeller.py, thesis §4.3): full coupling on its
model variants against the gyroscopic rigid rotor on a pivot (docs/contract/reference-values.md,
whirlmb.reference_models.rigid_rotor_whirl) and against partial coupling."""

import numpy as np

from studies import wing_propeller
from whirlmb.campbell import run_campbell
from whirlmb.reference_models import rigid_rotor_whirl


def test_wing_propeller_rigid_limit_matches_gyroscopic_formula():
    """Stiff wing and blades: the nacelle–rotor whirl frequencies solve
    I_d ω² ∓ I_p Ω ω − k = 0 (docs/contract/reference-values.md, gyroscopic rigid rotor on a pivot),
    with I_d and I_p of the model's masses."""
    model = wing_propeller.model_variant("full", stiff=True)
    diametral, polar = wing_propeller.model_inertia(model)
    speeds = [0.0, 400.0, 600.0]
    campbell = run_campbell(model, speeds, "coleman", count=4)
    for i, speed in enumerate(speeds):
        fe = np.sort(2 * np.pi * campbell.frequency_hz[i])[:2]
        analytic = rigid_rotor_whirl(speed, diametral, polar, wing_propeller.MOUNT_STIFFNESS)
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
