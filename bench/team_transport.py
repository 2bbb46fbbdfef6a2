"""Wall time of the team_transport kind (lab issue 13): the 15 s default run (scenarios/team_transport.yaml, dt 5 ms,
3000 steps) for N = 3 and N = 6 robots, on both paths (mmlab.sim.team_transport.simulate_fast, the float twins, and
simulate, the NumPy laws) and in both engines (the lab engine and, where it is installed, pymunk), split into the
engine's share and the loop's (the laws and the recording); then the same fast path in the bundled Pyodide.

    .venv/bin/python bench/team_transport.py [--quick]          (--quick: 3 s runs)
    .venv/bin/python bench/team_transport.py --emit /tmp/team_bench.py      (a copy with the scenario inside)
    node lab/build/build.mjs --out /tmp/site-twin
    MMLAB_SITE=/tmp/site-twin node bench/pyodide_python.mjs /tmp/team_bench.py     (the bundled Pyodide 0.17.1)

N = 6 is the default scenario with ``team.count: 6`` (six grasps 60 degrees apart, equal weights).  The engine's
share is measured by replaying the run's torques through the engine alone (the lab engine: its kernel,
mmlab.sim._kernel.chain_rk4_step_floats, and the grasp residual, as the fast path calls them; pymunk: its world's
step()); the loop's share is the rest.  Prints one line per measurement; no assertions (timings are not tested;
tests/core/test_team_kernel.py holds the fast path equal to simulate).

Measured 2026-12 on the development container (2 shared cores, other helpers' jobs running: load 2.3 to 4.5, so
the split into engine and loop moves by 100 us or more from run to run; wall time):

    CPython 3.11, 15 s (best of three):
      lab engine  N = 3: fast 0.74 s (248 us per step: the engine 151 us, the loop 97 us); reference 5.87 s (7.9 x)
                  N = 6: fast 1.13 s (377 us: the engine 252, the loop 124); reference 6.11 s (5.4 x)
      pymunk      N = 3: fast 2.18 s (727 us: the engine 604, the loop 123); reference 6.71 s (3.1 x)
                  N = 6: fast 3.85 s (1284 us: the engine 1075, the loop 209); reference 8.56 s (2.2 x)
      at dt 10 ms (lab): N = 3 0.38 s, N = 6 0.57 s; the payload's path within 4.4e-6 m (N = 6: 8e-6 m) of the 5 ms
                  run's, the largest tracking error 1.5e-5 m (2.2e-5 m) against 8.9e-6 m (1.1e-5 m) at 5 ms
    Pyodide 0.17.1 (bundled), lab engine, 15 s (one run each, two sessions):
      N = 3: fast 2.45 to 2.52 s (817 to 839 us per step; in the quieter session the engine 556 us, the loop 261 us);
             reference 9.1 to 10.8 ms per step (2 s runs), 11 to 13 times the fast path's
      N = 6: fast 4.12 to 5.37 s (1374 to 1791 us per step; the engine 963 us, the loop 411 us); reference 7.6 to
             9.1 ms per step
      at dt 10 ms: N = 3 1.14 to 1.27 s, N = 6 2.11 s (3.00 s in the busier session)
    (dt 20 ms is no option: the object loop's k_s1 dt reaches 3 and its torques grow 2.8-fold per step.)
"""
import json
import os
import sys
import time

try:
    HERE = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.path.join(HERE, "..", "py_core"))
except NameError:  # run as a string (bench/pyodide_python.mjs): py_core is on the path already
    HERE = None

IN_PYODIDE = sys.platform == "emscripten"
QUICK = "--quick" in sys.argv[1:]
SCENARIO_RAW = None  # set in an --emit copy: the scenario file's contents
NAME = "team_transport.yaml"
DURATION = 3.0 if QUICK else 15.0
REFERENCE_DURATION = 2.0 if IN_PYODIDE else DURATION   # the NumPy path in Pyodide: a shorter run, per step


def scenario_raw():
    if SCENARIO_RAW is not None:
        return SCENARIO_RAW
    from mmlab.scenarios.load import read_yaml
    return read_yaml(os.path.join(HERE, "..", "scenarios", NAME))


def team(n, engine, duration, dt=0.005):
    """The scenario's values for n robots in ``engine`` over ``duration`` [s] at the step ``dt`` [s] (no comparison
    run)."""
    from mmlab.scenarios.load import from_dict
    overrides = {"simulation.engine": engine, "simulation.compare_engine": "none", "simulation.duration": duration,
                 "simulation.dt": dt, "team.count": n, "distribution.weights": [1.0] * n}
    return from_dict(scenario_raw(), NAME, overrides).values


def best(function, repeats):
    """The best wall time [s] of ``repeats`` calls, and the last call's result."""
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def engine_alone(values, engine, taus):
    """The engine's time [s] for the run's torques (steps, 4 n) replayed: what the fast path spends in it."""
    from mmlab.sim import _kernel
    from mmlab.sim import team_transport as sim
    world = sim.make_world(values, engine)
    if engine == "lab":
        chain, s, dt = world._chain(), world.z.tolist() + world.w.tolist(), world.dt
        step, residual = _kernel.chain_rk4_step_floats, _kernel.chain_residual_floats
        start = time.perf_counter()
        for tau in taus:
            s, _ = step(s, tau, dt, chain)
            max(abs(v) for v in residual(s, chain))
        return time.perf_counter() - start
    import numpy as np
    n = len(taus[0]) // 4
    arrays = [np.array(tau).reshape(n, 4) for tau in taus]
    start = time.perf_counter()
    for tau in arrays:
        world.step(tau)
    return time.perf_counter() - start


def measure(n, engine):
    from mmlab.sim import team_transport as sim
    repeats = 1 if IN_PYODIDE else 3
    values = team(n, engine, DURATION)
    steps = int(round(DURATION / values["simulation"]["dt"]))
    wall, (recorded, reason, _) = best(lambda: sim.simulate_fast(values, engine), repeats)
    taus = recorded["tau"].reshape(len(recorded["t"]), -1).tolist()[:-1]
    alone = min(engine_alone(values, engine, taus) for _ in range(repeats))
    print("{} robots, {} engine, {:g} s ({} steps): fast path {:.2f} s ({:.0f} us per step: the engine {:.0f} us, "
          "the loop {:.0f} us){}".format(n, engine, DURATION, steps, wall, wall / steps * 1e6, alone / steps * 1e6,
                                         (wall - alone) / steps * 1e6, "; " + reason if reason else ""))
    ref_values = team(n, engine, REFERENCE_DURATION)
    ref_steps = int(round(REFERENCE_DURATION / ref_values["simulation"]["dt"]))
    ref_wall, _ = best(lambda: sim.simulate(ref_values, engine), 1 if (IN_PYODIDE or engine == "pymunk") else 2)
    print("{} robots, {} engine, {:g} s: reference (NumPy laws) {:.2f} s ({:.0f} us per step), {:.1f} times the fast "
          "path's".format(n, engine, REFERENCE_DURATION, ref_wall, ref_wall / ref_steps * 1e6,
                          ref_wall / ref_steps / (wall / steps)))


def main():
    import platform
    print("team_transport bench ({} {})".format("Pyodide" if IN_PYODIDE else "CPython", platform.python_version()))
    engines = ["lab"]
    if not IN_PYODIDE:
        from mmlab.sim.pymunk_world import pymunk_available
        if pymunk_available():
            engines.append("pymunk")
        else:
            print("pymunk is not installed here: its engine's figures are left out")
    for engine in engines:
        for n in (3, 6):
            measure(n, engine)
    coarse()


def coarse():
    """The fast path at a 10 ms step (half the steps; a candidate for the page's simulation.live): its time, and
    how far its payload path and tracking error are from the 5 ms run's."""
    import numpy as np
    from mmlab.sim import team_transport as sim
    for n in (3, 6):
        fine = sim.simulate_fast(team(n, "lab", DURATION), "lab")[0]
        values = team(n, "lab", DURATION, 0.01)
        wall, (recorded, reason, _) = best(lambda: sim.simulate_fast(values, "lab"), 1 if IN_PYODIDE else 3)
        apart = float(np.max(np.abs(recorded["payload"][:, :2] - fine["payload"][::2, :2])))
        error = [float(np.max(np.hypot(r["error"][:, 0], r["error"][:, 1]))) for r in (recorded, fine)]
        print("{} robots, lab engine, {:g} s at dt 10 ms: fast path {:.2f} s; the payload's path within {:.2g} m of "
              "the 5 ms run's, its largest tracking error {:.2g} m (5 ms: {:.2g} m){}".format(
                  n, DURATION, wall, apart, error[0], error[1], "; " + reason if reason else ""))


def emit(path):
    """Write a copy of this script with the scenario inside, for bench/pyodide_python.mjs."""
    text = open(os.path.abspath(__file__)).read()
    text = text.replace("SCENARIO_RAW = None  # set in an --emit copy", "SCENARIO_RAW = json.loads({!r})  # set in an "
                        "--emit copy".format(json.dumps(scenario_raw())), 1)
    with open(path, "w") as handle:
        handle.write(text)
    print("wrote " + path)


if __name__ in ("__main__", "builtins"):  # builtins: run as a string by bench/pyodide_python.mjs
    if "--emit" in sys.argv[1:] and not IN_PYODIDE:
        emit(sys.argv[sys.argv.index("--emit") + 1])
    else:
        main()
