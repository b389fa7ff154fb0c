"""crosscheck.compare.run_crosscheck on dissimilar flexible blades, where Coleman is not
exact: the thesis FE ground-resonance model (four steel rods of 16 elements from the hub
centre on Hammond's hub, partial coupling) with an in-plane hinge at every root, a stiff
spring 1e5 N m/rad and a damper 4067.5 N m s/rad, blade 4's damper inoperative
(tests/stability/fe_models.py ``ground_resonance_16(dissimilar=True)``).

Second method: the default Floquet path, ``run_stability(model, [Ω], "floquet")`` (what
``whirlmb stability --method floquet`` runs; ``reference="default-floquet"``): 0.998454 1/s
at 27 rad/s, equal to Hill's method (0.998453) and to the full ``floquet`` of the unreduced
model (0.998453, 56 s) — so the reference is exact to ~1e-6 here, and the mesh barely moves
it (FE 8, 16, 32, 64 elements: 0.99831, 0.99845, 0.99765, 0.99737).

Tolerance (docs/crosscheck.md "Dissimilar flexible blades"): the identification's
uncertainty (half-record spread; measured 0.015 1/s) plus the discretisation error of the
Exudyn twin's 16 linear geometrically exact elements, 0.015 1/s. The twin converges from
below (8, 16, 32 elements: 0.9153, 0.9827, 0.9941 1/s; frequency 8.107, 7.913, 7.855 against
the FE's 7.815 rad/s), and the 16 → 32 refinement with second-order convergence gives
(0.9941 − 0.9827) · 4/3 = 0.015 for the 16-element twin (Richardson: 0.9979 for the
converged twin, against the converged FE 0.9973). A 32-element run takes ~170 s, too slow
for the suite, hence the allowance instead.
"""

import pytest

from crosscheck.builder import build
from crosscheck.perturbation import default_perturbation
from tests.crosscheck.models import (
    DISSIMILAR_MESH_ERROR,
    DISSIMILAR_SPEED,
    dissimilar_crosscheck,
)
from tests.stability.fe_models import ground_resonance_16

DEFAULT_FLOQUET_27 = 0.998454  # 1/s, default Floquet path; Hill 0.998453


@pytest.fixture(scope="module")
def at_27():
    return dissimilar_crosscheck(DISSIMILAR_SPEED)


def test_each_flexible_blade_keeps_its_own_root_spring_and_damper():
    """The twin's root hinges carry each blade's own spring and damper (blade 4's damper 0),
    not blade 1's for all."""
    model = ground_resonance_16(4, dissimilar=True)
    system = build(model, DISSIMILAR_SPEED, perturbation=default_perturbation(model))
    mbs = system.mbs
    blade_of = {int(n): b.blade for b in system.flexible_blades for n in b.nodes}
    found = {}
    for i in range(mbs.systemData.NumberOfObjects()):
        item = mbs.GetObject(i)
        if item["objectType"] == "ConnectorTorsionalSpringDamper":
            node = int(mbs.GetMarker(item["markerNumbers"][1])["nodeNumber"])
            found[blade_of[node]] = (item["stiffness"], item["damping"])
    root = model.rotors[0].roots[0]
    assert found == {k: (root.k[k][0], root.c[k][0]) for k in range(4)}
    assert [c for _, c in found.values()] == [4067.5, 4067.5, 4067.5, 0.0]


def test_dissimilar_blades_growth_at_27_matches_default_floquet(at_27):
    """Exudyn against the default Floquet path at 27 rad/s: within the identification's
    uncertainty plus the twin's mesh error (measured 0.9827 ± 0.0147 against 0.998454)."""
    assert at_27.reference == "default-floquet"
    assert at_27.floquet_max_growth == pytest.approx(DEFAULT_FLOQUET_27, abs=1e-3)
    assert at_27.uncertainty < 0.03, at_27.uncertainty
    assert abs(at_27.difference) < at_27.uncertainty + DISSIMILAR_MESH_ERROR, at_27.simulated_growth
    assert at_27.simulated_growth < at_27.floquet_max_growth + at_27.uncertainty  # from below


def test_dissimilar_blades_dominant_frequency_at_27(at_27):
    """The identified unstable mode is the Floquet one: folded frequency within 2 %
    (measured 7.913 against 7.815 rad/s; 32 elements 7.855)."""
    dominant = max(at_27.frequencies, key=lambda m: m.simulated_growth)
    assert dominant.floquet_growth == pytest.approx(at_27.floquet_max_growth, abs=1e-9)
    assert dominant.simulated_frequency == pytest.approx(dominant.floquet_frequency, rel=0.02)


def test_dissimilar_blades_verdict_at_27(at_27):
    """The fixed 20-revolution record is conclusive (uncertainty below 10 % of the reference
    growth) and agrees within the 10 % tolerance, without the mesh allowance."""
    assert at_27.agrees is True, at_27.reason
    assert at_27.uncertainty < at_27.target and not at_27.adaptive
    assert at_27.to_dict()["reference_method"] == "default-floquet"
