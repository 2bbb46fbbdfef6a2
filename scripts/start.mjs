// npm start: set up, build the site, serve it locally and print the URL; then watch the course's folders and rebuild
// what changed on every save, the open pages reloading after a good build and showing a failed build's error
// (lab/build/watch.mjs).  --no-watch builds once and serves (the old behaviour).
//
//   npm start [-- --port 8000] [--host 127.0.0.1] [--runtime auto|cdn|bundled] [--no-watch]
//   (PORT=9000 npm start also sets the port)

import fs from "node:fs";
import path from "node:path";

import { integerOption, OptionError, parseOptions } from "../lab/build/options.mjs";
import { setup, SetupError } from "./setup.mjs";

function parseArgs(argv) {
  const options = parseOptions(argv, {
    port: { type: "string", default: String(process.env.PORT || 8000), value: "N" },
    host: { type: "string", default: "127.0.0.1", value: "HOST" },
    runtime: { type: "string", default: "auto", choices: ["auto", "cdn", "bundled"] },
    "no-watch": { type: "boolean", default: false },
  });
  return { ...options, port: integerOption("port", options.port, 0, 65535) };
}

async function serve(createServer, listen, server, options) {
  return listen(server, options).catch((error) => {
    throw new SetupError(`cannot listen on ${options.host}:${options.port}: ${error.message}` +
      (error.code === "EADDRINUSE" ? " (the port is in use: npm start -- --port N)" : ""));
  });
}

try {
  const options = parseArgs(process.argv.slice(2));
  setup();
  const { createServer, listen, LiveEvents } = await import("../lab/build/serve.mjs");
  const buildArgs = ["--runtime", options.runtime];
  if (options["no-watch"]) {
    const { build } = await import("../lab/build/build.mjs");
    build(buildArgs);
    const address = await serve(createServer, listen, createServer("build"), options);
    console.log(`\nMobile Manipulator Lab is served at http://${address.address}:${address.port}/  (Ctrl+C stops)`);
  } else {
    const { buildInWorker, resultText, watchAndRebuild, watchedFolders } = await import("../lab/build/watch.mjs");
    const live = new LiveEvents();
    const first = await buildInWorker(buildArgs);
    console.log(resultText(first));
    if (!first.ok) {
      if (!fs.existsSync(path.join("build", "index.html"))) throw new Error("the first build failed and there is no earlier site to serve");
      console.log("  serving the last good site; the open pages show this error until a build succeeds");
      live.update({ ok: false, error: first.error });
    }
    const address = await serve(createServer, listen, createServer("build", { live }), options);
    watchAndRebuild({ buildArgs, folders: watchedFolders(), live });
    console.log(`\nMobile Manipulator Lab is served at http://${address.address}:${address.port}/  (Ctrl+C stops)\n` +
      "Watching pages/, scenarios/, exercises/, static/, lab/ and py_core/mmlab: each save rebuilds what changed, and " +
      "the open pages reload (npm start -- --no-watch builds once).");
  }
} catch (error) {
  console.error(`npm start failed: ${error.message}`);
  process.exit(error instanceof OptionError ? 2 : 1);
}
