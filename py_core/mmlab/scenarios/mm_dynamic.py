"""The file format of an ``mm_dynamic`` scenario: the mobile manipulator under actuator torques.

Run by :mod:`mmlab.sim.mm_dynamic`, shown by :mod:`mmlab.viz.mm_dynamic`.
"""
from __future__ import annotations

from .common import ROBOT_PRESET, header, joint_section, robot_problems, step_count, zeta_section
from .fields import Choice, Flag, Problem, Quantity, Section, symbol_label

PROFILES = ("constant", "pulse", "sine")  # the open-loop torque profiles (mmlab.control.open_loop; a test holds them equal)

SCHEMA = Section(dict(header(
    "mm_dynamic", "The mobile manipulator driven by actuator torques (reduced Lagrange dynamics).",
    robot=ROBOT_PRESET), **{
    "initial": Section({
        "q": joint_section("Initial configuration", ("m", "m", "rad", "rad", "rad", "rad"), -100.0, 100.0, "initial"),
        "nu": joint_section("Initial reduced velocity", ("m/s", "rad/s", "rad/s", "rad/s", "rad/s"), -10.0, 10.0,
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
                                             label=name, tex=symbol_label("", name), step=0.1)
                              for name in ("tau_R", "tau_L", "tau1", "tau2", "tau3")},
                             "Open loop: the torque amplitude at each actuator."),
        "setpoint": zeta_section("PD setpoint", ("m", "rad", "rad", "rad", "rad"), -100.0, 100.0),
        "kp": zeta_section("PD stiffness", ("N/m", "N m/rad", "N m/rad", "N m/rad", "N m/rad"), 0.0, 1.0e5),
        "kd": zeta_section("PD damping", ("N s/m", "N m s/rad", "N m s/rad", "N m s/rad", "N m s/rad"), 0.0, 1.0e4),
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


CONTROLLER_FIELDS = {
    "open_loop": {"always": ("profile", "amplitude"), "pulse": ("start", "duration"), "sine": ("frequency",)},
    "joint_pd": {"always": ("setpoint", "kp", "kd", "gravity_compensation")},
}


def cross_checks(values):
    """A controller's fields must match its type: the needed ones present, the others absent (never ignored)."""
    problems = []
    step_count(values, problems)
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
    return problems + robot_problems(values)
