"""Pin-grasp team worlds for the engine tests and bench/team_engines.py (lab issue 13): N planar mobile
manipulators evenly round a square plate, each facing its centre with its elbow bent, its end effector pinned to
a point of the plate (mmlab.model.planar_manipulator.PinGrasp), described as a mmlab.sim.pymunk_world config."""
import math

import numpy as np

from mmlab.model import planar_manipulator as planar
from mmlab.sim.pymunk_world import default_config

PLATE_MASS = 4.0    # kg (assumed: a test payload, twice the pair's beam)
PIN_RADIUS = 0.45   # of the plate's side: the pins on a circle just inside the plate's edge (0.45 m for 1 m)
REACH = 0.75        # of l_a + l_b: the arm base's distance from its pin (q2 = 83 deg for equal links)


def paper_robot_config():
    """default_config with paper 2's links (each 3 kg, 1.5 m long, 1 kg m^2 about its middle; the base and its
    offset the thesis's): the scaled-up robot (values: paper 2's robot as team_conventions reads it)."""
    config = default_config()
    config.update(l_a=1.5, l_b=1.5, m_a=3.0, m_b=3.0, I_a=1.0, I_b=1.0)
    return config


def ring_config(n, config=None, side=1.0, mass=PLATE_MASS, plate_pose=(0.0, 0.0, 0.0), elbow=1, turn=0.0):
    """A world of ``n`` pin robots evenly round a square plate of side ``side`` [m] and ``mass`` [kg] at
    ``plate_pose``: robot k's pin at angle ``turn + 2 pi k / n`` [rad] (plate frame) on a circle of radius
    PIN_RADIUS * side, its arm base REACH * (l_a + l_b) further out on the same ray, its heading towards the
    plate's centre, elbows bent ``elbow`` (+1 counter-clockwise).  ``config`` gives the robot (default
    default_config()); returns a new config dict."""
    cfg = dict(default_config() if config is None else config)
    cfg.update(beam_length=side, beam_width=side, beam_mass=mass, beam_pose=[float(v) for v in plate_pose])
    reach = REACH * (cfg["l_a"] + cfg["l_b"])
    points, poses = [], []
    x_o, y_o, phi_o = plate_pose
    for k in range(n):
        alpha = turn + 2.0 * math.pi * k / n
        point = (PIN_RADIUS * side * math.cos(alpha), PIN_RADIUS * side * math.sin(alpha))
        world = planar.object_point(plate_pose, point)
        out = np.array([math.cos(alpha + phi_o), math.sin(alpha + phi_o)])
        heading = alpha + phi_o + math.pi
        arm_base = world + reach * out
        axle = arm_base + cfg["arm_offset"] * out
        points.append(point)
        poses.append([axle[0], axle[1], heading])
    geometry = type("Geometry", (), {k: float(cfg[k]) for k in ("arm_offset", "l_a", "l_b")})
    placed = planar.place_robots_on_points(plate_pose, points, poses, geometry, elbows=[elbow] * n)
    robots, _ = planar.split_chain_coordinates(placed.coordinates, n)
    cfg["robots"] = [{"pin": True, "point": [float(a), float(b)], "q": [float(v) for v in q]}
                     for (a, b), q in zip(points, robots)]
    return cfg


PRESET_TORQUES = dict(turn=0.1, push=0.03, joint=0.02)   # N m: preset planar-thesis, 0.2 m links
PAPER_TORQUES = dict(turn=0.6, push=0.2, joint=0.5)       # N m: paper_robot_config, 1.5 m links
# Measured (lab engine, 3 s): the plate turns 0.07 rad (preset) and 0.15 rad (paper's links) and the elbows stay
# within 0.56 to 1.73 rad of their 1.45 rad start; twice the torques drive elbows through q2 = 0 (stretched), where
# the passive chain's grasp forces spike (to 1.3 kN at four times the paper robot's).


def torque_table(n, duration, dt, turn, push, joint, seed=0, angle=0.0):
    """Time-varying torques (steps, n, 4) [N m] for ``ring_config(n, ..., turn=angle)``'s team, one row per step of
    ``dt`` [s]: every robot turns the same way, ``tau_R - tau_L = 2 turn (0.6 + 0.4 sin(2 pi 0.4 t))`` (its arm
    base swings sideways, so the team turns the plate), and drives with ``tau_R + tau_L = -2 push cos(alpha_k -
    0.6 t)`` (alpha_k its pin's direction: the team pushes the plate along a direction turning at 0.6 rad/s);
    each joint gets ``joint * A sin(2 pi f t + phase)`` with A in [0.5, 1], f in [0.3, 1] Hz and the phase drawn
    from a seeded generator."""
    rng = np.random.RandomState(seed)
    steps = int(round(duration / dt))
    t = np.arange(steps) * dt
    alpha = angle + 2.0 * math.pi * np.arange(n) / n
    turning = turn * (0.6 + 0.4 * np.sin(2.0 * math.pi * 0.4 * t))
    pushing = -push * np.cos(alpha[None, :] - 0.6 * t[:, None])
    amp = rng.uniform(0.5, 1.0, (n, 2)) * joint
    freq, phase = rng.uniform(0.3, 1.0, (n, 2)), rng.uniform(-math.pi, math.pi, (n, 2))
    out = np.zeros((steps, n, 4))
    out[:, :, 0] = pushing + turning[:, None]
    out[:, :, 1] = pushing - turning[:, None]
    out[:, :, 2:] = amp * np.sin(2.0 * math.pi * freq * t[:, None, None] + phase)
    return out
