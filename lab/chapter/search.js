// The search box in every page's header: a search over the chapters' text, built when the site is built
// (lab/build/search_index.mjs writes one document per step: chapter, step title, anchor and plain text).
//
// Nothing loads until the box is first focused: then the index (the page config's `search.indexURL`) and
// minisearch come in and the documents are indexed in the page (a few ms).  Typing searches as you type
// (words by prefix, small typos forgiven); the results are links to `<chapter>.html#<step>`, each with its
// chapter and a line of the step's text around the first word found.
// Keyboard: the box has a label; Enter searches at once and moves to the first result; the arrow keys
// (or Tab) move through the results; Escape closes them and returns to the box.

const MAX_RESULTS = 12;
const SNIPPET_CHARS = 140; // the line of text shown under a result [characters]
const TYPING_PAUSE_MS = 120;

function pageConfig() {
  const element = document.getElementById("mmlab-config");
  try {
    return element ? JSON.parse(element.textContent) : {};
  } catch (error) {
    return {};
  }
}

/** A line of `text` around the first of `terms` in it (or its start), at most `chars` characters, with ellipses. */
export function snippet(text, terms, chars = SNIPPET_CHARS) {
  const lower = text.toLowerCase();
  const at = terms.map((t) => lower.indexOf(t.toLowerCase())).filter((i) => i >= 0).sort((a, b) => a - b)[0];
  if (at === undefined || text.length <= chars) return text.length <= chars ? text : `${text.slice(0, chars).trimEnd()}…`;
  const start = Math.max(0, Math.min(at - Math.floor(chars / 3), text.length - chars));
  const piece = text.slice(start, start + chars).trim();
  return `${start > 0 ? "…" : ""}${piece}${start + chars < text.length ? "…" : ""}`;
}

export class SiteSearch {
  constructor(root, { indexURL }) {
    this.root = root;
    this.box = root.querySelector("input[type=search]");
    this.status = root.querySelector(".search-status");
    this.panel = root.querySelector(".search-panel");
    this.list = root.querySelector(".search-results");
    this.indexURL = indexURL;
    this.engine = null; // a promise of the MiniSearch index, made on first focus
    this.timer = null;
    this.query = "";
    root.hidden = false;
    this.box.addEventListener("focus", () => this.load(), { once: true });
    this.box.addEventListener("input", () => {
      clearTimeout(this.timer);
      this.timer = setTimeout(() => this.search(this.box.value), TYPING_PAUSE_MS);
    });
    this.box.addEventListener("keydown", (event) => this.onBoxKey(event));
    this.list.addEventListener("keydown", (event) => this.onListKey(event));
    this.list.addEventListener("click", (event) => {
      if (event.target.closest("a")) this.close({ focusBox: false });
    });
    document.addEventListener("click", (event) => {
      if (!this.root.contains(event.target)) this.close({ focusBox: false });
    });
  }

  /** Fetch the index and minisearch (once) and index the documents; resolves with the MiniSearch. */
  load() {
    if (!this.engine) {
      this.root.dataset.state = "loading";
      this.engine = (async () => {
        const [{ default: MiniSearch }, reply] = await Promise.all([import("minisearch"), fetch(this.indexURL)]);
        if (!reply.ok) throw new Error(`the search index ${this.indexURL} did not load (HTTP ${reply.status})`);
        const documents = await reply.json();
        const engine = new MiniSearch({
          fields: ["title", "text", "chapterTitle"],
          storeFields: ["title", "chapterTitle", "url", "text"],
          searchOptions: { boost: { title: 3, chapterTitle: 1.5 }, prefix: true, fuzzy: 0.2, combineWith: "AND" },
        });
        engine.addAll(documents);
        this.root.dataset.state = "ready";
        this.root.dataset.documents = String(documents.length);
        return engine;
      })();
      this.engine.catch((error) => {
        this.root.dataset.state = "failed";
        this.status.textContent = `Search is not available: ${error.message}`;
        this.panel.hidden = false;
      });
    }
    return this.engine;
  }

  async search(query) {
    this.query = query.trim();
    if (!this.query) {
      this.close({ focusBox: false });
      return [];
    }
    let engine;
    try {
      engine = await this.load();
    } catch (error) {
      return [];
    }
    if (query.trim() !== this.query) return []; // a newer query is on its way
    const results = engine.search(this.query).slice(0, MAX_RESULTS);
    this.show(results);
    return results;
  }

  show(results) {
    this.list.replaceChildren(...results.map((r) => {
      const item = document.createElement("li");
      const link = document.createElement("a");
      link.href = r.url;
      link.dataset.anchor = r.url.split("#")[1];
      const title = document.createElement("span");
      title.className = "search-title";
      title.textContent = r.title;
      const where = document.createElement("span");
      where.className = "search-chapter";
      where.textContent = r.chapterTitle;
      const line = document.createElement("span");
      line.className = "search-snippet";
      line.textContent = snippet(r.text, r.terms);
      link.append(title, where, line);
      item.append(link);
      return item;
    }));
    this.list.hidden = results.length === 0;
    this.panel.hidden = false;
    this.root.dataset.results = String(results.length);
    this.status.textContent = results.length
      ? `${results.length}${results.length === MAX_RESULTS ? " or more" : ""} result${results.length === 1 ? "" : "s"}: arrow keys to choose, Escape to close`
      : `No results for “${this.query}”`;
  }

  close({ focusBox = true } = {}) {
    this.panel.hidden = true;
    this.list.hidden = true;
    this.list.replaceChildren();
    this.status.textContent = "";
    delete this.root.dataset.results;
    if (focusBox) this.box.focus();
  }

  links() {
    return [...this.list.querySelectorAll("a")];
  }

  async onBoxKey(event) {
    if (event.key === "Escape") {
      event.preventDefault();
      this.box.value = "";
      this.close();
    } else if (event.key === "Enter") {
      event.preventDefault();
      clearTimeout(this.timer);
      const results = await this.search(this.box.value);
      if (results.length) this.links()[0].focus();
    } else if (event.key === "ArrowDown" && !this.list.hidden) {
      event.preventDefault();
      const first = this.links()[0];
      if (first) first.focus();
    }
  }

  onListKey(event) {
    const links = this.links();
    const at = links.indexOf(document.activeElement);
    if (event.key === "Escape") {
      event.preventDefault();
      this.close();
    } else if (event.key === "ArrowDown" || event.key === "ArrowUp") {
      event.preventDefault();
      const next = at + (event.key === "ArrowDown" ? 1 : -1);
      if (next < 0) this.box.focus();
      else if (links[Math.min(next, links.length - 1)]) links[Math.min(next, links.length - 1)].focus();
    }
  }
}

if (typeof document !== "undefined") {
  const root = document.querySelector(".site-search");
  const { search } = pageConfig();
  if (root && search && search.indexURL && location.protocol !== "file:") {
    window.mmlabSearch = new SiteSearch(root, { indexURL: search.indexURL }); // for the console and end-to-end tests
  }
}
