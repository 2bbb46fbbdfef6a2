// A static file server for the built site, for local use and the end-to-end tests.
//
//   node lab/build/serve.mjs [--dir build] [--host 127.0.0.1] [--port 8000]
//
// Any static host works for the site; this one adds the right MIME types (application/wasm for
// Pyodide), serves nothing outside the site folder, and lets the browser cache:
// - confinement: the URL path is decoded once and resolved, and so is every symlink on the way
//   (realpath); the file is served only when the result is the site folder or inside it (the
//   folder's path plus a separator, so a sibling folder whose name starts with the site's is
//   outside).  NUL bytes and backslashes in the decoded path are refused (400), paths outside
//   403, anything missing 404; none of those answers carries a file's contents.
// - caching: every file has an ETag (its size and modification time) and a Last-Modified date,
//   and a request that names them (If-None-Match, else If-Modified-Since) gets 304 without a
//   body.  Files under a path that carries their version (the bundled Pyodide in
//   pyodide/<version>/, npm modules in assets/vendor/npm/<name>@<version>/, wheels, whose file
//   names carry their version) never change under that path: they are cached for a year
//   without asking again (`immutable`).  Pages and the lab's own modules change on a rebuild:
//   `no-cache`, so the browser asks each time and gets 304 while they have not changed.
// - live events (npm start's dev server only, `createServer(dir, {live})`; lab/build/watch.mjs): GET
//   <prefix>__mmlab/events is a Server-Sent Events stream of the builds' state (LiveEvents), and every page is sent
//   with `Server-Timing: mmlab-live;desc="<build id>"`, which the page reads from its navigation timing entry
//   (lab/chapter/live_reload.js): a page served by any other host has no such entry and asks for nothing.  Pages
//   are then `no-store`, so a reload always gets the last good build and its id.  Nothing is written into the
//   site's files.

import fs from "node:fs";
import http from "node:http";
import path from "node:path";

import { integerOption, OptionError, parseOptions } from "./options.mjs";
import { sitePolicy } from "./csp.mjs";

const TYPES = {
  ".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8", ".mjs": "text/javascript; charset=utf-8",
  ".css": "text/css; charset=utf-8", ".json": "application/json; charset=utf-8", ".wasm": "application/wasm",
  ".data": "application/octet-stream", ".zip": "application/zip", ".woff2": "font/woff2", ".woff": "font/woff",
  ".ttf": "font/ttf", ".png": "image/png", ".svg": "image/svg+xml", ".txt": "text/plain; charset=utf-8",
};

export const IMMUTABLE = "public, max-age=31536000, immutable";
export const REVALIDATE = "no-cache";

// site-relative paths (with "/") whose contents are fixed by a version in the path itself
const VERSIONED = [
  /^pyodide\/\d+\.\d+[^/]*\//, // pyodide/0.17.1/...
  /^assets\/vendor\/npm\/(@[^/]+\/)?[^/@]+@\d+\.\d+[^/]*\//, // assets/vendor/npm/@codemirror/view@6.38.1/...
  /^assets\/wheels\/[^/]+-\d+(\.\d+)*[^/]*\.whl$/, // assets/wheels/pymunk-7.4.0-cp313-...whl (PEP 427 names)
];

/** The Cache-Control of the site file at `relative` (site-relative, "/"-separated). */
export function cacheControlOf(relative) {
  return VERSIONED.some((pattern) => pattern.test(relative)) ? IMMUTABLE : REVALIDATE;
}

/** A file's validator: its size and modification time [ms], in hex, as a strong ETag. */
export function etagOf(stat) {
  return `"${stat.size.toString(16)}-${Math.floor(stat.mtimeMs).toString(16)}"`;
}

export const EVENTS_PATH = "__mmlab/events";

/**
 * The dev server's build state and the pages listening to it (Server-Sent Events).  The state is {build: the id of
 * the site being served, ok: whether the last build succeeded, error: its {message, details} when it failed,
 * building: whether a build runs}; each listener gets it when it connects and after every update.
 */
export class LiveEvents {
  constructor() {
    this.count = 0;
    this.clients = new Set();
    this.state = { build: this.newBuildId(), ok: true, error: null, building: false };
    this.heartbeat = setInterval(() => this.clients.forEach((c) => c.write(": keep-alive\n\n")), 15000);
    this.heartbeat.unref();
  }

  /** A new build's id: unique for this server's life (its start time and a count). */
  newBuildId() {
    this.count += 1;
    this.started = this.started || Date.now().toString(36);
    return `${this.started}-${this.count}`;
  }

  update(patch) {
    Object.assign(this.state, patch);
    const message = `event: state\ndata: ${JSON.stringify(this.state)}\n\n`;
    for (const client of this.clients) client.write(message);
  }

  /** Answer GET <prefix>__mmlab/events: the stream, which starts with the current state. */
  handle(request, response) {
    response.writeHead(200, { "Content-Type": "text/event-stream; charset=utf-8", "Cache-Control": "no-store", "Connection": "keep-alive" });
    response.write(`retry: 1000\nevent: state\ndata: ${JSON.stringify(this.state)}\n\n`);
    this.clients.add(response);
    request.on("close", () => this.clients.delete(response));
  }

  /** End every stream (before the server closes, which waits for open connections). */
  close() {
    clearInterval(this.heartbeat);
    for (const client of this.clients) client.end();
    this.clients.clear();
  }
}

/** Whether the request's validators (If-None-Match, else If-Modified-Since) say its copy is current. */
function notModified(request, etag, stat) {
  const match = request.headers["if-none-match"];
  if (match !== undefined) {
    const strip = (tag) => tag.trim().replace(/^W\//, "");
    return match.trim() === "*" || match.split(",").some((tag) => strip(tag) === etag);
  }
  const since = Date.parse(request.headers["if-modified-since"] || "");
  // HTTP dates have whole seconds
  return !Number.isNaN(since) && Math.floor(stat.mtimeMs / 1000) * 1000 <= since;
}

/** Whether `file` (an absolute, resolved path) is `root` or inside it. */
function inside(root, file) {
  return file === root || file.startsWith(root.endsWith(path.sep) ? root : root + path.sep);
}

function refuse(response, status, text) {
  response.writeHead(status, { "Content-Type": "text/plain; charset=utf-8", "Cache-Control": "no-store" }).end(text);
}

/**
 * The real path of the file a decoded URL path names, inside the folder whose real path is `realRoot`
 * (a folder gives its index.html); {file, stat} or {status, text} saying why not.
 */
async function locate(realRoot, relative) {
  if (relative.includes("\0") || relative.includes("\\")) return { status: 400, text: "bad request: NUL or backslash in the path" };
  const wanted = path.resolve(realRoot, "." + path.posix.sep + relative);
  if (!inside(realRoot, wanted)) return { status: 403, text: "forbidden: outside the site folder" };
  let file;
  let stat;
  try {
    file = await fs.promises.realpath(wanted);
    if (!inside(realRoot, file)) return { status: 403, text: "forbidden: a link out of the site folder" };
    stat = await fs.promises.stat(file);
    if (stat.isDirectory()) {
      file = await fs.promises.realpath(path.join(file, "index.html"));
      if (!inside(realRoot, file)) return { status: 403, text: "forbidden: a link out of the site folder" };
      stat = await fs.promises.stat(file);
    }
  } catch (error) {
    return { status: 404 };
  }
  if (!stat.isFile()) return { status: 404 };
  return { file, stat };
}

/**
 * A server of the folder `dir`, mounted at the URL path `prefix` ("/" or "/course/lab/"); with `live` (a LiveEvents,
 * npm start's dev server), also the build events and the header that tells a page about them.
 */
export function createServer(dir, { prefix = "/", live = null } = {}) {
  const root = path.resolve(dir);
  let realRoot = null; // the folder's real path, once (the folder may be created after the server)
  return http.createServer(async (request, response) => {
    try {
      if (request.method !== "GET" && request.method !== "HEAD") {
        response.setHeader("Allow", "GET, HEAD");
        refuse(response, 405, `method ${request.method} not allowed`);
        return;
      }
      let pathname;
      try {
        // an origin-form target ("/a/b") is a path even when it starts with "//" (never a host)
        const target = request.url.startsWith("/") ? `http://localhost${request.url}` : request.url;
        pathname = decodeURIComponent(new URL(target).pathname);
      } catch (error) {
        refuse(response, 400, "bad request: the path is not a valid URL path");
        return;
      }
      if (!pathname.startsWith(prefix)) {
        refuse(response, 404, `not found: ${pathname} (the site is at ${prefix})`);
        return;
      }
      if (live && pathname === prefix + EVENTS_PATH) {
        live.handle(request, response);
        return;
      }
      if (!realRoot) realRoot = await fs.promises.realpath(root);
      const found = await locate(realRoot, pathname.slice(prefix.length));
      if (!found.file) {
        refuse(response, found.status, found.text || `not found: ${pathname}`);
        return;
      }
      const { file, stat } = found;
      const relative = path.relative(realRoot, file).split(path.sep).join("/");
      const etag = etagOf(stat);
      const validators = { "ETag": etag, "Last-Modified": stat.mtime.toUTCString(), "Cache-Control": cacheControlOf(relative) };
      if (sitePolicy(realRoot)) validators["Content-Security-Policy"] = sitePolicy(realRoot, relative); // lab/build/csp.mjs
      const livePage = Boolean(live) && path.extname(file) === ".html";
      if (livePage) {
        // the page learns of the dev server's builds from its navigation entry (lab/chapter/live_reload.js)
        validators["Server-Timing"] = `mmlab-live;desc="${live.state.build}"`;
        validators["Cache-Control"] = "no-store";
        delete validators.ETag;
        delete validators["Last-Modified"];
      }
      if (!livePage && notModified(request, etag, stat)) {
        response.writeHead(304, validators).end();
        return;
      }
      response.writeHead(200, {
        "Content-Type": TYPES[path.extname(file)] || "application/octet-stream",
        "Content-Length": stat.size,
        ...validators,
      });
      if (request.method === "HEAD") response.end();
      else fs.createReadStream(file).on("error", () => response.destroy()).pipe(response);
    } catch (error) {
      if (!response.headersSent) refuse(response, 500, "server error");
      else response.destroy();
      console.error(`serve: ${request.url}: ${error.message}`);
    }
  });
}

export function listen(server, { host, port }) {
  return new Promise((resolve, reject) => {
    server.once("error", reject);
    server.listen(port, host, () => resolve(server.address()));
  });
}

function parseArgs(argv) {
  const options = parseOptions(argv, {
    dir: { type: "string", default: "build", value: "DIR" },
    host: { type: "string", default: "127.0.0.1", value: "HOST" },
    port: { type: "string", default: String(process.env.PORT || 8000), value: "PORT" },
  });
  return { ...options, port: integerOption("port", options.port, 0, 65535) };
}

if (import.meta.url === `file://${process.argv[1]}`) {
  let options;
  try {
    options = parseArgs(process.argv.slice(2));
  } catch (error) {
    if (!(error instanceof OptionError)) throw error;
    console.error(`serve: ${error.message}`);
    process.exit(2);
  }
  if (!fs.existsSync(path.join(options.dir, "index.html"))) {
    console.error(`serve: ${options.dir}/index.html not found; build the site first (npm run build)`);
    process.exit(1);
  }
  listen(createServer(options.dir), options).then((address) => {
    console.log(`Mobile Manipulator Lab is served at http://${address.address}:${address.port}/  (Ctrl+C stops)`);
  }).catch((error) => {
    console.error(`serve: cannot listen on ${options.host}:${options.port}: ${error.message}` +
      (error.code === "EADDRINUSE" ? " (the port is in use; pick another with --port N or PORT=N)" : ""));
    process.exit(1);
  });
}
