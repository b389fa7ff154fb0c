"""Sphinx configuration: the Markdown pages of docs/ (MyST) and an API reference built from the
docstrings (autodoc). Build with ``python3 -m sphinx -W -b html docs docs/_build/html``."""

from __future__ import annotations

import importlib
import pkgutil
import sys
from pathlib import Path

from sphinx.util.docutils import SphinxDirective

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the checkout's packages, installed or not

project = "whirlmb"
author = "whirlmb contributors"
copyright = "whirlmb contributors"

extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build"]
html_theme = "alabaster"
html_static_path: list[str] = []

# Exudyn is needed only to run a cross-check, not to read its docstrings.
autodoc_mock_imports = ["exudyn"]
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_typehints_description_target = "documented"
napoleon_google_docstring = False  # the docstrings use NumPy-style sections where any

myst_heading_anchors = 3


class AutoModules(SphinxDirective):
    """``automodules PACKAGE``: one ``automodule`` section, with members, for the package and
    for each module below it, so that a new module appears without editing the docs."""

    required_arguments = 1

    def run(self):
        package = importlib.import_module(self.arguments[0])
        below = pkgutil.walk_packages(package.__path__, prefix=f"{package.__name__}.")
        lines = []
        for name in [package.__name__, *sorted(info.name for info in below)]:
            lines += [
                name,
                "-" * len(name),
                "",
                f".. automodule:: {name}",
                "   :members:",
                "   :ignore-module-all:",
                "   :show-inheritance:",
                "",
            ]
        return self.parse_text_to_nodes("\n".join(lines), allow_section_headings=True)


def setup(app):
    """Register :class:`AutoModules`."""
    app.add_directive("automodules", AutoModules)
    return {"parallel_read_safe": True}
