// The chapters' figures: every figure on every page is a numbered <figure> whose image the site
// serves (drawn by the build), with alt text and a caption; the images render in the browser.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { newPage, SITE, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();

test("every figure of the site is numbered, captioned, has alt text, and its SVG was drawn by the build", () => {
  const pages = fs.readdirSync(SITE).filter((f) => f.endsWith(".html"));
  let count = 0;
  for (const page of pages) {
    const html = fs.readFileSync(path.join(SITE, page), "utf8");
    for (const [, src, alt, number] of html.matchAll(
      /<figure class="figure" id="figure-[^"]+"><img src="figures\/([^"]+\.svg)" alt="([^"]*)"[^>]*><figcaption><span class="figure-number">Figure (\d+\.\d+)\.<\/span>/g)) {
      count++;
      assert.ok(alt.length >= 20, `${page}: figure ${number} has no real alt text`);
      const svg = fs.readFileSync(path.join(SITE, "figures", src), "utf8");
      assert.match(svg, /<title id="figure-title">[^<]+<\/title>/, `${src}: no <title>`);
    }
  }
  assert.ok(count >= 1, "no figure on any page");
});

test("a chapter's figure renders in the browser", async () => {
  const page = await newPage(shared.browser, { python: false });
  await page.goto(`${shared.site.url}base-kinematics.html?runtime=bundled#the-robot-and-its-pose`);
  const image = page.locator("#figure-base-from-above img");
  await image.scrollIntoViewIfNeeded();
  await page.waitForFunction(() => {
    const img = document.querySelector("#figure-base-from-above img");
    return img && img.complete && img.naturalWidth > 0;
  });
  assert.match(await page.locator("#figure-base-from-above figcaption").innerText(), /^Figure 1\.1\. /);
  await page.close();
});
