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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem import inertia
from fem.periodic import HARMONICS, derivative_coefficients, fit_harmonics
from fem.rotations import axis_rotation, skew

HUB = 9  # σ (3), w (3), β_r (3) lead the variable vector z


@dataclass(frozen=True)
class BladeForm:
    """``T = ½ zᵀ Q z + ℓᵀ z`` of one blade at speed Ω, ``z = [σ, w, β_r, q̇, q]``."""

    quadratic: np.ndarray  # Q, (9 + 2n, 9 + 2n)
    linear: np.ndarray  # ℓ, (9 + 2n)
    size: int  # n, the blade's (full) DOF count
    speed: float

    def velocity(self) -> slice:
        return slice(HUB, HUB + self.size)

    def position(self) -> slice:
        return slice(HUB + self.size, HUB + 2 * self.size)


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
    """Add per-point local forms to the blade form (local q_e DOFs → blade DOFs)."""
    k = dofs.shape[1]
    index = np.concatenate(
        [np.broadcast_to(np.arange(HUB), (len(dofs), HUB)), HUB + dofs, HUB + size + dofs], axis=1
    )
    rows = np.repeat(index, HUB + 2 * k, axis=1).ravel()
    cols = np.tile(index, (1, HUB + 2 * k)).ravel()
    np.add.at(Q, (rows, cols), Q_local.ravel())
    np.add.at(ell, index.ravel(), l_local.ravel())


def blade_form(component, speed: float) -> BladeForm:
    """The kinetic-energy form of one blade component spinning at ``speed`` (rad/s)."""
    size = component.size
    Q = np.zeros((HUB + 2 * size,) * 2)
    ell = np.zeros(HUB + 2 * size)
    translational, rotational = inertia.mass_points(component)
    for group in translational:
        _scatter(*_translational(group, component.axis, speed), group.dofs, size, Q, ell)
    for group in rotational:
        _scatter(*_rotational(group, component.axis, speed), group.dofs, size, Q, ell)
    return BladeForm(Q, ell, size, speed)


def rotating_frame_terms(component):
    """Unit-speed rotating-frame terms of a blade on a fixed hub: (M, G₁, K₁, f₁).

    ``M q'' + Ω G₁ q' + (K − Ω² K₁) q = Ω² f₁`` is what Lagrange's equations give for
    the blade block of :func:`blade_form` at unit speed (``σ = w = β = 0``).
    """
    form = blade_form(component, 1.0)
    v, p = form.velocity(), form.position()
    B = form.quadratic[v, p]
    return form.quadratic[v, v], B - B.T, form.quadratic[p, p], form.linear[p]


def hub_maps(form: BladeForm, frame: np.ndarray, full: bool):
    """(L_v, L_p): z = L_v ξ' + L_p ξ for ξ = [s, β, q] and blade frame ``frame`` = H."""
    n = form.size
    Ht = np.asarray(frame).T
    L_v = np.zeros((HUB + 2 * n, 6 + n))
    L_p = np.zeros((HUB + 2 * n, 6 + n))
    L_v[0:3, 0:3] = Ht
    L_v[form.velocity(), 6:] = np.eye(n)
    L_p[form.position(), 6:] = np.eye(n)
    if full:
        L_v[3:6, 3:6] = Ht
        L_p[6:9, 3:6] = Ht
    return L_v, L_p


@dataclass(frozen=True)
class CoupledTerms:
    """Harmonic coefficients (5, 6 + n, ...) of one blade's inertial terms on ξ = [s, β, q]."""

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
        M, B, S, b, a = (fit_harmonics(np.array(s)) for s in zip(*samples))
    else:
        M, B, S, b, a = (_constant(s) for s in samples[0])
    damping = derivative_coefficients(M, speed) + B - np.swapaxes(B, 1, 2)
    stiffness = derivative_coefficients(B, speed) - S
    forcing = a - derivative_coefficients(b, speed)
    return CoupledTerms(M, damping, stiffness, forcing)


def _constant(value: np.ndarray) -> np.ndarray:
    out = np.zeros((HARMONICS,) + value.shape)
    out[0] = value
    return out
