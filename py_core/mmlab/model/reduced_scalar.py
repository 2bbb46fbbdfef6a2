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


def _add_mass(mbar, hbar, mass, b, acc):
    """mbar += mass B^T B, hbar += mass B^T acc, for B given as 5 column 3-vectors."""
    for i in range(5):
        bi = b[i]
        if bi is None:
            continue
        hbar[i] += mass * (bi[0] * acc[0] + bi[1] * acc[1] + bi[2] * acc[2])
        row = mbar[i]
        for j in range(i, 5):
            bj = b[j]
            if bj is not None:
                row[j] += mass * (bi[0] * bj[0] + bi[1] * bj[1] + bi[2] * bj[2])


def reduced_floats(q, nu, params):
    """(Mbar 5x5 as nested lists, hbar as a list) at one state; see the module docstring."""
    p = params
    q1, q2, q3 = float(q[3]), float(q[4]), float(q[5])
    v, omega, dq1, dq2, dq3 = (float(x) for x in nu)
    c1, s1 = math.cos(q1), math.sin(q1)
    c2, s2 = math.cos(q2), math.sin(q2)
    c23, s23 = math.cos(q2 + q3), math.sin(q2 + q3)
    d, g = p.arm_offset, p.g
    rho2, zeta2 = p.l2 * c2, p.l2 * s2
    sigma, kappa = p.l3 * s23, p.l3 * c23
    dq23 = dq2 + dq3
    mbar = [[0.0] * 5 for _ in range(5)]
    hbar = [0.0] * 5

    # the base and link 1: at the arm base, r = (d, 0, const)
    m_mount = p.m_base + p.m1
    _add_mass(mbar, hbar, m_mount, ((1.0, 0.0, 0.0), (0.0, d, 0.0), None, None, None),
              (-omega * omega * d, v * omega, g))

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
        acc = (-omega * omega * rx - 2.0 * omega * rdot_y + rddot_x,
               v * omega - omega * omega * ry + 2.0 * omega * rdot_x + rddot_y,
               z_ddot + g)
        b = ((1.0, 0.0, 0.0), (-ry, rx, 0.0), (-ry, rho * c1, 0.0),
             (rho_2 * c1, rho_2 * s1, z_2), (rho_3 * c1, rho_3 * s1, z_3) if (rho_3 or z_3) else None)
        _add_mass(mbar, hbar, mass, b, acc)

    i_arm = p.I1 + p.I2 + p.I3
    mbar[1][1] += p.I_base + i_arm
    mbar[1][2] += i_arm
    mbar[2][2] += i_arm
    mbar[3][3] += p.I2 + p.I3
    mbar[3][4] += p.I3
    mbar[4][4] += p.I3
    for i in range(5):
        for j in range(i):
            mbar[i][j] = mbar[j][i]
    return mbar, hbar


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


def forward_floats(q, nu, tau, params):
    """nu_dot at one state as a list of 5 floats; the same as :func:`mmlab.model.dynamics.forward`."""
    p = params
    mbar, hbar = reduced_floats(q, nu, p)
    r, w = p.wheel_radius, p.track_width
    v, omega = float(nu[0]), float(nu[1])
    rates = ((v + 0.5 * w * omega) / r, (v - 0.5 * w * omega) / r, float(nu[2]), float(nu[3]), float(nu[4]))
    drive = [float(x) for x in tau]
    for k in range(5):
        viscous, coulomb = (p.track_viscous, p.track_coulomb) if k < 2 else (p.joint_viscous, p.joint_coulomb)
        if viscous or coulomb:
            drive[k] -= viscous * rates[k] + coulomb * math.tanh(rates[k] / p.coulomb_smoothing)
    rhs = [(drive[0] + drive[1]) / r - hbar[0], 0.5 * w * (drive[0] - drive[1]) / r - hbar[1],
           drive[2] - hbar[2], drive[3] - hbar[3], drive[4] - hbar[4]]
    if not p.has_arm:  # a massless arm has no dynamics: it is held still
        return _solve(mbar, rhs, 2) + [0.0, 0.0, 0.0]
    return _solve(mbar, rhs, 5)
