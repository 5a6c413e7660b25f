// The page's code editor, the one module that knows it is CodeMirror 6 (bundled offline by
// `cargo xtask js`; the page imports it from crates/web/src/bundle.rs). It exports
// `createEditor(host, text)`, which returns a small handle the page drives: text(),
// setText(text), markError(line, col, message), clearError(), markWarnings([{ line, col,
// message }]), focus(), destroy(). It tells the
// page by events on `host`: "editor-change" after every edit, "editor-apply" on Ctrl-Enter
// (Cmd-Enter too). Events rather than callbacks: the page's listeners are registered (and
// removed) like every other listener of the page.
//
// The editor lives in an open shadow root on `host`: there CodeMirror's styles go into a
// constructed (adopted) style sheet, which the page's Content-Security-Policy
// (style-src 'self', no inline <style>) allows; in the document itself they would need an
// inline <style> element.

import { EditorState, StateEffect, StateField, Prec, RangeSet } from "@codemirror/state";
import {
  Decoration,
  EditorView,
  GutterMarker,
  WidgetType,
  gutterLineClass,
  drawSelection,
  highlightActiveLine,
  highlightActiveLineGutter,
  highlightSpecialChars,
  keymap,
  lineNumbers,
} from "@codemirror/view";
import { defaultKeymap, history, historyKeymap, indentWithTab } from "@codemirror/commands";
import {
  StreamLanguage,
  bracketMatching,
  defaultHighlightStyle,
  indentUnit,
  syntaxHighlighting,
} from "@codemirror/language";

// Rhai's words, for highlighting (https://rhai.rs/book/appendix/keywords.html).
const KEYWORDS = new Set(
  "fn let const if else switch while loop do until for in return break continue throw try catch import export as private this global is_def_var is_def_fn".split(
    " ",
  ),
);
const ATOMS = new Set(["true", "false", "()"]);

// A small stream tokenizer for Rhai: comments, strings, numbers, keywords, function names.
const rhai = StreamLanguage.define({
  name: "rhai",
  startState: () => ({ comment: 0, afterFn: false }),
  token(stream, state) {
    if (state.comment > 0) {
      while (!stream.eol()) {
        if (stream.match("*/")) {
          state.comment -= 1;
          if (state.comment === 0) break;
        } else if (stream.match("/*")) {
          state.comment += 1;
        } else {
          stream.next();
        }
      }
      return "comment";
    }
    if (stream.eatSpace()) return null;
    if (stream.match("//")) {
      stream.skipToEnd();
      return "comment";
    }
    if (stream.match("/*")) {
      state.comment = 1;
      return "comment";
    }
    const quote = stream.peek();
    if (quote === '"' || quote === "`" || quote === "'") {
      stream.next();
      let escaped = false;
      for (let c = stream.next(); c !== undefined; c = stream.next()) {
        if (c === quote && !escaped) break;
        escaped = !escaped && c === "\\";
      }
      return "string";
    }
    if (stream.match(/^\d[\d_]*(\.[\d_]+)?([eE][+-]?\d+)?/)) return "number";
    if (stream.match(/^[A-Za-z_][A-Za-z0-9_]*/)) {
      const word = stream.current();
      const afterFn = state.afterFn;
      state.afterFn = word === "fn";
      if (KEYWORDS.has(word)) return "keyword";
      if (ATOMS.has(word)) return "atom";
      if (afterFn) return "def";
      return stream.match(/^\s*\(/, false) ? "variableName.function" : "variableName";
    }
    if (stream.match("#{")) return "bracket";
    if (stream.match(/^[+\-*/%=<>!&|^~?:.]+/)) return "operator";
    stream.next();
    return null;
  },
  languageData: { commentTokens: { line: "//", block: { open: "/*", close: "*/" } } },
});

// The error mark: the line highlighted, the message in a block below it.
const setError = StateEffect.define();

class MessageWidget extends WidgetType {
  constructor(message, kind = "error") {
    super();
    this.message = message;
    this.kind = kind;
  }
  eq(other) {
    return other.message === this.message && other.kind === this.kind;
  }
  toDOM() {
    const div = document.createElement("div");
    div.className = `cm-${this.kind}-message`;
    div.setAttribute("role", this.kind === "error" ? "alert" : "note");
    div.textContent = this.message;
    return div;
  }
}

// The warnings' marks (7/10, ^): each line's gutter marked, its messages in a block below it.
const setWarnings = StateEffect.define();
const warningGutter = new (class extends GutterMarker {
  elementClass = "cm-warning-gutter";
})();
const NO_WARNINGS = { marks: Decoration.none, gutter: RangeSet.empty };

function warningMarks(doc, warnings) {
  const byLine = new Map();
  for (const w of warnings) {
    const line = Math.min(Math.max(1, Number(w.line) || 1), doc.lines);
    byLine.set(line, [...(byLine.get(line) || []), `${line}:${w.col}: ${w.message}`]);
  }
  const lines = [...byLine.keys()].sort((a, b) => a - b).map((n) => doc.line(n));
  return {
    marks: Decoration.set(
      lines.flatMap((at) => [
        Decoration.line({ class: "cm-warning-line" }).range(at.from),
        Decoration.widget({
          widget: new MessageWidget(byLine.get(at.number).join("\n"), "warning"),
          block: true,
          side: 1,
        }).range(at.to),
      ]),
    ),
    gutter: RangeSet.of(lines.map((at) => warningGutter.range(at.from))),
  };
}

const warningField = StateField.define({
  create: () => NO_WARNINGS,
  update(value, tr) {
    for (const e of tr.effects) {
      if (e.is(setWarnings)) return warningMarks(tr.state.doc, e.value);
    }
    // Editing clears them: they were about the text that was applied.
    return tr.docChanged ? NO_WARNINGS : value;
  },
  provide: (f) => [
    EditorView.decorations.from(f, (v) => v.marks),
    gutterLineClass.from(f, (v) => v.gutter),
  ],
});

const errorField = StateField.define({
  create: () => Decoration.none,
  update(marks, tr) {
    for (const e of tr.effects) {
      if (e.is(setError)) {
        if (e.value === null) return Decoration.none;
        const { line, message } = e.value;
        const doc = tr.state.doc;
        const at = doc.line(Math.min(Math.max(1, line), doc.lines));
        return Decoration.set([
          Decoration.line({ class: "cm-error-line" }).range(at.from),
          Decoration.widget({ widget: new MessageWidget(message), block: true, side: 1 }).range(
            at.to,
          ),
        ]);
      }
    }
    // Editing clears the mark: the message was about the text as it was.
    return tr.docChanged ? Decoration.none : marks;
  },
  provide: (f) => EditorView.decorations.from(f),
});

const theme = EditorView.theme({
  // Its own text colour: inherited, the page's pale text would be drawn on the editor's white.
  "&": {
    height: "22em",
    fontSize: "13px",
    border: "1px solid #6f7883",
    backgroundColor: "#fff",
    color: "#16191d",
  },
  "&.cm-focused": { outline: "3px solid #0b57d0", outlineOffset: "1px" },
  ".cm-gutters": { backgroundColor: "#f2f3f5", color: "#4d5661", borderRight: "1px solid #c5cbd2" },
  ".cm-activeLineGutter": { backgroundColor: "#dde3ea", color: "#16191d" },
  ".cm-activeLine": { backgroundColor: "#eef4fb" },
  ".cm-scroller": { fontFamily: "ui-monospace, 'DejaVu Sans Mono', monospace", lineHeight: "1.4" },
  ".cm-error-line": { backgroundColor: "#fde2e2" },
  ".cm-warning-line": { backgroundColor: "#fff4d6" },
  ".cm-warning-gutter": { backgroundColor: "#f5c542", color: "#16191d" },
  ".cm-warning-message": {
    backgroundColor: "#fff4d6",
    color: "#5c4300",
    padding: "2px 6px",
    borderLeft: "3px solid #b07d00",
    fontFamily: "system-ui, sans-serif",
    whiteSpace: "pre-wrap",
  },
  ".cm-error-message": {
    backgroundColor: "#fde2e2",
    color: "#8a1010",
    padding: "2px 6px",
    borderLeft: "3px solid #c62828",
    fontFamily: "system-ui, sans-serif",
    whiteSpace: "pre-wrap",
  },
});

/// The editor in `host`, starting with `text`.
export function createEditor(host, text) {
  const root = host.shadowRoot || host.attachShadow({ mode: "open" });
  root.replaceChildren();
  const apply = () => {
    host.dispatchEvent(new CustomEvent("editor-apply"));
    return true;
  };
  const view = new EditorView({
    parent: root,
    state: EditorState.create({
      doc: String(text || ""),
      extensions: [
        lineNumbers(),
        highlightActiveLineGutter(),
        highlightSpecialChars(),
        history(),
        drawSelection(),
        bracketMatching(),
        highlightActiveLine(),
        rhai,
        syntaxHighlighting(defaultHighlightStyle, { fallback: true }),
        indentUnit.of("    "),
        errorField,
        warningField,
        theme,
        Prec.highest(
          keymap.of([
            { key: "Mod-Enter", run: apply },
            { key: "Ctrl-Enter", run: apply },
          ]),
        ),
        keymap.of([indentWithTab, ...defaultKeymap, ...historyKeymap]),
        // tabindex: the scroller's content is focusable (WCAG 2.1.1); Tab indents, so the
        // label says how to leave, as the panel does (CodeMirror: Escape, then Tab).
        EditorView.contentAttributes.of({
          "aria-label": "Control script. Tab indents; press Escape then Tab to leave the editor",
          tabindex: "0",
        }),
        EditorView.updateListener.of((u) => {
          if (u.docChanged) host.dispatchEvent(new CustomEvent("editor-change"));
        }),
      ],
    }),
  });
  return {
    text: () => view.state.doc.toString(),
    setText(text) {
      view.dispatch({ changes: { from: 0, to: view.state.doc.length, insert: String(text) } });
    },
    markError(line, col, message) {
      view.dispatch({ effects: setError.of({ line: Number(line) || 1, col, message: String(message) }) });
    },
    clearError() {
      view.dispatch({ effects: setError.of(null) });
    },
    markWarnings(list) {
      view.dispatch({ effects: setWarnings.of(Array.from(list || [])) });
    },
    focus: () => view.focus(),
    destroy: () => view.destroy(),
  };
}
