"""The Goland wing (studies/models/goland.toml): its modes and its flutter against published
values.

References:
* Modes: 7.66, 15.23, 38.79 Hz with the mass centre 10 % chord aft of the elastic axis
  (converged Ritz result); with zero offset, first bending 49.5 rad/s and first torsion
  87.1 rad/s (docs/contract/reference-values.md "Goland wing").
* Flutter with Theodorsen strip theory at ρ = 1.225 kg/m³: 137.2 m/s at 70.7 rad/s
  ("exact", Patil, Hodges & Cesnik, J. Aircraft 2001, Table 2; docs/contract/reference-values.md).
  Acceptance: within 2 %; the p-k and k methods agree.
"""

import numpy as np

from fem import system
from tests.helpers import direction_fraction, model_data, model_from
from tests.models import goland
from tests.references import GOLAND_FLUTTER_FREQUENCY as FLUTTER_FREQUENCY
from tests.references import GOLAND_FLUTTER_SPEED as FLUTTER_SPEED
from whirlmb.analysis import run_modes
from whirlmb.flutter import run_flutter


def test_goland_coupled_modes():
    """Goland wing with the mass centre 10 % chord aft of the elastic axis: first three
    coupled modes within 1.5 % of 7.66, 15.23, 38.79 Hz (issue 2; converged Ritz result).
    With 20 elements we get 7.664, 15.217, 38.830 Hz."""
    result = run_modes(model_from(model_data("goland.toml")), 3)
    np.testing.assert_allclose(result.frequency_hz, [7.66, 15.23, 38.79], rtol=0.015)


def test_goland_uncoupled_bending_and_torsion():
    """docs/contract/reference-values.md Goland: with zero offset (I_α about the elastic axis kept at
    8.66 kg m) first bending 49.5 rad/s and first torsion 87.1 rad/s, within 0.5 %."""
    data = model_data("goland.toml")
    section = next(iter(data["sections"].values()))
    chord = 1.8288
    i_alpha = 35.71 * ((0.25 * chord) ** 2 + (0.10 * chord) ** 2)  # parallel axis
    section["cg_offset"] = [0.0, 0.0]
    section["mass_radius_of_gyration"] = float(np.sqrt(i_alpha / 35.71))
    rest = system.rest_system(model_from(data))
    modes = rest.modes(6)
    omega = 2 * np.pi * modes.frequency_hz
    torsion = [
        w
        for w, s in zip(omega, modes.shapes.T)
        if direction_fraction(s, rest.labels, ("ry",)) > 0.99
    ]
    bending = [
        w
        for w, s in zip(omega, modes.shapes.T)
        if direction_fraction(s, rest.labels, ("z", "rx")) > 0.99
    ]
    np.testing.assert_allclose(bending[0], 49.5, rtol=5e-3, err_msg="Goland first bending")
    np.testing.assert_allclose(torsion[0], 87.1, rtol=5e-3, err_msg="Goland first torsion")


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
