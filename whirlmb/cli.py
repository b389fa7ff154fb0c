"""The ``whirlmb`` command (MODEL_FORMAT.md, "Command line").

Bad input — a model file, a key, an option — prints one line naming file, key and reason
on standard error and exits with status 2; no traceback. Results are written atomically.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
from pathlib import Path

from whirlmb.errors import ModelError

EXIT_BAD_INPUT = 2
METHODS = ("floquet", "lti", "coleman")


class UsageError(ModelError):
    """A bad command-line option (``file`` holds the option's name)."""


class _Parser(argparse.ArgumentParser):
    """argparse with its errors as one-line :class:`UsageError` (exit 2, no usage dump)."""

    def error(self, message):
        hint = " (a value starting with '-' needs '=', e.g. --speeds=-1:2:3)" \
            if "expected one argument" in message else ""
        raise UsageError(self.prog, "", message + hint)


def parse_speeds(text: str, option: str = "--speeds") -> list[float]:
    """``START:STOP:COUNT`` → COUNT speeds from START to STOP inclusive (rad/s)."""
    parts = text.split(":")
    if len(parts) != 3:
        raise UsageError(option, "", f"expected START:STOP:COUNT (e.g. 2:40:39), got '{text}'")
    try:
        start, stop = float(parts[0]), float(parts[1])
        count = int(parts[2])
    except ValueError:
        raise UsageError(option, "", f"START and STOP must be numbers and COUNT a whole number, "
                                     f"got '{text}'") from None
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise UsageError(option, "", f"START and STOP must be finite, got '{text}'")
    if count < 1:
        raise UsageError(option, "", f"COUNT must be at least 1, got {count}")
    if start < 0 or stop < start:
        raise UsageError(option, "", f"need 0 <= START <= STOP, got '{text}'")
    if count == 1:
        if start != stop:
            raise UsageError(option, "", f"COUNT 1 needs START == STOP, got '{text}'")
        return [start]
    step = (stop - start) / (count - 1)
    return [start + i * step for i in range(count)]


def write_json_atomic(path: str, payload: dict):
    """Write ``payload`` as JSON to ``path`` via a temporary file and a rename."""
    target = Path(path)
    if target.parent and not target.parent.exists():
        raise UsageError("--json", "", f"directory '{target.parent}' does not exist")
    if target.is_dir():
        raise UsageError("--json", "", f"'{target}' is a directory")
    handle, temporary = tempfile.mkstemp(prefix=f".{target.name}.", dir=target.parent or ".")
    try:
        with os.fdopen(handle, "w") as out:
            json.dump(payload, out, indent=1)
            out.write("\n")
        os.replace(temporary, target)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


def _progress(iterable, description: str):
    """A progress bar on a terminal, silence otherwise."""
    if not sys.stderr.isatty():
        return iterable
    from tqdm import tqdm
    return tqdm(iterable, desc=description, unit="speed", file=sys.stderr)


# --- commands ------------------------------------------------------------------------
def cmd_modes(args) -> dict:
    from whirlmb.analysis import run_modes
    from whirlmb.model import load_model
    if args.count is not None and args.count < 1:
        raise UsageError("--count", "", f"must be at least 1, got {args.count}")
    result = run_modes(load_model(args.model), args.count or 10)
    if not args.quiet:
        print(f"{result.model}: {len(result.frequency_hz)} modes at rest")
        for i, f in enumerate(result.frequency_hz, 1):
            print(f"  {i:3d}  {f:12.5f} Hz")
    return result.to_dict()


def cmd_stability(args) -> dict:
    from whirlmb.analysis import run_stability
    from whirlmb.model import load_model
    speeds = parse_speeds(args.speeds)
    _check_plot_path(args.plot)
    model = load_model(args.model)
    options = {} if args.steps is None else {"steps": args.steps}
    if args.steps is not None and args.steps < 1:
        raise UsageError("--steps", "", f"must be at least 1, got {args.steps}")
    if args.integrator is not None:
        from whirlmb.stability.integrators import get_integrator
        try:
            get_integrator(args.integrator)
        except ValueError as exc:
            raise UsageError("--integrator", "", str(exc)) from None
    result = run_stability(model, speeds, args.method, args.integrator,
                           progress=lambda s: _progress(s, args.method), **_sweep_options(args),
                           reduction=_reduction(args.reduce), **options)
    if args.plot:
        result.plot(args.plot)
    if not args.quiet:
        print(f"{result.model}: method {result.method}, {len(speeds)} speeds")
        print(f"  {'speed rad/s':>12} {'max growth 1/s':>15}  lowest frequencies Hz")
        for p in result.points:
            freqs = " ".join(f"{f:9.4f}" for f in sorted(set(round(x, 6) for x in p.frequency_hz))[:4])
            print(f"  {p.speed:12.4f} {p.max_growth:15.6g}  {freqs}")
        unstable = [p.speed for p in result.points if p.unstable]
        print(f"  unstable at {len(unstable)} of {len(speeds)} speeds"
              + (f": {unstable[0]:g} … {unstable[-1]:g} rad/s" if unstable else ""))
    return result.to_dict()


def cmd_campbell(args) -> dict:
    from whirlmb.campbell import run_campbell
    from whirlmb.model import load_model
    speeds = parse_speeds(args.speeds)
    _check_plot_path(args.plot)
    model = load_model(args.model)
    result = run_campbell(model, speeds, args.method, args.count,
                          progress=lambda s: _progress(s, "campbell"), **_sweep_options(args))
    if args.plot and args.method == "floquet":
        from whirlmb.analysis import run_stability
        from whirlmb.plots import periodic_campbell_plot
        sweep = run_stability(model, speeds, "floquet", progress=lambda s: _progress(s, "floquet"),
                              workers=args.workers, scheduler=args.scheduler)
        periodic_campbell_plot(sweep, args.plot,
                               max_frequency_hz=1.2 * float(result.frequency_hz.max()))
    elif args.plot:
        result.plot(args.plot)
    if not args.quiet:
        print(f"{result.model}: Campbell diagram ({result.method}), {len(speeds)} speeds, "
              f"{result.frequency_hz.shape[1]} modes tracked")
        for m in range(result.frequency_hz.shape[1]):
            print(f"  mode {m + 1:2d}: {result.frequency_hz[0, m]:9.4f} → "
                  f"{result.frequency_hz[-1, m]:9.4f} Hz {result.whirl[-1][m]}")
    return result.to_dict()


# --- sweeps: executor, journal, reduction (whirlmb/sweep.py, fem/reduction.py) -----------
def _sweep_options(args) -> dict:
    """Executor and journal keywords of ``run_stability`` / ``run_campbell``; the journal is
    ``OUT.partial.jsonl`` next to ``--json OUT``, removed once OUT is written."""
    from whirlmb.sweep import journal_path
    if args.workers is not None and args.workers < 1:
        raise UsageError("--workers", "", f"must be at least 1, got {args.workers}")
    if args.resume and not args.json:
        raise UsageError("--resume", "", "needs --json OUT: the partial results it continues "
                                         "are kept next to OUT")
    args.journal = journal_path(args.json) if args.json else None
    if args.journal is not None and not args.journal.parent.is_dir():
        raise UsageError("--json", "", f"directory '{args.journal.parent}' does not exist")
    return {"workers": args.workers, "scheduler": args.scheduler, "journal": args.journal,
            "resume": args.resume}


def _reduction(text):
    """``--reduce S,B`` → Reduction(S stationary modes, B modes per blade); 'all' keeps a block."""
    if text is None:
        return None
    from fem.assembly import StructureError
    from fem.reduction import Reduction
    parts = text.split(",")
    try:
        counts = [None if p.strip() == "all" else int(p) for p in parts]
        if len(counts) != 2:
            raise ValueError
        return Reduction(*counts)
    except ValueError:
        raise UsageError("--reduce", "", f"expected STATIONARY,BLADE mode counts (whole numbers "
                                         f"or 'all'), e.g. 12,4; got '{text}'") from None
    except StructureError as exc:
        raise UsageError("--reduce", "", exc.reason) from None


def _sweep_arguments(p, reduce: bool):
    p.add_argument("--workers", type=int, default=None,
                   help="worker processes for the sweep (default 1)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the sweep on a Dask distributed scheduler (needs whirlmb[dask])")
    p.add_argument("--resume", action="store_true",
                   help="continue an interrupted run from OUT.partial.jsonl (needs --json OUT)")
    if reduce:
        p.add_argument("--reduce", default=None, metavar="S,B",
                       help="modal reduction: S stationary modes, B modes per blade ('all' keeps)")


def _check_plot_path(path):
    if path is not None and not Path(path).resolve().parent.is_dir():
        raise UsageError("--plot", "", f"directory of '{path}' does not exist")


def cmd_study(args):
    from studies import STUDIES, load
    if args.name not in STUDIES:
        raise UsageError("study", "", f"unknown study '{args.name}'; choose one of "
                                      + ", ".join(sorted(STUDIES)))
    out = args.out or f"out/{args.name}"
    if not args.quiet:
        print(f"study {args.name}: running, results into {out}/", flush=True)
    report = load(args.name).main(out)
    if not args.quiet:
        print(f"study {args.name}: report {report}")
    return None


def cmd_crosscheck(args) -> dict:
    from whirlmb.model import load_model
    _check_plot_path(args.plot)
    model = load_model(args.model)
    if not math.isfinite(args.speed) or args.speed <= 0:
        raise UsageError("--speed", "", f"must be a positive rotor speed in rad/s, got {args.speed}")
    options = {}
    if args.velocity is not None:
        if not math.isfinite(args.velocity) or args.velocity < 0:
            raise UsageError("--velocity", "", f"must be an airspeed >= 0 in m/s, got {args.velocity}")
        if model.aero is None:
            raise ModelError(model.path, "aero", "--velocity needs an [aero] table in the model")
        options["velocity"] = args.velocity
    if args.reference is not None:
        options["reference"] = args.reference
    from crosscheck import plot_crosscheck, run_crosscheck
    result = run_crosscheck(model, args.speed, **options)
    if args.plot:
        plot_crosscheck(result, args.plot)
    if not args.quiet:
        print(f"{model.name} at {args.speed:g} rad/s (Exudyn {result.exudyn_version}): "
              f"Floquet growth {result.floquet_max_growth:.6g} 1/s, simulated "
              f"{result.simulated_growth:.6g} ± {result.uncertainty:.2g} 1/s")
    return result.to_dict()


def cmd_flutter(args) -> dict:
    from whirlmb.flutter import run_flutter
    from whirlmb.model import load_model
    velocities = parse_speeds(args.velocities, "--velocities")
    _check_plot_path(args.plot)
    model = load_model(args.model)
    if model.aero is None:
        raise ModelError(model.path, "aero", "the model has no [aero] table: flutter needs "
                                             "density, flow and [[aero.strips]]")
    if args.speed is not None and not (math.isfinite(args.speed) and args.speed >= 0):
        raise UsageError("--speed", "", f"must be a rotor speed >= 0 in rad/s, got {args.speed}")
    result = run_flutter(model, velocities, args.speed, args.method,
                         progress=lambda s: _progress(s, "flutter"))
    if args.plot:
        result.plot(args.plot)
    if not args.quiet:
        how = result.method if result.transform is None else f"{result.method}, {result.transform}"
        print(f"{result.model}: flutter ({how}, {result.aerodynamics}), {len(velocities)} "
              f"airspeeds {velocities[0]:g} … {velocities[-1]:g} m/s")
        if result.flutter_speed is None and result.points and result.points[0].unstable:
            print(f"  already unstable at {velocities[0]:g} m/s (largest growth "
                  f"{result.points[0].max_growth:.4g} 1/s): no crossing in this range")
        elif result.flutter_speed is None:
            print("  no flutter in this airspeed range")
        else:
            print(f"  flutter speed {result.flutter_speed:.4f} m/s, "
                  f"frequency {result.flutter_frequency:.4f} rad/s")
    return result.to_dict()


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="whirlmb", description=(
        "Stability of structures with spinning rotors (whirl flutter, ground resonance)."))
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("modes", help="undamped modes of the structure at rest")
    p.add_argument("model")
    p.add_argument("--count", type=int, default=None, help="number of modes (default 10)")
    _common(p, cmd_modes)

    p = sub.add_parser("stability", help="characteristic exponents over a speed sweep")
    p.add_argument("model")
    p.add_argument("--speeds", required=True, help="START:STOP:COUNT in rad/s, e.g. 2:40:39")
    p.add_argument("--method", choices=METHODS, default="floquet")
    p.add_argument("--integrator", default=None,
                   help="Floquet integrator (default dop853; see docs/integrators.md)")
    p.add_argument("--steps", type=int, default=None, help="steps per period (fixed-step integrators)")
    p.add_argument("--plot", default=None, metavar="OUT.png")
    _sweep_arguments(p, reduce=True)
    _common(p, cmd_stability)

    p = sub.add_parser("campbell", help="Campbell diagram over a speed sweep")
    p.add_argument("model")
    p.add_argument("--speeds", required=True)
    p.add_argument("--method", choices=("lti", "coleman", "floquet"), default="lti",
                   help="floquet draws the periodic diagram (every harmonic, sized by participation)")
    p.add_argument("--count", type=int, default=None, help="modes to track (default 8)")
    p.add_argument("--plot", default=None, metavar="OUT.png")
    _sweep_arguments(p, reduce=False)
    _common(p, cmd_campbell)

    p = sub.add_parser("crosscheck", help="Floquet against an Exudyn time simulation")
    p.add_argument("model")
    p.add_argument("--speed", type=float, required=True, help="rotor speed Ω (rad/s)")
    p.add_argument("--velocity", type=float, default=None,
                   help="airspeed (m/s): apply the model's quasi-steady aerodynamic loads "
                        "in the simulation and the reference (default: none)")
    p.add_argument("--reference", choices=("floquet", "coleman"), default=None,
                   help="linear reference: Floquet (default) or the exact Coleman system "
                        "(identical blades; fast for stiff flexible models)")
    p.add_argument("--plot", default=None, metavar="OUT.png")
    _common(p, cmd_crosscheck)

    p = sub.add_parser("flutter", help="aeroelastic stability over airspeed")
    p.add_argument("model")
    p.add_argument("--velocities", required=True,
                   help="START:STOP:COUNT airspeeds in m/s, e.g. 100:160:13")
    p.add_argument("--speed", type=float, default=None,
                   help="rotor speed in rad/s (models with rotors; default the nominal)")
    p.add_argument("--method", choices=("pk", "k", "floquet"), default=None,
                   help="pk (default; with rotors on the Coleman system when N >= 3 identical "
                        "blades), k (V-g, no rotors) or floquet (rotors, quasi-steady strips; "
                        "the default when Coleman does not apply)")
    p.add_argument("--plot", default=None, metavar="OUT.png")
    _common(p, cmd_flutter)

    p = sub.add_parser("study", help="run a study: figures and report.md into --out")
    p.add_argument("name")
    p.add_argument("--out", default=None, help="output folder (default out/NAME)")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.set_defaults(handler=cmd_study, json=None)
    return parser


def _common(p, handler):
    p.add_argument("--json", default=None, metavar="OUT", help="write results as JSON")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.set_defaults(handler=handler)


def main(argv=None) -> int:
    try:
        args = build_parser().parse_args(argv)
        payload = args.handler(args)
        if args.json:
            write_json_atomic(args.json, payload)
            if getattr(args, "journal", None) is not None and args.journal.exists():
                args.journal.unlink()       # the sweep's partial results, now in OUT
    except ModelError as exc:
        print(f"whirlmb: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:
        print(f"whirlmb: error: {exc.filename or ''}: {exc.strerror}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("whirlmb: interrupted", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
