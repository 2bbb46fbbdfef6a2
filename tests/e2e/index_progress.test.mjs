// Progress on the index (lab/chapter/index_progress.js): each chapter's entry says how many of its steps this
// browser visited, read from what the chapter page itself stores (lab/chapter/steps.js): the steps are visited
// through the chapter page here, not written by the test.  A chapter not begun says so; a stored value that is
// not a list of step ids is dropped, never fatal; ids that are not the chapter's do not count.

import assert from "node:assert/strict";
import { test } from "node:test";

import { newPage, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
const FIRST = "base-kinematics"; // chapter 1
const SECOND = "arm"; // chapter 2

const entry = (page, slug) => page.locator(`.chapter-progress[data-chapter="${slug}"]`);

test("the index shows the steps visited in each chapter, as text and as a named progress bar", async () => {
  const page = await newPage(shared.browser);
  await page.goto(shared.site.url);
  const chapters = await page.locator("ol.chapters > li").count();
  assert.equal(await page.locator(".chapter-progress:visible").count(), chapters, "every chapter has a progress mark");
  const first = entry(page, FIRST);
  const steps = JSON.parse(await first.getAttribute("data-steps"));
  assert.equal(await first.locator(".progress-text").textContent(), `Not begun (${steps.length} steps)`);
  const bar = page.getByRole("progressbar", { name: "Chapter 1: steps visited" });
  assert.equal(await bar.getAttribute("value"), "0");
  assert.equal(await bar.getAttribute("max"), String(steps.length));

  // read two steps of chapter 1 in its page (a deep link, then the next-step link)
  await page.goto(`${shared.site.url}${FIRST}.html#step-2`);
  await page.locator("section.step.current .step-nav a.next").click();
  await page.waitForFunction(() => location.hash === "#" + document.querySelectorAll("section.step")[2].id);
  await page.goto(shared.site.url);
  assert.equal(await entry(page, FIRST).locator(".progress-text").textContent(), `2 of ${steps.length} steps visited`);
  assert.equal(await page.getByRole("progressbar", { name: "Chapter 1: steps visited" }).evaluate((p) => p.value), 2);
  assert.match(await entry(page, SECOND).locator(".progress-text").textContent(), /^Not begun \(\d+ steps\)$/);

  // every step read: all of them
  await page.goto(`${shared.site.url}${FIRST}.html`);
  for (const id of steps) await page.evaluate((hash) => { location.hash = hash; }, id);
  await page.waitForFunction((last) => document.querySelector("section.step.current")?.id === last, steps[steps.length - 1]);
  await page.goto(shared.site.url);
  assert.equal(await entry(page, FIRST).locator(".progress-text").textContent(), `All ${steps.length} steps visited`);
  // (the chapter page's runtime probes the CDN, which this machine cannot reach: that is the only console error)
  assert.deepEqual(page.problems.filter((p) => !/Failed to load resource: net::ERR_NAME_NOT_RESOLVED/.test(p)), []);
  await page.context().close();
});

test("a damaged stored value is dropped and the chapter shows as not begun; foreign ids do not count", async () => {
  const page = await newPage(shared.browser);
  await page.goto(shared.site.url);
  const key = async (slug) => `mmlab:visited:${slug}:${await entry(page, slug).getAttribute("data-version")}`;
  const firstIds = JSON.parse(await entry(page, FIRST).getAttribute("data-steps"));
  const firstKey = await key(FIRST);
  const secondKey = await key(SECOND);
  await page.evaluate(([a, b, ids]) => {
    localStorage.setItem(a, "[\"not json");
    localStorage.setItem(b, JSON.stringify(["a-step-of-another-chapter", ids[0], ids[0]]));
  }, [firstKey, secondKey, firstIds]);
  // chapter 2's list holds chapter 1's first id (not chapter 2's) twice and a foreign id: nothing counts
  await page.reload();
  assert.match(await entry(page, FIRST).locator(".progress-text").textContent(), /^Not begun/);
  assert.equal(await page.evaluate((a) => localStorage.getItem(a), firstKey), null, "the damaged value was removed");
  assert.match(await entry(page, SECOND).locator(".progress-text").textContent(), /^Not begun/);
  // one of chapter 2's own ids, twice: one step
  const secondIds = JSON.parse(await entry(page, SECOND).getAttribute("data-steps"));
  await page.evaluate(([b, id]) => localStorage.setItem(b, JSON.stringify([id, id, "nowhere"])), [secondKey, secondIds[1]]);
  await page.reload();
  assert.equal(await entry(page, SECOND).locator(".progress-text").textContent(), `1 of ${secondIds.length} steps visited`);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
