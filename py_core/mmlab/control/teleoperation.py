"""Teleoperation: the master side's laws (paper 2 eqs. 35-42; lab issue 14).

The operator holds the handle of the master arm (:mod:`mmlab.model.master_arm`) and pushes it with F_h.  The
master does not simply follow the hand: it is made to behave like a **target model** (paper 2 eq. 36, per axis)

    M_d x_md'' + C_d x_md' + G_d = F_h - k_f F_fb                                            (:class:`TargetModel`)

driven by the operator's force less a scaled share of the environment's force fed back from the slaves: in the
**prediction** mode F_fb is the force predicted at the master from the delayed estimate of the environment
(eq. 35, :func:`predicted_force`, evaluated at the scaled target ``k_m (x_md - x_m0)``, ``k_m x_md'``), in the
**reflection** mode the measured environment force, delayed.  The lab's values (sources.html#teleoperation):
M_d = 2 I, C_d = 0.4 I (paper), G_d = 0 (assumed: the paper's [0, 19.6] N drives the target 13 m away).

The **master's adaptive robust law** (eqs. 38-42, with the corrected adaptation sign; :class:`MasterController`)
makes the handle track the target, x_mdt = x_md (Phi_o = I)::

    e_m = x_m - x_mdt,  s_m = e_m' + k_m1 e_m,  x_r' = x_mdt' - k_m1 e_m,  x_r'' = x_mdt'' - k_m1 e_m'
    u_mc = phi_m^T theta_m_hat - F_h + u_f - K_p s_m,   u_m = J^T u_mc
    theta_m_hat' = Proj(-Gamma_m phi_m s_m),   u_f = -(h^2 / (4 sigma_m)) s_m,  h = ||theta_max - theta_min|| ||phi_m||

With the Cartesian model ``M_c x'' + C_c x' + G_c = J^-T u_m + F_h`` this gives
``M_c s_m' + C_c s_m = phi_m^T (theta_m_hat - theta_m) + u_f - K_p s_m``, and with ``V = s^T M_c s / 2 +
theta_tilde^T Gamma^-1 theta_tilde / 2`` (``M_c' - 2 C_c`` skew) the estimate's term cancels only with the minus:
paper 2's eq. 40 prints ``+ phi_m s_m``, which drives the estimate away (``printed_sign=True`` keeps it, for the
comparison; sources.html#teleoperation).  The projection and the robust gain are
:mod:`mmlab.control.adaptation`'s.

**The object's target** at the slaves, before the reference filter H_r (:func:`object_target`):
``x_o(0) + k_m (x_m(t - T) - x_m(0))``.  The operator's force in paper 2's simulation: :func:`human_force`.

Plain floats (tuples); one call per control step.  A step of the teleoperation loop at time t (a sketch)::

    force = F_h(t) - k_f F_fb                      # reflection: F_fb = F_e(t - T), held over the step
    a_md = target.acceleration_for(force)          # x_md'' at t, with this step's force
    x_m, v_m = plant.end_effector()
    u, e, s, theta = controller.command(q, qd, target.position, target.velocity, a_md, F_h(t), dt)
    q, qd = plant.step(u, F_h(t))
    target.step(force, dt)                         # or, in prediction mode, target.step_with(force_of_state, dt)
"""
from __future__ import annotations

import math
from collections import namedtuple

from ..model import master_arm as arm
from . import adaptation


def human_force(t, amplitude=1.0, frequency=0.5):
    """The operator's force in paper 2's simulation, ``A [0.5 sin(2 pi f t), sin(2 pi f t)]`` [N] at time t [s]
    (paper 2: A = 1, f = 0.5 Hz, i.e. sin(pi t)).

        >>> [round(v, 12) for v in human_force(0.5, 2.0)]
        [1.0, 2.0]
    """
    s = amplitude * math.sin(2.0 * math.pi * frequency * t)
    return (0.5 * s, s)


def predicted_force(theta_e, displacement, velocity, k_m):
    """Paper 2's eq. 35, the environment's force predicted at the master (2,) [N]: per axis j,
    ``B_j k_m v_j + K_j k_m d_j + C_j`` with ``theta_e = [B1, B2, K1, K2, C1, C2]`` [N s/m, N/m, N] (the
    estimate, delayed), ``displacement`` d = x - x_m0 (2,) [m] and ``velocity`` v (2,) [m/s] of the master (or
    of its target), ``k_m`` the position scaling master -> slaves.

        >>> predicted_force([50.0, 30.0, 50.0, 10.0, 1.0, 0.0], (0.01, -0.02), (0.1, 0.0), 10.0)
        (56.0, -2.0)
    """
    if len(theta_e) != 6:
        raise ValueError("theta_e: 6 numbers [B1, B2, K1, K2, C1, C2] are needed, got {}".format(len(theta_e)))
    return (theta_e[0] * k_m * velocity[0] + theta_e[2] * k_m * displacement[0] + theta_e[4],
            theta_e[1] * k_m * velocity[1] + theta_e[3] * k_m * displacement[1] + theta_e[5])


def object_target(x_m_delayed, x_m_start, x_o_start, k_m):
    """The object's raw target (2,) [m], ``x_o(0) + k_m (x_m(t - T) - x_m(0))`` (Phi_o = I; before H_r).

        >>> object_target((0.11, 0.15), (0.1, 0.15), (2.0, 1.0), 10.0)
        (2.1, 1.0)
    """
    return (x_o_start[0] + k_m * (x_m_delayed[0] - x_m_start[0]), x_o_start[1] + k_m * (x_m_delayed[1] - x_m_start[1]))


def _pair(values, name, positive=False, allow_zero=True):
    """Two finite floats; ValueError naming ``name`` otherwise."""
    try:
        out = tuple(float(v) for v in values)
    except (TypeError, ValueError):
        raise ValueError("{}: two numbers are needed, got {!r}".format(name, values))
    if len(out) != 2 or not all(math.isfinite(v) for v in out):
        raise ValueError("{}: two finite numbers are needed, got {!r}".format(name, values))
    if positive and not all(v > 0.0 or (allow_zero and v == 0.0) for v in out):
        raise ValueError("{}: both entries must be {} 0, got {!r}".format(name, ">=" if allow_zero else ">", values))
    return out


def _phi_functions(rate, dt):
    """(E1, E2) for z = rate dt >= 0: ``E1 = (1 - e^-z) / rate``, ``E2 = (dt - E1) / rate`` (dt and dt^2 / 2 at
    rate 0), by their series below z = 0.01 (no cancellation)."""
    z = rate * dt
    if z < 0.01:
        e1 = dt * (1.0 - z / 2.0 + z * z / 6.0 - z ** 3 / 24.0 + z ** 4 / 120.0 - z ** 5 / 720.0)
        e2 = dt * dt * (0.5 - z / 6.0 + z * z / 24.0 - z ** 3 / 120.0 + z ** 4 / 720.0 - z ** 5 / 5040.0)
        return e1, e2
    e1 = -math.expm1(-z) / rate
    return e1, (dt - e1) / rate


class TargetModel(object):
    """Paper 2's target model (eq. 36) per axis: ``M_d x'' + C_d x' + G_d = force`` [N].

    ``TargetModel(mass (2,) [kg], damping (2,) [N s/m], gravity (2,) [N], start_position (2,) [m])``, at rest at
    the start.  Attributes ``position``, ``velocity``, ``acceleration`` (tuples; the acceleration is the last
    step's, at its end, with its force).

    - ``acceleration_for(force)``: x'' now with ``force`` (2,) [N] (what the controller needs at the step's
      start, with the step's force).
    - ``step(force, dt)``: advance dt [s] **exactly** with ``force`` held (closed form of the linear ODE).  Use it
      when the force does not depend on the target's own state: the reflection mode (F_h - k_f F_e(t - T)).
    - ``step_with(force_of_state, dt)``: advance dt by RK4 with the force evaluated at RK4's stages,
      ``force_of_state(position, velocity) -> (2,)``.  Use it in the prediction mode, where
      ``force = F_h(t) - k_f F_e_hat(k_m (x_md - x_m0), k_m x_md')`` depends on the target's current state
      (eq. 36's loop closes locally, with no delay): holding that force over dt would be explicit Euler in the
      loop's stiffness k_f K k_m and damping k_f B k_m.

    Both return (position, velocity, acceleration) after the step.

        >>> t = TargetModel((2.0, 2.0), (0.4, 0.0), (0.0, 0.0), (0.0, 0.0))
        >>> [round(v, 12) for v in t.step((1.0, 1.0), 1.0)[0]]   # x: (F/C) (t - (M/C)(1 - e^(-C t/M))), y: F t^2 / 2M
        [0.234134413475, 0.25]
        >>> round(2.5 * (1.0 - 5.0 * -math.expm1(-0.2)), 12)
        0.234134413475
    """

    def __init__(self, mass, damping, gravity, start_position):
        self.mass = _pair(mass, "target.mass", positive=True, allow_zero=False)
        self.damping = _pair(damping, "target.damping", positive=True)
        self.gravity = _pair(gravity, "target.gravity")
        self.position = _pair(start_position, "target.start_position")
        self.velocity = (0.0, 0.0)
        self.acceleration = (0.0, 0.0)

    def acceleration_for(self, force):
        """x'' (2,) [m/s^2] at the current state with ``force`` (2,) [N]: ``(force - G_d - C_d x') / M_d``."""
        return tuple((force[j] - self.gravity[j] - self.damping[j] * self.velocity[j]) / self.mass[j]
                     for j in range(2))

    def step(self, force, dt):
        """Advance dt [s] exactly with ``force`` (2,) [N] held: per axis, with k = C_d / M_d and
        a0 = x''(0), ``x' = x0' + a0 E1``, ``x = x0 + x0' dt + a0 E2``, ``x'' = a0 e^(-k dt)``
        (E1 = (1 - e^(-k dt)) / k, E2 = (dt - E1) / k)."""
        a0 = self.acceleration_for(force)
        position, velocity, acceleration = [], [], []
        for j in range(2):
            rate = self.damping[j] / self.mass[j]
            e1, e2 = _phi_functions(rate, dt)
            position.append(self.position[j] + self.velocity[j] * dt + a0[j] * e2)
            velocity.append(self.velocity[j] + a0[j] * e1)
            acceleration.append(a0[j] * math.exp(-rate * dt))
        self.position, self.velocity, self.acceleration = tuple(position), tuple(velocity), tuple(acceleration)
        return self.position, self.velocity, self.acceleration

    def _rate(self, x, v, force_of_state):
        f = force_of_state(x, v)
        return v, tuple((f[j] - self.gravity[j] - self.damping[j] * v[j]) / self.mass[j] for j in range(2))

    def step_with(self, force_of_state, dt):
        """Advance dt [s] by RK4 with the force ``force_of_state(position, velocity)`` (2,) [N] at each stage."""
        h = dt
        x, v = self.position, self.velocity
        k1x, k1v = self._rate(x, v, force_of_state)
        k2x, k2v = self._rate(tuple(x[j] + 0.5 * h * k1x[j] for j in range(2)),
                              tuple(v[j] + 0.5 * h * k1v[j] for j in range(2)), force_of_state)
        k3x, k3v = self._rate(tuple(x[j] + 0.5 * h * k2x[j] for j in range(2)),
                              tuple(v[j] + 0.5 * h * k2v[j] for j in range(2)), force_of_state)
        k4x, k4v = self._rate(tuple(x[j] + h * k3x[j] for j in range(2)),
                              tuple(v[j] + h * k3v[j] for j in range(2)), force_of_state)
        self.position = tuple(x[j] + h * (k1x[j] + 2.0 * k2x[j] + 2.0 * k3x[j] + k4x[j]) / 6.0 for j in range(2))
        self.velocity = tuple(v[j] + h * (k1v[j] + 2.0 * k2v[j] + 2.0 * k3v[j] + k4v[j]) / 6.0 for j in range(2))
        self.acceleration = self._rate(self.position, self.velocity, force_of_state)[1]
        return self.position, self.velocity, self.acceleration


MasterCommand = namedtuple("MasterCommand", "torque error sliding estimate")
MasterCommand.__doc__ = """One step of the master's law: ``torque`` u_m (2,) [N m], ``error`` e_m = x_m - x_mdt (2,)
[m], ``sliding`` s_m (2,) [m/s], ``estimate`` theta_m_hat after the step's adaptation (4,)."""


class MasterController(object):
    """The master's adaptive robust law (paper 2 eqs. 38-42, the corrected sign; module docstring).

    ``MasterController(params_estimate, lower, upper, gamma, k_m1, K_p, sigma, initial=None, printed_sign=False)``:

    - ``params_estimate``: a :class:`mmlab.params.MasterArmParams` the controller believes: its lengths L1, L2 and
      g are used as known kinematics, and theta_m_hat(0) = ``true_parameters(params_estimate)`` unless
      ``initial`` (4,) gives theta_m_hat(0) directly;
    - ``lower``, ``upper`` (4,): theta_m's box (the projection keeps theta_m_hat in it);
    - ``gamma`` (4,): Gamma_m's diagonal (paper: 2, 2, 4, 4); ``k_m1`` (2,) [1/s] (paper: 150, 150); ``K_p`` (2,)
      [N s/m] (paper: 75, 37.5); ``sigma`` [N m/s] > 0 the robust term's bound (paper: not stated);
    - ``printed_sign``: True adapts with paper 2's printed ``+phi_m s_m`` (for the comparison only).

    ``command(q, qd, x_target, v_target, a_target, human_force, dt)`` -> :class:`MasterCommand`
    (torque u_m, e_m, s_m, theta_m_hat after the step), advancing theta_m_hat by ``dt`` [s]; ``q``, ``qd`` the
    arm's measured joints [rad, rad/s], (x, x', x'')_target the target model's [m, m/s, m/s^2], ``human_force``
    F_h [N] as measured.  After a command, ``robust_gain`` holds h^2 / (4 sigma) [N s/m].  ValueError at a
    singular arm (q2 = 0 or pi).
    """

    def __init__(self, params_estimate, lower, upper, gamma, k_m1, K_p, sigma, initial=None, printed_sign=False):
        self.params = params_estimate
        estimate = arm.true_parameters(params_estimate) if initial is None else initial
        self.lower = [float(v) for v in lower]
        self.upper = [float(v) for v in upper]
        self.estimate = [float(v) for v in estimate]
        if not (len(self.lower) == len(self.upper) == len(self.estimate) == 4):
            raise ValueError("master_control.adaptation: theta_m has 4 parameters [a1, a2, a3, a4]; got initial, "
                             "min, max of lengths {}, {}, {}".format(len(self.estimate), len(self.lower),
                                                                     len(self.upper)))
        adaptation.check_box(self.estimate, self.lower, self.upper, "master_control.adaptation")
        self.gamma = [float(v) for v in gamma]
        if len(self.gamma) != 4 or not all(math.isfinite(v) and v >= 0.0 for v in self.gamma):
            raise ValueError("master_control.gamma: 4 finite numbers >= 0 (Gamma_m's diagonal), got {!r}".format(gamma))
        self.k_m1 = _pair(k_m1, "master_control.k_m1", positive=True, allow_zero=False)
        self.K_p = _pair(K_p, "master_control.K_p", positive=True)
        if not (math.isfinite(float(sigma)) and float(sigma) > 0.0):
            raise ValueError("master_control.sigma: must be a finite number > 0 N m/s, got {!r}".format(sigma))
        self.sigma = float(sigma)
        self.sign = 1.0 if printed_sign else -1.0
        self.robust_gain = 0.0

    def command(self, q, qd, x_target, v_target, a_target, human_force, dt):
        p = self.params
        x = arm.forward_kinematics(q, p)
        jac = arm.jacobian(q, p)
        v = (jac[0][0] * qd[0] + jac[0][1] * qd[1], jac[1][0] * qd[0] + jac[1][1] * qd[1])
        k1 = self.k_m1
        error = (x[0] - x_target[0], x[1] - x_target[1])
        error_rate = (v[0] - v_target[0], v[1] - v_target[1])
        sliding = (error_rate[0] + k1[0] * error[0], error_rate[1] + k1[1] * error[1])
        xr_d = (v_target[0] - k1[0] * error[0], v_target[1] - k1[1] * error[1])
        xr_dd = (a_target[0] - k1[0] * error_rate[0], a_target[1] - k1[1] * error_rate[1])
        phi = arm.cartesian_regressor(q, qd, xr_d, xr_dd, p)
        norm = math.sqrt(sum(row[0] * row[0] + row[1] * row[1] for row in phi))
        gain = adaptation.robust_gain(self.lower, self.upper, norm, self.sigma)
        theta = self.estimate
        u_mc = [sum(phi[i][j] * theta[i] for i in range(4)) - human_force[j] - (gain + self.K_p[j]) * sliding[j]
                for j in range(2)]
        torque = (jac[0][0] * u_mc[0] + jac[1][0] * u_mc[1], jac[0][1] * u_mc[0] + jac[1][1] * u_mc[1])
        push = [self.sign * (phi[i][0] * sliding[0] + phi[i][1] * sliding[1]) for i in range(4)]
        self.estimate = adaptation.adapt(theta, self.gamma, push, self.lower, self.upper, dt)
        self.robust_gain = gain
        return MasterCommand(torque, error, sliding, tuple(self.estimate))
