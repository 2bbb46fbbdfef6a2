"""The numbers chapter 12 (teleoperation under delay: paper 2's master side, the channels, the environment and its
estimator) states: each computed here with the lab's code and read out of the page text where the page prints it,
so that neither the prose nor the lab can change alone.  The runs are the session's shared ones
(conftest.claim_runs), in the lab's engine without the comparison unless a check needs pymunk; the figures' data
are the figure module's own; the sources chapter's teleoperation item and the notation table's teleoperation rows
are checked against the scenario files and the code they name.
"""
import math
import re

import numpy as np

from conftest import ROOT, SCENARIOS, claim_runs, pymunk_world_class
from page_text import NUMBER, ChapterText, find, item, says, shown
from mmlab.control import teleoperation as tele
from mmlab.figures import teleoperation as figure
from mmlab.model import master_arm
from mmlab.params import master_preset
from mmlab.scenarios import load_file
from mmlab.sim import teleoperation as sim

CH12 = (ROOT / "pages" / "12-teleoperation.md").read_text(encoding="utf-8")
SOURCES = (ROOT / "pages" / "90-sources.md").read_text(encoding="utf-8")
NOTATION = (ROOT / "pages" / "91-notation.md").read_text(encoding="utf-8")
NO_COMPARE = {"simulation.compare_engine": "none"}
DEFAULT, REFLECTION, ACTIVE = "teleoperation.yaml", "teleoperation_reflection.yaml", "teleoperation_active.yaml"
RICH, POOR, NOISY = "contact_estimation.yaml", "contact_estimation_poor.yaml", "contact_estimation_noisy.yaml"
PARAMETERS = ("B1", "B2", "K1", "K2", "C1", "C2")


# --- reading the page -----------------------------------------------------------------------------------------

PAGE = ChapterText(CH12)
step, things_to_try, widgets = PAGE.step, PAGE.things_to_try, PAGE.widgets


def alt(figure_id):
    return find(r"id: " + figure_id + r"\n.*?alt: \"(.*?)\"\n", CH12).group(1)


def sources_item(anchor):
    start = SOURCES.index("{#" + anchor + "}")
    end = re.search(r"\n##", SOURCES[start:])
    return SOURCES[start:] if end is None else SOURCES[start:start + end.start()]


def run(name, overrides=None):
    """The session's shared run of ``name`` with ``overrides`` (a teleoperation file without the comparison)."""
    extra = dict(NO_COMPARE) if name.startswith("teleoperation") else {}
    extra.update(overrides or {})
    return claim_runs().run(name, extra)


def value(path, name=DEFAULT):
    return load_file(SCENARIOS / name).get(path)


def why(path, name=DEFAULT):
    return load_file(SCENARIOS / name).provenance[path]["why"]


def settle(trace, name):
    """When estimate ``name`` (B1, ...) of a contact run comes within 5 % for good (None: not by the end)."""
    return trace.metrics["estimate_settle_time"][PARAMETERS.index(name)]


def final(trace, name):
    return trace.metrics["estimate_final"][PARAMETERS.index(name)]


def excitation_floor(trace, t0, t1, axis=0):
    """The smallest eigenvalue of eq. 34's integral of phi_f phi_f^T over [t0, t1) on ``axis`` of a contact run,
    phi_f = [filtered velocity, filtered displacement, 1] (the trace's filtered regressor), by the rectangle rule."""
    s = trace.series
    t = s["t"]
    inside = (t >= t0) & (t < t1)
    phi = np.stack([s["filtered_velocity"][inside, axis], s["filtered_position"][inside, axis],
                    np.ones(int(np.sum(inside)))], axis=1)
    return float(np.linalg.eigvalsh(phi.T @ phi * float(t[1] - t[0]))[0])


def ripple(trace, axis, window=0.05):
    """(RMS of the environment force on ``axis``, RMS of what a ``window`` [s] running mean removes from it) [N],
    the ends of the record (one window each) left out."""
    s = trace.series
    force = s["environment_force"][:, axis]
    n = int(round(window / float(s["t"][1] - s["t"][0])))
    smooth = np.convolve(force, np.ones(n) / n, mode="same")
    return float(np.sqrt(np.mean(force ** 2))), float(np.sqrt(np.mean((force - smooth)[n:-n] ** 2)))


# --- the widgets: their scenarios, views and controls exist ------------------------------------------------------

def test_every_widget_names_a_scenario_its_views_and_controls_that_exist():
    from mmlab.viz import contact_estimation as contact_view
    from mmlab.viz import teleoperation as tele_view
    from mmlab.worker import control_specs

    found = widgets()
    assert set(found) == {"reflection", "rich", "poor", "noisy", "whole", "active"}
    brief = dict(NO_COMPARE, **{"simulation.duration": 0.2, "channel.delay": 0.1})
    short = claim_runs().run(DEFAULT, brief)
    tele_views = set(tele_view.payload(claim_runs().scenario(DEFAULT, brief), short)["views"])
    contact = claim_runs().scenario(RICH, {"simulation.duration": 0.1})
    contact_views = set(contact_view.payload(contact, claim_runs().run(RICH, {"simulation.duration": 0.1}))["views"])
    for widget, spec in found.items():
        scenario = load_file(SCENARIOS / spec["scenario"])
        views = tele_views if scenario.kind == "teleoperation" else contact_views
        assert scenario.kind in ("teleoperation", "contact_estimation"), widget
        assert set(spec["views"]) <= views, (widget, set(spec["views"]) - views)
        specs = control_specs(scenario, spec["controls"])
        assert [s["path"] for s in specs] == spec["controls"]
        tries = things_to_try(widget)
        assert "*Observe:*" in tries and "*Why:*" in tries, widget
    # the brief's controls and views on the whole system
    assert found["whole"]["controls"] == ["channel.delay", "communication.delay", "human.amplitude",
                                          "environment.damping", "environment.stiffness", "channel.feedback"]
    assert {"topdown", "master", "metrics"} <= set(found["whole"]["views"])


# --- the setting ------------------------------------------------------------------------------------------------

def test_the_setting_as_the_page_states_it():
    text = step("One operator, one master, a team far away")
    assert value("team.count") == 3 and says("the default team of chapter 11, $N = 3$", text)
    assert shown(value("channel.delay"), find(r"\(paper 2: \$T = ([\d.]+)\$ s; the lab's runs try 0 to 1 s\)",
                                              text).group(1))
    assert float(find(r"k_m = (\d+) ,", text).group(1)) == value("channel.position_scale")
    assert float(find(r"\*\*prediction\*\*\), from which the master computes the force itself\. The operator feels "
                      r"\$k_f = ([\d.]+)\$ times it", text).group(1)) == value("channel.force_scale")
    found = find(r"in the default run it moves (\d+) m before \$T\$", text)
    still = run(DEFAULT).metrics["object_still_before_delay"]
    assert float(found.group(1)) == 0.0 and still < 1e-12                    # measured 1.6e-18 m
    # the architecture figure draws the scenario's values
    svg = figure.architecture_figure()
    assert "delay T = {:g} s".format(value("channel.delay")) in svg and "A = {:g}".format(value("human.amplitude")) in svg
    text_alt = alt("teleoperation-architecture")
    assert says("with A = {:g}".format(value("human.amplitude")), text_alt)
    assert says("delay T = {:g} s, to the slave site".format(value("channel.delay")), text_alt)
    assert says("the team of {} robots".format(value("team.count")), text_alt)


# --- the master -------------------------------------------------------------------------------------------------

def test_the_master_as_the_page_states_it():
    text = step("The master: a target model and an adaptive robust law")
    p = master_preset(value("master.preset"))
    found = find(r"Paper 2 gives its links (\d+) kg and ([\d.]+) kg m², ([\d.]+) m long with their mass centres "
                 r"([\d.]+) m out", text)
    assert float(found.group(1)) == p.m1 == p.m2 and float(found.group(2)) == p.I1 == p.I2
    assert float(found.group(3)) == p.L1 == p.L2 and float(found.group(4)) == p.lc1 == p.lc2
    found = find(r"The true values are \$\\theta_m = \[([\d.]+), ([\d.]+), ([\d.]+), ([\d.]+)\]\$", text)
    assert all(shown(v, t) for v, t in zip(master_arm.true_parameters(p), found.groups()))
    found = find(r"at \$q_m = \(([−-]\d+)°, (\d+)°\)\$, the hand at \$\(([\d.]+), ([−-][\d.]+)\)\$ m, half its ([\d.]+) m reach",
                 text)
    q0 = (value("master.start.q1"), value("master.start.q2"))
    assert shown(math.degrees(q0[0]), found.group(1)) and shown(math.degrees(q0[1]), found.group(2))
    hand = master_arm.forward_kinematics(q0, p)
    assert shown(hand[0], found.group(3)) and shown(hand[1], found.group(4))
    assert shown(p.L1 + p.L2, found.group(5)) and abs(math.hypot(*hand) - 0.5 * (p.L1 + p.L2)) < 1e-12
    # theta_d read as M_d = 2 I, C_d = 0.4 I; G_d's free fall
    found = find(r"as \$M_d = (\d+)I\$ kg and \$C_d = ([\d.]+)I\$ N s/m\. It drops \$G_d\$: a constant ([\d.]+) N on a "
                 r"(\d+) kg target is a free fall, which takes the target ([\d.]+) m down in ([\d.]+) s", text)
    assert value("master.target.mass") == [float(found.group(1))] * 2
    assert value("master.target.damping") == [float(found.group(2))] * 2 and value("master.target.gravity") == [0.0] * 2
    g_d = float(found.group(4)) * p.g
    assert shown(g_d, found.group(3)) and says("$G_d = [0, 2\\times9.8]$", text)
    falling = tele.TargetModel(value("master.target.mass"), value("master.target.damping"), (0.0, g_d), (0.0, 0.0))
    seconds = float(found.group(6))
    steps = int(round(seconds / 0.005))
    for _ in range(steps):
        position = falling.step((0.0, 0.0), 0.005)[0]
    assert shown(-position[1], found.group(5)) and -position[1] > 0.9 * (p.L1 + p.L2)   # measured 0.193 m
    found = find(r"\$F_h = A\[0\.5\\sin\\pi t,\\ \\sin\\pi t\]\$ N with the amplitude \$A = ([\d.]+)\$ instead of 1",
                 text)
    assert float(found.group(1)) == value("human.amplitude") and value("human.frequency") == 0.5
    found = find(r"\$k_\{m1\} = (\d+)\$ s⁻¹, \$K_p = \\mathrm\{diag\}\((\d+), ([\d.]+)\)\$ N s/m, \$\\Gamma_m = "
                 r"\\mathrm\{diag\}\((\d), (\d), (\d), (\d)\)\$; the start estimate \(about (\d+) % of the truth\), its "
                 r"bounds and \$\\sigma_m = (\d+)\$ N m/s", text)
    assert value("master.control.k_m1") == [float(found.group(1))] * 2
    assert value("master.control.K_p") == [float(found.group(2)), float(found.group(3))]
    assert value("master.control.adaptation.gain") == [float(found.group(k)) for k in (4, 5, 6, 7)]
    share = np.array(value("master.control.adaptation.initial")) / np.array(master_arm.true_parameters(p))
    assert np.all(np.abs(share - float(found.group(8)) / 100.0) <= 0.105)   # 72 %, 74 %, 80 %, 67 %
    assert float(found.group(9)) == value("master.control.robust_sigma")
    found = find(r"In the default run the hand follows its target within " + NUMBER + r" m RMS", text)
    assert shown(run(DEFAULT).metrics["master_error_rms"], found.group(1))


# --- why delay breaks force feedback ------------------------------------------------------------------------------

def _delayed_response(mass, own, damping, stiffness, round_trip, seconds=4.0, dt=1e-4):
    """An independent check of the boundary: ``m x'' + c x' + b x'(t - tau) + k x(t - tau) = 0`` integrated by
    semi-implicit Euler with a ring buffer, from x = 0, x' = 1 (at rest before); the ratio of the last second's peak
    |x'| to the first's (below 1: decaying, above: growing)."""
    lag = int(round(round_trip / dt))
    n = int(round(seconds / dt))
    xs, vs = np.zeros(n + lag + 1), np.zeros(n + lag + 1)
    vs[lag] = 1.0
    for i in range(lag, lag + n):
        a = -(own * vs[i] + damping * vs[i - lag] + stiffness * xs[i - lag]) / mass
        vs[i + 1] = vs[i] + dt * a
        xs[i + 1] = xs[i] + dt * vs[i + 1]
    second = int(round(1.0 / dt))
    return float(np.max(np.abs(vs[-second:])) / np.max(np.abs(vs[lag:lag + second])))


def test_the_delayed_damper_and_its_boundary():
    text = step("Why delay breaks force feedback")
    v = load_file(SCENARIOS / REFLECTION).values
    m = v["master"]["target"]["mass"][0]
    found = find(r"on axis 1 \$b = ([\d.]+)\\times(\d+)\\times(\d+) = (\d+)\$ N s/m and \$m = M_d = (\d+)\$ kg, so "
                 r"\$b/m = (\d+)\$ s⁻¹ and \*\*\$2T < (\d+)\$ ms\*\*", text)
    assert [float(found.group(k)) for k in (1, 2, 3)] == [v["channel"]["force_scale"], v["channel"]["position_scale"],
                                                          v["environment"]["damping"][0]]
    b1 = figure.reflected_damping(v, 0)
    assert float(found.group(4)) == b1 and float(found.group(5)) == m and float(found.group(6)) == b1 / m
    assert shown(1000.0 * figure.delayed_damping_limit(m, b1), found.group(7))
    found = find(r"Axis 2, with \$B_e = (\d+)\$ N s/m, allows \$2T < (\d+)\$ ms", text)
    assert float(found.group(1)) == v["environment"]["damping"][1]
    assert shown(1000.0 * figure.delayed_damping_limit(m, figure.reflected_damping(v, 1)), found.group(2))
    found = find(r"is a little lower, ([\d.]+) ms on axis 1", text)
    exact = figure.delayed_loop_limit(m, v["master"]["target"]["damping"][0], b1, figure.reflected_stiffness(v, 0))
    assert shown(1000.0 * exact, found.group(1))
    # the boundaries against a direct integration of the delay equation, 3 % either side
    assert _delayed_response(m, 0.0, b1, 0.0, 0.97 * figure.delayed_damping_limit(m, b1)) < 1.0
    assert _delayed_response(m, 0.0, b1, 0.0, 1.03 * figure.delayed_damping_limit(m, b1)) > 1.0
    own, spring = v["master"]["target"]["damping"][0], figure.reflected_stiffness(v, 0)
    assert _delayed_response(m, own, b1, spring, 0.97 * exact) < 1.0 < _delayed_response(m, own, b1, spring, 1.03 * exact)
    # "a delayed spring with little damping is itself unstable": at b/m = 1, the exact limit is far below pi/2 m/b
    assert figure.delayed_loop_limit(m, own, m, spring) < 0.2 * figure.delayed_damping_limit(m, m)
    assert says("Paper 2's $T = 0.5$ s is far beyond both", text) and value("channel.delay", REFLECTION) == 0.5


def test_the_reflection_runs_and_the_felt_force_error():
    text = step("Why delay breaks force feedback")
    found = find(r"Over the full (\d+) s it stays bounded at \$T\$ = 0, ([\d.]+), ([\d.]+) and ([\d.]+) s, and diverges "
                 r"from \$T = ([\d.]+)\$ s on \(at ([\d.]+) s; at \$T = ([\d.]+)\$ s already at ([\d.]+) s; at the file's "
                 r"([\d.]+) s at ([\d.]+) s\)", text)
    assert float(found.group(1)) == value("simulation.duration", REFLECTION)
    for delay in (0.0, float(found.group(2)), float(found.group(3)), float(found.group(4))):
        assert not run(REFLECTION, {"channel.delay": delay}).status["diverged"], delay
    for at, when in ((5, 6), (7, 8), (9, 10)):
        gone = run(REFLECTION, {"channel.delay": float(found.group(at))})
        assert gone.status["diverged"] and shown(gone.status["diverged_at"], found.group(when))
    assert float(found.group(9)) == value("channel.delay", REFLECTION)
    found = find(r"before the continuous model's ([\d.]+) ms each way", text)
    v = load_file(SCENARIOS / REFLECTION).values
    m = v["master"]["target"]["mass"][0]
    exact = figure.delayed_loop_limit(m, v["master"]["target"]["damping"][0], figure.reflected_damping(v, 0),
                                      figure.reflected_stiffness(v, 0))
    assert shown(500.0 * exact, found.group(1))
    # the table: the felt-force error in both modes at each delay
    rows = dict((row[0], row[1:]) for row in (
        [cell.strip() for cell in line.strip("|").split("|")] for line in text.splitlines() if line.startswith("| ")))
    delays = [float(x) for x in rows["$T$ [s]"]]
    for label, mode in (("felt-force error, reflection [N]", "reflection"), ("felt-force error, prediction [N]",
                                                                             "prediction")):
        for delay, cell in zip(delays, rows[label]):
            measured = run(REFLECTION, {"channel.delay": delay, "channel.feedback": mode}).metrics["felt_force_error"]
            assert shown(measured, cell), (mode, delay, measured, cell)
    # the measure is sim.teleoperation.felt_force_error, against an independent computation from the trace
    trace = run(REFLECTION, {"channel.delay": 0.02})
    s, values = trace.series, trace.details
    theta = values["truth"]
    k_m, k_f = values["channel"]["position_scale"], values["channel"]["force_scale"]
    image = k_m * (s["master_position"] - s["master_position"][0])
    true_now = np.stack([theta[j] * k_m * s["master_velocity"][:, j] + theta[2 + j] * image[:, j] + theta[4 + j]
                         for j in range(2)], axis=1)
    independent = float(np.sqrt(np.mean(np.sum((s["feedback_force"] - k_f * true_now) ** 2, axis=1))))
    assert abs(independent - trace.metrics["felt_force_error"]) < 1e-9
    assert says("`sim.teleoperation.felt_force_error`", text)
    reflection = [run(REFLECTION, {"channel.delay": d}).metrics["felt_force_error"] for d in (0.0, 0.025)]
    assert 4.5 < reflection[1] / reflection[0] < 5.5 and says("grows fivefold within 25 ms of delay", text)  # 5.2


def test_the_boundary_figure_is_the_runs_and_the_limits():
    v = load_file(SCENARIOS / REFLECTION).values
    m, own = v["master"]["target"]["mass"][0], v["master"]["target"]["damping"][0]
    scale = v["channel"]["force_scale"] * v["channel"]["position_scale"]
    spring = figure.reflected_stiffness(v, 0)
    runs = figure.boundary_runs()
    for damping, delay, diverged, _, _ in runs:
        limit = figure.delayed_loop_limit(m, own, scale * damping, spring)
        if diverged:   # on or above the dashed curve, or a little under it: measured 1.5 and 1.6 ms under
            assert 2.0 * delay > limit - 0.002, (damping, delay, limit)
        else:
            assert 2.0 * delay < limit, (damping, delay, limit)
    # the 4 s runs agree with the chapter's 15 s runs where both exist
    for damping, delay, diverged, _, _ in runs:
        if damping == v["environment"]["damping"][0] and delay in (0.0, 0.025, 0.03, 0.05):
            assert diverged == run(REFLECTION, {"channel.delay": delay}).status["diverged"], delay
    text = alt("teleoperation-delay-boundary")
    rings = find(r"Rings, bounded runs, at b/m = 25 for 2T = 0, 40 and 50 ms, at 37\.5 for 30 ms and at 12\.5 for 100 "
                 r"ms; crosses, diverged runs, at b/m = 25 for 2T = 60, 80 and 100 ms and at 37\.5 for 40 ms", text)
    assert rings
    drawn = sorted((scale * d / m, round(2000.0 * t), bad) for d, t, bad, _, _ in runs)
    assert drawn == sorted([(25.0, 0, False), (25.0, 40, False), (25.0, 50, False), (37.5, 30, False),
                            (12.5, 100, False), (25.0, 60, True), (25.0, 80, True), (25.0, 100, True),
                            (37.5, 40, True)])
    found = find(r"A dotted vertical at b/m = (\d+) ends on the hyperbola at (\d+) ms, labelled axis 2, and one at b/m = "
                 r"(\d+) ends at (\d+) ms, labelled axis 1", text)
    for axis, (x, y) in ((1, (1, 2)), (0, (3, 4))):
        b = figure.reflected_damping(v, axis)
        assert float(found.group(x)) == b / m and shown(1000.0 * figure.delayed_damping_limit(m, b), found.group(y))
    caption = find(r"id: teleoperation-delay-boundary\n.*?caption: \"(.*?)\"\n", CH12).group(1)
    assert says("{:g} s each".format(figure.BOUNDARY_RUN_DURATION), caption)
    svg = figure.delay_boundary_figure()
    assert "axis 1: 2T &lt; 63 ms" in svg or "axis 1: 2T < 63 ms" in svg


def test_the_reflection_widgets_things_to_try():
    tries = things_to_try("reflection")
    text = item(tries, "delay T")
    found = find(r"as in the file, ([\d.]+) s\..*?the run stops at ([\d.]+) s: the master's\s+target runs away, asking the "
                 r"payload for more than the (\d) m/s the team can follow\. \*Why:\* \$2T = (\d+)\$ s is sixteen times the "
                 r"(\d+) ms", text)
    gone = run(REFLECTION)
    assert float(found.group(1)) == value("channel.delay", REFLECTION)
    assert gone.status["diverged"] and shown(gone.status["diverged_at"], found.group(2))
    assert "runs away" in gone.status["reason"] and float(found.group(3)) == sim.MAX_PAYLOAD_SPEED
    assert float(found.group(4)) == 2 * value("channel.delay", REFLECTION)
    assert 15.5 < 2 * value("channel.delay", REFLECTION) / (float(found.group(5)) / 1000.0) < 16.5
    text = item(tries, "delay T", 2)
    found = find(r"to ([\d.]+) s\..*?the run completes its 15 s,\s+the felt-force error ([\d.]+) N\. \*Why:\* \$2T = "
                 r"(\d+)\$ ms", text)
    close = run(REFLECTION, {"channel.delay": float(found.group(1))})
    assert not close.status["diverged"] and shown(close.metrics["felt_force_error"], found.group(2))
    assert float(found.group(3)) == 2000.0 * float(found.group(1))
    text = item(tries, "delay T", 3)
    found = find(r"to ([\d.]+) s\. \*Observe:\* the run diverges at ([\d.]+) s\. \*Why:\* (\d+) ms is just under the "
                 r"continuous model's ([\d.]+) ms", text)
    gone = run(REFLECTION, {"channel.delay": float(found.group(1))})
    assert gone.status["diverged"] and shown(gone.status["diverged_at"], found.group(2))
    assert float(found.group(3)) == 2000.0 * float(found.group(1))
    v = load_file(SCENARIOS / REFLECTION).values
    m = v["master"]["target"]["mass"][0]
    assert shown(1000.0 * figure.delayed_loop_limit(m, v["master"]["target"]["damping"][0],
                                                    figure.reflected_damping(v, 0), figure.reflected_stiffness(v, 0)),
                 found.group(4))
    text = item(tries, "damping B_e")
    found = find(r"to `(\d+), (\d+)` at \$T = ([\d.]+)\$ s\..*?the run completes\. \*Why:\*\s+halving \$B_e\$ halves "
                 r"\$b/m\$ to ([\d.]+) s⁻¹ and doubles the allowed round trip to (\d+) ms", text)
    damping = [float(found.group(1)), float(found.group(2))]
    assert damping[1] == v["environment"]["damping"][1] and damping[0] == 0.5 * v["environment"]["damping"][0]
    assert not run(REFLECTION, {"channel.delay": float(found.group(3)),
                                "environment.damping": damping}).status["diverged"]
    b = v["channel"]["force_scale"] * v["channel"]["position_scale"] * damping[0]
    assert float(found.group(4)) == b / m and shown(1000.0 * figure.delayed_damping_limit(m, b), found.group(5))
    text = item(tries, "feedback")
    assert says("to `prediction` at $T = 0.5$ s. *Observe:* the run completes", text)
    assert not run(REFLECTION, {"channel.feedback": "prediction"}).status["diverged"]


# --- prediction -----------------------------------------------------------------------------------------------

def test_the_environment_order_and_the_prediction_lead():
    text = step("Sending the environment instead of its force")
    found = find(r"\$\\theta_\{\\min\} = \[(.*?)\]\$ and \$\\theta_\{\\max\} = \[(.*?)\]\$", text)
    assert [float(x) for x in found.group(1).split(",")] == value("estimator.min")
    assert [float(x) for x in found.group(2).split(",")] == value("estimator.max")
    # the order B1, B2, K1, K2, C1, C2 puts paper 2's printed environment inside the box and both C at 0
    printed = value("environment.damping", ACTIVE) + value("environment.stiffness") + value("environment.offset")
    lower, upper = value("estimator.min"), value("estimator.max")
    assert all(lo <= x <= hi for lo, x, hi in zip(lower, printed, upper))
    assert lower[4:] == upper[4:] == [0.0, 0.0]
    assert sim.true_parameters(load_file(SCENARIOS / DEFAULT).values) == value("environment.damping") + value(
        "environment.stiffness") + value("environment.offset")
    found = find(r"let \$\\hat B_2\$ go down to \$-(\d+)\$ N s/m", text)
    assert -float(found.group(1)) == lower[1] and min(lower[0], lower[2], lower[3]) == 0.0
    found = find(r"peaks with the prediction ahead by ([\d.]+) s on axis 1 and ([\d.]+) s on axis 2.*?with \$T = 0\$ the "
                 r"lead is ([\d.]+) and ([\d.]+) s.*?\$2T_r = (\d+)\$ ms", text)
    default, instant = run(DEFAULT), run(DEFAULT, {"channel.delay": 0.0})
    assert shown(default.metrics["prediction_lead_1"], found.group(1))
    assert shown(default.metrics["prediction_lead_2"], found.group(2))
    assert shown(instant.metrics["prediction_lead_1"], found.group(3))
    assert shown(instant.metrics["prediction_lead_2"], found.group(4))
    assert float(found.group(5)) == 2000.0 * value("channel.filter_time_constant")
    for axis in (1, 2):   # the lead is T plus the slaves' own lag, at most 2 tau_r + one 5 ms step
        lag = default.metrics["prediction_lead_{}".format(axis)] - value("channel.delay")
        assert 0.0 < lag <= 2.0 * value("channel.filter_time_constant") + value("simulation.dt") + 1e-9
    assert says("from $2T + 2$ s on", text) and sim.LEAD_SETTLE == 2.0
    # eq. 35 as the page writes it is the lab's predicted_force
    assert tele.predicted_force([50.0, 30.0, 50.0, 10.0, 1.0, 0.0], (0.01, -0.02), (0.1, 0.0), 10.0) == (56.0, -2.0)


# --- the estimator ----------------------------------------------------------------------------------------------

def test_the_estimator_as_the_page_states_it():
    text = step("Estimating the environment: least squares with forgetting and bounds")
    assert shown(1000.0 * value("estimator.filter_time_constant"), find(r"\\gamma_f = (\d+)\$ ms", text).group(1))
    found = find(r"Paper 2's values: \$\\alpha = ([\d.]+)\$ s⁻¹,\s+\$\\nu = ([\d.]+)\$, \$\\zeta_M = (\d+)\$; "
                 r"\$\\Gamma_e\(0\)\$ it does not give, and the lab takes \$(\d+)I\$", text)
    assert [float(found.group(k)) for k in (1, 2, 3, 4)] == [value("estimator.forgetting"),
                                                             value("estimator.normalisation"), value("estimator.cap"),
                                                             value("estimator.covariance")]
    for name in (RICH, POOR):
        assert value("estimator.covariance0", name) == value("estimator.covariance")
        assert value("estimator.forgetting", name) == value("estimator.forgetting")
    # persistent excitation: eq. 34's smallest eigenvalue over the first 5 s, rich and poor, and after the stop
    found = find(r"Over the first\s+(\d) s the smallest eigenvalue of that integral on axis 1 is ([\d.]+) for "
                 r"`scenarios/contact_estimation\.yaml` \(two sines\s+of ([\d.]+) and ([\d.]+) m\), " + NUMBER
                 + r" for `scenarios/contact_estimation_poor\.yaml` \(one sine of (\d) cm\), and once the poor\s+run's "
                 r"motion stops it is zero to rounding", text)
    window = float(found.group(1))
    rich, poor = run(RICH), run(POOR)
    assert shown(excitation_floor(rich, 0.0, window), found.group(2))
    assert shown(excitation_floor(poor, 0.0, window), found.group(5))
    assert [float(found.group(3)), float(found.group(4))] == [value("excitation.axis_1.amplitude", RICH),
                                                              value("excitation.axis_1.amplitude2", RICH)]
    assert float(found.group(6)) / 100.0 == value("excitation.axis_1.amplitude", POOR)
    stop = value("excitation.stop_time", POOR)
    assert stop == window and excitation_floor(poor, stop + 0.1, stop + 5.0) < 1e-12      # measured 1.6e-15


def test_the_estimator_figure_is_the_runs():
    runs = figure.estimation_runs()
    rich, poor = runs["rich"], runs["poor"]
    text = alt("teleoperation-rls-excitation")
    found = find(r"the damping estimate B1 hat falls to the true (\d+) within about (\d) s and the stiffness estimate "
                 r"K1 hat within about ([\d.]+) s; under the poor excitation .*? B1 hat at ([\d.]+) and K1 hat at ([\d.]+)\. "
                 r"Right, the poor run over (\d+) s .*? starts at (\d+), dips to about (\d+) by (\d) s, then climbs .*?"
                 r"\(growth by e every (\d+) s\) until it reaches the dashed cap of (\d+) at about (\d+) s", text)
    assert float(found.group(1)) == rich.details["true"][0] == rich.details["true"][2]
    assert abs(settle(rich, "B1") - float(found.group(2))) < 0.1 and shown(settle(rich, "K1"), found.group(3))
    assert shown(final(poor, "B1"), found.group(4)) and shown(final(poor, "K1"), found.group(5))
    assert float(found.group(6)) == value("simulation.duration", POOR)
    t, lam = poor.series["t"], poor.series["lambda_max"][:, 0]
    stop = value("excitation.stop_time", POOR)
    assert float(found.group(7)) == lam[0] == value("estimator.covariance0", POOR)
    assert shown(float(lam[int(np.argmin(np.abs(t - stop)))]), found.group(8)) and float(found.group(9)) == stop
    assert float(found.group(10)) == 1.0 / value("estimator.forgetting", POOR)
    assert float(found.group(11)) == value("estimator.cap", POOR)
    assert shown(poor.metrics["covariance_cap_time"][0], found.group(12))
    # the figure's lines and the description say the same
    svg = figure.rls_excitation_figure()
    assert "cap ζ" in svg and "{:.1f}".format(final(poor, "B1")) in svg


def test_the_estimation_widgets_things_to_try():
    rich, tries = run(RICH), things_to_try("rich")
    text = item(tries, "axis 1 amplitude")
    found = find(r"as in the file, ([\d.]+) m\..*?\$\\hat B_1\$ stays within 5 % of the truth from ([\d.]+) s, \$\\hat K_1\$ "
                 r"from ([\d.]+) s; axis 2's from ([\d.]+) and ([\d.]+) s\..*?\(up to ([\d.]+) m/s\) is larger than the "
                 r"displacement entry \(up to ([\d.]+) m\)", text)
    assert float(found.group(1)) == value("excitation.axis_1.amplitude", RICH)
    for name, at in (("B1", 2), ("K1", 3), ("B2", 4), ("K2", 5)):
        assert shown(settle(rich, name), found.group(at)), name
    assert shown(np.abs(rich.series["velocity"][:, 0]).max(), found.group(6))
    assert shown(np.abs(rich.series["position"][:, 0]).max(), found.group(7))
    text = item(tries, "axis 1 second amplitude")
    found = find(r"to 0, one sine\..*?\$\\hat B_1\$\s+from ([\d.]+) s and \$\\hat K_1\$ from ([\d.]+) s", text)
    one = run(RICH, {"excitation.axis_1.amplitude2": 0.0})
    assert shown(settle(one, "B1"), found.group(1)) and shown(settle(one, "K1"), found.group(2))
    text = item(tries, "axis 1 amplitude", 2)
    found = find(r"to ([\d.]+) m as well\. \*Observe:\* \$\\hat B_1\$ ends at ([\d.]+) and \$\\hat K_1\$ at ([\d.]+), neither "
                 r"within\s+5 %", text)
    small = run(RICH, {"excitation.axis_1.amplitude2": 0.0, "excitation.axis_1.amplitude": float(found.group(1))})
    assert shown(final(small, "B1"), found.group(2)) and shown(final(small, "K1"), found.group(3))
    assert settle(small, "B1") is None and settle(small, "K1") is None
    text = item(tries, "covariance start c")
    found = find(r"from (\d+) to (\d+)\..*?\$\\hat K_1\$ and \$\\hat K_2\$ end outside 5 %\s+\(([\d.]+) and ([\d.]+)\)\. "
                 r"\*Why:\* (\d+) is the cap", text)
    assert float(found.group(1)) == value("estimator.covariance0", RICH)
    capped = run(RICH, {"estimator.covariance0": float(found.group(2))})
    assert float(found.group(5)) == value("estimator.cap", RICH) == float(found.group(2))
    assert shown(final(capped, "K1"), found.group(3)) and shown(final(capped, "K2"), found.group(4))
    assert settle(capped, "K1") is None and settle(capped, "K2") is None
    assert any(p.path == "estimator.covariance0" for p in capped.warnings)        # "the page warns"
    text = item(tries, "forgetting alpha")
    found = find(r"from ([\d.]+) to ([\d.]+) s⁻¹\..*?\$\\hat K_1\$ from ([\d.]+) s and\s+\$\\hat K_2\$ from ([\d.]+) s; "
                 r"\$\\lambda_\{\\max\}\$ ends at (\d+) and (\d+) instead of (\d+)", text)
    assert float(found.group(1)) == value("estimator.forgetting", RICH)
    fast = run(RICH, {"estimator.forgetting": float(found.group(2))})
    assert shown(settle(fast, "K1"), found.group(3)) and shown(settle(fast, "K2"), found.group(4))
    assert [shown(v, found.group(5 + j)) for j, v in enumerate(fast.metrics["covariance_lambda_max_final"])] == [True] * 2
    assert all(shown(v, found.group(7)) for v in rich.metrics["covariance_lambda_max_final"])

    poor, tries = run(POOR), things_to_try("poor")
    text = item(tries, "motion stops at")
    found = find(r"as in the file, (\d) s\..*?\$\\hat B_1\$\s+ends at ([\d.]+) and \$\\hat K_1\$ at ([\d.]+), far from "
                 r"(\d+), .*?\(\$\\hat B_2\$ from ([\d.]+) s\);\s+axis 1's \$\\lambda_\{\\max\}\$ passes the cap at ([\d.]+) s "
                 r".*?by \$e\$ every \$1/\\alpha = (\d+)\$ s", text)
    assert float(found.group(1)) == value("excitation.stop_time", POOR)
    assert shown(final(poor, "B1"), found.group(2)) and shown(final(poor, "K1"), found.group(3))
    assert float(found.group(4)) == poor.details["true"][0] and shown(settle(poor, "B2"), found.group(5))
    assert settle(poor, "B1") is None and settle(poor, "K1") is None
    assert shown(poor.metrics["covariance_cap_time"][0], found.group(6))
    assert float(found.group(7)) == 1.0 / value("estimator.forgetting", POOR)
    text = item(tries, "forgetting alpha")
    found = find(r"to 0\. \*Observe:\* the estimates end almost where they did, ([\d.]+) and ([\d.]+); "
                 r"\$\\lambda_\{\\max\}\$ ends at (\d+)\s+and never reaches the cap", text)
    frozen = run(POOR, {"estimator.forgetting": 0.0})
    assert shown(final(frozen, "B1"), found.group(1)) and shown(final(frozen, "K1"), found.group(2))
    assert shown(frozen.metrics["covariance_lambda_max_final"][0], found.group(3))
    assert frozen.metrics["covariance_cap_time"] == [None, None]
    text = item(tries, "motion stops at", 2)
    found = find(r"to (\d+) s \(never within the run\)\..*?\$\\hat B_1\$ within 5 % from ([\d.]+) s, \$\\hat K_1\$ from "
                 r"([\d.]+) s", text)
    moving = run(POOR, {"excitation.stop_time": float(found.group(1))})
    assert float(found.group(1)) > value("simulation.duration", POOR)
    assert shown(settle(moving, "B1"), found.group(2)) and shown(settle(moving, "K1"), found.group(3))

    noisy, tries = run(NOISY), things_to_try("noisy")
    text = item(tries, "force noise")
    found = find(r"as in the file, (\d) N\..*?\$\\hat K_1\$ comes\s+within 5 % only from ([\d.]+) s \(([\d.]+) s without "
                 r"noise\); \$\\hat K_2\$ ends at ([\d.]+) N/m", text)
    assert float(found.group(1)) == value("sensor.noise", NOISY)
    assert shown(settle(noisy, "K1"), found.group(2)) and shown(settle(rich, "K1"), found.group(3))
    assert shown(final(noisy, "K2"), found.group(4))
    text = item(tries, "forgetting alpha")
    found = find(r"to ([\d.]+) s⁻¹\..*?\$\\hat K_1\$ from ([\d.]+) s, sooner, but \$\\hat K_2\$ ends\s+at ([\d.]+) N/m, "
                 r"outside 5 %", text)
    traded = run(NOISY, {"estimator.forgetting": float(found.group(1))})
    assert shown(settle(traded, "K1"), found.group(2)) and settle(traded, "K1") < settle(noisy, "K1")
    assert shown(final(traded, "K2"), found.group(3)) and settle(traded, "K2") is None


# --- the whole system -------------------------------------------------------------------------------------------

def test_the_whole_widgets_things_to_try():
    tries = things_to_try("whole")
    default = run(DEFAULT)
    m = default.metrics
    text = item(tries, "delay T")
    found = find(r"as in the file, ([\d.]+) s\..*?the run\s+completes its 15 s; the hand follows its target within "
                 + NUMBER + r" m RMS and the payload its path within " + NUMBER + r" m RMS;\s+the predicted force leads the "
                 r"measured one by ([\d.]+) s on axis 1 and ([\d.]+) s on axis 2; \$\\hat B_2\$ is within 5 % of\s+(\d+) "
                 r"from ([\d.]+) s and \$\\hat K_2\$ of (\d+) from ([\d.]+) s, but axis 1 ends at \$\\hat B_1\$ = ([\d.]+) "
                 r"and \$\\hat K_1\$ = ([\d.]+) \(true (\d+)\s+and (\d+)\); the felt-force error is ([\d.]+) N\. \*Why:\* the "
                 r"payload travels ([\d.]+) m along \$y\$ but only ([\d.]+) m along \$x\$", text)
    assert float(found.group(1)) == value("channel.delay") and not default.status["diverged"]
    assert shown(m["master_error_rms"], found.group(2)) and shown(m["object_error_rms"], found.group(3))
    assert shown(m["prediction_lead_1"], found.group(4)) and shown(m["prediction_lead_2"], found.group(5))
    truth = sim.true_parameters(load_file(SCENARIOS / DEFAULT).values)
    assert float(found.group(6)) == truth[1] and shown(m["B2_settled_at"], found.group(7))
    assert float(found.group(8)) == truth[3] and shown(m["K2_settled_at"], found.group(9))
    assert shown(m["B1_hat_end"], found.group(10)) and shown(m["K1_hat_end"], found.group(11))
    assert m["B1_settled_at"] is None and m["K1_settled_at"] is None
    assert (float(found.group(12)), float(found.group(13))) == (truth[0], truth[2])
    assert shown(m["felt_force_error"], found.group(14))
    travel = np.abs(default.series["payload"][:, :2] - default.series["payload"][0, :2]).max(axis=0)
    assert shown(travel[1], found.group(15)) and shown(travel[0], found.group(16))
    assert says("the start estimate's stiff $\\hat K_1 = 80$ N/m", text) and value("estimator.initial")[2] == 80.0
    found = find(r"pymunk's payload parts from the lab's by at most " + NUMBER + r" m, and its\s+environment force by "
                 r"([\d.]+) N", text)
    pymunk_world_class()
    compared = claim_runs().run(DEFAULT)                                    # the file's comparison with pymunk
    assert value("simulation.compare_engine") == "pymunk"
    assert shown(compared.metrics["compare_payload_max"], found.group(1))
    assert shown(compared.metrics["compare_environment_force_max"], found.group(2))
    text = item(tries, "delay T", 2)
    found = find(r"to (\d) s\..*?the lead grows to ([\d.]+) and ([\d.]+) s and the felt-force\s+error to ([\d.]+) N", text)
    late = run(DEFAULT, {"channel.delay": float(found.group(1))})
    assert not late.status["diverged"]
    assert shown(late.metrics["prediction_lead_1"], found.group(2))
    assert shown(late.metrics["prediction_lead_2"], found.group(3))
    assert shown(late.metrics["felt_force_error"], found.group(4))
    text = item(tries, "delay T", 3)
    found = find(r"to 0\. \*Observe:\* the felt-force error is ([\d.]+) N", text)
    assert shown(run(DEFAULT, {"channel.delay": 0.0}).metrics["felt_force_error"], found.group(1))
    text = item(tries, "delay T_d")
    found = find(r"to (\d) s\. \*Observe:\* nothing changes, to the last digit", text)
    other = run(DEFAULT, {"communication.delay": float(found.group(1))})
    assert value("bases.law") == "tracking" and other.metrics == default.metrics
    assert all(np.array_equal(other.series[key], default.series[key]) for key in default.series)
    text = item(tries, "human force amplitude")
    found = find(r"to (\d), paper 2's\..*?the run stops at ([\d.]+) s: the master's target\s+runs away, asking the payload "
                 r"for more than the (\d) m/s the team can follow\. \*Why:\* for the first \$2T = (\d)\$ s the\s+master "
                 r"predicts with the start estimate, whose \$\\hat K_2 = (\d)\$ N/m", text)
    strong = run(DEFAULT, {"human.amplitude": float(found.group(1))})
    assert strong.status["diverged"] and shown(strong.status["diverged_at"], found.group(2))
    assert "runs away" in strong.status["reason"] and float(found.group(3)) == sim.MAX_PAYLOAD_SPEED
    assert float(found.group(4)) == 2 * value("channel.delay") and float(found.group(5)) == value("estimator.initial")[3]
    assert strong.status["diverged_at"] < 2 * value("channel.delay")
    text = item(tries, "stiffness K_e")
    found = find(r"to `(\d+), (\d+)`\..*?it ends at ([\d.]+), on its upper bound\. \*Why:\* the\s+true (\d+) N/m is outside", text)
    stiff = run(DEFAULT, {"environment.stiffness": [float(found.group(1)), float(found.group(2))]})
    assert shown(stiff.metrics["K1_hat_end"], found.group(3)) and value("estimator.max")[2] == 80.0
    assert float(found.group(4)) > value("estimator.max")[2] and stiff.metrics["estimate_outside_bounds"] == 0.0
    text = item(tries, "feedback")
    found = find(r"to `reflection`\. \*Observe:\* the run stops at ([\d.]+) s", text)
    assert shown(run(DEFAULT, {"channel.feedback": "reflection"}).status["diverged_at"], found.group(1))
    assert says("to `50, -30`, paper 2's", item(tries, "damping B_e"))
    assert value("environment.damping", ACTIVE) == [50.0, -30.0]


def test_the_active_widgets_things_to_try():
    tries = things_to_try("active")
    active = run(ACTIVE)
    text = item(tries, "delay T")
    found = find(r"as in the file, ([\d.]+) s\..*?the run stops at ([\d.]+) s: the\s+master's target runs away, "
                 r"\$\\hat B_2\$ at (−[\d.]+) N s/m by then, and the page warns.*?\$C_d \+ k_fk_m\\hat B_2 = ([\d.]+) - "
                 r"([\d.]+) = (−?-?[\d.]+)\$ N s/m.*?every \$M_d/([\d.]+) = ([\d.]+)\$ s", text)
    assert float(found.group(1)) == value("channel.delay", ACTIVE)
    assert active.status["diverged"] and shown(active.status["diverged_at"], found.group(2))
    assert "runs away" in active.status["reason"]
    b2 = active.metrics["B2_hat_end"]
    assert shown(b2, found.group(3))
    assert any(p.path == "environment.damping" for p in active.warnings)
    c_d = value("master.target.damping", ACTIVE)[1]
    scale = value("channel.force_scale", ACTIVE) * value("channel.position_scale", ACTIVE)
    assert float(found.group(4)) == c_d and shown(-scale * b2, found.group(5))
    effective = c_d + scale * b2
    assert shown(effective, found.group(6)) and shown(-effective, found.group(7))
    assert shown(value("master.target.mass", ACTIVE)[1] / -effective, found.group(8))
    text = item(tries, "delay T", 2)
    found = find(r"to 0, then to 1 s\..*?at ([\d.]+) s with no delay, at ([\d.]+) s with 1 s", text)
    soon, later = run(ACTIVE, {"channel.delay": 0.0}), run(ACTIVE, {"channel.delay": 1.0})
    assert soon.status["diverged"] and shown(soon.status["diverged_at"], found.group(1))
    assert later.status["diverged"] and shown(later.status["diverged_at"], found.group(2))
    text = item(tries, "feedback")
    found = find(r"to `reflection`\. \*Observe:\* the run stops at ([\d.]+) s", text)
    reflected = run(ACTIVE, {"channel.feedback": "reflection"})
    assert reflected.status["diverged"] and shown(reflected.status["diverged_at"], found.group(1))
    text = item(tries, "damping B_e")
    assert says("to `50, 0`. *Observe:* the run completes", text)
    assert not run(ACTIVE, {"environment.damping": [50.0, 0.0]}).status["diverged"]


# --- limits, summary ------------------------------------------------------------------------------------------

def test_the_limits_as_measured():
    text = step("Limits of the model, and the departures from paper 2")
    found = find(r"on axis 1 the measured environment\s+force carries ([\d.]+) N RMS of step-to-step ripple \(what a "
                 r"(\d+) ms running mean removes\) on a force of ([\d.]+) N RMS;\s+at a (\d) ms step, ([\d.]+) N", text)
    window = float(found.group(2)) / 1000.0
    size, chatter = ripple(run(DEFAULT), 0, window)
    assert shown(chatter, found.group(1)) and shown(size, found.group(3))
    fine = run(DEFAULT, {"simulation.dt": float(found.group(4)) / 1000.0})
    assert shown(ripple(fine, 0, window)[1], found.group(5))
    # peak errors hang on the last bits; the quoted RMS errors, estimates and force measures do not
    found = find(r"a change of (1e-12) in the operator's force amplitude moves the master's\s+largest tracking error from "
                 + NUMBER + r" to " + NUMBER + r" m, while the RMS errors", text)
    default = run(DEFAULT)
    nudged = run(DEFAULT, {"human.amplitude": value("human.amplitude") * (1.0 + float(found.group(1)))})
    assert shown(default.metrics["master_error_max"], found.group(2))
    assert shown(nudged.metrics["master_error_max"], found.group(3))
    assert abs(nudged.metrics["master_error_max"] / default.metrics["master_error_max"] - 1.0) > 0.05   # measured 13 %
    whole = item(things_to_try("whole"), "delay T")
    quoted = [("master_error_rms", r"the hand follows its target within " + NUMBER + r" m RMS"),
              ("object_error_rms", r"the payload its path within " + NUMBER + r" m RMS"),
              ("felt_force_error", r"the felt-force error is ([\d.]+) N"),
              ("prediction_lead_1", r"leads the\s+measured one by ([\d.]+) s"),
              ("B1_hat_end", r"\$\\hat B_1\$ = ([\d.]+)"), ("K1_hat_end", r"\$\\hat K_1\$ = ([\d.]+)"),
              ("B2_settled_at", r"of\s+30 from ([\d.]+) s"), ("K2_settled_at", r"of 10 from ([\d.]+) s")]
    for key, pattern in quoted:
        printed = find(pattern, whole).group(1)
        assert shown(default.metrics[key], printed) and shown(nudged.metrics[key], printed), key
    # the bench's convergence table (bench/teleoperation.py), recomputed
    found = find(r"against a 1 ms run, the 5 ms run's payload path is within\s+" + NUMBER + r" m and its end estimates "
                 r"within ([\d.]+), and at 10 ms the master loses its target at ([\d.]+) s", text)
    reference = run(DEFAULT, {"simulation.dt": 0.001})
    every = 5
    k = min(len(default.series["t"]), len(reference.series["t"][::every]))
    path = float(np.max(np.abs(default.series["payload"][:k, :2] - reference.series["payload"][::every][:k, :2])))
    ends = float(np.max(np.abs(default.series["environment_estimate"][-1]
                               - reference.series["environment_estimate"][-1])))
    assert shown(path, found.group(1)) and shown(ends, found.group(2))
    coarse = run(DEFAULT, {"simulation.dt": 0.01})
    assert coarse.status["diverged"] and shown(coarse.status["diverged_at"], found.group(3))
    assert "the master lost its target" in coarse.status["reason"]
    found = find(r"which they hold within " + NUMBER + r" m", text)
    assert shown(default.metrics["base_error_max"], found.group(1))
    found = find(r"The arm reaches ([\d.]+) m; a run stops when the target passes (\d+) % of it, when the hand\s+loses "
                 r"its target by (\d) cm, or when the target asks the payload for more than (\d) m/s", text)
    p = master_preset(value("master.preset"))
    assert float(found.group(1)) == p.L1 + p.L2 and float(found.group(2)) / 100.0 == sim.REACH_SHARE
    assert float(found.group(3)) / 100.0 == sim.MASTER_LOST and float(found.group(4)) == sim.MAX_PAYLOAD_SPEED
    found = find(r"\$\\Gamma_e\(0\) = (\d+)I\$, .*?the slaves' \$\\sigma_s\$ raised to (\d+) N m/s", text)
    assert float(found.group(1)) == value("estimator.covariance")
    assert float(found.group(2)) == value("object_control.robust_sigma")


def test_the_summary_repeats_the_measured_numbers():
    summary = step("Summary")
    v = load_file(SCENARIOS / REFLECTION).values
    m = v["master"]["target"]["mass"][0]
    found = find(r"With the default numbers that is (\d+) ms round trip; the lab's reflection\s+runs diverge from "
                 r"\$T = ([\d.]+)\$ s on", summary)
    assert shown(1000.0 * figure.delayed_damping_limit(m, figure.reflected_damping(v, 0)), found.group(1))
    assert run(REFLECTION, {"channel.delay": float(found.group(2))}).status["diverged"]
    found = find(r"\(([\d.]+) s at \$T = ([\d.]+)\$ s\)", summary)
    assert float(found.group(2)) == value("channel.delay")
    assert shown(run(DEFAULT).metrics["prediction_lead_1"], found.group(1))
    found = find(r"in the default run axis 2 within (\d) s, axis 1, which hardly moves,\s+not at all", summary)
    m = run(DEFAULT).metrics
    assert max(m["B2_settled_at"], m["K2_settled_at"]) < float(found.group(1))
    assert m["B1_settled_at"] is None and m["K1_settled_at"] is None


def test_the_live_rerun_as_the_page_describes_it():
    text = step("Try it: force reflection under delay")
    found = find(r"at its (\d) ms\s+step\. In the bundled runtime the page re-runs a changed scenario over the full (\d+) "
                 r"s at the same (\d) ms step \(the\s+teleoperation files set no shorter live run\)", text)
    for spec in widgets().values():
        name = spec["scenario"]
        if not name.startswith("teleoperation"):
            continue
        scenario = load_file(SCENARIOS / name)
        assert float(found.group(1)) / 1000 == scenario.get("simulation.dt") == float(found.group(3)) / 1000
        assert float(found.group(2)) == scenario.get("simulation.duration")
        assert "live" not in scenario.values["simulation"], name


# --- the sources chapter and the notation table ------------------------------------------------------------------

def test_the_sources_item_states_the_lab_values_and_quotes_the_files():
    text = sources_item("teleoperation")
    assert SOURCES.index("{#team-transport}") < SOURCES.index("{#teleoperation}")
    for phrase in ("The signs of eqs. 33 and 40", "The master moves in a vertical plane", "$G_d$ dropped",
                   "The environment is at rest where the payload starts", "inferred from the bounds",
                   "One estimator per axis", "Before the first packet arrives",
                   "Continuous transmission at the slaves' rate", "A passive default environment",
                   "The operator's force amplitude $A = 0.3$", "The master's start posture",
                   "$H_r$ and $H_f$ stepped exactly", "The slaves' $\\sigma_s$ raised to 1000 N m/s"):
        assert says(phrase, text), phrase
    # every quoted reason is the scenario file's, word for word
    quoted = re.findall(r"\(\"(.*?)\"\)|:\s+\"(.*?)\"", text, re.S)
    quotes = [" ".join((a or b).split()) for a, b in quoted]
    reasons = [why(path) for path in ("estimator.covariance", "master.control.robust_sigma",
                                      "master.control.adaptation.initial", "master.control.adaptation.min",
                                      "master.control.adaptation.max", "human.amplitude", "master.start.q1",
                                      "object_control.robust_sigma")]
    assert len(quotes) >= 7
    for quote in quotes:
        for part in quote.split('"; "'):
            assert any(part.replace("−", "-") in reason for reason in reasons), part
    # the values it states
    p = master_preset(value("master.preset"))
    found = find(r"the true \$\\theta_m = \[([\d.]+), ([\d.]+), ([\d.]+), ([\d.]+)\]\$", text)
    assert all(shown(v, t) for v, t in zip(master_arm.true_parameters(p), found.groups()))
    found = find(r"\$\\hat\\theta_e\(0\) = \[(.*?)\]\$, \$\\theta_\{e,\\min\} = \[(.*?)\]\$ and\s+\$\\theta_\{e,\\max\} = "
                 r"\[(.*?)\]\$", text)
    for group, path in zip(found.groups(), ("estimator.initial", "estimator.min", "estimator.max")):
        assert [float(x) for x in group.split(",")] == value(path)
    found = find(r"\$\\hat\\theta_m\(0\) = \[(.*?)\]\$", text)
    assert [float(x) for x in found.group(1).split(",")] == value("master.control.adaptation.initial")
    found = find(r"its bounds \$\[(.*?)\]\$ to \$\[(.*?)\]\$", text)
    assert [float(x) for x in found.group(1).split(",")] == value("master.control.adaptation.min")
    assert [float(x) for x in found.group(2).split(",")] == value("master.control.adaptation.max")
    found = find(r"which carries the target ([\d.]+) m, nearly the master's whole ([\d.]+) m reach, within ([\d.]+) s", text)
    falling = tele.TargetModel(value("master.target.mass"), value("master.target.damping"), (0.0, 2 * p.g), (0.0, 0.0))
    for _ in range(int(round(float(found.group(3)) / 0.005))):
        position = falling.step((0.0, 0.0), 0.005)[0]
    assert shown(-position[1], found.group(1)) and float(found.group(2)) == p.L1 + p.L2
    found = find(r"at \$q_m = \(([−-]\d+)°, (\d+)°\)\$", text)
    assert shown(math.degrees(value("master.start.q1")), found.group(1))
    assert shown(math.degrees(value("master.start.q2")), found.group(2))
    assert says("The default scenario makes axis 2's damping $+30$ N s/m", text)
    assert value("environment.damping")[1] == 30.0 and value("environment.damping", ACTIVE)[1] == -30.0
    found = find(r"Chapter 11's team uses \$\\sigma_o = (\d+)\$ N m/s", text)
    assert float(found.group(1)) == load_file(SCENARIOS / "team_transport.yaml").get("object_control.robust_sigma")
    found = find(r"Both channels send every control step of the slaves, (\d) ms", text)
    assert float(found.group(1)) / 1000.0 == value("simulation.dt") and value("master.control.substeps") == 1
    # the bench's numbers, as the limits step's (test_the_limits_as_measured recomputes the 1 ms comparison)
    found = find(r"the 5 ms run's payload\s+path is within " + NUMBER + r" m and its estimates at the end within "
                 r"([\d.]+); at a 10 ms step the master loses its target at\s+([\d.]+) s, and with the master alone at 2 ms "
                 r"the team diverges at ([\d.]+) s", text)
    limits = step("Limits of the model, and the departures from paper 2")
    assert found.group(1) in limits and found.group(2) in limits and found.group(3) in limits
    split = run(DEFAULT, {"simulation.dt": 0.01, "master.control.substeps": 5})
    assert split.status["diverged"] and shown(split.status["diverged_at"], found.group(4))
    # the top paragraph and the item of what is not used no longer say the master side is missing
    paper = sources_item("teleoperation-paper")
    assert "not in the lab yet" not in paper and says("chapter 12", paper) and "(#teleoperation)" in paper
    assert "not in\nthe lab yet" not in SOURCES and "master side is not" not in " ".join(SOURCES.split())


def test_the_notation_tables_teleoperation_rows_name_code_that_exists():
    """Every code name in backticks of the notation's teleoperation table is a function or class of the modules
    chapter 12 uses, a field path of the teleoperation or contact-estimation schema, or a series of the default run;
    every link goes to a step of chapter 12."""
    from mmlab.control import estimation
    from mmlab.params import master_preset as preset

    start = NOTATION.index("{#notation-teleoperation}")
    table = NOTATION[start:NOTATION.index("\n## ", start)]
    rows = [line for line in table.splitlines() if line.startswith("| ") and not line.startswith("| symbol")]
    assert len(rows) >= 25
    schemas = [load_file(SCENARIOS / DEFAULT), load_file(SCENARIOS / RICH)]
    default = run(DEFAULT)
    series = set(default.series) | {name for columns in default.columns.values() for name, _ in columns}
    modules = (master_arm, tele, estimation, sim, figure)
    steps = set(re.findall(r"^## (.*)$", CH12, re.M))
    slugs = {re.sub(r"^-+|-+$", "", re.sub(r"[^a-z0-9]+", "-", re.sub(r"\$[^$]*\$", "", s.lower()))) for s in steps}
    missing = []
    for row in rows:
        cells = row.strip("|").split("|")
        for target in re.findall(r"teleoperation\.html#([a-z0-9-]+)", cells[3]):
            assert target in slugs, target
        for name in re.findall(r"`([^`]+)`", cells[4]):
            if name == "master_preset":
                assert preset is not None
            elif "." in name:
                if all(schema.schema_field(name) is None for schema in schemas):
                    missing.append(name)
            elif not (any(hasattr(module, name) for module in modules) or name in series):
                missing.append(name)
    assert not missing, missing
