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

def _header(kind, doc, robot=None):
    """The fields every scenario starts with: its kind, title, description (and the robot)."""
    fields = {"kind": Choice([kind], doc), "title": Text("Title shown on pages and in reports."),
              "description": Text("What the scenario shows, in a sentence or two.")}
    if robot is not None:
        fields["robot"] = robot
    return fields


KANAYAMA_GAINS = Section({
    "K1": Quantity("1/s", "Gain on the along-track error e1.", 0.0, 20.0, exclusive_minimum=True,
                   label="K1", step=0.1),
    "K2": Quantity("1/m^2", "Gain on the lateral error e2 (scaled by v_r).", 0.0, 100.0,
                   exclusive_minimum=True, label="K2", step=0.1),
    "K3": Quantity("1/m", "Gain on the heading error e3 (scaled by v_r).", 0.0, 40.0,
                   exclusive_minimum=True, label="K3", step=0.1),
}, "Backstepping gains, all > 0 (thesis eq. 7.7).")

INITIAL_OFFSET = Section({
    "along": Quantity("m", "Start offset ahead of the reference start pose.", -2.0, 2.0,
                      label="start offset ahead", step=0.01),
    "lateral": Quantity("m", "Start offset to the left of the reference start pose.", -2.0, 2.0,
                        label="start offset left", step=0.01),
    "heading": Quantity("rad", "Start heading minus the reference start heading.", -math.pi, math.pi,
                        label="start heading offset", step=0.01),
}, "Where the base starts (at rest), relative to the reference start pose.")

BASE_KINEMATIC = Section(dict(_header(
    "base_kinematic", "A tracked base driven by commanded body velocities (no dynamics)."), **{
    "robot": TRACKED_BASE,
    "reference": Section({
        "type": Choice(["circle"], "Shape of the reference path."),
        "radius": Quantity("m", "Radius of the reference circle.", 0.2, 5.0, label="circle radius", step=0.05),
        "angular_rate": Quantity("rad/s", "Angular rate of the reference around the circle (counter-clockwise).",
                                 0.01, 2.0, label="reference angular rate", step=0.01),
    }, "The reference path (thesis eqs. 7.1-7.5)."),
    "initial_offset": INITIAL_OFFSET,
    "controller": Section({
        "type": Choice(["kanayama"], "The kinematic backstepping law of thesis eq. 7.7."),
        "gains": KANAYAMA_GAINS,
    }, "The controller."),
    "simulation": Section({
        "duration": Quantity("s", "Simulated time.", 0.0, 600.0, exclusive_minimum=True, label="duration"),
        "dt": Quantity("s", "Control period and integration step: the command is held over each step "
                            "(zero-order hold) while RK4 integrates the pose.", 0.0001, 0.5,
                       label="control period", step=0.001),
        "error_bound": Quantity("m", "A run whose position error exceeds this bound is stopped as diverged.",
                                0.0, 1000.0, exclusive_minimum=True, label="divergence bound"),
    }, "How the run is simulated."),
}), "A base-only kinematic tracking scenario.", optional=("description",))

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


MM_DYNAMIC = Section(dict(_header(
    "mm_dynamic", "The mobile manipulator driven by actuator torques (reduced Lagrange dynamics).",
    robot=ROBOT_PRESET), **{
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
}), "The mobile manipulator under torques.", optional=("description",))

_ANGLE = dict(minimum=-math.pi, maximum=math.pi, step=0.01)


def _arm_angles(docs, labels, doc):
    """A section of the three joint angles q1, q2, q3 [rad], each within +-pi."""
    return Section({name: Quantity("rad", text, label=label, **_ANGLE)
                    for name, text, label in zip(("q1", "q2", "q3"), docs, labels)}, doc)


def _control_simulation(error, smallest_dt):
    """The simulation section of the controller kinds: duration, control period, divergence bound."""
    return Section({
        "duration": Quantity("s", "Simulated time.", 0.0, 600.0, exclusive_minimum=True, label="duration"),
        "dt": Quantity("s", "Control period and RK4 step: the torques are held over each step.", smallest_dt, 0.05,
                       label="control period", step=0.0005),
        "error_bound": Quantity("m", "A run whose {} exceeds this bound is stopped as diverged.".format(error),
                                0.0, 1000.0, exclusive_minimum=True, label="divergence bound"),
    }, "How the run is simulated.")


def _pair(doc, names_units, low, high, label, exclusive=False, step=None):
    """A section of one quantity per channel, e.g. {v: (m/s), omega: (rad/s)}."""
    return Section({name: Quantity(unit, "{}: {} channel.".format(doc, name), low, high, exclusive_minimum=exclusive,
                                   label="{} {}".format(label, name), step=step)
                    for name, unit in names_units}, doc + ".")


def _span(unit, inputs, largest, label):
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
        "learning_rate": Quantity("", "Online rate per control step (W += rate (phi s - decay |s| W)) and the "
                                      "offline NLMS step.", 0.0, 100.0, label="learning rate", step=0.01),
        "decay": Quantity("1/(unit of s)", "e-modification: the weights leak at decay |s| (Table 7.1's decay rate).",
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
    }, "The CMAC feed-forward (thesis section 7.2, Tables 7.1-7.2; internals digest section 4.2).",
        optional=("pretraining_epochs",))


BASE_CMAC_RANGE = Section({
    "speed": _span("m/s", "Inputs v_c", 10.0, "CMAC range v_c"),
    "yaw_rate": _span("rad/s", "Inputs omega_c", 20.0, "CMAC range omega_c"),
    "acceleration": _span("m/s^2", "Inputs vdot_c", 100.0, "CMAC range vdot_c"),
    "yaw_acceleration": _span("rad/s^2", "Inputs omegadot_c", 100.0, "CMAC range omegadot_c"),
}, "The CMAC's input ranges (option A of digest 4.2: the commanded velocities and their rates); samples "
   "outside are clipped and counted.")

BASE_DYNAMIC = Section(dict(_header(
    "base_dynamic", "The tracked base with its dynamics, under a torque-level tracking controller.",
    robot=ROBOT_PRESET), **{
    "locked_arm": _arm_angles(("Waist angle the arm is held at.", "Shoulder angle the arm is held at.",
                               "Elbow angle the arm is held at."), ("locked q1", "locked q2", "locked q3"),
                              "Where an arm with mass is held while the base drives (needed when the preset's arm "
                              "has mass)."),
    "plant": Section({
        "mass_scale": Quantity("", "The real masses are the nominal ones times this.", 0.1, 10.0,
                               label="plant mass factor", step=0.01),
        "inertia_scale": Quantity("", "The real inertias are the nominal ones times this.", 0.1, 10.0,
                                  label="plant inertia factor", step=0.01),
        "track_viscous": Quantity("N m s/rad", "The real viscous friction at each sprocket.", 0.0, 100.0,
                                  label="plant sprocket viscous friction", step=0.01),
        "track_coulomb": Quantity("N m", "The real Coulomb friction at each sprocket.", 0.0, 100.0,
                                  label="plant sprocket Coulomb friction", step=0.01),
    }, "How the real robot differs from the nominal one the controller assumes (the robot section).",
        optional=("mass_scale", "inertia_scale", "track_viscous", "track_coulomb")),
    "reference": Section({
        "type": Choice(["circle", "spiral"], "Shape of the reference path (digest 5.3)."),
        "radius": Quantity("m", "Circle: its radius.", 0.2, 5.0, label="circle radius", step=0.05),
        "angular_rate": Quantity("rad/s", "Circle: angular rate around it (counter-clockwise).", 0.01, 2.0,
                                 label="reference angular rate", step=0.01),
        "pitch": Quantity("m/rad", "Spiral: radius gained per radian, c in r = c phi.", 0.01, 2.0,
                          label="spiral pitch", step=0.001),
        "angle_rate": Quantity("rad/s", "Spiral: rate of the spiral angle phi.", 0.01, 2.0,
                               label="spiral angle rate", step=0.001),
    }, "The reference path (thesis eqs. 7.1-7.5).", optional=("radius", "angular_rate", "pitch", "angle_rate")),
    "initial_offset": INITIAL_OFFSET,
    "controller": Section({
        "type": Choice(["sliding_mode", "kinematic_pd"],
                       "Backstepping into a sliding-mode torque loop (thesis 7.2), or the kinematic-only baseline: "
                       "backstepping with a PD velocity loop."),
        "gains": KANAYAMA_GAINS,
        "surface": Choice(["integral", "plain"], "Sliding surface: s = Lambda int(v_c - v) + (v_c - v) (reading R1 "
                                                 "of digest 3.2), or s = v_c - v."),
        "slope": _pair("Surface slope Lambda", (("v", "1/s"), ("omega", "1/s")), 0.0, 100.0, "Lambda",
                       step=0.1),
        "feedback_gain": _pair("Sliding gain K_s", (("v", "N s/m"), ("omega", "N m s/rad")), 0.0, 1.0e5, "K_s",
                               exclusive=True, step=1.0),
        "d_max": Quantity("N or N m", "Robust term's bound on the unlearned dynamics and disturbance.", 0.0, 1.0e4,
                          label="d_max", step=0.1),
        "boundary_layer": Quantity("m/s or rad/s", "Boundary layer delta of the robust term (0: discontinuous).",
                                   0.0, 10.0, label="boundary layer", step=0.001),
        "feedforward": Choice(["cmac", "none", "exact_model"],
                              "The feed-forward f_hat: the CMAC, none (sliding mode alone), or the real robot's "
                              "exact model (computed torque, the best case)."),
        "cmac": cmac_section(BASE_CMAC_RANGE),
        "kp": _pair("PD velocity loop stiffness", (("v", "N s/m"), ("omega", "N m s/rad")), 0.0, 1.0e5, "Kp",
                    step=1.0),
        "kd": _pair("PD velocity loop damping", (("v", "N s^2/m"), ("omega", "N m s^2/rad")), 0.0, 1.0e4, "Kd",
                    step=0.1),
        "torque_limit": Quantity("N m", "Each sprocket's torque is clipped to +-this (saturation is reported).",
                                 0.0, 1.0e4, exclusive_minimum=True, label="torque limit", step=0.1),
    }, "The controller.", optional=("surface", "slope", "feedback_gain", "d_max", "boundary_layer", "feedforward",
                                    "cmac", "kp", "kd")),
    "disturbance": Section({
        "amplitude": Quantity("N m", "Sinusoidal torque on each sprocket: its amplitude.", 0.0, 1.0e3,
                              label="disturbance amplitude", step=0.01),
        "angular_frequency": Quantity("rad/s", "Its angular frequency (tau_d = a sin(w t), the same on both).",
                                      0.0, 100.0, label="disturbance frequency", step=0.01),
    }, "Disturbance torques at the sprockets (thesis 8.3: sinusoidal, values not given)."),
    "simulation": _control_simulation("position error", 0.0001),
}), "A tracked base with dynamics under a tracking controller.", optional=("description", "locked_arm", "plant"))

MM_CMAC_RANGE = Section({
    "speed": _span("m/s", "Input v_ref", 10.0, "CMAC range v"),
    "yaw_rate": _span("rad/s", "Input omega_ref", 20.0, "CMAC range omega"),
    "joint_rate": _span("rad/s", "Inputs dq_ref", 20.0, "CMAC range joint rates"),
    "acceleration": _span("m/s^2", "Input vdot_ref (reference_rates inputs)", 100.0, "CMAC range vdot"),
    "yaw_acceleration": _span("rad/s^2", "Input omegadot_ref (reference_rates inputs)", 100.0, "CMAC range omegadot"),
    "joint_acceleration": _span("rad/s^2", "Inputs ddq_ref", 100.0, "CMAC range joint accelerations"),
}, "The CMAC's input ranges; samples outside are clipped and counted (the arm angles span +-pi).")


def _mm_cmac_section():
    section = cmac_section(MM_CMAC_RANGE)
    fields = dict(section.fields, inputs=Choice(
        ["reference_rates", "reference_rates_and_arm_angles"],
        "The 10 inputs: nu_ref and its rate (option A of digest 4.2), or with the two base accelerations "
        "replaced by q2 and q3 so the CMAC can represent gravity (the digest's suggested variant)."))
    return Section(fields, section.doc, optional=section.optional)


def _channels(doc, units, low, high, label, exclusive=False, step=None):
    return _pair(doc, tuple(zip(("distance", "heading", "q1", "q2", "q3"), units)), low, high, label,
                 exclusive=exclusive, step=step)


def _vector3(doc, label, low, high, step=0.01):
    return Section({axis: Quantity("m", "{}: {}.".format(doc, axis), low, high, label="{} {}".format(label, axis),
                                   step=step) for axis in ("x", "y", "z")}, doc + ".")


MM_TRACKING = Section(dict(_header(
    "mm_tracking", "The mobile manipulator's end effector following a 3-D reference under sliding-mode control.",
    robot=ROBOT_PRESET), **{
    "plant": Section(dict(BASE_DYNAMIC.fields["plant"].fields, **{
        "joint_viscous": Quantity("N m s/rad", "The real viscous friction at each arm joint.", 0.0, 100.0,
                                  label="plant joint viscous friction", step=0.01),
        "joint_coulomb": Quantity("N m", "The real Coulomb friction at each arm joint.", 0.0, 100.0,
                                  label="plant joint Coulomb friction", step=0.01),
    }), "How the real robot differs from the nominal one the controller assumes (the robot section).",
        optional=("mass_scale", "inertia_scale", "track_viscous", "track_coulomb", "joint_viscous", "joint_coulomb")),
    "initial": Section({"q": _joint_section("Initial configuration", ("m", "m", "rad", "rad", "rad", "rad"), -100.0,
                                            100.0, "initial")}, "The configuration at t = 0 (at rest)."),
    "reference": Section({
        "type": Choice(["smooth_curve", "cornered_path"], "Case I's smooth curve, or Case II's cornered path "
                                                          "(thesis 8.5; formulas digest 5.3)."),
        "start": _vector3("Where the reference starts", "reference start", -100.0, 100.0),
        "forward_speed": Quantity("m/s", "Smooth curve: speed along x.", -1.4, 1.4, label="forward speed", step=0.01),
        "sway": Quantity("m", "Smooth curve: amplitude of the sideways sway.", 0.0, 2.0, label="sway", step=0.01),
        "dip": Quantity("m", "Smooth curve: depth of the dip in z.", -1.0, 1.0, label="dip", step=0.01),
        "period": Quantity("s", "Smooth curve: period of the sway and the dip.", 0.1, 600.0, label="period"),
        "side": Quantity("m", "Cornered path: side of the square.", 0.01, 20.0, label="side", step=0.01),
        "rise": Quantity("m", "Cornered path: how far z climbs over one side and falls over the next.", -2.0, 2.0,
                         label="rise", step=0.01),
        "leg_time": Quantity("s", "Cornered path: time per side.", 0.1, 600.0, label="time per side", step=0.1),
    }, "The end-effector reference.", optional=("forward_speed", "sway", "dip", "period", "side", "rise",
                                               "leg_time")),
    "controller": Section({
        "type": Choice(["sliding_mode"], "The five-channel sliding-mode law (thesis 7.3)."),
        "redundancy": Choice(["pseudo_inverse", "manipulability_split"],
                             "Damped pseudo-inverse of the task Jacobian, or the chapter-6 split by mu = w/w_max."),
        "base_channels": Choice(["integrated", "backstepping"],
                                "The base channels' references: the integrated rates (section 7.3), or Variant B "
                                "(digest 3.4): Kanayama's law tracking the base's share as a pose."),
        "ee_gain": Quantity("1/s", "K_p of the end-effector position correction.", 0.0, 100.0, label="K_p",
                            step=0.1),
        "damping": Quantity("m", "Damping mu_d of the least-squares inverse.", 0.0, 1.0, label="DLS damping",
                            step=0.001),
        "max_ee_speed": Quantity("m/s", "The position correction K_p (x_d - x_e) is held to +-this on each axis.",
                                 0.0, 10.0, exclusive_minimum=True, label="correction speed limit", step=0.01),
        "rate_filter": Quantity("s", "Time constant of the filter on the numerical derivative of nu_ref.", 0.0,
                                10.0, label="rate filter", step=0.001),
        "null_gain": Quantity("1/(m^3 s)", "Pseudo-inverse: gain k_m of the null-space motion up the manipulability "
                                           "gradient (0: none).", 0.0, 1.0e4, label="null-space gain", step=1.0),
        "gains": KANAYAMA_GAINS,
        "slope": _channels("Surface slope Lambda", ("1/s",) * 5, 0.0, 100.0, "Lambda", step=0.1),
        "feedback_gain": _channels("Sliding gain K_s", ("N s/m", "N m s/rad", "N m s/rad", "N m s/rad", "N m s/rad"),
                                   0.0, 1.0e5, "K_s", exclusive=True, step=0.1),
        "d_max": Quantity("N or N m", "Robust term's bound on the unlearned dynamics and disturbance.", 0.0, 1.0e4,
                          label="d_max", step=0.1),
        "boundary_layer": Quantity("", "Boundary layer delta of the robust term (0: discontinuous).", 0.0, 10.0,
                                   label="boundary layer", step=0.001),
        "feedforward": Choice(["cmac", "none", "exact_model"],
                              "The feed-forward f_hat: the CMAC, none (sliding mode alone), or the real robot's "
                              "exact model (computed torque, the best case)."),
        "cmac": _mm_cmac_section(),
        "torque_limit": Section({
            "tracks": Quantity("N m", "Each sprocket's torque is clipped to +-this.", 0.0, 1.0e4,
                               exclusive_minimum=True, label="track torque limit", step=0.1),
            "joints": Quantity("N m", "Each joint's torque is clipped to +-this.", 0.0, 1.0e4,
                               exclusive_minimum=True, label="joint torque limit", step=0.1),
        }, "Actuator limits (saturation is reported)."),
    }, "The controller.", optional=("gains", "cmac")),
    "disturbance": Section({
        "track_amplitude": Quantity("N m", "Sinusoidal torque on each sprocket: amplitude.", 0.0, 1.0e3,
                                    label="track disturbance", step=0.01),
        "track_frequency": Quantity("rad/s", "Its angular frequency.", 0.0, 100.0, label="track disturbance "
                                                                                      "frequency", step=0.01),
        "joint_amplitude": Quantity("N m", "Sinusoidal torque on each arm joint: amplitude.", 0.0, 1.0e3,
                                    label="joint disturbance", step=0.01),
        "joint_frequency": Quantity("rad/s", "Its angular frequency.", 0.0, 100.0, label="joint disturbance "
                                                                                      "frequency", step=0.01),
    }, "Disturbance torques on the actuators (thesis Fig. 8.8: on the joint actuators; values not given)."),
    "simulation": _control_simulation("end-effector error", 0.0005),
}), "The mobile manipulator tracking an end-effector reference.", optional=("description", "plant"))

ARM_CONFIGURATION = Section(dict(_header(
    "arm_configuration", "One configuration of the arm: its kinematics and manipulability.", robot=ROBOT_PRESET), **{
    "configuration": _arm_angles(("Waist angle (about the vertical axis).", "Shoulder angle (positive lifts the arm).",
                                  "Elbow angle (positive lifts the forearm)."), ("q1 waist", "q2 shoulder", "q3 elbow"),
                                 "The joint angles."),
}), "An arm configuration.", optional=("description",))

MM_CONFIGURATION = Section(dict(_header(
    "mm_configuration", "One configuration of the whole robot: task Jacobian and redundancy.", robot=ROBOT_PRESET), **{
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
}), "A configuration of the whole robot.", optional=("description",))

SCHEMAS = {"base_kinematic": BASE_KINEMATIC, "base_dynamic": BASE_DYNAMIC, "mm_dynamic": MM_DYNAMIC,
           "mm_tracking": MM_TRACKING,
           "arm_configuration": ARM_CONFIGURATION,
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


def _fields_match(section, path, needed, why, problems, allowed=()):
    """The fields of ``section`` other than ``type`` must be ``needed`` plus any of ``allowed``."""
    for name in sorted(set(needed) - set(section)):
        problems.append(Problem("{}.{}".format(path, name), None, "needed {}".format(why), missing=True))
    for name in sorted(set(section) - set(needed) - set(allowed) - {"type"}):
        problems.append(Problem("{}.{}".format(path, name), section[name], "not used {}; remove it".format(why)))


REFERENCE_FIELDS = {"circle": ("radius", "angular_rate"), "spiral": ("pitch", "angle_rate")}
SLIDING_FIELDS = ("gains", "surface", "slope", "feedback_gain", "d_max", "boundary_layer", "feedforward",
                  "torque_limit")


def _sliding_mode_fields(controller):
    """Needed fields; the CMAC section may stay when the feed-forward is switched off (and the slope with
    the plain surface), so a page can switch them."""
    return set(SLIDING_FIELDS) | ({"cmac"} if controller.get("feedforward") == "cmac" else set())


def _cmac_fields(cmac, path, problems):
    if cmac and cmac.get("pretraining") == "nominal_model" and "pretraining_epochs" not in cmac:
        problems.append(Problem(path + ".pretraining_epochs", None, "needed with pretraining: nominal_model",
                                missing=True))


def _discrete_loop_warnings(gains, mass_matrix, dt, path, names, warnings, robust_slope=0.0):
    """The sampled velocity loop ``M nu_dot = -(K + d_max/delta) s`` is stable only while every eigenvalue of
    ``dt M^-1 (K + d_max/delta I)`` stays below 2 (beyond, the rates flip sign at every step: chattering).

    M is the nominal inertia at the start (the coupled matrix: the arm's light, coupled joints make its
    smallest eigen-inertia well below its diagonal); near s = 0 the robust term adds its slope d_max/delta
    to every channel.  Warns with the channel that dominates the worst mode.
    """
    import numpy as np

    present = [i for i, name in enumerate(names) if name in gains]
    if not present:
        return
    mass = np.array([[mass_matrix[i][j] for j in present] for i in present], dtype=float)
    gain = np.diag([gains[names[i]] + robust_slope for i in present])
    values, vectors = np.linalg.eig(dt * np.linalg.solve(mass, gain))
    worst = int(np.argmax(values.real))
    ratio = float(values.real[worst])
    if ratio < 2.0:
        return
    channel = names[present[int(np.argmax(np.abs(vectors[:, worst])))]]
    extra = " (with the robust term's slope d_max/delta = {:.3g})".format(robust_slope) if robust_slope else ""
    warnings.append(Problem("{}.{}".format(path, channel), gains[channel], (
        "the sampled loop's gain dt M^-1 K reaches {:.2f}{} with the control period {:g} s, mostly in the "
        "{} channel: above 2 the loop is unstable and the rates chatter; lower the gains, d_max/delta or "
        "the period").format(ratio, extra, dt, channel)))


def _robust_slope(controller):
    """d_max / delta: the robust term's gain inside its boundary layer (0 without a layer: then it switches)."""
    return controller["d_max"] / controller["boundary_layer"] if controller.get("boundary_layer") else 0.0


def cross_checks_base_dynamic(values):
    """Fields that must go together in a base_dynamic scenario, and the stability conditions as warnings."""
    problems, warnings = [], []
    _step_count(values, problems)
    ref = values["reference"]
    _fields_match(ref, "reference", REFERENCE_FIELDS[ref["type"]], "by a {} reference".format(ref["type"]), problems)
    controller = values["controller"]
    needed = _sliding_mode_fields(controller) if controller["type"] == "sliding_mode" else {
        "gains", "kp", "kd", "torque_limit"}
    _fields_match(controller, "controller", needed, "by a {} controller{}".format(
        controller["type"], " with this feed-forward" if controller["type"] == "sliding_mode" else ""),
        problems, allowed=("cmac",) if controller["type"] == "sliding_mode" else ())
    _cmac_fields(controller.get("cmac"), "controller.cmac", problems)
    try:
        params = robot_params(values)
    except ValueError as error:
        problems.append(Problem("robot.parameters", None, str(error)))
        return problems, warnings
    if params.has_arm and "locked_arm" not in values:
        problems.append(Problem("locked_arm", None, "needed: the {} preset's arm has mass, and where it is held "
                                "changes the base's inertia".format(values["robot"]["preset"]), missing=True))
    if not params.has_arm and "locked_arm" in values:
        problems.append(Problem("locked_arm", values["locked_arm"],
                                "not used: this robot's arm has no mass; remove it"))
    if problems:
        return problems, warnings
    dt = values["simulation"]["dt"]
    base = base_model(values, nominal=True)
    for key in ("feedback_gain", "kp"):
        if key in controller:
            _discrete_loop_warnings(controller[key], base.mass_matrix, dt, "controller." + key, ("v", "omega"),
                                    warnings, _robust_slope(controller) if key == "feedback_gain" else 0.0)
    if controller["type"] == "sliding_mode" and controller["d_max"] > 0.0 and controller["boundary_layer"] == 0.0:
        warnings.append(Problem("controller.boundary_layer", 0.0, (
            "the robust term d_max s/|s| switches sign at every step near s = 0 (chattering at the control "
            "rate); a boundary layer of a few percent of the velocity smooths it")))
    speed = _reference_top_speed(values)
    if speed > THESIS_SPEED_LIMIT:
        warnings.append(Problem("reference.type", ref["type"], (
            "the reference reaches {:.3f} m/s, beyond the thesis's model assumption of at most 5 km/h "
            "({:.3f} m/s, section 4.1)").format(speed, THESIS_SPEED_LIMIT)))
    cmac = controller.get("cmac")
    if cmac and speed > cmac["input_range"]["speed"]:
        warnings.append(Problem("controller.cmac.input_range.speed", cmac["input_range"]["speed"], (
            "the reference speed reaches {:.3f} m/s: commanded speeds beyond the range are clipped "
            "(the trace reports the share)").format(speed)))
    return problems, warnings


def _reference_top_speed(values):
    ref, duration = values["reference"], values["simulation"]["duration"]
    if ref["type"] == "circle":
        return ref["radius"] * ref["angular_rate"]
    phi = ref["angle_rate"] * duration
    return ref["pitch"] * ref["angle_rate"] * math.sqrt(1.0 + phi * phi)


def plant_params(values, provenance=None):
    """The real robot's Params: the nominal robot changed by the scenario's ``plant`` section."""
    nominal = robot_params(values, provenance)
    plant = values.get("plant") or {}
    changes = {}
    mass_scale, inertia_scale = plant.get("mass_scale", 1.0), plant.get("inertia_scale", 1.0)
    if mass_scale != 1.0:
        changes.update({name: getattr(nominal, name) * mass_scale for name in ("m_base", "m1", "m2", "m3")})
    if inertia_scale != 1.0:
        changes.update({name: getattr(nominal, name) * inertia_scale for name in ("I_base", "I1", "I2", "I3")})
    for name in ("track_viscous", "track_coulomb", "joint_viscous", "joint_coulomb"):
        if name in plant:
            changes[name] = plant[name]
    if not changes:
        return nominal
    tags = {name: {"source": "assumed", "why": "the scenario's plant section: the real robot differs from the "
                                               "nominal one"} for name in changes}
    return nominal.replace(provenance=tags, **changes)


def base_model(values, nominal):
    """The locked-arm base model (mmlab.model.base_dynamics) of the nominal robot or of the real one."""
    from ..sim._kernel import locked_base

    params = robot_params(values) if nominal else plant_params(values)
    arm = values.get("locked_arm") or {}
    return locked_base(params, (arm.get("q1", 0.0), arm.get("q2", 0.0), arm.get("q3", 0.0)))


EE_REFERENCE_FIELDS = {"smooth_curve": ("start", "forward_speed", "sway", "dip", "period"),
                       "cornered_path": ("start", "side", "rise", "leg_time")}


def cross_checks_mm_tracking(values):
    """Fields that go together in an mm_tracking scenario; stability conditions and reach as warnings."""
    problems, warnings = [], []
    _step_count(values, problems)
    ref = values["reference"]
    _fields_match(ref, "reference", EE_REFERENCE_FIELDS[ref["type"]], "by a {} reference".format(ref["type"]),
                  problems)
    controller = values["controller"]
    if controller["base_channels"] == "backstepping" and "gains" not in controller:
        problems.append(Problem("controller.gains", None, "needed with base_channels: backstepping (Variant B)",
                                missing=True))
    if controller["feedforward"] == "cmac" and "cmac" not in controller:
        problems.append(Problem("controller.cmac", None, "needed by the cmac feed-forward", missing=True))
    _cmac_fields(controller.get("cmac"), "controller.cmac", problems)
    try:
        params = robot_params(values)
        plant_params(values)
    except ValueError as error:
        problems.append(Problem("robot.parameters", None, str(error)))
        return problems, warnings
    if not params.has_arm:
        problems.append(Problem("robot.preset", values["robot"]["preset"],
                                "the end effector needs an arm with dynamics; use a preset whose arm has mass"))
    if problems:
        return problems, warnings
    if controller["d_max"] > 0.0 and controller["boundary_layer"] == 0.0:
        warnings.append(Problem("controller.boundary_layer", 0.0, (
            "the robust term d_max s/|s| switches sign at every step near s = 0 (chattering at the control "
            "rate); a small boundary layer smooths it")))
    from ..sim._kernel import reduced_floats

    q0 = [values["initial"]["q"][k] for k in ("x", "y", "theta", "q1", "q2", "q3")]
    mbar, _ = reduced_floats(q0, [0.0] * 5, params)
    _discrete_loop_warnings(controller["feedback_gain"], mbar, values["simulation"]["dt"], "controller.feedback_gain",
                            ("distance", "heading", "q1", "q2", "q3"), warnings, _robust_slope(controller))
    top = params.platform_height + params.l1 + params.l2 + params.l3
    start = ref["start"]
    if start["z"] > top or start["z"] < params.platform_height + params.l1 - params.l2 - params.l3:
        warnings.append(Problem("reference.start.z", start["z"], (
            "out of the arm's vertical reach ({:.3f} to {:.3f} m with this robot): the end effector cannot get "
            "there, and the run shows how the controller copes (thesis Case II)").format(
                params.platform_height + params.l1 - params.l2 - params.l3, top)))
    return problems, warnings


CROSS_CHECKS = {"base_kinematic": cross_checks_base_kinematic, "base_dynamic": cross_checks_base_dynamic,
                "mm_dynamic": cross_checks_mm_dynamic, "mm_tracking": cross_checks_mm_tracking,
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
