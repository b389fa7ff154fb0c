"""Deprecated alias of :mod:`whirlmb.flutter.rotor` (the module moved into the flutter
package). Kept only until the last importers outside the flutter area
(``tests/test_crosscheck_aero.py``, ``docs/crosscheck.md``) name the new module."""

from whirlmb.flutter import rotor as _rotor


def __getattr__(name):
    return getattr(_rotor, name)
