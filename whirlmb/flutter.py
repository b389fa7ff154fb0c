"""Flutter: aeroelastic stability of the structure over a sweep of airspeeds.

* ``method="pk"`` — p-k iteration (Hassig 1971; thesis §4.1.2) on the undamped modes of
  the reduced stationary structure with Theodorsen strip aerodynamics
  (:mod:`whirlmb.aero.strips`). For each tracked mode the real system
  ``(M + M_a) p² + (C + C_eff) p + (K + K_eff) = 0`` with
  ``C_eff = Re C_a(k) + Im K_a(k)/ω``, ``K_eff = Re K_a(k) − ω Im C_a(k)``, which equals
  the exact harmonic aerodynamics at ``p = iω``, is solved and ``ω = |Im p|``,
  ``k = ω b_ref/V`` updated until converged; modes are followed from one airspeed to the
  next by the modal assurance criterion.
* ``method="k"`` — the k (V-g) method: artificial structural damping g makes harmonic
  motion possible at any k; ``(K(1 + ig) − ω² (M − Â(k))) q = 0`` with
  ``ω² Â(k) = Q(iω)``. The flutter point is g = 0 on a branch, found in k and mapped to
  V = ω b_ref/k. The growth reported is ``g ω / 2`` (g = 2ζ), exact only at g = 0.
* A model WITH rotors, ``method="pk"`` (default for N >= 3 identical blades): the same p-k
  iteration on the time-invariant multi-blade (Coleman) system with Theodorsen strips and
  the propeller terms (:mod:`whirlmb.rotor_flutter`).
* A model WITH rotors, ``method="floquet"``: at each airspeed the time-periodic system
  ``periodic_system(model, speed, added=aero_terms(model, V, speed))`` with QUASI-STEADY
  strips (C = 1) and the propeller terms, by Floquet (LTI when time-invariant).

Units: airspeed ``velocity`` m/s, ``frequency`` rad/s, exponents ``[Re, Im]`` in 1/s, rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
from scipy.optimize import brentq

from fem import modal, system
from fem.assembly import StructureError
from whirlmb.aero.strips import StripParts, strip_parts
from whirlmb.errors import ModelError

METHODS = ("pk", "k", "floquet")
PK_TOLERANCE = 1e-8          # relative change of ω that ends the p-k iteration
PK_ITERATIONS = 200
DEFAULT_MODES = 10           # structural modes kept in the p-k / k bases
K_POINTS = 400               # reduced frequencies of the k-method sweep
PERIODIC_INTEGRATOR = "magnus"   # Floquet with rotors: exponential integrator, copes with
#                                  the stiff axial and chordwise modes of a wing
MAC_TIE = 0.02               # MAC this close to the best: choose by the root's distance
GROWTH_TOLERANCE = 1e-8      # growth below this × max(|p|, 1) counts as neutral (round-off)
PERIODIC_TOLERANCE = 1e-6    # the same for the periodic system (Floquet integration error)


@dataclass(frozen=True)
class FlutterPoint:
    """Exponents (1/s, rad/s) of the aeroelastic system at airspeed ``velocity`` (m/s)."""
    velocity: float
    exponents: np.ndarray

    @property
    def max_growth(self) -> float:
        return float(np.max(self.exponents.real)) if self.exponents.size else float("-inf")

    @property
    def unstable(self) -> bool:
        """Largest growth above round-off: ``PERIODIC_TOLERANCE`` × the largest |exponent|."""
        scale = max(float(np.max(np.abs(self.exponents))), 1.0) if self.exponents.size else 1.0
        return self.max_growth > PERIODIC_TOLERANCE * scale

    def to_dict(self) -> dict:
        return {"velocity": float(self.velocity),
                "exponents": [[float(g.real), float(g.imag)] for g in self.exponents],
                "max_growth": self.max_growth}


@dataclass(frozen=True)
class FlutterResult:
    """Flutter sweep: points per airspeed, the flutter speed (m/s) and frequency (rad/s) of
    the first zero crossing of a tracked growth rate (None if none in the range).
    ``tracked``: the exponents of every point are in the same branch order (p-k: one per
    structural mode, in the order of the modes at rest)."""
    model: str
    method: str
    points: tuple[FlutterPoint, ...]
    flutter_speed: float | None
    flutter_frequency: float | None
    speed: float | None = None
    modes: int | None = None
    tracked: bool = False
    transform: str | None = None        # rotors, p-k: "coleman" (multi-blade) or "none" (LTI)
    aerodynamics: str = "theodorsen"    # or "quasi-steady" (C(k) = 1: the Floquet path)

    @property
    def velocities(self) -> np.ndarray:
        return np.array([p.velocity for p in self.points])

    @property
    def max_growth(self) -> np.ndarray:
        return np.array([p.max_growth for p in self.points])

    def plot(self, path=None, **options):
        """Growth rate and frequency against airspeed (:func:`whirlmb.plots.flutter_plot`)."""
        from whirlmb.plots import flutter_plot
        return flutter_plot(self, path, **options)

    def to_dict(self) -> dict:
        return {"model": self.model, "command": "flutter", "method": self.method,
                "speed": self.speed, "modes": self.modes,
                "transform": self.transform, "aerodynamics": self.aerodynamics,
                "velocities": [float(v) for v in self.velocities],
                "flutter_speed": self.flutter_speed,
                "flutter_frequency": self.flutter_frequency,
                "points": [p.to_dict() for p in self.points]}


# --- the structure in modal coordinates ----------------------------------------------------
@dataclass(frozen=True)
class ModalAeroelastic:
    """Reduced stationary structure on its first undamped modes (modal mass 1, stiffness
    diag ω²), with the strip parts projected on the same basis."""
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    strips: StripParts
    frequencies: np.ndarray | None = None   # start of the p-k branches: still-air roots
    references: np.ndarray | None = None    # (1/s, rad/s) and their shapes (columns);
    #                                         None: the modal diagonal (undamped modes)
    quasi_steady: bool = False              # C(k) = 1 instead of Theodorsen's function

    @property
    def reference_semichord(self) -> float:
        return self.strips.reference_semichord

    def start(self):
        """(frequencies (rad/s), reference shapes, roots or None) of the branches at V = 0."""
        if self.frequencies is not None:
            return (np.abs(np.asarray(self.frequencies).imag), list(np.asarray(self.references).T),
                    list(np.asarray(self.frequencies, dtype=complex)))
        frequencies = np.sqrt(np.clip(np.diag(self.stiffness) / np.diag(self.mass), 0.0, None))
        return frequencies, list(np.eye(self.mass.shape[0]).T), [None] * len(frequencies)

    def aero(self, velocity: float, frequency: float):
        """Complex (M_a, C_a, K_a) at airspeed (m/s) and frequency ω (rad/s)."""
        if velocity == 0.0:
            zero = np.zeros_like(self.mass, dtype=complex)
            return self.strips.mass, zero, zero
        if self.quasi_steady:
            return self.strips.matrices(velocity)
        return self.strips.matrices(velocity, frequency * self.reference_semichord / velocity)


def modal_aeroelastic(model, count: int = DEFAULT_MODES) -> ModalAeroelastic:
    try:
        _, T, _, M, C, K = system._stationary_reduced(model)
    except StructureError as exc:
        raise ModelError(model.path, exc.key, exc.reason) from None
    shapes = modal.undamped_modes(M, K, min(count, M.shape[0])).shapes
    return ModalAeroelastic(shapes.T @ M @ shapes, shapes.T @ C @ shapes, shapes.T @ K @ shapes,
                            strip_parts(model).projected(T @ shapes))


# --- p-k -------------------------------------------------------------------------------------
def _pk_system(ae: ModalAeroelastic, velocity: float, frequency: float):
    Ma, Ca, Ka = ae.aero(velocity, frequency)
    omega = max(frequency, 1e-9)
    C_eff = Ca.real + Ka.imag / omega
    K_eff = Ka.real - omega * Ca.imag
    return ae.mass + Ma, ae.damping + C_eff, ae.stiffness + K_eff


def _roots(M, C, K):
    poles = modal.poles(M, C, K)
    upper = poles.values.imag >= -1e-12
    return poles.values[upper], poles.shapes[:, upper]


def _pk_mode(ae, velocity, frequency, reference_shape, previous=None):
    """Converged p-k root continuing ``reference_shape``: (p, shape). Roots whose MAC is
    within ``MAC_TIE`` of the best (the two real roots of a divergent mode share a shape)
    are told apart by the distance to ``previous``, the root the branch comes from."""
    p, shape = None, None
    for _ in range(PK_ITERATIONS):
        values, shapes = _roots(*_pk_system(ae, velocity, frequency))
        score = modal.mac(reference_shape[:, None], shapes)[0]
        best = int(np.argmax(score))
        if previous is not None:
            best = _tie_break(values, score, best, previous)
        p, shape = values[best], shapes[:, best]
        new = abs(p.imag)
        if abs(new - frequency) <= PK_TOLERANCE * max(new, 1.0):
            break
        frequency = new
    return p, shape


def _tie_break(values, score, best, previous):
    """Among roots with a MAC within ``MAC_TIE`` of the best: the nearest to ``previous``;
    when a complex branch reaches the real axis (two real roots, a divergence), the least
    stable of them (the conservative continuation)."""
    tied = np.flatnonzero(score >= score[best] - MAC_TIE)
    real = tied[np.abs(values[tied].imag) <= 1e-9 * np.maximum(np.abs(values[tied]), 1.0)]
    if abs(previous.imag) > 1e-9 * max(abs(previous), 1.0) and real.size > 1:
        return int(real[np.argmax(values[real].real)])
    return int(tied[np.argmin(np.abs(values[tied] - previous))])


def pk_sweep(ae: ModalAeroelastic, velocities, ae_at=None) -> np.ndarray:
    """p-k roots (len(velocities), modes), column j continuing branch j (structural mode j).
    ``ae_at(velocity)``: the system at that airspeed when it depends on it (propellers)."""
    return pk_track(ae, velocities, ae_at)[0]


def pk_track(ae: ModalAeroelastic, velocities, ae_at=None):
    """p-k roots (len(velocities), m) and their shapes (len(velocities), size, m)."""
    ae_at = ae_at or (lambda velocity: ae)
    frequencies, references, previous = ae.start()
    roots = np.zeros((len(velocities), len(references)), dtype=complex)
    shapes = np.zeros((len(velocities), len(references[0]), len(references)), dtype=complex)
    for i, velocity in enumerate(velocities):
        system_at = ae_at(float(velocity))
        for j in range(len(references)):
            p, shape = _pk_mode(system_at, float(velocity), frequencies[j], references[j],
                                previous[j])
            roots[i, j], shapes[i, :, j] = p, shape
            frequencies[j], references[j], previous[j] = abs(p.imag), shape, p
    return roots, shapes


def _branch_growth(ae_at, velocity, root):
    """V → growth of the branch through ``root`` at ``velocity`` (started from there)."""
    reference = _branch_shape(ae_at, velocity, root)

    def growth(v):
        return _pk_mode(ae_at(v), v, abs(root.imag), reference)[0].real
    return growth


def _branch_shape(ae_at, velocity, root):
    values, shapes = _roots(*_pk_system(ae_at(velocity), velocity, abs(root.imag)))
    return shapes[:, int(np.argmin(np.abs(values - root)))]


def first_crossing(ae_at, velocities, roots, refine: bool, tolerance: float = GROWTH_TOLERANCE):
    """(speed, frequency) of the lowest zero up-crossing of any branch's growth, growth
    below ``tolerance`` × max(|p|, 1) counting as neutral (round-off); ``ae_at(velocity)``
    the p-k system at an airspeed (used by the refinement)."""
    best = None
    growth = roots.real
    neutral = tolerance * np.maximum(np.abs(roots), 1.0)
    for j in range(roots.shape[1]):
        for i in range(len(velocities) - 1):
            if growth[i, j] <= neutral[i, j] and growth[i + 1, j] > neutral[i + 1, j]:
                v0, v1 = velocities[i], velocities[i + 1]
                t = -growth[i, j] / (growth[i + 1, j] - growth[i, j])
                speed = v0 + t * (v1 - v0)
                frequency = abs(roots[i, j].imag) + t * (abs(roots[i + 1, j].imag)
                                                         - abs(roots[i, j].imag))
                if refine:
                    speed, frequency = _refined(ae_at, v0, v1, roots[i, j], (speed, frequency))
                if best is None or speed < best[0]:
                    best = (float(speed), float(frequency))
                break
    return best if best is not None else (None, None)


def _refined(ae_at, v0, v1, root, linear):
    """The zero of the branch's growth in [v0, v1] (brentq), or ``linear`` when the branch
    does not change sign there when followed from v0 (a mode jump)."""
    growth = _branch_growth(ae_at, v0, root)
    try:
        speed = brentq(growth, v0, v1, xtol=1e-6)
    except ValueError:
        return linear
    reference = _branch_shape(ae_at, v0, root)
    return speed, abs(_pk_mode(ae_at(speed), speed, abs(root.imag), reference)[0].imag)


# --- k (V-g) -----------------------------------------------------------------------------------
def k_roots(ae: ModalAeroelastic, reduced_frequency: float):
    """V-g roots at reduced frequency k: (ω (rad/s), g, V (m/s), shapes) per root."""
    b = ae.reference_semichord
    # at fixed k: V = ω b / k, so Q(iω) = ω² Â(k) with
    # Â = −M_a + i (b/k) C_a(V=1) + (b/k)² K_a(V=1), C(k) the same for every ω.
    Ma, Ca, Ka = ae.aero(1.0, reduced_frequency / b)
    A_hat = -Ma + 1j * (b / reduced_frequency) * Ca + (b / reduced_frequency) ** 2 * Ka
    values, shapes = la.eig(ae.mass - A_hat, ae.stiffness)      # λ = (1 + ig)/ω²
    with np.errstate(invalid="ignore", divide="ignore"):      # Re λ <= 0: no real ω (NaN)
        omega = 1.0 / np.sqrt(np.where(values.real > 0, values.real, np.nan))
    g = values.imag / values.real
    return omega, g, omega * b / reduced_frequency, shapes


def k_sweep(ae: ModalAeroelastic, velocities, points: int = K_POINTS):
    """Branches of the V-g method over a k range covering ``velocities``: arrays
    (k, ω, g, V), each (points, m), tracked by MAC from high k (low V) down."""
    structural = np.sqrt(np.clip(np.diag(ae.stiffness) / np.diag(ae.mass), 0.0, None))
    b = ae.reference_semichord
    v_low = max(float(np.min(velocities)), 1e-3 * max(float(np.max(velocities)), 1.0))
    v_high = float(np.max(velocities))
    k_high = 2.0 * structural.max() * b / v_low
    k_low = 0.25 * structural[structural > 0].min() * b / v_high
    ks = np.geomspace(k_high, k_low, points)
    m = ae.mass.shape[0]
    omega, g, velocity = (np.zeros((points, m)) for _ in range(3))
    previous = None
    for i, k in enumerate(ks):
        w, gi, vi, shapes = k_roots(ae, k)
        order = np.argsort(w) if previous is None else modal.track(previous, shapes)
        omega[i], g[i], velocity[i] = w[order], gi[order], vi[order]
        previous = shapes[:, order]
    return ks, omega, g, velocity


def _k_crossing(ae, ks, omega, g):
    best = None
    for j in range(g.shape[1]):
        for i in range(len(ks) - 1):
            if g[i, j] <= GROWTH_TOLERANCE < g[i + 1, j]:
                k = brentq(lambda kk: _k_branch_g(ae, kk, omega[i, j]), ks[i + 1], ks[i],
                           xtol=1e-12)
                w, _, v = _k_branch(ae, k, omega[i, j])
                if best is None or v < best[0]:
                    best = (float(v), float(w))
                break
    return best if best is not None else (None, None)


def _k_branch(ae, k, near_frequency):
    w, gi, v, _ = k_roots(ae, k)
    j = int(np.argmin(np.abs(w - near_frequency)))
    return w[j], gi[j], v[j]


def _k_branch_g(ae, k, near_frequency):
    return _k_branch(ae, k, near_frequency)[1]


def _k_points(velocities, omega, g, velocity):
    """Exponents [g ω / 2, ω] of every branch interpolated at the requested airspeeds."""
    points = []
    for v in velocities:
        exponents = []
        for j in range(omega.shape[1]):
            finite = np.isfinite(velocity[:, j]) & np.isfinite(g[:, j])
            order = np.flatnonzero(finite)[np.argsort(velocity[finite, j])]
            vs = velocity[order, j]
            if vs.size and vs[0] <= v <= vs[-1]:
                w = np.interp(v, vs, omega[order, j])
                gj = np.interp(v, vs, g[order, j])
                exponents.append(complex(0.5 * gj * w, w))
        points.append(FlutterPoint(float(v), np.array(exponents, dtype=complex)))
    return tuple(points)


# --- rotors: the time-periodic system --------------------------------------------------------
def _periodic_points(model, velocities, speed, progress, integrator, options):
    """Exponents of the periodic system at each airspeed: the exact eigenvalues when the
    system is time-invariant (Ω = 0, or an isotropic rotor with no blade DOFs), else
    Floquet (``integrator``, default ``PERIODIC_INTEGRATOR``). Returns (points, "lti" or
    "floquet": the method used)."""
    from whirlmb.aero import aero_terms
    from whirlmb.stability.floquet import floquet
    points, periodic = [], False
    for v in progress(velocities):
        try:
            ps = system.periodic_system(model, speed, added=aero_terms(model, float(v), speed))
        except StructureError as exc:
            raise ModelError(model.path, exc.key, exc.reason) from None
        if ps.is_time_invariant(1e-12):
            exponents = modal.poles(*ps.averaged()).values
        else:
            exponents = floquet(ps, integrator or PERIODIC_INTEGRATOR, **options).exponents
            periodic = True
        points.append(FlutterPoint(float(v), np.sort_complex(exponents)))
    return tuple(points), "floquet" if periodic else "lti"


def _linear_crossing(points):
    """Lowest airspeed where the largest growth rate rises above round-off
    (``PERIODIC_TOLERANCE`` × the largest |γ|): the growth of the root that becomes
    unstable, continued to the previous airspeed by the nearest frequency, interpolated
    linearly to zero."""
    for a, b in zip(points[:-1], points[1:]):
        if not a.unstable and b.unstable:
            root = b.exponents[int(np.argmax(b.exponents.real))]
            before = a.exponents[int(np.argmin(np.abs(np.abs(a.exponents.imag) - abs(root.imag))))]
            growth = min(before.real, 0.0)
            t = -growth / (root.real - growth)
            frequency = abs(before.imag) + t * (abs(root.imag) - abs(before.imag))
            return float(a.velocity + t * (b.velocity - a.velocity)), float(frequency)
    return None, None


# --- the entry point ---------------------------------------------------------------------------
def run_flutter(model, velocities, speed: float | None = None, method: str | None = None,
                modes: int = DEFAULT_MODES, refine: bool = True, progress=None,
                integrator: str | None = None, **options) -> FlutterResult:
    """Flutter sweep over ``velocities`` (m/s).

    Without rotors: ``method`` "pk" (default) or "k" on ``modes`` structural modes;
    ``refine`` solves the growth's zero crossing (brentq) instead of interpolating linearly.

    With rotors, at rotor ``speed`` (rad/s; default the model's nominal rotor speed):

    * "pk" (default when N >= 3 identical blades make the multi-blade system exact): p-k
      with Theodorsen strips and the propeller terms on the Coleman system
      (:mod:`whirlmb.rotor_flutter`), ``modes`` branches; result ``transform`` "coleman";
    * "floquet" (default otherwise): the periodic system with QUASI-STEADY strips (C = 1)
      at each airspeed, Floquet with ``integrator`` and its ``options`` (e.g. ``steps``),
      exact eigenvalues when it is time-invariant (result method "lti"); the flutter speed
      is the linearly interpolated zero crossing of the largest growth rate.
    """
    if model.aero is None:
        raise ModelError(model.path, "aero", "the model has no [aero] table: flutter needs "
                                             "density, flow and strips")
    if method is not None and method not in METHODS:
        raise ModelError(model.path, "", f"unknown flutter method '{method}' "
                                         f"({', '.join(METHODS)})")
    velocities = np.asarray(velocities, dtype=float)
    progress = progress or (lambda iterable: iterable)
    if model.rotors:
        return _rotor_flutter(model, velocities, speed, method, modes, refine, progress,
                              integrator, options)
    method = method or "pk"
    if method == "floquet":
        raise ModelError(model.path, "", "method 'floquet' is for models with rotors "
                                         "(use pk or k)")
    ae = modal_aeroelastic(model, modes)
    if method == "pk":
        roots = pk_sweep(ae, velocities)
        points = tuple(FlutterPoint(float(v), r) for v, r in zip(velocities, roots))
        flutter_speed, frequency = first_crossing(lambda v: ae, velocities, roots, refine)
    else:
        ks, omega, g, velocity = k_sweep(ae, velocities)
        points = _k_points(velocities, omega, g, velocity)
        flutter_speed, frequency = _k_crossing(ae, ks, omega, g)
        if flutter_speed is not None and not (velocities.min() <= flutter_speed <= velocities.max()):
            flutter_speed = frequency = None
    return FlutterResult(model.name, method, points, flutter_speed, frequency, speed,
                         ae.mass.shape[0], tracked=(method == "pk"))


def _rotor_flutter(model, velocities, speed, method, modes, refine, progress, integrator,
                   options) -> FlutterResult:
    from whirlmb.rotor_flutter import pk_applies, run_rotor_pk
    speed = float(model.rotors[0].speed if speed is None else speed)
    if method == "k":
        raise ModelError(model.path, "", "method 'k' is not available with rotors "
                                         "(pk on the Coleman system, or floquet)")
    if method is None:
        method = "pk" if pk_applies(model, speed) else "floquet"
    if method == "pk":
        return run_rotor_pk(model, velocities, speed, modes, refine)
    points, used = _periodic_points(model, velocities, speed, progress, integrator, options)
    flutter_speed, frequency = _linear_crossing(points)
    return FlutterResult(model.name, used, points, flutter_speed, frequency, speed,
                         aerodynamics="quasi-steady")
