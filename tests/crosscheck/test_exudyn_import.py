"""crosscheck._exudyn: Exudyn imported headless and quiet, and the version every result
records."""

import exudyn

from crosscheck import _exudyn


def test_exudyn_is_quiet_and_its_version_recorded():
    assert exudyn.config.printToConsole is False
    assert _exudyn.version() == exudyn.__version__
    assert _exudyn.exu is exudyn
