"""Each study pins its headline numbers against its reference (one test per study).

References as in the studies' reports: Euler–Bernoulli (cantilever), SSLV104 analytic and
Code_Aster (centrifugal), REFERENCE_VALUES.md rotating cantilever (rotating-blade),
m e Ω² (unbalance), the equations-level Hammond model (ground-resonance).
"""

import numpy as np

from whirlmb.cli import main


def test_cantilever_study(tmp_path):
    from studies import cantilever
    result = cantilever.compute()
    fe = result.computed_hz[16]
    np.testing.assert_allclose(fe, result.analytic_hz, rtol=1e-3)   # 0.1 %, REFERENCE_VALUES.md
    assert 3.5 < cantilever.observed_order(result) < 4.5
    report = cantilever.report(result, cantilever.figures(result, tmp_path))
    assert "7.885" in report and (tmp_path / "cantilever-convergence.png").exists()


def test_centrifugal_study():
    from studies import centrifugal
    result = centrifugal.compute()
    np.testing.assert_allclose(result.tip_components, 8.4439e-3, rtol=1e-3)   # Code_Aster SSLV104
    np.testing.assert_allclose(result.axial, result.analytic, rtol=1e-3)
    assert np.all(result.axial_geometric < result.axial)                    # thesis Fig. 2.3


def test_rotating_blade_study():
    from studies import rotating_blade
    result = rotating_blade.compute()
    for lam, (flap, lag) in rotating_blade.REFERENCE.items():
        f, g = rotating_blade.nondimensional(result, lam)
        np.testing.assert_allclose(f, flap, rtol=3e-3, err_msg=f"flap λ={lam}")
        np.testing.assert_allclose(g, lag, rtol=1e-2, err_msg=f"lag λ={lam}")


def test_unbalance_study():
    from studies import unbalance
    result = unbalance.compute()
    np.testing.assert_allclose(result.force, result.analytic, atol=1e-9 * np.abs(result.analytic).max())


def test_study_command(tmp_path, capsys):
    """`whirlmb study NAME --out DIR` writes report.md and the figures; an unknown study is
    a one-line error with exit 2."""
    assert main(["study", "centrifugal", "--out", str(tmp_path), "--quiet"]) == 0
    assert (tmp_path / "report.md").read_text().startswith("# Centrifugal")
    assert (tmp_path / "centrifugal-displacement.png").exists()
    assert main(["study", "nope"]) == 2
    assert "unknown study" in capsys.readouterr().err
