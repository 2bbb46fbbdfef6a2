// npm run build: set up, then build the static site into build/.
//   npm run build -- [--out DIR] [--runtime auto|cdn|bundled] [--python PATH]

import { OptionError } from "../lab/build/options.mjs";
import { setup } from "./setup.mjs";

try {
  setup();
  const { build } = await import("../lab/build/build.mjs");
  build(process.argv.slice(2));
} catch (error) {
  console.error(`npm run build failed: ${error.message}`);
  process.exit(error instanceof OptionError ? 2 : 1);
}
