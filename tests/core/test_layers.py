"""The Python core's structure holds: the import-linter contracts of py_core/pyproject.toml (layers,
the file format below the model, physics-free views, the fenced kernel) and no import cycles."""
import os
import subprocess
import sys

import grimp

from conftest import ROOT

LINT_IMPORTS = os.path.join(os.path.dirname(sys.executable), "lint-imports")


def test_the_import_contracts_are_kept():
    done = subprocess.run([LINT_IMPORTS, "--no-cache"], cwd=str(ROOT / "py_core"), capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert "0 broken" in done.stdout


def test_no_module_of_mmlab_imports_itself_through_others():
    graph = grimp.build_graph("mmlab")
    cycles = []
    for module in sorted(graph.modules):
        for imported in sorted(graph.find_modules_directly_imported_by(module)):
            back = graph.find_shortest_chain(importer=imported, imported=module)
            if back:
                cycles.append(" -> ".join((module,) + tuple(back)))
    assert not cycles, "\n".join(cycles)


def test_every_kind_has_a_module_named_after_it_in_each_layer():
    """scenarios/K.py (SCHEMA, cross_checks), sim/K.py (run, preflight), viz/K.py (payload), for every kind."""
    from mmlab.scenarios import registry as formats
    from mmlab.sim import registry as runs
    from mmlab.viz import registry as views

    assert sorted(formats.KINDS) == sorted(runs.KINDS) == sorted(views.KINDS)
    for kind in formats.KINDS:
        assert formats.KINDS[kind].__name__ == "mmlab.scenarios." + kind
        assert callable(formats.KINDS[kind].cross_checks) and formats.KINDS[kind].SCHEMA
        assert runs.kind_module(kind).__name__ == "mmlab.sim." + kind
        assert callable(runs.kind_module(kind).run) and callable(runs.kind_module(kind).preflight)
        assert views.kind_module(kind).__name__ == "mmlab.viz." + kind and callable(views.payload_builder(kind))
