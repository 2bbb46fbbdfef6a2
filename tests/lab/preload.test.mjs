// The page's preload hints (lab/build/preload.mjs) without a browser: the module graph followed through relative
// imports and the import map, a module the site lacks or a name the map lacks refused with the importer named, and
// the hints in a built page (tests/e2e/page_load.test.mjs checks in Chromium that each is fetched once, early).

import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { test } from "node:test";

import { moduleGraph, payloadsOf, PreloadError, preloadLinks } from "../../lab/build/preload.mjs";

function site(files) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-preload-"));
  for (const [name, text] of Object.entries(files)) {
    fs.mkdirSync(path.dirname(path.join(dir, name)), { recursive: true });
    fs.writeFileSync(path.join(dir, name), text);
  }
  return dir;
}

const MAP = { imports: { uplot: "./assets/vendor/npm/uplot@1/dist/uPlot.esm.js" } };

test("the graph: relative imports against their module, bare names through the map, each module once, dynamic imports left", () => {
  const dir = site({
    "assets/lab/page.js": 'import { a } from "./views/a.js";\nimport "./views/b.js";\nconst later = () => import("./widgets/editor.js");\n',
    "assets/lab/views/a.js": 'import uPlot from "uplot";\nimport { b } from "./b.js";\nexport const a = 1;\n',
    "assets/lab/views/b.js": 'export { c } from "../dom.js";\n',
    "assets/lab/dom.js": "export const c = 3;\n",
    "assets/lab/widgets/editor.js": "export const e = 4;\n",
    "assets/vendor/npm/uplot@1/dist/uPlot.esm.js": "export default 1;\n",
  });
  assert.deepEqual(moduleGraph(dir, ["assets/lab/page.js"], MAP), [
    "assets/lab/page.js", "assets/lab/views/a.js", "assets/vendor/npm/uplot@1/dist/uPlot.esm.js", "assets/lab/views/b.js",
    "assets/lab/dom.js"]);
  assert.deepEqual(moduleGraph(dir, ["assets/lab/widgets/editor.js"], MAP), ["assets/lab/widgets/editor.js"]);
});

test("a module the site lacks, a name the map lacks, or a URL from elsewhere fails naming the importing module", () => {
  const dir = site({
    "assets/lab/page.js": 'import "./missing.js";\n',
    "assets/lab/bare.js": 'import "left-pad";\n',
    "assets/lab/far.js": 'import "https://example.org/x.js";\n',
  });
  assert.throws(() => moduleGraph(dir, ["assets/lab/page.js"], MAP), (e) => e instanceof PreloadError &&
    e.message === "assets/lab/page.js imports assets/lab/missing.js, which the site does not hold");
  assert.throws(() => moduleGraph(dir, ["assets/lab/bare.js"], MAP), /assets\/lab\/bare\.js imports "left-pad", which the import map does not hold/);
  assert.throws(() => moduleGraph(dir, ["assets/lab/far.js"], MAP), /assets\/lab\/far\.js imports "https:\/\/example\.org\/x\.js": only the site's own modules/);
  assert.throws(() => moduleGraph(dir, ["assets/lab/none.js"], MAP), /the page loads assets\/lab\/none\.js, which the site does not hold/);
});

test("payloads: each widget's data-payload once, in page order; links: module preloads and CORS fetch preloads", () => {
  const html = '<div class="widget" data-widget="scenario" data-payload="data/a.json" id="widget-a"></div>' +
    '<div class="exercise-widget" data-widget="exercise" data-exercise="x" data-payload="data/exercise--x.json?v=1" id="w"></div>' +
    '<div data-payload="data/not-a-widget.json"></div><div data-widget="scenario" data-payload="data/a.json"></div>';
  assert.deepEqual(payloadsOf(html), ["data/a.json", "data/exercise--x.json?v=1"]);
  assert.equal(preloadLinks({ modules: ["assets/lab/a.js"], payloads: ["data/a.json"] }),
    '<link rel="modulepreload" href="assets/lab/a.js">\n<link rel="preload" href="data/a.json" as="fetch" crossorigin>');
});

test("the built chapter pages: after the import map, every static module of page.js hinted once, every widget's data", { skip: !process.env.MMLAB_SITE && "needs the built site (MMLAB_SITE)" }, () => {
  const dir = process.env.MMLAB_SITE;
  const importMap = JSON.parse(/<script type="importmap">([^<]*)<\/script>/.exec(fs.readFileSync(path.join(dir, "index.html"), "utf8"))[1]);
  const graph = moduleGraph(dir, ["assets/lab/page.js", "assets/lab/chapter/search.js"], importMap);
  for (const file of fs.readdirSync(dir).filter((f) => f.endsWith(".html") && f !== "index.html")) {
    const html = fs.readFileSync(path.join(dir, file), "utf8");
    const hinted = [...html.matchAll(/<link rel="modulepreload" href="([^"]+)">/g)].map((m) => m[1]);
    assert.equal(new Set(hinted).size, hinted.length, `${file}: a module hinted twice`);
    for (const url of graph.filter((m) => !m.endsWith("/page.js") && !m.endsWith("/search.js"))) assert.ok(hinted.includes(url), `${file}: ${url} not hinted`);
    assert.ok(html.indexOf("modulepreload") > html.indexOf('<script type="importmap">'), `${file}: a module hint before the import map`);
    const fetched = [...html.matchAll(/<link rel="preload" href="([^"]+)" as="fetch" crossorigin>/g)].map((m) => m[1]);
    assert.deepEqual(fetched, payloadsOf(html), `${file}: the data hints are not the widgets' payloads`);
    assert.ok(html.includes('<script src="assets/lab/chapter/parse_steps.js"></script>'), `${file}: no parse-time step script`);
  }
});
