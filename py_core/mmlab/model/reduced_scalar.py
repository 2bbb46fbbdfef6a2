"""The reduced model for one state, in plain floats: the fast path of closed-loop runs.

Same physics as :func:`mmlab.model.dynamics.reduced` (the tests hold them
equal to 1e-12), written in the base's own frame, where it is shortest.  There
each point mass k sits at ``r_k = (d + rho c1, rho s1, z)`` and moves with
``B_k nu``, the columns of B_k being

    v: (1, 0, 0)      omega: (-r_y, r_x, 0)      q1: (-rho s1, rho c1, 0)
    q2: (rho_2 c1, rho_2 s1, z_2)                 q3: (rho_3 c1, rho_3 s1, z_3)

(rho_j, z_j the partial derivatives of the reach rho and height z by q_j).  Its
acceleration at nu_dot = 0 is

    a_k = v omega e_y - omega^2 (r_x, r_y, 0) + 2 omega e_z x r_dot + r_ddot,

so ``Mbar = sum_k m_k B_k^T B_k + Mrot`` and ``hbar = sum_k m_k B_k^T (a_k + g e_z)``
(Kane's form of eqs. 5.13-5.15).  Neither depends on x, y or theta: the reduced
dynamics look the same wherever the base stands.  Floats avoid NumPy's per-call
cost, which dominates for one small state (4-5x faster here; more in Pyodide).
"""
from __future__ import annotations

import math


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
