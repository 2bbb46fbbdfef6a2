// npm start: set up, build the site, serve it locally and print the URL.
//
//   npm start [-- --port 8000] [--host 127.0.0.1] [--runtime auto|cdn|bundled]
//   (PORT=9000 npm start also sets the port)

import { setup, SetupError } from "./setup.mjs";

function parseArgs(argv) {
  const options = { port: Number(process.env.PORT || 8000), host: "127.0.0.1", runtime: "auto" };
  for (let i = 0; i < argv.length; i++) {
    const [key, inline] = argv[i].split("=", 2);
    const value = inline !== undefined ? inline : argv[++i];
    if (key === "--port") options.port = Number(value);
    else if (key === "--host") options.host = value;
    else if (key === "--runtime") options.runtime = value;
    else throw new SetupError(`unknown option ${argv[i]}; allowed: --port N, --host HOST, --runtime auto|cdn|bundled`);
  }
  if (!Number.isInteger(options.port) || options.port < 0 || options.port > 65535) {
    throw new SetupError(`--port must be an integer 0-65535, got ${options.port}`);
  }
  return options;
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
  process.exit(1);
}
