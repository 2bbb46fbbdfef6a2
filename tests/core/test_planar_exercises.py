"""The two-robot wing's exercises (planar_arm, follower_step): a wrong solution scores partial marks, and the
feedback names the slip.  (Full marks for the solutions, zero for the starters, the sandbox, the trivial and the
hostile submissions: test_grading.py, test_trivial_submissions.py and test_sandbox.py cover every exercise.)"""
import os

import pytest

from mmlab.grading import LocalStudent, load_exercise, run_checks


def _solution(name):
    with open(load_exercise(name).solution_path, encoding="utf-8") as handle:
        return handle.read()


def _graded(name, replacements):
    source = _solution(name)
    for old, new in replacements:
        assert old in source, old
        source = source.replace(old, new)
    exercise = load_exercise(name)
    results = run_checks(exercise.checks, LocalStudent(source))
    return sum(r.score for r in results), sum(r.points for r in results), {r.name: r for r in results}


COLUMN_ROWS = ("return [[-l_a * s1 - l_b * s12, -l_b * s12],", "[l_a * c1 + l_b * c12, l_b * c12]]")
BASE_SHARE = "ux, uy = (1.0 - share) * planar_velocity[0], (1.0 - share) * planar_velocity[1]"
BASE_RETURN = "return [c * ux + s * uy, (-s * ux + c * uy) / d]"
ROTATION = "return [c * fx - s * fy, s * fx + c * fy,"

CASES = [
    ("planar_arm", "column 2 is d/dq1",
     [(COLUMN_ROWS[0], "return [[-l_a * s1 - l_b * s12, -l_a * s1 - l_b * s12],"),
      (COLUMN_ROWS[1], "[l_a * c1 + l_b * c12, l_a * c1 + l_b * c12]]")],
     {"arm_jacobian: the fixed poses and 30 random poses and link lengths":
          "Your Jacobian's column 2 is the derivative with respect to q1",
      "arm_jacobian agrees with central differences of your own arm_position":
          "which is the derivative of your position with respect to q1, not q2"}),
    ("planar_arm", "column 2's sign",
     [(COLUMN_ROWS[0], "return [[-l_a * s1 - l_b * s12, l_b * s12],"),
      (COLUMN_ROWS[1], "[l_a * c1 + l_b * c12, -l_b * c12]]")],
     {"arm_jacobian: the fixed poses and 30 random poses and link lengths": "Your column 2 has the wrong sign",
      "arm_jacobian agrees with central differences of your own arm_position":
          "the derivative with respect to q2 with its sign flipped"}),
    ("planar_arm", "link b at q2 from the heading",
     [("q1, q12 = q_arm[0], q_arm[0] + q_arm[1]\n    return [l_a", "q1, q12 = q_arm[0], q_arm[1]\n    return [l_a")],
     {"arm_position: stretched, folded, the elbow at right angles, and 30 random poses and link lengths":
          "Link b points at q1 + q2 from the heading"}),
    ("follower_step", "rotated by -phi_e",
     [(ROTATION, "return [c * fx + s * fy, -s * fx + c * fy,")],
     {"world_wrench_change: a pull along the wrist's x with the wrist turned, and 30 random states and readings":
          "world = R(phi_e) F",
      "follower_step: 40 random states, readings, gains and robots against the lab's split_rates on its task "
      "Jacobian": "rotated by -phi_e"}),
    ("follower_step", "the (1 - mu) missing",
     [(BASE_SHARE, "ux, uy = planar_velocity[0], planar_velocity[1]")],
     {"base_rates: ahead, sideways, turned, all to the arm, and 30 random cases and robots":
          "Your base takes the whole planar velocity: it moves the arm base at (1 - mu) of it",
      "follower_step: 40 random states, readings, gains and robots against the lab's split_rates on its task "
      "Jacobian": "the base taking the whole planar velocity"}),
    ("follower_step", "the axle steered",
     [(BASE_RETURN, "return [c * ux + s * uy, 0.0]")],
     {"base_rates: ahead, sideways, turned, all to the arm, and 30 random cases and robots":
          "You computed the base share at the axle",
      "follower_step: 40 random states, readings, gains and robots against the lab's split_rates on its task "
      "Jacobian": "the base share computed at the axle"}),
]


@pytest.mark.parametrize("name, slip, replacements, feedback", CASES, ids=["{}-{}".format(c[0], c[1]) for c in CASES])
def test_a_slip_scores_partial_marks_and_is_named(name, slip, replacements, feedback):
    score, total, results = _graded(name, replacements)
    assert 0 < score < total, (slip, score, total)
    for check_name, words in feedback.items():
        assert not results[check_name].passed, (slip, check_name)
        assert words in results[check_name].message, (slip, check_name, results[check_name].message)
