"""Figures of chapters 9 and 10, two planar mobile manipulators holding one beam: the planar robot from above,
the closed chain at the engines' default start with the wrist frames, the follower's control step as a block
diagram, and top views of a run at the thesis's snapshot times (its Fig. 6.8).

The planar robot is the tracked base of ``preset("thesis")`` carrying a 2-link arm whose joints turn about
vertical axes (assumed: the thesis's arm re-posed in the plane; its links 2 and 3 pitch, here they yaw).  Every
length and angle these figures draw comes from :func:`mmlab.params.planar_preset`, the engines' world
(:func:`mmlab.sim.pymunk_world.default_config`, placed by :class:`mmlab.sim.pair_lab_engine.LabPairWorld`), the
model (:mod:`mmlab.model.planar_manipulator`) or a run; poses chosen only to draw at are said so where they are
made.
"""
from __future__ import annotations

import math

import numpy as np

from ..model import planar_manipulator as planar
from ..params import planar_preset
from ..viz.svg import ACCENT, GOLD, INK, MUTED, PURPLE, WARM, Drawing, rich_text
from .registry import figure, scenario

NB = "\u00a0"  # a space a subscript's tspan does not swallow
BASE_LENGTH = 0.5  # m: the drawn body length (the lab's 3D view's default appearance; drawing only)
TRACK_BAND = 0.06  # m: the drawn width of each track belt (drawing only)


def _u(angle):
    return np.array([math.cos(angle), math.sin(angle)])


def _draw_base(d, q, p, colour=INK, fill="#f5f7fa", heading_line=False):
    """One tracked base from above at q = [x, y, theta, ...]: its two tracks W apart and its body."""
    x, y, theta = float(q[0]), float(q[1]), float(q[2])
    c, s = math.cos(theta), math.sin(theta)
    half_w = 0.5 * p.track_width

    def body(bx, by):
        return (x + c * bx - s * by, y + s * bx + c * by)

    half_l, band = 0.5 * BASE_LENGTH, 0.5 * TRACK_BAND
    for side in (1.0, -1.0):
        d.polygon([body(-half_l, side * half_w - band), body(half_l, side * half_w - band),
                   body(half_l, side * half_w + band), body(-half_l, side * half_w + band)], colour, 1.0,
                  fill="#cbd2d9")
    d.polygon([body(-half_l, -half_w + band), body(half_l, -half_w + band), body(half_l, half_w - band),
               body(-half_l, half_w - band)], colour, 1.0, fill=fill)
    d.line(body(0.0, -half_w), body(0.0, half_w), colour, 1.0, dash="4 3")
    d.dot(body(0.0, 0.0), colour, 3.0)
    if heading_line:
        d.line(body(0.0, 0.0), body(half_l + 0.25, 0.0), MUTED, 1.0, dash="3 3")
    return body


def _draw_arm(d, q, p, colour=ACCENT, width=4.0):
    """The arm's two links from above: arm base, joint 2 and the end effector (planar_manipulator.arm_points)."""
    base, elbow, tip = planar.arm_points(np.asarray(q, dtype=float), p)
    d.line(base, elbow, colour, width)
    d.line(elbow, tip, colour, width)
    for point in (base, elbow):
        d.circle(point, 0.018, INK, 1.2, fill="#ffffff")
    d.dot(tip, colour, 4.0)
    return base, elbow, tip


def _angle_arc(d, centre, radius, start, end, colour, label, offset=(0.0, 0.0), label_radius=None):
    d.arc(centre, radius, start, end, colour, 1.2, arrow=True)
    mid = 0.5 * (start + end)
    r = radius + 0.045 if label_radius is None else label_radius
    rich_text(d, (centre[0] + r * math.cos(mid), centre[1] + r * math.sin(mid)), label, colour, 13, italic=True,
              offset=offset)


# --- chapter 9 ---------------------------------------------------------------------------------------------------

# The pose the robot is drawn at [m, m, rad, rad, rad]: a drawing choice, with every angle large enough to see
PLANAR_ROBOT_POSE = (0.0, 0.0, math.radians(20.0), math.radians(40.0), math.radians(65.0))


@figure("planar-robot")
def planar_robot_figure():
    """The planar mobile manipulator from above: the axle midpoint (x, y), the heading theta, the arm base d
    ahead, link a (l_a) turned q1 from the heading, link b (l_b) turned q2 from link a, and the end effector's
    direction phi_e = theta + q1 + q2 (planar_preset's lengths)."""
    p = planar_preset()
    q = np.array(PLANAR_ROBOT_POSE)
    theta, q1, q2 = q[2], q[3], q[4]
    base, elbow, tip = planar.arm_points(q, p)
    phi_e = float(planar.ee_pose(q, p)[2])
    w = float(planar.planar_manipulability(q[3:], p.l_a, p.l_b))
    d = Drawing((-0.42, -0.34, 0.86, 0.60), width=560,
                title="The planar mobile manipulator seen from above",
                description="World axes x and y. The tracked base, its axle midpoint at (x, y), heads at theta "
                            "from the world x axis; its two tracks are W = {:g} m apart. The arm base (joint 1, a "
                            "vertical axis) sits d = {:g} m ahead of the axle midpoint on the heading line. Link a, "
                            "l_a = {:g} m long, is turned q1 from the heading; link b, l_b = {:g} m, is turned q2 "
                            "from link a and ends at the end effector, whose direction in the world is phi_e = "
                            "theta + q1 + q2. Drawn at theta = {:.0f}, q1 = {:.0f} and q2 = {:.0f} degrees, where "
                            "the arm's manipulability l_a l_b |sin q2| is {:.4f} m squared.".format(
                                p.track_width, p.arm_offset, p.l_a, p.l_b, math.degrees(theta), math.degrees(q1),
                                math.degrees(q2), w))
    # world axes
    origin = (-0.36, -0.30)
    d.arrow(origin, (origin[0] + 0.22, origin[1]), MUTED)
    d.arrow(origin, (origin[0], origin[1] + 0.22), MUTED)
    d.text((origin[0] + 0.22, origin[1]), "x", MUTED, italic=True, offset=(8, -4))
    d.text((origin[0], origin[1] + 0.22), "y", MUTED, italic=True, offset=(-9, 0))
    body = _draw_base(d, q, p, heading_line=True)
    d.text(body(0.0, 0.0), "(x, y)", INK, size=12, offset=(-10, -16))
    # theta at the axle midpoint, from a line parallel to world x
    axle = np.array(q[:2])
    d.line(axle, axle + [0.36, 0.0], MUTED, 1.0, dash="3 3")
    _angle_arc(d, axle, 0.32, 0.0, theta, MUTED, "θ", offset=(8, -2))
    # d along the heading, as a dimension beside the centre line
    d.line(body(0.0, -0.085), body(p.arm_offset, -0.085), INK, 1.0)
    for along in (0.0, p.arm_offset):
        d.line(body(along, -0.065), body(along, -0.105), INK, 1.0)
    rich_text(d, body(0.5 * p.arm_offset, -0.085), "d = {:g} m".format(p.arm_offset), INK, 12, offset=(0, -16))
    # the arm
    _draw_arm(d, q, p)
    rich_text(d, 0.5 * (base + elbow), "l_{a} = " + "{:g} m".format(p.l_a), ACCENT, 12, anchor="end",
              offset=(-8, -8))
    rich_text(d, 0.5 * (elbow + tip), "l_{b} = " + "{:g} m".format(p.l_b), ACCENT, 12, anchor="end",
              offset=(-10, -6))
    d.text(base, "arm base (joint 1)", INK, size=11, anchor="end", offset=(-12, 2))
    d.text(elbow, "joint 2", INK, size=11, anchor="start", offset=(12, -6))
    d.text(tip, "end effector", ACCENT, size=11, anchor="start", offset=(10, 6))
    # q1 from the heading at the arm base; q2 from link a's extension at joint 2
    heading_ahead = base + 0.17 * _u(theta)
    d.line(base, heading_ahead, MUTED, 1.0, dash="3 3")
    _angle_arc(d, base, 0.11, theta, theta + q1, WARM, "q_{1}", offset=(10, -4))
    d.line(elbow, elbow + 0.16 * _u(theta + q1), MUTED, 1.0, dash="3 3")
    _angle_arc(d, elbow, 0.10, theta + q1, theta + q1 + q2, WARM, "q_{2}", offset=(8, -2))
    # phi_e at the end effector, from a line parallel to world x
    d.line(tip, tip + [0.16, 0.0], MUTED, 1.0, dash="3 3")
    d.line(tip, tip + 0.12 * _u(phi_e), ACCENT, 1.2, dash="2 2")
    _angle_arc(d, tip, 0.07, 0.0, phi_e, PURPLE, "φ_{e}", offset=(0, -4), label_radius=0.11)
    rich_text(d, (0.86, -0.22), "φ_{e} = θ + q_{1} + q_{2}", PURPLE, 12, anchor="end")
    rich_text(d, (0.86, -0.30), "w = l_{a}" + NB + "l_{b}" + NB + "|sin" + NB + "q_{2}| = "
              + "{:.4f} m²".format(w), INK, 12, anchor="end")
    return d.svg()


DEFAULT_SCENARIO = "pair_transport.yaml"


def chain_start(name=DEFAULT_SCENARIO):
    """The start of scenario ``name`` (default the pair_transport default), placed as its run places it
    (mmlab.sim.pair_transport.world_config, by planar_manipulator.place_robots_on_beam): the lab engine's world,
    its robots' coordinates q^(k) and the beam's pose p_o."""
    from ..sim.pair_lab_engine import LabPairWorld
    from ..sim.pair_transport import world_config

    world = LabPairWorld(world_config(scenario(name).values))
    robots, beam_pose = planar.split_chain_coordinates(world.z, world.n)
    return world, [np.array(r) for r in robots], np.array(beam_pose)


def _beam_corners(pose, length, width):
    x, y, phi = (float(v) for v in pose)
    u, n = _u(phi), _u(phi + 0.5 * math.pi)
    centre = np.array([x, y])
    return [centre + a * 0.5 * length * u + b * 0.5 * width * n for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))]


def _wrist_frame(d, tip, phi_e, colour, size=0.13):
    d.arrow(tip, tip + size * _u(phi_e), colour, 1.6)
    d.arrow(tip, tip + size * _u(phi_e + 0.5 * math.pi), colour, 1.6)
    rich_text(d, tip + (size + 0.03) * _u(phi_e), "x_{w}", colour, 12, italic=True, offset=(0, -4))
    rich_text(d, tip + (size + 0.03) * _u(phi_e + 0.5 * math.pi), "y_{w}", colour, 12, italic=True, offset=(0, -4))


@figure("closed-chain")
def closed_chain_figure():
    """Two planar robots holding one beam at the start of the default pair_transport scenario (placed as its
    run places them): the beam's pose and grasp points, each robot's arm and wrist frame."""
    world, robots, beam_pose = chain_start()
    cfg = world.config
    length, width = float(cfg["beam_length"]), float(cfg["beam_width"])
    p = world.model
    colours = (ACCENT, PURPLE)
    names = ("robot 1, the leader", "robot 2, the follower")
    grasp_deg = [math.degrees(g.angle) for g in world.grasps]
    d = Drawing((-0.78, -0.84, 0.78, 0.36), width=560,
                title="Two planar mobile manipulators holding one beam: the closed chain",
                description="Seen from above at the start of the default two-robot run. A beam {:g} m long lies "
                            "along the world x axis, its centre at the origin (its pose p_o = (x_o, y_o, phi_o) = "
                            "(0, 0, 0)). Robot 1, the leader, grasps it at l^(1) = {:g} m from the centre, robot 2, "
                            "the follower, at l^(2) = {:g} m. Both bases stand behind the beam, their axle "
                            "midpoints {:.2f} m behind its axis, heading along world y, with their elbows bent "
                            "outward. At each end effector the wrist frame: x_w along link b, y_w to its left. "
                            "The end effectors point at {:.1f} and {:.1f} degrees from the beam's axis, the grasp "
                            "angles the rigid grasps lock. The robots touch only through the beam.".format(
                                length, world.grasps[0].s, world.grasps[1].s, beam_pose[1] - robots[0][1],
                                grasp_deg[0], grasp_deg[1]))
    d.polygon(_beam_corners(beam_pose, length, width), INK, 1.2, fill="#e4d3b4")
    centre = beam_pose[:2]
    d.dot(centre, INK, 3.5)
    d.arrow(centre, centre + 0.15 * _u(beam_pose[2]), GOLD, 1.8)
    rich_text(d, centre, "(x_{o}, y_{o}), φ_{o}" + NB + "=" + NB + "{:g}".format(abs(float(beam_pose[2]))), INK, 11,
              anchor="end", offset=(-6, 14))
    for k, (q, grasp, colour) in enumerate(zip(robots, world.grasps, colours)):
        body = _draw_base(d, q, p, colour=INK)
        _draw_arm(d, q, p, colour)
        tip = planar.ee_pose(q, p)
        _wrist_frame(d, tip[:2], float(tip[2]), colour)
        d.text(body(-0.25, 0.0), names[k], colour, size=12, offset=(0, -16))
        # the grasp point's distance along the beam, as a dimension under the beam
        point = planar.beam_grasp_pose(beam_pose, grasp.s, 0.0)[:2]
        low = -0.5 * width - 0.05
        d.line(centre + [0.0, low], point + [0.0, low], MUTED, 1.0)
        d.line(point + [0.0, low + 0.015], point + [0.0, low - 0.015], MUTED, 1.0)
        rich_text(d, 0.5 * (centre + point) + [0.0, low], "ℓ^{(" + str(k + 1) + ")}" + NB + "=" + NB
                  + "{:g} m".format(grasp.s).replace("-", "−"), MUTED, 11, offset=(0, -14))
    d.line(centre + [0.0, -0.5 * width - 0.035], centre + [0.0, -0.5 * width - 0.065], MUTED, 1.0)
    rich_text(d, (0.78, 0.32), "grasp angles φ_{g} = φ_{e} − φ_{o}: " + "{:.1f}° and {:.1f}°".format(*grasp_deg),
              INK, 11, anchor="end")
    return d.svg()


# --- chapter 10 --------------------------------------------------------------------------------------------------

def _dashed_frame(d, corner, size, colour):
    """A dashed frame round blocks: ``corner`` its top left, ``size`` (width, height), drawing units."""
    d.items.append('<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" rx="8" fill="none" stroke="{}" '
                   'stroke-width="1" stroke-dasharray="6 4" />'.format(
                       *d.point(corner), size[0] * d.scale, size[1] * d.scale, colour))


@figure("follower-loop")
def follower_loop_figure():
    """One control step of the follower (thesis Fig. 6.3, steps 3 to 7, with the lab's choices where it gives none):
    the wrist reading, its deviation from the first step's, the admittance's twist, the split by the arm's
    manipulability, the base's share through the look-ahead point, the arm's by the damped pseudo-inverse, the
    velocity servo, and the closed chain, into which the leader pushes with no other link."""
    from ..viz.svg import block

    d = Drawing((0.0, 0.0, 940.0, 470.0), width=940,
                title="One control step of the follower: from the wrist reading to the actuator torques",
                description="A block diagram of the follower's loop. The wrist sensor gives the reading F = [F_x, "
                            "F_y, M_z]. The deviation block subtracts F_0, the reading of the first step. The "
                            "admittance turns the deviation into a commanded end-effector twist: K_F times the "
                            "force turned into world axes by R(phi_e), and K_M times the moment. The split computes "
                            "the arm's share mu = min(w / w_max, 1) from the planar manipulability w = l_a l_b "
                            "|sin q2|. The base block moves the arm base, the look-ahead point d ahead of the axle, "
                            "at (1 - mu) of the twist's velocity, giving v_ref and omega_ref. The arm block gives "
                            "the joint rates by the damped pseudo-inverse of the arm's columns, for what the "
                            "base's motion leaves of the twist. The velocity servo turns nu_ref - nu into torques, "
                            "clipped to their limits. The torques act on the closed chain: the follower, the beam "
                            "and the leader, which moves on its own law and reaches the follower only through the "
                            "beam. The chain's state returns to the sensor, and q and nu to the blocks that need "
                            "them.")
    sensor, dev, adm, split = (95.0, 360.0), (315.0, 360.0), (560.0, 360.0), (815.0, 360.0)
    base, arm, servo, chain = (815.0, 225.0), (560.0, 225.0), (315.0, 225.0), (315.0, 80.0)
    leader = (700.0, 80.0)
    _dashed_frame(d, (190.0, 428.0), (740.0, 240.0), ACCENT)
    rich_text(d, (930.0, 428.0), "the follower's controller (no communication)", ACCENT, 12, anchor="end",
              offset=(-6.0, -14.0))
    block(d, sensor, (170.0, 80.0), ["Wrist sensor", "ℱ = [F_{x}, F_{y}, M_{z}]", "the beam's wrench"])
    block(d, dev, (190.0, 80.0), ["Deviation", "Δℱ = ℱ − ℱ_{0}", "ℱ_{0}: the first reading"], ACCENT)
    block(d, adm, (250.0, 80.0), ["Admittance", "ṗ_{c,xy} = K_{F}R(φ_{e})[ΔF_{x}, ΔF_{y}]",
                                  "φ̇_{c} = K_{M}ΔM_{z}"], ACCENT)
    block(d, split, (220.0, 80.0), ["Split", "μ = min(w/w_{max}, 1)", "w = l_{a}l_{b}|sin q_{2}|"], ACCENT)
    block(d, base, (220.0, 80.0), ["Base: look-ahead point", "arm base at (1 − μ)ṗ_{c,xy}",
                                   "→ (v_{ref}, ω_{ref})"], ACCENT)
    block(d, arm, (250.0, 80.0), ["Arm: damped inverse", "q̇_{ref} = J̄_{a}^{⋆}(ṗ_{c} − J̄_{b}[v_{ref}, ω_{ref}])",
                                  "(+ posture term, a lab choice)"], ACCENT)
    block(d, servo, (190.0, 80.0), ["Velocity servo", "τ = Ē^{−1}K_{ν}(ν_{ref} − ν)", "clipped to limits"], ACCENT)
    block(d, chain, (250.0, 80.0), ["Closed chain", "follower + beam + leader", "(chapter 9's engines)"])
    block(d, leader, (250.0, 80.0), ["Leader", "base on a line, end effector", "on a sinusoid: its own law"],
          PURPLE, dash="5 4")
    # forward path along the top row, then down the right and back along the middle row
    d.arrow((sensor[0] + 85.0, sensor[1]), (dev[0] - 95.0, dev[1]), INK)
    d.arrow((dev[0] + 95.0, dev[1]), (adm[0] - 125.0, adm[1]), INK)
    d.arrow((adm[0] + 125.0, adm[1]), (split[0] - 110.0, split[1]), INK)
    d.arrow((split[0], split[1] - 40.0), (base[0], base[1] + 40.0), INK)
    rich_text(d, (split[0], 0.5 * (split[1] + base[1])), "μ, ṗ_{c}", INK, 12, anchor="start", offset=(8.0, -4.0))
    d.arrow((base[0] - 110.0, base[1]), (arm[0] + 125.0, arm[1]), INK)
    d.arrow((arm[0] - 125.0, arm[1]), (servo[0] + 95.0, servo[1]), INK)
    d.arrow((servo[0], servo[1] - 40.0), (chain[0], chain[1] + 40.0), INK)
    rich_text(d, (servo[0], 0.5 * (servo[1] + chain[1])), "τ", INK, 14, anchor="start", offset=(8.0, -4.0),
              italic=True)
    # the leader reaches the follower only through the beam
    d.line((leader[0] - 125.0, leader[1]), (chain[0] + 125.0, chain[1]), PURPLE, 1.5, dash="5 4", arrow=True)
    rich_text(d, (0.5 * (leader[0] - 125.0 + chain[0] + 125.0), leader[1]), "pushes the beam", PURPLE, 11,
              offset=(0.0, 8.0))
    # the chain's state back to the sensor, and q, nu to the blocks that read them
    d.line((chain[0] - 125.0, chain[1]), (sensor[0], chain[1]), INK)
    d.arrow((sensor[0], chain[1]), (sensor[0], sensor[1] - 40.0), INK)
    rich_text(d, (sensor[0], 0.5 * (chain[1] + sensor[1])), "the grasp", INK, 11, anchor="start", offset=(6.0, 0.0))
    rich_text(d, (sensor[0], 0.5 * (chain[1] + sensor[1])), "wrench", INK, 11, anchor="start", offset=(6.0, -14.0))
    rich_text(d, (chain[0] + 125.0, chain[1] - 40.0), "q, ν measured: to the servo, the split, the arm and the base",
              MUTED, 11, anchor="start", offset=(-240.0, -16.0))
    return d.svg()


# The snapshot figure's run: the default scenario in the lab's engine (NumPy only, so it draws wherever the lab runs;
# pymunk's run differs from it by far less than a line's width, chapter 9), without the comparison run.  It is run
# once per process and kept: the figure is drawn at build time and twice by the figure tests.
SNAPSHOT_OVERRIDES = {"simulation.engine": "lab", "simulation.compare_engine": "none"}
_RUNS = {}
FORCE_SCALE = 0.05  # m per N: the drawn length of the wrench arrows (a drawing choice; 10 N = 0.5 m)


def snapshot_run(name=DEFAULT_SCENARIO):
    """The trace of scenario ``name`` in the lab's engine (:data:`SNAPSHOT_OVERRIDES`), run once per process."""
    if name not in _RUNS:
        from ..sim import run

        _RUNS[name] = run(scenario(name, dict(SNAPSHOT_OVERRIDES)))
    return _RUNS[name]


def _sample(t, time):
    return int(np.argmin(np.abs(np.asarray(t) - time)))


@figure("pair-snapshots")
def pair_snapshots_figure():
    """Top views of the default two-robot run at the thesis's snapshot times (its Fig. 6.8: 0, 13 and 50 s), from
    a run of the default scenario in the lab's engine: the beam, both robots, their paths so far, the leader's
    end-effector reference, and the beam's wrench on each wrist to scale."""
    trace = snapshot_run()
    s, details, p = trace.series, trace.details, trace.params
    times = [float(v) for v in details["snapshots"]]
    beam = details["beam"]
    t = s["t"]
    xs = np.concatenate([s["q_leader"][:, 0], s["q_follower"][:, 0], s["beam"][:, 0]])
    ys = np.concatenate([s["q_leader"][:, 1], s["q_follower"][:, 1], s["beam"][:, 1]])
    pad = 0.42
    x0, x1 = float(xs.min()) - pad - 0.1, float(xs.max()) + pad + 0.1
    y0, y1 = float(ys.min()) - pad - 0.05, float(ys.max()) + 0.25
    span, gap = x1 - x0, 0.12
    d = Drawing((0.0, y0 - 0.32, 3 * span + 2 * gap, y1 + 0.12), width=760,
                title="The two-robot run from above at 0, 13 and 50 s",
                description="Three top views of the default run ({:g} s, the lab's engine), at {} s. In each the "
                            "leader (blue, left) and the follower (orange, right) hold the beam; the bases' paths "
                            "so far are solid lines, the leader's end-effector reference a dashed curve that "
                            "sways {:g} m either side of the straight path, and arrows at each end effector show "
                            "the beam's force on the wrist to scale ({:g} m per newton). Over the run the pair "
                            "moves {:.2f} m along the world y axis.".format(
                                float(t[-1]), ", ".join("{:g}".format(v) for v in times),
                                float(scenario(DEFAULT_SCENARIO).get("leader.amplitude")),
                                FORCE_SCALE, float(s["beam"][-1, 1] - s["beam"][0, 1])))
    colours = {"leader": "#1f6fb4", "follower": "#c8641a"}
    for panel, time in enumerate(times):
        k = _sample(t, time)
        shift = np.array([panel * (span + gap) - x0, 0.0])

        def at(point):
            return np.asarray(point, dtype=float)[..., :2] + shift

        d.rectangle((panel * (span + gap), y0), (span, y1 - y0), MUTED, 0.8)
        rich_text(d, (panel * (span + gap) + 0.5 * span, y0), "t = {:g} s".format(float(t[k])), INK, 13,
                  offset=(0.0, -20.0), bold=True)
        pulls = [float(np.hypot(*s["wrench_world_" + who][k][:2])) if k > 0 else 0.0 for who in ("leader", "follower")]
        rich_text(d, (panel * (span + gap) + 0.5 * span, y1), "|F| on the wrists: {:.1f} N, {:.1f} N".format(*pulls),
                  MUTED, 11, offset=(0.0, -16.0))
        # paths so far, the leader's end-effector reference
        for key, colour in (("q_leader", colours["leader"]), ("q_follower", colours["follower"])):
            if k > 0:
                d.polyline([at(v) for v in s[key][:k + 1:20]], colour, 1.2)
        if k > 0:
            d.polyline([at(v) for v in s["ee_ref_leader"][:k + 1:10]], WARM, 1.0, dash="4 3")
        # the beam, the robots, the wrenches
        d.polygon([at(c) for c in _beam_corners(s["beam"][k], beam["length"], beam["width"])], INK, 1.0,
                  fill="#e4d3b4")
        for who in ("leader", "follower"):
            q = np.array(s["q_" + who][k])
            qs = q.copy()
            qs[:2] = at(q)
            _draw_base(d, qs, p)
            _draw_arm(d, qs, p, colours[who], 3.0)
            if k > 0:
                tip = at(s["ee_" + who][k])
                force = np.asarray(s["wrench_world_" + who][k][:2], dtype=float)
                if float(np.hypot(*force)) * FORCE_SCALE > 0.01:
                    d.arrow(tip, tip + FORCE_SCALE * force, colours[who], 2.2)
    # legend
    left = 0.0
    d.line((left + 0.05, y0 - 0.26), (left + 0.25, y0 - 0.26), colours["leader"], 2.2, arrow=True)
    rich_text(d, (left + 0.28, y0 - 0.26), "the beam's force on each wrist: {:g} N = {:g} m".format(
        10.0, 10.0 * FORCE_SCALE), INK, 11, anchor="start", offset=(0.0, -4.0))
    d.line((left + 2.3, y0 - 0.26), (left + 2.5, y0 - 0.26), WARM, 1.0, dash="4 3")
    rich_text(d, (left + 2.53, y0 - 0.26), "leader's end-effector reference", INK, 11, anchor="start",
              offset=(0.0, -4.0))
    d.line((left + 4.25, y0 - 0.26), (left + 4.45, y0 - 0.26), colours["follower"], 1.2)
    rich_text(d, (left + 4.48, y0 - 0.26), "the bases' paths so far", INK, 11, anchor="start", offset=(0.0, -4.0))
    return d.svg()
