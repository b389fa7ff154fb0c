"""Campbell diagrams: modes tracked across a speed sweep by MAC (thesis eq. 2.16).

At each speed the modes (one of each conjugate pair, ``Im s > 0``) are matched to those of
the previous speed by maximising the total MAC (``scipy.optimize.linear_sum_assignment``
in :func:`fem.modal.track`). Whirl direction, where the rotor has a hub that moves in its
plane: forward (``FW``) when the hub orbit turns with the rotor, backward (``BW``) against.
Speeds in rad/s, frequencies in Hz, growth rates in 1/s.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np

from fem import modal, system
from fem.assembly import StructureError
from whirlmb.analysis import _counter, _distinct_blades, model_digest, structure_error
from whirlmb.model import Model
from whirlmb.sweep import Codec, run_sweep


@dataclass(frozen=True)
class CampbellResult:
    """Tracked modes: arrays (speeds × modes); ``whirl`` holds "FW", "BW" or "" per mode
    at each speed."""
    model: str
    method: str
    speeds: np.ndarray
    frequency_hz: np.ndarray
    growth: np.ndarray
    damping_ratio: np.ndarray
    whirl: tuple

    def to_dict(self) -> dict:
        return {"model": self.model, "command": "campbell", "method": self.method,
                "speeds": [float(s) for s in self.speeds],
                "modes": [{"frequency_hz": [float(f) for f in self.frequency_hz[:, m]],
                           "growth": [float(g) for g in self.growth[:, m]],
                           "damping_ratio": [float(z) for z in self.damping_ratio[:, m]],
                           "whirl": [w[m] for w in self.whirl]}
                          for m in range(self.frequency_hz.shape[1])]}

    def plot(self, path=None, **options):
        from whirlmb.plots import campbell_plot
        return campbell_plot(self, path, **options)


def _modes_at(model: Model, speed: float, method: str):
    """(poles, shapes, stationary labels or "" for blade coordinates) of the upper
    half-plane modes at one speed."""
    if method == "lti" and all(system.hub_is_fixed(model, r) for r in model.rotors) and model.rotors:
        blocks = [system.fixed_hub_system(model, i, b) for i, b in _distinct_blades(model)]
        values, shapes, labels = [], [], []
        size = sum(len(b.labels) for b in blocks)
        offset = 0
        for b in blocks:
            p = b.poles(speed)
            padded = np.zeros((size, p.values.size), dtype=complex)
            padded[offset:offset + len(b.labels)] = p.shapes
            values.append(p.values)
            shapes.append(padded)
            labels += [""] * len(b.labels)
            offset += len(b.labels)
        values, shapes = np.concatenate(values), np.hstack(shapes)
    elif method == "lti":
        ps = system.periodic_system(model, speed)
        p = modal.poles(*ps.averaged())
        values, shapes, labels = p.values, p.shapes, _stationary_labels(ps)
    elif method == "floquet":
        from whirlmb.stability.floquet import floquet
        ps = system.periodic_system(model, speed)
        result = floquet(ps)
        values, shapes, labels = result.exponents, result.eigenvectors[:ps.size], _stationary_labels(ps)
    elif method == "coleman":
        from whirlmb.stability.coleman import coleman
        ps = system.periodic_system(model, speed)
        try:
            transformed = coleman(ps)
        except ValueError as exc:
            raise StructureError("rotors", str(exc)) from None
        p = modal.poles(transformed.mass, transformed.damping, transformed.stiffness)
        values, shapes, labels = p.values, p.shapes, _stationary_labels(ps)
    else:
        raise StructureError("", f"Campbell diagrams support methods 'lti', 'coleman' and "
                                 f"'floquet', not '{method}'")
    upper = values.imag > 1e-9 * max(np.max(np.abs(values)), 1.0)
    return values[upper], shapes[:, upper], labels


def _stationary_labels(ps) -> list[str]:
    return [label if r < 0 else "" for label, r in zip(ps.labels, ps.rotor_of)]


def _whirl(shapes, labels, axis) -> list[str]:
    """FW/BW from the orbit of the first stationary node with both in-plane translations."""
    a = np.asarray(axis, dtype=float)
    index = {label: i for i, label in enumerate(labels)}
    for label in labels:
        if not label:
            continue
        node, dof = label.rsplit(".", 1)
        if dof == "x" and f"{node}.y" in index:
            x, y = shapes[index[label]], shapes[index[f"{node}.y"]]
            z = shapes[index[f"{node}.z"]] if f"{node}.z" in index else np.zeros_like(x)
            u = np.stack([x, y, z])
            # orbit normal of Re(u e^{iωt}): Re(u) × Im(u) · axis, with ω > 0
            normal = np.cross(u.real.T, u.imag.T) @ a
            size = np.sum(np.abs(u) ** 2, axis=0)
            return ["" if s < 1e-12 * np.max(size) else ("BW" if n > 0 else "FW")
                    for n, s in zip(normal, size)]
    return [""] * shapes.shape[1]


def run_campbell(model: Model, speeds, method: str = "lti", count: int | None = None,
                 progress=None, *, workers: int | None = None, scheduler=None, journal=None,
                 resume: bool = False) -> CampbellResult:
    """Track the lowest ``count`` modes (default 8) over ``speeds`` (rad/s).

    The modes at each speed are independent points (:func:`whirlmb.sweep.run_sweep`:
    ``workers``, ``scheduler``, ``journal``, ``resume``); the tracking runs afterwards.
    """
    count = count or 8
    axis = model.rotors[0].axis if model.rotors else (0.0, 0.0, 1.0)
    frequency, growth, damping, whirl = [], [], [], []
    previous = None
    speeds = [float(s) for s in speeds]
    signature = {"command": "campbell", "model": model_digest(model), "method": method}
    try:
        with _counter(progress, len(speeds)) as report:
            points = run_sweep(partial(modes_at, model, method), speeds, workers=workers,
                               scheduler=scheduler, journal=journal, resume=resume,
                               signature=signature, codec=MODES_CODEC, progress=report)
    except StructureError as exc:
        raise structure_error(model, exc) from None
    for values, shapes, labels in points:
        if previous is None:
            order = np.argsort(np.abs(values.imag))[:count]
        else:
            order = modal.track(previous, shapes)
        values, shapes = values[order], shapes[:, order]
        previous = shapes
        poles = modal.Poles(values, shapes)
        frequency.append(poles.frequency_hz)
        growth.append(values.real)
        damping.append(poles.damping_ratio)
        whirl.append(tuple(_whirl(shapes, labels, axis)))
    return CampbellResult(model.name, method, np.asarray(speeds, dtype=float), np.array(frequency),
                          np.array(growth), np.array(damping), tuple(whirl))


def modes_at(model: Model, method: str, speed: float):
    """:func:`_modes_at` as a picklable sweep task."""
    return _modes_at(model, speed, method)


def _encode_modes(point) -> dict:
    values, shapes, labels = point
    return {"values": [values.real.tolist(), values.imag.tolist()],
            "shapes": [shapes.real.tolist(), shapes.imag.tolist()], "labels": list(labels)}


def _decode_modes(d: dict):
    def complex_array(parts):
        return np.array(parts[0], dtype=float) + 1j * np.array(parts[1], dtype=float)
    shapes = complex_array(d["shapes"]).reshape(len(d["labels"]), -1)
    return complex_array(d["values"]), shapes, list(d["labels"])


MODES_CODEC = Codec(_encode_modes, _decode_modes)
