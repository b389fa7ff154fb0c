"""Stability analyses of time-periodic rotor–structure systems.

* :mod:`whirlmb.stability.floquet` — monodromy matrix, Floquet multipliers and exponents
  with the principal harmonic of ``Im γ`` chosen from the Fourier content of the periodic
  eigenvector, Liouville self-check, LTI fallback at Ω = 0.

Import the functions from their modules (``from whirlmb.stability.floquet import floquet``):
this package deliberately does not re-export a function named like its submodule, which
would shadow the submodule attribute ``whirlmb.stability.floquet``.
"""

from whirlmb.stability.floquet import FloquetResult, MonodromyResult

__all__ = ["FloquetResult", "MonodromyResult"]
