// The site build's cache (.cache/build by default; --cache DIR): what the build computes under CPython, kept so that
// a rebuild recomputes only what its inputs changed (lab issue 15, the instructor loop).
//
// Two kinds of entry, both checked before they are reused, so a stale one is never served:
// - content-addressed objects (a bake, a results table, a quote, the schema, the packed core, the figures' list):
//   the key is the sha256 of everything the output depends on, known before it is computed: the request itself,
//   the bytes of the scenario file and of every file it extends (`scenarioClosure`, the loader's own `extends`
//   rule), the hash of the mmlab package's sources (`coreHash`: every .py and data file under it), and the versions
//   of Python, NumPy, PyYAML and pymunk;
// - recorded entries (the claims table, each figure, the exercises' data): their inputs are not known beforehand, so
//   the command runs under lab/build/traced.py, which records every file it read and folder it listed; the entry
//   keeps their hashes, and is reused only while every one of them still hashes the same (and the mmlab sources
//   and versions are those it was computed with).
// An output whose inputs changed while it was being computed (a file saved mid-build: its bytes or its mtime moved)
// is used for that build but not stored.  Objects are files under objects/ and records/, written whole then renamed
// into place; index.json keeps each object's size and mtime (an object changed in place is dropped, not served) and
// when it was last used (objects unused for PRUNE_DAYS are deleted after a build).  Two builds sharing a cache at
// once can only lose each other's index entries, which makes those objects misses (recomputed), never wrong.
// Outputs go into the staged site as copies that keep the object's mtime (so the dev server's ETag, size and mtime,
// stays the same and an open page revalidates with 304s); not as hard links, because later steps of the build may
// rewrite a site file in place (the baked payloads' typeset control labels), which would change the stored object.
// The large runtime files, which nothing rewrites, are hard links (`linkOrCopy`: Pyodide's 27 MB in ~0 ms).

import { spawnSync } from "node:child_process";
import { createHash } from "node:crypto";
import fs from "node:fs";
import path from "node:path";

import * as yaml from "js-yaml";

export const PRUNE_DAYS = 7;
const MAX_EXTENDS = 16; // more than the loader's own limit (8): a longer chain fails in Python anyway

export function sha256(...parts) {
  const hash = createHash("sha256");
  for (const part of parts) hash.update(typeof part === "string" ? part : Buffer.isBuffer(part) ? part : JSON.stringify(part));
  return hash.digest("hex");
}

/** The sha256 of a file's bytes, or "absent". */
export function fileHash(file) {
  try {
    return sha256(fs.readFileSync(file));
  } catch (error) {
    if (error.code === "ENOENT" || error.code === "ENOTDIR" || error.code === "EISDIR") return "absent";
    throw error;
  }
}

/** The sha256 of a folder's sorted listing (names and whether each is a folder), or "absent". */
export function listingHash(dir) {
  try {
    return sha256(fs.readdirSync(dir, { withFileTypes: true }).map((e) => `${e.name}${e.isDirectory() ? "/" : ""}`).sort().join("\n"));
  } catch (error) {
    if (error.code === "ENOENT" || error.code === "ENOTDIR") return "absent";
    throw error;
  }
}

/** Every file under `dir` (relative paths, sorted), without __pycache__ folders and compiled files. */
function sourceFiles(dir) {
  const out = [];
  const walk = (relative) => {
    for (const entry of fs.readdirSync(path.join(dir, relative), { withFileTypes: true })) {
      if (entry.name === "__pycache__" || entry.name.endsWith(".pyc")) continue;
      const name = relative ? `${relative}/${entry.name}` : entry.name;
      if (entry.isDirectory()) walk(name);
      else if (entry.isFile()) out.push(name);
    }
  };
  walk("");
  return out.sort();
}

/** The hash of a Python package's sources: every file's relative path and bytes (no __pycache__). */
export function coreHash(dir) {
  const hash = createHash("sha256");
  for (const name of sourceFiles(dir)) hash.update(`${name}\0`).update(fs.readFileSync(path.join(dir, name))).update("\0");
  return hash.digest("hex");
}

/**
 * A scenario file and every file it extends, in order: [[file, sha256 of its bytes or "absent"], ...].  A variant's
 * parent is its `extends:` resolved against the variant's folder, as mmlab.scenarios.load does.  A file js-yaml cannot
 * read (Python reports why when the build runs it) adds every YAML file of its folder and below, so that whatever it
 * might extend is among the inputs.
 *
 *   scenarioClosure("scenarios/base_smc_cmac_circle_offset.yaml").map(([f]) => path.basename(f))
 *   // ["base_smc_cmac_circle_offset.yaml", "base_smc_cmac_circle.yaml"]
 */
export function scenarioClosure(file) {
  const out = [];
  const seen = new Set();
  let current = path.resolve(file);
  while (current && !seen.has(current) && out.length <= MAX_EXTENDS) {
    seen.add(current);
    let bytes;
    try {
      bytes = fs.readFileSync(current);
    } catch (error) {
      out.push([current, "absent"]);
      break;
    }
    out.push([current, sha256(bytes)]);
    let data;
    try {
      data = yaml.load(bytes.toString("utf8"));
    } catch (error) {
      const folder = path.dirname(current);
      for (const name of sourceFiles(folder).filter((f) => /\.ya?ml$/.test(f))) {
        const other = path.join(folder, name);
        if (!seen.has(other)) out.push([other, fileHash(other)]);
      }
      break;
    }
    const parent = data && typeof data === "object" && !Array.isArray(data) ? data.extends : undefined;
    current = typeof parent === "string" && parent.trim() ? path.normalize(path.join(path.dirname(current), parent)) : null;
  }
  return out;
}

function alive(pid) {
  try {
    process.kill(pid, 0);
    return true;
  } catch (error) {
    return error.code === "EPERM";
  }
}

/**
 * The cache of one build: `dir` its folder, `python` the interpreter (its versions are part of every key).
 * `stats` counts, per kind, the outputs reused and computed.
 */
export class BuildCache {
  constructor({ dir, python, root, log = () => {} }) {
    this.dir = dir;
    this.python = python;
    this.root = root;
    this.log = log;
    this.stats = {};
    this.used = new Set();
    this.startedMs = Date.now();
    this.indexFile = path.join(dir, "index.json");
    try {
      this.index = JSON.parse(fs.readFileSync(this.indexFile, "utf8"));
      if (!this.index || typeof this.index.objects !== "object" || typeof this.index.records !== "object") throw new Error("bad index");
    } catch (error) {
      this.index = { objects: {}, records: {} };
    }
    this.temporary = path.join(dir, `tmp-${process.pid}`);
    fs.rmSync(this.temporary, { recursive: true, force: true });
    fs.mkdirSync(this.temporary, { recursive: true });
    for (const name of fs.readdirSync(dir)) { // the scratch folders of builds that were killed
      const pid = /^tmp-(\d+)$/.exec(name);
      if (pid && Number(pid[1]) !== process.pid && !alive(Number(pid[1]))) fs.rmSync(path.join(dir, name), { recursive: true, force: true });
    }
  }

  /**
   * The interpreter's versions and its mmlab package (one short Python run), and the hash of that package's sources:
   * `this.env`, part of every key.  Throws when the interpreter cannot run.
   */
  probe() {
    if (this.env) return this.env;
    const code = "import json, sys, importlib.util\n" +
      "try:\n from importlib import metadata\nexcept ImportError:\n metadata = None\n" +
      "def version(name):\n try:\n  return metadata.version(name)\n except Exception:\n  return None\n" +
      "spec = importlib.util.find_spec('mmlab')\n" +
      "print(json.dumps({'python': sys.version, 'numpy': version('numpy'), 'pyyaml': version('PyYAML'), " +
      "'pymunk': version('pymunk'), 'mmlab': spec.submodule_search_locations[0] if spec else None}))";
    const result = spawnSync(this.python, ["-c", code], { cwd: this.root, encoding: "utf8" });
    if (result.error) throw new Error(`cannot run ${this.python} (${result.error.message}); run npm start or npm run build, which set up .venv`);
    if (result.status !== 0) throw new Error(`${this.python} failed to report its versions: ${result.stderr.trim()}`);
    const found = JSON.parse(result.stdout);
    if (!found.mmlab) throw new Error(`${this.python} cannot import mmlab; run npm start or npm run build, which install py_core into .venv`);
    const core = coreHash(found.mmlab);
    const versions = { python: found.python, numpy: found.numpy, pyyaml: found.pyyaml, pymunk: found.pymunk };
    this.env = { versions, mmlabDir: found.mmlab, core, key: sha256({ core, versions }) };
    this.coreChanged = this.index.core !== undefined && this.index.core !== this.env.key;
    this.index.core = this.env.key;
    return this.env;
  }

  count(kind, reused) {
    const s = (this.stats[kind] = this.stats[kind] || { reused: 0, computed: 0 });
    s[reused ? "reused" : "computed"] += 1;
  }

  /** A path for an output being computed (inside the cache, so the final rename stays on one file system). */
  scratch(name) {
    return path.join(this.temporary, name);
  }

  /** The key of an output: its kind, its request and its inputs, with the interpreter and core sources. */
  key(kind, ...parts) {
    return sha256(kind, this.probe().key, ...parts);
  }

  objectPath(kind, key, ext) {
    return path.join(this.dir, "objects", kind, `${key}${ext}`);
  }

  /** The object's path when it is stored and unchanged since (size and mtime as indexed), else null. */
  lookup(kind, key, ext) {
    const file = this.objectPath(kind, key, ext);
    const rel = path.relative(this.dir, file);
    const known = this.index.objects[rel];
    if (!known) return null;
    let stat;
    try {
      stat = fs.statSync(file);
    } catch (error) {
      delete this.index.objects[rel];
      return null;
    }
    if (stat.size !== known.size || stat.mtimeMs !== known.mtimeMs) {
      fs.rmSync(file, { force: true });
      delete this.index.objects[rel];
      return null;
    }
    this.used.add(rel);
    return file;
  }

  /** Move the finished output `from` into the store as the object (kind, key); returns its path. */
  store(kind, key, ext, from) {
    const file = this.objectPath(kind, key, ext);
    fs.mkdirSync(path.dirname(file), { recursive: true });
    fs.renameSync(from, file);
    const stat = fs.statSync(file);
    const rel = path.relative(this.dir, file);
    this.index.objects[rel] = { size: stat.size, mtimeMs: stat.mtimeMs };
    this.used.add(rel);
    return file;
  }

  /**
   * Whether the inputs (a scenario closure's [[file, hash], ...]) still hold the bytes the key was made from: an
   * output computed while one was being saved must not be stored under the old bytes' key.
   */
  unchanged(closure) {
    return closure.every(([file, hash]) => fileHash(file) === hash);
  }

  /**
   * A recorded entry (`kind`, `name`) computed with the same `inputs` key, whose recorded files and folders all hash
   * as they did: its object's path, else null.
   */
  lookupRecorded(kind, name, inputs, ext) {
    const record = this.index.records[`${kind}/${name}`];
    if (!record || record.inputs !== this.key(kind, inputs)) return null;
    for (const [file, hash] of Object.entries(record.files)) if (fileHash(file) !== hash) return null;
    for (const [dir, hash] of Object.entries(record.dirs)) if (listingHash(dir) !== hash) return null;
    return this.lookup(kind, record.object, ext);
  }

  /**
   * Store the output `from` of a recorded entry whose run read `deps` ({files, dirs}, from traced.py); not stored (but
   * returned, to be used this once) when one of them changed after `startedMs`, while it ran.  Returns the path to use.
   */
  storeRecorded(kind, name, inputs, ext, from, deps, startedMs) {
    const files = Object.fromEntries(deps.files.map((f) => [f, fileHash(f)]));
    const dirs = Object.fromEntries(deps.dirs.map((d) => [d, listingHash(d)]));
    const moved = [...deps.files, ...deps.dirs].some((f) => {
      try {
        return fs.statSync(f).mtimeMs >= startedMs - 1000; // a second's slack for coarse file-system clocks
      } catch (error) {
        return true;
      }
    });
    if (moved) return from;
    const object = sha256(kind, name, this.key(kind, inputs), files, dirs);
    const file = this.store(kind, object, ext, from);
    this.index.records[`${kind}/${name}`] = { inputs: this.key(kind, inputs), object, files, dirs };
    return file;
  }

  /** Write the index, delete objects unused for PRUNE_DAYS and this build's scratch folder. */
  finish() {
    const now = Date.now();
    for (const rel of this.used) if (this.index.objects[rel]) this.index.objects[rel].used = now;
    const stale = now - PRUNE_DAYS * 86400e3;
    for (const [rel, entry] of Object.entries(this.index.objects)) {
      if ((entry.used || 0) < stale && !this.used.has(rel)) {
        fs.rmSync(path.join(this.dir, rel), { force: true });
        delete this.index.objects[rel];
      }
    }
    const temporary = `${this.indexFile}.tmp-${process.pid}`;
    fs.writeFileSync(temporary, JSON.stringify(this.index));
    fs.renameSync(temporary, this.indexFile);
    fs.rmSync(this.temporary, { recursive: true, force: true });
  }

  /** Drop this build's scratch folder (a failed build; the index keeps what was stored before the failure). */
  abandon() {
    try {
      this.finish();
    } catch (error) {
      fs.rmSync(this.temporary, { recursive: true, force: true });
    }
  }
}

/** `to` as a hard link to `from` (the same bytes, no copy), or a copy where a link cannot be made. */
export function linkOrCopy(from, to) {
  fs.mkdirSync(path.dirname(to), { recursive: true });
  fs.rmSync(to, { force: true });
  try {
    fs.linkSync(from, to);
  } catch (error) {
    fs.copyFileSync(from, to);
  }
}

/** `to` as a copy of the stored object `from` with its modification time (the same ETag from the dev server). */
export function copyObject(from, to) {
  fs.mkdirSync(path.dirname(to), { recursive: true });
  fs.rmSync(to, { force: true });
  fs.copyFileSync(from, to);
  const stat = fs.statSync(from);
  fs.utimesSync(to, stat.atime, stat.mtime);
}

/** "3 of 32 bakes" lines of what a build computed and reused, from a cache's stats. */
export function statsText(stats) {
  const names = { bake: "bakes", results: "results tables", claims: "claims tables", figure: "figures", quote: "quotes",
    exercises: "exercise sets", schema: "schemas", core: "core packs", figureList: "figure lists" };
  return Object.entries(stats).filter(([kind]) => names[kind])
    .map(([kind, s]) => `${s.computed} of ${s.computed + s.reused} ${names[kind]}`).join(", ");
}
