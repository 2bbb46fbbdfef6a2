"""A ``base_kinematic`` run: the base with a kinematic plant, under Kanayama backstepping (thesis 7.1) or driven
open loop by constant sprocket rates (``controller.type: track_rates``, thesis eqs. 4.4-4.8).

Its file format is :mod:`mmlab.scenarios.base_kinematic`, its page :mod:`mmlab.viz.base_kinematic`.
"""
from __future__ import annotations

import math

import numpy as np

from ..control.backstepping import kanayama_command_unchecked, tracking_error_unchecked
from ..model.base import (body_velocity_from_track_rates, compose_pose, pose_rate_unchecked,
                          track_rates_from_body_velocity, turning_radius)
from .integrate import rk4_step
from .metrics import base_metrics
from .assumptions import speed_warning
from .reference import base_reference, time_grid
from .trace import Trace


def preflight(scenario):
    """The reference speed (or, open loop, the faster track's speed) against the thesis's 5 km/h assumption."""
    if scenario.values["controller"]["type"] == "track_rates":
        return _open_loop_preflight(scenario)
    ref = scenario.values["reference"]
    warning = speed_warning("reference.radius", ref["radius"], ref["radius"] * ref["angular_rate"],
                            "the reference speed radius x angular_rate is")
    return [warning] if warning else []


def run(scenario):
    """Simulate the base with a kinematic plant: Kanayama backstepping, or open loop (:func:`run_track_rates`).

    The command (v_c, omega_c) of eq. 7.7 is computed from the sampled pose at
    each step and held for the step (zero-order hold, period ``simulation.dt``)
    while RK4 integrates ``qdot = S(q) [v_c, omega_c]``.
    """
    values = scenario.values
    if values["controller"]["type"] == "track_rates":
        return run_track_rates(scenario)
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


# --- open loop: constant sprocket rates -------------------------------------------------------------

STRAIGHT = 1e-9  # the path's width across its own direction, relative to its length, below which it is straight
STILL = 1e-9  # m: a path shorter than this is a turn in place


def _open_loop_preflight(scenario):
    """The faster track's surface speed r max(|rate_right|, |rate_left|) against the 5 km/h assumption."""
    controller, robot = scenario.values["controller"], scenario.values["robot"]
    rates = (controller["rate_right"], controller["rate_left"])
    fastest = max(range(2), key=lambda k: abs(rates[k]))
    path = ("controller.rate_right", "controller.rate_left")[fastest]
    warning = speed_warning(path, rates[fastest], robot["wheel_radius"] * abs(rates[fastest]),
                            "the track speed wheel_radius x this rate is")
    return [warning] if warning else []


def fit_circle(points):
    """The circle through planar ``points`` (N, 2) by least squares: (shape, centre, radius, largest residual).

    shape is ``"still"`` (the points coincide: a turn in place; centre the point, radius 0), ``"straight"``
    (they lie on a line: centre None, radius inf) or ``"circle"``.  The fit uses the positions alone (not the
    heading nor the commanded velocities), so it measures the path the run drove.  The algebraic fit
    ``x^2 + y^2 + D x + E y + F = 0`` is solved on centred, scaled points (exact for points on a circle).
    """
    points = np.asarray(points, dtype=float)
    mean = points.mean(axis=0)
    local = points - mean
    size = float(np.max(np.hypot(local[:, 0], local[:, 1])))
    if size < STILL:
        return "still", mean, 0.0, size
    local = local / size
    spread = np.linalg.svd(local, compute_uv=False)
    if spread[-1] <= STRAIGHT * spread[0]:
        direction = np.linalg.svd(local)[2][0]
        across = local @ np.array([-direction[1], direction[0]])
        return "straight", None, math.inf, float(np.max(np.abs(across))) * size
    design = np.column_stack((local, np.ones(len(local))))
    solution = np.linalg.lstsq(design, -np.sum(local ** 2, axis=1), rcond=None)[0]
    centre_local = -0.5 * solution[:2]
    radius = math.sqrt(max(float(centre_local @ centre_local) - solution[2], 0.0))
    residual = float(np.max(np.abs(np.hypot(local[:, 0] - centre_local[0], local[:, 1] - centre_local[1]) - radius)))
    return "circle", mean + size * centre_local, radius * size, residual * size


def run_track_rates(scenario):
    """Drive the base open loop: both sprockets held at constant rates, no reference and no feedback.

    The rates give a constant body velocity ``(v, omega)`` (eqs. 4.5 and 4.8, corrected); RK4 integrates
    ``qdot = S(q) [v, omega]`` from the world origin, heading along +x, with the step ``simulation.dt``.  The
    metrics set what the run drove (a circle fitted to the positions alone) beside what the model predicts
    (:func:`mmlab.model.base.turning_radius`, the centre on the axle's line R to the left of the start).
    """
    values = scenario.values
    sim, robot, controller = values["simulation"], values["robot"], values["controller"]
    dt, steps, t = time_grid(sim)
    rates = np.array([controller["rate_right"], controller["rate_left"]])
    command = body_velocity_from_track_rates(rates, robot["wheel_radius"], robot["track_width"])
    pose = np.zeros(3)
    poses = np.empty((steps + 1, 3))
    for k in range(steps + 1):
        poses[k] = pose
        if k < steps:
            pose = rk4_step(lambda _t, q: pose_rate_unchecked(q, command), t[k], pose, dt)
    series = {
        "t": t,
        "pose": poses,
        "command": np.tile(command, (steps + 1, 1)),
        "track_rates": np.tile(rates, (steps + 1, 1)),
    }
    columns = {
        "pose": [("x", "m"), ("y", "m"), ("theta", "rad")],
        "command": [("v", "m/s"), ("omega", "rad/s")],
        "track_rates": [("rate_right", "rad/s"), ("rate_left", "rad/s")],
    }
    predicted = turning_radius(rates[0], rates[1], robot["track_width"])
    shape, centre, radius, residual = fit_circle(poses[:, :2])
    if not np.any(rates):
        shape, centre, radius = "at rest", None, math.inf  # no path: nothing to fit
    if shape == "circle":  # the side of the start's heading the centre lies on gives the sign
        side = float(centre[1])  # the start pose is the origin heading along +x: its left is +y
        radius = math.copysign(radius, side)
    metrics = {
        "v": float(command[0]),
        "omega": float(command[1]),
        "turning_radius_predicted": predicted if math.isfinite(predicted) else None,
        "centre_x_predicted": 0.0 if math.isfinite(predicted) else None,
        "centre_y_predicted": predicted if math.isfinite(predicted) else None,
        "path_shape": shape,
        "turning_radius_measured": radius if math.isfinite(radius) else None,
        "centre_x_measured": float(centre[0]) if centre is not None else None,
        "centre_y_measured": float(centre[1]) if centre is not None else None,
        "path_fit_residual": residual,
        "heading_final": float(poses[-1, 2]),
        "distance_driven": float(np.sum(np.hypot(*np.diff(poses[:, :2], axis=0).T))),
        "diverged": False,
        "diverged_at": None,
        "duration_simulated": float(t[-1]),
    }
    status = {"diverged": False, "diverged_at": None, "reason": None}
    return Trace("base_kinematic", series, metrics, status, columns, warnings=preflight(scenario))
