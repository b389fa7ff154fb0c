"""Exudyn models of whirlmb structures, nonlinear time simulation and identification.

Nothing imports this package except the studies and the ``whirlmb crosscheck`` command,
lazily, so the core runs without Exudyn loaded. Importing ``crosscheck`` itself is cheap:
Exudyn is loaded on first use of one of the names below.

* :mod:`crosscheck.builder` — the validated :class:`whirlmb.model.Model` as an Exudyn system
  (stationary masses, springs, supports and beams, tilting hubs; a rotor driven at
  constant speed relative to its hub frame — partial or full coupling; rigid blades on
  hinges; flexible blades as geometrically exact beams on a fixed or moving hub).
* :mod:`crosscheck.simulate` — headless simulation (TrapezoidalIndex2 or generalized-α),
  the response on the FE's coordinates, energy and Jacobi integral.
* :mod:`crosscheck.identify` — growth rates and frequencies from the response (numpy only).
* :mod:`crosscheck.compare` — :func:`run_crosscheck` (→ :class:`CrosscheckResult`) and
  :func:`blade_frequencies` (→ :class:`BladeFrequencies`).
* :mod:`crosscheck.whirl` — isotropic systems: :func:`whirl_frequencies` (stationary
  coordinates against the FE poles) and :func:`multiblade_modes` (multi-blade coordinates
  against the exact Coleman model).
* :mod:`crosscheck.plot` — :func:`plot_crosscheck` (matplotlib, Agg, no window).

See ``docs/crosscheck.md``.
"""

from __future__ import annotations

import fem  # noqa: F401  (first: one BLAS thread, set before numpy loads)

_EXPORTS = {
    "run_crosscheck": "crosscheck.compare",
    "CrosscheckResult": "crosscheck.compare",
    "ModeComparison": "crosscheck.compare",
    "blade_frequencies": "crosscheck.compare",
    "BladeFrequencies": "crosscheck.compare",
    "default_perturbation": "crosscheck.compare",
    "build": "crosscheck.builder",
    "UnsupportedModel": "crosscheck.builder",
    "simulate": "crosscheck.simulate",
    "plot_crosscheck": "crosscheck.plot",
    "whirl_frequencies": "crosscheck.whirl",
    "WhirlFrequencies": "crosscheck.whirl",
    "multiblade_modes": "crosscheck.whirl",
    "MultiBladeModes": "crosscheck.whirl",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        import importlib
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'crosscheck' has no attribute {name!r}")
