"""Coleman (multi-blade) coordinates and the all-rotating-frame model
(whirlmb.stability.coleman) against Floquet, a second method on the same periodic system.

References: Coleman & Feingold (NACA TR 1351, 1958): with identical blades on an isotropic
support the multi-blade transformation leaves a time-invariant system, so its eigenvalues
are the Floquet exponents; dissimilar blades leave periodic terms. Hammond's rigid-blade
model (tests.models.hammond_fe, docs/contract/reference-values.md "Helicopter ground resonance").
"""

import numpy as np
import pytest

from fem import system
from tests.models import hammond_fe
from whirlmb.stability.coleman import coleman, rotating_frame
from whirlmb.stability.floquet import floquet


@pytest.mark.parametrize("speed", [15.0, 26.0, 33.0])
def test_isotropic_floquet_coleman_rotating_frame_agree(speed):
    """Isotropic support (M_x = M_y, c_x = c_y), identical damped blades: Floquet, Coleman
    and the all-rotating-frame LTI model give the same real parts (1e-6 relative); both
    transforms leave no residual periodicity."""
    model = hammond_fe(M=(5000.0, 5000.0), c_x=2e4, c_y=2e4, c_b=[2000.0] * 4)
    ps = system.periodic_system(model, speed)
    reference = np.sort(floquet(ps).exponents.real)
    for result in (coleman(ps), rotating_frame(ps, [0.0, 0.0, 1.0])):
        assert result.exact, f"{result.method}: periodicity {result.periodicity:.1e}"
        np.testing.assert_allclose(
            np.sort(result.exponents.real), reference, rtol=1e-6, atol=1e-9, err_msg=result.method
        )


def test_dissimilar_blades_need_floquet():
    """One lag damper inoperative: the rotor is no longer isotropic, Coleman coordinates
    leave periodic terms (flagged ``exact=False``), and the averaged Coleman result misses
    the instability that Floquet finds at 26 rad/s."""
    dampers = [4067.5, 4067.5, 4067.5, 0.0]
    ps = system.periodic_system(hammond_fe(S_b=289.1, c_b=dampers, c_x=51078.7, c_y=25539.3), 26.0)
    averaged = coleman(ps)
    assert not averaged.exact
    assert floquet(ps).max_growth > 0.1 and averaged.max_growth < 0.0
