// The dev server (lab/build/serve.mjs) serves the site folder and nothing else: hostile URLs
// aimed at a sibling folder whose name starts with the site's (`<site>_secret`), at the folder
// above, through encoded, double-encoded, NUL, backslash and symlinked paths, get no file's
// contents, and the server keeps answering; the site's own files still come back 200.

import assert from "node:assert/strict";
import fs from "node:fs";
import http from "node:http";
import os from "node:os";
import path from "node:path";
import { after, before, test } from "node:test";

import { createServer, listen } from "../../lab/build/serve.mjs";

const SECRET = "the sibling folder's secret 7f3a";
const OUTER = "the parent folder's secret 91c2";
let base, server, port;

/** A raw HTTP GET of `target` exactly as written (fetch and URL would normalise it first). */
function rawGet(target, headers = {}) {
  return new Promise((resolve, reject) => {
    const request = http.request({ host: "127.0.0.1", port, method: "GET", path: target, headers }, (response) => {
      const chunks = [];
      response.on("data", (chunk) => chunks.push(chunk));
      response.on("end", () => resolve({ status: response.statusCode, headers: response.headers, body: Buffer.concat(chunks).toString() }));
    });
    request.on("error", reject);
    request.end();
  });
}

before(async () => {
  base = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-serve-"));
  const site = path.join(base, "site");
  fs.mkdirSync(path.join(site, "assets"), { recursive: true });
  fs.writeFileSync(path.join(site, "index.html"), "<p>the lab</p>");
  fs.writeFileSync(path.join(site, "assets", "page.js"), "export const page = 1;");
  fs.mkdirSync(path.join(base, "site_secret"));
  fs.writeFileSync(path.join(base, "site_secret", "key.txt"), SECRET);
  fs.writeFileSync(path.join(base, "outer.txt"), OUTER);
  // links inside the site that point out of it (a file and a folder), and one that stays inside
  fs.symlinkSync(path.join(base, "site_secret", "key.txt"), path.join(site, "leak.txt"));
  fs.symlinkSync(path.join(base, "site_secret"), path.join(site, "leakdir"));
  fs.symlinkSync(path.join(site, "assets", "page.js"), path.join(site, "alias.js"));
  server = createServer(site);
  ({ port } = await listen(server, { host: "127.0.0.1", port: 0 }));
});

after(async () => {
  await new Promise((done) => server.close(done));
  fs.rmSync(base, { recursive: true, force: true });
});

// each aims at site_secret/key.txt or ../outer.txt from the site folder
const HOSTILE = [
  "/..%2fsite_secret%2fkey.txt", // the finding: startsWith(root) let it through
  "/..%2Fsite_secret%2Fkey.txt",
  "/%2e%2e%2fsite_secret%2fkey.txt",
  "/%2E%2E/site_secret/key.txt",
  "/../site_secret/key.txt",
  "/assets/..%2f..%2fsite_secret%2fkey.txt",
  "/..%2fouter.txt",
  "/%2e%2e%2f%2e%2e%2f..%2fouter.txt",
  "/%252e%252e%252fsite_secret%252fkey.txt", // double-encoded
  "/..%252fsite_secret%252fkey.txt",
  "/..%5csite_secret%5ckey.txt", // backslashes
  "/..\\site_secret\\key.txt",
  "/index.html%00/../../site_secret/key.txt", // NUL
  "/%00",
  "/leak.txt", // symlinks out of the site
  "/leakdir/key.txt",
  "/leakdir/",
  "//../site_secret/key.txt",
  "/%2f..%2fsite_secret%2fkey.txt",
  `/${encodeURIComponent(path.join("..", "site_secret", "key.txt"))}`,
];

test("no hostile URL returns a file from outside the site folder", async () => {
  const leaks = [];
  for (const target of HOSTILE) {
    const reply = await rawGet(target);
    if (reply.status === 200 || reply.body.includes(SECRET) || reply.body.includes(OUTER)) leaks.push(`${target}: ${reply.status}`);
    else assert.ok([400, 403, 404].includes(reply.status), `${target}: status ${reply.status}`);
  }
  assert.deepEqual(leaks, []);
});

test("the server survives a hostile URL and still serves the site", async () => {
  await rawGet("/%00");
  await rawGet("/..%2fsite_secret%2fkey.txt");
  for (const [target, text] of [["/", "the lab"], ["/index.html", "the lab"], ["/assets/page.js", "page = 1"],
    ["/assets/../index.html", "the lab"], ["/assets%2fpage.js", "page = 1"], ["/alias.js", "page = 1"]]) {
    const reply = await rawGet(target);
    assert.equal(reply.status, 200, target);
    assert.ok(reply.body.includes(text), `${target}: ${reply.body}`);
  }
  assert.equal((await rawGet("/missing.html")).status, 404);
});

test("a prefix-mounted server confines to its folder too", async () => {
  const mounted = createServer(path.join(base, "site"), { prefix: "/course/" });
  const address = await listen(mounted, { host: "127.0.0.1", port: 0 });
  const get = (target) => new Promise((resolve, reject) => {
    http.get({ host: "127.0.0.1", port: address.port, path: target }, (response) => {
      let body = "";
      response.on("data", (chunk) => { body += chunk; });
      response.on("end", () => resolve({ status: response.statusCode, body }));
    }).on("error", reject);
  });
  try {
    assert.equal((await get("/course/index.html")).status, 200);
    for (const target of ["/course/..%2fsite_secret%2fkey.txt", "/course/..%2f..%2fouter.txt", "/course%2f..%2f..%2fouter.txt"]) {
      const reply = await get(target);
      assert.ok(reply.status >= 400 && !reply.body.includes(SECRET) && !reply.body.includes(OUTER), `${target}: ${reply.status}`);
    }
  } finally {
    await new Promise((done) => mounted.close(done));
  }
});

test("a method other than GET and HEAD is refused", async () => {
  const reply = await new Promise((resolve, reject) => {
    http.request({ host: "127.0.0.1", port, method: "DELETE", path: "/index.html" }, (response) => {
      response.resume();
      response.on("end", () => resolve(response));
    }).on("error", reject).end();
  });
  assert.equal(reply.statusCode, 405);
  assert.equal(reply.headers.allow, "GET, HEAD");
});
