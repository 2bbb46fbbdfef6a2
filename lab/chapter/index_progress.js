// The index page's progress marks: each chapter's entry says how many of its steps this browser has visited, as
// text and as a <progress> bar (named "Chapter N: steps visited"), or that the chapter is not begun yet.
//
// The visited steps are the ones the chapter page remembers (lab/chapter/steps.js): a JSON list of step ids in
// localStorage under `mmlab:visited:<chapter slug>:<chapter version>`, so a chapter whose text changed starts
// afresh, as its page does.  Each entry carries its slug, version and step ids (lab/build/templates.mjs,
// indexPage).  A stored value that is not a list of ids is dropped (lab/dom.js readStored), never fatal; ids that
// are not the chapter's steps do not count.

import { pageStorage, readStored } from "../dom.js";

// the longest stored list [characters] accepted: the chapter's own ids as JSON, with the margin steps.js allows
const STORED_IDS_MARGIN = 1000;

/** The number of `stepIds` listed in `value` (a stored list of ids), or null when `value` is not such a list. */
export function visitedCount(value, stepIds) {
  if (!Array.isArray(value) || !value.every((id) => typeof id === "string")) return null;
  const known = new Set(stepIds);
  return new Set(value.filter((id) => known.has(id))).size;
}

/** The sentence an entry shows: "Not begun", "2 of 9 steps visited", "All 9 steps visited". */
export function progressText(visited, total) {
  if (visited === 0) return `Not begun (${total} steps)`;
  if (visited >= total) return `All ${total} steps visited`;
  return `${visited} of ${total} steps visited`;
}

function showProgress(entry, storage) {
  let stepIds;
  try {
    stepIds = JSON.parse(entry.dataset.steps);
  } catch (error) {
    return; // the page itself is damaged; the entry keeps its plain step count
  }
  const key = `mmlab:visited:${entry.dataset.chapter}:${entry.dataset.version}`;
  const maxChars = JSON.stringify(stepIds).length + STORED_IDS_MARGIN;
  let visited = 0;
  const { value, problem } = readStored(storage, key, (stored) => visitedCount(stored, stepIds), { maxChars });
  if (problem) console.info(`mmlab: ${problem}`);
  if (value !== null) visited = value;
  const bar = entry.querySelector("progress");
  bar.max = stepIds.length;
  bar.value = visited;
  entry.querySelector(".progress-text").textContent = progressText(visited, stepIds.length);
  entry.dataset.visited = String(visited);
  entry.hidden = false;
}

if (typeof document !== "undefined" && location.protocol !== "file:") {
  const storage = pageStorage();
  for (const entry of document.querySelectorAll(".chapter-progress[data-chapter]")) showProgress(entry, storage);
}
