// Stored values read back defensively (lab/dom.js readStored, the exercise widget's cleanSaved): a bad value
// is refused and removed from the storage, a good one comes back as a fresh object of the known fields only.

import assert from "node:assert/strict";
import { test } from "node:test";

import { readStored } from "../../lab/dom.js";
import { cleanSaved, MAX_SAVED_CODE_CHARS, parseSaved } from "../../lab/widgets/exercise_widget.js";

function memoryStorage(entries) {
  const map = new Map(Object.entries(entries));
  return { map, getItem: (k) => (map.has(k) ? map.get(k) : null), setItem: (k, v) => map.set(k, String(v)), removeItem: (k) => map.delete(k) };
}

test("a saved exercise copy keeps its code and drops a savedAt that is not a date", () => {
  assert.deepEqual(cleanSaved({ code: "x = 1\n", version: "v1", savedAt: { toString: 1 } }), { code: "x = 1\n", version: "v1" });
  assert.deepEqual(cleanSaved({ code: "x = 1\n", version: "v1", savedAt: 1700000000000 }), { code: "x = 1\n", version: "v1" });
  assert.deepEqual(cleanSaved({ code: "x", version: "v1", savedAt: "2024-01-01T00:00:00Z" }),
    { code: "x", version: "v1", savedAt: "2024-01-01T00:00:00Z" });
  assert.equal(cleanSaved({ code: "x".repeat(MAX_SAVED_CODE_CHARS + 1), version: "v1" }), null);
  assert.equal(cleanSaved({ code: "x", version: 3 }), null);
  assert.equal(cleanSaved(["x", "v1"]), null);
  // fields only through the prototype are not the value's own
  assert.equal(cleanSaved(Object.create({ code: "x", version: "v1" })), null);
  assert.equal(cleanSaved(JSON.parse('{"__proto__": {"code": "x", "version": "v1"}}')), null);
  assert.equal(parseSaved('{"code": "x", "version": "v1", "savedAt": {"toString": 1}}').savedAt, undefined);
});

test("readStored removes what it cannot use and keeps what it can", () => {
  const storage = memoryStorage({ bad: "{", wrong: "5", long: JSON.stringify(["a".repeat(500)]), good: '["a","b"]' });
  const clean = (v) => (Array.isArray(v) && v.every((x) => typeof x === "string") ? [...v] : null);
  for (const key of ["bad", "wrong", "long"]) {
    const { value, dropped } = readStored(storage, key, clean, { maxChars: 100 });
    assert.equal(value, null, key);
    assert.ok(dropped, key);
    assert.equal(storage.map.has(key), false, `${key} is removed`);
  }
  assert.deepEqual(readStored(storage, "good", clean, { maxChars: 100 }), { value: ["a", "b"], problem: "", dropped: "" });
  assert.deepEqual(readStored(storage, "missing", clean, { maxChars: 100 }), { value: null, problem: "", dropped: "" });
  const refusing = { getItem: () => { throw new Error("SecurityError"); }, removeItem: () => {} };
  assert.match(readStored(refusing, "k", clean, { maxChars: 100 }).problem, /does not let this page read.*SecurityError/);
});
