// Chapter sources into HTML: front matter, steps, KaTeX math rendered at build time,
// and widget directives.
//
// A chapter file is Markdown with YAML front matter (title, order, summary).  Each
// level-2 heading starts a step.  Math is $...$ (inline) and $$...$$ (display), never
// inside code.  A fenced block with the info string `widget` declares a widget:
//
//   ```widget
//   type: scenario
//   id: circle
//   scenario: base_circle.yaml
//   views: [3d, metrics, errors, path]        (optional: the scenario kind's views, in order)
//   controls: [controller.gains.K1, reference.radius]
//   ranges:                                    (a teaching range per number control: its slider's span)
//     controller.gains.K1: [0.5, 10]           # [low, high], or [low, high, step]
//     reference.radius: [0.5, 3]
//   ```
//
// `ranges` gives each number control the span its slider covers for the lesson. Python checks it when the site is
// built (mmlab.worker.control_specs, from the bake): both ends allowed by the field's schema (exclusive bounds
// respected, whole numbers for an integer field), low < high, the scenario's value inside, the ends on the step's
// grid; the step is the third number, else the schema's, else about a hundredth of the span (1, 2 or 5 times a
// power of ten). A mistake stops the build, naming the page, the widget and the control, and what is allowed. The
// number box still takes any value the schema allows; the page's own check and its "allowed" text are the schema's.
// Every number control of a chapter has one (tests/core/test_control_ranges.py); a YAML comment says why where the
// span is not obvious.
//
// A heading below the step level (### and lower) may end with an explicit anchor, which becomes its
// id, so that other pages can link to one item of a step (`[text](sources.html#surface-reading)`):
//
//   ### The sliding surface {#surface-reading}
//
// An id is lowercase letters, digits and single hyphens, starting with a letter, and is unique in
// its chapter (the build also checks it against the step ids).  Headings without one get no id.
//
// An exercise widget names a folder of exercises/ (its statement is rendered into the chapter,
// with an editor holding the starter code and a Check button running the public checks):
//
//   ```widget
//   type: exercise
//   id: track-rates
//   exercise: track_rates
//   ```
//
// A figure widget names one of the figures the lab's Python draws at build time (`mmlab figures`);
// the build numbers it (Figure chapter.k) and shows the caption and the alt text:
//
//   ```widget
//   type: figure
//   id: base-frames
//   figure: base-from-above
//   caption: The base seen from above ...
//   alt: The base at heading theta, its body frame at the axle midpoint ...
//   ```
//
// A claims widget is the table of the thesis's claims C1-C17 with the lab's verdict on each, measured when
// the site is built (`mmlab claims`, run once for the site):
//
//   ```widget
//   type: claims
//   id: verdicts
//   caption: ...        (optional)
//   ```

import katex from "katex";
import renderA11yString from "katex/contrib/render-a11y-string";
import * as yaml from "js-yaml";
import MarkdownIt from "markdown-it";

import { escapeHtml } from "../dom.js";

export class PageError extends Error {
  constructor(file, line, message) {
    super(`${file}${line ? `:${line}` : ""}: ${message}`);
  }
}

const WIDGET_KEYS = { type: "string", id: "string", scenario: "string", views: "array", controls: "array", caption: "string",
  runs: "array", metrics: "array", exercise: "string", figure: "string", alt: "string", ranges: "object" };
// scenario: one live simulation; results: a table measured by the build over several runs (static);
// exercise: a statement, an editor and the exercise's public checks run in the page
// figure: a drawing made by the lab's Python at build time (mmlab figures), numbered, with a caption and alt text
// claims: the thesis's claims with the lab's verdicts, measured by the build (mmlab claims; static)
export const WIDGET_TYPES = ["scenario", "results", "exercise", "figure", "claims"];
const WIDGET_NEEDS = { scenario: ["type", "id", "scenario"], results: ["type", "id", "runs", "metrics"],
  exercise: ["type", "id", "exercise"], figure: ["type", "id", "figure", "caption", "alt"], claims: ["type", "id"] };
// the fields a type takes, where it takes fewer than all
const WIDGET_ONLY = { exercise: ["type", "id", "exercise", "caption"], figure: ["type", "id", "figure", "caption", "alt"],
  claims: ["type", "id", "caption"] };
const FRONT_KEYS = { title: "string", order: "number", summary: "string", slug: "string" };
// an explicit anchor at the end of a heading, `### Title {#id}`, and the form an id must have
const EXPLICIT_ID = /\s*\{#([^{}\s]*)\}\s*$/;
export const ANCHOR_ID = /^[a-z][a-z0-9]*(-[a-z0-9]+)*$/;

function checkKeys(object, allowed, where, file, line) {
  if (!object || typeof object !== "object" || Array.isArray(object)) {
    throw new PageError(file, line, `${where} must be a mapping with: ${Object.keys(allowed).join(", ")}`);
  }
  for (const [key, value] of Object.entries(object)) {
    if (!(key in allowed)) throw new PageError(file, line, `${where}: unknown field "${key}"; allowed: ${Object.keys(allowed).join(", ")}`);
    const kind = Array.isArray(value) ? "array" : typeof value;
    if (kind !== allowed[key]) throw new PageError(file, line, `${where}: "${key}" must be a ${allowed[key]}, got ${JSON.stringify(value)}`);
  }
}

export function slugify(text) {
  return text.toLowerCase().replace(/<[^>]+>/g, "").replace(/\$[^$]*\$/g, "").replace(/[^a-z0-9]+/g, "-")
    .replace(/^-+|-+$/g, "") || "step";
}

export function splitFrontMatter(source, file) {
  const match = /^---\n([\s\S]*?)\n---\n/.exec(source);
  if (!match) throw new PageError(file, 1, "a chapter starts with YAML front matter between --- lines (title, order, summary)");
  let front;
  try {
    front = yaml.load(match[1]);
  } catch (error) {
    throw new PageError(file, 1, `front matter is not valid YAML: ${error.message}`);
  }
  checkKeys(front, FRONT_KEYS, "front matter", file, 1);
  for (const key of ["title", "order"]) if (!(key in front)) throw new PageError(file, 1, `front matter needs "${key}"`);
  const bodyStart = match[0].split("\n").length - 1;
  return { front, body: source.slice(match[0].length), bodyLine: bodyStart + 1 };
}

/** Split a chapter body into steps at level-2 headings (outside code fences). */
export function splitSteps(body, firstLine, file) {
  const lines = body.split("\n");
  const steps = [];
  let fence = false;
  let intro = [];
  let current = null;
  lines.forEach((line, i) => {
    if (/^\s*(```|~~~)/.test(line)) fence = !fence;
    const heading = !fence && /^## (.+)$/.exec(line);
    if (heading && EXPLICIT_ID.test(heading[1])) {
      throw new PageError(file, firstLine + i, "a step's id comes from its '## ' title; explicit {#id} anchors go on ### (or lower) headings");
    }
    if (heading) {
      current = { title: heading[1].trim(), lines: [], line: firstLine + i };
      steps.push(current);
    } else if (current) {
      current.lines.push(line);
    } else {
      intro.push(line);
    }
  });
  if (fence) throw new PageError(file, null, "a code fence is never closed");
  if (!steps.length) throw new PageError(file, firstLine, "a chapter needs at least one step (a '## ' heading)");
  if (intro.join("").trim()) throw new PageError(file, firstLine, "text before the first '## ' step heading; put it in a step");
  const ids = new Set();
  return steps.map((step, index) => {
    let id = slugify(step.title);
    while (ids.has(id)) id += "-2";
    ids.add(id);
    return { ...step, id, number: index + 1, markdown: step.lines.join("\n"), bodyLine: step.line + 1 };
  });
}

function renderMath(tex, display, file, line) {
  try {
    return katex.renderToString(tex, { displayMode: display, throwOnError: true, strict: "error", output: "htmlAndMathml" });
  } catch (error) {
    throw new PageError(file, line, `math does not render: ${error.message}`);
  }
}

// Our own tokenizer, not a markdown-it plugin: the kept one (@vscode/markdown-it-katex 1.1.2) renders the pages' math differently (skips `m$^2$`, lays out a list item's $$ block otherwise), prints KaTeX errors into the page instead of failing the build, and pins KaTeX 0.16.
/**
 * Replace $$...$$ and $...$ outside code with placeholders; returns the text and the rendered math.
 * A literal dollar is written \$.
 */
export function extractMath(markdown, file, firstLine) {
  const math = [];
  let out = "";
  let i = 0;
  let fence = null;
  const lineAt = (index) => firstLine + markdown.slice(0, index).split("\n").length - 1;
  while (i < markdown.length) {
    const atLineStart = i === 0 || markdown[i - 1] === "\n";
    if (atLineStart) {
      const fenceMatch = /^[ \t]*(```|~~~)/.exec(markdown.slice(i, i + 10));
      if (fenceMatch) {
        const end = markdown.indexOf("\n", i);
        const lineText = markdown.slice(i, end < 0 ? markdown.length : end + 1);
        fence = fence ? null : fenceMatch[1];
        out += lineText;
        i += lineText.length;
        continue;
      }
    }
    if (fence) {
      out += markdown[i++];
      continue;
    }
    const ch = markdown[i];
    if (ch === "\\" && markdown[i + 1] === "$") {
      out += "\\$";
      i += 2;
    } else if (ch === "`") {
      const run = /^`+/.exec(markdown.slice(i))[0];
      const end = markdown.indexOf(run, i + run.length);
      const stop = end < 0 ? i + run.length : end + run.length;
      out += markdown.slice(i, stop);
      i = stop;
    } else if (ch === "$") {
      const display = markdown[i + 1] === "$";
      const open = display ? 2 : 1;
      const close = markdown.indexOf(display ? "$$" : "$", i + open);
      if (close < 0) throw new PageError(file, lineAt(i), `unclosed ${display ? "$$" : "$"} math`);
      const tex = markdown.slice(i + open, close);
      if (!display && tex.includes("\n\n")) throw new PageError(file, lineAt(i), "inline $ math runs across a paragraph");
      math.push(renderMath(tex.trim(), display, file, lineAt(i)));
      out += display ? `\n\n@@MATH${math.length - 1}@@\n\n` : `@@MATH${math.length - 1}@@`;
      i = close + open;
    } else {
      out += ch;
      i += 1;
    }
  }
  return { text: out, math };
}

/**
 * The core rule for explicit heading anchors: `### Title {#id}` gets `id="id"` and loses the marker.
 * In a chapter step (env.anchors given) the ids found are pushed to env.anchors ({id, line}); an
 * exercise statement, whose headings move two levels down, may anchor any of its headings.
 */
function explicitIds(state) {
  const { tokens, env } = state;
  const seen = new Set((env.anchors || []).map((a) => a.id));
  tokens.forEach((token, i) => {
    if (token.type !== "heading_open") return;
    const inline = tokens[i + 1];
    const match = EXPLICIT_ID.exec(inline.content);
    if (!match) return;
    const line = (env.firstLine || 1) + (token.map ? token.map[0] : 0);
    const id = match[1];
    if (env.anchors && (token.tag === "h1" || token.tag === "h2")) { // a chapter step: its ## lines are steps
      throw new PageError(env.file, line, `{#${id}}: explicit anchors go on ### (or lower) headings; a step's id comes from its '## ' title`);
    }
    if (!ANCHOR_ID.test(id)) {
      throw new PageError(env.file, line, `{#${id}}: an anchor is lowercase letters, digits and single hyphens, starting with a letter`);
    }
    if (seen.has(id)) throw new PageError(env.file, line, `{#${id}}: the anchor is used twice`);
    const last = inline.children[inline.children.length - 1];
    if (!last || last.type !== "text" || !EXPLICIT_ID.test(last.content)) {
      throw new PageError(env.file, line, `{#${id}}: the anchor must end the heading, after its text`);
    }
    last.content = last.content.replace(EXPLICIT_ID, "");
    token.attrSet("id", id);
    seen.add(id);
    if (env.anchors) env.anchors.push({ id, line });
  });
}

/**
 * The Markdown renderer of the chapters.  exercises: {name: ...} of the exercise folders
 * (`mmlab exercises --json`), against which exercise widgets are checked; figures: the names of the
 * figures the core can draw (`mmlab figures --list`), against which figure widgets are checked.
 */
export function createRenderer({ exercises = null, figures = null } = {}) {
  const md = new MarkdownIt({ html: true, linkify: false, typographer: true });
  md.core.ruler.push("explicit_ids", explicitIds);
  const defaultFence = md.renderer.rules.fence;
  md.renderer.rules.fence = (tokens, index, options, env, self) => {
    const token = tokens[index];
    if (token.info.trim() !== "widget") return defaultFence(tokens, index, options, env, self);
    const line = env.firstLine + (token.map ? token.map[0] : 0);
    let spec;
    try {
      spec = yaml.load(token.content);
    } catch (error) {
      throw new PageError(env.file, line, `widget block is not valid YAML: ${error.message}`);
    }
    checkKeys(spec, WIDGET_KEYS, "widget", env.file, line);
    if (!WIDGET_TYPES.includes(spec.type)) {
      throw new PageError(env.file, line, `widget type "${spec.type}" is unknown; allowed: ${WIDGET_TYPES.join(", ")}`);
    }
    for (const key of WIDGET_NEEDS[spec.type]) if (!spec[key]) throw new PageError(env.file, line, `${/^[aeiou]/.test(spec.type) ? "an" : "a"} ${spec.type} widget needs "${key}"`);
    const only = WIDGET_ONLY[spec.type];
    for (const key of Object.keys(spec)) {
      if (only && !only.includes(key)) {
        throw new PageError(env.file, line, `${/^[aeiou]/.test(spec.type) ? "an" : "a"} ${spec.type} widget takes no "${key}"; its fields: ${only.join(", ")}`);
      }
    }
    if (spec.type === "exercise") {
      if (!exercises) throw new PageError(env.file, line, "exercise widgets are not allowed here");
      if (!Object.prototype.hasOwnProperty.call(exercises, spec.exercise)) {
        const known = Object.keys(exercises).sort();
        throw new PageError(env.file, line, `no exercise "${spec.exercise}" in exercises/; known: ${known.join(", ") || "none"}`);
      }
    }
    if (spec.type === "figure") {
      if (figures && !figures.includes(spec.figure)) {
        throw new PageError(env.file, line, `no figure "${spec.figure}" (mmlab figures --list); known: ${figures.join(", ") || "none"}`);
      }
      if (spec.alt.trim().length < 20) {
        throw new PageError(env.file, line, "a figure's alt text says what the figure shows, for a reader who cannot see it (20 characters at least)");
      }
    }
    if (spec.ranges !== undefined && (spec.type !== "scenario" || spec.ranges === null)) {
      throw new PageError(env.file, line, spec.type !== "scenario" ? `a ${spec.type} widget takes no "ranges"; they are the sliders' spans of a scenario widget's controls`
        : `"ranges" must be a mapping of control paths to [low, high]`);
    }
    if (spec.type === "results") {
      spec.runs.forEach((run, i) => {
        if (!run || typeof run.label !== "string" || typeof run.scenario !== "string") {
          throw new PageError(env.file, line, `runs[${i}] needs "label" and "scenario" (text), and may have "set"`);
        }
      });
    }
    spec.line = line;
    env.widgets.push(spec);
    return `@@WIDGET${env.widgets.length - 1}@@`;
  };
  return md;
}

/**
 * Render one step's Markdown; widgets found are appended to `widgets` and left as placeholders, and the
 * explicit heading anchors to `anchors` ({id, line}; pass one array per chapter to keep them unique).
 */
export function renderStep(md, step, file, widgets, anchors = []) {
  const { text, math } = extractMath(step.markdown, file, step.bodyLine);
  let html = nameHeaderMath(md.render(text, { file, firstLine: step.bodyLine, widgets, anchors }), math);
  html = html.replace(/<p>@@MATH(\d+)@@<\/p>/g, (_, k) => `<div class="math-display">${math[Number(k)]}</div>`);
  html = html.replace(/@@MATH(\d+)@@/g, (_, k) => math[Number(k)]);
  return html;
}

export function renderInline(md, text, file, line) {
  const { text: plain, math } = extractMath(text, file, line);
  return md.renderInline(plain).replace(/@@MATH(\d+)@@/g, (_, k) => math[Number(k)]);
}

/**
 * Every heading of `html` `by` levels lower (negative: higher), kept within h1..h6.
 *
 *     shiftHeadings('<h2 id="a">A</h2>', 1)  // '<h3 id="a">A</h3>'
 */
export function shiftHeadings(html, by) {
  return html.replace(/<(\/?)h([1-6])\b/g, (_, slash, level) => `<${slash}h${Math.min(Math.max(Number(level) + by, 1), 6)}`);
}

// A table header cell that holds only math has no name for a screen reader: a <math> element is embedded content, so
// the accessible-name computation (and axe's empty-table-header rule) takes no text from inside it.  Each formula in
// such a cell gets an aria-label with KaTeX's spoken form of its TeX ("alpha, start subscript, i, end subscript").
const MATH_ONLY_HEADER = /(<th\b[^>]*>)((?:\s*@@MATH\d+@@)+\s*)(<\/th>)/g;
const TEX_ANNOTATION = /<annotation encoding="application\/x-tex">([\s\S]*?)<\/annotation>/;
const HTML_ENTITIES = { "&amp;": "&", "&lt;": "<", "&gt;": ">", "&quot;": '"', "&#x27;": "'", "&#39;": "'" };

/** KaTeX's spoken form of a rendered formula's TeX (read from its MathML annotation), TeX's backslashes dropped. */
export function spokenMath(rendered) {
  const tex = TEX_ANNOTATION.exec(rendered)[1].replace(/&(?:amp|lt|gt|quot|#x27|#39);/g, (e) => HTML_ENTITIES[e]);
  return renderA11yString(tex).replace(/\\/g, "");
}

function nameHeaderMath(html, math) {
  return html.replace(MATH_ONLY_HEADER, (_, open, inner, close) => open + inner.replace(/@@MATH(\d+)@@/g, (__, k) => {
    const rendered = math[Number(k)];
    return rendered.replace("<math", `<math aria-label="${escapeHtml(spokenMath(rendered))}"`);
  }) + close);
}

/**
 * An exercise's statement (Markdown with math) as HTML for its chapter: a leading level-1 title is
 * dropped (the widget shows the exercise's title) and the other headings sit two levels lower, under
 * the chapter's step headings.  Widget blocks are not allowed in a statement.
 */
export function renderStatement(md, markdown, file) {
  let firstLine = 1;
  const title = /^\s*# [^\n]*\n/.exec(markdown);
  if (title) {
    firstLine += title[0].split("\n").length - 1;
    markdown = markdown.slice(title[0].length);
  }
  const widgets = [];
  const { text, math } = extractMath(markdown, file, firstLine);
  let html = md.render(text, { file, firstLine, widgets });
  if (widgets.length) throw new PageError(file, widgets[0].line, "an exercise statement cannot hold widget blocks; put them in the chapter");
  html = shiftHeadings(nameHeaderMath(html, math), 2);
  html = html.replace(/<p>@@MATH(\d+)@@<\/p>/g, (_, k) => `<div class="math-display">${math[Number(k)]}</div>`);
  return html.replace(/@@MATH(\d+)@@/g, (_, k) => math[Number(k)]);
}
