"""Kinematics of the whole mobile manipulator (thesis 4.6, eqs. 4.25-4.27)."""
import math

import numpy as np
import pytest

from mmlab import dynamics, kinematics
from mmlab.params import preset

P = preset("thesis")
RNG = np.random.default_rng(11)
Q = RNG.uniform(-math.pi, math.pi, size=(300, 6)) * np.array([1, 1, 1, 1, 1, 1])


def test_ee_position_is_the_composed_transform():
    # eq. 4.26 equals the translation of W_T_B Trans(d, 0, h) 0T3 (sources.html#world-kinematics)
    frames = kinematics.world_frames(Q, P)
    assert frames.shape == (300, 5, 4, 4)
    np.testing.assert_allclose(kinematics.ee_position(Q, P), frames[:, 4, :3, 3], atol=1e-14)


def test_digest_reference_end_effector():
    p0 = P.replace(platform_height=0.0)
    q = [1, 2, math.pi / 2, math.pi / 4, math.pi / 6, -math.pi / 3]
    np.testing.assert_allclose(kinematics.ee_position(q, p0), [0.755051, 2.444949, 0.06], atol=1e-6)


def test_ee_jacobian_equals_finite_differences():
    h = 1e-6
    jac = kinematics.ee_jacobian(Q, P)
    assert jac.shape == (300, 3, 6)
    for j in range(6):
        step = np.zeros(6)
        step[j] = h
        fd = (kinematics.ee_position(Q + step, P) - kinematics.ee_position(Q - step, P)) / (2 * h)
        np.testing.assert_allclose(jac[..., j], fd, atol=1e-9)
    # the base cannot move the end effector vertically (sources.html#world-kinematics)
    np.testing.assert_array_equal(jac[:, 2, :4], 0.0)


def test_task_jacobian_gives_the_end_effector_velocity():
    nu = RNG.uniform(-1, 1, size=(300, 5))
    qdot = (dynamics.nullspace(Q) @ nu[..., None])[..., 0]
    h = 1e-6
    fd = (kinematics.ee_position(Q + h * qdot, P) - kinematics.ee_position(Q - h * qdot, P)) / (2 * h)
    np.testing.assert_allclose((kinematics.task_jacobian(Q, P) @ nu[..., None])[..., 0], fd, atol=1e-9)


def test_two_redundant_directions_away_from_singularities():
    jac = kinematics.task_jacobian(Q, P)
    assert jac.shape == (300, 3, 5)
    ok = kinematics.manipulability(Q[..., 3:], P) > 1e-3
    ranks = np.linalg.matrix_rank(jac[ok])
    assert np.all(ranks == 3)  # so the null space has 5 - 3 = 2 dimensions


def test_batches_of_any_shape():
    q = RNG.uniform(-1, 1, size=(4, 7, 6))
    assert kinematics.ee_position(q, P).shape == (4, 7, 3)
    assert kinematics.task_jacobian(q, P).shape == (4, 7, 3, 5)
    np.testing.assert_allclose(kinematics.ee_position(q, P)[2, 3], kinematics.ee_position(q[2, 3], P), atol=0)


@pytest.mark.parametrize("bad, message", [
    ([0.0] * 5, r"q: expected shape \(\.\.\., 6\), got shape \(5,\)"),
    ([0, 0, float("inf"), 0, 0, 0], r"q: every entry must be finite"),
])
def test_bad_q_is_refused(bad, message):
    with pytest.raises(ValueError, match=message):
        kinematics.ee_position(bad, P)
