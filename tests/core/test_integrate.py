"""The RK4 integrator against the exact solution of a unicycle at constant (v, omega)."""
import math

import numpy as np

from mmlab.model.base import pose_rate
from mmlab.sim.integrate import rk4_step


def exact_arc(pose, v, omega, t):
    x, y, theta = pose
    return np.array([x + v / omega * (math.sin(theta + omega * t) - math.sin(theta)),
                     y - v / omega * (math.cos(theta + omega * t) - math.cos(theta)),
                     theta + omega * t])


def integrate(dt, duration=2.0):
    pose = np.array([0.3, -0.2, 0.4])
    for k in range(int(round(duration / dt))):
        pose = rk4_step(lambda _t, q: pose_rate(q, [0.8, 1.7]), k * dt, pose, dt)
    return pose


def test_rk4_is_fourth_order_and_accurate():
    truth = exact_arc([0.3, -0.2, 0.4], 0.8, 1.7, 2.0)
    coarse = np.max(np.abs(integrate(0.02) - truth))
    fine = np.max(np.abs(integrate(0.01) - truth))
    assert fine < 1e-8
    # halving the step divides the global error by about 2^4
    assert 12.0 < coarse / fine < 20.0


def test_rk4_batch_equals_single_runs():
    states = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]])
    rate = lambda _t, q: pose_rate(q, [0.5, -0.4])  # noqa: E731
    batch = rk4_step(rate, 0.0, states, 0.05)
    for row in range(2):
        np.testing.assert_allclose(batch[row], rk4_step(rate, 0.0, states[row], 0.05), rtol=0, atol=0)
