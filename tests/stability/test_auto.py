"""The default path (whirlmb.stability.auto): the method chosen per system, and a Floquet
analysis of a stiff finite-element model that is fast, reduced, converged and right with
no options — each checked against an independent route (the exact Coleman system, a second
reduction with another integrator, the LTI eigen-analysis)."""

import numpy as np
import pytest

from fem import modal, system
from fem.reduction import Reduction, reduce_system
from tests.helpers import MODELS
from tests.stability.fe_models import disk_on_shaft, ground_resonance_16
from whirlmb.model import load_model
from whirlmb.stability.auto import choose_method, default_floquet
from whirlmb.stability.coleman import coleman
from whirlmb.stability.floquet import floquet


@pytest.fixture(scope="module")
def ground_resonance():
    return ground_resonance_16()


def test_method_choice_follows_the_system():
    """Identical blades on Hammond's anisotropic hub: Coleman is exact with the hub coordinates
    inertial (tests/stability/test_coleman.py); one lag damper inoperative: periodic, Floquet;
    an isotropic rigid rotor: time-invariant."""
    rigid = load_model(MODELS / "hammond-rigid.toml")
    choice = choose_method(system.periodic_system(rigid, 26.0))
    assert choice.method == "coleman" and "identical blades" in choice.reason
    assert choice.coleman.exact
    choice = choose_method(system.periodic_system(ground_resonance_16(4, dissimilar=True), 26.0))
    assert choice.method == "floquet" and "not identical" in choice.reason
    assert choose_method(system.periodic_system(disk_on_shaft(), 100.0)).method == "lti"


@pytest.mark.parametrize("speed", [19.0, 27.0, 28.0])
def test_default_floquet_of_the_fe_ground_resonance_model_equals_coleman(ground_resonance, speed):
    """The issue's acceptance: the thesis FE model (4 × 16 elements, 386 coordinates),
    default Floquet within 1e-3 1/s of the exact Coleman system at 19, 27 and 28 rad/s. The
    default reduces (band error far below its tolerance), integrates with Newmark from the
    band and refines until converged; measured agreement ~1e-6 1/s after extrapolation."""
    ps = system.periodic_system(ground_resonance, speed)
    reference = coleman(ps)
    assert reference.exact
    run = default_floquet(ps)
    assert run.reduced is not None and run.size < ps.size / 4, run.note
    assert run.result.converged, run.result.warnings
    assert abs(run.result.max_growth - reference.max_growth) < 1e-3
    assert abs(run.result.max_growth - reference.max_growth) < 3 * run.result.growth_error


def test_dissimilar_blades_agree_with_a_second_route():
    """One lag damper inoperative (Coleman not exact): the default path (its own reduction,
    steps from the band, Richardson-extrapolated) against another reduction (12
    fixed-interface blade modes with static corrections) integrated plainly at 2560 Newmark
    steps (error ~1e-6 1/s, second order) — within 1e-4 1/s at an unstable speed."""
    ps = system.periodic_system(ground_resonance_16(dissimilar=True), 27.0)
    run = default_floquet(ps)
    assert run.result.converged, run.result.warnings
    second = reduce_system(ps, Reduction(None, 12, static=True)).system
    other = floquet(second, "newmark", steps=2560, check=False)
    assert run.result.max_growth > 0.5 and other.max_growth > 0.5
    assert abs(run.result.max_growth - other.max_growth) < 1e-4


def test_disk_on_shaft_default_floquet_has_the_lti_whirl_frequencies():
    """An isotropic rotor on a shaft: time-invariant, so the default Floquet gives the
    LTI spectrum (whirl frequencies to 1e-5, forward/backward split by the gyroscopic
    terms), no spurious value in the band and no growth rate above 1e-6 1/s."""
    ps = system.periodic_system(disk_on_shaft(), 314.16)
    run = default_floquet(ps)
    result = run.result
    poles = modal.poles(*ps.averaged()).values
    lti = np.sort(poles[(poles.imag > 0) & (np.abs(poles) <= result.band)].imag)
    mine = np.sort(result.resolved_exponents[result.resolved_exponents.imag > 0].imag)
    assert lti.size >= 4 and mine.size == lti.size
    np.testing.assert_allclose(mine, lti, rtol=1e-5)
    assert result.max_growth < 1e-6


def test_integrated_shaft_reports_stiff_modes_apart():
    """The same shaft integrated by Newmark on the full model (the path a periodic system
    takes): the unresolved stiff modes (axial and high bending, up to ~10⁶ rad/s) are
    classified parasitic by their velocity quotient and reported apart, placed near their
    true frequencies; the in-band exponents are neutral (no spurious growth) and their
    frequencies converge to the LTI ones."""
    ps = system.periodic_system(disk_on_shaft(), 314.16)
    result = floquet(ps, "newmark", steps=600)
    parasitic = result.parasitic_exponents
    assert parasitic.size > 100
    assert np.min(np.abs(parasitic)) > result.band
    assert abs(result.max_growth) < 1e-6
    poles = modal.poles(*ps.averaged()).values
    lti = np.sort(poles[(poles.imag > 0) & (np.abs(poles) <= result.band)].imag)
    mine = np.sort(result.resolved_exponents[result.resolved_exponents.imag > 0].imag)
    np.testing.assert_allclose(mine, lti, rtol=1e-3)
