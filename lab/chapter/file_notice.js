// A chapter opened from disk (a file:// URL) cannot load its modules, its baked runs, its code
// editor or Python: browsers refuse module scripts, fetch and workers to file:// pages (Chromium
// blocks lab/page.js itself).  This script says so in place of each "Loading…" and in the runtime
// status line, with the command that serves the site.  It has no imports or exports, so it runs
// as the classic script every page loads in its <head> (browsers do run those from disk).
// The reading itself (text, math, step navigation where modules run) stays as it is.

(function fileNotice() {
  if (typeof location === "undefined" || location.protocol !== "file:") return;
  const HOW = "Serve the site instead: in the lab's folder run npm start, then open http://127.0.0.1:8000/ " +
    "(any static web server of the built folder works too).";
  function show() {
    const root = document.documentElement;
    if (root.dataset.fileNotice === "shown") return;
    root.dataset.fileNotice = "shown";
    const banner = document.createElement("div");
    banner.className = "file-notice widget-notice";
    banner.setAttribute("role", "alert");
    banner.innerHTML = "<p><strong>This page was opened from a file on disk (file://).</strong> Browsers do not let such a page " +
      "load its simulations, code editor or Python, so none of them is shown here; the text and the math are.</p><p></p>";
    banner.lastChild.textContent = HOW;
    const main = document.querySelector("main") || document.body;
    main.insertBefore(banner, main.firstChild);
    for (const placeholder of document.querySelectorAll(".widget-loading, .exercise-loading")) {
      const note = document.createElement("p");
      note.className = "widget-notice";
      note.textContent = "Not available from a file:// page. " + HOW;
      const host = placeholder.closest("[data-widget]");
      if (host) host.dataset.state = "file";
      placeholder.replaceWith(note);
    }
    const status = document.getElementById("runtime-status");
    if (status) {
      status.dataset.state = "file";
      status.textContent = "Python cannot run in a page opened from disk (file://): serve the site with npm start.";
    }
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", show);
  else show();
})();
