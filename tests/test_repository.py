"""The repository's own checks, run by the test command so that CI runs them: the import
contracts (``lint-imports``, contracts in ``pyproject.toml`` under ``[tool.importlinter]``),
``ruff check`` and ``ruff format --check``, the Sphinx build of ``docs/`` with warnings as
errors, and no reference to a document outside the repository.

Each tool is in the ``test`` extra (``pip install -e ".[test]"``); a test skips, saying why,
only where its tool is not installed. On failure the message is the tool's own output.
"""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TOOL_TIMEOUT = 600  # s; the docs build takes ~30 s on a loaded two-core machine


def require(module: str, package: str) -> None:
    """Skip the calling test when ``module`` (from the PyPI package ``package``) is missing."""
    if importlib.util.find_spec(module) is None:
        pytest.skip(
            f"{package} is not installed (it is in the test extra: pip install -e '.[test]')"
        )


def run_tool(*args: str) -> subprocess.CompletedProcess:
    """``python -m``-style run of a tool in the repository root, this checkout first on the
    import path; output captured as text."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    return subprocess.run(
        [sys.executable, *args],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=TOOL_TIMEOUT,
        check=False,
    )


def output(result: subprocess.CompletedProcess) -> str:
    """The command, its exit status and everything it printed, for a failure message."""
    return (
        f"{' '.join(result.args[1:])} exited with {result.returncode}\n"
        f"{result.stdout}{result.stderr}"
    )


LINT_IMPORTS = "import sys; from importlinter.cli import lint_imports_command as c; sys.exit(c())"


def test_import_contracts_hold():
    """Layers studies > crosscheck > whirlmb > fem, no cycles inside a package, Exudyn only
    in crosscheck._exudyn, matplotlib only in the plotting modules (pyproject.toml)."""
    require("importlinter", "import-linter")
    result = run_tool("-c", LINT_IMPORTS, "--no-cache")
    assert result.returncode == 0, output(result)


def test_ruff_lint_is_clean():
    """``ruff check .`` with the rules of [tool.ruff.lint] in pyproject.toml."""
    require("ruff", "ruff")
    result = run_tool("-m", "ruff", "check", "--no-cache", ".")
    assert result.returncode == 0, output(result)


def test_ruff_format_is_clean():
    """``ruff format --check .``: every Python file as the formatter writes it."""
    require("ruff", "ruff")
    result = run_tool("-m", "ruff", "format", "--check", "--no-cache", ".")
    assert result.returncode == 0, output(result)


def test_docs_build_without_warnings(tmp_path):
    """``sphinx-build -W``: the Markdown pages, the gallery and the API reference built from
    the docstrings, with every warning an error (all of them listed: --keep-going)."""
    require("sphinx", "sphinx")
    require("myst_parser", "myst-parser")
    result = run_tool(
        "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", "docs", str(tmp_path / "html")
    )
    assert result.returncode == 0, output(result)
    assert (tmp_path / "html" / "index.html").is_file(), output(result)


# Documents that live outside the repository; their copies are in docs/contract/.
OUTSIDE = re.compile(
    r"shared/design|shared/reference|MODEL_FORMAT|REFERENCE_VALUES|ARCHITECTURE\.md"
)
SOURCES = (".py", ".md", ".toml")
COPIES = "docs/contract/"


def tracked_files() -> list[str]:
    """The repository's files (git's list; without git, every file but build output)."""
    try:
        listed = subprocess.run(
            ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.splitlines()
    except (OSError, subprocess.CalledProcessError):
        skipped = {"_build", "out", "__pycache__"}
        listed = [
            path.relative_to(ROOT).as_posix()
            for path in ROOT.rglob("*")
            if path.is_file()
            and not skipped & set(path.relative_to(ROOT).parts)
            and not any(part.startswith(".") for part in path.relative_to(ROOT).parts)
        ]
    return sorted(listed)


def test_no_reference_to_documents_outside_the_repository():
    """Every pointer to the model-format contract or the reference values names the copies
    in docs/contract/ (a reader of the repository has nothing else)."""
    found = []
    this = Path(__file__).resolve().relative_to(ROOT).as_posix()
    for name in tracked_files():
        if not name.endswith(SOURCES) or name.startswith(COPIES) or name == this:
            continue
        path = ROOT / name
        if not path.is_file():  # deleted in the work tree, not yet in git
            continue
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if OUTSIDE.search(line):
                found.append(f"{name}:{number}: {line.strip()}")
    assert not found, "point these at docs/contract/ instead:\n" + "\n".join(found)
