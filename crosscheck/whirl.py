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


# --------------------------------------------------------------------------- multi-blade
@dataclass(frozen=True)
class MultiBladeModes:
    """Eigenvalues of an isotropic rotor–structure system in multi-blade coordinates.

    ``simulated`` (complex: 1/s + i rad/s): the significant modes identified by DMD of the
    simulated response with the blade coordinates turned into Coleman's multi-blade
    coordinates (collective, cyclic, differential; the stationary coordinates stay
    inertial) — a time-invariant system then, so no stroboscopic aliasing and no Ω
    ambiguity; ``reference``: for each, the nearest eigenvalue of the FE's Coleman model
    (``whirlmb.stability.coleman.coleman``, exact for an isotropic support and equal to
    Floquet modulo Ω); ``amplitudes``: relative RMS share; ``uncertainty``: the largest
    change of each identified eigenvalue between the two halves of the record.
    """
    model: str
    speed: float
    simulated: np.ndarray
    reference: np.ndarray
    amplitudes: np.ndarray
    uncertainty: np.ndarray
    reference_exponents: np.ndarray
    exudyn_version: str
    solver: str
    step: float
    duration: float
    labels: tuple[str, ...]
    time: np.ndarray = field(repr=False)
    response: np.ndarray = field(repr=False)
    wall_time: float = 0.0

    @property
    def frequency_errors(self) -> np.ndarray:
        """Relative frequency differences simulated / reference − 1."""
        return self.simulated.imag / self.reference.imag - 1.0

    def to_dict(self) -> dict:
        def pairs(values):
            return [[float(v.real), float(v.imag)] for v in values]
        return {"model": self.model, "command": "crosscheck-multiblade", "speed": self.speed,
                "simulated": pairs(self.simulated), "reference": pairs(self.reference),
                "amplitudes": [float(a) for a in self.amplitudes],
                "uncertainty": [float(u) for u in self.uncertainty],
                "exudyn_version": self.exudyn_version, "solver": self.solver,
                "step": self.step, "duration": self.duration, "wall_time": self.wall_time}


def coleman_reference(model, speed: float) -> np.ndarray:
    """Exponents of the FE Coleman model (ValueError unless the transform is exact)."""
    from whirlmb.stability.coleman import coleman
    result = coleman(fem_system.periodic_system(model, speed))
    if not result.exact:
        raise ValueError(f"{model.name!r} is not isotropic (Coleman periodicity "
                         f"{result.periodicity:.1e}): use run_crosscheck")
    return np.asarray(result.exponents)


def to_multiblade(labels, response, time, model, speed: float):
    """Blade coordinates ``rotor[k].tail`` → multi-blade coordinates ``rotor{slot}.tail``
    (the FE's Coleman basis: ``q_k = Σ_j w_j(ψ_k) y_j``, ``ψ_k = Ωt + 2πk/N``, solved for
    ``y`` at every time); other coordinates unchanged. Returns (labels, values)."""
    from whirlmb.stability.coleman import _multiblade_slots, _weight
    out_labels, out = [], []
    groups = {}
    for i, label in enumerate(labels):
        if "[" not in label:
            out_labels.append(label)
            out.append(response[:, i])
            continue
        rotor, rest = label.split("[", 1)
        number, tail = rest.split("].", 1)
        groups.setdefault((rotor, tail), {})[int(number) - 1] = i
    for (rotor, tail), blades in groups.items():
        N = next(r.blades for r in model.rotors if r.name == rotor)
        if sorted(blades) != list(range(N)):
            raise ValueError(f"multi-blade coordinates need '{tail}' on all {N} blades")
        slots = _multiblade_slots(N)
        psi = speed * np.asarray(time)[:, None] + 2.0 * np.pi * np.arange(N)[None, :] / N
        W = np.empty((len(time), N, N))
        for j, (harmonic, kind) in enumerate(slots):
            for k in range(N):
                W[:, k, j] = _weight(harmonic, kind, psi[:, k], k)[0]
        q = np.stack([response[:, blades[k]] for k in range(N)], axis=1)
        y = np.linalg.solve(W, q[..., None])[..., 0]
        for j, (harmonic, kind) in enumerate(slots):
            out_labels.append(f"{rotor}{{{kind}{harmonic if harmonic else ''}}}.{tail}")
            out.append(y[:, j])
    return tuple(out_labels), np.column_stack(out)


def blade_pattern_perturbation(model, weights, amplitude: float = 1e-2,
                               rotor: int = 0) -> dict[str, float]:
    """:func:`crosscheck.compare.cantilever_perturbation` on every blade ``k`` of a flexible
    rotor scaled by ``weights[k]`` (e.g. ``1 + cos ψ_k``: collective and cyclic modes only)."""
    from crosscheck.compare import cantilever_perturbation
    r = model.rotors[rotor]
    base = cantilever_perturbation(model, rotor, amplitude)
    prefix = f"{r.name}[1]."
    out = {}
    for k, w in enumerate(weights):
        if w == 0.0:
            continue
        for label, value in base.items():
            out[f"{r.name}[{k + 1}]." + label[len(prefix):]] = float(w) * value
    return out


def multiblade_modes(model, speed: float, *, step: float = 5e-4,
                     duration: float | None = None, perturbation: dict | None = None,
                     amplitude: float = 1e-2, solver: str | None = None,
                     spectral_radius: float = 0.9, threshold: float = 1e-2,
                     max_frequency: float | None = None,
                     shear_factor: float = 1.0) -> MultiBladeModes:
    """Eigenvalues of an isotropic model at ``speed`` (rad/s) from an Exudyn simulation in
    multi-blade coordinates, against the FE's exact Coleman model.

    Channels: the rotor hubs' stationary coordinates and four nodes per flexible blade
    (translations, :func:`crosscheck.compare._channels`), blade ones turned into
    multi-blade coordinates; DMD of every step's sample (two lifted phases). Modes with
    ``Im γ > 0`` (and at most ``max_frequency``) above ``threshold`` of the strongest of
    them are listed, strongest first. Default ``perturbation``: the cantilever shape on the blades
    weighted ``1 + cos ψ_k`` (collective and cyclic modes, no differential one — which is
    nearly degenerate with the collective one). Default duration: 4 revolutions, ≥ 0.5 s.
    """
    from crosscheck.compare import _channels
    speed = float(speed)
    reference = coleman_reference(model, speed)
    if duration is None:
        duration = max(0.5, 4.0 * 2.0 * math.pi / speed)
    if solver is None:
        solver = "generalized-alpha" if any(r.beams for r in model.rotors) or model.beams \
            else "trapezoidal"
    if perturbation is None:
        N = model.rotors[0].blades
        perturbation = blade_pattern_perturbation(
            model, 1.0 + np.cos(2.0 * np.pi * np.arange(N) / N), amplitude)
    system = build(model, speed, perturbation=perturbation, shear_factor=shear_factor)
    history = simulate(system, duration + 0.5 * step, step, solver=solver,
                       spectral_radius=spectral_radius)
    labels, response = coordinates(system, history)
    hubs = {r.hub for r in model.rotors}
    columns = [i for i in _channels(system, labels)
               if labels[i].rsplit(".", 1)[0] in hubs or "[" in labels[i]]
    labels, values = to_multiblade(tuple(labels[i] for i in columns), response[:, columns],
                                   history.time, model, speed)

    def identify(part):
        ident = dmd(lifted_snapshots(part, 2, 2), 2 * step, tolerance=1e-9)
        keep = [i for i in ident.significant(1e-6) if ident.exponents[i].imag > 1e-6
                and (max_frequency is None or ident.exponents[i].imag <= max_frequency)]
        amplitudes = ident.amplitudes[keep] / np.max(ident.amplitudes[keep])
        strong = amplitudes > threshold
        return ident.exponents[keep][strong], amplitudes[strong]

    found, amplitudes = identify(values)
    half = len(values) // 2
    halves = [identify(values[:half])[0], identify(values[half:])[0]]
    spread = np.array([max(np.min(np.abs(h - g)) if len(h) else math.inf for h in halves)
                       for g in found])
    upper = reference[reference.imag > 0]
    nearest = np.array([upper[int(np.argmin(np.abs(upper - g)))] for g in found])
    return MultiBladeModes(model.name, speed, found, nearest, amplitudes, spread, reference,
                           system.exudyn_version, solver, float(step), float(duration),
                           labels, history.time, values, history.wall_time)
