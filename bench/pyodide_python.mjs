// Run a Python file inside the bundled Pyodide 0.17.1 (headless Chromium) with py_core importable,
// and print its output: for micro-benchmarks of the kernels in the runtime the page uses.
//
//   node bench/pyodide_python.mjs FILE.py      (after npm run build)

import fs from "node:fs";

import { launchBrowser, newPage, startSite } from "../tests/e2e/helpers.mjs";

const file = process.argv[2];
if (!file) {
  console.error("usage: node bench/pyodide_python.mjs FILE.py");
  process.exit(2);
}
const code = fs.readFileSync(file, "utf8");
const site = await startSite();
const browser = await launchBrowser();
try {
  const page = await newPage(browser);
  await page.goto(`${site.url}index.html`);
  const output = await page.evaluate(async ({ code }) => {
    await new Promise((resolve, reject) => {
      const script = document.createElement("script");
      script.src = "pyodide/0.17.1/pyodide.js";
      script.onload = resolve;
      script.onerror = () => reject(new Error("pyodide.js did not load"));
      document.head.appendChild(script);
    });
    const pyodide = await loadPyodide({ indexURL: new URL("pyodide/0.17.1/", location.href).href });
    await pyodide.loadPackage("numpy");
    const core = await (await fetch("py/mmlab.zip")).arrayBuffer();
    (pyodide.FS || pyodide._module.FS).writeFile("/tmp/core.zip", new Uint8Array(core));
    pyodide.runPython("import sys, io; sys.path.insert(0, '/tmp/core.zip'); sys.stdout = io.StringIO()");
    pyodide.runPython(code);
    return pyodide.runPython("sys.stdout.getvalue()");
  }, { code });
  process.stdout.write(output);
} finally {
  await browser.close();
  await site.close();
}
