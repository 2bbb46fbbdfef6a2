"""Where a run is assembled from a scenario's values: the nominal robot, the real one, the locked base.

``locked_base(params, arm_angles)`` builds the base model with the arm held (its formulas are the
reduced model's, fenced as fast twins in :mod:`mmlab.sim._kernel`), ``locked_base_rate`` its
state rate.

The file format (:mod:`mmlab.scenarios`) only validates the values; what they make is decided
here, once, for every kind that needs it.
"""
from __future__ import annotations

from ..params import PRESETS
from ._kernel import closed_form_rate, locked_base

__all__ = ["robot_params", "plant_params", "locked_base", "locked_base_model", "locked_base_rate",
           "disturbance_channels", "without_disturbance"]


def robot_params(values, provenance=None):
    """The Params of a scenario's robot section: the preset with the listed parameters replaced."""
    robot = values["robot"]
    base = PRESETS[robot["preset"]]
    changes = robot.get("parameters") or {}
    if not changes:
        return base
    tags = {name: (provenance or {}).get("robot.parameters." + name) for name in changes}
    return base.replace(provenance=tags, **changes)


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


def locked_base_model(values, nominal):
    """The locked-arm base model (:func:`mmlab.sim._kernel.locked_base`) of the nominal robot or of the real one."""
    params = robot_params(values) if nominal else plant_params(values)
    arm = values.get("locked_arm") or {}
    return locked_base(params, (arm.get("q1", 0.0), arm.get("q2", 0.0), arm.get("q3", 0.0)))


def locked_base_rate(model, amplitudes=(0.0, 0.0), phases=(0.0, 0.0), frequency=0.0):
    """The locked base's state rate ``rate(t, x, tau) -> xdot`` (x = [x, y, theta, v, omega], tau = (tau_R, tau_L)
    [N m]) with the sinusoidal disturbance ``a_i sin(w t + phi_i)`` on each sprocket (amplitudes and phases for
    (tau_R, tau_L), w = frequency): the plant of the base_dynamic runs (and of the exercise checks that close a loop
    on it), in floats."""
    return closed_form_rate(model, amplitudes, phases, frequency)


def disturbance_channels(section, names):
    """(amplitudes, phases, angular frequency) of a scenario's disturbance section, for the actuators ``names``."""
    return (tuple(section["amplitude"][name] for name in names), tuple(section["phase"][name] for name in names),
            section["angular_frequency"])


def without_disturbance(section):
    """The disturbance section with every amplitude zero: what the designer's pretraining runs see."""
    return dict(section, amplitude={name: 0.0 for name in section["amplitude"]})
