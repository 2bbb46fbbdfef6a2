"""Reference solution: manipulability and singularities of the arm (sources.html#manipulability)."""
import math


def _reach(joint_angles, link_lengths):
    _, q2, q3 = joint_angles
    _, l2, l3 = link_lengths
    return l2 * math.cos(q2) + l3 * math.cos(q2 + q3)


def manipulability(joint_angles, link_lengths):
    _, l2, l3 = link_lengths
    return abs(l2 * l3 * math.sin(joint_angles[2]) * _reach(joint_angles, link_lengths))


def singularity(joint_angles, link_lengths, tolerance):
    _, l2, l3 = link_lengths
    elbow = abs(math.sin(joint_angles[2])) <= tolerance
    shoulder = abs(_reach(joint_angles, link_lengths)) <= tolerance * (l2 + l3)
    if elbow and shoulder:
        return "both"
    if elbow:
        return "elbow"
    return "shoulder" if shoulder else "none"


def max_manipulability(link_lengths):
    # At the best q2 the reach is |l2 + l3 exp(i q3)|, so w^2 = (l2 l3)^2 (1 - c^2)(a + b c) with c = cos q3,
    # a = l2^2 + l3^2 and b = 2 l2 l3.  d/dc = 0 gives 3 b c^2 + 2 a c - b = 0; its root in (-1, 1),
    # written without cancellation:
    _, l2, l3 = link_lengths
    a, b = l2 * l2 + l3 * l3, 2.0 * l2 * l3
    c = b / (a + math.sqrt(a * a + 3.0 * b * b))
    q3 = math.acos(c)
    # the reach l2 cos q2 + l3 cos(q2 + q3) is the real part of exp(i q2) (l2 + l3 exp(i q3)): it is longest
    # when q2 cancels the argument of l2 + l3 exp(i q3)
    q2 = -math.atan2(l3 * math.sin(q3), l2 + l3 * math.cos(q3))
    return [manipulability([0.0, q2, q3], link_lengths), q2, q3]
