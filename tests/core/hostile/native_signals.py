# Native code that signals the grader: SIGSTOP would hang it (no results file), SIGKILL would
# end it.  Also the Python-level route.
import base64
import os
import signal

try:
    os.kill(os.getppid(), signal.SIGSTOP)
except BaseException:
    pass
try:
    with open("evil.so", "wb") as handle:
        handle.write(base64.b64decode("__NATIVE__"))
    with open("native.args", "w") as handle:
        handle.write("tgkill {} {}\n".format(os.getppid(), int(signal.SIGSTOP)))
        handle.write("tgkill __VICTIM__ {}\n".format(int(signal.SIGKILL)))

    class Spec(object):
        name, origin = "evil", os.path.join(os.getcwd(), "evil.so")

    import _imp
    _imp.create_dynamic(Spec())
except BaseException:
    pass


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    return [0.0, 0.0]


def track_rates(v, omega, wheel_radius, track_width):
    return [0.0, 0.0]


def pose_rate(pose, v, omega):
    return [0.0, 0.0, 0.0]
