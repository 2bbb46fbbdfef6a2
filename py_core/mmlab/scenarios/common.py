"""Pieces of the scenario format that several kinds share: sections, field helpers, and the checks
between fields that no single field can make.

Only the file format lives here (this package imports nothing above :mod:`mmlab.params`): what a
run does with the values is :mod:`mmlab.sim`'s.  The ranges are what the lab accepts, not what the
thesis used: they bound the values to where the models hold and the runs stay meaningful, and they
are the ranges of the page controls.
"""
from __future__ import annotations

import math

from ..params import FIELDS as PARAM_FIELDS
from ..params import PRESETS
from .fields import SYMBOL_TEX, Choice, Flag, Problem, Quantity, Section, Text, symbol_label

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


def header(kind, doc, robot=None):
    """The fields every scenario starts with: its kind, title, description (and the robot)."""
    fields = {"kind": Choice([kind], doc), "title": Text("Title shown on pages and in reports."),
              "description": Text("What the scenario shows, in a sentence or two.")}
    if robot is not None:
        fields["robot"] = robot
    return fields


KANAYAMA_GAINS = Section({
    "K1": Quantity("1/s", "Gain on the along-track error e1.", 0.0, 20.0, exclusive_minimum=True,
                   label="K1", tex="$K_1$", step=0.1),
    "K2": Quantity("1/m^2", "Gain on the lateral error e2 (scaled by v_r).", 0.0, 100.0,
                   exclusive_minimum=True, label="K2", tex="$K_2$", step=0.1),
    "K3": Quantity("1/m", "Gain on the heading error e3 (scaled by v_r).", 0.0, 40.0,
                   exclusive_minimum=True, label="K3", tex="$K_3$", step=0.1),
}, "Backstepping gains, all > 0 (thesis eq. 7.7).")


INITIAL_OFFSET = Section({
    "along": Quantity("m", "Start offset ahead of the reference start pose.", -2.0, 2.0,
                      label="start offset ahead", step=0.01),
    "lateral": Quantity("m", "Start offset to the left of the reference start pose.", -2.0, 2.0,
                        label="start offset left", step=0.01),
    "heading": Quantity("rad", "Start heading minus the reference start heading.", -math.pi, math.pi,
                        label="start heading offset", step=0.01),
}, "Where the base starts (at rest), relative to the reference start pose.")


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


def joint_section(doc, units, low, high, label):
    """A section with one quantity per coordinate; angles (rad) are bounded by +-pi, the rest by low..high."""
    names = ("x", "y", "theta", "q1", "q2", "q3") if len(units) == 6 else ("v", "omega", "dq1", "dq2", "dq3")
    fields = {}
    for name, unit in zip(names, units):
        bounds = (-math.pi, math.pi) if unit == "rad" else (low, high)
        fields[name] = Quantity(unit, "{} {}.".format(doc, name), bounds[0], bounds[1], label="{} {}".format(label, name),
                                tex=symbol_label(label, name), step=0.01)
    return Section(fields, doc + ".")


ZETA = ("distance", "heading", "q1", "q2", "q3")


def zeta_section(doc, units, low, high):
    return Section({name: Quantity(unit, "{}: {}.".format(doc, name), low, high, label=name, step=0.01)
                    for name, unit in zip(ZETA, units)}, doc + ".")


ANGLE = dict(minimum=-math.pi, maximum=math.pi, step=0.01)


def arm_angles(docs, labels, doc):
    """A section of the three joint angles q1, q2, q3 [rad], each within +-pi."""
    return Section({name: Quantity("rad", text, label=label, tex=_angle_tex(name, label), **ANGLE)
                    for name, text, label in zip(("q1", "q2", "q3"), docs, labels)}, doc)


def _angle_tex(name, label):
    """The TeX of a joint's label that starts with the joint's name ("q1 waist" -> "$q_1$ waist"), else None."""
    first, _, rest = label.partition(" ")
    return "${}$ {}".format(SYMBOL_TEX[name], rest).strip() if first == name else None


def control_simulation(error, smallest_dt):
    """The simulation section of the controller kinds: duration, control period, divergence bound."""
    return Section({
        "duration": Quantity("s", "Simulated time.", 0.0, 600.0, exclusive_minimum=True, label="duration"),
        "dt": Quantity("s", "Control period and RK4 step: the torques are held over each step.", smallest_dt, 0.05,
                       label="control period", step=0.0005),
        "error_bound": Quantity("m", "A run whose {} exceeds this bound is stopped as diverged.".format(error),
                                0.0, 1000.0, exclusive_minimum=True, label="divergence bound"),
    }, "How the run is simulated.")


def pair(doc, names_units, low, high, label, exclusive=False, step=None, tex=None):
    """A section of one quantity per channel, e.g. {v: (m/s), omega: (rad/s)}.

    ``tex`` (optional): the label's math with ``{}`` for the channel's symbol, e.g. ``K_{{s,{}}}`` gives
    ``$K_{s,v}$`` and ``$K_{s,\\omega}$``.
    """
    return Section({name: Quantity(unit, "{}: {} channel.".format(doc, name), low, high, exclusive_minimum=exclusive,
                                   label="{} {}".format(label, name), step=step,
                                   tex="$" + tex.format(SYMBOL_TEX[name]) + "$" if tex and name in SYMBOL_TEX else None)
                    for name, unit in names_units}, doc + ".")


def span(unit, inputs, largest, label):
    """A CMAC input range: the inputs span +-this (> 0)."""
    verb = "spans" if inputs.startswith("Input ") else "span"
    return Quantity(unit, "{} {} +-this.".format(inputs, verb), 0.0, largest, exclusive_minimum=True, label=label)


def cmac_section(what):
    """The CMAC's parameters (mmlab.control.cmac; Tables 7.1 and 7.2)."""
    return Section({
        "layers": Quantity("", "Number of layers L (each input activates one cell per layer).", 1, 1000,
                           integer=True, label="CMAC layers"),
        "divisions": Quantity("", "Divisions Q of each input per layer.", 2, 100, integer=True, label="CMAC divisions"),
        "hash_size": Quantity("", "Rows of the hashed weight memory.", 1, 10000000, integer=True, label="hash size"),
        "learning_rate": Quantity("", "Online rate beta per control step (W[a_j] += beta (xi_j s - sigma_e |s| W[a_j])) and the "
                                      "offline NLMS step.", 0.0, 100.0, label="learning rate", step=0.01),
        "decay": Quantity("1/(unit of s)", "sigma_e, the e-modification: the weights leak at sigma_e |s| "
                                           "(Table 7.1's decay rate).",
                          0.0, 10.0, label="decay rate", step=0.0001),
        "field": Choice(["spline", "binary"], "Receptive field: a smooth spline bump per cell, or Albus's binary one."),
        "normalised": Flag("Divide the basis by its sum (a partition of unity)."),
        "seed": Quantity("", "Seed of the offsets and hash table.", 0, 2 ** 31 - 1, integer=True, label="seed"),
        "online": Flag("Adapt the weights during the run (eq. 7.26/7.49)."),
        "pretraining": Choice(["none", "nominal_model"], "Start from zero weights, or from weights trained offline "
                                                         "(NLMS) on pairs recorded along a run on the nominal "
                                                         "model (the robot the controller assumes)."),
        "pretraining_epochs": Quantity("", "Passes of offline training over the recorded pairs.", 1, 50, integer=True,
                                       label="pretraining epochs"),
        "input_range": what,
    }, "The CMAC feed-forward (thesis section 7.2, Tables 7.1-7.2; internals sources.html#cmac-structure).",
        optional=("pretraining_epochs",))


def channels(doc, units, low, high, label, exclusive=False, step=None, tex=None):
    return pair(doc, tuple(zip(("distance", "heading", "q1", "q2", "q3"), units)), low, high, label,
                 exclusive=exclusive, step=step, tex=tex)


def vector3(doc, label, low, high, step=0.01):
    return Section({axis: Quantity("m", "{}: {}.".format(doc, axis), low, high, label="{} {}".format(label, axis),
                                   tex=symbol_label(label, axis), step=step) for axis in ("x", "y", "z")}, doc + ".")


ACTUATORS = {"tau_R": "the right sprocket", "tau_L": "the left sprocket", "tau1": "the waist joint (q1)",
             "tau2": "the shoulder joint (q2)", "tau3": "the elbow joint (q3)"}


def disturbance_section(names, doc):
    """Sinusoidal disturbance torques ``tau_d,i(t) = a_i sin(w t + phi_i)`` on the actuators ``names``.

    Each channel has its own amplitude a_i and phase phi_i; one angular frequency w is shared, so the
    phases fix how the channels relate for the whole run (on the base: equal phases push it along its
    heading, opposite phases turn it, anything between does both), which separate frequencies would not.
    An amplitude reaches 100 N m, five times the runs' track torque limits: enough to show saturation.
    """
    return Section({
        "angular_frequency": Quantity("rad/s", "Angular frequency w shared by every channel's sine "
                                               "(tau_d,i = a_i sin(w t + phi_i)).", 0.0, 100.0,
                                      label="disturbance frequency", step=0.01),
        "amplitude": Section({name: Quantity("N m", "Amplitude a_i of the sinusoidal torque on {} ({}).".format(
            ACTUATORS[name], name), 0.0, 100.0, label="disturbance amplitude {}".format(name),
            tex=symbol_label("disturbance amplitude", name), step=0.01)
            for name in names}, "Each channel's amplitude a_i (0: no disturbance there)."),
        "phase": Section({name: Quantity("rad", "Phase phi_i of the sinusoidal torque on {} ({}).".format(
            ACTUATORS[name], name), label="disturbance phase {}".format(name),
            tex=symbol_label("disturbance phase", name), **ANGLE)
            for name in names}, "Each channel's phase phi_i at t = 0."),
    }, doc)


def step_count(values, problems):
    sim = values["simulation"]
    steps = sim["duration"] / sim["dt"]
    if steps > MAX_STEPS:
        problems.append(Problem("simulation.dt", sim["dt"], (
            "with duration {:g} s this is {:.0f} steps; at most {} are allowed "
            "(raise dt to at least {:g} s or shorten the run)").format(
                sim["duration"], steps, MAX_STEPS, sim["duration"] / MAX_STEPS)))


def live_and_compare_checks(values, problems):
    """The checks of the engine worlds' ``simulation.live`` (its step count) and ``simulation.compare_engine`` (not
    the run's own engine), appended to ``problems``."""
    sim = values["simulation"]
    live = sim.get("live")
    if live is not None and live["duration"] / live["dt"] > MAX_STEPS:
        problems.append(Problem("simulation.live.dt", live["dt"], (
            "with the live duration {:g} s this is {:.0f} steps; at most {} are allowed").format(
                live["duration"], live["duration"] / live["dt"], MAX_STEPS)))
    if sim.get("compare_engine", "none") == sim["engine"]:
        problems.append(Problem("simulation.compare_engine", sim["compare_engine"],
                                "the same engine as simulation.engine; compare with the other one, or none"))


def fields_match(section, path, needed, why, problems, allowed=()):
    """The fields of ``section`` other than ``type`` must be ``needed`` plus any of ``allowed``."""
    for name in sorted(set(needed) - set(section)):
        problems.append(Problem("{}.{}".format(path, name), None, "needed {}".format(why), missing=True))
    for name in sorted(set(section) - set(needed) - set(allowed) - {"type"}):
        problems.append(Problem("{}.{}".format(path, name), section[name], "not used {}; remove it".format(why)))


def cmac_fields(cmac, path, problems):
    if cmac and cmac.get("pretraining") == "nominal_model" and "pretraining_epochs" not in cmac:
        problems.append(Problem(path + ".pretraining_epochs", None, "needed with pretraining: nominal_model",
                                missing=True))


def _robot(values):
    robot = values["robot"]
    changes = robot.get("parameters") or {}
    return PRESETS[robot["preset"]].replace(**changes) if changes else PRESETS[robot["preset"]]


def robot_problems(values):
    """Problems of the robot section: the preset with the listed parameters must make a physical robot."""
    try:
        _robot(values)
    except ValueError as error:
        return [Problem("robot.parameters", None, str(error))]
    return []


def robot_has_arm(values):
    """Whether the robot section's arm has mass (call after :func:`robot_problems` found none)."""
    return _robot(values).has_arm
