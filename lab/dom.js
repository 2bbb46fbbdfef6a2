// DOM helpers shared by the page modules and the site builder (which writes the same HTML in Node).

const ENTITIES = { "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" };

/**
 * `text` (any value, as String gives it) safe as HTML text and inside a double-quoted attribute
 * value, the only kind of attribute the lab writes.
 */
export function escapeHtml(text) {
  return String(text).replace(/[&<>"]/g, (c) => ENTITIES[c]);
}
