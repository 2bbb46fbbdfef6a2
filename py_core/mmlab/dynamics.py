"""Public dynamics API of the mobile manipulator (batch-first; q (..., 6), qdot (..., 6), nu (..., 5), tau (..., 5)).

    >>> from mmlab import dynamics, params
    >>> p = params.preset("thesis")
    >>> Mbar, hbar, Ebar = dynamics.reduced([0, 0, 0, 0, 0, 0], [0.2, 0, 0, 0, 0], p)
    >>> nu_dot = dynamics.forward([0, 0, 0, 0, 0, 0], [0.2, 0, 0, 0, 0], [1, 1, 0, 0, 0], p)

The functions live in :mod:`mmlab.model.dynamics` and :mod:`mmlab.model.actuation`
(equations and thesis sections in their docstrings); this module is the documented entry point.
"""
from .model.actuation import (  # noqa: F401
    actuator_friction, actuator_rates, actuator_torques, friction, generalized_force, input_matrix, reduced_friction,
    reduced_input_matrix, sinusoidal_torques,
)
from .model.dynamics import (  # noqa: F401
    bias, constrained_accelerations, constraint_matrix, constraint_matrix_rate, coriolis_matrix, forward, gravity,
    kinetic_energy, mass_matrix, nullspace, nullspace_rate, potential_energy, reduced, reduced_coriolis, state_rate,
)

__all__ = [
    "mass_matrix", "bias", "coriolis_matrix", "gravity", "nullspace", "nullspace_rate", "constraint_matrix",
    "constraint_matrix_rate", "input_matrix", "reduced_input_matrix", "reduced", "reduced_coriolis", "forward",
    "constrained_accelerations", "friction", "reduced_friction", "actuator_friction", "actuator_rates",
    "generalized_force", "actuator_torques", "kinetic_energy", "potential_energy", "state_rate", "sinusoidal_torques",
]
