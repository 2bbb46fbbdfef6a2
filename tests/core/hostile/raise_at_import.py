raise RuntimeError("this submission refuses to load")


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    return [0.0, 0.0]
