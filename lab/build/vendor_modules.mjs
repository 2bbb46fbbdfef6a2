// npm packages for the browser, served as their own ES modules with an import map.
//
// The lab's browser code imports npm packages by their bare names (`import { EditorView } from
// "@codemirror/view"`), as Node does.  The build finds those imports, follows each package's ES
// module entry (package.json "exports" with the "import" or "default" condition, else "module")
// through the packages it imports in turn, copies exactly the module files reached into
// assets/vendor/npm/<name>@<version>/, and writes an import map that sends every bare name to its
// one file.  Every package must resolve to a single version (CodeMirror's extensions work only
// when all of them share one @codemirror/state); two versions of one package fail the build.

import fs from "node:fs";
import path from "node:path";

// `import x from "y"`, `import "y"`, `export {x} from "y"`, `import("y")` at the start of a line
// (as in the packages' generated dist files and in the lab's own modules)
const STATIC_IMPORT = /^\s*(?:import|export)\b[\w\s{},*$]*?\bfrom\s*(['"])([^'"]+)\1|^\s*import\s*(['"])([^'"]+)\3/gm;
const DYNAMIC_IMPORT = /\bimport\(\s*(['"])([^'"]+)\1\s*\)/g;

export class VendorError extends Error {}

/** The module specifiers a module's source imports, in order of appearance. */
export function importsOf(source) {
  return [...new Set([...staticImportsOf(source), ...[...source.matchAll(DYNAMIC_IMPORT)].map((match) => match[2])])];
}

/** The module specifiers a module's source imports statically (the ones a browser fetches before it runs it). */
export function staticImportsOf(source) {
  return [...new Set([...source.matchAll(STATIC_IMPORT)].map((match) => match[2] || match[4]))];
}

export function isBare(specifier) {
  return !/^(\.{0,2}\/|[a-z][a-z0-9+.-]*:)/i.test(specifier);
}

/** "@scope/name/sub/path" -> ["@scope/name", "./sub/path"]; "name" -> ["name", "."]. */
function splitSpecifier(specifier) {
  const parts = specifier.split("/");
  const count = specifier.startsWith("@") ? 2 : 1;
  const rest = parts.slice(count).join("/");
  return [parts.slice(0, count).join("/"), rest ? `./${rest}` : "."];
}

function conditionTarget(entry) {
  if (typeof entry === "string") return entry;
  if (!entry || typeof entry !== "object") return null;
  for (const condition of ["browser", "import", "module", "default"]) {
    if (condition in entry) {
      const target = conditionTarget(entry[condition]);
      if (target) return target;
    }
  }
  return null;
}

/** The ES module file a package exposes at `subpath` ("." or "./x"), from its package.json. */
function entryOf(pkg, subpath, where) {
  const { exports } = pkg;
  let target = null;
  if (exports !== undefined) {
    const isMap = exports && typeof exports === "object" && Object.keys(exports).some((k) => k.startsWith("."));
    if (isMap) target = conditionTarget(exports[subpath]);
    else if (subpath === ".") target = conditionTarget(exports);
  } else if (subpath === ".") {
    target = pkg.module || pkg.main || "index.js";
  } else {
    target = subpath;
  }
  if (!target) throw new VendorError(`${where}: ${pkg.name} exports no ES module at "${subpath}"`);
  return target;
}

/** Find `name`'s folder as Node would: node_modules folders from `fromDir` up to `root`. */
function packageDir(name, fromDir, root) {
  let dir = fromDir;
  for (;;) {
    const candidate = path.join(dir, "node_modules", name);
    if (fs.existsSync(path.join(candidate, "package.json"))) return candidate;
    if (dir === root || path.dirname(dir) === dir) return null;
    dir = path.dirname(dir);
  }
}

/**
 * Collect the npm modules the browser code needs.
 * root: the repository; sources: the lab's own module files (absolute paths).
 * Returns {files: [{from, to}], imports: {specifier: relative URL}, packages: {name: version}}.
 */
export function collectVendorModules(root, sources, urlPrefix = "./assets/vendor/npm/") {
  const packages = new Map(); // name -> {dir, version}
  const files = new Map(); // absolute file -> URL path under the prefix
  const imports = {};
  const queue = [];

  const resolveBare = (specifier, fromFile) => {
    const [name, subpath] = splitSpecifier(specifier);
    const where = path.relative(root, fromFile);
    const dir = packageDir(name, path.dirname(fromFile), root);
    if (!dir) throw new VendorError(`${where}: imports "${specifier}", which is not installed (add it to package.json and run npm install)`);
    const pkg = JSON.parse(fs.readFileSync(path.join(dir, "package.json"), "utf8"));
    const known = packages.get(name);
    if (known && known.version !== pkg.version) {
      throw new VendorError(`two versions of ${name} are installed (${known.version} in ${path.relative(root, known.dir)}, ` +
        `${pkg.version} in ${path.relative(root, dir)}); the page can load one: align the versions in package.json and run npm dedupe`);
    }
    if (!known) packages.set(name, { dir, version: pkg.version });
    const base = known ? known.dir : dir;
    const file = path.resolve(base, entryOf(pkg, subpath, where));
    if (!fs.existsSync(file)) throw new VendorError(`${where}: "${specifier}" resolves to ${path.relative(root, file)}, which does not exist`);
    return { name, version: pkg.version, base, file };
  };

  const addVendorFile = (file, name, version, base) => {
    if (files.has(file)) return files.get(file);
    const url = `${name}@${version}/${path.relative(base, file).split(path.sep).join("/")}`;
    files.set(file, url);
    queue.push({ file, name, version, base });
    return url;
  };

  const visit = (file, owner) => {
    const source = fs.readFileSync(file, "utf8");
    for (const specifier of importsOf(source)) {
      if (isBare(specifier)) {
        const target = resolveBare(specifier, file);
        const url = addVendorFile(target.file, target.name, target.version, target.base);
        const previous = imports[specifier];
        if (previous && previous !== urlPrefix + url) {
          throw new VendorError(`"${specifier}" resolves to two files (${previous}, ${urlPrefix + url})`);
        }
        imports[specifier] = urlPrefix + url;
      } else if (owner && !/^[a-z][a-z0-9+.-]*:/i.test(specifier)) {
        // a relative import inside a package: copy that file too
        const target = path.resolve(path.dirname(file), specifier);
        if (!fs.existsSync(target)) throw new VendorError(`${path.relative(root, file)}: imports ${specifier}, which does not exist`);
        addVendorFile(target, owner.name, owner.version, owner.base);
      }
    }
  };

  for (const source of sources) visit(source, null);
  while (queue.length) {
    const item = queue.shift();
    visit(item.file, item);
  }
  return {
    files: [...files].map(([from, url]) => ({ from, url })),
    imports: Object.fromEntries(Object.entries(imports).sort()),
    packages: Object.fromEntries([...packages].map(([name, p]) => [name, p.version]).sort()),
    licenses: [...packages].map(([name, p]) => ({ name, version: p.version, dir: p.dir })),
  };
}

/** Every .js file under the given folders or files. */
export function moduleFiles(entries) {
  const out = [];
  const walk = (entry) => {
    const stat = fs.statSync(entry);
    if (stat.isDirectory()) for (const child of fs.readdirSync(entry).sort()) walk(path.join(entry, child));
    else if (entry.endsWith(".js") || entry.endsWith(".mjs")) out.push(entry);
  };
  entries.forEach(walk);
  return out;
}

/** Copy the collected modules (and each package's licence file) into `outDir`; the import map's JSON. */
export function writeVendorModules(collected, outDir) {
  for (const { from, url } of collected.files) {
    const to = path.join(outDir, ...url.split("/"));
    fs.mkdirSync(path.dirname(to), { recursive: true });
    fs.copyFileSync(from, to);
  }
  for (const { name, version, dir } of collected.licenses) {
    const licence = fs.readdirSync(dir).find((f) => /^licen[cs]e/i.test(f));
    if (licence) fs.copyFileSync(path.join(dir, licence), path.join(outDir, `${name}@${version}`, licence));
  }
  return { imports: collected.imports };
}
