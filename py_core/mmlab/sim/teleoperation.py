"""One master arm drives a team of planar mobile manipulators carrying a payload against an environment, over
channels with a delay T each way: paper 2's whole system (lab issue 14).

The slave side is the ``team_transport`` kind's (:mod:`mmlab.sim.team_transport`: the same world, the laws' float
twins, the same engines), with two changes: the payload's desired path comes from the master through the forward
channel, and the payload touches an environment (the engines' ``environment`` config) whose force the slaves
measure, compensate (paper 2 eq. 66's +F_e) and identify online.  One step (period dt), in this order:

1. **slaves**: the environment's force F_e at the payload (the sensor) feeds the estimator
   (:class:`mmlab.control.estimation.EnvironmentEstimator`, per axis, the corrected sign); its estimate (mode
   ``prediction``) or the measured F_e itself (mode ``reflection``) is sent back through a
   :class:`mmlab.control.delay.DelayLine` of T;
2. **master**: the operator's force F_h(t); what arrived from the slaves (sent T ago; before the first packet: the
   estimator's start estimate, or no force); the master's adaptive robust law
   (:class:`mmlab.control.teleoperation.MasterController`) tracks the target impedance model's x_md; the operator
   feels k_f times the predicted force (eq. 35, the delayed estimate at the master's own undelayed position) or the
   reflected one (F_e, T late);
3. the master arm (:class:`mmlab.sim.master_arm.MasterPlant`) and the target model advance; in mode prediction the
   target model's environment force is eq. 36's, evaluated from its own state at every stage of its step (the loop
   is local: no delay inside it); in mode reflection it is the delayed F_e, held over the step;
4. **slaves**: the master's hand position, sent T ago (before the first packet: its start, so the payload holds
   still), scaled by k_m about the payload's start and smoothed by H_r, is the payload's desired path; the team's
   laws (object-level ARC with +F_e, distribution, bases) and the engine's step.

The run stops (status ``diverged``, the trace kept up to there) when the master's target leaves the arm's reach,
the master reaches a singular posture, or the team's own stops happen (a singular slave arm, a non-finite state):
with an active environment (B_e < 0 on an axis) that is the run's outcome, reported with its reason.
"""
from __future__ import annotations

import math
from array import array

import numpy as np

from ..control import estimation
from ..control import team_transport as law
from ..control import teleoperation as tele
from ..control.delay import DelayLine
from ..model import master_arm
from ..params import master_preset
from ..scenarios.fields import Problem
from ..scenarios.teleoperation import MAX_DELAY
from ..scenarios.team_transport import grasp_points
from . import _kernel
from . import team_transport as team
from .master_arm import MasterPlant
from .pymunk_world import PymunkMissing, payload_environment
from .trace import Trace

ENGINE_NAMES = team.ENGINE_NAMES
REPORTS_PROGRESS = True
PROGRESS_CALLS = 100
MASTER_SINGULAR_SIN_Q2 = 0.02   # |sin q2| of the master below this: stretched or folded
MAX_PAYLOAD_SPEED = 2.0         # m/s: the fastest payload the team follows at the 5 ms step (measured: ~3 m/s blows it up)
MASTER_LOST = 0.01              # m: |e_m| beyond this (a hundred times its peak in the default run) ends the run
REACH_SHARE = 0.95              # the target beyond this share of the master's reach: the arm would stretch
LEAD_SETTLE = 2.0               # s: the prediction's lead is measured from 2 T + this on (the estimates settled)
SETTLE_FRACTION = 0.05          # an estimate has "arrived" once it stays within 5 % of the true value ...
SETTLE_FLOOR = {"B": 2.0, "K": 1.0, "C": 0.5}   # ... or within this many of its units when 5 % is less (true 0)


def environment_config(values):
    """The engines' ``environment`` world config: at rest where the payload starts (sources.html#teleoperation)."""
    env, start = values["environment"], values["payload"]["start"]
    return {"origin": [float(start["x"]), float(start["y"])], "damping": [float(v) for v in env["damping"]],
            "stiffness": [float(v) for v in env["stiffness"]], "offset": [float(v) for v in env["offset"]]}


def true_parameters(values):
    """theta_e = [B1, B2, K1, K2, C1, C2] of the scenario's environment (paper 2's order)."""
    env = values["environment"]
    return [float(v) for v in list(env["damping"]) + list(env["stiffness"]) + list(env["offset"])]


def world_config(values):
    cfg = team.world_config(values)
    cfg["environment"] = environment_config(values)
    return cfg


def make_world(values, engine):
    return team.world_for(world_config(values), engine)


def master_start(values):
    """(params, q_m(0) [rad], x_m(0) [m]) of the scenario's master."""
    m = values["master"]
    params = master_preset(m["preset"])
    q0 = (float(m["start"]["q1"]), float(m["start"]["q2"]))
    return params, q0, tuple(master_arm.forward_kinematics(q0, params))


def _master_controller(values, params):
    c = values["master"]["control"]
    ad = c["adaptation"]
    return tele.MasterController(params, list(ad["min"]), list(ad["max"]), list(ad["gain"]), list(c["k_m1"]),
                                 list(c["K_p"]), float(c["robust_sigma"]), initial=list(ad["initial"]))


def _estimator(values):
    e = values["estimator"]
    return estimation.EnvironmentEstimator(list(e["initial"]), list(e["min"]), list(e["max"]), float(e["covariance"]),
                                           float(e["forgetting"]), float(e["normalisation"]), float(e["cap"]),
                                           float(e["filter_time_constant"]))


def _row(n):
    """One recorded row: the team's (mmlab.sim.team_transport._fast_row) then the master side's."""
    return team._fast_row(n) + (
        ("environment_force", 2, (2,)), ("environment_estimate", 6, (6,)), ("estimator_lambda", 2, (2,)),
        ("master_q", 2, (2,)), ("master_qd", 2, (2,)), ("master_position", 2, (2,)), ("master_velocity", 2, (2,)),
        ("target", 2, (2,)), ("target_velocity", 2, (2,)), ("master_error", 2, (2,)), ("master_estimate", 4, (4,)),
        ("master_torque", 2, (2,)), ("human_force", 2, (2,)), ("feedback_force", 2, (2,)),
        ("predicted_force", 2, (2,)), ("delayed_position", 2, (2,)))


def _unpack(rows, n):
    layout = _row(n)
    width = sum(w for _, w, _ in layout)
    table = np.frombuffer(rows, dtype=float).reshape(-1, width)
    out, at, count = {}, 0, len(table)
    for name, w, shape in layout:
        out[name] = table[:, at:at + w].reshape((count,) + shape).copy()
        at += w
    return out


def _target_force(predicting, arrived, human, x_m0, k_m, k_f):
    """The target model's force (eq. 36), ``F_h - k_f F_fb``, as a function of the target's (position, velocity):
    prediction, F_fb the environment force predicted from the estimate that has arrived at the target's own state;
    reflection, F_fb the force that has arrived (the state is not used)."""
    if predicting:
        def force(position, velocity):
            fb = tele.predicted_force(arrived, (position[0] - x_m0[0], position[1] - x_m0[1]), velocity, k_m)
            return (human[0] - k_f * fb[0], human[1] - k_f * fb[1])
    else:
        held = (human[0] - k_f * arrived[0], human[1] - k_f * arrived[1])

        def force(position, velocity):
            return held
    return force


def simulate(values, engine, progress=None, share=(0.0, 1.0)):
    """Run the scenario in ``engine``: (dict of arrays, reason or None, stop time or None)."""
    slaves = team._FloatTeam(values, make_world(values, engine), engine)
    sim, chan = values["simulation"], values["channel"]
    dt = slaves.dt
    steps = int(round(sim["duration"] / dt))
    n = slaves.n
    q, nu, q_o, v_o, residual, grasp_forces = slaves.first
    environment = payload_environment({"environment": environment_config(values)})
    origin = environment.origin
    p0 = (float(q_o[0]), float(q_o[1]))
    phi0 = float(q_o[2])
    # the master site
    master_params, q_m0, x_m0 = master_start(values)
    reach = master_params.L1 + master_params.L2
    substeps = int(values["master"]["control"]["substeps"])
    dt_master = dt / substeps
    plant = MasterPlant(master_params, q_m0, dt_master)
    controller = _master_controller(values, master_params)
    target_section = values["master"]["target"]
    target = tele.TargetModel(list(target_section["mass"]), list(target_section["damping"]),
                              list(target_section["gravity"]), list(x_m0))
    amplitude, frequency = float(values["human"]["amplitude"]), float(values["human"]["frequency"])
    delay, k_m, k_f = float(chan["delay"]), float(chan["position_scale"]), float(chan["force_scale"])
    predicting = chan["feedback"] == "prediction"
    estimator = _estimator(values)
    theta_e = tuple(estimator.estimate)
    forward = DelayLine(dt, max(delay, MAX_DELAY), x_m0)
    backward = DelayLine(dt, max(delay, MAX_DELAY), theta_e if predicting else (0.0, 0.0))
    forward.push(0.0, x_m0)
    reference = law.ReferenceFilter(chan["filter_time_constant"], [p0[0], p0[1], phi0])
    x_d, v_d, a_d = list(reference.position), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    rows, count, reason, stop = array("d"), 0, None, None
    extend = rows.extend
    every = max(1, steps // PROGRESS_CALLS)
    isfinite, sin = math.isfinite, math.sin
    for k in range(steps + 1):
        t = k * dt
        if not isfinite(sum(q) + sum(nu) + sum(q_o) + sum(v_o) + sum(grasp_forces)):
            reason, stop = "the team's state became non-finite at t = {:.3f} s".format(t), t
            break
        reason = slaves.singular(q, t)
        if reason:
            stop = t
            break
        q_m, qd_m = plant.q, plant.qd
        if not isfinite(sum(q_m) + sum(qd_m)):
            reason, stop = "the master's state became non-finite at t = {:.3f} s".format(t), t
            break
        x_m, v_m = plant.end_effector()
        x_md, v_md = target.position, target.velocity
        if not (math.hypot(x_md[0], x_md[1]) < REACH_SHARE * reach and isfinite(sum(x_md))):
            reason = ("the master's target left the arm's reach at t = {:.3f} s (|x_md| = {:.3g} m, beyond {:.0f} % "
                      "of the {:g} m reach): the target model diverged").format(
                          t, math.hypot(x_md[0], x_md[1]), 100 * REACH_SHARE, reach)
            stop = t
            break
        asked = k_m * math.hypot(v_md[0], v_md[1])
        if asked > MAX_PAYLOAD_SPEED:
            reason = ("the master's target runs away at t = {:.3f} s: it asks the payload for {:.3g} m/s (k_m |x_md'|), "
                      "more than the {:g} m/s the team can follow").format(t, asked, MAX_PAYLOAD_SPEED)
            stop = t
            break
        if math.hypot(x_m[0] - x_md[0], x_m[1] - x_md[1]) > MASTER_LOST:
            reason = ("the master lost its target at t = {:.3f} s (|e_m| = {:.3g} m): the target model moves faster "
                      "than the arm can follow").format(t, math.hypot(x_m[0] - x_md[0], x_m[1] - x_md[1]))
            stop = t
            break
        if abs(sin(q_m[1])) < MASTER_SINGULAR_SIN_Q2:
            reason = ("the master arm reached a singular posture at t = {:.3f} s (|sin q2| = {:.3f})").format(
                t, abs(sin(q_m[1])))
            stop = t
            break
        # 1. slaves: sense, estimate, send back
        force_e = _kernel.environment_force_floats(q_o, v_o, environment)
        displacement = (q_o[0] - origin[0], q_o[1] - origin[1])
        try:
            theta_e = tuple(estimator.update(displacement, (v_o[0], v_o[1]), force_e, dt))
        except ValueError as error:   # the covariance lost positive definiteness (dt >= nu), or a non-finite reading
            reason, stop = "the environment estimator stopped at t = {:.3f} s: {}".format(t, error), t
            break
        backward.push(t, theta_e if predicting else force_e)
        # 2. master: what has arrived, the law, what the operator feels
        f_h = tele.human_force(t, amplitude, frequency)
        arrived = backward.read(delay)
        if predicting:
            predicted = tele.predicted_force(arrived, (x_m[0] - x_m0[0], x_m[1] - x_m0[1]), v_m, k_m)
            felt = predicted
        else:
            predicted = (0.0, 0.0)   # not computed (no estimate is sent back); dropped from the trace
            felt = arrived
        target_force = _target_force(predicting, arrived, f_h, x_m0, k_m, k_f)
        a_md = target.acceleration_for(target_force(x_md, v_md))
        u_m, e_m, _, theta_m = controller.command(q_m, qd_m, x_md, v_md, a_md, f_h, dt_master)
        # 4. slaves: the delayed master's position as the payload's reference; the team's laws
        x_m_late = forward.read(delay)
        out = slaves.commands(t, q, nu, q_o, v_o, x_d, v_d, a_d, (force_e[0], force_e[1], 0.0))
        tau = out[-1]
        if not isfinite(sum(tau) + sum(u_m)):
            reason, stop = "the {} torques became non-finite at t = {:.3f} s".format(
                "master's" if not isfinite(sum(u_m)) else "slaves'", t), t
            break
        slaves.record(extend, t, q, nu, q_o, v_o, x_d, out, grasp_forces, residual)
        extend(force_e)
        extend(theta_e)
        extend(estimator.lambda_max)
        extend(q_m)
        extend(qd_m)
        extend(x_m)
        extend(v_m)
        extend(x_md)
        extend(v_md)
        extend(e_m)
        extend(theta_m)
        extend(u_m)
        extend(f_h)
        extend((k_f * felt[0], k_f * felt[1]))
        extend(predicted)
        extend(x_m_late)
        count += 1
        if k == steps:
            break
        # 3. the master site runs its own loop, ``master.control.substeps`` steps per slave step (what has arrived
        #    from the slaves held over the slave step: the channel delivers at the slaves' rate)
        for j in range(substeps):
            if j:
                f_h = tele.human_force(t + j * dt_master, amplitude, frequency)
                target_force = _target_force(predicting, arrived, f_h, x_m0, k_m, k_f)
                x_md, v_md = target.position, target.velocity
                a_md = target.acceleration_for(target_force(x_md, v_md))
                u_m = controller.command(plant.q, plant.qd, x_md, v_md, a_md, f_h, dt_master)[0]
            plant.step(u_m, f_h)
            if predicting:
                target.step_with(target_force, dt_master)
            else:
                target.step(target_force(None, None), dt_master)
        forward.push(t + dt, tuple(plant.end_effector()[0]))
        # the team's engine step, then the payload's reference for t + dt
        q, nu, q_o, v_o, residual, grasp_forces = slaves.stepper.step(tau)
        goal = tele.object_target(forward.read(delay), x_m0, p0, k_m)
        x_d, v_d, a_d = reference.step([goal[0], goal[1], phi0], dt)
        if progress is not None and k % every == 0:
            progress(share[0] + share[1] * k / float(steps))
    if not count:
        raise ValueError("the run could not take its first step: {}".format(reason))
    slaves.stepper.finish()
    return _unpack(rows, n), reason, stop


# --- measures -------------------------------------------------------------------------------------------------------

def lead_time(t, predicted, measured, max_lag):
    """How far ``predicted`` leads ``measured`` [s]: the lag in [-max_lag, max_lag] at which their cross-correlation
    (means removed) peaks, positive when the prediction comes first; None for a signal without variation."""
    if len(t) < 3:
        return None
    a = np.asarray(predicted, dtype=float) - np.mean(predicted)
    b = np.asarray(measured, dtype=float) - np.mean(measured)
    if not (np.any(a) and np.any(b)):
        return None
    dt = float(t[1] - t[0])
    lags = int(round(max_lag / dt))
    best, best_lag = -np.inf, 0
    for lag in range(-lags, lags + 1):
        if lag >= 0:
            x, y = a[:len(a) - lag], b[lag:]
        else:
            x, y = a[-lag:], b[:len(b) + lag]
        if len(x) < 2:
            continue
        value = float(x @ y) / len(x)
        if value > best:
            best, best_lag = value, lag
    return best_lag * dt


def settle_times(t, estimates, truth):
    """For each parameter, the first time after which its estimate stays within SETTLE_FRACTION of the true value
    (or within SETTLE_FLOOR of its units when that is wider), or None when it has not settled by the end."""
    out = []
    for k, true in enumerate(truth):
        floor = SETTLE_FLOOR["BKC"[k // 2]]
        tol = max(SETTLE_FRACTION * abs(true), floor)
        off = np.abs(estimates[:, k] - true) > tol
        if off[-1]:
            out.append(None)
        elif not np.any(off):
            out.append(float(t[0]))
        else:
            out.append(float(t[np.nonzero(off)[0][-1] + 1]))
    return out


def felt_force_error(s, values):
    """RMS over time of (what the operator feels) - k_f (the force the environment would exert on the payload's
    image of the master's current hand, with the true parameters) [N]: how faithfully the operator feels the
    environment now; the transparency measure the page compares for prediction and reflection."""
    chan = values["channel"]
    theta = true_parameters(values)
    x_m0 = s["master_position"][0]
    k_m, k_f = chan["position_scale"], chan["force_scale"]
    now = np.stack([estimation.environment_force(theta, k_m * (x - x_m0), k_m * v)
                    for x, v in zip(s["master_position"], s["master_velocity"])])
    return float(np.sqrt(np.mean(np.sum((s["feedback_force"] - k_f * now) ** 2, axis=1))))


def teleoperation_metrics(s, reason, engine, values):
    t = s["t"]
    chan = values["channel"]
    delay = chan["delay"]
    truth = true_parameters(values)
    err = s["error"]
    e_m = np.hypot(s["master_error"][:, 0], s["master_error"][:, 1])
    before = t < delay
    moved = np.hypot(*(s["payload"][:, :2] - s["payload"][0, :2]).T)
    lower, upper = np.array(values["estimator"]["min"]), np.array(values["estimator"]["max"])
    est = s["environment_estimate"]
    outside = float(max(0.0, np.max(lower - est), np.max(est - upper)))
    ratio, corr = team.force_similarity(s["forces"]) if len(t) > 2 else (float("nan"), float("nan"))
    metrics = {
        "engine": engine, "status": "diverged" if reason else "ok", "duration": float(t[-1]),
        "feedback": chan["feedback"], "delay": delay,
        "master_error_max": float(np.max(e_m)), "master_error_rms": float(np.sqrt(np.mean(e_m ** 2))),
        "object_error_max": float(np.max(np.hypot(err[:, 0], err[:, 1]))),
        "object_error_rms": float(np.sqrt(np.mean(err[:, 0] ** 2 + err[:, 1] ** 2))),
        "object_still_before_delay": float(np.max(moved[before])) if np.any(before) else None,
        "target_excursion": float(np.max(np.hypot(*(s["target"] - s["target"][0]).T))),
        "payload_speed_asked_max": float(chan["position_scale"] * np.max(np.hypot(*s["target_velocity"].T))),
        "estimate_outside_bounds": outside,
        "felt_force_error": felt_force_error(s, values),
        "environment_force_peak": float(np.max(np.abs(s["environment_force"]))),
        "force_rms_ratio": ratio, "force_correlation": corr,
        "force_peak": float(np.max(np.linalg.norm(s["grasp_forces"], axis=2))),
        "torque_peak": float(np.max(np.abs(s["tau"]))),
        "base_error_max": float(np.max(np.linalg.norm(s["look_ahead"] - s["look_ahead_reference"], axis=2))),
        "grasp_residual_max": float(np.max(s["grasp_residual"])),
    }
    for k, name in enumerate(("B1", "B2", "K1", "K2", "C1", "C2")):
        metrics["{}_hat_end".format(name)] = float(est[-1, k])
        metrics["{}_error_end".format(name)] = float(est[-1, k] - truth[k])
    for k, when in enumerate(settle_times(t, est, truth)):
        metrics["{}_settled_at".format(("B1", "B2", "K1", "K2", "C1", "C2")[k])] = when
    if chan["feedback"] == "prediction":
        late = t >= 2.0 * delay + LEAD_SETTLE   # once the estimates that reach the master have settled
        for axis in range(2):
            metrics["prediction_lead_{}".format(axis + 1)] = lead_time(
                t[late], s["predicted_force"][late, axis], s["environment_force"][late, axis], max(2.0 * delay, 0.5))
    return team._defined(metrics)


# --- the trace ------------------------------------------------------------------------------------------------------

def _series(rec, predicting):
    out = team._series(rec)
    for name in ("environment_force", "environment_estimate", "estimator_lambda", "master_q", "master_qd",
                 "master_position", "master_velocity", "target", "target_velocity", "master_error", "master_estimate",
                 "master_torque", "human_force", "feedback_force", "delayed_position"):
        out[name] = rec[name]
    if predicting:
        out["predicted_force"] = rec["predicted_force"]
    return out


def _columns(n):
    columns = team._columns(n)
    pair = lambda a, b, unit: [(a, unit), (b, unit)]  # noqa: E731
    columns.update({
        "environment_force": pair("Fe_1", "Fe_2", "N"),
        "environment_estimate": [("B1_hat", "N s/m"), ("B2_hat", "N s/m"), ("K1_hat", "N/m"), ("K2_hat", "N/m"),
                                 ("C1_hat", "N"), ("C2_hat", "N")],
        "estimator_lambda": pair("lambda_max_1", "lambda_max_2", ""),
        "master_q": pair("qm1", "qm2", "rad"), "master_qd": pair("dqm1", "dqm2", "rad/s"),
        "master_position": pair("xm_1", "xm_2", "m"), "master_velocity": pair("vm_1", "vm_2", "m/s"),
        "target": pair("xmd_1", "xmd_2", "m"), "target_velocity": pair("vmd_1", "vmd_2", "m/s"),
        "master_error": pair("em_1", "em_2", "m"),
        "master_estimate": [("a1_hat", "kg m^2"), ("a2_hat", "kg m^2"), ("a3_hat", "kg m^2"), ("a4_hat", "kg m")],
        "master_torque": pair("um_1", "um_2", "N m"), "human_force": pair("Fh_1", "Fh_2", "N"),
        "feedback_force": pair("Ffelt_1", "Ffelt_2", "N"), "predicted_force": pair("Fe_hat_1", "Fe_hat_2", "N"),
        "delayed_position": pair("xm_late_1", "xm_late_2", "m"),
    })
    return columns


def preflight(scenario):
    """Warnings (not refusals): the team's; an active environment (an axis with B_e < 0), which no delay handling
    makes safe (sources.html#teleoperation); an estimator step that may lose the covariance's definiteness."""
    values = scenario.values
    out = team._warnings(values)
    env = values["environment"]
    est, dt = values["estimator"], values["simulation"]["dt"]
    if dt >= est["normalisation"]:
        out.append(Problem("estimator.normalisation", est["normalisation"], (
            "nu = {:g} is not above the step dt = {:g} s: the estimator's explicit step can then lose the covariance's "
            "positive definiteness (the run stops if it does)").format(est["normalisation"], dt)))
    for axis, value in enumerate(env["damping"]):
        if value < 0.0:
            out.append(Problem("environment.damping", list(env["damping"]), (
                "B_e on axis {} is {:g} < 0: an active environment gives energy to the payload, and the master's "
                "target model, which feels it, is unstable whatever the delay (the run will say when it "
                "diverges)").format(axis + 1, value)))
    return out


def run(scenario, progress=None):
    """Simulate a teleoperation scenario: a Trace (the team's series, the master's, the environment's; metrics
    :func:`teleoperation_metrics`; ``details["compare"]`` the other engine's payload path when asked)."""
    values = scenario.values
    sim = values["simulation"]
    engine = sim["engine"]
    params = team.robot_params(values)
    compare = sim.get("compare_engine", "none")
    comparing = compare not in (None, "none", engine)
    warnings = preflight(scenario)
    recorded, reason, stop = simulate(values, engine, progress, (0.0, 0.5 if comparing else 1.0))
    status = {"diverged": reason is not None, "diverged_at": stop, "reason": reason}
    metrics = teleoperation_metrics(recorded, reason, engine, values)
    pay = values["payload"]
    master_params = master_preset(values["master"]["preset"])
    details = {"payload": {"side": pay["side"], "mass": pay["mass"]}, "engine": engine,
               "grasp_points": [list(p) for p in grasp_points(values)], "adjacency": team.adjacency(values),
               "delay": values["communication"]["delay"], "look_ahead": values["bases"]["look_ahead"],
               "environment": environment_config(values), "truth": true_parameters(values),
               "bounds": [list(values["estimator"]["min"]), list(values["estimator"]["max"])],
               "channel": dict(values["channel"]), "master": {"lengths": [master_params.L1, master_params.L2]}}
    if comparing:
        try:
            other, why, _ = simulate(values, compare, progress, (0.5, 0.5))
        except PymunkMissing as error:
            warnings.append(Problem("simulation.compare_engine", compare, (
                "the comparison with {} could not run here: {}").format(ENGINE_NAMES[compare], error)))
        else:
            k = min(len(other["t"]), len(recorded["t"]))
            details["compare"] = {"engine": compare, "t": other["t"], "payload": other["payload"],
                                  "environment_force": other["environment_force"], "reason": why}
            metrics["compare_engine"] = compare
            metrics["compare_payload_max"] = float(np.max(np.hypot(
                *(other["payload"][:k, :2] - recorded["payload"][:k, :2]).T)))
            metrics["compare_environment_force_max"] = float(np.max(np.abs(
                other["environment_force"][:k] - recorded["environment_force"][:k])))
    if progress is not None:
        progress(1.0)
    predicting = values["channel"]["feedback"] == "prediction"
    return Trace("teleoperation", _series(recorded, predicting), team._defined(metrics), status,
                 _columns(recorded["q"].shape[1]), params=params, warnings=warnings, details=details)
