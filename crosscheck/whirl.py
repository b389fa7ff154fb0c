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
from dataclasses import dataclass

import numpy as np

from crosscheck.identify import dmd, lifted_snapshots
from crosscheck.perturbation import blade_pattern_perturbation, default_perturbation
from crosscheck.record import (
    SimulationRecord,
    finite_or_none,
    identification_channels,
    identify_halves,
    simulate_record,
)
from fem import modal
from fem import system as fem_system

SAMPLES_PER_PERIOD = 20  # samples per period of the fastest compared mode
PERIOD_ERROR = 1e-4  # target Newmark period error (ω h)² / 12 of the fastest mode


@dataclass(frozen=True)
class WhirlFrequencies(SimulationRecord):
    """Coupled-system frequencies (rad/s, inertial frame) seen in the stationary coordinates.

    ``simulated[i]`` is the identified frequency nearest to ``fe[i]`` (the FE poles' positive
    imaginary parts, ascending), ``growth[i]`` its identified ``Re γ`` (1/s; FE:
    ``fe_growth[i]``), ``uncertainty[i]`` the frequency spread between the two halves of the
    record. ``time`` and ``response`` hold the stationary coordinates ``labels``.
    """

    simulated: tuple[float, ...]
    fe: tuple[float, ...]
    growth: tuple[float, ...]
    fe_growth: tuple[float, ...]
    uncertainty: tuple[float, ...]

    @property
    def relative_errors(self) -> np.ndarray:
        """Relative frequency differences simulated / FE − 1."""
        return np.asarray(self.simulated) / np.asarray(self.fe) - 1.0

    def to_dict(self) -> dict:
        """JSON-ready: frequencies (rad/s), growth rates (1/s), non-finite ones as null."""

        def clean(values):
            return [finite_or_none(v) for v in values]

        return {
            "model": self.model,
            "command": "crosscheck-whirl",
            "speed": self.speed,
            "simulated": clean(self.simulated),
            "fe": clean(self.fe),
            "growth": clean(self.growth),
            "fe_growth": clean(self.fe_growth),
            "uncertainty": clean(self.uncertainty),
            **self.record_json(),
            "wall_time": self.wall_time,
        }


def fe_poles(model, speed: float, tolerance: float = 1e-9) -> np.ndarray:
    """Poles (1/s) of the time-invariant FE system at ``speed``; ValueError if the coupled
    system is periodic (anisotropic support or rotor: use :func:`run_crosscheck`)."""
    ps = fem_system.periodic_system(model, speed)
    if not ps.is_time_invariant(tolerance):
        raise ValueError(
            f"{model.name!r} at {speed} rad/s is time-periodic (anisotropic hub "
            "or rotor): whirl frequencies are not defined, use run_crosscheck"
        )
    return modal.poles(*ps.averaged()).values


def whirl_frequencies(
    model,
    speed: float,
    *,
    modes: int | None = None,
    step: float | None = None,
    duration: float | None = None,
    perturbation: dict | None = None,
    amplitude: float = 1e-3,
    solver: str | None = None,
    spectral_radius: float = 0.9,
    shear_factor: float = 1.0,
) -> WhirlFrequencies:
    """Whirl frequencies of ``model`` at ``speed`` (rad/s) from an Exudyn simulation against
    the FE poles.

    ``modes``: compare the lowest ``modes`` FE frequencies (default: all of them).
    Default ``step``: Newmark's period error ``(ω h)²/12`` = 1e-4 for the fastest compared
    mode (at most 1 ms); default ``duration``: 6 periods of the slowest. ``perturbation``
    defaults to :func:`crosscheck.perturbation.default_perturbation` with ``amplitude``.
    Default solver :func:`crosscheck.simulate.default_solver`: trapezoidal
    (non-dissipative) without beams, generalized-α with them.
    """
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
    if perturbation is None:
        perturbation = default_perturbation(model, amplitude)
    run = simulate_record(
        model,
        speed,
        perturbation=perturbation,
        step=step,
        duration=duration,
        solver=solver,
        spectral_radius=spectral_radius,
        shear_factor=shear_factor,
    )
    labels = run.labels
    names = set(run.system.stationary)
    columns = [i for i, label in enumerate(labels) if label.rsplit(".", 1)[0] in names]
    values = run.response[:, columns]
    stride = max(1, int(2.0 * math.pi / fast / SAMPLES_PER_PERIOD / step))

    def identify(part):
        ident = dmd(
            lifted_snapshots(part[::stride], 2, 2),
            2 * stride * step,
            max_rank=2 * len(upper) + 2 * len(columns),
            tolerance=1e-9,
        )
        keep = [i for i in ident.significant(1e-4) if ident.exponents[i].imag > 0]
        found = ident.exponents[keep]
        out = []
        for target in upper:
            if len(found) == 0:
                out.append(complex(math.nan, math.nan))
                continue
            out.append(found[int(np.argmin(np.abs(found.imag - target.imag)))])
        return np.array(out)

    whole, halves = identify_halves(values, identify)
    spread = np.max([np.abs(part.imag - whole.imag) for part in halves], axis=0)
    return WhirlFrequencies(
        **run.record(tuple(labels[i] for i in columns), values),
        simulated=tuple(whole.imag),
        fe=tuple(upper.imag),
        growth=tuple(whole.real),
        fe_growth=tuple(upper.real),
        uncertainty=tuple(spread),
    )


# --------------------------------------------------------------------------- multi-blade
@dataclass(frozen=True)
class MultiBladeModes(SimulationRecord):
    """Eigenvalues of an isotropic rotor–structure system in multi-blade coordinates.

    ``simulated`` (complex: 1/s + i rad/s): the significant modes identified by DMD of the
    simulated response with the blade coordinates turned into Coleman's multi-blade
    coordinates (collective, cyclic, differential; the stationary coordinates stay
    inertial) — a time-invariant system then, so no stroboscopic aliasing and no Ω
    ambiguity; ``reference``: for each, the nearest eigenvalue of the FE's Coleman model
    (``whirlmb.stability.coleman.coleman``, exact for an isotropic support and equal to
    Floquet modulo Ω); ``amplitudes``: relative RMS share; ``uncertainty``: the largest
    change of each identified eigenvalue between the two halves of the record. ``time`` and
    ``response`` hold the identification's channels (multi-blade coordinates) ``labels``.
    """

    simulated: np.ndarray
    reference: np.ndarray
    amplitudes: np.ndarray
    uncertainty: np.ndarray
    reference_exponents: np.ndarray

    @property
    def frequency_errors(self) -> np.ndarray:
        """Relative frequency differences simulated / reference − 1."""
        return self.simulated.imag / self.reference.imag - 1.0

    def to_dict(self) -> dict:
        """JSON-ready: eigenvalues as ``[Re (1/s), Im (rad/s)]`` pairs and the record."""

        def pairs(values):
            return [[float(v.real), float(v.imag)] for v in values]

        return {
            "model": self.model,
            "command": "crosscheck-multiblade",
            "speed": self.speed,
            "simulated": pairs(self.simulated),
            "reference": pairs(self.reference),
            "amplitudes": [float(a) for a in self.amplitudes],
            "uncertainty": [float(u) for u in self.uncertainty],
            **self.record_json(),
            "wall_time": self.wall_time,
        }


def coleman_reference(model, speed: float) -> np.ndarray:
    """Exponents of the FE Coleman model (ValueError unless the transform is exact)."""
    from whirlmb.stability.coleman import coleman

    result = coleman(fem_system.periodic_system(model, speed))
    if not result.exact:
        raise ValueError(
            f"{model.name!r} is not isotropic (Coleman periodicity "
            f"{result.periodicity:.1e}): use run_crosscheck"
        )
    return np.asarray(result.exponents)


def to_multiblade(labels, response, time, model, speed: float):
    """Blade coordinates ``rotor[k].tail`` → multi-blade coordinates ``rotor{slot}.tail``
    (the FE's Coleman basis: ``q_k = Σ_j w_j(ψ_k) y_j``, ``ψ_k = Ωt + 2πk/N``, solved for
    ``y`` at every time); other coordinates unchanged. Returns (labels, values)."""
    from whirlmb.stability.coleman import multiblade_slots, multiblade_weight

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
        slots = multiblade_slots(N)
        psi = speed * np.asarray(time)[:, None] + 2.0 * np.pi * np.arange(N)[None, :] / N
        W = np.empty((len(time), N, N))
        for j, (harmonic, kind) in enumerate(slots):
            for k in range(N):
                W[:, k, j] = multiblade_weight(harmonic, kind, psi[:, k], k)[0]
        q = np.stack([response[:, blades[k]] for k in range(N)], axis=1)
        y = np.linalg.solve(W, q[..., None])[..., 0]
        for j, (harmonic, kind) in enumerate(slots):
            out_labels.append(f"{rotor}{{{kind}{harmonic if harmonic else ''}}}.{tail}")
            out.append(y[:, j])
    return tuple(out_labels), np.column_stack(out)


def multiblade_modes(
    model,
    speed: float,
    *,
    step: float = 5e-4,
    duration: float | None = None,
    perturbation: dict | None = None,
    amplitude: float = 1e-2,
    solver: str | None = None,
    spectral_radius: float = 0.9,
    threshold: float = 1e-2,
    max_frequency: float | None = None,
    shear_factor: float = 1.0,
) -> MultiBladeModes:
    """Eigenvalues of an isotropic model at ``speed`` (rad/s) from an Exudyn simulation in
    multi-blade coordinates, against the FE's exact Coleman model.

    Channels: the rotor hubs' stationary coordinates and four nodes per flexible blade
    (translations, :func:`crosscheck.record.identification_channels`), blade ones turned into
    multi-blade coordinates; DMD of every step's sample (two lifted phases). Modes with
    ``Im γ > 0`` (and at most ``max_frequency``) above ``threshold`` of the strongest of
    them are listed, strongest first. Default ``perturbation``: the cantilever shape on the blades
    weighted ``1 + cos ψ_k`` (collective and cyclic modes, no differential one — which is
    nearly degenerate with the collective one). Default duration: 4 revolutions, ≥ 0.5 s.
    Default solver :func:`crosscheck.simulate.default_solver`.
    """
    speed = float(speed)
    reference = coleman_reference(model, speed)
    if duration is None:
        duration = max(0.5, 4.0 * 2.0 * math.pi / speed)
    if perturbation is None:
        N = model.rotors[0].blades
        perturbation = blade_pattern_perturbation(
            model, 1.0 + np.cos(2.0 * np.pi * np.arange(N) / N), amplitude
        )
    run = simulate_record(
        model,
        speed,
        perturbation=perturbation,
        step=step,
        duration=duration,
        solver=solver,
        spectral_radius=spectral_radius,
        shear_factor=shear_factor,
    )
    labels = run.labels
    hubs = {r.hub for r in model.rotors}
    columns = [
        i
        for i in identification_channels(run.system, labels)
        if labels[i].rsplit(".", 1)[0] in hubs or "[" in labels[i]
    ]
    labels, values = to_multiblade(
        tuple(labels[i] for i in columns), run.response[:, columns], run.history.time, model, speed
    )

    def identify(part):
        ident = dmd(lifted_snapshots(part, 2, 2), 2 * step, tolerance=1e-9)
        keep = [
            i
            for i in ident.significant(1e-6)
            if ident.exponents[i].imag > 1e-6
            and (max_frequency is None or ident.exponents[i].imag <= max_frequency)
        ]
        amplitudes = ident.amplitudes[keep] / np.max(ident.amplitudes[keep])
        strong = amplitudes > threshold
        return ident.exponents[keep][strong], amplitudes[strong]

    (found, amplitudes), parts = identify_halves(values, identify)
    halves = [part[0] for part in parts]
    spread = np.array(
        [max(np.min(np.abs(h - g)) if len(h) else math.inf for h in halves) for g in found]
    )
    upper = reference[reference.imag > 0]
    nearest = np.array([upper[int(np.argmin(np.abs(upper - g)))] for g in found])
    return MultiBladeModes(
        **run.record(labels, values),
        simulated=found,
        reference=nearest,
        amplitudes=amplitudes,
        uncertainty=spread,
        reference_exponents=reference,
    )
