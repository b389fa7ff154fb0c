"""Modal tools of fem/modal.py: modal damping, MAC tracking, poles, growth thresholds and
whirl sense, against closed forms and constructed cases."""

import numpy as np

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
