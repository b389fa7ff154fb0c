"""Multi-blade (Coleman) transform on sparse systems and its public weights
(whirlmb/stability/coleman.py).

References: the dense transform of the same system (every pole by balanced geev), the
analytic properties of a conservative gyroscopic system (poles on the imaginary axis) and of
the multi-blade basis (orthogonality of the cos/sin weights over the blades), and Floquet's
monodromy (Coleman eigenpairs are its eigenpairs: a second method).
"""

import numpy as np
import pytest
import scipy.sparse as sp

from fem import system
from studies import rotating_shaft
from tests.helpers import model_data, model_from
from whirlmb.model import load_model
from whirlmb.stability import coleman as coleman_module
from whirlmb.stability.coleman import (
    coleman,
    floquet_residual,
    multiblade_slots,
    multiblade_weight,
)
from whirlmb.stability.floquet import floquet


def in_band_distance(values, reference, band, scale):
    """Largest distance of ``values`` to the nearest ``reference`` pole with |s| ≤ band,
    relative to max(|s|, scale); and the two counts."""
    reference = reference[np.abs(reference) <= band]
    gap = np.min(np.abs(values[:, None] - reference[None, :]), axis=1)
    return float(np.max(gap / np.maximum(np.abs(values), scale))), values.size, reference.size


@pytest.mark.parametrize("speed", [100.0, 500.0])
def test_sparse_shaft_coleman_is_conservative(speed):
    """The rotating shaft in sparse storage: B(t), the products and the average sparse; the
    poles with |s| ≤ 4000 rad/s by shift-invert are those of the dense transform (1e-9) and
    all on the imaginary axis (< 1e-6 1/s, as test_shaft_coleman_is_conservative)."""
    shaft = load_model(rotating_shaft.MODEL)
    dense = coleman(system.periodic_system(shaft, speed))
    thin = coleman(system.periodic_system(shaft, speed, sparse=True), bound=4000.0)
    assert sp.issparse(thin.mass) and sp.issparse(thin.state_basis)
    assert thin.exact and dense.exact
    distance, found, expected = in_band_distance(thin.exponents, dense.exponents, 4000.0, 1.0)
    assert found == expected and distance < 1e-9
    assert np.max(np.abs(thin.exponents.real)) < 1e-6


def test_sparse_coleman_of_dissimilar_blades_keeps_its_periodicity():
    """One lag damper inoperative (hammond-rigid): the residual periodicity measured on the
    sparse samples equals the dense one, the averaged matrices agree, and so do the poles."""
    data = model_data("hammond-rigid.toml")
    data["rotors"][0]["roots"][0]["c"] = [[4067.5], [4067.5], [4067.5], [0.0]]
    ps = system.periodic_system(model_from(data), 27.0)
    dense, thin = coleman(ps), coleman(ps.sparse())
    assert not dense.exact
    np.testing.assert_allclose(thin.periodicity, dense.periodicity, rtol=1e-12)
    for a, b in zip(
        (dense.mass, dense.damping, dense.stiffness), (thin.mass, thin.damping, thin.stiffness)
    ):
        np.testing.assert_allclose(b.toarray(), a, atol=1e-13 * np.max(np.abs(a)))
    distance, found, expected = in_band_distance(thin.exponents, dense.exponents, np.inf, 27.0)
    assert found == expected and distance < 1e-12


def test_sparse_coleman_eigenpairs_are_floquet_eigenpairs():
    """Second method: the Coleman eigenpairs of the sparse transform, pushed through the
    Floquet monodromy of the same (dense) system, return as e^{λT} — the same residual as
    with the dense transform (the shaft: identical blades, exact)."""
    shaft = load_model(rotating_shaft.MODEL)
    ps = system.periodic_system(shaft, 250.0)
    result = floquet(ps, integrator="newmark", steps=400, check=False)
    dense = floquet_residual(ps, result, 16, coleman(ps))
    thin = floquet_residual(ps, result, 16, coleman(ps.sparse(), bound=3000.0))
    assert dense < 0.02
    np.testing.assert_allclose(thin, dense, rtol=1e-6)


def test_large_dense_system_is_averaged_sparse_and_returned_dense(monkeypatch):
    """A dense system above DENSE_BASIS_SIZE (the limit lowered here to reach it with a small
    model) is transformed in sparse storage and handed back dense: the same averaged
    matrices (1e-13), periodicity and poles (1e-12) as the dense transform, dense arrays."""
    data = model_data("hammond-rigid.toml")
    data["rotors"][0]["roots"][0]["c"] = [[4067.5], [4067.5], [4067.5], [0.0]]
    ps = system.periodic_system(model_from(data), 27.0)
    reference = coleman(ps)
    monkeypatch.setattr(coleman_module, "DENSE_BASIS_SIZE", 2)
    large = coleman(ps)
    assert isinstance(large.mass, np.ndarray) and isinstance(large.state_basis, np.ndarray)
    for a, b in zip(
        (reference.mass, reference.damping, reference.stiffness),
        (large.mass, large.damping, large.stiffness),
    ):
        np.testing.assert_allclose(b, a, atol=1e-13 * np.max(np.abs(a)))
    np.testing.assert_allclose(large.state_basis, reference.state_basis, atol=1e-15)
    np.testing.assert_allclose(large.periodicity, reference.periodicity, rtol=1e-12)
    distance, found, expected = in_band_distance(large.exponents, reference.exponents, np.inf, 27.0)
    assert found == expected and distance < 1e-12


@pytest.mark.parametrize("blades", [3, 4, 5, 6])
def test_multiblade_weights_are_orthogonal_over_the_blades(blades):
    """Analytic: at any azimuth, the weights W[k, j] of slot j on blade k satisfy
    WᵀW = diag(N, N/2, …, N/2[, N]) (collective and differential N, cyclic N/2), and the
    returned derivatives are those of the weights (central differences, 1e-7)."""
    slots = multiblade_slots(blades)
    assert len(slots) == blades and slots[0] == (0, "collective")
    for phase in (0.0, 0.7, 2.9):
        psi = phase + 2 * np.pi * np.arange(blades) / blades
        W = np.array(
            [[multiblade_weight(h, kind, psi[k], k)[0] for h, kind in slots] for k in range(blades)]
        )
        expected = [
            blades if kind in ("collective", "differential") else blades / 2 for _, kind in slots
        ]
        np.testing.assert_allclose(W.T @ W, np.diag(expected), atol=1e-12)
        for h, kind in slots:
            w, dw, ddw = multiblade_weight(h, kind, phase, 1)
            step = 1e-4
            ahead, behind = (multiblade_weight(h, kind, phase + d, 1)[0] for d in (step, -step))
            assert abs((ahead - behind) / (2 * step) - dw) < 1e-7
            assert abs((ahead - 2 * w + behind) / step**2 - ddw) < 1e-4
