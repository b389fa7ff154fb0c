"""The unbalance study (studies/unbalance.py) against the rotating force m e Ω² (thesis §3.4.3)."""

import numpy as np


def test_unbalance_study():
    from studies import unbalance

    result = unbalance.compute()
    np.testing.assert_allclose(
        result.force, result.analytic, atol=1e-9 * np.abs(result.analytic).max()
    )
