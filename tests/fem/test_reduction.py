"""Modal / Craig–Bampton reduction of the periodic system (fem/reduction.py, issue 8).

References: the unreduced model (a second method) — the Floquet exponents of the reduced
system against those of the full one, both from the same converged integration settings;
and linear algebra — a basis that spans every coordinate must reproduce the full system.
Speed-ups are measured by ``benchmarks/run.py``, not here.
"""

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as la

from fem import system
from fem.assembly import StructureError
from fem.reduction import Reduction, reduce_system, tracked_poles
from whirlmb.analysis import run_stability
from whirlmb.cli import main
from whirlmb.errors import ModelError
from whirlmb.model import parse_model
from whirlmb.stability.floquet import floquet, state_permutation, symmetry_residual

REPO = Path(__file__).resolve().parents[2]
GR_FE = REPO / "studies" / "models" / "ground-resonance-fe.toml"
SPEED = 20.0  # rad/s
TOLERANCE = 1e-3  # issue 8: exponent error of the tracked modes below 1e-3 relative


def coarse_data(elements=2):
    """ground-resonance-fe with ``elements`` per blade (12 DOFs per blade for 2), kept small
    so that the full model's Floquet analysis is cheap."""
    data = tomllib.loads(GR_FE.read_text())
    data["rotors"][0]["beams"][0]["elements"] = elements
    return data


@pytest.fixture(scope="module")
def periodic():
    return system.periodic_system(parse_model(coarse_data(), "gr-fe-2"), SPEED)


def lowest(exponents, count=8):
    upper = exponents[exponents.imag > 0]
    return upper[np.argsort(np.abs(upper))][:count]


def relative_error(mine, reference, speed):
    """Per exponent: distance to the nearest reference exponent / max(|γ|, Ω)."""
    return np.array([np.min(np.abs(reference - x)) / max(abs(x), speed) for x in mine])


def test_reduced_floquet_matches_full_model(periodic):
    full = floquet(periodic, "magnus", steps=200)
    assert full.converged, full.warnings
    reduced = reduce_system(periodic, Reduction(blade_modes=3))
    result = floquet(reduced.system, "magnus", steps=200)
    assert reduced.system.size == 2 + 4 * 3
    assert result.monodromy.reduction == 4, "the reduced system keeps the T/N symmetry"
    error = relative_error(lowest(result.exponents), full.exponents, SPEED)
    assert np.max(error) < TOLERANCE, f"Floquet exponent errors {error} against the full model"
    # the estimate (averaged system against the full averaged one) has the right size
    assert 0.1 * np.max(error) < reduced.error < 10 * np.max(error)


def test_spanning_basis_reproduces_the_full_system(periodic):
    """11 modes + static corrections span a 12-DOF blade: the reduction is a change of basis."""
    reduced = reduce_system(periodic, Reduction(blade_modes=11, static=True)).system
    assert reduced.size == periodic.size
    np.testing.assert_allclose(
        tracked_poles(reduced, 12), tracked_poles(periodic, 12), rtol=1e-9, atol=1e-9 * SPEED
    )
    P = state_permutation(reduced)
    assert symmetry_residual(reduced, P) < 1e-9


def test_static_corrections_and_more_modes_converge(periodic):
    reference = tracked_poles(periodic, 8)
    errors = [
        np.max(
            relative_error(tracked_poles(reduce_system(periodic, r).system, 8), reference, SPEED)
        )
        for r in (Reduction(blade_modes=1), Reduction(blade_modes=4, static=True))
    ]
    assert errors[1] < 1e-3 * errors[0], f"errors {errors}"


def test_model_key_reduces_and_reports_error():
    data = coarse_data()
    data["reduction"] = {"blade_modes": 3}
    model = parse_model(data, "gr-fe-2")
    point = run_stability(model, [SPEED], "lti").points[0]
    checks = dict(point.checks)
    assert checks["reduced_size"] == 14
    assert 0 < checks["reduction_error"] < TOLERANCE


@pytest.mark.parametrize(
    "table, key",
    [
        ({"stationary_modes": 0}, "reduction.stationary_modes"),
        ({}, "reduction"),
        ({"blade_mode": 2}, "reduction.blade_mode"),
    ],
)
def test_bad_reduction_table(table, key):
    data = coarse_data()
    data["reduction"] = table
    with pytest.raises(ModelError) as info:
        parse_model(data, "gr.toml")
    assert info.value.key == key


def test_cli_reduce(tmp_path, capsys):
    model = tmp_path / "gr.toml"
    model.write_text(GR_FE.read_text().replace("elements = 8", "elements = 2"))
    out = tmp_path / "out.json"
    assert (
        main(
            [
                "stability",
                str(model),
                "--speeds",
                "20:20:1",
                "--method",
                "lti",
                "--reduce",
                "all,3",
                "--json",
                str(out),
                "--quiet",
            ]
        )
        == 0
    )
    point = json.loads(out.read_text())["points"][0]
    assert point["reduced_size"] == 14 and point["reduction_error"] < TOLERANCE
    assert main(["stability", str(model), "--speeds", "20:20:1", "--reduce", "0,3"]) == 2
    assert "--reduce" in capsys.readouterr().err


# --- cutoff, band estimate, sparse storage ------------------------------------------------
def test_cutoff_keeps_every_block_mode_below_it(periodic):
    """Reduction(cutoff=ω_c): each block keeps exactly its modes with ω ≤ ω_c (counted by a
    dense eigh of the block's averaged M, K), and at least one."""
    from fem.reduction import blocks

    def below(cutoff):
        counts = []
        for _, _, index in blocks(periodic):
            M, K = periodic.mass[0][index, index], periodic.stiffness[0][index, index]
            w2 = la.eigh(0.5 * (K + K.T), 0.5 * (M + M.T), eigvals_only=True)
            counts.append(max(1, int(np.count_nonzero(w2 <= cutoff**2))))
        return counts

    for cutoff in (1.0, 300.0, 3000.0):
        reduced = reduce_system(periodic, Reduction(cutoff=cutoff, estimate=False)).system
        widths = [index.stop - index.start for _, _, index in blocks(reduced)]
        assert widths == below(cutoff), cutoff
    assert below(1.0) == [1] * 5  # nothing below 1 rad/s: one mode per block


def test_band_estimate_is_the_distance_to_the_full_poles():
    """reduce_system(…, band=B): the error is the largest distance of the reduced averaged
    poles with |s| ≤ B (Im s ≥ 0) to the nearest unreduced pole, / max(|s|, Ω) — recomputed
    here from every pole of both systems by dense eig (the estimate finds the unreduced ones
    by shift-invert, 194 DOFs)."""
    from fem import modal

    ps = system.periodic_system(parse_model(coarse_data(8), "gr-fe-8"), SPEED)
    band = 8 * SPEED
    reduced = reduce_system(ps, Reduction(blade_modes=2), band=band)
    assert reduced.band == band
    ours = modal.poles(*reduced.system.averaged()).values
    ours = ours[(np.abs(ours) <= band) & (ours.imag >= 0)]
    theirs = modal.poles(*ps.averaged()).values
    direct = np.max(relative_error(ours, theirs, SPEED))
    assert direct > 1e-6, "a coarse reduction: a visible error"
    np.testing.assert_allclose(reduced.error, direct, rtol=1e-6)


def test_static_cutoff_reduction_keeps_the_band_exactly():
    """The default-path reduction, Reduction(cutoff=3B, static=True) with band B = 8Ω, on
    the ground-resonance FE model with 16-element blades clamped at the hub centre (386 →
    122 DOFs; unstable at 27 rad/s): band error at round-off, and the exact (Coleman,
    identical blades) growth rate of the reduced system equals that of the full model to
    1e-8 1/s (second method: the full model)."""
    from whirlmb.stability.coleman import coleman

    speed, band = 27.0, 8 * 27.0
    data = coarse_data(16)
    data["rotors"][0]["nodes"]["root"] = [0.0, 0.0, 0.0]
    ps = system.periodic_system(parse_model(data, "gr-fe-16"), speed)
    reduced = reduce_system(ps, Reduction(cutoff=3 * band, static=True), band=band)
    assert reduced.system.size < ps.size / 3
    assert reduced.error < 1e-10
    full, small = coleman(ps, bound=band), coleman(reduced.system, bound=band)
    assert full.max_growth > 0.5, "Ω = 27 rad/s lies in the ground-resonance band"
    assert abs(small.max_growth - full.max_growth) < 1e-8


def test_sparse_reduction_equals_dense(periodic):
    """The same reduction of the sparse storage of a system (shift-invert block modes, sparse
    LU static corrections on the span of the coupling loads, sparse V): the same reduced size,
    labels and T/N permutation, and the reduced averaged poles to 1e-9."""
    from fem import modal

    for reduction in (Reduction(blade_modes=3, static=True), Reduction(cutoff=300.0)):
        a = reduce_system(periodic, reduction, band=8 * SPEED)
        b = reduce_system(periodic.sparse(), reduction, band=8 * SPEED)
        assert b.system.size == a.system.size and b.system.labels == a.system.labels
        np.testing.assert_array_equal(b.system.permutation, a.system.permutation)
        pa, pb = (modal.poles(*r.system.averaged()).values for r in (a, b))
        assert np.max(relative_error(pb, pa, SPEED)) < 1e-9
        np.testing.assert_allclose(b.error, a.error, rtol=1e-3, atol=1e-12)


@pytest.mark.parametrize("cutoff", [0.0, -5.0, float("inf"), True, "100"])
def test_bad_cutoff(cutoff):
    with pytest.raises(StructureError) as info:
        Reduction(cutoff=cutoff)
    assert info.value.key == "reduction.cutoff"


def test_reduction_record_without_cutoff_is_unchanged():
    """to_dict() names 'cutoff' only when one is set: the sweep journal's signature of a
    count reduction stays what older journals hold."""
    assert "cutoff" not in Reduction(blade_modes=3).to_dict()
    assert Reduction(cutoff=300.0, static=True).to_dict()["cutoff"] == 300.0
