"""Dynamics of paper 1's wheeled mobile manipulator, reduced onto its free motions (the projection of eq. D-4).

The robot's bodies and what each adds to the kinetic energy (parameters: :func:`mmlab.params.wheeled_preset`;
kinematics and conventions: :mod:`mmlab.model.wheeled_arm`):

- the chassis, mass ``m_chassis`` at the axle midpoint, yaw inertia ``I_chassis``;
- two wheels, mass ``m_wheel`` each at +-W/2 across the axle (the left one at +W/2), spinning about the axle with
  ``I_wheel_spin`` and yawing with the base with ``I_wheel_diameter``;
- link 1, mass ``m1`` on joint 1's vertical axis at O_c, yawing at theta' + q1' with ``I1``;
- link 2, a slender rod: mass ``m2`` at ``com2`` along it from joint 2, inertia ``I2`` about joint 2's axis, so
  ``I2 - m2 com2^2`` about its mass centre across the rod, and none along it.

Full coordinates ``xi = [x, y, theta, phi_R, phi_L, q1, q2]`` (the wheels' angles phi, a forward roll positive).
Rolling without slipping leaves ``nu = [v, omega, dq1, dq2]``: ``xi' = S(xi) nu`` (:func:`constraint_basis`).  The
equations of motion in nu are::

    M(q) nu' + h(q, nu) = E tau - F nu,      M = S^T M_xi S,   h = S^T (M_xi S' nu + c_xi(xi, xi') + g_xi)

with M_xi the full mass matrix (:func:`full_mass_matrix`, a sum over the bodies of J_v^T m J_v + J_w^T I J_w),
c_xi its Coriolis and centrifugal terms from the Christoffel symbols (M_xi's derivatives are taken by the
complex step, exact to rounding), g_xi gravity, tau = [tau_R, tau_L, tau1, tau2] the wheels' and joints' torques
(E = S^T B: E tau puts (tau_R + tau_L) / r on v, W (tau_R - tau_L) / (2 r) on omega) and F the viscous friction.
Substituting the constraints into the energy and applying Lagrange's equations in nu would lose terms of the
form m d omega^2 for a mass ahead of the axle; the projection keeps them (the lab's sources chapter derives it).
"""
from __future__ import annotations

import numpy as np

from .wheeled_arm import wheel_rates

FULL = ("x", "y", "theta", "phi_R", "phi_L", "q1", "q2")
COMPLEX_STEP = 1e-30


def _rod_inertia(params):
    """Link 2's inertia about its mass centre across the rod [kg m^2] (I2 is given about joint 2's axis)."""
    across = params.I2 - params.m2 * params.com2 ** 2
    if across < 0.0:
        raise ValueError("I2 = {:g} kg m^2 is below m2 com2^2 = {:g} kg m^2: no body has that inertia about its joint"
                         .format(params.I2, params.m2 * params.com2 ** 2))
    return across


def _bodies(xi, params):
    """[(mass, linear-velocity Jacobian (3, 7), angular-velocity Jacobian (3, 7), world inertia (3, 3))] at xi
    (real or complex: the complex step differentiates through this)."""
    theta, q1, q2 = xi[2], xi[5], xi[6]
    c, s = np.cos(theta), np.sin(theta)
    psi = theta + q1
    cp, sp, c2, s2 = np.cos(psi), np.sin(psi), np.cos(q2), np.sin(q2)
    dtype = np.result_type(xi, float)
    half, lc = 0.5 * params.track_width, params.arm_offset

    def jac(*parts):
        """A (3, 7) Jacobian from {(row, column): value} parts, later parts overriding earlier ones."""
        out = np.zeros((3, 7), dtype=dtype)
        for rows in parts:
            for (i, j), value in rows.items():
                out[i, j] = value
        return out

    translate = {(0, 0): 1.0, (1, 1): 1.0}
    yaw = jac({(2, 2): 1.0})
    bodies = [(params.m_chassis, jac(translate), yaw, np.diag([0.0, 0.0, params.I_chassis]).astype(dtype))]
    axle = np.array([-s, c, 0.0])  # the wheels' axis, to the left
    for side, column in ((-1.0, 3), (1.0, 4)):  # right wheel at -W/2, left at +W/2
        # the wheel centre p + side W/2 n moves with p' + side W/2 theta' n', n' = -theta' e
        linear = jac(translate, {(0, 2): -side * half * c, (1, 2): -side * half * s})
        angular = yaw.copy()
        angular[:, column] = axle
        inertia = (params.I_wheel_diameter * np.eye(3) + (params.I_wheel_spin - params.I_wheel_diameter)
                   * np.outer(axle, axle))
        bodies.append((params.m_wheel, linear, angular, inertia.astype(dtype)))
    # O_c = p + l_c e moves with p' + l_c theta' n
    coupling = [translate, {(0, 2): -lc * s, (1, 2): lc * c}]
    link1_angular = jac({(2, 2): 1.0, (2, 5): 1.0})
    bodies.append((params.m1, jac(*coupling), link1_angular, np.diag([0.0, 0.0, params.I1]).astype(dtype)))
    # link 2's centre: O_c + (-com2 s2 u, l1 + com2 c2), u = (cos psi, sin psi)
    d = params.com2
    link2 = jac(*coupling, {(0, 2): -lc * s + d * s2 * sp, (1, 2): lc * c - d * s2 * cp,
                            (0, 5): d * s2 * sp, (1, 5): -d * s2 * cp,
                            (0, 6): -d * c2 * cp, (1, 6): -d * c2 * sp, (2, 6): -d * s2})
    joint2_axis = np.array([sp, -cp, 0.0])  # tilting about it by q2 > 0 swings the rod from up to -u (backwards)
    link2_angular = jac({(2, 2): 1.0, (2, 5): 1.0})
    link2_angular[:, 6] = joint2_axis
    rod = np.array([-s2 * cp, -s2 * sp, c2])  # along link 2, from joint 2 to the end effector
    across = _rod_inertia(params)
    inertia = across * (np.eye(3) - np.outer(rod, rod))
    bodies.append((params.m2, link2, link2_angular, inertia))
    return bodies


def full_mass_matrix(xi, params):
    """M_xi (7, 7) [kg, kg m, kg m^2] of the unconstrained robot at xi = [x, y, theta, phi_R, phi_L, q1, q2]."""
    xi = np.asarray(xi)
    total = 0.0
    for mass, linear, angular, inertia in _bodies(xi, params):
        total = total + mass * linear.T.dot(linear) + angular.T.dot(inertia).dot(angular)
    return total


def full_gravity(xi, params):
    """g_xi (7,) [N, N m]: only link 2's height, l1 + com2 cos q2, depends on a coordinate."""
    out = np.zeros(7)
    out[6] = -params.m2 * params.g * params.com2 * np.sin(float(np.real(xi[6])))
    return out


def full_coriolis(xi, xi_dot, params):
    """c_xi (7,) [N, N m]: the Coriolis and centrifugal terms of the unconstrained robot, from the Christoffel symbols
    c_i = sum_jk (dM_ij/dxi_k - 1/2 dM_jk/dxi_i) xi'_j xi'_k, M's derivatives by the complex step."""
    xi, rate = np.asarray(xi, dtype=float), np.asarray(xi_dot, dtype=float)
    derivatives = np.zeros((7, 7, 7))  # [k] = dM/dxi_k
    for k in (2, 5, 6):  # M_xi depends on theta, q1 and q2 only
        shifted = xi.astype(complex)
        shifted[k] += 1j * COMPLEX_STEP
        derivatives[k] = np.imag(full_mass_matrix(shifted, params)) / COMPLEX_STEP
    mdot = np.einsum("kij,k->ij", derivatives, rate)
    return mdot.dot(rate) - 0.5 * np.einsum("ijk,j,k->i", derivatives, rate, rate)


def constraint_basis(q, params):
    """S (7, 4): xi' = S nu for rolling without slipping, q = [x, y, theta, q1, q2] (or xi)."""
    theta = float(np.asarray(q, dtype=float)[2])
    r, half = params.wheel_radius, 0.5 * params.track_width
    basis = np.zeros((7, 4))
    basis[0, 0], basis[1, 0], basis[2, 1] = np.cos(theta), np.sin(theta), 1.0
    basis[3] = [1.0 / r, half / r, 0.0, 0.0]
    basis[4] = [1.0 / r, -half / r, 0.0, 0.0]
    basis[5, 2] = basis[6, 3] = 1.0
    return basis


def full_coordinates(q, phi=(0.0, 0.0)):
    """xi from q = [x, y, theta, q1, q2] and the wheels' angles phi = (phi_R, phi_L) (no term depends on them)."""
    q = np.asarray(q, dtype=float)
    return np.array([q[0], q[1], q[2], phi[0], phi[1], q[3], q[4]])


def reduced(q, nu, params):
    """(M (4, 4), h (4,)) of the reduced model at q = [x, y, theta, q1, q2], nu = [v, omega, dq1, dq2]; h holds the
    Coriolis, centrifugal and gravity terms (friction is :func:`friction`)."""
    xi, nu = full_coordinates(q), np.asarray(nu, dtype=float)
    basis = constraint_basis(q, params)
    mass = full_mass_matrix(xi, params)
    xi_dot = basis.dot(nu)
    theta, v, omega = xi[2], nu[0], nu[1]
    basis_dot_nu = np.zeros(7)
    basis_dot_nu[0], basis_dot_nu[1] = -v * omega * np.sin(theta), v * omega * np.cos(theta)
    bias = mass.dot(basis_dot_nu) + full_coriolis(xi, xi_dot, params) + full_gravity(xi, params)
    return basis.T.dot(mass).dot(basis), basis.T.dot(bias)


def input_matrix(params):
    """E (4, 4): the reduced generalized forces of tau = [tau_R, tau_L, tau1, tau2] [N m] (S^T B)."""
    r, half = params.wheel_radius, 0.5 * params.track_width
    return np.array([[1.0 / r, 1.0 / r, 0.0, 0.0], [half / r, -half / r, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0],
                     [0.0, 0.0, 0.0, 1.0]])


def friction(nu, params):
    """The reduced viscous friction forces F nu: each wheel's and joint's coefficient times its rate, mapped by E^T."""
    nu = np.asarray(nu, dtype=float)
    rates = np.r_[wheel_rates(nu[0], nu[1], params), nu[2:4]]
    torques = np.array([params.friction_right, params.friction_left, params.friction_joint1,
                        params.friction_joint2]) * rates
    return input_matrix(params).dot(torques)


def acceleration(q, nu, tau, params):
    """nu' [m/s^2, rad/s^2] = M^-1 (E tau - F nu - h)."""
    mass, bias = reduced(q, nu, params)
    return np.linalg.solve(mass, input_matrix(params).dot(np.asarray(tau, dtype=float)) - friction(nu, params) - bias)
