"""The ground-resonance study (studies/ground_resonance.py) against the equations-level
Hammond model (whirlmb.reference_models) and Hill's method.

Each study has its file here (tests/studies/test_<study>_study.py) and pins its headline
numbers against the reference of its report. Reference formulas come from the library
(whirlmb.reference_models) or tests/references.py, never from a study.
"""

import numpy as np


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
