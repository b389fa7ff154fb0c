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
    np.testing.assert_allclose(fe, result.analytic_hz, rtol=1e-3)  # 0.1 %, REFERENCE_VALUES.md
    assert 3.5 < cantilever.observed_order(result) < 4.5
    report = cantilever.report(result, cantilever.figures(result, tmp_path))
    assert "7.885" in report and (tmp_path / "cantilever-convergence.png").exists()


def test_centrifugal_study():
    from studies import centrifugal

    result = centrifugal.compute()
    np.testing.assert_allclose(result.tip_components, 8.4439e-3, rtol=1e-3)  # Code_Aster SSLV104
    np.testing.assert_allclose(result.axial, result.analytic, rtol=1e-3)
    assert np.all(result.axial_geometric < result.axial)  # thesis Fig. 2.3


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
    np.testing.assert_allclose(
        result.force, result.analytic, atol=1e-9 * np.abs(result.analytic).max()
    )


def test_study_command(tmp_path, capsys):
    """`whirlmb study NAME --out DIR` writes report.md and the figures; an unknown study is
    a one-line error with exit 2."""
    assert main(["study", "centrifugal", "--out", str(tmp_path), "--quiet"]) == 0
    assert (tmp_path / "report.md").read_text().startswith("# Centrifugal")
    assert (tmp_path / "centrifugal-displacement.png").exists()
    assert main(["study", "nope"]) == 2
    assert "unknown study" in capsys.readouterr().err


def test_ground_resonance_study_quick(tmp_path):
    """The ground-resonance study on a coarse grid: every integrator within 1 % (or 0.005
    1/s) of the equations-level model; Hammond's one-damper case unstable near 26 rad/s
    while averaged Coleman is not; at 27 rad/s the flexible-blade model is neutral undamped
    with every scheme and unstable with hub dampers but no blade damping (0.0727 1/s, as
    Hill's method gives), the same with every scheme (converged, 1e-4 1/s). The full study
    is the README's main job."""
    from studies import ground_resonance

    result = ground_resonance.compute(quick=True)
    for name, growth in result.rigid.items():
        assert np.all(
            np.abs(growth - result.equations) <= np.maximum(0.01 * np.abs(result.equations), 0.005)
        ), name
    assert result.hammond_floquet[result.hammond_speeds == 25.0][0] > 0.1
    assert np.all(result.hammond_coleman < 0.0)
    undamped = [g for (case, _, _), g in result.flexible.items() if case == "undamped"]
    damped = [g for (case, _, _), g in result.flexible.items() if case == "damped"]
    assert all(np.max(np.abs(g)) < 1e-3 for g in undamped)
    assert all(abs(g[0] - damped[0][0]) < 1e-4 for g in damped) and damped[0][0] > 0.05
    report = ground_resonance.report(result, ground_resonance.figures(result, tmp_path))
    assert "Newmark" in report and (tmp_path / "rigid-integrators.png").exists()
