"""Figures of chapter 11, a team of planar mobile manipulators carrying one payload (lab issue 13): the grasp map
of the default team (the plate, its three pins, the offsets r_k, and one distribution of the robots' forces split
into the part that moves the plate and the internal part), and the communication graphs of the consensus law
(paper 2's directed ring with its delays, a directed line, and a graph without a spanning tree).

Every geometry comes from ``scenarios/team_transport.yaml`` (the plate, the grasp points, the start placement of
:func:`mmlab.sim.team_transport.start`, the weights, the graph and its delay); the squeeze is
``scenarios/team_transport_squeeze.yaml``'s; every force drawn is :func:`mmlab.control.team_transport.distribute`'s
and split by :func:`mmlab.control.team_transport.split_forces`; every graph property printed is
:mod:`mmlab.scenarios.graph`'s or :mod:`mmlab.control.consensus`'s.  The one drawing input is the wrench the
first figure distributes (:data:`DRAWN_WRENCH`), said so on the figure.
"""
from __future__ import annotations

import math

import numpy as np

from ..control import consensus
from ..control import team_transport as law
from ..model import planar_manipulator as planar
from ..scenarios import graph
from ..scenarios.team_transport import adjacency, grasp_points, weights
from ..viz.svg import INK, MUTED, WARM, Drawing, rich_text
from ..viz.topdown import robot_color
from .registry import figure, scenario

NB = "\u00a0"  # a space a subscript's tspan does not swallow
DEFAULT_SCENARIO = "team_transport.yaml"
SQUEEZE_SCENARIO = "team_transport_squeeze.yaml"
# The wrench the grasp-map figure shares among the robots [N, N, N m]: a drawing input, a force along the path
# (world x, the default path's direction) and a moment, both large enough to see beside the squeeze's 20 N.  The
# default run's commands are below 1 N (chapter 11 quotes them); this figure shows the geometry of the split.
DRAWN_WRENCH = (30.0, 0.0, 6.0)
FORCE_SCALE = 0.02  # m per N: the drawn length of a force arrow (a drawing choice; 20 N = 0.4 m)
LINK_STUB = 0.32  # m: how much of each link b the grasp-map figure draws, ending at its pin (a drawing choice)


def _u(angle):
    return np.array([math.cos(angle), math.sin(angle)])


def _signed(value, digits=1):
    """``value`` with ``digits`` decimals and a typographic minus; no "−0"."""
    text = "{:.{}f}".format(value, digits)
    if float(text) == 0.0:
        text = text.lstrip("-")
    return text.replace("-", "−")


def team_start(name=DEFAULT_SCENARIO):
    """The start of team scenario ``name``: (values, robot params, robots' q (N, 5), payload pose (3,)), placed
    as its run places them (:func:`mmlab.sim.team_transport.start`)."""
    from ..sim.team_transport import robot_params, start

    values = scenario(name).values
    params = robot_params(values)
    robots, pose = start(values, params)
    return values, params, robots, pose


def drawn_distribution():
    """The grasp-map figure's forces: (points (N, 2) in the plate frame, offsets r_k (N, 2) in the world,
    :class:`mmlab.control.team_transport.Distribution` of U = A# u_S + F_int, the squeeze f_d [N]) for the default
    team at its start, Q from its file, u_S = :data:`DRAWN_WRENCH` and f_d from the squeeze scenario."""
    values, _, _, pose = team_start()
    points = np.array(grasp_points(values), dtype=float)
    q_weights = weights(values)
    squeeze = float(scenario(SQUEEZE_SCENARIO).get("distribution.squeeze"))
    forces = law.distribute(DRAWN_WRENCH, float(pose[2]), points, q_weights, squeeze)
    split = law.split_forces(forces, float(pose[2]), points, q_weights)
    return points, law.grasp_offsets(float(pose[2]), points), split, squeeze


@figure("team-grasp-map")
def grasp_map_figure():
    """The default team's plate from above: its three pins at r_k from the centre, each robot's link b ending on
    its pin, the wrench u_S asked of the plate, and each robot's force u_k = its moving part (A# u_S) plus its
    internal part (the projected squeeze), drawn tip to tail."""
    values, params, robots, pose = team_start()
    side = float(values["payload"]["side"])
    points, offsets, split, squeeze = drawn_distribution()
    n = len(points)
    grasp = law.grasp_map(float(pose[2]), points)
    q_weights = weights(values)
    centre = np.array(pose[:2], dtype=float)
    wrench = grasp @ split.forces.reshape(-1)
    residual = float(np.max(np.abs(grasp @ split.internal.reshape(-1))))
    null_dim = 2 * n - int(np.linalg.matrix_rank(grasp))
    # the moving part's two pieces: the share of the force and the share of the moment (for the description)
    force_part = law.distribute((DRAWN_WRENCH[0], DRAWN_WRENCH[1], 0.0), float(pose[2]), points, q_weights)
    moment_part = law.distribute((0.0, 0.0, DRAWN_WRENCH[2]), float(pose[2]), points, q_weights)
    half = 0.5 * side
    d = Drawing((-half - 0.5, -half - 0.3, half + 2.0, half + 0.42), width=860,
                title="The grasp map of three pinned robots, and one distribution of their forces",
                description=(
                    "Seen from above: a square plate {side:g} m across, its centre marked, the world x axis to the "
                    "right. Three robots are pinned to it at points {radius:g} m from the centre, {spacing:.0f} "
                    "degrees apart (robot 0 at the top, robots 1 and 2 lower left and lower right); a grey arrow "
                    "r_k runs from the centre to each pin, and the last part of each robot's link b ends on its "
                    "pin, free to turn about it. At the centre, the wrench asked of the plate: a force of {fx:g} N "
                    "along x and a moment of {mz:g} N m. At each pin, the robot's force on the plate in two parts "
                    "drawn tip to tail: a solid arrow, its share of the wrench (A-sharp u_S: {fx_share:.1f} N along "
                    "x for robot 0 plus {tangent:.1f} N across its radius for the moment), then a dashed arrow, "
                    "its internal part, {squeeze:g} N towards the centroid of the pins; a thin black arrow is the "
                    "sum u_k. The internal parts add up to no force and no moment: A F_int is {residual:.0e}, "
                    "rounding only. With three robots the internal forces span {dim} dimensions (2N - 3).").format(
                        side=side, radius=float(np.hypot(*offsets[0])),
                        spacing=math.degrees(2.0 * math.pi / n), fx=DRAWN_WRENCH[0], mz=DRAWN_WRENCH[2],
                        fx_share=float(np.hypot(*force_part[0])), tangent=float(np.hypot(*moment_part[0])),
                        squeeze=squeeze, residual=residual, dim=null_dim))
    # the plate, its centre and axes
    corners = [centre + planar_rotate(pose[2], (a * half, b * half)) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    d.polygon(corners, INK, 1.2, fill="#efe2c8")
    d.dot(centre, INK, 3.5)
    axes = centre + [-half - 0.45, half - 0.25]
    d.arrow(axes, axes + [0.22, 0.0], MUTED)
    d.arrow(axes, axes + [0.0, 0.22], MUTED)
    rich_text(d, axes + [0.22, 0.0], "x", MUTED, 12, italic=True, offset=(8, -4))
    rich_text(d, axes + [0.0, 0.22], "y", MUTED, 12, italic=True, offset=(-8, 0))
    # the wrench asked of the plate, at its centre
    d.arrow(centre, centre + FORCE_SCALE * np.array(DRAWN_WRENCH[:2]), INK, 2.0)
    rich_text(d, centre + 0.5 * FORCE_SCALE * np.array(DRAWN_WRENCH[:2]), "u_{S}: " + "{:g} N, {:g} N m".format(
        DRAWN_WRENCH[0], DRAWN_WRENCH[2]), INK, 12, anchor="start", offset=(-4, 8))
    d.arc(centre, 0.11, -0.6, 0.6 + math.pi, INK, 1.4, arrow=True)
    rich_text(d, centre + [0.0, 0.11], "M_{z}", INK, 11, italic=True, offset=(0, 6))
    # the robots' last links, the pins, r_k and the two parts of each force
    tips = planar.arm_points(robots, params)  # (N, 3, 2): arm base, joint 2, end effector
    for k in range(n):
        colour = robot_color(k)
        pin = centre + offsets[k]
        elbow = tips[k, 1]
        stub = pin + LINK_STUB * (elbow - pin) / np.linalg.norm(elbow - pin)
        d.line(stub, pin, "#cbd2d9", 7.0)  # link b, grey under the arrows; its robot's colour marks the pin
        d.line(stub, stub + 0.35 * (pin - stub), colour, 7.0)
        d.circle(pin, 0.028, INK, 1.4, fill="#ffffff")
        d.line(centre, pin, MUTED, 1.2, arrow=True)
        rich_text(d, centre + 0.55 * offsets[k], "r_{" + str(k) + "}", MUTED, 12, italic=True,
                  offset=_label_offset(offsets[k]))
        moving_tip = pin + FORCE_SCALE * split.moving[k]
        total_tip = moving_tip + FORCE_SCALE * split.internal[k]
        d.line(pin, moving_tip, colour, 2.0, arrow=True)
        d.line(moving_tip, total_tip, colour, 1.7, dash="5 4", arrow=True)
        d.line(pin, total_tip, INK, 0.9, arrow=True)
        label = _label_place(pin, (stub - pin) / LINK_STUB, centre)
        rich_text(d, label, "robot " + str(k), colour, 12, offset=(0, -4), bold=True)
        rich_text(d, label, "|u_{" + str(k) + "}| = " + "{:.1f} N".format(
            float(np.hypot(*split.forces[k]))), INK, 11, offset=(0, -18))
    # the legend and the checks, computed
    x0, y = half + 0.55, half + 0.3
    rows = [
        (MUTED, None, "moving part A^{♯}u_{S} (solid, the robot's colour)"),
        (MUTED, "5 4", "internal part F_{int} (dashed)"),
        (INK, None, "their sum u_{k}"),
    ]
    for colour, dash, words in rows:
        d.line((x0, y), (x0 + 0.16, y), colour, 2.0 if colour != INK else 0.9, dash=dash, arrow=True)
        rich_text(d, (x0 + 0.2, y), words, INK, 11, anchor="start", offset=(0, -4))
        y -= 0.14
    y -= 0.06
    facts = [
        "A U = [" + ", ".join(_signed(v) for v in wrench) + "]",
        "= u_{S}: the squeeze adds nothing",
        "|A F_{int}| ≤ " + "{:.0e}".format(max(residual, 1e-300)).replace("e-", "e−") + " N (rounding)",
        "weights w_{k} = " + ", ".join("{:g}".format(w) for w in q_weights) + " (Q = I)",
        "f_{d} = " + "{:g} N".format(squeeze) + " towards the pins' centroid",
        "internal forces: 2N − 3 = " + str(null_dim) + " dimensions",
        "arrows: 1 N = " + "{:g} mm".format(1000.0 * FORCE_SCALE),
        "u_{S} is a drawing input",
    ]
    for words in facts:
        rich_text(d, (x0, y), words, INK, 11, anchor="start", offset=(0, -4))
        y -= 0.115
    return d.svg()


def planar_rotate(angle, point):
    """``R(angle) point`` (2,)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * point[0] - s * point[1], s * point[0] + c * point[1]])


def _label_place(pin, stub, centre):
    """Where a robot's label goes: 0.4 m from its pin, turned 70 degrees off its link stub (unit vector ``stub``),
    on whichever side lies farther from the plate's centre."""
    best = None
    for turn in (1.2, -1.2):
        c, s = math.cos(turn), math.sin(turn)
        place = pin + 0.4 * np.array([c * stub[0] - s * stub[1], s * stub[0] + c * stub[1]])
        if best is None or np.hypot(*(place - centre)) > np.hypot(*(best - centre)):
            best = place
    return best


def _label_offset(direction):
    """A label's pixel offset beside a line along ``direction`` (to its left, seen along it)."""
    normal = np.array([-direction[1], direction[0]]) / max(float(np.hypot(*direction)), 1e-12)
    return (10.0 * normal[0], 10.0 * normal[1])


# --- the communication graphs -------------------------------------------------------------------------------------

NODE_RADIUS = 0.17  # drawing units: a node's circle (a drawing choice)
# A graph without a spanning tree, as the consensus scenario's validation refuses it: robots 0 and 1 hear each other,
# robot 2 hears no one and no one hears it (the example of mmlab.scenarios.graph.graph_problem).
SPLIT_GRAPH = [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]


def graph_panels():
    """The graph figure's three graphs: [(title, adjacency, delay [s] or None)], the first the default scenario's."""
    values = scenario(DEFAULT_SCENARIO).values
    n = int(values["team"]["count"])
    delay = float(values["communication"]["delay"])
    return [("topology 1: the directed ring", adjacency(values), delay),
            ("a directed line", graph.topology("line", n), delay),
            ("no spanning tree", SPLIT_GRAPH, None)]


def _edge(d, start, end, colour, label=None, bend=0.0):
    """An arrow from node ``start`` to node ``end`` (centres), stopping at the circles, shifted sideways by
    ``bend`` (drawing units; two edges between one pair of nodes go either side)."""
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    along = (end - start) / np.linalg.norm(end - start)
    side = np.array([-along[1], along[0]])
    a = start + NODE_RADIUS * along + bend * side
    b = end - (NODE_RADIUS + 0.02) * along + bend * side
    d.line(a, b, colour, 1.6, arrow=True)
    if label:
        rich_text(d, 0.5 * (a + b) + 0.17 * side, label, colour, 11, offset=(0, -4))


@figure("team-graph")
def graph_figure():
    """Three communication graphs of three robots, information flowing along each arrow from the robot heard to
    the robot hearing it: paper 2's directed ring with the default scenario's delay on every edge (strongly
    connected), a directed line (a spanning tree rooted at robot 0, not strongly connected), and a graph without
    a spanning tree (two groups that never hear of each other); under each, what the lab's graph functions say."""
    panels = graph_panels()
    width, gap = 2.3, 0.25
    d = Drawing((0.0, -1.55, 3 * width + 2 * gap, 1.3), width=820,
                title="Three communication graphs: who hears whom, and whether the team can agree",
                description=_graph_description(panels))
    for p, (title, adj, delay) in enumerate(panels):
        n = len(adj)
        left = p * (width + gap)
        centre = np.array([left + 0.5 * width, 0.15])
        nodes = [centre + 0.75 * _u(math.pi / 2 + 2.0 * math.pi * k / n) for k in range(n)]
        d.rectangle((left, -1.5), (width, 2.75), MUTED, 0.8)
        rich_text(d, (left + 0.5 * width, 1.25), title, INK, 12, offset=(0, -16), bold=True)
        both = {(i, j) for i in range(n) for j in range(n) if adj[i][j] > 0 and adj[j][i] > 0}
        for i in range(n):
            for j in range(n):
                if adj[i][j] > 0:  # robot i hears robot j: information flows j -> i
                    label = "{:g} s".format(delay) if delay is not None else None
                    _edge(d, nodes[j], nodes[i], INK, label, bend=0.06 if (i, j) in both else 0.0)
        roots = graph.spanning_roots(adj)
        for k in range(n):
            colour = robot_color(k)
            d.circle(nodes[k], NODE_RADIUS, colour, 2.0, fill="#ffffff" if k not in roots else "#d9eed2")
            rich_text(d, nodes[k], str(k), colour, 14, offset=(0, -5), bold=True)
        lines = _graph_facts(adj)
        y = -0.78
        for words, colour in lines:
            rich_text(d, (left + 0.12, y), words, colour, 11, anchor="start", offset=(0, -4))
            y -= 0.15
    rich_text(d, (0.0, -1.55), "arrow j → i: robot i hears robot j; a shaded node is a root (its velocity reaches "
              "every robot); numbers: the delay T_{d}", MUTED, 11, anchor="start", offset=(0, -14))
    return d.svg()


def _laplacian_text(adj):
    rows = consensus.laplacian(adj)
    return "L = [" + "; ".join(" ".join(_signed(v, 0) for v in row) for row in rows) + "]"


def _graph_facts(adj):
    """What the lab's graph functions say of ``adj``: [(a line of text, its colour)]."""
    roots = graph.spanning_roots(adj)
    n = len(adj)
    out = [(_laplacian_text(adj), INK),
           ("in-degrees d_{i} = " + ", ".join("{:g}".format(v) for v in consensus.in_degrees(adj)), INK)]
    if graph.strongly_connected(adj):
        out += [("strongly connected: every robot a root", INK), ("consensus: yes", INK)]
    elif roots:
        out += [("spanning tree rooted at robot" + ("s " if len(roots) > 1 else " ")
                 + ", ".join(str(k) for k in roots), INK),
                ("consensus: all end at robot " + ", ".join(str(k) for k in roots) + "'s velocity", INK)]
    else:
        out += [("no root: no robot reaches all " + str(n), WARM),
                ("consensus: never (refused)", WARM)]
    return out


def _graph_description(panels):
    parts = []
    for title, adj, delay in panels:
        edges = ["robot {} hears robot {}".format(i, j) for i in range(len(adj)) for j in range(len(adj)) if adj[i][j]]
        facts = "; ".join(words.replace("_{i}", "_i") for words, _ in _graph_facts(adj))
        parts.append("{}: {}{}. {}.".format(title.capitalize(), ", ".join(edges) if edges else "no edges",
                                           " (each edge delayed {:g} s)".format(delay) if delay is not None else "",
                                           facts))
    return ("Three panels, each with three robots numbered 0, 1 and 2 on a circle and arrows from the robot heard to "
            "the robot hearing it. " + " ".join(parts) + " A root is a robot whose velocity reaches every other "
            "robot, directly or through others.")
