"""The second-order Hill matrices of a periodic system, assembled sparse from its exact harmonics.

``M(t) = Σ_{k=−2}^{2} M_k e^{ikΩt}`` with the complex coefficients of the stored real ones
``[0, 1c, 1s, 2c, 2s]``: ``M_0 = M_0``, ``M_{±1} = (M_1c ∓ i M_1s)/2``,
``M_{±2} = (M_2c ∓ i M_2s)/2`` (the same for C and K). Harmonic balance of
``q = e^{λt} Σ_{l=−H}^{H} c_l e^{ilΩt}`` (derivation: :mod:`whirlmb.stability.hill`) gives
``Q(λ) c = (λ² M̂ + λ Ĉ + K̂) c = 0`` with, in blocks (m, l), m, l = −H … H,

    M̂ = T(M),    Ĉ = T(C) + 2 T(M) D,    K̂ = T(K) + T(C) D + T(M) D²,

``T(X)`` the block-Toeplitz matrix of blocks ``X_{m−l}`` (zero for ``|m − l| > 2``) and ``D`` the
block diagonal of ``ilΩ I``. Block-banded, exact, no M⁻¹.

**Real basis.** The same equations written for the real coefficients ``(a_0, a_l, b_l)`` of
``q = e^{λt}(a_0 + Σ_l a_l cos lΩt + b_l sin lΩt)`` are real: ``c_{±l} = (a_l ∓ i b_l)/2``,
i.e. ``c = U r``, and ``U⁻¹ X U`` is real for each of M̂, Ĉ, K̂ (products of real functions
with real trigonometric polynomials). The span of the truncated basis is the same, so the
eigenvalues are the same; real arithmetic makes the sparse factorisations and solves about
four times cheaper and the spectrum exactly symmetric about the real axis. Unknowns are
ordered harmonic by harmonic, ``[a_0, a_1, b_1, …, a_H, b_H]``, each a block of n.

The coefficient stacks may be dense ``(5, n, n)`` arrays or sequences of five scipy sparse
matrices (a sparse :class:`~fem.periodic.PeriodicSystem`): :func:`coefficient` reads either.
Units: rad/s; M̂, Ĉ, K̂ in the units of M, C, K.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import norm as sparse_norm

from fem.periodic import PeriodicSystem


def coefficient(stack, index: int) -> sp.csr_matrix:
    """Real harmonic coefficient ``index`` (0 … 4 = ``[0, 1c, 1s, 2c, 2s]``) of a coefficient
    stack, as a CSR matrix, from a dense ``(5, n, n)`` array or a sequence of five sparse
    matrices alike."""
    part = stack[index]
    return part.tocsr() if sp.issparse(part) else sp.csr_matrix(np.asarray(part, dtype=float))


def complex_coefficient(stack, order: int) -> sp.csr_matrix:
    """``X_k`` of ``X(t) = Σ_k X_k e^{ikΩt}``, ``k = order`` in −2 … 2 (module docstring)."""
    if order == 0:
        return coefficient(stack, 0).astype(complex)
    cosine, sine = (1, 2) if abs(order) == 1 else (3, 4)
    return (coefficient(stack, cosine) - np.sign(order) * 1j * coefficient(stack, sine)) / 2


def toeplitz(stack, harmonics: int) -> sp.csr_matrix:
    """``T(X)``: blocks ``X_{m−l}``, m, l = −H … H (complex basis)."""
    count = 2 * harmonics + 1
    out = sp.csr_matrix((count * stack[0].shape[0],) * 2, dtype=complex)
    for order in range(-2, 3):
        block = complex_coefficient(stack, order)
        if block.nnz and abs(order) < count:
            # ones at (m, l) with m − l = order: the diagonal at offset −order
            out = out + sp.kron(sp.eye(count, k=-order, format="csr"), block, format="csr")
    return out


def real_basis(harmonics: int, dofs: int) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """``(U, U⁻¹)``: ``c = U r`` from the real coefficients ``r = [a_0, a_1, b_1, …]`` to the
    complex ``c_{−H} … c_H``, each a block of ``dofs``."""
    count = 2 * harmonics + 1
    rows, cols, values = [harmonics], [0], [1.0 + 0j]
    for l in range(1, harmonics + 1):  # c_{±l} = (a_l ∓ i b_l)/2
        a, b = 2 * l - 1, 2 * l
        rows += [harmonics + l, harmonics + l, harmonics - l, harmonics - l]
        cols += [a, b, a, b]
        values += [0.5, -0.5j, 0.5, 0.5j]
    small = sp.csr_matrix((values, (rows, cols)), shape=(count, count))
    inverse = sp.csr_matrix(np.linalg.inv(small.toarray()))
    identity = sp.eye(dofs, format="csr")
    return sp.kron(small, identity, format="csr"), sp.kron(inverse, identity, format="csr")


def _real(matrix: sp.spmatrix) -> sp.csc_matrix:
    """The real part of a matrix whose imaginary part is round-off, as CSC."""
    matrix = matrix.tocsc()
    out = sp.csc_matrix(
        (np.ascontiguousarray(matrix.data.real), matrix.indices, matrix.indptr), shape=matrix.shape
    )
    out.eliminate_zeros()
    return out


@dataclass(frozen=True)
class HillMatrices:
    """``Q(λ) = λ² mass + λ damping + stiffness`` in the real basis (module docstring).

    Attributes
    ----------
    mass, damping, stiffness : scipy.sparse.csc_matrix (N, N), N = n(2H + 1)
        M̂, Ĉ, K̂ in the real basis.
    harmonics : int
        H.
    dofs : int
        n, coordinates of the system.
    speed : float
        Ω (rad/s).
    basis : scipy.sparse.csr_matrix (N, N) complex
        U: complex harmonic coefficients ``c = U r`` of a real-basis vector r.
    """

    mass: sp.csc_matrix
    damping: sp.csc_matrix
    stiffness: sp.csc_matrix
    harmonics: int
    dofs: int
    speed: float
    basis: sp.csr_matrix

    @property
    def size(self) -> int:
        """N = n(2H + 1), the order of Q(λ) (the linearised problem has 2N)."""
        return self.mass.shape[0]

    def quadratic(self, value: complex) -> sp.csc_matrix:
        """``Q(value)`` (real for a real ``value``)."""
        return (value * value * self.mass + value * self.damping + self.stiffness).tocsc()

    def harmonic_coefficients(self, vectors: np.ndarray) -> np.ndarray:
        """Complex ``c_l`` of real-basis columns: shape (2H + 1, n, modes), l = −H … H."""
        count = 2 * self.harmonics + 1
        return (self.basis @ vectors).reshape(count, self.dofs, -1)

    def residuals(self, values: np.ndarray, vectors: np.ndarray) -> np.ndarray:
        """``‖Q(λ) r‖ / ((|λ|² ‖M̂‖ + |λ| ‖Ĉ‖ + ‖K̂‖) ‖r‖)`` per eigenpair (column of
        ``vectors``): the backward error of the computed eigenpairs (1-norms)."""
        norms = [sparse_norm(x, 1) for x in (self.mass, self.damping, self.stiffness)]
        m, c, k = (x @ vectors for x in (self.mass, self.damping, self.stiffness))
        residual = np.linalg.norm(values**2 * m + values * c + k, 1, axis=0)
        magnitude = np.abs(values)
        scale = (magnitude**2 * norms[0] + magnitude * norms[1] + norms[2]) * np.linalg.norm(
            vectors, 1, axis=0
        )
        return residual / np.where(scale > 0, scale, 1.0)


def hill_matrices(system: PeriodicSystem, harmonics: int) -> HillMatrices:
    """The second-order Hill matrices of ``system`` with harmonics −H … H (module docstring)."""
    dofs = system.mass[0].shape[0]
    speed = float(system.speed)
    mass, damping, stiffness = (
        toeplitz(stack, harmonics) for stack in (system.mass, system.damping, system.stiffness)
    )
    derivative = sp.diags(np.repeat(1j * speed * np.arange(-harmonics, harmonics + 1), dofs))
    mass_d = mass @ derivative
    quadratic = (mass, damping + 2 * mass_d, stiffness + damping @ derivative + mass_d @ derivative)
    basis, inverse = real_basis(harmonics, dofs)
    real = [_real(inverse @ x @ basis) for x in quadratic]
    return HillMatrices(*real, int(harmonics), int(dofs), speed, basis)
