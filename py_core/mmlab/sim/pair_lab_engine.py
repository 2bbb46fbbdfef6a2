"""The ``lab`` engine: the same world as :mod:`mmlab.sim.pymunk_world`, in the lab's own planar model (NumPy).

Lab issue 12 ("Two engines for the same world").  The formulas are :mod:`mmlab.model.planar_dynamics`'s
(Lagrange, the tracks' no-slip constraint eliminated, the grasps kept with multipliers that are the
wrist sensors' readings); this module places the robots as pymunk_world does, steps the state and
returns the arrays pymunk_world's ``run`` returns.  It needs nothing but NumPy, so it runs in the
browser's bundled runtime (Python 3.8, NumPy 1.17), where pymunk does not.

The world is described by the same dict (:func:`mmlab.sim.pymunk_world.default_config`): the mass
model is read from its fields (:func:`mmlab.model.planar_dynamics.mass_model`), the beam's inertia is
the same uniform bar's, the start is placed by the same functions.  Every robot must hold the beam
(``grasped``) and drive its base (no ``base_held``): the closed chain is this engine's world.  A robot holds
it rigidly (``s``, ``grasp_angle``: :class:`mmlab.model.planar_manipulator.Grasp`, 3 constraint rows) or by a
pin (``"pin": true``, ``"point": [a, b]``, a full ``q``: :class:`mmlab.model.planar_manipulator.PinGrasp`, 2
rows, the team wing's payload plate); the readings keep their (n, 3) shapes, a pin's moment exactly 0 and its
grasp residual's angle entry 0.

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

Two paths compute the same step: by default (``fast=True``) the float twin
:func:`mmlab.sim._kernel.chain_rk4_step_floats` (the same equations rearranged, plain Python floats: NumPy's
per-call cost dominates arrays this small, most of all in the browser's runtime), with the state's grasp
residual, energy and wrist wrenches from its twins too; with ``fast=False`` the reference path, NumPy
and :func:`mmlab.model.planar_dynamics.chain_accelerations` at every stage.  tests/core/test_kernel.py
holds the two equal (accelerations and multipliers to 1e-10, a 2 s run to 1e-9); bench/pair_lab_engine.py
times both.

The payload's environment (lab issue 14, the config's optional ``"environment"``,
:func:`mmlab.sim.pymunk_world.payload_environment`) is part of the dynamics on both paths: its force -F_e on the
payload's centre enters the KKT system at every one of the four stages (:func:`mmlab.model.planar_dynamics.
chain_accelerations`' ``environment``; in the float twin, bound in :class:`mmlab.sim._kernel.ChainConstants`, so a
caller stepping the kernel directly gets it too).  ``state()["environment_force"]`` is F_e at the state, the force
the payload exerts on the environment (tests/core/test_environment_engines.py).
"""
from __future__ import annotations

import copy
import math

import numpy as np

from ..model import planar_dynamics as dyn
from ..model import planar_manipulator as planar
from . import _kernel
from .pymunk_world import (check_config, default_config, payload_environment, robot_grasp, start_coordinates,
                           step_torques)

N_TAU = dyn.N_TAU
_RK4_WEIGHTS = (1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0)


class LabPairWorld(object):
    """Robots grasping one beam or plate (rigid or pin grasps) in the lab's planar model, stepped with given torques.

    ``world = LabPairWorld(config)`` (a pymunk_world config dict, default :func:`default_config`);
    ``world.state()``, ``world.step(tau)`` and ``world.run(torques, duration)`` as pymunk_world's.
    ``gains`` Baumgarte's (:class:`mmlab.model.planar_dynamics.BaumgarteGains`); ``fast`` the float twin
    (default) or, False, the NumPy reference path (the module docstring).
    """

    def __init__(self, config=None, gains=dyn.DEFAULT_GAINS, fast=True):
        self.config = copy.deepcopy(config) if config is not None else default_config()
        cfg = self.config
        check_config(cfg)
        self.model = dyn.mass_model(cfg)
        self.beam = dyn.beam_mass(cfg)
        self.environment = payload_environment(cfg)
        self.gains = gains
        self.dt = float(cfg["dt"])
        self.time = 0.0
        beam_pose = np.array([float(v) for v in cfg["beam_pose"]])
        robots, grasps = [], []
        for k, spec in enumerate(cfg["robots"]):
            if not spec.get("grasped", True) or spec.get("base_held", False):
                raise ValueError("robots[{}]: the lab engine simulates the closed chain only (every robot grasped, "
                                 "no base held)".format(k))
            robots.append(start_coordinates(k, spec, beam_pose, cfg))
            grasps.append(robot_grasp(spec))
        self.n = len(robots)
        self.grasps = tuple(grasps)
        self.z = planar.chain_coordinates(robots, beam_pose)
        self.w = np.zeros(4 * self.n + 3)
        self.fast = bool(fast)
        self._constants, self._bound_gains = None, None

    def _chain(self):
        """The fast path's :class:`mmlab.sim._kernel.ChainConstants`, bound again if ``gains`` was replaced."""
        if self._constants is None or self._bound_gains is not self.gains:
            self._constants = _kernel.chain_constants(self.model, self.beam, self.grasps, self.gains,
                                                      self.environment)
            self._bound_gains = self.gains
        return self._constants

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
        (n,) (zero by construction: qdot = S nu), ``grasp_residual`` (n, 3) (a pin's angle entry 0), ``energy``
        [J] (the chain's kinetic energy), ``environment_force`` F_e (2,) [N] (the force the payload exerts on its
        environment at this state, world axes; zeros without one)."""
        n = self.n
        if self.fast:
            s = self.z.tolist() + self.w.tolist()
            c = self._chain()
            residual = np.array(_kernel.chain_residual_floats(s, c)).reshape(n, 3)
            energy = _kernel.chain_energy_floats(s, c)
            push = np.array(_kernel.environment_force_floats(self.z[5 * n:], self.w[4 * n:], self.environment))
        else:
            residual = planar.rows_per_robot(planar.closed_chain_residual(self.z, self.grasps, self.model),
                                             self.grasps)
            energy = dyn.chain_energy(self.z, self.w, n, self.model, self.beam)
            push = dyn.environment_force(self.z[5 * n:], self.w[4 * n:], self.environment)
        return {"q": self.z[:5 * n].reshape(n, 5).copy(), "nu": self.w[:4 * n].reshape(n, 4).copy(),
                "beam": self.z[5 * n:].copy(), "beam_velocity": self.w[4 * n:].copy(), "slip": np.zeros(n),
                "grasp_residual": residual, "energy": energy, "environment_force": push}

    def _rate(self, z, w, tau):
        acc = dyn.chain_accelerations(z, w, tau, self.grasps, self.model, self.beam, self.gains, self.environment)
        return dyn.chain_rate(z, w, self.n), acc.w_dot, acc.wrenches

    def step(self, tau):
        """Advance one step dt with torques ``tau`` (n, 4) held; returns the state after it with ``wrench_world``
        and ``wrench_wrist`` (n, 3) [N, N, N m], the average over the step of the beam's wrench on each end
        effector (world axes; the wrist frame: x along link b, y to its left; a pin's moment 0)."""
        tau = np.asarray(tau, dtype=float).reshape(self.n, N_TAU)
        if self.fast:
            return self._fast_step(tau)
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

    def _advance(self, tau):
        """The fast path's step: z, w and time advanced; returns the state after it as flat lists of floats
        (s = z + w, the grasp residual (3 n), the energy [J], the step's wrench (3 n))."""
        if not np.isfinite(tau).all():
            raise ValueError("tau: every entry must be finite, got {}".format(tau))
        c = self._chain()
        s, wrench = _kernel.chain_rk4_step_floats(self.z.tolist() + self.w.tolist(), tau.ravel().tolist(), self.dt, c)
        size = 5 * self.n + 3
        self.z = np.array(s[:size])
        self.w = np.array(s[size:])
        self.time += self.dt
        return s, _kernel.chain_residual_floats(s, c), _kernel.chain_energy_floats(s, c), wrench

    def _phi_e(self, s):
        return [s[5 * k + 2] + s[5 * k + 3] + s[5 * k + 4] for k in range(self.n)]

    def _fast_step(self, tau):
        s, residual, energy, wrench = self._advance(tau)
        n = self.n
        return {"q": self.z[:5 * n].reshape(n, 5).copy(), "nu": self.w[:4 * n].reshape(n, 4).copy(),
                "beam": self.z[5 * n:].copy(), "beam_velocity": self.w[4 * n:].copy(), "slip": np.zeros(n),
                "grasp_residual": np.array(residual).reshape(n, 3), "energy": energy,
                "environment_force": np.array(_kernel.environment_force_floats(s[5 * n:5 * n + 3], s[9 * n + 3:],
                                                                               self.environment)),
                "wrench_world": np.array(wrench).reshape(n, 3),
                "wrench_wrist": np.array(_kernel.wrist_wrenches_floats(wrench, self._phi_e(s))).reshape(n, 3),
                "time": self.time}

    def run(self, torques, duration):
        """Run for ``duration`` [s] (whole steps); ``torques`` (n, 4) held, (steps, n, 4) one row per step, or a
        callable ``torques(t, state) -> (n, 4)``.  Returns arrays with a leading axis of samples at t = 0, dt,
        ...: ``t``, ``q`` (N, n, 5), ``nu`` (N, n, 4), ``beam`` (N, 3), ``beam_velocity`` (N, 3), ``slip``
        (N, n), ``grasp_residual`` (N, n, 3), ``energy`` (N,), ``environment_force`` (N, 2) [N] (at each sample's
        state), ``wrench_world`` and ``wrench_wrist`` (N, n, 3),
        NaN at index 0 (no step yet), as :meth:`mmlab.sim.pymunk_world.PymunkPairWorld.run`."""
        steps = int(round(duration / self.dt))
        if self.fast and not callable(torques):
            return self._fast_run(np.asarray(torques, dtype=float), steps)
        state = self.state()
        keys_state = ("q", "nu", "beam", "beam_velocity", "slip", "grasp_residual", "energy", "environment_force")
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

    def _fast_run(self, table, steps):
        """run() with a torque table on the fast path: the state kept in floats from step to step, the rows
        gathered and the arrays built once (NumPy's per-call cost would otherwise rival the step's)."""
        n, c, dt = self.n, self._chain(), self.dt
        if not np.isfinite(table).all():
            raise ValueError("tau: every entry must be finite, got {}".format(table))
        if table.ndim == 3:
            if len(table) < steps:
                raise IndexError("torques: {} rows for {} steps".format(len(table), steps))
            taus = table[:steps].reshape(steps, N_TAU * n).tolist()
        else:
            taus = [table.reshape(N_TAU * n).tolist()] * steps
        s = self.z.tolist() + self.w.tolist()
        rows, residuals, energies = [s], [_kernel.chain_residual_floats(s, c)], [_kernel.chain_energy_floats(s, c)]
        wrenches, wrists, times = [[math.nan] * (3 * n)], [[math.nan] * (3 * n)], [self.time]
        step, residual_of, energy_of, wrist_of = (_kernel.chain_rk4_step_floats, _kernel.chain_residual_floats,
                                                  _kernel.chain_energy_floats, _kernel.wrist_wrenches_floats)
        for tau in taus:
            s, wrench = step(s, tau, dt, c)
            self.time += dt
            rows.append(s)
            residuals.append(residual_of(s, c))
            energies.append(energy_of(s, c))
            wrenches.append(wrench)
            wrists.append(wrist_of(wrench, self._phi_e(s)))
            times.append(self.time)
        size = 5 * n + 3
        self.z, self.w = np.array(s[:size]), np.array(s[size:])
        rows = np.array(rows)
        count = len(times)
        push_of, environment = _kernel.environment_force_floats, self.environment
        pushes = np.array([push_of(row[5 * n:size], row[size + 4 * n:], environment) for row in rows.tolist()]
                          if environment is not None else np.zeros((count, 2)))
        return {"q": rows[:, :5 * n].reshape(count, n, 5), "nu": rows[:, size:size + 4 * n].reshape(count, n, 4),
                "beam": rows[:, 5 * n:size], "beam_velocity": rows[:, size + 4 * n:], "slip": np.zeros((count, n)),
                "grasp_residual": np.array(residuals).reshape(count, n, 3), "energy": np.array(energies),
                "environment_force": pushes,
                "wrench_world": np.array(wrenches).reshape(count, n, 3),
                "wrench_wrist": np.array(wrists).reshape(count, n, 3), "t": np.array(times)}


def run(torques, duration, config=None):
    """Build a lab world from ``config`` (default :func:`mmlab.sim.pymunk_world.default_config`) and run it."""
    return LabPairWorld(config).run(torques, duration)
