"""Command line: ``python -m mmlab COMMAND``.

  run SCENARIO.yaml [--set path=value ...] [--out trace.json]
      simulate a scenario; prints the metrics, writes the trace as JSON.
  validate FILE ...
      check scenario files; one line per problem (file: field: value: what is allowed).
  schema [--out FILE]
      print or write the JSON Schema of scenario files.
  bake SCENARIO.yaml [--control path ...] --out payload.json
      the data a page widget shows before Python loads in the browser.

Exit codes: 0 success, 2 a scenario (or the command line) is invalid,
1 an unexpected internal error (reported in one line, never a traceback).
"""
from __future__ import annotations

import argparse
import json
import sys

from .scenarios.load import ScenarioError, load_file, parse_override
from .scenarios.schema import export_json_schema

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

    results = commands.add_parser("results", help="measure a table of runs (the results chapter)")
    results.add_argument("spec", help='a JSON file: {"runs": [{"label", "scenario", "set"}], "metrics": [...]}')
    results.add_argument("--scenarios", default="scenarios", help="where the scenario files are")
    results.add_argument("--out", required=True)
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


def _warn(scenario):
    for warning in scenario.warnings:
        print("warning: " + warning.format(scenario.source), file=sys.stderr)


def _write_json(path, data):
    with open(path, "w", encoding="utf-8") as handle:
        json.dump(data, handle, allow_nan=False, separators=(",", ":"))


def cmd_run(args):
    from .sim.runner import SIMULATED, run

    scenario = load_file(args.scenario, _overrides(args.overrides))
    _warn(scenario)
    if scenario.kind not in SIMULATED:
        from .viz.payloads import PAYLOADS

        values = PAYLOADS[scenario.kind](scenario)["metrics"]
        print("{}: {}".format(scenario.source, scenario.values["title"]))
        for key in sorted(values):
            print("  {:<26} {}".format(key, values[key]))
        if args.out:
            _write_json(args.out, {"scenario": {"source": scenario.source, "kind": scenario.kind,
                                                "overrides": scenario.overrides}, "metrics": values})
        return 0
    trace = run(scenario)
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
        cmac = getattr(trace, "cmac", None)
        if cmac is None:
            raise ValueError("--save-cmac: this run has no CMAC (its feed-forward is not cmac)")
        cmac.save(args.save_cmac)
        print("CMAC weights written to {} (load them with mmlab.control.cmac.Cmac.load)".format(args.save_cmac))
    return 0


def cmd_validate(args):
    status = 0
    for name in args.files:
        try:
            scenario = load_file(name)
        except ScenarioError as error:
            _report(error)
            status = EXIT_INVALID
            continue
        _warn(scenario)
        print("{}: valid {} scenario".format(name, scenario.kind))
    return status


def cmd_schema(args):
    text = json.dumps(export_json_schema(), indent=2)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as handle:
            handle.write(text + "\n")
    else:
        print(text)
    return 0


def cmd_bake(args):
    from .viz.page import widget_payload

    scenario = load_file(args.scenario)
    _warn(scenario)
    payload = widget_payload(scenario, args.control, args.view or None)
    payload["request"] = {"scenario": scenario.raw, "source": scenario.source, "controls": args.control,
                          "views": payload["view_order"]}
    _write_json(args.out, payload)
    return 0


def cmd_results(args):
    from .viz.results import results_table

    with open(args.spec, encoding="utf-8") as handle:
        spec = json.load(handle)
    _write_json(args.out, results_table(spec, args.scenarios))
    return 0


COMMANDS = {"run": cmd_run, "validate": cmd_validate, "schema": cmd_schema, "bake": cmd_bake,
            "results": cmd_results}


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        return COMMANDS[args.command](args)
    except ScenarioError as error:
        _report(error)
        return EXIT_INVALID
    except (OSError, ValueError) as error:
        print("mmlab {}: {}".format(args.command, error), file=sys.stderr)
        return 1
    except Exception as error:  # one line, never a traceback
        print("mmlab {}: internal error: {}: {}".format(args.command, type(error).__name__, error),
              file=sys.stderr)
        return 1
