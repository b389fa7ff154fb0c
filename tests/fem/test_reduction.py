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

from fem import system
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
