// The dev server's caching (lab/build/serve.mjs): every file carries validators (ETag, Last-Modified)
// and a request that repeats them gets 304 with no body; the runtime's versioned files (the bundled
// Pyodide under pyodide/<version>/, npm modules under <name>@<version>/) are cached for a year, while
// pages and the lab's own modules are revalidated on each use.  Without this, every chapter opened
// downloads the bundled Pyodide again: about 25 MB (the site's pyodide/0.17.1/ held 27 MB, du -sh).

import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { after, before, test } from "node:test";

import { createServer, listen } from "../../lab/build/serve.mjs";

const BUILT = process.env.MMLAB_SITE || path.resolve(import.meta.dirname, "..", "..", "build");
let base, server, url;

function write(file, text) {
  fs.mkdirSync(path.dirname(file), { recursive: true });
  fs.writeFileSync(file, text);
}

before(async () => {
  base = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-cache-"));
  write(path.join(base, "index.html"), "<p>the lab</p>");
  write(path.join(base, "assets", "lab", "page.js"), "export const page = 1;");
  write(path.join(base, "pyodide", "0.17.1", "pyodide.asm.wasm"), "\0asm runtime bytes");
  write(path.join(base, "assets", "vendor", "npm", "@codemirror", "view@6.44.3", "dist", "index.js"), "export {};");
  write(path.join(base, "assets", "vendor", "npm", "crelt@1.0.7", "index.js"), "export {};");
  server = createServer(base);
  url = `http://127.0.0.1:${(await listen(server, { host: "127.0.0.1", port: 0 })).port}`;
});

after(async () => {
  await new Promise((done) => server.close(done));
  fs.rmSync(base, { recursive: true, force: true });
});

test("every file has validators, and a repeated request with them gets 304 and no body", async () => {
  for (const file of ["/index.html", "/assets/lab/page.js", "/pyodide/0.17.1/pyodide.asm.wasm"]) {
    const first = await fetch(url + file);
    assert.equal(first.status, 200, file);
    await first.arrayBuffer();
    const etag = first.headers.get("etag");
    const modified = first.headers.get("last-modified");
    assert.match(etag || "", /^"[0-9a-f]+-[0-9a-f]+"$/, file);
    assert.ok(!Number.isNaN(Date.parse(modified)), `${file}: Last-Modified ${modified}`);
    for (const headers of [{ "If-None-Match": etag }, { "If-None-Match": `"other", W/${etag}` }, { "If-Modified-Since": modified }]) {
      const again = await fetch(url + file, { headers });
      assert.equal(again.status, 304, `${file} with ${JSON.stringify(headers)}`);
      assert.equal((await again.arrayBuffer()).byteLength, 0);
      assert.equal(again.headers.get("etag"), etag);
    }
    // a stale validator gets the file again; If-None-Match wins over If-Modified-Since
    const stale = await fetch(url + file, { headers: { "If-None-Match": '"0-0"', "If-Modified-Since": modified } });
    assert.equal(stale.status, 200, file);
    assert.ok((await stale.arrayBuffer()).byteLength > 0);
    const older = await fetch(url + file, { headers: { "If-Modified-Since": new Date(Date.parse(modified) - 2000).toUTCString() } });
    assert.equal(older.status, 200, file);
    await older.arrayBuffer();
  }
});

test("a changed file gets a new validator, so the old one no longer gives 304", async () => {
  const file = path.join(base, "assets", "lab", "page.js");
  const first = await fetch(`${url}/assets/lab/page.js`);
  await first.arrayBuffer();
  write(file, "export const page = 22;");
  fs.utimesSync(file, new Date(), new Date(Date.now() + 5000));
  const again = await fetch(`${url}/assets/lab/page.js`, { headers: { "If-None-Match": first.headers.get("etag") } });
  assert.equal(again.status, 200);
  assert.equal(await again.text(), "export const page = 22;");
});

test("the versioned runtime files are cached for a year, pages and the lab's modules are revalidated", async () => {
  for (const file of ["/pyodide/0.17.1/pyodide.asm.wasm", "/assets/vendor/npm/@codemirror/view@6.44.3/dist/index.js",
    "/assets/vendor/npm/crelt@1.0.7/index.js"]) {
    const reply = await fetch(url + file);
    await reply.arrayBuffer();
    assert.equal(reply.headers.get("cache-control"), "public, max-age=31536000, immutable", file);
  }
  for (const file of ["/", "/index.html", "/assets/lab/page.js"]) {
    const reply = await fetch(url + file);
    await reply.arrayBuffer();
    assert.equal(reply.headers.get("cache-control"), "no-cache", file);
  }
});

// the built site's own runtime paths (its page config and import map) are the ones cached for a year
test("the built site's Pyodide and vendored modules get the long max-age", { skip: !fs.existsSync(path.join(BUILT, "index.html")) && "no built site" }, async () => {
  const page = fs.readdirSync(BUILT).find((f) => f.endsWith(".html") && f !== "index.html" &&
    fs.readFileSync(path.join(BUILT, f), "utf8").includes("importmap"));
  const html = fs.readFileSync(path.join(BUILT, page), "utf8");
  const config = JSON.parse(/<script type="application\/json" id="mmlab-config">([\s\S]*?)<\/script>/.exec(html)[1]);
  const imports = Object.values(JSON.parse(/<script type="importmap">([\s\S]*?)<\/script>/.exec(html)[1]).imports);
  const built = createServer(BUILT);
  const builtURL = `http://127.0.0.1:${(await listen(built, { host: "127.0.0.1", port: 0 })).port}/`;
  try {
    for (const file of [`${config.bundledURL}pyodide.asm.wasm`, `${config.bundledURL}numpy.data`, imports[0]]) {
      const reply = await fetch(new URL(file, builtURL), { method: "HEAD" });
      assert.equal(reply.status, 200, file);
      assert.equal(reply.headers.get("cache-control"), "public, max-age=31536000, immutable", file);
    }
    const reply = await fetch(new URL(page, builtURL), { method: "HEAD" });
    assert.equal(reply.headers.get("cache-control"), "no-cache", page);
  } finally {
    await new Promise((done) => built.close(done));
  }
});
