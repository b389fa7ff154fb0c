"""Scale benchmark: cost of the sparse paths against the number of DOFs (1k to 50k).

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=. python3 benchmarks/scale.py [--quick] [--budget S]
        [--markdown docs/performance.md] [--json benchmarks/results.json]

(also ``python3 benchmarks/run.py --scale``). Models are generated in code from the shipped
files, refined to about 1k, 2k, 5k, 10k, 20k and 50k DOFs:

* ``goland`` — the Goland wing (studies/models/goland.toml), 6 DOFs per element;
* ``ground-resonance`` — the thesis FE ground-resonance model with its four steel-rod blades
  clamped at the hub centre and refined (24 DOFs per blade element), Ω = 27 rad/s (inside
  the unstable band);
* ``wing-propeller`` — the wing–propeller model with wing and blades refined together
  (5 wing elements per blade element), Ω = 500 rad/s.

Analyses, each in its own process (wall time by ``time.perf_counter``, peak memory as that
process's ``ru_maxrss``; assembly included and also reported alone):

* ``modes`` — :func:`fem.system.rest_system` and its 6 lowest undamped modes;
* ``lti`` — the time-averaged coupled system's poles with ``|s| ≤ band`` (the rest system's
  for the wing without rotor);
* ``coleman`` — :func:`whirlmb.stability.coleman.coleman` with ``bound=band``;
* ``floquet`` — the reduced Floquet analysis: assembly, ``reduce_system(ps,
  Reduction(cutoff=3 band, static=True), band=band)`` and ``floquet(reduced,
  integrator="newmark", steps=FLOQUET_STEPS)``.

``band = 2 max(N, 2) Ω`` for the rotors (N blades), 1000 rad/s for the wing. Least-squares
slopes of log(seconds) against log(DOFs) per family and analysis; the acceptance lines of the
issue "Fast and right by default" as limits from the same run: ``whirlmb modes`` on the
Goland wing with 2000 elements (the CLI in a subprocess, interpreter start-up and imports
included) ≤ 5 s and ≤ 1 GB, Coleman at one speed on the 5000-DOF rotor ≤ 30 s. A case whose
time, extrapolated from the smaller sizes by the family's slope, would exceed the per-case
limit or the remaining budget is skipped with the reason printed. The table goes into the
scale section of docs/performance.md (between markers; the other sections are left alone),
the raw numbers into ``benchmarks/results.json`` under ``"scale"`` (other keys kept).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from benchmarks.blocks import markers, write_block  # noqa: E402
from fem.periodic import SPARSE_SIZE  # noqa: E402

MODELS = REPO / "studies" / "models"
SIZES = (1000, 2000, 5000, 10000, 20000, 50000)
QUICK_SIZES = (1000, 2000, 5000)
ANALYSES = ("modes", "lti", "coleman", "floquet")
FAMILIES = {  # analyses each family has
    "goland": ("modes", "lti"),
    "ground-resonance": ANALYSES,
    "wing-propeller": ANALYSES,
}
SPEEDS = {"ground-resonance": 27.0, "wing-propeller": 500.0}
WING_BAND = 1000.0  # rad/s, the wing alone
FLOQUET_STEPS = 200  # Newmark steps per period of the reduced system
CASE_LIMIT = 240.0  # s, one case at most (a case predicted above this is skipped)
BUDGET = 900.0  # s, the whole run (~15 minutes)
GOLAND_CLI_ELEMENTS = 2000
MARK_BEGIN, MARK_END = markers("scale")


# --- models ------------------------------------------------------------------------------
def load_data(name: str) -> dict:
    return tomllib.loads((MODELS / f"{name}.toml").read_text())


def refined(family: str, dofs: int):
    """The ``family`` model refined to about ``dofs`` degrees of freedom (parsed model)."""
    from whirlmb.model import parse_model

    if family == "goland":
        data = load_data("goland")
        data["beams"][0]["elements"] = max(1, round(dofs / 6))
    elif family == "ground-resonance":
        data = load_data("ground-resonance-fe")
        rotor = data["rotors"][0]
        rotor["nodes"]["root"] = [0.0, 0.0, 0.0]  # blades clamped at the hub centre
        rotor["beams"][0]["elements"] = max(1, round((dofs - 2) / 24))
    elif family == "wing-propeller":
        data = load_data("wing-propeller")
        data.pop("aero", None)
        blade = max(1, round(dofs / 78))  # 6 × (2 × 5 wing + 3 blades) DOFs per blade element
        for beam in data["beams"]:
            beam["elements"] = 5 * blade
        data["rotors"][0]["beams"][0]["elements"] = blade
    else:
        raise ValueError(f"unknown family {family!r}")
    return parse_model(data, f"{family}-{dofs}")


def band(family: str, model) -> float:
    """The band (rad/s) of a family: 2 max(N, 2) Ω for a rotor, WING_BAND for the wing."""
    if not model.rotors:
        return WING_BAND
    rotor = model.rotors[0]
    return 2.0 * max(rotor.blades, 2) * SPEEDS[family]


# --- one case, in its own process ------------------------------------------------------------
def run_case(family: str, analysis: str, dofs: int) -> dict:
    """Run one analysis on one refined model; seconds of assembly and of the whole case."""
    from fem import modal, system
    from fem.reduction import Reduction, reduce_system
    from fem.threads import single_blas_thread
    from whirlmb.stability.coleman import coleman
    from whirlmb.stability.floquet import floquet

    model = refined(family, dofs)
    width = band(family, model)
    out = {"family": family, "analysis": analysis, "target_dofs": dofs, "band": width}
    with single_blas_thread():
        start = time.perf_counter()
        if analysis == "modes" or not model.rotors:
            built = system.rest_system(model)
            out["assembly_seconds"] = time.perf_counter() - start
            out["dofs"], out["sparse"] = built.mass.shape[0], built.is_sparse
            if analysis == "modes":
                out["frequency_hz"] = [float(f) for f in built.modes(6).frequency_hz]
            else:
                poles = built.poles(bound=width)
                out["poles"], out["max_growth"] = int(poles.values.size), poles.max_growth
        else:
            ps = system.periodic_system(model, SPEEDS[family])
            out["assembly_seconds"] = time.perf_counter() - start
            out["dofs"], out["sparse"] = ps.size, ps.is_sparse
            if analysis == "lti":
                poles = modal.poles(*ps.averaged(), bound=width)
                out["poles"], out["max_growth"] = int(poles.values.size), poles.max_growth
            elif analysis == "coleman":
                result = coleman(ps, bound=width)
                out["poles"], out["max_growth"] = int(result.exponents.size), result.max_growth
                out["periodicity"] = result.periodicity
            else:
                reduced = reduce_system(ps, Reduction(cutoff=3 * width, static=True), band=width)
                out["reduce_seconds"] = time.perf_counter() - start - out["assembly_seconds"]
                result = floquet(reduced.system, integrator="newmark", steps=FLOQUET_STEPS)
                out["reduced_dofs"] = reduced.system.size
                out["reduction_error"] = reduced.error
                out["max_growth"] = result.max_growth
                out["steps"] = FLOQUET_STEPS
        out["seconds"] = time.perf_counter() - start
    return out


def in_subprocess(arguments, timeout: float) -> tuple[str, float, float, str]:
    """(stdout, wall seconds, peak RSS MB, stderr tail) of ``python3 arguments`` in a child
    process (its own ``ru_maxrss`` through ``os.wait4``); raises TimeoutError."""
    env = dict(os.environ, PYTHONPATH=str(REPO), OPENBLAS_NUM_THREADS="1")
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        start = time.perf_counter()
        child = subprocess.Popen([sys.executable, *arguments], stdout=out, stderr=err, env=env)
        deadline = start + timeout
        while True:
            pid, status, usage = os.wait4(child.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() > deadline:
                child.kill()
                os.wait4(child.pid, 0)
                raise TimeoutError(f"over {timeout:.0f} s")
            time.sleep(0.05)
        wall = time.perf_counter() - start
        child.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0), err.seek(0)
        text, error = out.read().decode(), err.read().decode()
    if child.returncode != 0:
        raise RuntimeError(error.strip().splitlines()[-1] if error.strip() else "failed")
    return text, wall, usage.ru_maxrss / 1024.0, error[-500:]


def slope(points) -> float | None:
    """Least-squares slope of log(seconds) against log(DOFs), None with fewer than 2."""
    if len(points) < 2:
        return None
    x, y = np.log([p[0] for p in points]), np.log([p[1] for p in points])
    return float(np.polyfit(x, y, 1)[0])


def predicted(points, dofs: int) -> float:
    """Seconds at ``dofs`` extrapolated from the measured (DOFs, seconds) points."""
    if not points:
        return 0.0
    exponent = slope(points) if len(points) >= 2 else 1.0
    n, t = points[-1]
    return t * (dofs / n) ** max(exponent, 1.0)


# --- the whole run ------------------------------------------------------------------------------
def goland_cli(elements: int) -> dict:
    """``whirlmb modes`` on the Goland wing with ``elements`` elements, in a subprocess."""
    data = (MODELS / "goland.toml").read_text()
    text = data.replace("elements = 20 ", f"elements = {elements} ", 1)
    assert text != data, "goland.toml: the element count line moved"
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / f"goland-{elements}.toml"
        path.write_text(text)
        out, wall, rss, _ = in_subprocess(["-m", "whirlmb.cli", "modes", str(path)], CASE_LIMIT)
        _, bare, bare_rss, _ = in_subprocess(["-c", "import whirlmb.cli"], CASE_LIMIT)
    return {
        "elements": elements,
        "dofs": 6 * elements,
        "seconds": wall,
        "peak_rss_mb": rss,
        "import_seconds": bare,
        "import_rss_mb": bare_rss,
        "output_head": out.splitlines()[:3],
    }


def run_all(sizes, budget: float) -> dict:
    start = time.perf_counter()
    cases, skipped = [], []
    for family, analyses in FAMILIES.items():
        for analysis in analyses:
            points = []
            for dofs in sizes:
                elapsed = time.perf_counter() - start
                # extrapolated only within one storage (dense costs do not predict sparse ones)
                alike = [(n, t) for n, t, sparse in points if sparse == (dofs > SPARSE_SIZE)]
                guess = predicted(alike, dofs)
                remaining = budget - elapsed
                if guess > min(CASE_LIMIT, remaining):
                    reason = (
                        f"predicted {guess:.0f} s from the smaller sizes (slope "
                        f"{slope(alike) or 1:.2f}) > limit {min(CASE_LIMIT, remaining):.0f} s"
                    )
                    skipped.append(
                        {"family": family, "analysis": analysis, "dofs": dofs, "reason": reason}
                    )
                    print(f"scale: skip {family} {analysis} {dofs}: {reason}", file=sys.stderr)
                    continue
                arguments = [__file__, "--case", f"{family}:{analysis}:{dofs}"]
                try:
                    text, wall, rss, _ = in_subprocess(arguments, min(CASE_LIMIT, remaining) + 30)
                except (TimeoutError, RuntimeError) as exc:
                    skipped.append(
                        {"family": family, "analysis": analysis, "dofs": dofs, "reason": str(exc)}
                    )
                    print(f"scale: {family} {analysis} {dofs}: {exc}", file=sys.stderr)
                    break
                case = json.loads(text)
                case.update(process_seconds=wall, peak_rss_mb=rss, load=os.getloadavg()[0])
                cases.append(case)
                points.append((case["dofs"], case["seconds"], case["sparse"]))
                print(
                    f"scale: {family} {analysis} {case['dofs']} DOFs: {case['seconds']:.2f} s "
                    f"({case['assembly_seconds']:.2f} assembly), {rss:.0f} MB",
                    file=sys.stderr,
                )
    slopes, sparse_slopes = {}, {}
    for family, analyses in FAMILIES.items():
        for analysis in analyses:
            mine = [c for c in cases if (c["family"], c["analysis"]) == (family, analysis)]
            slopes[f"{family}:{analysis}"] = slope([(c["dofs"], c["seconds"]) for c in mine])
            sparse_slopes[f"{family}:{analysis}"] = slope(
                [(c["dofs"], c["seconds"]) for c in mine if c["sparse"]]
            )
    return {"cases": cases, "skipped": skipped, "slopes": slopes, "sparse_slopes": sparse_slopes}


def acceptance(results: dict) -> list[dict]:
    """The issue's limits, measured in this run."""
    cli = results["goland_cli"]
    rows = [
        {
            "what": f"`whirlmb modes`, Goland wing, {cli['elements']} elements ({cli['dofs']} DOFs), wall",
            "value": cli["seconds"],
            "limit": 5.0,
            "unit": "s",
        },
        {
            "what": f"`whirlmb modes`, Goland wing, {cli['elements']} elements, peak RSS",
            "value": cli["peak_rss_mb"] / 1024.0,
            "limit": 1.0,
            "unit": "GB",
        },
    ]
    coleman = [
        c
        for c in results["cases"]
        if c["analysis"] == "coleman"
        and c["family"] == "ground-resonance"
        and c["target_dofs"] == 5000
    ]
    if coleman:
        c = coleman[0]
        rows.append(
            {
                "what": f"Coleman at one speed, ground-resonance rotor, {c['dofs']} DOFs (assembly included)",
                "value": c["seconds"],
                "limit": 30.0,
                "unit": "s",
            }
        )
    for row in rows:
        row["met"] = row["value"] <= row["limit"]
        row["ratio"] = row["value"] / row["limit"]
    return rows


def markdown(results: dict) -> str:
    g = lambda x: f"{x:.3g}"  # noqa: E731
    lines = [
        MARK_BEGIN,
        "## 6. Scale: cost against DOFs (sparse end to end)",
        "",
        f"Measured by `benchmarks/scale.py` (one run, {results['started']}, "
        f"{g(results['total_seconds'])} s; regenerate with "
        "`OPENBLAS_NUM_THREADS=1 PYTHONPATH=. python3 benchmarks/scale.py`). Each case in its "
        "own process: wall seconds of the case (assembly included; the interpreter start is "
        "not), the assembly alone, and the process's peak RSS. Load average "
        f"{results['load_before']} before, {results['load_after']} after (2 cores). Above "
        "2000 coordinates the systems are stored sparse (`fem.system.use_sparse`); eigenvalues "
        "by shift-invert on one sparse LU (`fem.modal`).",
        "",
        'Acceptance (issue "Fast and right by default"), from this run:',
        "",
        "| what | measured | limit | ratio | met |",
        "|---|---|---|---|---|",
    ]
    for row in results["acceptance"]:
        lines.append(
            f"| {row['what']} | {g(row['value'])} {row['unit']} | {g(row['limit'])} {row['unit']} | "
            f"{g(row['ratio'])} | {'yes' if row['met'] else 'NO'} |"
        )
    cli = results["goland_cli"]
    lines += [
        "",
        f"The CLI time includes starting Python and importing the toolkit: "
        f"{g(cli['import_seconds'])} s and {g(cli['import_rss_mb'])} MB for `import whirlmb.cli` "
        "alone in the same run.",
        "",
        "Cost against DOFs. Slopes: least-squares slope of log(seconds) against log(DOFs) "
        "(1 = linear) over the sparse sizes (above 2000 coordinates, the default storage "
        "there) and over all sizes (the dense default at 1k and 2k: dense `eigh` for the modes "
        "and dense (5, n, n) coefficients cost more at 2k than the sparse path at 5k).",
        "",
        "| model | analysis | slope sparse | slope all | "
        + " | ".join(f"~{s // 1000}k" for s in results["sizes"])
        + " |",
        "|---|---|---|---|" + "---|" * len(results["sizes"]),
    ]
    for family, analyses in FAMILIES.items():
        for analysis in analyses:
            cells = []
            for size in results["sizes"]:
                case = next(
                    (
                        c
                        for c in results["cases"]
                        if (c["family"], c["analysis"], c["target_dofs"])
                        == (family, analysis, size)
                    ),
                    None,
                )
                cells.append(
                    "skipped"
                    if case is None
                    else f"{g(case['seconds'])} s, {case['peak_rss_mb']:.0f} MB ({case['dofs']})"
                )
            fitted = [
                results[key].get(f"{family}:{analysis}") for key in ("sparse_slopes", "slopes")
            ]
            lines.append(
                f"| {family} | {analysis} | "
                + " | ".join("—" if x is None else f"{x:.2f}" for x in fitted)
                + " | "
                + " | ".join(cells)
                + " |"
            )
    lines += [
        "",
        "Cells: seconds, peak MB (exact DOFs). What each analysis computes: `modes` — the rest "
        "system and its 6 lowest modes; `lti` — the averaged system's poles with |s| ≤ band "
        f"(band = 2 max(N, 2) Ω: 216 rad/s for ground resonance, 3000 rad/s for the "
        f"wing–propeller; {WING_BAND:g} rad/s for the wing); `coleman` — multi-blade "
        "coordinates, poles with |s| ≤ band; `floquet` — assembly, reduction "
        "(`Reduction(cutoff=3 band, static=True)`, band error estimate) and "
        f'`floquet(reduced, integrator="newmark", steps={FLOQUET_STEPS})`.',
        "",
        "Reduced Floquet details (reduced size, band error estimate, largest growth rate 1/s):",
        "",
        "| model | DOFs | reduce s | reduced DOFs | band error | max growth |",
        "|---|---|---|---|---|---|",
    ]
    for c in results["cases"]:
        if c["analysis"] == "floquet":
            lines.append(
                f"| {c['family']} | {c['dofs']} | {g(c['reduce_seconds'])} | {c['reduced_dofs']} | "
                f"{g(c['reduction_error'])} | {g(c['max_growth'])} |"
            )
    if results["skipped"]:
        lines += [
            "",
            "Skipped: "
            + "; ".join(
                f"{s['family']} {s['analysis']} ~{s['dofs']}: {s['reason']}"
                for s in results["skipped"]
            )
            + ".",
        ]
    lines += [
        "",
        "Accuracy at these sizes. The finest meshes are far past any physical need (at 50k "
        "DOFs the blade elements are 2.5 mm long on a 26 mm rod, the wing's 1.1 mm) and their "
        "stiffness ratios reach the round-off of double precision: a mode's frequency carries "
        "an error of about eps ω_max²/ω² (the wing–propeller's chordwise bending, 100 × the flap "
        "stiffness, makes ω_max largest). The band error above is that round-off — in the "
        "full and in the reduced system alike — growing as h⁻⁴ with the mesh: from 1e-13 at "
        "386 DOFs to 3e-5 (ground resonance) and 6e-3 (wing–propeller) at 50k. The numbers "
        "here measure cost; the accuracy tests are in `tests/` (shift-invert against dense "
        "solutions and analytic values at mid size).",
        MARK_END,
    ]
    return "\n".join(lines) + "\n"


def merge_json(path: Path, results: dict) -> None:
    """``results`` under the key "scale" of the JSON at ``path``, other keys kept."""
    data = json.loads(path.read_text()) if path.exists() else {}
    data["scale"] = results
    path.write_text(json.dumps(data, indent=1, default=float) + "\n")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--case", help=argparse.SUPPRESS)  # family:analysis:dofs (child)
    parser.add_argument("--quick", action="store_true", help="sizes 1k, 2k, 5k only")
    parser.add_argument("--budget", type=float, default=BUDGET, help="seconds for the run")
    parser.add_argument("--markdown", default=str(REPO / "docs" / "performance.md"))
    parser.add_argument("--json", default=str(REPO / "benchmarks" / "results.json"))
    args = parser.parse_args(argv)
    if args.case:
        family, analysis, dofs = args.case.split(":")
        print(json.dumps(run_case(family, analysis, int(dofs)), default=float))
        return
    start = time.perf_counter()
    sizes = QUICK_SIZES if args.quick else SIZES
    results = {
        "started": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "sizes": list(sizes),
        "load_before": [round(x, 2) for x in os.getloadavg()],
    }
    results["goland_cli"] = goland_cli(GOLAND_CLI_ELEMENTS)
    print(
        f"scale: whirlmb modes, Goland {GOLAND_CLI_ELEMENTS} elements: {results['goland_cli']['seconds']:.2f} s",
        file=sys.stderr,
    )
    results.update(run_all(sizes, args.budget - (time.perf_counter() - start)))
    results["acceptance"] = acceptance(results)
    results["load_after"] = [round(x, 2) for x in os.getloadavg()]
    results["total_seconds"] = time.perf_counter() - start
    for row in results["acceptance"]:
        print(
            f"scale: {row['what']}: {row['value']:.3g} {row['unit']} (limit {row['limit']:g}, "
            f"ratio {row['ratio']:.2f}): {'met' if row['met'] else 'NOT met'}"
        )
    for key, value in results["sparse_slopes"].items():
        every = results["slopes"][key]
        print(
            f"scale: slope {key}: sparse sizes {'—' if value is None else f'{value:.2f}'}, "
            f"all {'—' if every is None else f'{every:.2f}'}"
        )
    if args.markdown:
        write_block(Path(args.markdown), "scale", markdown(results))
    if args.json:
        merge_json(Path(args.json), results)


if __name__ == "__main__":
    main()
