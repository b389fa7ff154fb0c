"""Whole models rotated in space: a correct 3D formulation gives the same frequencies and
poles (a property, not a value: the reference is the unrotated model)."""

import numpy as np

from fem import system
from tests.helpers import model_data, model_from, random_rotation
from whirlmb.analysis import run_modes


def rotate_vectors(table, Q, keys):
    for key in keys:
        if key in table:
            table[key] = list(Q @ np.asarray(table[key], dtype=float))


def test_results_invariant_under_rotation_of_the_model():
    """Rotating the whole Goland wing in space (nodes and up vectors) leaves its
    frequencies unchanged (1e-8 relative; round-off of the eigen-solve is ~1e-9): a property of a correct 3D formulation."""
    data = model_data("goland.toml")
    Q = random_rotation(7)
    rotate_vectors(data["nodes"], Q, list(data["nodes"]))
    for b in data["beams"]:
        rotate_vectors(b, Q, ("up",))
    reference = run_modes(model_from(model_data("goland.toml")), 8).frequency_hz
    rotated = run_modes(model_from(data), 8).frequency_hz
    np.testing.assert_allclose(rotated, reference, rtol=1e-8)


def test_rotating_results_invariant_under_rotation_of_the_model():
    """The rotating blade with blade geometry and spin axis rotated together: same
    rotating-frame poles (Coriolis, softening and prestress terms): the lowest 20 to 1e-8
    (the axial modes near 1e5 rad/s carry ~1e-6 round-off and are left out)."""
    data = model_data("rotating-blade.toml")
    Q = random_rotation(3)
    rotor = data["rotors"][0]
    rotate_vectors(rotor, Q, ("axis",))
    rotate_vectors(rotor["nodes"], Q, list(rotor["nodes"]))
    speed = 30.0
    reference = system.fixed_hub_system(model_from(model_data("rotating-blade.toml"))).poles(speed)
    rotated = system.fixed_hub_system(model_from(data)).poles(speed)
    lowest = np.sort(np.abs(reference.values.imag))[:40:2]
    np.testing.assert_allclose(np.sort(np.abs(rotated.values.imag))[:40:2], lowest, rtol=1e-8)
