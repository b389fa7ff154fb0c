"""One BLAS thread for the numerics, unless the user chose a thread count.

The analyses solve many small dense problems (a few hundred DOFs), where OpenBLAS threads
cost far more than they give: a 400×400 eig took 0.6 s on one thread and 14 s on two busy
cores. So the entry points of the heavy numerics — every ``whirlmb`` command
(``whirlmb.cli.main``), the library's ``run_…`` functions and each point of a sweep
(:func:`whirlmb.sweep.run_sweep`, in whichever process it runs) — run inside
:func:`single_blas_thread`, which limits the BLAS libraries already loaded to one thread
for its duration (``threadpoolctl``) and restores them afterwards. Importing ``fem`` or
``whirlmb`` changes nothing.

The user's choice is honoured: when one of :data:`THREAD_VARIABLES` is set (e.g.
``OPENBLAS_NUM_THREADS=4``, exported before Python starts; or set in ``os.environ``
alongside a ``threadpoolctl.threadpool_limits`` of the caller's own), :func:`single_blas_thread`
leaves the thread counts as they are.
"""

from __future__ import annotations

import os
from contextlib import contextmanager

THREAD_VARIABLES = (
    "OPENBLAS_NUM_THREADS",
    "GOTO_NUM_THREADS",
    "MKL_NUM_THREADS",
    "BLIS_NUM_THREADS",
    "OMP_NUM_THREADS",
)
"""Environment variables by which a user chooses the BLAS thread count."""


def user_chose_threads() -> bool:
    """True when one of :data:`THREAD_VARIABLES` is set (to anything but an empty string)."""
    return any(os.environ.get(name, "").strip() for name in THREAD_VARIABLES)


_depth = 0  # single_blas_thread blocks open in this process


@contextmanager
def single_blas_thread():
    """Run the block (or, as ``@single_blas_thread()``, the decorated function) with the
    loaded BLAS libraries on one thread, their thread counts restored afterwards; a no-op
    when the user chose a count (:func:`user_chose_threads`). Inside another such block it
    does nothing (the limit is in force; entering one costs ~10 ms, nesting none)."""
    global _depth
    if _depth or user_chose_threads():
        yield
        return
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        _depth += 1
        try:
            yield
        finally:
            _depth -= 1
