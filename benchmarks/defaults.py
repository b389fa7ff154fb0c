"""The defaults as a new user meets them: the acceptance cases of the issue "Fast and right by
default", measured in one run, printed as ratios, written into docs/performance.md.

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=. python3 benchmarks/defaults.py [--quick] [--json OUT]
                                                                     [--markdown docs/performance.md]

Each case runs :func:`whirlmb.analysis.run_stability` — what ``whirlmb stability`` runs —
with no options beyond the method, and times it with :func:`time.perf_counter` (wall clock,
one BLAS thread, assembly included). Cases:

1. ``ground_resonance`` — the thesis FE ground-resonance model (four clamped steel rods of 16
   elements from the hub centre, Hammond's hub, partial coupling; 386 coordinates) at 19, 27
   and 28 rad/s: the default Floquet and ``auto`` against the exact Coleman system, cost per
   speed and growth-rate difference.
2. ``dissimilar`` — the same model with an in-plane hinge, a stiff spring and a damper at
   every root, one damper inoperative (Coleman not exact): the default Floquet per speed,
   its ``converged``, Hill's method at the same speeds; with Exudyn installed, the Exudyn
   cross-check at 27 rad/s (growth ± uncertainty, seconds).
3. ``wing_propeller`` — the wing–propeller model with 20 wing and 4 × 8 blade elements,
   full coupling, no reduction keys: the default Floquet sweep of 11 speeds against the LTI
   eigen-sweep of the same speeds.
4. ``disk_on_shaft`` — a shaft of 24 elements on two bearings with a rigid 3-blade disk, full
   coupling: default Floquet against the LTI whirl frequencies and time.

The sections of docs/performance.md between ``<!-- defaults:begin -->`` and
``<!-- defaults:end -->`` are this script's; the rest of the file is left as it is.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from benchmarks.blocks import markers, write_block  # noqa: E402
from fem import system  # noqa: E402
from tests.helpers import model_data, model_from  # noqa: E402
from tests.stability.fe_models import disk_on_shaft, ground_resonance_16  # noqa: E402
from whirlmb.analysis import METHODS, run_stability  # noqa: E402

BEGIN, END = markers("defaults")
REPEAT = 3  # ground resonance: each method timed three times, the least kept


def timed(function, *args, **kwargs):
    start = time.perf_counter()
    value = function(*args, **kwargs)
    return value, time.perf_counter() - start


def load() -> float:
    return os.getloadavg()[0]


def sweep(model, speeds, method, repeat=1):
    """(points, seconds per speed) of ``run_stability`` by ``method``; the least time of
    ``repeat`` runs (the machine is shared: the least is the cost, the rest is waiting)."""
    runs = [timed(run_stability, model, list(speeds), method) for _ in range(repeat)]
    return runs[0][0].points, min(seconds for _, seconds in runs) / len(speeds)


def ground_resonance(speeds) -> dict:
    model, rows = ground_resonance_16(), []
    for speed in speeds:
        (coleman,), t_coleman = sweep(model, [speed], "coleman", REPEAT)
        (floquet,), t_floquet = sweep(model, [speed], "floquet", REPEAT)
        (auto,), t_auto = sweep(model, [speed], "auto", REPEAT)
        rows.append(
            {
                "speed": speed,
                "coleman": coleman.max_growth,
                "floquet": floquet.max_growth,
                "floquet_error_estimate": floquet.growth_error,
                "converged": floquet.converged,
                "auto_method": auto.method,
                "difference": abs(floquet.max_growth - coleman.max_growth),
                "seconds": {"coleman": t_coleman, "floquet": t_floquet, "auto": t_auto},
                "reduction": dict(floquet.checks).get("reduction"),
                "steps": dict(floquet.checks).get("steps"),
            }
        )
    return {"load": load(), "coordinates": system.periodic_system(model, 1.0).size, "rows": rows}


def dissimilar(speeds) -> dict:
    model, rows = ground_resonance_16(dissimilar=True), []
    for speed in speeds:
        (floquet,), t_floquet = sweep(model, [speed], "floquet")
        row = {
            "speed": speed,
            "floquet": floquet.max_growth,
            "floquet_error_estimate": floquet.growth_error,
            "converged": floquet.converged,
            "seconds": {"floquet": t_floquet},
            "reduction": dict(floquet.checks).get("reduction"),
        }
        if "hill" in METHODS:
            (hill,), t_hill = sweep(model, [speed], "hill")
            row.update(hill=hill.max_growth, hill_converged=hill.converged)
            row["seconds"]["hill"] = t_hill
            row["difference"] = abs(floquet.max_growth - hill.max_growth)
        rows.append(row)
    return {"load": load(), "rows": rows, "exudyn": dissimilar_exudyn()}


def dissimilar_exudyn() -> dict | None:
    """The Exudyn cross-check of the dissimilar model at 27 rad/s against the default Floquet
    path (:func:`tests.crosscheck.models.dissimilar_crosscheck`, as in
    tests/crosscheck/test_dissimilar_blades.py); None without Exudyn."""
    try:
        import exudyn  # noqa: F401
    except ImportError:
        return None
    from tests.crosscheck.models import (
        DISSIMILAR_MESH_ERROR,
        DISSIMILAR_REVOLUTIONS,
        dissimilar_crosscheck,
    )

    result, seconds = timed(dissimilar_crosscheck)
    tolerance = result.uncertainty + DISSIMILAR_MESH_ERROR
    return {
        "speed": result.speed,
        "growth": result.simulated_growth,
        "uncertainty": result.uncertainty,
        "reference": result.floquet_max_growth,
        "difference": result.difference,
        "mesh_error": DISSIMILAR_MESH_ERROR,
        "agrees": bool(abs(result.difference) < tolerance),
        "seconds": seconds,
        "simulation_seconds": result.wall_time,
        "revolutions": DISSIMILAR_REVOLUTIONS,
        "duration": result.duration,
        "step": result.step,
        "exudyn_version": result.exudyn_version,
    }


def wing_propeller_model():
    """wing-propeller.toml with 20 wing elements and 4 blades of 8 elements (unreduced input)."""
    data = model_data("wing-propeller.toml")
    data.pop("reduction", None)
    data["beams"][0]["elements"], data["beams"][1]["elements"] = 10, 10
    data["rotors"][0]["blades"] = 4
    data["rotors"][0]["beams"][0]["elements"] = 8
    return model_from(data, "wing-propeller-4x8")


def wing_propeller(speeds) -> dict:
    model = wing_propeller_model()
    lti, t_lti = sweep(model, speeds, "lti")
    floquet, t_floquet = sweep(model, speeds, "floquet")
    return {
        "load": load(),
        "coordinates": system.periodic_system(model, speeds[0]).size,
        "speeds": list(speeds),
        "seconds_per_speed": {"lti": t_lti, "floquet": t_floquet},
        "ratio": t_floquet / t_lti,
        "converged": all(p.converged for p in floquet),
        "max_growth": max(p.max_growth for p in floquet),
        "methods": sorted({p.method for p in floquet}),
        "reduction": dict(floquet[0].checks).get("reduction"),
    }


def disk_on_shaft_case(speeds) -> dict:
    model = disk_on_shaft()
    lti, t_lti = sweep(model, speeds, "lti")
    floquet, t_floquet = sweep(model, speeds, "floquet")
    worst, spurious = 0.0, 0
    for a, b in zip(lti, floquet):
        band = b.band
        reference = np.sort(
            a.exponents[(a.exponents.imag > 0) & (np.abs(a.exponents) <= band)].imag
        )
        mine = np.sort(b.exponents[b.exponents.imag > 0].imag)
        spurious += abs(mine.size - reference.size)
        if mine.size == reference.size and mine.size:
            worst = max(worst, float(np.max(np.abs(mine - reference) / reference)))
    return {
        "load": load(),
        "coordinates": system.periodic_system(model, speeds[0]).size,
        "speeds": list(speeds),
        "frequency_error": worst,
        "spurious_in_band": spurious,
        "max_growth": max(p.max_growth for p in floquet),
        "seconds_per_speed": {"lti": t_lti, "floquet": t_floquet},
        "ratio": t_floquet / t_lti,
    }


def markdown(results: dict) -> str:
    g = results["ground_resonance"]
    lines = [
        BEGIN,
        "## The defaults, as a new user meets them (`benchmarks/defaults.py`)",
        "",
        "`run_stability(model, speeds, method)` with no other option (what `whirlmb stability "
        "MODEL --speeds …` runs), assembly included, per speed; regenerate with "
        "`OPENBLAS_NUM_THREADS=1 PYTHONPATH=. python3 benchmarks/defaults.py`. Run "
        f"{results['started']} in {results['seconds']:.0f} s.",
        "",
        f"**Thesis FE ground resonance** ({g['coordinates']} coordinates, 4 × 16 elements, "
        f"partial coupling; load {g['load']:.1f}; each time the least of {REPEAT} runs). Acceptance: default Floquet ≤ 3 × Coleman "
        "per speed, `auto` ≤ Coleman, growth within 1e-3 1/s of Coleman.",
        "",
        "| Ω (rad/s) | Coleman (1/s) | default Floquet (1/s) | difference | Floquet / Coleman | "
        "auto / Coleman | auto ran | reduction, steps |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in g["rows"]:
        s = r["seconds"]
        lines.append(
            f"| {r['speed']:g} | {r['coleman']:.6f} | {r['floquet']:.6f} | {r['difference']:.1e} | "
            f"{s['floquet'] / s['coleman']:.2f} | {s['auto'] / s['coleman']:.2f} | "
            f"{r['auto_method']} | {r['reduction']}; {r['steps']} steps |"
        )
    d = results["dissimilar"]
    lines += [
        "",
        f"**Dissimilar blades** (one lag damper inoperative; load {d['load']:.1f}). Acceptance: "
        "default Floquet ≤ 10 s per speed, converged, within 1e-3 1/s of Hill.",
        "",
        "| Ω (rad/s) | default Floquet (1/s) | converged | seconds | Hill (1/s) | difference |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for r in d["rows"]:
        hill = f"{r['hill']:.6f}" if "hill" in r else "—"
        diff = f"{r['difference']:.1e}" if "difference" in r else "—"
        lines.append(
            f"| {r['speed']:g} | {r['floquet']:.6f} | {r['converged']} | "
            f"{r['seconds']['floquet']:.2f} | {hill} | {diff} |"
        )
    x = d.get("exudyn")
    if x:
        lines += [
            "",
            f"Exudyn cross-check at {x['speed']:g} rad/s (Exudyn {x['exudyn_version']}, "
            f"{x['revolutions']} revolutions = {x['duration']:.2f} s at "
            f"{x['step'] * 1e3:.2f} ms, 16 linear beam elements per blade): growth "
            f"{x['growth']:.4f} ± {x['uncertainty']:.4f} 1/s against the default Floquet "
            f"{x['reference']:.6f} (difference {x['difference']:+.4f}; acceptance: within the "
            f"uncertainty plus the 16-element twin's mesh error {x['mesh_error']} 1/s, "
            f"docs/crosscheck.md: {x['agrees']}), {x['seconds']:.0f} s.",
        ]
    w = results["wing_propeller"]
    s = results["disk_on_shaft"]
    lines += [
        "",
        f"**Wing–propeller, unreduced input** ({w['coordinates']} coordinates: 20 wing and 4 × 8 "
        f"blade elements, full coupling; {len(w['speeds'])} speeds; load {w['load']:.1f}). "
        f"Default Floquet {w['seconds_per_speed']['floquet']:.2f} s per speed against the LTI "
        f"eig sweep's {w['seconds_per_speed']['lti']:.2f} s: **ratio {w['ratio']:.2f}** "
        f"(acceptance ≤ 2); converged at every speed: {w['converged']}; largest growth "
        f"{w['max_growth']:.1e} 1/s; {w['reduction']}.",
        "",
        f"**Disk on shaft** ({s['coordinates']} coordinates, isotropic rotor; load "
        f"{s['load']:.1f}). Default Floquet against the LTI whirl frequencies in the band: "
        f"largest relative difference {s['frequency_error']:.1e} (acceptance 1e-5), "
        f"{s['spurious_in_band']} spurious values, largest growth {s['max_growth']:.1e} 1/s "
        f"(acceptance ≤ 1e-6), time ratio {s['ratio']:.2f} (acceptance ≤ 10).",
        END,
    ]
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer speeds (a smoke run)")
    parser.add_argument("--json", default=None)
    parser.add_argument("--markdown", default=str(REPO / "docs" / "performance.md"))
    args = parser.parse_args(argv)
    start = time.perf_counter()
    results = {"started": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
    results["ground_resonance"] = ground_resonance([27.0] if args.quick else [19.0, 27.0, 28.0])
    results["dissimilar"] = dissimilar([27.0] if args.quick else [19.0, 27.0])
    wing_speeds = np.linspace(400.0, 600.0, 3 if args.quick else 11).tolist()
    results["wing_propeller"] = wing_propeller(wing_speeds)
    results["disk_on_shaft"] = disk_on_shaft_case(
        [314.16] if args.quick else [100.0, 200.0, 314.16]
    )
    results["seconds"] = time.perf_counter() - start
    print(json.dumps(results, indent=1, default=float))
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1, default=float))
    if args.markdown:
        write_block(Path(args.markdown), "defaults", markdown(results))


if __name__ == "__main__":
    main()
