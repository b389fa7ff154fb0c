"""Whirl frequencies of the stationary structure: Exudyn against the FE model.

A rotor of ``N ≥ 3`` identical blades on an isotropic support is time-invariant seen from
the inertial frame, so the stationary coordinates (hub translations and tilts) of the
simulated response are sums of damped sinusoids at the coupled system's eigenvalues —
*without* the ``Ω`` ambiguity of a Floquet exponent. :func:`whirl_frequencies` simulates
the model (full or partial coupling, rigid or flexible blades), identifies those
eigenvalues by DMD of the stationary coordinates and compares them with the poles of the
FE system (``periodic_system(model, Ω)``, which is then time-invariant: its averaged
matrices are exact).

Units: s, rad/s, 1/s. Nothing is printed; no window opens.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from crosscheck.builder import build
from crosscheck.identify import dmd, lifted_snapshots
from crosscheck.simulate import coordinates, simulate
from fem import modal
from fem import system as fem_system

SAMPLES_PER_PERIOD = 20       # samples per period of the fastest compared mode
PERIOD_ERROR = 1e-4           # target Newmark period error (ω h)² / 12 of the fastest mode


@dataclass(frozen=True)
class WhirlFrequencies:
    """Coupled-system frequencies (rad/s, inertial frame) seen in the stationary coordinates.

    ``simulated[i]`` is the identified frequency nearest to ``fe[i]`` (the FE poles' positive
    imaginary parts, ascending), ``growth[i]`` its identified ``Re γ`` (1/s; FE:
    ``fe_growth[i]``), ``uncertainty[i]`` the frequency spread between the two halves of the
    record. ``time`` and ``response`` hold the stationary coordinates ``labels``.
    """
    model: str
    speed: float
    simulated: tuple[float, ...]
    fe: tuple[float, ...]
    growth: tuple[float, ...]
    fe_growth: tuple[float, ...]
    uncertainty: tuple[float, ...]
    exudyn_version: str
    solver: str
    step: float
    duration: float
    labels: tuple[str, ...]
    time: np.ndarray = field(repr=False)
    response: np.ndarray = field(repr=False)
    wall_time: float = 0.0

    @property
    def relative_errors(self) -> np.ndarray:
        return np.asarray(self.simulated) / np.asarray(self.fe) - 1.0

    def to_dict(self) -> dict:
        def clean(values):
            return [float(v) if math.isfinite(v) else None for v in values]
        return {"model": self.model, "command": "crosscheck-whirl", "speed": self.speed,
                "simulated": clean(self.simulated), "fe": clean(self.fe),
                "growth": clean(self.growth), "fe_growth": clean(self.fe_growth),
                "uncertainty": clean(self.uncertainty), "exudyn_version": self.exudyn_version,
                "solver": self.solver, "step": self.step, "duration": self.duration,
                "wall_time": self.wall_time}


def fe_poles(model, speed: float, tolerance: float = 1e-9) -> np.ndarray:
    """Poles (1/s) of the time-invariant FE system at ``speed``; ValueError if the coupled
    system is periodic (anisotropic support or rotor: use :func:`run_crosscheck`)."""
    ps = fem_system.periodic_system(model, speed)
    if not ps.is_time_invariant(tolerance):
        raise ValueError(f"{model.name!r} at {speed} rad/s is time-periodic (anisotropic hub "
                         "or rotor): whirl frequencies are not defined, use run_crosscheck")
    return modal.poles(*ps.averaged()).values


def whirl_frequencies(model, speed: float, *, modes: int | None = None,
                      step: float | None = None, duration: float | None = None,
                      perturbation: dict | None = None, amplitude: float = 1e-3,
                      solver: str | None = None, spectral_radius: float = 0.9,
                      shear_factor: float = 1.0) -> WhirlFrequencies:
    """Whirl frequencies of ``model`` at ``speed`` (rad/s) from an Exudyn simulation against
    the FE poles.

    ``modes``: compare the lowest ``modes`` FE frequencies (default: all of them).
    Default ``step``: Newmark's period error ``(ω h)²/12`` = 1e-4 for the fastest compared
    mode (at most 1 ms); default ``duration``: 6 periods of the slowest. ``perturbation``
    defaults to :func:`crosscheck.compare.default_perturbation` with ``amplitude``.
    Solver: trapezoidal (non-dissipative) for rigid blades, generalized-α otherwise.
    """
    from crosscheck.compare import default_perturbation
    speed = float(speed)
    poles = fe_poles(model, speed)
    upper = poles[poles.imag > 1e-9]
    upper = upper[np.argsort(upper.imag)]
    if modes is not None:
        upper = upper[:modes]
    fast, slow = float(upper.imag[-1]), float(upper.imag[0])
    if step is None:
        step = min(1e-3, math.sqrt(12.0 * PERIOD_ERROR) / fast)
    if duration is None:
        duration = 6.0 * 2.0 * math.pi / slow
    if solver is None:
        solver = "generalized-alpha" if any(r.beams for r in model.rotors) or model.beams \
            else "trapezoidal"
    if perturbation is None:
        perturbation = default_perturbation(model, amplitude)
    system = build(model, speed, perturbation=perturbation, shear_factor=shear_factor)
    history = simulate(system, duration + 0.5 * step, step, solver=solver,
                       spectral_radius=spectral_radius)
    labels, response = coordinates(system, history)
    names = set(system.stationary)
    columns = [i for i, label in enumerate(labels) if label.rsplit(".", 1)[0] in names]
    values = response[:, columns]
    stride = max(1, int(2.0 * math.pi / fast / SAMPLES_PER_PERIOD / step))

    def identify(part):
        ident = dmd(lifted_snapshots(part[::stride], 2, 2), 2 * stride * step,
                    max_rank=2 * len(upper) + 2 * len(columns), tolerance=1e-9)
        keep = [i for i in ident.significant(1e-4) if ident.exponents[i].imag > 0]
        found = ident.exponents[keep]
        out = []
        for target in upper:
            if len(found) == 0:
                out.append(complex(math.nan, math.nan))
                continue
            out.append(found[int(np.argmin(np.abs(found.imag - target.imag)))])
        return np.array(out)

    whole = identify(values)
    half = len(values) // 2
    spread = np.max([np.abs(identify(part).imag - whole.imag)
                     for part in (values[:half], values[half:])], axis=0)
    return WhirlFrequencies(
        model.name, speed, tuple(whole.imag), tuple(upper.imag), tuple(whole.real),
        tuple(upper.real), tuple(spread), system.exudyn_version, solver, float(step),
        float(duration), tuple(labels[i] for i in columns), history.time, values,
        history.wall_time)
