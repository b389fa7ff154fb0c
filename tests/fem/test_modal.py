"""Modal tools of fem/modal.py: modal damping, MAC tracking, poles, growth thresholds and
whirl sense, against closed forms and constructed cases."""

import numpy as np
import pytest

from fem import modal, system
from tests.helpers import model_data, model_from


def test_modal_damping_builder():
    """Thesis §2.1 (Géradin & Rixen): the first m modes get exactly the requested ratio;
    the tail is stiffness-proportional, ε_s = a ω_s / 2 with a = 2ε/ω_m."""
    data = model_data("cantilever.toml")
    data["damping"] = {"ratio": 0.02, "modes": 3}
    rest = system.rest_system(model_from(data))
    modes = rest.modes()
    modal_C = modes.shapes.T @ rest.damping @ modes.shapes  # mass-normalised shapes
    omega = modes.angular_frequency
    zeta = np.diag(modal_C) / (2 * omega)
    np.testing.assert_allclose(zeta[:3], 0.02, rtol=1e-8)
    np.testing.assert_allclose(zeta[3:8], 0.02 * omega[3:8] / omega[2], rtol=1e-6)
    off_diagonal = modal_C - np.diag(np.diag(modal_C))
    assert np.max(np.abs(off_diagonal)) < 1e-8 * np.max(np.abs(modal_C))


def test_mac_tracking_recovers_a_permutation():
    """MAC (thesis eq. 2.16) is 1 for a shape with itself (any scaling) and the
    assignment (scipy linear_sum_assignment) recovers a shuffled mode order."""
    rs = system.fixed_hub_system(model_from(model_data("rotating-blade.toml")))
    p = rs.poles(10.0)
    shapes = p.shapes[:, p.values.imag > 0][:, :8]  # one of each conjugate pair
    shuffled = shapes[:, [3, 0, 7, 1, 6, 2, 5, 4]] * (2.0 - 1.0j)
    order = modal.track(shapes, shuffled)
    np.testing.assert_allclose(modal.mac(shapes, shuffled[:, order]).diagonal(), 1.0, rtol=1e-12)
    assert list(order) == [1, 3, 5, 0, 7, 6, 4, 2]


def test_poles_of_a_damped_oscillator():
    """m q'' + c q' + k q = 0: s = −ζω ± iω sqrt(1 − ζ²), ω = sqrt(k/m), ζ = c / (2 sqrt(k m));
    damping_ratio = ζ and frequency_hz = ω sqrt(1 − ζ²)/2π (1e-12)."""
    m, c, k = 2.0, 0.6, 800.0
    omega, zeta = np.sqrt(k / m), c / (2 * np.sqrt(k * m))
    p = modal.poles([[m]], [[c]], [[k]])
    expected = -zeta * omega + 1j * omega * np.sqrt(1 - zeta**2)
    np.testing.assert_allclose(np.sort_complex(p.values), [expected.conjugate(), expected])
    np.testing.assert_allclose(p.damping_ratio, zeta, rtol=1e-12)
    np.testing.assert_allclose(p.frequency_hz, omega * np.sqrt(1 - zeta**2) / (2 * np.pi))
    assert p.is_stable and not p.unstable


def test_undamped_modes_of_a_two_mass_chain():
    """ground —k— m —k— m: ω² = (3 ∓ √5) k / (2 m) (a textbook pair), shapes mass-normalised
    (φᵀ M φ = I); a massless middle node (singular M) leaves the series spring k/2."""
    m, k = 1.5, 600.0
    M, K = m * np.eye(2), k * np.array([[2.0, -1.0], [-1.0, 1.0]])
    modes = modal.undamped_modes(M, K)
    expected = np.sqrt((3 - np.array([1, -1]) * np.sqrt(5)) * k / (2 * m)) / (2 * np.pi)
    np.testing.assert_allclose(modes.frequency_hz, expected, rtol=1e-12)
    np.testing.assert_allclose(modes.shapes.T @ M @ modes.shapes, np.eye(2), atol=1e-12)
    singular = modal.undamped_modes(np.diag([0.0, m]), K)
    np.testing.assert_allclose(singular.frequency_hz, np.sqrt(k / 2 / m) / (2 * np.pi))


def test_whirl_sense_of_circular_orbits():
    """u = (1, −i, 0) e^{iωt}: Re u e^{iωt} = (cos ωt, sin ωt), counter-clockwise about +z —
    forward for a spin about +z, backward for −z; ω < 0 reverses it; a line orbit (1, 1, 0)
    and a mode with no amplitude have no sense ("")."""
    orbits = np.zeros((1, 3, 4), dtype=complex)
    orbits[0, :, 0] = [1.0, -1j, 0.0]
    orbits[0, :, 1] = [1.0, -1j, 0.0]
    orbits[0, :, 2] = [1.0, 1.0, 0.0]
    senses = modal.whirl_sense(orbits, [0.0, 0.0, 1.0], frequency=[10.0, -10.0, 10.0, 10.0])
    assert list(senses) == [1, -1, 0, 0]
    assert modal.whirl_label(senses) == ["FW", "BW", "", ""]
    assert modal.whirl_sense(orbits[:, :, 0], [0.0, 0.0, -1.0]) == -1
    assert modal.whirl_label(1) == "FW"


def test_growth_threshold_scales_with_the_spectrum():
    """The neutral band: UNSTABLE_TOLERANCE × max(max |γ|, 1); a growth of 1e-12 1/s among
    exponents of size 1e3 is round-off, 1e-3 1/s is not."""
    values = np.array([1e-12 + 1e3j, -1.0, 1e-3 + 1.0j])
    assert modal.growth_threshold(values) == pytest.approx(modal.UNSTABLE_TOLERANCE * 1e3)
    assert modal.growth_threshold(np.array([0.1j])) == modal.UNSTABLE_TOLERANCE
    assert list(modal.unstable_mask(values)) == [False, False, True]
