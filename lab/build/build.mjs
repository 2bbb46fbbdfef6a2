// The site builder: chapters (pages/*.md) into static HTML with relative URLs, each
// widget's default scenario baked under CPython (all widgets in one process, `mmlab bake-batch`),
// and the runtime assets copied in.  A site that can use the cdn runtime (--runtime cdn or auto) also
// carries the pymunk wheel for that Pyodide (assets/wheels/, from PyPI's file that setup fetches into
// .cache/wheels and checks); its page config names it, and the worker loads it (lab/runtime/py_worker.js).
// A bundled-only site has no use for it (Pyodide 0.17.1 has no cffi) and neither copies nor names it.
//
//   node lab/build/build.mjs [--out build] [--runtime auto|cdn|bundled] [--python PATH]
//                            [--pages DIR] [--scenarios DIR] [--exercises DIR] [--cache DIR]
//
// What it computes under CPython (bakes, results and claims tables, figures, quotes, the exercises' data) is kept in
// a cache (--cache, default .cache/build; lab/build/cache.mjs) and recomputed only when its inputs change
// (lab/build/incremental.mjs); --pages, --scenarios and --exercises build another course's folders (a test's).
//
// The output works from any static host (no server logic, no absolute URLs).

import { createHash } from "node:crypto";
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

import { createRenderer, PageError, renderInline, renderStatement, renderStep, shiftHeadings, splitFrontMatter, splitSteps } from "./markdown.mjs";
import { escapeHtml } from "../dom.js";
import { moduleGraph } from "./preload.mjs";
import { chapterPage, indexPage, sitePolicyFor } from "./templates.mjs";
import { POLICY_FILE } from "./csp.mjs";
import { searchableHtml, searchDocuments } from "./search_index.mjs";
import { OptionError, parseOptions } from "./options.mjs";
import { collectVendorModules, moduleFiles, writeVendorModules } from "./vendor_modules.mjs";
import { BuildCache, linkOrCopy, statsText } from "./cache.mjs";
import { bakeCached, claimsCached, exercisesCached, figureNamesCached, figuresCached, packCoreCached, quotesCached, resultsCached,
  schemaCached } from "./incremental.mjs";
import { PYMUNK, PYMUNK_WHEEL } from "../../scripts/setup.mjs";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
export const RUNTIMES = ["auto", "cdn", "bundled"];
export const PYODIDE_BUNDLED = "0.17.1";
export const PYODIDE_CDN = "0.29.5";
export const CDN_URL = `https://cdn.jsdelivr.net/pyodide/v${PYODIDE_CDN}/full/`;
// The files of the offline distribution the lab uses: the runtime and NumPy, nothing else.
const PYODIDE_FILES = ["pyodide.js", "pyodide.asm.js", "pyodide.asm.wasm", "pyodide.asm.data", "packages.json", "numpy.js", "numpy.data"];
const BROWSER_DIRS = ["page.js", "dom.js", "chapter", "runtime", "views", "widgets"];
// The pinned CDN Pyodide's core files, which the worker fetches from the CDN and checks, each against the sha384 of
// the npm package's copy (node_modules/pyodide, the same release), before it loads any (lab/runtime/py_worker.js).
export const CDN_CORE_FILES = ["pyodide.js", "pyodide.asm.js", "pyodide.asm.wasm", "python_stdlib.zip", "pyodide-lock.json"];

/** The builder's options (lab/build/options.mjs); also the ones npm run build takes. */
export const BUILD_OPTIONS = {
  out: { type: "string", default: "build", value: "DIR" },
  runtime: { type: "string", default: "auto", choices: RUNTIMES },
  python: { type: "string", default: path.join(ROOT, ".venv", "bin", "python"), value: "PATH" },
  pages: { type: "string", default: "pages", value: "DIR" },
  scenarios: { type: "string", default: "scenarios", value: "DIR" },
  exercises: { type: "string", default: "exercises", value: "DIR" },
  cache: { type: "string", default: path.join(".cache", "build"), value: "DIR" },
};

function parseArgs(argv) {
  const options = parseOptions(argv, BUILD_OPTIONS);
  for (const name of ["out", "pages", "scenarios", "exercises", "cache"]) options[name] = path.resolve(ROOT, options[name]);
  return options;
}

function copy(from, to) {
  fs.mkdirSync(path.dirname(to), { recursive: true });
  fs.cpSync(from, to, { recursive: true });
}

function need(file, hint) {
  if (!fs.existsSync(file)) throw new Error(`missing ${path.relative(ROOT, file)}: ${hint}`);
  return file;
}

function hashOf(...buffers) {
  const hash = createHash("sha256");
  for (const b of buffers) hash.update(b);
  return hash.digest("hex").slice(0, 12);
}

/**
 * The pymunk wheel into the site (for a runtime that can use it: cdn, auto), checked against the sha256 PyPI lists;
 * returns the page config's `pymunk` entry, or null for a bundled-only site.
 */
function copyPymunkWheel(out, runtime) {
  if (runtime === "bundled") return null;
  const wheel = need(PYMUNK_WHEEL, `the ${runtime} runtime loads pymunk from the site: run node scripts/setup.mjs (npm start and ` +
    "npm run build run it), which downloads the wheel from PyPI; or build for the bundled runtime only (--runtime bundled), which needs no pymunk");
  const found = createHash("sha256").update(fs.readFileSync(wheel)).digest("hex");
  if (found !== PYMUNK.sha256) {
    throw new Error(`${path.relative(ROOT, wheel)} has sha256 ${found}, expected PyPI's ${PYMUNK.sha256}: delete it and run node scripts/setup.mjs`);
  }
  const url = `assets/wheels/${PYMUNK.wheel}`;
  copy(wheel, path.join(out, url));
  return { version: PYMUNK.version, wheelURL: url, bytes: fs.statSync(wheel).size, prefetch: false };
}

/** The page config's `cdnIntegrity`: {file: "sha384-<base64>"} of each CDN core file, from the pinned npm release. */
function cdnCoreIntegrity() {
  const dir = path.join(ROOT, "node_modules", "pyodide");
  const pkg = JSON.parse(fs.readFileSync(need(path.join(dir, "package.json"), "run npm install (pyodide)"), "utf8"));
  if (pkg.version !== PYODIDE_CDN) {
    throw new Error(`node_modules/pyodide is ${pkg.version} but the cdn runtime is pinned to ${PYODIDE_CDN}: run npm install`);
  }
  return Object.fromEntries(CDN_CORE_FILES.map((file) => {
    const bytes = fs.readFileSync(need(path.join(dir, file), "run npm install (pyodide)"));
    return [file, `sha384-${createHash("sha384").update(bytes).digest("base64")}`];
  }));
}

/** The search index (lab/build/search_index.mjs) into data/; returns the page config's `search` entry. */
function writeSearchIndex(out, chapters) {
  const text = JSON.stringify(searchDocuments(chapters));
  const file = path.join(out, "data", "search-index.json");
  fs.writeFileSync(file, text);
  return { indexURL: `data/search-index.json?v=${hashOf(text)}`, bytes: Buffer.byteLength(text) };
}

/** Whether pymunk drew a baked payload, or its comparison (mmlab.worker's `engine` record: the packages its engines import). */
function drawnByPymunk(file) {
  const payload = JSON.parse(fs.readFileSync(file, "utf8"));
  return Boolean(payload.engine && payload.engine.packages.includes("pymunk"));
}

function copyAssets(out) {
  const assets = path.join(out, "assets");
  for (const entry of BROWSER_DIRS) copy(path.join(ROOT, "lab", entry), path.join(assets, "lab", entry));
  // npm packages the browser modules import by name (CodeMirror): their ES modules and an import map
  const vendored = collectVendorModules(ROOT, moduleFiles(BROWSER_DIRS.map((entry) => path.join(ROOT, "lab", entry))));
  const importMap = writeVendorModules(vendored, path.join(assets, "vendor", "npm"));
  copy(path.join(ROOT, "static"), path.join(assets, "static"));
  const uplot = path.join(ROOT, "node_modules", "uplot", "dist");
  copy(need(path.join(uplot, "uPlot.esm.js"), "run npm install"), path.join(assets, "vendor", "uplot", "uPlot.esm.js"));
  copy(path.join(uplot, "uPlot.min.css"), path.join(assets, "vendor", "uplot", "uPlot.min.css"));
  const katex = path.join(ROOT, "node_modules", "katex", "dist");
  copy(need(path.join(katex, "katex.min.css"), "run npm install"), path.join(assets, "vendor", "katex", "katex.min.css"));
  copy(path.join(katex, "fonts"), path.join(assets, "vendor", "katex", "fonts"));
  const meshcat = need(path.join(ROOT, "vendor", "meshcat", "main.min.js"), "run npm start or npm run build (setup downloads the meshcat viewer)");
  copy(meshcat, path.join(assets, "vendor", "meshcat", "main.min.js"));
  const pyodide = path.join(ROOT, "node_modules", "@pyodide", "pyodide", "dist");
  for (const file of PYODIDE_FILES) {
    linkOrCopy(need(path.join(pyodide, file), "run npm install (@pyodide/pyodide)"), path.join(out, "pyodide", PYODIDE_BUNDLED, file));
  }
  return { importMap, packages: vendored.packages };
}

function packCore(options, out) {
  const zip = path.join(out, "py", "mmlab.zip");
  packCoreCached(options, options.cacheStore, zip);
  return `py/mmlab.zip?v=${hashOf(fs.readFileSync(zip))}`;
}

/** A scenario widget's request to `mmlab bake-batch` (its scenario file checked here), added to `requests`; returns the payload's URL. */
function bakeRequest(options, page, widget, requests, md) {
  const where = `${page.file}:${widget.line}: widget "${widget.id}"`;
  const scenario = path.relative(ROOT, path.join(options.scenarios, widget.scenario));
  if (!fs.existsSync(path.resolve(ROOT, scenario))) throw new Error(`${where}: no scenario file ${scenario}`);
  const name = `${page.slug}--${widget.id}.json`;
  requests.push({ label: `${where} from ${scenario}`, scenario, out: path.join(options.out, "data", name),
    controls: widget.controls || [], views: widget.views || [], ...(widget.ranges ? { ranges: widget.ranges } : {}),
    ...controlLabels(md, widget.controls || [], where) });
  return `data/${name}`;
}

let labelTex = null; // dotted field path -> the TeX labels it has in the scenario kinds (scenario.schema.json)

/**
 * The typeset labels of a widget's controls, for its bake request: `labels_html` = {tex: html} for each TeX label
 * ("$K_{s,v}$", "$q_1$ waist"; a schema field's `tex`, exported as `x-label-tex`) that a control's path has in any
 * kind, rendered here with KaTeX as chapter math is; the bake puts each into its control's spec as `label_html`, so
 * the page needs no KaTeX script. The plain `label` stays the input's accessible name.
 */
function controlLabels(md, controls, where) {
  if (labelTex === null) {
    labelTex = new Map();
    const schema = JSON.parse(fs.readFileSync(path.join(ROOT, "scenarios", "scenario.schema.json"), "utf8"));
    const walk = (node, prefix) => {
      for (const [name, child] of Object.entries(node.properties || {})) {
        const dotted = prefix ? `${prefix}.${name}` : name;
        if (child["x-label-tex"]) labelTex.set(dotted, new Set([...(labelTex.get(dotted) || []), child["x-label-tex"]]));
        else if (!("x-unit" in child)) walk(child, dotted);
      }
    };
    for (const kind of schema.oneOf) walk(kind, "");
  }
  const html = {};
  for (const control of controls) {
    for (const tex of labelTex.get(control) || []) html[tex] = renderInline(md, tex, `${where}: the label of ${control}`, 0);
  }
  return Object.keys(html).length ? { labels_html: html } : {};
}

/**
 * Bake every scenario widget not in the cache in one Python process (`mmlab bake-batch`, which prints a line per
 * widget); returns how many were baked.
 */
function bakeAll(options, requests) {
  return bakeCached(options, options.cacheStore, requests);
}

/** A figure widget's HTML: the SVG the core draws (figures/NAME.svg), numbered, with its caption and alt text. */
function figureHtml(md, chapter, widget, number) {
  return `<figure class="figure" id="figure-${widget.id}"><img src="figures/${widget.figure}.svg" alt="${escapeHtml(widget.alt)}" ` +
    `loading="lazy"><figcaption><span class="figure-number">Figure ${number}.</span> ` +
    `${renderInline(md, widget.caption, chapter.file, widget.line)}</figcaption></figure>`;
}

/** Draw every figure the pages show, in one Python process (`mmlab figures NAME ... --out build/figures`). */
function drawFigures(options, figures) {
  const names = [...new Set(figures.map((f) => f.figure))].sort();
  if (!names.length) return 0;
  return figuresCached(options, options.cacheStore, names, path.join(options.out, "figures")); // how many were drawn
}

/** Measure a results widget's table under CPython (mmlab results) and render it as static HTML. */
function resultsTable(options, out, page, widget) {
  const where = `${page.file}:${widget.line}: widget "${widget.id}"`;
  for (const run of widget.runs) {
    if (!fs.existsSync(path.join(options.scenarios, run.scenario))) throw new Error(`${where}: no scenario file scenarios/${run.scenario}`);
  }
  const result = path.join(out, "data", `${page.slug}--${widget.id}.json`);
  resultsCached(options, options.cacheStore, options.scenarios, { runs: widget.runs, metrics: widget.metrics }, result, where);
  const table = JSON.parse(fs.readFileSync(result, "utf8"));
  const head = table.columns.map(([key, label, unit]) =>
    `<th scope="col" data-metric="${escapeHtml(key)}">${escapeHtml(label)}${unit ? ` [${escapeHtml(unit)}]` : ""}</th>`).join("");
  const rows = table.rows.map((row) => {
    const changes = Object.entries(row.set).map(([k, v]) => `${k} = ${v}`).join(", ");
    return `<tr${row.diverged ? ' class="diverged"' : ""}><th scope="row">${escapeHtml(row.label)}<br><code>${escapeHtml(row.scenario)}</code>` +
      `${changes ? `<br><small>${escapeHtml(changes)}</small>` : ""}</th>${row.cells.map((c) => `<td>${escapeHtml(c)}</td>`).join("")}</tr>`;
  }).join("\n");
  return `<div class="results-table" id="widget-${widget.id}"><table><thead><tr><th scope="col">run</th>${head}</tr></thead>` +
    `<tbody>${rows}</tbody></table><p class="results-note">Measured when this site was built, by running each scenario ` +
    `(<code>python -m mmlab results</code>); the thesis reports no numbers to set beside them.</p></div>`;
}

// a claim's verdict (mmlab.claims) and the class of its badge
const VERDICT_CLASS = { reproduced: "reproduced", partly: "partly", "not reproduced": "not-reproduced",
  "not yet in the lab": "not-yet", "not testable": "not-testable" };

/** Measure the thesis's claims under CPython (`mmlab claims`, which runs their scenarios); run once for the site. */
function measureClaims(options, out, where) {
  const file = path.join(out, "data", "claims.json");
  claimsCached(options, options.cacheStore, options.scenarios, file, where);
  const { claims } = JSON.parse(fs.readFileSync(file, "utf8"));
  for (const claim of claims) {
    if (!Object.prototype.hasOwnProperty.call(VERDICT_CLASS, claim.verdict)) {
      throw new Error(`${where}: claim ${claim.label}: unknown verdict "${claim.verdict}"; known: ${Object.keys(VERDICT_CLASS).join(", ")}`);
    }
  }
  return claims;
}

/** A claims widget's static HTML: one row per claim, its verdict as a badge beside the value measured. */
function claimsTable(claims, widget) {
  const rows = claims.map((c) => {
    const kind = VERDICT_CLASS[c.verdict];
    const measured = c.measured ? escapeHtml(c.measured) : '<span class="claims-none">—</span>';
    const note = c.note ? `<p class="claims-note">${escapeHtml(c.note)}</p>` : "";
    return `<tr data-claim="${escapeHtml(c.label)}" data-verdict="${kind}"><th scope="row">${escapeHtml(c.label)}</th>` +
      `<td>${escapeHtml(c.thesis)}</td><td>${escapeHtml(c.test)}</td><td class="claims-measured">${measured}</td>` +
      `<td class="claims-verdict"><span class="verdict verdict-${kind}">${escapeHtml(c.verdict)}</span>${note}</td></tr>`;
  }).join("\n");
  return `<div class="claims-table" id="widget-${escapeHtml(widget.id)}"><table><thead><tr><th scope="col">claim</th>` +
    `<th scope="col">the thesis says</th><th scope="col">the lab's test</th><th scope="col">measured</th><th scope="col">verdict</th>` +
    `</tr></thead><tbody>${rows}</tbody></table><p class="results-note">Measured when this site was built, by running the ` +
    `scenarios of each claim's test (<code>python -m mmlab claims</code>; the tests in <code>tests/core</code> check the same ` +
    `values).</p></div>`;
}

/** The exercise folders as the pages need them: `mmlab exercises --json`, run once. */
function readExercises(options) {
  return exercisesCached(options, options.cacheStore, options.exercises);
}

/** An exercise widget: its data file (starter, version, checks) and its HTML with the statement rendered. */
function exerciseWidget(md, out, exercise, written) {
  if (!written.has(exercise.name)) {
    const { statement, ...data } = exercise;
    const text = JSON.stringify(data);
    const name = `exercise--${exercise.name}.json`;
    fs.writeFileSync(path.join(out, "data", name), text);
    written.set(exercise.name, {
      payload: `data/${name}?v=${hashOf(text)}`,
      statementHtml: renderStatement(md, statement, `exercises/${exercise.name}/statement.md`),
    });
  }
  return written.get(exercise.name);
}

function exerciseHtml(widget, exercise, { payload, statementHtml }) {
  const points = exercise.checks.reduce((sum, c) => sum + c.points, 0);
  const title = `Exercise: ${exercise.title}`;
  // a step headed with the exercise's title is the exercise: its heading is not repeated, and the statement's
  // headings (h4 under the widget's h3) come one level up, under the step's h2 (no level skipped)
  const heading = (widget.stepTitle || "").toLowerCase() === title.toLowerCase() ? "" : `<h3>${escapeHtml(title)}</h3>`;
  if (!heading) statementHtml = shiftHeadings(statementHtml, -1);
  return `<div class="exercise-widget" data-widget="exercise" data-exercise="${escapeHtml(exercise.name)}" data-payload="${payload}" ` +
    `id="widget-${widget.id}">
  <header class="exercise-head">${heading}
    <p class="exercise-source"><code>exercises/${escapeHtml(exercise.name)}</code>, ${exercise.checks.length} checks, ${points} points</p></header>
  <div class="exercise-statement">${statementHtml}</div>
  <div class="exercise-work"><p class="exercise-loading">Loading the code editor…</p>
    <pre class="exercise-starter"><code>${escapeHtml(exercise.starter)}</code></pre></div>
</div>`;
}

/** A scenario value quoted in a page's prose: `{{ base_circle.reference.radius }}` (mmlab.viz.quote). */
export const QUOTE = /\{\{\s*([A-Za-z][A-Za-z0-9_]*(?:\.[A-Za-z0-9_]+)+)\s*\}\}/g;

/**
 * The pages' sources with every quoted scenario value replaced by its text (value and unit, as the scenario file
 * holds it now), all resolved in one Python process; a PageError at the first quote that names no file or field.
 */
function quoteScenarioValues(options, sources) {
  const found = [];
  for (const [file, source] of sources) {
    for (const m of source.matchAll(QUOTE)) found.push({ file, line: source.slice(0, m.index).split("\n").length, ref: m[1] });
  }
  if (!found.length) return sources;
  const texts = quotesCached(options, options.cacheStore, options.scenarios, found); // only those not in the cache run
  texts.forEach((t, k) => {
    if (t.error) throw new PageError(found[k].file, found[k].line, t.error);
  });
  let k = 0;
  return new Map([...sources].map(([file, source]) => [file, source.replace(QUOTE, () => texts[k++].text)]));
}

function readChapters(md, options) {
  const dir = options.pages;
  const files = fs.readdirSync(dir).filter((f) => f.endsWith(".md")).sort();
  const sources = quoteScenarioValues(options, new Map(files.map((name) => {
    const file = path.relative(ROOT, path.join(dir, name)); // pages/NAME.md for the lab's own
    return [file, fs.readFileSync(path.resolve(ROOT, file), "utf8")];
  })));
  const chapters = files.map((name) => {
    const file = path.relative(ROOT, path.join(dir, name));
    const source = sources.get(file);
    const { front, body, bodyLine } = splitFrontMatter(source, file);
    const slug = front.slug || name.replace(/^\d+[-_]/, "").replace(/\.md$/, "");
    const steps = splitSteps(body, bodyLine, file);
    return { file, front, slug, steps, version: hashOf(source), titleHtml: renderInline(md, front.title, file, 1),
      summaryHtml: front.summary ? renderInline(md, front.summary, file, 1) : "" };
  });
  chapters.sort((a, b) => a.front.order - b.front.order);
  const slugs = new Set();
  for (const c of chapters) {
    if (slugs.has(c.slug)) throw new PageError(c.file, 1, `two chapters share the slug "${c.slug}"`);
    slugs.add(c.slug);
  }
  return chapters;
}

/**
 * Build the site into `--out`, never leaving it broken: the pages are written into a staging folder beside it
 * (`<out>.staging-<pid>`), which replaces the old site only once the whole build has succeeded (two renames, a few
 * milliseconds apart); a failed build removes its staging folder and leaves the site that was there, so a running
 * `npm start` keeps serving the last good course while its author mends the mistake.
 */
export function build(argv = []) {
  const options = parseArgs(argv);
  const site = options.out;
  const staging = `${site}.staging-${process.pid}`;
  fs.rmSync(staging, { recursive: true, force: true });
  options.out = staging;
  // what CPython computed for earlier builds, reused where its inputs are unchanged (lab/build/cache.mjs)
  const cache = new BuildCache({ dir: options.cache, python: options.python, root: ROOT });
  options.cacheStore = cache;
  try {
    const result = buildInto(options, site);
    swapIn(staging, site);
    options.out = site;
    cache.finish();
    return { ...result, options, cache: cache.stats, coreChanged: Boolean(cache.coreChanged) };
  } catch (error) {
    fs.rmSync(staging, { recursive: true, force: true });
    cache.abandon();
    throw error;
  }
}

/** Replace the folder `site` by `staging` (the old site removed after the swap). */
function swapIn(staging, site) {
  const old = `${site}.old-${process.pid}`;
  fs.rmSync(old, { recursive: true, force: true });
  if (fs.existsSync(site)) fs.renameSync(site, old);
  fs.renameSync(staging, site);
  fs.rmSync(old, { recursive: true, force: true });
}

function buildInto(options, site) {
  const started = Date.now();
  const log = (text) => console.log(`build: ${text}`);
  fs.mkdirSync(path.join(options.out, "data"), { recursive: true });
  log(`site into ${path.relative(ROOT, site) || "."} (runtime ${options.runtime}; staged in ${path.basename(options.out)} until it succeeds)`);
  const { importMap, packages } = copyAssets(options.out);
  log(`assets copied (meshcat viewer, uPlot, KaTeX, Pyodide ${PYODIDE_BUNDLED} subset, ${Object.keys(packages).length} npm modules: ` +
    `${Object.entries(packages).filter(([name]) => name.startsWith("@codemirror/")).map(([n, v]) => `${n}@${v}`).join(" ")} ...)`);
  const pymunk = copyPymunkWheel(options.out, options.runtime);
  if (pymunk) log(`pymunk ${pymunk.version} wheel copied to ${pymunk.wheelURL} (${pymunk.bytes} bytes) for the cdn runtime`);
  const coreURL = packCore(options, options.out);
  if (options.cacheStore.coreChanged) {
    log("py_core/mmlab (or the Python, NumPy, PyYAML or pymunk version) changed since the last build: every bake, table " +
      "and figure is computed again");
  }
  schemaCached(options, options.cacheStore, path.join(options.out, "data", "scenario.schema.json"));
  const config = {
    runtime: options.runtime, cdnURL: CDN_URL, bundledURL: `pyodide/${PYODIDE_BUNDLED}/`, coreURL,
    workerURL: "assets/lab/runtime/py_worker.js", runTimeLimitMs: 20000,
    pyodide: { bundled: PYODIDE_BUNDLED, cdn: PYODIDE_CDN },
    ...(pymunk ? { pymunk } : {}),
    ...(options.runtime === "bundled" ? {} : { cdnIntegrity: cdnCoreIntegrity() }),
  };
  const exercises = readExercises(options);
  const figureNames = figureNamesCached(options, options.cacheStore);
  const md = createRenderer({ exercises, figures: figureNames });
  const figures = []; // every figure widget, drawn at once after the pages (mmlab figures)
  const chapters = readChapters(md, options);
  const writtenExercises = new Map();
  let claims = null; // the thesis's claims, measured at the first claims widget (mmlab claims)
  const bakes = []; // every scenario widget's bake request, run at once after the pages (bakeAll)
  chapters.forEach((chapter, index) => {
    const widgets = [];
    const anchors = []; // explicit {#id} anchors of the chapter's headings, unique in the chapter
    chapter.htmlSteps = chapter.steps.map((step) => {
      const first = widgets.length;
      const html = renderStep(md, step, chapter.file, widgets, anchors);
      for (const widget of widgets.slice(first)) widget.stepTitle = step.title;
      return { ...step, html, searchHtml: html, titleHtml: renderInline(md, step.title, chapter.file, step.line) };
    });
    for (const anchor of anchors) {
      const step = chapter.steps.find((s) => s.id === anchor.id || `${s.id}-title` === anchor.id);
      if (step) throw new PageError(chapter.file, anchor.line, `{#${anchor.id}}: the id of step ${step.number} ("${step.title}") already`);
    }
    const ids = new Set();
    for (const widget of widgets) {
      if (ids.has(widget.id)) throw new PageError(chapter.file, widget.line, `two widgets share the id "${widget.id}"`);
      ids.add(widget.id);
      const t0 = Date.now();
      if (widget.type === "exercise") {
        const exercise = exercises[widget.exercise];
        widget.html = exerciseHtml(widget, exercise, exerciseWidget(md, options.out, exercise, writtenExercises));
        log(`exercise ${chapter.file} "${widget.id}" from exercises/${widget.exercise} (${exercise.checks.length} checks)`);
        continue;
      }
      if (widget.type === "figure") {
        const number = `${index + 1}.${figures.filter((f) => f.chapterFile === chapter.file).length + 1}`;
        widget.chapterFile = chapter.file;
        figures.push(widget);
        widget.html = figureHtml(md, chapter, widget, number);
        continue;
      }
      if (widget.type === "results") {
        widget.html = resultsTable(options, options.out, chapter, widget);
        log(`measured ${chapter.file} results "${widget.id}" over ${widget.runs.length} runs (${Date.now() - t0} ms)`);
        continue;
      }
      if (widget.type === "claims") {
        const measured = claims === null;
        if (measured) claims = measureClaims(options, options.out, `${chapter.file}:${widget.line}: widget "${widget.id}"`);
        widget.html = claimsTable(claims, widget);
        log(`${measured ? "measured" : "reused"} ${chapter.file} claims "${widget.id}": ${claims.length} claims (${Date.now() - t0} ms)`);
        continue;
      }
      widget.payload = bakeRequest(options, chapter, widget, bakes, md);
      chapter.bakedFiles = [...(chapter.bakedFiles || []), bakes[bakes.length - 1].out];
    }
    for (const step of chapter.htmlSteps) {
      step.searchHtml = searchableHtml(step.searchHtml, widgets, (w) => (w.caption ? renderInline(md, w.caption, chapter.file, w.line) : ""));
      step.html = step.html.replace(/@@WIDGET(\d+)@@/g, (_, k) => {
        const w = widgets[Number(k)];
        if (w.type === "figure") return w.html;
        if (w.type === "results" || w.type === "exercise" || w.type === "claims") return w.html + (w.caption ? `<p class="widget-caption">${renderInline(md, w.caption, chapter.file, w.line)}</p>` : "");
        return `<div class="widget" data-widget="${w.type}" data-payload="${w.payload}" id="widget-${w.id}">` +
          `<p class="widget-loading">Loading the baked run of <code>scenarios/${w.scenario}</code>…</p></div>` +
          (w.caption ? `<p class="widget-caption">${renderInline(md, w.caption, chapter.file, w.line)}</p>` : "");
      });
    }
    chapter.hasWidgets = widgets.some((w) => w.type === "scenario" || w.type === "exercise"); // they use the runtime
    chapter.hasMeshcat = widgets.some((w) => w.type === "scenario");
    chapter.index = index;
  });
  const figuresStarted = Date.now();
  const drawn = drawFigures(options, figures);
  log(`drew ${drawn} of ${new Set(figures.map((f) => f.figure)).size} figure(s) in one Python process, the others from the cache ` +
    `(${Date.now() - figuresStarted} ms)`);
  const bakeStarted = Date.now();
  const baked = bakeAll(options, bakes);
  log(`baked ${baked} of ${bakes.length} widgets in one Python process, the others from the cache (${Date.now() - bakeStarted} ms)`);
  config.search = writeSearchIndex(options.out, chapters);
  log(`search index: ${chapters.reduce((n, c) => n + c.htmlSteps.length, 0)} steps, ${config.search.bytes} bytes (data/search-index.json)`);
  // each page's modules, preloaded (lab/build/preload.mjs): page.js's and search.js's graph, and the exercise
  // widget's (which page.js imports at once where a page has an exercise) on a page with an exercise
  const pageModules = moduleGraph(options.out, ["assets/lab/page.js", "assets/lab/chapter/search.js"], importMap);
  const editorModules = moduleGraph(options.out, ["assets/lab/widgets/exercise_widget.js"], importMap).filter((m) => !pageModules.includes(m));
  const modules = (withEditor) => (withEditor ? [...pageModules, ...editorModules] : pageModules);
  // the pages are written once the bakes are: a page whose baked runs pymunk drew loads pymunk with NumPy (prefetch)
  for (const chapter of chapters) {
    const prefetch = Boolean(pymunk) && (chapter.bakedFiles || []).some(drawnByPymunk);
    const pageConfig = prefetch ? { ...config, pymunk: { ...pymunk, prefetch } } : config;
    if (prefetch) log(`${chapter.file}: its baked runs were drawn by pymunk; the cdn runtime loads pymunk with NumPy`);
    fs.writeFileSync(path.join(options.out, `${chapter.slug}.html`), chapterPage({ chapter, index: chapter.index, chapters, config: pageConfig, importMap, modules }));
  }
  fs.writeFileSync(path.join(options.out, "index.html"), indexPage({ chapters, config, importMap,
    modules: moduleGraph(options.out, ["assets/lab/page.js", "assets/lab/chapter/search.js", "assets/lab/chapter/index_progress.js"], importMap) }));
  fs.writeFileSync(path.join(options.out, POLICY_FILE), `${sitePolicyFor(importMap)}\n`); // the pages' policy, for a host's header
  log(`${chapters.length} chapter(s) and the index written in ${((Date.now() - started) / 1000).toFixed(1)} s`);
  log(`computed under CPython: ${statsText(options.cacheStore.stats)}; the rest reused from ${path.relative(ROOT, options.cache) || options.cache}`);
  return { chapters };
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  try {
    build(process.argv.slice(2));
  } catch (error) {
    console.error(`build failed: ${error.message}`);
    process.exit(error instanceof PageError || error instanceof OptionError ? 2 : 1);
  }
}
