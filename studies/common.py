"""What every study shares: the output folder, figures and the Markdown report."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from fem.threads import single_blas_thread


def output_folder(out) -> Path:
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def write_text_atomic(path: Path, text: str):
    """Write via a temporary file and a rename: a reader never sees half a report."""
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    with os.fdopen(handle, "w") as stream:
        stream.write(text)
    os.replace(temporary, path)


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(figure, path: Path) -> str:
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    pyplot().close(figure)
    return path.name


def table(header, rows) -> str:
    """A Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


@single_blas_thread()
def run(module, out) -> Path:
    """Compute, draw and report one study into ``out`` (on one BLAS thread,
    :mod:`fem.threads`); returns the report's path."""
    folder = output_folder(out)
    result = module.compute()
    figures = module.figures(result, folder)
    report = folder / "report.md"
    write_text_atomic(report, module.report(result, figures))
    return report
