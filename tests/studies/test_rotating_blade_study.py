"""The rotating-blade study (studies/rotating_blade.py) against the rotating-cantilever table of docs/contract/reference-values.md."""

import numpy as np


def test_rotating_blade_study():
    from studies import rotating_blade

    result = rotating_blade.compute()
    for lam, (flap, lag) in rotating_blade.REFERENCE.items():
        f, g = rotating_blade.nondimensional(result, lam)
        np.testing.assert_allclose(f, flap, rtol=3e-3, err_msg=f"flap λ={lam}")
        np.testing.assert_allclose(g, lag, rtol=1e-2, err_msg=f"lag λ={lam}")
