"""Tests of the 3D Euler-Bernoulli beam element kernels in fem.beam.

Each test states its reference (textbook closed form, analytic result, or an independent
computation) and its tolerance.  Textbook closed forms: J.S. Przemieniecki, "Theory of
Matrix Structural Analysis" (1968): stiffness §5.6, geometric stiffness §15, consistent mass
§11 (no rotary inertia); the 3D w-plane sign layout (θy = −dw/dx, so the L cross terms change
sign) as in W. McGuire, R.H. Gallagher, R.D. Ziemian, "Matrix Structural Analysis" (2000).
"""

import numpy as np
import pytest
from numpy.polynomial import Polynomial
from scipy.integrate import quad
from scipy.linalg import eigh

from fem import beam

RNG_SEED = 20240601
V, W, U, TX = [1, 5, 7, 11], [2, 4, 8, 10], [0, 6], [3, 9]
BAR = np.array([[1.0, -1.0], [-1.0, 1.0]])
W_PLANE_SIGNS = np.diag([1.0, -1.0, 1.0, -1.0])


def random_rotation(rng):
    """A random proper rotation matrix (det = +1), by QR of a Gaussian matrix."""
    q, r = np.linalg.qr(rng.standard_normal((3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    return q if np.linalg.det(q) > 0 else -q


def make_elements(seed=RNG_SEED, nel=5):
    """Randomly oriented elements with random section properties (SI units)."""
    rng = np.random.default_rng(seed)
    node1 = rng.uniform(-2.0, 2.0, (nel, 3))
    node2 = node1 + rng.uniform(-1.5, 1.5, (nel, 3))
    axis = rng.standard_normal(3)
    return dict(
        node1=node1,
        node2=node2,
        up=rng.standard_normal((nel, 3)),
        length=np.linalg.norm(node2 - node1, axis=1),
        EA=rng.uniform(1e8, 1e9, nel),
        EIy=rng.uniform(1e5, 1e6, nel),
        EIz=rng.uniform(1e5, 1e6, nel),
        GJ=rng.uniform(1e4, 1e5, nel),
        m=rng.uniform(5.0, 50.0, nel),
        cg_y=rng.uniform(-0.1, 0.1, nel),
        cg_z=rng.uniform(-0.1, 0.1, nel),
        Ix=rng.uniform(0.1, 1.0, nel),
        axis=axis / np.linalg.norm(axis),
    )


@pytest.fixture
def elements():
    return make_elements()


def relative_error(actual, expected):
    return np.max(np.abs(actual - expected)) / np.max(np.abs(expected))


def place(matrix, dofs, block):
    matrix[np.ix_(dofs, dofs)] += block


def bending_v(L, a, b, c, d):
    """Textbook 4x4 bending pattern on (v1, θz1, v2, θz2)."""
    return np.array(
        [
            [a, b * L, -a, b * L],
            [b * L, c * L**2, -b * L, d * L**2],
            [-a, -b * L, a, -b * L],
            [b * L, d * L**2, -b * L, c * L**2],
        ],
        dtype=float,
    )


def bending_w(L, a, b, c, d):
    """Textbook 4x4 bending pattern on (w1, θy1, w2, θy2): L cross terms change sign."""
    return np.array(
        [
            [a, -b * L, -a, -b * L],
            [-b * L, c * L**2, b * L, d * L**2],
            [-a, b * L, a, b * L],
            [-b * L, d * L**2, b * L, c * L**2],
        ],
        dtype=float,
    )


def textbook_stiffness(L, EA, EIy, EIz, GJ):
    """12EI/L³, 6EI/L², 4EI/L, 2EI/L; EA/L; GJ/L."""
    K = np.zeros((12, 12))
    place(K, U, EA / L * BAR)
    place(K, TX, GJ / L * BAR)
    place(K, V, EIz / L**3 * bending_v(L, 12, 6, 4, 2))
    place(K, W, EIy / L**3 * bending_w(L, 12, 6, 4, 2))
    return K


def textbook_mass(L, m, Ix):
    """Consistent mass mL/420 [156, 22L, 54, −13L, 4L², −3L²], axial mL/420 [140, 70],
    torsion Ix L [1/3, 1/6]."""
    M = np.zeros((12, 12))
    place(M, U, m * L / 420 * np.array([[140.0, 70.0], [70.0, 140.0]]))
    place(M, TX, Ix * L * np.array([[1 / 3, 1 / 6], [1 / 6, 1 / 3]]))
    block_v = (
        m
        * L
        / 420
        * np.array(
            [
                [156, 22 * L, 54, -13 * L],
                [22 * L, 4 * L**2, 13 * L, -3 * L**2],
                [54, 13 * L, 156, -22 * L],
                [-13 * L, -3 * L**2, -22 * L, 4 * L**2],
            ]
        )
    )
    block_w = (
        m
        * L
        / 420
        * np.array(
            [
                [156, -22 * L, 54, 13 * L],
                [-22 * L, 4 * L**2, -13 * L, -3 * L**2],
                [54, -13 * L, 156, 22 * L],
                [13 * L, -3 * L**2, 22 * L, 4 * L**2],
            ]
        )
    )
    place(M, V, block_v)
    place(M, W, block_w)
    return M


def textbook_geometric(L, P, rp2):
    """P/(30L) [36, 3L, 4L², −L²]; axial P/L; torsion P r_p²/L."""
    K = np.zeros((12, 12))
    place(K, U, P / L * BAR)
    place(K, TX, P * rp2 / L * BAR)
    place(K, V, P / (30 * L) * bending_v(L, 36, 3, 4, -1))
    place(K, W, P / (30 * L) * bending_w(L, 36, 3, 4, -1))
    return K


def rigid_body_modes_global(node1, node2):
    """(nel, 6, 12) global DOF vectors: 3 unit translations and 3 unit small rotations φ
    (u = φ × x, θ = φ) of each free element."""
    modes = np.zeros((len(node1), 6, 12))
    for k, direction in enumerate(np.eye(3)):
        for start, node in ((0, node1), (6, node2)):
            modes[:, k, start : start + 3] = direction
            modes[:, 3 + k, start : start + 3] = np.cross(direction, node)
            modes[:, 3 + k, start + 3 : start + 6] = direction
    return modes


# ------------------------------------------------------------------- 1. shape functions
def test_gauss_points_map_to_unit_interval():
    # Reference: ∫_0^1 ξ^k dξ = 1/(k+1), exact for k <= 2n−1; tolerance 1e-14.
    xi, weights = beam.gauss_points(4)
    assert np.all((xi > 0) & (xi < 1))
    for k in range(8):
        assert abs(weights @ xi**k - 1 / (k + 1)) < 1e-14, k


def test_shape_functions_reproduce_nodal_dofs(elements):
    # Reference: interpolation property [N_t; N_r](0) = [I6 0], (1) = [0 I6]; tol 1e-14.
    N_t, N_r = beam.shape_functions(elements["length"], np.array([0.0, 1.0]))
    stacked = np.concatenate([N_t, N_r], axis=2)  # (2, nel, 6, 12)
    identity_1 = np.hstack([np.eye(6), np.zeros((6, 6))])
    identity_2 = np.hstack([np.zeros((6, 6)), np.eye(6)])
    np.testing.assert_allclose(
        stacked[0], np.broadcast_to(identity_1, stacked[0].shape), atol=1e-14
    )
    np.testing.assert_allclose(
        stacked[1], np.broadcast_to(identity_2, stacked[1].shape), atol=1e-14
    )


def test_rotations_and_derivatives_are_consistent(elements):
    # Reference: θz = v', θy = −w' (Euler-Bernoulli kinematics), and shape_derivatives
    # equal central finite differences of shape_functions (step 1e-6 of ξ; tol 1e-7 relative).
    L = elements["length"]
    xi, step = np.array([0.13, 0.5, 0.77]), 1e-6
    N_t, N_r = beam.shape_functions(L, xi)
    slopes, twist_rate, curvatures = beam.shape_derivatives(L, xi)
    fd = lambda f: (f(xi + step) - f(xi - step)) / (2 * step * L[None, :, None, None])
    fd_slopes = fd(lambda s: beam.shape_functions(L, s)[0])
    fd_rotations = fd(lambda s: beam.shape_functions(L, s)[1])
    fd_curvatures = fd(lambda s: beam.shape_derivatives(L, s)[0])
    np.testing.assert_allclose(slopes, fd_slopes, atol=1e-7 * np.abs(fd_slopes).max())
    np.testing.assert_allclose(
        twist_rate, fd_rotations[:, :, 0], atol=1e-7 * np.abs(twist_rate).max()
    )
    np.testing.assert_allclose(
        curvatures, fd_curvatures[:, :, 1:], atol=1e-7 * np.abs(curvatures).max()
    )
    np.testing.assert_allclose(N_r[:, :, 2], slopes[:, :, 1], atol=1e-14, err_msg="θz = v'")
    np.testing.assert_allclose(N_r[:, :, 1], -slopes[:, :, 2], atol=1e-14, err_msg="θy = −w'")


def test_local_rigid_motion_is_interpolated_exactly_with_zero_strain(elements):
    # Reference: rigid motion u = t + φ × (x,0,0), θ = φ lies in the interpolation space,
    # so N reproduces it and all strains (u', θx', v'', w'') vanish; tolerance 1e-12.
    L = elements["length"]
    rng = np.random.default_rng(1)
    t, phi = rng.standard_normal(3), rng.standard_normal(3)
    q = np.zeros((len(L), 12))
    q[:, 0:3], q[:, 3:6] = t, phi
    q[:, 6:9], q[:, 9:12] = t + np.cross(phi, np.stack([L, 0 * L, 0 * L], -1)), phi
    xi = np.linspace(0.0, 1.0, 7)
    N_t, N_r = beam.shape_functions(L, xi)
    position = np.stack([np.outer(xi, L), 0 * np.outer(xi, L), 0 * np.outer(xi, L)], -1)
    np.testing.assert_allclose(
        np.einsum("pnij,nj->pni", N_t, q), t + np.cross(phi, position), atol=1e-12
    )
    np.testing.assert_allclose(
        np.einsum("pnij,nj->pni", N_r, q), np.broadcast_to(phi, (7, len(L), 3)), atol=1e-12
    )
    slopes, twist_rate, curvatures = beam.shape_derivatives(L, xi)
    assert np.abs(np.einsum("pnj,nj->pn", slopes[:, :, 0], q)).max() < 1e-12
    assert np.abs(np.einsum("pnj,nj->pn", twist_rate, q)).max() < 1e-12
    assert np.abs(np.einsum("pnkj,nj->pnk", curvatures, q)).max() < 1e-12


def test_global_rigid_body_modes_have_zero_strain_energy(elements):
    # Reference: rigid motions of a free element store no strain energy: qᵀ K q = 0 for the
    # 3 translations and 3 small rotations built in global coordinates; 1e-9 relative to
    # max|K| |q|².
    e = elements
    R = beam.element_frames(e["node1"], e["node2"], e["up"])
    K = beam.to_global(beam.local_stiffness(e["length"], e["EA"], e["EIy"], e["EIz"], e["GJ"]), R)
    modes = rigid_body_modes_global(e["node1"], e["node2"])
    energy = np.einsum("nki,nij,nkj->nk", modes, K, modes)
    scale = np.abs(K).max(axis=(1, 2))[:, None] * np.einsum("nki,nki->nk", modes, modes)
    assert np.all(np.abs(energy) / scale < 1e-9), energy / scale


# -------------------------------------------------------------------------- frames
def test_element_frames_orthonormal_and_follow_up(elements):
    # Reference: definition (x along element, y in the x-up plane on up's side); tol 1e-14.
    e = elements
    R = beam.element_frames(e["node1"], e["node2"], e["up"])
    np.testing.assert_allclose(
        R @ np.swapaxes(R, 1, 2), np.broadcast_to(np.eye(3), R.shape), atol=1e-14
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-14)
    span = e["node2"] - e["node1"]
    np.testing.assert_allclose(R[:, 0], span / e["length"][:, None], atol=1e-14)
    assert np.all(np.einsum("ni,ni->n", R[:, 1], e["up"]) > 0), "y on up side"
    np.testing.assert_allclose(np.einsum("ni,ni->n", R[:, 2], e["up"]), 0.0, atol=1e-14)


def test_element_frames_defaults_and_errors():
    # Reference: spec: up None -> global z, or global y for elements along z; parallel raises.
    node1 = np.zeros((2, 3))
    node2 = np.array([[2.0, 0.0, 0.0], [0.0, 0.0, 3.0]])
    R = beam.element_frames(node1, node2, None)
    np.testing.assert_allclose(R[0], [[1, 0, 0], [0, 0, 1], [0, -1, 0]], atol=1e-15)
    np.testing.assert_allclose(R[1], [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-15)
    R_mixed = beam.element_frames(node1, node2, [[0.0, 1.0, 0.0], None])
    np.testing.assert_allclose(R_mixed[0], np.eye(3), atol=1e-15)
    np.testing.assert_allclose(R_mixed[1], R[1], atol=1e-15)
    with pytest.raises(ValueError):
        beam.element_frames(node1, node2, [[1.0, 1e-9, 0.0], [0.0, 1.0, 0.0]])
    with pytest.raises(ValueError):
        beam.element_frames(node1, node2, np.zeros((2, 3)))
    with pytest.raises(ValueError):
        beam.element_frames(node1, node1, None)


# ----------------------------------------------------------------- 2. closed forms
def test_local_stiffness_matches_textbook(elements):
    # Reference: Przemieniecki closed-form 3D beam stiffness; tolerance 1e-12 relative.
    e = elements
    K = beam.local_stiffness(e["length"], e["EA"], e["EIy"], e["EIz"], e["GJ"])
    for n in range(len(e["length"])):
        expected = textbook_stiffness(
            e["length"][n], e["EA"][n], e["EIy"][n], e["EIz"][n], e["GJ"][n]
        )
        assert relative_error(K[n], expected) < 1e-12


def test_local_mass_zero_offset_matches_przemieniecki(elements):
    # Reference: Przemieniecki consistent mass (no rotary inertia); tolerance 1e-12 relative.
    e = elements
    zero = np.zeros_like(e["length"])
    M = beam.local_mass(e["length"], e["m"], zero, zero, e["Ix"])
    for n in range(len(e["length"])):
        assert relative_error(M[n], textbook_mass(e["length"][n], e["m"][n], e["Ix"][n])) < 1e-12


def test_geometric_stiffness_constant_force_matches_textbook(elements):
    # Reference: Przemieniecki geometric stiffness, constant P; tolerance 1e-12 relative.
    e = elements
    P = np.linspace(-3e4, 5e4, len(e["length"]))
    rp2 = (e["EIy"] + e["EIz"]) / e["EA"]
    K_g = beam.local_geometric_stiffness(e["length"], P, P, rp2)
    for n in range(len(P)):
        assert relative_error(K_g[n], textbook_geometric(e["length"][n], P[n], rp2[n])) < 1e-12


def test_geometric_stiffness_linear_force_matches_exact_polynomial_integration():
    # Reference: exact integration (numpy Polynomial) of P(x) H_i'(x) H_j'(x) with textbook
    # Hermite polynomials, independently coded here; tolerance 1e-12 relative.
    L, P1, P2 = 1.7, 2.0e4, -0.5e4
    x = Polynomial([0.0, 1.0 / L])  # ξ(x)
    hermite = [
        1 - 3 * x**2 + 2 * x**3,
        L * (x - 2 * x**2 + x**3),
        3 * x**2 - 2 * x**3,
        L * (x**3 - x**2),
    ]
    force = P1 + (P2 - P1) * x
    bending = np.array(
        [[(force * hi.deriv() * hj.deriv()).integ()(L) for hj in hermite] for hi in hermite]
    )
    axial = (P1 + P2) / 2 / L * BAR  # ∫ P dx / L²
    K_g = beam.local_geometric_stiffness(np.array([L]), P1, P2, 0.0)[0]
    expected = np.zeros((12, 12))
    place(expected, U, axial)
    place(expected, V, bending)
    place(expected, W, W_PLANE_SIGNS @ bending @ W_PLANE_SIGNS)
    assert relative_error(K_g, expected) < 1e-12


def test_axial_end_forces_exact_for_distributed_axial_load():
    # Reference: fixed-free bar under uniform axial load p: N(x) = p (L_total − x),
    # exact at the nodes (1D superconvergence); tolerance 1e-10 relative.
    n, total_length, EA, p = 4, 3.0, 2e7, 1.5e3
    lengths = np.full(n, total_length / n)
    K = beam.local_stiffness(lengths, EA, 1.0, 1.0, 1.0)
    xi, weights = beam.gauss_points(4)
    N_t, _ = beam.shape_functions(lengths, xi)
    loads = np.einsum("p,n,pnj->nj", weights, lengths, p * N_t[:, :, 0])  # ∫ N_uᵀ p dx
    stiffness, rhs = np.zeros((n + 1, n + 1)), np.zeros(n + 1)
    for k in range(n):
        dofs = [k, k + 1]
        stiffness[np.ix_(dofs, dofs)] += K[k][np.ix_(U, U)]
        rhs[dofs] += loads[k, U]
    u = np.zeros(n + 1)
    u[1:] = np.linalg.solve(stiffness[1:, 1:], rhs[1:])
    q = np.zeros((n, 12))
    q[:, 0], q[:, 6] = u[:-1], u[1:]
    force_1, force_2 = beam.axial_end_forces(q, loads, K)
    x_nodes = np.linspace(0.0, total_length, n + 1)
    expected = p * (total_length - x_nodes)
    np.testing.assert_allclose(force_1, expected[:-1], rtol=1e-10)
    np.testing.assert_allclose(force_2, expected[1:], rtol=1e-10, atol=1e-10 * p * total_length)


# ---------------------------------------------------------------------- 3. symmetry
def global_matrices(e):
    R = beam.element_frames(e["node1"], e["node2"], e["up"])
    K = beam.to_global(beam.local_stiffness(e["length"], e["EA"], e["EIy"], e["EIz"], e["GJ"]), R)
    M = beam.to_global(beam.local_mass(e["length"], e["m"], e["cg_y"], e["cg_z"], e["Ix"]), R)
    K_g = beam.to_global(
        beam.local_geometric_stiffness(e["length"], 1e4, -2e4, (e["EIy"] + e["EIz"]) / e["EA"]), R
    )
    G1, K1, f1 = beam.rotating_matrices(
        e["node1"], e["node2"], R, e["length"], e["m"], e["cg_y"], e["cg_z"], e["axis"]
    )
    return dict(K=K, M=M, K_g=K_g, G1=G1, K1=K1, f1=f1)


def test_symmetry_and_skew_symmetry(elements):
    # Reference: K, M, K_g, K1 symmetric, G1 skew by construction; tol 1e-12 relative.
    matrices = global_matrices(elements)
    for name in ("K", "M", "K_g", "K1"):
        A = matrices[name]
        assert relative_error(A, np.swapaxes(A, 1, 2)) < 1e-12, name
    G1 = matrices["G1"]
    assert relative_error(G1, -np.swapaxes(G1, 1, 2)) < 1e-12
    eigenvalues_K1 = np.linalg.eigvalsh(matrices["K1"])
    assert eigenvalues_K1.min() > -1e-12 * eigenvalues_K1.max(), "K1 positive semidefinite"
    eigenvalues_M = np.linalg.eigvalsh(matrices["M"])
    assert eigenvalues_M.min() > 0, "M positive definite"


# --------------------------------------------------------------------------- 4. mass
def test_rigid_translation_gives_total_mass(elements):
    # Reference: rigid translation d (global, unit): qᵀ M q = m L, with the mass-centre
    # offset present; tolerance 1e-12 relative.
    e = elements
    M = global_matrices(e)["M"]
    for direction in np.eye(3):
        q = np.tile(np.concatenate([direction, np.zeros(3)]), 2)
        np.testing.assert_allclose(q @ M @ q, e["m"] * e["length"], rtol=1e-12)


def test_rigid_rotation_parallel_axis(elements):
    # Reference: parallel-axis theorem: unit rigid rotation about the local x (elastic) axis
    # gives qᵀ M q = (I_cg + m |e|²) L; tolerance 1e-12 relative.
    e = elements
    M = beam.local_mass(e["length"], e["m"], e["cg_y"], e["cg_z"], e["Ix"])
    q = np.zeros(12)
    q[TX] = 1.0
    expected = (e["Ix"] + e["m"] * (e["cg_y"] ** 2 + e["cg_z"] ** 2)) * e["length"]
    np.testing.assert_allclose(q @ M @ q, expected, rtol=1e-12)


def test_rigid_rotation_kinetic_energy_with_offset(elements):
    # Reference: for a rigid rotation φ about node 1, the mass centre moves by φ × r_c,
    # r_c = (x, cg_y, cg_z): qᵀ M q = ∫ m |φ × r_c|² dx + I_x φx² L, integrated by
    # scipy quad (independent of the element's quadrature); tolerance 1e-10 relative.
    e = elements
    M = beam.local_mass(e["length"], e["m"], e["cg_y"], e["cg_z"], e["Ix"])
    phi = np.array([0.3, -1.1, 0.7])
    for n, L in enumerate(e["length"]):
        q = np.concatenate([np.zeros(3), phi, np.cross(phi, [L, 0.0, 0.0]), phi])
        offset = np.array([0.0, e["cg_y"][n], e["cg_z"][n]])
        speed_sq = lambda x: np.sum(np.cross(phi, offset + [x, 0.0, 0.0]) ** 2)  # noqa: B023 (integrated at once)
        expected = (
            e["m"][n] * quad(speed_sq, 0.0, L, epsabs=0, epsrel=1e-13)[0]
            + e["Ix"][n] * phi[0] ** 2 * L
        )
        np.testing.assert_allclose(q @ M[n] @ q, expected, rtol=1e-10)


# ---------------------------------------------------------------------- 5. invariance
def test_invariance_under_rigid_rotation_of_the_model():
    # Reference: rotating nodes, up and spin axis by Q maps every global matrix A to
    # T_Q A T_Qᵀ: eigenvalues of K, M, K1 and singular values of G1 are unchanged;
    # tolerance 1e-10 relative to the largest.
    e = make_elements()
    Q = random_rotation(np.random.default_rng(7))
    rotated = dict(
        e, node1=e["node1"] @ Q.T, node2=e["node2"] @ Q.T, up=e["up"] @ Q.T, axis=Q @ e["axis"]
    )
    original, turned = global_matrices(e), global_matrices(rotated)
    for name in ("K", "M", "K1"):
        a, b = np.linalg.eigvalsh(original[name]), np.linalg.eigvalsh(turned[name])
        assert relative_error(b, a) < 1e-10, name
    a, b = (np.linalg.svd(m["G1"], compute_uv=False) for m in (original, turned))
    assert relative_error(b, a) < 1e-10, "G1"
    np.testing.assert_allclose(
        np.linalg.norm(turned["f1"], axis=1), np.linalg.norm(original["f1"], axis=1), rtol=1e-10
    )


# ----------------------------------------------------------------------- 6. rotating
def test_rotating_terms_for_radial_element():
    # Reference: element along global x from r=a to r=b, spin about z, no offset:
    # Σ f1_x = m ∫ x dx = m (b² − a²)/2 (exact), f1_y = f1_z = 0; K1 on a rigid y-translation
    # gives m L (qᵀK1q and Σ (K1 q)_y); rigid z-translation (along the axis) gives 0; tol 1e-12.
    a, b, m = 0.4, 2.9, 12.0
    node1, node2 = np.array([[a, 0.0, 0.0]]), np.array([[b, 0.0, 0.0]])
    R = beam.element_frames(node1, node2, None)
    G1, K1, f1 = beam.rotating_matrices(
        node1, node2, R, np.array([b - a]), m, 0.0, 0.0, np.array([0.0, 0.0, 1.0])
    )
    np.testing.assert_allclose(f1[0, [0, 6]].sum(), m * (b**2 - a**2) / 2, rtol=1e-12)
    np.testing.assert_allclose(f1[0, [1, 2, 7, 8]], 0.0, atol=1e-12 * m * b**2)
    q_y = np.tile([0.0, 1.0, 0.0, 0.0, 0.0, 0.0], 2)
    np.testing.assert_allclose(q_y @ K1[0] @ q_y, m * (b - a), rtol=1e-12)
    np.testing.assert_allclose((K1[0] @ q_y)[[1, 7]].sum(), m * (b - a), rtol=1e-12)
    q_z = np.tile([0.0, 0.0, 1.0, 0.0, 0.0, 0.0], 2)
    np.testing.assert_allclose(K1[0] @ q_z, 0.0, atol=1e-12 * m * b)
    # Coriolis: rigid x-velocity gives force 2 m L (ẑ × x̂) = 2 m L ŷ summed (sign check).
    q_x = np.tile([1.0, 0.0, 0.0, 0.0, 0.0, 0.0], 2)
    np.testing.assert_allclose((G1[0] @ q_x)[[1, 7]].sum(), 2 * m * (b - a), rtol=1e-12)


# -------------------------------------------------------------------- 7. cantilever
BETA_L = np.array([1.87510407, 4.69409113, 7.85475744])  # cantilever roots of cos βL cosh βL = −1


def cantilever_bending_frequencies(n, total_length=2.0, EI=3.0e5, m=8.0):
    """ω (rad/s) of a cantilever along x, clamped at node 0, bending in the x-y plane
    (DOFs uy, rz), from a small assembly of n equal 12-DOF elements."""
    lengths = np.full(n, total_length / n)
    node1 = np.stack([np.arange(n) * lengths, np.zeros(n), np.zeros(n)], -1)
    node2 = node1 + np.stack([lengths, np.zeros(n), np.zeros(n)], -1)
    R = beam.element_frames(node1, node2, None)
    K_e = beam.to_global(beam.local_stiffness(lengths, 1e9, EI, EI, 1e5), R)
    M_e = beam.to_global(beam.local_mass(lengths, m, 0.0, 0.0, 0.1), R)
    size = 6 * (n + 1)
    K, M = np.zeros((size, size)), np.zeros((size, size))
    for k in range(n):
        dofs = np.arange(6 * k, 6 * k + 12)
        K[np.ix_(dofs, dofs)] += K_e[k]
        M[np.ix_(dofs, dofs)] += M_e[k]
    kept = np.array([6 * node + dof for node in range(1, n + 1) for dof in (1, 5)])
    eigenvalues = eigh(K[np.ix_(kept, kept)], M[np.ix_(kept, kept)], eigvals_only=True)
    analytic = BETA_L**2 * np.sqrt(EI / (m * total_length**4))
    return np.sqrt(eigenvalues[:3]), analytic


def test_cantilever_first_frequency_converged():
    # Reference: Euler-Bernoulli cantilever ω1 = 1.87510407² sqrt(EI/(m L⁴)); 20 elements,
    # tolerance 1e-5 relative.
    numeric, analytic = cantilever_bending_frequencies(20)
    assert abs(numeric[0] / analytic[0] - 1) < 1e-5


def test_cantilever_third_mode_converges_at_fourth_order():
    # Reference: Hermite cubic elements with consistent mass: frequency error O(h⁴);
    # least-squares slope of log(error) vs log(h) for n = 4, 8, 16 must lie in [3.5, 4.5].
    meshes = np.array([4, 8, 16])
    errors = []
    for n in meshes:
        numeric, analytic = cantilever_bending_frequencies(n)
        errors.append(abs(numeric[2] / analytic[2] - 1))
    slope = np.polyfit(np.log(1.0 / meshes), np.log(errors), 1)[0]
    assert 3.5 < slope < 4.5, (slope, errors)
