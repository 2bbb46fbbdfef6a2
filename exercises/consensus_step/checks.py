"""Checks of the exercise "one step of delayed velocity consensus" against mmlab.control.consensus (laplacian,
consensus_acceleration, velocity_disagreement) and mmlab.control.delay.DelayLine."""
import math

import numpy as np

from mmlab.control import consensus
from mmlab.control.delay import DelayLine
from mmlab.grading import CheckFailed, StudentError, Named, as_array, call_text, check, expect, expect_close

TITLE = "One step of delayed velocity consensus"
FUNCTIONS = ("laplacian", "consensus_acceleration", "consensus_step")

# Paper 2's topology 1: the directed ring of three, robot 1 hears robot 3, robot 2 hears 1, robot 3 hears 2 (here
# numbered from 0: robot i hears robot i - 1).  A directed line: robot i hears robot i - 1, robot 0 hears no one.
RING = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
LINE = [[0.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]
ALL = [[0.0, 1.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0]]
WEIGHTED = [[0.0, 0.5, 0.0, 2.0], [1.5, 0.0, 0.0, 0.0], [0.0, 0.7, 0.0, 0.3], [0.0, 0.0, 0.0, 0.0]]
# Tolerances.  Values: rtol 1e-9 with atol 1e-12 (velocities below 1 m/s, weights 0.2 to 2).  The prediction's runs:
# 200 steps of dt = 0.05 s with k_c = 2 /s and T_d = 4 steps = 0.2 s (paper 2's inter-robot delay; the gain is the
# check's choice, paper 2 writes none).  The reference solution's runs (the lab's step gives the same) end with the
# ring's disagreement at 1.5e-8 m/s and its mean 1.4e-17 m/s from the initial average (the sum is kept exactly), the
# line's robots within 1.3e-7 m/s of robot 0's velocity; the checks allow 1e-5 m/s.  Assuming zeros before the first
# sample would end the ring at the average / 1.4, 0.019 m/s off.
VALUE_RTOL, VALUE_ATOL = 1e-9, 1e-12
MATCH_RTOL, MATCH_ATOL = 1e-8, 1e-12  # how close an answer must be to a known slip to be named
RUN_STEPS, RUN_DT, RUN_GAIN, RUN_DELAY, AGREED = 200, 0.05, 2.0, 4, 1e-5
LONELY_NOTE = ("A robot that hears no one (d_i = 0) has nothing to agree with: its acceleration is zero and its "
               "velocity stays as it is (do not divide by d_i = 0).")


def _random_graph(generator, n, lonely):
    """A directed graph of n robots: each edge j -> i present with probability 1/2, weight 0.2 to 2; robot 0 hears
    no one when ``lonely``; every other robot hears at least one."""
    adjacency = [[0.0] * n for _ in range(n)]
    for i in range(1 if lonely else 0, n):
        while not any(adjacency[i]):
            for j in range(n):
                if j != i and generator.uniform() < 0.5:
                    adjacency[i][j] = round(float(generator.uniform(0.2, 2.0)), 2)
    return adjacency


def _graphs(seed, count):
    generator = np.random.RandomState(seed)
    return [_random_graph(generator, 2 + k % 5, k % 3 == 0) for k in range(count)]


def _velocity(generator):
    return [round(float(v), 3) for v in generator.uniform(-0.5, 0.5, 2)]


def _steps(seed, count):
    """(history, adjacency, delay_steps, gain, dt): N = 2..6 in turn, delays 0 to 6 steps, histories of 1 to
    delay + 4 samples (shorter than the delay in about a third), gains 0.5 to 3 /s, dt 0.01 to 0.1 s."""
    generator = np.random.RandomState(seed)
    cases = []
    for k, adjacency in enumerate(_graphs(seed + 1, count)):
        n = len(adjacency)
        delay = int(generator.randint(0, 7))
        length = int(generator.randint(1, delay + 5))
        history = [[_velocity(generator) for _ in range(length)] for _ in range(n)]
        gain = round(float(generator.uniform(0.5, 3.0)), 3)
        dt = round(float(generator.uniform(0.01, 0.1)), 3)
        cases.append((history, adjacency, delay, gain, dt))
    return cases


def _fixed_steps():
    generator = np.random.RandomState(1500)
    weighted = [[_velocity(generator) for _ in range(5)] for _ in range(4)]
    ring = [[[0.3, 0.0], [0.25, 0.02], [0.2, 0.05]], [[0.0, 0.2], [0.05, 0.15], [0.1, 0.1]],
            [[-0.1, -0.1], [-0.05, -0.05], [0.0, 0.0]]]
    line = [[[0.3, 0.1]], [[0.0, 0.0]], [[-0.2, 0.4]], [[0.1, -0.3]]]
    return [(weighted, WEIGHTED, 2, 1.5, 0.05), (ring, RING, 1, 2.0, 0.05), (line, LINE, 3, 1.0, 0.1)]


# --- the lab's step, and the known slips ---------------------------------------------------------------------------

def _lab_step(history, adjacency, delay_steps, gain, dt):
    """Every robot's next velocity: the neighbours' samples through the lab's DelayLine (its ``initial`` value the
    oldest sample: what a robot assumes it heard before the first packet), eq. 61 by consensus_acceleration, one
    explicit Euler step."""
    delay = delay_steps * dt
    lines = []
    for samples in history:
        line = DelayLine(dt, delay, initial=tuple(samples[0]))
        for k, sample in enumerate(samples):
            line.push(k * dt, tuple(sample))
        lines.append(line)
    following = []
    for i, row in enumerate(adjacency):
        heard = [lines[j].read(delay) for j, w in enumerate(row) if w > 0.0]
        weights = [w for w in row if w > 0.0]
        own = history[i][-1]
        acceleration = consensus.consensus_acceleration(own, heard, weights, gain)
        following.append([own[0] + dt * acceleration[0], own[1] + dt * acceleration[1]])
    return np.array(following)


def _slipped_step(history, adjacency, delay_steps, gain, dt, slip):
    n, length = len(adjacency), len(history[0])

    def sent(j):
        if slip == "current":
            return history[j][-1]
        back = {"older": delay_steps + 1, "newer": max(delay_steps - 1, 0)}.get(slip, delay_steps)
        if length - 1 - back < 0:
            return [0.0, 0.0] if slip == "zeros_before" else history[j][0]
        return history[j][length - 1 - back]

    following = []
    for i in range(n):
        row = [adjacency[j][i] for j in range(n)] if slip == "transposed" else adjacency[i]
        heard = [(sent(j), w) for j, w in enumerate(row) if w > 0.0]
        own = history[i][-1]
        compared = sent(i) if slip == "own_delayed" else own
        degree = {"by_n": float(n), "by_count": float(len(heard)), "undivided": 1.0}.get(
            slip, sum(w for _, w in heard))
        total = [sum(w * (v[c] - compared[c]) for v, w in heard) for c in (0, 1)]
        if slip == "sign":
            total = [-t for t in total]
        acceleration = [gain * t / degree for t in total] if heard else [0.0, 0.0]
        following.append(acceleration if slip == "accelerations"
                         else [own[0] + dt * acceleration[0], own[1] + dt * acceleration[1]])
    return np.array(following)


STEP_SLIPS = [
    ("current", "Your step matches the neighbours' CURRENT velocities: over the network robot i hears V_j as it "
                "was delay_steps samples ago, history[j][-1 - delay_steps]."),
    ("own_delayed", "Your step matches robot i's own velocity taken delay_steps ago too: only what it hears is "
                    "delayed; its own velocity V_i(t) it measures now (history[i][-1])."),
    ("transposed", "Your step matches the adjacency read by columns: adjacency[i][j] > 0 means robot i HEARS robot "
                   "j (row i lists whom robot i hears), not that robot j hears robot i."),
    ("by_n", "Your step matches the sum divided by N, the number of robots: eq. 61 divides by d_i = sum_j w_ij, "
             "what robot i hears."),
    ("by_count", "Your step matches the sum divided by the number of neighbours: with weights, divide by "
                 "d_i = sum_j w_ij."),
    ("undivided", "Your step matches the sum sum_j w_ij (V_j - V_i) not divided by d_i = sum_j w_ij."),
    ("sign", "Your step matches V_i - V_j: each robot must move towards what it hears, V_j - V_i."),
    ("zeros_before", "Your step matches zero velocities heard before the history reaches back delay_steps samples: "
                     "the statement's convention is the oldest sample, history[j][0] (what the receiver assumes it "
                     "heard before the first packet)."),
    ("older", "Your step matches a delay one sample too long: V_j delay_steps samples before the newest is "
              "history[j][-1 - delay_steps]."),
    ("newer", "Your step matches a delay one sample too short: V_j delay_steps samples before the newest is "
              "history[j][-1 - delay_steps]."),
    ("accelerations", "Your step matches the accelerations u_i: return the next velocities V_i + dt u_i."),
]


def _slipped_acceleration(own, heard, weights, gain, slip):
    if not weights:
        return np.zeros(2)
    degree = {"by_count": float(len(weights)), "undivided": 1.0}.get(slip, float(sum(weights)))
    compared = np.zeros(2) if slip == "forgot_own" else np.asarray(own, dtype=float)
    total = sum(w * (np.asarray(v, dtype=float) - compared) for v, w in zip(heard, weights))
    return (-1.0 if slip == "sign" else 1.0) * (1.0 if slip == "no_gain" else gain) * total / degree


ACCELERATION_SLIPS = [
    ("by_count", "Your acceleration divides by the number of neighbours: with weights, eq. 61 divides by "
                 "d_i = sum_j w_ij."),
    ("undivided", "Your acceleration is not divided by d_i = sum_j w_ij."),
    ("sign", "Your acceleration has the wrong sign: the robot moves towards what it hears, V_j - V_i."),
    ("no_gain", "Your acceleration leaves out the gain k_c."),
    ("forgot_own", "Your acceleration is k_c sum_j (w_ij / d_i) V_j: it leaves out the robot's own velocity, "
                   "V_j - V_i."),
]


def _matches(got, wrong):
    return (got.shape == wrong.shape and bool(np.all(np.isfinite(got)))
            and bool(np.all(np.abs(got - wrong) <= MATCH_RTOL * np.abs(wrong) + MATCH_ATOL)))


def _named(failure, got, slips, wrong_of, lonely):
    """CheckFailed with the meaning of the slip(s) ``got`` matches, or the note on a robot that hears no one."""
    try:
        array = np.array(got, dtype=float)
    except (TypeError, ValueError):
        array = None
    if array is not None:
        if lonely and not np.all(np.isfinite(array)):
            return CheckFailed("{}\n{}".format(failure, LONELY_NOTE))
        meanings = [meaning for slip, meaning in slips if _matches(array, wrong_of(slip))]
        if len(meanings) > 1:  # a small or symmetric case can make two slips give the same numbers
            return CheckFailed("{}\nYour answer fits more than one known slip on this input:\n{}".format(
                failure, "\n".join(meanings)))
        if meanings:
            return CheckFailed("{}\n{}".format(failure, meanings[0]))
    return failure


def _answer(call, lonely, function, *args):
    """function(*args), with a note when it divides by zero on a robot that hears no one."""
    try:
        return function(*args)
    except StudentError as error:
        if lonely and error.kind == "raised" and "ZeroDivisionError" in str(error):
            raise CheckFailed("on {}: {}\n{}".format(call, error, LONELY_NOTE))
        raise


# --- the checks -----------------------------------------------------------------------------------------------------

def _laplacian_slips(adjacency):
    a = np.asarray(adjacency, dtype=float)
    d_in, d_out = np.diag(a.sum(axis=1)), np.diag(a.sum(axis=0))
    degrees = a.sum(axis=1)
    normalized = np.eye(len(a)) - a / np.where(degrees > 0.0, degrees, 1.0)[:, None]
    normalized[degrees == 0.0] = 0.0
    unit = (a > 0.0).astype(float)
    return {"out_degree": d_out - a, "sign": a - d_in, "transposed": d_in - a.T, "reversed": d_out - a.T,
            "normalized": normalized, "unit": np.diag(unit.sum(axis=1)) - unit}


LAPLACIAN_SLIPS = [
    ("out_degree", "Your diagonal holds the column sums (what robot i sends, its out-degree): L = D - A with d_i = "
                   "sum_j w_ij, the sum of row i, what robot i hears."),
    ("sign", "Your matrix is A - D: the Laplacian is L = D - A (positive diagonal, rows summing to zero)."),
    ("transposed", "Your off-diagonal entries are transposed: L[i][j] = -w_ij = -adjacency[i][j], row i being whom "
                   "robot i hears."),
    ("reversed", "Your matrix is the Laplacian of the reversed graph (out-degrees and A^T): row i of the adjacency "
                 "lists whom robot i hears; L = D - A with the row sums."),
    ("normalized", "Your matrix is I - D^-1 A, the normalized form: laplacian asks for L = D - A itself."),
    ("unit", "Your matrix ignores the weights: L = D - A with the weights w_ij as they are."),
]


@check("laplacian: paper 2's topology 1, a directed line, all-to-all, a weighted graph and 30 random weighted digraphs",
       points=2,
       hint="L = D - A with D = diag(d_1, ..., d_N), d_i = sum_j w_ij the sum of row i (what robot i hears); topology "
            "1 gives [[1, 0, -1], [-1, 1, 0], [0, -1, 1]]")
def laplacian_values(student):
    for adjacency in [RING, LINE, ALL, WEIGHTED] + _graphs(1501, 30):
        call = call_text("laplacian", adjacency)
        got = student.laplacian(adjacency)
        try:
            expect_close(got, consensus.laplacian(adjacency), call, rtol=VALUE_RTOL, atol=VALUE_ATOL)
        except CheckFailed as failure:
            slips = _laplacian_slips(adjacency)
            raise _named(failure, got, LAPLACIAN_SLIPS, lambda slip: slips[slip], False)


@check("laplacian: rows sum to zero, and -(L V)_i = sum_j w_ij (V_j - V_i) for 3 velocity fields on 12 random "
       "digraphs", points=1,
       hint="(L V)_i = d_i V_i - sum_j w_ij V_j = sum_j w_ij (V_i - V_j): -L V stacks what eq. 61 sums, before "
            "the division by d_i")
def laplacian_sums(student):
    generator = np.random.RandomState(1511)
    for adjacency in _graphs(1512, 12):
        n = len(adjacency)
        call = call_text("laplacian", adjacency)
        got = as_array(student.laplacian(adjacency), (n, n), call)
        rows = got.sum(axis=1)
        expect(np.all(np.abs(rows) <= 1e-12), "{} has row sums {}; L's rows sum to zero (a team moving at one common "
               "velocity feels no consensus pull)".format(call, np.round(rows, 12).tolist()))
        for _ in range(3):
            field = np.round(generator.uniform(-0.5, 0.5, n), 3)
            pull = np.array([sum(adjacency[i][j] * (field[j] - field[i]) for j in range(n)) for i in range(n)])
            expect_close(-got @ field, pull, "-L V with L = {} and V = {} (expected sum_j w_ij (V_j - V_i) for each "
                         "robot)".format(call, field.tolist()), rtol=VALUE_RTOL, atol=VALUE_ATOL)


def _accelerations(seed, count):
    """(own, heard, weights, gain): 1 to 5 neighbours, weights 0.2 to 2, gains 0.5 to 3 /s."""
    generator = np.random.RandomState(seed)
    cases = []
    for k in range(count):
        heard = [_velocity(generator) for _ in range(1 + k % 5)]
        weights = [round(float(w), 2) for w in generator.uniform(0.2, 2.0, len(heard))]
        cases.append((_velocity(generator), heard, weights, round(float(generator.uniform(0.5, 3.0)), 3)))
    return cases


@check("consensus_acceleration: the lab's example, a robot that hears no one, and 40 random neighbourhoods", points=2,
       hint="u_i = k_c sum_j (w_ij / d_i) (V_j - V_i) with d_i = sum_j w_ij; a robot that hears no one gets (0, 0)")
def acceleration_values(student):
    cases = [((1.0, 0.0), [(0.0, 0.0), (0.0, 2.0)], [1.0, 1.0], 2.0),  # the lab's docstring: (-2, 2)
             ((0.2, -0.1), [], [], 1.5),                                # hears no one
             ((0.1, 0.3), [(0.4, -0.2), (-0.3, 0.1), (0.0, 0.5)], [0.5, 1.5, 0.25], 1.2)]
    for own, heard, weights, gain in cases + _accelerations(1521, 40):
        call = call_text("consensus_acceleration", own, heard, weights, gain)
        lonely = not weights
        got = _answer(call, lonely, student.consensus_acceleration, own, heard, weights, gain)
        try:
            expect_close(got, consensus.consensus_acceleration(own, heard, weights, gain), call, rtol=VALUE_RTOL,
                         atol=VALUE_ATOL)
        except CheckFailed as failure:
            raise _named(failure, got, ACCELERATION_SLIPS,
                         lambda slip: _slipped_acceleration(own, heard, weights, gain, slip), lonely)


def _step_call(history, adjacency, delay_steps, gain, dt):
    return call_text("consensus_step", Named("history"), adjacency, delay_steps, gain, dt) + \
        " with history = {}".format(history)


@check("consensus_step: a weighted graph, paper 2's topology 1, a line just started, and 40 random teams, delays "
       "and histories, against the lab's DelayLine and consensus_acceleration", points=3,
       hint="robot i hears robot j when adjacency[i][j] > 0; it hears V_j as it was delay_steps samples ago, "
            "history[j][-1 - delay_steps] (history[j][0] while the history is shorter); u_i = k_c sum_j (w_ij / d_i) "
            "(V_j(t - T_d) - V_i(t)) with V_i(t) = history[i][-1]; return V_i(t) + dt u_i for every robot")
def step_values(student):
    for history, adjacency, delay_steps, gain, dt in _fixed_steps() + _steps(1531, 40):
        call = _step_call(history, adjacency, delay_steps, gain, dt)
        lonely = any(not any(row) for row in adjacency)
        got = _answer(call, lonely, student.consensus_step, history, adjacency, delay_steps, gain, dt)
        try:
            expect_close(got, _lab_step(history, adjacency, delay_steps, gain, dt), call, rtol=VALUE_RTOL,
                         atol=VALUE_ATOL)
        except CheckFailed as failure:
            raise _named(failure, got, STEP_SLIPS,
                         lambda slip: _slipped_step(history, adjacency, delay_steps, gain, dt, slip), lonely)


# The prediction makes 400 calls: the reference solution takes 0.34 s in the sandbox (namespaces) and 0.26 s in the
# page's Pyodide 0.17.1, hence a time limit of 5 s.
def _run(student, adjacency, start):
    """RUN_STEPS of the student's consensus_step from one sample per robot; the velocities after each step.  Each
    call gets the samples its delay reaches back to (all of them while there are fewer)."""
    history = [[list(v)] for v in start]
    run = call_text("consensus_step", Named("history"), adjacency, RUN_DELAY, RUN_GAIN, RUN_DT)
    for step in range(RUN_STEPS):
        window = [samples[-(RUN_DELAY + 1):] for samples in history]
        call = "step {} of {} from V = {}".format(step + 1, run, start)
        got = as_array(_answer(call, True, student.consensus_step, window, adjacency, RUN_DELAY, RUN_GAIN, RUN_DT),
                       (len(start), 2), call)
        expect(bool(np.all(np.isfinite(got))), "{} returned {}; expected finite velocities".format(call, got.tolist()))
        for samples, velocity in zip(history, got.tolist()):
            samples.append(velocity)
    return history, run


@check("prediction: on paper 2's ring with T_d = 0.2 s the team agrees on its initial average; on a directed line "
       "everyone ends at robot 0's velocity, which never changes", points=2, time_limit=5.0,
       hint="on the ring every robot hears one other: the sum of the velocities plus k_c dt times the sums still in "
            "the channels is kept by every step, so with the oldest-sample convention the team ends at the average of "
            "its start; on the line robot 0 hears no one (u_0 = 0) and everyone else follows it")
def prediction(student):
    start = [[0.3, 0.0], [0.0, 0.2], [-0.1, -0.1]]
    history, call = _run(student, RING, start)
    final = [samples[-1] for samples in history]
    average = np.mean(start, axis=0)
    spread = consensus.velocity_disagreement(final)
    common = np.mean(final, axis=0)
    shrunk = average / (1.0 + RUN_GAIN * RUN_DT * RUN_DELAY)
    note = (" That is the average divided by 1 + k_c dt d = {:g}: your robots assumed they had heard zero before "
            "the first sample arrived; the convention is the oldest sample.".format(
                1.0 + RUN_GAIN * RUN_DT * RUN_DELAY) if np.all(np.abs(common - shrunk) <= 1e-4) else "")
    expect(spread <= AGREED and np.all(np.abs(common - average) <= AGREED),
           "after {} steps of {} from V = {} the robots move at {} (they differ by up to {:.3g} m/s); "
           "the ring's team agrees within {:g} m/s on the average of its start, {}.{}".format(
               RUN_STEPS, call, start, np.round(final, 6).tolist(), spread, AGREED, np.round(average, 6).tolist(),
               note))
    start = [[0.3, 0.1], [0.0, 0.0], [-0.2, 0.4], [0.1, -0.3]]
    history, call = _run(student, LINE, start)
    moved = max(math.hypot(v[0] - start[0][0], v[1] - start[0][1]) for v in history[0])
    expect(moved <= 1e-12, "on the directed line robot 0 hears no one, so it keeps V_0 = {}; with {} steps of {} "
           "its velocity moved by up to {:.3g} m/s".format(start[0], RUN_STEPS, call, moved))
    final = np.array([samples[-1] for samples in history])
    behind = float(np.max(np.hypot(final[:, 0] - start[0][0], final[:, 1] - start[0][1])))
    expect(behind <= AGREED, "after {} steps of {} from V = {} the robots move at {}; everyone should end within "
           "{:g} m/s of robot 0's V_0 = {} (the root's velocity wins); the farthest is {:.3g} m/s away".format(
               RUN_STEPS, call, start, np.round(final, 6).tolist(), AGREED, start[0], behind))
