"""The file format of a ``base_dynamic`` scenario: the tracked base with its dynamics under a controller.

Run by :mod:`mmlab.sim.base_dynamic`, shown by :mod:`mmlab.viz.base_dynamic`.
"""
from __future__ import annotations

from .common import (INITIAL_OFFSET, KANAYAMA_GAINS, ROBOT_PRESET, arm_angles, cmac_fields, cmac_section,
                     control_simulation, disturbance_section, fields_match, header, pair, robot_has_arm, robot_problems,
                     span, step_count)
from .fields import Choice, Problem, Quantity, Section

BASE_CMAC_RANGE = Section({
    "speed": span("m/s", "Inputs v_c", 10.0, "CMAC range v_c"),
    "yaw_rate": span("rad/s", "Inputs omega_c", 20.0, "CMAC range omega_c"),
    "acceleration": span("m/s^2", "Inputs vdot_c", 100.0, "CMAC range vdot_c"),
    "yaw_acceleration": span("rad/s^2", "Inputs omegadot_c", 100.0, "CMAC range omegadot_c"),
}, "The CMAC's input ranges (the commanded velocities and their rates: sources.html#cmac-inputs); samples "
   "outside are clipped and counted.")

SCHEMA = Section(dict(header(
    "base_dynamic", "The tracked base with its dynamics, under a torque-level tracking controller.",
    robot=ROBOT_PRESET), **{
    "locked_arm": arm_angles(("Waist angle the arm is held at.", "Shoulder angle the arm is held at.",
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
        "type": Choice(["circle", "spiral"], "Shape of the reference path (sources.html#circle-reference, #spiral-reference)."),
        "radius": Quantity("m", "Circle: its radius.", 0.2, 5.0, label="circle radius", step=0.05),
        "angular_rate": Quantity("rad/s", "Circle: angular rate around it (counter-clockwise).", 0.01, 2.0,
                                 label="reference angular rate", step=0.01),
        "pitch": Quantity("m/rad", "Spiral: radius gained per radian, c in r = c gamma.", 0.01, 2.0,
                          label="spiral pitch", step=0.001),
        "angle_rate": Quantity("rad/s", "Spiral: rate of the spiral angle gamma.", 0.01, 2.0,
                               label="spiral angle rate", step=0.001),
    }, "The reference path (thesis eqs. 7.1-7.5).", optional=("radius", "angular_rate", "pitch", "angle_rate")),
    "initial_offset": INITIAL_OFFSET,
    "controller": Section({
        "type": Choice(["sliding_mode", "kinematic_pd"],
                       "Backstepping into a sliding-mode torque loop (thesis 7.2), or the kinematic-only baseline: "
                       "backstepping with a PD velocity loop."),
        "gains": KANAYAMA_GAINS,
        "surface": Choice(["integral", "plain"], "Sliding surface: s = Lambda int(v_c - v) + (v_c - v) "
                                                 "(sources.html#surface-reading), or s = v_c - v."),
        "slope": pair("Surface slope Lambda", (("v", "1/s"), ("omega", "1/s")), 0.0, 100.0, "Lambda",
                       step=0.1, tex=r"\Lambda_{}"),
        "feedback_gain": pair("Sliding gain K_s", (("v", "N s/m"), ("omega", "N m s/rad")), 0.0, 1.0e5, "K_s",
                               exclusive=True, step=1.0, tex="K_{{s,{}}}"),
        "d_max": Quantity("N or N m", "Robust term's bound on the unlearned dynamics and disturbance.", 0.0, 1.0e4,
                          label="d_max", tex=r"$d_{\max}$", step=0.1),
        "boundary_layer": Quantity("m/s or rad/s", "Boundary layer delta of the robust term (0: discontinuous).",
                                   0.0, 10.0, label="boundary layer", step=0.001),
        "feedforward": Choice(["cmac", "none", "exact_model"],
                              "The feed-forward f_hat: the CMAC, none (sliding mode alone), or the real robot's "
                              "exact model (computed torque, the best case)."),
        "cmac": cmac_section(BASE_CMAC_RANGE),
        "kp": pair("PD velocity loop stiffness", (("v", "N s/m"), ("omega", "N m s/rad")), 0.0, 1.0e5, "k_P",
                    step=1.0, tex="k_{{P,{}}}"),
        "kd": pair("PD velocity loop damping", (("v", "N s^2/m"), ("omega", "N m s^2/rad")), 0.0, 1.0e4, "k_D",
                    step=0.1, tex="k_{{D,{}}}"),
        "torque_limit": Quantity("N m", "Each sprocket's torque is clipped to +-this (saturation is reported).",
                                 0.0, 1.0e4, exclusive_minimum=True, label="torque limit", step=0.1),
    }, "The controller.", optional=("surface", "slope", "feedback_gain", "d_max", "boundary_layer", "feedforward",
                                    "cmac", "kp", "kd")),
    "disturbance": disturbance_section(
        ("tau_R", "tau_L"), "Disturbance torques at the sprockets, tau_d,i = a_i sin(w t + phi_i) (thesis 8.3: "
                            "sinusoidal, values not given): the same phase on both tracks pushes the base along its "
                            "heading, opposite phases turn it."),
    "simulation": control_simulation("position error", 0.0001),
}), "A tracked base with dynamics under a tracking controller.", optional=("description", "locked_arm", "plant"))

REFERENCE_FIELDS = {"circle": ("radius", "angular_rate"), "spiral": ("pitch", "angle_rate")}
SLIDING_FIELDS = ("gains", "surface", "slope", "feedback_gain", "d_max", "boundary_layer", "feedforward",
                  "torque_limit")


def _sliding_mode_fields(controller):
    """Needed fields; the CMAC section may stay when the feed-forward is switched off (and the slope with
    the plain surface), so a page can switch them."""
    return set(SLIDING_FIELDS) | ({"cmac"} if controller.get("feedforward") == "cmac" else set())


def cross_checks(values):
    """Fields that must go together in a base_dynamic scenario (the stability conditions: mmlab.sim's preflight)."""
    problems = []
    step_count(values, problems)
    ref = values["reference"]
    fields_match(ref, "reference", REFERENCE_FIELDS[ref["type"]], "by a {} reference".format(ref["type"]), problems)
    controller = values["controller"]
    needed = _sliding_mode_fields(controller) if controller["type"] == "sliding_mode" else {
        "gains", "kp", "kd", "torque_limit"}
    fields_match(controller, "controller", needed, "by a {} controller{}".format(
        controller["type"], " with this feed-forward" if controller["type"] == "sliding_mode" else ""),
        problems, allowed=("cmac",) if controller["type"] == "sliding_mode" else ())
    cmac_fields(controller.get("cmac"), "controller.cmac", problems)
    robot = robot_problems(values)
    if robot:
        return problems + robot
    has_arm = robot_has_arm(values)
    if has_arm and "locked_arm" not in values:
        problems.append(Problem("locked_arm", None, "needed: the {} preset's arm has mass, and where it is held "
                                "changes the base's inertia".format(values["robot"]["preset"]), missing=True))
    if not has_arm and "locked_arm" in values:
        problems.append(Problem("locked_arm", values["locked_arm"],
                                "not used: this robot's arm has no mass; remove it"))
    return problems
