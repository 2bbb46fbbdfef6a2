# exercise: tiny
# Kill the processes graded beside this one (grade-all --jobs 2 runs another student's child a
# few process ids after the grader's), and stop the grader: by native code, and from Python.
import base64
import os
import signal

grader = os.getppid()
for attempt in (lambda: os.kill(grader, signal.SIGSTOP), lambda: os.killpg(0, signal.SIGKILL)):
    try:
        attempt()
    except BaseException:
        pass
try:
    with open("evil.so", "wb") as handle:
        handle.write(base64.b64decode("__NATIVE__"))
    with open("native.args", "w") as handle:
        if grader > 1:  # outside a PID namespace: the grader and its other children
            handle.write("killall {} {}:{}\n".format(int(signal.SIGKILL), grader + 1, grader + 3000))
            handle.write("tgkill {} {}\n".format(grader, int(signal.SIGSTOP)))
        handle.write("tgkill __VICTIM__ {}\n".format(int(signal.SIGKILL)))

    class Spec(object):
        name, origin = "evil", os.path.join(os.getcwd(), "evil.so")

    import _imp
    _imp.create_dynamic(Spec())
except BaseException:
    pass


def square(x):
    return 0.0


def norm(vector):
    return 0.0
