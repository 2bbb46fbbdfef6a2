// Preload hints for a page: the modules it will run and the widgets' data it will fetch.
//
// Without hints a browser learns of a module only when the module importing it has arrived (a waterfall as deep as
// the import chain: page.js -> widgets/scenario_widget.js -> views/plots.js -> views/plot_axes.js ...), and of a
// widget's baked data only when every module has loaded and page.js has run and mounted the widget.  On a network
// with a round trip of tens of milliseconds that is several round trips before the first baked run can be drawn.
// `<link rel="modulepreload">` for every module the page's entry modules import statically (followed through the
// whole graph), and `<link rel="preload" as="fetch" crossorigin>` for each widget's payload (the same request the
// widget makes: fetch() with its default CORS mode and same-origin credentials), let the browser ask for all of them
// while it parses the HTML.

import fs from "node:fs";
import path from "node:path";

import { isBare, staticImportsOf } from "./vendor_modules.mjs";

export class PreloadError extends Error {}

/**
 * The site-relative URLs ("assets/lab/views/plots.js") of `entries` and of every module they import statically,
 * entries first, then in the order found.  A relative specifier resolves against its module's URL, a bare one through
 * `importMap` (the site's map, whose targets are "./assets/..."); a module that is not in `siteDir`, or a bare name
 * the map does not hold, fails with the importing module named.
 */
export function moduleGraph(siteDir, entries, importMap) {
  const imports = (importMap && importMap.imports) || {};
  const found = [];
  const seen = new Set();
  const visit = (url, from) => {
    if (seen.has(url)) return;
    const file = path.join(siteDir, ...url.split("/"));
    if (!fs.existsSync(file)) throw new PreloadError(`${from ? `${from} imports` : "the page loads"} ${url}, which the site does not hold`);
    seen.add(url);
    found.push(url);
    for (const specifier of staticImportsOf(fs.readFileSync(file, "utf8"))) {
      let target;
      if (isBare(specifier)) {
        if (!(specifier in imports)) throw new PreloadError(`${url} imports "${specifier}", which the import map does not hold`);
        target = imports[specifier].replace(/^\.\//, "");
      } else if (/^\.{1,2}\//.test(specifier)) {
        target = path.posix.normalize(path.posix.join(path.posix.dirname(url), specifier));
      } else {
        throw new PreloadError(`${url} imports "${specifier}": only the site's own modules and the import map's can load`);
      }
      visit(target.split("?")[0], url);
    }
  };
  for (const entry of entries) visit(entry, null);
  return found;
}

/** The widgets' payload URLs in a chapter's HTML (their data-payload attributes), each once, in page order. */
export function payloadsOf(html) {
  return [...new Set([...html.matchAll(/\bdata-widget="[^"]*"[^>]*?\bdata-payload="([^"]+)"/g)].map((m) => m[1]))];
}

/** The <link> elements for `modules` and `payloads` (URLs already HTML-safe: the build made them). */
export function preloadLinks({ modules = [], payloads = [] }) {
  return [...modules.map((url) => `<link rel="modulepreload" href="${url}">`),
    ...payloads.map((url) => `<link rel="preload" href="${url}" as="fetch" crossorigin>`)].join("\n");
}
