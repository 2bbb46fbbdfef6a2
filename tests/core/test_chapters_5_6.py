"""The numbers chapters 5 and 6 state that the lab computes or measures, held against the lab's code.

Each test reads the number out of the page's text (whitespace folded, so a re-wrapped line does not
matter), computes it with mmlab, and asserts the two agree to the digits the page prints: a change of
the code, a scenario or the prose that breaks the agreement fails here.
"""
import itertools
import math
import re

import numpy as np
import pytest

from mmlab.control import cmac as cmac_module
from mmlab.control.sliding_mode import ultimate_bound
from mmlab.figures.control import circle_reference, linearised_error_matrix, slow_pole
from mmlab.figures.registry import scenario
from mmlab.params import preset
from mmlab.sim import run

from conftest import ROOT


def page(name):
    """A chapter's Markdown with every run of whitespace folded to one space."""
    return re.sub(r"\s+", " ", (ROOT / "pages" / name).read_text(encoding="utf-8"))


CH5, CH6 = page("05-base-control.md"), page("06-sliding-cmac.md")


def stated(text, pattern):
    """The numbers the regex ``pattern`` captures in ``text`` (it must match exactly once), as floats."""
    found = re.findall(pattern, text)
    assert len(found) == 1, "{!r} matches {} times in the page".format(pattern, len(found))
    values = found[0] if isinstance(found[0], tuple) else (found[0],)
    return [float(v) for v in values]


def printed(value, digits):
    """``value`` rounded as the page prints it, to ``digits`` decimals."""
    return round(value, digits)


def metrics(name, overrides=None):
    return run(scenario(name, overrides)).metrics


def after(trace, start):
    """The samples of a trace after ``start`` seconds: a boolean mask."""
    return trace.series["t"] > start


# --- chapter 5 -------------------------------------------------------------------------------------

def test_the_critical_gain_is_a_double_pole_at_minus_k3_over_2_per_metre():
    v_r, omega_r, (k1, k2, k3), _ = circle_reference()
    assert k2 == k3 * k3 / 4.0  # the scenario's K2 is the critical one
    pair = np.linalg.eigvals(linearised_error_matrix(v_r, 0.0, (k1, k2, k3))[1:, 1:])
    assert np.allclose(pair / v_r, -k3 / 2.0, atol=1e-4)
    per_metre, = stated(CH5, r"a double pole at \$-K_3/2 = -(\d+)\$ per metre")
    assert per_metre == k3 / 2.0


def test_the_linearised_matrix_is_the_pages_first_order_error_dynamics():
    v_r, omega_r, (k1, k2, k3), _ = circle_reference()
    expected = np.array([[-k1, omega_r, 0.0], [-omega_r, 0.0, v_r], [0.0, -k2 * v_r, -k3 * v_r]])
    assert np.allclose(linearised_error_matrix(v_r, omega_r, (k1, k2, k3)), expected, atol=1e-7)


def test_the_weak_k2_slow_poles_remaining_fractions_and_the_measured_decay():
    weak, = stated(CH5, r"with a weak \$K_2 = ([\d.]+)\\ \\mathrm\{m\^\{-2\}\}\$")
    v_r, omega_r, (k1, _, k3), duration = circle_reference()
    straight = slow_pole(linearised_error_matrix(v_r, 0.0, (k1, weak, k3)))
    circle = slow_pole(linearised_error_matrix(v_r, omega_r, (k1, weak, k3)))
    pole, per_metre, left, length = stated(
        CH5, r"the slow pole ([\d.]+) 1/s \(([\d.]+) per metre\), which would leave (\d+) % of the lateral "
             r"error after the run's ([\d.]+) m")
    assert (pole, per_metre) == (printed(straight, 3), printed(straight / v_r, 3))
    assert left == round(100 * math.exp(-straight * duration)) and length == v_r * duration
    # the issue's "about 0.032 1/s, about 40 % left" is this straight-path value
    assert printed(straight, 3) == 0.032 and 0.40 <= math.exp(-straight * duration) <= 0.45
    # the circle: the coupling adds about omega_r^2/K1 to the slow pole
    pole, left = stated(CH5, r"slow pole of ([\d.]+) 1/s, which leaves (\d+) % of the slow mode after")
    assert pole == printed(circle, 3) and left == round(100 * math.exp(-circle * duration))
    assert abs(circle - (weak * v_r / k3 + omega_r ** 2 / k1)) < 0.1 * circle
    # the run
    trace = run(scenario("base_circle.yaml", {"controller.gains.K2": weak}))
    t, e2 = trace.series["t"], trace.series["error"][:, 1]
    fit_from, = stated(CH5, r"a fit of \$\\log\|e_2\|\$ from (\d+) s to the end")
    late = t >= fit_from
    measured = -np.polyfit(t[late], np.log(np.abs(e2[late])), 1)[0]
    decay, = stated(CH5, r"\$e_2\$ decays at ([\d.]+) 1/s")
    assert decay == printed(measured, 3) == printed(circle, 3)
    end_cm, share, start_cm = stated(CH5, r"it ends at ([\d.]+) cm, (\d+) % of its ([\d.]+) cm start")
    assert end_cm == printed(100 * abs(e2[-1]), 2) and start_cm == printed(100 * abs(e2[0]), 1)
    assert share == round(100 * abs(e2[-1] / e2[0]))
    # "still about 1 cm at the end of the lap" (the kinematic widget's first thing to try)
    assert "still about 1 cm at the end of the lap" in CH5 and 0.008 < abs(e2[-1]) < 0.012


def test_the_kinematic_widgets_things_to_try():
    base = metrics("base_circle.yaml")
    turned = metrics("base_circle.yaml", {"initial_offset.heading": 2.5})
    assert not turned["diverged"] and turned["settle_time"] > base["settle_time"]  # converges, later
    slow = metrics("base_circle.yaml", {"simulation.dt": 0.2})
    assert not slow["diverged"]
    assert metrics("base_circle.yaml", {"simulation.dt": 0.2, "controller.gains.K1": 15.0})["diverged"]
    assert "once $K_1\\Delta t > 2$" in CH5 and 15.0 * 0.2 > 2.0 > 2.0 * 0.2


def test_the_baseline_against_the_sliding_mode_loop_and_its_things_to_try():
    pd = metrics("base_kinematic_pd_circle.yaml")
    smc = metrics("base_smc_cmac_circle.yaml")
    times, = stated(CH5, r"its RMS position error is about (\d+) times the sliding-mode loop's")
    assert times == round(pd["tracking_error_rms"] / smc["tracking_error_rms"])
    quiet = metrics("base_kinematic_pd_circle.yaml", {"disturbance.amplitude.tau_R": 0.0,
                                                     "disturbance.amplitude.tau_L": 0.0})
    with_disturbance, without = stated(CH5, r"the RMS position error only drops from ([\d.]+) cm to ([\d.]+) cm")
    assert with_disturbance == printed(100 * pd["tracking_error_rms"], 1)
    assert without == printed(100 * quiet["tracking_error_rms"], 1)
    stiff_v = metrics("base_kinematic_pd_circle.yaml", {"controller.kp.v": 1000.0})
    stiff = metrics("base_kinematic_pd_circle.yaml", {"controller.kp.v": 1000.0, "controller.kp.omega": 70.0})
    hardly, both = stated(CH5, r"it hardly changes \(([\d.]+) cm\).*? as well: ([\d.]+) cm")
    assert hardly == printed(100 * stiff_v["tracking_error_rms"], 1)
    assert both == printed(100 * stiff["tracking_error_rms"], 1)


def test_the_torque_loops_settling_times_and_gains():
    small, middle, large = stated(CH5, r"about (\d+) s at 0\.5 m, (\d+) s at 1 m and under (\d+) s at 2 m")
    settle = [metrics("base_smc_cmac_circle_offset.yaml", {"reference.radius": r})["settle_time"]
              for r in (0.5, 1.0, 2.0)]
    assert round(settle[0]) == small and round(settle[1]) == middle and settle[2] < large
    assert settle[0] < 10.0 and settle[1] < 10.0  # within claim C6's window
    weak = metrics("base_smc_cmac_circle_offset.yaml", {"controller.gains.K2": 0.5})
    assert weak.get("settle_time") is None  # "never gets into the band during the run"
    trace = run(scenario("base_smc_cmac_circle_offset.yaml", {"controller.gains.K3": 1.0}))
    swing, = stated(CH5, r"\$e_2\$ swings about (\d+) cm to the other side of the path")
    assert round(-100 * float(np.min(trace.series["error"][:, 1])), -1) == swing
    assert trace.metrics.get("settle_time") is None
    ratio, = stated(CH5, r"damping ratio \$K_3/\(2\\sqrt\{K_2\}\) = ([\d.]+)\$")
    assert ratio == 1.0 / (2.0 * math.sqrt(4.0))


# --- chapter 6 -------------------------------------------------------------------------------------

def test_the_residual_band_of_the_boundary_layer():
    sc = scenario("base_smc_cmac_circle.yaml")
    d_max, delta = sc.get("controller.d_max"), sc.get("controller.boundary_layer")
    k_min = min(sc.get("controller.feedback_gain.v"), sc.get("controller.feedback_gain.omega"))
    level, alone, with_feedback = stated(
        CH6, r"and \$D = (\d+)\$ the band is ([\d.]+) from the robust term alone and ([\d.]+) with the smallest")
    assert level == d_max / 2.0
    assert alone == printed(ultimate_bound(level, 0.0, d_max, delta), 3) == printed(delta, 3)
    assert with_feedback == printed(ultimate_bound(level, k_min, d_max, delta), 3)


def test_the_disturbance_exceeds_the_bound_in_the_push_channel():
    sc = scenario("base_smc_cmac_circle.yaml")
    robot = preset("thesis-ugv")
    r, half = robot.wheel_radius, 0.5 * robot.track_width
    a = [sc.get("disturbance.amplitude.tau_R"), sc.get("disturbance.amplitude.tau_L")]
    phase = [sc.get("disturbance.phase.tau_R"), sc.get("disturbance.phase.tau_L")]
    t = np.linspace(0.0, 2.0 * math.pi / sc.get("disturbance.angular_frequency"), 2001)
    right, left = (a[k] * np.sin(sc.get("disturbance.angular_frequency") * t + phase[k]) for k in range(2))
    push, moment = np.max(np.abs((right + left) / r)), np.max(np.abs(half * (right - left) / r))
    newtons, newton_metres = stated(CH6, r"push the base with up to (\d+) N along its heading, far above "
                                         r"\$d_\{\\max\} = 2\$, and turn it with up to (\d+) N m")
    assert newtons == round(push) and newton_metres == round(moment)
    assert push > sc.get("controller.d_max")


def surface_after(overrides, start=10.0):
    """(RMS, largest) of ||s|| after ``start`` s, and the RMS step-to-step change of the torques."""
    trace = run(scenario("base_smc_cmac_circle_offset.yaml", overrides))
    late = after(trace, start)
    norms = np.linalg.norm(trace.series["s"][late], axis=1)
    tau = trace.series["tau"][late]
    return (float(np.sqrt(np.mean(norms ** 2))), float(np.max(norms)),
            float(np.sqrt(np.mean(np.diff(tau, axis=0) ** 2))), trace.metrics)


def test_the_boundary_layers_residual_and_chatter_as_measured():
    zero, default, wide = stated(CH6, r"after 10 s the RMS of \$\\lVert s\\rVert\$ is ([\d.]+) with \$\\delta = 0\$, "
                                      r"([\d.]+) with 0\.05 and ([\d.]+) with 0\.2")
    runs = {d: surface_after({"controller.boundary_layer": d}) for d in (0.0, 0.05, 0.2)}
    assert (zero, default, wide) == tuple(printed(runs[d][0], 3) for d in (0.0, 0.05, 0.2))
    rough, smooth = stated(CH6, r"is ([\d.]+) N m with \$\\delta = 0\$ and ([\d.]+) N m with \$\\delta = 0\.05\$, "
                                r"eight times less")
    assert rough == printed(runs[0.0][2], 3) and smooth == printed(runs[0.05][2], 4)
    assert round(runs[0.0][2] / runs[0.05][2]) == 8
    assert "(the step-to-step change grows eightfold)" in CH6


def test_the_cmac_widgets_things_to_try():
    base = surface_after({})
    none = surface_after({"controller.feedforward": "none"})
    exact = surface_after({"controller.feedforward": "exact_model"})
    offline = surface_after({"controller.cmac.online": False})
    before, without = stated(CH6, r"the RMS of \$\\lVert s\\rVert\$ rises from ([\d.]+) to ([\d.]+), and the feedback")
    assert (before, without) == (printed(base[0], 3), printed(none[0], 3))
    shrinks, = stated(CH6, r"it shrinks \(([\d.]+) after 10 s\)")
    assert shrinks == printed(exact[0], 3)
    largest, frozen = stated(CH6, r"largest \$\\lVert s\\rVert\$ after 10 s\. Observe: it rises from ([\d.]+) to ([\d.]+)\.")
    assert (largest, frozen) == (printed(base[1], 3), printed(offline[1], 3))
    heavier = metrics("base_smc_cmac_circle_offset.yaml", {"plant.mass_scale": 1.5})
    nominal, heavy = stated(CH6, r"the RMS position error rises only from ([\d.]+) cm to ([\d.]+) cm")
    assert nominal == printed(100 * base[3]["tracking_error_rms"], 2)
    assert heavy == printed(100 * heavier["tracking_error_rms"], 2)


def test_the_cmacs_virtual_cells_per_weight():
    sc = scenario("base_smc_cmac_circle.yaml")
    layers, divisions, size = (sc.get("controller.cmac." + k) for k in ("layers", "divisions", "hash_size"))
    config = cmac_module.thesis_config(4, 2, size, [0.0] * 4, [1.0] * 4, layers=layers, divisions=divisions)
    net = cmac_module.Cmac(config)
    rows = size // layers
    cells = np.array(list(itertools.product(range(divisions), repeat=4)))
    # every cell of every layer, addressed the lab's way (mod within the layer's own segment)
    counts = np.array([np.bincount(sum(net.hash_table[i, j, cells[:, i]] for i in range(4)) % rows, minlength=rows)
                       for j in range(layers)])
    per_layer, segment, mean, low, high, unused = stated(
        CH6, r"each layer has \$6\^4 = (\d+)\$ cells, and they share the layer's \$N_L = (\d+)\$ rows: on average "
             r"([\d.]+) input cells are stored in one weight \(between (\d+) and (\d+) with the lab's table\), and "
             r"the last (\d+) of the 5000 rows")
    assert per_layer == divisions ** 4 and segment == rows and unused == size - layers * rows
    assert mean == printed(counts.mean(), 1) and (low, high) == (counts.min(), counts.max())
    # the address the page writes is the lab's: a_j = j N_L + (sum_i H[i, j, c_ij]) mod N_L
    assert "a_j = j\\,N_L + \\Big(\\sum_i H[i, j, c_{ij}]\\Big) \\bmod N_L" in CH6
    x = [0.3, 0.7, 0.1, 0.9]
    active = net.activate(x)
    position = net.offsets + np.array(x)[:, None] * (divisions - 1)
    c = np.floor(position).astype(int)
    mine = np.arange(layers) * rows + sum(net.hash_table[i, np.arange(layers), c[i]] for i in range(4)) % rows
    assert np.array_equal(mine, active.addresses)
    # the summary's rounding of it
    assert "about 39 cells per weight" in CH6 and round(counts.mean()) == 39


@pytest.mark.parametrize("text, claim", [
    (CH5, "Neither the thesis nor the lab proves that the cascade"),
    (CH6, "\\bar E(\\tau + \\tau_d) = \\bar E\\tau + \\bar\\tau_d"),
])
def test_the_pages_say_what_the_issue_asks(text, claim):
    assert claim in text
