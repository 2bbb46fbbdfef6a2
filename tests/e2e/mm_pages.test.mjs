// Chapters 7 and 8 as built: the mobile manipulator's loop figure renders as Figure 7.1, the CLIK step's
// math is typeset, every scenario widget is followed by its "Things to try", each chapter closes with
// "Limits of the model" and "Summary" (chapter 8 then the claims table), and a live re-run of the new
// boundary-layer control shows the chattering chapter 7 predicts.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { bakedThenLive, newPage, SITE, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();

function stepIds(html) {
  return [...html.matchAll(/<section class="step[^"]*" id="([^"]+)"/g)].map((m) => m[1]);
}

test("chapter 7: the loop figure is Figure 7.1, drawn by the build, and renders", async () => {
  await shared.start();
  const page = await newPage(shared.browser, { python: false });
  await page.goto(`${shared.site.url}mm-control.html?runtime=bundled#the-whole-loop`);
  const image = page.locator("#figure-mm-control-loop img");
  await image.scrollIntoViewIfNeeded();
  await page.waitForFunction(() => {
    const img = document.querySelector("#figure-mm-control-loop img");
    return img && img.complete && img.naturalWidth > 0;
  });
  assert.match(await page.locator("#figure-mm-control-loop figcaption").innerText(), /^Figure 7\.1\. /);
  assert.ok((await image.getAttribute("alt")).length >= 20);
  await page.goto(`${shared.site.url}mm-control.html?runtime=bundled#why-the-end-effector-converges-closed-loop-inverse-kinematics`);
  const current = page.locator("section.step.current");
  assert.equal(await current.getAttribute("id"), "why-the-end-effector-converges-closed-loop-inverse-kinematics");
  assert.ok(await current.locator(".katex").count() > 5, "the derivation's math is typeset");
  assert.doesNotMatch(await current.innerText(), /\$/, "no raw TeX left");
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("chapters 7 and 8: a Things to try after every scenario widget; Limits and Summary close each", () => {
  for (const [file, last] of [["mm-control.html", ["limits-of-the-model", "summary"]],
    ["results.html", ["limits-of-the-model", "summary", "every-claim-and-the-lab-s-verdict"]]]) {
    const html = fs.readFileSync(path.join(SITE, file), "utf8");
    const ids = stepIds(html);
    assert.deepEqual(ids.slice(-last.length), last, `${file}: ${ids.join(", ")}`);
    for (const section of html.split(/<section class="step/).slice(1)) {
      if (!/data-widget-type="scenario"|class="widget widget-scenario/.test(section) && !/id="widget-(case1|case2|s8[1-4])"/.test(section)) continue;
      assert.match(section, /Things to try/, `${file}: a scenario step without Things to try`);
      assert.match(section, /<em>Observe:<\/em>/);
      assert.match(section, /<em>Why:<\/em>/);
    }
  }
});

test("chapter 7, Case I: a thin boundary layer makes the joint rates chatter", () => bakedThenLive(shared, {
  page: "mm-control.html", step: "try-it-case-i", widget: "case1",
  change: ["controller.boundary_layer", 0.05], metric: "joint_rate_roughness",
  check: (baked, live) => {
    assert.ok(Number(baked) < 0.05, baked);
    assert.ok(Number(live) > 1, live);
  },
}));
