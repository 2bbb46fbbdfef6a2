"""The file format of a ``pair_transport`` scenario: two planar mobile manipulators carrying one beam, the
leader-follower handling of thesis sections 6.2-6.3 (lab issue 12).

Run by :mod:`mmlab.sim.pair_transport`, shown by :mod:`mmlab.viz.pair_transport`.  The robots are
:func:`mmlab.params.planar_preset`'s (the thesis's base with its arm re-posed in the plane: assumed, the
thesis's arm pitches its links 2 and 3, here they yaw); the leader is robot 0 and grasps the beam at
``-(L/2 - margin)``, the follower robot 1 at ``+(L/2 - margin)``.

The start: both robots stand on the same side of the beam facing across it (heading phi_o + pi/2), their arm
bases ``initial.arm_base_distance`` behind the beam's axis and ``initial.arm_base_spacing`` apart, centred on
the beam, elbows bent outward; the arms reach the grasp points (:func:`cross_checks` refuses an object too
long or too short for that).  This replaces the engines' "heading and q1" start (brief of lab issue 12) so
that a student sets where the robots stand and the arms follow, and an object out of their reach is refused
at validation, naming ``object.length``.
"""
from __future__ import annotations

import math

from ..params import PLANAR_PRESETS
from .common import KANAYAMA_GAINS, header, live_and_compare_checks, step_count
from .fields import Choice, Problem, Quantity, Section, Text

ENGINES = ("pymunk", "lab")
REDUNDANCY = ("split", "arm_only", "base_only")


def _servo(who):
    return Section({
        "D_v": Quantity("N s/m", "Damping D_v of the {}'s velocity servo on v: F = D_v (v_ref - v).".format(who),
                        0.0, 1.0e5, exclusive_minimum=True, label="{} servo D_v".format(who), step=1.0),
        "D_omega": Quantity("N m s/rad", "Damping D_omega of the {}'s servo on omega.".format(who), 0.0, 1.0e4,
                            exclusive_minimum=True, label="{} servo D_omega".format(who), step=0.1),
        "D_q": Quantity("N m s/rad", "Damping D_q of the {}'s servo on each arm joint's rate.".format(who), 0.0,
                        1.0e3, exclusive_minimum=True, label="{} servo D_q".format(who), step=0.1),
    }, "The {}'s velocity servo f = D (nu_ref - nu), tau = Ebar^-1 f.".format(who))


SCHEMA = Section(dict(header(
    "pair_transport", "Two planar mobile manipulators carrying one beam: the leader-follower handling of thesis "
                      "sections 6.2-6.3 (Fig. 6.3)."), **{
    "robot": Section({"preset": Choice(list(PLANAR_PRESETS), "The planar robot (mmlab.params.planar_preset): the "
                                                             "thesis's base with its arm re-posed in the plane.")},
                     "Both robots."),
    "object": Section({
        "length": Quantity("m", "Length L of the beam.", 0.0, 5.0, exclusive_minimum=True, label="object length",
                           step=0.01),
        "width": Quantity("m", "Width of the beam (its inertia and drawing).", 0.0, 1.0, exclusive_minimum=True,
                          label="object width", step=0.01),
        "mass": Quantity("kg", "Mass m_o of the beam.", 0.0, 100.0, exclusive_minimum=True, label="object mass",
                         step=0.1),
        "grasp_margin": Quantity("m", "How far in from each end each robot grasps the beam: s = -+(L/2 - margin).",
                                 0.0, 2.5, label="grasp margin", step=0.01),
    }, "The carried object: a uniform rigid beam, grasped rigidly near its ends."),
    "initial": Section({
        "beam": Section({
            "x": Quantity("m", "The beam centre's start x_o.", -100.0, 100.0, label="beam start x", step=0.01),
            "y": Quantity("m", "The beam centre's start y_o.", -100.0, 100.0, label="beam start y", step=0.01),
            "phi": Quantity("rad", "The beam axis's start direction phi_o.", -math.pi, math.pi,
                            label="beam start angle", step=0.01),
        }, "The beam's start pose."),
        "arm_base_distance": Quantity("m", "How far behind the beam's axis both arm bases (joint 1) stand.", 0.0,
                                      2.0, label="arm base distance", step=0.01),
        "arm_base_spacing": Quantity("m", "How far apart the two arm bases stand, along the beam.", 0.0, 10.0,
                                     label="arm base spacing", step=0.01),
    }, "The start, at rest: both robots behind the beam facing across it, elbows outward."),
    "leader": Section({
        "speed": Quantity("m/s", "Speed V of the leader's reference base pose (along its start heading).", 0.0,
                          1.4, label="leader speed", step=0.01),
        "amplitude": Quantity("m", "Amplitude A of the sinusoid the leader's end effector traces across the path.",
                              0.0, 0.3, label="sinusoid amplitude", step=0.005),
        "frequency": Quantity("Hz", "Frequency f of that sinusoid.", 0.0, 2.0, label="sinusoid frequency",
                              step=0.01),
        "turn_rate": Quantity("rad/s", "After turn_start the reference turns at this rate (0: a straight line).",
                              -1.0, 1.0, label="leader turn rate", step=0.005),
        "turn_start": Quantity("s", "When the reference starts to turn.", 0.0, 600.0, label="turn start", step=0.5),
        "gains": KANAYAMA_GAINS,
        "ee_gain": Quantity("1/s", "K_p of the leader arm's end-effector position correction.", 0.0, 100.0,
                            label="leader K_p", step=0.1),
        "damping": Quantity("m", "Damping mu_d of the leader arm's damped inverse.", 0.0, 1.0,
                            label="leader DLS damping", step=0.001),
    }, "The leader (thesis 6.2): its base tracks a straight (or turning) reference by Kanayama's law, its end "
       "effector a sinusoid across the path."),
    "follower": Section({
        "force_gain": Quantity("m/(N s)", "Admittance gain K_F: the follower's end-effector velocity per newton of "
                                          "dF.", 0.0, 1.0, label="admittance gain", step=0.0001),
        "moment_gain": Quantity("rad/(N m s)", "Admittance gain K_M: its end effector's turning rate per N m of dM.",
                                0.0, 10.0, label="moment admittance gain", step=0.001),
        "redundancy": Choice(list(REDUNDANCY), "How the follower shares the twist: the thesis's split by mu = w / "
                                               "w_max, the arm only (base held), or the base only (arm held)."),
        "damping": Quantity("m", "Damping mu_d of the follower's damped inverses.", 0.0, 1.0,
                            label="follower DLS damping", step=0.001),
        "posture_gain": Quantity("1/s", "k_p of the posture term (0: the thesis's law): the split's base share gets "
                                        "k_p (p_e - p_e,home).", 0.0, 20.0, label="posture gain", step=0.05),
    }, "The follower (thesis Fig. 6.3, no communication): admittance on dF = F - F0, split between arm and base."),
    "servo": Section({
        "leader": _servo("leader"),
        "follower": _servo("follower"),
        "torque_limit": Section({
            "tracks": Quantity("N m", "Each sprocket's torque is clipped to +-this.", 0.0, 1.0e4,
                               exclusive_minimum=True, label="track torque limit", step=0.1),
            "joints": Quantity("N m", "Each arm joint's torque is clipped to +-this.", 0.0, 1.0e4,
                               exclusive_minimum=True, label="joint torque limit", step=0.1),
        }, "Actuator limits (saturation is reported)."),
    }, "Each robot's velocity servo (one command per step) and the actuators' limits."),
    "simulation": Section({
        "duration": Quantity("s", "Simulated time.", 0.0, 600.0, exclusive_minimum=True, label="duration"),
        "dt": Quantity("s", "Engine step = control period: one sensor sample, one torque command.", 0.001, 0.02,
                       label="control period", step=0.0005),
        "engine": Choice(list(ENGINES), "pymunk (a 2-D physics engine; CPython and the cdn runtime) or lab (the "
                                        "lab's own planar model in NumPy; every runtime)."),
        "compare_engine": Choice(["none"] + list(ENGINES), "Also run the same scenario in this engine and keep its "
                                                          "beam path and wrenches beside the run's (none: don't)."),
        "substeps": Quantity("", "pymunk substeps per step.", 1, 50, integer=True, label="pymunk substeps"),
        "drop_force": Quantity("N", "A grasp force beyond this drops the object: the run stops there.", 0.0, 1.0e5,
                               exclusive_minimum=True, label="drop force", step=1.0),
        "snapshots": Section({name: Quantity("s", "A time the top-down view marks ({} snapshot).".format(name),
                                             0.0, 600.0, label="{} snapshot".format(name))
                              for name in ("first", "second", "third")},
                             "Times the top-down view marks, as thesis Fig. 6.8 (0, 13 and 50 s)."),
        "live": Section({
            "dt": Quantity("s", "The control period of the page's live re-run (the bake keeps simulation.dt).",
                           0.001, 0.02, label="live control period", step=0.0005),
            "duration": Quantity("s", "The simulated time of the page's live re-run (the bake keeps "
                                      "simulation.duration).", 0.0, 600.0, exclusive_minimum=True,
                                 label="live duration"),
            "engine": Choice(list(ENGINES), "The engine these settings were measured for: a re-run that uses "
                                            "another (or compares with another) keeps simulation.dt and duration."),
            "note": Text("What the live settings cost in accuracy, measured on this scenario (the page shows it "
                         "after the settings; tests/core/test_pair_transport.py holds its figures)."),
        }, "The page's live re-run (mmlab.worker.choose_live): the step and horizon it uses in the browser's "
           "runtime, where the baked run's would take too long; the bake never uses them, and the page says so "
           "in a note.  A request that sets simulation.dt or simulation.duration itself keeps its own."),
    }, "How the run is simulated.", optional=("compare_engine", "live")),
}), "Two mobile manipulators carrying a beam, leader and follower.", optional=("description",))


def grasp_offset(values):
    """s = L/2 - margin [m]: the leader grasps at -s, the follower at +s."""
    obj = values["object"]
    return 0.5 * obj["length"] - obj["grasp_margin"]


def reach_problems(values):
    """The object's length against the arms' reach at the start: Problems naming ``object.length`` (what is
    wrong and which lengths fit) and the three other fields that decide it with the length."""
    robot = PLANAR_PRESETS[values["robot"]["preset"]]
    obj, start = values["object"], values["initial"]
    s = grasp_offset(values)
    half = 0.5 * start["arm_base_spacing"]
    depth = start["arm_base_distance"]
    far, near = robot.l_a + robot.l_b, abs(robot.l_a - robot.l_b)
    distance = math.hypot(s - half, depth)  # the same for both robots: the start is symmetric
    if near - 1e-12 <= distance <= far + 1e-12:
        return []
    # the lengths whose grasp points the arms reach: |L/2 - margin - spacing/2| within the reach's annulus
    if depth > far:
        fits = "none: the arm bases stand {:.3g} m behind the beam, beyond the reach".format(depth)
    else:
        outer = math.sqrt(far * far - depth * depth)
        inner = math.sqrt(max(near * near - depth * depth, 0.0))
        low, high = 2.0 * (obj["grasp_margin"] + half - outer), 2.0 * (obj["grasp_margin"] + half + outer)
        fits = "from {:.3g} to {:.3g} m".format(max(low, 2.0 * obj["grasp_margin"]), high)
        if inner > 0.0:
            fits += " (but not within {:.3g} m of {:.3g} m)".format(2.0 * inner, 2.0 * (obj["grasp_margin"] + half))
    if distance > far:
        what = "too long" if s > half else "too short"
        limit = "farther than the arm's reach l_a + l_b = {:.3g} m".format(far)
    else:
        what = "the wrong length"
        limit = "nearer than |l_a - l_b| = {:.3g} m".format(near)
    problems = [Problem("object.length", obj["length"], (
        "{} for the robots' reach at the start: each grasp point is {:.3g} m from its arm base, {}; with this start "
        "(initial.arm_base_distance, initial.arm_base_spacing) and grasp margin the arms reach lengths {}").format(
            what, distance, limit, fits))]
    # the length, the margin and where the robots stand decide it together: each of them is named, so whichever
    # one a student just changed is the one the page marks
    together = "with the other fields of the start, the grasp points are {:.3g} m from the arm bases, {} (see " \
               "object.length)".format(distance, limit)
    problems += [Problem(path, value, together) for path, value in (
        ("object.grasp_margin", obj["grasp_margin"]), ("initial.arm_base_distance", depth),
        ("initial.arm_base_spacing", start["arm_base_spacing"]))]
    return problems


def cross_checks(values):
    """Fields that go together: the step count, the grasp points on the object, the object within reach, and
    the comparison engine (the sampled loop's stability is a warning: mmlab.sim's preflight)."""
    problems = []
    step_count(values, problems)
    obj = values["object"]
    if not obj["grasp_margin"] < 0.5 * obj["length"]:
        problems.append(Problem("object.grasp_margin", obj["grasp_margin"], (
            "the grasp points lie off the object: {:g} m in from each end of a {:g} m beam puts them at or past "
            "its centre; the margin must be below L/2 = {:g} m").format(obj["grasp_margin"], obj["length"],
                                                                        0.5 * obj["length"])))
        return problems
    problems += reach_problems(values)
    live_and_compare_checks(values, problems)
    return problems
