"""An ``mm_configuration`` evaluation: the whole robot at one configuration (thesis chapters 3 and 6).

The task Jacobian J_v S, the basis of its null space, and a motion along a null direction with the
end effector still.  Its file format is :mod:`mmlab.scenarios.mm_configuration`, its page
:mod:`mmlab.viz.mm_configuration`.
"""
from __future__ import annotations

import numpy as np

from ..model import kinematics, redundancy
from .integrate import rk4_step
from .plant import robot_params
from .trace import OK, Trace

NULL_MOTION_STEPS = 100  # RK4 steps along the null motion


def preflight(scenario):
    """No modelling assumption to check for one configuration."""
    return []


def null_motion(q, params, direction, amount, steps=NULL_MOTION_STEPS):
    """Follow a null direction from q for ``amount`` (m of driving, or rad of turning), with RK4.

    Returns (s (steps+1,), q (steps+1, 6), end-effector drift (steps+1,) [m]): the drift is only
    integration error, since every step is tangent to the set where the end effector is still.
    ValueError where the arm cannot take the base's motion back (:func:`mmlab.model.redundancy.null_direction`).
    """
    q = kinematics.check_q(q)
    start = kinematics.ee_position(q, params)

    def rate(_s, x):
        return redundancy.null_motion_rate(x, params, direction)

    ds = float(amount) / steps
    path = [q]
    for k in range(steps):
        path.append(rk4_step(rate, k * ds, path[-1], ds))
    path = np.array(path)
    drift = np.linalg.norm(kinematics.ee_position(path, params) - start, axis=-1)
    return np.arange(steps + 1) * ds, path, drift


def run(scenario):
    """Evaluate the configuration and follow the null motion; a Trace over the motion parameter ``s``."""
    params = robot_params(scenario.values, scenario.provenance)
    q = np.array([scenario.values["configuration"][k] for k in ("x", "y", "theta", "q1", "q2", "q3")])
    spec = scenario.values["null_motion"]
    jac = kinematics.task_jacobian(q, params)
    basis = redundancy.null_space_basis(jac)
    singular = np.linalg.svd(jac, compute_uv=False)
    status = dict(OK)
    try:
        s, path, drift = null_motion(q, params, spec["direction"], spec["amount"])
    except ValueError as error:
        s, path, drift = np.zeros(1), q[np.newaxis], np.zeros(1)
        status = {"diverged": False, "diverged_at": None, "reason": str(error)}
    ee = kinematics.ee_position(q, params)
    direction = redundancy.null_direction(q, params, spec["direction"]) if status["reason"] is None else np.zeros(5)
    series = {"s": s, "q": path, "ee_drift": drift}
    columns = {"q": [("x", "m"), ("y", "m"), ("theta", "rad"), ("q1", "rad"), ("q2", "rad"), ("q3", "rad")]}
    metrics = {"ee": ee.tolist(), "rank": int(np.sum(singular > 1e-9)), "singular_values": singular.tolist(),
               "null_dimension": int(basis.shape[1]), "ee_drift_max": float(np.max(drift)),
               "null_direction": direction.tolist()}
    return Trace("mm_configuration", series, metrics, status, columns, params=params,
                 details={"q": q, "task_jacobian": jac, "null_basis": basis, "ee": ee})
