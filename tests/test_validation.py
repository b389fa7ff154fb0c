"""Whole-model validation against analytic and published values (REFERENCE_VALUES.md).

Each test names its source and tolerance. Models are the shipped files in studies/models/,
edited in memory where a test needs a variant.
"""

import numpy as np
import pytest

from fem import modal, system
from tests.helpers import direction_fraction, model_data, model_from, random_rotation
from whirlmb.analysis import run_modes

BETA_L = np.array([1.87510407, 4.69409113, 7.85475744, 10.99554073])  # REFERENCE_VALUES.md


def cantilever_reference(data):
    """Analytic Euler–Bernoulli frequencies (Hz) of the shipped cantilever, both planes."""
    mat, sec = data["materials"]["steel"], data["sections"]["bar"]
    area = sec["b"] * sec["h"]
    length = np.linalg.norm(np.subtract(data["nodes"]["tip"], data["nodes"]["root"]))
    out = []
    for inertia in (sec["b"] * sec["h"] ** 3 / 12, sec["h"] * sec["b"] ** 3 / 12):
        out.append(
            BETA_L**2 * np.sqrt(mat["E"] * inertia / (mat["rho"] * area * length**4)) / (2 * np.pi)
        )
    return out


def cantilever_bending(data, elements):
    """FE bending frequencies (Hz) in the two planes, split by mode shape."""
    data["beams"][0]["elements"] = elements
    return bending_planes(system.rest_system(model_from(data)))


def bending_planes(rest):
    """The first four bending frequencies (Hz) of a cantilever's rest system in each of the
    two planes, split by mode shape."""
    modes = rest.modes(16)
    planes = ([], [])
    for f, shape in zip(modes.frequency_hz, modes.shapes.T):
        # plane 1: the soft direction (the bar lies flat, up = y: deflection along local z)
        soft = direction_fraction(shape, rest.labels, ("y", "rz"))
        stiff = direction_fraction(shape, rest.labels, ("z", "ry"))
        if max(soft, stiff) > 0.99:
            planes[0 if stiff < soft else 1].append(f)
    return [np.array(p[:4]) for p in planes]


def test_cantilever_both_planes_within_0p1_percent():
    """REFERENCE_VALUES.md, Euler–Bernoulli cantilever: first four bending frequencies in
    both planes within 0.1 % with 20 elements."""
    data = model_data("cantilever.toml")
    reference = sorted(cantilever_reference(data), key=lambda r: r[0])
    computed = sorted(cantilever_bending(data, 20), key=lambda c: c[0])
    for ref, fe in zip(reference, computed):
        np.testing.assert_allclose(fe, ref, rtol=1e-3, err_msg="cantilever vs analytic (0.1 %)")


def test_cantilever_mesh_convergence_order():
    """Hermite cubic beams converge as h⁴ in frequency (second method: the analytic value
    as the limit). The observed order of the 4th mode between 5, 10 and 20 elements is ~4."""
    data = model_data("cantilever.toml")
    reference = min(cantilever_reference(data), key=lambda r: r[0])[3]
    errors = []
    for n in (5, 10, 20):
        fe = min(cantilever_bending(model_data("cantilever.toml"), n), key=lambda c: c[0])
        errors.append(abs(fe[3] - reference) / reference)
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all((orders > 3.5) & (orders < 4.5)), f"observed orders {orders}, errors {errors}"


# --- SSLV104: centrifugal load ----------------------------------------------------------
def sslv104_model():
    """Code_Aster SSLV104 (REFERENCE_VALUES.md): bar 0.04 × 0.04 m, L = 0.5 m along
    (1,1,1)/√3, spin axis (1,0,−1), Ω = 3000 rad/s, clamped on the axis."""
    tip = list(0.5 * np.ones(3) / np.sqrt(3))
    data = {
        "model": {"name": "sslv104"},
        "materials": {"steel": {"E": 2e11, "rho": 7800.0, "nu": 0.0}},
        "sections": {"bar": {"material": "steel", "shape": "rectangle", "b": 0.04, "h": 0.04}},
        "nodes": {"hub": [0.0, 0.0, 0.0]},
        "supports": [{"node": "hub", "fix": "all"}],
        "rotors": [
            {
                "name": "bar",
                "hub": "hub",
                "axis": [1.0, 0.0, -1.0],
                "blades": 1,
                "coupling": "full",
                "speed": 3000.0,
                "nodes": {"root": [0.0, 0.0, 0.0], "tip": tip},
                "beams": [{"from": "root", "to": "tip", "section": "bar", "elements": 20}],
                "roots": [{"node": "root"}],
            }
        ],
    }
    return model_from(data, "sslv104")


def tip_displacement(rs, speed, with_geometric):
    K = rs.stiffness + (speed**2 * rs.geometric if with_geometric else 0.0)
    q = np.linalg.solve(K, speed**2 * rs.centrifugal)
    return np.array([q[rs.labels.index(f"tip.{d}")] for d in "xyz"])


def test_sslv104_tip_displacement():
    """REFERENCE_VALUES.md, SSLV104: each global tip component u_r/√3 = ρΩ²L³/(3√3 E)
    = 8.4438e-3 m (Code_Aster 8.4439e-3) within 0.1 %."""
    rs = system.fixed_hub_system(sslv104_model())
    analytic = 7800 * 3000.0**2 * 0.5**3 / (3 * 2e11) / np.sqrt(3)
    np.testing.assert_allclose(
        tip_displacement(rs, 3000.0, False),
        analytic,
        rtol=1e-3,
        err_msg="SSLV104 tip displacement vs analytic (0.1 %)",
    )


def test_sslv104_geometric_stiffness_stiffens():
    """Thesis Fig. 2.3: adding K_g of the centrifugal tension makes the bar stiffer, so the
    displacement is smaller (and still along the bar)."""
    rs = system.fixed_hub_system(sslv104_model())
    plain = tip_displacement(rs, 3000.0, False)
    stiffened = tip_displacement(rs, 3000.0, True)
    assert np.all(stiffened < plain)
    np.testing.assert_allclose(
        stiffened / np.linalg.norm(stiffened), np.ones(3) / np.sqrt(3), atol=1e-9
    )


# --- rotating cantilever ------------------------------------------------------------------
ROTATING_TABLE = {  # REFERENCE_VALUES.md: λ: (flap 1, flap 2, flap 3, lag 1, lag 2)
    0: (3.5160, 22.0345, 61.6972, 3.5160, 22.0345),
    1: (3.6816, 22.1810, 61.8418, 3.5432, 22.1585),
    2: (4.1373, 22.6149, 62.2732, 3.6218, 22.5263),
    3: (4.7973, 23.3203, 62.9850, 3.7435, 23.1265),
    4: (5.5850, 24.2733, 63.9668, 3.8977, 23.9415),
    5: (6.4495, 25.4461, 65.2050, 4.0739, 24.9500),
    6: (7.3604, 26.8091, 66.6839, 4.2632, 26.1290),
}


def rotating_blade_frequencies(rs, speed, scale):
    """Nondimensional flap (out of plane, z) and lag (in plane) frequencies, ascending."""
    p = rs.poles(speed)
    flap, lag = [], []
    for s, shape in zip(p.values, p.shapes.T):
        if s.imag <= 0:
            continue
        fraction = direction_fraction(shape, rs.labels, ("z", "rx", "ry"))
        (flap if fraction > 0.5 else lag).append(s.imag / scale)
    return np.sort(flap), np.sort(lag)


@pytest.mark.parametrize("lam", sorted(ROTATING_TABLE))
def test_rotating_cantilever_flap_and_lag(lam):
    """REFERENCE_VALUES.md rotating uniform cantilever (hub radius 0): flap within 0.3 %,
    lag within 1 % (Hamza-Cherif & Houmat 2004 for flap 1; converged 120-element model)."""
    data = model_data("rotating-blade.toml")
    data["rotors"][0]["beams"][0]["elements"] = 20
    model = model_from(data)
    section = model.sections["rod"]
    length = model.rotors[0].nodes["tip"][0]
    scale = np.sqrt(section.material.E * section.Iy / (section.mass_per_length * length**4))
    rs = system.fixed_hub_system(model)
    flap, lag = rotating_blade_frequencies(rs, lam * scale, scale)
    ref = ROTATING_TABLE[lam]
    np.testing.assert_allclose(flap[:3], ref[:3], rtol=3e-3, err_msg=f"flap, λ = {lam}")
    np.testing.assert_allclose(lag[:2], ref[3:], rtol=1e-2, err_msg=f"lag, λ = {lam}")
    if lam > 0:
        assert lag[0] < flap[0], "lag drops below flap as the speed grows"


def test_rigid_blade_lag_frequency_from_link_prestress():
    """REFERENCE_VALUES.md (Hammond blade): on a fixed hub, no lag spring, the rotating-frame
    lag frequency is Ω sqrt(e S_b / I_b); all of it comes from the rigid link's geometric
    stiffness minus the centrifugal softening, and the free hinge must not break the
    prestress solve. Tolerance 1e-4 (S_b = m_b·d from the file's rounded cg position)."""
    data = model_data("hammond-rigid.toml")
    data["supports"][0]["fix"] = "all"
    rs = system.fixed_hub_system(model_from(data))
    e, m_b, I_b = 0.3048, 94.9, 1084.7
    S_b = m_b * (3.2668 - e)
    for speed in (10.0, 31.42):
        omega = np.max(rs.poles(speed).values.imag)
        np.testing.assert_allclose(omega, speed * np.sqrt(e * S_b / I_b), rtol=1e-4)


# --- Goland wing --------------------------------------------------------------------------
def test_goland_coupled_modes():
    """Goland wing with the mass centre 10 % chord aft of the elastic axis: first three
    coupled modes within 1.5 % of 7.66, 15.23, 38.79 Hz (issue 2; converged Ritz result).
    With 20 elements we get 7.664, 15.217, 38.830 Hz."""
    result = run_modes(model_from(model_data("goland.toml")), 3)
    np.testing.assert_allclose(result.frequency_hz, [7.66, 15.23, 38.79], rtol=0.015)


def test_goland_uncoupled_bending_and_torsion():
    """REFERENCE_VALUES.md Goland: with zero offset (I_α about the elastic axis kept at
    8.66 kg m) first bending 49.5 rad/s and first torsion 87.1 rad/s, within 0.5 %."""
    data = model_data("goland.toml")
    section = next(iter(data["sections"].values()))
    chord = 1.8288
    i_alpha = 35.71 * ((0.25 * chord) ** 2 + (0.10 * chord) ** 2)  # parallel axis
    section["cg_offset"] = [0.0, 0.0]
    section["mass_radius_of_gyration"] = float(np.sqrt(i_alpha / 35.71))
    rest = system.rest_system(model_from(data))
    modes = rest.modes(6)
    omega = 2 * np.pi * modes.frequency_hz
    torsion = [
        w
        for w, s in zip(omega, modes.shapes.T)
        if direction_fraction(s, rest.labels, ("ry",)) > 0.99
    ]
    bending = [
        w
        for w, s in zip(omega, modes.shapes.T)
        if direction_fraction(s, rest.labels, ("z", "rx")) > 0.99
    ]
    np.testing.assert_allclose(bending[0], 49.5, rtol=5e-3, err_msg="Goland first bending")
    np.testing.assert_allclose(torsion[0], 87.1, rtol=5e-3, err_msg="Goland first torsion")


# --- invariance ---------------------------------------------------------------------------
def rotate_vectors(table, Q, keys):
    for key in keys:
        if key in table:
            table[key] = list(Q @ np.asarray(table[key], dtype=float))


def test_results_invariant_under_rotation_of_the_model():
    """Rotating the whole Goland wing in space (nodes and up vectors) leaves its
    frequencies unchanged (1e-8 relative; round-off of the eigen-solve is ~1e-9): a property of a correct 3D formulation."""
    data = model_data("goland.toml")
    Q = random_rotation(7)
    rotate_vectors(data["nodes"], Q, list(data["nodes"]))
    for b in data["beams"]:
        rotate_vectors(b, Q, ("up",))
    reference = run_modes(model_from(model_data("goland.toml")), 8).frequency_hz
    rotated = run_modes(model_from(data), 8).frequency_hz
    np.testing.assert_allclose(rotated, reference, rtol=1e-8)


def test_rotating_results_invariant_under_rotation_of_the_model():
    """The rotating blade with blade geometry and spin axis rotated together: same
    rotating-frame poles (Coriolis, softening and prestress terms): the lowest 20 to 1e-8
    (the axial modes near 1e5 rad/s carry ~1e-6 round-off and are left out)."""
    data = model_data("rotating-blade.toml")
    Q = random_rotation(3)
    rotor = data["rotors"][0]
    rotate_vectors(rotor, Q, ("axis",))
    rotate_vectors(rotor["nodes"], Q, list(rotor["nodes"]))
    speed = 30.0
    reference = system.fixed_hub_system(model_from(model_data("rotating-blade.toml"))).poles(speed)
    rotated = system.fixed_hub_system(model_from(data)).poles(speed)
    lowest = np.sort(np.abs(reference.values.imag))[:40:2]
    np.testing.assert_allclose(np.sort(np.abs(rotated.values.imag))[:40:2], lowest, rtol=1e-8)


# --- damping and MAC ----------------------------------------------------------------------
def test_modal_damping_builder():
    """Thesis §2.1 (Géradin & Rixen): the first m modes get exactly the requested ratio;
    the tail is stiffness-proportional, ε_s = a ω_s / 2 with a = 2ε/ω_m."""
    data = model_data("cantilever.toml")
    data["damping"] = {"ratio": 0.02, "modes": 3}
    rest = system.rest_system(model_from(data))
    modes = rest.modes()
    modal_C = modes.shapes.T @ rest.damping @ modes.shapes  # mass-normalised shapes
    omega = modes.angular_frequency
    zeta = np.diag(modal_C) / (2 * omega)
    np.testing.assert_allclose(zeta[:3], 0.02, rtol=1e-8)
    np.testing.assert_allclose(zeta[3:8], 0.02 * omega[3:8] / omega[2], rtol=1e-6)
    off_diagonal = modal_C - np.diag(np.diag(modal_C))
    assert np.max(np.abs(off_diagonal)) < 1e-8 * np.max(np.abs(modal_C))


def test_mac_tracking_recovers_a_permutation():
    """MAC (thesis eq. 2.16) is 1 for a shape with itself (any scaling) and the
    assignment (scipy linear_sum_assignment) recovers a shuffled mode order."""
    rs = system.fixed_hub_system(model_from(model_data("rotating-blade.toml")))
    p = rs.poles(10.0)
    shapes = p.shapes[:, p.values.imag > 0][:, :8]  # one of each conjugate pair
    shuffled = shapes[:, [3, 0, 7, 1, 6, 2, 5, 4]] * (2.0 - 1.0j)
    order = modal.track(shapes, shuffled)
    np.testing.assert_allclose(modal.mac(shapes, shuffled[:, order]).diagonal(), 1.0, rtol=1e-12)
    assert list(order) == [1, 3, 5, 0, 7, 6, 4, 2]
