"""A small SVG writer for the chapters' figures: shapes in a drawing's own units (metres, say),
mapped to a fixed-size picture with y pointing up, text that stays upright, and the accessible
title and description every figure carries.  It draws what it is given; it computes no physics.

    >>> drawing = Drawing((-1.0, -1.0, 1.0, 1.0), width=200, title="A unit circle", description="A circle.")
    >>> drawing.circle((0.0, 0.0), 1.0)
    >>> svg = drawing.svg()
    >>> svg.startswith("<svg") and "<title>A unit circle</title>" in svg
    True
"""
from __future__ import annotations

import math
from xml.sax.saxutils import escape

INK = "#1f2933"
MUTED = "#7b8794"
ACCENT = "#00798c"
WARM = "#d1495b"
PURPLE = "#8f2d56"
GOLD = "#b7791f"
SOFT = "#f5f7fa"  # a block's fill
FONT = "system-ui, -apple-system, 'Segoe UI', sans-serif"


def _number(value):
    text = "{:.2f}".format(value)
    return text.rstrip("0").rstrip(".") if "." in text else text


class Drawing(object):
    """A figure: ``box`` = (x_min, y_min, x_max, y_max) in drawing units, ``width`` in pixels (the height
    follows the box's aspect), a margin in pixels around it, and its title and description (alt text)."""

    def __init__(self, box, width, title, description, margin=24):
        x0, y0, x1, y1 = (float(v) for v in box)
        if not (x1 > x0 and y1 > y0):
            raise ValueError("box: (x_min, y_min, x_max, y_max) with x_max > x_min and y_max > y_min, got {}".format(box))
        self.x0, self.y0, self.x1, self.y1 = x0, y0, x1, y1
        self.margin = float(margin)
        self.scale = (float(width) - 2 * self.margin) / (x1 - x0)
        self.width = float(width)
        self.height = (y1 - y0) * self.scale + 2 * self.margin
        self.title, self.description = title, description
        self.items = []
        self.markers = set()

    # --- coordinates
    def point(self, p):
        """Drawing units to pixels (y up)."""
        return (self.margin + (float(p[0]) - self.x0) * self.scale, self.margin + (self.y1 - float(p[1])) * self.scale)

    def _points(self, points):
        return " ".join("{},{}".format(*(_number(c) for c in self.point(p))) for p in points)

    # --- shapes
    def line(self, a, b, color=INK, width=1.5, dash=None, arrow=False):
        (xa, ya), (xb, yb) = self.point(a), self.point(b)
        extra = ' stroke-dasharray="{}"'.format(dash) if dash else ""
        if arrow:
            extra += ' marker-end="url(#arrow-{})"'.format(color.lstrip("#"))
            self.markers.add(color)
        self.items.append('<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="{}"{} />'.format(
            _number(xa), _number(ya), _number(xb), _number(yb), color, _number(width), extra))

    def arrow(self, a, b, color=INK, width=1.5):
        self.line(a, b, color, width, arrow=True)

    def polyline(self, points, color=INK, width=1.5, dash=None, fill="none", closed=False):
        tag = "polygon" if closed else "polyline"
        extra = ' stroke-dasharray="{}"'.format(dash) if dash else ""
        self.items.append('<{} points="{}" fill="{}" stroke="{}" stroke-width="{}" stroke-linejoin="round"{} />'.format(
            tag, self._points(points), fill, color, _number(width), extra))

    def polygon(self, points, color=INK, width=1.5, fill="none"):
        self.polyline(points, color, width, fill=fill, closed=True)

    def circle(self, centre, radius, color=INK, width=1.5, fill="none"):
        x, y = self.point(centre)
        self.items.append('<circle cx="{}" cy="{}" r="{}" fill="{}" stroke="{}" stroke-width="{}" />'.format(
            _number(x), _number(y), _number(float(radius) * self.scale), fill, color, _number(width)))

    def dot(self, centre, color=INK, radius_px=3.0):
        x, y = self.point(centre)
        self.items.append('<circle cx="{}" cy="{}" r="{}" fill="{}" />'.format(_number(x), _number(y), _number(radius_px),
                                                                             color))

    def rectangle(self, corner, size, color=INK, width=1.5, fill="none"):
        """An axis-aligned box from its lower-left ``corner`` and ``size`` (w, h) in drawing units."""
        (x, y) = self.point((corner[0], corner[1] + size[1]))
        self.items.append('<rect x="{}" y="{}" width="{}" height="{}" fill="{}" stroke="{}" stroke-width="{}" />'.format(
            _number(x), _number(y), _number(size[0] * self.scale), _number(size[1] * self.scale), fill, color,
            _number(width)))

    def arc(self, centre, radius, start, end, color=INK, width=1.5, arrow=False, steps=32):
        """A circular arc from angle ``start`` to ``end`` [rad], counter-clockwise for end > start."""
        points = [(centre[0] + radius * math.cos(start + (end - start) * k / steps),
                   centre[1] + radius * math.sin(start + (end - start) * k / steps)) for k in range(steps + 1)]
        self.polyline(points, color, width)
        if arrow:
            self.arrow(points[-2], points[-1], color, width)

    def text(self, at, words, color=INK, size=13, anchor="middle", italic=False, offset=(0.0, 0.0)):
        """Text at a drawing point, shifted by ``offset`` pixels (x right, y up)."""
        x, y = self.point(at)
        style = ' font-style="italic"' if italic else ""
        self.items.append('<text x="{}" y="{}" fill="{}" font-size="{}" text-anchor="{}" font-family="{}"{}>{}</text>'
                          .format(_number(x + offset[0]), _number(y - offset[1]), color, size, anchor, FONT, style,
                                  escape(words)))

    def box_label(self, centre, size, words, color=INK, fill="#f5f7fa"):
        """A labelled block (for block diagrams): a rectangle of ``size`` centred at ``centre``, text inside."""
        self.rectangle((centre[0] - size[0] / 2.0, centre[1] - size[1] / 2.0), size, color, 1.5, fill)
        self.text(centre, words, color, offset=(0.0, -4.0))

    # --- output
    def svg(self):
        """The figure as SVG text: its size, a viewBox, then <title> and <desc> (what a screen reader says)."""
        defs = "".join(
            '<marker id="arrow-{0}" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" '
            'orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" fill="{1}" /></marker>'.format(
                color.lstrip("#"), color) for color in sorted(self.markers))
        head = ('<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" role="img" '
                'aria-labelledby="figure-title figure-desc">'.format(w=_number(self.width), h=_number(self.height)))
        parts = [head, '<title id="figure-title">{}</title>'.format(escape(self.title)),
                 '<desc id="figure-desc">{}</desc>'.format(escape(self.description))]
        if defs:
            parts.append("<defs>{}</defs>".format(defs))
        parts += self.items
        parts.append("</svg>")
        return "\n".join(parts) + "\n"


# --- text with subscripts, blocks of a block diagram, plot axes ----------------------------------

def _segments(words):
    """Split ``a_{b}c^{d}`` into (text, shift) pieces: shift -1 for a subscript, +1 for a superscript."""
    pieces, k, plain = [], 0, ""
    while k < len(words):
        if words[k] in "_^" and k + 1 < len(words) and words[k + 1] == "{":
            end = words.index("}", k + 2)
            if plain:
                pieces.append((plain, 0))
                plain = ""
            pieces.append((words[k + 2:end], -1 if words[k] == "_" else 1))
            k = end + 1
        else:
            plain += words[k]
            k += 1
    if plain:
        pieces.append((plain, 0))
    return pieces


def rich_text(drawing, at, words, color=INK, size=13, anchor="middle", italic=False, offset=(0.0, 0.0), bold=False):
    """Like :meth:`Drawing.text`, but ``x_{c}`` writes c as a subscript and ``x^{2}`` 2 as a superscript."""
    x, y = drawing.point(at)
    style = ' font-style="italic"' if italic else ""
    style += ' font-weight="600"' if bold else ""
    parts, level = [], 0.0
    for text, shift in _segments(words):
        target = {-1: 0.3 * size, 0: 0.0, 1: -0.4 * size}[shift]
        small = ' font-size="{:g}"'.format(round(0.72 * size, 1)) if shift else ""
        parts.append('<tspan dy="{:g}"{}>{}</tspan>'.format(round(target - level, 2), small, escape(text)))
        level = target
    drawing.items.append('<text x="{:.2f}" y="{:.2f}" fill="{}" font-size="{}" text-anchor="{}" font-family="{}"{}>{}'
                         '</text>'.format(x + offset[0], y - offset[1], color, size, anchor, FONT, style,
                                          "".join(parts)))


def block(drawing, centre, size, lines, color=INK, fill=SOFT, dash=None):
    """A block of a block diagram: a rounded box with one to three centred lines (the first in bold)."""
    (x0, y1), (x1, y0) = drawing.point((centre[0] - size[0] / 2, centre[1] - size[1] / 2)), \
        drawing.point((centre[0] + size[0] / 2, centre[1] + size[1] / 2))
    extra = ' stroke-dasharray="{}"'.format(dash) if dash else ""
    drawing.items.append('<rect x="{:.2f}" y="{:.2f}" width="{:.2f}" height="{:.2f}" rx="6" fill="{}" stroke="{}" '
                         'stroke-width="1.5"{} />'.format(x0, y0, x1 - x0, y1 - y0, fill, color, extra))
    spacing = 17.0 / drawing.scale
    top = centre[1] + spacing * (len(lines) - 1) / 2.0
    for k, words in enumerate(lines):
        rich_text(drawing, (centre[0], top - k * spacing), words, color if k == 0 else INK, 13 if k == 0 else 12,
                  offset=(0.0, -4.0), bold=(k == 0))


class Axes(object):
    """A plot frame inside a drawing: data (x, y) to drawing units, with ticks and axis labels."""

    def __init__(self, drawing, corner, size, x_range, y_range):
        self.drawing, self.corner, self.size = drawing, corner, size
        self.x_range, self.y_range = x_range, y_range

    def to(self, x, y):
        (x0, x1), (y0, y1) = self.x_range, self.y_range
        return (self.corner[0] + (x - x0) / (x1 - x0) * self.size[0],
                self.corner[1] + (y - y0) / (y1 - y0) * self.size[1])

    def frame(self, x_ticks, y_ticks, x_label, y_label, x_format="{:g}", y_format="{:g}"):
        d = self.drawing
        (x0, x1), (y0, y1) = self.x_range, self.y_range
        d.line(self.to(x0, y0), self.to(x1, y0), INK, 1.0)
        d.line(self.to(x0, y0), self.to(x0, y1), INK, 1.0)
        tick = 5.0 / d.scale
        for x in x_ticks:
            d.line(self.to(x, y0), (self.to(x, y0)[0], self.to(x, y0)[1] - tick), INK, 1.0)
            d.text(self.to(x, y0), x_format.format(x), MUTED, size=11, offset=(0.0, -18.0))
        for y in y_ticks:
            d.line(self.to(x0, y), (self.to(x0, y)[0] - tick, self.to(x0, y)[1]), INK, 1.0)
            d.text(self.to(x0, y), y_format.format(y), MUTED, size=11, anchor="end", offset=(-8.0, -4.0))
        rich_text(d, self.to(0.5 * (x0 + x1), y0), x_label, INK, 12, offset=(0.0, -36.0))
        rich_text(d, self.to(x0, y1), y_label, INK, 12, anchor="start", offset=(-34.0, 14.0))

    def curve(self, xs, ys, color, width=2.0, dash=None):
        self.drawing.polyline([self.to(x, y) for x, y in zip(xs, ys)], color, width, dash=dash)
