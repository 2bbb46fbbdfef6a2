"""Figures of chapters 5 and 6, the base's controller: the cascade of loops, how the lateral error dies
out under Kanayama's law, the robust term and its boundary layer, and the CMAC's overlapping tilings.

Every number these figures show comes from the lab's scenario files, runs and control code.
"""
from __future__ import annotations

import math

import numpy as np

from ..control import cmac as cmac_module
from ..control.backstepping import error_rate_unchecked, kanayama_command_unchecked
from ..control.sliding_mode import robust_term
from ..sim import run
from ..viz.svg import ACCENT, GOLD, INK, MUTED, PURPLE, WARM, Axes, Drawing, block, rich_text
from .registry import figure, scenario

LAYER_COLOURS = (ACCENT, WARM, PURPLE, GOLD)


def linearised_error_matrix(v_r, omega_r, gains, step=1e-7):
    """The 3x3 matrix A of the error dynamics linearised about zero error, ``e_dot = A e``, for a reference
    moving at constant (v_r, omega_r) and a base that follows Kanayama's command exactly (v = v_c,
    omega = omega_c): central differences of the lab's own law and error rate, so A is the lab's."""
    reference = np.array([float(v_r), float(omega_r)])
    gains = tuple(float(k) for k in gains)

    def rate(error):
        command = kanayama_command_unchecked(error, reference, gains)
        return error_rate_unchecked(error, command, reference)

    columns = []
    for k in range(3):
        bump = np.zeros(3)
        bump[k] = step
        columns.append((rate(bump) - rate(-bump)) / (2.0 * step))
    return np.array(columns).T


def slow_pole(matrix):
    """The decay rate [1/s] of the slowest mode of ``e_dot = A e``: minus the largest real part of A's eigenvalues."""
    return -float(np.max(np.linalg.eigvals(matrix).real))


def circle_reference(name="base_circle.yaml", overrides=None):
    """(v_r [m/s], omega_r [rad/s], (K1, K2, K3), duration [s]) of a circle scenario: v_r = R omega_r."""
    sc = scenario(name, overrides)
    omega_r = sc.get("reference.angular_rate")
    gains = tuple(sc.get("controller.gains." + k) for k in ("K1", "K2", "K3"))
    return sc.get("reference.radius") * omega_r, omega_r, gains, sc.get("simulation.duration")


def _nb(words):
    """``words`` with the space after each sub- or superscript made non-breaking (some renderers drop a plain one)."""
    return words.replace("} ", "}\u00a0")


def _rich(d, at, words, *args, **kwargs):
    """:func:`rich_text` with :func:`_nb` applied."""
    rich_text(d, at, _nb(words), *args, **kwargs)


def _block(d, centre, size, lines, *args):
    """:func:`block` with :func:`_nb` applied to each line."""
    block(d, centre, size, [_nb(line) for line in lines], *args)


def _frame(d, corner, size, colour, label):
    """A dashed frame around a group of blocks, its label just above its top-left corner."""
    x, y = d.point((corner[0], corner[1] + size[1]))
    d.items.append('<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" rx="8" fill="none" stroke="{}" '
                   'stroke-width="1" stroke-dasharray="6 4" />'.format(x, y, size[0] * d.scale, size[1] * d.scale,
                                                                        colour))
    _rich(d, (corner[0], corner[1] + size[1]), label, colour, 12, anchor="start", offset=(4.0, 5.0))


# --- chapter 5: the cascade -----------------------------------------------------------------------

@figure("base-control-loop")
def base_control_loop():
    """The base's controller as thesis Fig. 8.1 draws it: the reference, Kanayama's law, the torque loop
    (sliding mode with the CMAC's feed-forward), the robot, and the pose and velocity fed back.
    (A diagram: its coordinates are drawing choices; it shows no numbers.)"""
    d = Drawing((0.0, 20.0, 940.0, 490.0), width=940,
                title="The base's control loops: Kanayama's law cascaded into a sliding-mode torque loop",
                description="A block diagram. The reference robot gives its pose q_r and velocity v_r, omega_r to "
                            "Kanayama's law, which also receives the base's pose q, forms the error e_1, e_2, e_3 "
                            "in the robot frame (eq. 7.6) and commands the velocity nu_c (eq. 7.7) and its rate. "
                            "The sliding-mode torque law compares nu_c with the base's velocity nu through the "
                            "surface s, adds the CMAC's feed-forward f-hat, and outputs the sprocket torques tau. "
                            "The disturbance torques tau_d add to tau at the sprockets. The base's dynamics turn "
                            "the torques into the velocity nu, and the kinematics q-dot = S(q) nu into the pose q. "
                            "The CMAC reads nu_c and its rate and learns from s. The outer loop closes on the pose, "
                            "the inner loop on the velocity. Dashed frames mark the kinematic loop (chapter 5) "
                            "and the torque loop (chapter 6).")
    ref, law, smc, net = (95.0, 300.0), (330.0, 300.0), (610.0, 300.0), (610.0, 420.0)
    total, plant, kin = (805.0, 300.0), (805.0, 150.0), (470.0, 60.0)
    _frame(d, (218.0, 250.0), (224.0, 102.0), ACCENT, "kinematic loop (chapter 5)")
    _frame(d, (478.0, 250.0), (264.0, 212.0), PURPLE, "torque loop (chapter 6)")
    # blocks
    _block(d, ref, (150.0, 78.0), ["Reference robot", "q_{r} = [x_{r}, y_{r}, θ_{r}]", "v_{r}, ω_{r}"])
    _block(d, law, (200.0, 78.0), ["Kanayama's law", "e = [e_{1}, e_{2}, e_{3}], eq. 7.6",
                                  "ν_{c} = [v_{c}, ω_{c}], eq. 7.7"], ACCENT)
    _block(d, smc, (240.0, 78.0), ["Sliding-mode torque law", "s = Λe + ė,  ė = ν_{c} − ν",
                                  "τ = Ē^{−1}[f̂ + K_{s}s + robust term]"], PURPLE)
    _block(d, net, (200.0, 58.0), ["CMAC", "f̂ = Σ_{j} ξ_{j} 𝒲[a_{j}]"], PURPLE)
    _block(d, plant, (210.0, 78.0), ["Base dynamics", "M̄ν̇ + C̄ν + F̄ + Ḡ", "= Ē(τ + τ_{d})"])
    _block(d, kin, (210.0, 58.0), ["Kinematics", "q̇ = S(q)ν"])
    # the summing point of the torques and the disturbance
    d.circle(total, 11.0, INK, 1.5, fill="#ffffff")
    _rich(d, total, "+", INK, 15, offset=(0.0, -5.0))
    # forward path
    d.arrow((ref[0] + 75.0, ref[1]), (law[0] - 100.0, law[1]), INK)
    d.arrow((law[0] + 100.0, law[1]), (smc[0] - 120.0, smc[1]), INK)
    _rich(d, (smc[0] - 150.0, law[1]), "ν_{c}, ν̇_{c}", INK, 13, offset=(0.0, -18.0))
    d.arrow((smc[0] + 120.0, smc[1]), (total[0] - 11.0, total[1]), INK)
    _rich(d, (smc[0] + 120.0, smc[1]), "τ", INK, 14, anchor="start", offset=(10.0, 8.0), italic=True)
    d.arrow((total[0], 420.0), (total[0], total[1] + 11.0), WARM)
    _rich(d, (total[0], 420.0), "disturbance τ_{d}", WARM, 13, offset=(0.0, 8.0))
    d.arrow((total[0], total[1] - 11.0), (plant[0], plant[1] + 39.0), INK)
    # the velocity: out of the dynamics, to the kinematics and back to the torque loop
    d.line((plant[0] - 105.0, plant[1]), (smc[0], plant[1]), INK)
    _rich(d, (plant[0] - 105.0, plant[1]), "ν = [v, ω]", INK, 13, anchor="end", offset=(-8.0, 8.0))
    d.arrow((smc[0], plant[1]), (smc[0], smc[1] - 39.0), INK)
    d.dot((smc[0], plant[1]), INK, 3.5)
    d.line((smc[0], plant[1]), (smc[0], kin[1]), INK)
    d.arrow((smc[0], kin[1]), (kin[0] + 105.0, kin[1]), INK)
    _rich(d, (smc[0], 105.0), "inner loop: ν", MUTED, 11, anchor="start", offset=(8.0, 0.0))
    # the pose back to Kanayama's law
    d.line((kin[0] - 105.0, kin[1]), (law[0], kin[1]), INK)
    d.arrow((law[0], kin[1]), (law[0], law[1] - 39.0), INK)
    _rich(d, (law[0], 120.0), "q = [x, y, θ]", INK, 13, anchor="end", offset=(-8.0, 0.0))
    _rich(d, (law[0], 150.0), "outer loop: q", MUTED, 11, anchor="start", offset=(8.0, 0.0))
    # the CMAC: reads the command, feeds forward f-hat, learns from s
    d.arrow((smc[0] - 150.0, law[1]), (smc[0] - 150.0, net[1]), INK, 1.2)
    d.dot((smc[0] - 150.0, law[1]), INK, 3.0)
    d.line((smc[0] - 150.0, net[1]), (net[0] - 100.0, net[1]), INK, 1.2, arrow=True)
    _rich(d, (smc[0] - 150.0, 372.0), "χ = [ν_{c}, ν̇_{c}]", INK, 12, anchor="end", offset=(-6.0, 0.0))
    d.arrow((net[0] - 30.0, net[1] - 29.0), (net[0] - 30.0, smc[1] + 39.0), INK)
    _rich(d, (net[0] - 30.0, 355.0), "f̂", INK, 13, anchor="end", offset=(-6.0, 0.0))
    d.line((net[0] + 40.0, smc[1] + 39.0), (net[0] + 40.0, net[1] - 29.0), PURPLE, 1.5, dash="5 4", arrow=True)
    _rich(d, (net[0] + 40.0, 355.0), "learns from s", PURPLE, 12, anchor="start", offset=(6.0, 0.0))
    return d.svg()


# --- chapter 5: the lateral error under Kanayama's law ---------------------------------------------

def _travelled(trace):
    """The distance the reference has travelled at each sample [m] (trapezoids on v_r)."""
    t, v_r = trace.series["t"], trace.series["reference_velocity"][:, 0]
    return np.concatenate(([0.0], np.cumsum(0.5 * (v_r[1:] + v_r[:-1]) * np.diff(t))))


@figure("lateral-error-decay")
def lateral_error_decay():
    """Top: the lateral error e_2 of the kinematic base (``base_circle.yaml``, the velocity applied exactly)
    against the distance the reference has travelled, for K2 = K3^2/4 (critical), an eighth of it, and ten
    times it.  Bottom: |e_2| on a log scale for the weak K2, beside the decay the linearised error dynamics
    predict for a straight path and for this circle."""
    v_r, omega_r, (k1, _, k3), _ = circle_reference()
    critical = k3 * k3 / 4.0
    cases = ((critical / 8.0, WARM, "8 3", "K_{{2}} = K_{{3}}^{{2}}/32 = {:g} m^{{−2}}"),
             (critical, ACCENT, None, "K_{{2}} = K_{{3}}^{{2}}/4 = {:g} m^{{−2}}"),
             (10.0 * critical, PURPLE, None, "K_{{2}} = 10 K_{{3}}^{{2}}/4 = {:g} m^{{−2}}"))
    runs = []
    for k2, colour, dash, words in cases:
        trace = run(scenario("base_circle.yaml", {"controller.gains.K2": k2}))
        runs.append((k2, colour, dash, words, _travelled(trace), trace.series["error"][:, 1]))
    length = float(runs[0][4][-1])
    x_max = math.ceil(length * 2.0) / 2.0
    top = max(float(np.max(r[5])) for r in runs)
    low = min(float(np.min(r[5])) for r in runs)
    y_top, y_low = math.ceil(top * 20.0) / 20.0, math.floor(low * 20.0) / 20.0
    weak = runs[0]
    # the slow poles of the linearised dynamics for the weak K2: the straight path (omega_r = 0) and this circle
    straight = slow_pole(linearised_error_matrix(v_r, 0.0, (k1, weak[0], k3)))
    circle = slow_pole(linearised_error_matrix(v_r, omega_r, (k1, weak[0], k3)))
    d = Drawing((0.0, 0.0, 100.0, 112.0), width=640,
                title="The lateral error under Kanayama's law for three values of K2, and how fast the weak one decays",
                description="Two plots against the distance in metres the reference has travelled along its circle "
                            "of {len:.1f} m. Top: the lateral error e_2 in metres of the kinematic base started off "
                            "the path. With K2 = K3^2/4 = {c:g} per square metre it falls to zero within about 2 m. "
                            "With ten times that K2 it crosses the path and swings back before it settles. With an "
                            "eighth of it, {w:g}, it decays slowly and is still about 1 cm at the end. Bottom: the "
                            "size of e_2 for K2 = {w:g} on a logarithmic scale. After the first metre it falls along "
                            "a straight line whose slope matches the circle's linearised slow pole, {cp:.3f} per "
                            "second, and is about twice as steep as the straight-path prediction, {sp:.3f} per "
                            "second.".format(len=length, c=critical, w=weak[0], cp=circle, sp=straight))
    upper = Axes(d, (12.0, 64.0), (84.0, 40.0), (0.0, x_max), (y_low, y_top))
    d.line(upper.to(0.0, 0.0), upper.to(x_max, 0.0), MUTED, 1.0, dash="2 3")
    ticks_x = [0.5 * k for k in range(int(round(2 * x_max)) + 1)]
    upper.frame(ticks_x, [y_low + 0.05 * k for k in range(int(round((y_top - y_low) / 0.05)) + 1)],
                "", "lateral error e_{2} [m]", y_format="{:.2f}")
    for k2, colour, dash, words, travelled, e2 in runs:
        upper.curve(travelled, e2, colour, 2.0, dash)
    for k, (k2, colour, dash, words, travelled, e2) in enumerate(runs):  # a legend at the top right
        y = y_top - (0.12 + 0.1 * k) * (y_top - y_low)
        d.line(upper.to(0.56 * x_max, y), upper.to(0.62 * x_max, y), colour, 2.0, dash=dash)
        _rich(d, upper.to(0.63 * x_max, y), words.format(k2), colour, 12, anchor="start", offset=(0.0, -4.0))
    # bottom: log10 |e2| of the weak gain, with the two predicted slopes drawn through the run at 1.5 m
    travelled, e2 = weak[4], weak[5]
    keep = travelled > 0.0
    logs = np.log10(np.abs(e2[keep]) + 1e-12)
    lo, hi = float(np.min(logs)) - 0.1, float(np.max(logs)) + 0.1
    lower = Axes(d, (12.0, 12.0), (84.0, 40.0), (0.0, x_max), (lo, hi))
    lower.frame(ticks_x, [], "distance travelled by the reference, v_{r}t [m]",
                "|e_{{2}}| [m] for K_{{2}} = {:g} m^{{−2}}, log scale".format(weak[0]))
    for power in range(int(math.floor(lo)), int(math.ceil(hi)) + 1):
        for mantissa in (1.0, 2.0, 5.0):
            value = mantissa * 10.0 ** power
            p = math.log10(value)
            if lo <= p <= hi:
                d.line(lower.to(0.0, p), (lower.to(0.0, p)[0] - 5.0 / d.scale, lower.to(0.0, p)[1]), INK, 1.0)
                d.text(lower.to(0.0, p), "{:g}".format(value), MUTED, size=11, anchor="end", offset=(-8.0, -4.0))
    lower.curve(travelled[keep], logs, WARM, 2.0)
    anchor = 1.5  # m travelled: where the predicted lines meet the run (a drawing choice, past the fast modes)
    k = int(np.searchsorted(travelled, anchor))
    for pole, colour, words, dy in ((circle, INK, "circle: slow pole {:.3f} s^{{−1}}", -26.0),
                                    (straight, MUTED, "straight path: slow pole {:.3f} s^{{−1}}", 14.0)):
        slope = -pole / v_r / math.log(10.0)  # decades per metre travelled
        start = (travelled[k], math.log10(abs(e2[k])))
        end = (x_max, start[1] + slope * (x_max - start[0]))
        d.line(lower.to(*start), lower.to(*end), colour, 1.2, dash="5 3")
        middle = 0.5 * (start[0] + x_max)
        _rich(d, lower.to(middle, start[1] + slope * (middle - start[0])), words.format(pole), colour, 11,
              offset=(0.0, dy))
    return d.svg()


# --- chapter 6: the robust term and its boundary layer ---------------------------------------------

@figure("robust-term")
def robust_term_figure():
    """The size of the robust term d_max s/(||s|| + delta) against ||s||, for the base runs' delta, four times
    it, and delta = 0 (the thesis's switching term), with the slope d_max/delta near s = 0, and where each
    balances a disturbance of half the bound (||s|| = delta D/(d_max - D))."""
    circle = scenario("base_smc_cmac_circle.yaml")
    d_max, delta = circle.get("controller.d_max"), circle.get("controller.boundary_layer")
    s_max = 10.0 * delta
    norms = np.linspace(0.0, s_max, 241)
    level = 0.5 * d_max  # a disturbance of half the bound (a drawing choice), balanced at ||s|| = delta
    cases = ((delta, ACCENT, None), (4.0 * delta, PURPLE, "7 4"))
    d = Drawing((0.0, 0.0, 100.0, 62.0), width=600,
                title="The robust term and its boundary layer",
                description="The size of the robust term against the size of the surface s, for a bound d_max "
                            "of {dm:g}. With delta = 0 it jumps from 0 to d_max as soon as s is not zero. With the "
                            "base runs' delta = {de:g} it rises along a line of slope d_max/delta = {sl:g} near "
                            "zero and reaches half of d_max at norm(s) = delta; with four times that delta it rises "
                            "more gently. A dashed level marks a disturbance of half of d_max: the term balances "
                            "it at norm(s) = delta, {de:g} for the base runs and {de4:g} for the larger layer, so "
                            "the surface ends in a band about as wide as the layer.".format(
                                dm=d_max, de=delta, sl=d_max / delta, de4=4.0 * delta))
    axes = Axes(d, (12.0, 11.0), (70.0, 46.0), (0.0, s_max), (0.0, d_max * 1.1))
    axes.frame([s_max * k / 5.0 for k in range(6)], [d_max * k / 4.0 for k in range(5)],
               "‖s‖ (m/s and rad/s added as plain numbers)", "size of the robust term (N or N m)",
               x_format="{:.2f}", y_format="{:g}")
    # delta = 0: the thesis's s/||s||, a jump at s = 0
    axes.curve([0.0, 0.0, s_max], [0.0, d_max, d_max], INK, 2.0)
    _rich(d, axes.to(s_max, d_max), "δ = 0: the thesis's d_{max} s/‖s‖", INK, 12, anchor="end", offset=(0.0, 6.0))
    d.line(axes.to(0.0, level), axes.to(s_max, level), WARM, 1.0, dash="3 3")
    _rich(d, axes.to(s_max, level), "a disturbance of d_{max}/2", WARM, 12, anchor="end", offset=(0.0, -14.0))
    for boundary, colour, dash in cases:
        sizes = [math.hypot(*robust_term([n, 0.0], d_max, boundary)) for n in norms]
        axes.curve(norms, sizes, colour, 2.0, dash)
        _rich(d, axes.to(s_max, sizes[-1]), "δ = {:g}".format(boundary), colour, 12, anchor="start",
                  offset=(6.0, -4.0))
        balance = boundary * level / (d_max - level)  # where the term equals the disturbance
        d.dot(axes.to(balance, level), colour, 4.0)
        d.line(axes.to(balance, 0.0), axes.to(balance, level), colour, 1.0, dash="2 3")
        _rich(d, axes.to(balance, 0.0), "{:g}".format(balance), colour, 11, anchor="start", offset=(3.0, 6.0))
    # the slope d_max/delta of the base runs' term at s = 0
    reach = 0.8 * delta
    d.line(axes.to(0.0, 0.0), axes.to(reach, d_max / delta * reach), ACCENT, 1.0, dash="3 3")
    _rich(d, axes.to(reach, d_max / delta * reach), "slope d_{{max}}/δ = {:g}".format(d_max / delta), ACCENT,
              12, anchor="start", offset=(4.0, -2.0))
    return d.svg()


# --- chapter 6: the CMAC's tilings ----------------------------------------------------------------

FIGURE_LAYERS, FIGURE_DIVISIONS, FIGURE_HASH = 4, 4, 40  # a small CMAC, readable: 16 cells a layer, 10 rows
FIGURE_INPUT = (0.43, 0.61)  # the input drawn, in the scaled units u


def _cell_edges(offset, cell, divisions):
    """The scaled-input interval [low, high) of cell ``cell`` of a grid shifted by ``offset``, clipped to [0, 1]."""
    width = 1.0 / (divisions - 1)
    return max(0.0, (cell - offset) * width), min(1.0, (cell + 1 - offset) * width)


@figure("cmac-tilings")
def cmac_tilings():
    """Four layers of a small two-input CMAC over the scaled input square: each layer's offset grid, its active
    cell for one input, that cell's basis value and hashed address; and the four active cells overlaid."""
    config = cmac_module.thesis_config(2, 1, FIGURE_HASH, [0.0, 0.0], [1.0, 1.0], layers=FIGURE_LAYERS,
                                       divisions=FIGURE_DIVISIONS)
    net = cmac_module.Cmac(config)
    active = net.activate(FIGURE_INPUT)
    q, layers, rows = config.divisions, config.layers, config.hash_size // config.layers
    u = np.array(FIGURE_INPUT)
    position = net.offsets + u[:, None] * (q - 1)
    cells = np.floor(position).astype(int)
    fractions = position - cells
    # the basis the lab's CMAC returned is the spline over these cells (a check that the drawing is its addressing)
    spline = np.prod(16.0 * fractions ** 2 * (1.0 - fractions) ** 2, axis=0)
    if not np.allclose(spline, active.basis, rtol=1e-9, atol=1e-12):
        raise AssertionError("the drawn cells do not match the CMAC's activation")
    panel, gap, row = 1.0, 0.3, 1.72  # drawing choices: the squares' size, the space between them, a row's height
    ox, oy, big = 2 * panel + gap + 0.3, 0.28, 1.7  # the overlay square
    d = Drawing((-0.16, -0.58, ox + big + 0.05, row + panel + 0.2), width=640,
                title="A CMAC's overlapping tilings: four layers over two inputs",
                description="Four small squares, one per layer of a CMAC with 2 inputs, 4 layers and 4 divisions per "
                            "input. Each square is the input space scaled to 0..1 on both axes, cut by that layer's "
                            "grid, shifted by the layer's own offsets, into 4 by 4 cells (the edge cells are cut "
                            "short). The same input point is marked in every square, and the one cell of each layer "
                            "that contains it is shaded, labelled with its grid indices, its basis value xi_j and its "
                            "hashed address a_j. A larger square on the right overlays the four active cells: they "
                            "overlap around the point, and the small region where all four overlap is the set of "
                            "inputs that share every cell with it.")
    for j in range(layers):
        colour = LAYER_COLOURS[j % len(LAYER_COLOURS)]
        x0, y0 = (j % 2) * (panel + gap), (1 - j // 2) * row
        d.rectangle((x0, y0), (panel, panel), INK, 1.0)
        for i in range(2):
            for c in range(q + 1):
                edge = (c - net.offsets[i, j]) / (q - 1)
                if 0.0 < edge < 1.0:
                    if i == 0:
                        d.line((x0 + edge, y0), (x0 + edge, y0 + panel), MUTED, 0.8)
                    else:
                        d.line((x0, y0 + edge), (x0 + panel, y0 + edge), MUTED, 0.8)
        (a0, a1), (b0, b1) = (_cell_edges(net.offsets[i, j], cells[i, j], q) for i in range(2))
        d.rectangle((x0 + a0, y0 + b0), (a1 - a0, b1 - b0), colour, 2.0, fill=colour + "33")
        d.dot((x0 + u[0], y0 + u[1]), INK, 3.5)
        _rich(d, (x0 + panel / 2, y0 + panel), "layer j = {}".format(j), colour, 13, offset=(0.0, 6.0), bold=True)
        _rich(d, (x0 + panel / 2, y0), "cell (c_{{1j}}, c_{{2j}}) = ({}, {})".format(cells[0, j], cells[1, j]),
              INK, 12, offset=(0.0, -30.0))
        _rich(d, (x0 + panel / 2, y0), "ξ_{{j}} = {:.2f},  a_{{j}} = {}".format(active.basis[j],
                                                                             int(active.addresses[j])),
              INK, 12, offset=(0.0, -45.0))
        if j == 0:
            _rich(d, (x0, y0), "0", MUTED, 10, anchor="end", offset=(-3.0, -10.0))
            _rich(d, (x0 + panel, y0), "1", MUTED, 10, anchor="middle", offset=(0.0, -12.0))
            _rich(d, (x0, y0 + panel), "1", MUTED, 10, anchor="end", offset=(-3.0, -4.0))
            _rich(d, (x0 + panel / 2, y0), "u_{1}", MUTED, 11, offset=(0.0, -13.0))
            _rich(d, (x0, y0 + panel / 2), "u_{2}", MUTED, 11, anchor="end", offset=(-4.0, -4.0))
    # the overlay: the four active cells together, and where they all overlap
    d.rectangle((ox, oy), (big, big), INK, 1.0)
    low, high = np.zeros(2), np.ones(2)
    for j in range(layers):
        colour = LAYER_COLOURS[j % len(LAYER_COLOURS)]
        (a0, a1), (b0, b1) = (_cell_edges(net.offsets[i, j], cells[i, j], q) for i in range(2))
        low, high = np.maximum(low, [a0, b0]), np.minimum(high, [a1, b1])
        d.rectangle((ox + a0 * big, oy + b0 * big), ((a1 - a0) * big, (b1 - b0) * big), colour, 2.0,
                    fill=colour + "22")
    d.rectangle((ox + low[0] * big, oy + low[1] * big), ((high[0] - low[0]) * big, (high[1] - low[1]) * big),
                INK, 1.0, fill="#1f293355")
    d.dot((ox + u[0] * big, oy + u[1] * big), INK, 3.5)
    _rich(d, (ox + big / 2, oy + big), "the {} active cells together".format(layers), INK, 13,
          offset=(0.0, 6.0), bold=True)
    _rich(d, (ox + big / 2, oy), "dark: the inputs that share", INK, 12, offset=(0.0, -18.0))
    _rich(d, (ox + big / 2, oy), "all {} cells with this one".format(layers), INK, 12, offset=(0.0, -33.0))
    _rich(d, (-0.16, -0.58), "Each layer hashes its {} cells into its own N_{{L}} = {} rows of the memory "
                            "(N = {} here).".format(q ** 2, rows, config.hash_size), MUTED, 12, anchor="start",
          offset=(0.0, 6.0))
    return d.svg()
