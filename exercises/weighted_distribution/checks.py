"""Checks of the exercise "the weighted pseudo-inverse and its null space" against mmlab.control.team_transport
(grasp_map, weighted_pseudo_inverse, internal_projector, squeeze_forces, distribute)."""
import math

import numpy as np

from mmlab.control import team_transport as tt
from mmlab.grading import CheckFailed, Named, as_array, call_text, check, expect, expect_close

TITLE = "The weighted pseudo-inverse and its null space: sharing a payload wrench among N robots"
FUNCTIONS = ("grasp_map", "weighted_pseudo_inverse", "internal_projector", "distribute")

PI = math.pi
WRENCH_ROWS = ("F_x", "F_y", "M_z")
# Tolerances.  Values: rtol 1e-9 with atol 1e-10 (the entries are of order 1: offsets up to 0.85 m, weights 0.5 to
# 3, forces up to 20 N).  Properties: A A_sharp = I, P P = P, Q P = (Q P)^T, trace P = 2N - 3, the Q-orthogonality
# and A U = u_S to 1e-9; A P = 0 to 1e-12.  Measured with the reference solution over 2,000 teams of _teams (seed 7):
# |A P| 3.4e-15, |A A_sharp - I| 1.5e-14, |P P - P| 5.2e-15, |Q P - (Q P)^T| 5.3e-15, |trace P - (2N - 3)| 9.3e-15,
# |z^T Q A_sharp| 2.7e-14, |A U - u_S| 8.7e-14 N (the lab's own |A P| over 2,000 such teams: 2.6e-15).
VALUE_RTOL, VALUE_ATOL = 1e-9, 1e-10
PROPERTY_TOL, NULL_TOL = 1e-9, 1e-12
MATCH_RTOL, MATCH_ATOL = 1e-8, 1e-10  # how close an answer must be to a known slip to be named


def _columns(n):
    return tuple("u_{}{}".format(k + 1, axis) for k in range(n) for axis in "xy")


def _perimeter_point(s, side):
    """The point at arc length fraction s in [0, 4) along the square plate's edge (side ``side``, centre 0)."""
    edge, t = int(s) % 4, s - int(s)
    half, along = 0.5 * side, (t - 0.5) * side
    return [(along, -half), (half, along), (-along, half), (-half, -along)][edge]


def _teams(seed, count):
    """Random teams: (phi_o, points, weights, wrench, squeeze), N = 2..6 in turn, grasps on the edge of a square
    plate of side 0.4 to 1.2 m at least a quarter side apart, weights 0.5 to 3, forces up to 20 N, moments up to
    5 N m, squeezes up to 15 N either way (rounded so that a message shows them whole)."""
    generator = np.random.RandomState(seed)
    teams = []
    for k in range(count):
        n = 2 + k % 5
        side = round(float(generator.uniform(0.4, 1.2)), 3)
        while True:
            points = [tuple(round(v, 4) for v in _perimeter_point(float(generator.uniform(0.0, 4.0)), side))
                      for _ in range(n)]
            gaps = [math.hypot(p[0] - r[0], p[1] - r[1]) for i, p in enumerate(points) for r in points[:i]]
            if min(gaps) >= 0.25 * side:
                break
        phi_o = round(float(generator.uniform(-PI, PI)), 4)
        weights = [round(float(w), 3) for w in generator.uniform(0.5, 3.0, n)]
        wrench = [round(float(v), 3) for v in generator.uniform([-20.0, -20.0, -5.0], [20.0, 20.0, 5.0])]
        squeeze = round(float(generator.uniform(-15.0, 15.0)), 3)
        teams.append((phi_o, [list(p) for p in points], weights, wrench, squeeze))
    return teams


# Fixed teams first: two robots at the ends of the plate's x axis (the lab's docstring example), a plate turned by 30
# degrees (not a quarter: at phi_o = pi/2 the unrotated offsets and the slip [r_kx, r_ky] give the same row), three
# robots at 120 degrees (nearly symmetric about the centre), two robots on one side of the centre.
THREE = [[0.5, 0.0], [-0.25, 0.433], [-0.25, -0.433]]
FIXED = [(0.0, [[1.0, 0.0], [-1.0, 0.0]], [1.0, 1.0], [0.0, 4.0, 1.0], 5.0),
         (PI / 6, [[0.5, 0.0], [-0.5, 0.0]], [1.0, 2.0], [2.0, 0.0, 0.0], 3.0),
         (0.3, THREE, [1.0, 1.0, 1.0], [3.0, -1.0, 0.5], 4.0),
         (-0.7, [[0.4, 0.4], [0.4, -0.4]], [0.5, 2.0], [1.0, 2.0, -0.3], -2.0)]


# --- the lab's answers, and the known slips -------------------------------------------------------------------------

def _lab_inverse(phi_o, points, weights):
    return tt.weighted_pseudo_inverse(tt.grasp_map(phi_o, points), weights)


def _slipped_grasp(phi_o, points, slip):
    if slip == "unrotated":
        return tt.grasp_map(0.0, points)
    if slip == "rotated_back":
        return tt.grasp_map(-phi_o, points)
    grasp = tt.grasp_map(phi_o, points)
    if slip == "moment_sign":
        grasp[2] = -grasp[2]
    elif slip == "dot":
        r = tt.grasp_offsets(phi_o, points)
        grasp[2] = r.reshape(-1)
    elif slip == "layout":
        grasp = np.concatenate((grasp[:, 0::2], grasp[:, 1::2]), axis=1)
    return grasp


GRASP_SLIPS = [
    ("moment_sign", "Your moment row has the wrong sign: the moment of u_k about the centre is r_k x u_k = "
                    "r_kx u_ky - r_ky u_kx, so block k's last row is [-r_ky, r_kx] (a push to the left of r_k turns "
                    "the payload counter-clockwise)."),
    ("unrotated", "Your offsets are the grasp points in the payload's frame, (a_k, b_k): the moment needs them in "
                  "world axes, like the forces, r_k = R(phi_o) (a_k, b_k)."),
    ("rotated_back", "You turned the grasp points by -phi_o (R(phi_o)^T, world to payload); the payload frame is "
                     "turned by phi_o from the world, so r_k = R(phi_o) (a_k, b_k)."),
    ("dot", "Your moment row is [r_kx, r_ky], which gives r_k . u_k: the moment is the cross product "
            "r_k x u_k = r_kx u_ky - r_ky u_kx, row [-r_ky, r_kx]."),
    ("layout", "Your columns list every robot's x force, then every y force: U stacks robot by robot, "
               "[u_1x, u_1y, u_2x, u_2y, ...], so block k is columns 2k-1 and 2k."),
]


def _slipped_inverse(grasp, weights, slip):
    w = np.asarray(weights, dtype=float)
    diagonal = {"tile": np.tile(w, 2), "x_only": np.ravel(np.column_stack((w, np.ones_like(w)))),
                "unweighted": np.ones(2 * len(w))}.get(slip, np.repeat(w, 2))  # Q's diagonal
    scaled = grasp * (diagonal if slip == "q_for_q_inv" else 1.0 / diagonal)
    gram = scaled @ grasp.T
    return scaled.T @ (gram if slip == "no_inverse" else np.linalg.inv(gram))


INVERSE_SLIPS = [
    ("no_inverse", "Your A_sharp is Q^-1 A^T (A Q^-1 A^T), without the inverse: paper 2's eq. 72 as printed. "
                   "It is a misprint (sources.html#team-transport): A A_sharp must be the identity, so the last "
                   "factor is (A Q^-1 A^T)^-1."),
    ("q_for_q_inv", "Your A_sharp uses Q where Q^-1 belongs, Q A^T (A Q A^T)^-1: then the robot with the larger "
                    "weight carries MORE.  The least U^T Q U is reached by Q^-1 A^T (A Q^-1 A^T)^-1."),
    ("unweighted", "Your A_sharp ignores the weights: A^T (A A^T)^-1 is the Moore-Penrose inverse (every w_k = 1); "
                   "use Q^-1 = diag(1/w_1, 1/w_1, ..., 1/w_N, 1/w_N)."),
    ("tile", "Your Q lists the weights once and repeats the list, diag(w_1, ..., w_N, w_1, ..., w_N): then the "
             "weights fall on the wrong columns.  U stacks robot by robot, so robot k's weight goes on both of its "
             "components, Q = diag(w_1, w_1, w_2, w_2, ..., w_N, w_N)."),
    ("x_only", "Your Q weights only each robot's f_x (its f_y has weight 1): a weight belongs to the robot, on both "
               "of its force components, Q = diag(w_1, w_1, ..., w_N, w_N)."),
]


def _slipped_projector(grasp, weights, slip):
    if slip == "unweighted":
        return np.eye(grasp.shape[1]) - np.linalg.pinv(grasp) @ grasp
    if slip == "complement":
        return tt.weighted_pseudo_inverse(grasp, weights) @ grasp
    if slip == "transposed":
        return tt.internal_projector(grasp, weights).T
    return np.eye(grasp.shape[1]) - _slipped_inverse(grasp, weights, slip) @ grasp


PROJECTOR_SLIPS = [
    ("complement", "Your matrix is A_sharp A, the part of U that moves the payload; the internal part is what is "
                   "left, P = I - A_sharp A."),
    ("unweighted", "Your projector is the unweighted I - A^+ A (Moore-Penrose): it also gives A P = 0, but it "
                   "keeps the forces Q-orthogonal to the wrong ones; P = I - A_sharp A with the weighted A_sharp."),
    ("transposed", "You returned P's transpose: P = I - A_sharp A, and with unequal weights A_sharp A is not "
                   "symmetric."),
    ("no_inverse", "Your P is built from Q^-1 A^T (A Q^-1 A^T) without the inverse (paper 2's misprinted eq. 72, "
                   "sources.html#team-transport); A_sharp = Q^-1 A^T (A Q^-1 A^T)^-1."),
    ("q_for_q_inv", "Your P is built from Q A^T (A Q A^T)^-1: Q where Q^-1 belongs."),
]


def _raw_squeeze(phi_o, points, squeeze):
    r = tt.grasp_offsets(phi_o, points)
    inward = r.mean(axis=0) - r
    length = np.linalg.norm(inward, axis=1)
    length[length == 0.0] = 1.0
    return (squeeze * inward / length[:, None]).reshape(-1)


def _lab_distribute(wrench, phi_o, points, weights, squeeze):
    return tt.distribute(wrench, phi_o, points, weights, squeeze)


def _slipped_distribute(wrench, phi_o, points, weights, squeeze, slip):
    n = len(points)
    grasp = tt.grasp_map(phi_o, points)
    wrench = np.asarray(wrench, dtype=float)
    if slip == "lambda":
        return -_lab_distribute(wrench, phi_o, points, weights, squeeze)
    if slip == "unrotated":
        return _lab_distribute(wrench, 0.0, points, weights, squeeze)
    if slip == "moment_sign":  # a grasp map S A with S = diag(1, 1, -1) gives (S A)_sharp = A_sharp S, the same P
        return _lab_distribute([wrench[0], wrench[1], -wrench[2]], phi_o, points, weights, squeeze)
    if slip in ("no_inverse", "q_for_q_inv"):
        inverse = _slipped_inverse(grasp, weights, slip)
        internal = (np.eye(2 * n) - inverse @ grasp) @ _raw_squeeze(phi_o, points, squeeze)
        return (inverse @ wrench + internal).reshape(n, 2)
    internal = tt.squeeze_forces(phi_o, points, squeeze, weights) if squeeze else np.zeros(2 * n)
    moving = tt.weighted_pseudo_inverse(grasp, weights) @ wrench
    if slip == "naive":
        moving = np.tile(wrench[:2], n)
    elif slip == "no_squeeze":
        internal = np.zeros(2 * n)
    elif slip == "raw_squeeze":
        internal = _raw_squeeze(phi_o, points, squeeze)
    elif slip == "outward":
        internal = -internal
    elif slip == "unweighted_squeeze":
        internal = (np.eye(2 * n) - np.linalg.pinv(grasp) @ grasp) @ _raw_squeeze(phi_o, points, squeeze)
    return (moving + internal).reshape(n, 2)


DISTRIBUTE_SLIPS = [
    ("naive", "Every one of your robots pushes the whole force [u_S,x, u_S,y] and nobody serves the moment: that is "
              "the naive distribution, N times the force and no moment; use A_sharp u_S."),
    ("no_squeeze", "Your forces leave out the squeeze: add F_int, every grasp pushed with f_d towards the grasps' "
                   "centroid and projected by P = I - A_sharp A."),
    ("raw_squeeze", "Your squeeze is added as it is, not projected: unless the grasps are symmetric about their "
                    "centroid, the raw inward pushes have a net force or moment; F_int = (I - A_sharp A) f_raw."),
    ("outward", "Your squeeze pulls the grasps outwards: f_d > 0 pushes each grasp towards the grasps' centroid "
                "(it squeezes), f_d < 0 pulls it away."),
    ("unweighted_squeeze", "Your squeeze is projected with the unweighted I - A^+ A: project it with the weighted "
                           "P = I - A_sharp A, as the distribution is."),
    ("lambda", "Your forces have the wrong sign: you returned lambda_k = -u_k, the payload's force on the robots; "
               "distribute returns u_k, what each robot applies to the payload."),
    ("unrotated", "Your forces use the grasp points in the payload's frame: the grasp map needs r_k = R(phi_o) "
                  "(a_k, b_k) in world axes."),
    ("moment_sign", "Your forces give the payload the opposite moment, -M_z: the grasp map's moment row is "
                    "[-r_ky, r_kx] (r_k x u_k = r_kx u_ky - r_ky u_kx)."),
    ("no_inverse", "Your distribution uses Q^-1 A^T (A Q^-1 A^T) without the inverse (paper 2's misprinted eq. 72, "
                   "sources.html#team-transport)."),
    ("q_for_q_inv", "Your distribution uses Q where Q^-1 belongs: the heavier-weighted robot carries more."),
]


def _matches(got, wrong):
    wrong = np.asarray(wrong, dtype=float)
    return (got.shape == wrong.shape and bool(np.all(np.isfinite(got)))
            and bool(np.all(np.abs(got - wrong) <= MATCH_RTOL * np.abs(wrong) + MATCH_ATOL)))


def _slip_note(array, slips, wrong_of):
    """The meaning of the slip ``array`` matches; of each of them when it matches several (a symmetric team can make
    two slips give the same numbers); "" when none."""
    meanings = [meaning for slip, meaning in slips if _matches(array, wrong_of(slip))]
    if len(meanings) > 1:
        return "Your answer fits more than one known slip on this input:\n" + "\n".join(meanings)
    return meanings[0] if meanings else ""


def _judge(got, want, call, slips, wrong_of, labels=None):
    """expect_close(got, want); on failure the meaning of the first slip whose answer ``got`` matches."""
    try:
        return expect_close(got, want, call, rtol=VALUE_RTOL, atol=VALUE_ATOL, labels=labels)
    except CheckFailed as failure:
        try:
            array = np.array(got, dtype=float)
        except (TypeError, ValueError):
            raise failure
        note = _slip_note(array, slips, wrong_of)
        if note:
            raise CheckFailed("{}\n{}".format(failure, note))
        raise


def _grasp_text(phi_o, points):
    return "A = grasp_map({}, {}), the lab's".format(phi_o, points)


def _student_inverse(student, phi_o, points, weights):
    grasp = tt.grasp_map(phi_o, points)
    n = len(points)
    call = "{} with {}".format(call_text("weighted_pseudo_inverse", Named("A"), weights), _grasp_text(phi_o, points))
    got = as_array(student.weighted_pseudo_inverse(grasp.tolist(), weights), None, call)
    if got.shape == (3, 2 * n):
        raise CheckFailed("{} returned shape (3, {}); A_sharp is 2N x 3 = ({}, 3): one row per force component, one "
                          "column per wrench component".format(call, 2 * n, 2 * n))
    got = _judge(got, tt.weighted_pseudo_inverse(grasp, weights), call, INVERSE_SLIPS,
                 lambda slip: _slipped_inverse(grasp, weights, slip), labels=(_columns(n), WRENCH_ROWS))
    return got, grasp, call


def _student_projector(student, phi_o, points, weights):
    grasp = tt.grasp_map(phi_o, points)
    n = len(points)
    call = "{} with {}".format(call_text("internal_projector", Named("A"), weights), _grasp_text(phi_o, points))
    got = _judge(student.internal_projector(grasp.tolist(), weights), tt.internal_projector(grasp, weights), call,
                 PROJECTOR_SLIPS, lambda slip: _slipped_projector(grasp, weights, slip),
                 labels=(_columns(n), _columns(n)))
    return got, grasp, call


# --- the checks ---------------------------------------------------------------------------------------------------

@check("grasp_map: two and three robots on fixed plates, and 40 random teams of 2 to 6 robots", points=2,
       hint="block k (columns 2k-1, 2k) is [[1, 0], [0, 1], [-r_ky, r_kx]] with r_k = R(phi_o) (a_k, b_k), the grasp "
            "point's offset from the payload centre in world axes: the moment of u_k is r_kx u_ky - r_ky u_kx")
def grasp_values(student):
    for phi_o, points, _, _, _ in FIXED + _teams(1401, 40):
        call = call_text("grasp_map", phi_o, points)
        n = len(points)
        got = as_array(student.grasp_map(phi_o, points), None, call)
        if got.shape == (2 * n, 3):
            raise CheckFailed("{} returned shape ({}, 3), A's transpose: A is 3 x 2N, rows F_x, F_y, M_z and one "
                              "column per force component".format(call, 2 * n))
        _judge(got, tt.grasp_map(phi_o, points), call, GRASP_SLIPS, lambda slip: _slipped_grasp(phi_o, points, slip),
               labels=(WRENCH_ROWS, _columns(n)))


@check("weighted_pseudo_inverse: the lab's A_sharp on the fixed plates and 40 random teams, weights 0.5 to 3",
       points=2,
       hint="A_sharp = Q^-1 A^T (A Q^-1 A^T)^-1 (2N x 3), Q = diag(w_1, w_1, w_2, w_2, ..., w_N, w_N); paper 2's eq. 72 "
            "prints it without the inverse")
def inverse_values(student):
    for phi_o, points, weights, _, _ in FIXED + _teams(1411, 40):
        _student_inverse(student, phi_o, points, weights)


@check("weighted_pseudo_inverse: A A_sharp = I, and A_sharp u_S is Q-orthogonal to every internal force (the least "
       "U^T Q U), on 30 random teams", points=2,
       hint="A A_sharp = A Q^-1 A^T (A Q^-1 A^T)^-1 = I; for an internal force z (A z = 0), z^T Q A_sharp = "
            "z^T A^T (A Q^-1 A^T)^-1 = 0, so adding z to U only raises U^T Q U")
def inverse_properties(student):
    for phi_o, points, weights, _, _ in _teams(1421, 30):
        n = len(points)
        grasp = tt.grasp_map(phi_o, points)
        call = "{} with {}".format(call_text("weighted_pseudo_inverse", Named("A"), weights),
                                   _grasp_text(phi_o, points))
        got = as_array(student.weighted_pseudo_inverse(grasp.tolist(), weights), (2 * n, 3), call)
        try:
            expect_close(grasp @ got, np.eye(3), "A times " + call, rtol=0.0, atol=PROPERTY_TOL,
                         labels=(WRENCH_ROWS, WRENCH_ROWS))
        except CheckFailed as failure:
            raise CheckFailed("{}\nA A_sharp must be the identity: the forces A_sharp u_S give the payload exactly "
                              "the wrench u_S.".format(failure))
        internal = np.linalg.svd(grasp)[2][3:].T  # 2N x (2N - 3): a basis of the internal forces, A z = 0
        q = np.repeat(np.asarray(weights, dtype=float), 2)
        leak = internal.T @ (q[:, None] * got)
        expect(np.all(np.abs(leak) <= PROPERTY_TOL),
               "with A_sharp = {}, z^T Q A_sharp reaches {:.3g} for an internal force z (A z = 0): then adding a "
               "little of z to A_sharp u_S lowers U^T Q U, so A_sharp u_S is not the least-effort distribution "
               "(expected 0 within {:g})".format(call, float(np.max(np.abs(leak))), PROPERTY_TOL))


@check("internal_projector: the lab's I - A_sharp A on the fixed plates and 40 random teams", points=2,
       hint="P = I - A_sharp A (2N x 2N) with the weighted A_sharp: the part of any U that does not move the payload")
def projector_values(student):
    for phi_o, points, weights, _, _ in FIXED + _teams(1431, 40):
        _student_projector(student, phi_o, points, weights)


@check("internal_projector: A P = 0 to 1e-12, P P = P, Q P symmetric and trace P = 2N - 3 on 30 random teams",
       points=2,
       hint="P = I - A_sharp A: A P = A - (A A_sharp) A = 0; P is a projector whose range, the internal forces, has "
            "dimension 2N - 3 (2N force components, 3 wrench components); Q P = Q - A^T (A Q^-1 A^T)^-1 A is symmetric")
def projector_properties(student):
    for phi_o, points, weights, _, _ in _teams(1441, 30):
        n = len(points)
        grasp = tt.grasp_map(phi_o, points)
        call = "{} with {}".format(call_text("internal_projector", Named("A"), weights), _grasp_text(phi_o, points))
        got = as_array(student.internal_projector(grasp.tolist(), weights), (2 * n, 2 * n), call)
        moved = grasp @ got
        expect(bool(np.all(np.isfinite(got))) and np.all(np.abs(moved) <= NULL_TOL),
               "A P with P = {} reaches {:.3g}; an internal force moves nothing, A P = 0 within {:g}".format(
                   call, float(np.max(np.abs(moved))), NULL_TOL))
        trace = float(np.trace(got))
        expect(abs(trace - (2 * n - 3)) <= PROPERTY_TOL,
               "{} has trace {:.9g}; a projector's trace is its rank, and {} robots have 2N - 3 = {} independent "
               "internal forces".format(call, trace, n, 2 * n - 3))
        expect(np.all(np.abs(got @ got - got) <= PROPERTY_TOL),
               "{}: P P differs from P by up to {:.3g}; projecting twice must change nothing".format(
                   call, float(np.max(np.abs(got @ got - got)))))
        weighted = np.repeat(np.asarray(weights, dtype=float), 2)[:, None] * got
        expect(np.all(np.abs(weighted - weighted.T) <= PROPERTY_TOL),
               "{}: Q P is not symmetric (up to {:.3g} apart from its transpose); the projector that goes with the "
               "weights is Q-orthogonal, Q P = (Q P)^T".format(call, float(np.max(np.abs(weighted - weighted.T)))))


def _student_distribute(student, wrench, phi_o, points, weights, squeeze):
    n = len(points)
    call = call_text("distribute", wrench, phi_o, points, weights, squeeze)
    got = as_array(student.distribute(wrench, phi_o, points, weights, squeeze), None, call)
    if got.shape == (2 * n,):
        raise CheckFailed("{} returned a flat vector of {} numbers; return one row [u_kx, u_ky] per robot, shape "
                          "({}, 2)".format(call, 2 * n, n))
    return got, call


@check("distribute: the lab's A_sharp u_S + F_int on the fixed plates and 40 random teams, wrenches and squeezes",
       points=2,
       hint="U = A_sharp u_S + P f_raw, P = I - A_sharp A, f_raw: each grasp pushed with f_d along the unit vector "
            "from its offset r_k towards the offsets' mean; return U as N rows [u_kx, u_ky]")
def distribute_values(student):
    for phi_o, points, weights, wrench, squeeze in FIXED + _teams(1451, 40):
        got, call = _student_distribute(student, wrench, phi_o, points, weights, squeeze)
        _judge(got, _lab_distribute(wrench, phi_o, points, weights, squeeze), call, DISTRIBUTE_SLIPS,
               lambda slip: _slipped_distribute(wrench, phi_o, points, weights, squeeze, slip))


@check("prediction: the squeeze leaves A U = u_S; a force through the 1/w-weighted centre of the grasps is shared "
       "in the ratio 1/w_k; two robots squeeze along the line joining them with f_d each", points=2,
       hint="A F_int = 0, so A U = A A_sharp u_S = u_S whatever f_d is; with the grasps' 1/w-weighted centre c, "
            "u_k = F (1/w_k) / sum_j (1/w_j) gives the force F and the moment c x F at the least U^T Q U; for two "
            "robots the raw squeeze is already internal")
def prediction(student):
    for phi_o, points, weights, wrench, squeeze in _teams(1461, 12):
        got, call = _student_distribute(student, wrench, phi_o, points, weights, squeeze)
        got = as_array(got, (len(points), 2), call)
        moved = tt.grasp_map(phi_o, points) @ got.reshape(-1)
        expect(bool(np.all(np.isfinite(moved))) and np.all(np.abs(moved - np.asarray(wrench)) <= PROPERTY_TOL),
               "the forces of {} give the payload the wrench A U = {}; the command is u_S = {}: the squeeze (here "
               "f_d = {} N) must not change it, F_int lies in the null space of A".format(
                   call, np.round(moved, 9).tolist(), wrench, squeeze))
    for phi_o, points, weights, wrench, _ in _teams(1462, 10):
        inverse_w = 1.0 / np.asarray(weights, dtype=float)
        r = tt.grasp_offsets(phi_o, points)
        centre = (inverse_w[:, None] * r).sum(axis=0) / inverse_w.sum()
        force = np.asarray(wrench[:2], dtype=float)
        through = [wrench[0], wrench[1], float(centre[0] * force[1] - centre[1] * force[0])]  # M = c x F
        got, call = _student_distribute(student, through, phi_o, points, weights, 0.0)
        want = (inverse_w / inverse_w.sum())[:, None] * force[None, :]
        got = as_array(got, want.shape, call)
        expect(bool(np.all(np.isfinite(got))) and np.all(np.abs(got - want) <= PROPERTY_TOL * (1.0 + np.abs(want))),
               "{} returned {}; the force {} N acts through the grasps' 1/w-weighted centre, so robot k carries "
               "(1/w_k) / sum_j (1/w_j) of it: {} (w_k u_k is the same for every robot; the heavier weight carries "
               "less)".format(call, np.round(got, 9).tolist(), force.tolist(), np.round(want, 9).tolist()))
    for phi_o, points, weights, _, squeeze in _teams(1463, 30)[::5]:  # the two-robot teams
        got, call = _student_distribute(student, [0.0, 0.0, 0.0], phi_o, points, weights, squeeze)
        r = tt.grasp_offsets(phi_o, points)
        towards = (r[1] - r[0]) / np.linalg.norm(r[1] - r[0])
        want = np.array([squeeze * towards, -squeeze * towards])
        got = as_array(got, want.shape, call)
        expect(np.all(np.abs(got - want) <= PROPERTY_TOL * (1.0 + np.abs(want))),
               "{} returned {}; with no wrench two robots only squeeze: each pushes f_d = {} N towards the other "
               "along the line joining the grasps, {} (their weights do not matter: the two pushes are already "
               "internal)".format(call, np.round(got, 9).tolist(), squeeze, np.round(want, 9).tolist()))
