"""The clamped cantilever (studies/models/cantilever.toml) against Euler–Bernoulli theory
(docs/contract/reference-values.md): bending frequencies in both planes and their convergence with the mesh.

Each validation file (tests/validation/) names its source and tolerance per test. Models are
the shipped files in studies/models/, edited in memory where a test needs a variant.
"""

import numpy as np

from fem import system
from tests.helpers import direction_fraction, model_data, model_from

BETA_L = np.array(
    [1.87510407, 4.69409113, 7.85475744, 10.99554073]
)  # docs/contract/reference-values.md


def cantilever_reference(data):
    """Analytic Euler–Bernoulli frequencies (Hz) of the shipped cantilever, both planes."""
    mat, sec = data["materials"]["steel"], data["sections"]["bar"]
    area = sec["b"] * sec["h"]
    length = np.linalg.norm(np.subtract(data["nodes"]["tip"], data["nodes"]["root"]))
    out = []
    for inertia in (sec["b"] * sec["h"] ** 3 / 12, sec["h"] * sec["b"] ** 3 / 12):
        out.append(
            BETA_L**2 * np.sqrt(mat["E"] * inertia / (mat["rho"] * area * length**4)) / (2 * np.pi)
        )
    return out


def cantilever_bending(data, elements):
    """FE bending frequencies (Hz) in the two planes, split by mode shape."""
    data["beams"][0]["elements"] = elements
    return bending_planes(system.rest_system(model_from(data)))


def bending_planes(rest):
    """The first four bending frequencies (Hz) of a cantilever's rest system in each of the
    two planes, split by mode shape."""
    modes = rest.modes(16)
    planes = ([], [])
    for f, shape in zip(modes.frequency_hz, modes.shapes.T):
        # plane 1: the soft direction (the bar lies flat, up = y: deflection along local z)
        soft = direction_fraction(shape, rest.labels, ("y", "rz"))
        stiff = direction_fraction(shape, rest.labels, ("z", "ry"))
        if max(soft, stiff) > 0.99:
            planes[0 if stiff < soft else 1].append(f)
    return [np.array(p[:4]) for p in planes]


def test_cantilever_both_planes_within_0p1_percent():
    """docs/contract/reference-values.md, Euler–Bernoulli cantilever: first four bending frequencies in
    both planes within 0.1 % with 20 elements."""
    data = model_data("cantilever.toml")
    reference = sorted(cantilever_reference(data), key=lambda r: r[0])
    computed = sorted(cantilever_bending(data, 20), key=lambda c: c[0])
    for ref, fe in zip(reference, computed):
        np.testing.assert_allclose(fe, ref, rtol=1e-3, err_msg="cantilever vs analytic (0.1 %)")


def test_cantilever_mesh_convergence_order():
    """Hermite cubic beams converge as h⁴ in frequency (second method: the analytic value
    as the limit). The observed order of the 4th mode between 5, 10 and 20 elements is ~4."""
    data = model_data("cantilever.toml")
    reference = min(cantilever_reference(data), key=lambda r: r[0])[3]
    errors = []
    for n in (5, 10, 20):
        fe = min(cantilever_bending(model_data("cantilever.toml"), n), key=lambda c: c[0])
        errors.append(abs(fe[3] - reference) / reference)
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all((orders > 3.5) & (orders < 4.5)), f"observed orders {orders}, errors {errors}"
