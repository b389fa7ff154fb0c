"""Finite-element rotor models for the default-path tests, built from the shipped models.

* :func:`ground_resonance_16` — the thesis FE ground-resonance model (§3.4.1.2, Table 3.2):
  four clamped steel rods of 16 elements from the hub centre to R = 5.64 m on Hammond's
  hub (386 coordinates); ``dissimilar=True``: every root an in-plane (lag) hinge with a
  stiff spring and a damper, one of the four dampers inoperative (Coleman not exact).
* :func:`disk_on_shaft` — a steel shaft (d = 0.05 m, 1.2 m, 24 elements) on two isotropic
  bearings with a rigid 3-blade "disk" (three 6 kg point masses at r = 0.15 m) at mid-span,
  full coupling: time-invariant (an isotropic rotor), gyroscopic.
"""

from __future__ import annotations

from tests.helpers import model_data, model_from


def ground_resonance_16(elements=16, dissimilar=False, spring=1.0e5, damper=4067.5):
    data = model_data("ground-resonance-fe.toml")
    rotor = data["rotors"][0]
    rotor["nodes"]["root"] = [0.0, 0.0, 0.0]
    rotor["beams"][0]["elements"] = elements
    if dissimilar:
        rotor["roots"] = [
            {"node": "root", "hinge": ["rz"], "k": [[spring]] * 4, "c": [[damper]] * 3 + [[0.0]]}
        ]
    return model_from(data, "ground-resonance-16")


def disk_on_shaft(elements=24, bearing=2.0e7, blades=3):
    half = elements // 2
    shaft = {"section": "shaft", "up": [1.0, 0.0, 0.0]}
    data = {
        "model": {"name": "disk-on-shaft"},
        "materials": {"steel": {"E": 211e9, "rho": 7810.0, "nu": 0.3}},
        "sections": {"shaft": {"material": "steel", "shape": "circle", "d": 0.05}},
        "nodes": {"b1": [0.0, 0.0, 0.0], "disk": [0.0, 0.0, 0.6], "b2": [0.0, 0.0, 1.2]},
        "beams": [
            {"name": "lower", "from": "b1", "to": "disk", "elements": half, **shaft},
            {"name": "upper", "from": "disk", "to": "b2", "elements": elements - half, **shaft},
        ],
        "springs": [
            {"node": "b1", "k": [bearing, bearing, 0, 0, 0, 0]},
            {"node": "b2", "k": [bearing, bearing, 0, 0, 0, 0]},
        ],
        "supports": [{"node": "b1", "fix": ["z", "rz"]}],
        "rotors": [
            {
                "name": "disk",
                "hub": "disk",
                "axis": [0.0, 0.0, 1.0],
                "blades": blades,
                "coupling": "full",
                "speed": 314.16,
                "nodes": {"root": [0.0, 0.0, 0.0], "mass": [0.15, 0.0, 0.0]},
                "rigid": [{"from": "root", "to": "mass"}],
                "masses": [{"node": "mass", "m": 18.0 / blades}],
                "roots": [{"node": "root"}],
            }
        ],
    }
    return model_from(data, "disk-on-shaft")
