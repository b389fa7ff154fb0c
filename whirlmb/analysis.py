"""Analyses on a model: each ``run_…`` returns a result dataclass with ``to_dict()`` (JSON).

Units: speeds in rad/s, exponents ``[Re γ, Im γ]`` in 1/s and rad/s, frequencies in Hz.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem import modal, system
from fem.assembly import StructureError
from whirlmb.errors import ModelError
from whirlmb.model import Model


def structure_error(model: Model, exc: StructureError) -> ModelError:
    """The model-file error for a structure that cannot be analysed."""
    return ModelError(model.path, exc.key, exc.reason)


@dataclass(frozen=True)
class ModesResult:
    """Undamped modes of the structure at rest (rotors standing, blades at their azimuths)."""
    model: str
    frequency_hz: np.ndarray
    shapes: np.ndarray
    labels: tuple[str, ...]

    def to_dict(self) -> dict:
        return {"model": self.model, "command": "modes",
                "frequency_hz": [float(f) for f in self.frequency_hz]}


@dataclass(frozen=True)
class StabilityPoint:
    """Characteristic exponents (1/s, rad/s) at one spin speed (rad/s)."""
    speed: float
    exponents: np.ndarray

    @property
    def frequency_hz(self) -> np.ndarray:
        return np.abs(self.exponents.imag) / (2.0 * np.pi)

    @property
    def damping_ratio(self) -> np.ndarray:
        return modal.Poles(self.exponents, np.zeros((0, self.exponents.size))).damping_ratio

    @property
    def max_growth(self) -> float:
        return float(np.max(self.exponents.real))

    def to_dict(self) -> dict:
        return {"speed": self.speed,
                "exponents": [[float(g.real), float(g.imag)] for g in self.exponents],
                "frequency_hz": [float(f) for f in self.frequency_hz],
                "damping_ratio": [float(z) for z in self.damping_ratio],
                "max_growth": self.max_growth}


@dataclass(frozen=True)
class StabilityResult:
    """Exponents over a sweep of spin speeds."""
    model: str
    method: str
    points: tuple[StabilityPoint, ...]
    integrator: str | None = None

    @property
    def speeds(self) -> np.ndarray:
        return np.array([p.speed for p in self.points])

    @property
    def max_growth(self) -> np.ndarray:
        return np.array([p.max_growth for p in self.points])

    def to_dict(self) -> dict:
        return {"model": self.model, "command": "stability", "method": self.method,
                "integrator": self.integrator, "speeds": [float(s) for s in self.speeds],
                "points": [p.to_dict() for p in self.points]}


def run_modes(model: Model, count: int | None = None) -> ModesResult:
    """Undamped modes of the structure at rest (Hz)."""
    try:
        rest = system.rest_system(model)
    except StructureError as exc:
        raise structure_error(model, exc) from None
    modes = rest.modes(count)
    return ModesResult(model.name, modes.frequency_hz, modes.shapes, rest.labels)


def run_lti(model: Model, speeds, progress=None) -> StabilityResult:
    """Time-invariant stability over ``speeds`` (rad/s).

    A model without rotors: the poles of the structure (speed-independent). A rotor on a
    fully supported hub: its blade in the rotating frame with Coriolis, centrifugal
    softening and geometric stiffness (exact, the system is time-invariant). A rotor on a
    moving hub needs the coupled periodic system and is refused with a clear message.
    """
    progress = progress or (lambda iterable: iterable)
    try:
        if not model.rotors:
            rest = system.rest_system(model)
            points = [StabilityPoint(float(s), rest.poles().values) for s in progress(speeds)]
        else:
            blades = [system.fixed_hub_system(model, i, b) for i, b in _distinct_blades(model)]
            points = [StabilityPoint(float(s), _all_poles(blades, s)) for s in progress(speeds)]
    except StructureError as exc:
        raise structure_error(model, exc) from None
    return StabilityResult(model.name, "lti", tuple(points))


def _distinct_blades(model: Model):
    """(rotor index, blade index) of every blade whose root data differ from blade 0's."""
    for i, rotor in enumerate(model.rotors):
        seen = []
        for b in range(rotor.blades):
            data = tuple((root.k[b], root.c[b]) for root in rotor.roots)
            if data not in seen:
                seen.append(data)
                yield i, b


def _all_poles(blade_systems, speed) -> np.ndarray:
    values = np.concatenate([b.poles(speed).values for b in blade_systems])
    return values[np.lexsort((values.real, np.round(np.abs(values.imag), 9)))]
