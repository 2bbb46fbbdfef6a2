"""Lagrange dynamics of the mobile manipulator, with the nonholonomic constraint eliminated.

Thesis chapter 5 (eqs. 5.1-5.17, 5.37-5.53) as the lab corrects it (sources.html#reduced-model-correction
and the entries after it).  Coordinates:

* ``q = [x, y, theta, q1, q2, q3]``, ``qdot`` its rate (6);
* ``nu = [v, omega, dq1, dq2, dq3]`` the reduced velocities, ``qdot = S(q) nu`` (5);
* ``tau = [tau_R, tau_L, tau1, tau2, tau3]``: right and left track sprocket torques and the joint torques (N m).

The mass model (sources.html#mass-model) is four point masses, each with a 3x6 Jacobian
``J_i`` (``v_i = J_i qdot``): the base ``m_base`` and link 1 ``m1`` at the arm
base (``arm_offset`` ahead of the axle), ``m2`` at the elbow, ``m3`` at the
end effector; plus isotropic rotational inertias, which give a constant
matrix ``M_rot``.  Then

    M(q)        = sum_i m_i J_i^T J_i + M_rot                          (5.48 corrected)
    C(q, qdot)  = sum_i m_i J_i^T dJ_i/dt       (Mdot - 2 C is skew)    (5.49 replaced)
    G(q)        = g sum_i m_i J_i^T e_z                                 (5.52 corrected)
    M qddot + C qdot + F + G = E (tau + tau_d) + A^T lambda,   A qdot = 0     (5.45)

and with ``qdot = S nu`` the multiplier drops out (5.10-5.17, 5.53):

    Mbar nubar_dot + Cbar nu + Fbar + Gbar = Ebar (tau + tau_d),
    Mbar = S^T M S,  Cbar = S^T M Sdot + S^T C S,  Gbar = S^T G,  Ebar = S^T E.

Friction acts at the actuators: viscous plus smooth Coulomb on the sprocket and
joint rates ``u = T nu``, ``tau_f = c_v u + c_c tanh(u / eps)``, so
``Fbar = Ebar tau_f`` (``Ebar = T^T``: power at the actuators equals power on
the robot).  Disturbances ``tau_d`` are torques at the same actuators, added to
the command.  Every function accepts leading batch dimensions.
"""
from __future__ import annotations

import numpy as np

from ._arrays import as_float_array
from .actuation import actuator_friction, actuator_rates, generalized_force, reduced_input_matrix
from .base import pose_rate_unchecked
from .kinematics import check_q, mobile_geometry_unchecked

N_Q, N_NU, N_MASSES = 6, 5, 4
E_Z = np.array([0.0, 0.0, 1.0])


def _check_params(params):
    from ..params import Params

    if not isinstance(params, Params):
        raise ValueError("params: expected an mmlab.params.Params (e.g. mmlab.params.preset('thesis')), got {!r}".format(
            type(params).__name__))
    return params


def masses(params):
    """The point masses [m_base, m1, m2, m3] [kg]."""
    return np.array([params.m_base, params.m1, params.m2, params.m3])


def rotational_mass_matrix(params):
    """M_rot, the constant 6x6 contribution of the isotropic link inertias (sources.html#mass-model).

    Link 1 turns with theta + q1, link 2 also pitches with q2, link 3 with q2 + q3; the base yaws with theta.
    """
    i_arm = params.I1 + params.I2 + params.I3
    m = np.zeros((N_Q, N_Q))
    m[2, 2] = params.I_base + i_arm
    m[2, 3] = m[3, 2] = m[3, 3] = i_arm
    m[4, 4] = params.I2 + params.I3
    m[4, 5] = m[5, 4] = m[5, 5] = params.I3
    return m


def point_mass_jacobians_unchecked(q, params, geometry=None):
    """J_i for the four point masses: (..., 4, 3, 6), columns x, y, theta, q1, q2, q3.

    ``J_base = J_1 = [e_x, e_y, d n(theta), 0, 0, 0]``;
    ``J_2 = [e_x, e_y, d n(theta) + rho2 n(phi), rho2 n(phi), -zeta2 u(phi) + rho2 e_z, 0]``;
    ``J_3 = [..., rho3 ..., rho3 n(phi), -zeta3 u(phi) + rho3 e_z, -l3 s23 u(phi) + l3 c23 e_z]``
    with u(a) = [cos a, sin a, 0], n(a) = [-sin a, cos a, 0] (sources.html#mass-model).
    """
    g = geometry or mobile_geometry_unchecked(q, params)
    a, d = g.arm, params.arm_offset
    jac = np.zeros(np.shape(g.ct) + (N_MASSES, 3, N_Q))
    jac[..., :, 0, 0] = 1.0
    jac[..., :, 1, 1] = 1.0
    jac[..., :, 0, 2] = (-d * g.st)[..., np.newaxis]
    jac[..., :, 1, 2] = (d * g.ct)[..., np.newaxis]
    for k, rho, zeta in ((2, a.rho2, a.zeta2), (3, a.rho3, a.zeta3)):
        jac[..., k, 0, 2] -= rho * g.sp
        jac[..., k, 1, 2] += rho * g.cp
        jac[..., k, 0, 3] = -rho * g.sp
        jac[..., k, 1, 3] = rho * g.cp
        jac[..., k, 0, 4] = -zeta * g.cp
        jac[..., k, 1, 4] = -zeta * g.sp
        jac[..., k, 2, 4] = rho
    jac[..., 3, 0, 5] = -a.sigma * g.cp
    jac[..., 3, 1, 5] = -a.sigma * g.sp
    jac[..., 3, 2, 5] = a.kappa
    return jac


def _arm_rates(a, qdot):
    """Rates of the arm lengths for each distal mass: (rho_dot, zeta_dot) of the elbow and of the end effector."""
    dq2, dq23 = qdot[..., 4], qdot[..., 4] + qdot[..., 5]
    rho2_dot, zeta2_dot = -a.zeta2 * dq2, a.rho2 * dq2
    return ((rho2_dot, zeta2_dot), (rho2_dot - a.sigma * dq23, zeta2_dot + a.kappa * dq23)), dq2, dq23


def velocity_product_accelerations_unchecked(q, qdot, params, geometry=None):
    """``dJ_i/dt qdot``: each mass's acceleration when qddot = 0, (..., 4, 3) [m/s^2].

    For a point at reach rho and height zeta on the arm,
    ``a = -d thetadot^2 u(theta) + (rhoddot - rho phidot^2) u(phi) + 2 rhodot phidot n(phi) + zetaddot e_z``
    with the second derivatives taken at qddot = 0.
    """
    g = geometry or mobile_geometry_unchecked(q, params)
    a, d = g.arm, params.arm_offset
    thetadot, phidot = qdot[..., 2], qdot[..., 2] + qdot[..., 3]
    ((rho2_dot, _), (rho3_dot, _)), dq2, dq23 = _arm_rates(a, qdot)
    acc = np.zeros(np.shape(g.ct) + (N_MASSES, 3))
    centripetal = d * thetadot * thetadot
    acc[..., :, 0] = (-centripetal * g.ct)[..., np.newaxis]
    acc[..., :, 1] = (-centripetal * g.st)[..., np.newaxis]
    rho2_ddot, zeta2_ddot = -a.rho2 * dq2 * dq2, -a.zeta2 * dq2 * dq2
    arms = ((2, a.rho2, rho2_dot, rho2_ddot, zeta2_ddot),
            (3, a.rho3, rho3_dot, rho2_ddot - a.kappa * dq23 * dq23, zeta2_ddot - a.sigma * dq23 * dq23))
    for k, rho, rho_dot, rho_ddot, zeta_ddot in arms:
        radial = rho_ddot - rho * phidot * phidot
        tangential = 2.0 * rho_dot * phidot
        acc[..., k, 0] += radial * g.cp - tangential * g.sp
        acc[..., k, 1] += radial * g.sp + tangential * g.cp
        acc[..., k, 2] = zeta_ddot
    return acc


def point_mass_jacobian_rates_unchecked(q, qdot, params, geometry=None):
    """dJ_i/dt: (..., 4, 3, 6) (sources.html#coriolis-matrix)."""
    g = geometry or mobile_geometry_unchecked(q, params)
    a, d = g.arm, params.arm_offset
    thetadot, phidot = qdot[..., 2], qdot[..., 2] + qdot[..., 3]
    ((rho2_dot, zeta2_dot), (rho3_dot, zeta3_dot)), _, dq23 = _arm_rates(a, qdot)
    rate = np.zeros(np.shape(g.ct) + (N_MASSES, 3, N_Q))
    rate[..., :, 0, 2] = (-d * thetadot * g.ct)[..., np.newaxis]
    rate[..., :, 1, 2] = (-d * thetadot * g.st)[..., np.newaxis]
    for k, rho, zeta, rho_dot, zeta_dot in ((2, a.rho2, a.zeta2, rho2_dot, zeta2_dot),
                                           (3, a.rho3, a.zeta3, rho3_dot, zeta3_dot)):
        swing_x = -rho_dot * g.sp - rho * phidot * g.cp  # d/dt of rho n(phi)
        swing_y = rho_dot * g.cp - rho * phidot * g.sp
        rate[..., k, 0, 2] += swing_x
        rate[..., k, 1, 2] += swing_y
        rate[..., k, 0, 3] = swing_x
        rate[..., k, 1, 3] = swing_y
        rate[..., k, 0, 4] = -zeta_dot * g.cp + zeta * phidot * g.sp  # d/dt of -zeta u(phi) + rho e_z
        rate[..., k, 1, 4] = -zeta_dot * g.sp - zeta * phidot * g.cp
        rate[..., k, 2, 4] = rho_dot
    sigma_dot, kappa_dot = a.kappa * dq23, -a.sigma * dq23
    rate[..., 3, 0, 5] = -sigma_dot * g.cp + a.sigma * phidot * g.sp
    rate[..., 3, 1, 5] = -sigma_dot * g.sp - a.sigma * phidot * g.cp
    rate[..., 3, 2, 5] = kappa_dot
    return rate


def _weighted_gram(left, weights, right):
    """sum_k weights_k left_k^T right_k over the mass axis: (..., 4, 3, n) x (..., 4, 3, m) -> (..., n, m)."""
    return np.einsum("...kin,k,...kim->...nm", left, weights, right)


def mass_matrix_unchecked(q, params, geometry=None):
    jac = point_mass_jacobians_unchecked(q, params, geometry)
    return _weighted_gram(jac, masses(params), jac) + rotational_mass_matrix(params)


def bias_unchecked(q, qdot, params, geometry=None):
    g = geometry or mobile_geometry_unchecked(q, params)
    jac = point_mass_jacobians_unchecked(q, params, g)
    acc = velocity_product_accelerations_unchecked(q, qdot, params, g) + params.g * E_Z
    return np.einsum("...kin,k,...ki->...n", jac, masses(params), acc)


def mass_matrix(q, params):
    """M(q), the 6x6 inertia matrix: symmetric, positive definite (thesis P1). (..., 6, 6) [kg, kg m, kg m^2]."""
    return mass_matrix_unchecked(check_q(q), _check_params(params))


def coriolis_matrix(q, qdot, params):
    """C(q, qdot) = sum_i m_i J_i^T dJ_i/dt: (..., 6, 6).

    With this C, Mdot - 2 C = sum_i m_i (dJ_i^T J_i - J_i^T dJ_i) is skew (thesis P3).
    The printed eq. 5.49 is not a valid C (sources.html#coriolis-matrix) and is not used.
    """
    q, params = check_q(q), _check_params(params)
    qdot = as_float_array(qdot, "qdot", (N_Q,))
    g = mobile_geometry_unchecked(q, params)
    return _weighted_gram(point_mass_jacobians_unchecked(q, params, g), masses(params),
                          point_mass_jacobian_rates_unchecked(q, qdot, params, g))


def gravity(q, params):
    """G(q) = [0, 0, 0, 0, g (m2 l2 c2 + m3 rho3), g m3 l3 c23]: (..., 6) [N, N m] (eq. 5.52 corrected)."""
    q, params = check_q(q), _check_params(params)
    return bias_unchecked(q, np.zeros_like(q), params)


def bias(q, qdot, params):
    """C(q, qdot) qdot + G(q): (..., 6), computed as sum_i m_i J_i^T (dJ_i/dt qdot + g e_z)."""
    q, params = check_q(q), _check_params(params)
    return bias_unchecked(q, as_float_array(qdot, "qdot", (N_Q,)), params)


def nullspace_unchecked(q):
    theta = q[..., 2]
    s = np.zeros(np.shape(theta) + (N_Q, N_NU))
    s[..., 0, 0] = np.cos(theta)
    s[..., 1, 0] = np.sin(theta)
    s[..., 2, 1] = 1.0
    s[..., 3, 2] = s[..., 4, 3] = s[..., 5, 4] = 1.0
    return s


def configuration_rate_unchecked(q, nu):
    """qdot = S(q) nu without forming S: the base's pose rate (:func:`mmlab.model.base.pose_rate`), then the joints."""
    return np.concatenate((pose_rate_unchecked(q[..., :3], nu[..., :2]), nu[..., 2:]), axis=-1)


def nullspace(q, params=None):
    """S(q), with ``qdot = S nu`` for nu = [v, omega, dq1, dq2, dq3] and ``A S = 0``: (..., 6, 5).

    ``S = [[c_t, 0, 0], [s_t, 0, 0], [0, 1, 0], [0, 0, I_3]]`` (track-centre reference point:
    sources.html#reduced-model-correction, in the (v, omega) velocities of Ch. 7).
    """
    return nullspace_unchecked(check_q(q))


def nullspace_rate(q, nu, params=None):
    """dS/dt = omega dS/dtheta: (..., 6, 5); only the v column changes, to omega [-s_t, c_t, 0, ...]."""
    q = check_q(q)
    nu = as_float_array(nu, "nu", (N_NU,))
    theta, omega = q[..., 2], nu[..., 1]
    rate = np.zeros(np.shape(theta) + (N_Q, N_NU))
    rate[..., 0, 0] = -omega * np.sin(theta)
    rate[..., 1, 0] = omega * np.cos(theta)
    return rate


def constraint_matrix(q, params=None):
    """A(q) = [-sin theta, cos theta, 0, 0, 0, 0]: no sideways slip of the axle midpoint (eq. 5.46 corrected). (..., 1, 6)."""
    q = check_q(q)
    a = np.zeros(q.shape[:-1] + (1, N_Q))
    a[..., 0, 0], a[..., 0, 1] = -np.sin(q[..., 2]), np.cos(q[..., 2])
    return a


def constraint_matrix_rate(q, qdot, params=None):
    """dA/dt = thetadot [-cos theta, -sin theta, 0, 0, 0, 0]: (..., 1, 6)."""
    q = check_q(q)
    qdot = as_float_array(qdot, "qdot", (N_Q,))
    a = np.zeros(q.shape[:-1] + (1, N_Q))
    a[..., 0, 0] = -qdot[..., 2] * np.cos(q[..., 2])
    a[..., 0, 1] = -qdot[..., 2] * np.sin(q[..., 2])
    return a


def reduced_jacobians_unchecked(q, params, geometry=None):
    """B_i = J_i S: each mass's velocity per reduced velocity, (..., 4, 3, 5)."""
    g = geometry or mobile_geometry_unchecked(q, params)
    jac = point_mass_jacobians_unchecked(q, params, g)
    out = np.empty(jac.shape[:-1] + (N_NU,))
    out[..., 0] = 0.0
    out[..., 0, 0] = g.ct[..., np.newaxis]
    out[..., 1, 0] = g.st[..., np.newaxis]
    out[..., 1:] = jac[..., 2:]
    return out


def reduced_unchecked(q, nu, params):
    """(Mbar, hbar, Ebar) without argument checks; see :func:`reduced`."""
    g = mobile_geometry_unchecked(q, params)
    b = reduced_jacobians_unchecked(q, params, g)
    qdot = configuration_rate_unchecked(q, nu)
    acc = velocity_product_accelerations_unchecked(q, qdot, params, g)
    # J_i Sdot nu = v omega n(theta): the drive direction turning with the base
    turning = nu[..., 0] * nu[..., 1]
    acc[..., :, 0] -= (turning * g.st)[..., np.newaxis]
    acc[..., :, 1] += (turning * g.ct)[..., np.newaxis]
    acc[..., :, 2] += params.g
    m = masses(params)
    mbar = _weighted_gram(b, m, b)
    mbar[..., 1:, 1:] += rotational_mass_matrix(params)[2:, 2:]
    hbar = np.einsum("...kin,k,...ki->...n", b, m, acc)
    return mbar, hbar, reduced_input_matrix(params)


def reduced(q, nu, params):
    """The reduced model's terms at (q, nu): (Mbar, hbar, Ebar), eqs. 5.12-5.17 and 5.53.

    Mbar = S^T M S (..., 5, 5); hbar = Cbar nu + Gbar = S^T (M Sdot nu + C S nu + G) (..., 5);
    Ebar = S^T E (5, 5).  Computed as sum_i m_i B_i^T (B_i nu)' with B_i = J_i S.
    """
    q, params = check_q(q), _check_params(params)
    nu = as_float_array(nu, "nu", (N_NU,))
    return reduced_unchecked(q, nu, params)


def reduced_coriolis(q, nu, params):
    """Cbar = S^T M Sdot + S^T C S, the reduced Coriolis matrix: (..., 5, 5); d(Mbar)/dt - 2 Cbar is skew."""
    q, params = check_q(q), _check_params(params)
    nu = as_float_array(nu, "nu", (N_NU,))
    s = nullspace_unchecked(q)
    st = np.swapaxes(s, -1, -2)
    qdot = (s @ nu[..., np.newaxis])[..., 0]
    return st @ mass_matrix_unchecked(q, params) @ nullspace_rate(q, nu) + st @ coriolis_matrix(q, qdot, params) @ s


def _solve_active(matrix, rhs, params):
    """Solve matrix x = rhs; for a massless arm (the base-only preset) the arm rows are held at zero."""
    if params.has_arm:
        return np.linalg.solve(matrix, rhs[..., np.newaxis])[..., 0]
    n = matrix.shape[-1]
    base = n - 3
    x = np.zeros(rhs.shape)
    x[..., :base] = np.linalg.solve(matrix[..., :base, :base], rhs[..., :base, np.newaxis])[..., 0]
    return x


def forward_unchecked(q, nu, tau, params, disturbance=None):
    mbar, hbar, _ = reduced_unchecked(q, nu, params)
    drive = tau if disturbance is None else tau + disturbance
    rhs = generalized_force(drive - actuator_friction(actuator_rates(nu, params), params), params) - hbar
    return _solve_active(mbar, rhs, params)


def forward(q, nu, tau, params, disturbance=None):
    """nu_dot from the reduced model, eq. 5.53 with friction: (..., 5).

    ``Mbar nu_dot = Ebar (tau + tau_d - tau_f) - hbar``.  tau, disturbance: (..., 5) actuator torques [N m].
    With a massless arm (preset 'thesis-ugv') the arm joints have no dynamics and are held still.
    """
    q, params = check_q(q), _check_params(params)
    nu = as_float_array(nu, "nu", (N_NU,))
    tau = as_float_array(tau, "tau", (N_NU,))
    if disturbance is not None:
        disturbance = as_float_array(disturbance, "disturbance", (N_NU,))
    return forward_unchecked(q, nu, tau, params, disturbance)


def state_rate(state, tau, params, disturbance=None):
    """d/dt [q, nu] = [S(q) nu, nu_dot] for the reduced model's state [q (6), nu (5)]: (..., 11)."""
    state = as_float_array(state, "state", (N_Q + N_NU,))
    tau = as_float_array(tau, "tau", (N_NU,))
    if disturbance is not None:
        disturbance = as_float_array(disturbance, "disturbance", (N_NU,))
    return state_rate_unchecked(state, tau, _check_params(params), disturbance)


def state_rate_unchecked(state, tau, params, disturbance=None):
    """d/dt [q, nu] = [S(q) nu, nu_dot] for the state (..., 11)."""
    q, nu = state[..., :N_Q], state[..., N_Q:]
    return np.concatenate((configuration_rate_unchecked(q, nu), forward_unchecked(q, nu, tau, params, disturbance)),
                          axis=-1)


def constrained_accelerations(q, qdot, tau, params, disturbance=None):
    """The constrained model with an explicit Lagrange multiplier, eq. 5.45: (qddot (..., 6), lambda (...,)).

    ``M qddot + C qdot + F + G = E (tau + tau_d) + A^T lambda`` with ``A qddot + Adot qdot = 0``, so
    ``lambda = -(A M^-1 A^T)^-1 (A M^-1 f + Adot qdot)``, f = E (tau + tau_d) - C qdot - G - F
    (sources.html#constrained-model).  lambda is the sideways force the ground exerts on the axle [N].
    With a massless arm the arm joints are held still, as in :func:`forward`.
    """
    q, params = check_q(q), _check_params(params)
    qdot = as_float_array(qdot, "qdot", (N_Q,))
    tau = as_float_array(tau, "tau", (N_NU,))
    drive = tau if disturbance is None else tau + as_float_array(disturbance, "disturbance", (N_NU,))
    return constrained_accelerations_unchecked(q, qdot, drive, params)


def constrained_accelerations_unchecked(q, qdot, drive, params):
    """:func:`constrained_accelerations` without argument checks; ``drive`` = tau + tau_d."""
    g = mobile_geometry_unchecked(q, params)
    jac = point_mass_jacobians_unchecked(q, params, g)
    m = masses(params)
    mass = _weighted_gram(jac, m, jac) + rotational_mass_matrix(params)
    acc = velocity_product_accelerations_unchecked(q, qdot, params, g) + params.g * E_Z
    bias_force = np.einsum("...kin,k,...ki->...n", jac, m, acc)
    # E (drive - friction) with E = S Ebar: E^T qdot = T (S^T qdot) gives the actuator rates
    s = nullspace_unchecked(q)
    rates = actuator_rates((np.swapaxes(s, -1, -2) @ qdot[..., np.newaxis])[..., 0], params)
    f = (s @ generalized_force(drive - actuator_friction(rates, params), params)[..., np.newaxis])[..., 0] - bias_force
    a = np.zeros(q.shape)
    a[..., 0], a[..., 1] = -g.st, g.ct
    a_rate_qdot = -qdot[..., 2] * (g.ct * qdot[..., 0] + g.st * qdot[..., 1])
    active = N_Q if params.has_arm else N_Q - 3
    both = np.linalg.solve(mass[..., :active, :active], np.stack((f[..., :active], a[..., :active]), axis=-1))
    m_inv_f, m_inv_a = both[..., 0], both[..., 1]
    lam = -(np.sum(a[..., :active] * m_inv_f, axis=-1) + a_rate_qdot) / np.sum(a[..., :active] * m_inv_a, axis=-1)
    qddot = np.zeros(q.shape)
    qddot[..., :active] = m_inv_f + lam[..., np.newaxis] * m_inv_a
    return qddot, lam


def kinetic_energy(q, qdot, params):
    """T = qdot^T M qdot / 2 [J]. (...,)."""
    qdot = as_float_array(qdot, "qdot", (N_Q,))
    return 0.5 * np.einsum("...i,...ij,...j->...", qdot, mass_matrix(q, params), qdot)


def potential_energy(q, params):
    """P = g (m1 z1 + m2 z2 + m3 z3) [J], heights above the ground (eq. 5.44 with the platform height).

    The base never moves vertically: its potential energy is a constant and is left out.
    """
    q, params = check_q(q), _check_params(params)
    g = mobile_geometry_unchecked(q, params)
    z1 = params.platform_height + params.l1
    return params.g * (params.m1 * z1 + params.m2 * (z1 + g.arm.zeta2) + params.m3 * (z1 + g.arm.zeta3))
