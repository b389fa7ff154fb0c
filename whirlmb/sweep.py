"""Sweeps over independent points on an executor, resumable through a JSON-lines journal.

A sweep evaluates ``task(item)`` for every item (e.g. a rotor speed in rad/s). Points are
independent, so they run on

* the calling process (``workers`` 1 or ``None``, no scheduler),
* a :class:`concurrent.futures.ProcessPoolExecutor` with ``workers`` processes, or
* a Dask distributed cluster (``scheduler`` = its address, e.g. ``tcp://host:8786``, or a
  ``dask.distributed.Client``); dask is an optional extra (``pip install whirlmb[dask]``).

Every finished point is appended to the ``journal`` (one JSON line, flushed and fsynced)
as it completes, in completion order. A run that is interrupted (Ctrl-C, SIGKILL) loses
only the points in flight; ``resume=True`` reads the journal and computes only the points
that are missing. The journal's first line holds a ``signature`` of the sweep (model,
method, options …); resuming a journal written with another signature is refused. A
truncated last line (a kill during a write) is ignored. Results are returned in item order
whatever the completion order, so they do not depend on the executor or worker count.

Floats are written by :mod:`json` with ``repr`` precision, so a resumed point is bit-for-bit
the one that was computed.
"""

from __future__ import annotations

import copyreg
import json
import os
import types
import uuid
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

from fem.threads import single_blas_thread
from whirlmb.errors import ModelError

JOURNAL_FORMAT = "whirlmb-sweep-1"


def _mappingproxy(items: dict) -> types.MappingProxyType:
    return types.MappingProxyType(items)


# Model objects hold read-only mappings; make them picklable for worker processes and Dask.
copyreg.pickle(types.MappingProxyType, lambda m: (_mappingproxy, (dict(m),)))


class SweepError(ModelError):
    """A bad executor option or journal (``file`` names the option or the journal)."""


@dataclass(frozen=True)
class Codec:
    """How one point's result is written to and read back from the journal (JSON values)."""

    encode: Callable[[Any], Any]
    decode: Callable[[Any], Any]


IDENTITY = Codec(lambda value: value, lambda value: value)


def journal_path(json_path: str | os.PathLike) -> Path:
    """The partial file kept next to ``--json OUT``: ``OUT.partial.jsonl``."""
    path = Path(json_path)
    return path.with_name(path.name + ".partial.jsonl")


# --- journal -------------------------------------------------------------------------------
def read_journal(path: Path, signature: dict) -> dict[int, Any] | None:
    """Encoded results by item index from a journal written with ``signature``; ``None``
    when there is no journal (no file, or killed before its header was written)."""
    if not path.exists():
        return None
    with open(path) as handle:
        lines = handle.read().split("\n")
    records = []
    for number, line in enumerate(lines):
        if not line.strip():
            continue
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError:
            if number >= len(lines) - 2:  # the last line, cut short by a kill
                break
            raise SweepError(
                str(path),
                "",
                f"line {number + 1} is not JSON: the journal is damaged; delete it to start again",
            ) from None
    if not records:
        return None
    if records[0].get("format") != JOURNAL_FORMAT:
        raise SweepError(str(path), "", "not a whirlmb sweep journal")
    if records[0].get("signature") != _plain(signature):
        raise SweepError(
            str(path),
            "",
            "written by a different sweep (model, method, speeds "
            "or options differ): delete it or drop --resume",
        )
    return {int(r["index"]): r["value"] for r in records[1:]}


def _plain(value):
    """``value`` as it reads back from JSON (tuples become lists …)."""
    return json.loads(json.dumps(value))


class _Journal:
    """Appends one JSON line per finished point, flushed to disk at once."""

    def __init__(self, path: Path | None, signature: dict, fresh: bool):
        self.path = path
        self.handle = None
        if path is None:
            return
        if not path.parent.is_dir():
            raise SweepError(str(path), "", f"directory '{path.parent}' does not exist")
        self.handle = open(path, "w" if fresh else "a")
        if fresh:
            self._write({"format": JOURNAL_FORMAT, "signature": _plain(signature)})

    def _write(self, record: dict):
        self.handle.write(json.dumps(record) + "\n")
        self.handle.flush()
        os.fsync(self.handle.fileno())

    def append(self, index: int, item, value):
        if self.handle is not None:
            self._write({"index": index, "item": item, "value": value})

    def close(self):
        if self.handle is not None:
            self.handle.close()


# --- executors -----------------------------------------------------------------------------
def _check_workers(workers):
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise SweepError("--workers", "", f"must be a whole number of at least 1, got {workers!r}")


def _distributed():
    try:
        import dask.distributed
    except ImportError:
        raise SweepError(
            "--scheduler",
            "",
            "needs dask.distributed, which is not installed (pip install 'whirlmb[dask]')",
        ) from None
    return dask.distributed


def _dask_client(scheduler):
    Client = _distributed().Client
    if isinstance(scheduler, Client):
        return scheduler, False
    try:
        return Client(scheduler, timeout="10s"), True
    except (OSError, TimeoutError, ValueError) as exc:
        raise SweepError("--scheduler", "", f"cannot connect to '{scheduler}': {exc}") from None


def _run_serial(task, pending, items, done):
    for index in pending:
        done(index, task(items[index]))


def _run_pool(task, pending, items, done, workers):
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(task, items[i]): i for i in pending}
        try:
            while futures:
                finished, _ = wait(futures, return_when=FIRST_COMPLETED)
                for future in finished:
                    done(futures.pop(future), future.result())
        except BaseException:
            for future in futures:
                future.cancel()
            pool.shutdown(wait=False, cancel_futures=True)
            raise


def _run_dask(task, pending, items, done, scheduler):
    as_completed = _distributed().as_completed
    client, owned = _dask_client(scheduler)
    try:
        futures = [
            client.submit(task, items[i], key=f"whirlmb-point-{i}-{uuid.uuid4().hex}", pure=False)
            for i in pending
        ]
        index = {f.key: i for f, i in zip(futures, pending)}
        try:
            for future in as_completed(futures):
                done(index[future.key], future.result())
        except BaseException:
            client.cancel(futures)
            raise
    finally:
        if owned:
            client.close()


def _single_threaded(task, item):
    """``task(item)`` on one BLAS thread (:func:`fem.threads.single_blas_thread`): the
    points of a sweep run so in whichever process or worker they land."""
    with single_blas_thread():
        return task(item)


def run_sweep(
    task: Callable,
    items,
    *,
    workers: int | None = None,
    scheduler=None,
    journal: str | os.PathLike | None = None,
    resume: bool = False,
    signature: dict | None = None,
    codec: Codec = IDENTITY,
    progress: Callable | None = None,
) -> list:
    """``[task(item) for item in items]`` on an executor (module docstring).

    ``task`` must be picklable (a module-level function or a ``functools.partial`` of one)
    for more than one worker or a scheduler. ``journal`` is the JSON-lines file of finished
    points (``codec`` turns a result into JSON values and back); ``resume`` keeps the points
    already in it. ``progress(count)`` is called with the number of finished points.
    Every point runs on one BLAS thread (:mod:`fem.threads`).
    """
    _check_workers(workers)
    if scheduler is not None and workers not in (None, 1):
        raise SweepError("--workers", "", "give either --workers or --scheduler, not both")
    if resume and journal is None:
        raise SweepError(
            "--resume", "", "needs the output file (--json OUT) whose partial journal it continues"
        )
    items = list(items)
    signature = dict(signature or {}, items=[_plain(i) for i in items])
    path = None if journal is None else Path(journal)
    stored = read_journal(path, signature) if (resume and path is not None) else None
    results = {i: codec.decode(v) for i, v in (stored or {}).items() if 0 <= i < len(items)}
    pending = [i for i in range(len(items)) if i not in results]
    log = _Journal(path, signature, fresh=stored is None)
    report = progress or (lambda count: None)
    report(len(results))

    def done(index, value):
        encoded = codec.encode(value)
        log.append(index, _plain(items[index]), encoded)
        results[index] = codec.decode(encoded)  # the journal's value, resumed or not
        report(len(results))

    task = partial(_single_threaded, task)  # in this process or a worker's
    try:
        with single_blas_thread():
            if scheduler is not None:
                _run_dask(task, pending, items, done, scheduler)
            elif workers is None or workers == 1 or len(pending) <= 1:
                _run_serial(task, pending, items, done)
            else:
                _run_pool(task, pending, items, done, min(workers, len(pending)))
    finally:
        log.close()
    return [results[i] for i in range(len(items))]
