"""Sparse storage of the assembled systems (fem/system.py, fem/periodic.py, fem/coupling.py,
fem/prestress.py): forced ``sparse=True`` on small models against the dense assembly of the
same model, to round-off, and the default storage switch.

References: the dense assembly (a second implementation of every product: dense maps and
arrays instead of COO scatter and sparse products), and the documented size switch.
"""

import numpy as np
import pytest
import scipy.sparse as sp

from fem import coupling, prestress, system
from fem.periodic import SPARSE_SIZE, PeriodicSystem
from tests.helpers import model_data, model_from, offset_tilted_blade
from tests.models import hammond_fe

ROUND_OFF = 1e-13  # relative to the largest entry of each coefficient array


def models():
    """Small rotor models covering partial and full coupling, hinges, rigid links, lumped
    masses, a massless link beam (static condensation) and identical or dissimilar blades."""
    gr = model_data("ground-resonance-fe.toml")
    gr["rotors"][0]["beams"][0]["elements"] = 3
    dissimilar = model_data("hammond-rigid.toml")
    dissimilar["rotors"][0]["roots"][0]["c"] = [[4067.5], [4067.5], [4067.5], [0.0]]
    return {
        "ground-resonance-fe": (model_from(gr), 20.0),
        "wing-propeller": (model_from(model_data("wing-propeller.toml")), 500.0),
        "rotating-shaft": (model_from(model_data("rotating-shaft.toml")), 300.0),
        "hammond-dissimilar": (model_from(dissimilar), 27.0),
        "hammond-massless-link": (hammond_fe(link="beam"), 20.0),
    }


def dense(a) -> np.ndarray:
    return a.toarray() if sp.issparse(a) else np.asarray(a)


def relative(a, b) -> float:
    a, b = dense(a), dense(b)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(a)), 1e-300))


def series_difference(a, b) -> float:
    """Largest difference of two harmonic series (5 coefficients, dense or sparse), relative
    to the largest entry of any harmonic (a vanishing harmonic holds only round-off)."""
    a, b = np.array([dense(x) for x in a]), np.array([dense(x) for x in b])
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(a)), 1e-300))


@pytest.mark.parametrize("name", list(models()))
def test_forced_sparse_periodic_system_equals_dense(name):
    """periodic_system(…, sparse=True): the same coefficients (every harmonic of M, C, K),
    forcing, labels, blade metadata and T/N permutation as the dense assembly (the massless
    link model through the sparse static condensation)."""
    model, speed = models()[name]
    full = system.periodic_system(model, speed)
    thin = system.periodic_system(model, speed, sparse=True)
    assert not full.is_sparse and thin.is_sparse
    assert all(sp.issparse(c) for c in thin.mass + thin.damping + thin.stiffness)
    assert thin.labels == full.labels
    assert (thin.rotor_of, thin.blade_of, thin.blades) == (
        full.rotor_of,
        full.blade_of,
        full.blades,
    )
    assert (thin.permutation is None) == (full.permutation is None)
    if full.permutation is not None:
        np.testing.assert_array_equal(thin.permutation, full.permutation)
    for key in ("mass", "damping", "stiffness"):
        assert series_difference(getattr(full, key), getattr(thin, key)) < ROUND_OFF, key
    assert series_difference(full.forcing, thin.forcing) < ROUND_OFF or not np.any(full.forcing)
    assert full.is_time_invariant(1e-12) == thin.is_time_invariant(1e-12)


def test_massless_link_beam_is_condensed_in_both_storages(monkeypatch):
    """The massless link beam leaves coordinates without inertia; both storages condense
    the same ones statically (Guyan: dense solve, or one sparse LU of K_dd) and end with the
    same reduced size (their coefficients agree: the test above)."""
    model, speed = models()["hammond-massless-link"]
    seen = []
    condensed = PeriodicSystem.condensed

    def spy(self):
        seen.append((self.is_sparse, self.size, self.massless().size))
        return condensed(self)

    monkeypatch.setattr(PeriodicSystem, "condensed", spy)
    sizes = [system.periodic_system(model, speed, sparse=s).size for s in (False, True)]
    assert seen[0][1:] == seen[1][1:] and seen[0][2] > 0
    assert sizes[0] == sizes[1] == seen[0][1] - seen[0][2]


def test_periodic_system_conversions_and_evaluation():
    """dense() ∘ sparse() is the identity; matrices(t) and state_matrix(t) of a sparse
    system equal those of the dense one at arbitrary times."""
    model, speed = models()["wing-propeller"]
    full = system.periodic_system(model, speed)
    thin = full.sparse()
    assert thin.is_sparse and thin.sparse() is thin and full.dense() is full
    back = thin.dense()
    for key in ("mass", "damping", "stiffness"):
        np.testing.assert_array_equal(getattr(back, key), getattr(full, key))
    for t in np.random.default_rng(3).uniform(0.0, 1.0, 3):
        for a, b in zip(full.matrices(t), thin.matrices(t)):
            assert sp.issparse(b)
            assert relative(a, b) < ROUND_OFF
        assert relative(full.state_matrix(t), thin.state_matrix(t)) < 1e-12
    np.testing.assert_array_equal(thin.massless(), full.massless())


def test_rest_and_stationary_systems_in_sparse_storage():
    """rest_system / stationary_system / blade_model with sparse=True hold csr matrices equal
    to the dense ones (hinge springs and dampers included)."""
    data = model_data("hammond-rigid.toml")
    model = model_from(data)
    for build in (system.rest_system, system.stationary_system):
        full, thin = build(model), build(model, sparse=True)
        for key in ("mass", "damping", "stiffness"):
            assert sp.issparse(getattr(thin, key))
            assert relative(getattr(full, key), getattr(thin, key)) < ROUND_OFF
    full, thin = system.blade_model(model, 0, 3), system.blade_model(model, 0, 3, sparse=True)
    for key in ("mass", "damping", "stiffness", "geometric", "coriolis", "softening"):
        assert sp.issparse(getattr(thin, key))
        assert relative(getattr(full, key), getattr(thin, key)) < ROUND_OFF or not np.any(
            getattr(full, key)
        )


def test_default_storage_switch():
    """sparse=None: dense up to SPARSE_SIZE reduced coordinates, sparse above; a model with
    a [damping] table stays dense (its modal damping is a dense matrix)."""
    data = model_data("cantilever.toml")
    data["beams"][0]["elements"] = SPARSE_SIZE // 6 + 10
    assert system.rest_system(model_from(data)).is_sparse
    data["beams"][0]["elements"] = 20
    assert not system.rest_system(model_from(data)).is_sparse
    assert system.use_sparse(None, SPARSE_SIZE + 1) and not system.use_sparse(None, SPARSE_SIZE)
    damped = type("Model", (), {"damping": object()})()
    assert not system.use_sparse(None, 10 * SPARSE_SIZE, damped)
    assert system.use_sparse(True, 10, damped) and not system.use_sparse(False, 10**6)


def test_sparse_blade_form_equals_dense():
    """The kinetic-energy form of a blade built sparse (COO, an element's quadrature points
    summed first) and its coupled harmonic terms equal the dense ones."""
    model = offset_tilted_blade()
    component = system.blade_model(model, 0).component
    full = coupling.blade_form(component, 30.0, sparse=False)
    thin = coupling.blade_form(component, 30.0, sparse=True)
    assert sp.issparse(thin.quadratic) and not sp.issparse(full.quadratic)
    assert relative(full.quadratic, thin.quadratic) < ROUND_OFF
    np.testing.assert_allclose(thin.linear, full.linear, atol=1e-13 * np.max(np.abs(full.linear)))
    axis = np.asarray(model.rotors[0].axis)
    a, b = (coupling.coupled_terms(f, axis, 0.4, True) for f in (full, thin))
    for key in ("mass", "damping", "stiffness"):
        assert series_difference(getattr(a, key), getattr(b, key)) < ROUND_OFF, key
    assert series_difference(a.forcing, b.forcing) < ROUND_OFF


def test_sparse_static_prestress_equals_dense():
    """The centrifugal prestress solve by a sparse LU equals the dense Cholesky solve; a
    load that drives a mechanism is refused the same way in both storages."""
    model = model_from(model_data("rotating-blade.toml"))
    b = system.blade_model(model, 0)
    load = np.asarray(b.centrifugal)
    by_cholesky = prestress.static_solve(b.stiffness, load)
    by_lu = prestress.static_solve(sp.csr_matrix(b.stiffness), load)
    np.testing.assert_allclose(
        by_lu, by_cholesky, rtol=1e-10, atol=1e-14 * np.max(np.abs(by_cholesky))
    )
    K = np.diag([1.0, 2.0, 0.0])
    for stiffness in (K, sp.csr_matrix(K)):
        with pytest.raises(system.StructureError):
            prestress.static_solve(stiffness, np.array([0.0, 1.0, 1.0]), key="k")
        np.testing.assert_allclose(
            prestress.static_solve(stiffness, np.array([1.0, 2.0, 0.0])), [1.0, 1.0, 0.0]
        )
