"""The tests of whirlmb, arranged as the code is.

* ``tests/<package>/test_<module>.py`` — one file for every module: ``fem/``,
  ``stability/`` (whirlmb.stability), ``aero/``, ``flutter/``, ``whirlmb/`` (the top-level
  whirlmb modules), ``crosscheck/`` (skipped with the reason without Exudyn) and
  ``studies/`` (each study's headline numbers, ``test_<study>_study.py``);
* ``validation/`` — the whole-model reference cases that cut across modules (cantilever,
  SSLV104, rotating cantilever, Goland, ground resonance against Hammond's equations, …);
* ``models.py`` — models several files share; ``references.py`` — published values several
  files compare against; ``helpers.py`` — shipped models as editable dicts, mode
  classification; ``conftest.py`` — the session on one BLAS thread.

Each test compares with something independent of the code under test (an analytic value, a
second method, a published value), named in its docstring. Reference formulas that users
need live in the library (whirlmb.reference_models), never in a study.
"""
