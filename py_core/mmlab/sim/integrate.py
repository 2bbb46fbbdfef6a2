"""Fixed-step integrators.

Fixed steps keep runs deterministic and identical in CPython and Pyodide
(sources.html#solver-and-step); the step is a scenario parameter.
"""
from __future__ import annotations

import numpy as np


def rk4_step(rate, t, state, dt):
    """One classical Runge-Kutta step of ``dstate/dt = rate(t, state)``.

    ``k1 = f(t, x)``, ``k2 = f(t + dt/2, x + dt k1/2)``,
    ``k3 = f(t + dt/2, x + dt k2/2)``, ``k4 = f(t + dt, x + dt k3)``,
    ``x(t + dt) = x + dt (k1 + 2 k2 + 2 k3 + k4) / 6``; local error O(dt^5).
    ``state`` may carry leading batch dimensions; ``rate`` must return an
    array of the same shape.
    """
    state = np.asarray(state, dtype=float)
    half = 0.5 * dt
    k1 = rate(t, state)
    k2 = rate(t + half, state + half * k1)
    k3 = rate(t + half, state + half * k2)
    k4 = rate(t + dt, state + dt * k3)
    return state + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


