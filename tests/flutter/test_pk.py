"""The p-k method (whirlmb.flutter.pk) and the result records of run_flutter."""

import numpy as np

from tests.models import goland
from whirlmb.flutter import run_flutter


def test_no_flutter_below_the_range():
    result = run_flutter(goland(), np.linspace(20.0, 120.0, 6))
    assert result.flutter_speed is None and result.flutter_frequency is None
    assert result.to_dict()["flutter_speed"] is None
    k = run_flutter(goland(), np.linspace(20.0, 120.0, 6), method="k")
    assert k.flutter_speed is None
