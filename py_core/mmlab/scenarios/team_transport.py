"""The file format of a ``team_transport`` scenario: N planar mobile manipulators carrying one payload, paper 2's
slave side (object-level adaptive robust control, the weighted distribution with a squeeze, the bases in the null
space with delayed consensus; lab issue 13).

Run by :mod:`mmlab.sim.team_transport`, shown by :mod:`mmlab.viz.team_transport`, laws in
:mod:`mmlab.control.team_transport` and :mod:`mmlab.control.consensus`.  Robot k (0 to N - 1) pins its end
effector to the payload at ``team.grasp_angles[k]`` (default: evenly spaced from ``team.first_angle``) on a circle
of radius ``team.grasp_radius`` about the payload's centre; it stands outside that point, facing the payload's
centre, its arm base ``team.arm_base_distance`` further out, its elbow bent to ``team.elbow``'s side.
"""
from __future__ import annotations

import math

from ..params import PLANAR_PRESETS
from . import graph as consensus
from .common import header, live_and_compare_checks, step_count
from .fields import Choice, Matrix, Problem, Quantity, Section, Text, Vector

ENGINES = ("lab", "pymunk")
DISTRIBUTIONS = ("weighted", "naive")  # mmlab.control.team_transport.distribute's modes
BASE_LAWS = ("tracking", "consensus", "pinned", "mix")  # mmlab.sim.team_transport's base laws
MAX_ROBOTS = 6


def _estimate(name, unit, doc, low, high, step):
    return Section({
        "initial": Quantity(unit, "The estimate's start value of the {}.".format(doc), low, high,
                            label="{} estimate start".format(name), step=step),
        "min": Quantity(unit, "The lower bound of the {} (the projection keeps the estimate above).".format(doc),
                        low, high, label="{} lower bound".format(name), step=step),
        "max": Quantity(unit, "The upper bound of the {} (the projection keeps the estimate below).".format(doc),
                        low, high, label="{} upper bound".format(name), step=step),
        "gain": Quantity("", "Adaptation gain Gamma of the {} (0: no adaptation).".format(doc), 0.0, 1.0e4,
                         label="{} adaptation gain".format(name), step=0.1),
    }, "The {}: its estimate's start, bounds and adaptation gain.".format(doc))


SCHEMA = Section(dict(header(
    "team_transport", "N planar mobile manipulators carrying one payload: paper 2's slave side (object-level "
                      "adaptive robust control, the weighted distribution, the bases' delayed consensus)."), **{
    "robot": Section({"preset": Choice(list(PLANAR_PRESETS), "The planar robot (mmlab.params.planar_preset): "
                                                             "paper 2's Table 1 robot or the thesis's.")},
                     "Every robot of the team (all alike)."),
    "team": Section({
        "count": Quantity("", "How many robots carry the payload (N).", 2, MAX_ROBOTS, integer=True,
                          label="robots N", tex="robots $N$"),
        "grasp_radius": Quantity("m", "Radius of the circle, about the payload's centre, on which the grasps lie.",
                                 0.0, 5.0, exclusive_minimum=True, label="grasp radius", step=0.01),
        "first_angle": Quantity("rad", "Where robot 0 grasps, as an angle from the payload's x axis; the others "
                                       "follow evenly spaced (unless grasp_angles is given).", -math.pi, math.pi,
                                label="first grasp angle", step=0.01),
        "grasp_angles": Vector("rad", "Each robot's grasp angle on the circle, one per robot (instead of evenly "
                                      "spaced).", -math.pi, math.pi, length=(2, MAX_ROBOTS), label="grasp angles"),
        "arm_base_distance": Quantity("m", "How far outside its grasp point each arm base stands, along the "
                                           "radius.", 0.0, 10.0, exclusive_minimum=True, label="arm base distance",
                                      step=0.01),
        "elbow": Choice(["left", "right"], "Which side each elbow bends to, seen from its arm base looking at the "
                                           "payload."),
    }, "The team and its grasps.", optional=("grasp_angles",)),
    "payload": Section({
        "mass": Quantity("kg", "Mass m_o of the payload.", 0.0, 1000.0, exclusive_minimum=True,
                         label="payload mass", step=0.1),
        "side": Quantity("m", "Side of the square plate (its yaw inertia m_o side^2 / 6).", 0.0, 10.0,
                         exclusive_minimum=True, label="payload side", step=0.01),
        "start": Section({
            "x": Quantity("m", "The payload centre's start x_o.", -100.0, 100.0, label="payload start x", step=0.01),
            "y": Quantity("m", "The payload centre's start y_o.", -100.0, 100.0, label="payload start y", step=0.01),
            "phi": Quantity("rad", "The payload's start heading phi_o.", -math.pi, math.pi,
                            label="payload start heading", step=0.01),
        }, "The payload's start pose (everything at rest)."),
    }, "The carried payload: a uniform square plate, pinned at the grasps."),
    "reference": Section({
        "start_time": Quantity("s", "When the desired path starts to move (before: hold the start).", 0.0, 600.0,
                               label="reference start", step=0.1),
        "ramp": Quantity("s", "How long the path takes to reach its speed and sway (a smooth ramp).", 0.0, 60.0,
                         exclusive_minimum=True, label="ramp time", step=0.1),
        "speed": Quantity("m/s", "The path's speed along its direction after the ramp.", 0.0, 2.0,
                          label="path speed", step=0.01),
        "direction": Quantity("rad", "The direction the path travels, in the world.", -math.pi, math.pi,
                              label="path direction", step=0.01),
        "amplitude": Quantity("m", "Amplitude of the sideways sway across the direction of travel.", 0.0, 2.0,
                              label="sway amplitude", step=0.01),
        "heading_amplitude": Quantity("rad", "Amplitude of the payload's heading oscillation about its start.",
                                      0.0, 1.0, label="heading sway", step=0.01),
        "frequency": Quantity("Hz", "Frequency of the sway and the heading oscillation.", 0.0, 2.0,
                              label="sway frequency", step=0.01),
        "filter_time_constant": Quantity("s", "tau_r of the reference filter H_r(s) = 1/(tau_r s + 1)^2.", 0.0,
                                         1.0, exclusive_minimum=True, label="filter tau_r", step=0.001),
    }, "The desired payload path x_od: a straight line with a sideways sway, smoothed by paper 2's H_r."),
    "object_control": Section({
        "k_s1": Vector("1/s", "k_s1 on x and y: s = e' + k_s1 e.", 0.0, 1000.0, length=2, exclusive_minimum=True,
                       label="k_s1 (x, y)"),
        "k_s1_heading": Quantity("1/s", "k_s1 on the heading.", 0.0, 1000.0, exclusive_minimum=True,
                                 label="k_s1 heading", step=0.5),
        "K_d": Vector("N s/m", "K_d on x and y: u_S = ... - K_d s.", 0.0, 1.0e5, length=2, exclusive_minimum=True,
                      label="K_d (x, y)"),
        "K_d_heading": Quantity("N m s/rad", "K_d on the heading.", 0.0, 1.0e5, exclusive_minimum=True,
                                label="K_d heading", step=1.0),
        "robust_sigma": Quantity("N m/s", "sigma of the robust term u_r = -(h^2 / (4 sigma)) s (paper 2 eq. 68).",
                                 0.0, 1.0e6, exclusive_minimum=True, label="robust sigma", step=1.0),
        "adaptation": Section({
            "mass": _estimate("mass", "kg", "payload's mass m_o", 0.0, 1000.0, 0.1),
            "inertia": _estimate("inertia", "kg m^2", "payload's yaw inertia I_o", 0.0, 10000.0, 0.1),
            "bias_force": _estimate("bias force", "N", "constant force on the payload (each axis)", -1000.0,
                                    1000.0, 1.0),
            "bias_moment": _estimate("bias moment", "N m", "constant moment on the payload", -1000.0, 1000.0, 1.0),
        }, "The unknown payload parameters theta = [m_o, I_o, b_x, b_y, b_m] and their projection adaptation."),
    }, "The object-level adaptive robust law (paper 2 eqs. 64-66, the corrected adaptation sign)."),
    "distribution": Section({
        "mode": Choice(list(DISTRIBUTIONS), "weighted: U = A# u_S + F_int (paper 2 eq. 72); naive: every robot "
                                            "pushes the whole force command."),
        "weights": Vector("", "The weight w_k of each robot in Q, one per robot (a larger weight carries less), or one "
                              "value for every robot.", 0.0, 1000.0, length=(1, MAX_ROBOTS), exclusive_minimum=True,
                          label="weights Q", tex="weights $Q$"),
        "squeeze": Quantity("N", "The squeeze f_d: each grasp pushed towards the grasps' centroid (< 0 stretches).",
                            -1000.0, 1000.0, label="squeeze f_d", tex="squeeze $f_d$", step=1.0),
    }, "How the object-level wrench is shared among the robots."),
    "bases": Section({
        "law": Choice(list(BASE_LAWS), "tracking (eq. 60), consensus (eq. 61), pinned (consensus plus a pin to the "
                                       "reference velocity for one robot) or mix."),
        "look_ahead": Quantity("m", "d_p: the look-ahead point each base steers, ahead of its axle.", 0.0, 5.0,
                               exclusive_minimum=True, label="look-ahead d_p", step=0.01),
        "k_pv": Quantity("1/s", "k_pv of the tracking law (velocity).", 0.0, 1000.0, label="k_pv", step=0.1),
        "k_bp": Quantity("1/s^2", "k_bp of the tracking law (position).", 0.0, 1000.0, label="k_bp", step=0.1),
        "consensus_gain": Quantity("1/s", "k_c of the consensus law (paper 2's eq. 61 has none: 1/s).", 0.0,
                                   1000.0, label="consensus gain k_c", step=0.1),
        "pin_gain": Quantity("1/s", "k_pin: the pinned robot's pull towards the reference velocity.", 0.0, 1000.0,
                             label="pin gain", step=0.1),
        "pinned_robot": Quantity("", "Which robot knows the reference velocity (law pinned).", 0, MAX_ROBOTS - 1,
                                 integer=True, label="pinned robot"),
        "mix_weight": Quantity("", "beta of law mix: u = beta tracking + (1 - beta) consensus.", 0.0, 1.0,
                               label="mix beta", step=0.05),
    }, "The bases, steered in the null space of the end effectors (paper 2 eqs. 59-61)."),
    "communication": Section({
        "topology": Choice(list(consensus.TOPOLOGIES), "Who hears whom: ring (robot i hears i - 1, paper 2's "
                                                       "topology 1), line, all, or custom (adjacency)."),
        "adjacency": Matrix("", "adjacency[i][j] = w_ij > 0 when robot i hears robot j: the graph of topology "
                                "custom (with another topology it is not used, and the run says so when it differs).",
                            0.0, 100.0, size=(2, MAX_ROBOTS), label="adjacency (topology custom)"),
        "delay": Quantity("s", "T_d: how old a neighbour's velocity is when it arrives.", 0.0, 5.0,
                          label="delay T_d", tex="delay $T_d$", step=0.05),
    }, "The bases' communication graph and its delay.", optional=("adjacency",)),
    "simulation": Section({
        "duration": Quantity("s", "Simulated time.", 0.0, 600.0, exclusive_minimum=True, label="duration"),
        "dt": Quantity("s", "Engine step = control period.", 0.0005, 0.02, label="control period", step=0.0005),
        "engine": Choice(list(ENGINES), "lab (the lab's own planar model; every runtime) or pymunk (CPython and the "
                                        "cdn runtime)."),
        "compare_engine": Choice(["none"] + list(ENGINES), "Also run the scenario in this engine and keep its "
                                                          "payload path and forces beside the run's."),
        "substeps": Quantity("", "pymunk substeps per step.", 1, 50, integer=True, label="pymunk substeps"),
        "live": Section({
            "dt": Quantity("s", "The control period of the page's live re-run.", 0.0005, 0.02,
                           label="live control period", step=0.0005),
            "duration": Quantity("s", "The simulated time of the page's live re-run.", 0.0, 600.0,
                                 exclusive_minimum=True, label="live duration"),
            "engine": Choice(list(ENGINES), "The engine these settings were measured for."),
            "note": Text("What the live settings cost in accuracy, measured on this scenario."),
        }, "The page's live re-run (mmlab.worker.choose_live); the bake never uses it."),
    }, "How the run is simulated.", optional=("compare_engine", "live")),
}), "A team of mobile manipulators carrying one payload.", optional=("description",))


def grasp_angles(values):
    """Each robot's grasp angle on the circle [rad]: ``team.grasp_angles``, or evenly spaced from first_angle."""
    team = values["team"]
    if "grasp_angles" in team:
        return list(team["grasp_angles"])
    n = int(team["count"])
    return [team["first_angle"] + 2.0 * math.pi * k / n for k in range(n)]


def grasp_points(values):
    """The grasp points (a_k, b_k) in the payload's frame [m]."""
    r = values["team"]["grasp_radius"]
    return [(r * math.cos(a), r * math.sin(a)) for a in grasp_angles(values)]


def weights(values):
    """The weight of each robot in Q: ``distribution.weights``, one value standing for every robot."""
    given = list(values["distribution"]["weights"])
    return given * int(values["team"]["count"]) if len(given) == 1 else given


def adjacency(values):
    """The communication graph's adjacency (lists of floats) the scenario names."""
    com = values["communication"]
    if com["topology"] == "custom":
        return [list(row) for row in com["adjacency"]]
    return consensus.topology(com["topology"], int(values["team"]["count"]))


def unused_adjacency(values):
    """A note when ``communication.adjacency`` is given but another topology is used and differs from it, or None."""
    com = values["communication"]
    if com["topology"] == "custom" or "adjacency" not in com:
        return None
    if com["adjacency"] == adjacency(values):
        return None
    return ("communication.adjacency is not used: communication.topology is {}, whose graph differs from it (set "
            "topology: custom to use the adjacency)").format(com["topology"])


def cross_checks(values):
    """Fields that go together: one weight (and grasp angle) per robot, the graph, the grasps on the plate and
    within the arms' reach, the bounds of every estimate, the step count and the comparison engine."""
    problems = []
    step_count(values, problems)
    team, dist, com, bases = values["team"], values["distribution"], values["communication"], values["bases"]
    n = int(team["count"])
    if len(dist["weights"]) not in (1, n):
        problems.append(Problem("distribution.weights", dist["weights"], (
            "{} weights for team.count = {} robots; give one weight per robot, or one for all").format(
                len(dist["weights"]), n)))
    if "grasp_angles" in team and len(team["grasp_angles"]) != n:
        problems.append(Problem("team.grasp_angles", team["grasp_angles"], (
            "{} angles for team.count = {} robots; give one per robot, or remove the field to space them "
            "evenly").format(len(team["grasp_angles"]), n)))
    if bases["pinned_robot"] >= n:
        problems.append(Problem("bases.pinned_robot", bases["pinned_robot"], (
            "there is no robot {} in a team of {} (robots are numbered 0 to {})").format(bases["pinned_robot"], n,
                                                                                       n - 1)))
    if com["topology"] == "custom":
        if "adjacency" not in com:
            problems.append(Problem("communication.adjacency", None, "needed with topology: custom", missing=True))
        elif len(com["adjacency"]) != n:
            problems.append(Problem("communication.adjacency", com["adjacency"], (
                "a {0} x {0} matrix for team.count = {1} robots; it must be {1} x {1}").format(len(com["adjacency"]),
                                                                                            n)))
        else:
            try:
                graph = consensus.check_adjacency(com["adjacency"], n)
            except ValueError as error:
                problems.append(Problem("communication.adjacency", com["adjacency"], str(error)))
            else:
                why = consensus.graph_problem(graph)
                if why and bases["law"] != "tracking":
                    problems.append(Problem("communication.adjacency", com["adjacency"], why))
    half = 0.5 * values["payload"]["side"]
    if len(problems) == 0 or all(p.path != "team.grasp_angles" for p in problems):
        points = grasp_points(values) if ("grasp_angles" not in team or len(team["grasp_angles"]) == n) else []
        for k, (a, b) in enumerate(points):
            if max(abs(a), abs(b)) > half + 1e-12:
                problems.append(Problem("team.grasp_radius", team["grasp_radius"], (
                    "robot {}'s grasp point ({:.3g}, {:.3g}) m lies off the {:g} m plate (within +-{:g} m of its "
                    "centre on both axes)").format(k, a, b, values["payload"]["side"], half)))
                break
        for k in range(len(points)):
            for j in range(k):
                if math.hypot(points[k][0] - points[j][0], points[k][1] - points[j][1]) < 1e-6:
                    problems.append(Problem("team.grasp_angles", team.get("grasp_angles"), (
                        "robots {} and {} grasp the same point; every robot needs its own").format(j, k)))
    robot = PLANAR_PRESETS[values["robot"]["preset"]]
    far, near = robot.l_a + robot.l_b, abs(robot.l_a - robot.l_b)
    if not near < team["arm_base_distance"] < far:
        problems.append(Problem("team.arm_base_distance", team["arm_base_distance"], (
            "the arms ({} preset) reach from {:g} to {:g} m from their bases, not including the ends (there the arm "
            "is stretched or folded and singular); the grasp points must lie strictly between").format(
                robot.name, near, far)))
    for name, section in values["object_control"]["adaptation"].items():
        path = "object_control.adaptation." + name
        if not section["min"] <= section["max"]:
            why = "the bounds are reversed: min {:g} is above max {:g}".format(section["min"], section["max"])
            problems += [Problem(path + ".min", section["min"], why), Problem(path + ".max", section["max"], why)]
        elif not section["min"] <= section["initial"] <= section["max"]:
            # the start and both bounds decide it together: each is named, so whichever a student changed is marked
            why = "the estimate's start {:g} is outside its bounds [{:g}, {:g}]; an estimate starts inside them".format(
                section["initial"], section["min"], section["max"])
            problems += [Problem(path + "." + key, section[key], why) for key in ("initial", "min", "max")]
    live_and_compare_checks(values, problems)
    return problems
