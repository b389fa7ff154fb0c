"""Floating-frame coupling of a blade to its hub: kinetic energy to second order.

A blade point at rotating-frame position ``r`` with elastic displacement ``u = N q`` sits at
``x = X_h + s + R(β) H(t) (r + u)``, with ``s``, ``β`` the hub translation and small
rotation (inertial frame), ``R(β) = I + β̃ + ½β̃²`` kept to second order, and ``H(t)`` the
rotation by ``Ωt + ψ`` about the hub axis ``a``. Written in rotating components,

    σ = Hᵀ ṡ,   w = Hᵀ β̇,   β_r = Hᵀ β,

the kinetic energy is a quadratic form with CONSTANT coefficients (``docs/theory.md``):

    T = ½ zᵀ Q z + ℓᵀ z + T₀,     z = [σ, w, β_r, q̇, q].

The time dependence of the coupled equations comes only from substituting back the
inertial hub coordinates; with ``ξ = [s, β, q]``, ``z = L_v(t) ξ̇ + L_p(t) ξ`` and
Lagrange's equations give

    M ξ'' + (Ṁ + B − Bᵀ) ξ' + (Ḃ − S) ξ = a − ḃ,
    M = L_vᵀ Q L_v,  B = L_vᵀ Q L_p,  S = L_pᵀ Q L_p,  b = L_vᵀ ℓ,  a = L_pᵀ ℓ,

whose coefficients are exact Fourier series with harmonics 0, 1, 2 (:mod:`fem.periodic`).
Partial coupling drops ``w`` and ``β_r`` (the blades see only hub translations).
Rotational inertia (beam torsion, lumped inertias) enters through the body angular
velocity, also to second order. SI units.

Storage: ``Q`` couples each mass point's own element DOFs and the nine hub variables only,
so it is sparse; ``sparse=True`` keeps it (and ``L_v``, ``L_p`` and the coupled terms) as
``scipy.sparse`` matrices, memory O(elements) instead of O(blade DOFs²) and time linear
instead of cubic in the blade's DOFs. ``sparse=None`` chooses: dense up to
:data:`DENSE_FORM_SIZE` blade DOFs (the dense products cost 0.8 s for four 200-DOF blades,
the sparse ones 0.5 s; 22 s against 0.8 s at 774 DOFs).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from fem import inertia
from fem.periodic import HARMONICS, derivative_coefficients, fit_harmonics
from fem.rotations import axis_rotation, skew

HUB = 9  # σ (3), w (3), β_r (3) lead the variable vector z
DENSE_FORM_SIZE = 150  # blade DOFs (full) up to which sparse=None builds the dense form


@dataclass(frozen=True)
class BladeForm:
    """``T = ½ zᵀ Q z + ℓᵀ z`` of one blade at speed Ω, ``z = [σ, w, β_r, q̇, q]``."""

    quadratic: np.ndarray  # Q, (9 + 2n, 9 + 2n); a sparse csr matrix when built sparse
    linear: np.ndarray  # ℓ, (9 + 2n)
    size: int  # n, the blade's (full) DOF count
    speed: float

    def velocity(self) -> slice:
        return slice(HUB, HUB + self.size)

    def position(self) -> slice:
        return slice(HUB + self.size, HUB + 2 * self.size)

    @property
    def is_sparse(self) -> bool:
        return sp.issparse(self.quadratic)


def _translational(points, axis, speed):
    """Per-point local (Q, ℓ) of translational points; local z = [σ, w, β, q̇_e, q_e]."""
    W, r, N = points.weight, points.position, points.maps
    k = N.shape[2]
    A = skew(axis)
    c = r @ A.T  # ã r, (P, 3)
    E = np.zeros((len(W), 3, HUB + 2 * k))
    E[:, :, 0:3] = np.eye(3)
    E[:, :, 3:6] = -skew(r)
    E[:, :, 6:9] = -speed * skew(c)
    E[:, :, HUB : HUB + k] = N
    E[:, :, HUB + k :] = speed * A @ N
    g = np.einsum("pij,pj->pi", W, speed * c)  # W e₀, e₀ = Ω ã r
    Q = np.einsum("pki,pkl,plj->pij", E, W, E)
    g_skew = skew(g)
    q_vel, q_pos = slice(HUB, HUB + k), slice(HUB + k, HUB + 2 * k)
    _bilinear(Q, slice(6, 9), q_vel, -g_skew @ N)  # g·(β × u̇)
    _bilinear(Q, slice(6, 9), q_pos, -speed * g_skew @ A @ N)  # g·(β × Ω ã u)
    _bilinear(Q, slice(3, 6), q_pos, -g_skew @ N)  # g·(w × u)
    gr = np.einsum("pi,pj->pij", r, g)
    dot = np.einsum("pi,pi->p", g, r)[:, None, None] * np.eye(3)
    _bilinear(
        Q, slice(3, 6), slice(6, 9), 0.5 * (gr + np.swapaxes(gr, 1, 2)) - dot
    )  # ½ g·(w̃β̃ + β̃w̃) r
    gc = np.einsum("pi,pj->pij", g, c)
    Q[:, 6:9, 6:9] += speed * (
        0.5 * (gc + np.swapaxes(gc, 1, 2)) - np.einsum("pi,pi->p", g, c)[:, None, None] * np.eye(3)
    )  # ½ Ω g·β̃²ã r
    return Q, np.einsum("pki,pk->pi", E, g)


def _rotational(points, axis, speed):
    """Per-point local (Q, ℓ) of rotational inertia (body rate to second order)."""
    J, N = points.weight, points.maps
    k = N.shape[2]
    a = np.asarray(axis, dtype=float)
    A = skew(a)
    E = np.zeros((len(J), 3, HUB + 2 * k))
    E[:, :, 3:6] = np.eye(3)
    E[:, :, HUB : HUB + k] = N
    E[:, :, HUB + k :] = speed * A @ N
    g = speed * J @ a  # Ω J a
    Q = np.einsum("pki,pkl,plj->pij", E, J, E)
    g_skew = skew(g)
    q_vel, q_pos = slice(HUB, HUB + k), slice(HUB + k, HUB + 2 * k)
    Nt = np.swapaxes(N, 1, 2)
    _bilinear(Q, slice(6, 9), slice(3, 6), 0.5 * g_skew)  # −½ g·(β × w)
    _bilinear(Q, q_pos, q_vel, 0.5 * Nt @ g_skew @ N)  # −½ g·(θ × θ̇)
    _bilinear(Q, q_pos, slice(3, 6), Nt @ g_skew)  # −g·(θ × w)
    ga = np.einsum("pi,j->pij", g, a)
    P = speed * (0.5 * (ga + np.swapaxes(ga, 1, 2)) - (g @ a)[:, None, None] * np.eye(3))
    Q[:, q_pos, q_pos] += Nt @ P @ N  # ½ Ω g·θ̃²a
    return Q, np.einsum("pki,pk->pi", E, g)


def _bilinear(Q, rows, cols, X):
    """Add the Hessian of the bilinear form z_rowsᵀ X z_cols to the per-point forms Q."""
    Q[:, rows, cols] += X
    Q[:, cols, rows] += np.swapaxes(X, 1, 2)


def _scatter(Q_local, l_local, dofs, size, Q, ell):
    """Add per-point local forms to the blade form (local q_e DOFs → blade DOFs): into the
    dense ``Q``, or, when ``Q`` is a list, as COO triplets (rows, cols, values) onto it —
    the points on the same DOFs (an element's quadrature points) summed first."""
    if isinstance(Q, list):
        dofs, inverse = np.unique(dofs, axis=0, return_inverse=True)
        Q_local, l_local = (_summed(x, inverse.ravel(), len(dofs)) for x in (Q_local, l_local))
    k = dofs.shape[1]
    index = np.concatenate(
        [np.broadcast_to(np.arange(HUB), (len(dofs), HUB)), HUB + dofs, HUB + size + dofs], axis=1
    )
    rows = np.repeat(index, HUB + 2 * k, axis=1).ravel()
    cols = np.tile(index, (1, HUB + 2 * k)).ravel()
    if isinstance(Q, list):
        Q.append((rows, cols, Q_local.ravel()))
    else:
        np.add.at(Q, (rows, cols), Q_local.ravel())
    np.add.at(ell, index.ravel(), l_local.ravel())


def _summed(values: np.ndarray, group: np.ndarray, count: int) -> np.ndarray:
    """Sum of ``values`` (first axis) within each of ``count`` groups."""
    sums = sp.csr_matrix((np.ones(group.size), (group, np.arange(group.size))), (count, group.size))
    return (sums @ values.reshape(group.size, -1)).reshape((count,) + values.shape[1:])


def blade_form(component, speed: float, sparse: bool | None = None) -> BladeForm:
    """The kinetic-energy form of one blade component spinning at ``speed`` (rad/s);
    ``sparse``: ``Q`` as a csr matrix (COO accumulation) instead of a dense array (None:
    above :data:`DENSE_FORM_SIZE` DOFs)."""
    size = component.size
    sparse = size > DENSE_FORM_SIZE if sparse is None else sparse
    width = HUB + 2 * size
    Q = [] if sparse else np.zeros((width, width))
    ell = np.zeros(width)
    translational, rotational = inertia.mass_points(component)
    for group in translational:
        _scatter(*_translational(group, component.axis, speed), group.dofs, size, Q, ell)
    for group in rotational:
        _scatter(*_rotational(group, component.axis, speed), group.dofs, size, Q, ell)
    if sparse:
        rows, cols, values = (np.concatenate(parts) for parts in zip(*Q)) if Q else ([], [], [])
        Q = sp.csr_matrix((values, (rows, cols)), shape=(width, width))
    return BladeForm(Q, ell, size, speed)


def rotating_frame_terms(component, sparse: bool | None = None):
    """Unit-speed rotating-frame terms of a blade on a fixed hub: (M, G₁, K₁, f₁).

    ``M q'' + Ω G₁ q' + (K − Ω² K₁) q = Ω² f₁`` is what Lagrange's equations give for
    the blade block of :func:`blade_form` at unit speed (``σ = w = β = 0``); the matrices
    sparse when the form is (``sparse`` as :func:`blade_form`).
    """
    form = blade_form(component, 1.0, sparse)
    v, p = form.velocity(), form.position()
    B = form.quadratic[v, p]
    return form.quadratic[v, v], B - B.T, form.quadratic[p, p], form.linear[p]


def hub_maps(form: BladeForm, frame: np.ndarray, full: bool):
    """(L_v, L_p): z = L_v ξ' + L_p ξ for ξ = [s, β, q] and blade frame ``frame`` = H
    (sparse csr matrices for a sparse ``form``)."""
    n = form.size
    Ht = np.asarray(frame).T
    if form.is_sparse:
        return _sparse_hub_maps(form, Ht, full)
    L_v = np.zeros((HUB + 2 * n, 6 + n))
    L_p = np.zeros((HUB + 2 * n, 6 + n))
    L_v[0:3, 0:3] = Ht
    L_v[form.velocity(), 6:] = np.eye(n)
    L_p[form.position(), 6:] = np.eye(n)
    if full:
        L_v[3:6, 3:6] = Ht
        L_p[6:9, 3:6] = Ht
    return L_v, L_p


def _sparse_hub_maps(form: BladeForm, Ht: np.ndarray, full: bool):
    """:func:`hub_maps` as sparse matrices: the 3×3 hub blocks and the blade identities."""
    n = form.size
    shape = (HUB + 2 * n, 6 + n)
    blade = sp.csr_matrix((np.ones(n), (HUB + np.arange(n), 6 + np.arange(n))), shape=shape)
    hub_v = np.zeros((HUB, 6))
    hub_p = np.zeros((HUB, 6))
    hub_v[0:3, 0:3] = Ht
    if full:
        hub_v[3:6, 3:6] = Ht
        hub_p[6:9, 3:6] = Ht

    def on_hub(block):
        return sp.csr_matrix((block[np.nonzero(block)], np.nonzero(block)), shape=shape)

    shifted = sp.csr_matrix((np.ones(n), (HUB + n + np.arange(n), 6 + np.arange(n))), shape=shape)
    return (blade + on_hub(hub_v)).tocsr(), (shifted + on_hub(hub_p)).tocsr()


@dataclass(frozen=True)
class CoupledTerms:
    """Harmonic coefficients (5, 6 + n, ...) of one blade's inertial terms on ξ = [s, β, q]
    (the matrices as tuples of 5 sparse matrices for a sparse blade form; forcing dense)."""

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    forcing: np.ndarray


def coupled_terms(form: BladeForm, axis, azimuth: float, full: bool) -> CoupledTerms:
    """Inertial terms of one blade at azimuth offset ``azimuth`` (rad) as exact harmonics.

    The blade frame at phase ``φ = Ωt`` is the rotation by ``φ + azimuth`` about the unit
    ``axis`` (:func:`fem.rotations.axis_rotation`). At Ω = 0 the blade stands at its azimuth
    and only harmonic 0 is non-zero.
    """
    speed = form.speed
    phases = 2 * np.pi * np.arange(HARMONICS) / HARMONICS if speed > 0 else np.zeros(1)
    samples = []
    for phase in phases:
        L_v, L_p = hub_maps(form, axis_rotation(axis, phase + azimuth), full)
        QLv, QLp = form.quadratic @ L_v, form.quadratic @ L_p
        samples.append(
            (L_v.T @ QLv, L_v.T @ QLp, L_p.T @ QLp, L_v.T @ form.linear, L_p.T @ form.linear)
        )
    if speed > 0:
        M, B, S, b, a = (fit_harmonics(list(s)) for s in zip(*samples))
    else:
        M, B, S, b, a = (_constant(s) for s in samples[0])
    forcing = a - derivative_coefficients(b, speed)
    if form.is_sparse:
        dM, dB = derivative_coefficients(M, speed), derivative_coefficients(B, speed)
        damping = tuple((d + x - x.T).tocsr() for d, x in zip(dM, B))
        stiffness = tuple((d - x).tocsr() for d, x in zip(dB, S))
        return CoupledTerms(M, damping, stiffness, forcing)
    damping = derivative_coefficients(M, speed) + B - np.swapaxes(B, 1, 2)
    stiffness = derivative_coefficients(B, speed) - S
    return CoupledTerms(M, damping, stiffness, forcing)


def _constant(value):
    """Harmonic coefficients of a constant: ``value`` at harmonic 0 (a tuple of sparse
    matrices for a sparse ``value``)."""
    if sp.issparse(value):
        return (sp.csr_matrix(value),) + tuple(sp.csr_matrix(value.shape) for _ in range(4))
    out = np.zeros((HARMONICS,) + value.shape)
    out[0] = value
    return out
