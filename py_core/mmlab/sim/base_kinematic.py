"""A ``base_kinematic`` run: the base under Kanayama backstepping with a kinematic plant (thesis 7.1).

Its file format is :mod:`mmlab.scenarios.base_kinematic`, its page :mod:`mmlab.viz.base_kinematic`.
"""
from __future__ import annotations

import math

import numpy as np

from ..control.backstepping import kanayama_command_unchecked, tracking_error_unchecked
from ..model.base import compose_pose, pose_rate_unchecked, track_rates_from_body_velocity
from .integrate import rk4_step
from .metrics import base_metrics
from .assumptions import speed_warning
from .reference import base_reference, time_grid
from .trace import Trace


def preflight(scenario):
    """The reference speed against the thesis's 5 km/h assumption."""
    ref = scenario.values["reference"]
    warning = speed_warning("reference.radius", ref["radius"], ref["radius"] * ref["angular_rate"],
                            "the reference speed radius x angular_rate is")
    return [warning] if warning else []


def run(scenario):
    """Simulate the base under Kanayama backstepping with a kinematic plant.

    The command (v_c, omega_c) of eq. 7.7 is computed from the sampled pose at
    each step and held for the step (zero-order hold, period ``simulation.dt``)
    while RK4 integrates ``qdot = S(q) [v_c, omega_c]``.
    """
    values = scenario.values
    sim = values["simulation"]
    dt, steps, t = time_grid(sim)
    ref = base_reference(values["reference"], t)
    gains_spec = values["controller"]["gains"]
    gains = (float(gains_spec["K1"]), float(gains_spec["K2"]), float(gains_spec["K3"]))
    offset = values["initial_offset"]
    pose = compose_pose(ref.pose[0], [offset["along"], offset["lateral"], offset["heading"]])
    bound = sim["error_bound"]

    poses = np.empty((steps + 1, 3))
    errors = np.empty((steps + 1, 3))
    commands = np.empty((steps + 1, 2))
    last = steps
    reason = None
    for k in range(steps + 1):
        if not np.all(np.isfinite(pose)):
            reason = "the pose became non-finite"
        else:
            error = tracking_error_unchecked(pose, ref.pose[k])
            if math.hypot(error[0], error[1]) > bound:
                reason = "the position error {:.3g} m exceeded the bound of {:g} m".format(
                    math.hypot(error[0], error[1]), bound)
        if reason:
            last = k - 1
            break
        command = kanayama_command_unchecked(error, ref.velocity[k], gains)
        poses[k], errors[k], commands[k] = pose, error, command
        if k < steps:
            pose = rk4_step(lambda _t, q: pose_rate_unchecked(q, command), t[k], pose, dt)

    n = last + 1
    robot = values["robot"]
    series = {
        "t": t[:n],
        "pose": poses[:n],
        "reference_pose": ref.pose[:n],
        "reference_velocity": ref.velocity[:n],
        "error": errors[:n],
        "command": commands[:n],
        "track_rates": track_rates_from_body_velocity(commands[:n], robot["wheel_radius"], robot["track_width"]),
    }
    columns = {
        "pose": [("x", "m"), ("y", "m"), ("theta", "rad")],
        "reference_pose": [("x_r", "m"), ("y_r", "m"), ("theta_r", "rad")],
        "reference_velocity": [("v_r", "m/s"), ("omega_r", "rad/s")],
        "error": [("e1", "m"), ("e2", "m"), ("e3", "rad")],
        "command": [("v_c", "m/s"), ("omega_c", "rad/s")],
        "track_rates": [("rate_right", "rad/s"), ("rate_left", "rad/s")],
    }
    status = {"diverged": reason is not None,
              "diverged_at": float(t[n]) if reason is not None else None,
              "reason": reason}
    return Trace("base_kinematic", series, base_metrics(series["t"], series["error"], status), status, columns,
                 warnings=preflight(scenario))
