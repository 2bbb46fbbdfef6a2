"""Reference solution: one step of the environment estimator (paper 2 eqs. 29-34, corrected sign;
sources.html#teleoperation)."""
import numpy as np


def environment_force(theta, position, velocity):
    # theta = [B1, B2, K1, K2, C1, C2]: per axis F_e,j = B_j x_j' + K_j x_j + C_j
    return [theta[j] * velocity[j] + theta[2 + j] * position[j] + theta[4 + j] for j in range(2)]


def _outward(theta, rate, lower, upper):
    # the components on a bound whose rate points out of the box
    return [k for k in range(3) if (theta[k] <= lower[k] and rate[k] < 0.0) or (theta[k] >= upper[k] and rate[k] > 0.0)]


def _projected(theta, rate, gamma, lower, upper):
    # eq. 27 with the full Gamma: remove the outward part in Gamma's metric, growing the active set while needed
    active = _outward(theta, rate, lower, upper)
    projected = rate
    while active:
        a = np.array(active)
        projected = rate - gamma[:, a].dot(np.linalg.solve(gamma[np.ix_(a, a)], rate[a]))
        projected[a] = 0.0
        grown = [k for k in _outward(theta, projected, lower, upper) if k not in active]
        if not grown:
            break
        active = sorted(active + grown)
    return projected


def rls_update(estimate, covariance, regressor, measured, dt, forgetting, nu, cap, lower, upper):
    theta = np.array(estimate, dtype=float)
    gamma = np.array(covariance, dtype=float)
    phi = np.array(regressor, dtype=float)
    lower, upper = np.array(lower, dtype=float), np.array(upper, dtype=float)
    gain = gamma.dot(phi)                         # Gamma phi
    norm = 1.0 + nu * phi.dot(gain)               # n = 1 + nu phi^T Gamma phi
    error = phi.dot(theta) - measured             # eps = phi^T theta_hat - F_f
    rate = _projected(theta, -gain * error / norm, gamma, lower, upper)   # with the old Gamma
    new_theta = np.minimum(np.maximum(theta + dt * rate, lower), upper)
    if np.linalg.eigvalsh(gamma)[-1] <= cap:      # the cap, tested at the step's start
        new_gamma = gamma + dt * (forgetting * gamma - np.outer(gain, gain) / norm)
    else:
        new_gamma = gamma
    return new_theta.tolist(), new_gamma.tolist()
