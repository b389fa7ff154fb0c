"""Analyses as a user runs them: methods, JSON, Campbell tracking, figures.

References: the Hammond equations model (whirlmb.reference_models,
docs/contract/reference-values.md) for the unstable band; the rotating-cantilever table of
docs/contract/reference-values.md for the tracked Campbell curves;
docs/contract/model-format.md for the JSON layout.
"""

import json

import numpy as np
import pytest

from fem import system
from tests.helpers import MODELS, model_data, model_from
from whirlmb.analysis import run_stability
from whirlmb.campbell import run_campbell
from whirlmb.cli import main
from whirlmb.model import load_model
from whirlmb.reference_models import hammond_equations
from whirlmb.stability.floquet import floquet

HAMMOND = str(MODELS / "hammond-rigid.toml")


def test_floquet_sweep_finds_the_thesis_bands():
    """Thesis §3.4.1 / equations model: undamped rigid blades are unstable in two bands
    (about 14.1–19.1 and 20.9–31.7 rad/s); the FE model's sweep flags exactly the speeds
    the equations model flags, and the JSON carries the Liouville self-check."""
    speeds = np.arange(5.0, 41.0, 1.0)
    result = run_stability(load_model(HAMMOND), speeds, "floquet")
    expected = [floquet(hammond_equations(s)).max_growth > 1e-6 for s in speeds]
    assert list(result.unstable) == expected
    point = result.to_dict()["points"][20]
    assert point["liouville_error"] < 1e-8
    assert set(point) >= {"speed", "exponents", "frequency_hz", "damping_ratio", "max_growth"}


def fixed_hub_rotors():
    """Flexible blades (3 elements each, Coriolis-coupled) and rigid damped lag blades, each
    rotor on a fully supported hub."""
    flexible = model_data("rotating-blade.toml")
    flexible["rotors"][0]["blades"] = 3
    flexible["rotors"][0]["beams"][0]["elements"] = 3
    rigid = model_data("hammond-rigid.toml")
    rigid["supports"][0]["fix"] = "all"
    rigid["rotors"][0]["roots"][0]["c"] = [500.0]
    return {"flexible": model_from(flexible), "rigid": model_from(rigid)}


@pytest.mark.parametrize(
    "method,kind",
    [
        ("lti", "flexible"),
        ("coleman", "flexible"),
        ("lti", "rigid"),
        ("coleman", "rigid"),
        ("floquet", "rigid"),
    ],
)
def test_fixed_hub_methods_agree(method, kind):
    """A rotor on a fully supported hub is time-invariant in its rotating frame: LTI (one
    blade), Coleman and Floquet (the coupled system of all blades) give the same largest
    growth rate (to round-off: 1e-9 of the largest |γ|) and the same lowest frequencies
    modulo Ω (1e-6). (Floquet only on the rigid blades: an explicit integration through
    the flexible blades' axial modes, ~3e4 rad/s, takes minutes — see docs/integrators.md.)"""
    model = fixed_hub_rotors()[kind]
    speed = 30.0
    reference = system.fixed_hub_system(model).poles(speed).values
    result = run_stability(model, [speed], method)
    values = result.points[0].exponents
    scale = np.max(np.abs(reference))
    np.testing.assert_allclose(result.points[0].max_growth, reference.real.max(), atol=1e-9 * scale)
    low = np.sort(np.abs(reference.imag))[:8]
    if method == "floquet":  # principal harmonic: compare modulo Ω
        low = np.mod(low + speed / 2, speed) - speed / 2
        values = np.mod(values.imag + speed / 2, speed) - speed / 2
    found = np.abs(np.asarray(values.imag if method != "floquet" else values))
    for f in np.abs(low):
        assert np.min(np.abs(found - f)) < 1e-6 * max(f, 1.0), f


def test_campbell_tracks_flap_and_lag():
    """docs/contract/reference-values.md rotating cantilever: tracked by MAC from λ = 0 to 6, the
    first two modes (flap and lag, equal at rest for a round rod) end at ω̄ = 7.3604 (flap)
    and 4.2632 (lag) within 0.3 % / 1 %; a fixed hub gets no whirl label."""
    model = load_model(MODELS / "rotating-blade.toml")
    scale = 13.993  # sqrt(EI/(m L⁴)) of the shipped rod, rad/s (see the file's header)
    result = run_campbell(model, scale * np.linspace(0.0, 6.0, 25), "lti", count=4)
    end = np.sort(2 * np.pi * result.frequency_hz[-1, :2] / scale)
    np.testing.assert_allclose(end[0], 4.2632, rtol=1e-2, err_msg="lag 1 at λ = 6")
    np.testing.assert_allclose(end[1], 7.3604, rtol=3e-3, err_msg="flap 1 at λ = 6")
    assert all(w == "" for row in result.whirl for w in row)
    assert np.all(np.diff(result.frequency_hz[:, :2].max(axis=1)) >= 0)


def test_ground_resonance_whirl_labels():
    """With a moving hub, the regressing lag mode is backward whirl below resonance
    (Coleman & Feingold): at least one tracked mode is labelled BW and one FW."""
    result = run_campbell(load_model(HAMMOND), [10.0, 12.0], "floquet", count=6)
    labels = set(result.whirl[-1])
    assert {"FW", "BW"} <= labels


def test_cli_floquet_json_and_plot(tmp_path, capsys):
    """`whirlmb stability --method floquet --json --plot` writes both; the figure has
    labelled axes with units."""
    out, figure = tmp_path / "out.json", tmp_path / "growth.png"
    status = main(
        [
            "stability",
            HAMMOND,
            "--speeds",
            "20:30:3",
            "--method",
            "floquet",
            "--json",
            str(out),
            "--plot",
            str(figure),
            "--quiet",
        ]
    )
    assert status == 0 and capsys.readouterr().out == ""
    payload = json.loads(out.read_text())
    assert payload["method"] == "floquet" and len(payload["points"]) == 3
    assert figure.stat().st_size > 10_000
    result = run_stability(load_model(HAMMOND), [20.0, 25.0], "floquet")
    fig = result.plot()
    labels = [ax.get_ylabel() for ax in fig.axes] + [fig.axes[-1].get_xlabel()]
    assert "growth rate Re γ (1/s)" in labels and "rotor speed Ω (rad/s)" in labels


def test_cli_campbell(tmp_path, capsys):
    out, figure = tmp_path / "campbell.json", tmp_path / "campbell.png"
    status = main(
        [
            "campbell",
            str(MODELS / "rotating-blade.toml"),
            "--speeds",
            "0:60:7",
            "--json",
            str(out),
            "--plot",
            str(figure),
            "--quiet",
        ]
    )
    assert status == 0
    payload = json.loads(out.read_text())
    assert payload["command"] == "campbell" and len(payload["modes"]) == 8
    assert figure.exists()


def test_periodic_campbell_and_multiplier_figures(tmp_path):
    """The periodic Campbell diagram sizes every harmonic by its participation (rows of a
    Floquet point's participation sum to 1: a property of the Fourier energy split), and
    the multiplier figure draws the unit circle; both write PNGs."""
    from whirlmb.plots import multipliers_plot, periodic_campbell_plot

    result = run_stability(load_model(HAMMOND), [15.0, 26.0, 35.0], "floquet")
    for point in result.points:
        np.testing.assert_allclose(point.participation.sum(axis=1), 1.0, rtol=1e-12)
        np.testing.assert_allclose(
            np.log(np.abs(point.multipliers)) * point.speed / (2 * np.pi),
            point.exponents.real,
            atol=1e-12,
        )
    periodic_campbell_plot(result, tmp_path / "pc.png")
    multipliers_plot(result, tmp_path / "mu.png")
    assert (tmp_path / "pc.png").stat().st_size > 10_000 and (tmp_path / "mu.png").exists()


def test_coleman_campbell_matches_floquet_frequencies():
    """Identical blades on Hammond's hub: Coleman coordinates are exact, so the Coleman
    Campbell diagram's tracked growth rates equal Floquet's (sorted, 1e-6) — and the
    stability figure has a damping-ratio panel in %."""
    model = load_model(HAMMOND)
    speeds = [15.0, 26.0]
    coleman_result = run_campbell(model, speeds, "coleman", count=6)
    for row, speed in zip(coleman_result.growth, speeds):
        floquet_growth = np.sort(floquet(system.periodic_system(model, speed)).exponents.real)
        assert np.min(np.abs(floquet_growth - row.max())) < 1e-6
    fig = run_stability(model, speeds, "floquet").plot()
    assert "damping ratio −Re γ/|γ| (%)" in [ax.get_ylabel() for ax in fig.axes]


def test_frequency_estimate_of_floquet_modes_is_the_undamped_frequency():
    """A structure without rotors is time-invariant: each Floquet mode is an undamped mode,
    whose velocity quotient |qᴴMq̇ / qᴴMq| is its frequency exactly (the estimate that places
    parasitic exponents and that the periodic Campbell diagram uses to pick a band)."""
    from whirlmb.analysis import run_stability
    from whirlmb.model import load_model

    model = load_model(MODELS / "cantilever.toml")
    # a short period (Ω = 500 rad/s) and fine Newmark steps: (ωh)²/12 < 1e-6 below 2000 rad/s
    point = run_stability(
        model, [500.0], "floquet", integrator="newmark", steps=4000, check=False
    ).points[0]
    low = np.flatnonzero(point.estimates < 2000.0)
    assert low.size >= 4
    np.testing.assert_allclose(point.estimates[low], np.abs(point.exponents.imag[low]), rtol=1e-5)


def test_plots_read_unstable_from_the_results():
    """whirlmb.plots does not import the analyses; what it colours as unstable is each
    point's unstable_mask: growth above fem.modal.growth_threshold of its exponents (the
    one definition), consistent with StabilityPoint.unstable and StabilityResult.unstable."""
    import subprocess
    import sys

    from fem.modal import growth_threshold

    code = "import sys, whirlmb.plots; print('whirlmb.analysis' in sys.modules)"
    assert (
        subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        ).stdout.strip()
        == "False"
    )
    result = run_stability(load_model(HAMMOND), [10.0, 26.0], "floquet")
    for point in result.points:
        np.testing.assert_array_equal(
            point.unstable_mask, point.exponents.real > growth_threshold(point.exponents)
        )
        assert point.unstable == bool(point.unstable_mask.any())
    assert list(result.unstable) == [False, True]


def test_campbell_whirl_labels_from_hub_orbits():
    """FW/BW/"" of Campbell modes from the stationary orbits (fem.modal.whirl_sense): a hub
    circling with the rotor (axis z) is forward, against it backward; a blade-only mode, or
    one whose hub motion is round-off (Σ|u|² below ORBIT_PRESENCE of the largest), has none."""
    from whirlmb.campbell import ORBIT_PRESENCE, _whirl

    labels = ["hub.x", "hub.y", ""]
    shapes = np.array(
        [[1.0, 1.0, 0.0, 1e-8], [-1j, 1j, 0.0, -1e-8j], [0.0, 0.0, 1.0, 1.0]], dtype=complex
    )
    assert _whirl(shapes, labels, (0.0, 0.0, 1.0)) == ["FW", "BW", "", ""]
    assert (1e-8) ** 2 * 2 / 2 < ORBIT_PRESENCE
    assert _whirl(shapes, labels, (0.0, 0.0, -1.0)) == ["BW", "FW", "", ""]
