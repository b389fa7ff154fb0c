"""Theodorsen's lift-deficiency function C(k) and R. T. Jones's approximation.

The reduced frequency is ``k = ω b / V`` (dimensionless): ω the circular frequency of the
harmonic motion (rad/s), b the semi-chord (m), V the airspeed (m/s). ``C(k) = F + i G``
multiplies the circulatory lift of a thin aerofoil in simple harmonic motion ``e^{iωt}``
(Theodorsen, NACA Report 496, 1935; Bisplinghoff, Ashley & Halfman, *Aeroelasticity*,
1955, §5-6).
"""

from __future__ import annotations

import numpy as np
from scipy.special import hankel2

# R. T. Jones (NACA Report 681, 1940) two-term approximation, thesis eq. (4.7):
# C(k) ≈ 1 − 0.165 / (1 − 0.0455 i/k) − 0.335 / (1 − 0.3 i/k).
JONES_TERMS = ((0.165, 0.0455), (0.335, 0.3))


def theodorsen(k):
    """Exact C(k) = H₁⁽²⁾(k) / (H₁⁽²⁾(k) + i H₀⁽²⁾(k)) for reduced frequency k >= 0
    (array-like, vectorised). The limits are C(0) = 1 (steady flow) and C(∞) = ½."""
    k = np.asarray(k, dtype=float)
    if np.any(k < 0) or np.any(np.isnan(k)):
        raise ValueError("theodorsen: the reduced frequency must be >= 0")
    result = np.ones(k.shape, dtype=complex)
    result[np.isinf(k)] = 0.5
    regular = (k > 0) & np.isfinite(k)
    h1, h0 = hankel2(1, k[regular]), hankel2(0, k[regular])
    result[regular] = h1 / (h1 + 1j * h0)
    return result if result.ndim else complex(result)


def jones(k):
    """R. T. Jones's approximation of C(k) (thesis eq. 4.7, written as
    1 − Σ aᵢ k / (k − i bᵢ)), vectorised; exact limits C(0) = 1 and C(∞) = 1 − 0.165 − 0.335 = ½."""
    k = np.asarray(k, dtype=complex)
    result = np.ones(k.shape, dtype=complex)
    for amplitude, pole in JONES_TERMS:
        result -= amplitude * k / (k - 1j * pole)
    finite = np.isfinite(k.real)
    result[~finite] = 1.0 - sum(a for a, _ in JONES_TERMS)
    return result if result.ndim else complex(result)
