"""Closed-loop runs of scenarios.

``run(scenario)`` dispatches on the scenario kind.  Every runner uses fixed
steps and returns a :class:`~mmlab.sim.trace.Trace`; a run that diverges
(non-finite state, or an error beyond the scenario's bound) stops there and
says when and why.
"""
from __future__ import annotations

import math

import numpy as np

from ..control.backstepping import kanayama_command_unchecked, tracking_error_unchecked
from ..model.base import compose_pose, pose_rate_unchecked, track_rates_from_body_velocity
from .reference import base_reference, time_grid
from .integrate import rk4_step
from .trace import Trace

SETTLE_POSITION = 0.01  # m; the thesis claim C6 band (digest seed_thesis_control.md section 6)
SETTLE_HEADING = 0.01  # rad


def run_base_kinematic(scenario):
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
    return Trace("base_kinematic", series, base_metrics(series["t"], series["error"], status), status, columns)


def base_metrics(t, error, status):
    """Tracking metrics of a base run.

    tracking_error = sqrt(e1^2 + e2^2) [m] (frame-independent: the same as the
    world-frame position error), heading error |e3| [rad].  ``settle_time`` is
    the first time after which the position error stays below 1 cm and the
    heading error below 0.01 rad (the band of thesis claim C6), or None.
    """
    position = np.hypot(error[:, 0], error[:, 1]) if len(t) else np.zeros(0)
    heading = np.abs(error[:, 2]) if len(t) else np.zeros(0)
    inside = (position < SETTLE_POSITION) & (heading < SETTLE_HEADING)
    settle_time = None
    if len(t) and inside[-1] and not status["diverged"]:
        outside = np.nonzero(~inside)[0]
        settle_time = float(t[outside[-1] + 1]) if len(outside) else float(t[0])
    return {
        "tracking_error_rms": float(np.sqrt(np.mean(position ** 2))) if len(t) else None,
        "tracking_error_max": float(np.max(position)) if len(t) else None,
        "tracking_error_final": float(position[-1]) if len(t) else None,
        "heading_error_final": float(heading[-1]) if len(t) else None,
        "settle_time": settle_time,
        "diverged": bool(status["diverged"]),
        "diverged_at": status["diverged_at"],
        "duration_simulated": float(t[-1]) if len(t) else 0.0,
    }


SIMULATED = ("base_kinematic", "base_dynamic", "mm_dynamic", "mm_tracking")  # the other kinds are single configurations, evaluated by mmlab.viz


def run(scenario):
    """Run a validated scenario of a simulated kind (see SIMULATED); returns a Trace."""
    from .base_dynamic import run_base_dynamic
    from .mm_tracking import run_mm_tracking
    from .mobile_manipulator import run_mm_dynamic

    runners = {"base_kinematic": run_base_kinematic, "base_dynamic": run_base_dynamic, "mm_dynamic": run_mm_dynamic,
               "mm_tracking": run_mm_tracking}
    return runners[scenario.kind](scenario)
