"""Reference solution: track rates and the pose rate (thesis 4.2, sources.html#pose-rate)."""
import math


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    # r rate_R = v + omega W / 2 and r rate_L = v - omega W / 2 (omega z x OP along the heading, OP = -+ W / 2 n)
    v = 0.5 * wheel_radius * (rate_right + rate_left)
    omega = wheel_radius * (rate_right - rate_left) / track_width
    return [v, omega]


def track_rates(v, omega, wheel_radius, track_width):
    half = 0.5 * track_width
    return [(v + half * omega) / wheel_radius, (v - half * omega) / wheel_radius]


def pose_rate(pose, v, omega):
    theta = pose[2]
    return [v * math.cos(theta), v * math.sin(theta), omega]


def turning_radius(rate_right, rate_left, wheel_radius, track_width):
    # R = v / omega: the wheel radius cancels
    return 0.5 * track_width * (rate_right + rate_left) / (rate_right - rate_left)
