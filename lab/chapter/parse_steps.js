// While the browser parses a chapter, only one step is laid out: the one the URL's #fragment names (or holds), else
// the first (static/lab.css, and the rule this script adds for the fragment).  A chapter's HTML holds every step
// (hundreds of KaTeX formulas), and the browser lays out what it has parsed every few dozen milliseconds until lab/chapter/steps.js, a module that runs only once parsing is done, shows
// one step at a time; laying out the whole chapter over and over cost the main thread about half a second of a
// page load before any baked run could be drawn.  This classic script runs in the <head>, before the body is
// parsed: it marks the document (html.steps-pending, styled in static/lab.css) and, at DOMContentLoaded, by which
// time steps.js has taken over (or could not load: from disk, or a network error), removes the mark, so that no step
// ever stays hidden by it.  It has no imports or exports.

(function parseSteps() {
  if (typeof document === "undefined") return;
  const root = document.documentElement;
  root.classList.add("steps-pending");
  document.addEventListener("DOMContentLoaded", () => root.classList.remove("steps-pending"), { once: true });
  // the step the #fragment names or holds, once its element has been parsed (the browser's :target is set only
  // after parsing); until then the first step.  A fragment that is not valid percent-encoding names no element.
  let id = "";
  try {
    id = decodeURIComponent(location.hash.slice(1));
  } catch (error) {
    id = "";
  }
  if (id && typeof CSS !== "undefined" && CSS.escape) {
    const target = `#${CSS.escape(id)}`;
    const style = document.createElement("style");
    style.textContent = `html.steps-pending article.chapter:has(${target}) section.step:first-of-type { display: none; }\n` +
      `html.steps-pending article.chapter section.step:is(${target}, :has(${target})) { display: block; }`;
    document.head.appendChild(style);
  }
})();
