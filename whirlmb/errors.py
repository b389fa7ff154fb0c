"""The one error type for bad input: it names the file, the key path and what is wrong.

:func:`model_errors` is the one place where a structure that :mod:`fem` cannot analyse
(:class:`fem.assembly.StructureError`, which knows the key but not the file) becomes a
:class:`ModelError` naming the model file as well.
"""

from __future__ import annotations

from contextlib import contextmanager

from fem.assembly import StructureError


class ModelError(Exception):
    """Bad input: a model file, a command-line option or a structure that cannot be analysed.

    Attributes
    ----------
    file : str
        The model file (or the command-line option, e.g. ``--speeds``).
    key : str
        The key path inside the file, e.g. ``beams[2].section`` (tables of an array
        counted from 1), or ``""`` when the whole file is meant.
    reason : str
        What is wrong, in words.
    """

    def __init__(self, file: str, key: str, reason: str):
        self.file = str(file)
        self.key = key
        self.reason = reason
        super().__init__(str(self))

    def __reduce__(self):  # picklable: sweeps send errors back from workers
        return type(self), (self.file, self.key, self.reason)

    def __str__(self) -> str:
        where = f"{self.file}: {self.key}" if self.key else self.file
        return f"{where}: {self.reason}"


@contextmanager
def model_errors(model):
    """Inside ``with model_errors(model):`` a :class:`~fem.assembly.StructureError` becomes a
    :class:`ModelError` of ``model``'s file (``model.path``; or ``model`` itself when it is a
    file name), with the error's key and reason; the traceback of the numerics is dropped
    (``from None``). Other exceptions pass unchanged."""
    try:
        yield
    except StructureError as exc:
        raise ModelError(getattr(model, "path", model), exc.key, exc.reason) from None
