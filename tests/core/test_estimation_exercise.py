"""The teleoperation wing's exercise rls_update: each typical mistake, made in the reference solution, scores partial
marks, fails exactly the checks that judge what it breaks, and the feedback of each names it.  (Full marks for the
solution, zero for the starter, the sandbox, the trivial and the hostile submissions: test_grading.py,
test_trivial_submissions.py and test_sandbox.py cover every exercise.)"""
import pytest

from mmlab.grading import LocalStudent, load_exercise, run_checks

NAME = "rls_update"
RATE = "rate = _projected(theta, -gain * error / norm, gamma, lower, upper)   # with the old Gamma"
CAP = "if np.linalg.eigvalsh(gamma)[-1] <= cap:"
NORM = "norm = 1.0 + nu * phi.dot(gain)"
FORCE = "theta[j] * velocity[j] + theta[2 + j] * position[j] + theta[4 + j]"
CLIP = "new_theta = np.minimum(np.maximum(theta + dt * rate, lower), upper)"


def _graded(replacements):
    exercise = load_exercise(NAME)
    with open(exercise.solution_path, encoding="utf-8") as handle:
        source = handle.read()
    for old, new in replacements:
        assert source.count(old) == 1, old
        source = source.replace(old, new)
    results = run_checks(exercise.checks, LocalStudent(source))
    return sum(r.score for r in results), sum(r.points for r in results), {r.name: r for r in results}


def _named(start):
    found = [c.name for c in load_exercise(NAME).checks if c.name.startswith(start)]
    assert len(found) == 1, (start, found)
    return found[0]


COVARIANCE, ESTIMATE, CAP_CHECK = "rls_update: the covariance step", "rls_update: the estimate step", "rls_update: the cap"
DIAGONAL, METRIC = "rls_update: on a face with a diagonal", "rls_update: on faces with a non-diagonal"
RUN, HELD, FORCE_CHECK = "a run:", "prediction: a contact held", "environment_force"
SIGN_WORDS = "paper 2's eq. 33 prints + Gamma phi eps / n"

# (slip, replacements, {start of a check's name: words its feedback must hold}): exactly the checks named fail.
CASES = [
    ("the printed + sign of eq. 33", [(RATE, RATE.replace("-gain", "gain"))],
     {ESTIMATE: "Your estimate moves with +Gamma phi eps / n", DIAGONAL: SIGN_WORDS, METRIC: SIGN_WORDS,
      RUN: "It ended farther from them than it started: " + SIGN_WORDS, HELD: SIGN_WORDS}),
    ("the forgetting with the wrong sign", [("forgetting * gamma - np.outer", "-forgetting * gamma - np.outer")],
     {COVARIANCE: "forgets with the wrong sign", CAP_CHECK: "forgets with the wrong sign"}),
    ("the cap ignored", [(CAP, "if True:")], {CAP_CHECK: "moves although lambda_max(Gamma) is above the cap"}),
    ("the cap on the largest diagonal entry", [(CAP, "if np.max(np.diag(gamma)) <= cap:")],
     {CAP_CHECK: "compares Gamma's largest DIAGONAL entry"}),
    ("the cap tested after the step",
     [(CAP, "if np.linalg.eigvalsh(gamma + dt * (forgetting * gamma - np.outer(gain, gain) / norm))[-1] <= cap:")],
     {CAP_CHECK: "tests the covariance AFTER the step"}),
    ("the projection by plain clipping",
     [(RATE, "rate = -gain * error / norm\n    rate[_outward(theta, rate, lower, upper)] = 0.0")],
     {METRIC: "plain clipping"}),
    ("no projection, only the final clip", [(RATE, "rate = -gain * error / norm")], {METRIC: "plain clipping"}),
    ("the active set not grown", [("active = sorted(active + grown)", "break")],
     {METRIC: "removes only the faces active at first"}),
    ("the normalisation forgotten", [(NORM, "norm = 1.0")],
     {COVARIANCE: "leaves out the normalisation", ESTIMATE: "leaves out the normalisation",
      CAP_CHECK: "leaves out the normalisation", DIAGONAL: "leaves out the normalisation",
      METRIC: "leaves out the normalisation", RUN: "your estimate is", HELD: "your K x + C"}),
    ("nu left out of the normalisation", [(NORM, "norm = 1.0 + phi.dot(gain)")],
     {COVARIANCE: "Your n is 1 + phi^T Gamma phi", ESTIMATE: "Your n is 1 + phi^T Gamma phi",
      CAP_CHECK: "Your n is 1 + phi^T Gamma phi", DIAGONAL: "Your n is 1 + phi^T Gamma phi",
      METRIC: "Your n is 1 + phi^T Gamma phi", RUN: "your estimate is", HELD: "your K x + C"}),
    ("the estimate moved with the new Gamma",
     [(RATE, "later = gamma + dt * (forgetting * gamma - np.outer(gain, gain) / norm) if "
             "np.linalg.eigvalsh(gamma)[-1] <= cap else gamma\n"
             "    rate = _projected(theta, -later.dot(phi) * error / norm, later, lower, upper)")],
     {ESTIMATE: "covariance AFTER its update", DIAGONAL: "covariance AFTER its update",
      METRIC: "covariance AFTER its update"}),
    ("the final clip forgotten", [(CLIP, "new_theta = theta + dt * rate")], {ESTIMATE: "Your estimate leaves the box"}),
    ("theta read axis by axis", [(FORCE, "theta[3 * j] * velocity[j] + theta[3 * j + 1] * position[j] + theta[3 * j + 2]")],
     {FORCE_CHECK: "the paper's order is [B1, B2, K1, K2, C1, C2]"}),
    ("the force on the payload", [(FORCE, "-(" + FORCE + ")")], {FORCE_CHECK: "Your force has the wrong sign"}),
    ("B and K swapped", [(FORCE, "theta[j] * position[j] + theta[2 + j] * velocity[j] + theta[4 + j]")],
     {FORCE_CHECK: "multiplies B by the displacement"}),
]


@pytest.mark.parametrize("slip, replacements, feedback", CASES, ids=[c[0] for c in CASES])
def test_a_slip_scores_partial_marks_fails_its_checks_and_is_named(slip, replacements, feedback):
    score, total, results = _graded(replacements)
    assert 0 < score < total, (slip, score, total)
    failed = sorted(name for name, result in results.items() if not result.passed)
    assert failed == sorted(_named(start) for start in feedback), (slip, failed)
    for start, words in feedback.items():
        result = results[_named(start)]
        assert words in result.message, (slip, result.name, result.message)
        if start not in (RUN, HELD):
            assert "fits more than one known slip" not in result.message, (slip, result.name, result.message)


def test_plain_clipping_keeps_every_point_but_the_non_diagonal_faces():
    """The brief's partial marks: clipping keeps the box (the runs pass) and loses the 2 points of eq. 27's metric."""
    score, total, results = _graded([(RATE, "rate = -gain * error / norm\n    rate[_outward(theta, rate, lower, "
                                             "upper)] = 0.0")])
    assert total - score == results[_named(METRIC)].points == 2.0, (score, total)
