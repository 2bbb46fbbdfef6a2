// A static file server for the built site, for local use and the end-to-end tests.
//
//   node lab/build/serve.mjs [--dir build] [--host 127.0.0.1] [--port 8000]
//
// Any static host works for the site; this one only adds the right MIME types
// (application/wasm for Pyodide) and refuses paths outside the site folder.

import fs from "node:fs";
import http from "node:http";
import path from "node:path";

import { integerOption, OptionError, parseOptions } from "./options.mjs";

const TYPES = {
  ".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8", ".mjs": "text/javascript; charset=utf-8",
  ".css": "text/css; charset=utf-8", ".json": "application/json; charset=utf-8", ".wasm": "application/wasm",
  ".data": "application/octet-stream", ".zip": "application/zip", ".woff2": "font/woff2", ".woff": "font/woff",
  ".ttf": "font/ttf", ".png": "image/png", ".svg": "image/svg+xml", ".txt": "text/plain; charset=utf-8",
};

/** A server of the folder `dir`, mounted at the URL path `prefix` ("/" or "/course/lab/"). */
export function createServer(dir, { prefix = "/" } = {}) {
  const root = path.resolve(dir);
  return http.createServer((request, response) => {
    let pathname;
    try {
      pathname = decodeURIComponent(new URL(request.url, "http://localhost").pathname);
    } catch (error) {
      response.writeHead(400).end("bad request");
      return;
    }
    if (!pathname.startsWith(prefix)) {
      response.writeHead(404, { "Content-Type": "text/plain; charset=utf-8" }).end(`not found: ${pathname} (the site is at ${prefix})`);
      return;
    }
    let file = path.join(root, pathname.slice(prefix.length - 1));
    if (!file.startsWith(root)) {
      response.writeHead(403).end("forbidden");
      return;
    }
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, "index.html");
    fs.stat(file, (error, stat) => {
      if (error || !stat.isFile()) {
        response.writeHead(404, { "Content-Type": "text/plain; charset=utf-8" }).end(`not found: ${pathname}`);
        return;
      }
      response.writeHead(200, {
        "Content-Type": TYPES[path.extname(file)] || "application/octet-stream",
        "Content-Length": stat.size,
        "Cache-Control": "no-cache",
      });
      if (request.method === "HEAD") response.end();
      else fs.createReadStream(file).pipe(response);
    });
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
