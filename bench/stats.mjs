// Shared by the browser benchmark scripts.

import { integerOption, OptionError, parseOptions } from "../lab/build/options.mjs";

/**
 * The script's command-line options (lab/build/options.mjs); an option whose placeholder is "N" is a
 * count, returned as an integer >= 1.  A bad command line ends the script with exit code 2.
 */
export function benchOptions(script, spec) {
  try {
    const values = parseOptions(process.argv.slice(2), spec);
    for (const [name, o] of Object.entries(spec)) if (o.value === "N") values[name] = integerOption(name, values[name], 1);
    return values;
  } catch (error) {
    if (!(error instanceof OptionError)) throw error;
    console.error(`${script}: ${error.message}`);
    process.exit(2);
  }
}

/** The median of a list of numbers. */
export function median(values) {
  const sorted = [...values].sort((a, b) => a - b);
  const mid = sorted.length >> 1;
  return sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
}
