"""Models the cross-check tests share: Hammond's rigid-blade ground resonance (thesis
Table 3.1, docs/contract/reference-values.md "Helicopter ground resonance") with edited
parameters (``hammond``: tests.models.hammond_fe), the model hung from its hub, and the
rotating cantilever (docs/contract/reference-values.md "Rotating uniform cantilever")."""

from tests.helpers import model_data, model_from
from tests.models import hammond_fe as hammond  # noqa: F401 (the shipped model, edited)

HAMMOND = "studies/models/hammond-rigid.toml"
BLADE = "studies/models/rotating-blade.toml"
BLADE_SCALE = 13.993  # sqrt(EI/(m L⁴)) of the rod, rad/s (model file header)


def hung_mass():
    """Hammond's model (thesis parameters) with 100 kg hung from the hub by a stationary
    rigid link: the slave "base" 1 m below, offset (0.3, 0.2) m sideways."""
    data = model_data("hammond-rigid.toml")
    data["nodes"]["base"] = [0.3, 0.2, -1.0]
    data["masses"].append({"node": "base", "m": 100.0})
    data["rigid"] = [{"from": "hub", "to": "base"}]
    return model_from(data)


DISSIMILAR_SPEED = 27.0  # rad/s, near the peak of the dissimilar model's instability
DISSIMILAR_REVOLUTIONS = 20  # one stroboscopic sample per revolution
# 1/s: discretisation error of the twin's 16 linear beam elements per blade at 27 rad/s, from
# the 16 → 32 refinement (second order): (0.9941 − 0.9827) · 4/3 (docs/crosscheck.md)
DISSIMILAR_MESH_ERROR = 0.015
# 1/s: the two meshes' errors in the undamped growth of studies/models/ground-resonance-fe.toml
# at 34 rad/s with 16 elements on both sides, against the converged ≈ 0.60 (FE 16, 32:
# 0.5848, 0.5953; Exudyn 16, 32: 0.666, 0.620; docs/crosscheck.md): twin +0.066, FE −0.015
GROUND_RESONANCE_MESH_ERROR_34 = 0.08


def dissimilar_crosscheck(speed: float = DISSIMILAR_SPEED, elements: int = 16):
    """The Exudyn cross-check of the dissimilar-blade FE ground-resonance model
    (:func:`tests.stability.fe_models.ground_resonance_16` with ``dissimilar=True``: a stiff
    in-plane hinge spring and a damper at every root, blade 4's damper inoperative, Coleman
    not exact) against the default Floquet path (``reference="default-floquet"``).

    The blades differ, so the record is sampled once per revolution (Δ = T, no blade
    relabelling); the growth is identified from the hub's x, y and each blade tip's lag
    displacement (``blade_dofs=("y",)``, ``blade_nodes=1``: 6 channels, 12 per lifted
    snapshot, fewer than the record's 20 snapshots). Default step 1 ms, generalized-α 0.9,
    perturbation 1e-3 (docs/crosscheck.md "Dissimilar flexible blades").
    """
    from crosscheck.compare import run_crosscheck
    from tests.stability.fe_models import ground_resonance_16

    return run_crosscheck(
        ground_resonance_16(elements, dissimilar=True),
        speed,
        revolutions=DISSIMILAR_REVOLUTIONS,
        blade_dofs=("y",),
        blade_nodes=1,
        reference="default-floquet",
    )
