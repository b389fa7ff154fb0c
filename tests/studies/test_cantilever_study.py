"""The cantilever study (studies/cantilever.py) against Euler–Bernoulli (docs/contract/reference-values.md): 0.1 % and the observed order ≈ 4."""

import numpy as np


def test_cantilever_study(tmp_path):
    from studies import cantilever

    result = cantilever.compute()
    fe = result.computed_hz[16]
    np.testing.assert_allclose(
        fe, result.analytic_hz, rtol=1e-3
    )  # 0.1 %, docs/contract/reference-values.md
    assert 3.5 < cantilever.observed_order(result) < 4.5
    report = cantilever.report(result, cantilever.figures(result, tmp_path))
    assert "7.885" in report and (tmp_path / "cantilever-convergence.png").exists()
