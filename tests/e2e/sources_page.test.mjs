// The sources chapter: every link to one of its items, from any page of the built site, names an
// element of sources.html; and following one shows the item's step and scrolls to the item.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { newPage, SITE, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
const html = (name) => fs.readFileSync(path.join(SITE, name), "utf8");

test("every link to an item of sources.html resolves to an id of the sources chapter", () => {
  const ids = [...html("sources.html").matchAll(/\sid="([^"]+)"/g)].map((m) => m[1]);
  assert.equal(new Set(ids).size, ids.length, "an id appears twice in sources.html");
  const pages = fs.readdirSync(SITE).filter((f) => f.endsWith(".html"));
  const broken = [];
  let links = 0;
  for (const page of pages) {
    for (const [, target, id] of html(page).matchAll(/\shref="(sources\.html)?#([^"]+)"/g)) {
      if (!target && page !== "sources.html") continue; // another page's own steps
      links++;
      if (!ids.includes(decodeURIComponent(id))) broken.push(`${page}: #${id}`);
    }
  }
  assert.ok(links > 50, `only ${links} links to the sources chapter`);
  assert.deepEqual(broken, []);
});

test("a link to an item of the sources chapter opens its step and scrolls to the item", async () => {
  const page = await newPage(shared.browser, { python: false });
  await page.goto(`${shared.site.url}sliding-cmac.html?runtime=bundled#the-surface`);
  await page.locator('section.step.current a[href="sources.html#surface-reading"]').click();
  await page.waitForURL("**/sources.html#surface-reading");
  assert.equal(await page.locator("section.step.current").getAttribute("id"), "the-base-controller");
  const item = page.locator("#surface-reading");
  assert.ok(await item.isVisible());
  const box = await item.boundingBox();
  assert.ok(box && box.y >= 0 && box.y < 200, `the item is not at the top of the window: ${JSON.stringify(box)}`);
  assert.ok(await page.locator("section.step.current .katex").count() > 0, "the step's math is rendered");
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
