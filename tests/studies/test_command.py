"""``whirlmb study`` (studies/command.py) and the registry of studies (studies/__init__.py)."""

from whirlmb.cli import main


def test_study_command(tmp_path, capsys):
    """`whirlmb study NAME --out DIR` writes report.md and the figures; an unknown study is
    a one-line error with exit 2."""
    assert main(["study", "centrifugal", "--out", str(tmp_path), "--quiet"]) == 0
    assert (tmp_path / "report.md").read_text().startswith("# Centrifugal")
    assert (tmp_path / "centrifugal-displacement.png").exists()
    assert main(["study", "nope"]) == 2
    assert "unknown study" in capsys.readouterr().err
