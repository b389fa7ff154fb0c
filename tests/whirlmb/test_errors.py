"""The one error type for bad input (whirlmb/errors.py): ``ModelError`` names the file, the
key path and the reason (the contract of docs/contract/model-format.md: "one clear error naming the file,
the key and what is wrong"), and ``model_errors`` turns the numerics' StructureError into it.
"""

import pickle

import pytest

from whirlmb.errors import ModelError


def test_model_errors_turns_a_structure_error_into_a_model_error():
    """whirlmb.errors.model_errors: inside it a StructureError from fem becomes a
    ModelError naming the model's file, the key and the reason, without the numerics'
    traceback; other errors pass unchanged."""
    from fem.assembly import StructureError
    from whirlmb.errors import model_errors
    from whirlmb.model import parse_model

    model = parse_model({"model": {"name": "x"}, "nodes": {"a": [0.0, 0.0, 0.0]}}, "x.toml")
    with pytest.raises(ModelError) as caught:
        with model_errors(model):
            raise StructureError("nodes.a", "not restrained")
    assert str(caught.value) == "x.toml: nodes.a: not restrained"
    assert caught.value.__cause__ is None and caught.value.__suppress_context__
    with pytest.raises(ModelError, match="^--reduce: reduction: bad$"):
        with model_errors("--reduce"):
            raise StructureError("reduction", "bad")
    with pytest.raises(KeyError):
        with model_errors(model):
            raise KeyError("other")


def test_message_names_file_key_and_reason():
    """ "file: key: reason", or "file: reason" when the whole file is meant; the parts stay
    readable as attributes; a ModelError is an Exception (the CLI catches it, exit 2)."""
    error = ModelError("model.toml", "beams[2].section", "undefined section 'bar'")
    assert str(error) == "model.toml: beams[2].section: undefined section 'bar'"
    assert (error.file, error.key, error.reason) == (
        "model.toml",
        "beams[2].section",
        "undefined section 'bar'",
    )
    assert str(ModelError("model.toml", "", "empty file")) == "model.toml: empty file"
    assert isinstance(error, Exception)


def test_model_error_pickles_whole():
    """Sweeps send errors back from worker processes: file, key and reason survive."""
    error = pickle.loads(pickle.dumps(ModelError("m.toml", "nodes.a", "bad")))
    assert (type(error), error.file, error.key, error.reason) == (
        ModelError,
        "m.toml",
        "nodes.a",
        "bad",
    )
