"""Exudyn, imported headless and quiet.

Exudyn prints nothing and opens no window when ``exudyn.config.printToConsole`` is False and
``exudyn.special.userInterface.SuppressAll(True)`` is set (both done here, on import). The
environment variable ``EXUDYN_SUPPRESS_UI_WINDOW_OPEN`` is *not* used: Exudyn announces it
with a printed note on import. ``exu.StartRenderer()`` / ``SC.renderer.Start()`` are never
called: without a display they abort the process.
"""

from __future__ import annotations

import exudyn as exu
from exudyn import itemInterface as items  # noqa: F401  (used by the builder)

exu.config.printToConsole = False
exu.special.userInterface.SuppressAll(True)


def version() -> str:
    """The installed Exudyn version, e.g. ``"1.13.6"``."""
    return str(exu.__version__)
