"""Open-loop actuator torques: a fixed profile in time, the same shape on every actuator.

Used to show the dynamics without feedback: free motion (zero torque), a torque
pulse, a constant push, or a sinusoid (the thesis's disturbances are sinusoids,
sources.html#disturbances).
"""
from __future__ import annotations

import math

import numpy as np

PROFILES = ("constant", "pulse", "sine")


def torque_profile(t, profile, amplitude, start=0.0, duration=0.0, frequency=0.0):
    """Actuator torques [tau_R, tau_L, tau1, tau2, tau3] at time t (s): (..., 5) [N m].

    constant: ``amplitude``; pulse: ``amplitude`` for start <= t < start + duration, else 0;
    sine: ``amplitude sin(2 pi frequency t)`` (frequency in Hz).
    """
    amplitude = np.asarray(amplitude, dtype=float)
    t = np.asarray(t, dtype=float)
    if profile == "constant":
        shape = np.ones_like(t)
    elif profile == "pulse":
        shape = ((t >= start) & (t < start + duration)).astype(float)
    elif profile == "sine":
        shape = np.sin(2.0 * math.pi * frequency * t)
    else:
        raise ValueError("profile: {!r} is not one of {}".format(profile, ", ".join(PROFILES)))
    return shape[..., np.newaxis] * amplitude
