"""Exercise: one step of the environment estimator (paper 2, eqs. 29-34, with the corrected sign).

Complete the two functions.  theta = [B1, B2, K1, K2, C1, C2] (paper order) describes the environment: per axis j
the payload pushes it with F_e,j = B_j x_j' + K_j x_j + C_j [N], x_j the displacement from the rest point [m],
x_j' the velocity [m/s].  rls_update works on ONE axis: three parameters [B, K, C], the filtered regressor
phi_f = [x', x, 1] and the filtered force F_f.  Return numbers, lists or NumPy arrays.  You may use math and numpy.
"""
import math

import numpy as np


def environment_force(theta, position, velocity):
    """F_e (a pair) [N]: per axis B_j velocity_j + K_j position_j + C_j, theta = [B1, B2, K1, K2, C1, C2]."""
    raise NotImplementedError


def rls_update(estimate, covariance, regressor, measured, dt, forgetting, nu, cap, lower, upper):
    """One explicit Euler step of dt [s] of the bounded least-squares law; returns (estimate, covariance).

    estimate theta_hat = [B, K, C] inside [lower, upper]; covariance Gamma (3 x 3, symmetric positive definite);
    regressor phi_f (3); measured F_f [N]; forgetting alpha [1/s]; nu the normalisation weight; cap zeta_M.
      eps = phi^T theta_hat - F_f,  n = 1 + nu phi^T Gamma phi
      theta_hat' = Proj(-Gamma phi eps / n)   (eq. 27 in Gamma's metric; both rates use Gamma at the step's start)
      Gamma' = alpha Gamma - Gamma phi phi^T Gamma / n  if lambda_max(Gamma) <= zeta_M, else 0
    The new estimate is clipped into [lower, upper].
    """
    raise NotImplementedError
