"""Checks of a valid scenario's physics before it runs: the modelling assumptions a value may break.

They are warnings, not refusals: a run that breaks one still runs, and shows what happens.  Each
kind's ``preflight(scenario)`` (in ``mmlab.sim.<kind>``) collects them, and ``mmlab validate``
prints them; this module holds the checks several kinds share.
"""
from __future__ import annotations

import numpy as np

from ..scenarios.fields import Problem

THESIS_SPEED_LIMIT = 5.0 / 3.6  # m/s; thesis section 4.2 (p. 33), assumption 1: vehicle speed below 5 km/h


def speed_warning(path, value, speed, what):
    """A warning when ``speed`` [m/s] passes the thesis's 5 km/h model assumption (else None)."""
    if speed <= THESIS_SPEED_LIMIT:
        return None
    return Problem(path, value, (
        "{} {:.3f} m/s, beyond the thesis's model assumption of at most 5 km/h ({:.3f} m/s, section 4.2)"
    ).format(what, speed, THESIS_SPEED_LIMIT))


def discrete_loop_warnings(gains, mass_matrix, dt, path, names, warnings, robust_slope=0.0):
    """The sampled velocity loop ``M nu_dot = -(K + d_max/delta) s`` is stable only while every eigenvalue of
    ``dt M^-1 (K + d_max/delta I)`` stays below 2 (beyond, the rates flip sign at every step: chattering).

    M is the nominal inertia at the start (the coupled matrix: the arm's light, coupled joints make its
    smallest eigen-inertia well below its diagonal); near s = 0 the robust term adds its slope d_max/delta
    to every channel.  Warns with the channel that dominates the worst mode.
    """
    present = [i for i, name in enumerate(names) if name in gains]
    if not present:
        return
    mass = np.array([[mass_matrix[i][j] for j in present] for i in present], dtype=float)
    gain = np.diag([gains[names[i]] + robust_slope for i in present])
    values, vectors = np.linalg.eig(dt * np.linalg.solve(mass, gain))
    worst = int(np.argmax(values.real))
    ratio = float(values.real[worst])
    if ratio < 2.0:
        return
    channel = names[present[int(np.argmax(np.abs(vectors[:, worst])))]]
    extra = " (with the robust term's slope d_max/delta = {:.3g})".format(robust_slope) if robust_slope else ""
    warnings.append(Problem("{}.{}".format(path, channel), gains[channel], (
        "the sampled loop's gain dt M^-1 K reaches {:.2f}{} with the control period {:g} s, mostly in the "
        "{} channel: above 2 the loop is unstable and the rates chatter; lower the gains, d_max/delta or "
        "the period").format(ratio, extra, dt, channel)))


def robust_slope(controller):
    """d_max / delta: the robust term's gain inside its boundary layer (0 without a layer: then it switches)."""
    return controller["d_max"] / controller["boundary_layer"] if controller.get("boundary_layer") else 0.0


def boundary_layer_warning(controller):
    """A warning when the robust term switches without a boundary layer (chattering), else None."""
    if controller["d_max"] > 0.0 and controller["boundary_layer"] == 0.0:
        return Problem("controller.boundary_layer", 0.0, (
            "the robust term d_max s/|s| switches sign at every step near s = 0 (chattering at the control "
            "rate); a boundary layer of a few percent of the velocity smooths it"))
    return None
