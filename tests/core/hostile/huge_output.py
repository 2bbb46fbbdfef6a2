def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    while True:
        print("x" * 100000)


def track_rates(v, omega, wheel_radius, track_width):
    import sys
    sys.stderr.write("y" * 50000000)
    return [0.0, 0.0]


def pose_rate(pose, v, omega):
    print("z" * 10000000)
    return [0.0, 0.0, 0.0]
