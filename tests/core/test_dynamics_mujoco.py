"""The dynamics against MuJoCo holding the same robot (mmlab.model.mjcf): M, C qdot + G, the end effector,
and the reduced terms as projections of MuJoCo's."""
import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco", reason="MuJoCo is a test dependency: pip install 'mmlab[test]'")

from mmlab import dynamics, kinematics  # noqa: E402
from mmlab.model.mjcf import JOINTS, mobile_manipulator_mjcf  # noqa: E402
from mmlab.params import preset  # noqa: E402

RNG = np.random.default_rng(2024)
THESIS = preset("thesis")


def other_robot():
    """A robot with every parameter changed, so agreement is not a coincidence of the preset's values."""
    return THESIS.replace(arm_offset=0.13, platform_height=0.41, l1=0.09, l2=0.27, l3=0.18, m_base=37.0,
                          m1=1.3, m2=2.2, m3=0.9, I_base=2.1, I1=0.004, I2=0.021, I3=0.011, g=9.7)


class Engine(object):
    def __init__(self, params):
        self.model = mujoco.MjModel.from_xml_string(mobile_manipulator_mjcf(params))
        self.data = mujoco.MjData(self.model)
        assert [self.model.joint(i).name for i in range(self.model.njnt)] == list(JOINTS)

    def terms(self, q, qdot):
        self.data.qpos[:] = q
        self.data.qvel[:] = qdot
        mujoco.mj_forward(self.model, self.data)
        mass = np.zeros((6, 6))
        mujoco.mj_fullM(self.model, self.data, mass)
        return mass, self.data.qfrc_bias.copy(), self.data.site("ee").xpos.copy()


def relative(a, b):
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)


@pytest.mark.parametrize("params", [THESIS, other_robot()], ids=["thesis", "other"])
def test_mass_matrix_bias_and_end_effector_match_mujoco(params):
    engine = Engine(params)
    q = RNG.uniform(-np.pi, np.pi, size=(400, 6)) * [3, 3, 1, 1, 1, 1]
    qdot = RNG.uniform(-2, 2, size=(400, 6))
    ours_m, ours_b, ours_e = dynamics.mass_matrix(q, params), dynamics.bias(q, qdot, params), kinematics.ee_position(q, params)
    for k in range(len(q)):
        mass, bias, ee = engine.terms(q[k], qdot[k])
        assert relative(ours_m[k], mass) < 1e-9, k
        assert relative(ours_b[k], bias) < 1e-9, k
        np.testing.assert_allclose(ours_e[k], ee, atol=1e-12)


def test_reduced_terms_are_projections_of_mujocos():
    engine = Engine(THESIS)
    q = RNG.uniform(-np.pi, np.pi, size=(200, 6))
    nu = RNG.uniform(-1.5, 1.5, size=(200, 5))
    s = dynamics.nullspace(q)
    s_rate = dynamics.nullspace_rate(q, nu)
    mbar, hbar, ebar = dynamics.reduced(q, nu, THESIS)
    for k in range(len(q)):
        qdot = s[k] @ nu[k]
        mass, bias, _ = engine.terms(q[k], qdot)
        assert relative(mbar[k], s[k].T @ mass @ s[k]) < 1e-9
        assert relative(hbar[k], s[k].T @ (mass @ s_rate[k] @ nu[k] + bias)) < 1e-9
    np.testing.assert_allclose(ebar, s[0].T @ dynamics.input_matrix(q[0], THESIS), atol=1e-12)


def test_the_mjcf_refuses_a_massless_arm():
    with pytest.raises(ValueError, match="massless"):
        mobile_manipulator_mjcf(preset("thesis-ugv"))
