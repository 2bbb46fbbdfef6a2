"""The mobile manipulator's end effector following a 3-D reference (thesis sections 7.3 and 8.5).

At every control step (period dt, torques held while RK4 integrates the plant):

1. redundancy resolution turns the end-effector reference into the five rates
   nu_ref (:mod:`mmlab.control.resolved_rate`), closed on the end-effector
   position; with ``base_channels: backstepping`` (sources.html#variant-b) the
   base's share is integrated into a reference pose that Kanayama's law (7.7)
   tracks;
2. the channel references are integrated, ``zeta_ref = int nu_ref dt`` with
   zeta = [distance driven, heading, q1, q2, q3], and nu_ref_dot is the backward
   difference of nu_ref through a first-order filter (time constant
   ``rate_filter``; sources.html#command-rate), so a
   reference with corners does not give the feed-forward impulses;
3. the five-channel surface ``s = Lambda (zeta_ref - zeta) + (nu_ref - nu)`` (7.36);
4. ``tau = Ebar^-1 (f_hat + K_s s + d_max s/(|s| + delta))`` with f_hat the CMAC's
   (10 inputs -> 5 outputs), none, or the exact model's
   ``f = Mbar (nu_ref_dot + Lambda e_dot) + hbar + Fbar + Mbar_dot s / 2``;
   the CMAC adapts with s.

The plant is the reduced model (eq. 5.53) of the real robot (``plant``
section), with friction and sinusoidal disturbances on the actuators (each its own
amplitude and phase, one frequency).
"""
from __future__ import annotations

import math

import numpy as np

from ..control.cmac import Cmac, thesis_config
from ..control.resolved_rate import pseudo_inverse_rates, split_rates
from ..control.sliding_mode import sliding_mode_force, sliding_surface
from ..model import actuation, dynamics
from ..model.arm import manipulability_max
from ..scenarios.fields import Problem
from .ee_reference import ee_reference
from .reference import time_grid
from ._kernel import (backstepping_floats, forward_floats, manipulability_and_gradient, reduced_actuator_torques,
                      reduced_floats, reduced_friction, rk4_step_floats, sinusoid_floats, task_kinematics_floats)
from .plant import disturbance_channels, plant_params, robot_params, without_disturbance
from .assumptions import boundary_layer_warning, discrete_loop_warnings, robust_slope
from .pretraining import pretrained
from .trace import Trace

CHANNELS = ("distance", "heading", "q1", "q2", "q3")
Q_NAMES = ("x", "y", "theta", "q1", "q2", "q3")
ACTUATORS = ("tau_R", "tau_L", "tau1", "tau2", "tau3")  # the disturbance section's channels, in the order of tau
NORM_PERIOD = 0.25  # s: how often the trace samples the CMAC's weight norm (2 MB of weights)
PRETRAINING_PAIRS = 1000


def make_mm_cmac(spec):
    """The MM's CMAC (10 inputs -> 5 outputs) from the scenario's cmac section."""
    r = spec["input_range"]
    high = [r["speed"], r["yaw_rate"], r["joint_rate"], r["joint_rate"], r["joint_rate"]]
    if spec["inputs"] == "reference_rates_and_arm_angles":
        high += [math.pi, math.pi] + [r["joint_acceleration"]] * 3
    else:
        high += [r["acceleration"], r["yaw_acceleration"]] + [r["joint_acceleration"]] * 3
    return Cmac(thesis_config(10, 5, spec["hash_size"], [-h for h in high], high, layers=spec["layers"],
                              divisions=spec["divisions"], learning_rate=spec["learning_rate"], decay=spec["decay"],
                              field=spec["field"], normalised=spec["normalised"], seed=spec["seed"]))


def _cmac_input(spec, nu_ref, nu_ref_rate, q):
    if spec["inputs"] == "reference_rates_and_arm_angles":
        return list(nu_ref) + [q[4], q[5]] + list(nu_ref_rate[2:])
    return list(nu_ref) + list(nu_ref_rate)


def unknown_dynamics_floats(q, nu, nu_ref_rate, rate_error, s, slope, params, epsilon=1e-6):
    """f = Mbar (nu_ref_dot + Lambda e_dot) + hbar + Fbar + Mbar_dot s / 2 at one state (Mbar_dot by central
    differences along qdot = S nu)."""
    mbar, hbar = reduced_floats(q, nu, params)
    qdot = (0.0, 0.0, nu[1], nu[2], nu[3], nu[4])  # Mbar depends on the arm angles only
    ahead = [a + epsilon * b for a, b in zip(q, qdot)]
    behind = [a - epsilon * b for a, b in zip(q, qdot)]
    m_ahead, _ = reduced_floats(ahead, nu, params)
    m_behind, _ = reduced_floats(behind, nu, params)
    fric = reduced_friction(nu, params)
    f = []
    for i in range(5):
        acc = sum(mbar[i][j] * (nu_ref_rate[j] + slope[j] * rate_error[j]) for j in range(5))
        mdot_s = sum((m_ahead[i][j] - m_behind[i][j]) / (2.0 * epsilon) * s[j] for j in range(5))
        f.append(acc + hbar[i] + fric[i] + 0.5 * mdot_s)
    return f


class _Controller(object):
    """Redundancy resolution plus the five-channel sliding-mode law, with its state."""

    def __init__(self, spec, nominal, plant, dt, q0, cmac=None):
        self.spec, self.nominal, self.plant, self.dt, self.cmac = spec, nominal, plant, dt, cmac
        self.slope = [spec["slope"][k] for k in CHANNELS]
        self.ks = [spec["feedback_gain"][k] for k in CHANNELS]
        self.zeta_ref = [0.0, q0[2], q0[3], q0[4], q0[5]]
        self.previous_nu_ref = None
        self.nu_ref_rate = [0.0] * 5
        self.base_pose_ref = [q0[0], q0[1], q0[2]]
        self.w_max = manipulability_max(nominal.l2, nominal.l3)[0]
        self.limits = (spec["torque_limit"]["tracks"],) * 2 + (spec["torque_limit"]["joints"],) * 3
        self.online = cmac is not None and spec["cmac"]["online"]

    def reference_rates(self, q, ee_ref, ee_ref_velocity):
        """nu_ref from the end-effector reference; also x_e, w and mu."""
        spec = self.spec
        ee, jac = task_kinematics_floats(q, self.nominal)
        gain = spec["ee_gain"]
        # the correction per axis is held to max_ee_speed: an unreachable height asks for the most the arm
        # may do, and leaves the horizontal motion alone (thesis Case II, claim C14)
        limit = spec["max_ee_speed"]
        wanted = [ee_ref_velocity[i] + min(max(gain * (ee_ref[i] - ee[i]), -limit), limit) for i in range(3)]
        w, gradient = manipulability_and_gradient(q[4], q[5], self.nominal)
        share = min(w / self.w_max, 1.0)
        if spec["redundancy"] == "manipulability_split":
            nu_ref = split_rates(q, jac, wanted, share, spec["damping"], self.nominal.arm_offset)
        else:
            nu_ref = pseudo_inverse_rates(jac, wanted, spec["damping"], spec["null_gain"], gradient)
        if spec["base_channels"] == "backstepping":  # Variant B: the base tracks its share as a pose
            gains = tuple(spec["gains"][k] for k in ("K1", "K2", "K3"))
            _, command, _ = backstepping_floats(q[:3], nu_ref[:2], self.base_pose_ref, nu_ref[:2], (0.0, 0.0), gains)
            theta_r = self.base_pose_ref[2]
            self.base_pose_ref = [self.base_pose_ref[0] + self.dt * nu_ref[0] * math.cos(theta_r),
                                  self.base_pose_ref[1] + self.dt * nu_ref[0] * math.sin(theta_r),
                                  theta_r + self.dt * nu_ref[1]]
            nu_ref = tuple(command) + tuple(nu_ref[2:])
        return nu_ref, ee, w, share

    def step(self, q, nu, distance, ee_ref, ee_ref_velocity):
        """Torques (5,) and what the trace records."""
        spec = self.spec
        nu_ref, ee, w, share = self.reference_rates(q, ee_ref, ee_ref_velocity)
        dt = self.dt
        if self.previous_nu_ref is not None:  # a first-order filter on the difference quotient
            blend = dt / (spec["rate_filter"] + dt)
            self.nu_ref_rate = [r + blend * ((a - b) / dt - r)
                                for r, a, b in zip(self.nu_ref_rate, nu_ref, self.previous_nu_ref)]
        self.previous_nu_ref = nu_ref
        nu_ref_rate = self.nu_ref_rate
        zeta = (distance, q[2], q[3], q[4], q[5])
        error = [r - z for r, z in zip(self.zeta_ref, zeta)]
        rate_error = [r - v for r, v in zip(nu_ref, nu)]
        s = sliding_surface(error, rate_error, self.slope)
        clipped = False
        if spec["feedforward"] == "cmac":
            active = self.cmac.activate(_cmac_input(spec["cmac"], nu_ref, nu_ref_rate, q))
            rows = self.cmac.active_rows(active)
            feedforward = self.cmac.output(active, rows).tolist()
            clipped = any(active.clipped)
        elif spec["feedforward"] == "exact_model":
            feedforward = unknown_dynamics_floats(q, nu, nu_ref_rate, rate_error, s, self.slope, self.plant)
        else:
            feedforward = [0.0] * 5
        force, feedback = sliding_mode_force(feedforward, s, self.ks, spec["d_max"], spec["boundary_layer"])
        if self.online:
            self.cmac.adapt(active, s, rows)
        self.zeta_ref = [z + dt * r for z, r in zip(self.zeta_ref, nu_ref)]
        raw = reduced_actuator_torques(force, self.nominal)
        tau = [min(max(x, -limit), limit) for x, limit in zip(raw, self.limits)]
        saturated = any(a != b for a, b in zip(tau, raw))
        return tau, (ee, nu_ref, nu_ref_rate, error, rate_error, s, feedforward, feedback, w, share, saturated,
                     clipped)


def _plant_rate(plant, disturbance):
    """The real robot's state rate ``rate(t, x, tau)`` (x = [q (6), nu (5), distance driven]) with the scenario's
    disturbance section's sinusoids added to the actuator torques (:func:`mmlab.sim._kernel.sinusoid_floats`)."""
    torques = sinusoid_floats(*disturbance_channels(disturbance, ACTUATORS))
    sin, cos = math.sin, math.cos

    def rate(t, x, tau):
        q, nu = x[:6], x[6:11]
        if torques is None:
            drive = tau
        else:
            d = torques(t)
            drive = (tau[0] + d[0], tau[1] + d[1], tau[2] + d[2], tau[3] + d[3], tau[4] + d[4])
        nudot = forward_floats(q, nu, drive, plant)
        theta = q[2]
        return [nu[0] * cos(theta), nu[0] * sin(theta), nu[1], nu[2], nu[3], nu[4]] + list(nudot) + [nu[0]]

    return rate


RECORD = ("state", "tau", "weight_norm", "ee", "nu_ref", "nu_ref_rate", "error", "rate_error", "s", "feedforward",
          "feedback", "manipulability", "mu", "saturated", "clipped")


def _simulate(values, nominal, plant, cmac, steps, dt, ee_ref, ee_ref_velocity, bound, disturbance):
    q0 = [values["initial"]["q"][k] for k in Q_NAMES]
    controller = _Controller(values["controller"], nominal, plant, dt, q0, cmac)
    rate = _plant_rate(plant, disturbance)
    state = q0 + [0.0] * 5 + [0.0]
    refs, ref_rates = ee_ref.tolist(), ee_ref_velocity.tolist()
    norm_every = max(1, int(round(NORM_PERIOD / dt)))
    norm = cmac.weight_norm() if cmac is not None else 0.0
    rows, reason = [], None
    for k in range(steps + 1):
        if not math.isfinite(sum(state)):  # a NaN or an infinity anywhere makes the sum non-finite
            reason = "the state became non-finite"
            break
        q, nu = state[:6], state[6:11]
        tau, record = controller.step(q, nu, state[11], refs[k], ref_rates[k])
        miss = math.sqrt(sum((a - b) ** 2 for a, b in zip(record[0], refs[k])))
        if miss > bound:
            reason = "the end-effector error {:.3g} m exceeded the bound of {:g} m".format(miss, bound)
            break
        if cmac is not None and k % norm_every == 0:
            norm = cmac.weight_norm()
        rows.append((list(state), tau, norm) + record)
        if k < steps:
            state = rk4_step_floats(rate, k * dt, state, dt, tau)
    if not rows:
        return None, reason or "the first step failed"
    return {name: np.array(column) for name, column in zip(RECORD, zip(*rows))}, reason


def _controller_params(values):
    return robot_params(values), plant_params(values)


def _pretrained_cmac(values, nominal, steps, dt, ee_ref, ee_ref_velocity, bound):
    """Offline NLMS on pairs recorded along a run of the nominal robot under its exact model (computed torque)."""
    spec = values["controller"]["cmac"]
    cmac = make_mm_cmac(spec)
    training = dict(values, controller=dict(values["controller"], feedforward="exact_model"))
    quiet = without_disturbance(values["disturbance"])
    recorded, _ = _simulate(training, nominal, nominal, None, steps, dt, ee_ref, ee_ref_velocity, bound, quiet)
    if recorded is None:
        return cmac, []
    stride = max(1, int(math.ceil(len(recorded["state"]) / float(PRETRAINING_PAIRS))))
    inputs = [_cmac_input(spec, a, b, s[:6]) for a, b, s in zip(recorded["nu_ref"][::stride],
                                                                   recorded["nu_ref_rate"][::stride],
                                                                   recorded["state"][::stride])]
    history = cmac.train_offline(np.array(inputs), recorded["feedforward"][::stride],
                                 epochs=spec["pretraining_epochs"], shuffle_seed=spec["seed"])
    return cmac, history


def preflight(scenario):
    """Chattering without a boundary layer, the sampled loop's stability at the start, the reference's reach."""
    values, warnings = scenario.values, []
    controller, ref = values["controller"], values["reference"]
    params = robot_params(values)
    warnings.append(boundary_layer_warning(controller))
    q0 = [values["initial"]["q"][k] for k in Q_NAMES]
    mbar, _ = reduced_floats(q0, [0.0] * 5, params)
    discrete_loop_warnings(controller["feedback_gain"], mbar, values["simulation"]["dt"], "controller.feedback_gain",
                           CHANNELS, warnings, robust_slope(controller))
    lowest = params.platform_height + params.l1 - params.l2 - params.l3
    top = params.platform_height + params.l1 + params.l2 + params.l3
    start = ref["start"]
    if start["z"] > top or start["z"] < lowest:
        warnings.append(Problem("reference.start.z", start["z"], (
            "out of the arm's vertical reach ({:.3f} to {:.3f} m with this robot): the end effector cannot get "
            "there, and the run shows how the controller copes (thesis Case II)").format(lowest, top)))
    return [w for w in warnings if w is not None]


def run(scenario):
    """Simulate an mm_tracking scenario; a Trace of what the chapter pages plot."""
    values = scenario.values
    sim = values["simulation"]
    dt, steps, t = time_grid(sim)
    ee_ref, ee_ref_velocity = ee_reference(values["reference"], t)
    nominal, plant = _controller_params(values)
    spec = values["controller"]
    cmac, pretraining = None, None
    if spec["feedforward"] == "cmac":
        if spec["cmac"]["pretraining"] == "nominal_model":
            cmac, pretraining = pretrained("mm_tracking", values, lambda: _pretrained_cmac(
                values, nominal, steps, dt, ee_ref, ee_ref_velocity, sim["error_bound"]))
        else:
            cmac = make_mm_cmac(spec["cmac"])
    recorded, reason = _simulate(values, nominal, plant, cmac, steps, dt, ee_ref, ee_ref_velocity,
                                 sim["error_bound"], values["disturbance"])
    if recorded is None:
        raise ValueError("the run could not take its first step: {}".format(reason))
    n = len(recorded["state"])
    q, nu = recorded["state"][:, :6], recorded["state"][:, 6:11]
    series = {"t": t[:n], "q": q, "nu": nu, "ee": recorded["ee"], "ee_ref": ee_ref[:n],
              "ee_error": ee_ref[:n] - recorded["ee"], "tau": recorded["tau"], "s": recorded["s"],
              "nu_ref": recorded["nu_ref"], "feedforward": recorded["feedforward"],
              "feedback": recorded["feedback"], "manipulability": recorded["manipulability"], "mu": recorded["mu"],
              "weight_norm": recorded["weight_norm"]}
    mbar, hbar, _ = dynamics.reduced_unchecked(q, nu, plant)
    slope = np.array([spec["slope"][k] for k in CHANNELS])
    mbar_rate = np.gradient(mbar, t[:n], axis=0) if n > 1 else np.zeros_like(mbar)
    friction = actuation.reduced_friction(nu, plant)
    s = recorded["s"]
    accel = recorded["nu_ref_rate"] + slope * recorded["rate_error"]
    series["f_true"] = (np.einsum("nij,nj->ni", mbar, accel) + hbar + friction
                        + 0.5 * np.einsum("nij,nj->ni", mbar_rate, s))
    series["lyapunov_surface"] = 0.5 * np.einsum("ni,nij,nj->n", s, mbar, s)
    names5 = [(k, "") for k in CHANNELS]
    columns = {
        "q": [(k, "rad" if k not in ("x", "y") else "m") for k in Q_NAMES],
        "nu": [("v", "m/s"), ("omega", "rad/s"), ("dq1", "rad/s"), ("dq2", "rad/s"), ("dq3", "rad/s")],
        "nu_ref": [("v_ref", "m/s"), ("omega_ref", "rad/s"), ("dq1_ref", "rad/s"), ("dq2_ref", "rad/s"),
                   ("dq3_ref", "rad/s")],
        "ee": [("x_e", "m"), ("y_e", "m"), ("z_e", "m")],
        "ee_ref": [("x_d", "m"), ("y_d", "m"), ("z_d", "m")],
        "ee_error": [("ex", "m"), ("ey", "m"), ("ez", "m")],
        "tau": [(k, "N m") for k in ("tau_R", "tau_L", "tau1", "tau2", "tau3")],
        "s": [("s_" + k, "") for k, _ in names5],
        "feedforward": [("ff_" + k, "N or N m") for k, _ in names5],
        "feedback": [("fb_" + k, "N or N m") for k, _ in names5],
        "f_true": [("f_" + k, "N or N m") for k, _ in names5],
    }
    status = {"diverged": reason is not None, "diverged_at": float(t[n]) if reason is not None and n < len(t)
              else None, "reason": reason}
    return Trace("mm_tracking", series, mm_tracking_metrics(series, status, recorded, spec, pretraining), status,
                 columns, params=nominal, cmac=cmac, warnings=preflight(scenario))


def joint_rate_roughness(rates):
    """RMS of the second difference of each joint rate over its RMS, the largest over the joints.

    About 0 for smooth rates; about 4 when a rate flips sign at every step (chattering, claim C12).
    """
    if len(rates) < 3:
        return 0.0
    second = np.sqrt(np.mean(np.diff(rates, 2, axis=0) ** 2, axis=0))
    size = np.sqrt(np.mean(rates ** 2, axis=0))
    return float(np.max(second / np.maximum(size, 1e-12)))


def mm_tracking_metrics(s, status, recorded, spec, pretraining):
    """End-effector errors (all, x-y, z; after the first tenth of the run too), torques, the CMAC, mu."""
    error = s["ee_error"]
    n = len(error)
    norm = np.linalg.norm(error, axis=-1)
    planar = np.linalg.norm(error[:, :2], axis=-1)
    vertical = np.abs(error[:, 2])
    late = slice(n // 10, None)
    metrics = {
        "ee_error_rms": float(np.sqrt(np.mean(norm ** 2))),
        "ee_error_max": float(np.max(norm)),
        "ee_error_final": float(norm[-1]),
        "ee_error_rms_after_transient": float(np.sqrt(np.mean(norm[late] ** 2))),
        "ee_error_xy_rms": float(np.sqrt(np.mean(planar ** 2))),
        "ee_error_z_rms": float(np.sqrt(np.mean(vertical ** 2))),
        "ee_error_z_max": float(np.max(vertical)),
        "torque_max": [float(v) for v in np.max(np.abs(s["tau"]), axis=0)],
        "saturated_share": float(np.mean(recorded["saturated"])),
        "manipulability_min": float(np.min(s["manipulability"])),
        "mu_mean": float(np.mean(s["mu"])),
        "diverged": bool(status["diverged"]),
        "diverged_at": status["diverged_at"],
        "duration_simulated": float(s["t"][-1]),
    }
    if metrics["saturated_share"] > 0.0:
        metrics["saturation_note"] = "the torque limits clipped {:.1f} % of the control steps".format(
            100.0 * metrics["saturated_share"])
    metrics["joint_rate_roughness"] = joint_rate_roughness(s["nu"][late, 2:])
    if metrics["joint_rate_roughness"] > 0.5:
        metrics["chattering_note"] = ("the joint rates alternate at the control rate (roughness {:.2f}): the loop "
                                      "chatters").format(metrics["joint_rate_roughness"])
    if spec["feedforward"] == "cmac":
        metrics.update({
            "cmac_clipped_share": float(np.mean(recorded["clipped"])),
            "cmac_weight_norm_final": float(s["weight_norm"][-1]),
            "cmac_weight_norm_max": float(np.max(s["weight_norm"])),
            "cmac_error_rms": float(np.sqrt(np.mean((s["f_true"] - s["feedforward"]) ** 2))),
            "cmac_pretraining_rms": [float(v) for v in pretraining] if pretraining else None,
        })
    return metrics
