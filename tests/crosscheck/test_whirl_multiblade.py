"""crosscheck.whirl.multiblade_modes: the Exudyn cross-check of the rotating shaft with four
flexible blades (thesis §3.4.2, studies/models/rotating-shaft.toml): full coupling,
stationary beams (the shaft, clamped at both ends) and flexible blades on the moving,
tilting hub.

Reference: the FE model's Coleman (multi-blade) transform — exact here (isotropic shaft,
identical blades; its exponents equal Floquet's modulo Ω, tests/stability/test_coleman.py
``test_isotropic_floquet_coleman_rotating_frame_agree``). A Floquet period integration of
this stiff model (shaft axial modes ~1e5 rad/s) takes minutes (Magnus, 200 steps: 240 s)
and is not used. The simulated response is put into the same multi-blade coordinates, where
it is time-invariant, and identified by DMD.

Meshes: 8 elements per blade (the file's 4 are coarse for the linear geometrically exact
beam), the file's 10 shaft elements, on both sides. The two discretisations converge from
opposite sides (linear geometrically exact beam from above, cubic Hermite from below; the
Exudyn beam is also shear-deformable with bending rotary inertia, ~1e-3 lower for these
L/h = 20 blades): at 8 elements they differ by up to 3e-3 (docs/crosscheck.md has 4, 8 and
16 elements), hence the 6e-3 tolerance on the rotating-frame frequency scale ``max(ω, Ω)``.
"""

import numpy as np
import pytest

from crosscheck.whirl import multiblade_modes
from tests.helpers import model_data, model_from

BLADE_ELEMENTS = 8
TOLERANCE = 6e-3


def shaft_model(elements=BLADE_ELEMENTS):
    data = model_data("rotating-shaft.toml")
    data["rotors"][0]["beams"][0]["elements"] = elements
    return model_from(data)


@pytest.fixture(scope="module", params=[50.0, 100.0, 200.0])
def modes(request):
    return multiblade_modes(
        shaft_model(), request.param, step=5e-4, duration=0.5, max_frequency=500.0
    )


def strong(result, share=0.3):
    return [i for i, a in enumerate(result.amplitudes) if a > share]


def test_first_flap_and_lag_modes_match_the_fe(modes):
    """The collective, regressive and progressive first flap and lag modes (six distinct
    FE eigenvalues) are found, each within 6e-3 of max(ω, Ω)."""
    keep = strong(modes)
    matched = {round(float(modes.reference[i].imag), 6) for i in keep}
    assert len(matched) >= 6, (modes.speed, sorted(matched))
    for i in keep:
        error = abs(modes.simulated[i].imag - modes.reference[i].imag)
        scale = max(modes.reference[i].imag, modes.speed)
        assert error < TOLERANCE * scale, (modes.speed, modes.simulated[i], modes.reference[i])


def test_undamped_modes_stay_neutral(modes):
    """Undamped: FE |Re| tiny, simulated |Re| below 0.02 1/s (generalized-α ρ∞ = 0.9 damps
    these modes by ~1e-4 1/s; the rest is identification noise over 0.5 s)."""
    keep = strong(modes)
    assert np.all(np.abs(modes.reference[keep].real) < 1e-2)
    assert np.all(np.abs(modes.simulated[keep].real) < 2e-2), modes.simulated[keep]


def test_json_records_the_exudyn_version(modes):
    data = modes.to_dict()
    assert data["exudyn_version"] and data["command"] == "crosscheck-multiblade"
