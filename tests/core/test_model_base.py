"""Kinematics of the tracked base against hand-computed values (thesis eqs. 4.4-4.15, corrected)."""
import math

import numpy as np
import pytest

from mmlab.model import base

R, W = 0.06, 0.3  # Table 8.1


def test_pose_rate_hand_values():
    # heading +90 deg: forward speed goes entirely into +y
    rate = base.pose_rate([1.0, 2.0, math.pi / 2], [0.5, 0.1])
    np.testing.assert_allclose(rate, [0.0, 0.5, 0.1], atol=1e-15)
    # heading 135 deg, v = sqrt(2): (-1, 1)
    rate = base.pose_rate([0.0, 0.0, 3 * math.pi / 4], [math.sqrt(2), -0.3])
    np.testing.assert_allclose(rate, [-1.0, 1.0, -0.3], atol=1e-15)


def test_track_rates_to_body_velocity_hand_values():
    # right 10 rad/s, left 5 rad/s: v = 0.06 * 15 / 2 = 0.45 m/s, omega = 0.06 * 5 / 0.3 = 1 rad/s
    np.testing.assert_allclose(base.body_velocity_from_track_rates([10.0, 5.0], R, W), [0.45, 1.0], rtol=1e-14)
    # equal rates: straight line; opposite rates: turn on the spot
    np.testing.assert_allclose(base.body_velocity_from_track_rates([4.0, 4.0], R, W), [0.24, 0.0], atol=1e-15)
    np.testing.assert_allclose(base.body_velocity_from_track_rates([-2.0, 2.0], R, W), [0.0, -0.8], atol=1e-15)


def test_body_velocity_to_track_rates_hand_values():
    # v = 0.3 m/s, omega = 1 rad/s: right = (0.3 + 0.15) / 0.06 = 7.5, left = (0.3 - 0.15) / 0.06 = 2.5
    np.testing.assert_allclose(base.track_rates_from_body_velocity([0.3, 1.0], R, W), [7.5, 2.5], rtol=1e-14)


def test_track_maps_are_inverse_on_batches():
    rng = np.random.default_rng(1)
    rates = rng.uniform(-20, 20, size=(4, 5, 2))
    body = base.body_velocity_from_track_rates(rates, R, W)
    assert body.shape == (4, 5, 2)
    np.testing.assert_allclose(base.track_rates_from_body_velocity(body, R, W), rates, rtol=1e-12, atol=1e-12)


def test_constraint_and_nullspace():
    rng = np.random.default_rng(2)
    poses = rng.uniform(-5, 5, size=(100, 3))
    a = base.base_constraint_matrix(poses)
    s = base.base_nullspace(poses)
    assert a.shape == (100, 1, 3) and s.shape == (100, 3, 2)
    np.testing.assert_allclose(a @ s, 0.0, atol=1e-15)
    # S has full column rank: its columns are independent everywhere
    assert np.all(np.linalg.matrix_rank(s) == 2)
    # S nu is the pose rate
    nu = rng.uniform(-1, 1, size=(100, 2))
    np.testing.assert_allclose((s @ nu[:, :, None])[:, :, 0], base.pose_rate(poses, nu), atol=1e-15)
    # sideways motion violates the constraint: at heading 0, ydot = 1 gives A qdot = 1
    np.testing.assert_allclose(base.base_constraint_matrix([0.0, 0.0, 0.0]) @ [0.0, 1.0, 0.0], [1.0])


def test_compose_pose():
    pose = base.compose_pose([1.0, 1.0, math.pi / 2], [0.2, 0.1, 0.3])
    # 0.2 ahead is +y, 0.1 to the left is -x
    np.testing.assert_allclose(pose, [0.9, 1.2, math.pi / 2 + 0.3], atol=1e-15)


@pytest.mark.parametrize("call, name", [
    (lambda: base.pose_rate([0.0, 0.0], [1.0, 0.0]), "pose"),
    (lambda: base.pose_rate([0.0, 0.0, 0.0], [1.0, 0.0, 2.0]), "body_velocity"),
    (lambda: base.pose_rate([0.0, float("nan"), 0.0], [1.0, 0.0]), "pose"),
    (lambda: base.track_rates_from_body_velocity([1.0, 0.0], 0.0, W), "wheel_radius"),
    (lambda: base.body_velocity_from_track_rates([1.0, 0.0], R, -1.0), "track_width"),
])
def test_bad_arguments_name_the_argument(call, name):
    with pytest.raises(ValueError) as info:
        call()
    assert str(info.value).startswith(name + ":")


def test_arc_step_is_the_exact_solution_of_the_pose_rate():
    """Held (v, omega): the arc agrees with a fine RK4 integration of pose_rate, and with a straight line at omega = 0."""
    from mmlab.model.base import arc_step, pose_rate
    pose, v, omega, dt = np.array([0.3, -0.2, 2.5]), 0.4, -0.7, 1.3
    state = pose.copy()
    h = dt / 2000
    for _ in range(2000):
        k1 = pose_rate(state, [v, omega])
        k2 = pose_rate(state + 0.5 * h * k1, [v, omega])
        k3 = pose_rate(state + 0.5 * h * k2, [v, omega])
        k4 = pose_rate(state + h * k3, [v, omega])
        state = state + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert np.allclose(arc_step(pose.tolist(), v, omega, dt), state, atol=1e-12)
    assert np.allclose(arc_step([1.0, 2.0, 0.5], 0.2, 0.0, 3.0), [1.0 + 0.6 * np.cos(0.5), 2.0 + 0.6 * np.sin(0.5), 0.5])
