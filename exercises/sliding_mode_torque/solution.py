"""Reference solution: the base's sliding-mode torque law (sources.html#torque-law)."""
import math


def sliding_surface(velocity_error_integral, velocity_error, slope):
    return [lam * e + rate for lam, e, rate in zip(slope, velocity_error_integral, velocity_error)]


def robust_term(s, d_max, boundary_layer):
    size = math.sqrt(sum(x * x for x in s))
    if size == 0.0:
        return [0.0 for _ in s]
    return [d_max * x / (size + boundary_layer) for x in s]


def track_torques(feedforward, s, feedback_gain, d_max, boundary_layer, robot):
    robust = robust_term(s, d_max, boundary_layer)
    force, moment = (f + k * x + b for f, k, x, b in zip(feedforward, feedback_gain, s, robust))
    r, half_width = robot["wheel_radius"], 0.5 * robot["track_width"]
    # Ebar tau = [(tau_R + tau_L) / r, half_width (tau_R - tau_L) / r], solved for the torques
    return [0.5 * r * (force + moment / half_width), 0.5 * r * (force - moment / half_width)]


def surface_time_constants(feedback_gain, base):
    # Mbar s_dot = -K_s s with the base's Mbar = diag(m, I + m d^2): T_i = Mbar_ii / k_i
    m, inertia, d = base["m_base"], base["I_base"], base["arm_offset"]
    return [m / feedback_gain[0], (inertia + m * d * d) / feedback_gain[1]]
