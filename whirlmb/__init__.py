"""whirlmb: stability of structures with spinning rotors.

Model files (:mod:`whirlmb.model`), analyses (:mod:`whirlmb.analysis`) and the ``whirlmb``
command (:mod:`whirlmb.cli`). The finite elements live in the sibling package :mod:`fem`.
"""

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _version

from whirlmb.errors import ModelError
from whirlmb.model import load_model

try:
    __version__ = _version("whirlmb")
except PackageNotFoundError:  # a checkout on PYTHONPATH, never installed
    __version__ = "0+unknown"
__all__ = ["ModelError", "load_model", "__version__"]
