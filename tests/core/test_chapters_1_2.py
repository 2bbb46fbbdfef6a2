"""The numbers chapters 1 and 2 state that the lab computes, read out of the page text and recomputed with
the lab's code: if either the prose or the code changes, a test here fails.

Chapter 1 (pages/01-base-kinematics.md): the worked track-rate example, the manoeuvre's measured sideways
steps (Figure 1.2), and the open-loop drive's predictions and "things to try" (scenarios/base_drive.yaml).
Chapter 2 (pages/02-arm.md): w_max and where it is reached, the widget's manipulability values
(scenarios/arm_explorer.yaml), the elbow singularity's lost direction, and Figure 2.1's pose.
"""
import math
import re

import numpy as np
import pytest

from mmlab.figures import arm as arm_figures
from mmlab.figures import base_kinematics as base_figures
from mmlab.model import arm, base
from mmlab.params import preset
from mmlab.scenarios import load_file
from mmlab.sim import run

from conftest import ROOT, SCENARIOS

CHAPTER_1 = (ROOT / "pages" / "01-base-kinematics.md").read_text(encoding="utf8")
CHAPTER_2 = (ROOT / "pages" / "02-arm.md").read_text(encoding="utf8")
THESIS = preset("thesis")
NUMBER = r"(-?\d+(?:\.\d+)?)"


def numbers(pattern, text):
    """The numbers of the one match of ``pattern`` (a regex whose groups are numbers) in ``text``."""
    found = re.findall(pattern, text, flags=re.S)
    assert len(found) == 1, "expected one match of {!r}, found {}".format(pattern, len(found))
    groups = found[0] if isinstance(found[0], tuple) else (found[0],)
    return [float(g) for g in groups]


def shown(value, text):
    """``value`` rounded as ``text`` writes it (its number of decimals) equals ``text``'s number."""
    decimals = len(text.split(".")[1]) if "." in text else 0
    return round(value, decimals) == float(text)


def drive(**overrides):
    return run(load_file(SCENARIOS / "base_drive.yaml", {k.replace("__", "."): v for k, v in overrides.items()}))


# --- chapter 1 --------------------------------------------------------------------------------------------

def test_the_worked_track_rate_example():
    right, left, v, omega = numbers(r"\$\\dot\\phi_R = " + NUMBER + r"\$ rad/s and\s+\$\\dot\\phi_L = " + NUMBER
                                    + r"\$ rad/s give\s+\$v = [^$]*= " + NUMBER + r"\$ m/s and \$\\omega = [^$]*= "
                                    + NUMBER + r"\$ rad/s", CHAPTER_1)
    got = base.body_velocity_from_track_rates([right, left], THESIS.wheel_radius, THESIS.track_width)
    assert got[0] == pytest.approx(v, abs=1e-12) and got[1] == pytest.approx(omega, abs=1e-12)


def test_the_bracket_spans_the_third_direction_everywhere():
    (det,) = numbers(r"\\det\\,\[g_1, g_2, \[g_1, g_2\]\] = " + NUMBER + r"\$ at every pose", CHAPTER_1)
    for theta in np.linspace(-math.pi, math.pi, 13):
        pose = [0.4, -1.0, theta]
        fields = base.base_nullspace(pose)
        bracket = base_figures.bracket_drive_turn(pose)
        assert np.allclose(bracket, [math.sin(theta), -math.cos(theta), 0.0], atol=1e-9)  # the displayed formula
        assert float(np.linalg.det(np.column_stack((fields, bracket)))) == pytest.approx(det, abs=1e-9)


def test_the_manoeuvre_steps_are_what_figure_1_2_measures():
    pattern = (r"steps to the right are ([\d.]+) m, ([\d.]+) m and ([\d.]+) m for \$t_s\$ = ([\d.]+), ([\d.]+) "
               r"and ([\d.]+) s, against\s+\$t_s\^2\$ = ([\d.]+), ([\d.]+) and ([\d.]+) m\. The shortfall, "
               r"([\d.]+) %, ([\d.]+) % and ([\d.]+) %")
    match = re.search(pattern, CHAPTER_1)
    assert match, "the manoeuvre's sentence in chapter 1"
    texts = match.groups()
    steps = base_figures.manoeuvre_steps()
    assert [t for t, _, _ in steps] == [float(x) for x in texts[3:6]]
    for k, (t, moved, predicted) in enumerate(steps):
        sideways = -moved[1]  # to the right of the start heading along +x
        assert abs(moved[2]) <= 1e-12  # the heading comes back
        assert shown(sideways, texts[k]), (sideways, texts[k])
        assert shown(float(np.linalg.norm(predicted)), texts[6 + k])  # t_s^2 |[g1, g2]|
        assert float(predicted[1]) == pytest.approx(-t * t, abs=1e-9)  # the bracket's step points right
        assert shown(100.0 * (1.0 - sideways / (t * t)), texts[9 + k])
    # the third-order term: the drift along the start heading, t_s (1 - cos t_s) for unit rates
    drifts = re.search(r"ahead of its\s+start \(([\d.]+) m, ([\d.]+) m and ([\d.]+) m\)", CHAPTER_1)
    assert drifts, "the manoeuvre's drift along the heading in chapter 1"
    for (t, moved, _), text in zip(steps, drifts.groups()):
        assert moved[0] == pytest.approx(t * (1.0 - math.cos(t)), abs=1e-9)
        assert shown(moved[0], text), (moved[0], text)
    # the figure's alt text rounds the same steps to millimetres
    for (_, moved, _), text in zip(steps, re.search(r"ending below the start line by ([\d.]+), ([\d.]+) and ([\d.]+) m",
                                                    CHAPTER_1).groups()):
        assert shown(-moved[1], text)


def test_the_drive_widget_prediction():
    scenario = load_file(SCENARIOS / "base_drive.yaml")
    right, left, duration = (scenario.get(p) for p in ("controller.rate_right", "controller.rate_left",
                                                       "simulation.duration"))
    file_right, file_left, file_duration = numbers(r"with \$\\dot\\phi_R = " + NUMBER + r"\$ rad/s and\s+"
                                                   r"\$\\dot\\phi_L = " + NUMBER + r"\$ rad/s for " + NUMBER + " s",
                                                   CHAPTER_1)
    assert (file_right, file_left, file_duration) == (right, left, duration)
    v, omega, radius, centre, heading = numbers(
        r"The rates give \$v = " + NUMBER + r"\$ m/s and \$\\omega = " + NUMBER + r"\$ rad/s, so the prediction is a "
        r"circle of\s+\$R = [^$]*= " + NUMBER + r"\$ m centred at \$\(0, " + NUMBER + r"\)\$ m, and a final heading of "
        + NUMBER + " rad", CHAPTER_1)
    m = run(scenario).metrics
    assert (m["v"], m["omega"]) == pytest.approx((v, omega), abs=1e-12)
    assert base.turning_radius(right, left, scenario.get("robot.track_width")) == pytest.approx(radius, abs=1e-12)
    assert m["turning_radius_measured"] == pytest.approx(radius, abs=1e-9) and centre == radius
    assert m["centre_x_measured"] == pytest.approx(0.0, abs=1e-9)
    assert m["centre_y_measured"] == pytest.approx(centre, abs=1e-9)
    assert m["heading_final"] == pytest.approx(heading, abs=1e-9)


def test_the_things_to_try_of_the_drive_widget():
    (rate, length) = numbers(r"\*\*left sprocket rate\*\* to " + NUMBER + r" rad/s, equal to the right\. Predict the "
                             r"path and \$R\$\. Observe: a\s+straight line along \$x\$, " + NUMBER + " m long", CHAPTER_1)
    m = drive(controller__rate_left=rate).metrics
    assert m["path_shape"] == "straight" and m["distance_driven"] == pytest.approx(length, abs=1e-9)
    (rate, heading) = numbers(r"\*\*left sprocket rate\*\* to " + NUMBER + r" rad/s, opposite to the right\..*?the "
                              r"heading ends at " + NUMBER + " rad", CHAPTER_1.replace("−", "-"))
    m = drive(controller__rate_left=rate).metrics
    assert m["path_shape"] == "still" and m["turning_radius_measured"] == 0.0
    assert m["heading_final"] == pytest.approx(heading, abs=1e-9)
    (omega,) = numbers(r"\\omega = 0\.06 \\cdot 12 / 0\.3 = " + NUMBER + r"\$ rad/s", CHAPTER_1)
    assert m["omega"] == pytest.approx(omega, abs=1e-12)
    (rate, radius) = numbers(r"\*\*left sprocket rate\*\* to " + NUMBER + r": one track stopped\..*?Observe:\s+"
                             r"\$R = " + NUMBER + r"\$ m, half the track width", CHAPTER_1)
    m = drive(controller__rate_left=rate).metrics
    assert m["turning_radius_measured"] == pytest.approx(radius, abs=1e-9)
    assert radius == 0.5 * THESIS.track_width
    right, left, radius, centre, heading = numbers(
        r"Swap the rates: \*\*right sprocket rate\*\* " + NUMBER + r", \*\*left sprocket rate\*\* " + NUMBER
        + r"\..*?\$R = " + NUMBER + r"\$ m, the centre at \$\(0, " + NUMBER + r"\)\$ m, and the final heading "
        + NUMBER + " rad", CHAPTER_1.replace("−", "-"))
    m = drive(controller__rate_right=right, controller__rate_left=left).metrics
    assert m["turning_radius_measured"] == pytest.approx(radius, abs=1e-9)
    assert m["centre_y_measured"] == pytest.approx(centre, abs=1e-9)
    assert m["heading_final"] == pytest.approx(heading, abs=1e-9)
    right, left, radius, heading = numbers(
        r"Double both: \*\*right sprocket rate\*\* " + NUMBER + r", \*\*left sprocket rate\*\* " + NUMBER
        + r"\..*?\$R\$ stays " + NUMBER + r" m; the base goes round it twice as fast, to " + NUMBER + " rad",
        CHAPTER_1)
    m = drive(controller__rate_right=right, controller__rate_left=left).metrics
    assert m["turning_radius_measured"] == pytest.approx(radius, abs=1e-9)
    assert m["heading_final"] == pytest.approx(heading, abs=1e-9) and heading > 2 * math.pi
    lap, = numbers(r"Observe: at " + NUMBER + r" s the path closes on its start", CHAPTER_1)
    omega = run(load_file(SCENARIOS / "base_drive.yaml")).metrics["omega"]
    assert shown(2 * math.pi / omega, "{:.1f}".format(lap))


# --- chapter 2 --------------------------------------------------------------------------------------------

def test_the_best_manipulability():
    degrees, w_max = numbers(r"\(\$q_3 = " + NUMBER + r"°\$\) with \$q_2 = -q_3/2\$: \$w_\{\\max\} = 8 l\^3 / "
                             r"\(3\\sqrt 3\) = " + NUMBER + r"\$ m³", CHAPTER_2)
    peak = arm.manipulability_max(THESIS.l2, THESIS.l3)
    assert shown(math.degrees(peak.q3), "{:.2f}".format(degrees))
    assert shown(peak.w, "{:.5f}".format(w_max)) and shown(8 * THESIS.l2 ** 3 / (3 * math.sqrt(3)), "0.01232")
    assert math.cos(peak.q3) == pytest.approx(1.0 / 3.0, abs=1e-12)
    assert peak.q2 == pytest.approx(-peak.q3 / 2, abs=1e-12)
    assert float(arm.manipulability([0.0, peak.q2, peak.q3], THESIS)) == pytest.approx(peak.w, rel=1e-12)
    summary, = numbers(r"the lab's \$w_\{\\max\} = 8l\^3/\(3\\sqrt3\) = " + NUMBER + r"\$ m³", CHAPTER_2)
    assert summary == w_max


def arm_metrics(**overrides):
    return run(load_file(SCENARIOS / "arm_explorer.yaml", {"configuration." + k: v for k, v in overrides.items()}))\
        .metrics


def test_the_arm_widget_values():
    q1, q2, q3, w, ratio = numbers(r"\$q = \(" + NUMBER + ", " + NUMBER + ", " + NUMBER + r"\)\$ rad, near the best "
                                   r"posture: \$w = " + NUMBER + r"\$ m³, \$w / w_\{\\max\} = " + NUMBER + r"\$",
                                   CHAPTER_2)
    scenario = load_file(SCENARIOS / "arm_explorer.yaml")
    assert [scenario.get("configuration." + k) for k in ("q1", "q2", "q3")] == [q1, q2, q3]
    m = arm_metrics()
    assert shown(m["manipulability"], "{:.5f}".format(w)) and shown(m["w_ratio"], "{:.4f}".format(ratio))
    text = CHAPTER_2.replace("−", "-")
    (q3, printed) = numbers(r"\*\*q3\*\* to " + NUMBER + r", the elbow straight\..*?the thesis's printed formula still"
                            r"\s+gives " + NUMBER + " m³", text)
    m = arm_metrics(q3=q3)
    assert m["manipulability"] == 0.0 and shown(m["thesis_printed"], "{:.4f}".format(printed))
    (q3, w, percent) = numbers(r"\*\*q3\*\* back to " + NUMBER + r" \(\$\\pi/2\$\)\..*?the\s+printed one is about 0 "
                               r"while \$w = " + NUMBER + r"\$ m³, " + NUMBER + r" % of", text)
    m = arm_metrics(q3=q3)
    assert abs(m["thesis_printed"]) < 1e-5 and shown(m["manipulability"], "{:.5f}".format(w))
    assert shown(100 * m["w_ratio"], "{:g}".format(percent))
    (q1, w) = numbers(r"\*\*q1\*\* to " + NUMBER + r", the waist turned\..*?it does not\s+\(" + NUMBER + r" m³\)", text)
    assert shown(arm_metrics(q1=q1)["manipulability"], "{:.5f}".format(w))
    (q2, q3, mantissa, exponent) = numbers(r"\*\*q2\*\* to " + NUMBER + r" and \*\*q3\*\* to " + NUMBER + r": the end "
                                           r"effector above the waist\..*?\$w\$ falls to about \$" + NUMBER
                                           + r"\\times10\^\{" + NUMBER + r"\}\$ m³", text)
    m = arm_metrics(q2=q2, q3=q3)
    assert shown(m["manipulability"] / 10 ** exponent, "{:g}".format(mantissa))
    assert m["shoulder_margin"] < 1e-3
    (q3, q2, w) = numbers(r"\*\*q3\*\* to " + NUMBER + r" and \*\*q2\*\* to " + NUMBER + r", the elbow bent the other "
                          r"way\..*?Observe: the same\s+" + NUMBER + " m³", text)
    assert shown(arm_metrics(q2=q2, q3=q3)["manipulability"], "{:.5f}".format(w))


def test_the_elbow_singularity_loses_the_line_from_the_shoulder():
    """Stretched (q3 = 0) or folded (q3 = pi): J^T u = 0 for u along the links, the line from the shoulder to the
    end effector; the page says so."""
    assert re.search(r"the end effector cannot\s+move along the line from the shoulder to the end effector", CHAPTER_2)
    lengths = THESIS.replace(l3=0.15)  # unequal links, so that folded the end effector is not at the shoulder
    for params in (THESIS, lengths):
        for q1, q2 in ((0.0, 0.0), (0.3, 0.4), (-2.0, -1.0), (1.0, 1.2)):
            for q3 in (0.0, math.pi):
                q = [q1, q2, q3]
                shoulder = np.array([0.0, 0.0, params.l1])
                u = np.array([math.cos(q1) * math.cos(q2), math.sin(q1) * math.cos(q2), math.sin(q2)])  # along link 2
                assert np.allclose(arm.arm_jacobian(q, params).T @ u, 0.0, atol=1e-12)
                if params is lengths or q3 == 0.0:  # the end effector lies on that line
                    along = arm.arm_position(q, params) - shoulder
                    assert np.allclose(np.cross(along, u), 0.0, atol=1e-12) and np.linalg.norm(along) > 0.04


def test_figure_2_1_is_drawn_at_the_pose_its_caption_gives():
    q1, q2, q3 = numbers(r"at \$q_1 = " + NUMBER + r"\$, \$q_2 = " + NUMBER + r"\$, \$q_3 = " + NUMBER + r"\$ rad\. "
                         r"The dashed lines", CHAPTER_2)
    assert arm_figures.DH_POSE == (q1, q2, q3)
    words = re.sub(r"<[^>]+>", "", arm_figures.arm_dh_frames()).replace("\u00a0", " ")  # the SVG's text
    for name, value in (("l1", THESIS.l1), ("l2", THESIS.l2), ("l3", THESIS.l3)):
        assert "{} = {:g} m".format(name, value) in words
