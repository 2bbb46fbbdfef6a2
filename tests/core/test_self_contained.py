"""The project stands on its own: pages, docstrings, scenarios, exercises and browser code cite the
lab's own sources chapter (pages/90-sources.md), never the developers' digests or design notes
outside the project, and every ``sources.html#anchor`` they cite exists there."""
import re

from conftest import ROOT

OUTSIDE = re.compile(r"seed_(thesis|papers)\w*|DESIGN\.md|shared/reference|(?<![.\w])digest\b(?!\()|\breading R\d\b|"
                     r"\b(decision|decisions|gap) G\d+\b")
CITATION = re.compile(r"sources\.html#([A-Za-z0-9_-]+)")
SOURCES = ROOT / "pages" / "90-sources.md"


def _files():
    patterns = [("pages", "*.md"), ("py_core/mmlab", "**/*.py"), ("exercises", "**/*.py"), ("exercises", "**/*.md"),
                ("scenarios", "*.yaml"), ("lab", "**/*.js"), ("lab", "**/*.mjs"), ("tests", "**/*.py"),
                ("tests", "**/*.mjs"), (".", "README.md")]
    for folder, pattern in patterns:
        for path in sorted((ROOT / folder).glob(pattern)):
            if "__pycache__" not in path.parts and path.name != "test_self_contained.py":
                yield path


def _slug(title):
    """A step's id from its '## ' title, as the site builder makes it (lab/build/markdown.mjs, slugify)."""
    title = re.sub(r"\$[^$]*\$", "", re.sub(r"<[^>]+>", "", title.lower()))
    return re.sub(r"[^a-z0-9]+", "-", title).strip("-") or "step"


def _anchors():
    """The explicit {#id} anchors of the chapter's entries, and its steps' ids."""
    text = SOURCES.read_text(encoding="utf-8")
    steps = {_slug(line[3:]) for line in text.splitlines() if line.startswith("## ")}
    return set(re.findall(r"\{#([A-Za-z0-9_-]+)\}", text)) | set(re.findall(r'id="([A-Za-z0-9_-]+)"', text)) | steps


def test_nothing_cites_documents_outside_the_project():
    found = []
    for path in _files():
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            match = OUTSIDE.search(line)
            if match:
                found.append("{}:{}: {}".format(path.relative_to(ROOT), number, match.group(0)))
    assert not found, "cite the sources chapter (sources.html#...) instead:\n" + "\n".join(found[:40])


def test_every_cited_anchor_of_the_sources_chapter_exists():
    anchors = _anchors()
    assert len(anchors) > 40  # the chapter's entries (a broken anchor syntax would empty this)
    missing = []
    for path in _files():
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            missing += ["{}:{}: #{}".format(path.relative_to(ROOT), number, name)
                        for name in CITATION.findall(line) if name not in anchors]
    assert not missing, "\n".join(missing[:40])
