"""Reading a chapter's Markdown in its tests: what a page says, and its numbers as printed (chapters 11 and 12).

``ChapterText(text)`` gives a page's steps, its "Things to try" lists and their items, and its scenario widgets;
``find``, ``says`` and ``shown`` read a phrase or a number out of a page's text, any run of white space standing for
each space (the page's line breaks fall anywhere).
"""
import re

NUMBER = r"([−-]?\d+(?:\.\d+)?(?:e[−-]?\d+)?)"  # a number as a page prints it: 0.117, −1.48, 8.9e-6


def find(pattern, text):
    """re.search with every space of ``pattern`` standing for any run of white space (the page's line breaks)."""
    found = re.search(pattern.replace(" ", r"\s+"), text, re.S)
    assert found, "the page no longer says: " + pattern
    return found


def shown(value, text):
    """Whether ``text`` (a number as the page prints it: '0.117', '−1.48', '8.9e-6') is ``value`` rounded to the
    digits printed (for '8.9e-6': to 0.05e-6)."""
    text = text.replace("−", "-")
    mantissa, _, exponent = text.partition("e")
    digits = len(mantissa.split(".")[1]) if "." in mantissa else 0
    scale = 10.0 ** int(exponent) if exponent else 1.0
    return abs(value - float(text)) <= (0.5 * 10 ** -digits + 1e-9) * scale


def says(phrase, text):
    """Whether ``text`` contains ``phrase``, any run of white space standing for each of its spaces."""
    return re.search(r"\s+".join(re.escape(word) for word in phrase.split(" ")), text) is not None


def item(text, control, nth=1):
    """The ``nth`` "Things to try" item of ``text`` that begins with ``- **control**``."""
    start = -1
    for _ in range(nth):
        start = text.index("- **" + control + "**", start + 1)
    end = text.find("\n- **", start + 3)
    return text[start:] if end < 0 else text[start:end]


class ChapterText(object):
    """One chapter's Markdown source, read as its tests need it."""

    def __init__(self, text):
        self.text = text

    def step(self, heading):
        """The text of the step ``## heading`` (to the next ## heading)."""
        start = self.text.index("## " + heading + "\n")
        end = self.text.find("\n## ", start + 3)
        return self.text[start:] if end < 0 else self.text[start:end]

    def things_to_try(self, widget_id):
        """The "Things to try" list after the widget ``widget_id`` (to the next ## heading or widget)."""
        text = self.text
        start = text.index("id: " + widget_id + "\n")
        start = text.index("Things to try", start)
        end = min(i for i in (text.find("\n## ", start), text.find("```widget", start), len(text)) if i >= 0)
        return text[start:end]

    def widgets(self):
        """The page's scenario widgets: {id: {"scenario", "views", "controls"}}."""
        out = {}
        for block in re.findall(r"```widget\n(.*?)```", self.text, re.S):
            fields = dict(re.findall(r"^(\w+): (.*)$", block, re.M))
            if fields["type"] == "scenario":
                out[fields["id"]] = {"scenario": fields["scenario"],
                                     "views": [v.strip() for v in fields["views"].strip("[]").split(",")],
                                     "controls": [v.strip() for v in fields["controls"].strip("[]").split(",")]}
        return out
