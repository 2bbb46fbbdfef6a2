"""Checks of the exercise "CMAC addressing and the update rule" against mmlab.control.cmac.Cmac."""
import numpy as np

from mmlab.control.cmac import Cmac, thesis_config
from mmlab.grading import CheckFailed, as_array, call_text, check, expect, expect_close, random_inputs
from mmlab import dynamics
from mmlab.params import preset

TITLE = "CMAC addressing and the update rule"
FUNCTIONS = ("quantise", "spline_field", "cell_addresses", "cmac_output", "update_rows", "persistent_rows")

# Inputs (v_c, omega_c) with the ranges of scenarios/base_smc_cmac_circle.yaml (assumed there: 5 km/h and
# 2 rad/s, sources.html#cmac-inputs); Q = 6, learning rate 0.2 and decay 0.001 from thesis Table 7.1.  L = 16 layers and
# N = 1024 rows are this exercise's choice (small arrays; the thesis's base CMAC has 150 and 5000).
LOW, HIGH = [-1.4, -2.0], [1.4, 2.0]
LAYERS, HASH_SIZE, DIVISIONS = 16, 1024, 6
RATE, DECAY = 0.2, 0.001
CONFIG = thesis_config(2, 2, HASH_SIZE, LOW, HIGH, layers=LAYERS, divisions=DIVISIONS, seed=1)
NET = Cmac(CONFIG)  # its tables are read-only; the runs below use fresh weight memories
OFFSETS, HASH_TABLE = np.array(NET.offsets), np.array(NET.hash_table)
UGV = preset("thesis-ugv")  # the base alone: hbar = [-m d omega^2, m d v omega], m d = 50 kg x 0.2 m
TRAINING_STEPS, TRAINING_SEED, RMS_LIMIT = 1500, 41, 4.0  # the lab's update reaches 2.70 on this run
PERSISTENT_STEPS, PERSISTENT_DECAY, PERSISTENT_S, PERSISTENT_X = 200, 0.1, [4.0, -3.0], [0.3, -0.5]


def _inputs(seed, count, spread=1.0):
    """Random inputs in the ranges (scaled by spread about the centre), 4 decimals (readable messages)."""
    low, high = np.array(LOW) * spread, np.array(HIGH) * spread
    return np.round(random_inputs(seed, count, low, high), 4).tolist()


def _reference_quantise(x):
    """Cells and fractions as Cmac.activate forms them (mmlab.control.cmac's module docstring)."""
    u = [min(max((float(v) - lo) / (hi - lo), 0.0), 1.0) for v, lo, hi in zip(x, LOW, HIGH)]
    position = OFFSETS + np.array(u)[:, np.newaxis] * (DIVISIONS - 1)
    cells = np.floor(position)
    return cells.astype(np.int64), position - cells


def _pair(got, call, shape):
    """The two arrays of a [cells, fractions] answer, or CheckFailed saying what came back."""
    if isinstance(got, np.ndarray) and got.ndim == 3 and got.shape[0] == 2:
        got = [got[0], got[1]]
    if not isinstance(got, list) or len(got) != 2:
        raise CheckFailed("{} must return [cells, fractions], two arrays; it returned {}".format(
            call, type(got).__name__ if not isinstance(got, list) else "a list of {}".format(len(got))))
    return as_array(got[0], shape, call + "[0] (cells)"), as_array(got[1], shape, call + "[1] (fractions)")


@check("quantise: the centre, the corners, inputs outside the range, and 20 random inputs", points=2,
       hint="scale and clip first, u = (x - low) / (high - low) in [0, 1]; then p = u (Q - 1) + offset for every "
            "layer (offsets has one column per layer), cell = floor(p), fraction = p - cell")
def quantise_values(student):
    cases = [[0.0, 0.0], LOW, HIGH, [0.7, -1.0], [2.0, -3.0], [-9.0, 2.5]] + _inputs(42, 20, spread=1.2)
    shape = (2, LAYERS)
    for x in cases:
        call = call_text("quantise", x, LOW, HIGH, DIVISIONS, "offsets (2 x {})".format(LAYERS))
        cells, fractions = _pair(student.quantise(x, LOW, HIGH, DIVISIONS, OFFSETS), call, shape)
        want_cells, want_fractions = _reference_quantise(x)
        expect_close(cells, want_cells, call + " cells", rtol=0.0, atol=1e-12)
        expect_close(fractions, want_fractions, call + " fractions", rtol=0.0, atol=1e-12)


@check("spline_field: hand values, then the basis of Cmac.activate at 20 inputs", points=1,
       hint="xi_j is a product over the inputs (axis 0 of fractions) of 16 h^2 (1 - h)^2: 1 in the middle of a "
            "cell (h = 0.5), 0 at its edges, one value per layer")
def spline_values(student):
    hand = [
        (np.full((2, 4), 0.5), np.ones(4)),
        (np.array([[0.0, 0.5, 0.25, 0.75], [0.5, 0.0, 0.25, 0.5]]), np.array([0.0, 0.0, 0.5625 ** 2, 0.5625])),
    ]
    for fractions, want in hand:
        expect_close(student.spline_field(fractions), want, call_text("spline_field", fractions), rtol=1e-9,
                     atol=1e-12)
    for x in _inputs(43, 20):
        _, fractions = _reference_quantise(x)
        want = NET.activate(x).basis
        expect_close(student.spline_field(fractions), want,
                     "spline_field(fractions of quantise at x = {})".format(x), rtol=1e-9, atol=1e-12)


@check("cell_addresses: the addresses of Cmac.activate at the centre, a corner and 20 random inputs", points=2,
       hint="N_L = hash_size // L rows per layer; layer j's address is j N_L plus (the sum over the inputs of "
            "hash_table[i, j, cells[i, j]]) mod N_L, computed in integers")
def address_values(student):
    for x in [[0.0, 0.0], HIGH] + _inputs(44, 20, spread=1.1):
        cells, _ = _reference_quantise(x)
        want = NET.activate(x).addresses
        call = "cell_addresses(cells of x = {}, hash_table (2 x {} x {}), {})".format(x, LAYERS, DIVISIONS, HASH_SIZE)
        got = as_array(student.cell_addresses(cells, HASH_TABLE, HASH_SIZE), (LAYERS,), call)
        expect_close(got, want, call, rtol=0.0, atol=0.0)


@check("cmac_output and update_rows: Cmac.output and Cmac.adapt on random weights and surfaces", points=2,
       hint="f_hat = sum_j xi_j W[a_j] (a dot product of the basis with the rows); the update is "
            "rows + rate (xi_j s - decay ||s|| rows), ||s|| the norm of the whole s, the decay on every row")
def output_and_update(student):
    generator = np.random.RandomState(45)
    net = Cmac(CONFIG, weights=np.round(generator.normal(0.0, 5.0, (HASH_SIZE, 2)), 4))
    for k, x in enumerate(_inputs(46, 12)):
        active = net.activate(x)
        rows = net.active_rows(active)
        expect_close(student.cmac_output(rows, active.basis), net.output(active, rows),
                     "cmac_output(rows at x = {}, basis at x = {})".format(x, x), rtol=1e-9, atol=1e-9)
        s = np.round(generator.normal(0.0, 5.0, 2), 4)
        twin = net.clone()
        twin.adapt(active, s)
        want = twin.weights[active.addresses]
        expect_close(student.update_rows(rows, active.basis, s, RATE, DECAY), want,
                     "update_rows(rows at x = {}, basis, s = {}, {}, {})".format(x, s.tolist(), RATE, DECAY),
                     rtol=1e-9, atol=1e-9)
    rows = np.round(generator.normal(0.0, 5.0, (LAYERS, 2)), 4)  # a zero basis: the decay alone acts
    s, decay = [30.0, -40.0], 0.02
    factor = 1.0 - RATE * decay * 50.0
    expect_close(student.update_rows(rows, np.zeros(LAYERS), s, RATE, decay), rows * factor,
                 "update_rows(rows, basis = zeros, s = {}, {}, {}): the decay alone scales every row by "
                 "1 - rate decay ||s|| = {:g}".format(s, RATE, decay, factor), rtol=1e-9, atol=1e-9)


def _drive_updates(student, net, x_list, target, rate, decay):
    """Run the update rule over the inputs; the check keeps the weight memory. Returns the net.

    Every step is held against Cmac.adapt on the same rows with this rate and decay (as output_and_update).
    """
    limit = 1e6
    lab = Cmac(net.config._replace(learning_rate=rate, decay=decay))  # scratch: adapt writes its rows here
    for k, x in enumerate(x_list):
        active = net.activate(x)
        rows = net.active_rows(active)
        s = target(x) - net.output(active, rows) if callable(target) else np.asarray(target, dtype=float)
        call = "update_rows(rows at x = {}, basis, s = {}, {}, {}) at step {}".format(
            x, np.round(s, 6).tolist(), rate, decay, k)
        new = as_array(student.update_rows(rows, active.basis, s, rate, decay), (LAYERS, 2), call)
        if not np.all(np.isfinite(new)) or np.max(np.abs(new)) > limit:
            raise CheckFailed("{} returned rows up to {:.3g}: the weights blew up (they should learn, not grow)".format(
                call, float(np.max(np.abs(new)))))
        lab.adapt(active, s, rows)
        expect_close(new, lab.weights[active.addresses], call, rtol=1e-9, atol=1e-9)
        net.weights[active.addresses] = new
    return net


def _bias(x):
    """The base's centripetal and Coriolis terms hbar(v, omega) (the reduced model's first two rows)."""
    return dynamics.reduced(np.zeros(6), [x[0], x[1], 0.0, 0.0, 0.0], UGV)[1][:2]


@check("training: 1500 samples of the base's centripetal terms bring the grid RMS error below 4", points=3,
       time_limit=10.0,
       hint="with s = f - f_hat the update must move f_hat towards f: each active row by +rate xi_j s "
            "(the basis weights the step), minus the small decay")
def training(student):
    grid = np.array([[v, w] for v in np.linspace(LOW[0], HIGH[0], 21) for w in np.linspace(LOW[1], HIGH[1], 21)])
    targets = np.array([_bias(x) for x in grid])
    net = Cmac(CONFIG)
    before = net.rms_error(grid, targets)
    samples = random_inputs(TRAINING_SEED, TRAINING_STEPS, LOW, HIGH).tolist()
    _drive_updates(student, net, samples, _bias, RATE, DECAY)
    after = net.rms_error(grid, targets)
    expect(after < RMS_LIMIT, "after {} training steps with your update_rows the RMS error over the grid is {:.4g} "
           "(it was {:.4g} before training); expected below {:g}".format(TRAINING_STEPS, after, before, RMS_LIMIT))
    return "RMS error {:.4g} after training (from {:.4g})".format(after, before)


@check("a persistent s: with your update_rows the decay holds the active rows where the update stops changing them",
       points=1, time_limit=5.0,
       hint="without the decay a persistent s makes the weights grow without end (the drift the thesis warns of "
            "after eq. 7.28); with -decay ||s|| W[a_j] in the update they settle where the two terms cancel")
def persistent_surface(student):
    net = Cmac(CONFIG)
    _drive_updates(student, net, [PERSISTENT_X] * PERSISTENT_STEPS, PERSISTENT_S, RATE, PERSISTENT_DECAY)
    active = net.activate(PERSISTENT_X)
    s = np.array(PERSISTENT_S)
    want = active.basis[:, np.newaxis] * s / (PERSISTENT_DECAY * np.linalg.norm(s))
    got = net.weights[active.addresses]
    expect_close(got, want, "the active rows after {} updates with s = {} at x = {} (rate {}, decay {})".format(
        PERSISTENT_STEPS, PERSISTENT_S, PERSISTENT_X, RATE, PERSISTENT_DECAY), rtol=1e-6, atol=1e-6)


# persistent_rows: (input, s, decay); the lab's adapt runs at two learning rates until the rows stop changing.
PERSISTENT_CASES = [([0.3, -0.5], [4.0, -3.0], 0.1), ([0.0, 0.0], [-2.0, 1.5], 0.2), ([1.1, 1.7], [0.5, 6.0], 0.05),
                    ([-0.9, 0.4], [-3.0, -4.0], 0.15)]
SETTLE_RATES, SETTLE_STEPS = (0.5, 1.0), 200  # the slowest case shrinks its distance 0.85-fold a step


def _settled_rows(x, s, decay, rate):
    """The active rows after the lab's Cmac.adapt has run SETTLE_STEPS times at x with this s, from zero weights."""
    net = Cmac(CONFIG._replace(learning_rate=rate, decay=decay))
    active = net.activate(x)
    for _ in range(SETTLE_STEPS):
        net.adapt(active, np.asarray(s, dtype=float))
    return active, net.weights[active.addresses]


@check("persistent_rows: where the lab's Cmac.adapt settles under a persistent s, at 4 inputs and two learning rates",
       points=2,
       hint="the rows stop changing when the learning term and the decay cancel, xi_j s = decay ||s|| W[a_j]; the "
            "learning rate only sets how fast they get there")
def persistent_rows_values(student):
    for x, s, decay in PERSISTENT_CASES:
        for rate in SETTLE_RATES:
            active, want = _settled_rows(x, s, decay, rate)
            call = "persistent_rows(basis at x = {}, s = {}, {})".format(x, s, decay)
            expect_close(student.persistent_rows(active.basis, s, decay), want,
                         "{}, compared with the rows the lab's update settles at after {} steps with learning rate "
                         "{:g},".format(call, SETTLE_STEPS, rate), rtol=1e-9, atol=1e-9)
