"""BLAS threads (fem/threads.py): one thread around the numerics unless the user chose,
and no side effect on import."""

import os
import subprocess
import sys

import numpy as np
import pytest
from threadpoolctl import threadpool_info, threadpool_limits

from fem import threads
from fem.threads import THREAD_VARIABLES, single_blas_thread
from whirlmb.sweep import run_sweep


def blas_threads() -> list[int]:
    return [pool["num_threads"] for pool in threadpool_info() if pool["user_api"] == "blas"]


@pytest.fixture
def outside(monkeypatch):
    """As outside any single_blas_thread block (the test session runs inside one), with
    two BLAS threads in force and no thread variable set."""
    monkeypatch.setattr(threads, "_depth", 0)
    for name in THREAD_VARIABLES:
        monkeypatch.delenv(name, raising=False)
    with threadpool_limits(limits=2, user_api="blas"):
        yield


def test_one_thread_inside_restored_after(outside):
    if not blas_threads() or max(blas_threads()) < 2:
        pytest.skip("no multi-threaded BLAS loaded")
    before = blas_threads()
    with single_blas_thread():
        assert set(blas_threads()) == {1}
        with single_blas_thread():  # nested: still one, no new limit
            assert set(blas_threads()) == {1}
        assert set(blas_threads()) == {1}
    assert blas_threads() == before


def test_decorator_form(outside):
    @single_blas_thread()
    def inside():
        return blas_threads()

    assert set(inside()) <= {1}


def test_user_choice_is_honoured(outside, monkeypatch):
    """An environment variable of THREAD_VARIABLES (here OPENBLAS_NUM_THREADS) means the
    user chose: the thread counts in force (their own threadpool_limits) stay."""
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "2")
    before = blas_threads()
    with single_blas_thread():
        assert blas_threads() == before


def test_import_sets_no_environment_variable():
    """Importing fem, whirlmb and studies changes no thread variable (a clean child)."""
    env = {k: v for k, v in os.environ.items() if k not in THREAD_VARIABLES}
    code = (
        "import os, fem, whirlmb, whirlmb.cli, studies; "
        f"print([n for n in {THREAD_VARIABLES!r} if n in os.environ])"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    ).stdout
    assert out.strip() == "[]"


def _point_threads(item):
    return max(blas_threads(), default=1)


def test_sweep_points_run_on_one_thread(outside):
    """Each point of a sweep runs on one BLAS thread, serially and in worker processes."""
    assert run_sweep(_point_threads, [1.0, 2.0]) == [1, 1]
    assert run_sweep(_point_threads, [1.0, 2.0, 3.0], workers=2) == [1, 1, 1]
    assert np.array(blas_threads()).max(initial=2) >= 1
