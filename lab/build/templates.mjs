// HTML templates of the site: the index and a chapter page.  Every URL is relative.

import { escapeHtml } from "../dom.js";
import { contentSecurityPolicy } from "./csp.mjs";
import { payloadsOf, preloadLinks } from "./preload.mjs";

// The import map sends the npm packages' names to their files (lab/build/vendor_modules.mjs); it must
// come before the first module script.  "</" is escaped so no text in it can end the script element.
function importMapText(importMap) {
  return importMap ? JSON.stringify(importMap).replace(/<\//g, "<\\/") : "";
}

function importMapScript(importMap) {
  return importMap ? `<script type="importmap">${importMapText(importMap)}</script>\n` : "";
}

/** The site's Content-Security-Policy (lab/build/csp.mjs): the import map is the one inline script that runs. */
export function sitePolicyFor(importMap) {
  return contentSecurityPolicy(importMap ? [importMapText(importMap)] : []);
}

/**
 * The page's <head>.  `preload` (lab/build/preload.mjs): {modules, payloads} to hint after the import map (a module
 * preload before it would be resolved without it); the modules the head's own script tags load are not repeated.
 */
function head({ title, config, withWidgets, withMeshcat = withWidgets, importMap, modules = [], preload = {}, withSteps = false }) {
  const scripts = ["assets/lab/page.js", "assets/lab/chapter/search.js", ...modules];
  const hints = preloadLinks({ modules: (preload.modules || []).filter((m) => !scripts.includes(m)), payloads: preload.payloads });
  return `<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="${escapeHtml(sitePolicyFor(importMap))}">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>${escapeHtml(title)} · Mobile Manipulator Lab</title>
<link rel="stylesheet" href="assets/vendor/katex/katex.min.css">
<link rel="stylesheet" href="assets/vendor/uplot/uPlot.min.css">
<link rel="stylesheet" href="assets/static/lab.css">
<link rel="icon" href="assets/static/favicon.svg" type="image/svg+xml">
<script type="application/json" id="mmlab-config">${JSON.stringify(config)}</script>
${importMapScript(importMap)}${hints ? `${hints}\n` : ""}${withMeshcat ? '<script defer src="assets/vendor/meshcat/main.min.js"></script>\n' : ""}<script src="assets/lab/chapter/file_notice.js"></script>
${withSteps ? '<script src="assets/lab/chapter/parse_steps.js"></script>\n' : ""}${scripts.map((m) => `<script type="module" src="${m}"></script>\n`).join("")}</head>`;
}

function siteHeader(withWidgets) {
  return `<header class="site">
  <a class="home" href="index.html">Mobile Manipulator Lab</a>
  <div class="site-search" role="search" aria-label="Search the chapters" hidden>
    <label for="site-search-box">Search</label>
    <input id="site-search-box" type="search" autocomplete="off" spellcheck="false" aria-describedby="site-search-status"
      aria-controls="site-search-results" placeholder="a word from the chapters">
    <div class="search-panel" hidden>
      <p id="site-search-status" class="search-status" aria-live="polite"></p>
      <ol id="site-search-results" class="search-results" aria-label="Search results" hidden></ol>
    </div>
  </div>
  ${withWidgets ? '<span id="runtime-status" class="runtime-status" data-state="idle" aria-live="polite"></span>' : ""}
</header>`;
}

// A table in a step (a Markdown table, an exercise statement's, the measured results and claims) scrolls sideways
// inside its own box when it is wider than the column: a region a keyboard can focus (tabindex) and a screen
// reader names after the heading it comes under.  The results and claims widgets are already such a box; a bare
// table gets one around it.  The name is "Table under <heading>" ("Table 2 under ..." for the next one), so no two
// regions of a page share a name, nor a table region its step's (axe's landmark-unique).
const TABLE_OR_HEADING = /<h[2-6] id="([^"]+)"|(<div class="(?:results|claims)-table"[^>]*)>(<table>[\s\S]*?<\/table>)|<table>[\s\S]*?<\/table>/g;

export function scrollableTables(html, headingId) {
  let under = headingId;
  let count = 0; // tables under the current heading
  return html.replace(TABLE_OR_HEADING, (match, heading, widgetDiv, widgetTable) => {
    if (heading) {
      under = heading;
      count = 0;
      return match;
    }
    count += 1;
    const label = `${under}-table-${count}`;
    const region = `role="region" tabindex="0" aria-labelledby="${label} ${under}"`;
    const name = `<span id="${label}" hidden>Table${count > 1 ? ` ${count}` : ""} under</span>`;
    if (widgetDiv) return `${widgetDiv} ${region}>${name}${widgetTable}`;
    return `<div class="table-scroll" ${region}>${name}${match}</div>`;
  });
}

/** A chapter's page; `modules(withEditor)` the module graph to preload (with the exercise widget's when it has one). */
export function chapterPage({ chapter, index, chapters, config, importMap, modules = () => [] }) {
  const steps = chapter.htmlSteps;
  const previous = chapters[index - 1];
  const next = chapters[index + 1];
  const stepList = steps.map((s) => `<li><a href="#${s.id}" data-step="${s.number}">${s.titleHtml}</a></li>`).join("\n      ");
  const sections = steps.map((s, i) => `
    <section class="step" id="${s.id}" data-step="${s.number}" aria-labelledby="${s.id}-title">
      <h2 id="${s.id}-title"><a class="anchor" href="#${s.id}" title="Link to this step">${s.number}.</a> ${s.titleHtml}</h2>
      ${scrollableTables(s.html, `${s.id}-title`)}
      <nav class="step-nav" aria-label="Step ${s.number}: previous and next">
        ${i > 0 ? `<a class="prev" href="#${steps[i - 1].id}" rel="prev">← ${steps[i - 1].number}. ${steps[i - 1].titleHtml}</a>` : "<span></span>"}
        ${i < steps.length - 1 ? `<a class="next" href="#${steps[i + 1].id}" rel="next">${steps[i + 1].number}. ${steps[i + 1].titleHtml} →</a>` : (next ? `<a class="next" href="${next.slug}.html">Next chapter: ${next.titleHtml} →</a>` : "<span></span>")}
      </nav>
    </section>`).join("\n");
  const payloads = payloadsOf(steps.map((s) => s.html).join("\n"));
  const withEditor = steps.some((s) => s.html.includes('data-widget="exercise"'));
  const preload = { modules: modules(withEditor), payloads };
  return `${head({ title: chapter.front.title, config, withWidgets: chapter.hasWidgets, withMeshcat: chapter.hasMeshcat, importMap, preload, withSteps: true })}
<body>
<a class="skip-link" href="#${steps[0].id}">Skip to the chapter</a>
${siteHeader(chapter.hasWidgets)}
<main>
  <article class="chapter" data-chapter="${chapter.slug}" data-version="${chapter.version}">
    <p class="chapter-number">Chapter ${index + 1}</p>
    <h1>${chapter.titleHtml}</h1>
    <div class="step-progress" aria-live="polite">
      Step <span class="current">1</span> of <span class="total">${steps.length}</span>
      <progress max="${steps.length}" value="1" aria-label="position in the chapter"></progress>
      <label class="show-all-label"><input type="checkbox" class="show-all"> show all steps</label>
    </div>
    <nav class="step-list" aria-label="Steps of this chapter">
      <ol>
      ${stepList}
      </ol>
    </nav>
    ${sections}
  </article>
</main>
<footer class="site">
  ${previous ? `<a href="${previous.slug}.html">← ${previous.titleHtml}</a>` : ""}
  <a href="index.html">All chapters</a>
  ${next ? `<a href="${next.slug}.html">${next.titleHtml} →</a>` : ""}
</footer>
</body>
</html>
`;
}

export function indexPage({ chapters, config, importMap, modules = [] }) {
  const items = chapters.map((c, i) => `
    <li>
      <a href="${c.slug}.html"><span class="chapter-number">Chapter ${i + 1}</span> ${c.titleHtml}</a>
      ${c.summaryHtml ? `<p>${c.summaryHtml}</p>` : ""}
      <p class="meta">${c.steps.length} steps</p>
      <p class="chapter-progress" data-chapter="${c.slug}" data-version="${c.version}" data-steps="${escapeHtml(JSON.stringify(c.steps.map((s) => s.id)))}" hidden>
        <progress max="${c.steps.length}" value="0" aria-label="Chapter ${i + 1}: steps visited"></progress> <span class="progress-text"></span></p>
    </li>`).join("\n");
  return `${head({ title: "Chapters", config, withWidgets: false, importMap, modules: ["assets/lab/chapter/index_progress.js"], preload: { modules } })}
<body>
${siteHeader(false)}
<main class="index">
  <h1>Mobile Manipulator Lab</h1>
  <p class="lead">How tracked mobile manipulators are modelled and controlled, with live simulations that run in your browser.
  Every number in a simulation says where it comes from: the thesis (Mustafa 2016), a paper, or an assumption and its reason.</p>
  <ol class="chapters">
    ${items}
  </ol>
</main>
</body>
</html>
`;
}
