"""crosscheck.compare.run_crosscheck with flexible blades on a moving hub: the Exudyn
cross-check of the thesis's FE ground-resonance model (studies/models/
ground-resonance-fe.toml): four clamped flexible steel rods on the moving hub of Hammond's
fuselage, partial coupling (thesis §3.4.1.2, Table 3.2).

References (the FE side, converged Floquet, cited rather than recomputed — a period
integration of the 194-DOF model takes 20–60 s): ``studies/ground_resonance.py`` and
tests/studies/test_ground_resonance_study.py — undamped growth 0.5548 1/s at 34 rad/s (Newmark, 200 steps per
revolution, 8 elements per blade), neutral at 27 rad/s. docs/crosscheck.md has the mesh
study: the FE growth at 34 rad/s rises with the mesh (4, 8, 16 elements: 0.452, 0.555,
0.585), the linear geometrically exact beam's falls (8, 16: 0.737, 0.666) — the
regressing lag mode's coincidence with the hub mode makes the growth very sensitive to the
blade's lag frequency, which the two element types approach from opposite sides (about
±1 % at 8 elements); with 32 elements on both sides they agree to 4 % (FE 0.595, Exudyn
0.620; too slow for a test). Hence a 25 % tolerance at 16 Exudyn elements and the bracket
check.
"""

import tomllib

import pytest

from crosscheck.compare import run_crosscheck
from crosscheck.verdict import decide
from tests.crosscheck.models import GROUND_RESONANCE_MESH_ERROR_34
from whirlmb.model import parse_model

MODEL = "studies/models/ground-resonance-fe.toml"
FLOQUET_34 = 0.5548  # 1/s, 8 elements, Newmark 200 steps (the exact Coleman system: 0.5553)
FLOQUET_34_16 = 0.5848  # 1/s, 16 elements (docs/crosscheck.md mesh study)
# The damped variant Exudyn represents: the study's hub dampers without its 0.01 % modal
# damping. FE Floquet, 8 elements, Newmark 200 steps per revolution (docs/crosscheck.md:
# 0.18256 1/s; 24 s to compute, so cited here).
HUB_DAMPERS = (51078.7, 25539.3)  # N s/m, as studies/ground_resonance.HUB_DAMPERS
FLOQUET_34_DAMPED = 0.18256


def flexible_model(elements, damped=False):
    with open(MODEL, "rb") as handle:
        data = tomllib.load(handle)
    data["rotors"][0]["beams"][0]["elements"] = elements
    if damped:
        data["springs"][0]["c"] = [*HUB_DAMPERS, 0.0, 0.0, 0.0, 0.0]
    return parse_model(data, f"ground-resonance-fe-{elements}")


def simulated(elements, speed, revolutions=12, damped=False, nodes=2):
    """Growth identified from the in-plane motion (hub x, y; lag displacements of two nodes
    per blade: a small snapshot, well determined by the T/4 samples of the record)."""
    return run_crosscheck(
        flexible_model(elements, damped),
        speed,
        revolutions=revolutions,
        blade_dofs=("y",),
        blade_nodes=nodes,
        reference="none",
    )


@pytest.fixture(scope="module")
def at_34():
    return {n: simulated(n, 34.0) for n in (8, 16)}


def test_flexible_blades_on_a_moving_hub_go_unstable_at_34(at_34):
    fine = at_34[16]
    assert fine.uncertainty < 0.02, fine.uncertainty
    assert abs(fine.simulated_growth / FLOQUET_34 - 1.0) < 0.25, fine.simulated_growth


def test_mesh_refinement_moves_exudyn_towards_floquet(at_34):
    """The linear beam converges from above: 8 elements > 16 elements > Floquet (8)."""
    assert at_34[8].simulated_growth > at_34[16].simulated_growth > FLOQUET_34


def test_verdict_at_34_names_the_mesh_gap(at_34):
    """The verdict is honest about the known Exudyn/FE mesh gap at 34 rad/s (16 elements on
    both sides, measured 0.666 ± 0.007 against 0.5848, +14 %): without an allowance it
    *disagrees*; with the documented allowance for the two meshes' errors it agrees and
    says so. Without a reference (``reference="none"``) it is inconclusive."""
    fine = at_34[16]
    assert fine.agrees == "inconclusive" and fine.reason.endswith("no linear reference")
    plain = decide(fine.simulated_growth, fine.uncertainty, FLOQUET_34_16)
    assert plain.agrees is False and plain.reason.startswith("disagrees")
    allowed = decide(
        fine.simulated_growth,
        fine.uncertainty,
        FLOQUET_34_16,
        allowance=GROUND_RESONANCE_MESH_ERROR_34,
    )
    assert allowed.agrees is True and "model-error allowance" in allowed.reason


def test_neutral_at_27_undamped():
    """Undamped at 27 rad/s the FE model is neutral; the simulation finds no instability
    above the identification noise (measured −5e-6 ± 5e-4 1/s over 20 revolutions)."""
    result = simulated(16, 27.0)
    assert result.simulated_growth - result.uncertainty < 0.02
    assert result.exudyn_version and result.to_dict()["reference"] == "none"


def test_hub_damped_variant_at_34():
    """Hub dampers only (what Exudyn represents): within 10 % of the FE Floquet growth of
    the same variant (measured −3.4 %, 0.1764 ± 0.010 against 0.1826 1/s; four lag nodes per
    blade — with two the half-record spread was 0.44 1/s)."""
    from studies.ground_resonance import HUB_DAMPERS as study_dampers

    assert tuple(study_dampers) == HUB_DAMPERS
    result = simulated(16, 34.0, damped=True, nodes=4)
    assert result.uncertainty < 0.02
    assert abs(result.simulated_growth / FLOQUET_34_DAMPED - 1.0) < 0.10, result.simulated_growth
