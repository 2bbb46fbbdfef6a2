"""The file format of an ``mm_tracking`` scenario: the end effector following a 3-D reference.

Run by :mod:`mmlab.sim.mm_tracking`, shown by :mod:`mmlab.viz.mm_tracking`.
"""
from __future__ import annotations

from .base_dynamic import SCHEMA as BASE_DYNAMIC
from .common import (KANAYAMA_GAINS, ROBOT_PRESET, channels, cmac_fields, cmac_section, control_simulation,
                     disturbance_section, fields_match, header, joint_section, robot_has_arm, robot_problems, span,
                     step_count, vector3)
from .fields import Choice, Problem, Quantity, Section

PLANT_FIELDS = BASE_DYNAMIC.fields["plant"].fields  # the base's plant section, with the joints' friction added below

MM_CMAC_RANGE = Section({
    "speed": span("m/s", "Input v_ref", 10.0, "CMAC range v"),
    "yaw_rate": span("rad/s", "Input omega_ref", 20.0, "CMAC range omega"),
    "joint_rate": span("rad/s", "Inputs dq_ref", 20.0, "CMAC range joint rates"),
    "acceleration": span("m/s^2", "Input vdot_ref (reference_rates inputs)", 100.0, "CMAC range vdot"),
    "yaw_acceleration": span("rad/s^2", "Input omegadot_ref (reference_rates inputs)", 100.0, "CMAC range omegadot"),
    "joint_acceleration": span("rad/s^2", "Inputs ddq_ref", 100.0, "CMAC range joint accelerations"),
}, "The CMAC's input ranges; samples outside are clipped and counted (the arm angles span +-pi).")


def mm_cmac_section():
    section = cmac_section(MM_CMAC_RANGE)
    fields = dict(section.fields, inputs=Choice(
        ["reference_rates", "reference_rates_and_arm_angles"],
        "The 10 inputs: nu_ref and its rate (sources.html#cmac-inputs), or with the two base accelerations "
        "replaced by q2 and q3 so the CMAC can represent gravity (the variant of sources.html#cmac-inputs)."))
    return Section(fields, section.doc, optional=section.optional)


SCHEMA = Section(dict(header(
    "mm_tracking", "The mobile manipulator's end effector following a 3-D reference under sliding-mode control.",
    robot=ROBOT_PRESET), **{
    "plant": Section(dict(PLANT_FIELDS, **{
        "joint_viscous": Quantity("N m s/rad", "The real viscous friction at each arm joint.", 0.0, 100.0,
                                  label="plant joint viscous friction", step=0.01),
        "joint_coulomb": Quantity("N m", "The real Coulomb friction at each arm joint.", 0.0, 100.0,
                                  label="plant joint Coulomb friction", step=0.01),
    }), "How the real robot differs from the nominal one the controller assumes (the robot section).",
        optional=("mass_scale", "inertia_scale", "track_viscous", "track_coulomb", "joint_viscous", "joint_coulomb")),
    "initial": Section({"q": joint_section("Initial configuration", ("m", "m", "rad", "rad", "rad", "rad"), -100.0,
                                            100.0, "initial")}, "The configuration at t = 0 (at rest)."),
    "reference": Section({
        "type": Choice(["smooth_curve", "cornered_path"], "Case I's smooth curve, or Case II's cornered path "
                                                          "(thesis 8.5; sources.html#case-i-curve, #case-ii-reach)."),
        "start": vector3("Where the reference starts", "reference start", -100.0, 100.0),
        "forward_speed": Quantity("m/s", "Smooth curve: speed along x.", -1.4, 1.4, label="forward speed", step=0.01),
        "sway": Quantity("m", "Smooth curve: amplitude of the sideways sway.", 0.0, 2.0, label="sway", step=0.01),
        "dip": Quantity("m", "Smooth curve: amplitude of the dip in z, z_d = z0 - dip (1 - cos(2 pi t / period)); the curve dips 2 dip.", -1.0, 1.0, label="dip", step=0.01),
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
                                "(sources.html#variant-b): Kanayama's law tracking the base's share as a pose."),
        "ee_gain": Quantity("1/s", "K_p of the end-effector position correction.", 0.0, 100.0, label="K_p",
                            tex="$K_p$", step=0.1),
        "damping": Quantity("m", "Damping mu_d of the least-squares inverse.", 0.0, 1.0, label="DLS damping",
                            step=0.001),
        "max_ee_speed": Quantity("m/s", "The position correction K_p (p_d - p_e) is held to +-this on each axis.",
                                 0.0, 10.0, exclusive_minimum=True, label="correction speed limit", step=0.01),
        "rate_filter": Quantity("s", "Time constant of the filter on the numerical derivative of nu_ref.", 0.0,
                                10.0, label="rate filter", step=0.001),
        "null_gain": Quantity("1/(m^3 s)", "Pseudo-inverse: gain k_m of the null-space motion up the manipulability "
                                           "gradient (0: none).", 0.0, 1.0e4, label="null-space gain", step=1.0),
        "gains": KANAYAMA_GAINS,
        "slope": channels("Surface slope Lambda", ("1/s",) * 5, 0.0, 100.0, "Lambda", step=0.1, tex=r"\Lambda_{}"),
        "feedback_gain": channels("Sliding gain K_s", ("N s/m", "N m s/rad", "N m s/rad", "N m s/rad", "N m s/rad"),
                                   0.0, 1.0e5, "K_s", exclusive=True, step=0.1, tex="K_{{s,{}}}"),
        "d_max": Quantity("N or N m", "Robust term's bound on the unlearned dynamics and disturbance.", 0.0, 1.0e4,
                          label="d_max", tex=r"$d_{\max}$", step=0.1),
        "boundary_layer": Quantity("", "Boundary layer delta of the robust term (0: discontinuous).", 0.0, 10.0,
                                   label="boundary layer", step=0.001),
        "feedforward": Choice(["cmac", "none", "exact_model"],
                              "The feed-forward f_hat: the CMAC, none (sliding mode alone), or the real robot's "
                              "exact model (computed torque, the best case)."),
        "cmac": mm_cmac_section(),
        "torque_limit": Section({
            "tracks": Quantity("N m", "Each sprocket's torque is clipped to +-this.", 0.0, 1.0e4,
                               exclusive_minimum=True, label="track torque limit", step=0.1),
            "joints": Quantity("N m", "Each joint's torque is clipped to +-this.", 0.0, 1.0e4,
                               exclusive_minimum=True, label="joint torque limit", step=0.1),
        }, "Actuator limits (saturation is reported)."),
    }, "The controller.", optional=("gains", "cmac")),
    "disturbance": disturbance_section(
        ("tau_R", "tau_L", "tau1", "tau2", "tau3"), "Disturbance torques on the actuators, tau_d,i = a_i "
        "sin(w t + phi_i) (the thesis: sinusoids on the wheel actuators, section 8.3, and disturbance blocks on the "
        "joint actuators, Fig. 8.8; values not given)."),
    "simulation": control_simulation("end-effector error", 0.0005),
}), "The mobile manipulator tracking an end-effector reference.", optional=("description", "plant"))

EE_REFERENCE_FIELDS = {"smooth_curve": ("start", "forward_speed", "sway", "dip", "period"),
                       "cornered_path": ("start", "side", "rise", "leg_time")}


def cross_checks(values):
    """Fields that go together in an mm_tracking scenario (stability and reach: mmlab.sim's preflight)."""
    problems = []
    step_count(values, problems)
    ref = values["reference"]
    fields_match(ref, "reference", EE_REFERENCE_FIELDS[ref["type"]], "by a {} reference".format(ref["type"]),
                  problems)
    controller = values["controller"]
    if controller["base_channels"] == "backstepping" and "gains" not in controller:
        problems.append(Problem("controller.gains", None, "needed with base_channels: backstepping (Variant B)",
                                missing=True))
    if controller["feedforward"] == "cmac" and "cmac" not in controller:
        problems.append(Problem("controller.cmac", None, "needed by the cmac feed-forward", missing=True))
    cmac_fields(controller.get("cmac"), "controller.cmac", problems)
    robot = robot_problems(values)
    if robot:
        return problems + robot
    if not robot_has_arm(values):
        problems.append(Problem("robot.preset", values["robot"]["preset"],
                                "the end effector needs an arm with dynamics; use a preset whose arm has mass"))
    return problems
