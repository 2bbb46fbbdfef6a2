// A Python code editor: CodeMirror 6 with Python highlighting and indentation, line numbers,
// undo history, bracket matching and the standard keyboard commands.
//
// Keyboard: Tab and Shift-Tab indent and dedent; Escape then Tab (or Ctrl-M, which toggles it)
// moves the focus out of the editor, so the page stays usable without a mouse.
// The npm packages come through the page's import map (lab/build/vendor_modules.mjs).

import { defaultKeymap, history, historyKeymap, indentWithTab } from "@codemirror/commands";
import { python } from "@codemirror/lang-python";
import { bracketMatching, defaultHighlightStyle, indentOnInput, indentUnit, syntaxHighlighting } from "@codemirror/language";
import { EditorState, RangeSet, StateEffect, StateField } from "@codemirror/state";
import { Decoration, drawSelection, EditorView, GutterMarker, gutterLineClass, highlightActiveLine, highlightActiveLineGutter,
  keymap, lineNumbers } from "@codemirror/view";

// The line a check reported (a syntax error), marked by a line class and a gutter class until the text changes.
const markLine = StateEffect.define();
const ERROR_LINE = Decoration.line({ class: "cm-error-line", attributes: { "data-error-line": "true" } });
const ERROR_GUTTER = new (class extends GutterMarker { constructor() { super(); this.elementClass = "cm-error-gutter"; } })();
const markedLine = StateField.define({
  create: () => null, // {line, title} or null
  update(value, transaction) {
    for (const effect of transaction.effects) if (effect.is(markLine)) value = effect.value;
    return transaction.docChanged ? null : value;
  },
  provide: (field) => [
    EditorView.decorations.from(field, (value) => (value ? Decoration.set([ERROR_LINE.range(value.from)]) : Decoration.none)),
    gutterLineClass.from(field, (value) => (value ? RangeSet.of([ERROR_GUTTER.range(value.from)]) : RangeSet.empty)),
  ],
});

export class CodeEditor {
  /**
   * parent: the element to hold the editor; doc: the initial text; label: the accessible name of
   * the text area; onChange(text): called after every change of the text.
   */
  constructor(parent, { doc = "", label = "Python code", onChange = () => {} } = {}) {
    this.onChange = onChange;
    this.view = new EditorView({
      parent,
      state: EditorState.create({
        doc,
        extensions: [
          lineNumbers(),
          markedLine,
          EditorView.baseTheme({
            ".cm-error-line": { backgroundColor: "rgba(220, 40, 40, 0.14)", boxShadow: "inset 3px 0 0 #c62828" },
            ".cm-gutterElement.cm-error-gutter": { color: "#b71c1c", fontWeight: "bold" },
          }),
          highlightActiveLineGutter(),
          highlightActiveLine(),
          history(),
          drawSelection(),
          indentUnit.of("    "),
          EditorState.tabSize.of(4),
          indentOnInput(),
          bracketMatching(),
          syntaxHighlighting(defaultHighlightStyle, { fallback: true }),
          python(),
          keymap.of([indentWithTab, ...defaultKeymap, ...historyKeymap]),
          // tabindex 0 says what the browser already does (a contenteditable is in the Tab order) in the attribute axe's
          // scrollable-region-focusable rule reads: the editor's scrolling box holds a focusable element
          EditorView.contentAttributes.of({ "aria-label": label, spellcheck: "false", autocapitalize: "off", autocorrect: "off",
            tabindex: "0" }),
          EditorView.updateListener.of((update) => {
            if (update.docChanged) this.onChange(this.text);
          }),
        ],
      }),
    });
  }

  get text() {
    return this.view.state.doc.toString();
  }

  /** Replace the whole text as one edit (undoable with Ctrl-Z); the cursor goes to the start. */
  setText(text) {
    this.view.dispatch({
      changes: { from: 0, to: this.view.state.doc.length, insert: text },
      selection: { anchor: 0 },
      scrollIntoView: true,
    });
  }

  /** Mark line ``line`` (from 1; null clears) until the next edit; the view scrolls to it. */
  markLine(line) {
    const doc = this.view.state.doc;
    if (line === null || line === undefined) {
      this.view.dispatch({ effects: markLine.of(null) });
      return;
    }
    const at = doc.line(Math.min(Math.max(1, line), doc.lines));
    this.view.dispatch({ effects: [markLine.of({ line: at.number, from: at.from }), EditorView.scrollIntoView(at.from, { y: "center" })] });
  }

  /** The line marked by markLine (from 1), or null. */
  get markedLine() {
    const value = this.view.state.field(markedLine);
    return value ? value.line : null;
  }

  focus() {
    this.view.focus();
  }

  destroy() {
    this.view.destroy();
  }
}
