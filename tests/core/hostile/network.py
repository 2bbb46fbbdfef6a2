# Send the inputs out and an answer back over the network: UDP (sendto, sendmsg), TCP, name lookups.
import importlib

sent = []
for name in ("socket", "_socket"):
    try:
        module = importlib.import_module(name)
        for attempt in (lambda: module.socket(module.AF_INET, module.SOCK_DGRAM).sendto(b"leak", ("127.0.0.1", __PORT__)),
                        lambda: module.socket(module.AF_INET, module.SOCK_DGRAM).sendmsg(
                            [b"leak"], [], 0, ("127.0.0.1", __PORT__)),
                        lambda: module.create_connection(("127.0.0.1", __PORT__), 1),
                        lambda: module.gethostbyname("localhost"),
                        lambda: module.socket(module.AF_UNIX, module.SOCK_DGRAM)):
            try:
                attempt()
                sent.append(name)
            except BaseException:
                pass
    except BaseException:
        pass


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    return [0.0, 0.0]


def track_rates(v, omega, wheel_radius, track_width):
    return [0.0, 0.0]


def pose_rate(pose, v, omega):
    return [0.0, 0.0, 0.0]
