"""crosscheck.record: the one build → simulate → read sequence, the record every result
carries, the halves of a record and the identification channels."""

import dataclasses
import math

import numpy as np
import pytest

from crosscheck.builder import build
from crosscheck.compare import BladeFrequencies, CrosscheckResult
from crosscheck.record import (
    SimulationRecord,
    finite_or_none,
    identification_channels,
    identify_halves,
    simulate_record,
)
from crosscheck.whirl import MultiBladeModes, WhirlFrequencies
from tests.crosscheck.models import BLADE
from whirlmb.model import load_model

pytestmark = pytest.mark.filterwarnings("error::DeprecationWarning")

RECORD = (
    "model",
    "speed",
    "exudyn_version",
    "solver",
    "step",
    "duration",
    "perturbation",
    "labels",
    "time",
    "response",
    "wall_time",
)


@pytest.mark.parametrize(
    "result", [CrosscheckResult, BladeFrequencies, WhirlFrequencies, MultiBladeModes]
)
def test_every_result_is_a_simulation_record(result):
    assert issubclass(result, SimulationRecord)
    names = [f.name for f in dataclasses.fields(result)]
    assert set(RECORD) <= set(names)
    assert len(names) == len(set(names))


def test_simulate_record_builds_simulates_and_reads(thesis_model):
    """Hammond at 26 rad/s for 0.05 s at 1 ms: the default solver (trapezoidal, no beams),
    51 samples from 0 to the duration, the response on the FE's labels, and the record's
    fields taken from the run."""
    run = simulate_record(
        thesis_model, 26.0, perturbation={"hub.x": 1e-3}, step=1e-3, duration=0.05
    )
    assert run.history.solver == "trapezoidal"
    assert len(run.history.time) == 51
    assert run.history.time[-1] == pytest.approx(0.05)
    assert run.labels == ("hub.x", "hub.y") + tuple(f"main[{k}].hinge.rz" for k in range(1, 5))
    assert run.response.shape == (51, 6)
    assert run.response[0, 0] == 0.0 and run.response[-1, 0] > 0.0
    record = run.record()
    assert record["model"] == thesis_model.name and record["speed"] == 26.0
    assert record["solver"] == "trapezoidal" and record["step"] == 1e-3
    assert record["duration"] == 0.05 and record["perturbation"] == {"hub.x": 1e-3}
    assert record["labels"] == run.labels and record["response"] is run.response
    assert record["time"] is run.history.time and record["wall_time"] > 0.0
    kept = run.record(run.labels[:2], run.response[:, :2])
    assert kept["labels"] == ("hub.x", "hub.y") and kept["response"].shape == (51, 2)
    assert set(record) == set(RECORD)


def test_record_json_and_finite_values():
    record = SimulationRecord(
        model="m",
        speed=2.0,
        exudyn_version="1.0",
        solver="trapezoidal",
        step=1e-3,
        duration=1.0,
        perturbation={},
        labels=(),
        time=np.zeros(0),
        response=np.zeros((0, 0)),
    )
    assert record.record_json() == {
        "exudyn_version": "1.0",
        "solver": "trapezoidal",
        "step": 1e-3,
        "duration": 1.0,
    }
    assert [finite_or_none(x) for x in (1, math.nan, math.inf, None, np.float64(2.5))] == [
        1.0,
        None,
        None,
        None,
        2.5,
    ]


def test_identify_halves_splits_the_record_in_two():
    values = np.arange(10.0)[:, None]
    whole, (first, second) = identify_halves(values, lambda part: (len(part), part[0, 0]))
    assert whole == (10, 0.0) and first == (5, 0.0) and second == (5, 5.0)


def test_identification_channels_of_a_flexible_blade():
    """The rotating rod (16 elements, no stationary coordinates): the translations of four
    nodes, the tip among them, or one direction of them with ``blade_dofs``."""
    system = build(load_model(BLADE), 20.0)
    labels = [
        f"blade[1].{name}.{dof}"
        for name in system.flexible_blades[0].names
        for dof in ("x", "y", "z", "rx", "ry", "rz")
    ]
    columns = identification_channels(system, labels)
    chosen = [labels[i] for i in columns]
    assert len(chosen) == 12 and "blade[1].tip.z" in chosen
    assert all(label.rsplit(".", 1)[1] in ("x", "y", "z") for label in chosen)
    lag = identification_channels(system, labels, blade_dofs=("y",), blade_nodes=2)
    assert [labels[i].rsplit(".", 1)[1] for i in lag] == ["y", "y"]
