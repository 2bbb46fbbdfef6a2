"""Closed-loop (or open-loop) runs of the mobile manipulator's dynamics.

The state is ``[q (6), nu (5), s (1)]``: configuration, reduced velocities, and
the distance s the base has driven (ds/dt = v, for the PD law's coordinates).
The controller is sampled once per step and held (zero-order hold) while RK4
integrates the reduced model (eq. 5.53).  The constrained model (eq. 5.45,
state ``[q, qdot]``) can be integrated beside it from the same start, so the
two can be compared.
"""
from __future__ import annotations

import math

import numpy as np

from ..control.joint_pd import pd_gravity_torques
from ..control.open_loop import torque_profile
from ..model import actuation, dynamics
from ..model.kinematics import ee_position_unchecked, mobile_geometry_unchecked
from ._kernel import forward_floats, reduced_floats
from .integrate import rk4_step
from .plant import robot_params
from .trace import Trace

Q_NAMES = ("x", "y", "theta", "q1", "q2", "q3")
NU_NAMES = ("v", "omega", "dq1", "dq2", "dq3")
TAU_NAMES = ("tau_R", "tau_L", "tau1", "tau2", "tau3")
ZETA_NAMES = ("distance", "heading", "q1", "q2", "q3")


def make_controller(spec, params):
    """The controller of a scenario as a function (t, q, nu, s) -> tau (5,)."""
    if spec["type"] == "open_loop":
        amplitude = np.array([spec["amplitude"][k] for k in TAU_NAMES])
        profile, start = spec["profile"], spec.get("start", 0.0)
        duration, frequency = spec.get("duration", 0.0), spec.get("frequency", 0.0)
        return lambda t, q, nu, s: torque_profile(t, profile, amplitude, start, duration, frequency)
    setpoint = np.array([spec["setpoint"][k] for k in ZETA_NAMES])
    kp = np.array([spec["kp"][k] for k in ZETA_NAMES])
    kd = np.array([spec["kd"][k] for k in ZETA_NAMES])
    ebar_inverse = np.linalg.inv(actuation.reduced_input_matrix(params))
    compensate = spec["gravity_compensation"]
    zero = np.zeros(5)

    def pd(t, q, nu, s):
        gravity = np.array(reduced_floats(q, zero, params)[1]) if compensate else zero
        zeta = np.array([s, q[2], q[3], q[4], q[5]])
        return pd_gravity_torques(zeta, nu, setpoint, kp, kd, gravity, ebar_inverse)

    return pd


def _reduced_rate(params, tau):
    def rate(_t, x):
        q, nu = x[:6], x[6:11]
        theta = q[2]
        out = np.empty(12)
        out[0], out[1] = nu[0] * math.cos(theta), nu[0] * math.sin(theta)
        out[2:6] = nu[1:]
        out[6:11] = forward_floats(q, nu, tau, params)
        out[11] = nu[0]
        return out
    return rate


def _constrained_rate(params, tau):
    def rate(_t, x):
        qddot, _ = dynamics.constrained_accelerations_unchecked(x[:6], x[6:12], tau, params)
        out = np.empty(13)
        out[:6] = x[6:12]
        out[6:12] = qddot
        out[12] = x[6] * math.cos(x[2]) + x[7] * math.sin(x[2])  # forward speed
        return out
    return rate


def _integrate(model, params, controller, state, dt, steps, bound):
    """Integrate one model; returns (states (n, k), torques (n, 5), reason or None)."""
    rate_of = _reduced_rate if model == "reduced" else _constrained_rate
    width = len(state)
    states = np.empty((steps + 1, width))
    torques = np.empty((steps + 1, 5))
    reason = None
    last = steps
    for k in range(steps + 1):
        if not np.all(np.isfinite(state)):
            reason = "the state became non-finite"
        else:
            speed = np.max(np.abs(state[6:11] if model == "reduced" else state[6:12]))
            if speed > bound:
                reason = "a velocity reached {:.3g}, beyond the bound of {:g}".format(speed, bound)
        if reason:
            last = k - 1
            break
        t = k * dt
        if model == "reduced":
            q, nu, s = state[:6], state[6:11], state[11]
        else:
            q, qdot, s = state[:6], state[6:12], state[12]
            nu = np.array([qdot[0] * math.cos(q[2]) + qdot[1] * math.sin(q[2]), qdot[2], qdot[3], qdot[4], qdot[5]])
        tau = controller(t, q, nu, s)
        states[k], torques[k] = state, tau
        if k < steps:
            state = rk4_step(rate_of(params, tau), t, state, dt)
    return states[:last + 1], torques[:last + 1], reason


def _energy_terms(params, q, nu, tau, dt):
    """Kinetic and potential energy, and the work done by the actuators and lost to friction (trapezoid rule)."""
    mbar, _, _ = dynamics.reduced_unchecked(q, nu, params)
    kinetic = 0.5 * np.einsum("ti,tij,tj->t", nu, mbar, nu)
    potential = dynamics.potential_energy(q, params)
    rates = actuation.actuator_rates(nu, params)
    mean_rates = 0.5 * (rates[1:] + rates[:-1])
    # the torque is held over each step, so the work of step k is tau_k . (mean rate) dt
    work_in = np.concatenate(([0.0], np.cumsum(np.sum(tau[:-1] * mean_rates, axis=-1) * dt)))
    power_loss = np.sum(actuation.actuator_friction(rates, params) * rates, axis=-1)
    work_lost = np.concatenate(([0.0], np.cumsum(0.5 * (power_loss[1:] + power_loss[:-1]) * dt)))
    return kinetic, potential, work_in, work_lost


def preflight(scenario):
    """No modelling assumption to check before an mm_dynamic run (its energy balance is checked after)."""
    return []


def run(scenario):
    """Simulate the mobile manipulator under the scenario's torques; a Trace for plots and metrics."""
    values = scenario.values
    params = robot_params(values, scenario.provenance)
    sim = values["simulation"]
    dt, steps = sim["dt"], int(round(sim["duration"] / sim["dt"]))
    q0 = np.array([values["initial"]["q"][k] for k in Q_NAMES])
    nu0 = np.array([values["initial"]["nu"][k] for k in NU_NAMES])
    if not params.has_arm:
        nu0[2:] = 0.0  # a massless arm has no dynamics: it is held still
    model = sim["model"]
    controller = make_controller(values["controller"], params)
    series, columns, reasons = {}, {}, []

    if model in ("reduced", "both"):
        states, torques, reason = _integrate("reduced", params, controller, np.concatenate((q0, nu0, [0.0])), dt,
                                             steps, sim["velocity_bound"])
        reasons.append(reason)
        q, nu = states[:, :6], states[:, 6:11]
    if model in ("constrained", "both"):
        qdot0 = dynamics.nullspace_unchecked(q0) @ nu0
        con_states, con_torques, con_reason = _integrate("constrained", params, controller,
                                                         np.concatenate((q0, qdot0, [0.0])), dt, steps,
                                                         sim["velocity_bound"])
        reasons.append(con_reason)
        con_q, con_qdot = con_states[:, :6], con_states[:, 6:12]
        if model == "constrained":
            q, states, torques = con_q, con_states, con_torques
            nu = np.stack((con_qdot[:, 0] * np.cos(con_q[:, 2]) + con_qdot[:, 1] * np.sin(con_q[:, 2]),
                           con_qdot[:, 2], con_qdot[:, 3], con_qdot[:, 4], con_qdot[:, 5]), axis=-1)

    n = len(q)
    if model == "both":
        n = min(n, len(con_q))
        q, nu, torques, states = q[:n], nu[:n], torques[:n], states[:n]
        con_q, con_qdot = con_q[:n], con_qdot[:n]
    t = np.arange(n) * dt
    kinetic, potential, work_in, work_lost = _energy_terms(params, q, nu, torques, dt)
    geometry = mobile_geometry_unchecked(q, params)
    ee = ee_position_unchecked(q, params, geometry)
    _, lam = dynamics.constrained_accelerations(q, (dynamics.nullspace_unchecked(q) @ nu[..., None])[..., 0],
                                                torques, params)
    series.update({"t": t, "q": q, "nu": nu, "tau": torques, "ee": ee,
                   "distance": states[:, -1], "kinetic": kinetic, "potential": potential,
                   "total_energy": kinetic + potential, "work_in": work_in, "work_friction": work_lost,
                   "lambda": lam,
                   "manipulability": np.abs(params.l2 * params.l3 * np.sin(q[:, 5]) * geometry.arm.rho3)})
    columns.update({"q": [(k, "rad" if k not in ("x", "y") else "m") for k in Q_NAMES],
                    "nu": [(k, "m/s" if k == "v" else "rad/s") for k in NU_NAMES],
                    "tau": [(k, "N m") for k in TAU_NAMES],
                    "ee": [("x_e", "m"), ("y_e", "m"), ("z_e", "m")]})
    if model == "both":
        series["q_constrained"] = con_q
        columns["q_constrained"] = [(k + "_con", "rad" if k not in ("x", "y") else "m") for k in Q_NAMES]
        series["model_difference"] = np.max(np.abs(con_q - q), axis=-1)
        series["constraint_violation"] = np.abs(-np.sin(con_q[:, 2]) * con_qdot[:, 0] + np.cos(con_q[:, 2]) * con_qdot[:, 1])

    reason = next((r for r in reasons if r), None)
    status = {"diverged": reason is not None, "diverged_at": float(n * dt) if reason else None, "reason": reason}
    return Trace("mm_dynamic", series, mm_metrics(series, status, values, params), status, columns, params=params,
                 warnings=preflight(scenario))


def mm_metrics(s, status, values, params):
    """Energy balance, end-effector and setpoint figures of an MM run."""
    balance = s["total_energy"] - s["work_in"] + s["work_friction"]
    scale = max(float(np.max(np.abs(s["kinetic"]))), float(np.ptp(s["potential"])), 1e-9)
    metrics = {
        "energy_balance_error": float(np.max(np.abs(balance - balance[0])) / scale),
        "total_energy_change": float(s["total_energy"][-1] - s["total_energy"][0]),
        "ee_final": [float(v) for v in s["ee"][-1]],
        "max_constraint_force": float(np.max(np.abs(s["lambda"]))),
        "diverged": bool(status["diverged"]),
        "diverged_at": status["diverged_at"],
        "duration_simulated": float(s["t"][-1]),
    }
    if "model_difference" in s:
        metrics["max_model_difference"] = float(np.max(s["model_difference"]))
        metrics["max_constraint_violation"] = float(np.max(s["constraint_violation"]))
    controller = values["controller"]
    if controller["type"] == "joint_pd":
        zeta = np.column_stack((s["distance"], s["q"][:, 2:]))
        setpoint = np.array([controller["setpoint"][k] for k in ZETA_NAMES])
        error = setpoint - zeta[-1]
        error[1] = math.atan2(math.sin(error[1]), math.cos(error[1]))
        metrics["setpoint_error_final"] = float(np.max(np.abs(error)))
    return metrics
