"""Wall time of the local viewer (python -m mmlab view, lab issue 16): the start (read, run, draw) and the re-run from a
control change to the redrawn scene, on three scenarios, in CPython; and the size and time of a recording.

    .venv/bin/python bench/viewer.py

The viewer runs on a free port with no browser attached: a change is measured from the control's update callback
(what viser calls when a student moves a control) to the moment the new scene's messages are queued for the
clients; a browser adds its websocket round trip and its drawing.  Prints one line per measurement; no
assertions (tests/core/test_viewer.py and tests/e2e/viewer.test.mjs test what the viewer does).
"""
import os
import statistics
import tempfile
import time

from mmlab.viewer import Viewer, free_port, record

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

CASES = [  # scenario, the control changed, the values it takes in turn
    ("scenarios/base_circle.yaml", "reference.radius", [1.5, 2.0, 1.0, 2.5, 1.2]),
    ("scenarios/mm_case1_smooth.yaml", "controller.ee_gain", [1.0, 3.0, 2.0, 4.0, 1.5]),
    ("scenarios/pair_transport.yaml", "simulation.duration", [20.0, 30.0, 25.0, 15.0, 35.0]),
]


def quiet(_text):
    pass


def main():
    os.chdir(ROOT)
    for path, control, values in CASES:
        started = time.perf_counter()
        viewer = Viewer(path, port=free_port(), controls=[control], say=quiet)
        start = time.perf_counter() - started
        nodes, frames = len(viewer.handles), len(viewer.scene["frames"]["t"])
        times = []
        try:
            for value in values:
                runs = viewer.runs
                viewer.inputs[control].value = value
                began = time.perf_counter()
                viewer._changed(control)(None)
                while viewer.runs == runs:
                    time.sleep(0.001)
                times.append(time.perf_counter() - began)
        finally:
            viewer.stop()
        print("viewer {}: start {:.2f} s ({} nodes, {} frames); a change of {} to the redrawn scene: median {:.2f} s "
              "(min {:.2f}, max {:.2f}, {} changes)".format(path, start, nodes, frames, control,
                                                            statistics.median(times), min(times), max(times),
                                                            len(times)))
    with tempfile.TemporaryDirectory() as scratch:
        out = os.path.join(scratch, "run.viser")
        started = time.perf_counter()
        size = record("scenarios/mm_case1_smooth.yaml", out, say=quiet)
        print("record scenarios/mm_case1_smooth.yaml: {:.2f} s, {:.0f} kB".format(time.perf_counter() - started,
                                                                              size / 1000.0))


if __name__ == "__main__":
    main()
