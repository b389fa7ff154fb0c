"""What every ``whirlmb`` sub-command shares (whirlmb/cli_support.py): the speed ranges of
docs/contract/model-format.md ("--speeds 2:40:39 means 39 speeds from 2 to 40 rad/s inclusive"), usage
errors that name the option, atomic JSON output and the shared options."""

import argparse
import json

import numpy as np
import pytest

from whirlmb.cli_support import (
    UsageError,
    add_output_options,
    check_plot_path,
    parse_speeds,
    progress,
    write_json_atomic,
)
from whirlmb.errors import ModelError


def test_speed_range_is_inclusive():
    """2:40:39 is 2, 3, …, 40 rad/s (numpy.linspace); a single speed needs START == STOP."""
    np.testing.assert_allclose(parse_speeds("2:40:39"), np.linspace(2.0, 40.0, 39), rtol=1e-15)
    assert parse_speeds("0:1:3") == [0.0, 0.5, 1.0]
    assert parse_speeds("7:7:1") == [7.0]


@pytest.mark.parametrize(
    "text, reason",
    [
        ("2:40", "expected START:STOP:COUNT"),
        ("a:40:3", "START and STOP must be numbers"),
        ("2:40:2.5", "COUNT a whole number"),
        ("nan:4:3", "must be finite"),
        ("2:40:0", "COUNT must be at least 1"),
        ("-1:40:3", "need 0 <= START <= STOP"),
        ("5:4:3", "need 0 <= START <= STOP"),
        ("2:3:1", "COUNT 1 needs START == STOP"),
    ],
)
def test_bad_speed_ranges_name_the_option(text, reason):
    """A UsageError (a ModelError: one line, exit 2 in the CLI) naming the option."""
    with pytest.raises(UsageError) as caught:
        parse_speeds(text, "--velocities")
    assert isinstance(caught.value, ModelError)
    assert caught.value.file == "--velocities" and caught.value.key == ""
    assert reason in caught.value.reason


def test_json_is_written_whole_or_not_at_all(tmp_path):
    """The payload round-trips through json; a payload that cannot be written leaves the
    previous file as it was and no temporary file behind."""
    target = tmp_path / "out.json"
    write_json_atomic(str(target), {"speeds": [1.0, 2.5], "name": "x"})
    assert json.loads(target.read_text()) == {"speeds": [1.0, 2.5], "name": "x"}
    assert target.read_text().endswith("\n")
    with pytest.raises(TypeError):
        write_json_atomic(str(target), {"bad": object()})
    assert json.loads(target.read_text())["name"] == "x"
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]


def test_json_and_plot_paths_are_checked(tmp_path):
    with pytest.raises(UsageError, match="does not exist") as caught:
        write_json_atomic(str(tmp_path / "missing" / "out.json"), {})
    assert caught.value.file == "--json"
    with pytest.raises(UsageError, match="is a directory"):
        write_json_atomic(str(tmp_path), {})
    with pytest.raises(UsageError, match="does not exist") as caught:
        check_plot_path(tmp_path / "missing" / "figure.png")
    assert caught.value.file == "--plot"
    check_plot_path(None)
    check_plot_path(tmp_path / "figure.png")


def test_progress_is_silent_off_a_terminal(capsys):
    """Under pytest stderr is no terminal: the iterable comes back as it is, nothing printed."""
    items = [1, 2, 3]
    assert progress(items, "speeds") is items
    assert capsys.readouterr().err == ""


def test_output_options():
    """--json OUT and --quiet, and the handler as the parser's default."""
    parser = argparse.ArgumentParser()

    def handler(args):
        return {}

    add_output_options(parser, handler)
    args = parser.parse_args(["--json", "out.json", "--quiet"])
    assert (args.json, args.quiet, args.handler) == ("out.json", True, handler)
    assert parser.parse_args([]).json is None
