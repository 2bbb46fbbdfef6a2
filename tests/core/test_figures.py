"""The chapters' figures: each one draws, as well-formed SVG with a title and a description (what a
screen reader says), the same every time, with no non-finite coordinates; and every figure a page
shows is one the core draws (the site build draws them, none is committed)."""
import re
import subprocess
import xml.etree.ElementTree as ElementTree

import pytest

from mmlab import figures

from conftest import ROOT

SVG = "{http://www.w3.org/2000/svg}"


@pytest.mark.parametrize("name", figures.names())
def test_each_figure_is_accessible_svg_and_the_same_every_time(name):
    text = figures.render(name)
    root = ElementTree.fromstring(text)
    assert root.tag == SVG + "svg" and root.get("role") == "img" and root.get("viewBox")
    assert float(root.get("width")) > 100 and float(root.get("height")) > 50
    title, desc = root.find(SVG + "title"), root.find(SVG + "desc")
    assert title is not None and title.text.strip() and desc is not None and len(desc.text.strip()) > 40
    assert not re.search(r"\b(nan|inf)\b", text, re.IGNORECASE)
    assert len(list(root)) > 5  # it draws something
    assert figures.render(name) == text


def test_every_figure_on_a_page_is_drawn_by_the_core_and_none_is_committed():
    shown = set()
    for page in sorted((ROOT / "pages").glob("*.md")):
        shown |= set(re.findall(r"^figure:\s*(\S+)\s*$", page.read_text(encoding="utf-8"), re.MULTILINE))
    assert shown and shown <= set(figures.names()), sorted(shown - set(figures.names()))
    tracked = subprocess.run(["git", "ls-files", "*.svg"], cwd=str(ROOT), capture_output=True, text=True).stdout.split()
    assert tracked == ["static/favicon.svg"], tracked


def test_an_unknown_figure_is_refused_with_the_known_names():
    with pytest.raises(ValueError, match="no figure 'nope'; known: .*base-from-above"):
        figures.render("nope")


def test_every_module_of_figures_defines_a_figure():
    before = set(figures.names())
    for module in figures.chapter_modules():
        defined = [name for name, function in figures.registry.FIGURES.items()
                   if function.__module__ == "mmlab.figures." + module]
        assert defined, "mmlab.figures.{} defines no figure".format(module)
    assert before == set(figures.registry.FIGURES)

