"""whirlmb.stability.hill_matrices, the second-order Hill problem assembled sparse on the
exact harmonics: sparse coefficient stacks give the dense result."""

from __future__ import annotations

import dataclasses

import scipy.sparse as sp

from fem import system as fem_system
from tests.helpers import matched_distance
from tests.models import hammond_fe
from whirlmb.stability.hill import hill


def test_sparse_coefficients_give_the_dense_result():
    """A PeriodicSystem whose coefficient stacks are tuples of five scipy.sparse matrices
    (the sparse FE path) gives the exponents of the dense one."""
    dense = fem_system.periodic_system(hammond_fe(c_b=[4067.5] * 3 + [0.0]), 31.42)
    stacks = {
        name: tuple(sp.csr_matrix(part) for part in getattr(dense, name))
        for name in ("mass", "damping", "stiffness")
    }
    sparse = dataclasses.replace(dense, **stacks)
    a, b = hill(dense, 4, check=False), hill(sparse, 4, check=False)
    assert matched_distance(a.exponents, b.exponents) < 1e-10
