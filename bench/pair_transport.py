"""Wall time of the pair_transport kind (lab issue 12): the 50 s default run with each engine in CPython, the
controller's per-step cost (the fast path against the NumPy reference), and the page's live re-run (the worker's
handle_request on scenarios/pair_transport.yaml, pymunk missing: the lab engine, at the scenario's
``simulation.live`` settings and at others for comparison), split into run, payload and JSON.

    .venv/bin/python bench/pair_transport.py [--quick]
    .venv/bin/python bench/pair_transport.py --emit /tmp/pair_bench.py      (a copy with the scenario inside)
    MMLAB_SITE=/tmp/site-live node bench/pyodide_python.mjs /tmp/pair_bench.py     (the bundled Pyodide 0.17.1,
                                                 after node lab/build/build.mjs --out /tmp/site-live)

Prints one line per measurement; no assertions (timings are not tested; tests/core/test_pair_transport.py holds
the fast path equal to the reference and the live note's figures).

Measured 2026-12 on the development container (2 shared cores, wall time):

    per step (the default scenario, lab engine, dt 5 ms): the engine's kernel 130 us in CPython 3.11, 459 us in
        Pyodide 0.17.1; the controller and recording on top of it: NumPy reference path 190 us (CPython) and
        736 us (Pyodide) over the engine's step(), the fast path 47 us (CPython) and 118 us (Pyodide) over the
        kernel.
    the live re-run in Pyodide (handle_request, the lab engine): at the scenario's live settings (dt 10 ms, 20 s)
        1.42 s (run 1.16 s, payload 0.08 s, JSON 0.14 s; 2.5 MB); the whole 50 s at 10 ms 3.32 s, at the baked
        5 ms 6.38 s (7.8 s before the fast path).  The turning variant's 30 s: about 2.1 s.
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
NAME = "pair_transport.yaml"
LAB = {"simulation.engine": "lab", "simulation.compare_engine": "none"}


def scenario_raw():
    if SCENARIO_RAW is not None:
        return SCENARIO_RAW
    from mmlab.scenarios.load import read_yaml
    return read_yaml(os.path.join(HERE, "..", "scenarios", NAME))


def load(overrides=None):
    from mmlab.scenarios.load import from_dict
    return from_dict(scenario_raw(), NAME, overrides)


def per_step():
    """The controller and recording's cost per step on top of the engine's kernel, fast and reference."""
    from mmlab.sim import _kernel
    from mmlab.sim import pair_transport as sim
    duration = 2.0 if IN_PYODIDE or QUICK else 10.0
    sc = load(dict(LAB, **{"simulation.duration": duration}))
    steps = int(round(duration / sc.values["simulation"]["dt"]))
    recorded = sim.simulate(sc.values, "lab")[0]
    taus = recorded["tau"].reshape(-1, 8).tolist()[:-1]

    def kernel():
        world = sim.make_world(sc.values, "lab")
        chain, s = world._chain(), world.z.tolist() + world.w.tolist()
        for tau in taus:  # the same work as the fast path's engine step
            s, wrench = _kernel.chain_rk4_step_floats(s, tau, world.dt, chain)
            _kernel.chain_residual_floats(s, chain)
            _kernel.wrist_wrenches_floats(wrench, (s[2] + s[3] + s[4], s[7] + s[8] + s[9]))

    def step_api():
        world = sim.make_world(sc.values, "lab")
        for tau in recorded["tau"][:-1]:
            world.step(tau)

    def best(f, repeats=3):
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            f()
            times.append(time.perf_counter() - start)
        return min(times) / steps * 1e6

    k, api = best(kernel), best(step_api)
    fast = best(lambda: sim.simulate(sc.values, "lab"))
    ref = best(lambda: sim.simulate(sc.values, "lab", fast=False), 1 if IN_PYODIDE else 3)
    print("per step, {} s default run, lab engine, dt 5 ms: engine kernel {:.0f} us (step() {:.0f} us); fast path "
          "{:.0f} us = controller + recording {:.0f} us; reference {:.0f} us = controller + recording {:.0f} us "
          "on top of step()".format(duration, k, api, fast, fast - k, ref, ref - api))


def live(settings):
    """handle_request as the page sends it (pymunk missing: the lab engine), split into its parts."""
    from mmlab import worker
    from mmlab.sim import pair_transport as sim
    from mmlab.viz import pair_transport as viz
    blocked = not IN_PYODIDE and "pymunk" not in sys.modules
    if not IN_PYODIDE:
        saved = sys.modules.get("pymunk")
        sys.modules["pymunk"] = None  # as the bundled runtime: no pymunk
    try:
        _live(settings, worker, sim, viz)
    finally:  # the engines' part that follows needs pymunk back
        if not IN_PYODIDE:
            if blocked or saved is None:
                del sys.modules["pymunk"]
            else:
                sys.modules["pymunk"] = saved


def _live(settings, worker, sim, viz):
    for label, overrides in settings:
        request = json.dumps({"scenario": scenario_raw(), "source": NAME, "overrides": overrides,
                              "controls": ["follower.force_gain"]})
        start = time.perf_counter()
        response = worker.handle_request(request)
        total = time.perf_counter() - start
        reply = json.loads(response)
        assert reply["ok"], reply["error"]
        payload = reply["payload"]
        # the parts, again, on the scenario the worker ran
        sc = load(dict(payload["scenario"]["overrides"]))
        start = time.perf_counter()
        trace = sim.run(sc)
        ran = time.perf_counter()
        built = viz.payload(sc, trace)
        packed = time.perf_counter()
        text = json.dumps(built, allow_nan=False)
        dumped = time.perf_counter()
        print("live re-run, {}: handle_request {:.2f} s ({:.1f} MB of JSON); run {:.2f} s, payload {:.2f} s, "
              "json {:.2f} s; {} samples, {:g} s simulated at dt {:g} ms; notes: {}".format(
                  label, total, len(response) / 1e6, ran - start, packed - ran, dumped - packed,
                  len(trace.series["t"]), trace.series["t"][-1], sc.values["simulation"]["dt"] * 1e3,
                  " | ".join(n for n in payload.get("notes", []) if "live" in n)))
        del text


def engines():
    from mmlab.sim.pair_transport import run
    for label, overrides in (("pymunk engine, 50 s default", {"simulation.engine": "pymunk",
                                                              "simulation.compare_engine": "none"}),
                             ("lab engine, 50 s default (no comparison)", LAB),
                             ("the baked run (pymunk, compared with the lab engine)", {})):
        scenario = load(overrides)
        start = time.perf_counter()
        trace = run(scenario)
        wall = time.perf_counter() - start
        steps = len(trace.series["t"]) - 1
        print("pair_transport, {}: {:g} s simulated in {:.2f} s wall ({:.0f} us per step); |dF| RMS {:.3g} N".format(
            label, trace.series["t"][-1], wall, wall / steps * 1e6, trace.metrics["dF_rms"]))


def main():
    import platform
    print("pair_transport bench ({} {})".format("Pyodide" if IN_PYODIDE else "CPython", platform.python_version()))
    per_step()
    settings = [("the scenario's live settings", {})]
    if not QUICK:
        settings += [("dt 5 ms, 50 s", {"simulation.dt": 0.005, "simulation.live.dt": 0.005,
                                         "simulation.live.duration": 50.0}),
                     ("dt 10 ms, 50 s", {"simulation.live.dt": 0.01, "simulation.live.duration": 50.0}),
                     ("as pair_transport_turn.yaml (its changes as overrides: turning at 0.02 rad/s after 20 s, live "
                      "30 s)", {"leader.turn_rate": 0.02, "simulation.live.duration": 30.0})]
    live(settings)
    if not (IN_PYODIDE or QUICK):
        engines()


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
