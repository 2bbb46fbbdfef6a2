"""Public kinematics API of the mobile manipulator (batch-first; q is (..., 6), p a :class:`mmlab.params.Params`).

    >>> from mmlab import kinematics, params
    >>> p = params.preset("thesis")
    >>> kinematics.ee_position([0, 0, 0, 0, 0, 0], p)    # arm stretched forward
    array([0.6 , 0.  , 0.66])

The functions live in :mod:`mmlab.model.kinematics` and :mod:`mmlab.model.arm`
(equations and thesis sections in their docstrings); this module is the
documented entry point.
"""
from .model.arm import (  # noqa: F401
    ManipulabilityPeak, arm_jacobian, arm_jacobian_determinant, arm_joint_rates, arm_joint_torques, arm_position,
    arm_singularity_margins, arm_transforms, dh_transform, manipulability, manipulability_max,
)
from .model.kinematics import (  # noqa: F401
    base_transform, ee_jacobian, ee_position, task_jacobian, world_frames,
)

__all__ = [
    "ee_position", "ee_jacobian", "task_jacobian", "base_transform", "world_frames",
    "arm_position", "arm_jacobian", "arm_jacobian_determinant", "arm_transforms", "dh_transform",
    "arm_joint_rates", "arm_joint_torques", "arm_singularity_margins", "manipulability", "manipulability_max",
    "ManipulabilityPeak",
]
