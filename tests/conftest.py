"""Test configuration: the whole session on one BLAS thread, as the library's entry points
run (fem/threads.py: many small dense matrices on two shared cores), unless the user chose
a thread count (OPENBLAS_NUM_THREADS …)."""

import pytest

from fem.threads import single_blas_thread


@pytest.fixture(autouse=True, scope="session")
def _one_blas_thread():
    with single_blas_thread():
        yield
