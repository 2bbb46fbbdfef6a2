// The open page follows npm start's builds (lab/build/watch.mjs): after a good build it reloads (its URL, hash and
// so its step kept); after a failed one it shows the build's own error in a banner above the content it already
// has, until the next good build.
//
// Only the dev server offers this: it sends each page with `Server-Timing: mmlab-live;desc="<build id>"`, which
// the page reads from its navigation timing entry, and serves the builds' state as Server-Sent Events at
// __mmlab/events (lab/build/serve.mjs).  A page from any other host (a static host, file://) has no such entry,
// so this module does nothing there: no request, no console message.

const EVENTS = "__mmlab/events";

/** The build id the dev server sent this page with, or null when another host served it. */
export function servedBuild(performanceApi = globalThis.performance) {
  const entries = performanceApi && performanceApi.getEntriesByType ? performanceApi.getEntriesByType("navigation") : [];
  const timing = entries.length && entries[0].serverTiming ? entries[0].serverTiming.find((t) => t.name === "mmlab-live") : null;
  return timing ? timing.description : null;
}

/** The banner of a failed build: its message and the lines that say which file, which field and why. */
function showBanner(error) {
  let banner = document.getElementById("mmlab-build-banner");
  if (!banner) {
    banner = document.createElement("div");
    banner.id = "mmlab-build-banner";
    banner.className = "build-banner";
    banner.setAttribute("role", "alert");
    const title = document.createElement("p");
    title.className = "build-banner-title";
    title.textContent = "The last build failed; this page still shows the last good build. Fix the file and save: " +
      "the page reloads when a build succeeds.";
    const text = document.createElement("pre");
    text.className = "build-banner-error";
    banner.append(title, text);
    document.body.insertBefore(banner, document.body.firstChild);
  }
  const lines = [error && error.message ? error.message : "the build failed", ...((error && error.details) || [])];
  banner.querySelector(".build-banner-error").textContent = lines.join("\n");
}

function hideBanner() {
  const banner = document.getElementById("mmlab-build-banner");
  if (banner) banner.remove();
}

/** Follow the dev server's builds, when it served this page. */
export function followBuilds() {
  const served = servedBuild();
  if (served === null || typeof EventSource === "undefined") return null;
  const source = new EventSource(EVENTS);
  source.addEventListener("state", (event) => {
    let state;
    try {
      state = JSON.parse(event.data);
    } catch (error) {
      return;
    }
    if (state.build !== served) { // a newer good build is served: load it (a failed build since is shown then)
      source.close();
      location.reload();
    } else if (!state.ok) showBanner(state.error);
    else hideBanner();
  });
  return source;
}

followBuilds();
