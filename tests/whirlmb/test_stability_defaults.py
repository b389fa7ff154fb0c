"""``whirlmb stability`` as a new user meets it: a shipped finite-element model and no
options. The default picks the exact method and says why; Floquet, when asked for, reduces
and converges on its own and agrees with the exact method; a run whose check fails says
"not converged" instead of a growth rate."""

import json

import pytest

from tests.helpers import MODELS
from whirlmb.cli import main

FE = str(MODELS / "ground-resonance-fe.toml")  # 4 × 8 clamped steel rods, 194 coordinates


def stability(tmp_path, capsys, *options):
    out = tmp_path / "out.json"
    assert main(["stability", FE, "--speeds", "32:32:1", "--json", str(out), *options]) == 0
    return json.loads(out.read_text())["points"][0], capsys.readouterr().out


@pytest.fixture(scope="module")
def coleman_growth():
    """The exact multi-blade system at 32 rad/s (unstable: ~0.77 1/s)."""
    from fem import system
    from whirlmb.model import load_model
    from whirlmb.stability.coleman import coleman

    result = coleman(system.periodic_system(load_model(FE), 32.0))
    assert result.exact
    return result.max_growth


def test_default_is_the_exact_coleman_system_and_says_why(tmp_path, capsys, coleman_growth):
    point, printed = stability(tmp_path, capsys)
    assert point["method"] == "coleman" and "identical blades" in point["method_reason"]
    assert point["verdict"] == "unstable" and point["max_growth"] == pytest.approx(coleman_growth)
    assert "coleman: 4 identical blades" in printed and "unstable" in printed


def test_default_floquet_reduces_converges_and_agrees(tmp_path, capsys, coleman_growth):
    """Floquet asked for, nothing else: reduced with its band error, Newmark from the band,
    converged, within 1e-3 1/s of the exact system (and within its own error estimate ×3)."""
    point, printed = stability(tmp_path, capsys, "--method", "floquet")
    assert point["method"] == "floquet" and point["converged"] and point["verdict"] == "unstable"
    assert point["reduction"].startswith("reduced 194 → ") and point["integrator"] == "newmark"
    assert point["band_rad_s"] == pytest.approx(2 * 4 * 32.0)
    assert abs(point["max_growth"] - coleman_growth) < 1e-3
    assert abs(point["max_growth"] - coleman_growth) < 3 * point["growth_error"] + 1e-9
    assert "± " in printed and "reduced 194 →" in printed


def test_a_failed_check_prints_not_converged_instead_of_a_growth_rate(tmp_path, capsys):
    """Eight Newmark steps per period, given by hand on the full model: the step-halving check
    fails (frequencies not resolved), the verdict is "not converged", and the terminal says
    so rather than printing a growth rate."""
    point, printed = stability(tmp_path, capsys, "--integrator", "newmark", "--steps", "8")
    assert point["method"] == "floquet" and point["converged"] is False
    assert point["verdict"] == "not converged" and point["warnings"]
    line = next(line for line in printed.splitlines() if line.strip().startswith("32.0000"))
    assert "not converged" in line and "—" in line
    assert "NOT CONVERGED at 1 speeds" in printed
