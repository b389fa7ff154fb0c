"""Performance benchmarks of whirlmb (issue 8): prints JSON and writes docs/performance.md.

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=. python3 benchmarks/run.py [--quick] [--json OUT]
                                                                    [--markdown docs/performance.md]
    OPENBLAS_NUM_THREADS=1 PYTHONPATH=. python3 benchmarks/run.py --scale   (benchmarks/scale.py)

Sections (each timed with :func:`time.perf_counter`, wall clock, one BLAS thread):

1. ``floquet_vs_lti`` — the wing–propeller model refined to ≥ 300 DOFs: the LTI eigen-sweep
   (eig of the averaged state matrix per speed, full model) against the Floquet sweep
   (reduced model, Magnus 4, T/N reduction, step-halving self-check) at the same speeds.
2. ``baseline`` — the toolkit's Floquet against the thesis-style baseline of
   :mod:`benchmarks.baseline` on ``hammond-rigid`` (full monodromy) and
   ``ground-resonance-fe`` (the baseline's cost extrapolated from one column over a part of
   the period; that column compared with the toolkit's).
3. ``reduction`` — Floquet exponents of the reduced refined wing–propeller against the full
   model (generalized-α, converged in the tracked modes: 200 vs 400 steps shown), and the
   speed-up.
4. ``scaling`` — cost against DOFs (mesh refinement) and the T/N reduction gain.
5. ``parallel`` — a sweep on 1 and on 2 worker processes; the load average is recorded.
6. ``scale`` — cost against DOFs, 1k to 50k, of the sparse paths: a separate run,
   :mod:`benchmarks.scale` (``--scale``), whose section of docs/performance.md this script
   keeps when it rewrites the file.

Machine data (``lscpu``, memory, load average) are included. Timings on a shared machine
vary; the load average before each section is kept with it.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import time
import tomllib
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from benchmarks.baseline import ThesisBaseline, check_matrices  # noqa: E402
from benchmarks.blocks import read_block, write_atomic  # noqa: E402
from fem import modal, system  # noqa: E402
from fem.reduction import Reduction, reduce_system  # noqa: E402
from whirlmb.analysis import run_stability  # noqa: E402
from whirlmb.model import parse_model  # noqa: E402
from whirlmb.stability.floquet import floquet  # noqa: E402
from whirlmb.stability.integrators import get_integrator  # noqa: E402

MODELS = REPO / "studies" / "models"
WING_REDUCTION = Reduction(stationary_modes=12, blade_modes=4)
WING_STEPS = 120  # Magnus steps per period on the reduced wing (converged, see §1)
TRACK = 8  # tracked modes: the 8 lowest-frequency exponents with Im γ > 0


def load_data(name: str) -> dict:
    return tomllib.loads((MODELS / f"{name}.toml").read_text())


def refined_wing(factor: int):
    """wing-propeller with ``factor`` × its wing (20) and blade (4) elements: 198 DOFs for
    factor 1, 390 for 2, 582 for 3."""
    data = load_data("wing-propeller")
    for beam in data["beams"] + data["rotors"][0]["beams"]:
        beam["elements"] *= factor
    return parse_model(data, f"wing-propeller×{factor}")


def timed(function, *args, **kwargs):
    start = time.perf_counter()
    value = function(*args, **kwargs)
    return value, time.perf_counter() - start


def cpu_seconds() -> float:
    """CPU time (user + system) of this process and its finished worker processes."""
    own, children = (
        resource.getrusage(resource.RUSAGE_SELF),
        resource.getrusage(resource.RUSAGE_CHILDREN),
    )
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def load() -> list[float]:
    return [round(x, 2) for x in os.getloadavg()]


def lowest(exponents, count=TRACK):
    upper = exponents[exponents.imag > 0]
    return upper[np.argsort(np.abs(upper))][:count]


def tracked_error(mine, reference, speed) -> float:
    """max over ``mine`` of the distance to the nearest reference exponent / max(|γ|, Ω)."""
    return float(max(np.min(np.abs(reference - x)) / max(abs(x), speed) for x in mine))


def machine() -> dict:
    lscpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
    keep = (
        "Architecture",
        "CPU(s)",
        "Model name",
        "Thread(s) per core",
        "Core(s) per socket",
        "CPU max MHz",
        "L2 cache",
        "L3 cache",
    )
    cpu = {
        k.strip(): v.strip()
        for k, v in (line.split(":", 1) for line in lscpu.splitlines() if ":" in line)
        if k.strip() in keep
    }
    memory = next(line.split()[1] for line in open("/proc/meminfo") if line.startswith("MemTotal"))
    return {
        "cpu": cpu,
        "memory_gib": round(int(memory) / 2**20, 1),
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "blas_threads": os.environ.get("OPENBLAS_NUM_THREADS"),
    }


# --- 1 ---------------------------------------------------------------------------------
def floquet_vs_lti(speeds) -> dict:
    model = refined_wing(2)
    before = load()
    lti, t_lti = timed(run_stability, model, speeds, "lti")
    flo, t_flo = timed(
        run_stability,
        model,
        speeds,
        "floquet",
        "magnus",
        reduction=WING_REDUCTION,
        steps=WING_STEPS,
    )
    size = system.periodic_system(model, speeds[0]).size
    checks = [dict(p.checks) for p in flo.points]
    steps = {}
    ps = reduce_system(system.periodic_system(model, speeds[-1]), WING_REDUCTION).system
    for n in (60, 120, 240):
        result = floquet(ps, "magnus", steps=n)
        steps[str(n)] = {"step_error": result.step_error, "converged": result.converged}
    return {
        "model": model.name,
        "dofs": size,
        "reduced_dofs": checks[0]["reduced_size"],
        "speeds": list(map(float, speeds)),
        "lti_seconds": t_lti,
        "floquet_seconds": t_flo,
        "ratio": t_flo / t_lti,
        "integrator": "magnus",
        "steps": WING_STEPS,
        "reduction": WING_REDUCTION.to_dict(),
        "floquet_converged": all(c["converged"] for c in checks),
        "reduction_error_estimate": max(c["reduction_error"] for c in checks),
        "step_convergence_at_last_speed": steps,
        "load_before": before,
    }


# --- 2 ---------------------------------------------------------------------------------
def baseline_rigid(speed: float) -> dict:
    model = parse_model(load_data("hammond-rigid"), "hammond-rigid")
    before = load()
    ps = system.periodic_system(model, speed)
    base = ThesisBaseline(model, speed)
    agreement = check_matrices(base, ps, [0.0, 0.37 * ps.period, 0.81 * ps.period])
    base.evaluations = 0
    matrix, t_base = timed(base.monodromy, ps.period, 1e-10, 1e-12)
    result, t_tool = timed(lambda: floquet(system.periodic_system(model, speed)))
    ours = np.sort_complex(result.multipliers)
    theirs = np.sort_complex(np.linalg.eigvals(matrix))
    return {
        "model": model.name,
        "speed": speed,
        "dofs": ps.size,
        "baseline": "RK45 rtol 1e-10 atol 1e-12, one solve_ivp per column, blade quadrature "
        "at every right-hand side",
        "toolkit": "floquet() defaults (DOP853, T/N reduction, self-checks included)",
        "matrix_agreement": agreement,
        "baseline_seconds": t_base,
        "baseline_rhs_evaluations": base.evaluations,
        "toolkit_seconds": t_tool,
        "speedup": t_base / t_tool,
        "multiplier_difference": float(np.max(np.abs(ours - theirs))),
        "load_before": before,
    }


def baseline_fe(speed: float, fraction: float, steps: int) -> dict:
    model = parse_model(load_data("ground-resonance-fe"), "ground-resonance-fe")
    before = load()
    ps = system.periodic_system(model, speed)
    base = ThesisBaseline(model, speed)
    agreement = check_matrices(base, ps, [0.0, 0.37 * ps.period])
    window = fraction * ps.period
    column = ps.size + 1  # a velocity column: excites the blade dynamics
    base.evaluations = 0
    values, t_column = timed(base.column, column, window, 1e-10, 1e-12)
    reference = get_integrator("dop853").monodromy(ps, 0.0, window, rtol=1e-10, atol=1e-12).matrix
    column_error = float(
        np.max(np.abs(values - reference[:, column])) / np.max(np.abs(reference[:, column]))
    )
    estimate = t_column / fraction * 2 * ps.size
    result, t_tool = timed(
        lambda: floquet(system.periodic_system(model, speed), "magnus", steps=steps)
    )
    return {
        "model": model.name,
        "speed": speed,
        "dofs": ps.size,
        "matrix_agreement": agreement,
        "baseline_window_fraction_of_period": fraction,
        "baseline_column_seconds": t_column,
        "baseline_rhs_evaluations": base.evaluations,
        "baseline_column_vs_toolkit_dop853": column_error,
        "baseline_seconds_extrapolated": estimate,
        "extrapolation": "one column over the window, × (period / window) × 2n columns "
        "(explicit RK45: step set by the stiffest mode, uniform in time)",
        "toolkit": f"floquet(magnus, steps={steps}), T/N reduction, self-checks included",
        "toolkit_seconds": t_tool,
        "toolkit_converged": result.converged,
        "toolkit_step_error": result.step_error,
        "speedup": estimate / t_tool,
        "load_before": before,
    }


# --- 3 ---------------------------------------------------------------------------------
def reduction_accuracy(speed: float) -> dict:
    model = refined_wing(2)
    before = load()
    full_ps, t_build = timed(system.periodic_system, model, speed)
    full = {}
    for n in (200, 400):
        result, seconds = timed(floquet, full_ps, "generalized-alpha", steps=n, check=False)
        full[n] = (result, seconds)
    ref = full[400][0].exponents
    rows = []
    for reduction in (Reduction(6, 2), WING_REDUCTION, Reduction(24, 8)):
        reduced, t_reduce = timed(reduce_system, full_ps, reduction)
        result, t_flo = timed(floquet, reduced.system, "magnus", steps=WING_STEPS)
        rows.append(
            {
                "reduction": reduction.to_dict(),
                "reduced_dofs": reduced.system.size,
                "estimate": reduced.error,
                "error_vs_full": tracked_error(lowest(result.exponents), ref, speed),
                "reduce_seconds": t_reduce,
                "floquet_seconds": t_flo,
                "converged": result.converged,
                "speedup_vs_full_generalized_alpha_200": full[200][1] / (t_reduce + t_flo),
            }
        )
    # convergence of the reference in the tracked modes (those of the finest reduction; the
    # lowest |γ| of the full model also holds aliased stiff modes): 200 against 400 steps
    tracked = lowest(result.exponents)
    nearest = [
        np.array([e[np.argmin(np.abs(e - x))] for x in tracked])
        for e in (full[200][0].exponents, ref)
    ]
    ga_change = float(np.max(np.abs(nearest[0] - nearest[1]) / np.maximum(np.abs(tracked), speed)))
    return {
        "model": model.name,
        "speed": speed,
        "dofs": full_ps.size,
        "build_seconds": t_build,
        "full": {
            "integrator": "generalized-alpha",
            "steps_seconds": {str(n): s for n, (_, s) in full.items()},
            "tracked_change_200_vs_400": ga_change,
        },
        "reduced_integrator": f"magnus, {WING_STEPS} steps, with the step-halving self-check",
        "rows": rows,
        "tracked_modes": TRACK,
        "load_before": before,
    }


# --- 4 ---------------------------------------------------------------------------------
def scaling(speed: float, factors) -> dict:
    before = load()
    rows = []
    for factor in factors:
        model = refined_wing(factor)
        ps, t_build = timed(system.periodic_system, model, speed)
        _, t_lti = timed(modal.poles, *ps.averaged())
        reduced, t_reduce = timed(reduce_system, ps, WING_REDUCTION)
        _, t_red = timed(floquet, reduced.system, "magnus", steps=WING_STEPS)
        row = {
            "factor": factor,
            "dofs": ps.size,
            "build_seconds": t_build,
            "lti_seconds": t_lti,
            "reduced_dofs": reduced.system.size,
            "reduce_seconds": t_reduce,
            "reduced_floquet_seconds": t_red,
        }
        if ps.size <= 400:
            _, t_full = timed(floquet, ps, "generalized-alpha", steps=200, check=False)
            row["full_generalized_alpha_200_seconds"] = t_full
        rows.append(row)
    ps = reduce_system(
        system.periodic_system(refined_wing(factors[0]), speed), WING_REDUCTION
    ).system
    _, with_tn = timed(floquet, ps, "magnus", steps=WING_STEPS, reduced=True, check=False)
    _, without_tn = timed(floquet, ps, "magnus", steps=WING_STEPS, reduced=False, check=False)
    rigid = system.periodic_system(parse_model(load_data("hammond-rigid"), "h"), 20.0)
    _, rigid_with = timed(floquet, rigid, reduced=True, check=False)
    _, rigid_without = timed(floquet, rigid, reduced=False, check=False)
    return {
        "rows": rows,
        "speed": speed,
        "load_before": before,
        "tn_reduction": {
            "wing_reduced_magnus": {
                "with": with_tn,
                "without": without_tn,
                "gain": without_tn / with_tn,
                "blades": 3,
            },
            "hammond_dop853": {
                "with": rigid_with,
                "without": rigid_without,
                "gain": rigid_without / rigid_with,
                "blades": 4,
            },
        },
    }


# --- 5 ---------------------------------------------------------------------------------
def parallel(speeds) -> dict:
    """Two sweeps of the refined wing: the LTI eigen-sweep of the full model (seconds per
    point) and the reduced Floquet sweep (a fraction of a second per point)."""
    model = refined_wing(2)
    before = load()
    sweeps = {
        "lti_full": (("lti", None), {}),
        "floquet_reduced": (
            ("floquet", "magnus"),
            dict(reduction=WING_REDUCTION, steps=WING_STEPS),
        ),
    }
    rows = {}
    for name, (args, options) in sweeps.items():
        cpu = cpu_seconds()
        one, t_one = timed(run_stability, model, speeds, *args, workers=1, **options)
        cpu_one, cpu = cpu_seconds() - cpu, cpu_seconds()
        two, t_two = timed(run_stability, model, speeds, *args, workers=2, **options)
        cpu_two = cpu_seconds() - cpu
        rows[name] = {
            "one_worker_seconds": t_one,
            "two_workers_seconds": t_two,
            "speedup": t_one / t_two,
            "identical": one.to_dict() == two.to_dict(),
            "cores_obtained_one": cpu_one / t_one,
            "cores_obtained_two": cpu_two / t_two,
        }
    return {
        "model": model.name,
        "points": len(speeds),
        "sweeps": rows,
        "load_before": before,
        "load_after": load(),
    }


# --- report ------------------------------------------------------------------------------
def markdown(results: dict) -> str:
    m, f, b, r, s, p = (
        results[k]
        for k in ("machine", "floquet_vs_lti", "baseline", "reduction", "scaling", "parallel")
    )
    g = lambda x: f"{x:.3g}"  # noqa: E731
    lines = [
        "# Performance",
        "",
        "Measured by `benchmarks/run.py` (one run, all sections; regenerate with",
        "`OPENBLAS_NUM_THREADS=1 PYTHONPATH=. python3 benchmarks/run.py`). Wall-clock seconds,",
        "one BLAS thread per process. The machine is shared with other jobs, so the 1-minute",
        "load average before each section is given with it (2 cores: a load above 2 means the",
        "timings include waiting for a core).",
        "",
        "## Using it",
        "",
        "- `whirlmb stability MODEL --speeds A:B:N --workers 2` runs the speeds on two processes;",
        "  `--scheduler tcp://HOST:8786` on a Dask cluster (`pip install 'whirlmb[dask]'`). Results",
        "  do not depend on either (tests/whirlmb/test_sweep.py).",
        "- With `--json OUT`, finished speeds go to `OUT.partial.jsonl` at once; after a crash or",
        "  Ctrl-C the same command with `--resume` computes only the missing speeds.",
        "- `whirlmb stability MODEL --speeds A:B:N` needs no options: `--method auto` runs the exact",
        "  eigen-analysis or Coleman system where one is exact, and otherwise the default Floquet",
        "  path, which reduces the model when its own band error estimate allows it, chooses the",
        "  scheme from the system's stiffness (implicit Newmark on stiff FE models) and the steps",
        "  from the band, and refines until the in-band exponents converge (docs/integrators.md,",
        '  "The default path"). `--integrator`, `--steps` and `--reduce S,B` override each choice.',
        "  Read `verdict`, `converged` and `reduction` in the JSON.",
        "",
        "## Machine",
        "",
        f"{m['cores']} CPUs, {m['memory_gib']} GiB RAM, Python {m['python']}, numpy {m['numpy']}, "
        f"OPENBLAS_NUM_THREADS={m['blas_threads']}. `lscpu`: "
        + "; ".join(f"{k}: {v}" for k, v in m["cpu"].items())
        + ".",
        f"Benchmark started {results['started']}, took {g(results['total_seconds'])} s.",
        "",
        "## 1. Floquet sweep against the LTI eigen-sweep",
        "",
        f"`{f['model']}` ({f['dofs']} DOFs), {len(f['speeds'])} speeds "
        f"{g(f['speeds'][0])}–{g(f['speeds'][-1])} rad/s; load {f['load_before'][0]}.",
        "",
        "| sweep | what | seconds | ratio |",
        "|---|---|---|---|",
        f"| LTI | eig of the averaged state matrix, full model, per speed | {g(f['lti_seconds'])} | 1 |",
        f"| Floquet | reduced to {f['reduced_dofs']} DOFs ({f['reduction']['stationary_modes']} "
        f"stationary + {f['reduction']['blade_modes']}/blade modes), Magnus {f['steps']} steps, "
        f"T/N, step-halving check | {g(f['floquet_seconds'])} | {g(f['ratio'])} |",
        "",
        f"Goal ≤ 10×: {'met' if f['ratio'] <= 10 else 'NOT met'}. All Floquet points converged: "
        f"{f['floquet_converged']}; largest reduction-error estimate {g(f['reduction_error_estimate'])}. "
        "Both timings include building the periodic system at every speed; the Floquet timing "
        "includes the reduction and its error estimate (the full averaged system's poles "
        "nearest the origin by shift-invert Arnoldi).",
        "",
        "Without the reduction the cheapest full-model Floquet run (generalized-α, 200 steps, no "
        "self-check, and not converged in the stiff modes) costs "
        + "; ".join(
            f"{g(w['full_generalized_alpha_200_seconds'] / w['lti_seconds'])}× the LTI eig at "
            f"{w['dofs']} DOFs"
            for w in s["rows"]
            if "full_generalized_alpha_200_seconds" in w
        )
        + " (section 4): the reduction is what keeps Floquet near the LTI cost.",
        "",
        "Step convergence of the reduced system at the last speed (Magnus, estimated exponent error "
        "relative to max(|γ|, Ω) must be < 1e-5 for `converged`):",
        "",
        "| steps | step_error 1/s | converged |",
        "|---|---|---|",
    ]
    lines += [
        f"| {n} | {g(v['step_error'])} | {v['converged']} |"
        for n, v in f["step_convergence_at_last_speed"].items()
    ]
    br, bf = b["rigid"], b["fe"]
    lines += [
        "",
        "## 2. Toolkit against the thesis-style baseline",
        "",
        "`benchmarks/baseline.py`: matrices rebuilt at every right-hand side (blade inertia "
        "re-integrated by quadrature), one `solve_ivp` (RK45, rtol 1e-10, atol 1e-12) per "
        "monodromy column. Its matrices agree with the toolkit's harmonic series to "
        f"{g(max(br['matrix_agreement'], bf['matrix_agreement']))} (relative).",
        "",
        "| model | DOFs | baseline s | toolkit s | speed-up | same result |",
        "|---|---|---|---|---|---|",
        f"| {br['model']} (Ω = {br['speed']:g}) | {br['dofs']} | {g(br['baseline_seconds'])} "
        f"({br['baseline_rhs_evaluations']} RHS) | {g(br['toolkit_seconds'])} | {g(br['speedup'])}× | "
        f"multipliers differ by {g(br['multiplier_difference'])} |",
        f"| {bf['model']} (Ω = {bf['speed']:g}) | {bf['dofs']} | {g(bf['baseline_seconds_extrapolated'])} "
        f"(extrapolated) | {g(bf['toolkit_seconds'])} | {g(bf['speedup'])}× | column over "
        f"{bf['baseline_window_fraction_of_period']:g} T differs from DOP853 by "
        f"{g(bf['baseline_column_vs_toolkit_dop853'])} |",
        "",
        f"The FE baseline is extrapolated: one column over {bf['baseline_window_fraction_of_period']:g} "
        f"of the period took {g(bf['baseline_column_seconds'])} s ({bf['baseline_rhs_evaluations']} "
        f"right-hand sides); explicit RK45 steps are limited by the stiffest mode, uniformly in "
        f"time, so a full column costs ×{g(1 / bf['baseline_window_fraction_of_period'])} and the "
        f"monodromy 2n = {2 * bf['dofs']} columns. Toolkit: {bf['toolkit']}, converged "
        f"{bf['toolkit_converged']}. Loads {br['load_before'][0]}, {bf['load_before'][0]}.",
        "",
        "## 3. Reduction: accuracy and speed-up",
        "",
        f"`{r['model']}` ({r['dofs']} DOFs) at Ω = {r['speed']:g} rad/s; load {r['load_before'][0]}. "
        f"Reference: the full model, generalized-α 400 steps (the tracked exponents change by "
        f"{g(r['full']['tracked_change_200_vs_400'])} relative from 200 to 400 steps; "
        f"{g(r['full']['steps_seconds']['200'])} s for 200 steps without self-check). Error: the "
        f"{r['tracked_modes']} lowest-frequency exponents, distance to the nearest full-model "
        "exponent / max(|γ|, Ω). Reduced: "
        f"{r['reduced_integrator']}.",
        "",
        "| stationary, blade modes | DOFs | estimate | error vs full | reduce + Floquet s | speed-up | converged |",
        "|---|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {w['reduction']['stationary_modes']}, {w['reduction']['blade_modes']} | "
        f"{w['reduced_dofs']} | {g(w['estimate'])} | {g(w['error_vs_full'])} | "
        f"{g(w['reduce_seconds'] + w['floquet_seconds'])} | "
        f"{g(w['speedup_vs_full_generalized_alpha_200'])}× | {w['converged']} |"
        for w in r["rows"]
    ]
    lines += [
        "",
        "Speed-up: the full model's generalized-α 200-step monodromy (no self-check, the "
        "cheapest full-model Floquet run) over the reduced run (reduction with its estimate, "
        "Magnus, self-check).",
        "",
        "## 4. Cost against DOFs; T/N reduction",
        "",
        f"Wing–propeller meshes (×factor wing and blade elements), Ω = {s['speed']:g} rad/s; load "
        f"{s['load_before'][0]}.",
        "",
        "| factor | DOFs | build s | LTI eig s | full gen-α 200 s | reduced DOFs | reduce s | reduced Floquet s |",
        "|---|---|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {w['factor']} | {w['dofs']} | {g(w['build_seconds'])} | {g(w['lti_seconds'])} | "
        f"{g(w['full_generalized_alpha_200_seconds']) if 'full_generalized_alpha_200_seconds' in w else '—'} | "
        f"{w['reduced_dofs']} | {g(w['reduce_seconds'])} | {g(w['reduced_floquet_seconds'])} |"
        for w in s["rows"]
    ]
    tn = s["tn_reduction"]
    lines += [
        "",
        "T/N reduction (integrate T/N instead of T), Floquet without the self-check:",
        "",
        "| system | N | with s | without s | gain |",
        "|---|---|---|---|---|",
        f"| reduced wing–propeller, Magnus | {tn['wing_reduced_magnus']['blades']} | "
        f"{g(tn['wing_reduced_magnus']['with'])} | {g(tn['wing_reduced_magnus']['without'])} | "
        f"{g(tn['wing_reduced_magnus']['gain'])}× |",
        f"| hammond-rigid, DOP853 | {tn['hammond_dop853']['blades']} | {g(tn['hammond_dop853']['with'])} | "
        f"{g(tn['hammond_dop853']['without'])} | {g(tn['hammond_dop853']['gain'])}× |",
        "",
        "## 5. Parallel sweep",
        "",
        f"`{p['model']}` (refined, factor 2), {p['points']} speeds; `run_stability(..., workers=N)` "
        "(ProcessPoolExecutor).",
        "",
        "| sweep | 1 worker s | 2 workers s | speed-up | cores obtained (1 → 2 workers) | identical results |",
        "|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {name} | {g(w['one_worker_seconds'])} | {g(w['two_workers_seconds'])} | "
        f"{g(w['speedup'])}× | {w['cores_obtained_one']:.2f} → {w['cores_obtained_two']:.2f} | "
        f"{w['identical']} |"
        for name, w in p["sweeps"].items()
    ]
    best = max(w["speedup"] for w in p["sweeps"].values())
    lines += [
        "",
        f"Load average before {p['load_before']}, after {p['load_after']} (1, 5, 15 min). "
        f"Goal ≥ 1.7× (best sweep): {'met' if best >= 1.7 else 'NOT met'}. A second worker only "
        'helps when a core is free. "Cores obtained" is the CPU seconds of the sweep\'s '
        "processes over the wall seconds: where it stays near 1 with two workers, the other "
        "core was held by other jobs on the machine during that measurement and the speed-up "
        "measures the CPU share the sweep got, not the executor.",
        "",
    ]
    return "\n".join(lines)


OTHER_BLOCKS = ("defaults", "scale")  # blocks of docs/performance.md other scripts own


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer speeds (a smoke run)")
    parser.add_argument("--json", default=None, help="also write the JSON here")
    parser.add_argument("--markdown", default=str(REPO / "docs" / "performance.md"))
    parser.add_argument(
        "--scale", action="store_true", help="run the scale benchmark (benchmarks/scale.py)"
    )
    args, rest = parser.parse_known_args(argv)
    if args.scale:
        from benchmarks import scale

        return scale.main(rest + ["--markdown", args.markdown])
    if rest:
        parser.error(f"unrecognized arguments: {' '.join(rest)}")
    start = time.perf_counter()
    count = 3 if args.quick else 6
    speeds = list(np.linspace(400.0, 600.0, count))
    results = {"started": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "machine": machine()}
    sections = [
        ("floquet_vs_lti", lambda: floquet_vs_lti(speeds)),
        (
            "baseline",
            lambda: {
                "rigid": baseline_rigid(20.0),
                "fe": baseline_fe(31.42, 0.01 if args.quick else 0.02, 80),
            },
        ),
        ("reduction", lambda: reduction_accuracy(500.0)),
        ("scaling", lambda: scaling(500.0, (1, 2) if args.quick else (1, 2, 3))),
        ("parallel", lambda: parallel(list(np.linspace(400.0, 600.0, count)))),
    ]
    for name, section in sections:
        print(f"benchmark: {name} …", file=sys.stderr, flush=True)
        results[name], seconds = timed(section)
        print(f"benchmark: {name} {seconds:.1f} s", file=sys.stderr, flush=True)
    results["total_seconds"] = time.perf_counter() - start
    text = json.dumps(results, indent=1, default=float)
    print(text)
    if args.json:
        Path(args.json).write_text(text + "\n")
    if args.markdown:
        path = Path(args.markdown)  # the blocks of benchmarks/defaults.py and scale.py kept
        kept = "".join("\n" + block for name in OTHER_BLOCKS if (block := read_block(path, name)))
        write_atomic(path, markdown(results) + kept.rstrip("\n") + "\n")


if __name__ == "__main__":
    main()
