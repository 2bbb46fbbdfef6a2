"""Paper 1's joint-space PID gains (its Table 3) and what they place: the start of its computed-torque controller.

With computed torque, tau = M (q''_d + K_d e' + K_p e + K_i int e) + h, every channel's error obeys
e''' + K_d e'' + K_p e' + K_i e = 0, whose poles are the roots of s^3 + K_d s^2 + K_p s + K_i.  Paper 1 prints
K_p = 19.98, K_i = 90.06, K_d = 109.04.  With K_p and K_d swapped the polynomial is exactly
(s + 1)(s + 9.48)(s + 9.5): pole placement at -1, -9.48 and -9.5 rad/s, whose slowest pole settles in about 4-5 s,
the window in which paper 1 sees its two models differ.  Taken as printed, the gains leave a lightly damped pair
(about 0.91 rad/s, damping ratio 0.097).  The lab uses the swapped values and says so (its sources chapter).

>>> [round(float(p), 6) for p in sorted(closed_loop_poles(**PAPER1_GAINS).real)]
[-9.5, -9.48, -1.0]
>>> pair = natural_pair(**PAPER1_GAINS_AS_PRINTED)
>>> round(pair["frequency"], 3), round(pair["damping"], 3)
(0.91, 0.097)
"""
from __future__ import annotations

import numpy as np

# paper 1 Table 3, as printed: the same gain on all four channels
PAPER1_GAINS_AS_PRINTED = {"kp": 19.98, "ki": 90.06, "kd": 109.04}
# the lab's reading: K_p and K_d swapped (the pole placement above)
PAPER1_GAINS = {"kp": 109.04, "ki": 90.06, "kd": 19.98}


def closed_loop_poles(kp, ki, kd):
    """The roots [rad/s] of s^3 + kd s^2 + kp s + ki: a computed-torque PID channel's error dynamics."""
    return np.roots([1.0, float(kd), float(kp), float(ki)])


def natural_pair(kp, ki, kd):
    """The complex pair of :func:`closed_loop_poles` as {"frequency" [rad/s], "damping"}, or None if all are real."""
    poles = closed_loop_poles(kp, ki, kd)
    pair = [p for p in poles if abs(p.imag) > 1e-9]
    if not pair:
        return None
    frequency = abs(pair[0])
    return {"frequency": float(frequency), "damping": float(-pair[0].real / frequency)}
