// The chapter's URL hash: the step it opens on, then (optionally) the changed controls of widgets, so a link
// reproduces a run.  The format is
//
//     #<step-id>&w=<widget-id>&<field.path>=<value>&<field.path>=<value>&w=<widget-id>&...
//
// each part URL-encoded on its own (a `&` or `=` inside a value is %26 or %3D).  The first part is the step (as
// before: a step id, `step-<n>`, or the id of an element inside a step); it may be empty (`#&w=...`).  Each `w=`
// starts a widget's group: the parts after it, up to the next `w=`, are that widget's changed controls, a value in
// the text a student would type in its box (a number as `2.5`, a list as `1, 1, 3`, a matrix's rows separated by
// `;`, a choice by its option, a flag as `true` or `false`).  A widget named with no parts means "the scenario's
// own values".  Step ids are slugs, so they never hold `&` or `=`.

/** Decode one part of the hash; a part that is not valid percent-encoding is taken as it stands. */
function decodePart(text) {
  try {
    return decodeURIComponent(text);
  } catch (error) {
    return text;
  }
}

/**
 * A hash (with or without its leading "#") split into {step, widgets}: step the decoded step part ("" when there
 * is none), widgets a Map of widget id -> list of [path, value] pairs in the order written.  A part before the
 * first `w=` that holds `=` is not a step and belongs to no widget: it is listed in `stray`.
 *
 * >>> parseHash("#try-it&w=kinematic&controller.gains.K1=3").widgets.get("kinematic")
 * [["controller.gains.K1", "3"]]
 */
export function parseHash(hash) {
  const raw = String(hash || "").replace(/^#/, "");
  const parts = raw === "" ? [] : raw.split("&");
  let step = "";
  if (parts.length && !parts[0].includes("=")) step = decodePart(parts.shift());
  const widgets = new Map();
  const stray = [];
  let group = null;
  for (const part of parts) {
    if (part === "") continue;
    const at = part.indexOf("=");
    const key = decodePart(at < 0 ? part : part.slice(0, at));
    const value = at < 0 ? "" : decodePart(part.slice(at + 1));
    if (key === "w") {
      group = [];
      widgets.set(value, group); // a widget named twice: its last group counts
    } else if (group) {
      group.push([key, value]);
    } else {
      stray.push([key, value]);
    }
  }
  return { step, widgets, stray };
}

/** The step part of a hash, decoded: what the step navigation looks for ("" when there is none). */
export function stepOfHash(hash) {
  return parseHash(hash).step;
}

/**
 * A hash (without "#") for `step` and widget groups: `groups` a list of [widgetId, [[path, valueText], ...]].
 *
 * >>> buildHash("try-it", [["kinematic", [["controller.gains.K1", "3"], ["team.weights", "1, 2"]]]])
 * "try-it&w=kinematic&controller.gains.K1=3&team.weights=1%2C%202"
 */
export function buildHash(step, groups) {
  const parts = [encodeURIComponent(step || "")];
  for (const [id, pairs] of groups) {
    parts.push(`w=${encodeURIComponent(id)}`);
    for (const [path, value] of pairs) parts.push(`${encodeURIComponent(path)}=${encodeURIComponent(value)}`);
  }
  return parts.join("&");
}

/** `hash` without the group of widget `id` (the step and the other widgets' groups kept), without "#". */
export function withoutWidget(hash, id) {
  const { step, widgets } = parseHash(hash);
  widgets.delete(id);
  if (!widgets.size) return encodeURIComponent(step);
  return buildHash(step, [...widgets]);
}
