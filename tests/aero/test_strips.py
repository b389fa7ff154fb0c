"""Strip aerodynamics on beams and the flutter analyses (whirlmb.aero.strips, whirlmb.flutter:
p-k, k and the periodic path).

References:
* Goland wing flutter with Theodorsen strip theory at ρ = 1.225 kg/m³: 137.2 m/s at
  70.7 rad/s ("exact", Patil, Hodges & Cesnik, J. Aircraft 2001, Table 2;
  REFERENCE_VALUES.md). Acceptance: within 2 %; p-k and k methods agree.
* Section loads: Theodorsen's lift and moment (thesis eqs. 4.4–4.6; Bisplinghoff, Ashley &
  Halfman 1955 §5-6) integrated by hand over a uniform span.
* Torsional divergence of a uniform clamped wing (quasi-steady, 2D lift slope):
  q_D = π² GJ / (4 ℓ² · 2π · 2b² (a + ½)) (Bisplinghoff et al. 1955 §8-2), an analytic check
  of the strip stiffness that does not pass through the flutter code.
* Elliptic lift slope (thesis eq. 4.12): ∫₀^ℓ 2π √(1 − y²/ℓ²) dy = π² ℓ / 2.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from fem import modal
from fem.system import project, stationary_component, stationary_system
from tests.helpers import model_data, model_from
from whirlmb.aero import aero_terms
from whirlmb.aero.strips import quasi_steady_matrices, strip_matrices, strip_parts
from whirlmb.aero.theodorsen import theodorsen
from whirlmb.errors import ModelError
from whirlmb.flutter import run_flutter

RHO, SEMICHORD, SPAN, A_EA = 1.225, 0.9144, 6.096, -0.34  # Goland: a = 2·0.33 − 1
GJ = 0.987e6
FLUTTER_SPEED, FLUTTER_FREQUENCY = 137.2, 70.7  # Patil et al. 2001, Table 2


def goland(elements=20, **strip):
    data = model_data("goland.toml")
    data["beams"][0]["elements"] = elements
    data["aero"]["strips"][0].update(strip)
    return model_from(data)


def nodal(model, dof, value=1.0):
    """A displacement vector on the unreduced stationary DOFs: ``value`` on one DOF of every node."""
    q = np.zeros(stationary_component(model).size)
    q[dof::6] = value
    return q


# --- strip loads against Theodorsen by hand ---------------------------------------------------
def test_steady_lift_and_moment_of_uniform_pitch():
    model, velocity, alpha = goland(), 100.0, 0.01
    _, _, K = quasi_steady_matrices(model, velocity)
    load = -K @ nodal(model, 4, alpha)  # pitch nose-up = rotation about +y
    lift = 2 * math.pi * RHO * velocity**2 * SEMICHORD * alpha * SPAN
    np.testing.assert_allclose(load[2::6].sum(), lift, rtol=1e-12, err_msg="lift 2πρV²bα ℓ")
    np.testing.assert_allclose(
        load[4::6].sum(),
        lift * SEMICHORD * (A_EA + 0.5),
        rtol=1e-12,
        err_msg="moment about the elastic axis L b (a + ½)",
    )


def test_harmonic_heave_and_apparent_mass():
    """Uniform heave u_z = e^{iωt}: L = πρb²ḧ + 2πρVbC(k)ḣ per span (h = −u_z)."""
    model, velocity, k = goland(), 80.0, 0.4
    omega = k * velocity / SEMICHORD
    M, C, K = strip_matrices(model, velocity, k)
    q = nodal(model, 2)
    load = -(-(omega**2) * M + 1j * omega * C + K) @ q
    h_dot, h_ddot = -1j * omega, omega**2  # h = −1 e^{iωt}
    lift = (
        math.pi * RHO * SEMICHORD**2 * h_ddot
        + 2 * math.pi * RHO * velocity * SEMICHORD * theodorsen(k) * h_dot
    ) * SPAN
    np.testing.assert_allclose(load[2::6].sum(), lift, rtol=1e-12)
    moment = (
        math.pi * RHO * SEMICHORD**3 * A_EA * h_ddot
        + 2 * math.pi * RHO * velocity * SEMICHORD**2 * (A_EA + 0.5) * theodorsen(k) * h_dot
    ) * SPAN
    np.testing.assert_allclose(load[4::6].sum(), moment, rtol=1e-12)


@pytest.mark.parametrize("elastic_axis", [0.33, 0.5, 0.6])
def test_quasi_steady_pitch_damping(elastic_axis):
    """Pure pitch rate, C = 1: the moment's α̇ coefficient is
    −πρb³V(½ − a)(1 − 2(a + ½)) = πρb³V(½ − a)(2a) per span (non-circulatory plus
    circulatory, thesis eqs. 4.4–4.6): damping for a < 0, none at a = 0, negative for a > 0."""
    model, velocity = goland(elastic_axis=elastic_axis), 100.0
    a = 2 * elastic_axis - 1
    _, C, _ = quasi_steady_matrices(model, velocity)
    moment = -(C @ nodal(model, 4))[4::6].sum()
    expected = math.pi * RHO * SEMICHORD**3 * velocity * (0.5 - a) * 2 * a * SPAN
    np.testing.assert_allclose(moment, expected, rtol=1e-12, atol=1e-9)


def test_lift_slope_option_and_elliptic_distribution():
    velocity = 50.0
    q = nodal(goland(), 4)
    lift = {}
    for slope in (2 * math.pi, 5.0, "elliptic"):
        _, _, K = quasi_steady_matrices(goland(lift_slope=slope), velocity)
        lift[slope] = -(K @ q)[2::6].sum() / (RHO * velocity**2 * SEMICHORD)
    np.testing.assert_allclose(lift[2 * math.pi], 2 * math.pi * SPAN, rtol=1e-12)
    np.testing.assert_allclose(lift[5.0], 5.0 * SPAN, rtol=1e-12)
    # ∫ 2π √(1 − y²/ℓ²) dy = π² ℓ / 2 (the √ at the tip limits the quadrature's accuracy)
    np.testing.assert_allclose(lift["elliptic"], math.pi**2 * SPAN / 2, rtol=2e-4)


def test_reversed_span_gives_the_same_system():
    """A beam from tip to root (span −y: lift direction and pitch both flip) gives the same
    quasi-steady aeroelastic poles."""
    data = model_data("goland.toml")
    reference = model_from(data)
    data["beams"][0]["from"], data["beams"][0]["to"] = "tip", "root"
    data["sections"]["goland"]["cg_offset"] = [0.18288, 0.0]  # local y still aft (up = +x)
    reversed_ = model_from(data)

    def poles(model):
        s = stationary_system(model)
        Ma, Ca, Ka = (s.project(A) for A in quasi_steady_matrices(model, 120.0))
        values = modal.poles(s.mass + Ma, s.damping + Ca, s.stiffness + Ka).values
        return np.sort_complex(values[(np.abs(values) < 500) & (values.imag > 0)])

    np.testing.assert_allclose(poles(reversed_), poles(reference), rtol=1e-6)


def test_torsional_divergence_speed():
    """det(K + K_a(V)) of the clamped Goland wing (steady strips) changes sign at the
    analytic torsional divergence speed (uniform wing, 2D lift slope), within the FE error."""
    model = goland(40)
    stationary = stationary_system(model)
    K = stationary.stiffness
    _, _, Ka1 = quasi_steady_matrices(model, 1.0)
    Ka1 = project(stationary.transform, Ka1)
    q_d = math.pi**2 * GJ / (4 * SPAN**2 * 2 * math.pi * 2 * SEMICHORD**2 * (A_EA + 0.5))
    v_d = math.sqrt(2 * q_d / RHO)  # ≈ 252 m/s
    lowest = [
        np.min(np.linalg.eigvals(np.linalg.solve(K, K + v**2 * Ka1)).real)
        for v in (0.998 * v_d, 1.002 * v_d)
    ]
    assert lowest[0] > 0 > lowest[1], f"divergence not between ±0.2 % of {v_d:.2f} m/s: {lowest}"


def test_strips_need_a_perpendicular_beam_and_an_aero_table():
    data = model_data("goland.toml")
    data["aero"]["flow"] = [1.0, 0.2, 0.0]
    with pytest.raises(ModelError, match=r"aero\.strips\[1\]\.beam.*perpendicular"):
        strip_parts(model_from(data))
    data = model_data("goland.toml")
    del data["aero"]
    with pytest.raises(ModelError, match="aero"):
        run_flutter(model_from(data), [100.0])
    with pytest.raises(ModelError, match="aero"):
        aero_terms(model_from(data), 100.0, 0.0)


# --- Goland flutter ---------------------------------------------------------------------------
def test_goland_flutter_pk_and_k():
    velocities = np.linspace(100.0, 160.0, 7)
    pk = run_flutter(goland(), velocities, method="pk")
    k = run_flutter(goland(), velocities, method="k")
    for result in (pk, k):
        np.testing.assert_allclose(
            result.flutter_speed,
            FLUTTER_SPEED,
            rtol=0.02,
            err_msg=f"{result.method}: Patil et al. 2001, 137.2 m/s",
        )
        np.testing.assert_allclose(
            result.flutter_frequency,
            FLUTTER_FREQUENCY,
            rtol=0.02,
            err_msg=f"{result.method}: Patil et al. 2001, 70.7 rad/s",
        )
    # both methods are exact at zero damping: they must agree much better than 2 %
    np.testing.assert_allclose(k.flutter_speed, pk.flutter_speed, rtol=1e-6)
    np.testing.assert_allclose(k.flutter_frequency, pk.flutter_frequency, rtol=1e-6)
    growth = pk.max_growth
    assert np.all(growth[velocities < 130] < 1e-6) and np.all(growth[velocities > 140] > 0.5)
    payload = pk.to_dict()
    assert {"flutter_speed", "flutter_frequency", "points"} <= set(payload)
    assert set(payload["points"][0]) == {"velocity", "exponents", "max_growth"}


def test_goland_flutter_converges_with_the_mesh_and_modes():
    """Flutter speed with 5/10/20/40 elements: successive changes fall by ≈ 4 (second order,
    from the linear torsion interpolation); the 40-element value is within 0.1 % of the
    Richardson extrapolation; 6 or 16 modes change it by < 0.01 %."""
    speeds = [run_flutter(goland(n), [130.0, 145.0]).flutter_speed for n in (5, 10, 20, 40)]
    changes = np.abs(np.diff(speeds))
    ratios = changes[:-1] / changes[1:]
    assert np.all((ratios > 3.5) & (ratios < 4.5)), f"speeds {speeds}, ratios {ratios}"
    extrapolated = speeds[-1] + (speeds[-1] - speeds[-2]) / 3
    assert abs(speeds[-1] / extrapolated - 1) < 1e-3
    np.testing.assert_allclose(extrapolated, FLUTTER_SPEED, rtol=0.02)
    few = run_flutter(goland(), [130.0, 145.0], modes=6).flutter_speed
    many = run_flutter(goland(), [130.0, 145.0], modes=16).flutter_speed
    np.testing.assert_allclose(few, many, rtol=1e-4)
    np.testing.assert_allclose(many, speeds[2], rtol=1e-4)


def test_no_flutter_below_the_range():
    result = run_flutter(goland(), np.linspace(20.0, 120.0, 6))
    assert result.flutter_speed is None and result.flutter_frequency is None
    assert result.to_dict()["flutter_speed"] is None
    k = run_flutter(goland(), np.linspace(20.0, 120.0, 6), method="k")
    assert k.flutter_speed is None


# --- a model with rotors: the periodic system with quasi-steady strips ---------------------------
def goland_with_rotor(blades, mass=1e-6, speed=30.0, elements=5):
    """The Goland wing with a rigid rotor of point masses on a rigid arm at the tip. With a
    negligible rotor mass the aeroelastic exponents must be those of the bare wing."""
    data = model_data("goland.toml")
    data["beams"][0]["elements"] = elements
    data["nodes"]["hub"] = [-0.3, SPAN, 0.0]
    data["rigid"] = [{"from": "tip", "to": "hub"}]
    data["rotors"] = [
        {
            "name": "prop",
            "hub": "hub",
            "axis": [-1.0, 0.0, 0.0],
            "blades": blades,
            "coupling": "full",
            "speed": speed,
            "nodes": {"root": [0.0, 0.0, 0.0], "end": [0.0, 0.0, 0.5]},
            "rigid": [{"from": "root", "to": "end"}],
            "masses": [{"node": "end", "m": mass}],
            "roots": [{"node": "root"}],
        }
    ]
    return model_from(data)


def bare_wing_poles(velocity, elements=5):
    """Second method: eigenvalues of the bare wing with the constant quasi-steady strips."""
    model = goland(elements)
    s = stationary_system(model)
    Ma, Ca, Ka = (s.project(A) for A in quasi_steady_matrices(model, velocity))
    return modal.poles(s.mass + Ma, s.damping + Ca, s.stiffness + Ka).values


def test_rotor_model_uses_the_periodic_system():
    """3 blades, no blade DOFs: isotropic, time-invariant (exact eigenvalues); 2 blades:
    periodic, Floquet. Both against the bare wing's quasi-steady eigenvalues (quasi-steady
    flutter is far below Theodorsen's, ≈ 60 m/s for Goland)."""
    velocities = [50.0, 80.0]
    bare = [bare_wing_poles(v).real.max() for v in velocities]
    three = run_flutter(goland_with_rotor(3), velocities, method="floquet")
    np.testing.assert_allclose(three.max_growth, bare, rtol=1e-5, atol=1e-6)
    assert (
        three.method == "lti" and three.rotor_speed == 30.0 and three.aerodynamics == "quasi-steady"
    )
    two = run_flutter(goland_with_rotor(2), velocities[1:], steps=64)
    assert two.method == "floquet"
    np.testing.assert_allclose(two.max_growth, bare[1:], rtol=1e-5)
    # the flutter speed of the sweep: the bare wing's crossing, up to the linear interpolation
    crossing = run_flutter(goland_with_rotor(3), [60.0, 64.0, 68.0], method="floquet").flutter_speed

    def bare_growth(velocity):  # bending–torsion modes; the others carry round-off
        values = bare_wing_poles(velocity)
        return values[np.abs(values) < 200.0].real.max()

    exact = brentq(bare_growth, 60.0, 68.0)
    assert abs(crossing - exact) < 0.5, f"{crossing} vs {exact} m/s (linear interpolation)"


def test_goland_study(tmp_path):
    """The study's headline numbers against REFERENCE_VALUES.md (modes 7.66/15.23/38.79 Hz,
    as tests/test_validation.py; flutter 137.2 m/s, 70.7 rad/s, Patil et al. 2001)."""
    from studies import goland

    result = goland.compute()
    np.testing.assert_allclose(result.modes_hz, goland.REFERENCE_HZ, rtol=0.015)
    for method in ("pk", "k"):
        speed, frequency = result.meshes[20][method]
        np.testing.assert_allclose(speed, FLUTTER_SPEED, rtol=0.02)
        np.testing.assert_allclose(frequency, FLUTTER_FREQUENCY, rtol=0.02)
    np.testing.assert_allclose(result.sweep.flutter_speed, result.meshes[20]["pk"][0], rtol=1e-6)
    np.testing.assert_allclose(goland.extrapolated(result), FLUTTER_SPEED, rtol=0.02)
    assert result.elliptic[0] > result.meshes[20]["pk"][0]  # less lift outboard
    figures = goland.figures(result, tmp_path)
    report = goland.report(result, figures)
    assert "137.2" in report and "70.7" in report
    assert all((tmp_path / name).exists() for name in figures.values())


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
