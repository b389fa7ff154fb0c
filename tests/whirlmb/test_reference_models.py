"""The equations-level reference models (whirlmb/reference_models.py): Hammond's
ground-resonance equations and their Floquet stability, and the gyroscopic rigid rotor on a
pivot.

References
----------
* Equations: docs/contract/reference-values.md "Helicopter ground resonance" (hub equations as
  printed in thesis §3.4.1.1, blade equation from the same Lagrangian); parameters thesis Table 3.1.
* Damper values (c_b = 4067.5 N m s/rad, c_x = 51078.7 N s/m, c_y = 25539.3 N s/m) and
  the behaviour: all dampers working → stable; one lag damper inoperative → a band of
  instability below and around Ω₀ = 31.42 rad/s (Hammond 1974, as summarised in
  docs/contract/reference-values.md). Without damping: unstable where the regressing lag mode
  (1 − √(e S_b/I_b)) Ω meets the hub frequencies (Coleman & Feingold), two bands.
* Ω = 0 with free lag hinges: each hub direction carries the effective mass
  ``M + N m_b − S_b² Σ sin²φ_i / I_b`` (blades react inertially), Σ sin²φ_i = N/2.
* Isotropic hub: in hub coordinates rotating with the rotor the equations are
  time-invariant (Coleman & Feingold), so Φ(T) = S expm(A_rot T) S⁻¹ exactly.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as la

from whirlmb.reference_models import hammond_equations, rigid_rotor_whirl
from whirlmb.stability.floquet import floquet, monodromy

OMEGA_0 = 31.42  # rad/s, thesis Table 3.1
LAG_DAMPER = 4067.5  # N m s/rad
HUB_DAMPERS = dict(c_x=51078.7, c_y=25539.3)  # N s/m
SWEEP = np.arange(5.0, 40.01, 2.5)  # rad/s, coarse
DEFAULTS = dict(
    m_b=94.9,
    S_b=281.1,
    I_b=1084.7,
    e=0.3048,
    M_x=8026.6,
    M_y=3283.6,
    k_x=1240481.08,
    k_y=1240481.08,
)


def printed_residual(
    t, q, dq, ddq, speed, blades, m_b, S_b, I_b, e, M_x, M_y, k_x, k_y, c_x, c_y, k_b, c_b
):
    """LHS − RHS of the printed equations (docs/contract/reference-values.md), evaluated
    directly."""
    x, y, zeta = q[0], q[1], q[2:]
    dx, dy, dzeta = dq[0], dq[1], dq[2:]
    ddx, ddy, ddzeta = ddq[0], ddq[1], ddq[2:]
    psi = speed * t + 2 * np.pi * np.arange(blades) / blades
    s, c = np.sin(psi), np.cos(psi)
    hub_x = (
        (M_x + blades * m_b) * ddx
        + c_x * dx
        + k_x * x
        - S_b * np.sum((ddzeta - speed**2 * zeta) * s + 2 * speed * dzeta * c)
    )
    hub_y = (
        (M_y + blades * m_b) * ddy
        + c_y * dy
        + k_y * y
        + S_b * np.sum((ddzeta - speed**2 * zeta) * c - 2 * speed * dzeta * s)
    )
    blade = (
        I_b * ddzeta + c_b * dzeta + (k_b + e * S_b * speed**2) * zeta + S_b * (-ddx * s + ddy * c)
    )
    return np.concatenate([[hub_x, hub_y], blade])


def max_growth(speed, **parameters) -> float:
    return floquet(hammond_equations(speed, **parameters)).max_growth


# ---------------------------------------------------------------- the equations


@pytest.mark.parametrize("blades", [3, 4, 5])
def test_harmonic_coefficients_match_printed_equations(blades):
    """M(t)q'' + C(t)q' + K(t)q equals the printed residual at random t to 1e-12 (relative)."""
    rng = np.random.default_rng(blades)
    parameters = dict(
        DEFAULTS,
        c_x=1.1e4,
        c_y=2.3e4,
        k_b=rng.uniform(1e3, 1e5, blades),
        c_b=rng.uniform(1e2, 1e4, blades),
    )
    speed = 27.3
    system = hammond_equations(speed, blades=blades, **parameters)
    assert system.labels == ("hub.x", "hub.y") + tuple(
        f"blade{i}.lag" for i in range(1, blades + 1)
    )
    assert system.blades == blades and system.permutation is None
    for t in rng.uniform(0, 3.0, 8):
        q, dq, ddq = rng.normal(size=(3, blades + 2))
        M, C, K = system.matrices(t)
        got = M @ ddq + C @ dq + K @ q
        want = printed_residual(t, q, dq, ddq, speed, blades, **parameters)
        scale = np.abs(M) @ np.abs(ddq) + np.abs(C) @ np.abs(dq) + np.abs(K) @ np.abs(q)
        assert np.max(np.abs(got - want) / scale) < 1e-12
        np.testing.assert_array_equal(M, M.T)  # symmetric at every t


def test_mass_matrix_harmonics_symmetric_and_only_first_harmonic():
    system = hammond_equations(20.0, c_b=LAG_DAMPER, **HUB_DAMPERS)
    for coefficients in (system.mass, system.damping, system.stiffness):
        assert np.all(coefficients[3:] == 0)  # no 2Ω terms in this model
    np.testing.assert_array_equal(system.mass, system.mass.transpose(0, 2, 1))


def test_per_blade_values_checked():
    with pytest.raises(ValueError):
        hammond_equations(10.0, c_b=[1.0, 2.0])


# ---------------------------------------------------------------- Ω = 0


def test_rest_falls_back_to_lti_with_effective_hub_masses():
    """Ω = 0: LTI fallback; hub frequencies √(k/(M + N m_b − S_b² N/(2 I_b))) to 1e-9."""
    system = hammond_equations(0.0)
    with pytest.raises(ValueError):
        monodromy(system)
    result = floquet(system)
    assert result.method == "lti-fallback" and result.multipliers is None
    p = DEFAULTS
    reduction = p["S_b"] ** 2 * 4 / (2 * p["I_b"])
    expected = [
        np.sqrt(p["k_x"] / (p["M_x"] + 4 * p["m_b"] - reduction)),
        np.sqrt(p["k_y"] / (p["M_y"] + 4 * p["m_b"] - reduction)),
    ]
    oscillating = np.sort(result.exponents.imag[result.exponents.imag > 1.0])
    np.testing.assert_allclose(oscillating, expected, rtol=1e-9)
    assert result.liouville_error < 1e-8


# ---------------------------------------------------------------- isotropic hub: exact LTI


def test_isotropic_hub_monodromy_matches_rotating_frame_lti():
    """Isotropic hub: the rotating-hub-frame system is constant; Φ(T) from it to 1e-9."""
    speed, blades = 20.0, 4
    parameters = dict(DEFAULTS, M_y=DEFAULTS["M_x"], c_x=2e4, c_y=2e4, c_b=LAG_DAMPER, k_b=3e4)
    system = hammond_equations(speed, blades=blades, **parameters)
    n = blades + 2

    def transform(t):
        """q = T(t) Q with hub (x, y) = R(Ωt)(X, Y); returns T, Ṫ, T̈."""
        c, s = np.cos(speed * t), np.sin(speed * t)
        rotation = [
            np.array([[c, -s], [s, c]]),
            speed * np.array([[-s, -c], [c, -s]]),
            -(speed**2) * np.array([[c, -s], [s, c]]),
        ]
        out = []
        for k, r in enumerate(rotation):
            block = np.zeros((n, n))
            block[:2, :2] = r
            block[2:, 2:] = np.eye(blades) if k == 0 else 0.0
            out.append(block)
        return out

    def rotating_state_matrix(t):
        M, C, K = system.matrices(t)
        T, dT, ddT = transform(t)
        Mr, Cr, Kr = T.T @ M @ T, T.T @ (2 * M @ dT + C @ T), T.T @ (M @ ddT + C @ dT + K @ T)
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:] = -np.linalg.solve(Mr, np.hstack([Kr, Cr]))
        return A

    reference = rotating_state_matrix(0.0)
    for t in (0.013, 0.071, 0.2):  # time-invariant indeed
        np.testing.assert_allclose(
            rotating_state_matrix(t), reference, atol=1e-9 * np.abs(reference).max()
        )
    T0, dT0, _ = transform(0.0)  # x = S X, S same at 0 and T
    S = np.block([[T0, np.zeros((n, n))], [dT0, T0]])
    exact = S @ la.expm(reference * system.period) @ la.inv(S)
    result = monodromy(system)
    assert la.norm(result.matrix - exact, 2) / la.norm(exact, 2) < 1e-9


# ---------------------------------------------------------------- stability


def test_undamped_unstable_band_and_neutral_at_low_speed():
    """No damping: max Re γ < 1e-6 at 5 rad/s (neutral), > 0 in part of 5..40 rad/s."""
    growth = np.array([max_growth(speed) for speed in SWEEP])
    assert growth[0] < 1e-6
    assert np.max(growth) > 0.5  # ≈ 1.85 1/s near 26 rad/s
    unstable = SWEEP[growth > 1e-6]
    assert 12.0 < unstable.min() and unstable.max() < 35.0


def test_all_dampers_working_stable():
    """c_b = 4067.5 on every blade, hub dampers: stable over 5..40 rad/s (margin 0.1 1/s)."""
    growth = np.array([max_growth(speed, c_b=LAG_DAMPER, **HUB_DAMPERS) for speed in SWEEP])
    assert np.all(growth < -0.1)


def test_one_lag_damper_inoperative_unstable_band_near_operating_speed():
    """Blade 4 undamped: one contiguous unstable band, below and reaching Ω₀ = 31.42."""
    dampers = [LAG_DAMPER] * 3 + [0.0]
    growth = np.array([max_growth(speed, c_b=dampers, **HUB_DAMPERS) for speed in SWEEP])
    unstable = np.flatnonzero(growth > 0)
    assert unstable.size >= 2
    assert np.all(np.diff(unstable) == 1)  # contiguous on the sweep
    band = SWEEP[unstable]
    assert band.min() < OMEGA_0 and band.max() >= 0.9 * OMEGA_0
    assert growth[0] < 0 and growth[-1] < 0  # stable at 5 and 40 rad/s
    result = floquet(hammond_equations(OMEGA_0 * 0.85, c_b=dampers, **HUB_DAMPERS))
    assert result.max_growth > 0.1 and result.liouville_error < 1e-8


# ---------------------------------------------------------------- rigid rotor on a pivot


@pytest.mark.parametrize("speed", [0.0, 150.0, 600.0])
def test_rigid_rotor_whirl_solves_the_gyroscopic_quadratic(speed):
    """rigid_rotor_whirl = the positive roots of I_d ω² ∓ I_p Ω ω − k = 0 (numpy.roots, 1e-12),
    backward below forward, both sqrt(k / I_d) at rest (docs/contract/reference-values.md "Gyroscopic rigid
    rotor on a pivot"; the thesis's wing–propeller mount, Tables 4.4–4.5)."""
    diametral, polar, stiffness = 36.65, 1.55, 70.0e3
    backward, forward = rigid_rotor_whirl(speed, diametral, polar, stiffness)
    roots = np.concatenate(
        [np.roots([diametral, sign * polar * speed, -stiffness]) for sign in (1.0, -1.0)]
    )
    np.testing.assert_allclose(sorted([backward, forward]), np.sort(roots[roots > 0]), rtol=1e-12)
    assert backward <= forward
    if speed == 0.0:
        np.testing.assert_allclose(backward, np.sqrt(stiffness / diametral), rtol=1e-15)
