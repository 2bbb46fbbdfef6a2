// A Python code editor: CodeMirror 6 with Python highlighting and indentation, line numbers,
// undo history, bracket matching and the standard keyboard commands.
//
// Keyboard: Tab and Shift-Tab indent and dedent; Escape then Tab (or Ctrl-M, which toggles it)
// moves the focus out of the editor, so the page stays usable without a mouse.
// The npm packages come through the page's import map (lab/build/vendor_modules.mjs).

import { defaultKeymap, history, historyKeymap, indentWithTab } from "@codemirror/commands";
import { python } from "@codemirror/lang-python";
import { bracketMatching, defaultHighlightStyle, indentOnInput, indentUnit, syntaxHighlighting } from "@codemirror/language";
import { EditorState } from "@codemirror/state";
import { drawSelection, EditorView, highlightActiveLine, highlightActiveLineGutter, keymap, lineNumbers } from "@codemirror/view";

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
          EditorView.contentAttributes.of({ "aria-label": label, spellcheck: "false", autocapitalize: "off", autocorrect: "off" }),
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

  focus() {
    this.view.focus();
  }

  destroy() {
    this.view.destroy();
  }
}
