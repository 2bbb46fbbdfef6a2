"""Properties of the dynamics (thesis P1-P3) and reference values computed by hand for a simpler set of inertias."""
import math

import numpy as np
import pytest

from mmlab import dynamics, kinematics
from mmlab.params import preset
from mmlab.sim.integrate import rk4_step

THESIS = preset("thesis")
# these reference values assume I_c = 1, I1 = I2 = I3 = 0.01 kg m^2, h = 0
DIGEST = THESIS.replace(I_base=1.0, I1=0.01, I2=0.01, I3=0.01, platform_height=0.0)
RNG = np.random.default_rng(5)
Q = RNG.uniform(-math.pi, math.pi, size=(200, 6))
QDOT = RNG.uniform(-2, 2, size=(200, 6))
NU = RNG.uniform(-1.5, 1.5, size=(200, 5))
Q_STAR = [1, 2, math.pi / 2, math.pi / 4, math.pi / 6, -math.pi / 3]


def test_digest_reference_values():
    np.testing.assert_allclose(dynamics.mass_matrix(np.zeros(6), DIGEST), [
        [57, 0, 0, 0, 0, 0], [0, 57, 12.8, 1.4, 0, 0], [0, 12.8, 4.31, 0.75, 0, 0],
        [0, 1.4, 0.75, 0.47, 0, 0], [0, 0, 0, 0, 0.46, 0.17], [0, 0, 0, 0, 0.17, 0.09]], atol=1e-12)
    np.testing.assert_allclose(dynamics.gravity(np.zeros(6), DIGEST), [0, 0, 0, 0, 13.734, 3.924], atol=1e-12)
    np.testing.assert_allclose(dynamics.gravity(Q_STAR, DIGEST), [0, 0, 0, 0, 11.893993, 3.398284], atol=1e-6)
    np.testing.assert_allclose(dynamics.mass_matrix(Q_STAR, DIGEST), [
        [57, 0, -12.257321, -0.857321, 0.212132, -0.141421],
        [0, 57, -0.857321, -0.857321, -0.212132, 0.141421],
        [-12.257321, -0.857321, 3.982929, 0.531464, -0.042426, 0.028284],
        [-0.857321, -0.857321, 0.531464, 0.36, 0, 0],
        [0.212132, -0.212132, -0.042426, 0, 0.38, 0.13],
        [-0.141421, 0.141421, 0.028284, 0, 0.13, 0.09]], atol=1e-6)
    qdot = [0, 0, 0.3, -0.2, 0.5, 0.4]
    np.testing.assert_allclose(dynamics.coriolis_matrix(Q_STAR, qdot, DIGEST) @ qdot,
                               [0.369974, -1.376175, -0.058217, 0.015778, 0.043136, -0.020559], atol=1e-6)


def test_digest_reduced_mass_matrix_in_wheel_rates():
    # the values were written for nu = (rate_R, rate_L, dq1, dq2, dq3); the lab uses (v, omega, ...)
    r, w = DIGEST.wheel_radius, DIGEST.track_width
    to_body = np.eye(5)
    to_body[:2, :2] = [[r / 2, r / 2], [r / w, -r / w]]
    mbar, _, _ = dynamics.reduced(np.zeros(6), np.zeros(5), DIGEST)
    np.testing.assert_allclose(to_body.T @ mbar @ to_body, [
        [0.2237, -0.1211, 0.15, 0, 0], [-0.1211, 0.2237, -0.15, 0, 0], [0.15, -0.15, 0.47, 0, 0],
        [0, 0, 0, 0.46, 0.17], [0, 0, 0, 0.17, 0.09]], atol=1e-4)


def test_mass_matrix_symmetric_positive_definite():
    mass = dynamics.mass_matrix(Q, THESIS)
    np.testing.assert_allclose(mass, np.swapaxes(mass, -1, -2), atol=1e-13)
    assert np.all(np.linalg.eigvalsh(mass) > 1e-4)
    mbar, _, _ = dynamics.reduced(Q, NU, THESIS)
    assert np.all(np.linalg.eigvalsh(mbar) > 1e-4)


def test_translation_and_heading_invariance():
    # M, C and G do not depend on x or y; gravity has no x, y, theta or q1 entries (sources.html#gravity-vector)
    moved = Q + [3.0, -2.0, 0, 0, 0, 0]
    np.testing.assert_allclose(dynamics.mass_matrix(moved, THESIS), dynamics.mass_matrix(Q, THESIS), atol=1e-12)
    np.testing.assert_array_equal(dynamics.gravity(Q, THESIS)[:, :4], 0.0)


def test_gravity_is_the_gradient_of_the_potential_energy():
    h = 1e-6
    for j in range(6):
        step = np.zeros(6)
        step[j] = h
        fd = (dynamics.potential_energy(Q + step, THESIS) - dynamics.potential_energy(Q - step, THESIS)) / (2 * h)
        np.testing.assert_allclose(dynamics.gravity(Q, THESIS)[:, j], fd, atol=1e-7)


def test_mdot_minus_2c_is_skew():
    h = 1e-6
    mdot = (dynamics.mass_matrix(Q + h * QDOT, THESIS) - dynamics.mass_matrix(Q - h * QDOT, THESIS)) / (2 * h)
    n = mdot - 2 * dynamics.coriolis_matrix(Q, QDOT, THESIS)
    np.testing.assert_allclose(n + np.swapaxes(n, -1, -2), 0.0, atol=1e-7)
    # and C qdot is the velocity part of the bias
    c_qdot = (dynamics.coriolis_matrix(Q, QDOT, THESIS) @ QDOT[..., None])[..., 0]
    np.testing.assert_allclose(c_qdot + dynamics.gravity(Q, THESIS), dynamics.bias(Q, QDOT, THESIS), atol=1e-12)


def test_reduced_mbar_dot_minus_2_cbar_is_skew():
    h = 1e-6
    qdot = (dynamics.nullspace(Q) @ NU[..., None])[..., 0]
    mbar = lambda q: dynamics.reduced(q, NU, THESIS)[0]  # noqa: E731
    mbar_dot = (mbar(Q + h * qdot) - mbar(Q - h * qdot)) / (2 * h)
    n = mbar_dot - 2 * dynamics.reduced_coriolis(Q, NU, THESIS)
    np.testing.assert_allclose(n + np.swapaxes(n, -1, -2), 0.0, atol=1e-7)
    # Cbar nu + Gbar is hbar
    _, hbar, _ = dynamics.reduced(Q, NU, THESIS)
    s = dynamics.nullspace(Q)
    gbar = (np.swapaxes(s, -1, -2) @ dynamics.gravity(Q, THESIS)[..., None])[..., 0]
    np.testing.assert_allclose((dynamics.reduced_coriolis(Q, NU, THESIS) @ NU[..., None])[..., 0] + gbar, hbar, atol=1e-11)


def test_constraint_nullspace_and_input_matrices():
    a, s, e = dynamics.constraint_matrix(Q), dynamics.nullspace(Q), dynamics.input_matrix(Q, THESIS)
    np.testing.assert_allclose(a @ s, 0.0, atol=1e-15)
    assert np.all(np.linalg.matrix_rank(s) == 5)
    ebar = dynamics.reduced_input_matrix(THESIS)
    np.testing.assert_allclose(np.swapaxes(s, -1, -2) @ e, np.broadcast_to(ebar, (200, 5, 5)), atol=1e-15)
    r, w = THESIS.wheel_radius, THESIS.track_width
    np.testing.assert_allclose(ebar[:2, :2], [[1 / r, 1 / r], [w / (2 * r), -w / (2 * r)]])
    # Sdot matches the derivative of S along the motion
    h = 1e-6
    qdot = (s @ NU[..., None])[..., 0]
    fd = (dynamics.nullspace(Q + h * qdot) - dynamics.nullspace(Q - h * qdot)) / (2 * h)
    np.testing.assert_allclose(dynamics.nullspace_rate(Q, NU), fd, atol=1e-9)


def test_base_only_preset_is_the_thesis_ugv_model():
    # sources.html#base-dynamics: Mbar = diag(m, I + m d^2), hbar = [-m d omega^2, m d v omega]
    ugv = preset("thesis-ugv")
    m, i, d = ugv.m_base, ugv.I_base, ugv.arm_offset
    q, nu = Q[0], np.array([0.4, 0.7, 0.0, 0.0, 0.0])
    mbar, hbar, _ = dynamics.reduced(q, nu, ugv)
    np.testing.assert_allclose(mbar[:2, :2], np.diag([m, i + m * d * d]), atol=1e-12)
    np.testing.assert_allclose(mbar[2:], 0.0, atol=0)
    np.testing.assert_allclose(hbar[:2], [-m * d * 0.7 ** 2, m * d * 0.4 * 0.7], atol=1e-12)
    # equal track torques drive it straight; the massless arm stays still
    nu_dot = dynamics.forward(q, np.zeros(5), [2.0, 2.0, 0.0, 0.0, 0.0], ugv)
    np.testing.assert_allclose(nu_dot, [2 * 2.0 / ugv.wheel_radius / m, 0, 0, 0, 0], atol=1e-12)


def test_forward_inverts_the_reduced_model():
    tau = RNG.uniform(-5, 5, size=(200, 5))
    p = THESIS.replace(track_viscous=0.3, joint_viscous=0.05, joint_coulomb=0.1)
    nu_dot = dynamics.forward(Q, NU, tau, p)
    mbar, hbar, ebar = dynamics.reduced(Q, NU, p)
    friction = dynamics.actuator_friction(dynamics.actuator_rates(NU, p), p)
    lhs = (mbar @ nu_dot[..., None])[..., 0] + hbar
    np.testing.assert_allclose(lhs, ((tau - friction) @ ebar.T), atol=1e-10)


def test_friction_dissipates():
    p = THESIS.replace(track_viscous=0.5, track_coulomb=0.2, joint_viscous=0.05, joint_coulomb=0.1)
    power = np.einsum("...i,...i->...", QDOT, dynamics.friction(Q, QDOT, p))
    assert np.all(power >= 0)


def simulate_reduced(params, q0, nu0, torque, dt, duration):
    state = np.concatenate((q0, nu0))
    out = [state]
    for k in range(int(round(duration / dt))):
        state = rk4_step(lambda t, x: dynamics.state_rate(x, torque(t), params), k * dt, state, dt)
        out.append(state)
    return np.array(out)


def total_energy(params, states):
    q, nu = states[:, :6], states[:, 6:]
    mbar, _, _ = dynamics.reduced(q, nu, params)
    return 0.5 * np.einsum("ti,tij,tj->t", nu, mbar, nu) + dynamics.potential_energy(q, params)


def test_energy_is_conserved_in_free_frictionless_motion():
    # the constraint does no work (sources.html#constrained-model), so T + P is constant; RK4 at 1 ms over 10 s
    states = simulate_reduced(THESIS, np.array([0.0, 0.0, 0.3, 0.2, 0.4, -0.6]),
                              np.array([0.3, 0.5, 0.8, -1.0, 1.5]), lambda t: np.zeros(5), 1e-3, 10.0)
    energy = total_energy(THESIS, states)
    drift = np.max(np.abs(energy - energy[0])) / abs(energy[0])
    assert drift < 1e-6, drift
    # the motion was not trivial: kinetic and potential energy traded places
    potential = dynamics.potential_energy(states[:, :6], THESIS)
    assert np.ptp(potential) > 0.5


def test_constrained_and_reduced_models_give_the_same_trajectory():
    p = THESIS.replace(track_viscous=0.2, joint_viscous=0.02)
    torque = lambda t: np.array([2 * math.sin(3 * t), 1.5 * math.cos(2 * t), 0.5, 6 * math.sin(t), -1.0])  # noqa: E731
    q0, nu0 = np.array([0.5, -0.2, 0.4, 0.1, 0.3, -0.5]), np.array([0.2, -0.3, 0.4, 0.0, 0.6])
    dt, duration = 1e-3, 3.0
    reduced_states = simulate_reduced(p, q0, nu0, torque, dt, duration)
    state = np.concatenate((q0, dynamics.nullspace(q0) @ nu0))
    constrained = [state]
    lambdas = []

    def rate(t, x):
        qddot, lam = dynamics.constrained_accelerations(x[:6], x[6:], torque(t), p)
        return np.concatenate((x[6:], qddot))

    for k in range(int(round(duration / dt))):
        lambdas.append(dynamics.constrained_accelerations(state[:6], state[6:], torque(k * dt), p)[1])
        state = rk4_step(rate, k * dt, state, dt)
        constrained.append(state)
    constrained = np.array(constrained)
    np.testing.assert_allclose(constrained[:, :6], reduced_states[:, :6], atol=1e-8)
    # the multiplier is a real, varying sideways force, and the constraint held on the constrained model
    assert np.ptp(lambdas) > 1.0
    drift = np.abs(np.einsum("ti,ti->t", dynamics.constraint_matrix(constrained[:, :6])[:, 0], constrained[:, 6:]))
    assert np.max(drift) < 1e-9


def test_kinetic_energy_matches_the_reduced_form():
    qdot = (dynamics.nullspace(Q) @ NU[..., None])[..., 0]
    mbar, _, _ = dynamics.reduced(Q, NU, THESIS)
    np.testing.assert_allclose(dynamics.kinetic_energy(Q, qdot, THESIS), 0.5 * np.einsum("...i,...ij,...j", NU, mbar, NU),
                               rtol=1e-12)


@pytest.mark.parametrize("call, message", [
    (lambda: dynamics.mass_matrix(np.zeros(5), THESIS), r"q: expected shape \(\.\.\., 6\)"),
    (lambda: dynamics.reduced(np.zeros(6), np.zeros(6), THESIS), r"nu: expected shape \(\.\.\., 5\)"),
    (lambda: dynamics.forward(np.zeros(6), np.zeros(5), [0, 0, float("nan"), 0, 0], THESIS), r"tau: every entry must be finite"),
    (lambda: dynamics.bias(np.zeros(6), np.zeros((2, 3)), THESIS), r"qdot: expected shape \(\.\.\., 6\)"),
    (lambda: dynamics.mass_matrix(np.zeros(6), {"m_base": 50}), r"params: expected an mmlab.params.Params"),
    (lambda: preset("tesis"), r"unknown preset 'tesis'; known presets: thesis, thesis-ugv"),
    (lambda: THESIS.replace(track_width=0.0), r"track_width: 0.0 is not physically possible; it must be > 0 m"),
    (lambda: THESIS.replace(m2=-1.0), r"m2: -1.0 is not physically possible; it must be >= 0 kg"),
    (lambda: THESIS.replace(mass=3.0), r"unknown parameter\(s\) mass"),
])
def test_bad_input_is_refused_clearly(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_presets_carry_provenance():
    for name in ("thesis", "thesis-ugv"):
        tags = preset(name).provenance
        for field in ("wheel_radius", "track_width", "arm_offset", "l1", "l2", "l3", "m_base"):
            assert tags[field]["source"] == "thesis" and "Table 8.1" in tags[field]["ref"], field
        for field in ("I_base", "platform_height", "g", "track_viscous"):
            assert tags[field]["source"] == "assumed" and tags[field]["why"], field
    assert preset("thesis").m2 == 3.0 and preset("thesis-ugv").m2 == 0.0
    assert preset("thesis-ugv").m_base == preset("thesis").m_base
