"""Beam finite elements for stationary and rotating structures.

Pipeline, one module each: ``beam`` (element kernels, pure functions vectorised over
elements) -> ``assembly`` (DOF numbering, sparse assembly, constraints) -> ``prestress``
(centrifugal static solve, geometric stiffness) -> ``modal`` (eigen-analysis, MAC).
``fem`` knows nothing about files, plots or Exudyn. SI units throughout.
"""

import os

# Many small dense matrices (a few hundred DOFs): OpenBLAS threads cost far more than they
# give (a 400×400 eig: 0.6 s on one thread, 14 s on two busy cores). One thread unless the
# user chose otherwise; effective only before numpy is first imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

