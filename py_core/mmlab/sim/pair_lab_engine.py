"""The ``lab`` engine: the same world as :mod:`mmlab.sim.pymunk_world`, in the lab's own planar model (NumPy).

Lab issue 12 ("Two engines for the same world").  The formulas are :mod:`mmlab.model.planar_dynamics`'s
(Lagrange, the tracks' no-slip constraint eliminated, the grasps kept with multipliers that are the
wrist sensors' readings); this module places the robots as pymunk_world does, steps the state and
returns the arrays pymunk_world's ``run`` returns.  It needs nothing but NumPy, so it runs in the
browser's bundled runtime (Python 3.8, NumPy 1.17), where pymunk does not.

The world is described by the same dict (:func:`mmlab.sim.pymunk_world.default_config`): the mass
model is read from its fields (:func:`mmlab.model.planar_dynamics.mass_model`), the beam's inertia is
the same uniform bar's, the start is placed by the same functions.  Every robot must hold the beam
(``grasped``) and drive its base (no ``base_held``): the closed chain is this engine's world.

Stepping: classical RK4 on the state (z, w), the torques held over each step ``dt`` (one command, one
sensor sample, as in pymunk_world), the multipliers solved afresh at each of the four stages (the KKT
system of :func:`mmlab.model.planar_dynamics.chain_accelerations`).  RK4 rather than pymunk's
semi-implicit Euler: the lab engine is the reference the pymunk world is measured against, so it
should carry as little integration error of its own as possible (fourth order at 5 ms, against
pymunk's first order at 1 ms substeps), and it needs four KKT solves per step instead of five
substeps of iterations.  Baumgarte's terms (``omega_b`` = 5 rad/s, critically damped,
:data:`mmlab.model.planar_dynamics.DEFAULT_GAINS`, which says why) keep the grasp residual bounded
near 1e-9 m instead of drifting.  The
reported wrench of a step is its average over the step, as pymunk_world's: the stages' multipliers
weighted as RK4 weighs them (1, 2, 2, 1) / 6, i.e. the quadrature of the impulse over the step
divided by dt, the same quadrature that advances the velocities.
"""
from __future__ import annotations

import copy

import numpy as np

from ..model import planar_dynamics as dyn
from ..model import planar_manipulator as planar
from .pymunk_world import check_config, default_config, place_for_grasp, step_torques

N_TAU = dyn.N_TAU
_RK4_WEIGHTS = (1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0)


class LabPairWorld(object):
    """Robots rigidly grasping one beam in the lab's planar model, stepped with given torques.

    ``world = LabPairWorld(config)`` (a pymunk_world config dict, default :func:`default_config`);
    ``world.state()``, ``world.step(tau)`` and ``world.run(torques, duration)`` as pymunk_world's.
    ``gains`` Baumgarte's (:class:`mmlab.model.planar_dynamics.BaumgarteGains`).
    """

    def __init__(self, config=None, gains=dyn.DEFAULT_GAINS):
        self.config = copy.deepcopy(config) if config is not None else default_config()
        cfg = self.config
        check_config(cfg)
        self.model = dyn.mass_model(cfg)
        self.beam = dyn.beam_mass(cfg)
        self.gains = gains
        self.dt = float(cfg["dt"])
        self.time = 0.0
        beam_pose = np.array([float(v) for v in cfg["beam_pose"]])
        robots, grasps = [], []
        for k, spec in enumerate(cfg["robots"]):
            if not spec.get("grasped", True) or spec.get("base_held", False):
                raise ValueError("robots[{}]: the lab engine simulates the closed chain only (every robot grasped, "
                                 "no base held)".format(k))
            grasp = planar.Grasp(float(spec["s"]), float(spec["grasp_angle"]))
            if "q" in spec:
                q = np.array(spec["q"], dtype=float)
                if np.abs(planar.grasp_residual(q, beam_pose, grasp, self.model)).max() > 1e-9:
                    raise ValueError("robots[{}].q: the grasp does not hold at the start".format(k))
            else:
                q = place_for_grasp(planar.beam_grasp_pose(beam_pose, grasp.s, grasp.angle), float(spec["theta"]),
                                    float(spec["q1"]), cfg)
            robots.append(q)
            grasps.append(grasp)
        self.n = len(robots)
        self.grasps = tuple(grasps)
        self.z = planar.chain_coordinates(robots, beam_pose)
        self.w = np.zeros(4 * self.n + 3)

    # -- the state ------------------------------------------------------------------------------

    def set_velocity(self, w):
        """Set w = [nu_1, ..., nu_n, beam velocity] (4 n + 3), projected (in Mbar's metric) onto the grasps'
        velocity constraint G w = 0; returns the projected w."""
        w = np.asarray(w, dtype=float).reshape(4 * self.n + 3)
        g = dyn.chain_constraint_jacobian(self.z, self.grasps, self.model)
        mbar = dyn.chain_mass_matrix(self.z, self.n, self.model, self.beam)
        minv_gt = np.linalg.solve(mbar, g.T)
        self.w = w - minv_gt @ np.linalg.solve(g @ minv_gt, g @ w)
        return self.w.copy()

    def state(self):
        """``q`` (n, 5), ``nu`` (n, 4), ``beam`` [x_o, y_o, phi_o], ``beam_velocity`` [vx, vy, omega], ``slip``
        (n,) (zero by construction: qdot = S nu), ``grasp_residual`` (n, 3), ``energy`` [J]."""
        n = self.n
        return {"q": self.z[:5 * n].reshape(n, 5).copy(), "nu": self.w[:4 * n].reshape(n, 4).copy(),
                "beam": self.z[5 * n:].copy(), "beam_velocity": self.w[4 * n:].copy(), "slip": np.zeros(n),
                "grasp_residual": planar.closed_chain_residual(self.z, self.grasps, self.model).reshape(n, 3),
                "energy": dyn.chain_energy(self.z, self.w, n, self.model, self.beam)}

    def _rate(self, z, w, tau):
        acc = dyn.chain_accelerations(z, w, tau, self.grasps, self.model, self.beam, self.gains)
        return dyn.chain_rate(z, w, self.n), acc.w_dot, acc.wrenches

    def step(self, tau):
        """Advance one step dt with torques ``tau`` (n, 4) held; returns the state after it with ``wrench_world``
        and ``wrench_wrist`` (n, 3) [N, N, N m], the average over the step of the beam's wrench on each end
        effector (world axes; the wrist frame: x along link b, y to its left)."""
        tau = np.asarray(tau, dtype=float).reshape(self.n, N_TAU)
        h, z, w = self.dt, self.z, self.w
        k1z, k1w, l1 = self._rate(z, w, tau)
        k2z, k2w, l2 = self._rate(z + 0.5 * h * k1z, w + 0.5 * h * k1w, tau)
        k3z, k3w, l3 = self._rate(z + 0.5 * h * k2z, w + 0.5 * h * k2w, tau)
        k4z, k4w, l4 = self._rate(z + h * k3z, w + h * k3w, tau)
        b1, b2, b3, b4 = _RK4_WEIGHTS
        self.z = z + h * (b1 * k1z + b2 * k2z + b3 * k3z + b4 * k4z)
        self.w = w + h * (b1 * k1w + b2 * k2w + b3 * k3w + b4 * k4w)
        self.time += h
        out = self.state()
        wrench = b1 * l1 + b2 * l2 + b3 * l3 + b4 * l4
        phi_e = out["q"][:, 2] + out["q"][:, 3] + out["q"][:, 4]
        out["wrench_world"] = wrench
        out["wrench_wrist"] = planar.wrench_in_wrist_frame(wrench, phi_e)
        out["time"] = self.time
        return out

    def run(self, torques, duration):
        """Run for ``duration`` [s] (whole steps); ``torques`` (n, 4) held, (steps, n, 4) one row per step, or a
        callable ``torques(t, state) -> (n, 4)``.  Returns arrays with a leading axis of samples at t = 0, dt,
        ...: ``t``, ``q`` (N, n, 5), ``nu`` (N, n, 4), ``beam`` (N, 3), ``beam_velocity`` (N, 3), ``slip``
        (N, n), ``grasp_residual`` (N, n, 3), ``energy`` (N,), ``wrench_world`` and ``wrench_wrist`` (N, n, 3),
        NaN at index 0 (no step yet), as :meth:`mmlab.sim.pymunk_world.PymunkPairWorld.run`."""
        steps = int(round(duration / self.dt))
        state = self.state()
        keys_state = ("q", "nu", "beam", "beam_velocity", "slip", "grasp_residual", "energy")
        out = {key: [state[key]] for key in keys_state}
        out["wrench_world"] = [np.full((self.n, 3), np.nan)]
        out["wrench_wrist"] = [np.full((self.n, 3), np.nan)]
        out["t"] = [self.time]
        table = None if callable(torques) else np.asarray(torques, dtype=float)
        for i in range(steps):
            tau = step_torques(torques, table, i, self.time, state)
            state = self.step(tau)
            for key in keys_state + ("wrench_world", "wrench_wrist"):
                out[key].append(state[key])
            out["t"].append(self.time)
        return {key: np.array(value) for key, value in out.items()}


def run(torques, duration, config=None):
    """Build a lab world from ``config`` (default :func:`mmlab.sim.pymunk_world.default_config`) and run it."""
    return LabPairWorld(config).run(torques, duration)
