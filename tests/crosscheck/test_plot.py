"""crosscheck.plot: the figure is drawn on matplotlib's Agg canvas, without pyplot, and a
cross-check prints nothing, neither from Python nor from Exudyn's C++ core."""

import pytest

from crosscheck.compare import run_crosscheck
from crosscheck.plot import plot_crosscheck

pytestmark = pytest.mark.filterwarnings("error::DeprecationWarning")


def test_quiet_and_headless(thesis_model, capfd, tmp_path):
    """Nothing is printed, neither by Python nor by Exudyn's C++ core (capfd sees both), and
    no window opens: the figure is drawn on matplotlib's Agg canvas, without pyplot."""
    result = run_crosscheck(thesis_model, 26.0, revolutions=3)
    figure = plot_crosscheck(result, tmp_path / "crosscheck.png")
    assert (tmp_path / "crosscheck.png").stat().st_size > 1000
    assert figure.canvas.__class__.__name__ == "FigureCanvasAgg"
    captured = capfd.readouterr()
    assert captured.out == "" and captured.err == ""


def test_plot_a_named_coordinate(thesis_model):
    """``label=`` picks the plotted coordinate; the figure's left axes show it."""
    result = run_crosscheck(thesis_model, 26.0, revolutions=3)
    figure = plot_crosscheck(result, label="hub.y")
    assert figure.axes[0].get_legend_handles_labels()[1][0] == "Exudyn: hub.y"
