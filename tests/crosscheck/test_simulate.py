"""crosscheck.simulate: the simulation keeps what the physics conserves (the Jacobi
integral of an isotropic, undamped system with a prescribed spin, partial and full
coupling), the rotor turns as prescribed, and the default-solver rule.
"""

import numpy as np
import pytest

from crosscheck.builder import build
from crosscheck.perturbation import default_perturbation
from crosscheck.simulate import default_solver, drive_angle, energy, simulate
from tests.crosscheck.models import BLADE, hammond
from tests.models import pivot_rotor
from whirlmb.model import load_model

pytestmark = pytest.mark.filterwarnings("error::DeprecationWarning")


# --- energy ---------------------------------------------------------------------------
def test_jacobi_energy_of_an_undamped_stable_case_is_conserved():
    """With a prescribed spin the drive works on the blades, so kinetic + potential energy
    is not conserved; the Jacobi integral J = T + V − Ω L_z is, exactly, when the hub is
    isotropic (M_x = M_y; Hammond's rotor, stable at 10 rad/s). The perturbation's share,
    J(t) − J_steady(t) (the unperturbed run removes the O(h²) constraint drift of the
    index-2 solver), stays within 1 % over 10 revolutions (measured 0.06 %), and T + V does
    vary by far more than that share."""
    model = hammond(M=(8026.6, 8026.6))
    speed, step = 10.0, 1e-3
    duration = 10 * 2 * np.pi / speed
    steady = build(model, speed, perturbation={})
    reference = energy(steady, simulate(steady, duration, step))
    system = build(model, speed, perturbation=default_perturbation(model, 1e-2))
    history = simulate(system, duration, step)
    result = energy(system, history)
    share = result.jacobi - reference.jacobi
    assert share[0] > 0.5
    assert np.ptp(share) < 0.01 * share[0], f"J varied by {np.ptp(share) / share[0]:.2%}"
    mechanical = result.kinetic + result.potential - reference.kinetic - reference.potential
    assert np.ptp(mechanical) > 10 * share[0]


@pytest.mark.parametrize("hub_inertia", [0.0, 0.7])
def test_jacobi_integral_of_the_tilting_rotor_is_conserved(hub_inertia):
    """Undamped, stable: with the spin prescribed relative to the tilting hub, the Jacobi
    integral of the tilt coordinates, J = T + V − Ω L (L: the rotor's angular momentum
    about its current, tilted axis; = T₂ − T₀ + V for this axisymmetric rotor), is
    conserved while T + V is not. The perturbation's share (the unperturbed run removes the
    constraint drift) stays within 1e-4 over 10 revolutions (measured 5e-7): the
    trapezoidal rule adds no damping."""
    model = pivot_rotor(hub_inertia=hub_inertia)
    speed, step = 100.0, 2.5e-4
    duration = 10 * 2 * np.pi / speed
    steady = build(model, speed, perturbation={})
    reference = energy(steady, simulate(steady, duration, step))
    system = build(model, speed, perturbation=default_perturbation(model, 0.1))
    result = energy(system, simulate(system, duration, step))
    share = result.jacobi - reference.jacobi
    assert share[0] > 0.01
    assert np.ptp(share) < 1e-4 * share[0], f"J varied by {np.ptp(share) / share[0]:.2e}"
    mechanical = result.kinetic + result.potential - reference.kinetic - reference.potential
    assert np.ptp(mechanical) > share[0]


# --- the drive ----------------------------------------------------------------------------
def test_drive_turns_at_the_prescribed_speed(thesis_model):
    system = build(thesis_model, 26.0, perturbation={"hub.x": 1e-3})
    history = simulate(system, 0.5, 1e-3)
    angle = drive_angle(system, history, system.drives[0])
    np.testing.assert_allclose(angle, 26.0 * history.time, atol=1e-9)
    assert angle[-1] > 12.9


# --- solver ---------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "path, solver",
    [
        ("studies/models/hammond-rigid.toml", "trapezoidal"),  # rigid blades
        (BLADE, "generalized-alpha"),  # flexible blade
        ("studies/models/rotating-shaft.toml", "generalized-alpha"),  # shaft and blades
        ("studies/models/cantilever.toml", "generalized-alpha"),  # a stationary beam
    ],
)
def test_default_solver_is_generalized_alpha_with_beams(path, solver):
    """One rule: generalized-α when the model has a beam (stationary or blade), else the
    non-dissipative trapezoidal rule."""
    assert default_solver(load_model(path)) == solver


def test_simulate_uses_the_default_solver_and_refuses_bad_settings(thesis_model):
    system = build(thesis_model, 26.0, perturbation={})
    assert simulate(system, 0.01, 1e-3).solver == "trapezoidal"
    with pytest.raises(ValueError, match="solver 'euler'"):
        simulate(system, 0.01, 1e-3, solver="euler")
    with pytest.raises(ValueError, match="must be positive"):
        simulate(system, 0.01, 0.0)


def test_energy_needs_rigid_blades():
    """energy() covers point masses, rigid bodies and springs: a beam model is refused."""
    system = build(load_model(BLADE), 10.0, perturbation={})
    with pytest.raises(NotImplementedError):
        energy(system, None)
