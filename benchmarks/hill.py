"""Hill's method on the FE ground-resonance model with dissimilar blades: time and agreement.

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=. python3 benchmarks/hill.py [--quick] [--json OUT]
                                                                  [--dop853]

The model is ``tests/stability/test_hill.py::dissimilar_ground_resonance`` (390 DOFs: 16 elements
per blade, in-plane hinge with a 1e5 N m/rad spring, lag dampers on three blades of four)
and its reduction ``DISSIMILAR_REDUCTION`` (6 blade modes, static corrections: 58 DOFs), at 19 and 27 rad/s (both
unstable). Per case: Hill with the automatic H (shift-invert), its H history, eigenvalues
computed, ``converged`` and ``growth_error``; Floquet on the reduced model (Magnus,
400 and 800 steps, Richardson-extrapolated: order 4) as the reference; with ``--dop853``
also DOP853 at rtol 1e-10 (~3 min per speed). ``--quick``: reduced model only.
Sections:

* ``cases`` — the above.
* ``first_order`` — the former implementation (dense eig of the first-order FFT Hill
  matrix, H = 8) on the reduced model, for comparison.
* ``crossover`` — dense against shift-invert on the reduced model at small H: the basis of
  ``DENSE_LIMIT``.

Timings: wall clock (``perf_counter``) and CPU time of this process (``process_time``); on a
shared machine the CPU time is the steadier one. The load average is recorded per section.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from fem.reduction import reduce_system  # noqa: E402
from tests.stability import test_hill  # noqa: E402
from whirlmb.stability.floquet import floquet  # noqa: E402
from whirlmb.stability.hill import hill  # noqa: E402
from whirlmb.stability.hill_first_order import hill_first_order  # noqa: E402

SPEEDS = (19.0, 27.0)  # rad/s


def timed(function, *args, **kwargs):
    """(result, wall s, CPU s)."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = function(*args, **kwargs)
    return result, time.perf_counter() - wall, time.process_time() - cpu


def hill_case(system) -> dict:
    result, wall, cpu = timed(hill, system)
    return {
        "dofs": int(system.size),
        "wall_s": round(wall, 2),
        "cpu_s": round(cpu, 2),
        "max_growth": result.max_growth,
        "harmonics": result.harmonics,
        "history": [[h, g] for h, g in result.history],
        "converged": result.converged,
        "warnings": list(result.warnings),
        "growth_error": result.growth_error,
        "in_band": int(result.in_band.sum()),
        "exponents": int(result.exponents.size),
        "eigenvalues_computed": int(result.eigenvalues.size),
        "solver": result.solver,
        "residual": result.residual,
    }


def floquet_reference(system, dop853: bool) -> dict:
    out = {}
    for steps in (400, 800):
        result, wall, cpu = timed(floquet, system, integrator="magnus", steps=steps, check=False)
        out[f"magnus_{steps}"] = {"max_growth": result.max_growth, "cpu_s": round(cpu, 2)}
    fine, coarse = out["magnus_800"]["max_growth"], out["magnus_400"]["max_growth"]
    out["magnus_richardson"] = fine + (fine - coarse) / 15.0
    if dop853:
        result, wall, cpu = timed(floquet, system, rtol=1e-10, atol=1e-12, check=False)
        out["dop853_1e-10"] = {"max_growth": result.max_growth, "cpu_s": round(cpu, 2)}
    return out


def crossover(system) -> list[dict]:
    rows = []
    for harmonics in (1, 2, 3, 4):
        row = {"harmonics": harmonics, "order": 2 * system.size * (2 * harmonics + 1)}
        for solver in ("dense", "shift-invert"):
            result, wall, cpu = timed(hill, system, harmonics, solver=solver, check=False)
            row[solver] = {"cpu_s": round(cpu, 2), "max_growth": result.max_growth}
        rows.append(row)
    return rows


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="reduced model only")
    parser.add_argument("--dop853", action="store_true", help="DOP853 reference as well")
    parser.add_argument("--json", help="write the results here")
    args = parser.parse_args(argv)
    report: dict = {"cases": [], "load_average": os.getloadavg()}
    reduced_27 = None
    for speed in SPEEDS:
        full = test_hill.dissimilar_ground_resonance(speed)
        reduced = reduce_system(full, test_hill.DISSIMILAR_REDUCTION).system
        reduced_27 = reduced
        case = {"speed": speed, "reduced": hill_case(reduced)}
        if not args.quick:
            case["full"] = hill_case(full)
        case["floquet_reduced"] = floquet_reference(reduced, args.dop853)
        case["load_average"] = os.getloadavg()
        report["cases"].append(case)
        print(json.dumps(case, indent=1), flush=True)
    result, wall, cpu = timed(hill_first_order, reduced_27, 8)
    report["first_order"] = {
        "speed": SPEEDS[-1],
        "harmonics": 8,
        "cpu_s": round(cpu, 2),
        "wall_s": round(wall, 2),
        "max_growth": result.max_growth,
        "load_average": os.getloadavg(),
    }
    print(json.dumps(report["first_order"], indent=1), flush=True)
    report["crossover"] = crossover(reduced_27)
    print(json.dumps(report["crossover"], indent=1), flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1))
    return report


if __name__ == "__main__":
    main()
