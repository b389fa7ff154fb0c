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

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from fem import modal, prestress
from fem.assembly import DOFS_PER_NODE, Component, StructureError, assemble_component
from fem.constraints import ConstraintBuilder, Link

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
        return (self.mass, self.damping + speed * self.coriolis,
                self.stiffness + speed ** 2 * (self.geometric - self.softening))

    def poles(self, speed: float) -> modal.Poles:
        return modal.poles(*self.matrices(speed))


def _dense(a) -> np.ndarray:
    return np.asarray(a.toarray() if sp.issparse(a) else a, dtype=float)


def _project(T, matrix) -> np.ndarray:
    return _dense(T.T @ matrix @ T)


# --- components ------------------------------------------------------------------------
def stationary_component(model) -> Component:
    return assemble_component(dict(model.nodes), model.beams, model.sections, model.masses,
                              model.springs)


def blade_component(model, rotor_index: int) -> Component:
    rotor = model.rotors[rotor_index]
    return assemble_component(dict(rotor.nodes), rotor.beams, model.sections, rotor.masses, (),
                              axis=np.asarray(rotor.axis), key_prefix=f"rotors[{rotor_index + 1}].")


def _internal_links(component: Component, rigid, key: str, offset_nodes: int = 0) -> dict:
    """Links of a component's ``[[rigid]]`` tables, keyed by slave (global node index)."""
    links = {}
    for i, r in enumerate(rigid):
        m, s = component.index(r.master), component.index(r.slave)
        links[s + offset_nodes] = Link(m + offset_nodes,
                                       component.positions[s] - component.positions[m],
                                       key=f"{key}[{i + 1}].to")
    return links


def _supports(builder: ConstraintBuilder, component: Component, supports):
    for i, s in enumerate(supports):
        builder.fix(component.index(s.node), [DOF_INDEX[d] for d in s.dofs], key=f"supports[{i + 1}]")


def _check_restrained(M, K, labels):
    """Every reduced DOF needs mass or stiffness; otherwise the structure is not defined."""
    empty = (np.abs(np.diag(M)) == 0.0) & (np.abs(np.diag(K)) == 0.0)
    if np.any(empty):
        label = labels[int(np.flatnonzero(empty)[0])]
        node, dof = label.rsplit(".", 1)
        raise StructureError(f"nodes.{node}", f"DOF '{dof}' has neither mass nor stiffness "
                                              "(not restrained): add a support, a spring or a mass")


def _apply_model_damping(model, M, K, C):
    if model.damping is None:
        return C
    return C + modal.modal_damping(M, K, model.damping.ratio, model.damping.modes)


# --- the structure at rest -------------------------------------------------------------
def azimuth_frame(axis, azimuth: float) -> np.ndarray:
    """Rotation matrix by ``azimuth`` (rad) about unit ``axis`` (Rodrigues)."""
    a = np.asarray(axis, dtype=float)
    skew = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(azimuth) * skew + (1.0 - np.cos(azimuth)) * skew @ skew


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
            frame = azimuth_frame(rotor.axis, 2.0 * np.pi * k / rotor.blades)
            blocks.append(blade)
            names += [f"{rotor.name}[{k + 1}].{n}" for n in blade.node_names]
            builder_links.update(_internal_links(blade, rotor.rigid, f"rotors[{ri + 1}].rigid", offset))
            for j, root in enumerate(rotor.roots):
                node = blade.index(root.node) + offset
                released = tuple(DOF_INDEX[h] - 3 for h in root.hinge)
                full = rotor.coupling == "full"
                builder_links[node] = Link(
                    hub, frame @ blade.positions[blade.index(root.node)], frame=frame,
                    rotation_coupled=full, tied=(full,) * 3, released=released,
                    key=f"rotors[{ri + 1}].roots[{j + 1}].node")
                hinge_values += [((node, r), root.k[k][i], root.c[k][i]) for i, r in enumerate(released)]
            offset += len(blade.node_names)
    builder = ConstraintBuilder(names)
    _supports(builder, stationary, model.supports)
    for slave, link in builder_links.items():
        builder.link(slave, link)
    T, labels, hinges = builder.build()
    M = _project(T, sp.block_diag([b.mass for b in blocks]))
    K = _project(T, sp.block_diag([b.stiffness for b in blocks]))
    C = _project(T, sp.block_diag([b.damping for b in blocks]))
    for key, k, c in hinge_values:
        K[hinges[key], hinges[key]] += k
        C[hinges[key], hinges[key]] += c
    _check_restrained(M, K, labels)
    return StructuralSystem(M, _apply_model_damping(model, M, K, C), K, labels)


# --- a blade on a fixed hub, rotating frame --------------------------------------------
def hub_is_fixed(model, rotor) -> bool:
    fixed = set()
    for s in model.supports:
        if s.node == rotor.hub:
            fixed.update(s.dofs)
    return fixed == set(DOF_INDEX)


def fixed_hub_system(model, rotor_index: int = 0, blade: int = 0) -> RotatingSystem:
    """Blade number ``blade`` (0-based) of a rotor on a fully supported hub, rotating frame."""
    rotor = model.rotors[rotor_index]
    key = f"rotors[{rotor_index + 1}].hub"
    if not hub_is_fixed(model, rotor):
        raise StructureError(key, f"hub '{rotor.hub}' is not fully supported: a rotor on a moving "
                                  "hub needs the coupled (periodic) system")
    comp = blade_component(model, rotor_index)
    links = _internal_links(comp, rotor.rigid, f"rotors[{rotor_index + 1}].rigid")
    builder = ConstraintBuilder(comp.node_names)
    K_full = comp.stiffness.tolil()
    C_full = comp.damping.tolil()
    for j, root in enumerate(rotor.roots):
        node = comp.index(root.node)
        released = [DOF_INDEX[h] for h in root.hinge]
        builder.fix(node, [d for d in range(DOFS_PER_NODE) if d not in released],
                    key=f"rotors[{rotor_index + 1}].roots[{j + 1}].node")
        for i, d in enumerate(released):
            K_full[DOFS_PER_NODE * node + d, DOFS_PER_NODE * node + d] += root.k[blade][i]
            C_full[DOFS_PER_NODE * node + d, DOFS_PER_NODE * node + d] += root.c[blade][i]
    for slave, link in links.items():
        builder.link(slave, link)
    T, labels, _ = builder.build()
    K_full, C_full = K_full.tocsr(), C_full.tocsr()
    K = _project(T, K_full)
    M = _project(T, comp.mass)
    f1 = T.T @ comp.centrifugal
    q0 = prestress.static_solve(K, f1, key=f"rotors[{rotor_index + 1}]")
    comp_with_springs = _with_stiffness(comp, K_full)
    Kg = _project(T, prestress.geometric_stiffness(comp_with_springs, links, T @ q0))
    _check_restrained(M, K + Kg + _project(T, comp.softening), labels)
    C = _apply_model_damping(model, M, K, _project(T, C_full))
    return RotatingSystem(M, C, K, _project(T, comp.coriolis), _project(T, comp.softening), Kg,
                          np.asarray(f1), labels)


def _with_stiffness(component: Component, stiffness) -> Component:
    from dataclasses import replace
    return replace(component, stiffness=stiffness)
