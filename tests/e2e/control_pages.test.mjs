// The controller chapters as the others are tested: the baked view first, then a live re-run in
// the bundled runtime whose result changes as the control theory says it must.

import assert from "node:assert/strict";
import { test } from "node:test";

import { bakedThenLive, newPage, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();

const CASES = [
  {
    name: "the base-control page: a weak K2 leaves the base beside the path longer",
    page: "base-control.html", step: "try-it-the-torque-loop-on-a-circle", widget: "circle",
    change: ["controller.gains.K2", 0.5], metric: "tracking_error_rms",
    check: (baked, live) => assert.ok(Number(live) > Number(baked), `${baked} -> ${live}`),
  },
  {
    name: "the base-control page, the PD baseline: a stiffer yaw loop shrinks the model-free loop's standing error",
    page: "base-control.html", step: "without-the-torque-loop-s-model-the-kinematic-only-baseline", widget: "baseline", threeD: false,
    change: ["controller.kp.omega", 70], metric: "tracking_error_rms",
    check: (baked, live) => assert.ok(Number(live) < Number(baked), `${baked} -> ${live}`),
  },
  {
    name: "the sliding-mode page: without the CMAC the error is larger and the CMAC views say why",
    page: "sliding-cmac.html", step: "try-it", widget: "cmac", threeD: false,
    change: ["controller.feedforward", "none"], metric: "tracking_error_rms",
    check: async (baked, live, widget) => {
      assert.ok(Number(live) > Number(baked), `${baked} -> ${live}`);
      assert.match(await widget.locator('figure[data-view="weights"]').textContent(), /no CMAC in this run/);
    },
  },
  {
    name: "the MM page: the manipulability split lowers the arm's share",
    page: "mm-control.html", step: "try-it-case-i", widget: "case1",
    change: ["controller.redundancy", "manipulability_split"], metric: "mu_mean",
    check: (baked, live) => assert.ok(Number(live) < Number(baked), `${baked} -> ${live}`),
  },
  {
    name: "the MM page, Case II out of reach: the run says the torques saturate and the height is unreachable",
    page: "mm-control.html", step: "case-ii-sharp-corners-and-a-path-out-of-reach", widget: "case2",
    change: ["reference.start.z", 3], metric: "saturated_share",
    check: async (baked, live, widget) => {
      assert.equal(baked, "0");
      assert.ok(Number(live) > 0.5, live);
      assert.match(await widget.locator(".widget-notice").textContent(), /The torque limits clipped \d+\.\d % of the control steps/);
      assert.match(await widget.locator(".widget-status").textContent(), /out of the arm's vertical reach/);
    },
  },
];

for (const c of CASES) test(c.name, () => bakedThenLive(shared, c));

test("the results page shows the measured tables and the thesis runs' widgets", async () => {
  await shared.start();
  const page = await newPage(shared.browser, { python: false });
  await page.goto(`${shared.site.url}results.html?runtime=bundled#the-measured-errors-the-base`);
  const rows = page.locator("#widget-base_table tbody tr");
  assert.ok(await rows.count() >= 10);
  const first = await rows.nth(0).locator("td").first().textContent();
  assert.ok(Number(first) > 0 && Number(first) < 0.02, `S8-1's RMS error ${first}`);
  const kinematic = await page.locator("#widget-base_table tr", { hasText: "kinematic backstepping" }).locator("td").first().textContent();
  assert.ok(Number(kinematic) > 2 * Number(first), `the baseline ${kinematic} against ${first}`);
  const printed = page.locator("#widget-mm_table tr", { hasText: "as printed" });
  assert.ok(Number(await printed.locator("td").nth(3).textContent()) > 1.0, "the z error of the out-of-reach Case II");
  await page.goto(`${shared.site.url}results.html?runtime=bundled#s8-3-case-i-the-end-effector-on-a-smooth-curve-figs-8-9-8-15`);
  await page.locator('#widget-s83 [data-metric="ee_error_rms"]').waitFor();
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("the results page ends with every claim, C1-C22, its verdict and what the build measured", async () => {
  await shared.start();
  const page = await newPage(shared.browser, { python: false });
  await page.goto(`${shared.site.url}results.html?runtime=bundled#every-claim-and-the-lab-s-verdict`);
  const rows = page.locator("#every-claim-and-the-lab-s-verdict #widget-claims_table tbody tr");
  assert.equal(await rows.count(), 22);
  const labels = await rows.locator("th").allTextContents();
  assert.deepEqual(labels, Array.from({ length: 22 }, (_, i) => `C${i + 1}`));
  const verdicts = await rows.locator(".verdict").allTextContents();
  assert.equal(verdicts.length, 22);
  for (const v of verdicts) assert.ok(["reproduced", "partly", "not reproduced", "not yet in the lab", "not testable"].includes(v), v);
  assert.equal(await page.locator('tr[data-claim="C5"] .verdict').textContent(), "not yet in the lab");
  assert.equal(await page.locator('tr[data-claim="C1"] .verdict').textContent(), "partly"); // measured on the planar pair
  assert.equal(await page.locator('tr[data-claim="C17"] .verdict').textContent(), "not testable");
  assert.equal(await page.locator('tr[data-claim="C11"] .verdict').textContent(), "partly");
  // a claim in the lab shows the values its test measured, with units; the badge is styled by its verdict
  const c8 = await page.locator('tr[data-claim="C8"] .claims-measured').textContent();
  assert.match(c8, /\d+(\.\d+)? mm/);
  const badge = page.locator('tr[data-claim="C8"] .verdict');
  assert.match(await badge.getAttribute("class"), /verdict-reproduced/);
  const colours = await badge.evaluate((el) => getComputedStyle(el).backgroundColor);
  assert.notEqual(colours, await page.locator('tr[data-claim="C5"] .verdict').evaluate((el) => getComputedStyle(el).backgroundColor));
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
