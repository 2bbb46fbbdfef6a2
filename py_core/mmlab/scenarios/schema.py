"""The scenario schema: which fields each kind of scenario has, their units and ranges.

The ranges are what the lab accepts, not what the thesis used: they bound
the values to where the models hold and the runs stay meaningful, and they
are the ranges of the page controls.  A kind's cross-field checks add the
constraints one field alone cannot express (problems) and the modelling
assumptions a value may break (warnings).
"""
from __future__ import annotations

import math

from ..control.open_loop import PROFILES
from ..params import FIELDS as PARAM_FIELDS
from ..params import PRESETS
from .fields import Choice, Flag, Problem, Quantity, Section, Text

THESIS_SPEED_LIMIT = 5.0 / 3.6  # m/s; thesis section 4.1 assumption 1: vehicle speed below 5 km/h
MAX_STEPS = 200000  # fixed steps per run; keeps a run (and its trace) to a few seconds and megabytes

TRACKED_BASE = Section({
    "wheel_radius": Quantity("m", "Radius of the track sprockets, modelled as wheels.", 0.0, 0.5,
                             exclusive_minimum=True, label="wheel radius"),
    "track_width": Quantity("m", "Distance between the centre lines of the two tracks (full width).", 0.0, 3.0,
                            exclusive_minimum=True, label="track width"),
    "appearance": Section({
        "body_length": Quantity("m", "Length of the drawn body box.", 0.0, 3.0, exclusive_minimum=True),
        "body_height": Quantity("m", "Height of the drawn body box.", 0.0, 1.0, exclusive_minimum=True),
        "track_belt_width": Quantity("m", "Width of each drawn track belt.", 0.0, 0.5, exclusive_minimum=True),
        "track_length": Quantity("m", "Length of each drawn track.", 0.0, 3.0, exclusive_minimum=True),
    }, "Dimensions used only to draw the base in the 3D view."),
}, "The tracked base (thesis Table 8.1).")

BASE_KINEMATIC = Section({
    "kind": Choice(["base_kinematic"], "A tracked base driven by commanded body velocities (no dynamics)."),
    "title": Text("Title shown on pages and in reports."),
    "description": Text("What the scenario shows, in a sentence or two."),
    "robot": TRACKED_BASE,
    "reference": Section({
        "type": Choice(["circle"], "Shape of the reference path."),
        "radius": Quantity("m", "Radius of the reference circle.", 0.2, 5.0, label="circle radius", step=0.05),
        "angular_rate": Quantity("rad/s", "Angular rate of the reference around the circle (counter-clockwise).",
                                 0.01, 2.0, label="reference angular rate", step=0.01),
    }, "The reference path (thesis eqs. 7.1-7.5)."),
    "initial_offset": Section({
        "along": Quantity("m", "Start offset ahead of the reference start pose.", -2.0, 2.0,
                          label="start offset ahead", step=0.01),
        "lateral": Quantity("m", "Start offset to the left of the reference start pose.", -2.0, 2.0,
                            label="start offset left", step=0.01),
        "heading": Quantity("rad", "Start heading minus the reference start heading.", -math.pi, math.pi,
                            label="start heading offset", step=0.01),
    }, "Where the base starts, relative to the reference start pose."),
    "controller": Section({
        "type": Choice(["kanayama"], "The kinematic backstepping law of thesis eq. 7.7."),
        "gains": Section({
            "K1": Quantity("1/s", "Gain on the along-track error e1.", 0.0, 20.0, exclusive_minimum=True,
                           label="K1", step=0.1),
            "K2": Quantity("1/m^2", "Gain on the lateral error e2 (scaled by v_r).", 0.0, 100.0,
                           exclusive_minimum=True, label="K2", step=0.1),
            "K3": Quantity("1/m", "Gain on the heading error e3 (scaled by v_r).", 0.0, 40.0,
                           exclusive_minimum=True, label="K3", step=0.1),
        }, "Backstepping gains, all > 0 (thesis eq. 7.7)."),
    }, "The controller."),
    "simulation": Section({
        "duration": Quantity("s", "Simulated time.", 0.0, 600.0, exclusive_minimum=True, label="duration"),
        "dt": Quantity("s", "Control period and integration step: the command is held over each step "
                            "(zero-order hold) while RK4 integrates the pose.", 0.0001, 0.5,
                       label="control period", step=0.001),
        "error_bound": Quantity("m", "A run whose position error exceeds this bound is stopped as diverged.",
                                0.0, 1000.0, exclusive_minimum=True, label="divergence bound"),
    }, "How the run is simulated."),
}, "A base-only kinematic tracking scenario.", optional=("description",))

_PARAM_MAXIMA = {"m": 10.0, "kg": 10000.0, "kg m^2": 10000.0, "m/s^2": 100.0, "N m s/rad": 10000.0, "N m": 10000.0,
                 "rad/s": 100.0}

ROBOT_PRESET = Section({
    "preset": Choice(list(PRESETS), "The parameter set to start from (mmlab.params): Table 8.1 and stated assumptions."),
    "parameters": Section({
        name: Quantity(unit, description[0].upper() + description[1:] + ".", low, _PARAM_MAXIMA[unit],
                       exclusive_minimum=exclusive, label=name)
        for name, unit, low, exclusive, description in PARAM_FIELDS
    }, "Values that replace the preset's, each with its own provenance.", optional=[f[0] for f in PARAM_FIELDS]),
}, "The robot: a preset, and any parameters changed from it.", optional=("parameters",))


def _joint_section(doc, units, low, high, label):
    """A section with one quantity per coordinate; angles (rad) are bounded by +-pi, the rest by low..high."""
    names = ("x", "y", "theta", "q1", "q2", "q3") if len(units) == 6 else ("v", "omega", "dq1", "dq2", "dq3")
    fields = {}
    for name, unit in zip(names, units):
        bounds = (-math.pi, math.pi) if unit == "rad" else (low, high)
        fields[name] = Quantity(unit, "{} {}.".format(doc, name), bounds[0], bounds[1], label="{} {}".format(label, name),
                                step=0.01)
    return Section(fields, doc + ".")


_ZETA = ("distance", "heading", "q1", "q2", "q3")


def _zeta_section(doc, units, low, high):
    return Section({name: Quantity(unit, "{}: {}.".format(doc, name), low, high, label=name, step=0.01)
                    for name, unit in zip(_ZETA, units)}, doc + ".")


MM_DYNAMIC = Section({
    "kind": Choice(["mm_dynamic"], "The mobile manipulator driven by actuator torques (reduced Lagrange dynamics)."),
    "title": Text("Title shown on pages and in reports."),
    "description": Text("What the scenario shows, in a sentence or two."),
    "robot": ROBOT_PRESET,
    "initial": Section({
        "q": _joint_section("Initial configuration", ("m", "m", "rad", "rad", "rad", "rad"), -100.0, 100.0, "initial"),
        "nu": _joint_section("Initial reduced velocity", ("m/s", "rad/s", "rad/s", "rad/s", "rad/s"), -10.0, 10.0,
                             "initial"),
    }, "The state at t = 0."),
    "controller": Section({
        "type": Choice(["open_loop", "joint_pd"], "Open-loop torques, or joint-space PD with gravity compensation."),
        "profile": Choice(list(PROFILES), "Open loop: the time profile of the torques."),
        "start": Quantity("s", "Open loop, pulse: when the pulse starts.", 0.0, 600.0, label="pulse start", step=0.01),
        "duration": Quantity("s", "Open loop, pulse: how long it lasts.", 0.0, 600.0, exclusive_minimum=True,
                             label="pulse length", step=0.01),
        "frequency": Quantity("Hz", "Open loop, sine: its frequency.", 0.0, 50.0, exclusive_minimum=True,
                              label="frequency", step=0.01),
        "amplitude": Section({name: Quantity("N m", "Open loop: torque amplitude at {}.".format(name), -500.0, 500.0,
                                             label=name, step=0.1)
                              for name in ("tau_R", "tau_L", "tau1", "tau2", "tau3")},
                             "Open loop: the torque amplitude at each actuator."),
        "setpoint": _zeta_section("PD setpoint", ("m", "rad", "rad", "rad", "rad"), -100.0, 100.0),
        "kp": _zeta_section("PD stiffness", ("N/m", "N m/rad", "N m/rad", "N m/rad", "N m/rad"), 0.0, 1.0e5),
        "kd": _zeta_section("PD damping", ("N s/m", "N m s/rad", "N m s/rad", "N m s/rad", "N m s/rad"), 0.0, 1.0e4),
        "gravity_compensation": Flag("PD: add the model's gravity torques Gbar(q)."),
    }, "How the actuator torques are chosen.",
        optional=("profile", "start", "duration", "frequency", "amplitude", "setpoint", "kp", "kd",
                  "gravity_compensation")),
    "simulation": Section({
        "duration": Quantity("s", "Simulated time.", 0.0, 600.0, exclusive_minimum=True, label="duration"),
        "dt": Quantity("s", "RK4 step; the controller is sampled once per step (zero-order hold).", 0.0001, 0.05,
                       label="time step", step=0.0005),
        "model": Choice(["reduced", "constrained", "both"],
                        "Which model to integrate: the reduced model (5.53), the constrained one with its "
                        "Lagrange multiplier (5.45), or both side by side."),
        "velocity_bound": Quantity("m/s or rad/s", "A run whose largest reduced velocity exceeds this is stopped as "
                                                   "diverged.", 0.0, 1000.0, exclusive_minimum=True,
                                   label="divergence bound"),
    }, "How the run is simulated."),
}, "The mobile manipulator under torques.", optional=("description",))

_ANGLE = dict(minimum=-math.pi, maximum=math.pi, step=0.01)

ARM_CONFIGURATION = Section({
    "kind": Choice(["arm_configuration"], "One configuration of the arm: its kinematics and manipulability."),
    "title": Text("Title shown on pages and in reports."),
    "description": Text("What the scenario shows, in a sentence or two."),
    "robot": ROBOT_PRESET,
    "configuration": Section({
        "q1": Quantity("rad", "Waist angle (about the vertical axis).", label="q1 waist", **_ANGLE),
        "q2": Quantity("rad", "Shoulder angle (positive lifts the arm).", label="q2 shoulder", **_ANGLE),
        "q3": Quantity("rad", "Elbow angle (positive lifts the forearm).", label="q3 elbow", **_ANGLE),
    }, "The joint angles."),
}, "An arm configuration.", optional=("description",))

MM_CONFIGURATION = Section({
    "kind": Choice(["mm_configuration"], "One configuration of the whole robot: task Jacobian and redundancy."),
    "title": Text("Title shown on pages and in reports."),
    "description": Text("What the scenario shows, in a sentence or two."),
    "robot": ROBOT_PRESET,
    "configuration": Section({
        "x": Quantity("m", "Axle midpoint x.", -10.0, 10.0, label="x", step=0.01),
        "y": Quantity("m", "Axle midpoint y.", -10.0, 10.0, label="y", step=0.01),
        "theta": Quantity("rad", "Heading.", label="theta heading", **_ANGLE),
        "q1": Quantity("rad", "Waist angle.", label="q1 waist", **_ANGLE),
        "q2": Quantity("rad", "Shoulder angle.", label="q2 shoulder", **_ANGLE),
        "q3": Quantity("rad", "Elbow angle.", label="q3 elbow", **_ANGLE),
    }, "The configuration q."),
    "null_motion": Section({
        "direction": Choice(["drive", "turn"], "Which redundant motion to follow: the base drives and the arm "
                                               "takes it back, or the base turns and the arm turns back."),
        "amount": Quantity("m or rad", "How far the base drives (m) or turns (rad) along the null motion.",
                           -1.0, 1.0, label="null motion amount", step=0.01),
    }, "A motion in the null space of the task Jacobian: the end effector stays put."),
}, "A configuration of the whole robot.", optional=("description",))

SCHEMAS = {"base_kinematic": BASE_KINEMATIC, "mm_dynamic": MM_DYNAMIC, "arm_configuration": ARM_CONFIGURATION,
           "mm_configuration": MM_CONFIGURATION}

CONTROLLER_FIELDS = {
    "open_loop": {"always": ("profile", "amplitude"), "pulse": ("start", "duration"), "sine": ("frequency",)},
    "joint_pd": {"always": ("setpoint", "kp", "kd", "gravity_compensation")},
}


def cross_checks_base_kinematic(values):
    """Constraints between fields of a base_kinematic scenario: (problems, warnings)."""
    problems, warnings = [], []
    _step_count(values, problems)
    ref = values["reference"]
    speed = ref["radius"] * ref["angular_rate"]
    if speed > THESIS_SPEED_LIMIT:
        warnings.append(Problem("reference.radius", ref["radius"], (
            "the reference speed radius x angular_rate = {:.3f} m/s exceeds the thesis's model "
            "assumption of at most 5 km/h ({:.3f} m/s, section 4.1)").format(speed, THESIS_SPEED_LIMIT)))
    return problems, warnings


def _step_count(values, problems):
    sim = values["simulation"]
    steps = sim["duration"] / sim["dt"]
    if steps > MAX_STEPS:
        problems.append(Problem("simulation.dt", sim["dt"], (
            "with duration {:g} s this is {:.0f} steps; at most {} are allowed "
            "(raise dt to at least {:g} s or shorten the run)").format(
                sim["duration"], steps, MAX_STEPS, sim["duration"] / MAX_STEPS)))


def cross_checks_mm_dynamic(values):
    """A controller's fields must match its type: the needed ones present, the others absent (never ignored)."""
    problems, warnings = [], []
    _step_count(values, problems)
    controller = values["controller"]
    kind = controller["type"]
    rules = CONTROLLER_FIELDS[kind]
    needed = set(rules["always"])
    if kind == "open_loop" and controller.get("profile") in rules:
        needed |= set(rules[controller["profile"]])
    for name in sorted(needed - set(controller)):
        problems.append(Problem("controller." + name, None, "needed by a {} controller{}".format(
            kind, " with a {} profile".format(controller.get("profile")) if name in ("start", "duration", "frequency")
            else ""), missing=True))
    for name in sorted(set(controller) - needed - {"type"}):
        problems.append(Problem("controller." + name, controller[name], "not used by a {} controller{}; remove it".format(
            kind, " with a {} profile".format(controller.get("profile")) if kind == "open_loop" else "")))
    try:
        robot_params(values)
    except ValueError as error:
        problems.append(Problem("robot.parameters", None, str(error)))
    return problems, warnings


def robot_params(values, provenance=None):
    """The Params of a scenario's robot section: the preset with the listed parameters replaced."""
    robot = values["robot"]
    base = PRESETS[robot["preset"]]
    changes = robot.get("parameters") or {}
    if not changes:
        return base
    tags = {name: (provenance or {}).get("robot.parameters." + name) for name in changes}
    return base.replace(provenance=tags, **changes)


def cross_checks_configuration(values):
    """A configuration scenario's robot must be able to move its arm (an arm with mass or not, it has lengths)."""
    problems = []
    try:
        robot_params(values)
    except ValueError as error:
        problems.append(Problem("robot.parameters", None, str(error)))
    return problems, []


CROSS_CHECKS = {"base_kinematic": cross_checks_base_kinematic, "mm_dynamic": cross_checks_mm_dynamic,
                "arm_configuration": cross_checks_configuration, "mm_configuration": cross_checks_configuration}


def export_json_schema():
    """The JSON Schema (draft 2020-12) of every scenario kind, for the page and for editors."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "mmlab-scenario.schema.json",
        "title": "Mobile Manipulator Lab scenario",
        "description": "Every number is {value, source, ref|why}: source is thesis, paper or assumed.",
        "oneOf": [schema.json_schema() for schema in SCHEMAS.values()],
    }
