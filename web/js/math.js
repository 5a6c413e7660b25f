// The "Equations" panel's typesetting (the page imports this bundle after its first frame,
// crates/web/src/equations_typeset.rs). The formulas were typeset at build time: KaTeX turned
// each TeX source of crates/web/src/equations_tex.rs into MathML (web/prerender/math.mjs, run
// by `cargo xtask js`), and the browser draws MathML with its own math font. So neither KaTeX
// nor a font is downloaded, and nothing waits for fonts.
//
// CSP: the MathML has no `style` attribute (the build refuses one), so inserting it keeps
// style-src 'self'.

import MATHML from "../../target/prerender/mathml.json";

// One display formula; a source typeset at build time is drawn, any other is shown as its
// TeX with the reason in its title, never thrown.
export function typeset(element, tex) {
  const mathml = Object.prototype.hasOwnProperty.call(MATHML, tex) ? MATHML[tex] : null;
  if (mathml === null) {
    element.textContent = tex;
    element.title = "this formula was not typeset when the page was built (cargo xtask js)";
    element.dataset.typeset = "error";
    return;
  }
  element.innerHTML = mathml;
  element.dataset.typeset = "katex";
}
