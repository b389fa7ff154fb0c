"""From a validated model to linear systems on reduced coordinates.

* :func:`rest_system` — the whole structure at rest (Ω = 0): stationary structure plus every
  blade placed at its azimuth ``2πk/N`` and attached to its hub (``full`` coupling: hub
  translations and rotations; ``partial``: translations only). This is the time-invariant
  limit of the coupled rotor–hub system.
* :func:`fixed_hub_system` — one blade of a rotor whose hub is fully supported, in the
  rotating frame: ``M q'' + (D + Ω G₁) q' + (K + Ω² (K_g1 − K₁)) q = Ω² f₁``.

The model objects are those of :mod:`whirlmb.model` (read by attribute; ``fem`` does not
import ``whirlmb``). SI units: m, kg, N, s, rad, rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp

from fem import coupling, modal, prestress
from fem.assembly import DOFS_PER_NODE, Component, StructureError, assemble_component
from fem.constraints import ConstraintBuilder, Link
from fem.periodic import HARMONICS, PeriodicSystem
from fem.rotations import axis_rotation

DOF_INDEX = {"x": 0, "y": 1, "z": 2, "rx": 3, "ry": 4, "rz": 5}


@dataclass(frozen=True)
class StructuralSystem:
    """``M q'' + C q' + K q = 0`` on reduced coordinates named by ``labels``."""

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    labels: tuple[str, ...]

    def modes(self, count: int | None = None) -> modal.Modes:
        return modal.undamped_modes(self.mass, self.stiffness, count)

    def poles(self) -> modal.Poles:
        return modal.poles(self.mass, self.damping, self.stiffness)


@dataclass(frozen=True)
class RotatingSystem:
    """A blade on a fixed hub in its rotating frame, as a function of the spin speed Ω (rad/s).

    ``coriolis`` G₁ (skew), ``softening`` K₁, ``geometric`` K_g1 and ``centrifugal`` f₁ are at
    unit speed: G = Ω G₁, K_Ω = Ω² K₁, K_g = Ω² K_g1, f_c = Ω² f₁.
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    coriolis: np.ndarray
    softening: np.ndarray
    geometric: np.ndarray
    centrifugal: np.ndarray
    labels: tuple[str, ...]

    def matrices(self, speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M, C, K) at spin speed ``speed`` (rad/s)."""
        return (
            self.mass,
            self.damping + speed * self.coriolis,
            self.stiffness + speed**2 * (self.geometric - self.softening),
        )

    def poles(self, speed: float) -> modal.Poles:
        return modal.poles(*self.matrices(speed))


def _dense(a) -> np.ndarray:
    return np.asarray(a.toarray() if sp.issparse(a) else a, dtype=float)


def project(T, matrix) -> np.ndarray:
    """``Tᵀ A T`` as a dense array: the matrix ``A`` on the DOFs that ``T`` (sparse or dense,
    full ← reduced) maps from, expressed on the reduced coordinates (a congruence: symmetric
    stays symmetric, skew stays skew)."""
    return _dense(T.T @ matrix @ T)


# --- components ------------------------------------------------------------------------
def stationary_component(model) -> Component:
    return assemble_component(
        dict(model.nodes), model.beams, model.sections, model.masses, model.springs
    )


def blade_component(model, rotor_index: int) -> Component:
    rotor = model.rotors[rotor_index]
    return assemble_component(
        dict(rotor.nodes),
        rotor.beams,
        model.sections,
        rotor.masses,
        (),
        axis=np.asarray(rotor.axis),
        key_prefix=f"rotors[{rotor_index + 1}].",
    )


def _internal_links(component: Component, rigid, key: str, offset_nodes: int = 0) -> dict:
    """Links of a component's ``[[rigid]]`` tables, keyed by slave (global node index)."""
    links = {}
    for i, r in enumerate(rigid):
        m, s = component.index(r.master), component.index(r.slave)
        links[s + offset_nodes] = Link(
            m + offset_nodes,
            component.positions[s] - component.positions[m],
            key=f"{key}[{i + 1}].to",
        )
    return links


def _supports(builder: ConstraintBuilder, component: Component, supports):
    for i, s in enumerate(supports):
        builder.fix(
            component.index(s.node), [DOF_INDEX[d] for d in s.dofs], key=f"supports[{i + 1}]"
        )


def _check_restrained(M, K, labels):
    """Every reduced DOF needs mass or stiffness; otherwise the structure is not defined."""
    if len(labels) == 0:
        raise StructureError("nodes", "the structure has no free DOF: nothing to analyse")
    empty = (np.abs(np.diag(M)) == 0.0) & (np.abs(np.diag(K)) == 0.0)
    if np.any(empty):
        label = labels[int(np.flatnonzero(empty)[0])]
        node, dof = label.rsplit(".", 1)
        raise StructureError(
            f"nodes.{node}",
            f"DOF '{dof}' has neither mass nor stiffness "
            "(not restrained): add a support, a spring or a mass",
        )


def _apply_model_damping(model, M, K, C):
    if model.damping is None:
        return C
    return C + modal.modal_damping(M, K, model.damping.ratio, model.damping.modes)


# --- the structure at rest -------------------------------------------------------------
def rest_system(model) -> StructuralSystem:
    """The whole structure at Ω = 0, blades at their azimuths (see the module docstring)."""
    stationary = stationary_component(model)
    blocks = [stationary]
    names = list(stationary.node_names)
    builder_links = _internal_links(stationary, model.rigid, "rigid")
    hinge_values = []
    offset = len(names)
    for ri, rotor in enumerate(model.rotors):
        blade = blade_component(model, ri)
        hub = stationary.index(rotor.hub)
        for k in range(rotor.blades):
            frame = axis_rotation(rotor.axis, 2.0 * np.pi * k / rotor.blades)
            blocks.append(blade)
            names += [f"{rotor.name}[{k + 1}].{n}" for n in blade.node_names]
            builder_links.update(
                _internal_links(blade, rotor.rigid, f"rotors[{ri + 1}].rigid", offset)
            )
            for j, root in enumerate(rotor.roots):
                node = blade.index(root.node) + offset
                released = tuple(DOF_INDEX[h] - 3 for h in root.hinge)
                full = rotor.coupling == "full"
                builder_links[node] = Link(
                    hub,
                    frame @ blade.positions[blade.index(root.node)],
                    frame=frame,
                    rotation_coupled=full,
                    tied=(full,) * 3,
                    released=released,
                    key=f"rotors[{ri + 1}].roots[{j + 1}].node",
                )
                hinge_values += [
                    ((node, r), root.k[k][i], root.c[k][i]) for i, r in enumerate(released)
                ]
            offset += len(blade.node_names)
    builder = ConstraintBuilder(names)
    _supports(builder, stationary, model.supports)
    for slave, link in builder_links.items():
        builder.link(slave, link)
    if not names:
        raise StructureError("nodes", "the model has no nodes: nothing to analyse")
    T, labels, hinges = builder.build()
    M = project(T, sp.block_diag([b.mass for b in blocks]))
    K = project(T, sp.block_diag([b.stiffness for b in blocks]))
    C = project(T, sp.block_diag([b.damping for b in blocks]))
    for key, k, c in hinge_values:
        K[hinges[key], hinges[key]] += k
        C[hinges[key], hinges[key]] += c
    _check_restrained(M, K, labels)
    return StructuralSystem(M, _apply_model_damping(model, M, K, C), K, labels)


# --- a blade in its hub frame ----------------------------------------------------------
@dataclass(frozen=True)
class BladeModel:
    """One blade of a rotor in its hub frame: roots clamped except the released hinges.

    Matrices on the blade's reduced coordinates (``transform``: reduced → full DOFs):
    ``stiffness`` elastic plus hinge springs, ``damping`` hinge dampers plus the model's
    modal damping, ``geometric`` the unit-speed K_g1 of the centrifugal prestress,
    ``coriolis``/``softening``/``centrifugal`` the unit-speed rotating-frame terms.
    """

    component: Component
    transform: sp.csr_matrix
    labels: tuple[str, ...]
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    geometric: np.ndarray
    coriolis: np.ndarray
    softening: np.ndarray
    centrifugal: np.ndarray


def blade_model(model, rotor_index: int = 0, blade: int = 0) -> BladeModel:
    """Blade number ``blade`` (0-based; hinge springs and dampers may differ per blade)."""
    rotor = model.rotors[rotor_index]
    key = f"rotors[{rotor_index + 1}]"
    comp = blade_component(model, rotor_index)
    links = _internal_links(comp, rotor.rigid, f"{key}.rigid")
    builder = ConstraintBuilder(comp.node_names)
    K_full, C_full = comp.stiffness.tolil(), comp.damping.tolil()
    for j, root in enumerate(rotor.roots):
        node = comp.index(root.node)
        released = [DOF_INDEX[h] for h in root.hinge]
        builder.fix(
            node,
            [d for d in range(DOFS_PER_NODE) if d not in released],
            key=f"{key}.roots[{j + 1}].node",
        )
        for i, d in enumerate(released):
            K_full[DOFS_PER_NODE * node + d, DOFS_PER_NODE * node + d] += root.k[blade][i]
            C_full[DOFS_PER_NODE * node + d, DOFS_PER_NODE * node + d] += root.c[blade][i]
    for slave, link in links.items():
        builder.link(slave, link)
    T, labels, _ = builder.build()
    comp = replace(comp, stiffness=K_full.tocsr(), damping=C_full.tocsr())
    _, G1, K1, f1 = coupling.rotating_frame_terms(comp)
    K, M = project(T, comp.stiffness), project(T, comp.mass)
    q0 = prestress.static_solve(K, T.T @ f1, key=key)
    Kg = project(T, prestress.geometric_stiffness(comp, links, T @ q0, f1))
    softening = project(T, K1)
    if labels:  # a rigid blade (all its DOFs constrained) is fine too
        _check_restrained(M, K + Kg + softening, labels)
    C = _apply_model_damping(model, M, K, project(T, comp.damping))
    return BladeModel(comp, T, labels, M, C, K, Kg, project(T, G1), softening, np.asarray(T.T @ f1))


def hub_is_fixed(model, rotor) -> bool:
    fixed = set()
    for s in model.supports:
        if s.node == rotor.hub:
            fixed.update(s.dofs)
    return fixed == set(DOF_INDEX)


def fixed_hub_system(model, rotor_index: int = 0, blade: int = 0) -> RotatingSystem:
    """Blade number ``blade`` (0-based) of a rotor on a fully supported hub, rotating frame."""
    rotor = model.rotors[rotor_index]
    if not hub_is_fixed(model, rotor):
        raise StructureError(
            f"rotors[{rotor_index + 1}].hub",
            f"hub '{rotor.hub}' is not fully supported: a rotor on a moving "
            "hub needs the coupled (periodic) system",
        )
    b = blade_model(model, rotor_index, blade)
    return RotatingSystem(
        b.mass,
        b.damping,
        b.stiffness,
        b.coriolis,
        b.softening,
        b.geometric,
        b.centrifugal,
        b.labels,
    )


# --- the coupled, time-periodic system ----------------------------------------------------
@dataclass(frozen=True)
class StationarySystem:
    """The stationary structure alone, on its reduced coordinates: supports and rigid links
    applied, the rotors' roots not yet attached (blades couple through their hub's full DOFs).

    ``component`` — the assembled stationary component (6 unreduced DOFs per node, in the
    order of ``model.nodes``); ``transform`` — ``T``, unreduced ← reduced (sparse);
    ``labels`` — the reduced coordinates; ``mass``, ``damping`` (with the model's modal
    damping), ``stiffness`` — dense, on the reduced coordinates (SI units).
    """

    component: Component
    transform: sp.csr_matrix
    labels: tuple[str, ...]
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray

    def project(self, matrix) -> np.ndarray:
        """A matrix on the unreduced stationary DOFs (e.g. aerodynamic terms), on the reduced
        coordinates: ``Tᵀ A T``."""
        return project(self.transform, matrix)


def stationary_system(model) -> StationarySystem:
    """:class:`StationarySystem` of ``model`` (StructureError when it cannot be built)."""
    stationary = stationary_component(model)
    builder = ConstraintBuilder(stationary.node_names)
    _supports(builder, stationary, model.supports)
    for slave, link in _internal_links(stationary, model.rigid, "rigid").items():
        builder.link(slave, link)
    T, labels, _ = builder.build()
    M, K = project(T, stationary.mass), project(T, stationary.stiffness)
    C = _apply_model_damping(model, M, K, project(T, stationary.damping))
    return StationarySystem(stationary, T, tuple(labels), M, C, K)


def _check_common_speed(model):
    speeds = {r.speed for r in model.rotors}
    if len(speeds) > 1:
        i = next(i for i, r in enumerate(model.rotors) if r.speed != model.rotors[0].speed)
        raise StructureError(
            f"rotors[{i + 1}].speed",
            "rotors spin at different nominal speeds; a Floquet analysis needs "
            "one common period (use equal speeds, co- or counter-rotating)",
        )


def periodic_system(model, speed: float, added=None) -> PeriodicSystem:
    """The coupled rotor–hub system at spin speed ``speed`` (rad/s, every rotor), as exact
    harmonics; at Ω = 0 it is the time-invariant system at rest. Coordinates with neither
    inertia nor damping (e.g. rotations at the end of a massless link beam) are condensed
    statically (:meth:`PeriodicSystem.condensed`).

    ``added`` — optional ``(M_a, C_a, K_a)``, constant matrices on the *unreduced* DOFs of the
    stationary component (:func:`stationary_component`: 6 per stationary node, in the order of
    ``model.nodes``; inertial frame, SI units) added to the left-hand side
    ``M q'' + C q' + K q`` before the supports and links are applied, e.g. quasi-steady
    aerodynamic terms (minus the aerodynamic load derivatives) at one airspeed.
    """
    _check_common_speed(model)
    base = stationary_system(model)
    stationary, T_stat, labels = base.component, base.transform, base.labels
    M_s, C_s, K_s = base.mass, base.damping, base.stiffness
    if added is not None:
        M_s, C_s, K_s = (X + base.project(A) for X, A in zip((M_s, C_s, K_s), added))
    labels = list(labels)
    blocks = []  # (rotor index, blade index, BladeModel, first column)
    offset = len(labels)
    for ri, rotor in enumerate(model.rotors):
        cache = {}
        for k in range(rotor.blades):
            data = tuple((root.k[k], root.c[k]) for root in rotor.roots)
            if data not in cache:
                cache[data] = blade_model(model, ri, k)
            b = cache[data]
            blocks.append((ri, k, b, offset))
            labels += [f"{rotor.name}[{k + 1}].{label}" for label in b.labels]
            offset += len(b.labels)
    n = offset
    mass, damping, stiffness = (np.zeros((HARMONICS, n, n)) for _ in range(3))
    forcing = np.zeros((HARMONICS, n))
    ns = M_s.shape[0]
    mass[0, :ns, :ns], damping[0, :ns, :ns], stiffness[0, :ns, :ns] = M_s, C_s, K_s
    forms = {}
    for ri, k, b, first in blocks:
        rotor = model.rotors[ri]
        if id(b) not in forms:
            forms[id(b)] = coupling.blade_form(b.component, speed)
        terms = coupling.coupled_terms(
            forms[id(b)],
            np.asarray(rotor.axis),
            2 * np.pi * k / rotor.blades,
            rotor.coupling == "full",
        )
        hub = DOFS_PER_NODE * stationary.index(rotor.hub)
        P = np.zeros((DOFS_PER_NODE + b.component.size, n))
        P[:DOFS_PER_NODE, :ns] = _dense(T_stat[hub : hub + DOFS_PER_NODE])
        P[DOFS_PER_NODE:, first : first + len(b.labels)] = _dense(b.transform)
        mass += P.T @ terms.mass @ P
        damping += P.T @ terms.damping @ P
        stiffness += P.T @ terms.stiffness @ P
        forcing += terms.forcing @ P
        block = slice(first, first + len(b.labels))
        damping[0, block, block] += b.damping
        stiffness[0, block, block] += b.stiffness + speed**2 * b.geometric
    rotor_of, blade_of = [-1] * ns, [-1] * ns
    for ri, k, b, _ in blocks:
        rotor_of += [ri] * len(b.labels)
        blade_of += [k] * len(b.labels)
    full = PeriodicSystem(
        speed,
        mass,
        damping,
        stiffness,
        forcing,
        tuple(labels),
        *_blade_symmetry(model, blocks, n),
        tuple(rotor_of),
        tuple(blade_of),
    )
    try:
        return full.condensed()
    except ValueError as exc:
        raise StructureError("", str(exc)) from None


def _blade_symmetry(model, blocks, size):
    """(N, permutation) for the T/N reduction: all rotors with the same N identical blades."""
    counts = {r.blades for r in model.rotors}
    if len(counts) != 1 or any(
        len({id(b) for ri2, _, b, _ in blocks if ri2 == ri}) != 1 for ri in range(len(model.rotors))
    ):
        return 1, None
    blades = counts.pop()
    permutation = np.arange(size)
    for ri, k, b, first in blocks:
        nxt = next(f for r2, k2, _, f in blocks if r2 == ri and k2 == (k + 1) % blades)
        permutation[first : first + len(b.labels)] = np.arange(nxt, nxt + len(b.labels))
    return blades, permutation
