"""How the ``whirlmb`` command finds its sub-commands (whirlmb/cli.py docstring): the
entry-point group ``whirlmb.commands``, the stand-in for a missing or broken one, the help
order and ``--version``. Needs the installed metadata (``pip install -e .``)."""

import importlib.metadata as metadata
import subprocess
import sys

import pytest

import whirlmb
from whirlmb import cli


def run(argv, capsys):
    try:
        status = cli.main([str(a) for a in argv])
    except SystemExit as exc:
        status = exc.code
    out, err = capsys.readouterr()
    return status, out, err


def test_this_distribution_registers_crosscheck_and_study():
    names = {point.name: point.value for point in metadata.entry_points(group=cli.COMMAND_GROUP)}
    assert names.get("crosscheck") == "crosscheck.command:register"
    assert names.get("study") == "studies.command:register"


def test_help_lists_the_commands_in_order(capsys):
    status, out, _ = run(["--help"], capsys)
    assert status == 0
    assert "{modes,stability,campbell,crosscheck,flutter,study}" in out
    assert "Floquet against an Exudyn time simulation" in out
    assert "run a study: figures and report.md into --out" in out


def test_version(capsys):
    status, out, _ = run(["--version"], capsys)
    assert status == 0 and out.strip() == f"whirlmb {whirlmb.__version__}"
    assert whirlmb.__version__ == metadata.version("whirlmb")


def test_missing_entry_point_is_one_clear_error(monkeypatch, capsys):
    """Installed without the metadata: the command is still listed, and running it (any
    arguments) prints one line naming it and the group, exit 2."""
    monkeypatch.setattr(cli, "entry_points", lambda group: [])
    status, out, _ = run(["--help"], capsys)
    assert status == 0 and "crosscheck          (not available" in out
    status, _, err = run(["crosscheck", "model.toml", "--speed", "26", "--json", "x"], capsys)
    assert status == 2 and len(err.splitlines()) == 1 and "Traceback" not in err
    assert err.startswith("whirlmb: error: crosscheck: this command is not available")
    assert "whirlmb.commands" in err


def test_broken_entry_point_is_one_clear_error(monkeypatch, capsys):
    broken = metadata.EntryPoint("study", "studies.no_such_module:register", cli.COMMAND_GROUP)
    monkeypatch.setattr(cli, "entry_points", lambda group: [broken])
    status, _, err = run(["study", "centrifugal"], capsys)
    assert status == 2 and len(err.splitlines()) == 1
    assert "studies.no_such_module:register" in err and "does not load" in err


def test_other_distributions_commands_follow(monkeypatch, capsys):
    """An entry point of another distribution adds a command after this distribution's."""
    extra = metadata.EntryPoint(
        "hello", "tests.whirlmb.test_commands:register_hello", cli.COMMAND_GROUP
    )
    own = list(metadata.entry_points(group=cli.COMMAND_GROUP))
    monkeypatch.setattr(cli, "entry_points", lambda group: own + [extra])
    status, out, _ = run(["--help"], capsys)
    assert "{modes,stability,campbell,crosscheck,flutter,study,hello}" in out
    assert run(["hello"], capsys)[0] == 0


def register_hello(sub):
    p = sub.add_parser("hello", help="say hello")
    p.set_defaults(handler=lambda args: None, json=None)


@pytest.mark.parametrize("module", ["crosscheck", "studies", "exudyn", "crosscheck.builder"])
def test_help_imports_no_upper_layer_numerics(module):
    """`import whirlmb.cli` imports neither studies nor crosscheck; `whirlmb --help` loads
    only the small command modules (not Exudyn or the cross-check builder)."""
    code = (
        "import sys, whirlmb.cli as c; first = sys.modules.copy(); "
        "import contextlib, io\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    try: c.main(['--help'])\n"
        "    except SystemExit: pass\n"
        f"print({module!r} in first, {module!r} in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.split()
    assert out[0] == "False"
    if module in ("exudyn", "crosscheck.builder"):
        assert out[1] == "False"
