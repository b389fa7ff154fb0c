"""Reed's rigid-propeller whirl flutter: the equations-level model (whirlmb.aero.whirl)
against the gyroscopic analytic result, the same configuration built as a whirlmb model
(FE coupling + propeller_matrices, LTI and Floquet), and Reed's findings.

References: REFERENCE_VALUES.md "Gyroscopic rigid rotor on a pivot" and "Propeller whirl
flutter (Reed & Bland, NASA TN D-659)": I_x = 175 slug ft², I_y = 1375 slug ft²,
R = 6.75 ft, a/R = 0.3778, Fig. 5 derivatives; "the instability is always backward whirl";
Reed (1966): equal pitch and yaw stiffness is the worst case.
"""

import math

import numpy as np
import pytest

from fem import modal, system
from whirlmb.aero.propeller import propeller_matrices, windmilling_advance_ratio
from whirlmb.aero.whirl import (
    REED_BLAND,
    REED_BLAND_DERIVATIVES,
    RigidPropeller,
    critical_mode,
    flutter_speed,
    match_poles,
    required_damping,
    rigid_map,
    rigid_propeller_model,
)
from whirlmb.stability.floquet import floquet

FREQUENCY = 2 * math.pi * 4.0  # rad/s, wind-off pitch/yaw frequency
K_REED = REED_BLAND["pitch_inertia"] * FREQUENCY**2


def reed(angle=34, ratio=1.0, zeta=0.0):
    """Reed & Bland's propeller, k_ψ/k_θ = ``ratio`` at fixed sqrt(k_θ k_ψ), damping ratio ζ."""
    k = (K_REED / math.sqrt(ratio), K_REED * math.sqrt(ratio))
    return RigidPropeller(
        **REED_BLAND, stiffness=k, aero=REED_BLAND_DERIVATIVES[angle]
    ).with_damping_ratio(zeta)


def fe_poles(propeller, velocity, speed):
    model = rigid_propeller_model(propeller)
    ps = system.periodic_system(model, speed, added=propeller_matrices(model, velocity, speed))
    assert ps.labels == ("pivot.ry", "pivot.rz")
    assert ps.is_time_invariant(1e-12), "four equal point masses: an isotropic rotor"
    return ps, modal.poles(*ps.averaged())


@pytest.mark.parametrize("speed", [0.0, 40.0, 150.0])
def test_zero_airspeed_is_the_gyroscopic_rotor(speed):
    """V = 0: both models' frequencies solve I_d ω² ∓ I_p Ω ω − k = 0 (1e-10), undamped;
    the lower root is the backward whirl, the upper the forward one."""
    p = reed()
    I_d, I_p, k = p.pitch_inertia, p.polar_inertia, K_REED
    backward = max(np.roots([I_d, I_p * speed, -k]).real)
    forward = max(np.roots([I_d, -I_p * speed, -k]).real)
    for poles in (p.poles(0.0, speed), fe_poles(p, 0.0, speed)[1]):
        upper = np.sort(poles.values.imag[poles.values.imag > 0])
        np.testing.assert_allclose(upper, [backward, forward], rtol=1e-10)
        assert np.max(np.abs(poles.values.real)) < 1e-9 * FREQUENCY
    if speed > 0:
        poles = p.poles(0.0, speed)
        directions = {
            round(poles.values.imag[i], 6): critical_mode(
                modal.Poles(poles.values[i : i + 1], poles.shapes[:, i : i + 1])
            )[2]
            for i in np.flatnonzero(poles.values.imag > 0)
        }
        assert directions[round(backward, 6)] == -1 and directions[round(forward, 6)] == 1


@pytest.mark.parametrize(
    "angle, ratio, zeta, velocity",
    [
        (34, 1.0, 0.0, 60.0),
        (34, 2.0, 0.01, 150.0),
        (58, 0.5, 0.02, 250.0),
        (58, 1.0, 0.0, 400.0),
        (34, 1.0, 0.0, 58.442282),
    ],
)  # the last one: at the flutter point
def test_fe_model_matches_the_equations(angle, ratio, zeta, velocity):
    """The FE twin (pivot, rigid link, point-mass rotor, full coupling, derivative table at
    the hub) has the equations-level eigenvalues to 1e-9, in and out of flutter."""
    p = reed(angle, ratio, zeta)
    speed = velocity / (windmilling_advance_ratio(math.radians(angle)) * p.radius)
    reference = p.poles(velocity, speed).values
    _, poles = fe_poles(p, velocity, speed)
    np.testing.assert_allclose(match_poles(poles.values, reference), reference, rtol=1e-9)


def test_floquet_on_the_fe_model_agrees():
    """Floquet of the FE periodic system (a second method; the rotor is isotropic so the
    exponents are the poles, up to multiples of iΩ): growth rates to 1e-6 1/s, one of them
    positive at 100 m/s (past the undamped flutter speed)."""
    p = reed()
    velocity = 100.0
    speed = velocity / (windmilling_advance_ratio(math.radians(34)) * p.radius)
    ps, poles = fe_poles(p, velocity, speed)
    result = floquet(ps)
    np.testing.assert_allclose(
        np.sort(result.exponents.real), np.sort(poles.values.real), atol=1e-6
    )
    assert result.max_growth > 0.1


@pytest.mark.parametrize(
    "angle, ratio, zeta",
    [(34, 1.0, 0.0), (34, 1.0, 0.02), (34, 3.0, 0.01), (58, 1.0, 0.0), (58, 0.4, 0.01)],
)
def test_instability_is_backward_whirl(angle, ratio, zeta):
    """Reed & Bland: the mode that goes unstable whirls against the rotation."""
    point = flutter_speed(
        reed(angle, ratio, zeta), windmilling_advance_ratio(math.radians(angle)), 1500.0
    )
    assert point is not None and point.whirl == -1


def test_flutter_point_is_a_zero_crossing():
    """At the returned airspeed the critical growth is 0 (to the brentq tolerance), the scan
    resolution does not change it (60 vs 150 points, 1e-6 m/s)."""
    p, J = reed(zeta=0.01), windmilling_advance_ratio(math.radians(34))
    coarse, fine = flutter_speed(p, J, 600.0, points=60), flutter_speed(p, J, 600.0, points=150)
    assert abs(coarse.velocity - fine.velocity) < 1e-5
    growth = p.poles(coarse.velocity, coarse.rotor_speed).max_growth
    slope = p.poles(coarse.velocity + 1.0, coarse.rotor_speed).max_growth - growth
    assert abs(growth) < 1e-5 * abs(slope)


@pytest.mark.parametrize("angle", [34, 58])
def test_damping_raises_the_flutter_speed(angle):
    """Flutter airspeed strictly increasing with the structural damping ratio 0 … 3 %."""
    J = windmilling_advance_ratio(math.radians(angle))
    speeds = [
        flutter_speed(reed(angle, zeta=z), J, 3000.0, points=120).velocity
        for z in (0.0, 0.005, 0.01, 0.02, 0.03)
    ]
    assert all(b > a for a, b in zip(speeds, speeds[1:])), speeds


@pytest.mark.parametrize("velocity", [120.0, 200.0])
def test_equal_stiffness_needs_the_most_damping(velocity):
    """Reed's finding: at fixed sqrt(k_θ k_ψ), airspeed and windmilling rotor speed, the
    damping ratio needed for stability is largest at k_ψ/k_θ = 1 (the θ ↔ ψ symmetry of the
    disc only makes ratio 1 stationary; that it is the maximum is the result)."""
    speed = velocity / (windmilling_advance_ratio(math.radians(34)) * REED_BLAND["radius"])
    needed = {
        r: required_damping(reed(ratio=r), velocity, speed) for r in (0.5, 0.8, 1.0, 1.25, 2.0)
    }
    assert needed[1.0] > 0.0
    assert all(needed[1.0] > needed[r] for r in needed if r != 1.0), needed


def test_required_damping_is_marginal():
    """At the returned damping ratio the growth is 0 (1e-6 relative to the frequency)."""
    velocity = 150.0
    speed = velocity / (windmilling_advance_ratio(math.radians(34)) * REED_BLAND["radius"])
    zeta = required_damping(reed(), velocity, speed)
    assert abs(reed(zeta=zeta).poles(velocity, speed).max_growth) < 1e-6 * FREQUENCY


def test_stability_map_boundary_matches_flutter_speed():
    """On the V–Ω map the interpolated boundary at the windmilling rotor speed lies within
    the airspeed grid step of flutter_speed's root; the unstable cells are backward whirl."""
    p = reed(zeta=0.01)
    J = windmilling_advance_ratio(math.radians(34))
    point = flutter_speed(p, J, 600.0)
    result = rigid_map(p, np.linspace(20.0, 300.0, 57), [point.rotor_speed])
    assert abs(result.flutter_velocity()[0] - point.velocity) < 5.0
    assert np.all(result.whirl[result.growth > 0] == -1)
    assert result.to_dict()["flutter_velocity"][0] is not None


def clamped_mount(blade_stiffness_factor):
    """wing-propeller.toml with the wing node under the gimbal clamped (a rigid mount) and
    the blade section's EI, GJ scaled by ``blade_stiffness_factor``."""
    from tests.helpers import model_data, model_from

    data = model_data("wing-propeller.toml")
    data["supports"].append({"node": "wing_mid", "fix": "all"})
    for key in ("Iy", "Iz", "J"):
        data["sections"]["blade"][key] *= blade_stiffness_factor
    return model_from(data)


def test_wing_propeller_whirl_converges_to_the_rigid_propeller():
    """The FE wing–propeller model on a clamped mount (Coleman LTI, exact here, propeller
    strip loads at the hub) against the equations-level rigid propeller with the header's
    data (I_y = 8·1.16² + 35·0.86² + I_Q/2, I_x = I_Q = 8·0.76²/3, a = 1.16 m,
    k = 70e3 N m/rad, c = 0.16017 N m s/rad, the same blade geometry): the whirl flutter
    speed at Ω = 500 rad/s differs by 2.8 % with the model's flexible blades and the
    difference falls ~10× per 10× blade stiffness (0.24 %, then 0.03 %); both backward."""
    from scipy.optimize import brentq

    from studies.whirl_flutter import NEUTRAL_BAND, critical
    from whirlmb.aero.propeller import BladeGeometry
    from whirlmb.flutter.rotor import transformed_system

    I_Q = 8 * 0.76**2 / 3
    rigid = RigidPropeller(
        8 * 1.16**2 + 35 * 0.86**2 + I_Q / 2,
        I_Q,
        0.76,
        1.16,
        (70e3, 70e3),
        (0.16017, 0.16017),
        BladeGeometry(3, 0.76, 0.08, 0.6),
    )
    speed = 500.0
    reference = brentq(lambda v: rigid.poles(v, speed).max_growth, 44.0, 50.0, xtol=1e-4)
    assert critical_mode(rigid.poles(reference + 1.0, speed))[2] == -1
    differences = []
    for factor in (1.0, 10.0, 100.0):
        model = clamped_mount(factor)
        route = transformed_system(model, speed)
        assert route.coleman.exact

        def growth(v, model=model, route=route):
            matrices = propeller_matrices(model, v, speed)
            return critical(model, route, matrices, 300.0)[0] - NEUTRAL_BAND

        velocity = brentq(growth, 44.0, 50.0, xtol=1e-3)
        assert (
            critical(model, route, propeller_matrices(model, velocity + 1.0, speed), 300.0)[2] == -1
        )
        differences.append(abs(velocity / reference - 1.0))
    assert differences[0] < 0.04 and differences[2] < 1e-3, differences
    assert differences[1] < 0.2 * differences[0] and differences[2] < 0.3 * differences[1], (
        differences
    )


def test_whirl_flutter_study_quick(tmp_path):
    """The study on a coarse grid: Reed boundary symmetric in k_ψ/k_θ ↔ k_θ/k_ψ and lowest
    at 1, all backward; FE twin = equations (1e-9); Floquet = LTI (1e-6 1/s); the
    wing–propeller Coleman route exact (periodicity < 1e-9) and equal to the full route
    (1e-6); propeller-only whirl flutter at 500 rad/s backward; report and figures written."""
    from studies import whirl_flutter

    result = whirl_flutter.compute(quick=True)
    v = result.boundary[(34, 0.0)]
    np.testing.assert_allclose(v, v[::-1], rtol=1e-6)
    assert np.argmin(v) == len(v) // 2
    assert all(np.all(w[np.isfinite(result.boundary[k])] == -1) for k, w in result.whirl.items())
    assert max(result.fe_check.values()) < 1e-9
    V, W, g_floquet, g_lti = result.floquet_check
    assert abs(g_floquet - g_lti) < 1e-6 and g_lti > 0
    assert result.coleman_periodicity < 1e-9 and result.fast_route_error < 1e-6
    m = result.wing_maps["propeller"]
    unstable = m.growth[0] > m.tolerance
    assert unstable.any() and np.all(m.whirl[0][unstable] == -1)
    onset = result.wing_flutter[("propeller", 500.0)]
    assert onset[2] == -1 and 0.0 < onset[0] < 50.0
    # strip-theory derivatives vs the Fig. 5 table on the windmilling line: within 10 %
    np.testing.assert_allclose(*result.geometry_check, rtol=0.1)
    # Theodorsen p-k: a divergence (zero frequency) below the wing's own torsional divergence
    # speed 122.58 m/s (analytic, tests/test_rotor_flutter.py), no oscillating flutter first
    pk = result.theodorsen_map
    assert 90.0 < pk.flutter_speed[0] < 122.58 and pk.flutter_frequency[0] < 1e-3
    names = whirl_flutter.figures(result, tmp_path)
    text = whirl_flutter.report(result, names)
    assert "backward" in text and all((tmp_path / n).exists() for n in names.values())
