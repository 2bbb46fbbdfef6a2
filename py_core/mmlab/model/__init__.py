"""Models of the mobile manipulator (thesis chapters 4-5, as the lab corrects them).

:mod:`.base` the tracked base's kinematics; :mod:`.arm` the 3-DOF arm (DH, Jacobian,
manipulability); :mod:`.kinematics` the whole robot's end effector and task Jacobian;
:mod:`.dynamics` the constrained and reduced Lagrange models; :mod:`.actuation` the sprockets
and joint motors (input matrices, friction); :mod:`.redundancy` the task Jacobian's null space;
:mod:`.mjcf` the same robot for MuJoCo, the independent engine the tests compare against.
"""
