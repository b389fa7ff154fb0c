"""whirlmb: stability of structures with spinning rotors.

Model files (:mod:`whirlmb.model`), analyses (:mod:`whirlmb.analysis`) and the ``whirlmb``
command (:mod:`whirlmb.cli`). The finite elements live in the sibling package :mod:`fem`.
"""

import os

# Many small dense matrices (a few hundred DOFs): OpenBLAS threads cost far more than they
# give (a 400×400 eig: 0.6 s on one thread, 14 s on two busy cores). One thread unless the
# user chose otherwise; effective only before numpy is first imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


from whirlmb.errors import ModelError
from whirlmb.model import load_model

__version__ = "0.1.0"
__all__ = ["ModelError", "load_model", "__version__"]
