"""What every study shares (studies/common.py): the output folder, atomic reports, Markdown
tables, saved figures, and ``run`` — compute, figures, report.md — on a stand-in study."""

from types import SimpleNamespace

from studies.common import output_folder, pyplot, run, save, table, write_text_atomic


def test_output_folder_is_created_with_its_parents(tmp_path):
    folder = output_folder(tmp_path / "a" / "b")
    assert folder.is_dir() and folder == tmp_path / "a" / "b"
    assert output_folder(folder) == folder  # exists already: fine


def test_report_text_is_replaced_whole(tmp_path):
    """write_text_atomic replaces the file and leaves no temporary file behind."""
    path = tmp_path / "report.md"
    path.write_text("old")
    write_text_atomic(path, "# new\n")
    assert path.read_text() == "# new\n"
    assert [p.name for p in tmp_path.iterdir()] == ["report.md"]


def test_markdown_table():
    assert table(("a", "b"), [(1, 2.5), ("x", "")]) == (
        "| a | b |\n| --- | --- |\n| 1 | 2.5 |\n| x |  |"
    )


def test_figures_are_saved_as_png_by_name(tmp_path):
    """save writes the PNG and returns its file name (for the report's links)."""
    plt = pyplot()
    figure, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    assert save(figure, tmp_path / "line.png") == "line.png"
    assert (tmp_path / "line.png").read_bytes()[:4] == b"\x89PNG"
    assert plt.get_backend().lower() == "agg"


def test_run_computes_draws_and_reports(tmp_path):
    """run(module, out): compute() → figures(result, folder) → report(result, figures) into
    out/report.md, whose path it returns."""
    calls = []

    def compute():
        calls.append("compute")
        return 42

    def figures(result, folder):
        calls.append(("figures", result, folder))
        return {"main": "main.png"}

    def report(result, names):
        return f"# Study\n\nresult {result}, figure {names['main']}\n"

    study = SimpleNamespace(compute=compute, figures=figures, report=report)
    path = run(study, tmp_path / "out")
    assert path == tmp_path / "out" / "report.md"
    assert path.read_text() == "# Study\n\nresult 42, figure main.png\n"
    assert calls == ["compute", ("figures", 42, tmp_path / "out")]
