"""The p-k method (whirlmb.flutter.pk) on the Goland wing's modal system.

References: at V = 0 the p-k roots are the undamped modes with the air's apparent mass
(scipy.linalg.eigh, a second solver); at p = iω the real p-k system equals the exact
harmonic aerodynamics (the construction of Hassig 1971; thesis §4.1.2); the zero crossing
of a branch by linear interpolation, by hand. Goland's flutter against Patil et al.:
tests/validation/test_goland.py.
"""

import numpy as np
import scipy.linalg as la

from tests.models import goland
from whirlmb.flutter import pk, run_flutter
from whirlmb.flutter.results import modal_aeroelastic


def test_still_air_roots_are_the_modes_with_the_apparent_mass():
    """pk_sweep at V = 0: Im p = sqrt of the eigenvalues of (K, M + M_a) (1e-9), Re p = 0."""
    ae = modal_aeroelastic(goland(5), 6)
    roots = pk.pk_sweep(ae, [0.0])[0]
    expected = np.sqrt(la.eigh(ae.stiffness, ae.mass + ae.strips.mass, eigvals_only=True))
    np.testing.assert_allclose(np.sort(roots.imag), expected, rtol=1e-9)
    np.testing.assert_allclose(roots.real, 0.0, atol=1e-9 * expected.max())


def test_pk_system_is_the_harmonic_aerodynamics_on_the_imaginary_axis():
    """At p = iω: iω C_eff + K_eff = iω C_a(k) + K_a(k), k = ω b/V (1e-12), so a p-k root on
    the imaginary axis is a root of the exact harmonic flutter equation."""
    ae = modal_aeroelastic(goland(5), 6)
    velocity, omega = 120.0, 70.0
    M, C, K = pk._pk_system(ae, velocity, omega)
    Ma, Ca, Ka = ae.aero(velocity, omega)
    np.testing.assert_allclose(M, ae.mass + Ma)
    harmonic = 1j * omega * (ae.damping + Ca) + ae.stiffness + Ka
    np.testing.assert_allclose(
        1j * omega * C + K, harmonic, rtol=1e-12, atol=1e-12 * np.abs(harmonic).max()
    )


def test_first_crossing_interpolates_the_branch_that_goes_unstable():
    """Growth −1 → +1 1/s between 10 and 20 m/s, frequency 30 → 50 rad/s: (15 m/s, 40 rad/s)
    by linear interpolation; a branch whose growth stays within the round-off band
    (1e-12 1/s at |p| ≈ 40) does not cross."""
    velocities = np.array([0.0, 10.0, 20.0])
    roots = np.array([[-2.0 + 25j, 0.0 + 40j], [-1.0 + 30j, 0.0 + 40j], [1.0 + 50j, 1e-12 + 40j]])
    speed, frequency = pk.first_crossing(None, velocities, roots, refine=False)
    np.testing.assert_allclose([speed, frequency], [15.0, 40.0], rtol=1e-14)
    assert pk.first_crossing(None, velocities, roots[:, 1:], refine=False) == (None, None)


def test_no_flutter_below_the_range():
    result = run_flutter(goland(), np.linspace(20.0, 120.0, 6))
    assert result.flutter_speed is None and result.flutter_frequency is None
    assert result.to_dict()["flutter_speed"] is None
    k = run_flutter(goland(), np.linspace(20.0, 120.0, 6), method="k")
    assert k.flutter_speed is None
