"""The FE-coupled rigid-blade ground-resonance model against the equations-level model.

Reference: Hammond's rigid-blade equations (thesis §3.4.1.1, REFERENCE_VALUES.md "Helicopter
ground resonance"), implemented independently in whirlmb.reference_models. The FE model is
the MODEL_FORMAT.md example (studies/models/hammond-rigid.toml): lumped masses, a rigid link
hinge → mass centre, a lag hinge, partial coupling — no equation of Hammond's is typed in
it. Tolerance (issue 3): Floquet growth rates within 1 % or 0.005 1/s at every speed.
"""

import numpy as np
import pytest

from fem import modal, system
from fem.assembly import StructureError
from tests.helpers import model_data, model_from
from tests.test_coupling import pivot_rotor
from whirlmb.model import parse_model
from whirlmb.reference_models import hammond_equations
from whirlmb.stability.coleman import coleman, rotating_frame
from whirlmb.stability.floquet import floquet

E_HINGE, M_BLADE, I_BLADE = 0.3048, 94.9, 1084.7  # thesis Table 3.1
SWEEP = np.arange(5.0, 40.5, 1.0)  # rad/s, 36 speeds


def hammond_fe(S_b=281.1, blades=4, c_b=None, c_x=0.0, c_y=0.0, M=(8026.6, 3283.6), link="rigid"):
    """The shipped FE model with Hammond's parameters; ``link="beam"`` replaces the rigid
    link by one stiff massless beam element (its K_g carries the centrifugal tension)."""
    data = model_data("hammond-rigid.toml")
    offset = S_b / M_BLADE
    rotor = data["rotors"][0]
    rotor["blades"] = blades
    rotor["nodes"]["cg"] = [E_HINGE + offset, 0.0, 0.0]
    i_cg = I_BLADE - M_BLADE * offset**2
    rotor["masses"][0]["inertia"] = [0.0, 0.0, i_cg]
    data["masses"][0]["m"] = [M[0], M[1], 0.0]
    if c_b is not None:
        rotor["roots"][0]["c"] = [[c] for c in c_b]
    data["springs"][0]["c"] = [c_x, c_y, 0.0, 0.0, 0.0, 0.0]
    if link == "beam":
        del rotor["rigid"]
        # EA/L and 3EI/L³ put the link's own modes near 3000 and 1100 rad/s, far above
        # the 1–15 rad/s ground-resonance modes; a rod-like blade has I_yy = I_zz.
        data["materials"] = {"stiff": {"E": 1e12, "rho": 0.0, "nu": 0.3}}
        data["sections"] = {
            "link": {
                "material": "stiff",
                "shape": "general",
                "A": 3e-3,
                "Iy": 1e-3,
                "Iz": 1e-3,
                "J": 1e-3,
            }
        }
        rotor["beams"] = [{"from": "hinge", "to": "cg", "section": "link", "elements": 1}]
        rotor["masses"][0]["inertia"] = [0.0, i_cg, i_cg]
    return model_from(data)


def assert_growth_matches(fe_model, equations, speeds):
    for speed in speeds:
        fe = floquet(system.periodic_system(fe_model, speed), check=False).max_growth
        reference = floquet(equations(speed), check=False).max_growth
        assert abs(fe - reference) <= max(0.01 * abs(reference), 0.005), (
            f"Ω = {speed}: FE {fe:.6f} vs equations {reference:.6f} 1/s (1 % or 0.005)"
        )


def test_thesis_parameters_undamped():
    """Thesis Table 3.1, no damping: two unstable bands; FE = equations at 36 speeds."""
    assert_growth_matches(hammond_fe(), lambda s: hammond_equations(s), SWEEP)


def test_one_lag_damper_inoperative_with_hub_dampers():
    """Hammond's headline case (REFERENCE_VALUES.md: S_b = 289.1 kg m, c_x = 51078.7,
    c_y = 25539.3 N s/m, blade 4's lag damper off): FE = equations at 36 speeds, and the
    band of instability below and around Ω₀ = 31.42 rad/s is there."""
    dampers = [4067.5, 4067.5, 4067.5, 0.0]
    hub = dict(c_x=51078.7, c_y=25539.3)

    def equations(speed):
        return hammond_equations(speed, S_b=289.1, c_b=dampers, **hub)

    assert_growth_matches(hammond_fe(S_b=289.1, c_b=dampers, **hub), equations, SWEEP)
    assert floquet(equations(26.0)).max_growth > 0.1
    assert floquet(equations(15.0)).max_growth < 0.0


def test_three_bladed_variant():
    """A three-bladed rotor (thesis parameters otherwise): FE = equations at 36 speeds."""
    assert_growth_matches(hammond_fe(blades=3), lambda s: hammond_equations(s, blades=3), SWEEP)


def test_stiff_massless_beam_instead_of_rigid_link():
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


def test_gyroscopic_pivot_floquet_on_the_unit_circle():
    """The rigid rotor on a pivot (full coupling) through Floquet: |ρ| = 1 to 1e-8."""
    result = floquet(system.periodic_system(pivot_rotor(), 200.0))
    np.testing.assert_allclose(np.abs(result.multipliers), 1.0, atol=1e-8)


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


def two_rotors_on_a_pivot(second_axis):
    """Two equal point-mass rings (as in test_coupling.pivot_rotor) on one pivot."""
    rotor = {
        "hub": "pivot",
        "blades": 4,
        "coupling": "full",
        "speed": 0.0,
        "nodes": {"root": [0.0, 0.0, 0.0], "mass": [0.5, 0.0, 0.3]},
        "rigid": [{"from": "root", "to": "mass"}],
        "masses": [{"node": "mass", "m": 2.0}],
        "roots": [{"node": "root"}],
    }
    return parse_model(
        {
            "model": {"name": "two-rotors"},
            "nodes": {"pivot": [0.0, 0.0, 0.0]},
            "supports": [{"node": "pivot", "fix": ["x", "y", "z", "rz"]}],
            "springs": [{"node": "pivot", "k": [0, 0, 0, 5000.0, 5000.0, 0]}],
            "rotors": [
                dict(rotor, name="front", axis=[0.0, 0.0, 1.0]),
                dict(rotor, name="rear", axis=second_axis),
            ],
        },
        "two-rotors",
    )


@pytest.mark.parametrize("direction", [-1.0, 1.0], ids=["counter", "co"])
def test_two_rotors_on_one_hub(direction):
    """Two equal rotors on one pivot (REFERENCE_VALUES.md pivot equations, inertias summed):
    counter-rotating, the gyroscopic moments cancel (I_p,total = 0) and both whirl
    frequencies are sqrt(k / I_d,total); co-rotating, they split as I_d ω² ∓ 2 I_p Ω ω − k = 0.
    Floquet keeps |ρ| = 1 (1e-8); frequencies to 1e-9 relative."""
    k, speed = 5000.0, 150.0
    I_p = 2 * 4 * 2.0 * 0.5**2 * (1.0 if direction > 0 else 0.0)
    I_d = 2 * (4 * 2.0 * 0.5**2 / 2 + 4 * 2.0 * 0.3**2)
    ps = system.periodic_system(two_rotors_on_a_pivot([0.0, 0.0, direction]), speed)
    result = floquet(ps)
    np.testing.assert_allclose(np.abs(result.multipliers), 1.0, atol=1e-8)
    poles = modal.poles(*ps.averaged())
    analytic = np.abs(
        np.concatenate([np.roots([I_d, -I_p * speed, -k]), np.roots([I_d, I_p * speed, -k])])
    )
    np.testing.assert_allclose(np.sort(np.abs(poles.values.imag)), np.sort(analytic), rtol=1e-9)


def test_rotors_at_different_speeds_are_refused():
    """Floquet needs one period: rotors with different nominal speeds get a clear error
    naming the second rotor's speed."""
    data = model_data("hammond-rigid.toml")
    second = dict(data["rotors"][0], name="tail", speed=100.0)
    data["rotors"].append(second)
    with pytest.raises(StructureError) as error:
        system.periodic_system(model_from(data), 30.0)
    assert error.value.key == "rotors[2].speed"
