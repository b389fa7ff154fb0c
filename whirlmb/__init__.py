"""whirlmb: stability of structures with spinning rotors.

Model files (:mod:`whirlmb.model`), analyses (:mod:`whirlmb.analysis`) and the ``whirlmb``
command (:mod:`whirlmb.cli`). The finite elements live in the sibling package :mod:`fem`.
"""

from whirlmb.errors import ModelError
from whirlmb.model import load_model

__version__ = "0.1.0"
__all__ = ["ModelError", "load_model", "__version__"]
