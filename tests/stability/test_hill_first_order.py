"""whirlmb.stability.hill_first_order, the FFT first-order Hill matrix kept as the
cross-check of the second-order method: its Fourier coefficients rebuild A(t) between the
samples, and both formulations give the same exponents (two discretisations of the same
equations)."""

from __future__ import annotations

import numpy as np

from fem import system as fem_system
from tests.helpers import matched_distance
from tests.models import ONE_DAMPER_OFF, hammond_fe
from whirlmb.reference_models import hammond_equations
from whirlmb.stability.floquet import floquet
from whirlmb.stability.hill import hill
from whirlmb.stability.hill_first_order import fourier_coefficients, hill_first_order
from whirlmb.stability.integrators import state_matrix


def test_fe_model_time_varying_mass_fourier_series():
    """The FE ground-resonance system (time-varying M): the FFT coefficients rebuild A(t) at
    off-sample times to 1e-12 relative, and Hill matches Floquet (1e-8 relative)."""
    system = fem_system.periodic_system(hammond_fe(), 31.42)
    samples = 64
    coefficients = fourier_coefficients(system, samples)
    orders = np.fft.fftfreq(samples, 1.0 / samples)
    for t in (0.0123, 0.0917):
        phases = np.exp(1j * orders * system.speed * t)
        rebuilt = np.tensordot(phases, coefficients, 1).real
        exact = state_matrix(system, t)
        assert np.max(np.abs(rebuilt - exact)) < 1e-12 * np.max(np.abs(exact))
    reference = floquet(system, rtol=1e-12, atol=1e-14)
    result = hill(system, 4)
    assert abs(result.max_growth - reference.max_growth) <= 1e-8 * max(
        abs(reference.max_growth), 1.0
    )


def test_second_order_equals_first_order():
    """The quadratic problem on the exact harmonics and the first-order Hill matrix of the
    FFT of A(t) = [[0, I], [−M⁻¹K, −M⁻¹C]] are two discretisations of the same equations:
    the same exponents (1e-9 1/s, Im included) at H = 6 on Hammond's equations with one
    damper off and on the FE ground-resonance model (time-varying M)."""
    for system in (
        hammond_equations(26.0, **ONE_DAMPER_OFF),
        fem_system.periodic_system(hammond_fe(), 31.42),
    ):
        second, first = hill(system, 6, check=False), hill_first_order(system, 6)
        assert second.exponents.size == first.exponents.size == 2 * system.size
        assert matched_distance(second.exponents, first.exponents) < 1e-9
