"""crosscheck (the package): ``import crosscheck`` is cheap — Exudyn is loaded on first use
of an exported name — and every exported name resolves."""

import importlib
import os
import subprocess
import sys

import pytest

import crosscheck


def test_import_does_not_load_exudyn():
    code = "import sys, crosscheck; assert 'exudyn' not in sys.modules, 'exudyn loaded'"
    subprocess.run([sys.executable, "-c", code], check=True, env=dict(os.environ))


@pytest.mark.parametrize("name", crosscheck.__all__)
def test_every_export_resolves(name):
    value = getattr(crosscheck, name)
    assert value.__module__.startswith("crosscheck.")
    assert value is getattr(importlib.import_module(value.__module__), name)


def test_unknown_names_raise_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        _ = crosscheck.nothing
