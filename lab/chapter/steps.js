// Step-by-step reading of a chapter: one step shown at a time, previous/next, a progress
// marker, deep links (#<step-id>, #step-<n>, or the id of an element inside a step, such as an
// anchored heading: its step is shown and the element scrolled to), and the steps visited so far
// remembered per chapter and content version.  Without JavaScript every step shows, in order.
// The visited steps are stored as a JSON list of step ids; a stored value that is not one (edited by
// hand, left by another version, cut short) is dropped and removed, never fatal: ids that are not
// this chapter's steps are ignored.

import { pageStorage, readStored } from "../dom.js";

// the longest stored list [characters]: this chapter's step ids as JSON, with room to spare
const STORED_IDS_MARGIN = 1000;

export class ChapterSteps {
  constructor(article) {
    this.article = article;
    this.steps = [...article.querySelectorAll("section.step")];
    this.links = [...article.querySelectorAll(".step-list a")];
    this.counter = article.querySelector(".step-progress .current");
    this.bar = article.querySelector(".step-progress progress");
    this.showAll = article.querySelector(".show-all");
    this.storageKey = `mmlab:visited:${article.dataset.chapter}:${article.dataset.version}`;
    this.storage = pageStorage();
    this.visited = new Set(this.load());
    article.classList.add("stepwise");
    window.addEventListener("hashchange", () => this.go(this.fromHash()));
    document.addEventListener("keydown", (event) => this.onKey(event));
    if (this.showAll) {
      this.showAll.addEventListener("change", () => {
        article.classList.toggle("stepwise", !this.showAll.checked);
        this.announce();
      });
    }
    this.go(this.fromHash(), { scroll: false });
  }

  /** The ids of the steps visited before (this chapter's steps only); a stored value that is not a list of ids is removed. */
  load() {
    const ids = new Set(this.steps.map((step) => step.id));
    const maxChars = JSON.stringify([...ids]).length + STORED_IDS_MARGIN;
    const clean = (value) => (Array.isArray(value) && value.every((id) => typeof id === "string")
      ? value.filter((id) => ids.has(id)) : null);
    const { value, problem } = readStored(this.storage, this.storageKey, clean, { maxChars });
    if (problem) console.info(`mmlab: ${problem}`);
    return value || [];
  }

  save() {
    try {
      this.storage.setItem(this.storageKey, JSON.stringify([...this.visited]));
    } catch (error) {
      // storage may be full or disabled; progress marks are a convenience
    }
  }

  fromHash() {
    const hash = decodeURIComponent(location.hash.slice(1));
    const byNumber = /^step-(\d+)$/.exec(hash);
    if (byNumber) return Math.min(Math.max(Number(byNumber[1]) - 1, 0), this.steps.length - 1);
    const index = this.steps.findIndex((s) => s.id === hash || s.querySelector(`[id="${CSS.escape(hash)}"]`));
    return index >= 0 ? index : 0;
  }

  go(index, { scroll = true } = {}) {
    this.index = index;
    this.steps.forEach((step, i) => step.classList.toggle("current", i === index));
    this.links.forEach((link, i) => {
      link.classList.toggle("current", i === index);
      link.toggleAttribute("aria-current", i === index);
    });
    this.visited.add(this.steps[index].id);
    this.save();
    this.links.forEach((link, i) => link.classList.toggle("visited", this.visited.has(this.steps[i].id)));
    this.announce();
    this.steps[index].dispatchEvent(new CustomEvent("step-shown", { bubbles: true }));
    const target = this.innerTarget(index);
    if (target) target.scrollIntoView({ block: "start" });
    else if (scroll && this.article.classList.contains("stepwise")) this.article.scrollIntoView({ block: "start" });
  }

  /** The element inside step `index` that the hash names (an anchored item), or null for the step itself. */
  innerTarget(index) {
    const hash = decodeURIComponent(location.hash.slice(1));
    if (!hash || /^step-\d+$/.test(hash)) return null;
    return this.steps[index].querySelector(`[id="${CSS.escape(hash)}"]`);
  }

  announce() {
    if (this.counter) this.counter.textContent = String(this.index + 1);
    if (this.bar) this.bar.value = this.index + 1;
  }

  onKey(event) {
    const target = event.target;
    if (target && (target.isContentEditable || /^(INPUT|SELECT|TEXTAREA|BUTTON)$/.test(target.tagName))) return;
    if (event.altKey || event.ctrlKey || event.metaKey) return;
    // inside a region that scrolls (a wide table, a view's canvas) the arrow keys are the region's
    if (target && target.closest && target.closest("[role=region], canvas, [data-keys]")) return;
    if (event.key === "ArrowRight" && this.index < this.steps.length - 1) location.hash = this.steps[this.index + 1].id;
    if (event.key === "ArrowLeft" && this.index > 0) location.hash = this.steps[this.index - 1].id;
  }
}
