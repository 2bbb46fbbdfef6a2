"""The master arm as a plant: the truth the master's controller acts on (lab issue 14).

:class:`MasterPlant` integrates :func:`mmlab.model.master_arm.forward_dynamics` with the arm's true parameters by
classical RK4, the motors' torques u and the operator's force F_h held over each step (a zero-order hold, as a
sampled controller applies them).  The controller sees only what the plant reports: q, q' (and F_h, measured).
Plain floats, one call per control step.

    >>> from mmlab.params import master_preset
    >>> from mmlab.model.master_arm import gravity_vector
    >>> p = master_preset()
    >>> arm = MasterPlant(p, (0.3, 1.2), 0.005)
    >>> q, qd = arm.step(gravity_vector((0.3, 1.2), p), (0.0, 0.0))      # gravity held: the arm stays put
    >>> [round(v, 12) for v in q + qd]
    [0.3, 1.2, 0.0, 0.0]
"""
from __future__ import annotations

import math

from ..model import master_arm as model


class MasterPlant(object):
    """The master arm ``params`` (a :class:`mmlab.params.MasterArmParams`, the truth) from joint angles ``q0``
    (2,) [rad] and rates ``qd0`` (2,) [rad/s] (default at rest), stepped every ``dt`` [s].

    ``step(torque, human_force)``: advance one dt with the torques u (2,) [N m] and the operator's force F_h (2,)
    [N] held; returns (q, q') as tuples.  ``end_effector()``: the handle's (x_m, x_m') [m, m/s] now.
    Attributes ``q``, ``qd``, ``time`` [s].
    """

    def __init__(self, params, q0, dt, qd0=(0.0, 0.0)):
        dt = float(dt)
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError("dt: the plant's step must be a finite number > 0 s, got {!r}".format(dt))
        values = [float(v) for v in tuple(q0) + tuple(qd0)]
        if len(values) != 4 or not all(math.isfinite(v) for v in values):
            raise ValueError("q0, qd0: two finite joint angles [rad] and two finite rates [rad/s] are needed, got "
                             "{!r} and {!r}".format(q0, qd0))
        self.params = params
        self.dt = dt
        self.q = (values[0], values[1])
        self.qd = (values[2], values[3])
        self.time = 0.0

    def _rate(self, q, qd, torque, force):
        return qd, model.forward_dynamics(q, qd, torque, force, self.params)

    def step(self, torque, human_force):
        """One RK4 step of dt with ``torque`` (2,) [N m] and ``human_force`` (2,) [N] held; returns (q, q')."""
        h = self.dt
        q, qd = self.q, self.qd
        torque = (float(torque[0]), float(torque[1]))
        force = (float(human_force[0]), float(human_force[1]))
        if not all(math.isfinite(v) for v in torque + force):
            raise ValueError("step: the torque {!r} N m and the operator's force {!r} N must be finite (a controller "
                             "that diverged?)".format(torque, force))
        k1q, k1v = self._rate(q, qd, torque, force)
        k2q, k2v = self._rate((q[0] + 0.5 * h * k1q[0], q[1] + 0.5 * h * k1q[1]),
                              (qd[0] + 0.5 * h * k1v[0], qd[1] + 0.5 * h * k1v[1]), torque, force)
        k3q, k3v = self._rate((q[0] + 0.5 * h * k2q[0], q[1] + 0.5 * h * k2q[1]),
                              (qd[0] + 0.5 * h * k2v[0], qd[1] + 0.5 * h * k2v[1]), torque, force)
        k4q, k4v = self._rate((q[0] + h * k3q[0], q[1] + h * k3q[1]),
                              (qd[0] + h * k3v[0], qd[1] + h * k3v[1]), torque, force)
        self.q = tuple(q[i] + h * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]) / 6.0 for i in range(2))
        self.qd = tuple(qd[i] + h * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]) / 6.0 for i in range(2))
        self.time += h
        return self.q, self.qd

    def end_effector(self):
        """(x_m, x_m'): the handle's position (2,) [m] and velocity J q' (2,) [m/s] in the base frame."""
        jac = model.jacobian(self.q, self.params)
        velocity = (jac[0][0] * self.qd[0] + jac[0][1] * self.qd[1], jac[1][0] * self.qd[0] + jac[1][1] * self.qd[1])
        return model.forward_kinematics(self.q, self.params), velocity
