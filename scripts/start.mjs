// npm start: set up, build the site, serve it locally and print the URL.
//
//   npm start [-- --port 8000] [--host 127.0.0.1] [--runtime auto|cdn|bundled]
//   (PORT=9000 npm start also sets the port)

import { integerOption, OptionError, parseOptions } from "../lab/build/options.mjs";
import { setup, SetupError } from "./setup.mjs";

function parseArgs(argv) {
  const options = parseOptions(argv, {
    port: { type: "string", default: String(process.env.PORT || 8000), value: "N" },
    host: { type: "string", default: "127.0.0.1", value: "HOST" },
    runtime: { type: "string", default: "auto", choices: ["auto", "cdn", "bundled"] },
  });
  return { ...options, port: integerOption("port", options.port, 0, 65535) };
}

try {
  const options = parseArgs(process.argv.slice(2));
  setup();
  const { build } = await import("../lab/build/build.mjs");
  build(["--runtime", options.runtime]);
  const { createServer, listen } = await import("../lab/build/serve.mjs");
  const address = await listen(createServer("build"), options).catch((error) => {
    throw new SetupError(`cannot listen on ${options.host}:${options.port}: ${error.message}` +
      (error.code === "EADDRINUSE" ? " (the port is in use: npm start -- --port N)" : ""));
  });
  console.log(`\nMobile Manipulator Lab is served at http://${address.address}:${address.port}/  (Ctrl+C stops)`);
} catch (error) {
  console.error(`npm start failed: ${error.message}`);
  process.exit(error instanceof OptionError ? 2 : 1);
}
