"""Typed, path-aware TOML access (whirlmb/reader.py): every error names the file and the full
key path, arrays of tables counted from 1 (the key-path convention of whirlmb/errors.py and
docs/contract/model-format.md), with a suggestion for a misspelt name."""

import pytest

from whirlmb.errors import ModelError
from whirlmb.reader import TableReader


def failure(call) -> ModelError:
    with pytest.raises(ModelError) as caught:
        call()
    return caught.value


def test_arrays_of_tables_are_counted_from_one():
    """The second [[beams]] table is "beams[2]"; a bad value in it names "beams[2].section"."""
    root = TableReader("m.toml", "", {"beams": [{"section": "a"}, {"section": 3}]})
    beams = root.tables("beams")
    assert [b.path for b in beams] == ["beams[1]", "beams[2]"]
    assert beams[0].string("section") == "a"
    error = failure(lambda: beams[1].string("section"))
    assert (error.file, error.key) == ("m.toml", "beams[2].section")
    assert error.reason == "expected a string, got int (3)"
    assert root.tables("masses") == []


def test_unknown_keys_get_a_suggestion_and_required_keys_are_checked():
    table = TableReader("m.toml", "sections.bar", {"materail": "steel"})
    error = failure(lambda: table.check_keys(["material", "shape"]))
    assert error.key == "sections.bar.materail"
    assert error.reason == "unknown key 'materail'; did you mean 'material'?"
    error = failure(lambda: TableReader("m.toml", "", {"zzz": 1}).check_keys(["nodes", "beams"]))
    assert error.reason == "unknown key 'zzz'; allowed: nodes, beams"
    error = failure(lambda: TableReader("m.toml", "model", {}).check_keys(["name"], ["name"]))
    assert (error.key, error.reason) == ("model.name", "missing required key")


@pytest.mark.parametrize(
    "value, options, reason",
    [
        (True, {}, "expected a number, got a boolean (true)"),
        ("7", {}, "expected a number, got a string ('7')"),
        (float("inf"), {}, "must be finite, got inf"),
        (0.0, {"positive": True}, "must be positive, got 0"),
        (-2.5, {"nonnegative": True}, "must not be negative, got -2.5"),
    ],
)
def test_numbers_are_finite_reals(value, options, reason):
    table = TableReader("m.toml", "materials.steel", {"E": value})
    error = failure(lambda: table.number("E", **options))
    assert (error.key, error.reason) == ("materials.steel.E", reason)


def test_numbers_whole_numbers_strings_and_defaults():
    table = TableReader("m.toml", "", {"E": 2, "n": 3, "shape": "circle", "bad": 2.5})
    assert table.number("E") == 2.0 and isinstance(table.number("E"), float)
    assert table.number("missing", default=None) is None
    assert table.integer("n", minimum=1) == 3
    assert failure(lambda: table.integer("n", minimum=4)).reason == "must be at least 4, got 3"
    assert (
        failure(lambda: table.integer("bad")).reason == "expected a whole number, got float (2.5)"
    )
    assert table.string("shape", choices=("circle", "rectangle")) == "circle"
    error = failure(lambda: table.string("shape", choices=("rectangle", "general")))
    assert error.reason == "'circle' is not one of 'rectangle', 'general'"


def test_vectors_and_directions():
    """A vector names its bad element ("[2]", from 1); a direction comes back normalised
    ((3, 0, 4) → (0.6, 0, 0.8)), and the zero vector is refused."""
    table = TableReader("m.toml", "nodes", {"a": [1.0, "x", 0.0], "b": [1.0, 2.0], "c": [3, 0, 4]})
    error = failure(lambda: table.vector("a", 3))
    assert (error.key, error.reason) == ("nodes.a[2]", "expected a number, got a string ('x')")
    assert failure(lambda: table.vector("b", 3)).reason == (
        "expected a list of 3 numbers, got a list of 2"
    )
    assert table.direction("c") == pytest.approx((0.6, 0.0, 0.8), rel=1e-15)
    zero = TableReader("m.toml", "rotors[1]", {"axis": [0, 0, 0]})
    assert failure(lambda: zero.direction("axis")).reason == "must not be the zero vector"


def test_references_to_undefined_names_suggest_the_closest():
    table = TableReader("m.toml", "beams[1]", {"from": "rot"})
    error = failure(lambda: table.reference("from", {"root", "tip"}, "node"))
    assert (error.key, error.reason) == (
        "beams[1].from",
        "undefined node 'rot'; did you mean 'root'?",
    )
    assert TableReader("m.toml", "", {}).reference("up", {"a"}, "node", default=None) is None


def test_sub_tables():
    table = TableReader("m.toml", "", {"aero": [1, 2], "model": {"name": "x"}})
    assert table.table_at("model").path == "model" and table.table_at("nope") is None
    assert failure(lambda: table.table_at("aero")).reason == "expected a table, got a list of 2"
    assert (
        failure(lambda: table.table_at("nodes", required=True)).reason == "missing required table"
    )
    error = failure(lambda: table.tables("aero"))
    assert error.reason == "expected an array of tables [[aero]], got a list of 2"
