// The "Equations" panel's formulas, typeset once at build time (run by `cargo xtask js`,
// xtask/src/math_prerender.rs): KaTeX turns each TeX source into MathML, which the browser
// draws itself, so the page ships neither KaTeX nor its fonts.
//
// Usage: node math.mjs IN.json OUT.json
//   IN.json:  an array of TeX sources (display formulas).
//   OUT.json: an object, each source -> its MathML (one <math display="block"> in a span).
// A source KaTeX refuses, or MathML that carries a `style` attribute (the page's
// Content-Security-Policy would block it), fails the build with the formula named.

import { readFileSync, writeFileSync } from "node:fs";
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const katex = require("katex");

const [input, output] = process.argv.slice(2);
if (!input || !output) {
  console.error("usage: node math.mjs IN.json OUT.json");
  process.exit(2);
}

const sources = JSON.parse(readFileSync(input, "utf8"));
const out = {};
let failed = false;
for (const tex of sources) {
  try {
    const mathml = katex.renderToString(tex, {
      displayMode: true,
      output: "mathml",
      throwOnError: true,
    });
    if (/\sstyle=/.test(mathml)) {
      throw new Error("its MathML has a style attribute, which the page's CSP blocks");
    }
    out[tex] = mathml;
  } catch (e) {
    console.error(`math.mjs: cannot typeset ${JSON.stringify(tex)}: ${e && e.message ? e.message : e}`);
    failed = true;
  }
}
if (failed) process.exit(1);
writeFileSync(output, JSON.stringify(out));
