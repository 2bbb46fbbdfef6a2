"""The fast twins: the model's formulas again, in plain floats, for the closed-loop inner loops.

One small state per step is where NumPy's per-call cost dominates (the reduced model is 25x
faster per state here, more in Pyodide), so the closed-loop runs call these instead.  Each is a
twin of a formula whose home is elsewhere (named in its section), and ``tests/core/test_kernel.py``
holds every pair equal to 1e-12 over random states for every preset (the closed chain's twin to
1e-10: it reorders the KKT solve; the team wing's laws: ``tests/core/test_team_kernel.py``), so this fast path
can never drift from the model that the MuJoCo tests check.  Only :mod:`mmlab.sim` imports this module (an
import-linter contract in CI).

The reduced model is written in the base's own frame, where it is shortest.  There each point
mass k sits at ``r_k = (d + rho c1, rho s1, z)`` and moves with ``B_k nu``, the columns of B_k being

    v: (1, 0, 0)      omega: (-r_y, r_x, 0)      q1: (-rho s1, rho c1, 0)
    q2: (rho_2 c1, rho_2 s1, z_2)                 q3: (rho_3 c1, rho_3 s1, z_3)

(rho_j, z_j the partial derivatives of the reach rho and height z by q_j).  Its acceleration at
nu_dot = 0 is

    a_k = v omega e_y - omega^2 (r_x, r_y, 0) + 2 omega e_z x r_dot + r_ddot,

so ``Mbar = sum_k m_k B_k^T B_k + Mrot`` and ``hbar = sum_k m_k B_k^T (a_k + g e_z)`` (Kane's form
of eqs. 5.13-5.15).  Neither depends on x, y or theta: the reduced dynamics look the same wherever
the base stands.

With the arm joints held (dq1 = dq2 = dq3 = 0) the first two rows govern nu = [v, omega]:
``Mbar nu_dot + hbar(nu) + Fbar(nu) = Ebar (tau + tau_d)``, tau = [tau_R, tau_L], where Mbar
(2x2) is constant and hbar a quadratic form in (v, omega).  For the bare base with its mass m a
distance d ahead of the axle, ``Mbar = [[m, 0], [0, I + m d^2]]``, ``hbar = [-m d omega^2,
m d v omega]``.  :func:`locked_base` takes Mbar and the quadratic form's coefficients from
:func:`reduced_floats` at four velocities (polarisation), so it is exact for any preset and arm
pose.  ``Ebar = (1/r) [[1, 1], [W/2, -W/2]]``.
"""
from __future__ import annotations

import math
from collections import namedtuple

from ..model.planar_dynamics import Environment
from ..model.planar_manipulator import PinGrasp

# --- the reduced model (eq. 5.53) at one state: twin of mmlab.model.dynamics.reduced / forward

def reduced_floats(q, nu, params):
    """(Mbar 5x5 as nested lists, hbar as a list) at one state; see the module docstring.

    The sums over the point masses are accumulated in local floats (mIJ the upper triangle of
    Mbar, hI of hbar) and the lists built once: in the bundled Pyodide list item updates cost
    more than the arithmetic.
    """
    p = params
    q1, q2, q3 = float(q[3]), float(q[4]), float(q[5])
    v, omega, dq1, dq2, dq3 = float(nu[0]), float(nu[1]), float(nu[2]), float(nu[3]), float(nu[4])
    c1, s1 = math.cos(q1), math.sin(q1)
    c2, s2 = math.cos(q2), math.sin(q2)
    c23, s23 = math.cos(q2 + q3), math.sin(q2 + q3)
    d, g = p.arm_offset, p.g
    rho2, zeta2 = p.l2 * c2, p.l2 * s2
    sigma, kappa = p.l3 * s23, p.l3 * c23
    dq23 = dq2 + dq3
    omega2 = omega * omega

    # the base and link 1: at the arm base, r = (d, 0, const)
    # (its columns: v -> (1, 0, 0), omega -> (0, d, 0); it does not move with the joints)
    m_mount = p.m_base + p.m1
    m00 = m_mount
    m11 = m_mount * d * d
    m01 = m02 = m03 = m04 = m12 = m13 = m14 = m22 = m23 = m24 = m33 = m34 = m44 = 0.0
    h0 = m_mount * (-omega2 * d)
    h1 = m_mount * d * (v * omega)
    h2 = h3 = h4 = 0.0

    # link 2 at the elbow and link 3 at the end effector:
    # (mass, rho, z_2 (= dz/dq2), rho_2, rho_3, z_3, rho_dot, z_dot, rho_ddot, z_ddot)
    arms = (
        (p.m2, rho2, rho2, -zeta2, 0.0, 0.0, -zeta2 * dq2, rho2 * dq2, -rho2 * dq2 * dq2, -zeta2 * dq2 * dq2),
        (p.m3, rho2 + kappa, rho2 + kappa, -(zeta2 + sigma), -sigma, kappa,
         -zeta2 * dq2 - sigma * dq23, rho2 * dq2 + kappa * dq23,
         -rho2 * dq2 * dq2 - kappa * dq23 * dq23, -zeta2 * dq2 * dq2 - sigma * dq23 * dq23),
    )
    for mass, rho, z_2, rho_2, rho_3, z_3, rho_dot, z_dot, rho_ddot, z_ddot in arms:
        if mass == 0.0:
            continue
        rx, ry = d + rho * c1, rho * s1
        rdot_x = rho_dot * c1 - rho * s1 * dq1
        rdot_y = rho_dot * s1 + rho * c1 * dq1
        rddot_x = rho_ddot * c1 - 2.0 * rho_dot * s1 * dq1 - rho * c1 * dq1 * dq1
        rddot_y = rho_ddot * s1 + 2.0 * rho_dot * c1 * dq1 - rho * s1 * dq1 * dq1
        ax = -omega2 * rx - 2.0 * omega * rdot_y + rddot_x
        ay = v * omega - omega2 * ry + 2.0 * omega * rdot_x + rddot_y
        az = z_ddot + g
        # B's columns: v -> (1, 0, 0); omega -> (wx, wy, 0); q1 -> (ux, uy, 0); q2 -> (x3, y3, z3);
        # q3 -> (x4, y4, z4); mbar += mass B^T B, hbar += mass B^T a
        wx, wy = -ry, rx
        ux, uy = -ry, rho * c1
        x3, y3, z3 = rho_2 * c1, rho_2 * s1, z_2
        x4, y4, z4 = rho_3 * c1, rho_3 * s1, z_3
        m00 += mass
        m01 += mass * wx
        m02 += mass * ux
        m03 += mass * x3
        m04 += mass * x4
        m11 += mass * (wx * wx + wy * wy)
        m12 += mass * (wx * ux + wy * uy)
        m13 += mass * (wx * x3 + wy * y3)
        m14 += mass * (wx * x4 + wy * y4)
        m22 += mass * (ux * ux + uy * uy)
        m23 += mass * (ux * x3 + uy * y3)
        m24 += mass * (ux * x4 + uy * y4)
        m33 += mass * (x3 * x3 + y3 * y3 + z3 * z3)
        m34 += mass * (x3 * x4 + y3 * y4 + z3 * z4)
        m44 += mass * (x4 * x4 + y4 * y4 + z4 * z4)
        h0 += mass * ax
        h1 += mass * (wx * ax + wy * ay)
        h2 += mass * (ux * ax + uy * ay)
        h3 += mass * (x3 * ax + y3 * ay + z3 * az)
        h4 += mass * (x4 * ax + y4 * ay + z4 * az)

    i_arm = p.I1 + p.I2 + p.I3
    m11 += p.I_base + i_arm
    m12 += i_arm
    m22 += i_arm
    m33 += p.I2 + p.I3
    m34 += p.I3
    m44 += p.I3
    mbar = [[m00, m01, m02, m03, m04],
            [m01, m11, m12, m13, m14],
            [m02, m12, m22, m23, m24],
            [m03, m13, m23, m33, m34],
            [m04, m14, m24, m34, m44]]
    return mbar, [h0, h1, h2, h3, h4]


def _solve(matrix, rhs, n):
    """Solve the symmetric positive definite system (leading n x n block) by Cholesky, in floats."""
    chol = [row[:n] for row in matrix[:n]]
    for j in range(n):
        row_j = chol[j]
        total = row_j[j]
        for k in range(j):
            total -= row_j[k] * row_j[k]
        pivot = math.sqrt(total)
        row_j[j] = pivot
        for i in range(j + 1, n):
            row_i = chol[i]
            total = row_i[j]
            for k in range(j):
                total -= row_i[k] * row_j[k]
            row_i[j] = total / pivot
    y = list(rhs[:n])
    for i in range(n):
        row_i = chol[i]
        total = y[i]
        for k in range(i):
            total -= row_i[k] * y[k]
        y[i] = total / row_i[i]
    for i in reversed(range(n)):
        total = y[i]
        for k in range(i + 1, n):
            total -= chol[k][i] * y[k]
        y[i] = total / chol[i][i]
    return y


def _solve5(m, b):
    """Solve the 5x5 symmetric positive definite system m x = b by Cholesky, unrolled (m: nested lists)."""
    sqrt = math.sqrt
    m0 = m[0]
    m1 = m[1]
    m2 = m[2]
    m3 = m[3]
    m4 = m[4]
    l00 = sqrt(m0[0])
    inv0 = 1.0 / l00
    l10 = m1[0] * inv0
    l20 = m2[0] * inv0
    l30 = m3[0] * inv0
    l40 = m4[0] * inv0
    l11 = sqrt(m1[1] - l10 * l10)
    inv1 = 1.0 / l11
    l21 = (m2[1] - l20 * l10) * inv1
    l31 = (m3[1] - l30 * l10) * inv1
    l41 = (m4[1] - l40 * l10) * inv1
    l22 = sqrt(m2[2] - l20 * l20 - l21 * l21)
    inv2 = 1.0 / l22
    l32 = (m3[2] - l30 * l20 - l31 * l21) * inv2
    l42 = (m4[2] - l40 * l20 - l41 * l21) * inv2
    l33 = sqrt(m3[3] - l30 * l30 - l31 * l31 - l32 * l32)
    inv3 = 1.0 / l33
    l43 = (m4[3] - l40 * l30 - l41 * l31 - l42 * l32) * inv3
    l44 = sqrt(m4[4] - l40 * l40 - l41 * l41 - l42 * l42 - l43 * l43)
    inv4 = 1.0 / l44
    y0 = b[0] * inv0
    y1 = (b[1] - l10 * y0) * inv1
    y2 = (b[2] - l20 * y0 - l21 * y1) * inv2
    y3 = (b[3] - l30 * y0 - l31 * y1 - l32 * y2) * inv3
    y4 = (b[4] - l40 * y0 - l41 * y1 - l42 * y2 - l43 * y3) * inv4
    x4 = y4 * inv4
    x3 = (y3 - l43 * x4) * inv3
    x2 = (y2 - l32 * x3 - l42 * x4) * inv2
    x1 = (y1 - l21 * x2 - l31 * x3 - l41 * x4) * inv1
    x0 = (y0 - l10 * x1 - l20 * x2 - l30 * x3 - l40 * x4) * inv0
    return [x0, x1, x2, x3, x4]


def forward_floats(q, nu, tau, params):
    """nu_dot at one state as a list of 5 floats; the same as :func:`mmlab.model.dynamics.forward`."""
    p = params
    mbar, hbar = reduced_floats(q, nu, p)
    r, w = p.wheel_radius, p.track_width
    v, omega = float(nu[0]), float(nu[1])
    tau_r, tau_l, tau1, tau2, tau3 = float(tau[0]), float(tau[1]), float(tau[2]), float(tau[3]), float(tau[4])
    tanh, smoothing = math.tanh, p.coulomb_smoothing
    viscous, coulomb = p.track_viscous, p.track_coulomb
    if viscous or coulomb:
        rate_r, rate_l = (v + 0.5 * w * omega) / r, (v - 0.5 * w * omega) / r
        tau_r -= viscous * rate_r + coulomb * tanh(rate_r / smoothing)
        tau_l -= viscous * rate_l + coulomb * tanh(rate_l / smoothing)
    viscous, coulomb = p.joint_viscous, p.joint_coulomb
    if viscous or coulomb:
        dq1, dq2, dq3 = float(nu[2]), float(nu[3]), float(nu[4])
        tau1 -= viscous * dq1 + coulomb * tanh(dq1 / smoothing)
        tau2 -= viscous * dq2 + coulomb * tanh(dq2 / smoothing)
        tau3 -= viscous * dq3 + coulomb * tanh(dq3 / smoothing)
    rhs = [(tau_r + tau_l) / r - hbar[0], 0.5 * w * (tau_r - tau_l) / r - hbar[1],
           tau1 - hbar[2], tau2 - hbar[3], tau3 - hbar[4]]
    if not p.has_arm:  # a massless arm has no dynamics: it is held still
        return _solve(mbar, rhs, 2) + [0.0, 0.0, 0.0]
    return _solve5(mbar, rhs)


# --- the base with the arm locked: twin of the first two rows of the reduced model

LockedBase = namedtuple("LockedBase", [
    "mass_matrix", "bias_vv", "bias_vw", "bias_ww", "bias_0", "wheel_radius", "track_width",
    "track_viscous", "track_coulomb", "coulomb_smoothing"])
LockedBase.__doc__ = """The locked-arm base model: Mbar (2x2 tuple of tuples), and for each row i
``hbar_i = bias_vv[i] v^2 + bias_vw[i] v omega + bias_ww[i] omega^2 + bias_0[i]``, with the
actuator parameters (r, W [m], sprocket friction)."""


def locked_base(params, arm_angles=(0.0, 0.0, 0.0)):
    """The base model of ``params`` with the arm locked at ``arm_angles`` (q1, q2, q3) [rad]."""
    q = (0.0, 0.0, 0.0) + tuple(float(a) for a in arm_angles)

    def h(v, omega):
        mbar, hbar = reduced_floats(q, (v, omega, 0.0, 0.0, 0.0), params)
        return mbar, hbar[:2]

    mbar, h00 = h(0.0, 0.0)
    _, h10 = h(1.0, 0.0)
    _, h01 = h(0.0, 1.0)
    _, h11 = h(1.0, 1.0)
    vv = tuple(h10[i] - h00[i] for i in range(2))
    ww = tuple(h01[i] - h00[i] for i in range(2))
    vw = tuple(h11[i] - h10[i] - h01[i] + h00[i] for i in range(2))
    return LockedBase(((mbar[0][0], mbar[0][1]), (mbar[1][0], mbar[1][1])), vv, vw, ww, tuple(h00),
                      params.wheel_radius, params.track_width, params.track_viscous, params.track_coulomb,
                      params.coulomb_smoothing)


def base_bias(model, v, omega):
    """hbar(nu) = Cbar nu (+ Gbar) of the locked base: (h_v [N], h_omega [N m])."""
    return tuple(model.bias_vv[i] * v * v + model.bias_vw[i] * v * omega + model.bias_ww[i] * omega * omega
                 + model.bias_0[i] for i in range(2))


def sprocket_rates(model, v, omega):
    """Right and left sprocket rates [rad/s], ``r u_R = v + (W/2) omega``, ``r u_L = v - (W/2) omega`` (eq. 4.15)."""
    half = 0.5 * model.track_width
    return (v + half * omega) / model.wheel_radius, (v - half * omega) / model.wheel_radius


def base_friction(model, v, omega):
    """Fbar = Ebar tau_f(u): the sprockets' viscous and smooth Coulomb friction in (v, omega) [N, N m]."""
    if not (model.track_viscous or model.track_coulomb):
        return 0.0, 0.0
    right, left = (model.track_viscous * u + model.track_coulomb * math.tanh(u / model.coulomb_smoothing)
                   for u in sprocket_rates(model, v, omega))
    return base_generalized_force(model, right, left)


def base_generalized_force(model, tau_right, tau_left):
    """Ebar tau: sprocket torques [N m] as the force along the heading [N] and the yaw moment [N m]."""
    r = model.wheel_radius
    return (tau_right + tau_left) / r, 0.5 * model.track_width * (tau_right - tau_left) / r


def sprocket_torques(model, force, moment):
    """Ebar^-1: the sprocket torques [N m] that give ``force`` [N] along the heading and ``moment`` [N m]."""
    r, half = model.wheel_radius, 0.5 * model.track_width
    return 0.5 * r * (force + moment / half), 0.5 * r * (force - moment / half)


def sinusoid_floats(amplitudes, phases, frequency):
    """``tau_d(t) = [a_i sin(w t + phi_i)]`` [N m] as a fast function ``t -> tuple`` of floats, or None when every
    amplitude is zero.  Twin of :func:`mmlab.model.actuation.sinusoidal_torques`.

    With one angular frequency w for every channel, ``a_i sin(w t + phi_i) = (a_i cos phi_i) sin(w t) + (a_i sin
    phi_i) cos(w t)``: two trigonometric calls per time, however many channels.
    """
    if not any(float(a) for a in amplitudes):
        return None
    sines = tuple(float(a) * math.cos(float(p)) for a, p in zip(amplitudes, phases))
    cosines = tuple(float(a) * math.sin(float(p)) for a, p in zip(amplitudes, phases))
    w = float(frequency)
    sin, cos = math.sin, math.cos

    def torques(t):
        s, c = sin(w * t), cos(w * t)
        return tuple(a * s + b * c for a, b in zip(sines, cosines))

    return torques


def closed_form_rate(model, amplitudes=(0.0, 0.0), phases=(0.0, 0.0), frequency=0.0):
    """The plant's state rate as a fast function ``rate(t, x, tau) -> xdot`` of floats.

    x = [x, y, theta, v, omega]; tau = (tau_R, tau_L) [N m] plus the disturbance
    ``a_i sin(w t + phi_i)`` on each sprocket (``amplitudes`` and ``phases`` for (tau_R, tau_L), w
    ``frequency`` [rad/s]; :func:`sinusoid_floats`).  The same as :func:`base_acceleration` with the
    disturbance added to tau (the tests hold them equal), with the model's numbers bound once.
    """
    (m00, m01), (m10, m11) = model.mass_matrix
    det = m00 * m11 - m01 * m10
    i00, i01, i10, i11 = m11 / det, -m01 / det, -m10 / det, m00 / det
    (avv0, avv1), (avw0, avw1), (aww0, aww1), (a00, a01) = model.bias_vv, model.bias_vw, model.bias_ww, model.bias_0
    r, half = model.wheel_radius, 0.5 * model.track_width
    viscous, coulomb, smoothing = model.track_viscous, model.track_coulomb, model.coulomb_smoothing
    sin, cos, tanh = math.sin, math.cos, math.tanh
    # sinusoid_floats inlined (this is the base runs' innermost call): a_i sin(w t + phi_i) =
    # (a_i cos phi_i) sin(w t) + (a_i sin phi_i) cos(w t)
    (a_r, a_l), (p_r, p_l) = (float(a) for a in amplitudes), (float(p) for p in phases)
    sine_r, cosine_r, sine_l, cosine_l = a_r * cos(p_r), a_r * sin(p_r), a_l * cos(p_l), a_l * sin(p_l)
    disturbed = bool(a_r or a_l)
    w = float(frequency)

    def rate(t, x, tau):
        theta, v, omega = x[2], x[3], x[4]
        right, left = tau[0], tau[1]
        if disturbed:
            s, c = sin(w * t), cos(w * t)
            right += sine_r * s + cosine_r * c
            left += sine_l * s + cosine_l * c
        if viscous or coulomb:
            u_r, u_l = (v + half * omega) / r, (v - half * omega) / r
            right -= viscous * u_r + coulomb * tanh(u_r / smoothing)
            left -= viscous * u_l + coulomb * tanh(u_l / smoothing)
        rhs0 = (right + left) / r - (avv0 * v * v + avw0 * v * omega + aww0 * omega * omega + a00)
        rhs1 = half * (right - left) / r - (avv1 * v * v + avw1 * v * omega + aww1 * omega * omega + a01)
        return (v * cos(theta), v * sin(theta), omega, i00 * rhs0 + i01 * rhs1, i10 * rhs0 + i11 * rhs1)

    return rate


def base_acceleration(model, v, omega, tau_right, tau_left):
    """nu_dot = Mbar^-1 (Ebar tau - hbar - Fbar) of the locked base: (vdot [m/s^2], omegadot [rad/s^2])."""
    force, moment = base_generalized_force(model, tau_right, tau_left)
    h = base_bias(model, v, omega)
    f = base_friction(model, v, omega)
    rhs0, rhs1 = force - h[0] - f[0], moment - h[1] - f[1]
    (a, b), (c, d) = model.mass_matrix
    det = a * d - b * c
    return (d * rhs0 - b * rhs1) / det, (a * rhs1 - c * rhs0) / det


# --- the end effector and the arm's manipulability: twins of mmlab.model.kinematics and mmlab.model.arm

def task_kinematics_floats(q, params):
    """End effector x_e (eq. 4.26) and task Jacobian J_v S (3 rows of 5) at q, in floats.

    Columns for nu = [v, omega, dq1, dq2, dq3]: v moves along the heading; omega swings
    the mount and the arm; the joints as in eq. 4.27.
    """
    x, y, theta, q1, q2, q3 = (float(v) for v in q)
    d, l2, l3 = params.arm_offset, params.l2, params.l3
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(theta + q1), math.sin(theta + q1)
    c23, s23 = math.cos(q2 + q3), math.sin(q2 + q3)
    reach = l2 * math.cos(q2) + l3 * c23
    height = l2 * math.sin(q2) + l3 * s23
    ee = (x + d * ct + reach * cp, y + d * st + reach * sp, params.platform_height + params.l1 + height)
    jac = ((ct, -d * st - reach * sp, -reach * sp, -height * cp, -l3 * s23 * cp),
           (st, d * ct + reach * cp, reach * cp, -height * sp, -l3 * s23 * sp),
           (0.0, 0.0, 0.0, reach, l3 * c23))
    return ee, jac


def manipulability_and_gradient(q2, q3, params):
    """w = |l2 l3 sin q3 (l2 c2 + l3 c23)| [m^3] (section 4.5 corrected) and (dw/dq2, dw/dq3) [m^3/rad]."""
    l2, l3 = params.l2, params.l3
    reach = l2 * math.cos(q2) + l3 * math.cos(q2 + q3)
    signed = l2 * l3 * math.sin(q3) * reach
    d_q2 = l2 * l3 * math.sin(q3) * -(l2 * math.sin(q2) + l3 * math.sin(q2 + q3))
    d_q3 = l2 * l3 * (math.cos(q3) * reach - math.sin(q3) * l3 * math.sin(q2 + q3))
    sign = 1.0 if signed >= 0.0 else -1.0
    return abs(signed), (sign * d_q2, sign * d_q3)


# --- Kanayama's law (eqs. 7.6-7.7): twin of mmlab.control.backstepping

def backstepping_floats(pose, velocity, reference_pose, reference_velocity, reference_acceleration, gains):
    """One sample of eqs. 7.6-7.7 in floats, for closed-loop inner loops: (error, command, command_rate).

    The same as :mod:`mmlab.control.backstepping`'s ``tracking_error_unchecked``,
    ``kanayama_command_unchecked`` and ``kanayama_command_rate_unchecked``, on plain floats,
    which is several times faster for one sample (more so in Pyodide).  Returns tuples.
    """
    x, y, theta = pose
    v, omega = velocity
    v_r, omega_r = reference_velocity
    a_v, a_omega = reference_acceleration
    k1, k2, k3 = gains
    dx, dy = reference_pose[0] - x, reference_pose[1] - y
    c, s = math.cos(theta), math.sin(theta)
    e1, e2 = c * dx + s * dy, -s * dx + c * dy
    e3 = math.atan2(math.sin(reference_pose[2] - theta), math.cos(reference_pose[2] - theta))
    sin3, cos3 = math.sin(e3), math.cos(e3)
    v_c = v_r * cos3 + k1 * e1
    omega_c = omega_r + k2 * v_r * e2 + k3 * v_r * sin3
    e1dot, e2dot, e3dot = omega * e2 - v + v_r * cos3, -omega * e1 + v_r * sin3, omega_r - omega
    vdot_c = a_v * cos3 - v_r * sin3 * e3dot + k1 * e1dot
    omegadot_c = a_omega + k2 * (a_v * e2 + v_r * e2dot) + k3 * (a_v * sin3 + v_r * cos3 * e3dot)
    return (e1, e2, e3), (v_c, omega_c), (vdot_c, omegadot_c)


# --- the actuators of the whole robot: twins of mmlab.model.dynamics' input matrix and friction

def reduced_generalized_force(tau, params):
    """Ebar tau for the MM: the sprockets' force and yaw moment, then the joint torques (sources.html#input-matrix)."""
    r, half = params.wheel_radius, 0.5 * params.track_width
    return [(tau[0] + tau[1]) / r, half * (tau[0] - tau[1]) / r, tau[2], tau[3], tau[4]]


def reduced_actuator_torques(force, params):
    """Ebar^-1: the actuator torques for generalized forces [N, N m, N m x3]."""
    r, half = params.wheel_radius, 0.5 * params.track_width
    return [0.5 * r * (force[0] + force[1] / half), 0.5 * r * (force[0] - force[1] / half),
            force[2], force[3], force[4]]


def reduced_friction(nu, params):
    """Fbar = Ebar tau_f(Ebar^T nu): actuator friction in the reduced coordinates."""
    r, half = params.wheel_radius, 0.5 * params.track_width
    rates = ((nu[0] + half * nu[1]) / r, (nu[0] - half * nu[1]) / r, nu[2], nu[3], nu[4])
    torques = []
    for k, u in enumerate(rates):
        viscous, coulomb = (params.track_viscous, params.track_coulomb) if k < 2 else (
            params.joint_viscous, params.joint_coulomb)
        torques.append(viscous * u + coulomb * math.tanh(u / params.coulomb_smoothing) if (viscous or coulomb) else 0.0)
    return reduced_generalized_force(torques, params)


# --- the integrator: twin of mmlab.sim.integrate.rk4_step

def rk4_step_floats(rate, t, state, dt, control):
    """:func:`rk4_step` on a list of floats, with the held ``control`` passed to ``rate(t, x, control)``.

    The closed-loop runs integrate one small state per step; lists avoid NumPy's per-call cost.
    """
    half = 0.5 * dt
    k1 = rate(t, state, control)
    k2 = rate(t + half, [a + half * b for a, b in zip(state, k1)], control)
    k3 = rate(t + half, [a + half * b for a, b in zip(state, k2)], control)
    k4 = rate(t + dt, [a + dt * b for a, b in zip(state, k3)], control)
    sixth = dt / 6.0
    return [a + sixth * (b + 2.0 * c + 2.0 * d + e) for a, b, c, d, e in zip(state, k1, k2, k3, k4)]


# --- the closed chain of planar robots holding a beam or plate: twin of
# mmlab.model.planar_dynamics.chain_accelerations, chain_rate, closed_chain_residual and chain_energy, and of
# mmlab.sim.pair_lab_engine.LabPairWorld's RK4 step
#
# The same equations rearranged, exactly in exact arithmetic (tests/core/test_kernel.py holds them equal to the
# NumPy model to 1e-10, for 1, 2 and 3 robots with rigid grasps and 3 and 6 with pin grasps, and a 2 s run of
# both paths to 1e-9):
#
# * One robot's Mbar and hbar from dot products.  Every body's mass centre is ``axle + d u0 + rho_a u1 + rho_b u2``
#   (u_i = (cos a_i, sin a_i) for a_0 = theta, a_1 = theta + q1, a_2 = theta + q1 + q2; n_i = u_i turned a quarter
#   left; planar_dynamics' bodies have (rho_a, rho_b) = (0, 0) twice, (l_a/2, 0), (l_a, l_b/2)), so its velocity
#   columns for nu = [v, omega, dq1, dq2] are  u0,  d n0 + J1,  J1 = rho_a n1 + rho_b n2,  J2 = rho_b n2,  and its
#   acceleration at nu_dot = 0 is  ``a = v omega n0 - (d w0^2 u0 + rho_a w1^2 u1 + rho_b w2^2 u2)``  (w0 = omega,
#   w1 = w0 + dq1, w2 = w1 + dq2; the first term is J Sdot nu, the rest dJ/dt qdot).  ``Mbar = sum_b m_b (J S)^T
#   (J S)`` plus the yaw inertias, ``hbar = sum_b m_b (J S)^T a``, and every product u_i . u_j, u_i . n_j is a
#   cosine or sine of q1, q2 or q1 + q2: summed over the bodies first, only the mass moments Mt = sum m,
#   Sa = sum m rho_a, Sb = sum m rho_b, Saa = sum m rho_a^2, Sbb = sum m rho_b^2, Sab = sum m rho_a rho_b remain.
# * The KKT system by block elimination (the Schur complement G Mbar^-1 G^T, solved block by block).  Robot k:
#   ``Mbar_k wd_k - G_k^T lam_k = f_k`` (f_k = Ebar tau_k - hbar_k); the object: ``Mo a_o + sum_k P_k^T lam_k = 0``
#   (its columns of G are -P_k, P_k = [[1, 0, -r_y], [0, 1, r_x], [0, 0, 1]] for a rigid grasp, r = R(phi_o) (s_k, 0)
#   the object's centre to the grasp point; a pin grasp's P_k is the first two rows, r = R(phi_o) (a_k, b_k)); the
#   grasps: ``G_k wd_k - P_k a_o = r_k``.  With Mbar_k = L L^T (Cholesky), U = L^-1 G_k^T, u = L^-1 f_k:
#   D_k = U^T U = G_k Mbar_k^-1 G_k^T (3 x 3 rigid, 2 x 2 pin; positive definite: J_e S has rank 3 when d > 0) and
#   e_k = r_k - U^T u; then  ``lam_k = D_k^-1 (e_k + P_k a_o)``,  ``(Mo + sum P_k^T D_k^-1 P_k) a_o =
#   -sum P_k^T D_k^-1 e_k``  and  ``wd_k = L^-T (u + U lam_k)``: 4 x 4, 3 x 3 and 2 x 2 solves only, linear in n.
#   A pin's multiplier has no moment row: its third entry is carried as exactly 0, so every per-robot output keeps
#   3 entries per robot (the wrenches, the residual and its rate, whose angle entry is 0 for a pin).

ChainConstants = namedtuple("ChainConstants", [
    "n", "arm_offset", "l_a", "l_b", "mass", "sa", "sb", "saa", "sbb", "sab", "i_base", "i_arm", "i_b",
    "inv_r", "half_w_r", "beam_mass", "beam_inertia", "s", "angle", "damping", "stiffness", "pin", "point_b",
    "environment"])
ChainConstants.__doc__ = """What :func:`chain_derivatives_floats` needs, bound once (:func:`chain_constants`): the
number of robots, d, l_a, l_b [m], the mass moments Mt [kg], Sa, Sb [kg m], Saa, Sbb, Sab [kg m^2] (the section's
comment), the yaw inertias [kg m^2] turning with theta alone (I_base), with theta + q1 (I_waist + I_a) and with
phi_e (I_b), Ebar's 1/r and W/(2 r) [1/m], the object's mass [kg] and inertia [kg m^2], per robot the grasp point's
first coordinate in the object's frame ``s`` [m] (a rigid grasp's s, a pin's a) and the rigid grasp's ``angle``
[rad] (0 for a pin), Baumgarte's 2 zeta omega_b [1/s] and omega_b^2 [1/s^2], and per robot whether its grasp is a
pin (``pin``) and the point's second coordinate ``point_b`` [m] (a pin's b, 0 for a rigid grasp), and the payload's
``environment``, a :class:`mmlab.model.planar_dynamics.Environment` of floats or None (:func:`environment_force_floats`;
``damping`` and ``stiffness`` here are Baumgarte's, not the environment's)."""


def chain_constants(model, beam, grasps, gains, environment=None):
    """:class:`ChainConstants` of a :class:`mmlab.model.planar_dynamics.PlanarMassModel` (all robots alike), a
    ``BeamMass``, the grasps (a ``Grasp`` (s, angle) or a ``PinGrasp`` (a, b) per robot), ``BaumgarteGains`` and the
    payload's ``environment`` (an ``Environment`` or None: none)."""
    m_a, m_b, l_a, l_b = model.m_a, model.m_b, model.l_a, model.l_b
    # (mass, rho_a, rho_b) of the bodies: base and waist at the arm base, link a's middle, link b's middle
    bodies = ((model.m_base + model.m_waist, 0.0, 0.0), (m_a, 0.5 * l_a, 0.0), (m_b, l_a, 0.5 * l_b))
    r = model.wheel_radius
    pin = tuple(isinstance(g, PinGrasp) for g in grasps)
    return ChainConstants(
        len(grasps), model.arm_offset, l_a, l_b, sum(m for m, _, _ in bodies), sum(m * ra for m, ra, _ in bodies),
        sum(m * rb for m, _, rb in bodies), sum(m * ra * ra for m, ra, _ in bodies),
        sum(m * rb * rb for m, _, rb in bodies), sum(m * ra * rb for m, ra, rb in bodies), model.I_base,
        model.I_waist + model.I_a, model.I_b, 1.0 / r, 0.5 * model.track_width / r,
        beam.mass, beam.inertia, tuple(float(g[0]) for g in grasps),
        tuple(0.0 if p else float(g[1]) for g, p in zip(grasps, pin)),
        2.0 * gains.zeta * gains.omega, gains.omega * gains.omega, pin,
        tuple(float(g[1]) if p else 0.0 for g, p in zip(grasps, pin)), _environment_floats(environment))


def _environment_floats(environment):
    """An ``Environment`` with every field a pair of floats (None stays None)."""
    if environment is None:
        return None
    return Environment(*(tuple(float(v) for v in field) for field in environment))


def environment_force_floats(payload_pose, payload_velocity, environment):
    """F_e = B o v + K o (p - p_0) + C (a pair) [N]: the force the payload exerts on its ``environment`` (an
    :class:`mmlab.model.planar_dynamics.Environment`; None: (0.0, 0.0)), world axes, from its ``payload_pose``
    [x_o, y_o, ...] [m] and ``payload_velocity`` [vx, vy, ...] [m/s] (only x and y read): what a force sensor at the
    contact reads.  The environment's force on the payload is its negative.  Twin of
    :func:`mmlab.model.planar_dynamics.environment_force`.

        >>> from mmlab.model.planar_dynamics import Environment
        >>> env = Environment((0.0, 0.0), (50.0, 30.0), (50.0, 10.0), (0.0, 1.0))
        >>> environment_force_floats((0.1, 0.0, 0.3), (0.2, -0.1, 0.0), env)
        (15.0, -2.0)
    """
    if environment is None:
        return 0.0, 0.0
    (x0, y0), (b1, b2), (k1, k2), (c1, c2) = environment
    return (b1 * payload_velocity[0] + k1 * (payload_pose[0] - x0) + c1,
            b2 * payload_velocity[1] + k2 * (payload_pose[1] - y0) + c2)


def _robot_mass_floats(cq1, sq1, cq2, c12, s12, c):
    """Robot k's reduced mass matrix Mbar_k (4 x 4, nu = [v, omega, dq1, dq2]) from the cosines and sines of q1,
    q2 and q1 + q2 and a :class:`ChainConstants`: its entries above the diagonal and on it, (m01, m03, m11, m12,
    m13, m22, m23); m00 is the robot's mass, m02 = m01 and m33 = sbb + i_b (the derivation above)."""
    d, sa, sb, sab, i_ab = c.arm_offset, c.sa, c.sb, c.sab, c.i_arm + c.i_b
    na = sa * cq1 + sb * c12
    j11 = c.saa + c.sbb + 2.0 * sab * cq2
    m22 = j11 + i_ab
    m23 = sab * cq2 + c.sbb + c.i_b
    return (-(sa * sq1 + sb * s12), -sb * s12, c.mass * d * d + 2.0 * d * na + j11 + c.i_base + i_ab, d * na + m22,
            d * sb * c12 + m23, m22, m23)


def chain_derivatives_floats(s, tau, c):
    """The closed chain's state rate at one state, in floats: (sdot, wrenches, residual, constraint_velocity).

    ``s`` = z + w, the chain's coordinates z = [q_1, ..., q_n, q_o] (5 n + 3) then its velocities w = [nu_1, ...,
    nu_n, qdot_o] (4 n + 3), a flat list of floats; ``tau`` the torques [tau_R, tau_L, tau_1, tau_2] [N m] of every
    robot in turn (4 n floats); ``c`` a :class:`ChainConstants`.  ``sdot`` = zdot + w_dot (zdot = B(z) w,
    :func:`mmlab.model.planar_dynamics.chain_rate`), then as :func:`mmlab.model.planar_dynamics.chain_accelerations`'
    fields, flat and 3 per robot: ``wrenches`` (3 n; [f_x, f_y, m] of each robot, the object's wrench on its end
    effector in world axes [N, N, N m], m = 0 for a pin), ``residual`` c(z) (3 n) [m, m, rad] and
    ``constraint_velocity`` G w (3 n), a pin's angle entries 0 (chain_accelerations' rows laid out by
    :func:`mmlab.model.planar_manipulator.rows_per_robot`).
    """
    (n, d, l_a, l_b, mt, sa, sb, saa, sbb, sab, i_base, i_arm, i_b, inv_r, half_w_r, beam_mass, beam_inertia,
     grasp_s, grasp_angle, damping, stiffness, grasp_pin, grasp_b, environment) = c
    cos, sin, sqrt = math.cos, math.sin, math.sqrt
    pi, two_pi = math.pi, 2.0 * math.pi
    sbb_b = sbb + i_b
    nb = 5 * n
    nw = nb + 3
    xo, yo, phio = s[nb], s[nb + 1], s[nb + 2]
    vxo, vyo, dphio = s[nw + 4 * n], s[nw + 4 * n + 1], s[nw + 4 * n + 2]
    cpo, spo = cos(phio), sin(phio)
    dphio2 = dphio * dphio
    zdot, residual, velocity, robots = [], [], [], []
    b00, b01, b02, b11, b12, b22 = beam_mass, 0.0, 0.0, beam_mass, 0.0, beam_inertia
    g0 = g1 = g2 = 0.0
    for k in range(n):
        i5, i4 = 5 * k, 4 * k
        th, q1, q2 = s[i5 + 2], s[i5 + 3], s[i5 + 4]
        j = nw + i4
        v, om, dq1, dq2 = s[j], s[j + 1], s[j + 2], s[j + 3]
        a1 = th + q1
        a2 = a1 + q2
        c0, s0, c1, s1, c2, s2 = cos(th), sin(th), cos(a1), sin(a1), cos(a2), sin(a2)
        zdot += (v * c0, v * s0, om, dq1, dq2)
        q12 = q1 + q2
        cq1, sq1, cq2, sq2, c12, s12 = cos(q1), sin(q1), cos(q2), sin(q2), cos(q12), sin(q12)
        w1 = om + dq1
        w2 = w1 + dq2
        w0s, w1s, w2s = om * om, w1 * w1, w2 * w2
        vom = v * om
        dw0s = d * w0s
        # the reduced mass matrix Mbar (upper triangle) and hbar
        m01, m03, m11, m12, m13, m22, m23 = _robot_mass_floats(cq1, sq1, cq2, c12, s12, c)
        sabq = sab * sq2
        h3 = sb * (vom * c12 + dw0s * s12) + sabq * w1s
        h2 = sa * (vom * cq1 + dw0s * sq1) + h3 - sabq * w2s
        h1 = d * (mt * vom - sa * w1s * sq1 - sb * w2s * s12) + h2
        h0 = -(mt * dw0s + sa * w1s * cq1 + sb * w2s * c12)
        t_r, t_l = tau[i4], tau[i4 + 1]
        f0 = (t_r + t_l) * inv_r - h0
        f1 = (t_r - t_l) * half_w_r - h1
        f2 = tau[i4 + 2] - h2
        f3 = tau[i4 + 3] - h3
        # G_k = J_e S: rows x, y (and phi: 0, 1, 1, 1), columns v, omega, dq1, dq2
        j2x, j2y = -l_b * s2, l_b * c2
        j1x, j1y = j2x - l_a * s1, j2y + l_a * c1
        jwx, jwy = j1x - d * s0, j1y + d * c0
        # the end effector's position, velocity and velocity-product acceleration (minus it: -J Sdot nu - dJ/dt qdot)
        ee_x = s[i5] + d * c0 + l_a * c1 + l_b * c2
        ee_y = s[i5 + 1] + d * s0 + l_a * s1 + l_b * s2
        ev_x = c0 * v + jwx * om + j1x * dq1 + j2x * dq2
        ev_y = s0 * v + jwy * om + j1y * dq1 + j2y * dq2
        kd, ka, kb = dw0s, l_a * w1s, l_b * w2s
        ea_x = vom * s0 + kd * c0 + ka * c1 + kb * c2
        ea_y = -vom * c0 + kd * s0 + ka * s1 + kb * s2
        pin = grasp_pin[k]
        s_k = grasp_s[k]
        if pin:  # the pinned point r = R(phi_o) (a, b) from the object's centre
            b_k = grasp_b[k]
            rxw, ryw = s_k * cpo - b_k * spo, s_k * spo + b_k * cpo
            px, py = -ryw, rxw
            c_x = ee_x - xo - rxw
            c_y = ee_y - yo - ryw
            gw_x = ev_x - vxo - px * dphio
            gw_y = ev_y - vyo - py * dphio
            r_x = ea_x - dphio2 * rxw - damping * gw_x - stiffness * c_x
            r_y = ea_y - dphio2 * ryw - damping * gw_y - stiffness * c_y
            residual += (c_x, c_y, 0.0)
            velocity += (gw_x, gw_y, 0.0)
        else:
            px, py = -s_k * spo, s_k * cpo
            c_x = ee_x - xo - s_k * cpo
            c_y = ee_y - yo - s_k * spo
            c_p = pi - (pi - (a2 - phio - grasp_angle[k])) % two_pi
            gw_x = ev_x - vxo - px * dphio
            gw_y = ev_y - vyo - py * dphio
            gw_p = om + dq1 + dq2 - dphio
            ks = s_k * dphio2
            r_x = ea_x - ks * cpo - damping * gw_x - stiffness * c_x
            r_y = ea_y - ks * spo - damping * gw_y - stiffness * c_y
            r_p = -damping * gw_p - stiffness * c_p
            residual += (c_x, c_y, c_p)
            velocity += (gw_x, gw_y, gw_p)
        # Mbar = L L^T; forward substitution on f and G's rows: u = L^-1 f, U = L^-1 G^T
        l00 = sqrt(mt)
        i0 = 1.0 / l00
        l10, l30 = m01 * i0, m03 * i0
        l11 = sqrt(m11 - l10 * l10)
        i1 = 1.0 / l11
        l21 = (m12 - l10 * l10) * i1
        l31 = (m13 - l30 * l10) * i1
        l22 = sqrt(m22 - l10 * l10 - l21 * l21)
        i2 = 1.0 / l22
        l32 = (m23 - l30 * l10 - l31 * l21) * i2
        l33 = sqrt(sbb_b - l30 * l30 - l31 * l31 - l32 * l32)
        i3 = 1.0 / l33
        u0 = f0 * i0
        u1 = (f1 - l10 * u0) * i1
        u2 = (f2 - l10 * u0 - l21 * u1) * i2
        u3 = (f3 - l30 * u0 - l31 * u1 - l32 * u2) * i3
        x0 = c0 * i0
        x1 = (jwx - l10 * x0) * i1
        x2 = (j1x - l10 * x0 - l21 * x1) * i2
        x3 = (j2x - l30 * x0 - l31 * x1 - l32 * x2) * i3
        y0 = s0 * i0
        y1 = (jwy - l10 * y0) * i1
        y2 = (j1y - l10 * y0 - l21 * y1) * i2
        y3 = (j2y - l30 * y0 - l31 * y1 - l32 * y2) * i3
        # D = U^T U = G Mbar^-1 G^T and e = r - U^T u = r - G Mbar^-1 f
        dxx = x0 * x0 + x1 * x1 + x2 * x2 + x3 * x3
        dxy = x0 * y0 + x1 * y1 + x2 * y2 + x3 * y3
        dyy = y0 * y0 + y1 * y1 + y2 * y2 + y3 * y3
        e_x = r_x - (x0 * u0 + x1 * u1 + x2 * u2 + x3 * u3)
        e_y = r_y - (y0 * u0 + y1 * u1 + y2 * u2 + y3 * u3)
        if pin:
            # Q = D^-1 (2 x 2); t = Q e; the object's system gathers P^T Q P and -P^T t (P: the first two rows)
            inv = 1.0 / (dxx * dyy - dxy * dxy)
            q00, q01, q11 = dyy * inv, -dxy * inv, dxx * inv
            t0 = q00 * e_x + q01 * e_y
            t1 = q01 * e_x + q11 * e_y
            qp0 = px * q00 + py * q01
            qp1 = px * q01 + py * q11
            b00 += q00
            b01 += q01
            b02 += qp0
            b11 += q11
            b12 += qp1
            b22 += px * qp0 + py * qp1
            g0 -= t0
            g1 -= t1
            g2 -= px * t0 + py * t1
            p1 = p2 = p3 = q02 = q12 = q22 = t2 = 0.0
        else:
            p1 = i1
            p2 = (1.0 - l21 * p1) * i2
            p3 = (1.0 - l31 * p1 - l32 * p2) * i3
            dxp = x1 * p1 + x2 * p2 + x3 * p3
            dyp = y1 * p1 + y2 * p2 + y3 * p3
            dpp = p1 * p1 + p2 * p2 + p3 * p3
            e_p = r_p - (p1 * u1 + p2 * u2 + p3 * u3)
            # Q = D^-1 by cofactors; t = Q e; the object's system gathers P^T Q P and -P^T t
            a00 = dyy * dpp - dyp * dyp
            a01 = dxp * dyp - dxy * dpp
            a02 = dxy * dyp - dxp * dyy
            inv = 1.0 / (dxx * a00 + dxy * a01 + dxp * a02)
            q00, q01, q02 = a00 * inv, a01 * inv, a02 * inv
            q11 = (dxx * dpp - dxp * dxp) * inv
            q12 = (dxp * dxy - dxx * dyp) * inv
            q22 = (dxx * dyy - dxy * dxy) * inv
            t0 = q00 * e_x + q01 * e_y + q02 * e_p
            t1 = q01 * e_x + q11 * e_y + q12 * e_p
            t2 = q02 * e_x + q12 * e_y + q22 * e_p
            qp0 = q02 + px * q00 + py * q01
            qp1 = q12 + px * q01 + py * q11
            qp2 = q22 + px * q02 + py * q12
            b00 += q00
            b01 += q01
            b02 += qp0
            b11 += q11
            b12 += qp1
            b22 += qp2 + px * qp0 + py * qp1
            g0 -= t0
            g1 -= t1
            g2 -= t2 + px * t0 + py * t1
        robots.append((pin, l10, l21, l30, l31, l32, i0, i1, i2, i3, u0, u1, u2, u3, x0, x1, x2, x3, y0, y1, y2, y3,
                       p1, p2, p3, q00, q01, q02, q11, q12, q22, t0, t1, t2, px, py))
    if environment is not None:  # the environment's force -F_e on the object's centre (its x and y rows)
        (ex0, ey0), (eb1, eb2), (ek1, ek2), (ec1, ec2) = environment
        g0 -= eb1 * vxo + ek1 * (xo - ex0) + ec1
        g1 -= eb2 * vyo + ek2 * (yo - ey0) + ec2
    # the object's acceleration a_o: (Mo + sum P^T Q P) a_o = -sum P^T t (+ the environment's force), by Cholesky
    l00 = sqrt(b00)
    l10, l20 = b01 / l00, b02 / l00
    l11 = sqrt(b11 - l10 * l10)
    l21 = (b12 - l20 * l10) / l11
    l22 = sqrt(b22 - l20 * l20 - l21 * l21)
    u0 = g0 / l00
    u1 = (g1 - l10 * u0) / l11
    ao2 = (g2 - l20 * u0 - l21 * u1) / l22 / l22
    ao1 = (u1 - l21 * ao2) / l11
    ao0 = (u0 - l10 * ao1 - l20 * ao2) / l00
    w_dot, wrenches = [], []
    for (pin, l10, l21, l30, l31, l32, i0, i1, i2, i3, u0, u1, u2, u3, x0, x1, x2, x3, y0, y1, y2, y3,
         p1, p2, p3, q00, q01, q02, q11, q12, q22, t0, t1, t2, px, py) in robots:
        # lambda = t + Q P a_o, then wd = L^-T (u + U lambda)
        pa0, pa1 = ao0 + px * ao2, ao1 + py * ao2
        if pin:
            lx = t0 + q00 * pa0 + q01 * pa1
            ly = t1 + q01 * pa0 + q11 * pa1
            wrenches += (lx, ly, 0.0)
            b3 = (u3 + x3 * lx + y3 * ly) * i3
            b2 = (u2 + x2 * lx + y2 * ly - l32 * b3) * i2
            b1 = (u1 + x1 * lx + y1 * ly - l21 * b2 - l31 * b3) * i1
        else:
            lx = t0 + q00 * pa0 + q01 * pa1 + q02 * ao2
            ly = t1 + q01 * pa0 + q11 * pa1 + q12 * ao2
            lp = t2 + q02 * pa0 + q12 * pa1 + q22 * ao2
            wrenches += (lx, ly, lp)
            b3 = (u3 + x3 * lx + y3 * ly + p3 * lp) * i3
            b2 = (u2 + x2 * lx + y2 * ly + p2 * lp - l32 * b3) * i2
            b1 = (u1 + x1 * lx + y1 * ly + p1 * lp - l21 * b2 - l31 * b3) * i1
        b0 = (u0 + x0 * lx + y0 * ly - l10 * b1 - l10 * b2 - l30 * b3) * i0
        w_dot += (b0, b1, b2, b3)
    zdot += (vxo, vyo, dphio)
    zdot += w_dot
    zdot += (ao0, ao1, ao2)
    return zdot, wrenches, residual, velocity


def chain_rk4_step_floats(s, tau, dt, c):
    """One step ``dt`` [s] of :meth:`mmlab.sim.pair_lab_engine.LabPairWorld.step`'s classical RK4 with ``tau`` held,
    on s = z + w (:func:`chain_derivatives_floats`): (s after the step, wrench), ``wrench`` (3 n) the four stages'
    multipliers weighted (1, 2, 2, 1) / 6, the step's average grasp wrenches."""
    half = 0.5 * dt
    derivatives = chain_derivatives_floats
    k1, l1 = derivatives(s, tau, c)[:2]
    k2, l2 = derivatives([a + half * b for a, b in zip(s, k1)], tau, c)[:2]
    k3, l3 = derivatives([a + half * b for a, b in zip(s, k2)], tau, c)[:2]
    k4, l4 = derivatives([a + dt * b for a, b in zip(s, k3)], tau, c)[:2]
    b1, b2 = dt / 6.0, dt / 3.0
    c1, c2 = 1.0 / 6.0, 1.0 / 3.0
    return ([a + (b1 * p + b2 * q + b2 * r + b1 * t) for a, p, q, r, t in zip(s, k1, k2, k3, k4)],
            [c1 * p + c2 * q + c2 * r + c1 * t for p, q, r, t in zip(l1, l2, l3, l4)])


def chain_residual_floats(s, c):
    """The grasp residual c(z) (3 n) [m, m, rad] of s = z + ... (the angle wrapped into (-pi, pi]; a pin's angle
    entry 0), as :func:`mmlab.model.planar_manipulator.closed_chain_residual` laid out by
    :func:`mmlab.model.planar_manipulator.rows_per_robot`."""
    cos, sin, pi, two_pi = math.cos, math.sin, math.pi, 2.0 * math.pi
    n, d, l_a, l_b = c.n, c.arm_offset, c.l_a, c.l_b
    xo, yo, phio = s[5 * n], s[5 * n + 1], s[5 * n + 2]
    cpo, spo = cos(phio), sin(phio)
    out = []
    for k in range(n):
        x, y, th, q1, q2 = s[5 * k:5 * k + 5]
        a1 = th + q1
        a2 = a1 + q2
        s_k = c.s[k]
        if c.pin[k]:
            b_k = c.point_b[k]
            out += (x + d * cos(th) + l_a * cos(a1) + l_b * cos(a2) - xo - (s_k * cpo - b_k * spo),
                    y + d * sin(th) + l_a * sin(a1) + l_b * sin(a2) - yo - (s_k * spo + b_k * cpo), 0.0)
            continue
        out += (x + d * cos(th) + l_a * cos(a1) + l_b * cos(a2) - xo - s_k * cpo,
                y + d * sin(th) + l_a * sin(a1) + l_b * sin(a2) - yo - s_k * spo,
                pi - (pi - (a2 - phio - c.angle[k])) % two_pi)
    return out


def chain_energy_floats(s, c):
    """The chain's kinetic energy 1/2 w^T Mbar w [J] at s = z + w, as :func:`mmlab.model.planar_dynamics.chain_energy`
    (Mbar_k from the section's dot products)."""
    n, mt, sbb = c.n, c.mass, c.sbb
    nw = 5 * n + 3
    total = 0.0
    for k in range(n):
        q1, q2 = s[5 * k + 3], s[5 * k + 4]
        v, om, dq1, dq2 = s[nw + 4 * k:nw + 4 * k + 4]
        cq1, sq1, cq2, c12, s12 = math.cos(q1), math.sin(q1), math.cos(q2), math.cos(q1 + q2), math.sin(q1 + q2)
        m01, m03, m11, m12, m13, m22, m23 = _robot_mass_floats(cq1, sq1, cq2, c12, s12, c)
        m33 = sbb + c.i_b
        total += (mt * v * v + m11 * om * om + m22 * dq1 * dq1 + m33 * dq2 * dq2
                  + 2.0 * (m01 * v * (om + dq1) + m03 * v * dq2 + m12 * om * dq1 + m13 * om * dq2 + m23 * dq1 * dq2))
    vx, vy, dphi = s[nw + 4 * n:nw + 4 * n + 3]
    return 0.5 * (total + c.beam_mass * (vx * vx + vy * vy) + c.beam_inertia * dphi * dphi)


def wrist_wrenches_floats(wrench, phi_e):
    """The wrenches (3 n, world axes) in each wrist frame (x along link b at ``phi_e[k]`` [rad], y to its left):
    ``[R(phi_e)^T f, m]``, as :func:`mmlab.model.planar_manipulator.wrench_in_wrist_frame`."""
    out = []
    for k, phi in enumerate(phi_e):
        ce, se = math.cos(phi), math.sin(phi)
        fx, fy = wrench[3 * k], wrench[3 * k + 1]
        out += (ce * fx + se * fy, ce * fy - se * fx, wrench[3 * k + 2])
    return out


# --- the team wing (lab issue 13): twins of mmlab.control.team_transport's laws, for the team run's fast path
#
# mmlab.sim.team_transport.simulate_fast calls these once per control step and robot, in place of the NumPy laws
# (operational_space, operational_space_torques, object_model, ObjectController.command, distribute,
# split_forces, look_ahead, formation_reference, tracking_acceleration, base_acceleration_for), on plain floats
# and tuples; tests/core/test_team_kernel.py holds every pair equal (1e-12 relative, or the tolerance it states)
# and simulate_fast equal to simulate over whole runs.  One robot's reduced model comes from the same dot products
# as the closed chain's (its mass moments, _robot_mass_floats); the end effector's Lambda from a Cholesky factor of
# Mbar, as in chain_derivatives_floats.

TeamRobot = namedtuple("TeamRobot", [
    "arm_offset", "l_a", "l_b", "mass", "sa", "sb", "saa", "sbb", "sab", "i_base", "i_arm", "i_b",
    "wheel_radius", "half_track"])
TeamRobot.__doc__ = """One team robot's constants for the operational-space twins (:func:`team_robot`): d, l_a, l_b
[m], the mass moments Mt [kg], Sa, Sb [kg m], Saa, Sbb, Sab [kg m^2] and the yaw inertias I_base, I_waist + I_a,
I_b [kg m^2] as :class:`ChainConstants` names them (so :func:`_robot_mass_floats` reads either), the wheel radius r
and half the track width W/2 [m]."""


def team_robot(model):
    """:class:`TeamRobot` of a planar robot: a :class:`mmlab.params.PlanarParams` or a
    :class:`mmlab.model.planar_dynamics.PlanarMassModel` (anything with the mass model's fields).

        >>> from mmlab.params import planar_preset
        >>> robot = team_robot(planar_preset("planar-paper2"))
        >>> robot.mass, robot.sb, round(robot.sbb, 6)
        (38.0, 2.25, 1.6875)
    """
    m_a, m_b, l_a, l_b = float(model.m_a), float(model.m_b), float(model.l_a), float(model.l_b)
    # (mass, rho_a, rho_b) of the bodies: base and waist at the arm base, link a's middle, link b's middle
    bodies = ((float(model.m_base) + float(model.m_waist), 0.0, 0.0), (m_a, 0.5 * l_a, 0.0), (m_b, l_a, 0.5 * l_b))
    return TeamRobot(float(model.arm_offset), l_a, l_b, sum(m for m, _, _ in bodies),
                     sum(m * ra for m, ra, _ in bodies), sum(m * rb for m, _, rb in bodies),
                     sum(m * ra * ra for m, ra, _ in bodies), sum(m * rb * rb for m, _, rb in bodies),
                     sum(m * ra * rb for m, ra, rb in bodies), float(model.I_base),
                     float(model.I_waist) + float(model.I_a), float(model.I_b), float(model.wheel_radius),
                     0.5 * float(model.track_width))


def operational_space_floats(q, nu, robot):
    """One robot's operational-space terms at (q, nu) (5 and 4 floats), as
    :func:`mmlab.control.team_transport.operational_space`: a tuple (mass, hbar, jacobian, bias, inertia, inverse)

    * ``mass`` Mbar (4 x 4 nested tuples) [kg, kg m, kg m^2] and ``hbar`` (4) [N, N m, N m, N m], the reduced model
      (:func:`mmlab.model.planar_dynamics.reduced`);
    * ``jacobian`` J (2 x 4), the end effector's position rows of the task Jacobian, and ``bias`` Jdot nu (2)
      [m/s^2];
    * ``inertia`` Lambda = (J Mbar^-1 J^T)^-1 (2 x 2) [kg] and ``inverse`` J_dc = Mbar^-1 J^T Lambda (4 x 2),
      the dynamically consistent inverse (the projector N = I - J_dc J: :func:`nullspace_projector_floats`).

    ``robot`` a :class:`TeamRobot`.  Mbar = L L^T (Cholesky, Mbar's (0, 2) entry equal to its (0, 1)); then
    D = (L^-1 J^T)^T (L^-1 J^T) = J Mbar^-1 J^T and Mbar^-1 J^T = L^-T (L^-1 J^T)."""
    cos, sin, sqrt = math.cos, math.sin, math.sqrt
    d, l_a, l_b, mt, sa, sb, sab = robot.arm_offset, robot.l_a, robot.l_b, robot.mass, robot.sa, robot.sb, robot.sab
    th, q1, q2 = q[2], q[3], q[4]
    v, om, dq1, dq2 = nu[0], nu[1], nu[2], nu[3]
    a1 = th + q1
    a2 = a1 + q2
    c0, s0, c1, s1, c2, s2 = cos(th), sin(th), cos(a1), sin(a1), cos(a2), sin(a2)
    q12 = q1 + q2
    cq1, sq1, cq2, sq2, c12, s12 = cos(q1), sin(q1), cos(q2), sin(q2), cos(q12), sin(q12)
    m01, m03, m11, m12, m13, m22, m23 = _robot_mass_floats(cq1, sq1, cq2, c12, s12, robot)
    m33 = robot.sbb + robot.i_b
    # hbar (the closed chain's per-robot velocity terms, chain_derivatives_floats)
    w1 = om + dq1
    w2 = w1 + dq2
    w1s, w2s = w1 * w1, w2 * w2
    vom = v * om
    dw0s = d * om * om
    sabq = sab * sq2
    h3 = sb * (vom * c12 + dw0s * s12) + sabq * w1s
    h2 = sa * (vom * cq1 + dw0s * sq1) + h3 - sabq * w2s
    h1 = d * (mt * vom - sa * w1s * sq1 - sb * w2s * s12) + h2
    h0 = -(mt * dw0s + sa * w1s * cq1 + sb * w2s * c12)
    # J: columns v, omega, dq1, dq2 of the end effector's position rows
    j2x, j2y = -l_b * s2, l_b * c2
    j1x, j1y = j2x - l_a * s1, j2y + l_a * c1
    jwx, jwy = j1x - d * s0, j1y + d * c0
    # Jdot nu = J_e Sdot nu + dJ_e/dt qdot: v omega n(theta) minus the centripetal terms
    kd, ka, kb = dw0s, l_a * w1s, l_b * w2s
    bias_x = -vom * s0 - (kd * c0 + ka * c1 + kb * c2)
    bias_y = vom * c0 - (kd * s0 + ka * s1 + kb * s2)
    # Mbar = L L^T
    l00 = sqrt(mt)
    i0 = 1.0 / l00
    l10, l30 = m01 * i0, m03 * i0
    l11 = sqrt(m11 - l10 * l10)
    i1 = 1.0 / l11
    l21 = (m12 - l10 * l10) * i1
    l31 = (m13 - l30 * l10) * i1
    l22 = sqrt(m22 - l10 * l10 - l21 * l21)
    i2 = 1.0 / l22
    l32 = (m23 - l30 * l10 - l31 * l21) * i2
    l33 = sqrt(m33 - l30 * l30 - l31 * l31 - l32 * l32)
    i3 = 1.0 / l33
    # U = L^-1 J^T (columns x, y)
    x0 = c0 * i0
    x1 = (jwx - l10 * x0) * i1
    x2 = (j1x - l10 * x0 - l21 * x1) * i2
    x3 = (j2x - l30 * x0 - l31 * x1 - l32 * x2) * i3
    y0 = s0 * i0
    y1 = (jwy - l10 * y0) * i1
    y2 = (j1y - l10 * y0 - l21 * y1) * i2
    y3 = (j2y - l30 * y0 - l31 * y1 - l32 * y2) * i3
    dxx = x0 * x0 + x1 * x1 + x2 * x2 + x3 * x3
    dxy = x0 * y0 + x1 * y1 + x2 * y2 + x3 * y3
    dyy = y0 * y0 + y1 * y1 + y2 * y2 + y3 * y3
    det = dxx * dyy - dxy * dxy
    lam00, lam01, lam11 = dyy / det, -dxy / det, dxx / det
    # Mbar^-1 J^T = L^-T U (columns zx, zy), then J_dc = (Mbar^-1 J^T) Lambda
    zx3 = x3 * i3
    zx2 = (x2 - l32 * zx3) * i2
    zx1 = (x1 - l21 * zx2 - l31 * zx3) * i1
    zx0 = (x0 - l10 * zx1 - l10 * zx2 - l30 * zx3) * i0
    zy3 = y3 * i3
    zy2 = (y2 - l32 * zy3) * i2
    zy1 = (y1 - l21 * zy2 - l31 * zy3) * i1
    zy0 = (y0 - l10 * zy1 - l10 * zy2 - l30 * zy3) * i0
    mass = ((mt, m01, m01, m03), (m01, m11, m12, m13), (m01, m12, m22, m23), (m03, m13, m23, m33))
    inverse = ((zx0 * lam00 + zy0 * lam01, zx0 * lam01 + zy0 * lam11),
               (zx1 * lam00 + zy1 * lam01, zx1 * lam01 + zy1 * lam11),
               (zx2 * lam00 + zy2 * lam01, zx2 * lam01 + zy2 * lam11),
               (zx3 * lam00 + zy3 * lam01, zx3 * lam01 + zy3 * lam11))
    return (mass, (h0, h1, h2, h3), ((c0, jwx, j1x, j2x), (s0, jwy, j1y, j2y)), (bias_x, bias_y),
            ((lam00, lam01), (lam01, lam11)), inverse)


def nullspace_projector_floats(inverse, jacobian):
    """N = I - J_dc J (4 x 4 nested tuples) from :func:`operational_space_floats`' ``inverse`` and ``jacobian``:
    the dynamically consistent projector (``J N = 0``), as the ``projector`` of
    :func:`mmlab.control.team_transport.operational_space`."""
    jx, jy = jacobian
    return tuple(tuple((1.0 if i == j else 0.0) - (inverse[i][0] * jx[j] + inverse[i][1] * jy[j]) for j in range(4))
                 for i in range(4))


def operational_space_torques_floats(terms, force, null_acceleration, robot):
    """One robot's torques [tau_R, tau_L, tau_1, tau_2] [N m] (a tuple), as
    :func:`mmlab.control.team_transport.operational_space_torques`:
    ``Ebar^-1 (J^T (u_k - Lambda Jdot nu) + hbar + N^T Mbar u_N)`` with ``terms`` from
    :func:`operational_space_floats`, ``force`` u_k (2) [N], ``null_acceleration`` u_N (4).  N^T y is formed as
    ``y - J^T (J_dc^T y)`` (N = I - J_dc J), without N."""
    mass, hbar, (jx, jy), (bias_x, bias_y), ((lam00, lam01), (_, lam11)), inverse = terms
    fx = force[0] - (lam00 * bias_x + lam01 * bias_y)
    fy = force[1] - (lam01 * bias_x + lam11 * bias_y)
    u0, u1, u2, u3 = null_acceleration
    m0, m1, m2, m3 = mass
    y0 = m0[0] * u0 + m0[1] * u1 + m0[2] * u2 + m0[3] * u3
    y1 = m1[0] * u0 + m1[1] * u1 + m1[2] * u2 + m1[3] * u3
    y2 = m2[0] * u0 + m2[1] * u1 + m2[2] * u2 + m2[3] * u3
    y3 = m3[0] * u0 + m3[1] * u1 + m3[2] * u2 + m3[3] * u3
    (d00, d01), (d10, d11), (d20, d21), (d30, d31) = inverse
    px = d00 * y0 + d10 * y1 + d20 * y2 + d30 * y3      # J_dc^T y
    py = d01 * y0 + d11 * y1 + d21 * y2 + d31 * y3
    gx, gy = fx - px, fy - py                             # J^T (f - J_dc^T y) + y = J^T f + N^T y
    g0 = jx[0] * gx + jy[0] * gy + hbar[0] + y0
    g1 = jx[1] * gx + jy[1] * gy + hbar[1] + y1
    g2 = jx[2] * gx + jy[2] * gy + hbar[2] + y2
    g3 = jx[3] * gx + jy[3] * gy + hbar[3] + y3
    r, half = robot.wheel_radius, robot.half_track
    return (0.5 * r * (g0 + g1 / half), 0.5 * r * (g0 - g1 / half), g2, g3)


def object_model_floats(phi_o, omega_o, points, inertias, payload_mass=0.0, payload_inertia=0.0):
    """(M_S, c_S) of :func:`mmlab.control.team_transport.object_model`: the payload with the end effectors'
    Lambda_k (``inertias``, one 2 x 2 each) at its grasp ``points`` (a_k, b_k) [m] (payload frame), heading
    ``phi_o`` [rad] turning at ``omega_o`` [rad/s]: M_S (3 x 3 tuples) [kg, kg m, kg m^2], c_S (3) [N, N, N m].
    ``M_S = diag(m_o, m_o, I_o) + sum G_k Lambda_k G_k^T``, ``c_S = -omega_o^2 sum G_k Lambda_k r_k``, G_k's third
    row (-r_y, r_x)."""
    c, s = math.cos(phi_o), math.sin(phi_o)
    w2 = omega_o * omega_o
    m00 = m11 = float(payload_mass)
    m22 = float(payload_inertia)
    m01 = m02 = m12 = 0.0
    b0 = b1 = b2 = 0.0
    for (a, b), ((l00, l01), (_, l11)) in zip(points, inertias):
        rx, ry = c * a - s * b, s * a + c * b
        m00 += l00
        m01 += l01
        m11 += l11
        t0 = rx * l01 - ry * l00          # G's third row times Lambda
        t1 = rx * l11 - ry * l01
        m02 += t0
        m12 += t1
        m22 += rx * t1 - ry * t0
        p0 = l00 * rx + l01 * ry          # Lambda r
        p1 = l01 * rx + l11 * ry
        b0 -= w2 * p0
        b1 -= w2 * p1
        b2 -= w2 * (rx * p1 - ry * p0)
    return ((m00, m01, m02), (m01, m11, m12), (m02, m12, m22)), (b0, b1, b2)


ObjectGainsFloats = namedtuple("ObjectGainsFloats", "k_s1 K_d gamma lower upper sigma width")
ObjectGainsFloats.__doc__ = """:class:`mmlab.control.team_transport.ObjectGains` as tuples of floats, with the box's
diagonal ``width`` = ||theta_max - theta_min|| bound once (:func:`object_gains_floats`)."""


def object_gains_floats(gains):
    """:class:`ObjectGainsFloats` of an ``ObjectGains``; ValueError for sigma <= 0 (as the law's robust gain)."""
    sigma = float(gains.sigma)
    if not sigma > 0.0:
        raise ValueError("sigma: must be > 0, got {!r}".format(sigma))
    lower, upper = tuple(float(v) for v in gains.lower), tuple(float(v) for v in gains.upper)
    return ObjectGainsFloats(tuple(float(v) for v in gains.k_s1), tuple(float(v) for v in gains.K_d),
                             tuple(float(v) for v in gains.gamma), lower, upper, sigma,
                             math.sqrt(sum((hi - lo) ** 2 for lo, hi in zip(lower, upper))))


def object_command_floats(estimate, x_o, v_o, x_d, v_d, a_d, known_mass, known_bias, environment, dt, gains):
    """One step of :meth:`mmlab.control.team_transport.ObjectController.command` (paper 2 eqs. 64-66):
    (wrench u_S, error e, sliding s, the estimate after the step, robust gain h^2 / (4 sigma)), tuples of floats.

    ``estimate`` theta_hat (5) before the step; poses [m, m, rad] and their rates; ``known_mass`` (3 x 3) and
    ``known_bias`` (3) from :func:`object_model_floats`; ``environment`` F_e (3); ``dt`` [s]; ``gains`` an
    :class:`ObjectGainsFloats`.  The regressor phi is written out: ``phi^T theta = [m a_x + b_x, m a_y + b_y,
    I a_phi + b_m]``, ``||phi|| = sqrt(a_x^2 + a_y^2 + a_phi^2 + 3)``, ``-phi s = -[a_x s_x + a_y s_y, a_phi s_phi,
    s_x, s_y, s_phi]``; the projection and the clip as :func:`mmlab.control.adaptation.adapt`."""
    k0, k1, k2 = gains.k_s1
    d0, d1, d2 = gains.K_d
    pi = math.pi
    e0, e1 = x_o[0] - x_d[0], x_o[1] - x_d[1]
    e2 = pi - (pi - (x_o[2] - x_d[2])) % (2.0 * pi)
    r0, r1, r2 = v_o[0] - v_d[0], v_o[1] - v_d[1], v_o[2] - v_d[2]
    s0, s1, s2 = r0 + k0 * e0, r1 + k1 * e1, r2 + k2 * e2
    a0, a1, a2 = a_d[0] - k0 * r0, a_d[1] - k1 * r1, a_d[2] - k2 * r2
    h = gains.width * math.sqrt(a0 * a0 + a1 * a1 + a2 * a2 + 3.0)
    gain = h * h / (4.0 * gains.sigma)
    th0, th1, th2, th3, th4 = estimate
    m0, m1, m2 = known_mass
    wrench = (m0[0] * a0 + m0[1] * a1 + m0[2] * a2 + known_bias[0] - d0 * s0 - gain * s0 + (a0 * th0 + th2)
              + environment[0],
              m1[0] * a0 + m1[1] * a1 + m1[2] * a2 + known_bias[1] - d1 * s1 - gain * s1 + (a1 * th0 + th3)
              + environment[1],
              m2[0] * a0 + m2[1] * a1 + m2[2] * a2 + known_bias[2] - d2 * s2 - gain * s2 + (a2 * th1 + th4)
              + environment[2])
    adapted = []
    for x, g, f, lo, hi in zip(estimate, gains.gamma, (-(a0 * s0 + a1 * s1), -(a2 * s2), -s0, -s1, -s2),
                               gains.lower, gains.upper):
        rate = g * f
        if (x <= lo and rate < 0.0) or (x >= hi and rate > 0.0):
            rate = 0.0
        adapted.append(min(max(x + dt * rate, lo), hi))
    return wrench, (e0, e1, e2), (s0, s1, s2), tuple(adapted), gain


def grasp_frame_floats(phi_o, points, weights):
    """What the distribution's twins share at one payload heading ``phi_o`` [rad]: (offsets, inverse weights,
    (A Q^-1 A^T)^-1).  ``offsets`` r_k = R(phi_o) (a_k, b_k) (one pair per robot) [m]; the Gram matrix
    ``A Q^-1 A^T = [[sum 1/w, 0, -sum r_y/w], [0, sum 1/w, sum r_x/w], [., ., sum |r|^2 / w]]`` inverted by
    cofactors, its upper triangle (6 floats).  (Its condition number does not change with phi_o: the caller checks
    the grasps once, :func:`mmlab.control.team_transport.weighted_pseudo_inverse`.)"""
    c, s = math.cos(phi_o), math.sin(phi_o)
    offsets, inverse_weights = [], []
    g00 = g02 = g12 = g22 = 0.0
    for (a, b), w in zip(points, weights):
        qi = 1.0 / w
        rx, ry = c * a - s * b, s * a + c * b
        offsets.append((rx, ry))
        inverse_weights.append(qi)
        g00 += qi
        g02 -= qi * ry
        g12 += qi * rx
        g22 += qi * (rx * rx + ry * ry)
    c00 = g00 * g22 - g12 * g12
    c11 = g00 * g22 - g02 * g02
    det = g00 * (c00 - g02 * g02)
    return offsets, inverse_weights, (c00 / det, g02 * g12 / det, -g00 * g02 / det, c11 / det, -g00 * g12 / det,
                                      g00 * g00 / det)


def grasp_wrench_floats(frame, forces):
    """A U: the payload's wrench [F_x, F_y, M_z] [N, N, N m] from the robots' forces (flat, 2 N) at the grasps of
    ``frame`` (:func:`grasp_frame_floats`), as :func:`mmlab.control.team_transport.grasp_map` times U."""
    fx = fy = mz = 0.0
    for k, (rx, ry) in enumerate(frame[0]):
        ux, uy = forces[2 * k], forces[2 * k + 1]
        fx += ux
        fy += uy
        mz += rx * uy - ry * ux
    return fx, fy, mz


def weighted_share_floats(frame, wrench):
    """A_sharp u_S (flat, 2 N) [N]: the least ``U^T Q U`` that gives ``wrench``, ``u_k = (1/w_k) G_k^T y`` with
    ``y = (A Q^-1 A^T)^-1 u_S`` (:func:`mmlab.control.team_transport.weighted_pseudo_inverse` times u_S)."""
    offsets, inverse_weights, (i00, i01, i02, i11, i12, i22) = frame
    f0, f1, f2 = wrench
    y0 = i00 * f0 + i01 * f1 + i02 * f2
    y1 = i01 * f0 + i11 * f1 + i12 * f2
    y2 = i02 * f0 + i12 * f1 + i22 * f2
    out = []
    for (rx, ry), qi in zip(offsets, inverse_weights):
        out += (qi * (y0 - ry * y2), qi * (y1 + rx * y2))
    return out


def internal_part_floats(frame, forces):
    """(I - A_sharp A) U (flat, 2 N) [N]: the part of the forces that does not move the payload, as
    :func:`mmlab.control.team_transport.split_forces`' ``internal``."""
    moving = weighted_share_floats(frame, grasp_wrench_floats(frame, forces))
    return [f - m for f, m in zip(forces, moving)]


def squeeze_floats(frame, squeeze):
    """F_int (flat, 2 N) [N] of :func:`mmlab.control.team_transport.squeeze_forces`: every grasp pushed with
    ``squeeze`` [N] towards the grasps' centroid, projected by (I - A_sharp A)."""
    offsets = frame[0]
    n = len(offsets)
    cx = sum(r[0] for r in offsets) / n
    cy = sum(r[1] for r in offsets) / n
    raw = []
    for rx, ry in offsets:
        ix, iy = cx - rx, cy - ry
        length = math.sqrt(ix * ix + iy * iy)
        if length == 0.0:
            length = 1.0
        raw += (squeeze * ix / length, squeeze * iy / length)
    return internal_part_floats(frame, raw)


def distribute_floats(frame, wrench, squeeze=0.0, naive=False):
    """The robots' forces U (flat, 2 N) [N] for the payload wrench ``wrench`` u_S, as
    :func:`mmlab.control.team_transport.distribute`: ``A_sharp u_S + F_int``, or (``naive``) every robot the whole
    force [u_S,x, u_S,y] and no moment; the squeeze added in both."""
    if naive:
        forces = [float(wrench[0]), float(wrench[1])] * len(frame[0])
    else:
        forces = weighted_share_floats(frame, wrench)
    if squeeze:
        forces = [f + g for f, g in zip(forces, squeeze_floats(frame, squeeze))]
    return forces


def look_ahead_floats(q, nu, distance):
    """:func:`mmlab.control.team_transport.look_ahead` in floats: the point ``distance`` [m] ahead of the axle
    midpoint, (position, velocity, acceleration bias), pairs [m, m/s, m/s^2]."""
    c, s = math.cos(q[2]), math.sin(q[2])
    v, omega = nu[0], nu[1]
    return ((q[0] + distance * c, q[1] + distance * s), (v * c - distance * omega * s, v * s + distance * omega * c),
            (-v * omega * s - distance * omega * omega * c, v * omega * c - distance * omega * omega * s))


def base_acceleration_floats(theta, bias, point_acceleration, distance):
    """``[v', omega']`` of :func:`mmlab.control.team_transport.base_acceleration_for` (whose u_N is
    ``[v', omega', 0, 0]``): ``B^-1 (u_p - bias)`` with ``bias`` the look-ahead point's (:func:`look_ahead_floats`)
    at heading ``theta`` [rad]; ValueError for ``distance`` 0."""
    if distance == 0.0:
        raise ValueError("look_ahead: the distance d_p must not be 0 (at the axle midpoint the base cannot move "
                         "sideways, so no (v', omega') gives a sideways acceleration)")
    c, s = math.cos(theta), math.sin(theta)
    ax, ay = point_acceleration[0] - bias[0], point_acceleration[1] - bias[1]
    return c * ax + s * ay, (-s * ax + c * ay) / distance


def formation_reference_floats(x_d, v_d, a_d, offset):
    """:func:`mmlab.control.team_transport.formation_reference` in floats: a base's (X_pd, X_pd', X_pd''), pairs,
    from its formation ``offset`` (payload frame) [m] and the payload's reference pose and rates."""
    c, s = math.cos(x_d[2]), math.sin(x_d[2])
    rx, ry = c * offset[0] - s * offset[1], s * offset[0] + c * offset[1]
    w, alpha = v_d[2], a_d[2]
    return ((x_d[0] + rx, x_d[1] + ry), (v_d[0] - w * ry, v_d[1] + w * rx),
            (a_d[0] - alpha * ry - w * w * rx, a_d[1] + alpha * rx - w * w * ry))


def tracking_acceleration_floats(position, velocity, reference, k_pv, k_bp):
    """Paper 2's eq. 60 in floats, :func:`mmlab.control.team_transport.tracking_acceleration`:
    ``X_pd'' + k_pv (X_pd' - X_p') + k_bp (X_pd - X_p)`` (a pair) [m/s^2]."""
    (tx, ty), (tvx, tvy), (tax, tay) = reference
    return (tax + k_pv * (tvx - velocity[0]) + k_bp * (tx - position[0]),
            tay + k_pv * (tvy - velocity[1]) + k_bp * (ty - position[1]))
