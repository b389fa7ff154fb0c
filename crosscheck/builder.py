"""From a validated :class:`whirlmb.model.Model` to an Exudyn multibody system.

The same model object the FE path uses is rebuilt as a nonlinear multibody system:

* **Stationary nodes** (inertial frame) are ``NodePoint`` nodes (three translations), or
  ``NodeRigidBodyRxyz`` nodes where a rotation is free or the node is on a stationary beam.
  Their lumped masses go into an ``ObjectGenericODE2`` with the constant mass matrix
  ``diag(mx, my, mz)`` on the node's translations, so direction-dependent (effective)
  masses are represented exactly; rotary inertia is a zero-mass ``ObjectRigidBody``.
  Springs and dampers (to ground or between two nodes) are
  ``ObjectConnectorCartesianSpringDamper`` (translations) and
  ``ObjectConnectorRigidBodySpringDamper`` (rotations); supports are
  ``CoordinateConstraint``s to ground. A fully supported node off the beams is not
  modelled (it is ground). **Stationary beams** are ``ObjectBeamGeometricallyExact``
  elements as for flexible blades (below), node axes turned about the beam axis to stay
  clear of the Tait–Bryan singularity.
* **A rotor** gets a *drive* node (``NodeRigidBodyRxyz`` with a massless ``ObjectRigidBody``
  for its markers). Its translations are tied to the hub node's by coordinate constraints
  (the rotor frame translates with the hub) and its rotations are prescribed: Tait–Bryan
  angles ``(a, b, Ωt)`` with fixed ``a, b`` so that ``Rx(a) Ry(b) e_z`` is the spin axis and
  the spin angle is the last coordinate — the frame turns at the constant speed Ω and does
  not tilt (partial coupling). The angle is prescribed by a ``CoordinateConstraint`` with
  position and velocity offset user functions (``Ωt`` and ``Ω``), so it works with the
  index-3 and the index-2 (velocity-level) solvers. **Full coupling on a hub with free
  rotations**: a massless hub-frame node glued to the hub node (generic joint, all six
  axes locked, reference angles ``(a, b, 0)``) tilts with the hub, and the drive's angles
  are tied to the hub frame's plus ``(0, 0, Ωt)`` — exactly ``R_drive = R_H Rz(Ωt)``.
* **Rigid blades** (no beams in the rotor): every set of rotor nodes joined by
  ``[[rotors.rigid]]`` links is one ``ObjectRigidBody`` on a ``NodeRigidBodyRxyz`` at its
  root node, with the total mass, mass centre and inertia (about the root, including each
  point mass's own inertia) of its lumped masses. The root is attached to the drive body by
  an ``ObjectJointGeneric`` whose released axes are the root's ``hinge`` rotations (in the
  blade's rotating axes); hinge springs/dampers (``k``, ``c`` per blade and released axis)
  are ``ObjectConnectorTorsionalSpringDamper``s about the same axes. Blade ``k`` sits at
  azimuth ``2πk/N``.
* **Flexible blades** (``[[rotors.beams]]``): the FE mesh (:func:`fem.system.blade_component`,
  same nodes and element frames) becomes ``ObjectBeamGeometricallyExact`` elements on
  ``NodeRigidBodyRxyz`` nodes whose reference frames are the element frames; section
  stiffness ``diag(EA, s GA, s GA, GJ, E Iy, E Iz)`` (``s`` = ``shear_factor``, default 1,
  shear-deformable; the FE beam is Euler–Bernoulli, the difference is ~1e-4 for slender
  blades) and rotary inertia ``diag(I_torsion, ρ Iy, ρ Iz)`` per length (the FE beam has no
  bending rotary inertia; again ~1e-5). The root is clamped to the drive body (or hinged, as
  above), on a fixed or a moving hub.

Axes: Exudyn's global axes are a cyclic permutation ``P`` of the model's (a proper
rotation) chosen so that the first rotor's spin axis is closest to Exudyn's z; then all
Tait–Bryan angles stay away from their singularity (checked along a whole revolution).

The steady state the simulation starts from: the hub at rest, the rotor turning at Ω with
blades aligned (rigid) or in the FE's centrifugal steady deflection (flexible,
``(K − Ω² K₁) q₀ = Ω² f₁`` on the blade's reduced coordinates), all velocities consistent
with the rigid rotation; on top of it, initial velocity *perturbations* given on the FE's
coordinate labels (``"hub.x"``, ``"main[2].hinge.rz"``, ``"blade[1].tip.z"``; blade numbers
from 1, rotating-frame axes for blade DOFs).

Stationary rigid links: every node of a link is a ``NodeRigidBodyRxyz`` with its own
point masses; the slave is glued to a marker on the master's body by a generic joint
locking all six relative coordinates.

Not supported (raise :class:`UnsupportedModel`): rigid links
inside flexible blades, kinked beams, beam sections with a mass-centre offset,
direction-dependent masses on blades, massless free DOFs, modal damping (``[damping]``),
several rotors at different speeds. Aerodynamic loads (``[aero]``) are not built here:
:mod:`crosscheck.aero` adds them (``run_crosscheck(..., velocity=V)``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from crosscheck import _exudyn
from crosscheck._exudyn import exu, items
from fem import system as fem_system
from whirlmb.errors import ModelError

DOFS = ("x", "y", "z", "rx", "ry", "rz")
AXIS_INDEX = {"x": 0, "y": 1, "z": 2, "rx": 0, "ry": 1, "rz": 2}
GIMBAL_LIMIT = 0.25          # smallest |cos(Tait–Bryan y angle)| allowed along a revolution


class UnsupportedModel(ModelError):
    """A model (or part of one) the Exudyn cross-check cannot represent yet."""


# --------------------------------------------------------------------------- rotations
def skew(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_vector(R: np.ndarray) -> np.ndarray:
    """Rotation vectors (log map) of rotation matrices (..., 3, 3), angles in [0, π]."""
    R = np.asarray(R, dtype=float)
    w = 0.5 * np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0],
                        R[..., 1, 0] - R[..., 0, 1]], axis=-1)
    sin = np.linalg.norm(w, axis=-1)
    cos = 0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0)
    angle = np.arctan2(sin, cos)
    with np.errstate(invalid="ignore", divide="ignore"):
        factor = np.where(sin > 1e-12, angle / np.where(sin > 0, sin, 1.0), 1.0)
    out = w * factor[..., None]
    near_pi = (cos < 0.0) & (sin < 1e-6)
    if np.any(near_pi):                 # axis from the symmetric part: R + I = 2 n nᵀ at π
        flat_R, flat_out = R.reshape(-1, 3, 3), out.reshape(-1, 3)
        for i in np.flatnonzero(near_pi.ravel()):
            B = 0.5 * (flat_R[i] + np.eye(3))
            j = int(np.argmax(np.diag(B)))
            n = B[:, j] / np.sqrt(B[j, j])
            flat_out[i] = n * angle.ravel()[i]
        out = flat_out.reshape(out.shape)
    return out


def axis_permutation(axis) -> np.ndarray:
    """Cyclic permutation ``P`` (Exudyn = P · model) putting ``axis``'s largest component on z."""
    dominant = int(np.argmax(np.abs(axis)))
    order = {2: (0, 1, 2), 0: (1, 2, 0), 1: (2, 0, 1)}[dominant]
    P = np.zeros((3, 3))
    P[np.arange(3), order] = 1.0
    return P


def spin_base(axis) -> tuple[np.ndarray, float, float]:
    """``(R0, a, b)`` with ``R0 = Rx(a) Ry(b)`` and ``R0 e_z = axis`` (unit, Exudyn axes)."""
    ax = np.asarray(axis, dtype=float)
    b = float(np.arcsin(np.clip(ax[0], -1.0, 1.0)))
    a = float(np.arctan2(-ax[1], ax[2]))
    return rot_x(a) @ rot_y(b), a, b


def tait_bryan(R) -> list:
    """Tait–Bryan angles (φx, φy, φz) of ``R = Rx(φx) Ry(φy) Rz(φz)``."""
    R = np.asarray(R, dtype=float)
    return [float(np.arctan2(-R[1, 2], R[2, 2])), float(np.arcsin(np.clip(R[0, 2], -1.0, 1.0))),
            float(np.arctan2(-R[0, 1], R[0, 0]))]


def tait_bryan_rates(angles) -> np.ndarray:
    """``G`` with global angular velocity ``ω = G φ̇`` (Exudyn's RotXYZ2G)."""
    c0, s0 = np.cos(angles[0]), np.sin(angles[0])
    c1, s1 = np.cos(angles[1]), np.sin(angles[1])
    return np.array([[1.0, 0.0, s1], [0.0, c0, -c1 * s0], [0.0, s0, c0 * c1]])


def _gimbal_margin(R0, Q) -> float:
    """Smallest ``|cos φy|`` of the Tait–Bryan angles of ``R0 Rz(θ) Q`` over a revolution."""
    theta = np.linspace(0.0, 2.0 * np.pi, 145)
    R = np.einsum("ij,tjk,kl->til", R0, np.array([rot_z(t) for t in theta]), Q)
    return float(np.min(np.sqrt(np.clip(1.0 - R[:, 0, 2] ** 2, 0.0, 1.0))))


def _clean(A) -> np.ndarray:
    """Symmetrise and drop round-off entries (below 1e-12 of the largest)."""
    A = 0.5 * (A + A.T)
    return np.where(np.abs(A) > 1e-12 * np.max(np.abs(A)), A, 0.0)


def _matrix(R) -> list:
    """A 3×3 matrix as nested lists of floats (what Exudyn's item interface accepts)."""
    return [[float(x) for x in row] for row in np.asarray(R)]


# --------------------------------------------------------------------------- handles
@dataclass
class StationaryNode:
    """A stationary node: an Exudyn ``NodePoint`` (rotations supported, not on a beam) or a
    ``NodeRigidBodyRxyz`` (free rotations, or a node of a stationary beam)."""
    name: str
    node: int
    position: np.ndarray                   # model axes (m)
    free: tuple[int, ...]                  # model translation indices that are free
    mass: np.ndarray                       # (3,) effective mass per model direction (kg)
    rotations: tuple[int, ...] = ()        # model rotation indices that are free
    frame: np.ndarray | None = None        # rigid node: reference rotation (Exudyn axes)
    inertia: np.ndarray = field(default_factory=lambda: np.zeros(3))   # model axes (kg m²)

    @property
    def rigid(self) -> bool:
        return self.frame is not None


@dataclass
class Drive:
    """The prescribed-rotation frame of a rotor."""
    rotor: int
    node: int
    body: int
    hub: str
    hub_position: np.ndarray               # model axes (m)
    R0: np.ndarray                         # Exudyn axes: R_drive(t) = R0 Rz(Ωt)
    axis: np.ndarray                       # spin axis, model axes
    frame_node: int | None = None          # full coupling: the hub frame node (tilts)


@dataclass
class RigidBlade:
    """One rigid body of a rigid blade: its root on the hub, its lumped masses."""
    rotor: int
    blade: int                             # 0-based
    azimuth: float
    root: str
    node: int
    body: int
    root_position: np.ndarray              # rotating frame (azimuth 0), model axes (m)
    hinge: tuple[str, ...]
    mass: float
    com: np.ndarray                        # from the root, rotating model axes (m)
    inertia: np.ndarray                    # about the root, rotating model axes (kg m²)
    spring: tuple[float, ...]              # hinge stiffness per released axis
    damper: tuple[float, ...]
    body_axes: np.ndarray                  # rotating model axes → body axes (3×3)


@dataclass
class FlexibleBlade:
    """Beam nodes of one flexible blade."""
    rotor: int
    blade: int
    azimuth: float
    names: tuple[str, ...]
    nodes: tuple[int, ...]
    positions: np.ndarray                  # (n, 3) rotating frame, model axes (m)
    frames: np.ndarray                     # (n, 3, 3) node frames: rows = local axes (model)
    root: str
    hinge: tuple[str, ...]
    spring: tuple[float, ...]
    damper: tuple[float, ...]


@dataclass
class ExudynSystem:
    """An Exudyn model of a whirlmb model at one spin speed, with the handles to read it."""
    SC: object
    mbs: object
    model: object
    speed: float
    P: np.ndarray                          # Exudyn axes = P · model axes
    stationary: dict[str, StationaryNode]
    drives: list[Drive]
    rigid_blades: list[RigidBlade]
    flexible_blades: list[FlexibleBlade]
    springs: list[tuple]                   # (node a, node b or None, k (3,), model axes)
    hinge_springs: list[tuple]             # (blade handle, axis index, k)
    rotational_springs: list = field(default_factory=list)   # (node a, node b, k (3,), c)
    sensors: dict = field(default_factory=dict)
    perturbation: dict = field(default_factory=dict)
    exudyn_version: str = ""

    def drive(self, rotor: int) -> Drive:
        return next(d for d in self.drives if d.rotor == rotor)

    def rotor_nodes(self, rotor: int) -> list[int]:
        """Exudyn nodes of the blades of rotor ``rotor``."""
        nodes = [b.node for b in self.rigid_blades if b.rotor == rotor]
        for b in self.flexible_blades:
            if b.rotor == rotor:
                nodes += list(b.nodes)
        return nodes

    def blade_frame(self, rotor: int, blade: int) -> np.ndarray:
        """``D_k``: rotating axes of blade ``blade`` at t = 0, model axes."""
        r = self.model.rotors[rotor]
        return fem_system.azimuth_frame(r.axis, 2.0 * np.pi * blade / r.blades)


# --------------------------------------------------------------------------- checks
def _unsupported(model, key: str, reason: str):
    raise UnsupportedModel(model.path, key, reason + " (not supported by the Exudyn cross-check)")


def check_supported(model) -> None:
    """Raise :class:`UnsupportedModel` for anything the builder cannot represent."""
    if model.damping is not None:
        _unsupported(model, "damping", "modal damping (use discrete dampers)")
    supported = {s.node for s in model.supports}
    for i, link in enumerate(model.rigid):
        if link.slave in supported:
            _unsupported(model, f"rigid[{i + 1}].to", f"a support on the rigid-link slave "
                         f"'{link.slave}'")
    if not model.rotors:
        _unsupported(model, "rotors", "a model without a rotor")
    if len({r.speed for r in model.rotors}) > 1:
        _unsupported(model, "rotors", "rotors at different nominal speeds")
    fixed = _fixed_dofs(model)
    for b in model.beams:
        if any(model.sections[b.section].cg_offset):
            _unsupported(model, f"sections.{b.section}.cg_offset",
                         "a beam section with a mass-centre offset")
    _check_massless(model, fixed)
    for ri, rotor in enumerate(model.rotors):
        key = f"rotors[{ri + 1}]"
        if rotor.beams:
            if rotor.rigid:
                _unsupported(model, f"{key}.rigid", "rigid links inside a flexible blade")
            for b in rotor.beams:
                section = model.sections[b.section]
                if any(section.cg_offset):
                    _unsupported(model, f"sections.{b.section}.cg_offset",
                                 "a beam section with a mass-centre offset")
        for j, m in enumerate(rotor.masses):
            if len(set(m.mass)) != 1:
                _unsupported(model, f"{key}.masses[{j + 1}].m",
                             "a direction-dependent mass on a blade")
        roots = {root.node for root in rotor.roots}
        if len(roots) != len(rotor.roots):
            _unsupported(model, f"{key}.roots", "a node attached to the hub twice")


def _check_massless(model, fixed):
    mass, inertia = cluster_masses(model)
    on_beams = beam_nodes(model)
    top = rigid_master(model)
    full_hubs = {top(r.hub) for r in model.rotors if r.coupling == "full"}
    hubs = {top(r.hub) for r in model.rotors}
    clusters = {top(n) for n in model.nodes} | on_beams
    for name in model.nodes:
        if name in on_beams or name not in clusters:
            continue                       # the beam's consistent mass holds every DOF
        for j in range(6):
            if DOFS[j] in fixed[name]:
                continue
            if (name in hubs and j < 3) or (name in full_hubs and j >= 3):
                continue                # the rotor carries the hub's inertia
            if (mass[name] if j < 3 else inertia[name])[j % 3] == 0.0:
                _unsupported(model, f"nodes.{name}",
                             f"free DOF '{DOFS[j]}' without mass (a massless, statically "
                             "condensed coordinate)")


def rigid_master(model):
    """``top(name)``: the node that ``name`` follows through its chain of stationary rigid
    links (``name`` itself when it is no rigid-link slave)."""
    master = {link.slave: link.master for link in model.rigid}

    def top(name):
        while name in master:
            name = master[name]
        return name
    return top


def cluster_masses(model) -> tuple[dict, dict]:
    """Translational mass (kg, per model direction) and rotary inertia (kg m², diagonal
    about the model axes) of every node with the point masses of its rigid-link slaves
    carried to it (parallel-axis terms); slaves themselves get zeros."""
    top = rigid_master(model)
    mass = {n: np.zeros(3) for n in model.nodes}
    inertia = {n: np.zeros(3) for n in model.nodes}
    for m in model.masses:
        head = top(m.node)
        r = np.asarray(model.nodes[m.node], float) - np.asarray(model.nodes[head], float)
        mass[head] += np.asarray(m.mass, float)
        inertia[head] += np.asarray(m.inertia, float)
        inertia[head] += np.diag(np.mean(m.mass) * (r @ r * np.eye(3) - np.outer(r, r)))
    return mass, inertia


def beam_nodes(model) -> set:
    """Names of the stationary nodes on a stationary beam (ends and interior nodes)."""
    if not model.beams:
        return set()
    comp = fem_system.stationary_component(model)
    e = comp.elements
    return {comp.node_names[n] for n in np.concatenate([e.node1, e.node2])}


def _fixed_dofs(model) -> dict[str, set]:
    fixed = {n: set() for n in model.nodes}
    for s in model.supports:
        fixed[s.node].update(s.dofs)
    return fixed


# --------------------------------------------------------------------------- the builder
class _Builder:
    def __init__(self, model, speed: float, shear_factor: float):
        self.model = model
        self.speed = float(speed)
        self.shear_factor = float(shear_factor)
        self.SC = exu.SystemContainer()
        self.mbs = self.SC.AddSystem()
        self.P = axis_permutation(model.rotors[0].axis)
        mbs = self.mbs
        self.ground = mbs.AddObject(items.ObjectGround())
        self.ground_node = mbs.AddNode(items.NodePointGround())
        self.ground_coordinate = mbs.AddMarker(items.MarkerNodeCoordinate(
            nodeNumber=self.ground_node, coordinate=0))
        self.stationary: dict[str, StationaryNode] = {}
        self.drives: list[Drive] = []
        self.rigid: list[RigidBlade] = []
        self.flexible: list[FlexibleBlade] = []
        self.springs = []
        self.rotational_springs = []
        self.hinge_springs = []
        self.bodies: dict[str, int] = {}        # stationary rigid node → its rigid body
        self.linked = {n for link in model.rigid for n in (link.master, link.slave)}

    # -- helpers
    def exu(self, v) -> list:
        """Model-axes vector to Exudyn axes (as a list)."""
        return [float(x) for x in self.P @ np.asarray(v, dtype=float)]

    def coordinate_marker(self, node: int, coordinate: int) -> int:
        return self.mbs.AddMarker(items.MarkerNodeCoordinate(nodeNumber=node, coordinate=coordinate))

    def fix(self, marker: int):
        self.mbs.AddObject(items.ObjectConnectorCoordinate(
            markerNumbers=[self.ground_coordinate, marker]))

    def ground_marker(self, position_model) -> int:
        return self.mbs.AddMarker(items.MarkerBodyPosition(
            bodyNumber=self.ground, localPosition=self.exu(position_model)))

    # -- stationary structure
    def build_stationary(self):
        model, mbs = self.model, self.mbs
        fixed = _fixed_dofs(model)
        mass = {n: np.zeros(3) for n in model.nodes}
        inertia = {n: np.zeros(3) for n in model.nodes}
        for m in model.masses:
            mass[m.node] += np.asarray(m.mass, dtype=float)
            inertia[m.node] += np.asarray(m.inertia, dtype=float)
        comp = fem_system.stationary_component(model) if model.beams else None
        frames = self._stationary_frames(comp) if comp is not None else {}
        positions = dict(model.nodes)
        if comp is not None:
            positions.update(zip(comp.node_names, comp.positions))
        for name, position in positions.items():
            dofs = fixed.get(name, set())
            free = tuple(j for j in range(3) if DOFS[j] not in dofs)
            rotations = tuple(j for j in range(3) if DOFS[3 + j] not in dofs)
            m = mass.get(name, np.zeros(3))
            J = inertia.get(name, np.zeros(3))
            linked = name in self.linked
            frame = (frames.get(name, np.eye(3)) if (name in frames or rotations or linked)
                     else None)
            if frame is not None:
                node = self.rigid_stationary_node(name, position, frame, free, rotations, m, J)
            elif free:
                node = self.point_stationary_node(position, free, m)
            else:
                continue                                # fully supported: ground
            self.stationary[name] = StationaryNode(name, node, np.asarray(position, float),
                                                   free, m, rotations, frame, J)
        if comp is not None:
            self.build_stationary_beams(comp, frames)
        for link in model.rigid:
            self.add_rigid_link(link)
        for s in model.springs:
            self.add_spring(s)

    def point_stationary_node(self, position, free, mass) -> int:
        mbs = self.mbs
        node = mbs.AddNode(items.NodePoint(referenceCoordinates=self.exu(position)))
        M = self.P @ np.diag(mass) @ self.P.T
        mbs.AddObject(items.ObjectGenericODE2(
            nodeNumbers=[node], massMatrix=M, stiffnessMatrix=np.zeros((3, 3)),
            dampingMatrix=np.zeros((3, 3))))
        for j in range(3):
            if j not in free:
                self.fix(self.coordinate_marker(node, self.exu_index(j)))
        return node

    def rigid_stationary_node(self, name, position, frame, free, rotations, mass, inertia):
        """A ``NodeRigidBodyRxyz`` with reference rotation ``frame`` (Exudyn axes): the
        translational masses as an ``ObjectGenericODE2`` (direction-dependent exactly), the
        rotary inertia (model axes) as a rigid body of zero mass; supports as coordinate
        constraints (a partly supported rotation needs node axes = global axes)."""
        mbs = self.mbs
        node = mbs.AddNode(items.NodeRigidBodyRxyz(
            referenceCoordinates=self.exu(position) + tait_bryan(frame)))
        if np.any(mass):
            M = np.zeros((6, 6))
            M[:3, :3] = self.P @ np.diag(mass) @ self.P.T
            mbs.AddObject(items.ObjectGenericODE2(
                nodeNumbers=[node], massMatrix=M, stiffnessMatrix=np.zeros((6, 6)),
                dampingMatrix=np.zeros((6, 6))))
        J = frame.T @ self.P @ np.diag(inertia) @ self.P.T @ frame
        self.bodies[name] = mbs.AddObject(items.ObjectRigidBody(
            nodeNumber=node, mass=0.0, inertia=[J[0, 0], J[1, 1], J[2, 2], J[1, 2], J[0, 2],
                                                J[0, 1]]))
        for j in range(3):
            if j not in free:
                self.fix(self.coordinate_marker(node, self.exu_index(j)))
        if len(rotations) == 0:
            for c in range(3, 6):
                self.fix(self.coordinate_marker(node, c))
        elif len(rotations) < 3:
            if not np.allclose(frame, np.eye(3), atol=1e-12):
                _unsupported(self.model, f"nodes.{name}", "a partly supported rotation of a "
                             "node whose beam axes are not the global axes")
            for j in range(3):
                if j not in rotations:
                    self.fix(self.coordinate_marker(node, 3 + self.exu_index(j)))
        return node

    def add_rigid_link(self, link):
        """A stationary rigid link: the slave's rigid node glued to a marker on the master's
        body (or on the ground for a fully supported master) at the slave's position, a
        generic joint locking all six relative coordinates. Each node keeps its own point
        masses, so the pair moves and carries inertia exactly as the FE's rigid link."""
        model, mbs = self.model, self.mbs
        slave = self.stationary[link.slave]
        offset = np.asarray(model.nodes[link.slave], float) - np.asarray(model.nodes[link.master],
                                                                        float)
        master = self.stationary.get(link.master)
        if master is None:
            marker = mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=self.ground, localHT=exu.HT(
                rotation=_matrix(slave.frame), translation=self.exu(model.nodes[link.slave]))))
        else:
            marker = mbs.AddMarker(items.MarkerBodyRigid(
                bodyNumber=self.bodies[link.master], localHT=exu.HT(
                    rotation=_matrix(master.frame.T @ slave.frame),
                    translation=[float(x) for x in master.frame.T @ (self.P @ offset)])))
        mbs.AddObject(items.ObjectJointGeneric(
            markerNumbers=[marker, self.blade_marker(node=slave.node)], constrainedAxes=[1] * 6))

    def exu_index(self, j: int) -> int:
        """Exudyn axis index of model axis ``j``."""
        return int(np.flatnonzero(self.P[:, j])[0])

    def _stationary_frames(self, comp) -> dict:
        """Reference rotation (Exudyn axes) of every stationary beam node: the element frame
        (beam axis = node x) turned about the beam axis, in 15° steps, to the turn with the
        largest Tait–Bryan margin (ties: the smallest rotation)."""
        e = comp.elements
        frames = {}
        for i in range(e.count):
            for n in (e.node1[i], e.node2[i]):
                name = comp.node_names[n]
                if name in frames:
                    if not np.allclose(frames[name], e.frames[i], atol=1e-9):
                        _unsupported(self.model, "beams", "a kink or a change of section axes "
                                     f"at node '{name}'")
                    continue
                frames[name] = e.frames[i]
        out = {}
        for name, F in frames.items():
            best = None
            for alpha in np.radians(np.arange(0.0, 360.0, 15.0)):
                R = self.P @ (rot_x(alpha).T @ F).T
                margin = float(np.sqrt(max(0.0, 1.0 - R[0, 2] ** 2)))
                score = round(margin, 6) - 1e-3 * float(np.linalg.norm(rotation_vector(R)))
                if best is None or score > best[0]:
                    best = (score, R, alpha)
            out[name] = best[1]
        return out

    def build_stationary_beams(self, comp, frames):
        """The stationary beams as ``ObjectBeamGeometricallyExact`` on the rigid nodes."""
        e = comp.elements
        sections = [self.model.sections[b.section] for b in self.model.beams
                    for _ in range(b.elements)]
        for i in range(e.count):
            a, b = comp.node_names[e.node1[i]], comp.node_names[e.node2[i]]
            # rows: node axes in section axes (the turn about the beam axis)
            turn = (self.P.T @ frames[a]).T @ e.frames[i].T
            self.add_beam_element(e, i, sections[i], turn[1:, 1:],
                                  self.stationary[a].node, self.stationary[b].node)

    def add_beam_element(self, e, i, section, T, node1, node2):
        """One geometrically exact beam element of the FE element ``i`` of ``e``; ``T``
        (2×2): node (y, z) axes in terms of the section axes."""
        shear = self.shear_factor * section.material.G * section.A
        stiffness = np.diag([e.EA[i], shear, shear, e.GJ[i], 0.0, 0.0])
        stiffness[4:, 4:] = T @ np.diag([e.EIy[i], e.EIz[i]]) @ T.T
        density = e.mass_per_length[i] / section.A
        inertia = np.diag([e.torsional_inertia[i], 0.0, 0.0])
        inertia[1:, 1:] = T @ np.diag([density * section.Iy, density * section.Iz]) @ T.T
        stiffness, inertia = _clean(stiffness), _clean(inertia)
        data = exu.BeamSection()
        data.stiffnessMatrix = stiffness
        data.massPerLength = float(e.mass_per_length[i])
        data.inertia = inertia
        self.mbs.AddObject(items.ObjectBeamGeometricallyExact(
            nodeNumbers=[node1, node2], length=float(e.length[i]), sectionData=data))

    def add_spring(self, s):
        """A spring/damper to ground or between two nodes: translations as a Cartesian
        spring-damper, rotations (on rigid nodes) as a rigid-body spring-damper whose
        rotational stiffness acts about the global axes."""
        model, mbs = self.model, self.mbs
        k, c = np.asarray(s.k[:3], float), np.asarray(s.c[:3], float)
        a = self.position_marker(s.node_a)          # None: a fully supported node
        b = None if s.node_b is None else self.position_marker(s.node_b)
        if (np.any(k) or np.any(c)) and not (a is None and b is None):
            if a is None:
                a = self.ground_marker(model.nodes[s.node_a])
            if b is None:
                b = self.ground_marker(model.nodes[s.node_b if s.node_b else s.node_a])
            rest = np.zeros(3) if s.node_b is None else (np.asarray(model.nodes[s.node_a])
                                                          - np.asarray(model.nodes[s.node_b]))
            mbs.AddObject(items.ObjectConnectorCartesianSpringDamper(
                markerNumbers=[b, a], stiffness=self.exu(k), damping=self.exu(c),
                offset=self.exu(rest)))
            self.springs.append((s.node_a, s.node_b, k, c))
        kr, cr = np.asarray(s.k[3:], float), np.asarray(s.c[3:], float)
        if not (np.any(kr) or np.any(cr)):
            return
        ends = [self.stationary.get(n) if n else None for n in (s.node_a, s.node_b)]
        ends = [h if h is not None and h.rigid else None for h in ends]
        if ends[0] is None and ends[1] is None:
            return                          # rotational spring on supported rotations
        markers = []
        for name, h in zip((s.node_b or s.node_a, s.node_a), (ends[1], ends[0])):
            if h is None:
                markers.append(mbs.AddMarker(items.MarkerBodyRigid(
                    bodyNumber=self.ground, localHT=exu.HT(
                        rotation=_matrix(np.eye(3)), translation=self.exu(model.nodes[name])))))
            else:                   # marker axes = global axes at rest
                markers.append(self.blade_marker(node=h.node, rotation=h.frame.T))
        K6, C6 = np.zeros((6, 6)), np.zeros((6, 6))
        K6[3:, 3:] = self.P @ np.diag(kr) @ self.P.T
        C6[3:, 3:] = self.P @ np.diag(cr) @ self.P.T
        mbs.AddObject(items.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=markers, stiffness=K6, damping=C6))
        self.rotational_springs.append((s.node_a, s.node_b, kr, cr))

    def position_marker(self, name: str):
        if name not in self.stationary:
            return None
        return self.mbs.AddMarker(items.MarkerNodePosition(nodeNumber=self.stationary[name].node))

    # -- rotors
    def build_rotor(self, ri: int):
        model, mbs = self.model, self.mbs
        rotor = model.rotors[ri]
        axis_model = np.asarray(rotor.axis, dtype=float)
        R0, a, b = spin_base(self.P @ axis_model)
        hub_position = np.asarray(model.nodes[rotor.hub], dtype=float)
        speed = self.speed
        node = mbs.AddNode(items.NodeRigidBodyRxyz(
            referenceCoordinates=self.exu(hub_position) + [a, b, 0.0],
            initialVelocities=[0.0] * 5 + [speed]))
        body = mbs.AddObject(items.ObjectRigidBody(nodeNumber=node, mass=0.0, inertia=[0.0] * 6))
        hub = self.stationary.get(rotor.hub)
        frame_node = None
        if rotor.coupling == "full" and hub is not None and hub.rotations:
            frame_node = self.hub_frame(hub, R0, a, b)
            for c in range(5):
                mbs.AddObject(items.ObjectConnectorCoordinate(markerNumbers=[
                    self.coordinate_marker(frame_node, c), self.coordinate_marker(node, c)]))
            mbs.AddObject(items.ObjectConnectorCoordinate(
                markerNumbers=[self.coordinate_marker(frame_node, 5),
                               self.coordinate_marker(node, 5)],
                offsetUserFunction=lambda mbs, t, itemNumber, offset: speed * t,
                offsetUserFunction_t=lambda mbs, t, itemNumber, offset: speed))
        else:
            self.partial_drive(node, hub, speed)
        drive = Drive(ri, node, body, rotor.hub, hub_position, R0, axis_model, frame_node)
        self.drives.append(drive)
        self._check_gimbal(R0, np.eye(3), f"rotors[{ri + 1}].axis")
        if rotor.beams:
            for k in range(rotor.blades):
                self.build_flexible_blade(drive, k)
        else:
            for k in range(rotor.blades):
                self.build_rigid_blade(drive, k)

    def partial_drive(self, node: int, hub, speed: float):
        """Drive translations = the hub node's (fixed where the hub is supported), Tait–Bryan
        angles ``(a, b, Ωt)``: the frame translates with the hub and does not tilt."""
        mbs = self.mbs
        for c in range(3):
            drive = self.coordinate_marker(node, c)
            j = int(np.flatnonzero(self.P[c])[0])          # model translation of Exudyn c
            if hub is not None and j in hub.free:
                mbs.AddObject(items.ObjectConnectorCoordinate(
                    markerNumbers=[self.coordinate_marker(hub.node, c), drive]))
            else:
                self.fix(drive)
        self.fix(self.coordinate_marker(node, 3))
        self.fix(self.coordinate_marker(node, 4))
        mbs.AddObject(items.ObjectConnectorCoordinate(
            markerNumbers=[self.ground_coordinate, self.coordinate_marker(node, 5)],
            offsetUserFunction=lambda mbs, t, itemNumber, offset: speed * t,
            offsetUserFunction_t=lambda mbs, t, itemNumber, offset: speed))

    def hub_frame(self, hub: StationaryNode, R0, a: float, b: float) -> int:
        """Full coupling: a massless rigid-body node glued to the hub node (a generic joint
        locking all six relative coordinates), reference angles ``(a, b, 0)``. Its frame is
        the tilting hub frame ``R_H``; the drive's angles are then the hub frame's plus
        ``(0, 0, Ωt)`` — exactly ``R_drive = R_H Rz(Ωt)`` for Tait–Bryan ``xyz`` angles, so
        linear coordinate constraints prescribe the spin *relative* to the tilting hub."""
        mbs = self.mbs
        node = mbs.AddNode(items.NodeRigidBodyRxyz(
            referenceCoordinates=self.exu(hub.position) + [a, b, 0.0]))
        mbs.AddObject(items.ObjectRigidBody(nodeNumber=node, mass=0.0, inertia=[0.0] * 6))
        mbs.AddObject(items.ObjectJointGeneric(
            markerNumbers=[self.blade_marker(node=hub.node, rotation=hub.frame.T @ R0),
                           self.blade_marker(node=node)], constrainedAxes=[1] * 6))
        return node

    def _section_turn(self, drive: Drive, psi: float, D, frames, key) -> np.ndarray:
        """``Rx(α)ᵀ`` (rows: node axes in section axes), α in 15° steps: among the turns
        whose Tait–Bryan paths ``R0 Rz(θ) Q`` stay clear of the singularity for all nodes,
        the one with node axes closest to the rotor frame (``Q`` nearest to the identity;
        Exudyn's beam converges poorly with Tait–Bryan x angles near ±π)."""
        best, best_score = None, None
        for alpha in np.radians(np.arange(0.0, 360.0, 15.0)):
            turn = rot_x(alpha).T
            Qs = [rot_z(-psi) @ drive.R0.T @ self.P @ D @ (turn @ F).T for F in frames]
            margin = min(_gimbal_margin(drive.R0, Q) for Q in Qs)
            if margin < GIMBAL_LIMIT:
                continue
            score = max(np.linalg.norm(rotation_vector(Q)) for Q in Qs)
            if best_score is None or score < best_score - 1e-9:
                best, best_score = turn, score
        if best is None:
            _unsupported(self.model, key, "a beam orientation whose Tait–Bryan angles pass "
                         "near their singularity during a revolution")
        return best

    def _check_gimbal(self, R0, Q, key):
        """The Tait–Bryan path ``R0 Rz(θ) Q`` over a revolution must avoid |φy| → π/2."""
        if _gimbal_margin(R0, Q) < GIMBAL_LIMIT:
            _unsupported(self.model, key, "an orientation whose Tait–Bryan angles pass "
                         "near their singularity during a revolution")

    def drive_marker(self, drive: Drive, position, rotation) -> int:
        """A rigid marker on the drive body: local position and rotation (drive axes)."""
        return self.mbs.AddMarker(items.MarkerBodyRigid(
            bodyNumber=drive.body, localHT=exu.HT(rotation=_matrix(rotation),
                                                  translation=[float(x) for x in position])))

    def blade_marker(self, body=None, node=None, rotation=np.eye(3)) -> int:
        """A rigid marker at a body's reference point or on a rigid node, rotated."""
        if body is not None:
            return self.mbs.AddMarker(items.MarkerBodyRigid(
                bodyNumber=body, localHT=exu.HT(rotation=_matrix(rotation), translation=[0.0] * 3)))
        return self.mbs.AddMarker(items.MarkerNodeRigid(
            nodeNumber=node, localHT=exu.HT(rotation=_matrix(rotation), translation=[0.0] * 3)))

    def attach_root(self, drive: Drive, blade: int, root_position, handle, hinge, k, c,
                    body=None, node=None, rotation1=np.eye(3)):
        """Attach a blade root to the drive frame: a GenericJoint with the ``hinge``
        rotations released (axes: the blade's rotating axes), and a torsional spring/damper
        about every released axis that has ``k`` or ``c``.

        ``rotation1`` maps the blade's rotating axes into the blade body's (node's) axes.
        """
        L = drive.R0.T @ self.P                              # rotating model → drive axes
        psi = 2.0 * np.pi * blade / self.model.rotors[drive.rotor].blades
        rotation0 = rot_z(psi) @ L
        position0 = rotation0 @ np.asarray(root_position, dtype=float)
        constrained = [1, 1, 1] + [0 if d in hinge else 1 for d in ("rx", "ry", "rz")]
        self.mbs.AddObject(items.ObjectJointGeneric(
            markerNumbers=[self.drive_marker(drive, position0, rotation0),
                           self.blade_marker(body, node, rotation1)],
            constrainedAxes=constrained))
        to_z = {"rx": rot_y(np.pi / 2), "ry": rot_x(-np.pi / 2), "rz": np.eye(3)}
        for i, d in enumerate(hinge):
            if k[i] == 0.0 and c[i] == 0.0:
                continue
            self.mbs.AddObject(items.ObjectConnectorTorsionalSpringDamper(
                markerNumbers=[self.drive_marker(drive, position0, rotation0 @ to_z[d]),
                               self.blade_marker(body, node, rotation1 @ to_z[d])],
                stiffness=float(k[i]), damping=float(c[i])))
            self.hinge_springs.append((handle, AXIS_INDEX[d], float(k[i])))

    def build_rigid_blade(self, drive: Drive, k: int):
        model, mbs = self.model, self.mbs
        ri = drive.rotor
        rotor = model.rotors[ri]
        key = f"rotors[{ri + 1}]"
        master = {link.slave: link.master for link in rotor.rigid}

        def top(n):
            while n in master:
                n = master[n]
            return n

        roots = {root.node: root for root in rotor.roots}
        clusters: dict[str, list[str]] = {}
        for n in rotor.nodes:
            clusters.setdefault(top(n), []).append(n)
        for head, members in clusters.items():
            attached = [n for n in members if n in roots]
            if len(attached) != 1:
                _unsupported(model, f"{key}.roots", f"a rigid blade part through '{head}' with "
                             f"{len(attached)} hub attachments (need exactly one)")
        psi = 2.0 * np.pi * k / rotor.blades
        D = fem_system.azimuth_frame(rotor.axis, psi)
        L = drive.R0.T @ self.P                    # rotating model axes → body axes
        for head, members in clusters.items():
            root = roots[next(n for n in members if n in roots)]
            r_root = np.asarray(rotor.nodes[root.node], dtype=float)
            mass, first, inertia = 0.0, np.zeros(3), np.zeros((3, 3))
            for m in rotor.masses:
                if m.node not in members:
                    continue
                d = np.asarray(rotor.nodes[m.node], dtype=float) - r_root
                mass += m.mass[0]
                first += m.mass[0] * d
                inertia += np.diag(m.inertia) + m.mass[0] * (d @ d * np.eye(3) - np.outer(d, d))
            if mass == 0.0 and root.hinge:
                _unsupported(model, f"{key}.masses", f"a massless hinged blade part at "
                             f"'{root.node}'")
            com = first / mass if mass > 0.0 else np.zeros(3)
            position = drive.hub_position + D @ r_root
            R_ref = drive.R0 @ rot_z(psi)          # body axes at t = 0 (Exudyn axes)
            node = mbs.AddNode(items.NodeRigidBodyRxyz(
                referenceCoordinates=self.exu(position) + tait_bryan(R_ref)))
            J = L @ inertia @ L.T                  # about the node, body axes
            body = mbs.AddObject(items.ObjectRigidBody(
                nodeNumber=node, mass=float(mass),
                inertia=[J[0, 0], J[1, 1], J[2, 2], J[1, 2], J[0, 2], J[0, 1]],
                centerOfMass=[float(x) for x in L @ com]))
            handle = RigidBlade(ri, k, psi, root.node, node, body, r_root, root.hinge,
                                float(mass), com, inertia, root.k[k], root.c[k], L)
            self.attach_root(drive, k, r_root, handle, root.hinge, root.k[k], root.c[k],
                             body=body, rotation1=L)
            self.rigid.append(handle)

    def build_flexible_blade(self, drive: Drive, k: int):
        model, mbs = self.model, self.mbs
        ri = drive.rotor
        rotor = model.rotors[ri]
        key = f"rotors[{ri + 1}]"
        comp = fem_system.blade_component(model, ri)
        e = comp.elements
        frames = np.full((len(comp.node_names), 3, 3), np.nan)
        for i in range(e.count):
            for n in (e.node1[i], e.node2[i]):
                if np.isnan(frames[n, 0, 0]):
                    frames[n] = e.frames[i]
                elif not np.allclose(frames[n], e.frames[i], atol=1e-9):
                    _unsupported(model, f"{key}.beams", "a kink or a change of section axes at "
                                 f"node '{comp.node_names[n]}'")
        if np.any(np.isnan(frames[:, 0, 0])):
            unused = comp.node_names[int(np.flatnonzero(np.isnan(frames[:, 0, 0]))[0])]
            _unsupported(model, f"{key}.nodes.{unused}", "a blade node that is not on a beam")
        if len(rotor.roots) != 1:
            _unsupported(model, f"{key}.roots", "a flexible blade with several hub attachments")
        root = rotor.roots[0]
        psi = 2.0 * np.pi * k / rotor.blades
        D = fem_system.azimuth_frame(rotor.axis, psi)
        # node axes: the FE section axes turned by α about the beam axis, α chosen so that
        # the nodes' Tait–Bryan angles stay far from their singularity while the rotor turns
        turn = self._section_turn(drive, psi, D, frames, f"{key}.beams")
        frames = np.einsum("ij,njk->nik", turn, frames)
        T = turn[1:, 1:]                                   # section (y, z) components
        nodes = []
        for i in range(len(comp.node_names)):
            R_ref = self.P @ D @ frames[i].T               # node axes, Exudyn axes
            position = drive.hub_position + D @ comp.positions[i]
            nodes.append(mbs.AddNode(items.NodeRigidBodyRxyz(
                referenceCoordinates=self.exu(position) + tait_bryan(R_ref))))
        sections = [self.model.sections[b.section] for b in rotor.beams for _ in range(b.elements)]
        for i in range(e.count):
            self.add_beam_element(e, i, sections[i], T, nodes[e.node1[i]], nodes[e.node2[i]])
        for m in rotor.masses:
            n = comp.index(m.node)
            J = frames[n] @ np.diag(m.inertia) @ frames[n].T
            mbs.AddObject(items.ObjectRigidBody(
                nodeNumber=nodes[n], mass=float(m.mass[0]),
                inertia=[J[0, 0], J[1, 1], J[2, 2], J[1, 2], J[0, 2], J[0, 1]]))
        r_index = comp.index(root.node)
        handle = FlexibleBlade(ri, k, psi, tuple(comp.node_names), tuple(nodes),
                               np.asarray(comp.positions, float), frames, root.node, root.hinge,
                               root.k[k], root.c[k])
        self.attach_root(drive, k, comp.positions[r_index], handle, root.hinge, root.k[k],
                         root.c[k], node=nodes[r_index], rotation1=frames[r_index])
        self.flexible.append(handle)


def build(model, speed: float, *, perturbation=None, shear_factor: float = 1.0,
          velocity: float | None = None) -> ExudynSystem:
    """The Exudyn system of ``model`` spinning at ``speed`` (rad/s), at its steady state plus
    the initial-velocity ``perturbation`` (``{label: value}`` in m/s or rad/s, see the module
    docstring), assembled and ready to simulate. With an airspeed ``velocity`` (m/s) the
    model's linear quasi-steady aerodynamic loads are added (:mod:`crosscheck.aero`).

    Raises :class:`UnsupportedModel` for what the cross-check does not represent.
    """
    check_supported(model)
    if not speed > 0.0:
        raise UnsupportedModel(model.path, "", f"spin speed {speed!r} rad/s: the cross-check "
                               "needs a turning rotor (speed > 0)")
    b = _Builder(model, speed, shear_factor)
    b.build_stationary()
    for ri in range(len(model.rotors)):
        b.build_rotor(ri)
    out = ExudynSystem(b.SC, b.mbs, model, float(speed), b.P, b.stationary, b.drives, b.rigid,
                       b.flexible, b.springs, b.hinge_springs, b.rotational_springs,
                       exudyn_version=_exudyn.version())
    states = steady_state(out)
    apply_perturbation(out, states, dict(perturbation or {}))
    set_initial_state(out, states)
    add_sensors(out)
    out.perturbation = dict(perturbation or {})
    if velocity is not None:
        from crosscheck.aero import add_aero
        add_aero(out, velocity)
    b.mbs.Assemble()
    return out


# --------------------------------------------------------------------------- initial state
@dataclass
class _NodeState:
    """Initial state of one Exudyn node (Exudyn axes)."""
    kind: str                               # "point" or "rxyz"
    displacement: np.ndarray                # translation from the reference position (m)
    velocity: np.ndarray                    # m/s
    reference: np.ndarray | None = None     # reference rotation matrix
    rotation: np.ndarray | None = None      # initial rotation matrix
    angular_velocity: np.ndarray | None = None   # global ω (rad/s)


def steady_state(system: ExudynSystem) -> dict[int, _NodeState]:
    """Initial state of every Exudyn node at the rotating steady state (no perturbation)."""
    P, speed, model = system.P, system.speed, system.model
    states: dict[int, _NodeState] = {}
    for s in system.stationary.values():
        if s.rigid:
            states[s.node] = _NodeState("rxyz", np.zeros(3), np.zeros(3), s.frame, s.frame,
                                        np.zeros(3))
        else:
            states[s.node] = _NodeState("point", np.zeros(3), np.zeros(3))
    for d in system.drives:
        omega = speed * (P @ d.axis)
        states[d.node] = _NodeState("rxyz", np.zeros(3), np.zeros(3), d.R0, d.R0, omega)
        if d.frame_node is not None:
            states[d.frame_node] = _NodeState("rxyz", np.zeros(3), np.zeros(3), d.R0, d.R0,
                                              np.zeros(3))
    for b in system.rigid_blades:
        d = system.drive(b.rotor)
        omega = speed * (P @ d.axis)
        arm = P @ (system.blade_frame(b.rotor, b.blade) @ b.root_position)
        R = d.R0 @ rot_z(b.azimuth)
        states[b.node] = _NodeState("rxyz", np.zeros(3), np.cross(omega, arm), R, R, omega)
    for b in system.flexible_blades:
        d = system.drive(b.rotor)
        omega = speed * (P @ d.axis)
        D = system.blade_frame(b.rotor, b.blade)
        q0 = centrifugal_deflection(model, b.rotor, b.blade, speed)
        for i, (name, node) in enumerate(zip(b.names, b.nodes)):
            u = np.array([q0.get(f"{name}.{c}", 0.0) for c in ("x", "y", "z")])
            theta = P @ D @ np.array([q0.get(f"{name}.{c}", 0.0) for c in ("rx", "ry", "rz")])
            R_ref = P @ D @ b.frames[i].T
            R = rotation_matrix(theta) @ R_ref
            arm = P @ (D @ (b.positions[i] + u))
            states[node] = _NodeState("rxyz", P @ D @ u, np.cross(omega, arm), R_ref, R, omega)
    return states


def rotation_matrix(vector) -> np.ndarray:
    """Rotation matrix of a rotation vector (Rodrigues)."""
    v = np.asarray(vector, dtype=float)
    angle = float(np.linalg.norm(v))
    if angle < 1e-300:
        return np.eye(3)
    K = skew(v / angle)
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * K @ K


def centrifugal_deflection(model, rotor: int, blade: int, speed: float) -> dict[str, float]:
    """The FE blade's rotating steady state ``(K − Ω² K₁) q₀ = Ω² f₁`` by label (m, rad),
    in the hub frame (the steady state of a moving hub too: the hub at rest)."""
    b = fem_system.blade_model(model, rotor, blade)      # hub frame; the hub at rest
    K = b.stiffness - speed ** 2 * b.softening
    q0 = np.linalg.lstsq(K, speed ** 2 * np.asarray(b.centrifugal).ravel(), rcond=1e-12)[0]
    return dict(zip(b.labels, q0))


_BLADE_LABEL = re.compile(r"^(?P<rotor>[^\[\]]+)\[(?P<blade>\d+)\]\.(?P<node>.+)\.(?P<dof>[a-z]+)$")


def parse_label(label: str) -> tuple:
    """``"hub.x"`` → ("stationary", "hub", "x"); ``"main[2].hinge.rz"`` → ("blade", "main",
    1, "hinge", "rz") (blade numbers from 1 in labels, from 0 in the tuple)."""
    match = _BLADE_LABEL.match(label)
    if match and match["dof"] in DOFS:
        return ("blade", match["rotor"], int(match["blade"]) - 1, match["node"], match["dof"])
    head, _, dof = label.rpartition(".")
    if dof not in DOFS or not head:
        raise ValueError(f"bad coordinate label {label!r}: expected 'node.dof' or "
                         f"'rotor[k].node.dof' with dof in {DOFS}")
    return ("stationary", head, dof)


def blade_handle(system: ExudynSystem, rotor_name: str, blade: int, node: str):
    """The rigid-blade part or flexible blade of ``rotor_name``'s blade (0-based) holding
    ``node``, or None."""
    ri = next((i for i, r in enumerate(system.model.rotors) if r.name == rotor_name), None)
    if ri is None:
        return None
    for b in system.rigid_blades:
        if b.rotor == ri and b.blade == blade and b.root == node:
            return b
    for b in system.flexible_blades:
        if b.rotor == ri and b.blade == blade and node in b.names:
            return b
    return None


def apply_perturbation(system: ExudynSystem, states: dict, perturbation: dict) -> None:
    """Add initial velocities given on FE labels to the steady state, consistently with the
    joints (a hub velocity moves the rotor with it; a hinge rate turns the blade about its
    root, where its node sits)."""
    P = system.P
    for label, value in perturbation.items():
        parsed = parse_label(label)
        value = float(value)
        if parsed[0] == "stationary":
            _, name, dof = parsed
            s = system.stationary.get(name)
            j = DOFS.index(dof)
            if s is None or (j < 3 and j not in s.free) or (j >= 3 and j - 3 not in s.rotations):
                raise ValueError(f"perturbation {label!r}: not a free stationary DOF")
            if any(link.slave == name for link in system.model.rigid):
                raise ValueError(f"perturbation {label!r}: '{name}' follows a rigid link "
                                 "(perturb its master)")
            if j < 3:
                _move_stationary(system, states, s, value * P[:, j], np.zeros(3))
            else:
                _move_stationary(system, states, s, np.zeros(3), value * P[:, j - 3])
            continue
        _, rotor, blade, node, dof = parsed
        b = blade_handle(system, rotor, blade, node)
        if b is None:
            raise ValueError(f"perturbation {label!r}: no such blade node")
        direction = P @ system.blade_frame(b.rotor, b.blade)[:, AXIS_INDEX[dof]]
        if isinstance(b, RigidBlade):
            if dof not in b.hinge:
                raise ValueError(f"perturbation {label!r}: not a released hinge rotation")
            states[b.node].angular_velocity = states[b.node].angular_velocity + value * direction
            continue
        if node == b.root and dof not in b.hinge:
            raise ValueError(f"perturbation {label!r}: the root is clamped in '{dof}'")
        n = b.nodes[b.names.index(node)]
        if dof in ("x", "y", "z"):
            states[n].velocity = states[n].velocity + value * direction
        else:
            states[n].angular_velocity = states[n].angular_velocity + value * direction


def _move_stationary(system: ExudynSystem, states: dict, s: StationaryNode, dv, dw) -> None:
    """Velocity ``dv`` and angular velocity ``dw`` (Exudyn axes) of a stationary node, and
    the same rigid motion of every rotor on it: translations for every coupling, the hub's
    rotation (about the hub) only where the rotor frame tilts with it (full coupling)."""
    state = states[s.node]
    state.velocity = state.velocity + dv
    if state.kind == "rxyz":
        state.angular_velocity = state.angular_velocity + dw
    for link in system.model.rigid:             # the rigid-link slaves move rigidly with it
        if link.master == s.name:
            slave = system.stationary[link.slave]
            arm = system.P @ (slave.position - s.position)
            _move_stationary(system, states, slave, dv + np.cross(dw, arm), dw)
    hub = system.P @ s.position
    for d in system.drives:
        if d.hub != s.name:
            continue
        w = dw if d.frame_node is not None else np.zeros(3)
        nodes = [d.node] + ([d.frame_node] if d.frame_node is not None else [])
        for n in nodes + system.rotor_nodes(d.rotor):
            ns = states[n]
            reference = np.asarray(system.mbs.GetNodeParameter(n, "referenceCoordinates")[:3])
            arm = reference + ns.displacement - hub
            ns.velocity = ns.velocity + dv + np.cross(w, arm)
            ns.angular_velocity = ns.angular_velocity + w


def set_initial_state(system: ExudynSystem, states: dict) -> None:
    """Write the initial coordinates and velocities of every node into the Exudyn items
    (Tait–Bryan coordinates relative to the reference angles, rates from ``ω = G φ̇``)."""
    mbs = system.mbs
    for node, s in states.items():
        coordinates, velocities = list(s.displacement), list(s.velocity)
        if s.kind == "rxyz":
            reference = np.array(tait_bryan(s.reference))
            angles = np.array(tait_bryan(s.rotation))
            increment = (angles - reference + np.pi) % (2.0 * np.pi) - np.pi
            rates = np.linalg.solve(tait_bryan_rates(reference + increment), s.angular_velocity)
            coordinates += list(increment)
            velocities += list(rates)
        mbs.SetNodeParameter(node, "initialCoordinates", [float(x) for x in coordinates])
        mbs.SetNodeParameter(node, "initialVelocities", [float(x) for x in velocities])


SENSOR_OUTPUTS = {"position": "Position", "velocity": "Velocity",
                  "rotation": "RotationMatrix", "angular_velocity": "AngularVelocity"}


def add_sensors(system: ExudynSystem) -> None:
    """Position and velocity of every node, and rotation matrix and angular velocity of every
    rigid-body node (global, Exudyn axes), stored internally at every step."""
    mbs = system.mbs
    points = [s.node for s in system.stationary.values() if not s.rigid]
    rigid = [s.node for s in system.stationary.values() if s.rigid]
    rigid += [d.node for d in system.drives]
    rigid += [d.frame_node for d in system.drives if d.frame_node is not None]
    for d in system.drives:
        rigid += system.rotor_nodes(d.rotor)
    for n in points + rigid:
        outputs = ("position", "velocity") if n in points else tuple(SENSOR_OUTPUTS)
        for name in outputs:
            system.sensors[(n, name)] = mbs.AddSensor(items.SensorNode(
                nodeNumber=n, storeInternal=True, writeToFile=False,
                outputVariableType=getattr(exu.OutputVariableType, SENSOR_OUTPUTS[name])))
