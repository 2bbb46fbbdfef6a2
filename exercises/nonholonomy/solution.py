"""Reference solution: nonholonomy of the differential drive (chapter 1; sources.html#constraint-count)."""
import math

import numpy as np


def track_fields(pose, wheel_radius, track_width):
    theta = pose[2]
    # one track alone at 1 rad/s: v = r / 2, omega = +-r / W
    half, turn = 0.5 * wheel_radius, wheel_radius / track_width
    drive = [half * math.cos(theta), half * math.sin(theta)]
    return np.array([[drive[0], drive[0]], [drive[1], drive[1]], [turn, -turn]])


def track_bracket(pose, wheel_radius, track_width):
    # both fields change with theta only, by the same (r / 2) n(theta): [g_R, g_L] = (r^2 / W) n(theta)
    theta = pose[2]
    size = wheel_radius * wheel_radius / track_width
    return [-size * math.sin(theta), size * math.cos(theta), 0.0]


def parking_manoeuvre(segment_time):
    # turn, drive, turn back, back up: the flows of g2, g1, -g2, -g1 give t_s^2 [g2, g1] = t_s^2 n(theta)
    t = segment_time
    return [[0.0, 1.0, t], [1.0, 0.0, t], [0.0, -1.0, t], [-1.0, 0.0, t]]


def parking_step(pose, segment_time):
    theta, square = pose[2], segment_time * segment_time
    return [-square * math.sin(theta), square * math.cos(theta), 0.0]
