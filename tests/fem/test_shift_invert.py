"""The shift-invert eigen-solvers of fem/modal.py (sparse or large input) against the
dense LAPACK path on the same matrices, analytic values and analytic properties.

References: analytic Euler–Bernoulli cantilever frequencies (docs/contract/reference-values.md, as in
tests/validation/test_cantilever.py); the dense solution of mid-size models (eigh / balanced geev, every
eigenvalue); conservative gyroscopic systems have every pole on the imaginary axis.
"""

import numpy as np
import pytest
import scipy.linalg as la
import scipy.sparse as sp

from fem import modal, system
from studies import rotating_shaft
from tests.helpers import model_data, model_from
from tests.validation.test_cantilever import bending_planes, cantilever_reference
from whirlmb.model import load_model
from whirlmb.stability.coleman import coleman


def nearest_distance(values, reference, scale):
    """Per value: distance to the nearest reference value, relative to max(|s|, scale)."""
    values, reference = np.asarray(values), np.asarray(reference)
    gap = np.min(np.abs(values[:, None] - reference[None, :]), axis=1)
    return gap / np.maximum(np.abs(values), scale)


def test_sparse_cantilever_matches_analytic_frequencies():
    """docs/contract/reference-values.md Euler–Bernoulli cantilever, 200 elements (1200 DOFs), stored
    sparse: the shift-invert modes give the first four bending frequencies of both planes
    within 1e-6 of the analytic values (the dense path reaches 2e-6 here: its round-off,
    eps × ω_max², grows with the mesh; at 20 elements tests/validation/test_cantilever.py allows 1e-3)."""
    data = model_data("cantilever.toml")
    data["beams"][0]["elements"] = 200
    rest = system.rest_system(model_from(data), sparse=True)
    assert rest.is_sparse
    computed = sorted(bending_planes(rest), key=lambda c: c[0])
    reference = sorted(cantilever_reference(data), key=lambda r: r[0])
    for fe, ref in zip(computed, reference):
        np.testing.assert_allclose(fe, ref, rtol=1e-6)


@pytest.mark.parametrize("name", ["wing-propeller.toml", "ground-resonance-fe.toml"])
def test_sparse_modes_match_dense(name):
    """The 12 lowest undamped modes of a structure at rest (~200 DOFs): shift-invert on the
    sparse matrices against dense eigh — frequencies to 1e-7, mass-normalised shapes in the
    span of the dense ones (the rotor's blades give repeated frequencies, so shapes are
    compared as subspaces: the span of 16 dense modes holds a cluster cut at the 12th)."""
    rest = system.rest_system(model_from(model_data(name)))
    dense = modal.undamped_modes(rest.mass, rest.stiffness, 16)
    M, K = sp.csr_matrix(rest.mass), sp.csr_matrix(rest.stiffness)
    shifted = modal.undamped_modes(M, K, 12)
    np.testing.assert_allclose(shifted.frequency_hz, dense.frequency_hz[:12], rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(shifted.shapes.T @ rest.mass @ shifted.shapes, np.eye(12), atol=1e-9)
    # each shifted shape lies in the dense modes' span (M-orthogonal projection)
    residual = shifted.shapes - dense.shapes @ (dense.shapes.T @ rest.mass @ shifted.shapes)
    assert np.max(np.linalg.norm(residual, axis=0) / np.linalg.norm(shifted.shapes, axis=0)) < 1e-5


def test_singular_mass_modes_match_the_generalised_problem():
    """Massless DOFs (a spring chain with a massless node): the shift-invert Lanczos finds
    the finite eigenvalues of the dense generalised problem (eig, infinite ones dropped)."""
    n = 40
    K = sp.diags([-np.ones(n - 1), 2.0 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1]) * 1e4
    masses = np.linspace(1.0, 3.0, n)
    masses[[7, 21]] = 0.0
    M = sp.diags(masses)
    dense = modal.undamped_modes(M.toarray(), K.toarray())
    shifted = modal.undamped_modes(M.tocsr(), K.tocsr(), 6)
    np.testing.assert_allclose(shifted.frequency_hz, dense.frequency_hz[:6], rtol=1e-10)


@pytest.fixture(scope="module")
def shaft_coleman():
    """Coleman matrices of the rotating shaft at 500 rad/s (150 DOFs; undamped,
    gyroscopic: the conservative case of test_shaft_coleman_is_conservative)."""
    shaft = load_model(rotating_shaft.MODEL)
    return coleman(system.periodic_system(shaft, 500.0))


@pytest.mark.parametrize("bound", [2000.0, 20000.0])
def test_poles_within_a_bound_keep_conservative_system_on_the_axis(shaft_coleman, bound):
    """All poles with |s| ≤ bound by shift-invert on the sparse Coleman matrices: the same
    set as the dense balanced geev (count, and values to 1e-9 relative), every real part at
    round-off (< 1e-6 1/s as the dense test; measured 1e-9 at |s| = 2e4: the state scaling
    of QuadraticShiftInvert, without which it was 5e-6)."""
    t = shaft_coleman
    dense = modal.poles(t.mass, t.damping, t.stiffness).values
    reference = dense[np.abs(dense) <= bound]
    M, C, K = (sp.csr_matrix(x) for x in (t.mass, t.damping, t.stiffness))
    found = modal.poles(M, C, K, bound=bound).values
    assert found.size == reference.size
    assert np.max(nearest_distance(found, reference, 1.0)) < 1e-9
    assert np.max(np.abs(found.real)) < 1e-6


def test_poles_near_a_shift_match_dense(shaft_coleman):
    """The 12 poles nearest a shift on the imaginary axis: shift-invert against the 12
    nearest of all dense poles (1e-11 relative), displacement shapes satisfying the
    quadratic eigenproblem (residual 1e-9 of its terms)."""
    t = shaft_coleman
    shift = 900.0j
    dense = modal.poles(t.mass, t.damping, t.stiffness, 12, near=shift).values
    M, C, K = (sp.csr_matrix(x) for x in (t.mass, t.damping, t.stiffness))
    near = modal.poles(M, C, K, 12, near=shift)
    np.testing.assert_allclose(np.sort(np.abs(near.values - shift)), np.sort(np.abs(dense - shift)))
    assert np.max(nearest_distance(near.values, dense, 1.0)) < 1e-11
    u, s = near.shapes, near.values
    residual = (M @ u) * s**2 + (C @ u) * s + K @ u
    scale = np.abs(s) ** 2 * np.abs(M @ u) + np.abs(s) * np.abs(C @ u) + np.abs(K @ u)
    assert np.max(np.linalg.norm(residual, axis=0) / np.linalg.norm(scale, axis=0)) < 1e-9


def test_damped_poles_within_a_bound_match_dense():
    """A damped, non-conservative case (the ground-resonance FE model at rest with the
    thesis's hub dampers and a lag damper inoperative, time-averaged at 27 rad/s): every
    pole with |s| ≤ 300 rad/s by shift-invert equals the dense set to 1e-9."""
    data = model_data("ground-resonance-fe.toml")
    data["springs"][0]["c"] = [51078.7, 25539.3, 0.0, 0.0, 0.0, 0.0]
    ps = system.periodic_system(model_from(data), 27.0)
    M, C, K = ps.averaged()
    dense = modal.poles(M, C, K).values
    reference = dense[np.abs(dense) <= 300.0]
    found = modal.poles_within(sp.csr_matrix(M), sp.csr_matrix(C), sp.csr_matrix(K), 300.0)
    assert found.values.size == reference.size
    assert np.max(nearest_distance(found.values, reference, 27.0)) < 1e-9
    assert np.any(found.values.real < -1e-3), "the dampers act"


def test_count_modes_below_is_the_inertia_count():
    """Sylvester's law of inertia on one sparse factor counts the eigenvalues of the
    symmetric (K, M) below ω², as the dense eigenvalues do."""
    rest = system.rest_system(model_from(model_data("wing-propeller.toml")))
    omega = np.sqrt(la.eigh(rest.stiffness, rest.mass, eigvals_only=True).clip(0))
    M, K = sp.csr_matrix(rest.mass), sp.csr_matrix(rest.stiffness)
    for bound in (50.0, 500.0, 5000.0):
        assert modal.count_modes_below(M, K, bound) == np.count_nonzero(omega < bound)


def test_large_sparse_input_without_a_count_gets_the_default_count():
    """A sparse system above SHIFT_INVERT_SIZE asked for 'all' poles returns the
    DEFAULT_POLE_COUNT nearest the origin (documented), equal to those of the nearest-count
    call."""
    n = modal.SHIFT_INVERT_SIZE + 10
    K = sp.diags([-np.ones(n - 1), 2.0 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1], format="csr")
    M = sp.identity(n, format="csr")
    C = 1e-3 * K
    default = modal.poles(M, C, K + 1e-3 * M)
    explicit = modal.poles_near(M, C, K + 1e-3 * M, modal.DEFAULT_POLE_COUNT, 0.0)
    assert default.values.size == modal.DEFAULT_POLE_COUNT
    np.testing.assert_allclose(np.sort_complex(default.values), np.sort_complex(explicit.values))
