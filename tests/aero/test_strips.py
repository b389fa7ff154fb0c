"""Strip aerodynamics on beams (whirlmb.aero.strips) on the Goland wing.

The Goland flutter cases are in tests/validation/test_goland.py, the periodic path with
rotors in tests/flutter/test_periodic.py.

References:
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

from fem import modal
from fem.system import project, stationary_component, stationary_system
from tests.helpers import model_data, model_from
from tests.models import goland
from whirlmb.aero import aero_terms
from whirlmb.aero.strips import quasi_steady_matrices, strip_matrices, strip_parts
from whirlmb.aero.theodorsen import theodorsen
from whirlmb.errors import ModelError
from whirlmb.flutter import run_flutter

RHO, SEMICHORD, SPAN, A_EA = 1.225, 0.9144, 6.096, -0.34  # Goland: a = 2·0.33 − 1
GJ = 0.987e6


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


# --- a model with rotors: the periodic system with quasi-steady strips ---------------------------
