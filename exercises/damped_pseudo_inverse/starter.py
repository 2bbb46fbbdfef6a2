"""Exercise: the damped pseudo-inverse and the null-space projection (chapter 7; sources.html#redundancy-resolution).

Complete the three functions.  Jacobians arrive as lists of rows (m x n: m task coordinates, n rates);
return nested lists or NumPy arrays.  damping = mu_d >= 0.  You may use math and numpy.
"""
import math

import numpy as np


def damped_pseudo_inverse(jacobian, damping):
    """Jbar* (n x m): nu = Jbar* pdot minimises ||Jbar nu - pdot||^2 + damping^2 ||nu||^2.  Derive it."""
    raise NotImplementedError


def null_space_projector(jacobian, damping):
    """I - Jbar* Jbar (n x n), with Jbar* the damped least-squares inverse (Pi when damping = 0)."""
    raise NotImplementedError


def singular_response(singular_value, damping):
    """[rate_gain, delivered]: for a unit task velocity U_k along a singular direction with singular value
    sigma_k, the size of the rates nu = Jbar* U_k and the fraction U_k^T Jbar nu of it the end effector gets."""
    raise NotImplementedError
