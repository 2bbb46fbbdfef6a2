"""Closed-loop runs of the tracked base with its dynamics (thesis sections 7.2 and 8.3).

The plant is the locked-arm base (:func:`mmlab.sim._kernel.locked_base`), with the
scenario's real parameters (``plant`` section), sprocket friction and the
sinusoidal disturbance torques (each sprocket's own amplitude and phase, one
frequency).  At every control step (period dt, torques held) the controller

1. takes the pose error e (7.6) and the backstepping command v_c (7.7), and its
   analytic rate v_c_dot;
2. forms the velocity error e_dot = v_c - nu and the surface s (7.12, sources.html#surface-reading);
3. asks the feed-forward for f_hat (the CMAC at x = [v_c, omega_c, vdot_c,
   omegadot_c], sources.html#cmac-inputs; none; or the real robot's f);
4. applies tau = Ebar^-1 (f_hat + K_s s + d_max s/(|s| + delta)), clipped to
   the torque limit, and adapts the CMAC with s (7.26, e-modification).

The kinematic-only baseline replaces 2-4 by a PD loop on the velocity error.
Everything is in floats: these loops run thousands of steps in the page.
"""
from __future__ import annotations

import math

import numpy as np

from ..control.backstepping import kanayama_lyapunov, wrap_angle
from ..control.cmac import Cmac, thesis_config
from ..control.sliding_mode import lyapunov_surface, sliding_mode_force, sliding_surface
from ..model.base import compose_pose
from ..scenarios.fields import Problem
from .reference import base_reference, time_grid
from .metrics import base_metrics
from .plant import disturbance_channels, locked_base_model, robot_params, without_disturbance
from .assumptions import boundary_layer_warning, discrete_loop_warnings, robust_slope, speed_warning
from ._kernel import backstepping_floats, base_bias, base_friction, closed_form_rate, rk4_step_floats, sprocket_torques
from .pretraining import pretrained
from .trace import Trace

CMAC_INPUTS = ("v_c", "omega_c", "vdot_c", "omegadot_c")
SPROCKETS = ("tau_R", "tau_L")  # the disturbance section's channels, in the order of tau
NORM_PERIOD = 0.1  # s: how often the trace samples the CMAC's weight norm
PRETRAINING_PAIRS = 1000  # recorded pairs used for offline training, at most


def make_base_cmac(spec):
    """The base's CMAC (4 inputs -> 2 outputs) from the scenario's cmac section."""
    ranges = spec["input_range"]
    high = (ranges["speed"], ranges["yaw_rate"], ranges["acceleration"], ranges["yaw_acceleration"])
    return Cmac(thesis_config(4, 2, spec["hash_size"], [-h for h in high], high, layers=spec["layers"],
                              divisions=spec["divisions"], learning_rate=spec["learning_rate"], decay=spec["decay"],
                              field=spec["field"], normalised=spec["normalised"], seed=spec["seed"]))


def unknown_dynamics(model, nu, command_rate, velocity_error, slope):
    """f = Mbar (v_c_dot + Lambda e_dot) + hbar(nu) + Fbar(nu) for the base (Mbar constant: no Mbar_dot term)."""
    (m00, m01), (m10, m11) = model.mass_matrix
    a0 = command_rate[0] + slope[0] * velocity_error[0]
    a1 = command_rate[1] + slope[1] * velocity_error[1]
    h = base_bias(model, nu[0], nu[1])
    f = base_friction(model, nu[0], nu[1])
    return [m00 * a0 + m01 * a1 + h[0] + f[0], m10 * a0 + m11 * a1 + h[1] + f[1]]


class _Controller(object):
    """The scenario's controller with its state (velocity-error integral, CMAC weights)."""

    def __init__(self, spec, nominal, plant, dt, cmac=None):
        self.spec, self.nominal, self.plant, self.dt = spec, nominal, plant, dt
        self.gains = tuple(spec["gains"][k] for k in ("K1", "K2", "K3"))
        self.kind = spec["type"]
        self.limit = spec["torque_limit"]
        self.integral = [0.0, 0.0]
        self.previous_error = None
        self.slope = (0.0, 0.0)
        if self.kind == "sliding_mode":
            self.surface = spec["surface"]
            if self.surface == "integral":
                self.slope = tuple(spec["slope"][k] for k in ("v", "omega"))
            self.ks = [spec["feedback_gain"][k] for k in ("v", "omega")]
            self.feedforward = spec["feedforward"]
            self.cmac = cmac
            self.online = bool(spec["cmac"]["online"]) if cmac is not None else False
        else:
            self.kp = [spec["kp"][k] for k in ("v", "omega")]
            self.kd = [spec["kd"][k] for k in ("v", "omega")]

    def step(self, pose, nu, ref_pose, ref_velocity, ref_acceleration):
        """Torques [tau_R, tau_L] and what the trace records, for the sampled pose and velocity."""
        error, command, command_rate = backstepping_floats(pose, nu, ref_pose, ref_velocity, ref_acceleration,
                                                           self.gains)
        velocity_error = (command[0] - nu[0], command[1] - nu[1])
        clipped = False
        if self.kind == "sliding_mode":
            s = sliding_surface(self.integral, velocity_error, self.slope, self.surface)
            if self.feedforward == "cmac":
                active = self.cmac.activate((command[0], command[1], command_rate[0], command_rate[1]))
                rows = self.cmac.active_rows(active)
                feedforward = self.cmac.output(active, rows).tolist()
                clipped = any(active.clipped)
            elif self.feedforward == "exact_model":
                feedforward = unknown_dynamics(self.plant, nu, command_rate, velocity_error, self.slope)
            else:
                feedforward = [0.0, 0.0]
            force, feedback = sliding_mode_force(feedforward, s, self.ks, self.spec["d_max"],
                                                 self.spec["boundary_layer"])
            if self.feedforward == "cmac" and self.online:
                self.cmac.adapt(active, s, rows)
        else:
            s = list(velocity_error)
            rate = (0.0, 0.0) if self.previous_error is None else (
                (velocity_error[0] - self.previous_error[0]) / self.dt,
                (velocity_error[1] - self.previous_error[1]) / self.dt)
            feedback = [self.kp[0] * velocity_error[0] + self.kd[0] * rate[0],
                        self.kp[1] * velocity_error[1] + self.kd[1] * rate[1]]
            feedforward = [0.0, 0.0]
            force = feedback
        self.previous_error = velocity_error
        self.integral = [self.integral[0] + velocity_error[0] * self.dt, self.integral[1] + velocity_error[1] * self.dt]
        raw = sprocket_torques(self.nominal, force[0], force[1])
        limit = self.limit
        tau = (min(max(raw[0], -limit), limit), min(max(raw[1], -limit), limit))
        saturated = tau[0] != raw[0] or tau[1] != raw[1]
        return tau, (error, command, command_rate, s, feedforward, feedback, velocity_error, saturated, clipped)


def _simulate(values, nominal, plant, cmac, steps, dt, ref, bound):
    """One closed-loop run; returns the recorded arrays and the stop reason (or None)."""
    controller = _Controller(values["controller"], nominal, plant, dt, cmac)
    rate = closed_form_rate(plant, *disturbance_channels(values["disturbance"], SPROCKETS))
    offset = values["initial_offset"]
    start = compose_pose(ref.pose[0], [offset["along"], offset["lateral"], offset["heading"]])
    state = [float(start[0]), float(start[1]), float(start[2]), 0.0, 0.0]
    ref_pose, ref_velocity, ref_acceleration = ref.pose.tolist(), ref.velocity.tolist(), ref.acceleration.tolist()
    rows = []
    reason = None
    finite = math.isfinite
    # ||W|| sums the whole memory: sample it every 0.1 s of simulated time and hold it between
    norm_every = max(1, int(round(NORM_PERIOD / dt)))
    norm = cmac.weight_norm() if cmac is not None else 0.0
    for k in range(steps + 1):
        if not all(finite(x) for x in state):
            reason = "the state became non-finite"
            break
        pose, nu = state[:3], state[3:]
        tau, record = controller.step(pose, nu, ref_pose[k], ref_velocity[k], ref_acceleration[k])
        distance = math.hypot(record[0][0], record[0][1])
        if distance > bound:
            reason = "the position error {:.3g} m exceeded the bound of {:g} m".format(distance, bound)
            break
        f_true = unknown_dynamics(plant, nu, record[2], record[6], controller.slope)
        if cmac is not None and k % norm_every == 0:
            norm = cmac.weight_norm()
        rows.append((state, tau, f_true, norm) + record)
        if k < steps:
            state = rk4_step_floats(rate, k * dt, state, dt, tau)
    columns = ("state", "tau", "f_true", "weight_norm", "error", "command", "command_rate", "s", "feedforward",
               "feedback", "velocity_error", "saturated", "clipped")
    if not rows:
        widths = {"state": 5, "error": 3, "weight_norm": None, "saturated": None, "clipped": None}
        return {name: np.zeros((0,) if widths.get(name, 2) is None else (0, widths.get(name, 2)))
                for name in columns}, reason
    recorded = {name: np.array(column) for name, column in zip(columns, zip(*rows))}
    return recorded, reason


def preflight(scenario):
    """The sampled loops' stability, chattering without a boundary layer, the reference's top speed
    against 5 km/h and against the CMAC's input range."""
    values, warnings = scenario.values, []
    controller = values["controller"]
    base = locked_base_model(values, nominal=True)
    for key in ("feedback_gain", "kp"):
        if key in controller:
            discrete_loop_warnings(controller[key], base.mass_matrix, values["simulation"]["dt"], "controller." + key,
                                   ("v", "omega"), warnings, robust_slope(controller) if key == "feedback_gain" else 0.0)
    if controller["type"] == "sliding_mode":
        warnings.append(boundary_layer_warning(controller))
    speed = reference_top_speed(values)
    warnings.append(speed_warning("reference.type", values["reference"]["type"], speed, "the reference reaches"))
    cmac = controller.get("cmac")
    if cmac and speed > cmac["input_range"]["speed"]:
        warnings.append(Problem("controller.cmac.input_range.speed", cmac["input_range"]["speed"], (
            "the reference speed reaches {:.3f} m/s: commanded speeds beyond the range are clipped "
            "(the trace reports the share)").format(speed)))
    return [w for w in warnings if w is not None]


def reference_top_speed(values):
    ref, duration = values["reference"], values["simulation"]["duration"]
    if ref["type"] == "circle":
        return ref["radius"] * ref["angular_rate"]
    phi = ref["angle_rate"] * duration
    return ref["pitch"] * ref["angle_rate"] * math.sqrt(1.0 + phi * phi)


def _pretrained_cmac(values, nominal, steps, dt, ref, bound):
    """A CMAC trained offline (NLMS) on pairs recorded along a run of the nominal robot under sliding mode alone.

    The targets are the nominal robot's f at each recorded sample: what the controller's designer can
    compute before meeting the real robot.  Returns (cmac, RMS error per epoch).
    """
    spec = values["controller"]["cmac"]
    cmac = make_base_cmac(spec)
    training = dict(values, controller=dict(values["controller"], feedforward="none"),
                    disturbance=without_disturbance(values["disturbance"]))
    recorded, _ = _simulate(training, nominal, nominal, None, steps, dt, ref, bound)
    # neighbouring samples are nearly the same pair: keep at most PRETRAINING_PAIRS, evenly spaced
    keep = slice(None, None, max(1, int(math.ceil(len(recorded["command"]) / float(PRETRAINING_PAIRS)))))
    inputs = np.column_stack((recorded["command"], recorded["command_rate"]))[keep]
    history = cmac.train_offline(inputs, recorded["f_true"][keep], epochs=spec["pretraining_epochs"],
                                 shuffle_seed=spec["seed"])
    return cmac, history


def run(scenario):
    """Simulate a base_dynamic scenario; a Trace with the signals the chapter pages plot."""
    values = scenario.values
    sim = values["simulation"]
    dt, steps, t = time_grid(sim)
    ref = base_reference(values["reference"], t)
    nominal, plant = locked_base_model(values, nominal=True), locked_base_model(values, nominal=False)
    controller = values["controller"]
    cmac, pretraining = None, None
    if controller["type"] == "sliding_mode" and controller["feedforward"] == "cmac":
        if controller["cmac"]["pretraining"] == "nominal_model":
            cmac, pretraining = pretrained("base_dynamic", values, lambda: _pretrained_cmac(
                values, nominal, steps, dt, ref, sim["error_bound"]))
        else:
            cmac = make_base_cmac(controller["cmac"])
    recorded, reason = _simulate(values, nominal, plant, cmac, steps, dt, ref, sim["error_bound"])
    n = len(recorded["state"])
    state = recorded["state"]
    pose = state[:, :3]
    world_error = ref.pose[:n] - pose
    world_error[:, 2] = wrap_angle(world_error[:, 2])
    s = recorded["s"]
    mass = plant.mass_matrix
    series = {
        "t": t[:n], "pose": pose, "nu": state[:, 3:], "reference_pose": ref.pose[:n],
        "reference_velocity": ref.velocity[:n], "error": recorded["error"], "world_error": world_error,
        "command": recorded["command"], "command_rate": recorded["command_rate"], "s": s, "tau": recorded["tau"],
        "feedforward": recorded["feedforward"], "feedback": recorded["feedback"], "f_true": recorded["f_true"],
        "lyapunov_surface": np.array([lyapunov_surface(row, mass) for row in s]),
        "lyapunov_kinematic": kanayama_lyapunov(recorded["error"], tuple(controller["gains"][k] for k in ("K1", "K2", "K3"))),
        "weight_norm": recorded["weight_norm"],
    }
    columns = {
        "pose": [("x", "m"), ("y", "m"), ("theta", "rad")],
        "nu": [("v", "m/s"), ("omega", "rad/s")],
        "reference_pose": [("x_r", "m"), ("y_r", "m"), ("theta_r", "rad")],
        "reference_velocity": [("v_r", "m/s"), ("omega_r", "rad/s")],
        "error": [("e1", "m"), ("e2", "m"), ("e3", "rad")],
        "world_error": [("e_x", "m"), ("e_y", "m"), ("e_theta", "rad")],
        "command": [("v_c", "m/s"), ("omega_c", "rad/s")],
        "command_rate": [("vdot_c", "m/s^2"), ("omegadot_c", "rad/s^2")],
        "s": [("s_v", "m/s"), ("s_omega", "rad/s")],
        "tau": [("tau_R", "N m"), ("tau_L", "N m")],
        "feedforward": [("ff_force", "N"), ("ff_moment", "N m")],
        "feedback": [("fb_force", "N"), ("fb_moment", "N m")],
        "f_true": [("f_force", "N"), ("f_moment", "N m")],
    }
    status = {"diverged": reason is not None, "diverged_at": float(t[n]) if reason is not None else None,
              "reason": reason}
    metrics = base_metrics(series["t"], series["error"], status)
    metrics.update(_controller_metrics(series, recorded, values, pretraining))
    return Trace("base_dynamic", series, metrics, status, columns, params=robot_params(values), cmac=cmac,
                 warnings=preflight(scenario))


def lap_errors(t, position_error, angular_rate):
    """RMS position error [m] of each full lap of a circle (lap time 2 pi / |angular_rate|)."""
    lap = 2.0 * math.pi / abs(angular_rate)
    count = int(t[-1] // lap + 1e-9) if len(t) else 0
    out = []
    for i in range(count):
        inside = (t >= i * lap) & (t < (i + 1) * lap)
        out.append(float(np.sqrt(np.mean(position_error[inside] ** 2))))
    return out


def _controller_metrics(series, recorded, values, pretraining):
    """What the controller did: torques, saturation, the CMAC's share and clipping, the surface and laps."""
    n = len(series["t"])
    tau = series["tau"]
    metrics = {
        "torque_max": float(np.max(np.abs(tau))) if n else None,
        "saturated_share": float(np.mean(recorded["saturated"])) if n else 0.0,
        "surface_rms": float(np.sqrt(np.mean(np.sum(series["s"] ** 2, axis=-1)))) if n else None,
        "heading_error_max": float(np.max(np.abs(series["error"][:, 2]))) if n else None,
        "world_error_max": [float(v) for v in np.max(np.abs(series["world_error"]), axis=0)] if n else None,
    }
    if metrics["saturated_share"] > 0.0:
        metrics["saturation_note"] = "the torque limit clipped {:.1f} % of the control steps".format(
            100.0 * metrics["saturated_share"])
    controller = values["controller"]
    if controller["type"] == "sliding_mode" and controller["feedforward"] == "cmac":
        metrics.update({
            "cmac_clipped_share": float(np.mean(recorded["clipped"])) if n else 0.0,
            "cmac_weight_norm_final": float(series["weight_norm"][-1]) if n else 0.0,
            "cmac_weight_norm_max": float(np.max(series["weight_norm"])) if n else 0.0,
            "cmac_error_rms": float(np.sqrt(np.mean((series["f_true"] - series["feedforward"]) ** 2))) if n else None,
            "cmac_pretraining_rms": [float(v) for v in pretraining] if pretraining else None,
        })
    if values["reference"]["type"] == "circle" and n:
        position = np.hypot(series["error"][:, 0], series["error"][:, 1])
        metrics["lap_error_rms"] = lap_errors(series["t"], position, values["reference"]["angular_rate"])
    return metrics
