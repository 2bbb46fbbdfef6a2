"""Paper 1's wheeled mobile manipulator, its kinematics (mmlab.model.wheeled_arm), each held against an independent
computation: the forward kinematics against the chain of the reconstructed modified Denavit-Hartenberg table
(Craig's T = Rx(alpha) Tx(a) Rz(theta) Tz(d)), the Jacobian against central differences of the forward kinematics
along the base's constrained motion, the inverse against the forward kinematics (both branches), the wheel rates
against their inverse.
"""
import math

import numpy as np
import pytest

from mmlab.model import wheeled_arm as wa
from mmlab.params import wheeled_preset

P = wheeled_preset("wheeled-paper1-printed")
RNG = np.random.RandomState(16)
CONFIGS = np.column_stack((RNG.uniform(-2, 2, 40), RNG.uniform(-2, 2, 40), RNG.uniform(-math.pi, math.pi, 40),
                           RNG.uniform(-math.pi, math.pi, 40), RNG.uniform(-math.pi, math.pi, 40)))


def _rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _trans(x, y, z):
    t = np.eye(4)
    t[:3, 3] = [x, y, z]
    return t


def _craig(alpha, a, theta, d):
    return _rot_x(alpha) @ _trans(a, 0, 0) @ _rot_z(theta) @ _trans(0, 0, d)


def _dh_chain(q):
    """World -> base (axle midpoint, heading) -> O_c -> the two modified-DH rows -> the tool point [l2, 0, 0]."""
    x, y, theta, q1, q2 = q
    base = _trans(x, y, 0) @ _rot_z(theta) @ _trans(P.arm_offset, 0, 0)
    frame2 = base @ _craig(0.0, 0.0, q1, P.l1) @ _craig(math.pi / 2, 0.0, q2 + math.pi / 2, 0.0)
    return (frame2 @ np.array([P.l2, 0, 0, 1.0]))[:3]


def test_the_forward_kinematics_is_the_reconstructed_dh_chain():
    got = wa.ee_position(CONFIGS, P)
    want = np.array([_dh_chain(q) for q in CONFIGS])
    assert np.max(np.abs(got - want)) < 1e-14


def test_the_printed_height_is_not_the_chain():
    """Paper 1's printed p_z = l1 + c1 s2 l2 disagrees with its own table; l1 + c2 l2 is the chain's."""
    q = [0.0, 0.0, 0.0, 0.4, 0.9]
    printed = P.l1 + math.cos(q[3]) * math.sin(q[4]) * P.l2
    assert abs(_dh_chain(q)[2] - printed) > 0.01
    assert _dh_chain(q)[2] == pytest.approx(P.l1 + math.cos(q[4]) * P.l2, abs=1e-15)


def test_the_jacobian_is_the_derivative_along_the_constrained_motion():
    step = 1e-6
    for q in CONFIGS[:15]:
        jac = wa.ee_jacobian(q, P)
        for k in range(4):
            nu = np.zeros(4)
            nu[k] = 1.0
            rate = wa.base_rates(q, nu)
            ahead, behind = wa.ee_position(q + step * rate, P), wa.ee_position(q - step * rate, P)
            # the directional derivative of p along qdot = S(q) nu is J(q) nu (central differences: O(step^2))
            assert np.allclose((ahead - behind) / (2 * step), jac[:, k], atol=1e-8), (q, k)
    assert wa.ee_jacobian(CONFIGS, P).shape == (40, 3, 4)


def test_the_inverse_returns_the_angles_the_forward_kinematics_reached():
    for q in CONFIGS:
        if abs(math.sin(q[4])) < 0.05:
            continue
        target = wa.ee_position(q, P)
        q1, q2, miss = wa.arm_inverse(target, q[:3], P, elbow=np.sign(q[4]))
        assert miss < 1e-12
        assert q2 == pytest.approx(q[4], abs=1e-9)
        assert abs(wa.wrap_angle(q1 - q[3])) < 1e-9
        # the other branch, (q1 + pi, -q2), reaches the same point
        other = wa.arm_inverse(target, q[:3], P, elbow=-np.sign(q[4]))
        assert abs(wa.wrap_angle(other[0] - q[3] - math.pi)) < 1e-9 and other[1] == pytest.approx(-q[4], abs=1e-9)
        assert np.allclose(wa.ee_position(np.r_[q[:3], other[:2]], P), target, atol=1e-12)


def test_a_target_the_base_is_not_placed_for_is_pointed_at_and_its_miss_said():
    pose = [0.0, 0.0, 0.0]
    q1, q2, miss = wa.arm_inverse([0.5, 0.0, P.l1 + 0.1], pose, P)
    reached = wa.ee_position(np.r_[pose, q1, q2], P)
    assert reached[2] == pytest.approx(P.l1 + 0.1)
    assert miss == pytest.approx(abs(0.5 - P.arm_offset - math.hypot(*(reached[:2] - [P.arm_offset, 0]))),
                                 abs=1e-12)
    assert math.atan2(reached[1], reached[0] - P.arm_offset) == pytest.approx(0.0, abs=1e-12)  # pointed at it


@pytest.mark.parametrize("target, message", [
    ([0.3, 0.0, P.l1 + P.l2 + 0.01], "out of the arm's reach"),
    ([0.3, 0.0, P.l1 - P.l2 - 0.01], "out of the arm's reach"),
    ([0.3, 0.0, P.l1 + P.l2], "q1 is undefined"),
])
def test_heights_out_of_reach_and_the_vertical_link_are_refused(target, message):
    with pytest.raises(ValueError, match=message):
        wa.arm_inverse(target, [0.0, 0.0, 0.0], P)


def test_wheel_rates_and_body_velocity_are_inverse():
    v, omega = RNG.uniform(-1, 1, 20), RNG.uniform(-3, 3, 20)
    rates = wa.wheel_rates(v, omega, P)
    back = wa.body_velocity(rates[:, 0], rates[:, 1], P)
    assert np.allclose(back[0], v, atol=1e-14) and np.allclose(back[1], omega, atol=1e-14)
    # a pure turn spins the wheels opposite ways, the right one forward for a left (positive) turn
    right, left = wa.wheel_rates(0.0, 1.0, P)
    assert right == pytest.approx(-left) and right > 0


def test_wrap_angle_keeps_both_ends_of_algorithm_1():
    assert wa.wrap_angle(3 * math.pi) == pytest.approx(math.pi)
    assert wa.wrap_angle(-3 * math.pi) == pytest.approx(math.pi)
    assert wa.wrap_angle(-math.pi + 1e-9) == pytest.approx(-math.pi + 1e-9)
    assert wa.wrap_angle(-1.5 * math.pi) == pytest.approx(0.5 * math.pi)  # MATLAB's mod never reaches this branch
