// Command-line options of the lab's scripts (the builder, the server, npm start/test/bench, the
// benchmarks): node:util parseArgs, with messages that name what was wrong and what is allowed.
// Only Node's built-in modules are used here: npm start and npm test parse their options before
// npm install has run.
//
//   const options = parseOptions(argv, {
//     out: { type: "string", default: "build", value: "DIR" },        // --out DIR
//     runtime: { type: "string", default: "auto", choices: RUNTIMES }, // --runtime auto|cdn|bundled
//     browser: { type: "boolean" },                                    // --browser
//   });

import { parseArgs } from "node:util";

export class OptionError extends Error {
  name = "OptionError";
}

const PARSE_ARGS_KEYS = ["type", "default", "short", "multiple"];

const placeholder = (o) => (o.choices ? o.choices.join("|") : o.value || "VALUE");

/** "--out DIR, --runtime auto|cdn|bundled, --browser": the options `spec` allows. */
export function allowedText(spec) {
  return Object.entries(spec).map(([name, o]) => (o.type === "boolean" ? `--${name}` : `--${name} ${placeholder(o)}`)).join(", ");
}

/**
 * `argv` (without node and the script) parsed against `spec` ({name: {type: "string"|"boolean", default,
 * value: a placeholder for messages, choices: the allowed values}}); `--name value` and `--name=value`
 * both work.  Returns {name: value}.  An unknown option, a missing value, a value outside `choices` or a
 * stray argument throws an OptionError naming it, with the options allowed.
 */
export function parseOptions(argv, spec) {
  const allowed = allowedText(spec);
  const options = Object.fromEntries(Object.entries(spec).map(([name, o]) =>
    [name, Object.fromEntries(PARSE_ARGS_KEYS.filter((k) => o[k] !== undefined).map((k) => [k, o[k]]))]));
  // a first, lenient pass names what is wrong in the lab's words (parseArgs' strict messages do not list the options)
  const { tokens } = parseArgs({ args: argv, options, strict: false, allowPositionals: true, tokens: true });
  for (const token of tokens) {
    if (token.kind === "positional") throw new OptionError(`unexpected argument ${token.value}; allowed: ${allowed}`);
    if (token.kind !== "option") continue;
    const o = Object.hasOwn(spec, token.name) ? spec[token.name] : null;
    if (!o) throw new OptionError(`unknown option ${token.rawName}; allowed: ${allowed}`);
    if (o.type === "boolean" && token.value !== undefined) throw new OptionError(`${token.rawName} takes no value; allowed: ${allowed}`);
    if (o.type === "string" && (token.value === undefined || (!token.inlineValue && token.value.startsWith("-")))) {
      throw new OptionError(`${token.rawName} needs a value (${placeholder(o)})` +
        (token.value === undefined ? "" : `, got the option ${token.value} (a value that starts with "-" is written ${token.rawName}=VALUE)`));
    }
  }
  let values;
  try {
    ({ values } = parseArgs({ args: argv, options, strict: true, allowPositionals: false }));
  } catch (error) { // whatever the checks above let through (parseArgs' own words)
    if (!String(error.code).startsWith("ERR_PARSE_ARGS_")) throw error;
    throw new OptionError(`${error.message.split("\n")[0]}; allowed: ${allowed}`);
  }
  for (const [name, o] of Object.entries(spec)) {
    if (o.choices && values[name] !== undefined && !o.choices.includes(values[name])) {
      throw new OptionError(`--${name} ${values[name]}: allowed: ${o.choices.join(", ")}`);
    }
  }
  return values;
}

/** An option's text as a whole number in [min, max], or an OptionError saying what it must be. */
export function integerOption(name, text, min, max = Number.MAX_SAFE_INTEGER) {
  const value = Number(text);
  if (String(text).trim() === "" || !Number.isInteger(value) || value < min || value > max) {
    throw new OptionError(`--${name} must be an integer ${max === Number.MAX_SAFE_INTEGER ? `>= ${min}` : `${min}-${max}`}, got ${text}`);
  }
  return value;
}
