"""Figures of chapter 12, teleoperation under delay (paper 2's whole system, lab issue 14): the architecture (the
operator, the master, the two channels with their delay and what travels on each, the slaves, the environment),
the delayed-damping stability boundary of force reflection with the lab's reflection runs as points, and the
environment estimator's convergence under a rich and a poor excitation.

Every value comes from the scenario files (``scenarios/teleoperation.yaml`` and its reflection variant,
``scenarios/contact_estimation.yaml`` and its poor variant) or from runs of them (:func:`mmlab.sim.run`, kept once
per process like chapter 9's snapshot run); the boundary is :func:`delayed_damping_limit` and
:func:`delayed_loop_limit`, computed from the scenario's scalings, target model and environment.  Nothing drawn
is typed in but the drawing's own layout.
"""
from __future__ import annotations

import math

import numpy as np

from ..viz.svg import ACCENT, GOLD, INK, MUTED, PURPLE, WARM, Axes, Drawing, block, rich_text
from .registry import figure, scenario

DEFAULT_SCENARIO = "teleoperation.yaml"
REFLECTION_SCENARIO = "teleoperation_reflection.yaml"
RICH_SCENARIO = "contact_estimation.yaml"
POOR_SCENARIO = "contact_estimation_poor.yaml"
# The boundary figure's reflection runs: (B_e on axis 1 [N s/m], T [s]); axis 2 keeps the file's B_e.  Chosen to
# straddle the boundary at three dampings (a drawing choice; the outcome of each is the run's).  Each run is
# BOUNDARY_RUN_DURATION long: every diverging one of these stops within 2.6 s (measured), a bounded one shows no
# growth over it.
BOUNDARY_RUNS = ((50.0, 0.0), (50.0, 0.02), (50.0, 0.025), (50.0, 0.03), (50.0, 0.04), (50.0, 0.05),
                 (75.0, 0.015), (75.0, 0.02), (25.0, 0.05))
BOUNDARY_RUN_DURATION = 4.0  # s
_RUNS = {}


# --- the stability boundary of a delayed damper -------------------------------------------------------------------

def reflected_damping(values, axis):
    """b = k_f k_m B_e [N s/m] on ``axis`` (0 or 1): the damping the target model feels through force reflection,
    2 T late (the slaves' payload follows k_m times the master's hand, T late; its environment's force returns
    T later, scaled by k_f)."""
    chan = values["channel"]
    return float(chan["force_scale"]) * float(chan["position_scale"]) * float(values["environment"]["damping"][axis])


def reflected_stiffness(values, axis):
    """k = k_f k_m K_e [N/m] on ``axis``: the environment's stiffness as the target model feels it, 2 T late."""
    chan = values["channel"]
    return float(chan["force_scale"]) * float(chan["position_scale"]) * float(values["environment"]["stiffness"][axis])


def delayed_damping_limit(mass, damping):
    """The round-trip delay [s] at which ``m x'' + b x'(t - tau) = 0`` loses stability: tau = (pi / 2) m / b.

    The characteristic equation m s + b e^(-s tau) = 0 (for the velocity) has a root s = i omega on the imaginary
    axis when b cos(omega tau) = 0 and m omega = b sin(omega tau): omega = b / m and omega tau = pi / 2.

        >>> round(delayed_damping_limit(2.0, 50.0), 6)     # the default's axis 1: b = 0.1 x 10 x 50 N s/m
        0.062832
    """
    if not (mass > 0.0 and damping > 0.0):
        raise ValueError("mass and damping must be > 0, got {!r} and {!r}".format(mass, damping))
    return 0.5 * math.pi * mass / damping


def delayed_loop_limit(mass, own_damping, damping, stiffness):
    """The round-trip delay tau [s] at which ``m x'' + c x' + b x'(t - tau) + k x(t - tau) = 0`` first loses
    stability (c the target model's own damping, undelayed; b, k the reflected ones): the loop
    m s^2 + c s + (b s + k) e^(-s tau) has a root s = i omega when |i b omega + k| = |m omega^2 - i c omega|,
    m^2 omega^4 + (c^2 - b^2) omega^2 - k^2 = 0 (one positive root omega^2), and omega tau is the phase
    arg(k + i b omega) - arg(m omega^2 - i c omega).  Stable below it (at tau = 0 the loop is a damped
    mass-spring, c + b > 0, k > 0).

        >>> round(delayed_loop_limit(2.0, 0.0, 50.0, 0.0), 6) == round(delayed_damping_limit(2.0, 50.0), 6)
        True
        >>> round(delayed_loop_limit(2.0, 0.4, 50.0, 50.0), 4)   # the default's axis 1 with C_d and K_e
        0.0615
    """
    m, c, b, k = float(mass), float(own_damping), float(damping), float(stiffness)
    if not (m > 0.0 and c >= 0.0 and b > 0.0 and k >= 0.0):
        raise ValueError("need mass > 0, own damping >= 0, damping > 0, stiffness >= 0; got {!r}".format(
            (mass, own_damping, damping, stiffness)))
    linear = b * b - c * c
    omega2 = (linear + math.sqrt(linear * linear + 4.0 * m * m * k * k)) / (2.0 * m * m)
    if omega2 <= 0.0:  # c >= b and k = 0: the own damping outweighs the delayed one at every delay
        return math.inf
    omega = math.sqrt(omega2)
    phase = math.atan2(b * omega, k) - math.atan2(-c * omega, m * omega2)
    return phase / omega


def boundary_runs():
    """The boundary figure's runs: [(B_e axis 1, T, diverged, stop time or None, reason or None)], each the
    reflection scenario with that B_e and T, :data:`BOUNDARY_RUN_DURATION` long, without the comparison engine;
    run once per process."""
    from ..sim import run

    out = []
    base = scenario(REFLECTION_SCENARIO).values
    for damping, delay in BOUNDARY_RUNS:
        key = (damping, delay)
        if key not in _RUNS:
            overrides = {"environment.damping": [damping, float(base["environment"]["damping"][1])],
                         "channel.delay": delay, "simulation.duration": BOUNDARY_RUN_DURATION,
                         "simulation.compare_engine": "none"}
            status = run(scenario(REFLECTION_SCENARIO, overrides)).status
            _RUNS[key] = (bool(status["diverged"]), status["diverged_at"], status["reason"])
        out.append((damping, delay) + _RUNS[key])
    return out


@figure("teleoperation-delay-boundary")
def delay_boundary_figure():
    """The round trip 2T against b/m, the reflected damping over the target's mass: the boundary
    b 2T / m = pi / 2 of the delayed damper, the exact boundary with the target's own damping and axis 1's
    delayed spring, the default scenario's two axes, and the lab's reflection runs as points (ring: bounded over
    the run, cross: diverged)."""
    values = scenario(REFLECTION_SCENARIO).values
    target = values["master"]["target"]
    mass, own = float(target["mass"][0]), float(target["damping"][0])
    k_scale = float(values["channel"]["force_scale"]) * float(values["channel"]["position_scale"])
    spring = reflected_stiffness(values, 0)
    axes_b = [reflected_damping(values, j) / float(target["mass"][j]) for j in range(2)]
    limits = [delayed_damping_limit(float(target["mass"][j]), reflected_damping(values, j)) for j in range(2)]
    exact_default = delayed_loop_limit(mass, own, reflected_damping(values, 0), spring)
    runs = boundary_runs()
    x_max, y_max = 45.0, 0.14
    d = Drawing((0.0, 0.0, 100.0, 70.0), width=700,
                title="Force reflection under delay: where the delayed damping makes the loop unstable",
                description=_boundary_description(values, axes_b, limits, exact_default, runs, spring))
    plot = Axes(d, (12.0, 12.0), (62.0, 52.0), (0.0, x_max), (0.0, y_max))
    plot.frame([5.0 * k for k in range(10)], [0.02 * k for k in range(8)],
               "b/m = k_{f}k_{m}B_{e}/M_{d} [1/s]", "round trip 2T [s]", y_format="{:.2f}")
    # the simple boundary, (pi/2) m / b, and the exact one with C_d and axis 1's spring
    xs = [x_max * k / 400.0 for k in range(1, 401)]
    for points in _inside([(x, delayed_damping_limit(mass, x * mass)) for x in xs], y_max):
        plot.curve([p[0] for p in points], [p[1] for p in points], INK, 2.0)
    for points in _inside([(x, delayed_loop_limit(mass, own, x * mass, spring)) for x in xs], y_max):
        plot.curve([p[0] for p in points], [p[1] for p in points], ACCENT, 1.6, dash="6 4")
    # the default's two axes
    for j, colour in ((0, PURPLE), (1, GOLD)):
        d.line(plot.to(axes_b[j], 0.0), plot.to(axes_b[j], limits[j]), colour, 1.0, dash="2 3")
        d.dot(plot.to(axes_b[j], limits[j]), colour, 4.0)
        rich_text(d, plot.to(axes_b[j], limits[j]), "axis {}: 2T < {:.0f} ms".format(j + 1, 1000.0 * limits[j]),
                  colour, 11, anchor="start", offset=(6.0, 4.0))
    # the runs
    for damping, delay, diverged, _, _ in runs:
        at = plot.to(k_scale * damping / mass, 2.0 * delay)
        if diverged:
            r = 1.1
            d.line((at[0] - r, at[1] - r), (at[0] + r, at[1] + r), WARM, 2.0)
            d.line((at[0] - r, at[1] + r), (at[0] + r, at[1] - r), WARM, 2.0)
        else:
            d.circle(at, 0.9, ACCENT, 1.8, fill="#ffffff")
    # the legend, right of the plot
    x0, y = 77.0, 62.0
    d.line((x0, y), (x0 + 3.5, y), INK, 2.0)
    rich_text(d, (x0 + 4.5, y), "b 2T/m = π/2", INK, 11, anchor="start", offset=(0.0, -4.0))
    y -= 4.5
    d.line((x0, y), (x0 + 3.5, y), ACCENT, 1.6, dash="6 4")
    rich_text(d, (x0 + 4.5, y), "with C_{d} and a delayed", INK, 11, anchor="start", offset=(0.0, -4.0))
    rich_text(d, (x0 + 4.5, y - 3.0), "spring k = {:g} N/m".format(spring), INK, 11, anchor="start",
              offset=(0.0, -4.0))
    y -= 9.0
    d.circle((x0 + 1.75, y), 0.9, ACCENT, 1.8, fill="#ffffff")
    rich_text(d, (x0 + 4.5, y), "run bounded", INK, 11, anchor="start", offset=(0.0, -4.0))
    y -= 4.5
    d.line((x0 + 0.65, y - 1.1), (x0 + 2.85, y + 1.1), WARM, 2.0)
    d.line((x0 + 0.65, y + 1.1), (x0 + 2.85, y - 1.1), WARM, 2.0)
    rich_text(d, (x0 + 4.5, y), "run diverged", INK, 11, anchor="start", offset=(0.0, -4.0))
    y -= 6.0
    for words in ("reflection runs of", "{:g} s each, M_{{d}} = {:g} kg,".format(BOUNDARY_RUN_DURATION, mass),
                  "k_{{f}}k_{{m}} = {:g}; B_{{e}} varied".format(k_scale), "on axis 1 only"):
        rich_text(d, (x0, y), words, MUTED, 11, anchor="start", offset=(0.0, -4.0))
        y -= 3.2
    return d.svg()


def _inside(points, top):
    """The runs of consecutive ``points`` (x, y) with y <= ``top``: the pieces of a curve inside a plot."""
    pieces, current = [], []
    for p in points:
        if p[1] <= top:
            current.append(p)
        elif current:
            pieces.append(current)
            current = []
    if current:
        pieces.append(current)
    return [piece for piece in pieces if len(piece) > 1]


def _boundary_description(values, axes_b, limits, exact_default, runs, spring):
    chan = values["channel"]
    target = values["master"]["target"]
    bounded = ["2T = {:g} ms at b/m = {:g}".format(2000.0 * delay, chan["force_scale"] * chan["position_scale"]
                                                      * damping / float(target["mass"][0]))
               for damping, delay, diverged, _, _ in runs if not diverged]
    diverged = ["2T = {:g} ms at b/m = {:g} (stopped at {:.2f} s)".format(
        2000.0 * delay, chan["force_scale"] * chan["position_scale"] * damping / float(target["mass"][0]), stop)
        for damping, delay, gone, stop, _ in runs if gone]
    return ("A plot of the round-trip delay 2T in seconds (vertical, 0 to 0.14) against b/m in 1/s (horizontal, 0 to "
            "45), where b = k_f k_m B_e is the environment's damping as the master's target model feels it through "
            "force reflection and m = M_d = {m:g} kg the target's mass. A solid black curve is the boundary "
            "b 2T / m = pi/2 of the delayed damper m x'' + b x'(t - 2T) = 0: below it the loop is stable, above it "
            "not. A dashed teal curve, a little lower, is the exact boundary with the target's own damping "
            "C_d = {c:g} N s/m and the environment's stiffness on axis 1 felt 2T late (k = {k:g} N/m); at small "
            "b/m it falls well below the solid one, because a delayed spring alone is also unstable. Dotted "
            "verticals mark the default scenario's axis 1 (b/m = {b1:g}, 2T < {l1:.1f} ms) and axis 2 (b/m = "
            "{b2:g}, 2T < {l2:.1f} ms); with C_d and axis 1's spring the limit on axis 1 is {ex:.1f} ms. Points are "
            "the lab's reflection runs of {dur:g} s: rings where the run stayed bounded ({ok}), crosses where it "
            "diverged ({bad}).").format(
                m=float(target["mass"][0]), c=float(target["damping"][0]), k=spring, b1=axes_b[0],
                l1=1000.0 * limits[0], b2=axes_b[1], l2=1000.0 * limits[1], ex=1000.0 * exact_default,
                dur=BOUNDARY_RUN_DURATION, ok="; ".join(bounded), bad="; ".join(diverged))


# --- the architecture ---------------------------------------------------------------------------------------------

@figure("teleoperation-architecture")
def architecture_figure():
    """The whole system as a block diagram: the operator pushes the master's handle; the master's adaptive robust
    law makes it follow the target impedance model; its position goes forward over a channel of delay T; the slaves
    smooth and scale it into the payload's path and carry the payload against the environment; the environment's
    estimate (prediction) or its measured force (reflection) goes back over a channel of delay T; the master predicts
    the force from the estimate and its own position, and the target model feels k_f times it."""
    values = scenario(DEFAULT_SCENARIO).values
    chan, human = values["channel"], values["human"]
    n = int(values["team"]["count"])
    delay, k_m, k_f = float(chan["delay"]), float(chan["position_scale"]), float(chan["force_scale"])
    d = Drawing((0.0, 0.0, 980.0, 470.0), width=980,
                title="Teleoperation under delay: one master, a team of slaves, two delayed channels",
                description=(
                    "A block diagram in two halves, the master site on the left and the slave site on the right, "
                    "joined by two channels, each delaying what it carries by T = {T:g} s. On the left: the operator "
                    "pushes the master's handle with F_h = A [0.5 sin(pi t), sin(pi t)] N (A = {A:g} here); the "
                    "target impedance model M_d x_md'' + C_d x_md' = F_h - k_f F_fb sets where the handle should be; "
                    "the master's adaptive robust law (paper 2's eqs. 38 to 42) makes the handle x_m follow x_md. "
                    "The forward channel carries x_m to the slaves. On the right: the slaves scale it by k_m = "
                    "{km:g} about the payload's start and smooth it with H_r into the payload's desired path; the "
                    "object-level law, the distribution and the {n} robots carry the payload, which presses on the "
                    "environment F_e = B_e x' + K_e (x - p_0) + C_e. The estimator identifies the environment from "
                    "the measured F_e and the payload's motion. The backward channel carries, in the prediction "
                    "mode, the estimate theta_e_hat (six numbers), or, in the reflection mode, the measured force F_e. "
                    "Back at the master, the prediction block applies the delayed estimate to the master's own "
                    "current, undelayed position and velocity (eq. 35), and the target model feels k_f = {kf:g} "
                    "times the predicted force; in the reflection mode it feels k_f times F_e, T late. A bracket "
                    "marks the loop that then closes at the master without delay: target model, prediction, "
                    "target model.").format(T=delay, A=float(human["amplitude"]), km=k_m, n=n, kf=k_f))
    # the two sites
    _frame(d, (10.0, 460.0), (340.0, 450.0), ACCENT, "the master site")
    _frame(d, (630.0, 460.0), (340.0, 450.0), PURPLE, "the slave site ({} robots)".format(n))
    operator, target, arm = (180.0, 395.0), (180.0, 270.0), (180.0, 150.0)
    predict = (180.0, 40.0)
    filt, team, env = (800.0, 395.0), (800.0, 270.0), (800.0, 150.0)
    estimator = (800.0, 40.0)
    block(d, operator, (250.0, 62.0), ["Operator", "F_{h} = A[0.5 sin πt, sin πt] N", "A = {:g}".format(
        float(human["amplitude"]))])
    block(d, target, (300.0, 72.0), ["Target model (eq. 36)", "M_{d}ẍ_{md} + C_{d}ẋ_{md} = F_{h} − k_{f}F_{fb}",
                                     "k_{{f}} = {:g}".format(k_f)], ACCENT)
    block(d, arm, (300.0, 72.0), ["Master arm + ARC (eqs. 38-42)", "x_{m} follows x_{md}",
                                  "vertical plane, gravity"], ACCENT)
    block(d, predict, (300.0, 62.0), ["Prediction (eq. 35)", "F̂_{e} = θ̂_{e}(t − T) at k_{m}(x_{m} − x_{m0}), k_{m}ẋ_{m}"],
          ACCENT)
    block(d, filt, (300.0, 62.0), ["Payload's path", "x_{od} = H_{r}[x_{o}(0) + k_{m}(x_{m}(t − T) − x_{m}(0))]"],
          PURPLE)
    block(d, team, (300.0, 72.0), ["The team", "object ARC, distribution,", "{} robots, bases".format(n)], PURPLE)
    block(d, env, (300.0, 72.0), ["Payload on the environment", "F_{e} = B_{e}ẋ + K_{e}(x − p_{0}) + C_{e}",
                                  "(measured at the payload)"], PURPLE)
    block(d, estimator, (300.0, 62.0), ["Estimator (RLS, H_{f})", "θ̂_{e} = [B̂_{1}, B̂_{2}, K̂_{1}, K̂_{2}, Ĉ_{1}, Ĉ_{2}]"],
          PURPLE)
    # the master site's arrows
    d.arrow((operator[0], operator[1] - 31.0), (target[0], target[1] + 36.0), INK)
    rich_text(d, (operator[0], 0.5 * (operator[1] + target[1])), "F_{h}", INK, 12, anchor="start", offset=(8.0, 0.0))
    d.arrow((target[0], target[1] - 36.0), (arm[0], arm[1] + 36.0), INK)
    rich_text(d, (target[0], 0.5 * (target[1] + arm[1])), "x_{md}, ẋ_{md}, ẍ_{md}", INK, 12, anchor="start",
              offset=(8.0, 0.0))
    # the local loop: prediction back into the target model (left side)
    d.line((predict[0] - 150.0, predict[1]), (20.0, predict[1]), ACCENT, 1.6)
    d.line((20.0, predict[1]), (20.0, target[1]), ACCENT, 1.6)
    d.arrow((20.0, target[1]), (target[0] - 150.0, target[1]), ACCENT, 1.6)
    gap = 0.5 * (target[1] + arm[1])
    rich_text(d, (20.0, gap), "k_{f}F̂_{e}", ACCENT, 12, anchor="start", offset=(5.0, 2.0))
    rich_text(d, (20.0, gap), "no delay", ACCENT, 11, anchor="start", offset=(5.0, -14.0))
    d.arrow((arm[0], arm[1] - 36.0), (predict[0], predict[1] + 31.0), INK)
    rich_text(d, (arm[0], 0.5 * (arm[1] + predict[1])), "x_{m}, ẋ_{m} (now)", INK, 12, anchor="start",
              offset=(8.0, 0.0))
    # the channels, and what each carries
    top_y, bottom_y = 330.0, 95.0
    forward, backward = (490.0, top_y), (490.0, bottom_y)
    block(d, forward, (200.0, 66.0), ["Forward channel", "delay T = {:g} s".format(delay), "carries x_{m}"], INK)
    block(d, backward, (200.0, 66.0), ["Backward channel", "delay T = {:g} s".format(delay),
                                       "carries θ̂_{e}, or F_{e}"], INK)
    d.line((arm[0] + 150.0, arm[1]), (360.0, arm[1]), INK, 1.5)
    d.line((360.0, arm[1]), (360.0, top_y), INK, 1.5)
    d.arrow((360.0, top_y), (forward[0] - 100.0, top_y), INK)
    d.line((forward[0] + 100.0, top_y), (620.0, top_y), INK, 1.5)
    d.line((620.0, top_y), (620.0, filt[1]), INK, 1.5)
    d.arrow((620.0, filt[1]), (filt[0] - 150.0, filt[1]), INK)
    d.arrow((filt[0], filt[1] - 31.0), (team[0], team[1] + 36.0), INK)
    rich_text(d, (filt[0], 0.5 * (filt[1] + team[1])), "x_{od}", INK, 12, anchor="start", offset=(8.0, 0.0))
    d.arrow((team[0], team[1] - 36.0), (env[0], env[1] + 36.0), INK)
    rich_text(d, (team[0], 0.5 * (team[1] + env[1])), "the robots' forces", INK, 12, anchor="start",
              offset=(8.0, 0.0))
    d.arrow((env[0], env[1] - 36.0), (estimator[0], estimator[1] + 31.0), INK)
    rich_text(d, (env[0], 0.5 * (env[1] + estimator[1])), "F_{e}, x − p_{0}, ẋ", INK, 12, anchor="start",
              offset=(8.0, 0.0))
    # back: the estimate (prediction) or the force (reflection)
    d.line((estimator[0] - 150.0, estimator[1]), (620.0, estimator[1]), INK, 1.5)
    d.line((620.0, estimator[1]), (620.0, bottom_y), INK, 1.5)
    d.arrow((620.0, bottom_y), (backward[0] + 100.0, bottom_y), INK)
    d.line((backward[0] - 100.0, bottom_y), (360.0, bottom_y), INK, 1.5)
    d.line((360.0, bottom_y), (360.0, predict[1]), INK, 1.5)
    d.arrow((360.0, predict[1]), (predict[0] + 150.0, predict[1]), INK)
    # reflection's path: F_e(t - T) straight into the target model, dashed
    d.line((430.0, bottom_y + 33.0), (430.0, target[1] - 20.0), WARM, 1.4, dash="5 4")
    d.arrow((430.0, target[1] - 20.0), (target[0] + 150.0, target[1] - 20.0), WARM, 1.4)
    middle = 0.5 * (bottom_y + 33.0 + target[1] - 20.0)
    rich_text(d, (430.0, middle), "reflection:", WARM, 11, anchor="start", offset=(6.0, 16.0))
    rich_text(d, (430.0, middle), "k_{f}F_{e}(t − T), felt", WARM, 11, anchor="start", offset=(6.0, 0.0))
    rich_text(d, (430.0, middle), "a round trip 2T late", WARM, 11, anchor="start", offset=(6.0, -16.0))
    return d.svg()


def _frame(d, corner, size, colour, words):
    """A dashed frame round a site's blocks: ``corner`` its top left, ``size`` (width, height), drawing units."""
    d.items.append('<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" rx="8" fill="none" stroke="{}" '
                   'stroke-width="1" stroke-dasharray="6 4" />'.format(
                       *d.point(corner), size[0] * d.scale, size[1] * d.scale, colour))
    rich_text(d, (corner[0] + size[0], corner[1]), words, colour, 12, anchor="end", offset=(-6.0, -14.0))


# --- the estimator's convergence ----------------------------------------------------------------------------------

def estimation_runs():
    """The rich and the poor contact runs (scenarios :data:`RICH_SCENARIO`, :data:`POOR_SCENARIO`), run once per
    process: {"rich": Trace, "poor": Trace}."""
    from ..sim import run

    for key, name in (("rich", RICH_SCENARIO), ("poor", POOR_SCENARIO)):
        if key not in _RUNS:
            _RUNS[key] = run(scenario(name))
    return {"rich": _RUNS["rich"], "poor": _RUNS["poor"]}


@figure("teleoperation-rls-excitation")
def rls_excitation_figure():
    """Left: axis 1's damping and stiffness estimates over the first 15 s, under the rich excitation (two sines of
    0.1 and 0.05 m) and the poor one (one 1 cm sine, stopped at 5 s), against their true values.  Right: the poor
    run's lambda_max(Gamma) on axis 1 over its 120 s on a log scale: it falls while the contact moves, then
    forgetting winds it up until the cap stops it."""
    runs = estimation_runs()
    rich, poor = runs["rich"], runs["poor"]
    truth = rich.details["true"]
    cap = float(poor.details["cap"])
    stop = float(poor.details["stop_time"])
    horizon = float(rich.series["t"][-1])
    d = Drawing((0.0, 0.0, 120.0, 60.0), width=860,
                title="The estimator under a rich and a poor excitation, and the covariance's wind-up",
                description=_rls_description(rich, poor, truth, cap, stop, horizon))
    left = Axes(d, (9.0, 11.0), (50.0, 44.0), (0.0, horizon), (0.0, 100.0))
    left.frame([2.5 * k for k in range(int(horizon / 2.5) + 1)], [20.0 * k for k in range(6)], "t [s]",
               "axis 1's estimates: B̂_{1} [N s/m], K̂_{1} [N/m]")
    for key, colour in (("B1", PURPLE), ("K1", GOLD)):
        k = ("B1", "B2", "K1", "K2", "C1", "C2").index(key)
        d.line(left.to(0.0, truth[k]), left.to(horizon, truth[k]), MUTED, 1.0, dash="2 3")
        for trace, dash in ((rich, None), (poor, "6 4")):
            t = trace.series["t"]
            keep = t <= horizon + 1e-9
            step = max(1, int(np.sum(keep) // 400))
            left.curve(t[keep][::step], trace.series["estimate"][keep][::step, k], colour, 1.8, dash)
    legend = [(PURPLE, None, "B̂_{1}, rich"), (PURPLE, "6 4", "B̂_{1}, poor"), (GOLD, None, "K̂_{1}, rich"),
              (GOLD, "6 4", "K̂_{1}, poor"), (MUTED, "2 3", "true B_{1} = K_{1} = " + "{:g}".format(truth[0]))]
    y = 38.0  # the legend, below the curves (every estimate stays above 45 in both runs)
    for colour, dash, words in legend:
        d.line(left.to(0.55 * horizon, y), left.to(0.63 * horizon, y), colour, 1.8, dash=dash)
        rich_text(d, left.to(0.65 * horizon, y), words, INK, 11, anchor="start", offset=(0.0, -4.0))
        y -= 7.0
    # right: lambda_max on axis 1, log scale
    t, lam = poor.series["t"], poor.series["lambda_max"][:, 0]
    low, high = math.floor(math.log10(max(float(lam.min()), 1e-9))), math.ceil(math.log10(cap * 2.0))
    right = Axes(d, (72.0, 11.0), (44.0, 44.0), (0.0, float(t[-1])), (low, high))
    right.frame([20.0 * k for k in range(int(float(t[-1]) / 20.0) + 1)], [], "t [s]",
                "poor run: λ_{max}(Γ_{1}), log scale")
    for power in range(int(low), int(high) + 1):
        d.line(right.to(0.0, power), (right.to(0.0, power)[0] - 5.0 / d.scale, right.to(0.0, power)[1]), INK, 1.0)
        d.text(right.to(0.0, power), "{:g}".format(10.0 ** power), MUTED, size=11, anchor="end", offset=(-8.0, -4.0))
    d.line(right.to(0.0, math.log10(cap)), right.to(float(t[-1]), math.log10(cap)), WARM, 1.0, dash="4 3")
    rich_text(d, right.to(float(t[-1]), math.log10(cap)), "cap ζ_{{M}} = {:g}".format(cap), WARM, 11, anchor="end",
              offset=(0.0, 6.0))
    d.line(right.to(stop, low), right.to(stop, high), MUTED, 1.0, dash="2 3")
    rich_text(d, right.to(stop, high), "motion stops, {:g} s".format(stop), MUTED, 11, anchor="start",
              offset=(4.0, -14.0))
    step = max(1, len(t) // 600)
    right.curve(t[::step], np.log10(lam[::step]), PURPLE, 1.8)
    return d.svg()


def _rls_description(rich, poor, truth, cap, stop, horizon):
    m_rich, m_poor = rich.metrics, poor.metrics

    def settled(m, k):
        when = m["estimate_settle_time"][k]
        return "within 5 % from {:.2f} s".format(when) if when is not None else "not within 5 % at the end"

    passes = m_poor["covariance_cap_time"][0]
    t, lam = poor.series["t"], poor.series["lambda_max"][:, 0]
    at_stop = float(lam[int(np.argmin(np.abs(t - stop)))])
    return ("Two plots. Left, over the first {h:g} s: axis 1's damping estimate B1_hat and stiffness estimate K1_hat "
            "from paper 2's start (80 and 80), with the true values {b:g} N s/m and {k:g} N/m as a dotted line. "
            "Under the rich excitation (solid) both reach the truth: B1_hat {rb}, K1_hat {rk}. Under the poor "
            "excitation (dashed: one 1 cm sine on axis 1, the motion stopped at {s:g} s) both creep and then stop "
            "where they were when the motion stopped: B1_hat ends at {pb:.1f} and K1_hat at {pk:.1f}. Right, over "
            "the poor run's {d:g} s on a logarithmic scale: the largest eigenvalue of axis 1's covariance Gamma. "
            "It falls only from {l0:g} to {ls:.0f} while the contact moves, and once the motion stops at {s:g} s forgetting "
            "grows it by e every 1/alpha seconds until it passes the cap {c:g} at {ct:.1f} s, where it stops.").format(
                h=horizon, b=truth[0], k=truth[2], rb=settled(m_rich, 0), rk=settled(m_rich, 2), s=stop,
                pb=m_poor["estimate_final"][0], pk=m_poor["estimate_final"][2], d=m_poor["duration"], c=cap,
                l0=float(lam[0]), ls=at_stop,
                ct=passes if passes is not None else float("nan"))
