"""A team of N planar mobile manipulators carrying one payload: paper 2's slave side (lab issue 13).

The world is built from the scenario (:func:`world_config`: the robot preset, the square plate, every robot pinned
at its grasp point, placed by :func:`start`) and run in the engine ``simulation.engine`` names: ``lab``
(:class:`mmlab.sim.pair_lab_engine.LabPairWorld`, NumPy only, every runtime) or ``pymunk``
(:class:`mmlab.sim.pymunk_world.PymunkPairWorld`).  One step (period dt: one sample, one command):

1. the desired path r(t) (:func:`raw_reference`) through paper 2's H_r (:class:`ReferenceFilter`) gives x_od and its
   rates;
2. every robot's operational-space terms (Lambda_k, J_k, N_k: :func:`mmlab.control.team_transport.operational_space`)
   and from them the robots' known part of the object model M_S, c_S;
3. the object-level law (:class:`mmlab.control.team_transport.ObjectController`) gives the wrench u_S;
4. the distribution (:func:`mmlab.control.team_transport.distribute`) gives each robot's force u_k;
5. each base's null-space command from its law (``bases.law``): tracking of its place in the formation, delayed
   velocity consensus over the communication graph (each robot's look-ahead velocity sent through a
   :class:`mmlab.control.delay.DelayLine` of ``communication.delay``), pinned consensus, or a mix;
6. the torques (:func:`mmlab.control.team_transport.operational_space_torques`), and the engine's step.

What the robots' sensors give: their own state, the payload's pose and velocity, and the delayed velocities of the
robots they hear.  The environment force F_e is zero here (the teleoperation wing adds the environment).

The run stops (status ``diverged``) when a state or a torque goes non-finite or an arm reaches a singular posture
(|sin q2| < 0.02: stretched or folded, where Lambda_k is unbounded); the trace keeps the samples before it.

Two paths run the same loop: :func:`simulate_fast` (the default of :func:`run`: the laws' float twins, the lab
engine's kernel called directly) and :func:`simulate` (the NumPy laws), held equal by tests/core/test_team_kernel.py;
bench/team_transport.py times both (a 15 s run of three robots: 0.73 s against 5.3 s in CPython).
"""
from __future__ import annotations

import math
from array import array

import numpy as np

from ..control import consensus
from ..control import team_transport as law
from ..control.delay import DelayLine
from ..model import planar_manipulator as planar
from ..params import planar_preset
from ..scenarios import graph
from ..scenarios.fields import Problem
from ..scenarios.team_transport import adjacency, grasp_points, unused_adjacency, weights as robot_weights
from . import _kernel
from .pair_lab_engine import LabPairWorld
from .pymunk_world import PymunkMissing, PymunkPairWorld, default_config
from .trace import Trace

ENGINE_NAMES = {"pymunk": "pymunk", "lab": "the lab's planar model"}
REPORTS_PROGRESS = True
PROGRESS_CALLS = 100
SINGULAR_SIN_Q2 = 0.02  # |sin q2| below this: the arm is (nearly) stretched or folded, Lambda_k blows up
CONSENSUS_SETTLE = 1.0  # s: the disagreement's decay is measured after the reference starts plus this


def robot_params(values):
    return planar_preset(values["robot"]["preset"])


def start(values, params):
    """Each robot's start q (N, 5) and the payload's start pose (3,): robot k stands outside its grasp point on the
    radius through it, facing the payload's centre, its arm base ``team.arm_base_distance`` out, its elbow to
    ``team.elbow``'s side."""
    pose = values["payload"]["start"]
    q_o = np.array([pose["x"], pose["y"], pose["phi"]])
    team = values["team"]
    elbow = 1 if team["elbow"] == "left" else -1
    robots = []
    for a, b in grasp_points(values):
        r = law.grasp_offsets(q_o[2], [(a, b)])[0]
        radius = math.hypot(r[0], r[1])
        if radius == 0.0:
            raise ValueError("team.grasp_radius: a grasp at the payload's centre has no outward direction")
        out = r / radius
        grasp = q_o[:2] + r
        arm_base = grasp + team["arm_base_distance"] * out
        heading = math.atan2(-out[1], -out[0])
        c, s = math.cos(heading), math.sin(heading)
        local = grasp - arm_base
        local = np.array([c * local[0] + s * local[1], -s * local[0] + c * local[1]])
        q1, q2 = planar.planar_arm_inverse(local, params.l_a, params.l_b, elbow=elbow)
        axle = arm_base - params.arm_offset * np.array([c, s])
        robots.append([axle[0], axle[1], heading, float(q1), float(q2)])
    return np.array(robots), q_o


def world_config(values):
    """The engines' world description (mmlab.sim.pymunk_world.default_config's keys, pin grasps) of a scenario."""
    params = robot_params(values)
    q, q_o = start(values, params)
    cfg = default_config(params)
    pay, sim = values["payload"], values["simulation"]
    cfg.update({"beam_length": pay["side"], "beam_width": pay["side"], "beam_mass": pay["mass"],
                "beam_pose": [float(v) for v in q_o], "dt": sim["dt"], "substeps": int(sim["substeps"]),
                "robots": [{"point": [float(a), float(b)], "pin": True, "q": [float(v) for v in q[k]]}
                           for k, (a, b) in enumerate(grasp_points(values))]})
    return cfg


def make_world(values, engine):
    return world_for(world_config(values), engine)


def world_for(cfg, engine):
    """The world of ``engine`` (lab or pymunk) for the world description ``cfg``."""
    if engine == "pymunk":
        return PymunkPairWorld(cfg)
    if engine == "lab":
        return LabPairWorld(cfg)
    raise ValueError("simulation.engine: {!r} is not lab or pymunk".format(engine))


def _smoothstep(x):
    if x <= 0.0:
        return 0.0, 0.0, 0.0
    if x >= 1.0:
        return 1.0, 0.0, 0.0
    return 3.0 * x * x - 2.0 * x ** 3, 6.0 * x - 6.0 * x * x, 6.0 - 12.0 * x


def raw_reference(t, values):
    """The desired payload pose r(t) = [x, y, phi] before the filter: the start held until ``start_time``, then a
    straight line in ``direction`` at ``speed`` with a sideways sway and a heading oscillation, both faded in
    (with the speed) over ``ramp`` by a smoothstep."""
    ref, pose = values["reference"], values["payload"]["start"]
    tau = t - ref["start_time"]
    if tau <= 0.0:
        return [pose["x"], pose["y"], pose["phi"]]
    ramp = ref["ramp"]
    x = tau / ramp
    if x < 1.0:  # the integral of speed * smoothstep(tau / ramp): ramp (x^3 - x^4 / 2)
        distance = ref["speed"] * ramp * (x ** 3 - 0.5 * x ** 4)
    else:
        distance = ref["speed"] * (0.5 * ramp + (tau - ramp))
    envelope = _smoothstep(x)[0]
    wave = math.sin(2.0 * math.pi * ref["frequency"] * tau) * envelope
    c, s = math.cos(ref["direction"]), math.sin(ref["direction"])
    side = ref["amplitude"] * wave
    return [pose["x"] + distance * c - side * s, pose["y"] + distance * s + side * c,
            pose["phi"] + ref["heading_amplitude"] * wave]


def _object_gains(values):
    oc = values["object_control"]
    ad = oc["adaptation"]
    order = (("mass", 1), ("inertia", 1), ("bias_force", 2), ("bias_moment", 1))
    gamma, lower, upper, initial = [], [], [], []
    for name, count in order:
        for _ in range(count):
            gamma.append(ad[name]["gain"])
            lower.append(ad[name]["min"])
            upper.append(ad[name]["max"])
            initial.append(ad[name]["initial"])
    gains = law.ObjectGains(list(oc["k_s1"]) + [oc["k_s1_heading"]], list(oc["K_d"]) + [oc["K_d_heading"]],
                            gamma, lower, upper, oc["robust_sigma"])
    return gains, initial


class _Bases(object):
    """The bases' null-space laws, with the delay lines of their look-ahead velocities."""

    def __init__(self, values, q0, q_o0, dt):
        bases, com = values["bases"], values["communication"]
        self.law, self.d = bases["law"], bases["look_ahead"]
        self.k_pv, self.k_bp = bases["k_pv"], bases["k_bp"]
        self.k_c, self.k_pin, self.pinned = bases["consensus_gain"], bases["pin_gain"], int(bases["pinned_robot"])
        self.beta = bases["mix_weight"]
        self.delay = com["delay"]
        self.graph = adjacency(values)
        n = len(q0)
        self.neighbours = [[(j, self.graph[i][j]) for j in range(n) if self.graph[i][j] > 0.0] for i in range(n)]
        c, s = math.cos(q_o0[2]), math.sin(q_o0[2])
        self.offsets = []
        for q in q0:
            p, _, _ = law.look_ahead(q, (0.0, 0.0), self.d)
            dx, dy = p[0] - q_o0[0], p[1] - q_o0[1]
            self.offsets.append((c * dx + s * dy, -s * dx + c * dy))
        self.lines = [DelayLine(dt, max(self.delay, dt), (0.0, 0.0)) for _ in range(n)]

    def commands(self, t, q, nu, x_d, v_d, a_d):
        """Each base's null-space acceleration u_N (N, 4), and the look-ahead points' (positions, velocities,
        references) for the record."""
        n = len(q)
        points, velocities = [], []
        for k in range(n):
            p, v, _ = law.look_ahead(q[k], nu[k], self.d)
            points.append(p)
            velocities.append(v)
            self.lines[k].push(t, (float(v[0]), float(v[1])))
        out, refs = [], []
        for k in range(n):
            ref = law.formation_reference(x_d, v_d, a_d, self.offsets[k])
            refs.append(ref[0])
            track = law.tracking_acceleration(points[k], velocities[k], ref, self.k_pv, self.k_bp)
            if self.law == "tracking":
                acc = track
            else:
                heard = [self.lines[j].read(self.delay) for j, _ in self.neighbours[k]]
                agree = np.array(consensus.consensus_acceleration(velocities[k], heard,
                                                                  [w for _, w in self.neighbours[k]], self.k_c))
                if self.law == "consensus":
                    acc = agree
                elif self.law == "pinned":
                    acc = agree + (np.array(consensus.pinned_acceleration(velocities[k], ref[1], self.k_pin))
                                   if k == self.pinned else 0.0)
                else:
                    acc = self.beta * track + (1.0 - self.beta) * agree
            out.append(law.base_acceleration_for(q[k], nu[k], acc, self.d))
        return np.array(out), np.array(points), np.array(velocities), np.array(refs)


RECORD = ("t", "q", "nu", "payload", "payload_velocity", "reference", "error", "wrench", "forces", "grasp_forces",
          "internal_command", "internal_measured", "tau", "look_ahead", "look_ahead_velocity", "look_ahead_reference",
          "estimate", "grasp_residual")


def simulate(values, engine, progress=None, share=(0.0, 1.0)):
    """Run the scenario's loop in ``engine``: (dict of arrays, reason or None, stop time or None)."""
    params = robot_params(values)
    world = make_world(values, engine)
    sim = values["simulation"]
    dt = float(sim["dt"])
    steps = int(round(sim["duration"] / dt))
    points = grasp_points(values)
    n = len(points)
    dist = values["distribution"]
    weights, squeeze, mode = robot_weights(values), dist["squeeze"], dist["mode"]
    state = world.state()
    q, nu = state["q"], state["nu"]
    q_o, v_o = state["beam"], state["beam_velocity"]
    gains, initial = _object_gains(values)
    controller = law.ObjectController(gains, initial)
    reference = law.ReferenceFilter(values["reference"]["filter_time_constant"], raw_reference(0.0, values))
    x_d, v_d, a_d = list(reference.position), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    bases = _Bases(values, q, q_o, dt)
    rows = {name: [] for name in RECORD}
    grasp_forces = np.zeros((n, 2))
    reason = stop = None
    every = max(1, steps // PROGRESS_CALLS)
    for k in range(steps + 1):
        t = k * dt
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(nu)) and np.all(np.isfinite(q_o))
                and np.all(np.isfinite(v_o)) and np.all(np.isfinite(grasp_forces))):
            reason, stop = "the state became non-finite at t = {:.3f} s".format(t), t
            break
        bent = np.abs(np.sin(q[:, 4]))
        if bent.min() < SINGULAR_SIN_Q2:
            who = int(np.argmin(bent))
            reason = ("robot {}'s arm reached a singular posture at t = {:.3f} s (|sin q2| = {:.3f}: stretched or "
                      "folded, where its end effector's inertia is unbounded)").format(who, t, bent[who])
            stop = t
            break
        terms = law.operational_space(q, nu, params)  # all robots at once (batch-first)
        known_mass, known_bias = law.object_model(q_o[2], v_o[2], points, terms[0].inertia)
        command = controller.command(q_o, v_o, x_d, v_d, a_d, known_mass, known_bias, np.zeros(3), dt)
        forces = law.distribute(command.wrench, q_o[2], points, weights, squeeze, mode)
        u_null, look, look_v, look_ref = bases.commands(t, q, nu, x_d, v_d, a_d)
        tau = law.operational_space_torques(q, nu, forces, u_null, params, terms)[0]
        on_payload = -grasp_forces  # the robots' force on the payload over the last step
        rows["t"].append(t)
        rows["q"].append(q.copy())
        rows["nu"].append(nu.copy())
        rows["payload"].append(np.array(q_o, dtype=float))
        rows["payload_velocity"].append(np.array(v_o, dtype=float))
        rows["reference"].append(np.array(x_d, dtype=float))
        rows["error"].append(command.error)
        rows["wrench"].append(command.wrench)
        rows["forces"].append(forces)
        rows["grasp_forces"].append(on_payload)
        rows["internal_command"].append(law.split_forces(forces, q_o[2], points, weights).internal)
        rows["internal_measured"].append(law.split_forces(on_payload, q_o[2], points, weights).internal)
        rows["tau"].append(tau)
        rows["look_ahead"].append(look)
        rows["look_ahead_velocity"].append(look_v)
        rows["look_ahead_reference"].append(look_ref)
        rows["estimate"].append(np.array(command.estimate))
        rows["grasp_residual"].append(float(np.max(np.abs(state["grasp_residual"]))))
        if k == steps:
            break
        if not np.all(np.isfinite(tau)):
            reason, stop = "the torques became non-finite at t = {:.3f} s".format(t), t
            break
        state = world.step(tau)
        q, nu, q_o, v_o = state["q"], state["nu"], state["beam"], state["beam_velocity"]
        grasp_forces = np.asarray(state["wrench_world"], dtype=float)[:, :2]
        x_d, v_d, a_d = reference.step(raw_reference(t + dt, values), dt)
        if progress is not None and k % every == 0:
            progress(share[0] + share[1] * k / float(steps))
    if not rows["t"]:
        raise ValueError("the run could not take its first step: {}".format(reason))
    return {name: np.array(value) for name, value in rows.items()}, reason, stop


def internal_rms(internal):
    """The RMS over time of the internal forces' size, sqrt(mean_t sum_k |f_int,k|^2) [N]."""
    return float(np.sqrt(np.mean(np.sum(internal ** 2, axis=(1, 2)))))


def force_similarity(forces):
    """(the ratio of the largest to the smallest robot's RMS force, the smallest correlation between two robots'
    force histories along world x, the path's direction in the default run) of the robots' commanded forces
    (T, N, 2): paper 2's claim (its Fig. 8, the slaves' inputs of eq. 72) that they are of one level and in phase."""
    with np.errstate(over="ignore", invalid="ignore"):   # a diverged run's forces: the measures become None
        return _force_similarity(forces)


def _force_similarity(forces):
    size = np.sqrt(np.mean(np.sum(forces ** 2, axis=2), axis=0))
    n = forces.shape[1]
    corr = 1.0
    for i in range(n):
        for j in range(i):
            a, b = forces[:, i, 0] - forces[:, i, 0].mean(), forces[:, j, 0] - forces[:, j, 0].mean()
            den = math.sqrt(float(a @ a) * float(b @ b))
            if den > 0.0:
                corr = min(corr, float(a @ b) / den)
    return float(size.max() / size.min()), corr


def disagreement(velocities):
    """max_k |V_k - mean V| over time (T,) [m/s]: how far the bases' look-ahead velocities are from consensus."""
    mean = velocities.mean(axis=1, keepdims=True)
    return np.max(np.linalg.norm(velocities - mean, axis=2), axis=1)


def team_metrics(s, status, engine, values):
    t = s["t"]
    err = s["error"]
    late = t >= values["reference"]["start_time"] + CONSENSUS_SETTLE
    ratio, corr = force_similarity(s["forces"]) if len(t) > 2 else (float("nan"), float("nan"))
    spread = disagreement(s["look_ahead_velocity"])
    metrics = {
        "engine": engine, "status": status, "duration": float(t[-1]),
        "object_error_max": float(np.max(np.hypot(err[:, 0], err[:, 1]))),
        "object_error_rms": float(np.sqrt(np.mean(err[:, 0] ** 2 + err[:, 1] ** 2))),
        "heading_error_max": float(np.max(np.abs(err[:, 2]))),
        "payload_travel": float(np.hypot(*(s["payload"][-1, :2] - s["payload"][0, :2]))),
        "force_rms_ratio": ratio, "force_correlation": corr,
        "internal_rms_command": internal_rms(s["internal_command"]),
        "internal_rms_measured": internal_rms(s["internal_measured"][1:]) if len(t) > 1 else 0.0,
        "force_peak": float(np.max(np.linalg.norm(s["grasp_forces"], axis=2))),
        "torque_peak": float(np.max(np.abs(s["tau"]))),
        "base_error_max": float(np.max(np.linalg.norm(s["look_ahead"] - s["look_ahead_reference"], axis=2))),
        "velocity_disagreement_max": float(spread[late].max()) if np.any(late) else float("nan"),
        "velocity_disagreement_end": float(spread[-1]),
        "grasp_residual_max": float(np.max(s["grasp_residual"])),
        "mass_estimate_end": float(s["estimate"][-1, 0]),
    }
    return _defined(metrics)


def _defined(metrics):
    """A measure a run does not define (consensus before the settling time, a correlation of constant forces) or one
    that overflowed in a diverged run becomes None (null on the page, "not defined"), never NaN or infinity."""
    return {key: (None if isinstance(value, float) and not math.isfinite(value) else value)
            for key, value in metrics.items()}


def _series(rec):
    """The recorded arrays as the trace's series: the team's own, and one set per robot k (suffix ``_k``)."""
    out = {"t": rec["t"], "payload": rec["payload"], "payload_velocity": rec["payload_velocity"],
           "reference": rec["reference"], "error": rec["error"], "wrench": rec["wrench"], "estimate": rec["estimate"],
           "grasp_residual": rec["grasp_residual"], "disagreement": disagreement(rec["look_ahead_velocity"])}
    for k in range(rec["q"].shape[1]):
        for name, key in (("q", "q"), ("nu", "nu"), ("force", "forces"), ("grasp_force", "grasp_forces"),
                          ("internal", "internal_measured"), ("internal_command", "internal_command"), ("tau", "tau"),
                          ("look_ahead", "look_ahead"), ("look_ahead_velocity", "look_ahead_velocity"),
                          ("look_ahead_reference", "look_ahead_reference")):
            out["{}_{}".format(name, k)] = rec[key][:, k]
    return out


def _columns(n):
    columns = {"payload": [("x_o", "m"), ("y_o", "m"), ("phi_o", "rad")],
               "payload_velocity": [("vx_o", "m/s"), ("vy_o", "m/s"), ("omega_o", "rad/s")],
               "reference": [("x_od", "m"), ("y_od", "m"), ("phi_od", "rad")],
               "error": [("e_x", "m"), ("e_y", "m"), ("e_phi", "rad")],
               "wrench": [("uS_x", "N"), ("uS_y", "N"), ("uS_m", "N m")],
               "estimate": [("m_o_hat", "kg"), ("I_o_hat", "kg m^2"), ("b_x_hat", "N"), ("b_y_hat", "N"),
                            ("b_m_hat", "N m")]}
    for k in range(n):
        columns.update({
            "q_{}".format(k): [(c + "_{}".format(k), u) for c, u in (("x", "m"), ("y", "m"), ("theta", "rad"),
                                                                    ("q1", "rad"), ("q2", "rad"))],
            "nu_{}".format(k): [(c + "_{}".format(k), u) for c, u in (("v", "m/s"), ("omega", "rad/s"),
                                                                     ("dq1", "rad/s"), ("dq2", "rad/s"))],
            "tau_{}".format(k): [(c + "_{}".format(k), "N m") for c in ("tauR", "tauL", "tau1", "tau2")]})
        for name, short, unit in (("force", "u", "N"), ("grasp_force", "f", "N"), ("internal", "fint", "N"),
                                  ("internal_command", "uint", "N"), ("look_ahead", "Xp", "m"),
                                  ("look_ahead_velocity", "Vp", "m/s"), ("look_ahead_reference", "Xpd", "m")):
            columns["{}_{}".format(name, k)] = [("{}x_{}".format(short, k), unit), ("{}y_{}".format(short, k), unit)]
    return columns


def _warnings(values):
    """The scenario's modelling notes as Problems: a graph whose consensus is its roots' velocity only."""
    out = []
    warn = graph.graph_warning(adjacency(values))
    if warn and values["bases"]["law"] != "tracking":
        out.append(Problem("communication.topology", values["communication"]["topology"], warn))
    unused = unused_adjacency(values)
    if unused:
        out.append(Problem("communication.adjacency", values["communication"]["adjacency"], unused))
    return out


def run(scenario, progress=None, fast=True):
    """Simulate a team_transport scenario: a Trace (series per robot with the suffix _k; metrics
    :func:`team_metrics`; ``details["compare"]`` the other engine's payload path and forces when asked).
    ``fast`` (default) runs :func:`simulate_fast`, the float twins; False the NumPy reference :func:`simulate`."""
    values = scenario.values
    sim = values["simulation"]
    engine = sim["engine"]
    params = robot_params(values)
    compare = sim.get("compare_engine", "none")
    comparing = compare not in (None, "none", engine)
    warnings = preflight(scenario)
    simulate_run = simulate_fast if fast else simulate
    recorded, reason, stop = simulate_run(values, engine, progress, (0.0, 0.5 if comparing else 1.0))
    status = {"diverged": reason is not None, "diverged_at": stop, "reason": reason}
    metrics = team_metrics(recorded, "diverged" if reason else "ok", engine, values)
    pay = values["payload"]
    details = {"payload": {"side": pay["side"], "mass": pay["mass"]}, "engine": engine,
               "grasp_points": [list(p) for p in grasp_points(values)], "adjacency": adjacency(values),
               "delay": values["communication"]["delay"], "look_ahead": values["bases"]["look_ahead"]}
    if comparing:
        try:
            other, why, _ = simulate_run(values, compare, progress, (0.5, 0.5))
        except PymunkMissing as error:
            warnings.append(Problem("simulation.compare_engine", compare, (
                "the comparison with {} could not run here: {}").format(ENGINE_NAMES[compare], error)))
        else:
            n = min(len(other["t"]), len(recorded["t"]))
            details["compare"] = {"engine": compare, "t": other["t"], "payload": other["payload"],
                                  "grasp_forces": other["grasp_forces"], "reason": why}
            metrics["compare_engine"] = compare
            metrics["compare_payload_max"] = float(np.max(np.hypot(
                *(other["payload"][:n, :2] - recorded["payload"][:n, :2]).T)))
            metrics["compare_force_max"] = float(np.max(np.abs(other["grasp_forces"][1:n]
                                                               - recorded["grasp_forces"][1:n])))
    if progress is not None:
        progress(1.0)
    return Trace("team_transport", _series(recorded), _defined(metrics), status, _columns(recorded["q"].shape[1]),
                 params=params, warnings=warnings, details=details)


def preflight(scenario):
    """Warnings (not refusals): a communication graph on which the bases agree only on its roots' velocity; an
    adjacency given but not used."""
    return _warnings(scenario.values)


# --- the fast path (lab issue 13): simulate's loop on floats ------------------------------------------------------
#
# The same loop as simulate, step for step, with the laws' float twins (mmlab.sim._kernel's team section) instead of
# the NumPy laws, the lab engine's kernel stepped directly on its state (a list of floats), and every sample one
# flat row of an array("d") buffer, the arrays built once at the end.  tests/core/test_team_kernel.py holds it equal
# to simulate (every recorded array, whole runs, to 1e-9).


class _FloatBases(_Bases):
    """:class:`_Bases` (the same graph, formation offsets and delay lines) with its laws on floats."""

    def __init__(self, values, q0, q_o0, dt):
        _Bases.__init__(self, values, q0, q_o0, dt)
        # plain floats: a NumPy scalar here would carry NumPy's per-operation cost into every law and the engine's
        # kernel downstream (measured: it doubled the kernel's time per step)
        self.offsets = [(float(a), float(b)) for a, b in self.offsets]
        for name in ("k_pv", "k_bp", "k_c", "k_pin", "beta", "d", "delay"):
            setattr(self, name, float(getattr(self, name)))

    def commands_floats(self, t, q, nu, x_d, v_d, a_d):
        """:meth:`_Bases.commands` on flat lists q (5 N) and nu (4 N): each base's u_N as a 4-tuple, and the
        look-ahead points' positions, velocities and references, each a flat list (2 N).  The tracking law reads no
        delay line, so it feeds none (what the lines hold changes nothing it returns)."""
        n, d, law_name, lines = len(self.offsets), self.d, self.law, self.lines
        looks = [_kernel.look_ahead_floats(q[5 * k:5 * k + 3], nu[4 * k:4 * k + 2], d) for k in range(n)]
        if law_name != "tracking":
            for line, look in zip(lines, looks):
                line.push(t, look[1])
        out, positions, velocities, refs = [], [], [], []
        formation, tracking, base = (_kernel.formation_reference_floats, _kernel.tracking_acceleration_floats,
                                     _kernel.base_acceleration_floats)
        for k in range(n):
            position, velocity, bias = looks[k]
            ref = formation(x_d, v_d, a_d, self.offsets[k])
            acc = tracking(position, velocity, ref, self.k_pv, self.k_bp)
            if law_name != "tracking":
                heard = [lines[j].read(self.delay) for j, _ in self.neighbours[k]]
                agree = consensus.consensus_acceleration(velocity, heard, [w for _, w in self.neighbours[k]],
                                                         self.k_c)
                if law_name == "consensus":
                    acc = agree
                elif law_name == "pinned":
                    if k == self.pinned:
                        pin = consensus.pinned_acceleration(velocity, ref[1], self.k_pin)
                        acc = (agree[0] + pin[0], agree[1] + pin[1])
                    else:
                        acc = agree
                else:
                    beta = self.beta
                    acc = (beta * acc[0] + (1.0 - beta) * agree[0], beta * acc[1] + (1.0 - beta) * agree[1])
            out.append(base(q[5 * k + 2], bias, acc, d) + (0.0, 0.0))
            positions += position
            velocities += velocity
            refs += ref[0]
        return out, positions, velocities, refs


class _LabTeamStepper(object):
    """The lab engine on floats: s = z + w advanced by :func:`mmlab.sim._kernel.chain_rk4_step_floats` (what
    :meth:`mmlab.sim.pair_lab_engine.LabPairWorld.step` does on its fast path, without its arrays)."""

    def __init__(self, world):
        self.world, self.chain, self.n, self.dt = world, world._chain(), world.n, world.dt
        self.s = world.z.tolist() + world.w.tolist()

    def _sample(self, forces):
        s, n = self.s, self.n
        residual = max(map(abs, _kernel.chain_residual_floats(s, self.chain)))
        return s[:5 * n], s[5 * n + 3:9 * n + 3], s[5 * n:5 * n + 3], s[9 * n + 3:], residual, forces

    def start(self):
        return self._sample([0.0] * (2 * self.n))

    def step(self, tau):
        if not math.isfinite(sum(tau)):
            raise ValueError("tau: every entry must be finite, got {}".format(tau))
        self.s, wrench = _kernel.chain_rk4_step_floats(self.s, tau, self.dt, self.chain)
        self.world.time += self.dt
        forces = []
        for k in range(self.n):
            forces += (wrench[3 * k], wrench[3 * k + 1])
        return self._sample(forces)

    def finish(self):
        """The world's arrays set to the last state, as its step() leaves them."""
        size = 5 * self.n + 3
        self.world.z, self.world.w = np.array(self.s[:size]), np.array(self.s[size:])


class _WorldTeamStepper(object):
    """Any engine through its world's step() and state() (pymunk's), the arrays turned to lists."""

    def __init__(self, world):
        self.world, self.n = world, len(world.config["robots"])

    def _sample(self, state, forces):
        return (state["q"].ravel().tolist(), state["nu"].ravel().tolist(),
                np.asarray(state["beam"], dtype=float).tolist(),
                np.asarray(state["beam_velocity"], dtype=float).tolist(),
                float(np.max(np.abs(state["grasp_residual"]))), forces)

    def start(self):
        return self._sample(self.world.state(), [0.0] * (2 * self.n))

    def step(self, tau):
        state = self.world.step(np.array(tau).reshape(self.n, 4))
        return self._sample(state, np.asarray(state["wrench_world"], dtype=float)[:, :2].ravel().tolist())

    def finish(self):
        pass


def _fast_row(n):
    """The columns of one recorded row of :func:`simulate_fast`: (name, width, shape of one sample)."""
    return (("t", 1, ()), ("q", 5 * n, (n, 5)), ("nu", 4 * n, (n, 4)), ("payload", 3, (3,)),
            ("payload_velocity", 3, (3,)), ("reference", 3, (3,)), ("error", 3, (3,)), ("wrench", 3, (3,)),
            ("forces", 2 * n, (n, 2)), ("grasp_forces", 2 * n, (n, 2)), ("internal_command", 2 * n, (n, 2)),
            ("internal_measured", 2 * n, (n, 2)), ("tau", 4 * n, (n, 4)), ("look_ahead", 2 * n, (n, 2)),
            ("look_ahead_velocity", 2 * n, (n, 2)), ("look_ahead_reference", 2 * n, (n, 2)), ("estimate", 5, (5,)),
            ("grasp_residual", 1, ()))


def _unpack_fast(rows, n):
    layout = _fast_row(n)
    width = sum(w for _, w, _ in layout)
    table = np.frombuffer(rows, dtype=float).reshape(-1, width)
    out, at, count = {}, 0, len(table)
    for name, w, shape in layout:
        out[name] = table[:, at:at + w].reshape((count,) + shape).copy()
        at += w
    return out


class _FloatTeam(object):
    """The team's laws on floats for one run, built once from the scenario (the slaves of :func:`simulate_fast` and
    of the teleoperation run): ``start()`` the engine's first sample, ``commands(...)`` one step's laws,
    ``record(...)`` one step's row.  The checks the NumPy laws make at every step that do not change during a run
    (the weights, the grasps' rank, the distribution mode, d_p != 0) are made here, once, with the same errors."""

    def __init__(self, values, world, engine):
        params = robot_params(values)
        self.robot = _kernel.team_robot(params)
        self.dt = float(values["simulation"]["dt"])
        self.points = [(float(a), float(b)) for a, b in grasp_points(values)]
        self.n = n = len(self.points)
        dist = values["distribution"]
        self.squeeze, mode = float(dist["squeeze"]), dist["mode"]
        self.weights = law.check_weights(robot_weights(values), n).tolist()
        if mode not in law.DISTRIBUTIONS:
            raise ValueError("mode: {!r} is not one of {}".format(mode, ", ".join(law.DISTRIBUTIONS)))
        self.naive = mode == "naive"
        self.stepper = _LabTeamStepper(world) if engine == "lab" else _WorldTeamStepper(world)
        self.first = self.stepper.start()
        q, q_o = self.first[0], self.first[2]
        # the grasp map's rank (the distribution's refusal; its condition number is the same at every heading)
        law.weighted_pseudo_inverse(law.grasp_map(q_o[2], self.points), self.weights)
        gains, initial = _object_gains(values)
        self.estimate = tuple(law.ObjectController(gains, initial).estimate)   # the law's own checks of the box
        self.object_gains = _kernel.object_gains_floats(gains)
        self.bases = _FloatBases(values, np.array(q).reshape(n, 5), np.array(q_o), self.dt)
        if self.bases.d == 0.0:
            _kernel.base_acceleration_floats(0.0, (0.0, 0.0), (0.0, 0.0), self.bases.d)   # raises the law's error

    def singular(self, q, t):
        """The stop reason when an arm is (nearly) stretched or folded, else None."""
        bent = [abs(math.sin(q[5 * i + 4])) for i in range(self.n)]
        least = min(bent)
        if least < SINGULAR_SIN_Q2:
            who = bent.index(least)
            return ("robot {}'s arm reached a singular posture at t = {:.3f} s (|sin q2| = {:.3f}: stretched or "
                    "folded, where its end effector's inertia is unbounded)").format(who, t, least)
        return None

    def commands(self, t, q, nu, q_o, v_o, x_d, v_d, a_d, environment):
        """One step of the laws (``environment`` the measured wrench F_e the object law compensates, (3,)):
        (wrench, error, frame, forces, (u_null, look, look_v, look_ref), tau); advances the payload estimate."""
        n, robot, points = self.n, self.robot, self.points
        space, torques = _kernel.operational_space_floats, _kernel.operational_space_torques_floats
        terms = [space(q[5 * i:5 * i + 5], nu[4 * i:4 * i + 4], robot) for i in range(n)]
        known_mass, known_bias = _kernel.object_model_floats(q_o[2], v_o[2], points, [term[4] for term in terms])
        wrench, error, _, self.estimate, _ = _kernel.object_command_floats(
            self.estimate, q_o, v_o, x_d, v_d, a_d, known_mass, known_bias, environment, self.dt, self.object_gains)
        frame = _kernel.grasp_frame_floats(q_o[2], points, self.weights)
        forces = _kernel.distribute_floats(frame, wrench, self.squeeze, self.naive)
        bases = self.bases.commands_floats(t, q, nu, x_d, v_d, a_d)
        u_null = bases[0]
        tau = []
        for i in range(n):
            tau += torques(terms[i], forces[2 * i:2 * i + 2], u_null[i], robot)
        return wrench, error, frame, forces, bases, tau

    def record(self, extend, t, q, nu, q_o, v_o, x_d, out, grasp_forces, residual):
        """Append one row of :func:`_fast_row`'s columns (``out`` what :meth:`commands` returned)."""
        wrench, error, frame, forces, (_, look, look_v, look_ref), tau = out
        on_payload = [-f for f in grasp_forces]  # the robots' force on the payload over the last step
        extend((t,))
        extend(q)
        extend(nu)
        extend(q_o)
        extend(v_o)
        extend(x_d)
        extend(error)
        extend(wrench)
        extend(forces)
        extend(on_payload)
        extend(_kernel.internal_part_floats(frame, forces))
        extend(_kernel.internal_part_floats(frame, on_payload))
        extend(tau)
        extend(look)
        extend(look_v)
        extend(look_ref)
        extend(self.estimate)
        extend((residual,))


def simulate_fast(values, engine, progress=None, share=(0.0, 1.0)):
    """:func:`simulate` on floats: the same (dict of arrays, reason or None, stop time or None), the same keys and
    shapes, from the laws' float twins (:mod:`mmlab.sim._kernel`, through :class:`_FloatTeam`), the lab engine's
    kernel called directly (pymunk through its world's step()) and one flat row of floats per sample."""
    team = _FloatTeam(values, make_world(values, engine), engine)
    sim = values["simulation"]
    dt = team.dt
    steps = int(round(sim["duration"] / dt))
    q, nu, q_o, v_o, residual, grasp_forces = team.first
    reference = law.ReferenceFilter(values["reference"]["filter_time_constant"], raw_reference(0.0, values))
    x_d, v_d, a_d = list(reference.position), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    no_environment = (0.0, 0.0, 0.0)
    rows, count, reason, stop = array("d"), 0, None, None
    every = max(1, steps // PROGRESS_CALLS)
    isfinite = math.isfinite
    for k in range(steps + 1):
        t = k * dt
        if not isfinite(sum(q) + sum(nu) + sum(q_o) + sum(v_o) + sum(grasp_forces)):
            reason, stop = "the state became non-finite at t = {:.3f} s".format(t), t
            break
        reason = team.singular(q, t)
        if reason:
            stop = t
            break
        out = team.commands(t, q, nu, q_o, v_o, x_d, v_d, a_d, no_environment)
        tau = out[-1]
        team.record(rows.extend, t, q, nu, q_o, v_o, x_d, out, grasp_forces, residual)
        count += 1
        if k == steps:
            break
        if not isfinite(sum(tau)):
            reason, stop = "the torques became non-finite at t = {:.3f} s".format(t), t
            break
        q, nu, q_o, v_o, residual, grasp_forces = team.stepper.step(tau)
        x_d, v_d, a_d = reference.step(raw_reference(t + dt, values), dt)
        if progress is not None and k % every == 0:
            progress(share[0] + share[1] * k / float(steps))
    if not count:
        raise ValueError("the run could not take its first step: {}".format(reason))
    team.stepper.finish()
    return _unpack_fast(rows, team.n), reason, stop
