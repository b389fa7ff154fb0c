"""The FE-coupled rigid-blade ground-resonance model against the equations-level model.

Reference: Hammond's rigid-blade equations (thesis §3.4.1.1, docs/contract/reference-values.md "Helicopter
ground resonance"), implemented independently in whirlmb.reference_models. The FE model is
the docs/contract/model-format.md example (studies/models/hammond-rigid.toml): lumped masses, a rigid link
hinge → mass centre, a lag hinge, partial coupling — no equation of Hammond's is typed in
it. Tolerance (issue 3): Floquet growth rates within 1 % or 0.005 1/s at every speed.
"""

import numpy as np
import pytest

from fem import system
from tests.models import hammond_fe
from whirlmb.reference_models import hammond_equations
from whirlmb.stability.floquet import floquet

SWEEP = np.arange(5.0, 40.5, 1.0)  # rad/s, 36 speeds


def assert_growth_matches(fe_model, equations, speeds):
    for speed in speeds:
        fe = floquet(system.periodic_system(fe_model, speed), check=False).max_growth
        reference = floquet(equations(speed), check=False).max_growth
        assert abs(fe - reference) <= max(0.01 * abs(reference), 0.005), (
            f"Ω = {speed}: FE {fe:.6f} vs equations {reference:.6f} 1/s (1 % or 0.005)"
        )


def test_undamped_thesis_parameters_fe_matches_the_equations():
    """Thesis Table 3.1, no damping: two unstable bands; FE = equations at 36 speeds."""
    assert_growth_matches(hammond_fe(), lambda s: hammond_equations(s), SWEEP)


def test_one_lag_damper_inoperative_fe_matches_the_equations():
    """Hammond's headline case (docs/contract/reference-values.md: S_b = 289.1 kg m, c_x = 51078.7,
    c_y = 25539.3 N s/m, blade 4's lag damper off): FE = equations at 36 speeds, and the
    band of instability below and around Ω₀ = 31.42 rad/s is there."""
    dampers = [4067.5, 4067.5, 4067.5, 0.0]
    hub = dict(c_x=51078.7, c_y=25539.3)

    def equations(speed):
        return hammond_equations(speed, S_b=289.1, c_b=dampers, **hub)

    assert_growth_matches(hammond_fe(S_b=289.1, c_b=dampers, **hub), equations, SWEEP)
    assert floquet(equations(26.0)).max_growth > 0.1
    assert floquet(equations(15.0)).max_growth < 0.0


def test_three_blades_fe_matches_the_equations():
    """A three-bladed rotor (thesis parameters otherwise): FE = equations at 36 speeds."""
    assert_growth_matches(hammond_fe(blades=3), lambda s: hammond_equations(s, blades=3), SWEEP)


def test_stiff_massless_beam_link_fe_matches_the_equations():
    """The same rotor with a stiff massless beam for the link (geometric stiffness of a
    beam instead of a rigid link): FE = equations at all 36 speeds (each integration is
    longer: the link's own stiff modes, ~3000 rad/s, set DOP853's step)."""
    assert_growth_matches(hammond_fe(link="beam"), lambda s: hammond_equations(s), SWEEP)


@pytest.mark.parametrize("speed", [10.0, 38.0])
def test_undamped_stable_multipliers_on_the_unit_circle(speed):
    """An undamped, stable periodic system conserves phase volume and has no decaying
    modes: every |ρ| = 1 to 1e-8 (Floquet; Liouville det Φ = 1)."""
    result = floquet(system.periodic_system(hammond_fe(), speed))
    np.testing.assert_allclose(np.abs(result.multipliers), 1.0, atol=1e-8)
    assert result.liouville_error < 1e-8
