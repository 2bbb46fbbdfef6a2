"""Two planar mobile manipulators carrying one beam, leader and follower (thesis sections 6.2-6.3; lab issue 12).

The world is built from the scenario (:func:`world_config`: the robot preset, the beam, the start placed by
:func:`mmlab.model.planar_manipulator.place_robots_on_beam`) and run in the engine ``simulation.engine``
names: ``pymunk`` (:class:`mmlab.sim.pymunk_world.PymunkPairWorld`; without pymunk, :class:`PymunkMissing`)
or ``lab`` (:class:`mmlab.sim.pair_lab_engine.LabPairWorld`, NumPy only).  One step (period dt, the
engine's step: one sensor sample, one command): read the state and the wrist readings of the last step,
the leader's and the follower's laws (:mod:`mmlab.control.pair_transport`) give nu_ref, the velocity
servos give the torques, the engine steps.

Two paths run the same loop (:func:`simulate`): the fast one (the default) on plain floats, the laws' float
twins and the lab engine's kernel called directly, each sample one flat row of a preallocated buffer; the
reference (``fast=False``, :func:`simulate_reference`) on NumPy arrays.  tests/core/test_pair_transport.py holds
them equal (a whole 50 s run to 1e-9; measured: identical).  Per step the controller and recording cost 47 us on
the fast path against 190 us (CPython; 118 against 736 us in the bundled Pyodide), next to the lab engine's
130 us (459 us): bench/pair_transport.py.

The page's live re-run (lab engine) takes ``simulation.live``'s step and horizon (:func:`mmlab.worker.choose_live`);
:func:`step_accuracy` measures what a coarser step costs.

The run stops (status ``diverged``) when a state goes non-finite (the trace is cut before it) or when a
grasp force exceeds ``simulation.drop_force`` (assumed: what a gripper holds before the object slips; the
object counts as dropped, the sample that shows it is the trace's last).

Progress: ``run(scenario, progress)`` calls ``progress(fraction)`` about a hundred times during a run, if
given.  The other kinds have no progress callback (mmlab.sim reports none); the worker may pass one.

``simulation.compare_engine`` also runs the scenario in the other engine and keeps its beam path,
wrenches and dF in ``Trace.details["compare"]`` (a warning in the trace, never a failure, when that engine
cannot run here).
"""
from __future__ import annotations

import math
from array import array

import numpy as np

from ..control import pair_transport as law
from ..model import planar_dynamics as dyn
from ..model import planar_manipulator as planar
from ..params import planar_preset
from ..scenarios.fields import Problem
from ..scenarios.pair_transport import grasp_offset
from . import _kernel
from .assumptions import speed_warning
from .pair_lab_engine import LabPairWorld
from .pymunk_world import PymunkMissing, PymunkPairWorld, default_config
from .trace import Trace

HEADING_SETTLE = 5.0  # s: C21's measure starts after this (the follower takes up the load first)
ENGINE_NAMES = {"pymunk": "pymunk", "lab": "the lab's planar model"}
PROGRESS_CALLS = 100
REPORTS_PROGRESS = True  # mmlab.sim.registry.run passes its progress callback on (the page shows it)
# measured on the default scenario (10 s pymunk runs, the other gain at its default; tests/core/test_pair_transport.py
# holds the pair): the sampled loop went unstable (the beam dropped within 0.1 s) between these gains; the derived
# quasi-static bound rho(K D_ee) = 1 lies near K_F = 0.0033 m/(N s) and K_M = 0.11 rad/(N m s), 5 to 10 times lower
MEASURED_UNSTABLE = {"force_gain": (0.03, 0.05, "m/(N s)"), "moment_gain": (0.4, 0.8, "rad/(N m s)")}


def robot_params(values):
    return planar_preset(values["robot"]["preset"])


def start(values, params):
    """The start's chain placement (:class:`mmlab.model.planar_manipulator.ChainPlacement`): both robots behind
    the beam facing across it, arm bases ``arm_base_distance`` behind its axis and ``arm_base_spacing`` apart,
    elbows outward (the leader's clockwise, the follower's counter-clockwise)."""
    init = values["initial"]
    beam = init["beam"]
    q_o = np.array([beam["x"], beam["y"], beam["phi"]])
    heading = beam["phi"] + 0.5 * math.pi
    c, s = math.cos(beam["phi"]), math.sin(beam["phi"])
    nx, ny = -s, c  # the beam's left normal: the robots face it, standing on its right
    poses = []
    for side in (-1.0, 1.0):
        along, back = side * 0.5 * init["arm_base_spacing"], init["arm_base_distance"]
        ax, ay = q_o[0] + along * c - back * nx, q_o[1] + along * s - back * ny
        poses.append([ax - params.arm_offset * math.cos(heading), ay - params.arm_offset * math.sin(heading), heading])
    offset = grasp_offset(values)
    return planar.place_robots_on_beam(q_o, (-offset, offset), poses, params, elbows=(-1, 1))


def world_config(values, engine=None):
    """The engines' world description (:func:`mmlab.sim.pymunk_world.default_config`'s keys) of a scenario."""
    params = robot_params(values)
    placed = start(values, params)
    robots, q_o = planar.split_chain_coordinates(placed.coordinates, 2)
    cfg = default_config(params)
    obj, sim = values["object"], values["simulation"]
    cfg.update({"beam_length": obj["length"], "beam_mass": obj["mass"], "beam_width": obj["width"],
                "beam_pose": [float(v) for v in q_o], "dt": sim["dt"], "substeps": int(sim["substeps"]),
                "robots": [{"s": g.s, "grasp_angle": g.angle, "q": [float(v) for v in q]}
                           for g, q in zip(placed.grasps, robots)]})
    return cfg


def make_world(values, engine):
    """An engine's world for the scenario: PymunkPairWorld or LabPairWorld (PymunkMissing without pymunk)."""
    cfg = world_config(values)
    if engine == "pymunk":
        return PymunkPairWorld(cfg)
    if engine == "lab":
        return LabPairWorld(cfg)
    raise ValueError("simulation.engine: {!r} is not pymunk or lab".format(engine))


def laws(values, params, q0):
    """The leader's and the follower's laws and the servos' parameters at the start q0 (2, 5)."""
    lead, follow, servo = values["leader"], values["follower"], values["servo"]
    gains = tuple(lead["gains"][k] for k in ("K1", "K2", "K3"))
    leader = law.Leader(q0[0], params, law.LeaderSpec(lead["speed"], lead["amplitude"], lead["frequency"],
                                                      lead["turn_rate"], lead["turn_start"], gains, lead["ee_gain"],
                                                      lead["damping"]))
    follower = law.Follower(q0[1], params, law.FollowerSpec(follow["force_gain"], follow["moment_gain"],
                                                            follow["redundancy"], follow["damping"],
                                                            follow["posture_gain"]))
    servos = [law.ServoGains(servo[who]["D_v"], servo[who]["D_omega"], servo[who]["D_q"])
              for who in ("leader", "follower")]
    limits = law.TorqueLimits(servo["torque_limit"]["tracks"], servo["torque_limit"]["joints"])
    return leader, follower, servos, limits


RECORD = ("t", "q", "nu", "beam", "wrench_wrist", "wrench_world", "slip", "grasp_residual", "nu_ref_leader",
          "nu_ref_follower", "tau", "dF", "mu", "w", "ee_ref_leader", "saturated")


def simulate(values, engine, progress=None, share=(0.0, 1.0), fast=True):
    """Run the scenario's loop in ``engine``: (dict of arrays, reason or None, stop time or None, dropped).

    The fast path (default): the laws' float twins (``command_floats``, ``servo_torques_floats``), the lab
    engine's state kept as floats from step to step (its kernel, :func:`mmlab.sim._kernel.chain_rk4_step_floats`,
    called directly), each sample recorded as one flat row of floats and the arrays built once at the end.
    ``fast=False``: :func:`simulate_reference`, the same run on NumPy arrays.
    """
    if not fast:
        return simulate_reference(values, engine, progress, share)
    params = robot_params(values)
    world = make_world(values, engine)
    sim = values["simulation"]
    dt = float(sim["dt"])
    steps = int(round(sim["duration"] / dt))
    stepper = _LabStepper(world) if engine == "lab" else _GenericStepper(world, dt, engine == "pymunk")
    q, nu, beam, slip, residual = stepper.start()
    leader, follower, servos, limits = laws(values, params, np.array([q[:5], q[5:]]))
    rows_inverse = law.servo_rows(params)
    wrist = [0.0] * 6  # sample 0: no step yet; at rest the grasps carry nothing (no weight in the plane)
    world_wrench = [0.0] * 6
    drop = float(sim["drop_force"])
    # one flat buffer of floats, not a list of rows: a list of lists grows the garbage collector's work with
    # every sample (measured: it doubled the cost of a step over a 10 s run)
    rows, count, reason, stop, dropped = array("d"), 0, None, None, False
    record, extend = rows.append, rows.extend
    every = max(1, steps // PROGRESS_CALLS)
    lead_servo, follow_servo = servos
    lead_command, follow_command, servo = leader.command_floats, follower.command_floats, law.servo_torques_floats
    isfinite, hypot = math.isfinite, math.hypot
    for k in range(steps + 1):
        t = k * dt
        if not isfinite(sum(q) + sum(nu) + sum(wrist)):
            reason, stop = "the state became non-finite at t = {:.3f} s".format(t), t
            break
        q_l, q_f = q[:5], q[5:]
        nu_l, p_d = lead_command(t, q_l)
        nu_f, df, _, mu, w = follow_command(q_f, wrist[3:])
        tau_l, sat_l = servo(nu_l, nu[:4], lead_servo, limits, rows_inverse)
        tau_f, sat_f = servo(nu_f, nu[4:], follow_servo, limits, rows_inverse)
        record(t)
        extend(q)
        extend(nu)
        extend(beam)
        extend(wrist)
        extend(world_wrench)
        extend(slip)
        record(residual)
        extend(nu_l)
        extend(nu_f)
        extend(tau_l)
        extend(tau_f)
        extend(df)
        record(mu)
        record(w)
        extend(p_d)
        record(1.0 if sat_l or sat_f else 0.0)
        count += 1
        forces = (hypot(wrist[0], wrist[1]), hypot(wrist[3], wrist[4]))
        if max(forces) > drop:
            who = "leader" if forces[0] >= forces[1] else "follower"
            reason = ("the object was dropped at t = {:.3f} s: the {}'s grasp force reached {:.1f} N (limit {:g} N, "
                      "simulation.drop_force)").format(t, who, max(forces), drop)
            stop, dropped = t, True
            break
        if k == steps:
            break
        q, nu, beam, slip, residual, wrist, world_wrench = stepper.step(tau_l + tau_f)
        if progress is not None and k % every == 0:
            progress(share[0] + share[1] * k / float(steps))
    if not count:
        raise ValueError("the run could not take its first step: {}".format(reason))
    stepper.finish()
    return _unpack(np.frombuffer(rows, dtype=float).reshape(count, ROW_WIDTH)), reason, stop, dropped


# the columns of one recorded row of simulate's fast path: (name, width, shape of one sample)
_ROW = (("t", 1, ()), ("q", 10, (2, 5)), ("nu", 8, (2, 4)), ("beam", 3, (3,)), ("wrench_wrist", 6, (2, 3)),
        ("wrench_world", 6, (2, 3)), ("slip", 2, (2,)), ("grasp_residual", 1, ()), ("nu_ref_leader", 4, (4,)),
        ("nu_ref_follower", 4, (4,)), ("tau", 8, (2, 4)), ("dF", 3, (3,)), ("mu", 1, ()), ("w", 1, ()),
        ("ee_ref_leader", 2, (2,)), ("saturated", 1, ()))


ROW_WIDTH = sum(width for _, width, _ in _ROW)


def _unpack(table):
    """The recorded rows (N, 63) as simulate's dict of arrays (the keys of RECORD)."""
    out, at, count = {}, 0, len(table)
    for name, width, shape in _ROW:
        out[name] = table[:, at:at + width].reshape((count,) + shape).copy()
        at += width
    out["saturated"] = out["saturated"] != 0.0
    return out


class _LabStepper(object):
    """The lab engine on floats: the state s = z + w (a list) advanced by its kernel, as LabPairWorld's own fast
    path does (:meth:`mmlab.sim.pair_lab_engine.LabPairWorld.step` without building arrays at every step)."""

    def __init__(self, world):
        if world.n != 2:
            raise ValueError("pair_transport: two robots, got {}".format(world.n))
        self.world, self.chain = world, world._chain()
        self.s = world.z.tolist() + world.w.tolist()
        self.dt = world.dt

    def _sample(self):
        s = self.s
        residual = max(abs(v) for v in _kernel.chain_residual_floats(s, self.chain))
        return s[:10], s[13:21], s[10:13], [0.0, 0.0], residual

    def start(self):
        return self._sample()

    def step(self, tau):
        if not math.isfinite(sum(tau)):
            raise ValueError("tau: every entry must be finite, got {}".format(tau))
        s, wrench = _kernel.chain_rk4_step_floats(self.s, list(tau), self.dt, self.chain)
        self.s = s
        self.world.time += self.dt
        phi_e = (s[2] + s[3] + s[4], s[7] + s[8] + s[9])
        return self._sample() + (_kernel.wrist_wrenches_floats(wrench, phi_e), list(wrench))

    def finish(self):
        """The world's arrays set to the last state, as its step() leaves them."""
        self.world.z, self.world.w = np.array(self.s[:13]), np.array(self.s[13:])


class _GenericStepper(object):
    """An engine's step() and state() (pymunk's), the arrays turned to lists; the lateral slip measured from
    the axle's displacement over the step (``measured``) or the engine's own."""

    def __init__(self, world, dt, measured):
        self.world, self.dt, self.measured = world, dt, measured
        self.previous = None

    def _sample(self, state):
        q = state["q"].ravel().tolist()
        if self.measured and self.previous is not None:  # the axle's lateral displacement over the last step, over dt
            p, slip = self.previous, []
            for k in (0, 5):
                mid = 0.5 * (p[k + 2] + q[k + 2])
                slip.append((-(q[k] - p[k]) * math.sin(mid) + (q[k + 1] - p[k + 1]) * math.cos(mid)) / self.dt)
        else:
            slip = np.asarray(state["slip"], dtype=float).ravel().tolist()
        self.previous = q
        return (q, state["nu"].ravel().tolist(), np.asarray(state["beam"], dtype=float).tolist(), slip,
                float(np.max(np.abs(state["grasp_residual"]))))

    def start(self):
        return self._sample(self.world.state())

    def step(self, tau):
        state = self.world.step(np.array(tau).reshape(2, 4))
        return self._sample(state) + (np.asarray(state["wrench_wrist"], dtype=float).ravel().tolist(),
                                      np.asarray(state["wrench_world"], dtype=float).ravel().tolist())

    def finish(self):
        pass


def simulate_reference(values, engine, progress=None, share=(0.0, 1.0)):
    """:func:`simulate` on the NumPy path (the laws' ``command`` and :func:`mmlab.control.pair_transport.servo_torques`,
    the engine's ``step``): the reference the fast path is held to (tests/core/test_pair_transport.py)."""
    params = robot_params(values)
    world = make_world(values, engine)
    sim = values["simulation"]
    dt = float(sim["dt"])
    steps = int(round(sim["duration"] / dt))
    state = world.state()
    leader, follower, servos, limits = laws(values, params, state["q"])
    inverse = law.servo_matrix(params)
    wrist = np.zeros((2, 3))  # sample 0: no step yet; at rest the grasps carry nothing (no weight in the plane)
    world_wrench = np.zeros((2, 3))
    drop = float(sim["drop_force"])
    rows, reason, stop, dropped = [], None, None, False
    every = max(1, steps // PROGRESS_CALLS)
    previous_q = state["q"]
    for k in range(steps + 1):
        t = k * dt
        q, nu = state["q"], state["nu"]
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(nu)) and np.all(np.isfinite(wrist))):
            reason, stop = "the state became non-finite at t = {:.3f} s".format(t), t
            break
        if engine == "pymunk" and k > 0:  # the axle's lateral displacement over the last step, over dt
            mid = 0.5 * (previous_q[:, 2] + q[:, 2])
            slip = (-(q[:, 0] - previous_q[:, 0]) * np.sin(mid) + (q[:, 1] - previous_q[:, 1]) * np.cos(mid)) / dt
        else:
            slip = np.asarray(state["slip"], dtype=float)
        nu_l, p_d = leader.command(t, q[0])
        step_f = follower.command(q[1], wrist[1])
        tau_l, sat_l = law.servo_torques(nu_l, nu[0], servos[0], limits, inverse)
        tau_f, sat_f = law.servo_torques(step_f.nu_ref, nu[1], servos[1], limits, inverse)
        rows.append((t, q.copy(), nu.copy(), np.array(state["beam"], dtype=float), wrist.copy(), world_wrench.copy(),
                     slip, float(np.max(np.abs(state["grasp_residual"]))), nu_l, step_f.nu_ref,
                     np.array([tau_l, tau_f]), step_f.dF, step_f.mu, step_f.w, p_d, sat_l or sat_f))
        forces = np.hypot(wrist[:, 0], wrist[:, 1])
        if float(np.max(forces)) > drop:
            who = "leader" if forces[0] >= forces[1] else "follower"
            reason = ("the object was dropped at t = {:.3f} s: the {}'s grasp force reached {:.1f} N (limit {:g} N, "
                      "simulation.drop_force)").format(t, who, float(np.max(forces)), drop)
            stop, dropped = t, True
            break
        if k == steps:
            break
        previous_q = q
        state = world.step(np.array([tau_l, tau_f]))
        wrist = np.asarray(state["wrench_wrist"], dtype=float)
        world_wrench = np.asarray(state["wrench_world"], dtype=float)
        if progress is not None and k % every == 0:
            progress(share[0] + share[1] * k / float(steps))
    if not rows:
        raise ValueError("the run could not take its first step: {}".format(reason))
    recorded = {name: np.array(column) for name, column in zip(RECORD, zip(*rows))}
    return recorded, reason, stop, dropped


def _series(recorded, params):
    q, nu = recorded["q"], recorded["nu"]
    s = {"t": recorded["t"], "q_leader": q[:, 0], "q_follower": q[:, 1], "nu_leader": nu[:, 0],
         "nu_follower": nu[:, 1], "beam": recorded["beam"],
         "ee_leader": planar.ee_pose(q[:, 0], params), "ee_follower": planar.ee_pose(q[:, 1], params),
         "wrench_leader": recorded["wrench_wrist"][:, 0], "wrench_follower": recorded["wrench_wrist"][:, 1],
         "wrench_world_leader": recorded["wrench_world"][:, 0], "wrench_world_follower": recorded["wrench_world"][:, 1],
         "dF": recorded["dF"], "mu": recorded["mu"], "w": recorded["w"],
         "nu_ref_leader": recorded["nu_ref_leader"], "nu_ref_follower": recorded["nu_ref_follower"],
         "tau_leader": recorded["tau"][:, 0], "tau_follower": recorded["tau"][:, 1], "slip": recorded["slip"],
         "grasp_residual": recorded["grasp_residual"], "ee_ref_leader": recorded["ee_ref_leader"]}
    jac = planar.task_jacobian(q[:, 1], params)
    s["arm_speed"] = np.linalg.norm(np.einsum("nij,nj->ni", jac[:, :2, 2:], nu[:, 1, 2:]), axis=-1)
    s["base_speed"] = np.linalg.norm(np.einsum("nij,nj->ni", jac[:, :2, :2], nu[:, 1, :2]), axis=-1)
    return s


def _columns():
    def robot(suffix):
        return {"q": [("x_" + suffix, "m"), ("y_" + suffix, "m"), ("theta_" + suffix, "rad"), ("q1_" + suffix, "rad"),
                      ("q2_" + suffix, "rad")],
                "nu": [("v_" + suffix, "m/s"), ("omega_" + suffix, "rad/s"), ("dq1_" + suffix, "rad/s"),
                       ("dq2_" + suffix, "rad/s")],
                "nu_ref": [("v_ref_" + suffix, "m/s"), ("omega_ref_" + suffix, "rad/s"), ("dq1_ref_" + suffix, "rad/s"),
                           ("dq2_ref_" + suffix, "rad/s")],
                "ee": [("x_e" + suffix, "m"), ("y_e" + suffix, "m"), ("phi_e" + suffix, "rad")],
                "wrench": [("Fx_" + suffix, "N"), ("Fy_" + suffix, "N"), ("Mz_" + suffix, "N m")],
                "wrench_world": [("FxW_" + suffix, "N"), ("FyW_" + suffix, "N"), ("MzW_" + suffix, "N m")],
                "tau": [("tauR_" + suffix, "N m"), ("tauL_" + suffix, "N m"), ("tau1_" + suffix, "N m"),
                        ("tau2_" + suffix, "N m")]}
    lead, follow = robot("L"), robot("F")
    columns = {}
    for name, key in (("q", "q"), ("nu", "nu"), ("nu_ref", "nu_ref"), ("ee", "ee"), ("wrench", "wrench"),
                      ("wrench_world", "wrench_world"), ("tau", "tau")):
        columns[name + "_leader"] = lead[key]
        columns[name + "_follower"] = follow[key]
    columns.update({"beam": [("x_o", "m"), ("y_o", "m"), ("phi_o", "rad")],
                    "dF": [("dFx", "N"), ("dFy", "N"), ("dMz", "N m")],
                    "slip": [("slip_L", "m/s"), ("slip_F", "m/s")],
                    "ee_ref_leader": [("x_dL", "m"), ("y_dL", "m")]})
    return columns


def correlation(a, b):
    """Pearson's correlation of two series, or None when either is constant."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    sa, sb = float(np.std(a)), float(np.std(b))
    if len(a) < 2 or sa < 1e-12 or sb < 1e-12:
        return None
    return float(np.mean((a - a.mean()) * (b - b.mean())) / (sa * sb))


def _rms(x):
    return float(np.sqrt(np.mean(np.asarray(x, dtype=float) ** 2))) if len(x) else 0.0


def pair_metrics(s, status, saturated, engine, dropped):
    """The contract's metrics of a pair_transport run (SI units; see pair_contract.md)."""
    force = np.hypot(s["dF"][:, 0], s["dF"][:, 1])
    moment = np.abs(s["dF"][:, 2])
    pull = np.hypot(s["wrench_leader"][:, 0], s["wrench_leader"][:, 1])
    grasp = np.maximum(pull, np.hypot(s["wrench_follower"][:, 0], s["wrench_follower"][:, 1]))
    t = s["t"]
    late = t >= HEADING_SETTLE
    heading = planar.wrap_angle(s["q_follower"][:, 2] - s["q_leader"][:, 2])
    omega_gap = s["nu_follower"][:, 1] - s["nu_leader"][:, 1]
    miss = np.hypot(*(s["ee_ref_leader"] - s["ee_leader"][:, :2]).T)
    return {
        "dF_rms": _rms(force), "dF_peak": float(np.max(force)), "dM_rms": _rms(moment), "dM_peak": float(np.max(moment)),
        "leader_pull_rms": _rms(pull), "leader_pull_peak": float(np.max(pull)), "wrench_peak": float(np.max(grasp)),
        "dropped": bool(dropped), "dropped_at": status["diverged_at"] if dropped else None,
        "corr_mu_arm": correlation(s["mu"], s["arm_speed"]), "corr_mu_base": correlation(s["mu"], s["base_speed"]),
        "follower_heading_oscillation": _rms(heading[late]) if np.any(late) else None,
        "follower_omega_oscillation": _rms(omega_gap[late]) if np.any(late) else None,
        "slip_max": float(np.max(np.abs(s["slip"]))), "grasp_residual_max": float(np.max(s["grasp_residual"])),
        "leader_ee_error_rms": _rms(miss), "leader_ee_error_max": float(np.max(miss)),
        "mu_min": float(np.min(s["mu"])), "mu_mean": float(np.mean(s["mu"])),
        "saturated_share": float(np.mean(saturated)), "engine": engine, "diverged": bool(status["diverged"]),
        "diverged_at": status["diverged_at"], "duration_simulated": float(t[-1]),
    }


def _compare(values, engine, progress, warnings, fast=True):
    """The other engine's run of the same scenario: the dict of Trace.details["compare"], or None."""
    other = values["simulation"].get("compare_engine", "none")
    if other in (None, "none") or other == engine:
        return None
    try:
        recorded, reason, stop, _ = simulate(values, other, progress, (0.5, 0.5), fast)
    except PymunkMissing as error:
        warnings.append(Problem("simulation.compare_engine", other, "not compared: {}".format(error)))
        return None
    return {"engine": other, "t": recorded["t"], "beam": recorded["beam"],
            "wrench_follower": recorded["wrench_wrist"][:, 1], "wrench_leader": recorded["wrench_wrist"][:, 0],
            "dF": recorded["dF"], "status": {"diverged": reason is not None, "diverged_at": stop, "reason": reason}}


def run(scenario, progress=None, fast=True):
    """Simulate a pair_transport scenario; a Trace with the contract's series (pair_contract.md).

    ``progress(fraction)`` (optional) is called during the run.  Raises PymunkMissing for the pymunk engine
    where pymunk is not installed.  ``fast=False`` runs the NumPy reference path (:func:`simulate_reference`).
    """
    values = scenario.values
    sim = values["simulation"]
    engine = sim["engine"]
    params = robot_params(values)
    comparing = sim.get("compare_engine", "none") not in (None, "none", engine)
    recorded, reason, stop, dropped = simulate(values, engine, progress, (0.0, 0.5 if comparing else 1.0), fast)
    series = _series(recorded, params)
    status = {"diverged": reason is not None, "diverged_at": stop, "reason": reason}
    metrics = pair_metrics(series, status, recorded["saturated"], engine, dropped)
    if metrics["saturated_share"] > 0.0:
        metrics["saturation_note"] = "the torque limits clipped {:.1f} % of the control steps".format(
            100.0 * metrics["saturated_share"])
    warnings = preflight(scenario)
    compare = _compare(values, engine, progress, warnings, fast)
    obj = values["object"]
    details = {"beam": {"length": obj["length"], "width": obj["width"], "mass": obj["mass"]}, "engine": engine,
               "w_max": planar.planar_manipulability_max(params.l_a, params.l_b).w,
               "snapshots": [sim["snapshots"][k] for k in ("first", "second", "third")]}
    if compare is not None:
        details["compare"] = compare
        n = min(len(series["t"]), len(compare["t"]))
        metrics["compare_engine"] = compare["engine"]
        metrics["compare_beam_max"] = float(np.max(np.hypot(*(series["beam"][:n, :2] - compare["beam"][:n, :2]).T)))
        both = np.concatenate((series["wrench_follower"][:n, :2] - compare["wrench_follower"][:n, :2],
                               series["wrench_leader"][:n, :2] - compare["wrench_leader"][:n, :2]), axis=1)
        metrics["compare_wrench_max"] = float(np.max(np.abs(both)))
    if progress is not None:
        progress(1.0)
    return Trace("pair_transport", series, metrics, status, _columns(), params=params, warnings=warnings,
                 details=details)


def servo_loop_warning(values, placed):
    """The servos' own sampled loop ``w_(k+1) = w_k - dt W D w_k`` at the start: a warning when an eigenvalue of
    ``dt W D`` reaches 2 (beyond, the rates flip sign at every step), else None.  W is the closed chain's
    mobility ``Mbar^-1 - Mbar^-1 G^T (G Mbar^-1 G^T)^-1 G Mbar^-1`` (the grasps hold: each robot's servo moves the
    whole chain, not a free robot), D = blockdiag(D_leader, D_follower, 0) (the beam has no servo)."""
    cfg = world_config(values)
    model, beam = dyn.mass_model(cfg), dyn.beam_mass(cfg)
    z, grasps = placed.coordinates, placed.grasps
    inverse = np.linalg.inv(dyn.chain_mass_matrix(z, 2, model, beam))
    g = dyn.chain_constraint_jacobian(z, grasps, model)
    mobility = inverse - inverse @ g.T @ np.linalg.solve(g @ inverse @ g.T, g @ inverse)
    names = []
    damping = []
    for who in ("leader", "follower"):
        servo = values["servo"][who]
        damping += [servo["D_v"], servo["D_omega"], servo["D_q"], servo["D_q"]]
        names += ["servo.{}.{}".format(who, k) for k in ("D_v", "D_omega", "D_q", "D_q")]
    dt = values["simulation"]["dt"]
    gains = np.diag(damping + [0.0, 0.0, 0.0])
    eig, vectors = np.linalg.eig(dt * mobility @ gains)
    worst = int(np.argmax(eig.real))
    ratio = float(eig.real[worst])
    if ratio < 2.0:
        return None
    path = names[int(np.argmax(np.abs(vectors[:8, worst]) * np.array(damping)))]
    return Problem(path, values["servo"][path.split(".")[1]][path.split(".")[2]], (
        "the velocity servo's sampled loop has the gain dt W D = {:.2f} with the step {:g} s (W the grasped chain's "
        "mobility): above 2 the rates flip sign at every step; lower the damping or the step").format(ratio, dt))


def admittance_warning(values, params, q0):
    """The follower's sampled admittance loop at the start: a warning when the spectral radius of K D_ee exceeds 1
    (:func:`mmlab.control.pair_transport.admittance_loop_radius`), else None."""
    follow, servo = values["follower"], values["servo"]["follower"]
    gains = law.ServoGains(servo["D_v"], servo["D_omega"], servo["D_q"])
    radius = law.admittance_loop_radius(q0[1], gains, params, follow["force_gain"], follow["moment_gain"])
    if radius <= 1.0:
        return None
    d_ee = law.servo_wrench_damping(q0[1], gains, params)
    force_part = follow["force_gain"] * float(np.max(np.abs(np.linalg.eigvals(d_ee[:2, :2]))))
    moment_part = follow["moment_gain"] * float(d_ee[2, 2])
    path = "follower.force_gain" if force_part >= moment_part else "follower.moment_gain"
    return Problem(path, follow[path.split(".")[1]], (
        "the follower's sampled loop force -> twist -> servo force has the quasi-static pole rho(K D_ee) = {:.2f} at "
        "the start (D_ee = (J D^-1 J^T)^-1, the servo's damping seen at the end effector): above 1 the wrist force "
        "flips sign at every step; measured, the default scenario's runs go unstable with {} between {:g} and {:g} {} "
        "(the robots' and the beam's inertia slow the loop, so the measured limit lies above the derived one); lower "
        "the admittance gains or the follower's servo damping").format(
            radius, path, *MEASURED_UNSTABLE[path.split(".")[1]]))


def preflight(scenario):
    """The sampled loops' stability at the start (the follower's admittance, each servo), the thesis's speed."""
    values = scenario.values
    params = robot_params(values)
    placed = start(values, params)
    robots, _ = planar.split_chain_coordinates(placed.coordinates, 2)
    q0 = np.array(robots)
    warnings = [admittance_warning(values, params, q0), servo_loop_warning(values, placed),
                speed_warning("leader.speed", values["leader"]["speed"], values["leader"]["speed"], "the leader's speed")]
    return [w for w in warnings if w is not None]


LIVE_METRICS = ("dF_rms", "dF_peak", "dM_rms", "leader_pull_rms", "wrench_peak", "corr_mu_arm", "corr_mu_base",
                "follower_heading_oscillation", "mu_min", "leader_ee_error_rms")


def step_accuracy(fine, coarse):
    """What a coarser step costs: two Traces of the same scenario, ``fine`` at dt, ``coarse`` at a whole multiple
    of it, compared at the coarse run's sample times over their common horizon.

    Returns ``beam_path_max`` (the largest distance between the beam centres [m]), ``dF_rms_difference`` (the RMS
    over those times of the difference of the follower's |dF| [N]), ``ratio`` and ``horizon`` [s], and
    ``metrics``: each of :data:`LIVE_METRICS`, the coarse run's value less the fine run's, the fine run's metrics
    cut to the same horizon (None where either is None).
    """
    t_f, t_c = fine.series["t"], coarse.series["t"]
    ratio = int(round((t_c[1] - t_c[0]) / (t_f[1] - t_f[0])))
    n = min(len(t_c), (len(t_f) - 1) // ratio + 1)
    a = {key: value[::ratio][:n] for key, value in fine.series.items()}
    b = {key: value[:n] for key, value in coarse.series.items()}
    path = float(np.max(np.hypot(*(a["beam"][:, :2] - b["beam"][:, :2]).T)))
    df = np.hypot(a["dF"][:, 0], a["dF"][:, 1]) - np.hypot(b["dF"][:, 0], b["dF"][:, 1])
    cut = {key: value[:(n - 1) * ratio + 1] for key, value in fine.series.items()}
    status = {"diverged": False, "diverged_at": None}
    m_f = pair_metrics(cut, status, np.zeros(len(cut["t"])), "", False)
    m_c = pair_metrics(b, status, np.zeros(n), "", False)
    metrics = {key: (None if m_f[key] is None or m_c[key] is None else float(m_c[key] - m_f[key]))
               for key in LIVE_METRICS}
    return {"beam_path_max": path, "dF_rms_difference": _rms(df), "ratio": ratio, "horizon": float(b["t"][-1]),
            "metrics": metrics}
