// The built site uses relative URLs only, so it works from any static host and path:
// mounted under a sub-path, where every absolute URL would miss, the chapter still
// shows its baked run, loads Python and re-runs live.

import assert from "node:assert/strict";
import { test } from "node:test";

import { CHAPTER, metricText, newPage, RUNTIME_TIMEOUT, setControl, siteAndBrowser, WIDGET, WIDGET_STEP } from "./helpers.mjs";

const shared = siteAndBrowser({ prefix: "/courses/mm-lab/" });

test("the site works from a sub-path of a static host", async () => {
  const page = await newPage(shared.browser);
  const missing = [];
  page.on("response", (response) => { if (response.status() >= 400) missing.push(response.url()); });
  await page.goto(`${shared.site.url}index.html`);
  await page.locator(`a[href="${CHAPTER}"]`).first().click();
  await page.waitForURL(`**/courses/mm-lab/${CHAPTER}`);
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${WIDGET_STEP}`);
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  const widget = page.locator(`#widget-${WIDGET}`);
  const before = await metricText(widget, "tracking_error_rms");
  await setControl(widget, "controller.gains.K3", 1.0);
  await page.waitForSelector(`#widget-${WIDGET}[data-origin='live']`, { timeout: 30000 });
  assert.notEqual(await metricText(widget, "tracking_error_rms"), before);
  assert.deepEqual(missing, []);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
