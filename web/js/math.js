// The "Equations" panel's typesetting, the one module that knows it is KaTeX (bundled offline
// by `cargo xtask js`; the page imports it from crates/web/src/equations.rs after its first
// frame). It exports `typeset(element, tex)`, which draws one display formula into `element`,
// and `fontsLoaded()`, which resolves when the fonts the page asked for have loaded.
//
// CSP: katex.render builds DOM nodes and sets their styles through the CSSOM (no inline
// `style` attribute is parsed, no innerHTML), which the page's style-src 'self' allows. KaTeX's
// stylesheet is `katex.css` beside this file (written by xtask/src/katex_fonts.rs with only
// the woff2 fonts the formulas use, in `fonts/`), linked once from this origin.

import katex from "katex";

let stylesheet = null;

function linkStylesheet() {
  if (stylesheet) return;
  stylesheet = document.createElement("link");
  stylesheet.rel = "stylesheet";
  stylesheet.href = new URL("katex.css", import.meta.url).href;
  document.head.appendChild(stylesheet);
}

// One display formula; a formula KaTeX cannot parse is shown as its source with the reason
// (in the title), never thrown.
export function typeset(element, tex) {
  linkStylesheet();
  try {
    katex.render(tex, element, { displayMode: true, throwOnError: true, output: "htmlAndMathml" });
    element.dataset.typeset = "katex";
  } catch (e) {
    element.textContent = tex;
    element.title = String(e && e.message ? e.message : e);
    element.dataset.typeset = "error";
  }
}

// Resolves when the stylesheet has loaded and every font face it started loading has settled.
export function fontsLoaded() {
  linkStylesheet();
  const sheet = stylesheet.sheet
    ? Promise.resolve()
    : new Promise((resolve) => {
        stylesheet.addEventListener("load", resolve, { once: true });
        stylesheet.addEventListener("error", resolve, { once: true });
      });
  return sheet.then(() => document.fonts.ready).then(() => undefined);
}
