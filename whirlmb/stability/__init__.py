"""Stability analyses of time-periodic rotor–structure systems.

* :mod:`whirlmb.stability.floquet` — monodromy matrix, Floquet multipliers and exponents
  with the principal harmonic of ``Im γ`` chosen from the Fourier content of the periodic
  eigenvector, T/N reduction, Liouville and step-error self-checks, LTI fallback at Ω = 0.
* :mod:`whirlmb.stability.integrators` — the registry ``INTEGRATORS`` (newmark,
  newmark-premultiplied (alias newmark-v2), generalized-alpha, rk45, dop853, magnus) and
  its base class.
* :mod:`whirlmb.stability.hill` — Hill's method, an independent Floquet engine: harmonic
  balance on the exact harmonics (``hill_matrices``), dense or shift-invert on the strip
  ``|Im λ| ≤ Ω/2`` (``hill_spectrum``), automatic harmonics; ``hill_first_order``, the
  FFT formulation, as its cross-check.
* :mod:`whirlmb.stability.coleman` — multi-blade (Coleman) and rotating-frame transforms.

Import the functions from their modules (``from whirlmb.stability.floquet import floquet``):
this package deliberately does not re-export a function named like its submodule, which
would shadow the submodule attribute ``whirlmb.stability.floquet``.
"""

from whirlmb.stability.floquet import FloquetResult, MonodromyResult

__all__ = ["FloquetResult", "MonodromyResult"]
