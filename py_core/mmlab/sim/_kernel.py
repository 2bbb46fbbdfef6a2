"""The fast twins: the model's formulas again, in plain floats, for the closed-loop inner loops.

One small state per step is where NumPy's per-call cost dominates (the reduced model is 25x
faster per state here, more in Pyodide), so the closed-loop runs call these instead.  Each is a
twin of a formula whose home is elsewhere (named in its section), and ``tests/core/test_kernel.py``
holds every pair equal to 1e-12 over random states for every preset, so this fast path can never
drift from the model that the MuJoCo tests check.  Only :mod:`mmlab.sim` imports this module (an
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
