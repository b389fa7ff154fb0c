"""Analyses on a model: each ``run_…`` returns a result dataclass with ``to_dict()`` (JSON).

Units: speeds in rad/s, exponents ``[Re γ, Im γ]`` in 1/s and rad/s, frequencies in Hz.
"""

from __future__ import annotations

import hashlib
from contextlib import contextmanager
from dataclasses import dataclass, replace
from functools import partial

import numpy as np

from fem import modal, system
from fem.assembly import StructureError
from fem.threads import single_blas_thread
from whirlmb.errors import ModelError, model_errors
from whirlmb.model import Model
from whirlmb.sweep import Codec, run_sweep

UNSTABLE_TOLERANCE = modal.UNSTABLE_TOLERANCE  # the one definition, re-exported


@dataclass(frozen=True)
class ModesResult:
    """Undamped modes of the structure at rest (rotors standing, blades at their azimuths)."""

    model: str
    frequency_hz: np.ndarray
    shapes: np.ndarray
    labels: tuple[str, ...]

    def to_dict(self) -> dict:
        return {
            "model": self.model,
            "command": "modes",
            "frequency_hz": [float(f) for f in self.frequency_hz],
        }


@dataclass(frozen=True)
class StabilityPoint(modal.ExponentSummary):
    """Characteristic exponents (1/s, rad/s) at one spin speed (rad/s).

    ``checks`` holds the method's self-checks for the JSON (e.g. ``liouville_error`` of a
    Floquet result, ``exact`` of an averaged LTI or Coleman result). ``unstable`` (largest
    growth rate positive beyond round-off) and ``unstable_mask`` (per exponent) are those of
    :class:`fem.modal.ExponentSummary`.
    """

    speed: float
    exponents: np.ndarray
    checks: tuple = ()
    multipliers: np.ndarray | None = None  # Floquet only, aligned with exponents
    harmonics: np.ndarray | None = None  # Floquet only: harmonic numbers k
    participation: np.ndarray | None = None  # Floquet only: (exponents, harmonics)
    rayleigh: np.ndarray | None = None  # Floquet only: mode frequency estimate (rad/s)

    def to_dict(self) -> dict:
        return {
            "speed": self.speed,
            "exponents": [[float(g.real), float(g.imag)] for g in self.exponents],
            "frequency_hz": [float(f) for f in self.frequency_hz],
            "damping_ratio": [float(z) for z in self.damping_ratio],
            "max_growth": self.max_growth,
            **dict(self.checks),
        }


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

    @property
    def unstable(self) -> np.ndarray:
        """Per speed: unstable beyond round-off (see :attr:`StabilityPoint.unstable`)."""
        return np.array([p.unstable for p in self.points], dtype=bool)

    def plot(self, path=None, **options):
        """Growth rates and frequencies against speed (:func:`whirlmb.plots.stability_plot`)."""
        from whirlmb.plots import stability_plot

        return stability_plot(self, path, **options)

    def to_dict(self) -> dict:
        return {
            "model": self.model,
            "command": "stability",
            "method": self.method,
            "integrator": self.integrator,
            "speeds": [float(s) for s in self.speeds],
            "points": [p.to_dict() for p in self.points],
        }


@single_blas_thread()
def run_modes(model: Model, count: int | None = None) -> ModesResult:
    """Undamped modes of the structure at rest (Hz)."""
    with model_errors(model):
        rest = system.rest_system(model)
    modes = rest.modes(count)
    return ModesResult(model.name, modes.frequency_hz, modes.shapes, rest.labels)


METHODS = ("floquet", "lti", "coleman")


@single_blas_thread()
def run_stability(
    model: Model,
    speeds,
    method: str = "floquet",
    integrator: str | None = None,
    progress=None,
    *,
    workers: int | None = None,
    scheduler=None,
    journal=None,
    resume: bool = False,
    reduction=None,
    **options,
) -> StabilityResult:
    """Stability over ``speeds`` (rad/s) by ``method``:

    * ``lti`` — a rotor on a fully supported hub: its blades in the rotating frame (exact);
      otherwise the time-averaged coupled system, with ``exact`` false when the system is
      really periodic (a first look, not a verdict).
    * ``coleman`` — multi-blade coordinates, then LTI (exact for identical blades, N ≥ 3;
      averaged and flagged otherwise).
    * ``floquet`` — monodromy of the coupled periodic system (``integrator`` and its
      ``options`` passed on), with the Liouville self-check. The result names the
      integrator by its registry name (an alias such as ``newmark-v2`` is resolved; the
      sweep journal's signature keeps the name as given, so old journals resume).

    The speeds of the coupled system are independent points run by :func:`whirlmb.sweep.
    run_sweep`: ``workers`` processes or a Dask ``scheduler``, finished points appended to
    ``journal`` (JSON lines), ``resume`` skipping those already there. ``reduction`` — a
    :class:`fem.reduction.Reduction` (default: the model's ``[reduction]`` table, if any)
    reduces each periodic system to modal coordinates and adds ``reduction_error``.
    """
    from whirlmb.stability.integrators import registry_name

    if method not in METHODS:
        raise ModelError(model.path, "", f"unknown method '{method}'")
    reduction = reduction if reduction is not None else getattr(model, "reduction", None)
    with model_errors(model):
        if method == "lti" and all(system.hub_is_fixed(model, r) for r in model.rotors):
            points = _fixed_hub_points(model, speeds, progress or (lambda iterable: iterable))
        else:
            task = partial(stability_point, model, method, integrator, reduction, options)
            signature = {
                "command": "stability",
                "model": model_digest(model),
                "method": method,
                "integrator": integrator,
                "options": options,
                "reduction": None if reduction is None else reduction.to_dict(),
            }
            with _counter(progress, len(speeds)) as report:
                points = run_sweep(
                    task,
                    [float(s) for s in speeds],
                    workers=workers,
                    scheduler=scheduler,
                    journal=journal,
                    resume=resume,
                    signature=signature,
                    codec=POINT_CODEC,
                    progress=report,
                )
    return StabilityResult(
        model.name,
        method,
        tuple(points),
        registry_name(integrator) if method == "floquet" else None,
    )


def model_digest(model: Model) -> str:
    """The model's name and a digest of its content (not its path): a sweep journal is only
    resumed for the same model."""
    content = repr(replace(model, path=""))
    return f"{model.name}:{hashlib.sha256(content.encode()).hexdigest()[:16]}"


def stability_point(
    model: Model, method: str, integrator, reduction, options, speed: float
) -> StabilityPoint:
    """One point of :func:`run_stability` (a picklable task for the sweep executors)."""
    analyse = {"lti": _averaged_point, "coleman": _coleman_point, "floquet": _floquet_point}[method]
    ps = system.periodic_system(model, speed)
    if reduction is None:
        return analyse(ps, speed, integrator, options)
    from fem.reduction import reduce_system

    reduced = reduce_system(ps, reduction)
    point = analyse(reduced.system, speed, integrator, options)
    return replace(
        point,
        checks=point.checks
        + (("reduction_error", reduced.error), ("reduced_size", reduced.system.size)),
    )


@contextmanager
def _counter(progress, total: int):
    """A ``report(count)`` callback advancing the iterable wrapper ``progress`` (a tqdm bar
    on a terminal)."""
    if progress is None:
        yield None
        return
    ticks = iter(progress(range(total)))
    seen = [0]

    def report(count):
        while seen[0] < count:
            next(ticks, None)
            seen[0] += 1

    try:
        yield report
    finally:
        for _ in ticks:
            pass


def _encode_point(p: StabilityPoint) -> dict:
    def pairs(values):
        return None if values is None else [[float(v.real), float(v.imag)] for v in values]

    return {
        "speed": p.speed,
        "exponents": pairs(p.exponents),
        "checks": [[name, _json_value(value)] for name, value in p.checks],
        "multipliers": pairs(p.multipliers),
        "harmonics": None if p.harmonics is None else [int(k) for k in p.harmonics],
        "participation": None if p.participation is None else p.participation.tolist(),
        "rayleigh": None if p.rayleigh is None else p.rayleigh.tolist(),
    }


def _json_value(value):
    """A check's value as a JSON scalar (numpy bools and numbers become Python ones)."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    return value


def _decode_point(d: dict) -> StabilityPoint:
    def values(pairs):
        return None if pairs is None else np.array([complex(a, b) for a, b in pairs])

    return StabilityPoint(
        d["speed"],
        values(d["exponents"]),
        tuple(tuple(c) for c in d["checks"]),
        values(d["multipliers"]),
        None if d["harmonics"] is None else np.array(d["harmonics"], dtype=int),
        None if d["participation"] is None else np.array(d["participation"]),
        None if d.get("rayleigh") is None else np.array(d["rayleigh"]),
    )


def run_lti(model: Model, speeds, progress=None) -> StabilityResult:
    """Time-invariant stability over ``speeds`` (rad/s); see :func:`run_stability`."""
    return run_stability(model, speeds, "lti", progress=progress)


def _fixed_hub_points(model, speeds, progress):
    if not model.rotors:
        rest = system.rest_system(model)
        return [
            StabilityPoint(float(s), rest.poles().values, (("exact", True),))
            for s in progress(speeds)
        ]
    blades = [system.fixed_hub_system(model, i, b) for i, b in _distinct_blades(model)]
    return [
        StabilityPoint(float(s), _all_poles(blades, s), (("exact", True),))
        for s in progress(speeds)
    ]


def _averaged_point(ps, speed, integrator, options):
    poles = modal.poles(*ps.averaged())
    return StabilityPoint(speed, poles.values, (("exact", bool(ps.is_time_invariant(1e-12))),))


def _coleman_point(ps, speed, integrator, options):
    from whirlmb.stability.coleman import coleman

    try:
        result = coleman(ps)
    except ValueError as exc:
        raise StructureError("rotors", str(exc)) from None
    return StabilityPoint(
        speed,
        _sorted(result.exponents),
        (("exact", result.exact), ("periodicity", result.periodicity)),
    )


def _floquet_point(ps, speed, integrator, options):
    from whirlmb.stability.floquet import floquet

    if integrator is not None:
        options = dict(options, integrator=integrator)
    result = floquet(ps, **options)
    checks = [("liouville_error", float(result.liouville_error))]
    for name in ("step_error", "converged"):
        if hasattr(result, name) and getattr(result, name) is not None:
            value = getattr(result, name)
            checks.append(
                (name, bool(value) if isinstance(value, (bool, np.bool_)) else float(value))
            )
    order = _order(result.exponents)
    multipliers = None if result.multipliers is None else result.multipliers[order]
    return StabilityPoint(
        speed,
        result.exponents[order],
        tuple(checks),
        multipliers,
        result.harmonics,
        result.participation[order],
        rayleigh_frequencies(ps, result.eigenvectors[: ps.size, order]),
    )


def rayleigh_frequencies(ps, shapes) -> np.ndarray:
    """``sqrt(|qᴴ K̄ q| / |qᴴ M̄ q|)`` (rad/s) of each column of ``shapes`` with the
    period-averaged M̄, K̄: a mode's frequency magnitude that, unlike ``Im γ``, is not
    ambiguous modulo Ω (used to keep the modes of a frequency band in plots)."""
    M, _, K = ps.averaged()
    kinetic = np.abs(np.einsum("ij,ik,kj->j", shapes.conj(), M, shapes))
    strain = np.abs(np.einsum("ij,ik,kj->j", shapes.conj(), K, shapes))
    return np.sqrt(strain / np.where(kinetic > 0, kinetic, np.inf))


def _order(values: np.ndarray) -> np.ndarray:
    """Ascending |Im|, then Re."""
    return np.lexsort((values.real, np.round(np.abs(values.imag), 9)))


def _sorted(values: np.ndarray) -> np.ndarray:
    return values[_order(values)]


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
    return _sorted(np.concatenate([b.poles(speed).values for b in blade_systems]))


POINT_CODEC = Codec(_encode_point, _decode_point)
