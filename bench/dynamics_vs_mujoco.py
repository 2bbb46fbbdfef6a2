"""Cost of the reduced terms (Mbar, hbar, Ebar) per state, against MuJoCo on the same states.

    .venv/bin/python bench/dynamics_vs_mujoco.py [--states 10000] [--repeat 5]

Prints, per state: mmlab.dynamics.reduced called once per state (a Python loop), the same
call batched over all states at once, the single-state float kernel the simulations use,
and MuJoCo's mj_forward + mj_fullM from a Python loop (which computes more than the
reduced terms: positions, the full mass matrix, the bias); each the best of --repeat runs.
"""
import argparse
import platform

import numpy as np

from mmlab import dynamics
from mmlab.model.mjcf import mobile_manipulator_mjcf
from mmlab.sim._kernel import reduced_floats
from mmlab.params import preset
from timing import samples


def best(function, repeat):
    return min(samples(function, repeat))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--states", type=int, default=10000)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    import mujoco

    params = preset("thesis")
    rng = np.random.default_rng(0)
    n = args.states
    q = rng.uniform(-np.pi, np.pi, size=(n, 6))
    nu = rng.uniform(-1.5, 1.5, size=(n, 5))
    qdot = (dynamics.nullspace(q) @ nu[..., None])[..., 0]
    model = mujoco.MjModel.from_xml_string(mobile_manipulator_mjcf(params))
    data = mujoco.MjData(model)
    dense = np.zeros((6, 6))

    def mujoco_loop():
        for k in range(n):
            data.qpos[:] = q[k]
            data.qvel[:] = qdot[k]
            mujoco.mj_forward(model, data)
            mujoco.mj_fullM(model, data, dense)

    def single_loop():
        for k in range(n):
            dynamics.reduced(q[k], nu[k], params)

    def float_loop():
        for k in range(n):
            reduced_floats(q[k], nu[k], params)

    figures = [
        ("mmlab.dynamics.reduced, one call per state", best(single_loop, args.repeat)),
        ("mmlab reduced_floats (simulation kernel), per state", best(float_loop, args.repeat)),
        ("mmlab.dynamics.reduced, batched over all states", best(lambda: dynamics.reduced(q, nu, params), args.repeat)),
        ("MuJoCo mj_forward + mj_fullM, Python loop", best(mujoco_loop, args.repeat)),
    ]
    print("CPython {} / NumPy {} / MuJoCo {}: {} random states, best of {}".format(
        platform.python_version(), np.__version__, mujoco.__version__, n, args.repeat))
    reference = figures[-1][1]
    for label, seconds in figures:
        print("  {:<54} {:8.2f} us/state   {:6.2f} x MuJoCo".format(label, seconds / n * 1e6, seconds / reference))


if __name__ == "__main__":
    main()
