"""The master arm's model (mmlab.model.master_arm) and plant (mmlab.sim.master_arm) against independent computations
(lab issue 14): the mass matrix from the links' kinetic energy, C from the Christoffel symbols of M, G from the
potential energy, the regressors, the Cartesian form, and the plant's energy.

The independent side here is NumPy on the links' mass-centre positions only (p_c1 = lc1 u(q1),
p_c2 = L1 u(q1) + lc2 u(q1 + q2), u(a) = (cos a, sin a)), differentiated by central differences.  Random arms (not
only the paper's, whose lc1 = lc2 and m1 = m2 hide mix-ups) and random states; seeded.  Tolerances come from the
measured worst cases over these samples (in each test's docstring).
"""
import doctest
import math

import numpy as np
import pytest

from mmlab.model import master_arm as arm
from mmlab.params import MASTER_FIELD_NAMES, master_preset
from mmlab.sim import master_arm as plant_module
from mmlab.sim.master_arm import MasterPlant

EPS = 1e-5  # central-difference step [rad, or s along a velocity]


def random_arm(rng):
    lengths = rng.uniform(0.05, 0.5, 2)
    return master_preset().replace(m1=rng.uniform(0.3, 3.0), m2=rng.uniform(0.3, 3.0), I1=rng.uniform(0.005, 0.5),
                                   I2=rng.uniform(0.005, 0.5), L1=lengths[0], L2=lengths[1],
                                   lc1=rng.uniform(0.1, 0.9) * lengths[0], lc2=rng.uniform(0.1, 0.9) * lengths[1])


def random_state(rng):
    q = np.array([rng.uniform(-math.pi, math.pi), rng.choice([-1.0, 1.0]) * rng.uniform(0.2, math.pi - 0.2)])
    return q, rng.normal(0.0, 2.0, 2)


def centres(q, p):
    """Mass centres of link 1 and link 2 (2, 2) [m] in the base frame (the independent side's only model)."""
    u1 = np.array([math.cos(q[0]), math.sin(q[0])])
    u12 = np.array([math.cos(q[0] + q[1]), math.sin(q[0] + q[1])])
    return np.array([p.lc1 * u1, p.L1 * u1 + p.lc2 * u12])


def kinetic_energy(q, qd, p):
    """1/2 sum m |v_c|^2 + 1/2 sum I omega^2, the mass centres' velocities by central differences along q'."""
    q, qd = np.asarray(q, float), np.asarray(qd, float)
    v = (centres(q + EPS * qd, p) - centres(q - EPS * qd, p)) / (2.0 * EPS)
    omega = np.array([qd[0], qd[0] + qd[1]])
    return 0.5 * (p.m1 * v[0] @ v[0] + p.m2 * v[1] @ v[1] + p.I1 * omega[0] ** 2 + p.I2 * omega[1] ** 2)


def kinetic_energy_exact(q, qd, p):
    """The same kinetic energy with the mass centres' velocities differentiated by hand (for the energy test, whose
    drift is far below the central differences' 1e-10 relative error)."""
    du1 = np.array([-math.sin(q[0]), math.cos(q[0])])
    du12 = np.array([-math.sin(q[0] + q[1]), math.cos(q[0] + q[1])])
    w1, w12 = qd[0], qd[0] + qd[1]
    v1 = p.lc1 * w1 * du1
    v2 = p.L1 * w1 * du1 + p.lc2 * w12 * du12
    return 0.5 * (p.m1 * v1 @ v1 + p.m2 * v2 @ v2 + p.I1 * w1 ** 2 + p.I2 * w12 ** 2)


def potential_energy(q, p):
    c = centres(q, p)
    return p.g * (p.m1 * c[0, 1] + p.m2 * c[1, 1])


def mass_from_energy(q, p):
    """M_ij by polarisation of the quadratic form T(q') = 1/2 q'^T M q'."""
    e = np.eye(2)
    out = np.zeros((2, 2))
    for i in range(2):
        out[i, i] = 2.0 * kinetic_energy(q, e[i], p)
    out[0, 1] = out[1, 0] = kinetic_energy(q, e[0] + e[1], p) - 0.5 * (out[0, 0] + out[1, 1])
    return out


def model_mass(q, p):
    return np.array(arm.mass_matrix(q, p))


def test_the_mass_matrix_is_the_links_kinetic_energy():
    """M(q) against the Hessian in q' of the links' kinetic energy (mass-centre velocities by central differences)
    at 200 random states of 40 random arms: measured worst 1.0e-10 relative to |M| (the differences' eps^2); band
    1e-9."""
    rng = np.random.default_rng(14)
    worst = 0.0
    for _ in range(40):
        p = random_arm(rng)
        for _ in range(5):
            q, _ = random_state(rng)
            reference = mass_from_energy(q, p)
            worst = max(worst, np.abs(model_mass(q, p) - reference).max() / np.abs(reference).max())
    assert worst < 1e-9, worst


def test_the_coriolis_matrix_is_the_christoffel_form_and_makes_m_dot_minus_2c_skew():
    """C(q, q') against C_ij = sum_k c_ijk q_k' with c_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2 (M's
    derivatives by central differences): measured worst 2.9e-11 kg m^2/s; band 3e-10.  M' - 2C (M' by central
    differences along q') is skew-symmetric: measured worst |N + N^T| 6.8e-10; band 1e-8."""
    rng = np.random.default_rng(15)
    worst_c, worst_skew = 0.0, 0.0
    for _ in range(40):
        p = random_arm(rng)
        for _ in range(5):
            q, qd = random_state(rng)
            dm = [(model_mass(q + EPS * np.eye(2)[k], p) - model_mass(q - EPS * np.eye(2)[k], p)) / (2 * EPS)
                  for k in range(2)]
            christoffel = np.zeros((2, 2))
            for i in range(2):
                for j in range(2):
                    christoffel[i, j] = sum(0.5 * (dm[k][i, j] + dm[j][i, k] - dm[i][j, k]) * qd[k] for k in range(2))
            c = np.array(arm.coriolis_matrix(q, qd, p))
            worst_c = max(worst_c, np.abs(c - christoffel).max())
            m_dot = (model_mass(q + EPS * qd, p) - model_mass(q - EPS * qd, p)) / (2 * EPS)
            n = m_dot - 2.0 * c
            worst_skew = max(worst_skew, np.abs(n + n.T).max())
    assert worst_c < 3e-10, worst_c
    assert worst_skew < 1e-8, worst_skew


def test_gravity_is_the_gradient_of_the_links_potential_energy():
    """G(q) against dV/dq, V = g (m1 y_c1 + m2 y_c2), by central differences: measured worst 2.7e-10 N m; band 3e-9."""
    rng = np.random.default_rng(16)
    worst = 0.0
    for _ in range(40):
        p = random_arm(rng)
        q, _ = random_state(rng)
        grad = [(potential_energy(q + EPS * np.eye(2)[k], p) - potential_energy(q - EPS * np.eye(2)[k], p))
                / (2 * EPS) for k in range(2)]
        worst = max(worst, np.abs(np.array(arm.gravity_vector(q, p)) - grad).max())
    assert worst < 3e-9, worst


def test_the_joint_regressor_times_the_true_parameters_is_the_inverse_dynamics():
    """Y(q, q', q_r', q_r'') theta_true = M q_r'' + C(q, q') q_r' + G at 500 random states of random arms, with
    q_r' != q' (so C's two arguments are told apart): measured worst 1.3e-15 relative; band 1e-12."""
    rng = np.random.default_rng(17)
    worst = 0.0
    for _ in range(100):
        p = random_arm(rng)
        theta = np.array(arm.true_parameters(p))
        for _ in range(5):
            q, qd = random_state(rng)
            qr_d, qr_dd = rng.normal(0.0, 2.0, 2), rng.normal(0.0, 5.0, 2)
            y = np.array(arm.joint_regressor(q, qd, qr_d, qr_dd, p))
            assert y.shape == (2, 4)
            expected = model_mass(q, p) @ qr_dd + np.array(arm.coriolis_matrix(q, qd, p)) @ qr_d + \
                np.array(arm.gravity_vector(q, p))
            worst = max(worst, np.abs(y @ theta - expected).max() / max(1.0, np.abs(expected).max()))
    assert worst < 1e-12, worst


def test_the_kinematics_and_its_rates_match_finite_differences_and_the_inverse_round_trips():
    """J = dx_m/dq and J' = dJ/dt along q' (central differences): measured worst 1.5e-11 m/rad and 8.2e-10 relative;
    bands 2e-10 and 1e-8.
    inverse_kinematics(forward_kinematics(q)) returns q for the elbow on q2's side (to 1e-12 rad) and refuses a
    point out of reach with the distance in the message (measured worst 1.8e-15 rad)."""
    rng = np.random.default_rng(18)
    worst_j, worst_jd, worst_ik = 0.0, 0.0, 0.0
    for _ in range(100):
        p = random_arm(rng)
        q, qd = random_state(rng)
        fk = lambda z: np.array(arm.forward_kinematics(z, p))  # noqa: E731
        j_fd = np.stack([(fk(q + EPS * np.eye(2)[k]) - fk(q - EPS * np.eye(2)[k])) / (2 * EPS) for k in range(2)], 1)
        worst_j = max(worst_j, np.abs(np.array(arm.jacobian(q, p)) - j_fd).max())
        jd_fd = (np.array(arm.jacobian(q + EPS * qd, p)) - np.array(arm.jacobian(q - EPS * qd, p))) / (2 * EPS)
        worst_jd = max(worst_jd, np.abs(np.array(arm.jacobian_rate(q, qd, p)) - jd_fd).max() / np.abs(jd_fd).max())
        back = arm.inverse_kinematics(fk(q), p, elbow=1 if q[1] > 0 else -1)
        worst_ik = max(worst_ik, abs(math.remainder(back[0] - q[0], 2 * math.pi)), abs(back[1] - q[1]))
    assert worst_j < 2e-10 and worst_jd < 1e-8, (worst_j, worst_jd)
    assert worst_ik < 1e-12, worst_ik
    with pytest.raises(ValueError, match="farther than"):
        arm.inverse_kinematics((0.3, 0.0), master_preset())


def test_the_cartesian_regressor_is_the_cartesian_inverse_dynamics():
    """phi_m^T theta_true = M_c x_r'' + C_c x_r' + G_c with M_c = J^-T M J^-1, C_c = J^-T (C - M J^-1 J') J^-1,
    G_c = J^-T G built in NumPy (np.linalg.inv): measured worst 3.6e-14 relative; band 1e-12.  The arm's Cartesian
    dynamics, M_c x'' + C_c x' + G_c = J^-T u + F_h with x'' = J q'' + J' q' from forward_dynamics: measured worst
    1.0e-13 relative; band 1e-12.  cartesian_mass is NumPy's M_c (measured 4.1e-15 relative; band 1e-13)."""
    rng = np.random.default_rng(19)
    worst_phi, worst_dyn, worst_mc = 0.0, 0.0, 0.0
    for _ in range(200):
        p = random_arm(rng)
        theta = np.array(arm.true_parameters(p))
        q, qd = random_state(rng)
        jac, jd = np.array(arm.jacobian(q, p)), np.array(arm.jacobian_rate(q, qd, p))
        j_inv = np.linalg.inv(jac)
        m, c, g = model_mass(q, p), np.array(arm.coriolis_matrix(q, qd, p)), np.array(arm.gravity_vector(q, p))
        m_c = j_inv.T @ m @ j_inv
        c_c = j_inv.T @ (c - m @ j_inv @ jd) @ j_inv
        g_c = j_inv.T @ g
        xr_d, xr_dd = rng.normal(0.0, 0.5, 2), rng.normal(0.0, 2.0, 2)
        phi = np.array(arm.cartesian_regressor(q, qd, xr_d, xr_dd, p))
        assert phi.shape == (4, 2)
        expected = m_c @ xr_dd + c_c @ xr_d + g_c
        worst_phi = max(worst_phi, np.abs(phi.T @ theta - expected).max() / max(1.0, np.abs(expected).max()))
        u, f_h = rng.normal(0.0, 2.0, 2), rng.normal(0.0, 5.0, 2)
        qdd = np.array(arm.forward_dynamics(q, qd, u, f_h, p))
        x_dd, x_d = jac @ qdd + jd @ qd, jac @ qd
        lhs, rhs = m_c @ x_dd + c_c @ x_d + g_c, j_inv.T @ u + f_h
        worst_dyn = max(worst_dyn, np.abs(lhs - rhs).max() / max(1.0, np.abs(rhs).max()))
        worst_mc = max(worst_mc, np.abs(np.array(arm.cartesian_mass(q, p)) - m_c).max() / np.abs(m_c).max())
    assert worst_phi < 1e-12, worst_phi
    assert worst_dyn < 1e-12, worst_dyn
    assert worst_mc < 1e-13, worst_mc


def test_the_forward_dynamics_solves_the_equation_of_motion():
    """M q'' + C q' + G = u + J^T F_h for q'' = forward_dynamics(...) (NumPy's products): measured worst 7.6e-15
    relative; band 1e-13."""
    rng = np.random.default_rng(20)
    worst = 0.0
    for _ in range(200):
        p = random_arm(rng)
        q, qd = random_state(rng)
        u, f_h = rng.normal(0.0, 2.0, 2), rng.normal(0.0, 5.0, 2)
        qdd = np.array(arm.forward_dynamics(q, qd, u, f_h, p))
        lhs = model_mass(q, p) @ qdd + np.array(arm.coriolis_matrix(q, qd, p)) @ qd + np.array(arm.gravity_vector(q, p))
        rhs = u + np.array(arm.jacobian(q, p)).T @ f_h
        worst = max(worst, np.abs(lhs - rhs).max() / max(1.0, np.abs(rhs).max()))
    assert worst < 1e-13, worst


@pytest.mark.parametrize("dt, band", [(0.001, 1e-11), (0.005, 4e-9)])
def test_the_plant_conserves_energy_when_nothing_drives_it(dt, band):
    """The paper's arm released at rest from q = (0.3, 1.0) rad with u = 0 and F_h = 0 swings as a double pendulum
    for 10 s (kinetic energy up to 2.83 J, joint rates up to 7.3 rad/s); its energy T + V, computed by the independent
    side, drifts by at most (measured) 5.9e-13 J at 1 ms and 3.9e-10 J at 5 ms (4.4e-14, 9.1e-12 and 8.5e-9 J at 0.5,
    2 and 10 ms: RK4's dt^4); bands about 10 times those."""
    p = master_preset()
    plant = MasterPlant(p, (0.3, 1.0), dt)
    start = kinetic_energy_exact(plant.q, plant.qd, p) + potential_energy(np.array(plant.q), p)
    drift, largest_kinetic = 0.0, 0.0
    for _ in range(int(round(10.0 / dt))):
        q, qd = plant.step((0.0, 0.0), (0.0, 0.0))
        kinetic = kinetic_energy_exact(q, qd, p)
        largest_kinetic = max(largest_kinetic, kinetic)
        drift = max(drift, abs(kinetic + potential_energy(np.array(q), p) - start))
    assert largest_kinetic > 2.0  # it did swing (2.83 J)
    assert drift < band, drift


def test_the_plant_reports_the_handle_and_refuses_what_it_cannot_integrate():
    """end_effector() is (forward_kinematics(q), J q'); a non-finite torque (a diverged controller) is refused."""
    p = master_preset()
    plant = MasterPlant(p, (0.2, 1.4), 0.005, qd0=(0.3, -0.5))
    x, v = plant.end_effector()
    assert x == arm.forward_kinematics((0.2, 1.4), p)
    assert np.allclose(v, np.array(arm.jacobian((0.2, 1.4), p)) @ [0.3, -0.5], rtol=0.0, atol=1e-15)
    with pytest.raises(ValueError, match="finite"):
        plant.step((float("nan"), 0.0), (0.0, 0.0))
    with pytest.raises(ValueError, match="dt"):
        MasterPlant(p, (0.2, 1.4), 0.0)


def test_the_paper_preset_is_tagged_and_bad_values_are_refused_naming_the_field():
    p = master_preset("master-paper2")
    assert all(p.provenance[k]["source"] == "paper" for k in MASTER_FIELD_NAMES)
    assert [round(v, 12) for v in arm.true_parameters(p)] == [0.415, 0.2025, 0.005, 0.15]
    with pytest.raises(ValueError, match="known master presets: master-paper2"):
        master_preset("nope")
    with pytest.raises(ValueError, match="L1"):
        p.replace(L1=0.0)
    with pytest.raises(ValueError, match="unknown master arm parameter"):
        p.replace(l3=0.1)
    with pytest.raises(ValueError, match="singular"):
        arm.cartesian_regressor((0.4, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), p)


@pytest.mark.parametrize("module", [arm, plant_module])
def test_the_docstring_examples_run(module):
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE, verbose=False)
    assert result.attempted > 0 and result.failed == 0, result
