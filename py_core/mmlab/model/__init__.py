"""Models of the mobile manipulator: so far the tracked base's kinematics (:mod:`mmlab.model.base`)."""
