"""The leader's and the follower's laws of thesis chapter 6 (sections 6.2-6.3, Fig. 6.3), and the velocity
servo that drives both robots' actuators (lab issue 12).  No engine, no scenario file: plain laws.

The robots are :mod:`mmlab.model.planar_manipulator`'s (the thesis's tracked base carrying its arm
re-posed in the plane: assumed, the thesis's arm pitches its links 2 and 3, here they yaw).  One robot's
coordinates ``q = [x, y, theta, q1, q2]``, its reduced velocities ``nu = [v, omega, dq1, dq2]``, its
end-effector pose ``p_e = [x_e, y_e, phi_e]`` and its task Jacobian ``J = J_e S`` (3 x 4, rows x, y, phi_e;
:func:`mmlab.model.planar_manipulator.task_jacobian`).

**The velocity servo** (both robots, one sample and one command per engine step dt)::

    f = D (nu_ref - nu),   D = diag(D_v [N s/m], D_omega [N m s/rad], D_q, D_q [N m s/rad])
    tau = Ebar^-1 f        (F = (tau_R + tau_L)/r, T = W (tau_R - tau_L)/(2 r); the joints' torques as they are)

each torque then clipped to its limit (:func:`servo_torques`).  A pure damper: no integral, no
model (the thesis's own low-level loop, chapter 7's sliding mode with the CMAC, is the single robot's; the
lab does not couple it to the closed chain).

**The leader** (:class:`Leader`, thesis 6.2-6.3): a reference base pose moving along a straight line at
speed V (and, for the turning variant, after ``turn_start`` turning at a constant rate: an arc), tracked
by Kanayama's law (:mod:`mmlab.control.backstepping`, thesis eq. 7.7) giving (v_ref, omega_ref); its
end-effector reference ``p_d(t)`` is the start grasp point carried with the reference pose plus
``A sin(2 pi f t)`` along the reference's lateral axis (across the path), and the arm's rates are resolved
rate on the position only::

    dq_ref = J_arm^+ (p_d_dot + K_p (p_d - p_e) - J_base [v_ref, omega_ref])

with ``J_arm`` = J's position rows, arm columns (2 x 2), ``J_base`` its base columns, ``J^+`` the damped
inverse ``J^T (J J^T + mu_d^2 I)^-1``.  The end effector's angle is not commanded: the grasp sets it.

**The follower** (:class:`Follower`, thesis Fig. 6.3, no communication): ``F0`` is its wrist reading at its
first control step (in the plane the beam has no weight on the wrist, so F0 is 0 at rest); ``dF = F - F0``
(wrist frame) turned to world axes; the desired end-effector twist is the admittance

    twist_d = [K_F dF_x, K_F dF_y, K_M dM_z]      (K_F [m/(N s)], K_M [rad/(N m s)])

shared between arm and base by ``redundancy``:

* ``"split"`` (the thesis): mu = min(w / w_max, 1) with the planar arm's w = l_a l_b |sin q2|, w_max = l_a l_b;
  :func:`mmlab.control.resolved_rate.split_rates` moves the arm base (the look-ahead point, d ahead of the
  axle) at (1 - mu) of the twist's velocity and gives the arm the rest by the damped pseudo-inverse.  With
  the planar task Jacobian (rows x, y, phi_e) it is exactly chapter 7's split, the third row being the end
  effector's angle instead of the height z: the arm takes the twist's angular rate with what the base's
  turning leaves of it.
* ``"arm_only"``: the base held (v_ref = omega_ref = 0), the arm does what it can of the twist by damped
  least squares.
* ``"base_only"``: the arm held (dq_ref = 0); the base moves the end effector's point by (v, omega), the
  end effector as look-ahead point; its angle then follows the heading and is not controlled.

**Posture term** (a departure from the thesis): pure admittance has no memory
of the arm's posture, so under a steady pull the arm's share stretches it until mu -> 0 and the base is
left alone.  With ``posture_gain`` k_p [1/s] > 0 the split's base share gets ``k_p (p_e - p_e,home)`` on top,
p_e,home the end effector's start position fixed in the base's frame, and the arm takes the opposite, so
that the end effector's twist is unchanged: the base drifts to bring the arm back to its start posture.
k_p = 0 is the thesis's law.

Floats and small NumPy arrays: these run once per control step.  Each law has a float twin for the
simulation's inner loop (:meth:`Leader.command_floats`, :meth:`Follower.command_floats`,
:func:`servo_torques_floats`: the same arithmetic on plain floats, tuples in and out; NumPy's per-call cost
dominates arrays this small, most of all in the browser's runtime); tests/core/test_pair_transport.py holds
each twin equal to its NumPy form and a whole run of both paths equal to 1e-9.
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from ..model import planar_manipulator as planar
from ..model.planar_dynamics import reduced_input_matrix
from .backstepping import kanayama_command_unchecked, tracking_error_unchecked
from .resolved_rate import dls_rates, split_rates

REDUNDANCY = ("split", "arm_only", "base_only")

ServoGains = namedtuple("ServoGains", "D_v D_omega D_q")
ServoGains.__doc__ = """The velocity servo's damping: D_v [N s/m] on v, D_omega [N m s/rad] on omega, D_q
[N m s/rad] on each arm joint."""
TorqueLimits = namedtuple("TorqueLimits", "tracks joints")
TorqueLimits.__doc__ = """Each sprocket's torque is clipped to +-tracks [N m], each joint's to +-joints [N m]."""
LeaderSpec = namedtuple("LeaderSpec", "speed amplitude frequency turn_rate turn_start gains ee_gain damping")
LeaderSpec.__doc__ = """The leader: speed V [m/s] of its reference; the sinusoid's amplitude A [m] and
frequency f [Hz]; turn_rate [rad/s] after turn_start [s] (0: straight); Kanayama's (K1, K2, K3); the arm's
position gain K_p [1/s] and damping mu_d [m] of its damped inverse."""
FollowerSpec = namedtuple("FollowerSpec", "force_gain moment_gain redundancy damping posture_gain")
FollowerSpec.__doc__ = """The follower: K_F [m/(N s)], K_M [rad/(N m s)], redundancy ("split", "arm_only",
"base_only"), damping mu_d of the damped inverses [m], posture_gain k_p [1/s] (0: the thesis's law)."""


def _rot(theta, x, y):
    c, s = math.cos(theta), math.sin(theta)
    return c * x - s * y, s * x + c * y


def task_kinematics(q, params):
    """The end-effector pose and the task Jacobian of one robot in floats: (p_e (3-tuple), J (3 rows of 4)).

    The float twin of :func:`mmlab.model.planar_manipulator.ee_pose` and
    :func:`~mmlab.model.planar_manipulator.task_jacobian` (tests/core/test_pair_transport.py holds them equal),
    for the control loop: J's columns are v: [cos theta, sin theta, 0]; omega: the end effector's offset from
    the axle turned a quarter left, and 1; dq1: its offset from the arm base turned left, 1; dq2: link b
    turned left, 1.
    """
    x, y, theta, q1, q2 = (float(v) for v in q)
    c0, s0 = math.cos(theta), math.sin(theta)
    a1, a2 = theta + q1, theta + q1 + q2
    bx, by = x + params.arm_offset * c0, y + params.arm_offset * s0
    ex, ey = bx + params.l_a * math.cos(a1), by + params.l_a * math.sin(a1)
    px, py = ex + params.l_b * math.cos(a2), ey + params.l_b * math.sin(a2)
    jac = ((c0, -(py - y), -(py - by), -(py - ey)),
           (s0, px - x, px - bx, px - ex),
           (0.0, 1.0, 1.0, 1.0))
    return (px, py, a2), jac


# --- the servo ----------------------------------------------------------------------------------------------------

def servo_matrix(params):
    """Ebar^-1 (4 x 4): generalized forces [F, T, f_1, f_2] to torques [tau_R, tau_L, tau_1, tau_2].

    ``tau_R = r/2 (F + 2 T / W)``, ``tau_L = r/2 (F - 2 T / W)``: the inverse of
    :func:`mmlab.model.planar_dynamics.reduced_input_matrix`.

        >>> from mmlab.params import planar_preset
        >>> np.round(servo_matrix(planar_preset()) @ [10.0, 1.0, 0.5, -0.5], 12)   # r = 0.06, W = 0.3
        array([ 0.5,  0.1,  0.5, -0.5])
    """
    return np.linalg.inv(reduced_input_matrix(params))


def servo_torques(nu_ref, nu, gains, limits, inverse_input):
    """The velocity servo of one robot: ``tau = clip(Ebar^-1 D (nu_ref - nu))``.

    ``gains`` a :class:`ServoGains`, ``limits`` a :class:`TorqueLimits`, ``inverse_input`` :func:`servo_matrix`.
    Returns (tau (4,) [N m], saturated: whether any torque was clipped).
    """
    d = (gains.D_v, gains.D_omega, gains.D_q, gains.D_q)
    force = [d[i] * (float(nu_ref[i]) - float(nu[i])) for i in range(4)]
    raw = inverse_input @ np.array(force)
    bound = np.array([limits.tracks, limits.tracks, limits.joints, limits.joints])
    tau = np.clip(raw, -bound, bound)
    return tau, bool(np.any(tau != raw))


def servo_rows(params):
    """:func:`servo_matrix` as a tuple of 4 rows of floats, for :func:`servo_torques_floats`."""
    return tuple(tuple(float(v) for v in row) for row in servo_matrix(params))


def servo_torques_floats(nu_ref, nu, gains, limits, rows):
    """The float twin of :func:`servo_torques`: ``rows`` :func:`servo_rows`; returns (tau (4-tuple), saturated)."""
    f0 = gains.D_v * (nu_ref[0] - nu[0])
    f1 = gains.D_omega * (nu_ref[1] - nu[1])
    f2 = gains.D_q * (nu_ref[2] - nu[2])
    f3 = gains.D_q * (nu_ref[3] - nu[3])
    tau, saturated = [], False
    for row, bound in zip(rows, (limits.tracks, limits.tracks, limits.joints, limits.joints)):
        raw = row[0] * f0 + row[1] * f1 + row[2] * f2 + row[3] * f3
        if raw > bound:
            raw, saturated = float(bound), True
        elif raw < -bound:
            raw, saturated = -float(bound), True
        tau.append(raw)
    return tuple(tau), saturated


def _kanayama_floats(pose, reference_pose, reference_velocity, gains):
    """Kanayama's command (thesis eqs. 7.6-7.7) in floats: (v_c, omega_c); the twin of
    :func:`mmlab.control.backstepping.tracking_error_unchecked` and ``kanayama_command_unchecked``."""
    x, y, theta = pose
    k1, k2, k3 = gains
    v_r, omega_r = reference_velocity
    dx, dy = reference_pose[0] - x, reference_pose[1] - y
    c, s = math.cos(theta), math.sin(theta)
    e1, e2 = c * dx + s * dy, -s * dx + c * dy
    gap = reference_pose[2] - theta
    e3 = math.atan2(math.sin(gap), math.cos(gap))
    return v_r * math.cos(e3) + k1 * e1, omega_r + k2 * v_r * e2 + k3 * v_r * math.sin(e3)


def servo_wrench_damping(q, gains, params):
    """The servo's damping seen at the end effector ``D_ee = (J D^-1 J^T)^-1`` (3 x 3) [N s/m, ..., N m s/rad]:
    the wrench the robot's servo pushes back with against an end-effector velocity its reference does not ask
    for, with the whole robot (base and arm) yielding; J the task Jacobian at q.

    The follower's sampled loop ``force -> twist command -> servo force`` is, quasi-statically (inertia left
    out), ``F_k = -D_ee (K F_(k-1) - v)`` with K = diag(K_F, K_F, K_M): its pole is the spectral radius of
    K D_ee, and the loop flips sign at every step once it exceeds 1 (:func:`admittance_loop_radius`).
    """
    jac = planar.task_jacobian(q, params)
    dinv = np.diag([1.0 / gains.D_v, 1.0 / gains.D_omega, 1.0 / gains.D_q, 1.0 / gains.D_q])
    return np.linalg.inv(jac @ dinv @ jac.T)


def admittance_loop_radius(q, gains, params, force_gain, moment_gain):
    """The spectral radius of ``K D_ee`` (:func:`servo_wrench_damping`), K = diag(K_F, K_F, K_M): the pole of the
    quasi-static sampled admittance loop, which is unstable beyond 1."""
    k = np.diag([force_gain, force_gain, moment_gain])
    return float(np.max(np.abs(np.linalg.eigvals(k @ servo_wrench_damping(q, gains, params)))))


# --- the leader ---------------------------------------------------------------------------------------------------

def _damped_inverse_2x2(jac, velocity, damping):
    """``J^T (J J^T + damping^2 I)^-1 velocity`` for a 2 x 2 J (nested sequences)."""
    (a, b), (c, d) = jac
    d2 = damping * damping
    g00, g01, g11 = a * a + b * b + d2, a * c + b * d, c * c + d * d + d2
    det = g00 * g11 - g01 * g01
    y0 = (g11 * velocity[0] - g01 * velocity[1]) / det
    y1 = (-g01 * velocity[0] + g00 * velocity[1]) / det
    return (a * y0 + c * y1, b * y0 + d * y1)


def _dls_3x2(rows, velocity, damping):
    """:func:`mmlab.control.resolved_rate.dls_rates` for a J of 3 rows of 2 (the arm's columns), the same arithmetic
    in the same order written out (``J^T (J J^T + damping^2 I)^-1 velocity``): a 2-tuple."""
    (a0, b0), (a1, b1), (a2, b2) = rows
    d2 = damping * damping
    g00, g11, g22 = a0 * a0 + b0 * b0 + d2, a1 * a1 + b1 * b1 + d2, a2 * a2 + b2 * b2 + d2
    g01, g02, g12 = a0 * a1 + b0 * b1, a0 * a2 + b0 * b2, a1 * a2 + b1 * b2
    # resolved_rate._solve3 on ((g00, g01, g02), (g01, g11, g12), (g02, g12, g22))
    c00 = g11 * g22 - g12 * g12
    c01 = g12 * g02 - g01 * g22
    c02 = g01 * g12 - g11 * g02
    det = g00 * c00 + g01 * c01 + g02 * c02
    v0, v1, v2 = velocity
    y0 = (c00 * v0 + (g02 * g12 - g01 * g22) * v1 + (g01 * g12 - g02 * g11) * v2) / det
    y1 = (c01 * v0 + (g00 * g22 - g02 * g02) * v1 + (g02 * g01 - g00 * g12) * v2) / det
    y2 = (c02 * v0 + (g01 * g02 - g00 * g12) * v1 + (g00 * g11 - g01 * g01) * v2) / det
    return (a0 * y0 + a1 * y1 + a2 * y2, b0 * y0 + b1 * y1 + b2 * y2)


def _split_floats(theta, rows, velocity, share, damping, arm_offset):
    """:func:`mmlab.control.resolved_rate.split_rates` for the planar task Jacobian ``rows`` (3 of 4), written out
    with :func:`_dls_3x2` (the same arithmetic): (v, omega, dq1, dq2)."""
    c, s = math.cos(theta), math.sin(theta)
    ux, uy = (1.0 - share) * velocity[0], (1.0 - share) * velocity[1]
    v = c * ux + s * uy
    omega = (-s * ux + c * uy) / arm_offset
    r0, r1, r2 = rows
    rest = (velocity[0] - r0[0] * v - r0[1] * omega, velocity[1] - r1[0] * v - r1[1] * omega,
            velocity[2] - r2[0] * v - r2[1] * omega)
    arm = _dls_3x2(((r0[2], r0[3]), (r1[2], r1[3]), (r2[2], r2[3])), rest, damping)
    return v, omega, arm[0], arm[1]


class Leader(object):
    """The leader's law (see the module's docstring): ``command(t, q, nu) -> (nu_ref (4,), p_d (2,))``.

    ``q0`` its start (the reference pose starts at its base pose; p_d starts at its end effector), ``params``
    the robot (arm_offset, l_a, l_b), ``spec`` a :class:`LeaderSpec`.
    """

    def __init__(self, q0, params, spec):
        self.params, self.spec = params, spec
        q0 = np.asarray(q0, dtype=float)
        self.start = tuple(float(v) for v in q0[:3])  # Python floats: NumPy scalars would slow the float twins
        ee = planar.ee_pose(q0, params)
        dx, dy = float(ee[0] - q0[0]), float(ee[1] - q0[1])
        self.offset = _rot(-float(q0[2]), dx, dy)  # the grasp point in the reference's frame [m]

    def reference_pose(self, t):
        """The reference base pose [x_r, y_r, theta_r] and its rates (v_r, omega_r) at t [s]."""
        x0, y0, theta0 = self.start
        speed, rate, start = self.spec.speed, self.spec.turn_rate, self.spec.turn_start
        if rate == 0.0 or t <= start:
            return (x0 + speed * t * math.cos(theta0), y0 + speed * t * math.sin(theta0), theta0), (speed, 0.0)
        xs, ys = x0 + speed * start * math.cos(theta0), y0 + speed * start * math.sin(theta0)
        theta = theta0 + rate * (t - start)
        radius = speed / rate
        return ((xs + radius * (math.sin(theta) - math.sin(theta0)), ys - radius * (math.cos(theta) - math.cos(theta0)),
                 theta), (speed, rate))

    def ee_reference(self, t):
        """p_d(t) and its rate (2,), (2,) [m, m/s]: the start grasp point carried with the reference pose, plus
        A sin(2 pi f t) along the reference's left normal."""
        return self._ee_reference_at(t, *self.reference_pose(t))

    def _ee_reference_at(self, t, pose, rates):
        (xr, yr, theta), (speed, rate) = pose, rates
        ox, oy = _rot(theta, self.offset[0], self.offset[1])
        c, s = math.cos(theta), math.sin(theta)
        phase = 2.0 * math.pi * self.spec.frequency * t
        a = self.spec.amplitude * math.sin(phase)
        a_rate = self.spec.amplitude * 2.0 * math.pi * self.spec.frequency * math.cos(phase)
        p = (xr + ox - a * s, yr + oy + a * c)
        # d/dt: the reference's velocity, the carried offset turning, the sinusoid's rate and its normal turning
        p_rate = (speed * c - rate * oy - a_rate * s - a * rate * c,
                  speed * s + rate * ox + a_rate * c - a * rate * s)
        return p, p_rate

    def command(self, t, q, nu=None):
        """nu_ref = [v_ref, omega_ref, dq1_ref, dq2_ref] and the end-effector reference p_d at t."""
        spec = self.spec
        pose_r, rates_r = self.reference_pose(t)
        error = tracking_error_unchecked(np.asarray(q[:3], dtype=float), np.asarray(pose_r))
        v_ref, omega_ref = (float(x) for x in kanayama_command_unchecked(error, np.asarray(rates_r), spec.gains))
        p_d, p_d_rate = self.ee_reference(t)
        ee, jac = task_kinematics(q, self.params)
        wanted = [p_d_rate[i] + spec.ee_gain * (p_d[i] - ee[i]) - jac[i][0] * v_ref - jac[i][1] * omega_ref
                  for i in range(2)]
        dq = _damped_inverse_2x2((jac[0][2:], jac[1][2:]), wanted, spec.damping)
        return np.array([v_ref, omega_ref, dq[0], dq[1]]), np.array(p_d)

    def command_floats(self, t, q):
        """The float twin of :meth:`command`: q a sequence of 5 floats; returns (nu_ref (4-tuple), p_d (2-tuple))."""
        spec = self.spec
        pose_r, rates_r = self.reference_pose(t)
        v_ref, omega_ref = _kanayama_floats(q[:3], pose_r, rates_r, spec.gains)
        p_d, p_d_rate = self._ee_reference_at(t, pose_r, rates_r)
        ee, jac = task_kinematics(q, self.params)
        wanted = [p_d_rate[i] + spec.ee_gain * (p_d[i] - ee[i]) - jac[i][0] * v_ref - jac[i][1] * omega_ref
                  for i in range(2)]
        dq = _damped_inverse_2x2((jac[0][2:], jac[1][2:]), wanted, spec.damping)
        return (v_ref, omega_ref, dq[0], dq[1]), p_d


# --- the follower -------------------------------------------------------------------------------------------------

FollowerStep = namedtuple("FollowerStep", "nu_ref dF twist mu w")
FollowerStep.__doc__ = """One step of the follower: ``nu_ref`` (4,), ``dF`` (3,) F - F0 in the wrist frame
[N, N, N m], ``twist`` (3,) the admittance's twist in world axes [m/s, m/s, rad/s], ``mu`` and ``w`` [m^2]."""


class Follower(object):
    """The follower's law (see the module's docstring): ``command(q, wrench_wrist) -> FollowerStep``.

    ``q0`` its start (the posture term's home), ``params`` the robot, ``spec`` a :class:`FollowerSpec`.
    The first call records F0.
    """

    def __init__(self, q0, params, spec):
        if spec.redundancy not in REDUNDANCY:
            raise ValueError("redundancy: must be one of {}, got {!r}".format(", ".join(REDUNDANCY), spec.redundancy))
        self.params, self.spec = params, spec
        q0 = np.asarray(q0, dtype=float)
        ee = planar.ee_pose(q0, params)
        # p_e,home in the base's frame, from the axle [m]; Python floats (NumPy scalars would slow the float twins)
        self.home = _rot(-float(q0[2]), float(ee[0] - q0[0]), float(ee[1] - q0[1]))
        self.w_max = float(planar.planar_manipulability_max(params.l_a, params.l_b).w)
        self.f0 = None

    def command(self, q, wrench_wrist):
        reading = np.asarray(wrench_wrist, dtype=float)
        if self.f0 is None:
            self.f0 = reading.copy()
        df = reading - self.f0
        nu, twist, mu, w = self._rates(q, df)
        return FollowerStep(np.array(nu), df, np.array(twist), mu, w)

    def command_floats(self, q, wrench_wrist):
        """The float twin of :meth:`command`: q 5 floats, the reading 3; returns (nu_ref (4), dF (3), twist (3),
        mu, w) as tuples and floats."""
        if self.f0 is None:
            self.f0 = tuple(float(v) for v in wrench_wrist)
        f0 = self.f0
        df = (wrench_wrist[0] - f0[0], wrench_wrist[1] - f0[1], wrench_wrist[2] - f0[2])
        nu, twist, mu, w = self._rates(q, df, True)
        return tuple(nu), df, twist, mu, w

    def _rates(self, q, df, floats=False):
        """nu_ref (list of 4), the twist (3-tuple), mu and w for the sensed dF (3, wrist frame)."""
        spec, params = self.spec, self.params
        phi = float(q[2] + q[3] + q[4])
        fx, fy = _rot(phi, df[0], df[1])
        twist = (spec.force_gain * fx, spec.force_gain * fy, spec.moment_gain * df[2])
        w = params.l_a * params.l_b * abs(math.sin(float(q[4])))  # planar_manipulator.planar_manipulability
        mu = min(w / self.w_max, 1.0)
        ee, rows = task_kinematics(q, params)
        arm_rows = tuple(row[2:] for row in rows)
        dls = _dls_3x2 if floats else dls_rates
        if spec.redundancy == "split":
            if floats:
                if not params.arm_offset > 0.0:  # split_rates' refusal
                    split_rates(q, rows, twist, mu, spec.damping, params.arm_offset)
                nu = list(_split_floats(float(q[2]), rows, twist, mu, spec.damping, params.arm_offset))
            else:
                nu = list(split_rates(q, rows, twist, mu, spec.damping, params.arm_offset))
            if spec.posture_gain:
                theta = float(q[2])
                hx, hy = _rot(theta, self.home[0], self.home[1])
                ux, uy = spec.posture_gain * (ee[0] - q[0] - hx), spec.posture_gain * (ee[1] - q[1] - hy)
                # the arm base moved at (ux, uy): planar_manipulator.base_velocity_for_arm_base, in floats
                c, sn = math.cos(theta), math.sin(theta)
                vp, wp = c * ux + sn * uy, (-sn * ux + c * uy) / params.arm_offset
                back = dls(arm_rows, tuple(-(row[0] * vp + row[1] * wp) for row in rows), spec.damping)
                nu = [nu[0] + vp, nu[1] + wp, nu[2] + back[0], nu[3] + back[1]]
        elif spec.redundancy == "arm_only":
            nu = [0.0, 0.0] + list(dls(arm_rows, twist, spec.damping))
        else:  # base_only: the end effector as the look-ahead point
            base = _damped_inverse_2x2((rows[0][:2], rows[1][:2]), twist[:2], spec.damping)
            nu = [base[0], base[1], 0.0, 0.0]
        return nu, twist, mu, w
