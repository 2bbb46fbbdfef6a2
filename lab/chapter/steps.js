// Step-by-step reading of a chapter: one step shown at a time, previous/next, a progress
// marker, deep links (#<step-id>, #step-<n>, or the id of an element inside a step, such as an
// anchored heading: its step is shown and the element scrolled to), and the steps visited so far
// remembered per chapter and content version.  Without JavaScript every step shows, in order.
// The visited steps are stored as a JSON list of step ids; a stored value that is not one (edited by
// hand, left by another version, cut short) is dropped and removed, never fatal: ids that are not
// this chapter's steps are ignored.  "Show all steps" is kept per chapter (a stored `true`; anything else is
// dropped).  The hash may carry widgets' changed controls after the step (lab/chapter/hash.js): only its first
// part names the step; a hash that names a widget and no step opens on the widget's step.

import { pageStorage, readStored } from "../dom.js";
import { parseHash } from "./hash.js";
import { focusableWhileScrolling } from "./scroll_regions.js";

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
    this.showAllKey = `mmlab:show-all:${article.dataset.chapter}`;
    this.storage = pageStorage();
    this.visited = new Set(this.load());
    article.classList.add("stepwise");
    window.addEventListener("hashchange", () => this.go(this.fromHash()));
    document.addEventListener("keydown", (event) => this.onKey(event));
    // the skip link (the page's first Tab stop) takes the focus to the step on show; its fragment, step 1, is
    // for a page without JavaScript, where every step shows
    const skip = document.querySelector("a.skip-link");
    if (skip) {
      skip.addEventListener("click", (event) => {
        event.preventDefault();
        this.focusStep();
      });
    }
    // a wide display equation is a box a keyboard can scroll (Tab to it, then the arrow keys, which are its own)
    focusableWhileScrolling(article);
    if (this.showAll) {
      if (this.loadShowAll()) {
        this.showAll.checked = true;
        article.classList.remove("stepwise");
      }
      this.showAll.addEventListener("change", () => {
        article.classList.toggle("stepwise", !this.showAll.checked);
        this.saveShowAll(this.showAll.checked);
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

  /** Whether "show all steps" was kept for this chapter; a stored value other than `true` is removed. */
  loadShowAll() {
    const { value, problem } = readStored(this.storage, this.showAllKey, (v) => (v === true ? true : null), { maxChars: 10 });
    if (problem) console.warn(`mmlab: ${problem}`);
    return value === true;
  }

  saveShowAll(on) {
    try {
      if (on) this.storage.setItem(this.showAllKey, "true");
      else this.storage.removeItem(this.showAllKey);
    } catch (error) {
      // storage may be full or disabled; the choice holds for this visit
    }
  }

  fromHash() {
    const { step: hash, widgets } = parseHash(location.hash);
    const byNumber = /^step-(\d+)$/.exec(hash);
    if (byNumber) return Math.min(Math.max(Number(byNumber[1]) - 1, 0), this.steps.length - 1);
    const inside = (s, id) => id && s.querySelector(`[id="${CSS.escape(id)}"]`);
    let index = hash ? this.steps.findIndex((s) => s.id === hash || inside(s, hash)) : -1;
    // a link to a widget's changed controls with no step: the widget's own step
    if (index < 0 && !hash) index = this.steps.findIndex((s) => [...widgets.keys()].some((id) => inside(s, `widget-${id}`)));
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

  /**
   * The element inside step `index` that the hash names (an anchored item, or the first widget whose controls it
   * sets), or null for the step itself.
   */
  innerTarget(index) {
    const { step: hash, widgets } = parseHash(location.hash);
    const ids = [...widgets.keys()].map((id) => `widget-${id}`);
    if (hash && !/^step-\d+$/.test(hash) && hash !== this.steps[index].id) ids.unshift(hash);
    for (const id of ids) {
      const target = this.steps[index].querySelector(`[id="${CSS.escape(id)}"]`);
      if (target) return target;
    }
    return null;
  }

  /** Move the keyboard focus to the start of the step on show (the section; Tab then goes on into it). */
  focusStep() {
    const step = this.steps[this.index];
    step.tabIndex = -1; // focusable by script, not a Tab stop
    step.focus();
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
