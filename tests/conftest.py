"""Test configuration: one BLAS thread (see fem/__init__.py), set before numpy loads."""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
