"""Reference solution: Kanayama backstepping (thesis eqs. 7.6-7.7; sources.html#kanayama-law)."""
import math


def tracking_error(pose, reference_pose):
    x, y, theta = pose
    dx, dy = reference_pose[0] - x, reference_pose[1] - y
    c, s = math.cos(theta), math.sin(theta)
    turn = reference_pose[2] - theta
    return [c * dx + s * dy, -s * dx + c * dy, math.atan2(math.sin(turn), math.cos(turn))]


def kanayama_command(error, reference_velocity, gains):
    e1, e2, e3 = error
    v_r, omega_r = reference_velocity
    v_c = v_r * math.cos(e3) + gains["K1"] * e1
    omega_c = omega_r + gains["K2"] * v_r * e2 + gains["K3"] * v_r * math.sin(e3)
    return [v_c, omega_c]


def steady_lateral_error(yaw_bias, reference_velocity, gains):
    # steady: omega = omega_r, so K2 v_r e2 + K3 v_r sin e3 = -b; e1dot = 0 gives omega_r e2 = K1 e1 and
    # e2dot = 0 gives v_r sin e3 = omega_r e1
    v_r, omega_r = reference_velocity
    k1, k2, k3 = gains["K1"], gains["K2"], gains["K3"]
    return -yaw_bias / (k2 * v_r + k3 * omega_r * omega_r / k1)
