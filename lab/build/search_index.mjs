// The site's search index, written by the build (lab/build/build.mjs) and read by the search box in every
// page's header (lab/chapter/search.js, which indexes it with minisearch on first use).
//
// One document per chapter step: its chapter (slug and title), the step's title, its anchor (the step's id,
// so a result links to `<chapter>.html#<step>`) and the plain text of its prose.  The text comes from the
// step's rendered HTML, so the scenario values quoted in the prose are the ones the page shows; KaTeX's
// output (its MathML, the TeX annotation and the HTML layout) is dropped whole, as are code blocks and the
// widgets (their placeholders), tags and entities: what is left is the words a reader sees.

const ENTITY = { amp: "&", lt: "<", gt: ">", quot: '"', apos: "'", nbsp: " ", ndash: "–", mdash: "—", hellip: "…",
  lsquo: "‘", rsquo: "’", ldquo: "“", rdquo: "”" };

/** `html` without the elements opened at each match of `open` (a regex for the opening tag of `tag`), nested ones counted. */
function dropElements(html, open, tag) {
  const tags = new RegExp(`<(/?)${tag}\\b[^>]*>`, "gi");
  let out = "";
  let from = 0;
  for (;;) {
    open.lastIndex = from;
    const start = open.exec(html);
    if (!start) return out + html.slice(from);
    out += `${html.slice(from, start.index)} `;
    tags.lastIndex = start.index + start[0].length;
    let depth = 1;
    let end = html.length;
    for (let m = tags.exec(html); m; m = tags.exec(html)) {
      depth += m[1] ? -1 : 1;
      if (depth === 0) {
        end = m.index + m[0].length;
        break;
      }
    }
    from = end;
  }
}

function decodeEntities(text) {
  return text.replace(/&(#x[0-9a-f]+|#\d+|[a-z]+);/gi, (match, name) => {
    if (name[0] === "#") {
      const code = name[1] === "x" || name[1] === "X" ? parseInt(name.slice(2), 16) : Number(name.slice(1));
      return Number.isFinite(code) ? String.fromCodePoint(code) : " ";
    }
    return Object.prototype.hasOwnProperty.call(ENTITY, name.toLowerCase()) ? ENTITY[name.toLowerCase()] : " ";
  });
}

/**
 * The words a reader sees in a piece of the lab's rendered HTML: math, code blocks, widget placeholders and
 * tags dropped, entities decoded, white space collapsed.
 *
 *   plainText('<p>The gain <span class="katex"><span class="katex-mathml"><math><annotation>K_1</annotation>' +
 *     '</math></span></span> sets &amp; holds.</p>')  ->  "The gain sets & holds."
 */
export function plainText(html) {
  let text = dropElements(html, /<span class="katex-display"[^>]*>/gi, "span");
  text = dropElements(text, /<span class="katex"[^>]*>/gi, "span");
  text = dropElements(text, /<pre\b[^>]*>/gi, "pre");
  text = text.replace(/@@WIDGET\d+@@/g, " ").replace(/<[^>]*>/g, " ");
  return decodeEntities(text).replace(/\s+/g, " ").replace(/\s+([.,;:!?)])/g, "$1").trim();
}

/**
 * A step's HTML for the index: each widget placeholder replaced by the text a reader sees of it: a figure's
 * caption, an exercise's title and statement (its starter code is a code block, dropped), and for the others
 * (simulations, measured tables) their caption only, from `captionHtml(widget)`.
 */
export function searchableHtml(html, widgets, captionHtml) {
  return html.replace(/@@WIDGET(\d+)@@/g, (_, k) => {
    const widget = widgets[Number(k)];
    if (widget.type === "figure" || widget.type === "exercise") {
      return ` ${widget.html.replace(/<p class="exercise-loading">[\s\S]*?<\/p>/g, " ")} `;
    }
    return ` ${captionHtml(widget)} `;
  });
}

/**
 * The search documents of the built chapters: [{id, chapter, chapterTitle, title, anchor, url, text}], one per
 * step, in reading order.  chapters: the build's chapters, each with `slug`, `titleHtml` and `htmlSteps`
 * ({id, titleHtml, searchHtml: the step's HTML for the index, searchableHtml}).
 */
export function searchDocuments(chapters) {
  const documents = [];
  for (const chapter of chapters) {
    const chapterTitle = plainText(chapter.titleHtml);
    for (const step of chapter.htmlSteps) {
      documents.push({ id: documents.length, chapter: chapter.slug, chapterTitle, title: plainText(step.titleHtml),
        anchor: step.id, url: `${chapter.slug}.html#${step.id}`, text: plainText(step.searchHtml) });
    }
  }
  return documents;
}
