"""Beam finite elements for stationary and rotating structures.

Pipeline, one module each: ``beam`` (element kernels, pure functions vectorised over
elements) -> ``assembly`` (DOF numbering, sparse assembly, constraints) -> ``prestress``
(centrifugal static solve, geometric stiffness) -> ``modal`` (eigen-analysis, MAC).
``fem`` knows nothing about files, plots or Exudyn. SI units throughout. Importing it has
no side effect; the numerics choose their BLAS threads through :mod:`fem.threads`.
"""
