// The controller chapters as the others are tested: the baked view first, then a live re-run in
// the bundled runtime whose result changes as the control theory says it must.

import assert from "node:assert/strict";
import { test } from "node:test";

import { bakedThenLive, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();

const CASES = [
  {
    name: "the base-control page: a weak K2 leaves the base beside the path longer",
    page: "base-control.html", step: "try-it-the-base-on-a-circle", widget: "circle",
    change: ["controller.gains.K2", 0.5], metric: "tracking_error_rms",
    check: (baked, live) => assert.ok(Number(live) > Number(baked), `${baked} -> ${live}`),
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
];

for (const c of CASES) test(c.name, () => bakedThenLive(shared, c));
