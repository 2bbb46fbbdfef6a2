"""Run an ``mmlab`` command for the site build and record what it read, for the build's cache (lab/build/cache.mjs).

    python lab/build/traced.py --deps DEPS.json [--stderr-copy FILE] -- COMMAND ARGS...
    python lab/build/traced.py --deps DEPS.json --figures NAME ... --out DIR

The first form runs ``python -m mmlab COMMAND ARGS...`` in this process (``mmlab.cli.main``) with an audit hook
(``sys.addaudithook``, Python 3.8+) that records every file the command opens for reading and every folder it lists,
outside the interpreter's own prefixes and the ``mmlab`` package (whose sources the cache hashes whole).  DEPS.json
gets ``{"files": [...], "dirs": [...]}``: the inputs whose bytes (or listings) the cache checks before it reuses the
command's output.  ``--stderr-copy FILE`` also keeps a copy of what the command writes to standard error, which still
goes to the terminal as it is written (the build shows a failed command's own words in the open page).

The second form draws each figure (``mmlab.figures.render``) in its own forked child of this process (two at a time),
so a figure's recorded inputs are its own even when a figure module keeps runs between calls (``_RUNS``); NAME.svg
goes to DIR, and
DEPS.json gets ``{NAME: {"files": [...], "dirs": [...]}}``.  Where ``os.fork`` does not exist, the figures are drawn in
this process and each is given every input read so far (more than its own, never fewer).

The exit code is the command's (for figures: 1 if one failed, after the others).
"""
from __future__ import annotations

import json
import os
import sys
import traceback

READ_FLAGS = os.O_WRONLY | os.O_RDWR | os.O_APPEND | os.O_CREAT | os.O_TRUNC
# figures drawn at once: two children (the machines the lab is built on have two cores or more; more would only
# compete with the build's other work)
FIGURE_JOBS = min(2, os.cpu_count() or 1)


class Recorder(object):
    """The files opened for reading and the folders listed, outside ``skipped`` (prefixes of absolute paths)."""

    def __init__(self, skipped):
        self.skipped = tuple(os.path.join(os.path.realpath(p), "") for p in skipped if p)
        self.files, self.dirs = set(), set()

    def wanted(self, path):
        if not isinstance(path, (str, bytes)) or isinstance(path, bytes):
            return None
        full = os.path.realpath(os.path.abspath(path))
        if full.startswith(self.skipped) or "{}__pycache__{}".format(os.sep, os.sep) in full:
            return None
        return full

    def hook(self, event, args):
        if event == "open":
            path, mode, flags = args
            writing = (isinstance(mode, str) and any(c in mode for c in "wax+")) or (
                isinstance(flags, int) and mode is None and flags & READ_FLAGS)
            full = None if writing else self.wanted(path)
            if full and os.path.isfile(full):
                self.files.add(full)
        elif event in ("os.listdir", "os.scandir"):
            full = self.wanted(args[0] if args and args[0] is not None else ".")
            if full and os.path.isdir(full):
                self.dirs.add(full)

    def record(self):
        return {"files": sorted(self.files), "dirs": sorted(self.dirs)}


class Tee(object):
    """A text stream that writes to ``stream`` and to ``copy``."""

    def __init__(self, stream, copy):
        self.stream, self.copy = stream, copy

    def write(self, text):
        self.copy.write(text)
        self.copy.flush()
        return self.stream.write(text)

    def flush(self):
        self.stream.flush()

    def __getattr__(self, name):
        return getattr(self.stream, name)


def skipped_prefixes():
    import mmlab

    return [sys.prefix, sys.base_prefix, sys.exec_prefix, os.path.dirname(os.path.abspath(mmlab.__file__)),
            "/dev", "/proc", "/sys"] + [p for p in sys.path if "site-packages" in p or "dist-packages" in p]


def write_json(path, data):
    temporary = "{}.tmp-{}".format(path, os.getpid())
    with open(temporary, "w", encoding="utf-8") as handle:
        json.dump(data, handle)
    os.replace(temporary, path)


def draw_figure(name, out, recorder):
    """NAME.svg into ``out`` (written whole, then renamed into place)."""
    from mmlab import figures

    text = figures.render(name)
    target = os.path.join(out, name + ".svg")
    temporary = "{}.tmp-{}".format(target, os.getpid())
    with open(temporary, "w", encoding="utf-8") as handle:
        handle.write(text)
    os.replace(temporary, target)
    print("mmlab figures: {} -> {}".format(name, target), file=sys.stderr)


def draw_in_child(name, out):
    """Fork a child that draws ``name`` with its own recorder and writes what it read; returns (pid, that file)."""
    part = os.path.join(out, ".{}.deps-{}.json".format(name, os.getpid()))
    sys.stdout.flush()
    sys.stderr.flush()
    child = os.fork()
    if child == 0:  # the child: draw one figure, record its inputs, leave without the parent's cleanup
        code = 0
        try:
            recorder = Recorder(skipped_prefixes())
            sys.addaudithook(recorder.hook)
            draw_figure(name, out, recorder)
            write_json(part, recorder.record())
        except BaseException:
            traceback.print_exc()
            code = 1
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    return child, part


def figures_main(names, out, deps, jobs=FIGURE_JOBS):
    """Draw ``names`` into ``out``, at most ``jobs`` children at a time; their inputs into ``deps``."""
    import importlib

    from mmlab import figures  # imported once, before the children fork

    for module in ("mmlab.scenarios.yaml_file", "mmlab.sim"):  # what drawing imports: once here, not in each child
        importlib.import_module(module)

    unknown = [n for n in names if n not in figures.names()]
    if unknown:
        print("mmlab figures: no figure {}; known: {}".format(", ".join(unknown), ", ".join(figures.names())),
              file=sys.stderr)
        return 2
    os.makedirs(out, exist_ok=True)
    recorded, failed = {}, False
    if not hasattr(os, "fork"):  # one process: each figure is given everything read so far
        shared = Recorder(skipped_prefixes())
        sys.addaudithook(shared.hook)
        for name in names:
            try:
                draw_figure(name, out, shared)
            except Exception:
                traceback.print_exc()
                failed = True
                continue
            recorded[name] = shared.record()
        write_json(deps, recorded)
        return 1 if failed else 0
    waiting, running = list(names), {}
    while waiting or running:
        while waiting and len(running) < max(1, jobs):
            name = waiting.pop(0)
            child, part = draw_in_child(name, out)
            running[child] = (name, part)
        child, status = os.wait()
        if child not in running:
            continue
        name, part = running.pop(child)
        if status != 0 or not os.path.exists(part):
            print("mmlab figures: {}: failed".format(name), file=sys.stderr)
            failed = True
            continue
        with open(part, encoding="utf-8") as handle:
            recorded[name] = json.load(handle)
        os.remove(part)
    write_json(deps, recorded)
    return 1 if failed else 0


def command_main(argv, deps, stderr_copy):
    """``mmlab.cli.main(argv)`` with its reads recorded into ``deps`` (and its standard error copied)."""
    from mmlab.cli import main

    recorder = Recorder(skipped_prefixes())
    copy = open(stderr_copy, "w", encoding="utf-8") if stderr_copy else None
    if copy:
        sys.stderr = Tee(sys.stderr, copy)
    sys.addaudithook(recorder.hook)
    try:
        code = main(argv)
    finally:
        if copy:
            sys.stderr = sys.stderr.stream
            copy.close()
    # what the command wrote is not among what it read
    write_json(deps, recorder.record())
    return code


def parse(argv):
    options = {"deps": None, "stderr_copy": None, "figures": None, "out": None}
    rest = None
    i = 0
    while i < len(argv):
        arg = argv[i]
        if arg == "--":
            rest = argv[i + 1:]
            break
        if arg in ("--deps", "--stderr-copy", "--out") and i + 1 < len(argv):
            options[arg[2:].replace("-", "_")] = argv[i + 1]
            i += 2
            continue
        if arg == "--figures":
            options["figures"] = []
            i += 1
            while i < len(argv) and not argv[i].startswith("--"):
                options["figures"].append(argv[i])
                i += 1
            continue
        raise SystemExit("traced.py: unexpected argument {}; usage: see this file's docstring".format(arg))
    if not options["deps"] or (rest is None) == (options["figures"] is None):
        raise SystemExit("traced.py: needs --deps FILE and either -- COMMAND ... or --figures NAME ... --out DIR")
    return options, rest


def main(argv):
    opts, command = parse(argv)
    if opts["figures"] is None:
        return command_main(command, opts["deps"], opts["stderr_copy"])
    if not opts["out"]:
        raise SystemExit("traced.py: --figures needs --out DIR")
    copy = open(opts["stderr_copy"], "w", encoding="utf-8") if opts["stderr_copy"] else None
    if copy:
        sys.stderr = Tee(sys.stderr, copy)
    try:
        return figures_main(opts["figures"], opts["out"], opts["deps"])
    finally:
        if copy:
            sys.stderr = sys.stderr.stream
            copy.close()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
