"""The team-transport wing's exercises (weighted_distribution, consensus_step): each typical mistake, made in the
reference solution, scores partial marks, and the feedback of the checks it breaks names it.  (Full marks for the
solutions, zero for the starters, the sandbox, the trivial and the hostile submissions: test_grading.py,
test_trivial_submissions.py and test_sandbox.py cover every exercise.)"""
import pytest

from mmlab.grading import LocalStudent, load_exercise, run_checks


def _solution(name):
    with open(load_exercise(name).solution_path, encoding="utf-8") as handle:
        return handle.read()


def _graded(name, replacements):
    source = _solution(name)
    for old, new in replacements:
        assert source.count(old) == 1, old
        source = source.replace(old, new)
    exercise = load_exercise(name)
    results = run_checks(exercise.checks, LocalStudent(source))
    return sum(r.score for r in results), sum(r.points for r in results), {r.name: r for r in results}


def _check_names(name):
    return [c.name for c in load_exercise(name).checks]


def _named(name, start):
    """The one check of exercise ``name`` whose name starts with ``start``."""
    found = [n for n in _check_names(name) if n.startswith(start)]
    assert len(found) == 1, (start, found)
    return found[0]


WD = "weighted_distribution"
INVERSE = "return a_q.T.dot(np.linalg.inv(a_q.dot(grasp.T)))"
Q_INV = "q_inv = np.repeat(1.0 / np.asarray(weights, dtype=float), 2)"
BLOCK = "grasp[:, 2 * k:2 * k + 2] = [[1.0, 0.0], [0.0, 1.0], [-ry, rx]]"
ROTATION = "c, s = math.cos(phi_o), math.sin(phi_o)"
SQUEEZE = "forces = forces + internal_projector(grasp, weights).dot(raw)"
MOVING = "forces = weighted_pseudo_inverse(grasp, weights).dot(np.asarray(wrench, dtype=float))"

CS = "consensus_step"
SENT = "return history[max(len(history) - 1 - delay_steps, 0)]"
DEGREE = "degree = sum(weights)"
GUARD = "    if degree <= 0.0:\n        return [0.0, 0.0]  # hears no one: nothing to agree with\n"
ROWS = "for i, row in enumerate(adjacency):"
ACCELERATION = "acceleration = consensus_acceleration(own, heard, weights, gain)"
IN_DEGREE = "(sum(adjacency[i]) if i == j else 0.0)"

# (exercise, slip, replacements, {start of a check's name: words its feedback must hold}); every check named must
# fail, and the score must stay above zero.
CASES = [
    (WD, "eq. 72 as printed, without the inverse", [(INVERSE, "return a_q.T.dot(a_q.dot(grasp.T))")],
     {"weighted_pseudo_inverse: the lab's": "without the inverse: paper 2's eq. 72 as printed",
      "weighted_pseudo_inverse: A A_sharp = I": "A A_sharp must be the identity",
      "internal_projector: the lab's": "without the inverse",
      "distribute: the lab's": "without the inverse"}),
    (WD, "Q where Q^-1 belongs", [(Q_INV, "q_inv = np.repeat(np.asarray(weights, dtype=float), 2)")],
     {"weighted_pseudo_inverse: the lab's": "Q where Q^-1 belongs",
      "weighted_pseudo_inverse: A A_sharp = I": "not the least-effort distribution",
      "internal_projector: the lab's": "Q where Q^-1 belongs",
      "distribute: the lab's": "the heavier-weighted robot carries more",
      "prediction": "the heavier weight carries less"}),
    (WD, "the weights listed once (tile, not repeat)",
     [(Q_INV, "q_inv = np.tile(1.0 / np.asarray(weights, dtype=float), 2)")],
     {"weighted_pseudo_inverse: the lab's": "lists the weights once and repeats the list"}),
    (WD, "the moment row's sign", [(BLOCK, "grasp[:, 2 * k:2 * k + 2] = [[1.0, 0.0], [0.0, 1.0], [ry, -rx]]")],
     {"grasp_map": "Your moment row has the wrong sign",
      "distribute: the lab's": "the opposite moment"}),
    (WD, "the grasp points left in the payload's frame", [(ROTATION, "c, s = 1.0, 0.0")],
     {"grasp_map": "(a_k, b_k): the moment needs them in world axes",
      "distribute: the lab's": "the grasp points in the payload's frame"}),
    (WD, "the squeeze unprojected", [(SQUEEZE, "forces = forces + raw")],
     {"distribute: the lab's": "not projected",
      "prediction": "must not change it"}),
    (WD, "the naive distribution", [(MOVING, "forces = np.tile(np.asarray(wrench, dtype=float)[:2], len(points))")],
     {"distribute: the lab's": "the naive distribution",
      "prediction": "must not change it"}),
    (CS, "the neighbours' current velocities", [(SENT, "return history[-1]")],
     {"consensus_step: ": "CURRENT velocities"}),
    (CS, "divided by N", [(ACCELERATION, "acceleration = [gain * sum(w * (v[c] - own[c]) for v, w in zip(heard, "
                                         "weights)) / len(adjacency) for c in (0, 1)]")],
     {"consensus_step: ": "divided by N, the number of robots"}),
    (CS, "divided by the number of neighbours", [(DEGREE, "degree = float(len(weights))")],
     {"consensus_acceleration": "divides by the number of neighbours",
      "consensus_step: ": "divided by the number of neighbours"}),
    (CS, "the adjacency read by columns", [(ROWS, "for i, row in enumerate(zip(*adjacency)):")],
     {"consensus_step: ": "read by columns",
      "prediction": "robot 0 hears no one, so it keeps"}),
    (CS, "zeros before the history is long enough",
     [(SENT, "return history[len(history) - 1 - delay_steps] if len(history) > delay_steps else [0.0, 0.0]")],
     {"consensus_step: ": "zero velocities heard before the history",
      "prediction": "assumed they had heard zero before the first sample"}),
    (CS, "a robot that hears no one divided by zero", [(GUARD, "")],
     {"consensus_acceleration": "do not divide by d_i = 0",
      "consensus_step: ": "do not divide by d_i = 0",
      "prediction": "do not divide by d_i = 0"}),
    (CS, "the Laplacian's diagonal from the column sums",
     [(IN_DEGREE, "(sum(r[i] for r in adjacency) if i == j else 0.0)")],
     {"laplacian: paper 2's": "column sums",
      "laplacian: rows sum to zero": "row sums"}),
]


@pytest.mark.parametrize("name, slip, replacements, feedback", CASES, ids=["{}-{}".format(c[0], c[1]) for c in CASES])
def test_a_slip_scores_partial_marks_and_is_named(name, slip, replacements, feedback):
    score, total, results = _graded(name, replacements)
    assert 0 < score < total, (slip, score, total)
    for start, words in feedback.items():
        result = results[_named(name, start)]
        assert not result.passed, (slip, result.name)
        assert words in result.message, (slip, result.name, result.message)
