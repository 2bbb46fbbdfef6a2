"""The master arm: the operator's fixed-base 2-link planar arm in a vertical plane (paper 2 section 5; lab issue 14).

Coordinates ``q = [q1, q2]`` [rad]: q1 link 1's angle from the base frame's horizontal x axis, q2 link 2's angle
relative to link 1, both counter-clockwise.  Gravity g acts along -y of the base frame (the lab's decision,
sources.html#teleoperation).  The handle (end effector) is at

    x_m = [L1 c1 + L2 c12, L1 s1 + L2 s12]   [m]        (c12 = cos(q1 + q2), ...)

**Dynamics** (joint space), with the operator's force F_h [N] at the handle and the motors' torques u [N m]::

    M(q) q'' + C(q, q') q' + G(q) = u + J(q)^T F_h

linear in the four parameters ``theta_m = [a1, a2, a3, a4]`` (:func:`true_parameters`)::

    a1 = m1 lc1^2 + m2 (L1^2 + lc2^2) + I1 + I2,  a2 = m2 lc2^2 + I2,  a3 = m2 L1 lc2,  a4 = m1 lc1 + m2 L1
    M = [[a1 + 2 a3 c2, a2 + a3 c2], [a2 + a3 c2, a2]]
    C = [[h q2', h (q1' + q2')], [-h q1', 0]],   h = -a3 s2
    G = g [a4 c1 + (a3 / L1) c12, (a3 / L1) c12]

(``a3 / L1 = m2 lc2``: link 2's mass moment, which the lab keeps in a3 so that four parameters carry gravity too.)
The joint regressor ``Y(q, q', q_r', q_r'')`` (2 x 4) gives ``Y theta = M q_r'' + C(q, q') q_r' + G``
(:func:`joint_regressor`).  **Cartesian form** (paper 2 eq. 2), for J invertible::

    M_c x'' + C_c x' + G_c = J^-T u + F_h,   M_c = J^-T M J^-1,  C_c = J^-T (C - M J^-1 J') J^-1,  G_c = J^-T G

and its regressor ``phi_m`` (4 x 2) with ``phi_m^T theta = M_c x_r'' + C_c x_r' + G_c``, computed as
``phi_m^T = J^-T Y(q, q', q_r', q_r'')`` with ``q_r' = J^-1 x_r'`` and ``q_r'' = J^-1 (x_r'' - J' q_r')``
(:func:`cartesian_regressor`).

Plain floats: 2-vectors are tuples ``(a, b)``, 2 x 2 matrices tuples of rows ``((a, b), (c, d))``, solved by
hand; the controller calls these once per step (the teleoperation run steps in Pyodide).  ``params`` is a
:class:`mmlab.params.MasterArmParams` (anything with m1, m2, I1, I2, lc1, lc2, L1, L2, g).

    >>> from mmlab.params import master_preset
    >>> p = master_preset("master-paper2")
    >>> [round(v, 12) for v in true_parameters(p)]
    [0.415, 0.2025, 0.005, 0.15]
    >>> [round(v, 12) for v in forward_kinematics((0.0, math.pi / 2), p)]      # link 1 along x, link 2 straight up
    [0.1, 0.1]
"""
from __future__ import annotations

import math

from .planar_manipulator import planar_arm_inverse

_SINGULAR = 1e-9  # |sin q2| below which J is taken as singular (stretched or folded)


def true_parameters(params):
    """theta_m = (a1, a2, a3, a4) [kg m^2, kg m^2, kg m^2, kg m] of the arm ``params`` (module docstring).

        >>> from mmlab.params import master_preset
        >>> [round(v, 12) for v in true_parameters(master_preset().replace(I1=0.0, I2=0.0))]
        [0.015, 0.0025, 0.005, 0.15]
    """
    p = params
    return (p.m1 * p.lc1 ** 2 + p.m2 * (p.L1 ** 2 + p.lc2 ** 2) + p.I1 + p.I2,
            p.m2 * p.lc2 ** 2 + p.I2,
            p.m2 * p.L1 * p.lc2,
            p.m1 * p.lc1 + p.m2 * p.L1)


# --- kinematics ---------------------------------------------------------------------------------------------------

def forward_kinematics(q, params):
    """The handle's position x_m (2,) [m] in the base frame at joint angles q (2,) [rad].

        >>> from mmlab.params import master_preset
        >>> [round(v, 12) for v in forward_kinematics((math.pi / 2, 0.0), master_preset())]    # straight up
        [0.0, 0.2]
    """
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    c12, s12 = math.cos(q[0] + q[1]), math.sin(q[0] + q[1])
    return (params.L1 * c1 + params.L2 * c12, params.L1 * s1 + params.L2 * s12)


def jacobian(q, params):
    """J = dx_m/dq (2 x 2) [m/rad]: ``[[-L1 s1 - L2 s12, -L2 s12], [L1 c1 + L2 c12, L2 c12]]``.

        >>> from mmlab.params import master_preset
        >>> [[round(v, 12) for v in row] for row in jacobian((0.0, math.pi / 2), master_preset())]
        [[-0.1, -0.1], [0.1, 0.0]]
    """
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    c12, s12 = math.cos(q[0] + q[1]), math.sin(q[0] + q[1])
    l1, l2 = params.L1, params.L2
    return ((-l1 * s1 - l2 * s12, -l2 * s12), (l1 * c1 + l2 * c12, l2 * c12))


def jacobian_rate(q, qd, params):
    """J' = dJ/dt (2 x 2) [m/(rad s)] at q (2,) [rad], q' (2,) [rad/s]; ``x_m'' = J q'' + J' q'``.

        >>> from mmlab.params import master_preset
        >>> [[round(v, 12) + 0.0 for v in row] for row in jacobian_rate((0.0, 0.0), (1.0, 0.0), master_preset())]
        [[-0.2, -0.1], [0.0, 0.0]]
    """
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    c12, s12 = math.cos(q[0] + q[1]), math.sin(q[0] + q[1])
    w1, w12 = qd[0], qd[0] + qd[1]
    l1, l2 = params.L1, params.L2
    return ((-l1 * c1 * w1 - l2 * c12 * w12, -l2 * c12 * w12), (-l1 * s1 * w1 - l2 * s12 * w12, -l2 * s12 * w12))


def inverse_kinematics(x, params, elbow=1):
    """Joint angles (q1, q2) [rad] putting the handle at ``x`` (2,) [m]; ``elbow`` +1 bends joint 2
    counter-clockwise (0 < q2 < pi), -1 clockwise.  ValueError, naming the distance, out of reach
    (:func:`mmlab.model.planar_manipulator.planar_arm_inverse`).

        >>> from mmlab.params import master_preset
        >>> [round(v, 12) for v in inverse_kinematics((0.1, 0.1), master_preset())]
        [0.0, 1.570796326795]
    """
    q = planar_arm_inverse((float(x[0]), float(x[1])), params.L1, params.L2, elbow)
    return (float(q[0]), float(q[1]))


def check_regular(q, params):
    """ValueError when J is singular at q (q2 a multiple of pi: the arm stretched or folded), where the Cartesian
    form does not exist; otherwise det J = L1 L2 sin q2 [m^2]."""
    s2 = math.sin(q[1])
    if abs(s2) < _SINGULAR:
        raise ValueError("the master arm is singular at q2 = {!r} rad ({}): J^-1 does not exist, so the "
                         "Cartesian law cannot run there (keep 0 < |q2| < pi)".format(
                             q[1], "stretched" if math.cos(q[1]) > 0.0 else "folded"))
    return params.L1 * params.L2 * s2


def inverse_jacobian(q, params):
    """J^-1 (2 x 2) [rad/m]; ValueError at a singularity (:func:`check_regular`).

        >>> from mmlab.params import master_preset
        >>> [[round(v, 12) for v in row] for row in inverse_jacobian((0.0, math.pi / 2), master_preset())]
        [[0.0, 10.0], [-10.0, -10.0]]
    """
    det = check_regular(q, params)
    (a, b), (c, d) = jacobian(q, params)
    return ((d / det, -b / det), (-c / det, a / det))


# --- dynamics -----------------------------------------------------------------------------------------------------

def _mat_vec(a, v):
    return (a[0][0] * v[0] + a[0][1] * v[1], a[1][0] * v[0] + a[1][1] * v[1])


def _mat_t_vec(a, v):
    return (a[0][0] * v[0] + a[1][0] * v[1], a[0][1] * v[0] + a[1][1] * v[1])


def _solve(a, v):
    """a^-1 v for a 2 x 2 matrix a (Cramer's rule)."""
    det = a[0][0] * a[1][1] - a[0][1] * a[1][0]
    return ((a[1][1] * v[0] - a[0][1] * v[1]) / det, (a[0][0] * v[1] - a[1][0] * v[0]) / det)


def mass_matrix(q, params):
    """M(q) (2 x 2) [kg m^2] (module docstring).

        >>> from mmlab.params import master_preset
        >>> [[round(v, 12) for v in row] for row in mass_matrix((0.0, 0.0), master_preset())]
        [[0.425, 0.2075], [0.2075, 0.2025]]
    """
    a1, a2, a3, _ = true_parameters(params)
    c2 = math.cos(q[1])
    return ((a1 + 2.0 * a3 * c2, a2 + a3 * c2), (a2 + a3 * c2, a2))


def coriolis_matrix(q, qd, params):
    """C(q, q') (2 x 2) [kg m^2/s], the Christoffel form: ``M' - 2 C`` is skew-symmetric (module docstring).

        >>> from mmlab.params import master_preset
        >>> [[round(v, 12) for v in row] for row in coriolis_matrix((0.0, math.pi / 2), (1.0, 2.0), master_preset())]
        [[-0.01, -0.015], [0.005, 0.0]]
    """
    h = -true_parameters(params)[2] * math.sin(q[1])
    return ((h * qd[1], h * (qd[0] + qd[1])), (-h * qd[0], 0.0))


def gravity_vector(q, params):
    """G(q) (2,) [N m]: the joints' torques that hold the arm still against gravity (g along -y).

        >>> from mmlab.params import master_preset
        >>> [round(v, 12) for v in gravity_vector((0.0, 0.0), master_preset())]      # stretched along x
        [1.96, 0.49]
    """
    _, _, a3, a4 = true_parameters(params)
    c1, c12 = math.cos(q[0]), math.cos(q[0] + q[1])
    link2 = params.g * a3 / params.L1 * c12
    return (params.g * a4 * c1 + link2, link2)


def joint_regressor(q, qd, qr_d, qr_dd, params):
    """Y(q, q', q_r', q_r'') (2 x 4) with ``Y theta_m = M(q) q_r'' + C(q, q') q_r' + G(q)``; uses only the
    known kinematics (L1) and g of ``params``, not its masses.

    Rows (s2 = sin q2, ...)::

        [q_r1'', q_r2'', c2 (2 q_r1'' + q_r2'') - s2 (q2' q_r1' + (q1' + q2') q_r2') + g c12 / L1, g c1]
        [0,      q_r1'' + q_r2'', c2 q_r1'' + s2 q1' q_r1' + g c12 / L1,                             0   ]

        >>> from mmlab.params import master_preset
        >>> [[round(v, 12) for v in row] for row in joint_regressor((0.0, 0.0), (0.0, 0.0), (0.0, 0.0), (1.0, 0.0),
        ...                                                        master_preset())]
        [[1.0, 0.0, 100.0, 9.8], [0.0, 1.0, 99.0, 0.0]]
    """
    c1, c2, s2 = math.cos(q[0]), math.cos(q[1]), math.sin(q[1])
    gravity_2 = params.g * math.cos(q[0] + q[1]) / params.L1
    r1, r2 = qr_d
    a1, a2 = qr_dd
    return ((a1, a2, c2 * (2.0 * a1 + a2) - s2 * (qd[1] * r1 + (qd[0] + qd[1]) * r2) + gravity_2, params.g * c1),
            (0.0, a1 + a2, c2 * a1 + s2 * qd[0] * r1 + gravity_2, 0.0))


def reference_joint_rates(q, qd, xr_d, xr_dd, params):
    """(q_r', q_r'') [rad/s, rad/s^2] of a Cartesian reference (x_r', x_r''): ``q_r' = J^-1 x_r'``,
    ``q_r'' = J^-1 (x_r'' - J' q_r')``; ValueError at a singularity."""
    j_inv = inverse_jacobian(q, params)
    qr_d = _mat_vec(j_inv, xr_d)
    jd_qr = _mat_vec(jacobian_rate(q, qd, params), qr_d)
    qr_dd = _mat_vec(j_inv, (xr_dd[0] - jd_qr[0], xr_dd[1] - jd_qr[1]))
    return qr_d, qr_dd


def cartesian_regressor(q, qd, xr_d, xr_dd, params):
    """phi_m (4 x 2, four rows of two) with ``phi_m^T theta_m = M_c x_r'' + C_c x_r' + G_c`` [N]:
    ``phi_m^T = J^-T Y(q, q', q_r', q_r'')`` (module docstring); ValueError at a singularity.

    At rest with a reference at rest, ``phi_m^T theta_m`` is G_c, the force that holds the handle still (link 1
    along x, link 2 straight up: 1.47 N m at joint 1 over the 0.1 m lever)::

        >>> from mmlab.params import master_preset
        >>> p = master_preset()
        >>> phi = cartesian_regressor((0.0, math.pi / 2), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), p)
        >>> [round(sum(phi[i][j] * a for i, a in enumerate(true_parameters(p))), 9) + 0.0 for j in range(2)]
        [0.0, 14.7]
    """
    qr_d, qr_dd = reference_joint_rates(q, qd, xr_d, xr_dd, params)
    y = joint_regressor(q, qd, qr_d, qr_dd, params)
    j_inv = inverse_jacobian(q, params)
    # phi_m = Y^T J^-1: phi[i][j] = sum_k Y[k][i] J^-1[k][j]
    return tuple((y[0][i] * j_inv[0][0] + y[1][i] * j_inv[1][0], y[0][i] * j_inv[0][1] + y[1][i] * j_inv[1][1])
                 for i in range(4))


def forward_dynamics(q, qd, torque, human_force, params):
    """q'' (2,) [rad/s^2] = M^-1 (u + J^T F_h - C q' - G) for torques u (2,) [N m] and the operator's force F_h
    (2,) [N] at the handle (base-frame axes).

        >>> from mmlab.params import master_preset
        >>> p = master_preset()
        >>> hold = gravity_vector((0.3, 1.2), p)
        >>> [round(v, 12) for v in forward_dynamics((0.3, 1.2), (0.0, 0.0), hold, (0.0, 0.0), p)]   # held still
        [0.0, 0.0]
    """
    mass = mass_matrix(q, params)
    cq = _mat_vec(coriolis_matrix(q, qd, params), qd)
    gravity = gravity_vector(q, params)
    jt_f = _mat_t_vec(jacobian(q, params), human_force)
    return _solve(mass, (torque[0] + jt_f[0] - cq[0] - gravity[0], torque[1] + jt_f[1] - cq[1] - gravity[1]))


def cartesian_mass(q, params):
    """M_c = J^-T M J^-1 (2 x 2) [kg]: the mass the operator feels at the handle; ValueError at a singularity.

        >>> from mmlab.params import master_preset
        >>> [[round(v, 9) for v in row] for row in cartesian_mass((0.0, math.pi / 2), master_preset())]
        [[20.25, 0.0], [0.0, 21.25]]
    """
    j_inv = inverse_jacobian(q, params)
    mass = mass_matrix(q, params)
    m_j = ((mass[0][0] * j_inv[0][0] + mass[0][1] * j_inv[1][0], mass[0][0] * j_inv[0][1] + mass[0][1] * j_inv[1][1]),
           (mass[1][0] * j_inv[0][0] + mass[1][1] * j_inv[1][0], mass[1][0] * j_inv[0][1] + mass[1][1] * j_inv[1][1]))
    return tuple(tuple(j_inv[0][i] * m_j[0][j] + j_inv[1][i] * m_j[1][j] for j in range(2)) for i in range(2))
