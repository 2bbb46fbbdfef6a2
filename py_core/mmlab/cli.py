"""Command line: ``python -m mmlab COMMAND``.

  run SCENARIO.yaml [--set path=value ...] [--out trace.json]
      simulate a scenario; prints the metrics, writes the trace as JSON.
  validate FILE ...
      check scenario files; one line per problem (file: field: value: what is allowed).
  schema [--out FILE]
      print or write the JSON Schema of scenario files.
  bake SCENARIO.yaml [--control path ...] --out payload.json
      the data a page widget shows before Python loads in the browser.
  bake-batch REQUESTS.json|-
      bake for each request of a JSON list ({"scenario", "out", "controls", "views", "label"}), in one process.
  grade EXERCISE SUBMISSION.py [--hidden DIR] [--json results.json] [--sandbox namespaces|filters]
      run an exercise's checks on a submission (in a sandboxed process); Gradescope results.
  grade-all SUBMISSIONS_DIR [--hidden DIR] [--jobs N] --json results.json
      grade SUBMISSIONS_DIR/STUDENT/EXERCISE.py for every student and exercise.
  exercises [--json FILE]
      list the exercises (or write what the pages need of them).
  figures [NAME ...] --out DIR | --list
      draw the chapters' figures as SVG files (the site build does).
  results SPEC.json --out table.json
      measure a results chapter's table of runs.
  claims --out claims.json
      measure the thesis's claims C1-C22 against the lab's tests, with a verdict each (the results chapter).
  view SCENARIO.yaml [--port N] [--host H] [--control PATH ...]
      a live local viewer (viser): the 3D scene, a timeline, a control per field; a change re-runs the scenario.
  record SCENARIO.yaml [--set path=value ...] --out run.viser
      the run as a viser recording, which viser's own client plays offline.

Exit codes: 0 success (for grade and grade-all: grading completed, whatever the scores),
2 a scenario, an exercise (or the command line) is invalid,
1 the grader cannot run (the sandbox cannot be made, a file is missing) or an unexpected internal
error (reported in one line, never a traceback), 128 + N: signal N stopped grading (the results so
far are written).
"""
from __future__ import annotations

import argparse
import json
import os
import sys

from .grading.exercise import ExerciseError
from .scenarios.load import ScenarioError, load_file, parse_override
from .scenarios.registry import export_json_schema

EXIT_INVALID = 2


def _parser():
    parser = argparse.ArgumentParser(prog="mmlab", description="Mobile Manipulator Lab core")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    commands.required = True

    run = commands.add_parser("run", help="simulate a scenario")
    run.add_argument("scenario", help="a scenario YAML file")
    run.add_argument("--set", dest="overrides", action="append", default=[], metavar="PATH=VALUE",
                     help="override a field, e.g. --set controller.gains.K1=3 (repeatable)")
    run.add_argument("--out", help="write the trace (time series, metrics, status) to this JSON file")
    run.add_argument("--save-cmac", metavar="FILE", help="write the CMAC's final configuration and weights "
                                                          "to this .npz file (runs with a CMAC feed-forward)")

    view = commands.add_parser("view", help="a live local viewer of a scenario (viser)")
    view.add_argument("scenario", help="a scenario YAML file")
    view.add_argument("--port", type=int, default=8080, help="the port to serve on (default 8080)")
    view.add_argument("--host", default="127.0.0.1", help="the address to serve on (default 127.0.0.1: this "
                                                           "machine only)")
    view.add_argument("--control", dest="controls", action="append", default=[], metavar="PATH",
                      help="a field to control (repeatable; default: every scalar number field of the file)")

    record = commands.add_parser("record", help="write a scenario's run as a viser recording")
    record.add_argument("scenario", help="a scenario YAML file")
    record.add_argument("--set", dest="overrides", action="append", default=[], metavar="PATH=VALUE",
                        help="override a field, as for run (repeatable)")
    record.add_argument("--out", required=True, help="the .viser file to write")

    validate = commands.add_parser("validate", help="check scenario files")
    validate.add_argument("files", nargs="+", help="scenario YAML files")

    schema = commands.add_parser("schema", help="the JSON Schema of scenario files")
    schema.add_argument("--out", help="write it here instead of printing it")

    bake = commands.add_parser("bake", help="precompute a page widget's data")
    bake.add_argument("scenario")
    bake.add_argument("--control", action="append", default=[], metavar="PATH",
                      help="a field exposed as a page control (repeatable)")
    bake.add_argument("--view", action="append", default=[], metavar="NAME",
                      help="a view to show, in order (repeatable; default: the kind's own views)")
    bake.add_argument("--out", required=True)
    bake_batch = commands.add_parser("bake-batch", help="precompute many widgets' data in one process")
    bake_batch.add_argument("requests", help='a JSON file (or - for standard input): a list of {"scenario", "out", '
                                             '"controls", "views", "label"}, each as bake takes it')

    quote = commands.add_parser("quote", help="scenario values quoted in the chapters' prose")
    quote.add_argument("references", help="a JSON file: a list of quotes, each \"file.dotted.path\"")
    quote.add_argument("--out", help="write the texts as a JSON list here (default: standard output)")
    quote.add_argument("--scenarios", default=None, help="the scenario folder (default: the lab's scenarios/)")
    figures = commands.add_parser("figures", help="draw the chapters' figures as SVG files")
    figures.add_argument("names", nargs="*", metavar="NAME", help="figures to draw (default: all; --list names them)")
    figures.add_argument("--out", metavar="DIR", help="write NAME.svg for each into this folder")
    figures.add_argument("--list", action="store_true", help="print the figures' names and stop")

    results = commands.add_parser("results", help="measure a table of runs (the results chapter)")
    results.add_argument("spec", help='a JSON file: {"runs": [{"label", "scenario", "set"}], "metrics": [...]}')
    results.add_argument("--scenarios", default="scenarios", help="where the scenario files are")
    results.add_argument("--out", required=True)

    claims = commands.add_parser("claims", help="measure the thesis's claims (C1-C22) and give each a verdict")
    claims.add_argument("--scenarios", default="scenarios", help="where the scenario files are")
    claims.add_argument("--out", required=True, help='write {"claims": [{label, thesis, test, scope, measured, '
                                                     'verdict, note}]} here')

    limits = argparse.ArgumentParser(add_help=False)
    limits.add_argument("--hidden", metavar="DIR", help="hidden checks: DIR/EXERCISE/checks.py (CI only)")
    limits.add_argument("--exercises", metavar="DIR", help="the exercises folder (default: the lab's exercises/)")
    limits.add_argument("--memory-mb", type=int, default=1024, help="memory limit of a submission [MiB] (1024)")
    limits.add_argument("--load-time", type=float, default=10.0,
                        help="time a submission may take to load [s] (10); each check has its own limit")
    limits.add_argument("--sandbox", choices=("namespaces", "filters"), default="namespaces",
                        help="namespaces (default): each submission in bubblewrap's namespaces, with Landlock and "
                             "seccomp inside; filters: without namespaces, where they cannot be made (weaker; "
                             "every results file says so)")
    grade = commands.add_parser("grade", parents=[limits], help="grade one submission file")
    grade.add_argument("exercise", help="an exercise name (a folder of exercises/) or an exercise folder")
    grade.add_argument("submission", help="the student's .py file")
    grade.add_argument("--json", metavar="FILE", help="write Gradescope's results.json here")
    grade_all = commands.add_parser("grade-all", parents=[limits], help="grade a folder of submissions")
    grade_all.add_argument("submissions", help="SUBMISSIONS_DIR/STUDENT/EXERCISE.py")
    grade_all.add_argument("--json", metavar="FILE", required=True, help="write the combined results here")
    grade_all.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                           help="submissions graded at once, each in its own process (default: the number of CPUs)")
    exercises = commands.add_parser("exercises", help="list the exercises")
    exercises.add_argument("--exercises", metavar="DIR", help="the exercises folder (default: the lab's exercises/)")
    exercises.add_argument("--json", metavar="FILE", help="write the pages' data (statement, starter, checks)")
    return parser


def _overrides(texts):
    overrides = {}
    for text in texts:
        path, value = parse_override(text)
        overrides[path] = value
    return overrides


def _report(error):
    for problem in error.problems:
        print(problem.format(error.source), file=sys.stderr)


def _warn(scenario, warnings):
    for warning in warnings:
        print("warning: " + warning.format(scenario.source), file=sys.stderr)


def _write_json(path, data):
    with open(path, "w", encoding="utf-8") as handle:
        json.dump(data, handle, allow_nan=False, separators=(",", ":"))


def cmd_run(args):
    from .sim.registry import SIMULATED, run

    scenario = load_file(args.scenario, _overrides(args.overrides))
    trace = run(scenario)
    _warn(scenario, trace.warnings)
    if scenario.kind not in SIMULATED:
        values = trace.metrics
        print("{}: {}".format(scenario.source, scenario.values["title"]))
        for key in sorted(values):
            print("  {:<26} {}".format(key, values[key]))
        if args.out:
            _write_json(args.out, {"scenario": {"source": scenario.source, "kind": scenario.kind,
                                                "overrides": scenario.overrides}, "metrics": values})
        return 0
    metrics = trace.metrics
    print("{}: {}".format(scenario.source, scenario.values["title"]))
    for key in sorted(metrics):
        print("  {:<22} {}".format(key, metrics[key]))
    if trace.status["diverged"]:
        print("  diverged at t = {:.4g} s: {}".format(trace.status["diverged_at"], trace.status["reason"]))
    if args.out:
        series, units = trace.flat_columns()
        _write_json(args.out, {"scenario": {"source": scenario.source, "title": scenario.values["title"],
                                            "kind": scenario.kind, "overrides": scenario.overrides},
                               "metrics": metrics, "status": trace.status, "series": series, "units": units})
        print("trace written to {}".format(args.out))
    if args.save_cmac:
        cmac = trace.cmac
        if cmac is None:
            raise ValueError("--save-cmac: this run has no CMAC (its feed-forward is not cmac)")
        cmac.save(args.save_cmac)
        print("CMAC weights written to {} (load them with mmlab.control.cmac.Cmac.load)".format(args.save_cmac))
    return 0


def cmd_validate(args):
    """Every file is reported, whatever happens to another: 2 if any is invalid, else 1 if one hit a bug."""
    from .scenarios.limits import cut, one_line
    from .sim import preflight

    invalid = internal = False
    for name in args.files:
        try:
            scenario = load_file(name)
            warnings = preflight(scenario)
        except ScenarioError as error:
            _report(error)
            invalid = True
            continue
        except Exception as error:  # a bug: say so for this file, and go on with the others
            print("mmlab validate: {}: internal error: {}: {}".format(one_line(name), type(error).__name__,
                                                                      one_line(cut(str(error), 200))), file=sys.stderr)
            internal = True
            continue
        _warn(scenario, warnings)
        print("{}: valid {} scenario".format(one_line(name), scenario.kind))
    return EXIT_INVALID if invalid else 1 if internal else 0


def cmd_schema(args):
    text = json.dumps(export_json_schema(), indent=2)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as handle:
            handle.write(text + "\n")
    else:
        print(text)
    return 0


def cmd_bake(args):
    from .worker import widget_payload

    scenario = load_file(args.scenario)
    ranges = getattr(args, "ranges", None)  # bake-batch's requests carry their widget's teaching ranges
    payload = widget_payload(scenario, args.control, args.view or None, ranges=ranges,
                             labels_html=getattr(args, "labels_html", None))  # and its typeset labels
    for warning in payload["scenario"]["warnings"]:
        print("warning: {}: {}: {}".format(scenario.source, warning["path"], warning["message"]), file=sys.stderr)
    payload["request"] = {"scenario": scenario.raw, "source": scenario.source, "controls": args.control,
                          "views": payload["view_order"], "ranges": ranges or {}}
    _write_json(args.out, payload)
    return 0


def cmd_bake_batch(args):
    """``bake`` for each request of a JSON list, in this one process (the site build's widgets).

    A request is {"scenario": FILE, "out": FILE, "controls": [PATH, ...], "views": [NAME, ...],
    "ranges": {PATH: [LOW, HIGH] or [LOW, HIGH, STEP], ...}, "labels_html": {TEX: HTML, ...}, "label": TEXT};
    all but scenario and out may be left out (labels_html: the build's KaTeX of the controls' TeX labels).  One line per widget goes to stderr.  Every request's teaching ranges are checked before the first
    bake (:func:`mmlab.worker.control_specs`): a bad one stops the batch at once with exit code 2, naming the
    request's label (the build's page and widget) and the control.  The first request that fails stops the batch,
    with bake's exit code.
    """
    import time

    try:
        if args.requests == "-":
            requests = json.load(sys.stdin)
        else:
            with open(args.requests, encoding="utf-8") as handle:
                requests = json.load(handle)
    except ValueError as error:
        print("mmlab bake-batch: {}: not JSON: {}".format(args.requests, error), file=sys.stderr)
        return EXIT_INVALID
    fields = {"scenario": "text", "out": "text", "controls": "a list of text", "views": "a list of text",
              "ranges": "a mapping", "labels_html": "a mapping", "label": "text"}

    def problem(number, request):
        if not isinstance(request, dict):
            return "request {}: not a mapping".format(number)
        for key in ("scenario", "out"):
            if key not in request:
                return 'request {}: needs "{}"'.format(number, key)
        for key, value in request.items():
            if key not in fields:
                return 'request {}: unknown field "{}"; allowed: {}'.format(number, key, ", ".join(fields))
            ok = isinstance(value, str) if fields[key] == "text" else isinstance(value, dict) \
                if fields[key] == "a mapping" else (isinstance(value, list) and all(isinstance(v, str) for v in value))
            if not ok:
                return 'request {}: "{}" must be {}'.format(number, key, fields[key])
        return None

    problems = ["the requests must be a JSON list"] if not isinstance(requests, list) else [
        p for p in (problem(i + 1, r) for i, r in enumerate(requests)) if p]
    if problems:
        print("mmlab bake-batch: {}: {}".format(args.requests, problems[0]), file=sys.stderr)
        return EXIT_INVALID
    from .worker import ControlRangeError, control_specs

    for index, request in enumerate(requests):  # the teaching ranges first: a mistake there costs no bake
        if not request.get("ranges"):
            continue
        label = request.get("label") or request["scenario"]
        try:
            scenario = load_file(request["scenario"])
        except ScenarioError:
            continue  # its bake reports the scenario's problems
        try:
            control_specs(scenario, list(request.get("controls", [])), request["ranges"])
        except ControlRangeError as error:
            print("mmlab bake-batch: {}: {}".format(label, error), file=sys.stderr)
            return EXIT_INVALID
    for index, request in enumerate(requests):
        label = request.get("label") or "{} -> {}".format(request["scenario"], request["out"])
        started = time.perf_counter()
        bake = argparse.Namespace(scenario=request["scenario"], out=request["out"],
                                  control=list(request.get("controls", [])), view=list(request.get("views", [])),
                                  ranges=request.get("ranges") or None, labels_html=request.get("labels_html"))
        try:
            cmd_bake(bake)
        except Exception:
            print("mmlab bake-batch: [{}/{}] {}: failed".format(index + 1, len(requests), label), file=sys.stderr)
            raise
        print("mmlab bake-batch: [{}/{}] {} ({:.0f} ms)".format(
            index + 1, len(requests), label, 1000 * (time.perf_counter() - started)), file=sys.stderr)
    return 0


def cmd_quote(args):
    """Each quote's text (mmlab.viz.quote) as a JSON list of {"text"} or {"error"}; exit 2 if any has an error (each
    also on standard error)."""
    from .viz.quote import QuoteError, quote

    folder = args.scenarios or os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))), "scenarios")
    with open(args.references, encoding="utf-8") as handle:
        references = json.load(handle)
    if not isinstance(references, list) or not all(isinstance(r, str) for r in references):
        raise ValueError("{}: expected a JSON list of quotes (strings)".format(args.references))
    out, failed = [], False
    for reference in references:
        try:
            out.append({"text": quote(folder, reference.strip())})
        except (QuoteError, ScenarioError) as error:
            out.append({"error": str(error)})
            print("mmlab quote: {}".format(error), file=sys.stderr)
            failed = True
    if args.out:
        _write_json(args.out, out)
    else:
        print(json.dumps(out))
    return EXIT_INVALID if failed else 0


def cmd_figures(args):
    from . import figures

    if args.list:
        for name in figures.names():
            print(name)
        return 0
    if not args.out:
        raise ValueError("--out DIR: where to write the figures (or --list to name them)")
    names = args.names or figures.names()
    unknown = [name for name in names if name not in figures.names()]
    if unknown:
        print("mmlab figures: no figure {}; known: {}".format(", ".join(unknown), ", ".join(figures.names())),
              file=sys.stderr)
        return EXIT_INVALID
    os.makedirs(args.out, exist_ok=True)
    for name in names:
        path = os.path.join(args.out, name + ".svg")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(figures.render(name))
        print("mmlab figures: {} -> {}".format(name, path), file=sys.stderr)
    return 0


def measure_results(spec, scenarios_dir):
    """A results chapter's table: every run of ``spec`` (label, scenario file, overrides) run, then formatted."""
    from .sim import run
    from .viz.results import check_spec, results_table

    check_spec(spec)  # before any run
    traces = [run(load_file(os.path.join(scenarios_dir, entry["scenario"]), entry.get("set") or {}))
              for entry in spec["runs"]]
    return results_table(spec, traces)


def cmd_results(args):
    with open(args.spec, encoding="utf-8") as handle:
        spec = json.load(handle)
    _write_json(args.out, measure_results(spec, args.scenarios))
    return 0


def cmd_claims(args):
    """Every claim measured, one line per claim on stderr; the table written as JSON."""
    from . import claims

    def progress(index, total, row, seconds):
        print("mmlab claims: [{}/{}] {}: {} ({:.0f} ms)".format(index, total, row["label"], row["verdict"],
                                                                1000 * seconds), file=sys.stderr)

    _write_json(args.out, claims.table(args.scenarios, progress))
    return 0


def _limits(args):
    from .grading.isolation import Confinement
    from .grading.sandbox import Limits

    if args.memory_mb < 64:
        raise ValueError("--memory-mb: at least 64 MiB (Python and NumPy need about 40), got {}".format(args.memory_mb))
    if not 0 < args.load_time <= 600:
        raise ValueError("--load-time: in (0, 600] s, got {}".format(args.load_time))
    if args.hidden and not os.path.isdir(args.hidden):
        raise ValueError("--hidden {}: not a folder (it holds HIDDEN/EXERCISE/checks.py)".format(args.hidden))
    return Limits(load_time=args.load_time, memory_mb=args.memory_mb), Confinement(args.sandbox)


def _write_json_atomically(path, data):
    """Replace ``path`` in one step: a reader (or a grader killed mid-write) never sees half a file."""
    folder = os.path.dirname(os.path.abspath(path))
    temporary = os.path.join(folder, ".{}.{}.tmp".format(os.path.basename(path), os.getpid()))
    try:
        with open(temporary, "w", encoding="utf-8") as handle:
            json.dump(data, handle, allow_nan=False, separators=(",", ":"))
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


def _safe(text):
    from .grading.text import printable

    return printable(text)


def _print_results(record):
    for test in record["tests"]:
        mark = "PASS" if test["status"] == "passed" else "FAIL"
        print("  {} {:>4g}/{:<4g} {}".format(mark, test["score"], test["max_score"], _safe(test["name"])))
        if test["status"] != "passed":
            for line in _safe(test["output"]).splitlines()[:12]:
                print("             " + line)


class _Stopped(object):
    """Signals that end grading: every child is killed, the results so far are written, then exit."""

    SIGNALS = ("SIGTERM", "SIGHUP", "SIGINT")

    def __enter__(self):
        import signal
        from .grading import isolation

        self.number, self.previous = None, {}

        def handler(number, frame):
            if self.number is None:
                self.number = number
                isolation.stop_all(signal.Signals(number).name)
        for name in self.SIGNALS:
            number = getattr(signal, name)
            self.previous[number] = signal.signal(number, handler)
        return self

    def __exit__(self, *exc):
        import signal

        for number, previous in self.previous.items():
            signal.signal(number, previous)
        return False

    def exit_code(self, code):
        """128 + the signal's number when one stopped grading (as a shell reports it), else ``code``."""
        return 128 + self.number if self.number is not None else code


def _sandbox_note(confinement):
    if confinement.namespaces:
        return None
    return ("WARNING: graded with --sandbox filters: no namespaces; the kernel's Landlock and seccomp filters "
            "confine each submission, but it shares the grader's process list and network (see README)")


def _unavailable(args, error):
    """The sandbox cannot be made: say so, write a results file that says so, exit 1."""
    message = ("the namespace sandbox cannot be made here: {}. Install bubblewrap (apt-get install bubblewrap) "
               "where user namespaces are allowed, or grade anyway with --sandbox filters (weaker: see "
               "README, 'What the sandbox guarantees')".format(error))
    if getattr(args, "json", None):
        _write_json_atomically(args.json, {"score": 0.0, "output": "NOT GRADED: " + message, "output_format": "text",
                                           "tests": [], "complete": False})
    print("mmlab {}: {}".format(args.command, message), file=sys.stderr)
    return 1


def cmd_grade(args):
    from .grading.exercise import load_exercise
    from .grading.grade import grade_file
    from .grading.isolation import SandboxUnavailable

    limits, confinement = _limits(args)
    exercise = load_exercise(args.exercise, args.exercises, args.hidden)
    if not os.path.isfile(args.submission):
        raise ValueError("{}: no such submission file".format(args.submission))
    write = (lambda record: _write_json_atomically(args.json, record)) if args.json else None
    with _Stopped() as stopped:
        try:
            record = grade_file(exercise, args.submission, limits, confinement, write)
        except SandboxUnavailable as error:
            return _unavailable(args, error)
    print("{} ({}): {:g}/{:g} points".format(exercise.title, _safe(args.submission), record["score"],
                                            record["max_score"]))
    _print_results(record)
    note = _sandbox_note(confinement)
    if note:
        print(note, file=sys.stderr)
    if args.json:
        print("results written to {}".format(args.json))
    if not record["complete"]:
        print("mmlab grade: stopped before the end; the results so far are written", file=sys.stderr)
    return stopped.exit_code(0)


def cmd_grade_all(args):
    from .grading.grade import grade_folder
    from .grading.isolation import SandboxUnavailable

    limits, confinement = _limits(args)

    def progress(done, total, record):
        print("[{}/{}] {}: {:g}/{:g} points ({:.2f} s)".format(done, total, _safe(record["file"]), record["score"],
                                                               record["max_score"], record["execution_time"]),
              file=sys.stderr)

    def write(combined):
        _write_json_atomically(args.json, combined)

    with _Stopped() as stopped:
        try:
            combined = grade_folder(args.submissions, args.exercises, args.hidden, limits, progress, args.jobs,
                                    confinement, write)
        except SandboxUnavailable as error:
            return _unavailable(args, error)
    for name in combined["ignored"]:
        print("ignored: {} (not STUDENT/EXERCISE.py with a known exercise)".format(_safe(name)), file=sys.stderr)
    for student, total in sorted(combined["students"].items()):
        print("{}: {:g}/{:g} points over {} exercise(s)".format(_safe(student), total["score"], total["max_score"],
                                                              total["exercises"]))
    note = _sandbox_note(confinement)
    if note:
        print(note, file=sys.stderr)
    print("{} submission(s) graded in {:.1f} s; results written to {}".format(
        len(combined["submissions"]), combined["execution_time"], args.json))
    if not combined["complete"]:
        print("mmlab grade-all: stopped before the end; {} submission(s) not graded".format(
            len(combined["not_graded"])), file=sys.stderr)
    return stopped.exit_code(0)


def cmd_exercises(args):
    from .grading.exercise import list_exercises, load_exercise

    exercises = [load_exercise(name, args.exercises) for name in list_exercises(args.exercises)]
    if args.json:
        data = {e.name: dict(e.page_data(), statement=e.statement) for e in exercises}
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(data, handle, indent=1)
    for e in exercises:
        print("{:<24} {} ({} checks, {:g} points)".format(e.name, e.title, len(e.checks),
                                                         sum(c.points for c in e.checks)))
    return 0


def cmd_view(args):
    from .viewer import Viewer

    if not 0 < args.port < 65536:
        raise ValueError("--port {}: a port is 1 to 65535".format(args.port))
    viewer = Viewer(args.scenario, host=args.host, port=args.port, controls=args.controls or None,
                    say=lambda text: print(text, flush=True))
    viewer.serve_forever()
    return 0


def cmd_record(args):
    from .viewer import record

    record(args.scenario, args.out, _overrides(args.overrides))
    return 0


COMMANDS = {"run": cmd_run, "view": cmd_view, "record": cmd_record, "validate": cmd_validate, "schema": cmd_schema, "bake": cmd_bake,
            "bake-batch": cmd_bake_batch, "results": cmd_results, "claims": cmd_claims, "figures": cmd_figures,
            "quote": cmd_quote,
            "grade": cmd_grade, "grade-all": cmd_grade_all, "exercises": cmd_exercises}


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        return COMMANDS[args.command](args)
    except ScenarioError as error:
        _report(error)
        return EXIT_INVALID
    except ExerciseError as error:
        print("mmlab {}: {}".format(args.command, error), file=sys.stderr)
        return EXIT_INVALID
    except (OSError, ValueError) as error:
        print("mmlab {}: {}".format(args.command, error), file=sys.stderr)
        return 1
    except Exception as error:  # one line, never a traceback
        print("mmlab {}: internal error: {}: {}".format(args.command, type(error).__name__, error),
              file=sys.stderr)
        return 1
