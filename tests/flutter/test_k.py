"""The k (V-g) method (whirlmb.flutter.k) on the Goland wing's modal system.

Reference: each V-g root (ω, g, V, q) solves the harmonic flutter equation written directly
with the strip aerodynamics at that airspeed, (K (1 + i g) − ω² (M + M_a) + i ω C_a + K_a) q
= 0 with k = ω b/V (whirlmb.aero.strips through ModalAeroelastic.aero, not the k-method's
Â(k)). Goland's flutter against Patil et al. and p-k: tests/validation/test_goland.py.
"""

import numpy as np
import pytest

from tests.models import goland
from whirlmb.flutter import k as k_method
from whirlmb.flutter.results import modal_aeroelastic


@pytest.mark.parametrize("reduced_frequency", [0.05, 0.3, 1.5])
def test_v_g_roots_solve_the_harmonic_flutter_equation(reduced_frequency):
    """Residual below 1e-9 of the equation's scale for every root with a real frequency,
    and V = ω b_ref / k."""
    ae = modal_aeroelastic(goland(5), 6)
    b = ae.reference_semichord
    omega, g, velocity, shapes = k_method.k_roots(ae, reduced_frequency)
    finite = np.isfinite(omega)
    assert finite.sum() >= 4
    np.testing.assert_allclose(velocity[finite], omega[finite] * b / reduced_frequency)
    for w, gj, v, q in zip(omega[finite], g[finite], velocity[finite], shapes.T[finite]):
        Ma, Ca, Ka = ae.aero(v, w)
        matrix = ae.stiffness * (1 + 1j * gj) - w**2 * (ae.mass + Ma) + 1j * w * Ca + Ka
        scale = np.abs(ae.stiffness).max() * np.linalg.norm(q)
        assert np.linalg.norm(matrix @ q) < 1e-9 * scale


def test_branches_interpolate_to_the_requested_airspeeds():
    """k_points: at each requested airspeed inside a branch's range, the exponent
    [g ω / 2, ω] of that branch, interpolated (np.interp on the branch by hand, 1e-12)."""
    ae = modal_aeroelastic(goland(5), 4)
    ks, omega, g, velocity = k_method.k_sweep(ae, [60.0, 160.0], points=120)
    assert omega.shape == g.shape == velocity.shape == (120, 4)
    (point,) = k_method.k_points([100.0], omega, g, velocity)
    branch = 0
    order = np.argsort(velocity[:, branch])
    w = np.interp(100.0, velocity[order, branch], omega[order, branch])
    gj = np.interp(100.0, velocity[order, branch], g[order, branch])
    assert point.velocity == 100.0
    np.testing.assert_allclose(point.exponents[branch], 0.5 * gj * w + 1j * w, rtol=1e-12)
