"""The floating-frame rotor–hub coupling against analytic results and second methods.

References: docs/contract/reference-values.md ("Gyroscopic rigid rotor on a pivot"), the free
symmetric top (Goldstein, Classical Mechanics §5.6/5.7), thesis §3.4.3 (unbalance F = m e Ω²), and
the element kernels of fem/beam.py as an independent implementation of the rotating terms.
"""

import numpy as np
import pytest

from fem import assembly, beam, coupling, modal, system
from fem.periodic import harmonic_weights
from fem.rotations import axis_rotation, skew
from tests.helpers import model_data, model_from, offset_tilted_blade
from tests.models import pivot_rotor
from whirlmb.model import parse_model
from whirlmb.stability.floquet import floquet


@pytest.mark.parametrize("speed", [0.0, 50.0, 200.0, 800.0])
def test_gyroscopic_pivot_full_coupling(speed):
    """docs/contract/reference-values.md: I_d ω² ∓ I_p Ω ω − k = 0 within 0.1 % (we get ~1e-12),
    undamped (|Re| tiny) and no spurious Ω² tilt stiffness: the tilt stiffness stays k."""
    blades, m, radius, height, k = 4, 2.0, 0.5, 0.3, 5000.0
    I_p = blades * m * radius**2
    I_d = blades * m * radius**2 / 2 + blades * m * height**2
    ps = system.periodic_system(pivot_rotor(), speed)
    assert ps.is_time_invariant(1e-12), "a ring of N ≥ 3 equal masses is isotropic"
    M, C, K = ps.averaged()
    np.testing.assert_allclose(K, k * np.eye(2), rtol=1e-12, atol=1e-9 * k)
    p = modal.poles(M, C, K)
    analytic = np.sort(
        np.concatenate(
            [np.abs(np.roots([I_d, -I_p * speed, -k])), np.abs(np.roots([I_d, I_p * speed, -k]))]
        )
    )
    np.testing.assert_allclose(np.sort(np.abs(p.values.imag)), analytic, rtol=1e-3)
    assert np.max(np.abs(p.values.real)) < 1e-9 * np.max(np.abs(p.values))


def test_partial_coupling_loses_the_gyroscopic_coupling():
    """With partial (translation-only) coupling the blades never see the hub tilt: the
    tilt frequency is sqrt(k/I_hub) at every speed — no rotor inertia, no gyroscopic
    splitting. This is why partial coupling cannot carry whirl flutter."""
    k, I_hub = 5000.0, 0.7
    for speed in (0.0, 200.0):
        ps = system.periodic_system(pivot_rotor("partial", hub_inertia=I_hub), speed)
        p = modal.poles(*ps.averaged())
        np.testing.assert_allclose(np.abs(p.values.imag), np.sqrt(k / I_hub), rtol=1e-10)


def test_free_symmetric_top_in_the_rotating_frame():
    """A lumped inertia diag(I_d, I_d, I_p) on free tilt hinges of a fixed hub, seen in the
    frame spinning at Ω: rotating-frame frequencies Ω (a fixed tilt seen from the rotating
    frame) and |I_p − I_d| Ω / I_d (nutation I_p Ω / I_d shifted by −Ω) — Goldstein §5.7.
    Checks the second-order body-rate terms of rotational inertia."""
    I_d, I_p, speed = 0.3, 0.5, 40.0
    data = {
        "model": {"name": "top"},
        "nodes": {"hub": [0.0, 0.0, 0.0]},
        "supports": [{"node": "hub", "fix": "all"}],
        "rotors": [
            {
                "name": "top",
                "hub": "hub",
                "axis": [0.0, 0.0, 1.0],
                "blades": 1,
                "coupling": "full",
                "nodes": {"root": [0.0, 0.0, 0.0]},
                "masses": [{"node": "root", "m": 1.0, "inertia": [I_d, I_d, I_p]}],
                "roots": [{"node": "root", "hinge": ["rx", "ry"]}],
            }
        ],
    }
    rs = system.fixed_hub_system(parse_model(data, "top"))
    frequencies = np.sort(np.abs(rs.poles(speed).values.imag))
    np.testing.assert_allclose(
        frequencies[::2], sorted([speed, abs(I_p - I_d) * speed / I_d]), rtol=1e-10
    )


def test_rotating_terms_match_the_beam_kernel():
    """Two implementations of the rotating-frame beam terms must agree (1e-12): the
    kinetic-energy form of fem.coupling (mass points) and fem.beam.rotating_matrices
    (element kernel). Torsional inertia is set to zero: the kernel has translations only."""
    data = model_data("rotating-blade.toml")
    data["sections"]["rod"]["mass_radius_of_gyration"] = 0.0
    rotor = data["rotors"][0]
    rotor["axis"] = [0.3, -0.2, 1.0]
    rotor["nodes"]["root"] = [0.1, 0.2, -0.05]  # off the axis, like a hinge offset
    model = model_from(data)
    comp = system.blade_component(model, 0)
    M, G1, K1, f1 = coupling.rotating_frame_terms(comp)
    e = comp.elements
    g, k1, f = beam.rotating_matrices(
        comp.positions[e.node1],
        comp.positions[e.node2],
        e.frames,
        e.length,
        e.mass_per_length,
        e.cg_y,
        e.cg_z,
        comp.axis,
    )
    dofs = e.dofs()
    scale = np.max(np.abs(M))
    np.testing.assert_allclose(M, comp.mass.toarray(), atol=1e-12 * scale)
    np.testing.assert_allclose(
        G1, assembly.scatter(g, dofs, comp.size).toarray(), atol=1e-12 * scale
    )
    np.testing.assert_allclose(
        K1, assembly.scatter(k1, dofs, comp.size).toarray(), atol=1e-12 * scale
    )
    np.testing.assert_allclose(f1, assembly.scatter_vector(f, dofs, comp.size), atol=1e-12 * scale)


def test_unbalance_force():
    """Thesis §3.4.3: a single point mass m at radius e spinning at Ω pushes its hub with the
    rotating force m e Ω² (cos Ωt, sin Ωt) — the forcing harmonics of the coupled system."""
    m, e, speed = 3.0, 0.4, 25.0
    data = {
        "model": {"name": "unbalance"},
        "nodes": {"hub": [0.0, 0.0, 0.0]},
        "masses": [{"node": "hub", "m": [100.0, 100.0, 0.0]}],
        "springs": [{"node": "hub", "k": [1e5, 1e5, 0, 0, 0, 0]}],
        "supports": [{"node": "hub", "fix": ["z", "rx", "ry", "rz"]}],
        "rotors": [
            {
                "name": "r",
                "hub": "hub",
                "axis": [0.0, 0.0, 1.0],
                "blades": 1,
                "coupling": "partial",
                "nodes": {"root": [0.0, 0.0, 0.0], "m": [e, 0.0, 0.0]},
                "rigid": [{"from": "root", "to": "m"}],
                "masses": [{"node": "m", "m": m}],
                "roots": [{"node": "root"}],
            }
        ],
    }
    ps = system.periodic_system(parse_model(data, "unbalance"), speed)
    x, y = ps.labels.index("hub.x"), ps.labels.index("hub.y")
    for t in np.random.default_rng(1).uniform(0, 1, 5):
        force = ps.force(t)
        np.testing.assert_allclose(
            force[[x, y]],
            m * e * speed**2 * np.array([np.cos(speed * t), np.sin(speed * t)]),
            rtol=1e-12,
        )


def brute_force_terms(form, axis, azimuth, full, t):
    """M, C, K, f of one blade at time t evaluated directly (no harmonics): L_v(t), L_p(t)
    and their exact time derivatives (dH/dt = Ω ã H) substituted into Lagrange's equations."""
    speed = form.speed
    H = axis_rotation(axis, speed * t + azimuth)
    L_v, L_p = coupling.hub_maps(form, H, full)
    rate = speed * skew(np.asarray(axis)) @ H
    # hub_maps is linear in Hᵀ in its hub blocks: at Ḣ, less its constant blocks, it is L̇
    dL_v, dL_p = (
        a - b
        for a, b in zip(
            coupling.hub_maps(form, rate, full), coupling.hub_maps(form, np.zeros((3, 3)), full)
        )
    )
    Q, ell = form.quadratic, form.linear
    M = L_v.T @ Q @ L_v
    B = L_v.T @ Q @ L_p
    dM = dL_v.T @ Q @ L_v + L_v.T @ Q @ dL_v
    dB = dL_v.T @ Q @ L_p + L_v.T @ Q @ dL_p
    S = L_p.T @ Q @ L_p
    return M, dM + B - B.T, dB - S, L_p.T @ ell - dL_v.T @ ell


def test_harmonics_against_brute_force_at_random_times():
    """The exact harmonic coefficients reproduce the directly evaluated time-dependent
    matrices at random times to 1e-10 (relative), for a flexible, hinged, offset blade with
    full coupling (every harmonic present)."""
    data = model_data("rotating-blade.toml")
    rotor = data["rotors"][0]
    rotor["nodes"]["root"] = [0.2, 0.0, 0.0]
    rotor["roots"][0]["hinge"] = ["ry"]
    model = model_from(data)
    form = coupling.blade_form(system.blade_model(model, 0).component, 30.0)
    axis = np.asarray(model.rotors[0].axis)
    terms = coupling.coupled_terms(form, axis, 0.7, True)
    for t in np.random.default_rng(4).uniform(0, 10, 4):
        w = harmonic_weights(30.0 * t)
        direct = brute_force_terms(form, axis, 0.7, True, t)
        for name, coefficients, value in zip(
            ("M", "C", "K", "f"),
            (terms.mass, terms.damping, terms.stiffness, terms.forcing),
            direct,
        ):
            scale = np.max(np.abs(value))
            np.testing.assert_allclose(
                np.tensordot(w, coefficients, 1), value, atol=1e-10 * scale, err_msg=name
            )


@pytest.mark.parametrize(
    "name", ["hammond-rigid.toml", "wing-propeller.toml", "rotating-shaft.toml"]
)
def test_zero_speed_is_the_structure_at_rest(name):
    """Ω = 0: the coupled system is time-invariant and has the frequencies of the structure
    at rest (a separate assembly with blades attached as constraints), to 1e-6: the two use
    different coordinates (blade DOFs relative to the hub frame vs absolute), and with
    stiffness ratios ~1e7 their round-off differs at ~1e-8."""
    model = model_from(model_data(name))
    ps = system.periodic_system(model, 0.0)
    assert ps.is_time_invariant()
    coupled = modal.undamped_modes(ps.mass[0], ps.stiffness[0], 12).frequency_hz
    rest = system.rest_system(model).modes(12).frequency_hz
    np.testing.assert_allclose(coupled, rest, rtol=1e-6, atol=1e-8)


def test_mass_matrix_by_brute_force_quadrature():
    """M(t) of a flexible, offset, fully coupled blade from its exact harmonics equals a
    brute-force quadrature at random times, done the thesis's way in the inertial frame:
    every mass point's velocity Jacobian ∂ẋ/∂[ṡ, β̇, q̇] = [I, −(H r)~, H N] at time t
    (and [0, I, H N_r] for rotational inertia), summed as Jᵀ (H W Hᵀ) J — 1e-10 relative."""
    from fem import inertia

    model = offset_tilted_blade()
    comp = system.blade_model(model, 0).component
    speed, azimuth = 30.0, 0.4
    axis = np.asarray(model.rotors[0].axis)
    terms = coupling.coupled_terms(coupling.blade_form(comp, speed), axis, azimuth, True)
    translational, rotational = inertia.mass_points(comp)
    n = comp.size
    for t in np.random.default_rng(9).uniform(0, 1, 3):
        H = axis_rotation(axis, speed * t + azimuth)
        M = np.zeros((6 + n, 6 + n))
        for group in translational:
            for W, r, N, dofs in zip(group.weight, group.position, group.maps, group.dofs):
                J = np.zeros((3, 6 + n))
                J[:, :3] = np.eye(3)
                J[:, 3:6] = -skew(H @ r)
                J[:, 6 + dofs] = H @ N
                M += J.T @ (H @ W @ H.T) @ J
        for group in rotational:
            for Jm, _, N, dofs in zip(group.weight, group.position, group.maps, group.dofs):
                J = np.zeros((3, 6 + n))
                J[:, 3:6] = np.eye(3)
                J[:, 6 + dofs] = H @ N
                M += J.T @ (H @ Jm @ H.T) @ J
        harmonic = np.tensordot(harmonic_weights(speed * t), terms.mass, 1)
        np.testing.assert_allclose(harmonic, M, atol=1e-10 * np.max(np.abs(M)))


def test_gyroscopic_pivot_floquet_on_the_unit_circle():
    """The rigid rotor on a pivot (full coupling) through Floquet: |ρ| = 1 to 1e-8."""
    result = floquet(system.periodic_system(pivot_rotor(), 200.0))
    np.testing.assert_allclose(np.abs(result.multipliers), 1.0, atol=1e-8)


def two_rotors_on_a_pivot(second_axis):
    """Two equal point-mass rings (as in tests.models.pivot_rotor) on one pivot."""
    rotor = {
        "hub": "pivot",
        "blades": 4,
        "coupling": "full",
        "speed": 0.0,
        "nodes": {"root": [0.0, 0.0, 0.0], "mass": [0.5, 0.0, 0.3]},
        "rigid": [{"from": "root", "to": "mass"}],
        "masses": [{"node": "mass", "m": 2.0}],
        "roots": [{"node": "root"}],
    }
    return parse_model(
        {
            "model": {"name": "two-rotors"},
            "nodes": {"pivot": [0.0, 0.0, 0.0]},
            "supports": [{"node": "pivot", "fix": ["x", "y", "z", "rz"]}],
            "springs": [{"node": "pivot", "k": [0, 0, 0, 5000.0, 5000.0, 0]}],
            "rotors": [
                dict(rotor, name="front", axis=[0.0, 0.0, 1.0]),
                dict(rotor, name="rear", axis=second_axis),
            ],
        },
        "two-rotors",
    )


@pytest.mark.parametrize("direction", [-1.0, 1.0], ids=["counter", "co"])
def test_two_rotors_on_one_hub(direction):
    """Two equal rotors on one pivot (docs/contract/reference-values.md pivot equations, inertias summed):
    counter-rotating, the gyroscopic moments cancel (I_p,total = 0) and both whirl
    frequencies are sqrt(k / I_d,total); co-rotating, they split as I_d ω² ∓ 2 I_p Ω ω − k = 0.
    Floquet keeps |ρ| = 1 (1e-8); frequencies to 1e-9 relative."""
    k, speed = 5000.0, 150.0
    I_p = 2 * 4 * 2.0 * 0.5**2 * (1.0 if direction > 0 else 0.0)
    I_d = 2 * (4 * 2.0 * 0.5**2 / 2 + 4 * 2.0 * 0.3**2)
    ps = system.periodic_system(two_rotors_on_a_pivot([0.0, 0.0, direction]), speed)
    result = floquet(ps)
    np.testing.assert_allclose(np.abs(result.multipliers), 1.0, atol=1e-8)
    poles = modal.poles(*ps.averaged())
    analytic = np.abs(
        np.concatenate([np.roots([I_d, -I_p * speed, -k]), np.roots([I_d, I_p * speed, -k])])
    )
    np.testing.assert_allclose(np.sort(np.abs(poles.values.imag)), np.sort(analytic), rtol=1e-9)
