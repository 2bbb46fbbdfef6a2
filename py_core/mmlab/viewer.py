"""The local viewer: a scenario's 3D scene in viser, with a timeline and controls that re-run it (CPython only).

``python -m mmlab view SCENARIO.yaml [--port N] [--control PATH ...]`` serves viser's own client (it ships
inside the viser wheel, so the viewer needs no internet), draws the same backend-neutral scene the pages
draw (:mod:`mmlab.viz.scene`, through :mod:`mmlab.viz.viser_scene`), and builds one GUI control per
scenario field from the same specs as the page's controls (:func:`mmlab.worker.control_specs`: label, unit,
the schema's limits, the file's value and provenance in the control's tooltip).  A change re-runs the
scenario with that field set (as ``mmlab run --set`` does) and redraws; a refused value is shown in the
status line and the last good run stays.  ``python -m mmlab record SCENARIO.yaml --out run.viser`` writes
the run as a viser recording, which viser's client plays offline (``index.html?playbackPath=run.viser``).

viser is imported here only: the rest of mmlab never needs it (the pages run in Pyodide).
"""
from __future__ import annotations

import math
import socket
import sys
import threading
import time

from .scenarios.fields import Matrix, Quantity, Vector
from .scenarios.load import ScenarioError, load_file
from .sim import run
from .viz import viser_scene
from .viz.registry import payload_builder
from .worker import control_specs

PLAYBACK_RATE = 30.0  # frames a second the timeline's Play shows at most (the run's own frames are finer)


def _keep_scene(scene):
    return scene


def scenario_scene(scenario):
    """Run ``scenario`` and return (its backend-neutral 3D scene, its trace); ValueError for a kind with none."""
    trace = run(scenario)
    payload = payload_builder(scenario.kind)(scenario, trace, export_scene=_keep_scene)
    scene = payload.get("meshcat")
    if not scene:
        raise ValueError("a {} scenario has no 3D scene (its pages show plots only)".format(scenario.kind))
    return scene, trace


def default_controls(scenario):
    """The scenario's scalar number fields (one control each), in the file's order."""
    paths = []
    for path in scenario.provenance:
        field = scenario.schema_field(path)
        if isinstance(field, Quantity) and not isinstance(field, (Vector, Matrix)):
            paths.append(path)
    return paths


def control_hint(spec):
    """A control's tooltip: what it is, its unit and limits, and where its value comes from."""
    parts = [spec.get("doc") or ""]
    if spec["type"] == "number":
        parts.append("unit: {}; allowed: {}".format(spec.get("unit") or "none", spec.get("allowed") or "any"))
    provenance = spec.get("provenance")
    if provenance:
        said = provenance.get("ref") or provenance.get("why") or ""
        parts.append("source: {}{}".format(provenance.get("source"), ": " + said if said else ""))
    return "\n".join(p for p in parts if p)


def _slider_bounds(spec):
    """(low, high, step) for a slider, or None when a limit is missing (the control is a number box)."""
    low, high = spec.get("minimum"), spec.get("maximum")
    if low is None or high is None or not (math.isfinite(low) and math.isfinite(high)) or high <= low:
        return None
    step = spec.get("step") or (high - low) / 1000.0
    return float(low), float(high), float(step)


def setup_world(server):
    """z up, a floor grid in metres, and plain lights (no environment map: the colours stay the pages')."""
    server.scene.set_up_direction("+z")
    server.scene.configure_environment_map(None)
    server.scene.configure_default_lights(True, cast_shadow=False)
    server.scene.add_light_ambient("/lights/ambient", intensity=0.5)
    server.scene.add_grid("/floor", width=20.0, height=20.0, cell_size=0.5, section_size=1.0, plane="xy")


def free_port(host="127.0.0.1"):
    """A TCP port nobody listens on right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind((host, 0))
        return probe.getsockname()[1]


class Viewer(object):
    """A viser server showing one scenario; ``controls`` the dotted paths that get a GUI control."""

    def __init__(self, path, host="127.0.0.1", port=8080, controls=None, say=print):
        import viser  # CPython only: the page never imports this module

        self.path, self.say = path, say
        self.overrides = {}
        self.scenario = load_file(path)
        self.paths = list(controls) if controls else default_controls(self.scenario)
        self.specs = control_specs(self.scenario, self.paths)  # an unknown path is refused before the server starts
        self.lock = threading.RLock()  # runs and frame changes one at a time (a run redraws, then shows a frame)
        self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.url = "http://{}:{}/".format(host, self.server.get_port())
        if self.server.get_port() != port:  # viser takes the next free port when the one asked for is busy
            say("mmlab view: port {} is busy; serving on {} instead".format(port, self.server.get_port()))
        self.scene, self.handles, self.frame = None, {}, 0
        self.runs = 0
        setup_world(self.server)
        self._build_gui()
        self.rerun()
        self.wanted, self.stopping = threading.Event(), threading.Event()
        self.runner = threading.Thread(target=self._rerun_when_wanted, name="mmlab-view-runs", daemon=True)
        self.runner.start()

    # --- the GUI

    def _build_gui(self):
        gui = self.server.gui
        gui.add_markdown("**{}**  \n{}".format(self.scenario.values["title"], self.path))
        self.status = gui.add_markdown("Running...")
        with gui.add_folder("Timeline"):
            self.timeline = gui.add_slider("frame", min=0, max=1, step=1, initial_value=0,
                                           hint="the run's frames: drag to see the robot at that time")
            self.time_label = gui.add_markdown("t = 0 s")
            self.playing = gui.add_checkbox("Play", initial_value=False, hint="play the run from the shown frame")
        self.timeline.on_update(lambda _event: self.show_frame(int(self.timeline.value)))
        folders = {}
        self.inputs = {}
        for spec in self.specs:
            section = spec["path"].split(".")[0]
            if section not in folders:
                folders[section] = gui.add_folder(section, expand_by_default=len(self.specs) <= 8)
            with folders[section]:
                self.inputs[spec["path"]] = self._add_control(gui, spec)
        for path, handle in self.inputs.items():
            handle.on_update(self._changed(path))

    def _add_control(self, gui, spec):
        label = "{} [{}]".format(spec["label"], spec["unit"]) if spec.get("unit") else spec["label"]
        hint = control_hint(spec)
        if spec["type"] == "choice":
            return gui.add_dropdown(label, tuple(spec["options"]), initial_value=spec["value"], hint=hint)
        if spec["type"] == "flag":
            return gui.add_checkbox(label, initial_value=bool(spec["value"]), hint=hint)
        bounds = _slider_bounds(spec)
        value = float(spec["value"])
        if bounds is not None and bounds[0] <= value <= bounds[1]:
            low, high, step = bounds
            return gui.add_slider(label, min=low, max=high, step=step, initial_value=value, hint=hint)
        return gui.add_number(label, initial_value=value, min=spec.get("minimum"), max=spec.get("maximum"),
                              hint=hint)

    def _changed(self, path):
        def on_update(_event):
            value = self.inputs[path].value
            self.overrides[path] = value
            self.say("set {} = {}".format(path, value))
            self.wanted.set()  # the runner thread re-runs once for however many changes came meanwhile
        return on_update

    def _rerun_when_wanted(self):
        """The runner thread: one re-run at a time, always of the latest values (a slider drag is not a queue)."""
        while not self.stopping.is_set():
            if self.wanted.wait(0.2):
                self.wanted.clear()
                try:
                    self.rerun()
                except Exception as error:  # a bug in a run must not end the runner: the next change runs again
                    text = "internal error: {}: {}".format(type(error).__name__, error)
                    self.status.content = "{} (showing the last good run)".format(text)
                    self.say(text)

    # --- runs and the scene

    def rerun(self):
        """Run the scenario with the current overrides and redraw; a refused value keeps the last good run."""
        with self.lock:
            started = time.perf_counter()
            self.status.content = "Running..."
            try:
                scenario = load_file(self.path, dict(self.overrides))
                scene, trace = scenario_scene(scenario)
            except (ScenarioError, ValueError) as error:
                text = str(error).strip().replace("\n", "; ")
                self.status.content = "Refused: {} (showing the last good run)".format(text)
                self.say("refused: {}".format(text))
                return False
            seconds = time.perf_counter() - started
            self._draw(scene)
            self.runs += 1
            diverged = trace.status.get("diverged")
            self.status.content = "Run {} in {:.2f} s (CPython){}".format(
                self.runs, seconds, "; diverged at t = {:.3g} s: {}".format(
                    trace.status["diverged_at"], trace.status["reason"]) if diverged else "")
            self.say("run {}: {} in {:.2f} s, {} frames, {} scene nodes".format(
                self.runs, scenario.source, seconds, len(scene["frames"]["t"]), len(self.handles)))
            return True

    def _draw(self, scene):
        for handle in reversed(list(self.handles.values())):
            handle.remove()
        self.handles = {}
        api = self.server.scene
        for method, kwargs in viser_scene.viser_calls(scene):
            self.handles[kwargs["name"]] = getattr(api, method)(**kwargs)
        self.scene = scene
        position, look_at = viser_scene.camera(scene)
        self.server.initial_camera.position = position
        self.server.initial_camera.look_at = look_at
        count = len(scene["frames"]["t"])
        self.timeline.max = max(count - 1, 1)
        self.show_frame(min(int(self.timeline.value), count - 1))

    def show_frame(self, index):
        """Put every moving node at its pose in frame ``index`` (past the end: the last frame)."""
        with self.lock:
            scene = self.scene
            if scene is None or not scene["frames"]["t"]:
                return
            index = max(0, min(int(index), len(scene["frames"]["t"]) - 1))
            with self.server.atomic():  # every node moves in the same frame
                for node in scene["frames"]["poses"]:
                    handle = self.handles.get(viser_scene.ROOT + "/" + node)
                    if handle is not None:
                        handle.position, handle.wxyz = viser_scene.node_pose(scene, node, index)
            self.frame = index
            self.time_label.content = "t = {:.2f} s".format(float(scene["frames"]["t"][index]))

    def play_step(self, dt):
        """Advance the timeline by ``dt`` seconds of the run while Play is on."""
        if not self.playing.value or self.scene is None:
            return
        times = self.scene["frames"]["t"]
        if len(times) < 2:
            return
        target = float(times[self.frame]) + dt
        index = self.frame
        while index < len(times) - 1 and float(times[index]) < target:
            index += 1
        if index >= len(times) - 1:
            index = len(times) - 1
            self.playing.value = False
        self.timeline.value = index

    def serve_forever(self):
        """Serve until Ctrl-C; then stop the server and return."""
        self.say("mmlab view: {} at {} (Ctrl-C stops)".format(self.path, self.url))
        sys.stdout.flush()
        try:
            while True:
                time.sleep(1.0 / PLAYBACK_RATE)
                self.play_step(1.0 / PLAYBACK_RATE)
        except KeyboardInterrupt:
            self.say("mmlab view: stopped")
        finally:
            self.stop()

    def stop(self):
        """Stop the runner thread and the server."""
        self.stopping.set()
        self.runner.join(timeout=30.0)
        self.server.stop()


def record(path, out, overrides=None, say=print):
    """Write the scenario's run as a viser recording at ``out`` (bytes written); the poses of every frame."""
    import viser

    scenario = load_file(path, overrides)
    scene, _ = scenario_scene(scenario)
    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    try:
        setup_world(server)
        handles = {}
        for method, kwargs in viser_scene.viser_calls(scene):
            handles[kwargs["name"]] = getattr(server.scene, method)(**kwargs)
        position, look_at = viser_scene.camera(scene)
        server.initial_camera.position = position
        server.initial_camera.look_at = look_at
        serializer = server.get_scene_serializer()
        times = scene["frames"]["t"]
        for index in range(len(times)):
            if index:
                serializer.insert_sleep(float(times[index]) - float(times[index - 1]))
            for node in scene["frames"]["poses"]:
                handle = handles[viser_scene.ROOT + "/" + node]
                handle.position, handle.wxyz = viser_scene.node_pose(scene, node, index)
        data = serializer.serialize()
    finally:
        server.stop()
    with open(out, "wb") as handle:
        handle.write(data)
    say("recording of {} ({} frames, {:.3g} s) written to {} ({} bytes)".format(
        scenario.source, len(scene["frames"]["t"]), float(scene["frames"]["t"][-1]) if scene["frames"]["t"] else 0.0,
        out, len(data)))
    return len(data)
