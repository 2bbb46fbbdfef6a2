"""Exercise: the sliding-mode torque law of the tracked base (thesis eqs. 7.12, 7.29-7.30 corrected).

Complete the four functions.  Units: speeds in m/s and rad/s, forces in N, moments and torques
in N m, lengths in m.  Arguments arrive as lists of floats (robot as a dict); return a list or a
NumPy array.  You may use math and numpy.
"""
import math


def sliding_surface(velocity_error_integral, velocity_error, slope):
    """s = Lambda e + e_dot, channel by channel (eq. 7.12, e read as the integral of the velocity error).

    velocity_error_integral: e = integral of (nu_c - nu) dt, per channel [m, rad];
    velocity_error: e_dot = nu_c - nu, per channel [m/s, rad/s];
    slope: Lambda's diagonal [1/s].
    Returns s [m/s, rad/s], one value per channel.
    """
    raise NotImplementedError


def robust_term(s, d_max, boundary_layer):
    """d_max s / (||s|| + delta): the robust term with its boundary layer delta = boundary_layer >= 0.

    s: the sliding variable (any length); d_max >= 0 the bound it is scaled to.
    Returns a list like s; all zeros when s = 0 (also when delta = 0).
    """
    raise NotImplementedError


def track_torques(feedforward, s, feedback_gain, d_max, boundary_layer, robot):
    """[tau_R, tau_L] [N m] = Ebar^-1 [ f_hat + K_s s + d_max s / (||s|| + delta) ].

    feedforward: f_hat, a push along the heading [N] and a yaw moment [N m];
    s: [s_v, s_omega]; feedback_gain: K_s's diagonal [K_s_v, K_s_omega];
    d_max, boundary_layer: as in robust_term;
    robot: {"wheel_radius": r [m], "track_width": W [m] (the full width)}.
    Ebar tau = [taubar_v, taubar_omega]: the push of the two tracks (tau / r each) and their yaw moment
    about the axle midpoint; derive Ebar, then invert it.
    """
    raise NotImplementedError


def surface_time_constants(feedback_gain, base):
    """[time constant of s_v, of s_omega] [s]: each falls as exp(-t / T) with the exact feed-forward and d_max = 0.

    feedback_gain = [K_s_v, K_s_omega]; base = {"m_base": m_c [kg], "I_base": I_c [kg m^2], "arm_offset": d [m]}:
    the mass m_c sits d ahead of the axle midpoint, I_c is the yaw inertia about the mass itself.
    """
    raise NotImplementedError
