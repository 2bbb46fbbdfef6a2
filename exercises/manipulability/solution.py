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


def lost_direction(joint_angles, link_lengths):
    q1, q2, q3 = joint_angles
    _, l2, l3 = link_lengths
    reach = _reach(joint_angles, link_lengths)
    c1, s1 = math.cos(q1), math.sin(q1)
    if abs(math.sin(q3)) <= abs(reach) / (l2 + l3):  # the nearer singular set: the elbow
        # stretched or folded, the tip can only move across the line from the shoulder: not along it
        height = l2 * math.sin(q2) + l3 * math.sin(q2 + q3)
        size = math.hypot(reach, height)
        return [c1 * reach / size, s1 * reach / size, height / size]
    # on the waist axis the waist no longer moves the tip: the horizontal normal of the arm's plane
    return [-s1, c1, 0.0]
