"""An ``arm_configuration`` evaluation: the arm at one configuration (thesis section 4.5).

End effector, Jacobian, manipulability (correct and as printed), the singularity margins, the
velocity ellipsoid's axes, and manipulability sweeps along q2 and q3.  Its file format is
:mod:`mmlab.scenarios.arm_configuration`, its page :mod:`mmlab.viz.arm_configuration`.
"""
from __future__ import annotations

import math

import numpy as np

from ..model import arm as arm_model
from ..model import kinematics
from .plant import robot_params
from .trace import OK, Trace

SWEEP_POINTS = 361  # one sample per degree over a full turn


def preflight(scenario):
    """No modelling assumption to check for one configuration."""
    return []


def run(scenario):
    """Evaluate the configuration; a Trace whose series are the two sweeps (over ``sweep`` [rad])."""
    params = robot_params(scenario.values, scenario.provenance)
    q_arm = np.array([scenario.values["configuration"][k] for k in ("q1", "q2", "q3")])
    q = np.concatenate(([0.0, 0.0, 0.0], q_arm))
    jac = arm_model.arm_jacobian(q_arm, params)
    det = float(arm_model.arm_jacobian_determinant(q_arm, params))
    w = abs(det)
    peak = arm_model.manipulability_max(params.l2, params.l3)
    elbow, reach = arm_model.arm_singularity_margins(q_arm, params)
    ee_arm = arm_model.arm_position(q_arm, params)
    ee_world = kinematics.ee_position(q, params)
    # the velocity ellipsoid: end-effector velocities for unit joint-rate norm; semi-axes = J's singular values
    u, singular, _ = np.linalg.svd(jac)
    sweep = np.linspace(-math.pi, math.pi, SWEEP_POINTS)
    along_q3 = np.stack((np.full_like(sweep, q_arm[0]), np.full_like(sweep, q_arm[1]), sweep), axis=-1)
    along_q2 = np.stack((np.full_like(sweep, q_arm[0]), sweep, np.full_like(sweep, q_arm[2])), axis=-1)
    series = {"sweep": sweep,
              "w_q3": arm_model.manipulability(along_q3, params),
              "printed_q3": np.abs(arm_model.manipulability(along_q3, params, "thesis_printed")),
              "w_q2": arm_model.manipulability(along_q2, params),
              "printed_q2": np.abs(arm_model.manipulability(along_q2, params, "thesis_printed"))}
    singular_now = "elbow (sin q3 = 0)" if elbow < 1e-3 else ("shoulder (wrist on the waist axis)" if reach < 1e-3 else
                                                              "none")
    metrics = {"ee_arm": ee_arm.tolist(), "ee_world": ee_world.tolist(), "det_J": det, "manipulability": w,
               "manipulability_yoshikawa": float(arm_model.manipulability(q_arm, params, "yoshikawa")),
               "thesis_printed": float(arm_model.manipulability(q_arm, params, "thesis_printed")), "w_max": peak.w,
               "w_ratio": w / peak.w, "elbow_margin": float(elbow), "shoulder_margin": float(reach),
               "singular": singular_now, "singular_values": singular.tolist()}
    details = {"q": q, "jacobian": jac, "ellipsoid_axes": u * np.maximum(singular, 2e-3)}
    return Trace("arm_configuration", series, metrics, dict(OK), {}, params=params, details=details)
