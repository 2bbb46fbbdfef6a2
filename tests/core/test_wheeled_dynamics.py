"""Paper 1's wheeled mobile manipulator: the lab's reduced dynamics (mmlab.model.wheeled_dynamics) against MuJoCo
holding the same bodies (mmlab.model.mjcf.wheeled_arm_mjcf), on both parameter sets and a third robot with every
value changed; then properties no comparison needs (M symmetric positive definite, the energy balance, gravity).
"""
import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco", reason="MuJoCo is a test dependency: pip install 'mmlab[test]'")

from mmlab.model import wheeled_arm as wa  # noqa: E402
from mmlab.model import wheeled_dynamics as wd  # noqa: E402
from mmlab.model.mjcf import WHEELED_JOINTS, wheeled_arm_mjcf  # noqa: E402
from mmlab.params import WheeledParams, wheeled_preset  # noqa: E402

RNG = np.random.RandomState(1601)
PRINTED = wheeled_preset("wheeled-paper1-printed")
CONSISTENT = wheeled_preset("wheeled-paper1-consistent")


def other_robot():
    """Every value changed (a larger robot, the mass centres off the links' middles), so agreement is no accident."""
    values = CONSISTENT.as_dict()
    values.update(wheel_radius=0.09, track_width=0.41, arm_offset=0.07, m_chassis=6.3, I_chassis=0.11, m_wheel=0.5,
                  I_wheel_spin=2.1e-3, I_wheel_diameter=1.2e-3, l1=0.22, l2=0.31, com1=0.08, com2=0.19, m1=0.4,
                  m2=0.7, I1=3e-3, I2=0.04, g=9.7)
    return WheeledParams(values, CONSISTENT.provenance, name="other")


ROBOTS = [PRINTED, CONSISTENT, other_robot()]


class Engine(object):
    def __init__(self, params):
        self.model = mujoco.MjModel.from_xml_string(wheeled_arm_mjcf(params))
        self.data = mujoco.MjData(self.model)
        assert [self.model.joint(i).name for i in range(self.model.njnt)] == list(WHEELED_JOINTS)

    def terms(self, xi, xi_dot):
        self.data.qpos[:] = xi
        self.data.qvel[:] = xi_dot
        mujoco.mj_forward(self.model, self.data)
        mass = np.zeros((7, 7))
        mujoco.mj_fullM(self.model, self.data, mass)
        return mass, self.data.qfrc_bias.copy(), self.data.site("ee").xpos.copy()


def _states(count):
    q = np.column_stack((RNG.uniform(-2, 2, count), RNG.uniform(-2, 2, count), RNG.uniform(-np.pi, np.pi, count),
                         RNG.uniform(-np.pi, np.pi, count), RNG.uniform(-np.pi, np.pi, count)))
    nu = np.column_stack((RNG.uniform(-1, 1, count), RNG.uniform(-3, 3, count), RNG.uniform(-3, 3, count),
                          RNG.uniform(-3, 3, count)))
    return q, nu


def relative(a, b):
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)


@pytest.mark.parametrize("params", ROBOTS, ids=lambda p: p.name)
def test_the_full_terms_match_mujocos(params):
    """M_xi and c_xi + g_xi at unconstrained states (any xi', the wheels sliding), and the end effector."""
    engine = Engine(params)
    worst = [0.0, 0.0, 0.0]
    for _ in range(60):
        xi = np.r_[RNG.uniform(-2, 2, 2), RNG.uniform(-np.pi, np.pi, 5)]
        xi_dot = RNG.uniform(-2, 2, 7)
        mass, bias, ee = engine.terms(xi, xi_dot)
        worst[0] = max(worst[0], relative(wd.full_mass_matrix(xi, params), mass))
        worst[1] = max(worst[1], relative(wd.full_coriolis(xi, xi_dot, params) + wd.full_gravity(xi, params), bias))
        q = xi[[0, 1, 2, 5, 6]]
        ee_lab = wa.ee_position(q, params) + [0.0, 0.0, params.wheel_radius]  # MuJoCo's z from the ground
        worst[2] = max(worst[2], np.max(np.abs(ee_lab - ee)))
    # measured over 200 states each: M_xi within 1.9e-15 of MuJoCo's, c_xi + g_xi within 1.9e-12 (relative to the
    # largest entry), the end effector within 2.2e-16 m
    assert worst[0] < 1e-13 and worst[1] < 1e-11 and worst[2] < 1e-14, worst


@pytest.mark.parametrize("params", ROBOTS, ids=lambda p: p.name)
def test_the_reduced_terms_are_projections_of_mujocos(params):
    engine = Engine(params)
    q, nu = _states(60)
    for qk, nuk in zip(q, nu):
        basis = wd.constraint_basis(qk, params)
        xi = wd.full_coordinates(qk)
        mass, bias, _ = engine.terms(xi, basis.dot(nuk))
        basis_dot_nu = np.zeros(7)
        basis_dot_nu[:2] = nuk[0] * nuk[1] * np.array([-np.sin(qk[2]), np.cos(qk[2])])
        m_lab, h_lab = wd.reduced(qk, nuk, params)
        assert relative(m_lab, basis.T.dot(mass).dot(basis)) < 1e-13
        assert relative(h_lab, basis.T.dot(mass.dot(basis_dot_nu) + bias)) < 1e-11


def test_the_mass_matrix_is_symmetric_positive_definite():
    q, nu = _states(50)
    for params in ROBOTS:
        for qk in q:
            mass, _ = wd.reduced(qk, np.zeros(4), params)
            assert np.allclose(mass, mass.T, atol=1e-15)
            assert np.min(np.linalg.eigvalsh(mass)) > 0.0


def _step(q, nu, tau, params, dt):
    """One RK4 step of (q, nu) under the reduced model (a reference integrator for the energy check)."""
    def rates(state):
        qs, ns = state[:5], state[5:]
        return np.r_[wa.base_rates(qs, ns), wd.acceleration(qs, ns, tau, params)]
    state = np.r_[q, nu]
    k1 = rates(state)
    k2 = rates(state + 0.5 * dt * k1)
    k3 = rates(state + 0.5 * dt * k2)
    k4 = rates(state + dt * k3)
    state = state + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return state[:5], state[5:]


def _energy(q, nu, params):
    mass, _ = wd.reduced(q, nu, params)
    height = params.m2 * params.g * params.com2 * np.cos(q[4])
    return 0.5 * nu.dot(mass).dot(nu) + height


def test_without_friction_or_torque_the_energy_is_kept():
    """The constraint forces do no work: with friction off and no torque, kinetic plus potential energy stays put
    (RK4 at 1 ms for 2 s of a spinning, swinging robot: it drifts by less than 1e-8 of itself)."""
    values = other_robot().as_dict()
    values.update(friction_right=0.0, friction_left=0.0, friction_joint1=0.0, friction_joint2=0.0)
    params = WheeledParams(values, CONSISTENT.provenance)
    q, nu = np.array([0.0, 0.0, 0.3, 0.5, 0.8]), np.array([0.4, 1.5, -2.0, 1.0])
    start = _energy(q, nu, params)
    for _ in range(2000):
        q, nu = _step(q, nu, np.zeros(4), params, 1e-3)
    assert abs(_energy(q, nu, params) - start) < 1e-8 * abs(start)
    assert abs(nu[1]) > 0.1 and abs(nu[3]) > 0.1  # it did move


def test_gravity_alone_pulls_link_2_down_from_upright():
    _, h = wd.reduced([0.0, 0.0, 0.0, 0.0, 0.3], np.zeros(4), CONSISTENT)
    assert np.allclose(h[:3], 0.0, atol=1e-15)
    assert h[3] == pytest.approx(-CONSISTENT.m2 * CONSISTENT.g * CONSISTENT.com2 * np.sin(0.3), rel=1e-12)


def test_an_inertia_below_the_parallel_axis_term_is_refused():
    values = CONSISTENT.as_dict()
    values["I2"] = 0.5 * CONSISTENT.m2 * CONSISTENT.com2 ** 2
    with pytest.raises(ValueError, match="I2 = .* is below m2 com2\\^2"):
        wd.full_mass_matrix(wd.full_coordinates([0, 0, 0, 0, 0]), WheeledParams(values, CONSISTENT.provenance))
