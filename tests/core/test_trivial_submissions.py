"""Trivial submissions earn nothing: a check pays only for a correct answer.

For every exercise (found with list_exercises, so a new one is covered without editing this file) the
test builds submissions from the exercise's FUNCTIONS and the starter's signatures in which every
function is trivial: it returns zeros, ones or an identity matrix of the shape the reference solution
returns on the same call, the number 1.0 or 0.0, None, an empty list, one of its arguments, or the
first answer it gave (forever).  Graded with LocalStudent and run_checks, each must score 0.

"Mixed" submissions are the reference solution with one function made trivial: each must score below
full marks, and no check that calls the trivial function may pay (a check that calls a function must
judge what it returns).  SHORTCUTS holds exercise-specific wrong answers found in review (a function
that returns the value one check looks for); they are held to the same two rules.

Checks that compare a student's functions only with each other (a Jacobian with the differences of the
student's own position, a matrix with itself at another place, a loop with the student's own share)
fail this test unless they also hold the answers against the lab's reference.
"""
import inspect

import pytest

from mmlab.grading import LocalStudent, load_exercise, run_checks
from mmlab.grading.exercise import list_exercises
from mmlab.grading.student import load_source

EXERCISES = list_exercises()

# The runtime of a trivial submission: it loads the reference solution into a namespace of its own (so
# that the solution's functions call each other, never the trivial ones) and shapes its answers on the
# solution's.  The source is read from the exercise's solution.py when the test builds the submission.
PRELUDE = '''
import copy as _copy

import numpy as _np

_SOLUTION = {}
exec(compile(_SOLUTION_SOURCE, "solution.py", "exec"), _SOLUTION)
_FIRST = {}


def _like(value, fill):
    """value with every number replaced by fill (arrays keep their shape, lists their lengths)."""
    if isinstance(value, bool) or isinstance(value, _np.bool_):
        return bool(fill)
    if isinstance(value, (int, float, _np.generic)):
        return fill
    if isinstance(value, _np.ndarray):
        return _np.full(value.shape, fill, dtype=float)
    if isinstance(value, (list, tuple)):
        return [_like(item, fill) for item in value]
    if isinstance(value, dict):
        return dict((key, _like(item, fill)) for key, item in value.items())
    if isinstance(value, str):
        return ""
    return None


def _eye(value):
    """An identity matrix for a square matrix (array or nested list), else zeros of value's shape."""
    try:
        array = _np.array(value, dtype=float)
    except (TypeError, ValueError):
        return _like(value, 0.0)
    if array.ndim == 2 and array.shape[0] == array.shape[1]:
        return _np.eye(array.shape[0])
    return _like(value, 0.0)


def _answer(kind, name, args):
    if kind == "none":
        return None
    if kind == "empty":
        return []
    if kind == "one":
        return 1.0
    if kind == "zero":
        return 0.0
    if kind.startswith("arg"):
        return args[min(int(kind[3:]), len(args) - 1)]
    if kind == "right":
        return _SOLUTION[name](*args)
    if kind == "first":
        if name not in _FIRST:
            _FIRST[name] = _SOLUTION[name](*_copy.deepcopy(args))
        return _copy.deepcopy(_FIRST[name])
    want = _SOLUTION[name](*_copy.deepcopy(args))
    if kind == "zeros":
        return _like(want, 0.0)
    if kind == "ones":
        return _like(want, 1.0)
    if kind == "eye":
        return _eye(want)
    raise ValueError(kind)
'''

# kind: what the function returns.
KINDS = {
    "zeros": "zeros of the shape the reference solution returns on the same call",
    "ones": "ones of the solution's shape (a constant)",
    "eye": "an identity matrix where the solution returns a square matrix, else zeros",
    "one": "the number 1.0",
    "zero": "the number 0.0",
    "none": "None",
    "empty": "an empty list",
    "first": "the solution's answer to the first call, for every call (a constant)",
}


# Wrong answers that know one check's target, found in review: exercise -> {function: (what, source)}.
# The source replaces the function's trivial definition and may use the prelude's names (_np, _SOLUTION ...).
# Most are "copied" answers: the part a statement or the printed thesis gives, where the exercise asks for a
# formula to be derived (the review of the exercises: passing must show more than careful copying).
SHORTCUTS = {
    "cmac_basics": {
        "update_rows": ("the fixed point xi_j s / (decay ||s||) that the persistent-s check names", """
def update_rows(rows, basis, s, learning_rate, decay):
    s = _np.asarray(s, dtype=float)
    return _np.asarray(basis, dtype=float)[:, _np.newaxis] * s / (decay * _np.linalg.norm(s))
"""),
        "spline_field": ("the bump h^2 (1 - h)^2 copied without working out its constant", """
def spline_field(fractions):
    h = _np.asarray(fractions, dtype=float)
    return _np.prod(h * h * (1.0 - h) ** 2, axis=0)
"""),
    },
    "track_rates": {
        "body_velocity": ("the given surface speeds [r rate_R, r rate_L] instead of (v, omega)", """
def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    return [wheel_radius * rate_right, wheel_radius * rate_left]
"""),
    },
    "arm_kinematics": {
        "arm_jacobian": ("the printed eq. 4.22, l2 s2 - l3 s23 in the second column", """
def arm_jacobian(joint_angles, link_lengths):
    q1, q2, q3 = joint_angles
    _, l2, l3 = link_lengths
    c1, s1 = _np.cos(q1), _np.sin(q1)
    reach = l2 * _np.cos(q2) + l3 * _np.cos(q2 + q3)
    printed = l2 * _np.sin(q2) - l3 * _np.sin(q2 + q3)
    return [[-s1 * reach, -c1 * printed, -c1 * l3 * _np.sin(q2 + q3)],
            [c1 * reach, -s1 * printed, -s1 * l3 * _np.sin(q2 + q3)],
            [0.0, reach, l3 * _np.cos(q2 + q3)]]
"""),
    },
    "manipulability": {
        "manipulability": ("the thesis's printed determinant, cos q3 for sin q3", """
def manipulability(joint_angles, link_lengths):
    _, q2, q3 = joint_angles
    _, l2, l3 = link_lengths
    return abs(l2 * l3 * _np.cos(q3) * (l2 * _np.cos(q2) + l3 * _np.cos(q2 + q3)))
"""),
    },
    "mm_kinematics": {
        "task_jacobian": ("J_v's x column for v: S not derived, v read as xdot", """
def task_jacobian(q, geometry):
    return _np.asarray(_SOLUTION["ee_jacobian"](q, geometry))[:, [0, 2, 3, 4, 5]]
"""),
    },
    "manipulability_split": {
        "base_rates": ("the given mount-point map applied instead of inverted", """
def base_rates(theta, planar_velocity, share, arm_offset):
    c, s = _np.cos(theta), _np.sin(theta)
    ux, uy = (1.0 - share) * planar_velocity[0], (1.0 - share) * planar_velocity[1]
    return [c * ux - arm_offset * s * uy, s * ux + arm_offset * c * uy]
"""),
    },
    "reduced_mass_matrix": {
        "mass_matrix": ("the given J_1 for every mass: J_2 and J_3 not derived", """
def mass_matrix(q, params):
    p = params
    mount = _SOLUTION["_point_jacobians"](q, p)[0]
    m = (p["m_base"] + p["m1"] + p["m2"] + p["m3"]) * mount.T @ mount
    m[2:, 2:] += _np.asarray(_SOLUTION["mass_matrix"]([0.0] * 6, dict(p, m_base=0.0, m1=0.0, m2=0.0, m3=0.0)))[2:, 2:]
    return m
"""),
    },
    "kanayama_circle": {
        "tracking_error": ("the given world-frame difference, not turned into the robot frame", """
def tracking_error(pose, reference_pose):
    turn = reference_pose[2] - pose[2]
    return [reference_pose[0] - pose[0], reference_pose[1] - pose[1], _np.arctan2(_np.sin(turn), _np.cos(turn))]
"""),
    },
    "sliding_mode_torque": {
        "track_torques": ("Ebar applied, as the statement describes it, instead of its inverse", """
def track_torques(feedforward, s, feedback_gain, d_max, boundary_layer, robot):
    robust = _SOLUTION["robust_term"](s, d_max, boundary_layer)
    a, b = (f + k * x + q for f, k, x, q in zip(feedforward, feedback_gain, s, robust))
    r, half = robot["wheel_radius"], 0.5 * robot["track_width"]
    return [(a + b) / r, half * (a - b) / r]
"""),
    },
    "nonholonomy": {
        "track_bracket": ("chapter 1's [g1, g2] = (sin theta, -cos theta, 0) for the track fields' bracket", """
def track_bracket(pose, wheel_radius, track_width):
    return [_np.sin(pose[2]), -_np.cos(pose[2]), 0.0]
"""),
        "parking_manoeuvre": ("chapter 1's order, forward, turn, back, turn back: a step to the right", """
def parking_manoeuvre(segment_time):
    t = segment_time
    return [[1.0, 0.0, t], [0.0, 1.0, t], [-1.0, 0.0, t], [0.0, -1.0, t]]
"""),
    },
    "constraint_force": {
        "axle_force": ("m v omega, the answer with the mass on the axle, for every base", """
def axle_force(nu, tau, params):
    return params["m_base"] * nu[0] * nu[1]
"""),
    },
    "damped_pseudo_inverse": {
        "damped_pseudo_inverse": ("the undamped Moore-Penrose inverse of chapter 3", """
def damped_pseudo_inverse(jacobian, damping):
    return _np.linalg.pinv(_np.asarray(jacobian, dtype=float))
"""),
        "null_space_projector": ("chapter 3's undamped projector I - J^+ J whatever the damping", """
def null_space_projector(jacobian, damping):
    jac = _np.asarray(jacobian, dtype=float)
    return _np.eye(jac.shape[1]) - _np.linalg.pinv(jac).dot(jac)
"""),
    },
    "planar_arm": {
        "arm_jacobian": ("column 2 with its sign flipped", """
def arm_jacobian(q_arm, l_a, l_b):
    jac = _np.array(_SOLUTION["arm_jacobian"](q_arm, l_a, l_b))
    jac[:, 1] = -jac[:, 1]
    return jac
"""),
        "best_posture": ("the stretched arm, where the reach (not w) is largest", """
def best_posture(l_a, l_b):
    return [0.0, l_a * l_b]
"""),
    },
    "follower_step": {
        "world_wrench_change": ("the change rotated by -phi_e, as wrench_in_wrist_frame does (world to wrist)", """
def world_wrench_change(q, reading, reading0):
    return _SOLUTION["world_wrench_change"]([q[0], q[1], -q[2], -q[3], -q[4]], reading, reading0)
"""),
        "follower_step": ("the base given the whole planar velocity: the (1 - mu) missing", """
def follower_step(q, reading, reading0, gains, robot):
    change = _SOLUTION["world_wrench_change"](q, reading, reading0)
    twist = _np.array([gains["K_F"] * change[0], gains["K_F"] * change[1], gains["K_M"] * change[2]])
    base = _np.array(_SOLUTION["base_rates"](q, twist[:2], 0.0, robot))
    jac = _SOLUTION["_task_jacobian"](q, robot)
    arm_jac, damping = jac[:, 2:], gains["damping"]
    arm = _np.linalg.solve(arm_jac.T.dot(arm_jac) + damping * damping * _np.eye(2),
                           arm_jac.T.dot(twist - jac[:, :2].dot(base)))
    return _np.concatenate((base, arm))
"""),
    },
    "weighted_distribution": {
        "weighted_pseudo_inverse": ("paper 2's eq. 72 as printed, without the inverse", """
def weighted_pseudo_inverse(grasp, weights):
    a_q = _np.asarray(grasp, dtype=float) * _np.repeat(1.0 / _np.asarray(weights, dtype=float), 2)
    return a_q.T.dot(a_q.dot(_np.asarray(grasp, dtype=float).T))
"""),
        "internal_projector": ("the unweighted I - A^+ A, which also gives A P = 0, P P = P and trace 2N - 3", """
def internal_projector(grasp, weights):
    grasp = _np.asarray(grasp, dtype=float)
    return _np.eye(grasp.shape[1]) - _np.linalg.pinv(grasp).dot(grasp)
"""),
        "distribute": ("the naive distribution: every robot the whole force, the squeeze added", """
def distribute(wrench, phi_o, points, weights, squeeze):
    exact = _np.asarray(_SOLUTION["distribute"](wrench, phi_o, points, weights, squeeze))
    moving = _np.asarray(_SOLUTION["distribute"](wrench, phi_o, points, weights, 0.0))
    return exact - moving + _np.asarray(wrench, dtype=float)[:2]
"""),
    },
    "consensus_step": {
        "laplacian": ("the normalized I - D^-1 A, whose rows also sum to zero", """
def laplacian(adjacency):
    a = _np.asarray(adjacency, dtype=float)
    degrees = a.sum(axis=1)
    out = _np.eye(len(a)) - a / _np.where(degrees > 0.0, degrees, 1.0)[:, None]
    out[degrees == 0.0] = 0.0
    return out
"""),
        "consensus_step": ("zeros heard before the history reaches back the delay", """
def consensus_step(velocities_history, adjacency, delay_steps, gain, dt):
    padded = [[[0.0, 0.0]] * (delay_steps + 1) + list(samples) for samples in velocities_history]
    return _SOLUTION["consensus_step"](padded, adjacency, delay_steps, gain, dt)
"""),
    },
    "rls_update": {
        "rls_update": ("the estimate and the covariance handed back unchanged: inside the box, nothing learned", """
def rls_update(estimate, covariance, regressor, measured, dt, forgetting, nu, cap, lower, upper):
    return list(estimate), [list(row) for row in covariance]
"""),
    },
}


class RecordingStudent(LocalStudent):
    """A LocalStudent that notes which of the student's functions each check called."""

    def __init__(self, source):
        LocalStudent.__init__(self, source)
        self.calls, self.current = {}, None

    def _begin_check(self, check):
        self.current = check.name
        self.calls[check.name] = set()

    def _call(self, name, args, kwargs):
        self.calls[self.current].add(name)
        return LocalStudent._call(self, name, args, kwargs)


def _read(path):
    with open(path, encoding="utf-8") as handle:
        return handle.read()


def _signatures(exercise):
    """{function: [parameter names]} for the exercise's FUNCTIONS, from its starter."""
    starter = load_source(exercise.starter, "starter.py")
    found = {}
    for name in exercise.functions:
        function = getattr(starter, name, None)
        assert callable(function), "{}: the starter has no function {} (FUNCTIONS names it)".format(
            exercise.name, name)
        found[name] = list(inspect.signature(function).parameters)
    return found


def _argument_kinds(signatures):
    """arg0, arg1, ...: return the k-th argument (the last one when a function has fewer)."""
    return ["arg{}".format(k) for k in range(max(len(p) for p in signatures.values()))]


def _submission(exercise, kinds, replaced=None):
    """Source of a submission whose function NAME returns what kinds[NAME] says (see _answer);
    replaced: {NAME: source} defines those functions so instead."""
    replaced = replaced or {}
    lines = ["_SOLUTION_SOURCE = {!r}".format(_read(exercise.solution_path)), PRELUDE]
    for name, parameters in _signatures(exercise).items():
        listed = ", ".join(parameters)
        if name in replaced:
            lines.append(replaced[name])
        else:
            lines.append("\ndef {}({}):\n    return _answer({!r}, {!r}, [{}])\n".format(
                name, listed, kinds[name], name, listed))
    return "\n".join(lines)


def _grade(exercise, kinds, replaced=None):
    student = RecordingStudent(_submission(exercise, kinds, replaced))
    results = run_checks(exercise.checks, student)
    return sum(r.score for r in results), sum(r.points for r in results), results, student.calls


def _describe(kind):
    return KINDS.get(kind, "argument {}".format(kind[3:]))


def _assert_costs_points(name, function, what, score, total, results, calls):
    """The submission's one wrong function: at least one check calls it, and no check that does pays."""
    callers = [r for r in results if function in calls[r.name]]
    assert callers, "{}: no check calls {}".format(name, function)
    paid = [(r.name, r.score) for r in callers if r.score]
    assert not paid, "{}: with {} returning {}, checks that call it still paid (score {:g}/{:g}): {}".format(
        name, function, what, score, total, paid)
    assert score < total


def _paid(results):
    return [(r.name, r.score) for r in results if r.score]


def _all_trivial_cases():
    cases = []
    for name in EXERCISES:
        signatures = _signatures(load_exercise(name))
        for kind in list(KINDS) + _argument_kinds(signatures):
            cases.append(pytest.param(name, kind, id="{}-{}".format(name, kind)))
    return cases


def _mixed_cases():
    cases = []
    for name in EXERCISES:
        signatures = _signatures(load_exercise(name))
        for function, parameters in signatures.items():
            for kind in list(KINDS) + ["arg{}".format(k) for k in range(len(parameters))]:
                cases.append(pytest.param(name, function, kind, id="{}-{}-{}".format(name, function, kind)))
    return cases


def _shortcut_cases():
    return [pytest.param(name, function, id="{}-{}".format(name, function))
            for name in EXERCISES for function in sorted(SHORTCUTS.get(name, {}))]


def test_the_wrapped_solution_scores_full_marks():
    """The scaffolding itself: with every function answering as the solution, every exercise scores full."""
    for name in EXERCISES:
        exercise = load_exercise(name)
        score, total, results, _ = _grade(exercise, {f: "right" for f in exercise.functions})
        assert score == total > 0, (name, [(r.name, r.message) for r in results if not r.passed])


@pytest.mark.parametrize("name, kind", _all_trivial_cases())
def test_an_all_trivial_submission_scores_zero(name, kind):
    exercise = load_exercise(name)
    score, total, results, _ = _grade(exercise, {f: kind for f in exercise.functions})
    assert score == 0, "{}: every function returning {} scored {:g}/{:g}; paid: {}".format(
        name, _describe(kind), score, total, _paid(results))


@pytest.mark.parametrize("name, function, kind", _mixed_cases())
def test_one_trivial_function_costs_points(name, function, kind):
    """The solution with one function trivial: below full marks, and no check that calls that function pays."""
    exercise = load_exercise(name)
    kinds = {f: "right" for f in exercise.functions}
    kinds[function] = kind
    score, total, results, calls = _grade(exercise, kinds)
    _assert_costs_points(name, function, _describe(kind), score, total, results, calls)


@pytest.mark.parametrize("name, function", _shortcut_cases())
def test_a_shortcut_earns_nothing(name, function):
    """A known shortcut scores 0 among trivial functions, and costs its checks among correct ones."""
    exercise = load_exercise(name)
    what, source = SHORTCUTS[name][function]
    score, total, results, _ = _grade(exercise, {f: "zeros" for f in exercise.functions}, {function: source})
    assert score == 0, "{}: {} returning {} (the others zeros) scored {:g}/{:g}; paid: {}".format(
        name, function, what, score, total, _paid(results))
    score, total, results, calls = _grade(exercise, {f: "right" for f in exercise.functions}, {function: source})
    _assert_costs_points(name, function, what, score, total, results, calls)
