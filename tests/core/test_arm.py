"""The arm's kinematics (thesis 4.4-4.5) against independent formulas, finite differences, and hand values."""
import math

import numpy as np
import pytest

from mmlab.kinematics import (
    arm_jacobian, arm_jacobian_determinant, arm_joint_rates, arm_joint_torques, arm_position,
    arm_singularity_margins, arm_transforms, dh_transform, manipulability_max,
)
from mmlab.model.arm import manipulability
from mmlab.params import preset

P = preset("thesis")
RNG = np.random.default_rng(7)
Q_ARM = RNG.uniform(-math.pi, math.pi, size=(200, 3))


def eq_4_19(q):
    """0T3 as printed in eq. 4.19 (correct there), written out entry by entry."""
    q1, q2, q3 = q
    c1, s1, c23, s23 = math.cos(q1), math.sin(q1), math.cos(q2 + q3), math.sin(q2 + q3)
    reach = P.l2 * math.cos(q2) + P.l3 * c23
    return np.array([[c1 * c23, -c1 * s23, s1, c1 * reach],
                     [s1 * c23, -s1 * s23, -c1, s1 * reach],
                     [s23, c23, 0.0, P.l1 + P.l2 * math.sin(q2) + P.l3 * s23],
                     [0.0, 0.0, 0.0, 1.0]])


def test_dh_transform_hand_value():
    # theta = pi/2, d = 1, a = 2, alpha = pi/2: x1 = y0, y1 = z0, z1 = x0, origin (0, 2, 1)
    expected = np.array([[0, 0, 1, 0], [1, 0, 0, 2], [0, 1, 0, 1], [0, 0, 0, 1]], dtype=float)
    np.testing.assert_allclose(dh_transform(math.pi / 2, 1.0, 2.0, math.pi / 2), expected, atol=1e-15)


def test_forward_kinematics_is_eq_4_19():
    frames = arm_transforms(Q_ARM, P)
    assert frames.shape == (200, 3, 4, 4)
    for q, t03 in zip(Q_ARM[:20], frames[:20, 2]):
        np.testing.assert_allclose(t03, eq_4_19(q), atol=1e-14)
    np.testing.assert_allclose(arm_position(Q_ARM, P), frames[:, 2, :3, 3], atol=1e-15)


def test_printed_eq_4_20_is_wrong_unless_q2_is_zero():
    q = np.array([0.3, 0.7, -1.1])
    printed_x = math.cos(q[0]) * (P.l2 * math.cos(q[1]) + P.l3 * math.cos(q[2]))  # cos(q3) as printed
    assert abs(printed_x - arm_position(q, P)[0]) > 0.01
    q[1] = 0.0
    printed_x = math.cos(q[0]) * (P.l2 * math.cos(q[1]) + P.l3 * math.cos(q[2]))
    assert printed_x == pytest.approx(arm_position(q, P)[0], abs=1e-15)


def test_jacobian_equals_finite_differences():
    h = 1e-6
    jac = arm_jacobian(Q_ARM, P)
    for j in range(3):
        step = np.zeros(3)
        step[j] = h
        fd = (arm_position(Q_ARM + step, P) - arm_position(Q_ARM - step, P)) / (2 * h)
        np.testing.assert_allclose(jac[..., j], fd, atol=1e-9)


def test_determinant_and_manipulability():
    jac = arm_jacobian(Q_ARM, P)
    np.testing.assert_allclose(arm_jacobian_determinant(Q_ARM, P), np.linalg.det(jac), atol=1e-15)
    np.testing.assert_allclose(manipulability(Q_ARM, P), manipulability(Q_ARM, P, "yoshikawa"), atol=1e-12)
    # sources.html#arm-test-poses: det J at (0, 0, pi/2) is -0.008 m^3, where the printed formula gives 0
    assert arm_jacobian_determinant([0, 0, math.pi / 2], P) == pytest.approx(-0.008, abs=1e-15)
    assert manipulability([0, 0, math.pi / 2], P, "thesis_printed") == pytest.approx(0.0, abs=1e-15)
    # and the printed formula is not zero where the arm is stretched (q3 = 0), a true singularity
    assert abs(manipulability([0, 0.3, 0.0], P, "thesis_printed")) > 0.01
    assert manipulability([0, 0.3, 0.0], P) == 0.0


def test_both_singularities():
    # elbow: stretched (q3 = 0) or folded (q3 = pi); shoulder: the end effector on the waist axis
    shoulder = np.array([0.4, math.pi / 4, math.pi / 2])  # l2 = l3: c2 + c23 = cos 45 - sin 45 = 0
    for q in ([0.2, 0.5, 0.0], [0.2, 0.5, math.pi], shoulder):
        assert manipulability(q, P) < 1e-15
        # rank 2, or 1 when folded: with l2 = l3 the folded arm also puts the wrist on the waist axis
        assert np.linalg.matrix_rank(arm_jacobian(q, P), tol=1e-10) < 3
    elbow, reach = arm_singularity_margins(shoulder, P)
    assert elbow == pytest.approx(1.0) and reach < 1e-15
    assert np.allclose(arm_position(shoulder, P)[:2], 0.0, atol=1e-15)  # on the waist axis


@pytest.mark.parametrize("l2, l3", [(0.2, 0.2), (0.3, 0.15), (0.1, 0.25)])
def test_manipulability_max_against_a_grid_search(l2, l3):
    p = P.replace(l2=l2, l3=l3)
    w_max, q3, q2 = manipulability_max(l2, l3)
    grid = np.linspace(-math.pi, math.pi, 721)
    q2s, q3s = np.meshgrid(grid, grid)
    w = manipulability(np.stack((np.zeros_like(q2s), q2s, q3s), axis=-1), p)
    assert w.max() <= w_max * (1 + 1e-12)
    assert w.max() == pytest.approx(w_max, rel=1e-4)
    assert manipulability([0.0, q2, q3], p) == pytest.approx(w_max, rel=1e-12)


def test_manipulability_max_digest_value():
    w_max, q3, q2 = manipulability_max(0.2, 0.2)
    assert w_max == pytest.approx(0.0123168, abs=1e-7)
    assert math.degrees(q3) == pytest.approx(70.529, abs=1e-3)
    assert q2 == pytest.approx(-q3 / 2, abs=1e-12)


def test_joint_rates_and_static_forces():
    q = np.array([0.3, 0.4, 1.0])
    pdot = np.array([0.1, -0.2, 0.05])
    qdot = arm_joint_rates(q, pdot, P)
    np.testing.assert_allclose(arm_jacobian(q, P) @ qdot, pdot, atol=1e-14)
    force = np.array([1.0, 2.0, -3.0])
    # virtual work: tau . qdot = F . pdot
    assert arm_joint_torques(q, force, P) @ qdot == pytest.approx(force @ pdot, abs=1e-14)


def test_bad_shape_names_the_argument():
    with pytest.raises(ValueError, match=r"q_arm: expected shape \(\.\.\., 3\)"):
        arm_position([0.0, 1.0], P)
